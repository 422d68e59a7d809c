// Libraries for the plugin loader's tests (tests/plugins/plugin_errors.sh): one per way a
// library can fail to be a usable plugin. Built in the tree with the same headers as vsrun.
#include <stdexcept>

#include "control/plugin.h"

namespace {

// Holds the camera still: a law that is a plugin and nothing else.
class Still final : public vs::Controller {
 public:
  explicit Still(const vs::ControllerOptions& o) {
    if (o.params.count("refuse")) throw std::invalid_argument("refuse: this law refuses it");
  }
  vs::CommandStatus command(const vs::Observation&, const vs::Goal&, vs::Twist* out) override {
    *out = vs::Twist();
    return vs::CommandStatus::kOk;
  }
};

}  // namespace

#if defined(VS_TEST_PLUGIN_WRONG_ABI)
// A plugin built against headers of another ABI version.
extern "C" __attribute__((visibility("default"))) const vsbench_plugin* VSBENCH_PLUGIN_ENTRY(void) {
  static const vsbench_plugin p = {VSBENCH_PLUGIN_ABI_VERSION + 1, vs::plugin_layout(), "still",
                                   nullptr};
  return &p;
}
#elif defined(VS_TEST_PLUGIN_NO_ENTRY)
// A shared library that is not a plugin.
extern "C" __attribute__((visibility("default"))) int not_a_plugin(void) { return 1; }
#else
VSBENCH_PLUGIN("still", Still)
#endif
