// The one place that maps each struct of spec.h to and from YAML.
//
// Each struct has one `visit(Archive&, Struct&)` below that lists its fields: YAML key, member
// (whose initializer in spec.h is the default) and check. Two archives walk the same visitors:
//   Reader  YAML map -> struct. Keys absent from the YAML keep their defaults; keys the visitor
//           never asked for are "unknown key" errors (with a did-you-mean); every value is
//           type-checked and range-checked; all errors are collected, none is thrown.
//   Writer  struct -> ordered JSON with every field (the resolved spec), emitted as YAML or
//           JSON. What the writer emits, the reader reads back to an equal struct.
// Checks that involve more than one field (record selectors vs. the grid, kind-specific keys)
// run after reading, in validate(), with the positions the reader remembered for each path.
#include "spec/spec_yaml.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <future>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "camera/lens.h"
#include "scene/target.h"
#include "control/controller.h"
#include "episode/outcome.h"
#include "geometry/angles.h"
#include "plant/puma560_model.h"
#include "spec/did_you_mean.h"
#include "spec/checks.h"
#include "geometry/grid_value.h"
#include "spec/overrides.h"
#include "spec/yaml_context.h"

namespace vs::spec {

std::string SpecError::str() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
  s += ": ";
  if (!key_path.empty()) s += key_path + ": ";
  s += message;
  if (!expected.empty()) s += " (expected " + expected + ")";
  return s;
}

std::string format_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[48];
  // Plain decimals where they are short ("30", "0.1", "1234.5"); exponents for the very small
  // and very large ("1e-05", "1e+20"). Either way the fewest digits that read back exactly.
  const double a = std::abs(v);
  if (a == 0 || (a >= 1e-4 && a < 1e15)) {
    for (int decimals = 0; decimals <= 20; ++decimals) {
      std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
      if (std::strtod(buf, nullptr) == v) return buf;
    }
  }
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

