// The controller interface: measured features and depth estimates in, camera twist out.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "control/twist.h"

namespace vs {

// What the goal image tells the controller, fixed for an episode.
struct Goal {
  Features px;                                              // goal features s*, pixels
  Depths z_m;                                               // goal depth Z* of each point
  Eigen::Vector3d normal_goal = Eigen::Vector3d::UnitZ();   // plane normal n* (goal frame)
  double distance_m = 1.4;                                  // d*: goal camera to the plane
};

// What the controller is given at one iteration.
struct Observation {
  Features px;      // measured features s (pixels, noisy)
  Depths z_hat_m;   // depth estimate of each point (DepthMode), metres
  double d_hat_m;   // plane-distance estimate d^ (DepthMode), metres
  int iteration;    // 0 at the initial pose
};

enum class CommandStatus {
  kOk,
  kNumerical,  // degenerate input (singular system, collinear points, NaN): ends the episode
};

// Per-controller settings the spec may give. Each controller reads what it needs.
struct ControllerOptions {
  Gains gains = Gains::Constant(0.1);  // Gamma diagonal, (Tx, Ty, Tz, wx, wy, wz)
  Intrinsics intrinsics;  // the intrinsics the controller believes (may differ from the truth)
  // IBVS: where the interaction matrix is evaluated: "current" (L(s, Z^), the paper's law),
  // "desired" (L(s*, Z*), ViSP's DESIRED) or "mean" (0.5 (L(s) + L(s*))).
  std::string interaction = "current";
  // HVS, KD, 2.5D: "linear" (normalized DLT), "refined" (DLT + Ceres), "opencv".
  std::string homography = "linear";
  // Decomposition, first iteration: "goal_axis" (normal closest to the goal optical axis) or
  // "goal_normal" (closest to the known goal normal n*). Later iterations: previous normal.
  std::string first_normal = "goal_axis";
  int reference_point = 0;  // 2.5D: index of the image point used (eqs. 8-11)
  int angle_points[2] = {0, 1};  // PC&SH: the segment whose angle gives wz (eq. 16)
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

// The registry (control/registry.cpp): one line per controller, naming its factory function,
// which the controller's own file defines.
std::unique_ptr<Controller> make_controller(const std::string& name, const ControllerOptions& o);
std::vector<std::string> controller_names();  // in the paper's order

}  // namespace vs
