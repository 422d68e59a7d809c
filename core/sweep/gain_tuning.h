// `gains: auto` (section 3.4): "The gains were selected in order to zero an error for the
// corresponding degree of freedom in approximately 30 iterations, while motion in the remaining
// degrees of freedom was held at zero."
//
// vsbench reads this as: for DOF j, start from a pure displacement in that DOF alone
// (translation_m along an axis, or rotation_deg about it, from the goal), give the controller
// a gain only on DOF j, pass on only component j of its twist (the camera moves in DOF j only,
// even for laws whose coupling terms would move other DOFs, e.g. 2.5D), and pick
// the gain for which the episode meets the success rule (mean error < halt.converged_px)
// after `iterations` iterations: the smallest gain that converges within that many. This is
// done by simulation on the ideal camera with true depth and no noise, per controller.
#pragma once

#include <atomic>
#include <string>

#include "control/controller.h"
#include "episode/episode.h"
#include "spec/spec.h"

namespace vs {

// The tuning's parameters are `gains.auto`'s; their defaults live in GainsSpec (spec/spec.h)
// alone, so `GainTuning{}` tunes as a spec that says only `gains: auto` does.
struct GainTuning {
  explicit GainTuning(const spec::GainsSpec& g = spec::GainsSpec{})
      : iterations(g.auto_iterations),
        translation_m(g.auto_translation_m),
        rotation_deg(g.auto_rotation_deg) {}
  int iterations;
  double translation_m;
  double rotation_deg;
  // When set, tuning stops at once (the gains returned then mean nothing).
  const std::atomic<bool>* cancel = nullptr;
};

struct TunedDof {
  double gain = 0;
  int iterations = -1;  // iterations to converge at that gain, -1 if it never converged
};

// Tunes all six DOFs of the controller `make` builds (base options: intrinsics, homography,
// ...). Returns per-DOF results; a DOF that converges for no gain gets the largest stable
// gain tried.
std::array<TunedDof, 6> tune_gains(const ControllerMaker& make, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning);
// The same for a registered law.
std::array<TunedDof, 6> tune_gains(const std::string& law, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning);

}  // namespace vs