namespace {

using Json = nlohmann::ordered_json;

constexpr int kMinTargetPoints = 4;  // a homography needs 4; IBVS's 6 DOF need 3 (and 4 for one solution)
constexpr int kMaxGridSide = 8;      // 8 x 8 = kMaxTargetPoints
constexpr const char* kTargetPointsExpected = "a list of 4 to 64 points [x, y, z] (m, target frame)";
constexpr std::size_t kMaxNameLength = 100;  // the study name (results/<name>/)
// What any input costs is bounded by these (docs/SPEC.md, "Limits"): the spec's size, the
// YAML nodes it expands to (aliases count each time they are used), their nesting, the errors
// reported, the iterations an episode or the gain tuning may run, and the trajectory rows kept.
constexpr std::size_t kMaxSpecBytes = 4u << 20;
constexpr std::size_t kMaxNodes = 200000;
constexpr int kMaxNesting = 64;
constexpr std::size_t kMaxErrors = 50;
constexpr int kMaxIterations = 100000;
constexpr int kMaxTuningIterations = 10000;
constexpr int kMaxPoses = 100000;       // task.poses entries, task.count
// The camera's and the target's finite ranges (docs/SPEC.md says why these).
constexpr double kMinFocalLengthM = 1e-4, kMaxFocalLengthM = 10;
constexpr double kMinPixelSizeM = 1e-7, kMaxPixelSizeM = 1e-2;
constexpr double kMaxPrincipalPointPx = 1e6;
constexpr double kMinTargetLengthM = 1e-6, kMaxTargetLengthM = 1e3;
constexpr double kMaxSigmaPx = 1e3;  // noise.sigma_px, as noise.quantization_px
// The gain tuning's single-DOF displacements (gains.auto): from a micron, the smallest target
// length, to 1000 m, the farthest any start may be; from a millionth of a degree to a full turn,
// the largest start rotation. The paper's errors are 0.1-1 m and 10-80 deg (docs/SIMULATION.md);
// a displacement of 1e300 m made the start pose, and every tuned gain, meaningless.
constexpr double kMinTuningTranslationM = 1e-6, kMaxTuningTranslationM = 1e3;
constexpr double kMinTuningRotationDeg = 1e-6, kMaxTuningRotationDeg = 360;
// The believed focal length over the true one (calibration_error.focal_scale): a thousandth to
// a thousand times, far past any calibration (the paper's coarse one is off by a few per cent)
// and, with the camera's own range, a believed focal length of 1e-5..1e11 px, far from overflow.
constexpr double kMinFocalScale = 1e-3, kMaxFocalScale = 1e3;
// The hand-eye transform (the arm's true T_flange_cam and the calibration error's): each
// translation component within 1 m, past the PUMA 560's own reach of about 0.9 m (a wrist camera
// sits a few cm from the flange), each rotation component within a full turn.
constexpr double kMaxHandEyeTranslationM = 1, kMaxHandEyeRotationDeg = 360;

// Where errors go, and where each path was in the YAML: spec/yaml_context.h.
using detail::Context;
using detail::index;
using detail::join;
using detail::parent_path;
using detail::path_within;
using detail::apply_override;
using detail::kMaxGridValues;
using detail::depth_word;
using detail::indexes_poses;
using detail::list_names;
using detail::one_of;
using detail::unknown_value;  // vsrun --set: spec/overrides.h

// ------------------------------------------------------------------------------------------
// Describing values and expectations.



// A quoted scalar, or one tagged !!str: a string, never a number or a bool.
bool is_quoted(const YAML::Node& n) {
  return n.IsScalar() && (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str");
}

// Whether a scalar may be read as a number or bool: plain, or tagged with that core type
// (`!!int 3`); any other tag (`!!str 3`, `!foo 3`) leaves it what the tag says.
bool untagged_or(const YAML::Node& n, std::initializer_list<const char*> core_tags) {
  if (n.Tag() == "?") return true;
  for (const char* t : core_tags)
    if (n.Tag() == t) return true;
  return false;
}

// An integer as YAML 1.2 reads it: digits with a leading zero are decimal (010 is 10;
// yaml-cpp alone would read it as octal 8). false if `s` is not such a decimal.
bool leading_zero_decimal(const std::string& s, long long* out) {
  size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (s.size() < i + 2 || s[i] != '0') return false;
  for (size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  errno = 0;
  char* end = nullptr;
  *out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

// What a node is, for "wrong type" messages.
std::string got(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "no value";
    case YAML::NodeType::Sequence: return "wrong type: got a list";
    case YAML::NodeType::Map: return "wrong type: got a map";
    case YAML::NodeType::Scalar:
      if (is_quoted(n)) return "wrong type: got the string \"" + n.Scalar() + "\"";
      return "wrong type: got '" + n.Scalar() + "'";
    default: return "no value";
  }
}

// A numeric range check.
struct Bound {
  enum Kind { kAny, kGt, kGe, kIn };
  Kind kind = kAny;
  double lo = 0, hi = 0;
  bool ok(double v) const {
    switch (kind) {
      case kAny: return true;
      case kGt: return v > lo;
      case kGe: return v >= lo;
      case kIn: return v >= lo && v <= hi;
    }
    return true;
  }
  std::string text() const {
    switch (kind) {
      case kAny: return "";
      case kGt: return " > " + format_number(lo);
      case kGe: return " >= " + format_number(lo);
      case kIn: return " in " + format_number(lo) + ".." + format_number(hi);
    }
    return "";
  }
};
Bound any() { return {}; }
Bound gt(double lo) { return {Bound::kGt, lo, 0}; }
Bound ge(double lo) { return {Bound::kGe, lo, 0}; }
Bound in(double lo, double hi) { return {Bound::kIn, lo, hi}; }

template <class T> struct TypeName;
template <> struct TypeName<double> {
  static std::string one() { return "a number"; }
  static std::string many() { return "numbers"; }
};
template <> struct TypeName<int> {
  static std::string one() { return "an integer"; }
  static std::string many() { return "integers"; }
};
template <> struct TypeName<std::uint64_t> {
  static std::string one() { return "an integer >= 0"; }
  static std::string many() { return "integers >= 0"; }
};

// ------------------------------------------------------------------------------------------
// Decoding scalars strictly: a quoted scalar is a string, never a number or a bool.

bool decode(const YAML::Node& n, double* out) {
  if (!n.IsScalar() || is_quoted(n) ||
      !untagged_or(n, {"tag:yaml.org,2002:float", "tag:yaml.org,2002:int"}))
    return false;
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) return false;
    *out = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool decode(const YAML::Node& n, int* out) {
  if (!n.IsScalar() || is_quoted(n) || !untagged_or(n, {"tag:yaml.org,2002:int"})) return false;
  try {
    long long v = 0;
    if (!leading_zero_decimal(n.Scalar(), &v)) v = n.as<long long>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return false;
    *out = static_cast<int>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool decode(const YAML::Node& n, std::uint64_t* out) {
  if (!n.IsScalar() || is_quoted(n) || !untagged_or(n, {"tag:yaml.org,2002:int"}) ||
      n.Scalar().empty() || n.Scalar()[0] == '-')
    return false;
  try {
    long long v = 0;
    if (leading_zero_decimal(n.Scalar(), &v)) {
      *out = static_cast<std::uint64_t>(v);
      return true;
    }
    *out = n.as<std::uint64_t>();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool decode(const YAML::Node& n, bool* out) {
  if (!n.IsScalar() || is_quoted(n) || !untagged_or(n, {"tag:yaml.org,2002:bool"})) return false;
  try {
    *out = n.as<bool>();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Whether `s` is well-formed UTF-8 (no overlongs, surrogates or code points past U+10FFFF).
// Free-form strings go into the manifest's JSON, which holds only valid UTF-8.
bool valid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    const unsigned c = *p++;
    if (c < 0x80) continue;
    int more;
    unsigned cp;
    if (c >= 0xC2 && c <= 0xDF) more = 1, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF) more = 2, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4) more = 3, cp = c & 0x07;
    else return false;
    if (end - p < more) return false;
    for (int i = 0; i < more; ++i, ++p) {
      if ((*p & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (*p & 0x3F);
    }
    if ((more == 2 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
        (more == 3 && (cp < 0x10000 || cp > 0x10FFFF)))
      return false;
  }
  return true;
}

bool decode(const YAML::Node& n, std::string* out) {
  if (!n.IsScalar()) return false;
  *out = n.Scalar();
  return true;
}

template <class T>
bool read_number(Context* ctx, const YAML::Node& n, const std::string& path, T* out, Bound b) {
  T v{};
  const std::string expected = TypeName<T>::one() + b.text();
  if (!decode(n, &v)) {
    ctx->error(path, n.Mark(), got(n), expected);
    return false;
  }
  if (!b.ok(static_cast<double>(v))) {
    ctx->error(path, n.Mark(), format_number(static_cast<double>(v)) + " is out of range",
               expected);
    return false;
  }
  *out = v;
  return true;
}

// A name chosen from a table (enums, and strings with a fixed set of values).
template <class E> using Names = std::vector<std::pair<std::string, E>>;

template <class E> std::vector<std::string> names_of(const Names<E>& names) {
  std::vector<std::string> s;
  for (const auto& p : names) s.push_back(p.first);
  return s;
}

template <class E> std::string name_of(const Names<E>& names, const E& v) {
  for (const auto& p : names)
    if (p.second == v) return p.first;
  return "?";
}


// `listed`: the words an error offers, when not every accepted name (default: all of them).
template <class E>
bool read_choice(Context* ctx, const YAML::Node& n, const std::string& path, E* out,
                 const Names<E>& names, const std::string& what = "value",
                 const std::vector<std::string>& listed = {}) {
  const std::vector<std::string> words = listed.empty() ? names_of(names) : listed;
  std::string s;
  if (!decode(n, &s)) {
    ctx->error(path, n.Mark(), got(n), one_of(words));
    return false;
  }
  for (const auto& p : names)
    if (p.first == s) {
      *out = p.second;
      return true;
    }
  ctx->error(path, n.Mark(), unknown_value(what, s, words), one_of(words));
  return false;
}

// ------------------------------------------------------------------------------------------
// Tables of names.

const Names<TaskKind>& task_kinds() {
  static const Names<TaskKind> t = [] {
    Names<TaskKind> n;
    for (TaskKind k : {TaskKind::kOpticalAxisRotation, TaskKind::kOpticalAxisTranslation,
                       TaskKind::kCameraYRotation, TaskKind::kFeatureRotation, TaskKind::kPose,
                       TaskKind::kPoses, TaskKind::kRandomPose})
      n.emplace_back(task_name(k), k);
    return n;
  }();
  return t;
}

// A spec's words for the depth modes (the paper's "true depth", "goal depth", "initial
// depth"); results name them by depth_name (true_depth, ...), which a spec also accepts.
const Names<DepthMode>& depth_modes() {
  static const Names<DepthMode> t = {
      {"true", DepthMode::kTrue}, {"goal", DepthMode::kGoal}, {"initial", DepthMode::kInitial}};
  return t;
}
const Names<DepthMode>& depth_modes_accepted() {
  static const Names<DepthMode> t = [] {
    Names<DepthMode> n = depth_modes();
    for (DepthMode m : {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial})
      n.emplace_back(depth_name(m), m);
    return n;
  }();
  return t;
}
}  // namespace

std::string detail::depth_word(DepthMode m) { return name_of(depth_modes(), m); }

namespace {


Names<std::string> words(std::initializer_list<const char*> w) {
  Names<std::string> n;
  for (const char* s : w) n.emplace_back(s, s);
  return n;
}

const Names<HaltRules::ErrorNorm> kErrorNorms = {{"mean", HaltRules::ErrorNorm::kMean},
                                                  {"max", HaltRules::ErrorNorm::kMax}};
const Names<HaltRules::SteadyRule> kSteadyRules = {{"range", HaltRules::SteadyRule::kRange},
                                                    {"endpoints", HaltRules::SteadyRule::kEndpoints}};
const Names<char> kFeatureAxes = {{"x", 'x'}, {"y", 'y'}};

// ------------------------------------------------------------------------------------------
// Forward declarations: every struct's visitor and the custom (non-map-of-fields) shapes.

struct PoseView {  // task.pose: {translation_m, theta_u_deg} over two flat TaskSpec members
  std::array<double, 3>* translation_m;
  std::array<double, 3>* theta_u_deg;
};
struct AutoGainsView {  // gains.auto: {iterations, translation_m, rotation_deg}
  GainsSpec* g;
};

template <class A> void visit(A& a, Spec& s);
template <class A> void visit(A& a, CameraSpec& c);
template <class A> void visit(A& a, DistortionSpec& d);
template <class A> void visit(A& a, PoseDistributionSpec& d);
template <class A> void visit(A& a, MagnitudeDistributionSpec& d);
template <class A> void visit(A& a, TargetSpec& t);
template <class A> void visit(A& a, TaskSpec& t);
template <class A> void visit(A& a, PoseView& p);
template <class A> void visit(A& a, NoiseSpec& n);
template <class A> void visit(A& a, AutoGainsView& g);
template <class A> void visit(A& a, ControllerSpec& o);
template <class A> void visit(A& a, HomographyStudyOptions& o);
template <class A> void visit(A& a, HaltRules& h);
template <class A> void visit(A& a, EpisodeSelector& e);
template <class A> void visit(A& a, PlantSpec& p);
template <class A> void visit(A& a, RigidSpec& r);
template <class A> void visit(A& a, CalibrationErrorSpec& c);
template <class A> void visit(A& a, TelemetrySpec& t);

struct BoundsView {  // {min, max}: success_rate and a metric's mean
  std::optional<double>* min;
  std::optional<double>* max;
  bool rate;  // success_rate: each bound in 0..1
};
struct TaskNameList {  // where.task: task kind names
  std::vector<std::string>* v;
};
struct OutcomeList {  // outcome: outcome words and the shorthands success / failure
  std::vector<std::string>* v;
};
template <class A> void visit(A& a, BoundsView& b);
template <class A> void visit(A& a, ExpectationWhere& w);
template <class A> void visit(A& a, Expectation& e);

struct ControllerNames {  // a selector's controller: entry names (validate() checks them)
  std::vector<std::string>* v;
};
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, ControllerNames* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<ControllerEntry>* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<DepthMode>* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<int>* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, GainsSpec* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, PlantSpec* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<EpisodeSelector>* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<RigidSpec>* out);
Json write_custom(const std::vector<RigidSpec>& v);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<std::array<double, 3>>* out);
Json write_custom(const std::vector<std::array<double, 3>>& v);
Json write_custom(const ControllerNames& v);
Json write_custom(const std::vector<ControllerEntry>& v);
Json write_custom(const std::vector<DepthMode>& v);
Json write_custom(const std::vector<int>& v);
Json write_custom(const GainsSpec& g);
Json write_custom(const PlantSpec& p);
Json write_custom(const std::vector<EpisodeSelector>& v);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, ValueFilter* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, TaskNameList* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, OutcomeList* out);
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<Expectation>* out);
Json write_custom(const ValueFilter& v);
Json write_custom(const TaskNameList& v);
Json write_custom(const OutcomeList& v);
Json write_custom(const std::vector<Expectation>& v);

bool read_grid(Context* ctx, const YAML::Node& n, const std::string& path, Grid* out, Bound b);

// ------------------------------------------------------------------------------------------
// The reader archive: one map of the YAML.

class Reader {
 public:
  static constexpr bool kWriting = false;

  // `node` must be a map (the caller reports anything else). Duplicate and non-scalar keys are
  // reported here.
  Reader(Context* ctx, const YAML::Node& node, std::string path)
      : ctx_(ctx), path_(std::move(path)), mark_(node.Mark()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        ctx_->error(path_, key.Mark(), "a key must be a plain word", "a key such as 'name'");
        continue;
      }
      if (!seen.insert(key.Scalar()).second) {
        ctx_->error(join(path_, key.Scalar()), key.Mark(),
                    "duplicate key '" + key.Scalar() + "'", "each key once");
        continue;
      }
      entries_.push_back({key.Scalar(), key, it->second, false});
    }
  }

  template <class T> void number(const char* key, T& v, Bound b = {}, bool required = false) {
    if (const YAML::Node* n = find(key, required, TypeName<T>::one() + b.text()))
      read_number(ctx_, *n, join(path_, key), &v, b);
  }

  template <class T, size_t N> void number(const char* key, std::array<T, N>& v, Bound b = {}) {
    const std::string elem = TypeName<T>::one() + b.text();
    const std::string expected =
        "a list of " + std::to_string(N) + " " + TypeName<T>::many() + b.text();
    const YAML::Node* n = find(key, false, expected);
    if (!n) return;
    const std::string path = join(path_, key);
    if (!n->IsSequence()) return ctx_->error(path, n->Mark(), got(*n), expected);
    if (n->size() != N)
      return ctx_->error(path, n->Mark(),
                         "wrong length: got " + std::to_string(n->size()) + " values", expected);
    for (size_t i = 0; i < N; ++i) {
      const YAML::Node e = (*n)[i];
      ctx_->marks[index(path, i)] = e.Mark();
      read_number(ctx_, e, index(path, i), &v[i], b);
    }
  }

  // An optional bound: left unset when the key is absent.
  void number(const char* key, std::optional<double>& v, Bound b = {}) {
    double x = 0;
    const YAML::Node* n = find(key, false, TypeName<double>::one() + b.text());
    if (n && read_number(ctx_, *n, join(path_, key), &x, b)) v = x;
  }

  void flag(const char* key, bool& v) {
    const YAML::Node* n = find(key, false, "true or false");
    if (n && !decode(*n, &v)) ctx_->error(join(path_, key), n->Mark(), got(*n), "true or false");
  }

  // A free-form string, with an optional check returning "" when the value is fine or the
  // message, and its expected text.
  using TextCheck = std::function<std::string(const std::string&)>;
  void text(const char* key, std::string& v, const TextCheck& check = {},
            const std::string& expected = "a string", bool required = false) {
    const YAML::Node* n = find(key, required, expected);
    if (!n) return;
    std::string s;
    if (!decode(*n, &s)) return ctx_->error(join(path_, key), n->Mark(), got(*n), expected);
    if (!valid_utf8(s))
      return ctx_->error(join(path_, key), n->Mark(), "the text is not valid UTF-8", expected);
    if (check) {
      const std::string problem = check(s);
      if (!problem.empty()) return ctx_->error(join(path_, key), n->Mark(), problem, expected);
    }
    v = s;
  }

  template <class E> void pick(const char* key, E& v, const Names<E>& names) {
    if (const YAML::Node* n = find(key, false, one_of(names_of(names))))
      read_choice(ctx_, *n, join(path_, key), &v, names);
  }

  void grid(const char* key, Grid& g, Bound b, bool required) {
    if (const YAML::Node* n = find(key, required, "a number, a list, or {from, to, step}"))
      read_grid(ctx_, *n, join(path_, key), &g, b);
  }
  // A grid read into a plain value list (record selectors).
  void values(const char* key, std::vector<double>& v, Bound b) {
    const YAML::Node* n = find(key, false, "");
    Grid g;
    if (n && read_grid(ctx_, *n, join(path_, key), &g, b)) v = g.values;
  }

  template <class S>
  void sub(const char* key, S& s, bool required = false, const std::string& expected = "a map") {
    const YAML::Node* n = find(key, required, expected);
    if (!n) return;
    const std::string path = join(path_, key);
    if (!n->IsMap()) return ctx_->error(path, n->Mark(), got(*n), "a map");
    Reader r(ctx_, *n, path);
    visit(r, s);
    r.finish();
  }

  template <class T>
  void custom(const char* key, T& v, bool required = false, const std::string& expected = "") {
    if (const YAML::Node* n = find(key, required, expected))
      read_custom(ctx_, *n, join(path_, key), &v);
  }

  // A key read elsewhere: not an unknown key.
  void known(const char* key) { find(key, false, ""); }

  // Unknown keys: every key the visitor did not ask for. A map's keys are in file order, so
  // past its first kMaxErrors unknown keys in the file none is among the errors reported: those
  // are only counted (a 4 MiB spec of unknown keys spent seconds on messages nobody saw). A
  // key a --set wrote is always reported: its errors sort after the file's.
  void finish() {
    std::size_t unknown_in_file = 0;
    for (const Entry& e : entries_) {
      if (e.used) continue;
      const std::string path = join(path_, e.key);
      if (const auto k = ctx_->kind_only.find(path); k != ctx_->kind_only.end()) {
        const Context::KindOnly& o = k->second;
        ctx_->error(path, e.value.IsNull() ? e.key_node.Mark() : e.value.Mark(),
                    path + " is only used with " + o.chooser + ": " + o.kind,
                    o.chooser_path + ": " + o.kind + ", or no " + path);
        continue;
      }
      SpecError at;
      ctx_->locate(path, e.key_node.Mark(), &at);
      if (at.file != "--set" && ++unknown_in_file > kMaxErrors) {
        ++ctx_->unreported_errors;
        continue;
      }
      std::string m = "unknown key '" + e.key + "'";
      const std::string near = did_you_mean(e.key, known_);
      if (!near.empty()) m += ", did you mean '" + near + "'?";
      ctx_->error(join(path_, e.key), e.key_node.Mark(), m, one_of(known_));
    }
  }

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node, value;
    bool used;
  };

  // The value of `key`, or nullptr when absent (an error if required). Remembers its position.
  const YAML::Node* find(const char* key, bool required, const std::string& expected) {
    known_.push_back(key);
    for (Entry& e : entries_) {
      if (e.key != key) continue;
      e.used = true;
      // A null value ("key:" and nothing) has the mark of whatever follows; point at the key.
      const YAML::Mark m = e.value.IsNull() ? e.key_node.Mark() : e.value.Mark();
      ctx_->marks[join(path_, key)] = m;
      if (e.value.IsNull()) {
        ctx_->error(join(path_, key), m, "no value", expected);
        return nullptr;
      }
      return &e.value;
    }
    if (required) ctx_->error(join(path_, key), mark_, "missing required key '" +
                              std::string(key) + "'", expected);
    return nullptr;
  }

  Context* ctx_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

template <class S> void read_map(Context* ctx, const YAML::Node& n, const std::string& path, S* s) {
  if (!n.IsMap()) return ctx->error(path, n.Mark(), got(n), "a map");
  Reader r(ctx, n, path);
  visit(r, *s);
  r.finish();
}

// ------------------------------------------------------------------------------------------
// The key archive: the paths of every key a visitor reads (the keys of one kind of a section
// chosen by `kind:`).

class KeyCollector {
 public:
  static constexpr bool kWriting = false;
  explicit KeyCollector(std::string path) : path_(std::move(path)) {}
  std::set<std::string> keys;

  template <class T, class... R> void number(const char* k, T&, R&&...) { add(k); }
  void flag(const char* k, bool&) { add(k); }
  template <class... R> void text(const char* k, std::string&, R&&...) { add(k); }
  template <class E, class N> void pick(const char* k, E&, const N&) { add(k); }
  template <class... R> void grid(const char* k, R&&...) { add(k); }
  template <class... R> void values(const char* k, R&&...) { add(k); }
  template <class S, class... R> void sub(const char* k, S& s, R&&...) {
    add(k);
    KeyCollector c(join(path_, k));
    visit(c, s);
    keys.insert(c.keys.begin(), c.keys.end());
  }
  template <class T, class... R> void custom(const char* k, T&, R&&...) { add(k); }
  void known(const char* k) { add(k); }

 private:
  void add(const char* k) { keys.insert(join(path_, k)); }
  std::string path_;
};

// The keys under `path` that `other` (a section of another kind) reads and `own` does not:
// errors naming the kind that has them, should the map hold them (Context::kind_only).
template <class S>
void note_other_kind_keys(Context* ctx, const std::string& path, S& own, S& other,
                          const Context::KindOnly& what) {
  KeyCollector mine(path), theirs(path);
  visit(mine, own);
  visit(theirs, other);
  for (const std::string& k : theirs.keys)
    if (!mine.keys.count(k)) ctx->kind_only[k] = what;
}

// ------------------------------------------------------------------------------------------
// The writer archive: every field, in visitor order.

class Writer {
 public:
  static constexpr bool kWriting = true;
  Json j = Json::object();

  template <class T> void number(const char* key, T& v, Bound = {}, bool = false) { j[key] = v; }
  template <class T, size_t N> void number(const char* key, std::array<T, N>& v, Bound = {}) {
    j[key] = Json::array();
    for (const T& x : v) j[key].push_back(x);
  }
  void number(const char* key, std::optional<double>& v, Bound = {}) {
    if (v) j[key] = *v;
  }
  void flag(const char* key, bool& v) { j[key] = v; }
  template <class... Ignored> void text(const char* key, std::string& v, const Ignored&...) {
    j[key] = v;
  }
  template <class E> void pick(const char* key, E& v, const Names<E>& names) {
    j[key] = name_of(names, v);
  }
  void grid(const char* key, Grid& g, Bound, bool) { j[key] = g.values; }
  void values(const char* key, std::vector<double>& v, Bound) { j[key] = v; }
  template <class S> void sub(const char* key, S& s, bool = false, const std::string& = "") {
    Writer w;
    visit(w, s);
    j[key] = std::move(w.j);
  }
  template <class T> void custom(const char* key, T& v, bool = false, const std::string& = "") {
    j[key] = write_custom(v);
  }
};

// ------------------------------------------------------------------------------------------
// The visitors: key, member (default in spec.h), check.

std::string check_name(const std::string& s) {
  if (s.empty()) return "the name is empty";
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
      return "'" + s + "' has the character '" + std::string(1, c) + "'";
  return "";
}

// The study's name is the results folder's name (results/<name>/) and part of the journal's,
// lock's and staging folders' names beside it: one path component that cannot leave the
// results root, is not hidden (those are vsrun's own files) and leaves room for the suffixes.
std::string check_study_name(const std::string& s) {
  const std::string bad = check_name(s);
  if (!bad.empty()) return bad;
  if (s == "." || s == "..") return "'" + s + "' is not a folder name inside the results root";
  if (s[0] == '.') return "'" + s + "' starts with '.' (hidden names are vsrun's own files)";
  if (s.size() > kMaxNameLength)
    return "the name has " + std::to_string(s.size()) + " characters, more than " +
           std::to_string(kMaxNameLength);
  return "";
}

// A study of each kind, with every default, in the variant's order (spec.h StudySpec).
template <std::size_t... I> std::vector<StudySpec> each_study(std::index_sequence<I...>) {
  return {StudySpec(std::in_place_index<I>)...};
}
const std::vector<StudySpec>& fresh_studies() {
  static const std::vector<StudySpec> v =
      each_study(std::make_index_sequence<std::variant_size_v<StudySpec>>{});
  return v;
}

// The words of `study:`: each study's kKind.
const Names<std::string>& study_kinds() {
  static const Names<std::string> k = [] {
    Names<std::string> n;
    for (const StudySpec& st : fresh_studies()) {
      const char* word = std::visit([](const auto& x) { return x.kKind; }, st);
      n.emplace_back(word, word);
    }
    return n;
  }();
  return k;
}

// Makes `s` a study of kind `word` with that study's defaults (unless it is one already).
void set_study_kind(Spec* s, const std::string& word) {
  for (const StudySpec& st : fresh_studies())
    if (std::visit([](const auto& x) { return x.kKind; }, st) == word &&
        st.index() != s->study.index())
      s->study = st;
}

template <class A> void visit_study(A& a, ServoStudySpec& st, NoiseSpec& noise);
template <class A> void visit_study(A& a, HomographyStudySpec& st, NoiseSpec& noise);

template <class A> void visit(A& a, Spec& s) {
  a.text("name", s.name, check_study_name,
         "a name of letters, digits, '_', '.' or '-', not starting with '.', at most " +
             std::to_string(kMaxNameLength) + " characters",
         true);
  a.text("description", s.description);
  a.text("paper", s.paper);
  // The study is chosen first: the keys after task are its own.
  std::string study = s.study_kind();
  a.pick("study", study, study_kinds());
  if (!A::kWriting) set_study_kind(&s, study);
  a.number("seed", s.seed);
  a.sub("camera", s.camera);
  a.sub("target", s.target);
  a.sub("task", s.task, true, "a map with kind and magnitudes");
  std::visit([&](auto& st) { visit_study(a, st, s.noise); }, s.study);
}

// The servo study's keys; noise (every study's) is read and written in its place among them.
template <class A> void visit_study(A& a, ServoStudySpec& st, NoiseSpec& noise) {
  a.custom("controllers", st.controllers, true, "a list of controller names");
  a.custom("depth", st.depth);
  a.sub("noise", noise);
  a.custom("gains", st.gains);
  a.sub("options", st.options);
  a.sub("halt", st.halt);
  a.custom("record", st.record);
  a.custom("plant", st.plant);
  a.sub("telemetry", st.telemetry);
  a.custom("expect", st.expect);
}

// The homography study (homography/study.h) measures the estimates of the camera motion, with
// no controllers and no servo loop; its keys are noise and options.first_normal (it runs every
// homography method).
template <class A> void visit_study(A& a, HomographyStudySpec& st, NoiseSpec& noise) {
  a.sub("noise", noise);
  a.sub("options", st.options);
}

template <class A> void visit(A& a, CameraSpec& c) {
  // Finite ranges (docs/SPEC.md, camera): focal_length_m / pixel_size_m and every pixel stay
  // far from overflow and denormals.
  a.number("focal_length_m", c.focal_length_m, in(kMinFocalLengthM, kMaxFocalLengthM));
  a.number("pixel_size_m", c.pixel_size_m, in(kMinPixelSizeM, kMaxPixelSizeM));
  a.number("principal_point_px", c.principal_point_px, in(-kMaxPrincipalPointPx, kMaxPrincipalPointPx));
  a.number("image_size_px", c.image_size_px, ge(0));
  a.sub("distortion", c.distortion);
  a.flag("undistort", c.undistort);
}

template <class A> void visit(A& a, DistortionSpec& d) {
  // Bounds well past any real lens; validate() checks that the model does not fold over
  // inside the image.
  a.number("k1", d.k1, in(-100, 100));
  a.number("k2", d.k2, in(-100, 100));
  a.number("p1", d.p1, in(-1, 1));
  a.number("p2", d.p2, in(-1, 1));
  a.number("k3", d.k3, in(-100, 100));
}

// target: the paper's square (half_size_m), or one of square, circle, points (validate_target
// sets the shape; the writer writes that shape's key alone).
template <class A> void visit(A& a, TargetSpec& t) {
  if (!A::kWriting || t.shape == TargetShape::kPaperSquare)
    a.number("half_size_m", t.half_size_m, in(kMinTargetLengthM, kMaxTargetLengthM));
  a.number("depth_m", t.depth_m, in(kMinTargetLengthM, kMaxTargetLengthM));
  if (!A::kWriting || t.shape == TargetShape::kGrid)
    a.sub("square", t.square, false, "a map with n_per_side (and half_size_m)");
  if (!A::kWriting || t.shape == TargetShape::kCircle)
    a.sub("circle", t.circle, false, "a map with n (and radius_m)");
  if (!A::kWriting || t.shape == TargetShape::kPoints)
    a.custom("points", t.points, false, kTargetPointsExpected);
}

template <class A> void visit(A& a, TargetGridSpec& g) {
  a.number("half_size_m", g.half_size_m, in(kMinTargetLengthM, kMaxTargetLengthM));
  a.number("n_per_side", g.n_per_side, in(3, kMaxGridSide), true);
}

template <class A> void visit(A& a, TargetCircleSpec& c) {
  a.number("radius_m", c.radius_m, in(kMinTargetLengthM, kMaxTargetLengthM));
  a.number("n", c.n, in(kMinTargetPoints, kMaxTargetPoints), true);
}


template <class A> void visit(A& a, TaskSpec& t) {
  a.pick("kind", t.kind, task_kinds());
  // Required except for kind: pose, whose magnitude (a scale of the pose) defaults to 1, and
  // the kinds of indexed poses, where validate() refuses it.
  if (!A::kWriting || !indexes_poses(t.kind))
    a.grid("magnitudes", t.magnitudes, any(), t.kind != TaskKind::kPose && !indexes_poses(t.kind));
  // Kind-specific keys: the writer leaves out what the kind does not use, so that its output
  // passes validate()'s "only with kind ..." checks.
  if (!A::kWriting || t.kind == TaskKind::kFeatureRotation)
    a.pick("feature_axis", t.feature_axis, kFeatureAxes);
  if (!A::kWriting || t.kind == TaskKind::kPose) {
    PoseView pose{&t.pose_translation_m, &t.pose_theta_u_deg};
    a.sub("pose", pose);
  }
  if (!A::kWriting || t.kind == TaskKind::kPoses)
    a.custom("poses", t.poses, t.kind == TaskKind::kPoses,
             "a list of {translation_m, theta_u_deg}");
  if (!A::kWriting || t.kind == TaskKind::kRandomPose) {
    a.number("count", t.count, in(1, kMaxPoses), t.kind == TaskKind::kRandomPose);
    a.sub("distribution", t.distribution, t.kind == TaskKind::kRandomPose,
          "a map with translation_m and rotation_deg");
  }
}

template <class A> void visit(A& a, PoseDistributionSpec& d) {
  a.sub("translation_m", d.translation_m);
  a.sub("rotation_deg", d.rotation_deg);
}

template <class A> void visit(A& a, MagnitudeDistributionSpec& d) {
  a.pick("kind", d.kind, words({"uniform", "normal"}));
  if (!A::kWriting || d.kind == "uniform") {
    a.number("min", d.min, ge(0));
    a.number("max", d.max, ge(0));
  }
  if (!A::kWriting || d.kind == "normal") {
    a.number("mean", d.mean, any());
    a.number("sigma", d.sigma, ge(0));
  }
}

template <class A> void visit(A& a, PoseView& p) {
  a.number("translation_m", *p.translation_m);
  a.number("theta_u_deg", *p.theta_u_deg);
}

template <class A> void visit(A& a, NoiseSpec& n) {
  a.pick("kind", n.kind, words({"gaussian", "uniform_quantization", "gaussian_with_outliers"}));
  a.grid("sigma_px", n.sigma_px, in(0, kMaxSigmaPx), false);
  a.number("trials", n.trials, ge(1));
  // Kind-specific keys: the writer leaves out what the kind does not use.
  if (!A::kWriting || n.kind == "uniform_quantization")
    a.number("quantization_px", n.quantization_px, in(1e-6, 1e3));
  if (!A::kWriting || n.kind == "gaussian_with_outliers") {
    a.number("outlier_probability", n.outlier_probability, in(0, 1));
    a.number("outlier_px", n.outlier_px, in(0, 1e6));
  }
}

template <class A> void visit(A& a, AutoGainsView& g) {
  a.number("iterations", g.g->auto_iterations, in(1, kMaxTuningIterations));
  a.number("translation_m", g.g->auto_translation_m,
           in(kMinTuningTranslationM, kMaxTuningTranslationM));
  a.number("rotation_deg", g.g->auto_rotation_deg, in(kMinTuningRotationDeg, kMaxTuningRotationDeg));
}

Names<std::string> words(const std::vector<std::string>& w) {
  Names<std::string> n;
  for (const std::string& s : w) n.emplace_back(s, s);
  return n;
}

// The keys are each law's (control/law_options.h); so are the values the choices accept.
template <class A> void visit(A& a, ControllerSpec& o) {
  a.pick("interaction", o.interaction, words(IbvsOptions::interactions()));
  a.pick("homography", o.homography, words(HomographyOptions::homographies()));
  a.pick("first_normal", o.first_normal, words(HomographyOptions::first_normals()));
  a.pick("homography_solver", o.homography_solver, words(HomographyOptions::homography_solvers()));
  a.number("reference_point", o.reference_point, in(0, kMaxTargetPoints - 1));
  a.pick("constant_depth", o.constant_depth, words(TwoHalfDOptions::constant_depths()));
  a.pick("jv_depth", o.jv_depth, words(KdOptions::jv_depths()));
  a.number("angle_points", o.angle_points, in(0, kMaxTargetPoints - 1));
}

// The homography study's options: first_normal alone.
template <class A> void visit(A& a, HomographyStudyOptions& o) {
  a.pick("first_normal", o.first_normal, words(HomographyOptions::first_normals()));
}

template <class A> void visit(A& a, HaltRules& h) {
  a.pick("converged_on", h.converged_on, kErrorNorms);
  a.number("converged_px", h.converged_px, gt(0));
  a.pick("steady_rule", h.steady_rule, kSteadyRules);
  a.number("steady_px", h.steady_px, ge(0));  // 0 turns the steady-state rule off
  a.number("steady_window", h.steady_window, in(1, 64));
  a.number("max_iterations", h.max_iterations, in(1, kMaxIterations));
  a.number("retreat_m", h.retreat_m, gt(0));
  a.number("excursion_px", h.excursion_px, gt(0));
  a.flag("check_initial", h.check_initial);
}

template <class A> void visit(A& a, EpisodeSelector& e) {
  // Each field a value or a list; a field left out matches everything (trial: 0).
  ControllerNames controller{&e.controller};
  if (!A::kWriting || !e.controller.empty()) a.custom("controller", controller);
  if (!A::kWriting || !e.magnitude.empty()) a.values("magnitude", e.magnitude, any());
  if (!A::kWriting || !e.depth.empty()) a.custom("depth", e.depth);
  if (!A::kWriting || !e.sigma_px.empty()) a.values("sigma_px", e.sigma_px, ge(0));
  if (!A::kWriting || !e.trial.empty()) a.custom("trial", e.trial);
}

template <class A> void visit(A& a, RigidSpec& r) {
  a.number("translation_m", r.translation_m);
  a.number("theta_u_deg", r.theta_u_deg);
}

// A hand-eye transform (plant.hand_eye, calibration_error.hand_eye): a RigidSpec within the
// hand-eye's ranges.
struct HandEyeView {
  RigidSpec* r;
};
template <class A> void visit(A& a, HandEyeView& h) {
  a.number("translation_m", h.r->translation_m,
           in(-kMaxHandEyeTranslationM, kMaxHandEyeTranslationM));
  a.number("theta_u_deg", h.r->theta_u_deg, in(-kMaxHandEyeRotationDeg, kMaxHandEyeRotationDeg));
}

// calibration_error's believed intrinsics: on every plant (the kinematic plant's alone).
struct IntrinsicsErrorView {
  CalibrationErrorSpec* c;
};
template <class A> void visit(A& a, IntrinsicsErrorView& v) {
  a.number("focal_scale", v.c->focal_scale, in(kMinFocalScale, kMaxFocalScale));
  // An offset within the camera's own range of principal points.
  a.number("principal_point_px", v.c->principal_point_px,
           in(-kMaxPrincipalPointPx, kMaxPrincipalPointPx));
}

// The work cell's calibration_error: the hand-eye's too; the writer leaves it out when it is
// the default.
template <class A> void visit(A& a, CalibrationErrorSpec& c) {
  const bool no_hand_eye = c.hand_eye.translation_m == std::array<double, 3>{0, 0, 0} &&
                           c.hand_eye.theta_u_deg == std::array<double, 3>{0, 0, 0};
  HandEyeView hand_eye{&c.hand_eye};
  if (!A::kWriting || !no_hand_eye) a.sub("hand_eye", hand_eye);
  IntrinsicsErrorView v{&c};
  visit(a, v);
}

const Names<std::string>& plant_kinds() {
  static const Names<std::string> k = words({"kinematic", "puma560"});
  return k;
}

// The plant's keys are its kind's (read_custom chose the kind from `kind:` before the map is
// read): the kinematic plant's the believed intrinsics alone (the writer leaves out the
// default); the work cell's (docs/ARM.md) its Puma560Config and RenderConfig fields.
template <class A> void visit(A& a, PlantSpec& p) {
  std::string kind = p.kind_name();
  a.pick("kind", kind, plant_kinds());
  Puma560PlantSpec* arm = p.puma560();
  if (!arm) {
    const CalibrationErrorSpec none;
    const bool calibrated = p.calibration_error.focal_scale == none.focal_scale &&
                            p.calibration_error.principal_point_px == none.principal_point_px;
    IntrinsicsErrorView v{&p.calibration_error};
    if (!A::kWriting || !calibrated) a.sub("calibration_error", v);
    return;
  }
  Puma560Config& c = arm->arm;
  a.number("frame_period_s", c.frame_period_s, gt(0));
  a.number("physics_dt_s", c.physics_dt_s, gt(0));
  a.number("torque_limit_nm", c.torque_limit_nm, gt(0));
  a.number("rate_limit_rad_s", c.rate_limit_rad_s, gt(0));
  a.flag("gravity", c.gravity);
  a.flag("motor_inertia", c.motor_inertia);
  a.flag("friction", c.friction);
  a.number("joint_limit_margin_rad", c.joint_limit_margin_rad, in(0, 0.5));
  a.number("goal_joints_deg", arm->goal_joints_deg);
  HandEyeView hand_eye{&arm->hand_eye};
  a.sub("hand_eye", hand_eye);
  a.sub("calibration_error", p.calibration_error);
  a.number("dot_radius_m", arm->camera.dot_radius_m, gt(0));
  a.number("sensor_noise_grey", arm->camera.noise_sigma_grey, in(0, 255));
}

std::string check_prefix(const std::string& s) {
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return "'" + s + "' has the character '" + std::string(1, c) + "'";
  return "";
}

// Only the network providers: a spec is untrusted input, and LCM's file:// provider would let
// it overwrite any file the user can write. A log file is `vsrun --lcm-log PATH`.
std::string check_url(const std::string& s) {
  if (s.find("://") == std::string::npos) return "'" + s + "' is not an LCM URL";
  if (s.rfind("udpm://", 0) == 0 || s.rfind("memq://", 0) == 0) {
    // ttl=0 (or none) keeps telemetry on the machine; any other TTL is the command line's.
    for (std::size_t p = s.find("ttl="); p != std::string::npos; p = s.find("ttl=", p + 1))
      if ((s[p - 1] == '?' || s[p - 1] == '&') && s.substr(p + 4, s.find('&', p) - p - 4) != "0")
        return "'" + s + "' sends telemetry off the machine (a spec keeps ttl=0; another TTL "
               "is vsrun --lcm-url URL)";
    return "";
  }
  return "'" + s.substr(0, s.find("://") + 3) + "' is not allowed in a spec" +
         (s.rfind("file://", 0) == 0 ? " (an LCM log file is vsrun --lcm-log PATH)" : "");
}

template <class A> void visit(A& a, TelemetrySpec& t) {
  a.flag("enabled", t.enabled);
  a.text("url", t.url, check_url,
         std::string("a udpm:// (or memq://) LCM URL such as ") + kDefaultTelemetryUrl);
  a.text("channel_prefix", t.channel_prefix, check_prefix, "letters, digits or '_'");
  a.pick("state", t.state, words({"recorded", "every_n", "none"}));
  a.number("every_n", t.every_n, ge(1));
  a.number("max_state_rate_hz", t.max_state_rate_hz, gt(0));
}

template <class A> void visit(A& a, BoundsView& b) {
  a.number("min", *b.min, b.rate ? in(0, 1) : any());
  a.number("max", *b.max, b.rate ? in(0, 1) : any());
}

template <class A> void visit(A& a, ExpectationWhere& w) {
  ControllerNames controller{&w.controller};
  TaskNameList task{&w.task};
  if (!A::kWriting || !w.controller.empty()) a.custom("controller", controller);
  if (!A::kWriting || !w.depth.empty()) a.custom("depth", w.depth);
  if (!A::kWriting || !w.task.empty()) a.custom("task", task);
  if (!A::kWriting || !w.magnitude.match_all()) a.custom("magnitude", w.magnitude);
  if (!A::kWriting || !w.sigma_px.match_all()) a.custom("sigma_px", w.sigma_px);
}

Names<std::string> metric_names() {
  Names<std::string> n;
  for (const std::string& m : expectation_metric_names()) n.emplace_back(m, m);
  return n;
}

template <class A> void visit(A& a, Expectation& e) {
  // The reader reads every condition key; read_custom(std::vector<Expectation>) then checks
  // that exactly one is there and sets e.kind. The writer writes the one e.kind names.
  using K = Expectation::Kind;
  a.text("id", e.id, check_name, "an id of letters, digits, '_', '.' or '-'", true);
  a.text("paper", e.paper);
  a.text("claim", e.claim);
  if (!A::kWriting || e.where.controller.size() + e.where.depth.size() + e.where.task.size() >
                          0 || !e.where.magnitude.match_all() || !e.where.sigma_px.match_all())
    a.sub("where", e.where);
  if (!A::kWriting || e.kind == K::kOutcome) {
    OutcomeList outcome{&e.outcome};
    a.custom("outcome", outcome);
  }
  if (!A::kWriting || e.kind == K::kSuccessRate) {
    BoundsView rate{&e.min, &e.max, true};
    a.sub("success_rate", rate);
  }
  if (!A::kWriting || e.kind == K::kMetric) a.pick("metric", e.metric, metric_names());
  if (!A::kWriting || (e.kind == K::kMetric && !e.mean)) {
    a.number("min", e.min);
    a.number("max", e.max);
  }
  if (!A::kWriting || (e.kind == K::kMetric && e.mean)) {
    BoundsView mean{&e.min, &e.max, false};
    a.sub("mean", mean);
  }
  a.pick("status", e.status, words({"expected", "known_difference"}));
  if (!A::kWriting || !e.reason.empty()) a.text("reason", e.reason);
}

// ------------------------------------------------------------------------------------------
// Grids: a scalar, a non-empty list, or {from, to, step}.

double round12(double v) {
  // Values on a range are from + i*step rounded to 12 significant digits, so that
  // {from: 0, to: 0.8, step: 0.1} holds exactly 0.3 (the double nearest 0.3), not
  // 0.30000000000000004, and a record selector written 0.3 matches it.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::strtod(buf, nullptr);
}

// A grid written as a list: each value once, each within the bound.
bool read_grid_list(Context* ctx, const YAML::Node& n, const std::string& path, Grid* out, Bound b) {
  if (n.size() == 0) {
    ctx->error(path, n.Mark(), "empty list", "at least one value");
    return false;
  }
  std::vector<double> values;
  bool ok = true;
  std::set<double> seen;
  for (size_t i = 0; i < n.size(); ++i) {
    double v;
    const YAML::Node e = n[i];
    ctx->marks[index(path, i)] = e.Mark();
    if (!read_number(ctx, e, index(path, i), &v, b)) {
      ok = false;
    } else if (!seen.insert(v).second) {
      // A value twice would run (and count) its episodes twice.
      ctx->error(index(path, i), e.Mark(), "duplicate value " + format_number(v), "each value once");
      ok = false;
    } else {
      values.push_back(v);
    }
  }
  if (ok) out->values = values;
  return ok;
}

// A grid written as {from, to, step}: a step towards `to`, at most kMaxGridValues values, both
// ends within the bound.
bool read_grid_range(Context* ctx, const YAML::Node& n, const std::string& path, Grid* out, Bound b) {
  double from = 0, to = 0, step = 0;
  const size_t before = ctx->errors.size();
  Reader range(ctx, n, path);  // the same machinery: unknown keys, types, required keys
  range.number("from", from, any(), true);
  range.number("to", to, any(), true);
  range.number("step", step, any(), true);
  range.finish();
  if (ctx->errors.size() != before) return false;
  const std::string step_path = join(path, "step");
  if (step == 0) {
    ctx->error_at(step_path, "step is 0", "a non-zero step");
    return false;
  }
  if ((to - from) * step < 0) {
    ctx->error_at(step_path,
                  "step " + format_number(step) + " goes away from 'to' (from " +
                      format_number(from) + " to " + format_number(to) + ")",
                  std::string("a ") + (to > from ? "positive" : "negative") + " step");
    return false;
  }
  // Inclusive of `to` when it lies on the grid within 1e-9 of a step.
  const double steps = std::floor((to - from) / step + 1e-9);
  if (!(steps < kMaxGridValues)) {
    ctx->error_at(path, "the range has " + format_number(steps + 1) + " values",
                  "at most " + std::to_string(kMaxGridValues) + " values");
    return false;
  }
  std::vector<double> values;
  for (int i = 0; i <= static_cast<int>(steps); ++i) {
    values.push_back(round12(from + i * step));
    // A step below the 12 digits kept gives a value twice (the values are monotonic, so a
    // repeat is the one before): it would run and count those episodes twice, as a list would.
    if (i > 0 && values[i] == values[i - 1]) {
      ctx->error_at(step_path, "step " + format_number(step) + " gives the value " +
                    format_number(values[i]) + " twice (values " + std::to_string(i - 1) +
                    " and " + std::to_string(i) + ", rounded to 12 significant digits)",
                    "a step that keeps every value distinct at 12 significant digits");
      return false;
    }
  }
  // A bound holds on the whole range if it holds at both ends (values are monotonic).
  for (const char* end : {"from", "to"}) {
    const double v = std::string(end) == "from" ? values.front() : values.back();
    if (!b.ok(v)) {
      ctx->error_at(join(path, end), format_number(v) + " is out of range", "a number" + b.text());
      return false;
    }
  }
  out->values = values;
  return true;
}

bool read_grid(Context* ctx, const YAML::Node& n, const std::string& path, Grid* out, Bound b) {
  if (n.IsScalar()) {
    double v;
    if (!read_number(ctx, n, path, &v, b)) return false;
    out->values = {v};
    return true;
  }
  if (n.IsSequence()) return read_grid_list(ctx, n, path, out, b);
  if (n.IsMap()) return read_grid_range(ctx, n, path, out, b);
  const std::string each = b.kind == Bound::kAny ? "" : ", each" + b.text();
  ctx->error(path, n.Mark(), got(n), "a number, a list of numbers, or {from, to, step}" + each);
  return false;
}

// ------------------------------------------------------------------------------------------
// Custom shapes.

// A value or a list of them, each read by `one`; empty lists and duplicates are errors.
template <class T, class One>
bool read_list(Context* ctx, const YAML::Node& n, const std::string& path, std::vector<T>* out,
               const std::string& expected, One one) {
  std::vector<T> values;
  std::set<T> seen;  // duplicates found in O(n log n): lists of 10^6 values stay fast
  if (n.IsScalar()) {
    T v;
    if (!one(n, path, &v)) return false;
    values.push_back(v);
  } else if (n.IsSequence()) {
    if (n.size() == 0) {
      ctx->error(path, n.Mark(), "empty list", "at least one value");
      return false;
    }
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) {
      const YAML::Node e = n[i];
      ctx->marks[index(path, i)] = e.Mark();
      T v;
      if (!one(e, index(path, i), &v)) {
        ok = false;
        continue;
      }
      if (!seen.insert(v).second) {
        ctx->error(index(path, i), e.Mark(), "duplicate entry '" + e.Scalar() + "'",
                   "each value once");
        ok = false;
        continue;
      }
      values.push_back(v);
    }
    if (!ok) return false;
  } else {
    ctx->error(path, n.Mark(), got(n), expected);
    return false;
  }
  *out = values;
  return true;
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 ControllerNames* out) {
  read_list(ctx, n, path, out->v, "a controller name or a list of them",
            [&](const YAML::Node& e, const std::string& p, std::string* v) {
              if (!decode(e, v) || v->empty()) {
                ctx->error(p, e.Mark(), got(e), "a controller name");
                return false;
              }
              return true;
            });
}

// --- controllers: each entry a registered name or a map naming its law.

const char* kEntryExpected =
    "a registered law's name, {name, law, options}, {name, plugin, options} or "
    "{name, python, options}";

// The entry's kind, from the key that names its law. Each kind of law outside the core has
// its key here and its reading in read_entry_law.
struct EntryKind {
  const char* key;
  ControllerEntry::Kind kind;
};
const EntryKind kEntryKinds[] = {{"law", ControllerEntry::Kind::kLaw},
                                 {"plugin", ControllerEntry::Kind::kPlugin},
                                 {"python", ControllerEntry::Kind::kPython}};

std::string check_plugin_path(const std::string& s) {
  return s.empty() ? "the path is empty" : "";
}

// "file.py:Class" or "package.module:Class": the class itself is found by vsrun, which
// imports it before anything runs (cli/vsrun/python_laws.h).
std::string check_python_target(const std::string& s) {
  const size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == s.size())
    return "'" + s + "' names no class";
  return "";
}

