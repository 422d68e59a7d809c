// The controller registry. A new controller is one file in core/control/ defining its factory,
// plus one line in VS_CONTROLLERS below.
#include "control/controller.h"

namespace vs {

#define VS_CONTROLLERS(X) \
  X("ibvs", make_ibvs) \
  X("hvs", make_hvs) \
  X("2.5d", make_two_half_d) \
  X("kd", make_kd) \
  X("pcsh", make_pcsh)

#define VS_DECLARE(name, fn) std::unique_ptr<Controller> fn(const ControllerOptions&);
VS_CONTROLLERS(VS_DECLARE)
#undef VS_DECLARE

namespace {
struct Entry {
  const char* name;
  ControllerFactory make;
};
#define VS_ENTRY(name, fn) {name, &fn},
const Entry kRegistry[] = {VS_CONTROLLERS(VS_ENTRY)};
#undef VS_ENTRY
}  // namespace

std::unique_ptr<Controller> make_controller(const std::string& name, const ControllerOptions& o) {
  for (const Entry& e : kRegistry)
    if (name == e.name) return e.make(o);
  return nullptr;
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.push_back(e.name);
  return names;
}

}  // namespace vs
