// The options of the built-in control laws: one struct per law (or per group of laws sharing
// a piece, such as the homography of hvs, 2.5d and kd), each with the values it accepts and
// its own IsValid (Ceres' habit). The spec validator and the controller factory both ask
// IsValid, so an option no law can run is a spec error before anything runs, never a silent
// fallback or a factory that returns nothing.
//
// The YAML keys are the member names (docs/SPEC.md, `options:`).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vs {

// What is wrong with one option, for the spec's file:line:column error.
struct OptionProblem {
  std::string key;       // the option's YAML key, e.g. "angle_points"
  std::string message;   // e.g. "the two points are the same"
  std::string expected;  // e.g. "two different points in 0..3"
};

// IBVS (section 2.3): where the interaction matrix is evaluated.
struct IbvsOptions {
  // "current": L(s, Z^), the paper's law (eq. 7); "desired": L(s*, Z*) (ViSP's DESIRED);
  // "mean": 0.5 (L(s, Z^) + L(s*, Z*)).
  std::string interaction = "current";

  static const std::vector<std::string>& interactions();
  static const std::vector<std::string>& keys();
  std::optional<OptionProblem> problem() const;
  bool IsValid(std::string* why) const;
};

// The homography of the laws built on one (hvs, 2.5d, kd; section 2.2) and the choice among
// the decomposition's solutions.
struct HomographyOptions {
  // "linear" (normalized DLT), "refined" / "refined_transfer" (+ Ceres), "opencv"
  std::string homography = "linear";
  // First iteration: "goal_axis" (the normal closest to the goal optical axis) or
  // "goal_normal" (closest to the known goal normal n*). Later iterations: the previous normal.
  std::string first_normal = "goal_axis";
  // How the 4-point homography and its decomposition are solved (homography/estimate.h):
  // "reference" (the DLT and the 3x3 SVD) or "closed_form" (the 4-point projective map and a
  // closed-form eigen-solve of H^T H; same solutions to round-off, faster, other last digits).
  std::string homography_solver = "reference";

  static const std::vector<std::string>& homographies();
  static const std::vector<std::string>& first_normals();
  static const std::vector<std::string>& homography_solvers();
  static const std::vector<std::string>& keys();
  std::optional<OptionProblem> problem() const;
  bool IsValid(std::string* why) const;
};

// 2.5D (Malis, eqs. 8-11): the image point whose coordinates and log-depth ratio are servoed.
struct TwoHalfDOptions {
  int reference_point = 0;  // a point of the target, 0..N-1
  // The constant depth modes (goal, initial): what the constant replaces in eq. (11). "point"
  // (the paper's reading, docs/SIMULATION.md): the product d^* rho, the depth of the reference
  // point, becomes that point's constant depth estimate; "distance": d^* becomes the mode's
  // plane distance and rho is still measured (then `goal` equals `true`).
  std::string constant_depth = "point";

  static const std::vector<std::string>& constant_depths();
  static const std::vector<std::string>& keys();
  std::optional<OptionProblem> problem() const;
  bool IsValid(std::string* why) const;
};

// KD (Deguchi, eqs. 12-13): the depths of J_v in eq. (13).
struct KdOptions {
  // "estimate" (the paper's reading: J_v is the translational part of eq. 6): the depth mode's
  // estimate of each point; "homography": d^ rho_i / (n^T m*_i) from the homography, with
  // which d^ cancels in J_v v and the rotation no longer depends on the depth mode.
  std::string jv_depth = "estimate";

  static const std::vector<std::string>& jv_depths();
  static const std::vector<std::string>& keys();
  std::optional<OptionProblem> problem() const;
  bool IsValid(std::string* why) const;
};

// PC&SH (Corke & Hutchinson): the segment whose image angle gives wz (eq. 16).
struct PcshOptions {
  // Two different points of the target, in 0..N-1; 0 -> 1: the top edge of the paper's square.
  std::array<int, 2> angle_points = {0, 1};

  static const std::vector<std::string>& keys();
  std::optional<OptionProblem> problem() const;
  bool IsValid(std::string* why) const;
};

// Every built-in law's options together: what the spec's `options:` holds (each law reads its
// own part).
struct LawOptions : IbvsOptions, HomographyOptions, TwoHalfDOptions, KdOptions, PcshOptions {};

}  // namespace vs