// A Python law's options: any YAML values, as JSON (plain scalars typed as YAML 1.2's core
// schema reads them: null, true/false, integers, finite numbers; everything else a string).
bool yaml_to_json(Context* ctx, const YAML::Node& n, const std::string& path, Json* out) {
  ctx->marks[path] = n.Mark();
  if (n.IsMap()) {
    *out = Json::object();
    bool ok = true;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) {
        ctx->error(path, it->first.Mark(), "a key must be a plain word", "an option name");
        ok = false;
        continue;
      }
      const std::string& k = it->first.Scalar();
      if (out->contains(k)) {
        ctx->error(join(path, k), it->first.Mark(), "duplicate key '" + k + "'", "each key once");
        ok = false;
        continue;
      }
      ok = yaml_to_json(ctx, it->second, join(path, k), &(*out)[k]) && ok;
    }
    return ok;
  }
  if (n.IsSequence()) {
    *out = Json::array();
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) {
      out->push_back(Json());
      ok = yaml_to_json(ctx, n[i], index(path, i), &out->back()) && ok;
    }
    return ok;
  }
  if (!n.IsScalar() || (!is_quoted(n) && (n.Scalar() == "null" || n.Scalar() == "~"))) {
    *out = nullptr;
    return true;
  }
  const std::string& t = n.Scalar();
  if (!valid_utf8(t)) {
    ctx->error(path, n.Mark(), "not valid UTF-8", "text");
    return false;
  }
  long long i;
  double d;
  if (is_quoted(n)) {
    *out = t;
  } else if (t == "true" || t == "false") {
    *out = t == "true";
  } else if (leading_zero_decimal(t, &i) || YAML::convert<long long>::decode(n, i)) {
    *out = i;
  } else if (YAML::convert<double>::decode(n, d)) {
    if (!std::isfinite(d)) {
      ctx->error(path, n.Mark(), "numbers must be finite", "a finite number");
      return false;
    }
    *out = d;
  } else {
    *out = t;
  }
  return true;
}

