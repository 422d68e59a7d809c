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
//
// Each DOF's search is independent of the others and deterministic (a registered law is a
// function of its inputs), so the DOFs of several laws are tuned side by side on threads
// (tune_gains on a list of laws) and give, on any thread count, the gains each law gets alone.
#pragma once

#include <array>
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/controller.h"
#include "episode/episode.h"
#include "episode/outcome.h"
#include "spec/spec.h"

namespace vs {

// Passes on only DOF j of the wrapped controller's twist: "motion in the remaining degrees of
// freedom was held at zero" (3.4). Zeroing the other gains is not enough for the partitioned
// laws, whose coupling terms (e.g. 2.5D's translation compensating the rotation's image motion,
// eq. 11) move other DOFs whatever their gains.
class SingleDof final : public Controller {
 public:
  SingleDof(std::unique_ptr<Controller> inner, int dof) : inner_(std::move(inner)), dof_(dof) {}
  void reset(const Goal& g) override { inner_->reset(g); }
  CommandStatus command(const Observation& obs, const Goal& g, Twist* out) override {
    const CommandStatus st = inner_->command(obs, g, out);
    Twist::Vector6d x = out->stacked();
    for (int k = 0; k < 6; ++k)
      if (k != dof_) x(k) = 0;
    *out = Twist::from(x);
    return st;
  }

 private:
  std::unique_ptr<Controller> inner_;
  int dof_;
};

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

// How a DOF's gain was found: the smallest gain that converges within the target (`tuned`),
// the gain whose iteration count came closest to it when none converges that fast (`closest`),
// or none at all (`untunable`: no gain tried converged within 20 x the target; gain 0).
enum class GainFound { kTuned, kClosest, kUntunable };
const char* gain_found_name(GainFound f);  // "tuned", "closest", "untunable"

// What an untunable DOF's search saw, for the message that stops the run: the gains of the
// scan to 20 x the target, how their episodes ended, and the least error any reached.
struct TuningTrace {
  int gains_tried = 0;
  double gain_min = 0, gain_max = 0;
  int limit_iterations = 0;                 // each episode of the scan ran up to this many
  double initial_error_px = 0;              // mean point error at the single-DOF start
  double least_error_px = 0, least_error_gain = 0;  // the smallest final mean error, its gain
  std::array<int, kNumOutcomes> outcomes{};  // episodes of the scan per outcome
};

struct TunedDof {
  double gain = 0;
  int iterations = -1;  // iterations to converge at that gain, -1 if it never converged
  GainFound found = GainFound::kUntunable;
  TuningTrace trace;    // filled in for an untunable DOF
};

// Tunes all six DOFs of the controller `make` builds (base options: intrinsics, homography,
// ...). Returns per-DOF results; a DOF that converges within `iterations` for no gain gets the
// gain tried whose iteration count came closest to it, and one that converges for none gain 0
// (GainFound::kUntunable, with what its search saw).
std::array<TunedDof, 6> tune_gains(const ControllerMaker& make, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning);
// The same for a registered law.
std::array<TunedDof, 6> tune_gains(const std::string& law, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning);

// One law to tune: how to build it and its base options.
struct GainTuningJob {
  ControllerMaker make;
  ControllerOptions base;
};
// Tunes every job's six DOFs, the (job, DOF) searches shared out over `threads` threads (the
// caller's among them); result k is what tune_gains(jobs[k].make, jobs[k].base, ...) returns,
// whatever the thread count. The makers are called from several threads at once (as the
// sweep's workers call them). Throws the first exception a law threw, after every thread has
// stopped.
std::vector<std::array<TunedDof, 6>> tune_gains(const std::vector<GainTuningJob>& jobs,
                                                const EpisodeSetup& setup,
                                                const GainTuning& tuning, int threads);

// The DOF names of the gain vector's order [Tx, Ty, Tz, wx, wy, wz] (docs/SPEC.md, `gains`).
extern const char* const kGainDofNames[6];

// What the tuning of controller entry `entry` means for a run whose task displaces the DOFs
// `displaced` (spec::dofs_the_task_displaces): an untunable DOF the task displaces is an error
// (the camera would not move in it, and a stall would count as 'steady', a success: the rule
// for a written gain of 0), one it does not displace a warning (it keeps gain 0).
// Thrown (by the command line) when check_tuned_gains finds errors: a spec error, exit 2.
struct GainTuningError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct TuningCheck {
  std::vector<std::string> errors, warnings;  // one line each, without "vsrun: "
};
TuningCheck check_tuned_gains(const std::string& entry, const std::array<TunedDof, 6>& tuned,
                              const std::array<bool, 6>& displaced, const GainTuning& tuning,
                              double converged_px);

}  // namespace vs
