// The controller interface: measured features and depth estimates in, camera twist out.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "control/depth_estimate.h"
#include "control/law_options.h"
#include "geometry/twist.h"

namespace vs {

// What the goal image tells the controller, fixed for an episode. A target has N points
// (4..kMaxTargetPoints; the paper's square 4): one column of px, one entry of z_m per point, in
// the target's point order, and Observation has the same N.
struct Goal {
  // The paper's four points until set otherwise.
  FeaturesN px = Features::Zero();                          // goal features s*, pixels
  DepthsN z_m = Depths::Zero();                             // goal depth Z* of each point
  Eigen::Vector3d normal_goal = Eigen::Vector3d::UnitZ();   // plane normal n* (goal frame)
  double distance_m = 1.4;                                  // d*: goal camera to the plane
};

// What the controller is given at one iteration. The depth estimates of each mode are in
// control/depth_estimate.h.
struct Observation {
  FeaturesN px = Features::Zero();  // measured features s (pixels, noisy), the goal's N points
  DepthsN z_hat_m = Depths::Zero(); // depth estimate of each point, metres (the Z of eq. 6)
  double d_hat_m;   // estimate d^ of the goal camera's distance d* to the plane, metres
  int iteration;    // 0 at the initial pose
  DepthMode depth = DepthMode::kTrue;  // the mode z_hat_m and d_hat_m come from
};

enum class CommandStatus {
  kOk,
  kNumerical,  // degenerate input (singular system, collinear points, NaN): ends the episode
};

// Diagonal 6x6 gain matrix Gamma, ordered (Tx, Ty, Tz, wx, wy, wz) as in the paper.
using Gains = Eigen::Matrix<double, 6, 1>;

// What a controller is built from: the gains and intrinsics every law gets, each built-in
// law's own options (control/law_options.h; a law reads its own and ignores the others), and
// for a law from outside the core (a plugin) the entry's own `options:` as numbers.
struct ControllerOptions : LawOptions {
  Gains gains = Gains::Constant(0.1);  // Gamma diagonal, (Tx, Ty, Tz, wx, wy, wz)
  Intrinsics intrinsics;  // the intrinsics the controller believes (may differ from the truth)
  std::map<std::string, double> params;  // a plugin's options, by key
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once at the start of each episode (clears state such as the previous normal).
  virtual void reset(const Goal& goal) { (void)goal; }
  // The twist for this iteration, or kNumerical when the input admits none.
  virtual CommandStatus command(const Observation& obs, const Goal& goal, Twist* out) = 0;
};

using ControllerFactory = std::unique_ptr<Controller> (*)(const ControllerOptions&);
// Builds one entry's controller from options: a registered law's factory, or a plugin's. On
// failure nullptr, and *why (if given) says why.
using ControllerMaker =
    std::function<std::unique_ptr<Controller>(const ControllerOptions&, std::string* why)>;

// The registry (control/registry.cpp): one line per built-in law, naming its factory function,
// which the law's own file defines, and the options it reads.
//
// A new controller for `law`, or nullptr when `law` is not registered or `o` fails the law's
// IsValid; *why (if given) then says which. A validated spec never gets nullptr.
std::unique_ptr<Controller> make_controller(const std::string& law, const ControllerOptions& o,
                                            std::string* why = nullptr);
std::vector<std::string> controller_names();  // the registered laws, in the paper's order
bool is_registered_law(const std::string& law);
// The `options:` keys `law` reads (empty for an unregistered name).
std::vector<std::string> controller_option_keys(const std::string& law);
// The first of `law`'s options that it cannot run, or nothing.
std::optional<OptionProblem> controller_options_problem(const std::string& law,
                                                        const ControllerOptions& o);

}  // namespace vs