// A plugin's options: a map of numbers, handed to the plugin as ControllerOptions::params.
void read_params(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::map<std::string, double>* out) {
  if (!n.IsMap()) return ctx->error(path, n.Mark(), got(n), "a map of option names to numbers");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first, value = it->second;
    if (!key.IsScalar()) {
      ctx->error(path, key.Mark(), "a key must be a plain word", "an option name");
      continue;
    }
    const std::string p = join(path, key.Scalar());
    ctx->marks[p] = value.IsNull() ? key.Mark() : value.Mark();
    if (out->count(key.Scalar())) {
      ctx->error(p, key.Mark(), "duplicate key '" + key.Scalar() + "'", "each key once");
      continue;
    }
    double v;
    if (read_number(ctx, value.IsNull() ? key : value, p, &v, any())) (*out)[key.Scalar()] = v;
  }
}

void read_entry(Context* ctx, const YAML::Node& n, const std::string& path, size_t i,
                ControllerEntry* e) {
  SpecError pos;
  ctx->locate(path, n.Mark(), &pos);
  e->source_file = pos.file;
  e->source_line = pos.line;
  e->source_column = pos.column;
  if (n.IsScalar()) {
    const std::vector<std::string> known = controller_names();
    std::string law;
    if (read_choice(ctx, n, path, &law, words(known), "controller")) *e = ControllerEntry(law);
    e->source_file = pos.file;
    e->source_line = pos.line;
    e->source_column = pos.column;
    return;
  }
  if (!n.IsMap()) return ctx->error(path, n.Mark(), got(n), kEntryExpected);
  std::vector<const EntryKind*> given;
  for (const EntryKind& k : kEntryKinds)
    if (n[k.key]) given.push_back(&k);
  if (given.empty())
    return ctx->error(path, n.Mark(), "the entry names no law",
                      "law: one of " + list_names(controller_names()) +
                          ", plugin: path, or python: \"file.py:Class\"");
  if (given.size() > 1)
    return ctx->error(join(path, given[1]->key), n[given[1]->key].Mark(),
                      std::string("a second law ('") + given[0]->key + "' is already given)",
                      "one of law:, plugin:, python:");
  e->kind = given[0]->kind;
  Reader r(ctx, n, path);
  r.text("name", e->name, check_name, "a name of letters, digits, '_', '.' or '-'", true);
  switch (e->kind) {
    case ControllerEntry::Kind::kLaw: {
      r.text("law", e->law);
      if (!e->law.empty() && !is_registered_law(e->law))
        ctx->error_at(join(path, "law"), unknown_value("law", e->law, controller_names()),
                      one_of(controller_names()));
      // Read over the spec-wide options later (resolve_entry_options).
      const YAML::Node o = n["options"];
      if (o && !o.IsNull()) ctx->entry_options[i] = o;  // a null value: known() reports it
      r.known("options");  // read later
      break;
    }
    case ControllerEntry::Kind::kPlugin: {
      r.text("plugin", e->plugin, check_plugin_path, "the path of a vsbench plugin library");
      const YAML::Node o = n["options"];
      if (o && !o.IsNull()) read_params(ctx, o, join(path, "options"), &e->params);
      r.known("options");
      break;
    }
    case ControllerEntry::Kind::kPython: {
      r.text("python", e->python, check_python_target,
             "\"path/to/file.py:Class\" or \"package.module:Class\"");
      if (const YAML::Node o = n["options"]) {
        Json j;
        if (!o.IsMap()) ctx->error(join(path, "options"), o.Mark(), got(o), "a map of options");
        else if (yaml_to_json(ctx, o, join(path, "options"), &j)) e->python_options = j.dump();
      }
      r.known("options");
      break;
    }
  }
  r.finish();
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<ControllerEntry>* out) {
  const std::string expected = "a controller or a list of them (" + std::string(kEntryExpected) +
                               "; registered: " + list_names(controller_names()) + ")";
  std::vector<YAML::Node> items;
  if (n.IsScalar()) {
    items.push_back(n);
  } else if (n.IsSequence()) {
    if (n.size() == 0) return ctx->error(path, n.Mark(), "empty list", "at least one value");
    for (size_t i = 0; i < n.size(); ++i) items.push_back(n[i]);
  } else {
    return ctx->error(path, n.Mark(), got(n), expected);
  }
  std::vector<ControllerEntry> entries;
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string p = n.IsSequence() ? index(path, i) : path;
    ctx->marks[p] = items[i].Mark();
    ControllerEntry e;
    read_entry(ctx, items[i], p, i, &e);
    if (!e.name.empty()) {
      for (const ControllerEntry& other : entries)
        if (other.name == e.name) {
          ctx->error_at(items[i].IsMap() ? join(p, "name") : p,
                        "duplicate controller name '" + e.name + "'",
                        "each name once (a variant of a law: {name, law, options})");
          break;
        }
    }
    entries.push_back(e);
  }
  *out = entries;
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<DepthMode>* out) {
  // `true` is a YAML bool, but yaml-cpp keeps the scalar's text, so the depth mode "true" reads
  // as itself whether quoted or not.
  read_list(ctx, n, path, out, "a depth mode or a list of them (" +
            one_of(names_of(depth_modes())) + ")",
            [&](const YAML::Node& e, const std::string& p, DepthMode* v) {
              return read_choice(ctx, e, p, v, depth_modes_accepted(), "depth mode",
                                 names_of(depth_modes()));
            });
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<int>* out) {
  read_list(ctx, n, path, out, "an integer >= 0 or a list of them",
            [&](const YAML::Node& e, const std::string& p, int* v) {
              return read_number(ctx, e, p, v, ge(0));
            });
}

