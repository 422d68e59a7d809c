#include "control/law_options.h"

#include <algorithm>

#include "camera/features.h"
#include "homography/estimate.h"

namespace vs {
namespace {

std::string one_of(const std::vector<std::string>& words) {
  std::string s = "one of: ";
  for (size_t i = 0; i < words.size(); ++i) s += (i ? ", " : "") + words[i];
  return s;
}

std::optional<OptionProblem> choice(const char* key, const std::string& value,
                                    const std::vector<std::string>& words) {
  if (std::find(words.begin(), words.end(), value) != words.end()) return std::nullopt;
  return OptionProblem{key, "unknown value '" + value + "'", one_of(words)};
}

bool report(const std::optional<OptionProblem>& p, std::string* why) {
  if (p && why) *why = p->key + ": " + p->message + " (expected " + p->expected + ")";
  return !p;
}

// A point of some target: the options do not know the target, whose size the spec validation
// checks them against (a point the target has).
const std::string kPointRange = "0.." + std::to_string(kMaxTargetPoints - 1);

bool is_point(int i) { return i >= 0 && i < kMaxTargetPoints; }

}  // namespace

const std::vector<std::string>& IbvsOptions::interactions() {
  static const std::vector<std::string> w = {"current", "desired", "mean"};
  return w;
}
const std::vector<std::string>& IbvsOptions::keys() {
  static const std::vector<std::string> k = {"interaction"};
  return k;
}
std::optional<OptionProblem> IbvsOptions::problem() const {
  return choice("interaction", interaction, interactions());
}
bool IbvsOptions::IsValid(std::string* why) const { return report(problem(), why); }

const std::vector<std::string>& HomographyOptions::homographies() {
  static const std::vector<std::string> w = [] {
    std::vector<std::string> names;
    for (HomographyMethod m : homography_methods()) names.push_back(homography_method_name(m));
    return names;
  }();
  return w;
}
const std::vector<std::string>& HomographyOptions::first_normals() {
  static const std::vector<std::string> w = {"goal_axis", "goal_normal"};
  return w;
}
const std::vector<std::string>& HomographyOptions::homography_solvers() {
  static const std::vector<std::string> w = {"reference", "closed_form"};
  return w;
}
const std::vector<std::string>& HomographyOptions::keys() {
  static const std::vector<std::string> k = {"homography", "first_normal", "homography_solver"};
  return k;
}
std::optional<OptionProblem> HomographyOptions::problem() const {
  if (auto p = choice("homography", homography, homographies())) return p;
  if (auto p = choice("homography_solver", homography_solver, homography_solvers())) return p;
  return choice("first_normal", first_normal, first_normals());
}
bool HomographyOptions::IsValid(std::string* why) const { return report(problem(), why); }

const std::vector<std::string>& TwoHalfDOptions::constant_depths() {
  static const std::vector<std::string> w = {"point", "distance"};
  return w;
}
const std::vector<std::string>& TwoHalfDOptions::keys() {
  static const std::vector<std::string> k = {"reference_point", "constant_depth"};
  return k;
}
std::optional<OptionProblem> TwoHalfDOptions::problem() const {
  if (!is_point(reference_point))
    return OptionProblem{"reference_point", std::to_string(reference_point) + " is out of range",
                         "an integer in " + kPointRange};
  return choice("constant_depth", constant_depth, constant_depths());
}
bool TwoHalfDOptions::IsValid(std::string* why) const { return report(problem(), why); }

const std::vector<std::string>& KdOptions::jv_depths() {
  static const std::vector<std::string> w = {"estimate", "homography"};
  return w;
}
const std::vector<std::string>& KdOptions::keys() {
  static const std::vector<std::string> k = {"jv_depth"};
  return k;
}
std::optional<OptionProblem> KdOptions::problem() const {
  return choice("jv_depth", jv_depth, jv_depths());
}
bool KdOptions::IsValid(std::string* why) const { return report(problem(), why); }

const std::vector<std::string>& PcshOptions::keys() {
  static const std::vector<std::string> k = {"angle_points"};
  return k;
}
std::optional<OptionProblem> PcshOptions::problem() const {
  if (!is_point(angle_points[0]) || !is_point(angle_points[1]))
    return OptionProblem{"angle_points", "a point is out of range",
                         "two different points in " + kPointRange};
  if (angle_points[0] == angle_points[1])
    return OptionProblem{"angle_points", "the two points are the same",
                         "two different points in " + kPointRange};
  return std::nullopt;
}
bool PcshOptions::IsValid(std::string* why) const { return report(problem(), why); }

}  // namespace vs
