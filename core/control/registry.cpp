// The controller registry. A new built-in law is one file in core/control/ defining its
// factory, its options struct in control/law_options.h, and one line in VS_CONTROLLERS below
// naming the option structs it reads. A law from outside the core is a plugin (docs/EXTENDING.md).
#include "control/controller.h"

namespace vs {

// name, factory, the option structs the law reads (each with keys() and problem()).
#define VS_CONTROLLERS(X)                                          \
  X("ibvs", make_ibvs, IbvsOptions)                                \
  X("hvs", make_hvs, HomographyOptions)                            \
  X("2.5d", make_two_half_d, HomographyOptions, TwoHalfDOptions)   \
  X("kd", make_kd, HomographyOptions, KdOptions)                   \
  X("pcsh", make_pcsh, PcshOptions)

#define VS_DECLARE(name, fn, ...) std::unique_ptr<Controller> fn(const ControllerOptions&);
VS_CONTROLLERS(VS_DECLARE)
#undef VS_DECLARE

namespace {

template <class... Groups> std::vector<std::string> keys_of() {
  std::vector<std::string> k;
  (k.insert(k.end(), Groups::keys().begin(), Groups::keys().end()), ...);
  return k;
}

template <class... Groups> std::optional<OptionProblem> problem_of(const ControllerOptions& o) {
  std::optional<OptionProblem> p;
  ((p = p ? p : static_cast<const Groups&>(o).problem()), ...);
  return p;
}

struct Entry {
  const char* name;
  ControllerFactory make;
  std::vector<std::string> (*keys)();
  std::optional<OptionProblem> (*problem)(const ControllerOptions&);
};
#define VS_ENTRY(name, fn, ...) {name, &fn, &keys_of<__VA_ARGS__>, &problem_of<__VA_ARGS__>},
const Entry kRegistry[] = {VS_CONTROLLERS(VS_ENTRY)};
#undef VS_ENTRY

const Entry* find(const std::string& law) {
  for (const Entry& e : kRegistry)
    if (law == e.name) return &e;
  return nullptr;
}

}  // namespace

std::unique_ptr<Controller> make_controller(const std::string& law, const ControllerOptions& o,
                                            std::string* why) {
  const Entry* e = find(law);
  if (!e) {
    if (why) *why = "'" + law + "' is not a registered law";
    return nullptr;
  }
  if (const std::optional<OptionProblem> p = e->problem(o)) {
    if (why) *why = law + ": " + p->key + ": " + p->message + " (expected " + p->expected + ")";
    return nullptr;
  }
  std::unique_ptr<Controller> c = e->make(o);
  if (!c && why) *why = law + ": the factory built no controller";
  return c;
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.push_back(e.name);
  return names;
}

bool is_registered_law(const std::string& law) { return find(law) != nullptr; }

std::vector<std::string> controller_option_keys(const std::string& law) {
  const Entry* e = find(law);
  return e ? e->keys() : std::vector<std::string>{};
}

std::optional<OptionProblem> controller_options_problem(const std::string& law,
                                                        const ControllerOptions& o) {
  const Entry* e = find(law);
  return e ? e->problem(o) : std::nullopt;
}

}  // namespace vs