const char* kGainsExpected =
    "auto, or a map of 'auto' and controller names to 6 gains [Tx, Ty, Tz, wx, wy, wz]";

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, GainsSpec* out) {
  if (n.IsScalar()) {
    if (n.Scalar() == "auto" && !is_quoted(n)) {
      out->automatic = true;
      return;
    }
    return ctx->error(path, n.Mark(), got(n), kGainsExpected);
  }
  if (!n.IsMap()) return ctx->error(path, n.Mark(), got(n), kGainsExpected);
  std::vector<std::string> keys = {"auto"};
  for (const std::string& c : controller_names()) keys.push_back(c);
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first, value = it->second;
    const std::string k = key.IsScalar() ? key.Scalar() : "?";
    const std::string p = join(path, k);
    ctx->marks[p] = value.IsNull() ? key.Mark() : value.Mark();
    if (!seen.insert(k).second) {
      ctx->error(p, key.Mark(), "duplicate key '" + k + "'", "each key once");
      continue;
    }
    if (k == "auto") {
      bool on;
      if (value.IsMap()) {
        out->automatic = true;
        AutoGainsView view{out};
        read_map(ctx, value, p, &view);
      } else if (decode(value, &on)) {
        out->automatic = on;
      } else {
        ctx->error(p, value.IsNull() ? key.Mark() : value.Mark(), got(value),
                   "true, false or {iterations, translation_m, rotation_deg}");
      }
      continue;
    }
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) ctx->gains_entry_keys[k] = key.Mark();
    const std::string expected = "6 gains >= 0 [Tx, Ty, Tz, wx, wy, wz], or one gain for all";
    std::array<double, 6> g;
    if (value.IsScalar()) {
      double v;
      if (!read_number(ctx, value, p, &v, ge(0))) continue;
      g.fill(v);
    } else if (value.IsSequence() && value.size() == 6) {
      bool ok = true;
      for (size_t i = 0; i < 6; ++i) {
        ctx->marks[index(p, i)] = value[i].Mark();
        ok = read_number(ctx, value[i], index(p, i), &g[i], ge(0)) && ok;
      }
      if (!ok) continue;
    } else if (value.IsSequence()) {
      ctx->error(p, value.Mark(), "wrong length: got " + std::to_string(value.size()) + " values",
                 expected);
      continue;
    } else {
      ctx->error(p, value.IsNull() ? key.Mark() : value.Mark(), got(value), expected);
      continue;
    }
    out->explicit_gains[k] = g;
  }
}

void set_plant_kind(PlantSpec* p, const std::string& kind) {
  if (kind == "puma560") p->kind = Puma560PlantSpec{};
  else p->kind = KinematicPlantSpec{};
}

// The kind is read first: it decides which keys the map may have. A key only the other kind
// has is reported as such (Context::kind_only), from the other kind's own visitor.
void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, PlantSpec* out) {
  std::string kind = "kinematic";
  if (n.IsScalar()) {
    // `plant: kinematic` is short for `plant: {kind: kinematic}`.
    if (read_choice(ctx, n, path, &kind, plant_kinds(), "plant")) set_plant_kind(out, kind);
    return;
  }
  if (n.IsMap())
    for (auto it = n.begin(); it != n.end(); ++it) {
      std::string word;
      if (it->first.IsScalar() && it->first.Scalar() == "kind" && decode(it->second, &word))
        for (const auto& [name, value] : plant_kinds())
          if (name == word) kind = value;
    }
  set_plant_kind(out, kind);
  for (const auto& [name, value] : plant_kinds()) {
    if (value == kind) continue;
    PlantSpec other;
    set_plant_kind(&other, value);
    note_other_kind_keys(ctx, path, *out, other, {"kind", join(path, "kind"), name});
  }
  read_map(ctx, n, path, out);
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<EpisodeSelector>* out) {
  if (!n.IsSequence())
    return ctx->error(path, n.Mark(), got(n),
                      "a list of {controller, magnitude, depth, sigma_px, trial}");
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    ctx->marks[index(path, i)] = e.Mark();
    EpisodeSelector sel;
    sel.trial = {0};
    read_map(ctx, e, index(path, i), &sel);
    out->push_back(sel);
  }
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<RigidSpec>* out) {
  const char* expected = "a list of {translation_m, theta_u_deg}";
  if (!n.IsSequence()) return ctx->error(path, n.Mark(), got(n), expected);
  if (n.size() == 0) return ctx->error(path, n.Mark(), "empty list", "at least one pose");
  if (n.size() > static_cast<size_t>(kMaxPoses))
    return ctx->error(path, n.Mark(), std::to_string(n.size()) + " poses",
                      "at most " + std::to_string(kMaxPoses));
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    ctx->marks[index(path, i)] = e.Mark();
    RigidSpec r;
    read_map(ctx, e, index(path, i), &r);
    out->push_back(r);
  }
}

Json write_custom(const std::vector<RigidSpec>& v) {
  Json j = Json::array();
  for (const RigidSpec& r : v) {
    Writer w;
    visit(w, const_cast<RigidSpec&>(r));
    j.push_back(std::move(w.j));
  }
  return j;
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<std::array<double, 3>>* out) {
  if (!n.IsSequence()) return ctx->error(path, n.Mark(), got(n), kTargetPointsExpected);
  if (n.size() < static_cast<size_t>(kMinTargetPoints) ||
      n.size() > static_cast<size_t>(kMaxTargetPoints))
    return ctx->error(path, n.Mark(), std::to_string(n.size()) + " points", kTargetPointsExpected);
  std::vector<std::array<double, 3>> points;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string p = index(path, i);
    ctx->marks[p] = e.Mark();
    if (!e.IsSequence() || e.size() != 3) {
      ctx->error(p, e.Mark(), e.IsSequence() ? "wrong length: got " + std::to_string(e.size()) +
                 " values" : got(e), "a point [x, y, z] of 3 numbers (m)");
      continue;
    }
    std::array<double, 3> x{};
    for (size_t k = 0; k < 3; ++k) {
      ctx->marks[index(p, k)] = e[k].Mark();
      read_number(ctx, e[k], index(p, k), &x[k], in(-kMaxTargetLengthM, kMaxTargetLengthM));
    }
    points.push_back(x);
  }
  *out = points;
}

Json write_custom(const std::vector<std::array<double, 3>>& v) {
  Json j = Json::array();
  for (const auto& x : v) j.push_back({x[0], x[1], x[2]});
  return j;
}

Json write_custom(const ControllerNames& v) { return *v.v; }
Json write_custom(const std::vector<ControllerEntry>& v) {
  Json j = Json::array();
  for (const ControllerEntry& e : v) {
    if (e.is_plain()) {
      j.push_back(e.name);
      continue;
    }
    Json m = Json::object();
    m["name"] = e.name;
    switch (e.kind) {
      case ControllerEntry::Kind::kLaw: {
        m["law"] = e.law;
        if (e.own_options.empty()) break;
        Writer w;
        visit(w, const_cast<ControllerSpec&>(e.options));
        Json own = Json::object();
        for (auto it = w.j.begin(); it != w.j.end(); ++it)
          if (std::find(e.own_options.begin(), e.own_options.end(), it.key()) != e.own_options.end())
            own[it.key()] = it.value();
        m["options"] = std::move(own);
        break;
      }
      case ControllerEntry::Kind::kPlugin:
        m["plugin"] = e.plugin;
        if (!e.params.empty()) m["options"] = e.params;
        break;
      case ControllerEntry::Kind::kPython:
        m["python"] = e.python;
        if (e.python_options != "{}") m["options"] = Json::parse(e.python_options);
        break;
    }
    j.push_back(std::move(m));
  }
  return j;
}
Json write_custom(const std::vector<DepthMode>& v) {
  Json j = Json::array();
  for (DepthMode m : v) j.push_back(depth_word(m));
  return j;
}
Json write_custom(const std::vector<int>& v) { return v; }
Json write_custom(const GainsSpec& g) {
  Json j = Json::object();
  if (g.automatic) {
    Writer w;
    AutoGainsView view{const_cast<GainsSpec*>(&g)};
    visit(w, view);
    j["auto"] = std::move(w.j);
  } else {
    j["auto"] = false;
  }
  for (const auto& [name, v] : g.explicit_gains) j[name] = v;
  return j;
}
Json write_custom(const PlantSpec& p) {
  Writer w;
  visit(w, const_cast<PlantSpec&>(p));
  return w.j;
}
Json write_custom(const std::vector<EpisodeSelector>& v) {
  Json j = Json::array();
  for (const EpisodeSelector& s : v) {
    Writer w;
    visit(w, const_cast<EpisodeSelector&>(s));
    j.push_back(std::move(w.j));
  }
  return j;
}

// --- expect:

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, ValueFilter* out) {
  const char* expected = "a number, a list of numbers, or an inclusive range {from, to}";
  if (n.IsMap()) {
    double from = 0, to = 0;
    const size_t before = ctx->errors.size();
    Reader r(ctx, n, path);
    r.number("from", from, any(), true);
    r.number("to", to, any(), true);
    r.finish();
    if (ctx->errors.size() != before) return;
    if (from > to)
      return ctx->error_at(join(path, "to"), "the range is empty (from " + format_number(from) +
                           " > to " + format_number(to) + ")", "from <= to");
    out->is_range = true;
    out->from = from;
    out->to = to;
    return;
  }
  if (!n.IsScalar() && !n.IsSequence()) return ctx->error(path, n.Mark(), got(n), expected);
  read_list(ctx, n, path, &out->values, expected,
            [&](const YAML::Node& e, const std::string& p, double* v) {
              return read_number(ctx, e, p, v, any());
            });
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, TaskNameList* out) {
  Names<std::string> names;
  for (const auto& k : task_kinds()) names.emplace_back(k.first, k.first);
  read_list(ctx, n, path, out->v, "a task kind or a list of them",
            [&](const YAML::Node& e, const std::string& p, std::string* v) {
              return read_choice(ctx, e, p, v, names, "task");
            });
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path, OutcomeList* out) {
  Names<std::string> names = words({"success", "failure"});
  for (int i = 0; i < kNumOutcomes; ++i) {
    const std::string w = outcome_name(static_cast<Outcome>(i));
    names.emplace_back(w, w);
  }
  read_list(ctx, n, path, out->v, "an outcome or a list of them",
            [&](const YAML::Node& e, const std::string& p, std::string* v) {
              return read_choice(ctx, e, p, v, names, "outcome");
            });
}

// An expectation's one condition (outcome:, success_rate: or metric:) sets its kind; none, or
// a second, is an error. `before`: the errors before the item was read (no "no condition" on
// an item already in error). The conditions found, in that order.
std::vector<std::string> read_condition(Context* ctx, const std::string& p, size_t before,
                                        Expectation* e) {
  using K = Expectation::Kind;
  std::vector<std::string> conditions;
  for (const char* c : {"outcome", "success_rate", "metric"})
    if (ctx->present(join(p, c))) conditions.push_back(c);
  if (conditions.empty() && ctx->errors.size() == before) {
    ctx->error_at(p, "the expectation has no condition", "one of outcome:, success_rate: or metric:");
  } else if (conditions.size() > 1) {
    ctx->error_at(join(p, conditions[1]),
                  "a second condition ('" + conditions[0] + "' is already given)",
                  "one condition per expectation");
  } else if (!conditions.empty()) {
    e->kind = conditions[0] == "outcome"        ? K::kOutcome
              : conditions[0] == "success_rate" ? K::kSuccessRate
                                                : K::kMetric;
  }
  return conditions;
}

// The bounds of the expectation's condition: min/max/mean only on a metric, either min:/max:
// or mean:, at least one bound, min <= max.
void check_bounds(Context* ctx, const std::string& p, const std::string& condition,
                  size_t before, Expectation* e) {
  using K = Expectation::Kind;
  const bool has_min = ctx->present(join(p, "min")), has_max = ctx->present(join(p, "max"));
  const bool has_mean = ctx->present(join(p, "mean"));
  if (e->kind != K::kMetric) {
    for (const char* k : {"min", "max", "mean"})
      if (ctx->present(join(p, k)))
        ctx->error_at(join(p, k), std::string("'") + k + "' is only used with metric:",
                      condition == "success_rate" ? "success_rate: {min, max}" : "outcome: [words]");
  } else if (has_mean && (has_min || has_max)) {
    ctx->error_at(join(p, has_min ? "min" : "max"),
                  "bounds on every value and on the mean in one expectation",
                  "either min:/max: or mean: {min, max}");
  } else if (!has_mean && !has_min && !has_max) {
    ctx->error_at(join(p, "metric"), "the metric has no bound", "min:, max:, or mean: {min, max}");
  }
  e->mean = has_mean;
  const std::string bounds = e->kind == K::kSuccessRate ? join(p, "success_rate")
                             : has_mean                 ? join(p, "mean")
                                                        : p;
  if (e->kind != K::kOutcome && ctx->present(bounds) && !e->min && !e->max &&
      (e->kind == K::kSuccessRate || has_mean) && ctx->errors.size() == before)
    ctx->error_at(bounds, "no bound given", "{min: X}, {max: Y} or both");
  if (e->min && e->max && *e->min > *e->max)
    ctx->error_at(join(bounds, "max"),
                  "max " + format_number(*e->max) + " is below min " + format_number(*e->min),
                  "min <= max");
}

// A known difference has a reason, and only a known difference has one.
void check_status(Context* ctx, const std::string& p, const Expectation& e) {
  if (e.status == "known_difference" && e.reason.empty())
    ctx->error_at(ctx->present(join(p, "status")) ? join(p, "status") : p,
                  "a known difference needs a reason", "reason: why vsbench differs");
  if (e.status != "known_difference" && ctx->present(join(p, "reason")))
    ctx->error_at(join(p, "reason"), "reason is only used with status: known_difference",
                  "status: known_difference");
}

void read_custom(Context* ctx, const YAML::Node& n, const std::string& path,
                 std::vector<Expectation>* out) {
  if (!n.IsSequence())
    return ctx->error(path, n.Mark(), got(n), "a list of {id, where, <condition>}");
  std::set<std::string> ids;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node item = n[i];
    const std::string p = index(path, i);
    ctx->marks[p] = item.Mark();
    Expectation e;
    const size_t before = ctx->errors.size();
    read_map(ctx, item, p, &e);
    if (!item.IsMap()) continue;
    const std::vector<std::string> conditions = read_condition(ctx, p, before, &e);
    if (conditions.size() == 1) check_bounds(ctx, p, conditions[0], before, &e);
    check_status(ctx, p, e);
    if (!e.id.empty() && !ids.insert(e.id).second)
      ctx->error_at(join(p, "id"), "duplicate id '" + e.id + "'", "a unique id");
    // Where the selection was written, for the evaluator's "empty selection" error.
    const std::string where = ctx->present(join(p, "where")) ? join(p, "where") : p;
    SpecError pos;
    ctx->locate(where, ctx->marks[where], &pos);
    e.source_file = pos.file;
    e.source_line = pos.line;
    e.source_column = pos.column;
    out->push_back(e);
  }
}

Json write_custom(const ValueFilter& v) {
  if (v.is_range) return Json{{"from", v.from}, {"to", v.to}};
  return v.values;
}
Json write_custom(const TaskNameList& v) { return *v.v; }
Json write_custom(const OutcomeList& v) { return *v.v; }
Json write_custom(const std::vector<Expectation>& v) {
  Json j = Json::array();
  for (const Expectation& e : v) {
    Writer w;
    visit(w, const_cast<Expectation&>(e));
    j.push_back(std::move(w.j));
  }
  return j;
}

// ------------------------------------------------------------------------------------------
// After reading: the entries' own options, then the checks across fields (spec/checks.h).

// Each law entry's own options, read over the spec-wide ones: keys the entry leaves out keep
// the spec-wide value.
void resolve_entry_options(Context* ctx, ServoStudySpec* s) {
  for (size_t i = 0; i < s->controllers.size(); ++i) {
    ControllerEntry& e = s->controllers[i];
    if (e.kind != ControllerEntry::Kind::kLaw) continue;
    e.options = s->options;
    const auto it = ctx->entry_options.find(i);
    if (it == ctx->entry_options.end()) continue;
    const std::string p = join(ctx->present(index("controllers", i)) ? index("controllers", i)
                                                                     : "controllers", "options");
    read_map(ctx, it->second, p, &e.options);
    if (!it->second.IsMap()) continue;
    const std::vector<std::string> keys = controller_option_keys(e.law);
    for (auto kv = it->second.begin(); kv != it->second.end(); ++kv) {
      const std::string k = kv->first.IsScalar() ? kv->first.Scalar() : "";
      if (k.empty() || !ctx->present(join(p, k))) continue;
      e.own_options.push_back(k);
      if (!e.law.empty() && is_registered_law(e.law) &&
          std::find(keys.begin(), keys.end(), k) == keys.end())
        ctx->error(join(p, k), kv->first.Mark(), "law " + e.law + " has no option '" + k + "'",
                   keys.empty() ? "no options" : one_of(keys));
    }
  }
}

void validate(Context* ctx, Spec* s) {
  if (s->is_servo()) resolve_entry_options(ctx, &s->servo());
  detail::check_spec(ctx, s);
}

// ------------------------------------------------------------------------------------------
// Emitting the resolved spec as YAML.

// Whether a string must be quoted to read back as a string (not a number, bool or null).
bool needs_quotes(const std::string& s) {
  if (s.empty()) return true;
  try {
    const YAML::Node n = YAML::Load(s);
    if (!n.IsScalar() || n.Scalar() != s) return true;
    double d;
    bool b;
    if (decode(n, &d) || decode(n, &b)) return true;
    static const std::set<std::string> nulls = {"~", "null", "Null", "NULL"};
    return nulls.count(s) != 0;
  } catch (const std::exception&) {
    return true;
  }
}

bool all_scalars(const Json& j) {
  for (const Json& e : j)
    if (e.is_structured()) return false;
  return true;
}

void emit(YAML::Emitter& out, const Json& j) {
  switch (j.type()) {
    case Json::value_t::object:
      out << YAML::BeginMap;
      for (auto it = j.begin(); it != j.end(); ++it) {
        out << YAML::Key << it.key() << YAML::Value;
        emit(out, it.value());
      }
      out << YAML::EndMap;
      break;
    case Json::value_t::array:
      if (all_scalars(j)) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const Json& e : j) emit(out, e);
      out << YAML::EndSeq;
      break;
    case Json::value_t::string: {
      const std::string s = j.get<std::string>();
      if (needs_quotes(s)) out << YAML::DoubleQuoted;
      out << s;
      break;
    }
    case Json::value_t::boolean: out << (j.get<bool>() ? "true" : "false"); break;
    case Json::value_t::number_integer: out << j.get<std::int64_t>(); break;
    case Json::value_t::number_unsigned: out << j.get<std::uint64_t>(); break;
    case Json::value_t::number_float: out << format_number(j.get<double>()); break;
    default: out << YAML::Null; break;
  }
}

Json write_spec(const Spec& spec) {
  Writer w;
  visit(w, const_cast<Spec&>(spec));  // the writer only reads
  return std::move(w.j);
}

// The study is read first, as the plant's kind is: a key only another study has (nested ones
// too, options.homography in a homography study) is an error saying so.
void note_other_study_keys(Context* ctx, const YAML::Node& root) {
  Spec own;
  for (auto it = root.begin(); it != root.end(); ++it) {
    std::string word;
    if (it->first.IsScalar() && it->first.Scalar() == "study" && decode(it->second, &word))
      set_study_kind(&own, word);
  }
  for (const auto& [name, value] : study_kinds()) {
    if (value == own.study_kind()) continue;
    Spec other;
    set_study_kind(&other, value);
    note_other_kind_keys(ctx, "", own, other, {"study", "study", name});
  }
}

void sort_errors(std::vector<SpecError>* errors) {
  std::stable_sort(errors->begin(), errors->end(), [](const SpecError& a, const SpecError& b) {
    const bool sa = a.file == "--set", sb = b.file == "--set";
    if (sa != sb) return sb;
    if (a.line != b.line) return a.line < b.line;
    return a.column < b.column;
  });
}

// The first kMaxErrors errors, then one saying how many more there were (`unreported`: those
// only counted, Context::unreported_errors).
void limit_errors(std::vector<SpecError>* errors, const std::string& filename,
                  std::size_t unreported) {
  if (errors->size() + unreported <= kMaxErrors) return;
  const std::size_t more = errors->size() + unreported - kMaxErrors;
  errors->resize(std::min(errors->size(), kMaxErrors));
  SpecError e;
  e.file = filename;
  e.message = "... and " + std::to_string(more) + " more errors";
  errors->push_back(std::move(e));
}

// 1-based line and column of byte `at` of `text`.
YAML::Mark mark_at(const std::string& text, std::size_t at) {
  YAML::Mark m;
  m.pos = static_cast<int>(at);
  m.line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t bol = text.rfind('\n', at == 0 ? 0 : at - 1);
  m.column = static_cast<int>(at - (bol == std::string::npos || at == 0 ? 0 : bol + 1));
  return m;
}

// What is refused before YAML sees the text: too large, or not text (a NUL byte).
bool check_input(Context* ctx, const std::string& text) {
  if (text.size() > kMaxSpecBytes) {
    ctx->error("", YAML::Mark::null_mark(),
               "the spec is larger than " + std::to_string(kMaxSpecBytes >> 20) + " MiB",
               "a spec of at most " + std::to_string(kMaxSpecBytes) + " bytes");
    return false;
  }
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    ctx->error("", mark_at(text, nul), "a NUL byte (not a text file?)", "a YAML text file");
    return false;
  }
  // Flow nesting ([ and { outside quotes and comments) deeper than kMaxNesting: refused with its
  // position before the parser recurses into it. Block nesting is checked after loading.
  int depth = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') comment = false;
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])))) comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) {
        ctx->error("", mark_at(text, i), "nesting deeper than " + std::to_string(kMaxNesting) + " levels",
                   "at most " + std::to_string(kMaxNesting) + " levels of lists and maps");
        return false;
      }
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return true;
}

// Counts the documents the YAML reader finds, and where the second one's first node is.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}
  int documents = 0;
  YAML::Mark second;

 private:
  void node(const YAML::Mark& mark) {
    if (documents == 2 && !second_has_node) second = mark, second_has_node = true;
  }
  bool second_has_node = false;
};

// The spec is one YAML document: a second one would be silently ignored. The documents are
// counted with at most two reads, not YAML::LoadAll: on some malformed inputs (a line that
// starts with ',') yaml-cpp's reader returns empty documents without consuming any input, and
// LoadAll collects them until memory runs out (tests/fuzz/regressions/leading_comma.yaml).
// The count and the load each read the whole text, most of what a large spec costs to validate:
// they run side by side (a 4 MiB spec in half the time), the count deciding as if it ran first.
bool load_one_document(Context* ctx, const std::string& text, YAML::Node* root) {
  std::future<std::optional<YAML::Mark>> second =
      std::async(std::launch::async | std::launch::deferred, [&text]() {
        std::istringstream in(text);
        YAML::Parser parser(in);
        DocumentCounter counter;
        const bool two = parser.HandleNextDocument(counter) && parser.HandleNextDocument(counter);
        return two ? std::optional<YAML::Mark>(counter.second) : std::nullopt;
      });
  YAML::Node loaded;
  std::optional<YAML::ParserException> load_error;
  try {
    loaded = YAML::Load(text);
  } catch (const YAML::ParserException& ex) {
    load_error = ex;
  }
  try {
    if (const std::optional<YAML::Mark> at = second.get()) {
      ctx->error("", *at, "a second YAML document, or text the YAML reader cannot place",
                 "one document (no '---' after the spec)");
      return false;
    }
    if (load_error) throw *load_error;
    *root = loaded;
    return true;
  } catch (const YAML::ParserException& ex) {
    ctx->error("", ex.mark, "YAML syntax error: " + ex.msg);
    return false;
  }
}

// The tags of YAML's core schema, which the reader honours (`!!str 42` is a string), and none:
// any other (`!foo`, `!!binary`) would be read as if it were not there.
bool standard_tag(const std::string& tag) {
  if (tag.empty() || tag == "?" || tag == "!") return true;  // untagged: made by --set, plain, quoted
  static const char* const kCore[] = {"str", "int", "float", "bool", "null", "seq", "map"};
  const std::string prefix = "tag:yaml.org,2002:";
  if (tag.compare(0, prefix.size(), prefix) != 0) return false;
  for (const char* t : kCore)
    if (tag.compare(prefix.size(), std::string::npos, t) == 0) return true;
  return false;
}

// The nodes the spec expands to, each alias counted every time it is used (so that a few
// anchors cannot make the reader visit millions of nodes), their nesting, and their tags.
bool check_expansion(Context* ctx, const YAML::Node& root) {
  std::size_t nodes = 0;
  bool ok = true;
  struct Walk {
    Context* ctx;
    std::size_t* nodes;
    bool& ok;
    bool operator()(const YAML::Node& n, int depth, const std::string& path) const {
      if (++*nodes > kMaxNodes) {
        ctx->error("", n.Mark(), "the spec expands to more than " + std::to_string(kMaxNodes) +
                                     " YAML nodes (aliases count each time they are used)",
                   "at most " + std::to_string(kMaxNodes) + " nodes");
        return false;
      }
      if (depth > kMaxNesting) {
        ctx->error("", n.Mark(), "nesting deeper than " + std::to_string(kMaxNesting) + " levels",
                   "at most " + std::to_string(kMaxNesting) + " levels of lists and maps");
        return false;
      }
      if (!standard_tag(n.Tag())) {  // reported, and the walk goes on: every such tag is one
        ctx->error(path, n.Mark(), "the tag '" + n.Tag() + "' is not one of YAML's core schema",
                   "no tag, or one of !!str, !!int, !!float, !!bool, !!null, !!seq, !!map");
        ok = false;
      }
      if (n.IsSequence()) {
        size_t i = 0;
        for (const YAML::Node& e : n)
          if (!(*this)(e, depth + 1, index(path, i++))) return false;
      } else if (n.IsMap()) {
        for (auto it = n.begin(); it != n.end(); ++it) {
          const std::string at =
              join(path, it->first.IsScalar() ? it->first.Scalar() : std::string("?"));
          if (!(*this)(it->first, depth + 1, at) || !(*this)(it->second, depth + 1, at)) return false;
        }
      }
      return true;
    }
  };
  return Walk{ctx, &nodes, ok}(root, 0, "") && ok;
}

}  // namespace

ParseResult parse_spec_string(const std::string& yaml_text, const std::string& filename,
                              const std::vector<std::string>& overrides) {
  ParseResult result;
  Context ctx;
  ctx.file = filename;
  try {
    YAML::Node root;
    if (!check_input(&ctx, yaml_text) || !load_one_document(&ctx, yaml_text, &root)) {
      result.errors = ctx.errors;
      return result;
    }
    // The limits on nodes, nesting and tags hold for the spec with its overrides: a --set value
    // is YAML too, with anchors and aliases of its own.
    for (const std::string& o : overrides) apply_override(&ctx, &root, o);
    if (!check_expansion(&ctx, root)) {
      sort_errors(&ctx.errors);
      limit_errors(&ctx.errors, filename, ctx.unreported_errors);
      result.errors = ctx.errors;
      return result;
    }
    ctx.marks[""] = root.Mark();
    Spec spec;
    if (!root.IsMap()) {
      ctx.error("", root.Mark(), root.IsNull() ? "the spec is empty" : "the spec is not a map",
                "a map of keys, starting with name: and controllers:");
    } else {
      note_other_study_keys(&ctx, root);
      Reader r(&ctx, root, "");
      visit(r, spec);
      r.finish();
      validate(&ctx, &spec);
    }
    sort_errors(&ctx.errors);
    limit_errors(&ctx.errors, filename, ctx.unreported_errors);
    result.errors = ctx.errors;
    if (result.errors.empty()) result.spec = spec;
  } catch (const std::exception& ex) {
    // yaml-cpp may throw on malformed input we did not foresee; never let it escape.
    SpecError e;
    e.file = filename;
    e.message = std::string("internal error reading the spec: ") + ex.what();
    result.errors = ctx.errors;
    result.errors.push_back(e);
    result.spec.reset();
  }
  return result;
}

ParseResult parse_spec_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ParseResult r;
    SpecError e;
    e.file = path;
    e.message = "cannot read the file";
    e.expected = "a readable YAML file";
    r.errors.push_back(e);
    return r;
  }
  // At most one byte more than a spec may have (/dev/zero is not read for ever), read in
  // chunks: a buffer of the largest size, zeroed for every file, cost more than parsing it.
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= kMaxSpecBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSpecBytes + 1) text.resize(kMaxSpecBytes + 1);
  return parse_spec_string(text, path, overrides);
}

nlohmann::json to_json(const Spec& spec) {
  // nlohmann::json sorts keys; the ordered form keeps the visitor's order for YAML.
  return nlohmann::json::parse(write_spec(spec).dump());
}

std::string to_yaml_string(const Spec& spec) {
  YAML::Emitter out;
  emit(out, write_spec(spec));
  return std::string(out.c_str()) + "\n";
}

YAML::Node to_yaml(const Spec& spec) { return YAML::Load(to_yaml_string(spec)); }

Target target_of(const TargetSpec& t) {
  Target target;
  target.half_size_m = t.half_size_m;
  target.depth_m = t.depth_m;
  switch (t.shape) {
    case TargetShape::kPaperSquare: break;
    case TargetShape::kGrid:
      target.points_target_m = Target::square_grid(t.square.half_size_m, t.square.n_per_side);
      break;
    case TargetShape::kCircle:
      target.points_target_m = Target::circle(t.circle.radius_m, t.circle.n);
      break;
    case TargetShape::kPoints:
      target.points_target_m.resize(3, static_cast<Eigen::Index>(t.points.size()));
      for (size_t i = 0; i < t.points.size(); ++i)
        target.points_target_m.col(static_cast<Eigen::Index>(i))
            << t.points[i][0], t.points[i][1], t.points[i][2];
      break;
  }
  return target;
}

RandomPoses random_poses_of(const Spec& spec) { return detail::draw_spec_poses(spec); }

Intrinsics intrinsics_of(const CameraSpec& c) {
  Intrinsics K;
  K.focal_px = c.focal_px();
  K.u0_px = c.principal_point_px[0];
  K.v0_px = c.principal_point_px[1];
  K.width_px = c.image_size_px[0];
  K.height_px = c.image_size_px[1];
  return K;
}

Lens lens_of(const CameraSpec& c) {
  const DistortionSpec& d = c.distortion;
  return Lens(intrinsics_of(c), Distortion{d.k1, d.k2, d.p1, d.p2, d.k3}, c.undistort);
}

}  // namespace vs::spec
