// Gain tuning (section 3.4, sweep/gain_tuning.h): the search as the tuning defines it, run here
// the plain way (every episode to the limit of 20 x target, one DOF after another on one
// thread), must give exactly the gains and iteration counts tune_gains gives, on any thread
// count and for several laws at once.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "plant/kinematic_plant.h"
#include "sweep/gain_tuning.h"

namespace vs {
namespace {

// Iterations of the whole single-DOF episode (up to 20 x target) at gain g, -1 if it never
// converges.
int uncut_iterations(const std::string& law, int j, double g, const GainTuning& t) {
  ControllerOptions o;
  o.gains.setZero();
  o.gains(j) = g;
  SingleDof ctrl(make_controller(law, o), j);
  EpisodeSetup s;
  s.halt.max_iterations = 20 * t.iterations;
  s.halt.steady_window = 0;
  s.halt.converged_on = HaltRules::ErrorNorm::kMean;
  KinematicPlant plant;
  IdealCamera camera(Intrinsics{}, 0.0);
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  if (j < 3) v(j) = t.translation_m;
  else w(j - 3) = t.rotation_deg * M_PI / 180.0;
  Episode ep;
  ep.T_goal_cam_initial = {w.norm() > 0 ? rotation(w, w.norm()) : Eigen::Matrix3d::Identity(), v};
  ep.depth = DepthMode::kTrue;
  const EpisodeResult r = run_episode(ep, s, ctrl, plant, camera, nullptr);
  return r.outcome == Outcome::kConverged ? r.iterations : -1;
}

// The search: gains 1e-3 * 1.25^k up to 2 until one converges within the target, then 30
// bisection steps (or until the bracket is 1e-6 of its top); with none fast enough, the gain
// of the scan whose iteration count is closest to the target.
TunedDof plain_search(const std::string& law, int j, const GainTuning& t) {
  const int target = t.iterations;
  double lo = 0, hi = 0, best_any = 0;
  int hi_iters = -1, best_any_iters = -1;
  for (double g = 1e-3; g <= 2.0; g *= 1.25) {
    const int it = uncut_iterations(law, j, g, t);
    if (it >= 0 && (best_any_iters < 0 || std::abs(it - target) < std::abs(best_any_iters - target))) {
      best_any = g;
      best_any_iters = it;
    }
    if (it >= 0 && it <= target) {
      hi = g;
      hi_iters = it;
      break;
    }
    lo = g;
  }
  if (hi_iters < 0)
    return {best_any, best_any_iters, best_any_iters < 0 ? GainFound::kUntunable : GainFound::kClosest, {}};
  for (int b = 0; b < 30 && hi - lo > 1e-6 * hi; ++b) {
    const double mid = 0.5 * (lo + hi);
    const int it = uncut_iterations(law, j, mid, t);
    if (it >= 0 && it <= target) {
      hi = mid;
      hi_iters = it;
    } else {
      lo = mid;
    }
  }
  return {hi, hi_iters, GainFound::kTuned, {}};
}

void expect_same(const std::array<TunedDof, 6>& a, const std::array<TunedDof, 6>& b,
                 const std::string& what) {
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(a[j].gain, b[j].gain) << what << " dof " << j;  // bit for bit
    EXPECT_EQ(a[j].iterations, b[j].iterations) << what << " dof " << j;
    EXPECT_EQ(a[j].found, b[j].found) << what << " dof " << j;
  }
}

TEST(GainTuning, EveryLawGetsThePlainSearchsGains) {
  const GainTuning t;
  for (const std::string& law : controller_names()) {
    std::array<TunedDof, 6> plain{};
    for (int j = 0; j < 6; ++j) plain[j] = plain_search(law, j, t);
    expect_same(tune_gains(law, ControllerOptions{}, EpisodeSetup{}, t), plain, law);
  }
}

TEST(GainTuning, ATargetNoGainMeetsKeepsTheGainClosestToIt) {
  // One iteration from 60 deg about the optical axis: IBVS's first step leaves more than 1 px
  // of error at every gain of the scan, so the search falls back on the iteration counts of the
  // whole episodes.
  spec::GainsSpec g;
  g.auto_iterations = 1;
  g.auto_rotation_deg = 60;
  const GainTuning t(g);
  const std::array<TunedDof, 6> tuned = tune_gains("ibvs", ControllerOptions{}, EpisodeSetup{}, t);
  EXPECT_GT(tuned[5].iterations, 1);  // the fallback ran
  for (int j = 0; j < 6; ++j) {
    const TunedDof plain = plain_search("ibvs", j, t);
    EXPECT_EQ(tuned[j].gain, plain.gain) << j;
    EXPECT_EQ(tuned[j].iterations, plain.iterations) << j;
  }
}

TEST(GainTuning, SeveralLawsOnThreadsGetTheirGainsAlone) {
  const GainTuning t;
  std::vector<GainTuningJob> jobs;
  std::vector<std::array<TunedDof, 6>> alone;
  for (const std::string& law : controller_names()) {
    const ControllerMaker make = [law](const ControllerOptions& o, std::string* why) {
      return make_controller(law, o, why);
    };
    ControllerOptions base;
    if (law == "ibvs") base.interaction = "mean";  // the options reach the tuned law
    jobs.push_back({make, base});
    alone.push_back(tune_gains(make, base, EpisodeSetup{}, t));
  }
  for (int threads : {1, 2, 3, 7}) {
    const auto together = tune_gains(jobs, EpisodeSetup{}, t, threads);
    ASSERT_EQ(together.size(), jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k)
      expect_same(together[k], alone[k], controller_names()[k] + " on " + std::to_string(threads) + " threads");
  }
  EXPECT_TRUE(tune_gains(std::vector<GainTuningJob>{}, EpisodeSetup{}, t, 2).empty());
}

TEST(GainTuning, ALawThatThrowsStopsTheTuningWithItsException) {
  const ControllerMaker throws = [](const ControllerOptions&, std::string*) -> std::unique_ptr<Controller> {
    throw std::runtime_error("law failed");
  };
  const ControllerMaker ibvs = [](const ControllerOptions& o, std::string* why) {
    return make_controller("ibvs", o, why);
  };
  const std::vector<GainTuningJob> jobs{{ibvs, {}}, {throws, {}}};
  for (int threads : {1, 2})
    EXPECT_THROW(tune_gains(jobs, EpisodeSetup{}, GainTuning{}, threads), std::runtime_error) << threads;
}

// A law that refuses the options the tuning gives it (here: any gain that is 0, and the tuning
// zeroes five of the six) stops the tuning with its reason, on any thread count, instead of
// getting a gain it never ran with.
TEST(GainTuning, ALawThatRefusesTheTuningsGainsStopsItWithItsReason) {
  const ControllerMaker refuses = [](const ControllerOptions& o, std::string* why)
      -> std::unique_ptr<Controller> {
    if ((o.gains.array() == 0).any()) {
      if (why) *why = "every gain must be nonzero";
      return nullptr;
    }
    return make_controller("ibvs", o, why);
  };
  const ControllerMaker ibvs = [](const ControllerOptions& o, std::string* why) {
    return make_controller("ibvs", o, why);
  };
  for (const std::vector<GainTuningJob>& jobs :
       {std::vector<GainTuningJob>{{refuses, {}}},
        std::vector<GainTuningJob>{{ibvs, {}}, {refuses, {}}}}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(jobs.size()) + " jobs on " + std::to_string(threads) + " threads");
      try {
        tune_gains(jobs, EpisodeSetup{}, GainTuning{}, threads);
        ADD_FAILURE() << "tuned a law that refuses every gain the tuning tries";
      } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("gain tuning: the controller refuses"), std::string::npos) << what;
        EXPECT_NE(what.find("every gain must be nonzero"), std::string::npos) << what;
      }
    }
  }
}

// IBVS that never rotates: the law returns no rotation (as a law of one's own with a bug, or one
// that leaves the rotation to something else, might).
class NoRotation final : public Controller {
 public:
  explicit NoRotation(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
  void reset(const Goal& g) override { inner_->reset(g); }
  CommandStatus command(const Observation& obs, const Goal& g, Twist* out) override {
    const CommandStatus st = inner_->command(obs, g, out);
    out->w.setZero();
    return st;
  }

 private:
  std::unique_ptr<Controller> inner_;
};

TEST(GainTuning, ALawWithoutRotationLeavesItsRotationUntunableAndSaysWhatItSaw) {
  const ControllerMaker no_rotation = [](const ControllerOptions& o, std::string* why)
      -> std::unique_ptr<Controller> {
    auto inner = make_controller("ibvs", o, why);
    return inner ? std::make_unique<NoRotation>(std::move(inner)) : nullptr;
  };
  const GainTuning t;
  const std::array<TunedDof, 6> tuned = tune_gains(no_rotation, ControllerOptions{}, EpisodeSetup{}, t);
  const std::array<TunedDof, 6> ibvs = tune_gains("ibvs", ControllerOptions{}, EpisodeSetup{}, t);
  for (int j = 0; j < 3; ++j) {  // the translation is IBVS's
    EXPECT_EQ(tuned[j].found, GainFound::kTuned) << j;
    EXPECT_EQ(tuned[j].gain, ibvs[j].gain) << j;
  }
  for (int j = 3; j < 6; ++j) {
    SCOPED_TRACE(j);
    EXPECT_EQ(tuned[j].found, GainFound::kUntunable);
    EXPECT_EQ(tuned[j].gain, 0);
    EXPECT_EQ(tuned[j].iterations, -1);
    const TuningTrace& tr = tuned[j].trace;
    // 1e-3 * 1.25^k <= 2: k = 0..34.
    EXPECT_EQ(tr.gains_tried, 35);
    EXPECT_EQ(tr.gain_min, 1e-3);
    EXPECT_EQ(tr.limit_iterations, 20 * t.iterations);
    EXPECT_EQ(tr.outcomes[static_cast<int>(Outcome::kTimeout)], 35);  // the camera never moves
    EXPECT_GT(tr.initial_error_px, 10);
    EXPECT_EQ(tr.least_error_px, tr.initial_error_px);
  }
  // The task displaces wz (task 1): an error naming the entry, the DOF, what was tried and seen,
  // and the way out; the other two rotations, which it does not displace, only warn.
  const TuningCheck c = check_tuned_gains("mine", tuned, {false, false, false, false, false, true}, t, 1.0);
  ASSERT_EQ(c.errors.size(), 1u);
  const std::string& e = c.errors[0];
  for (const char* part : {"cannot tune wz of controller 'mine'", "the task displaces wz",
                           "45 deg about z alone", "35 gains 0.001..", "35 timeout",
                           "the law may return no wz", "explicit gains", "gains: {mine: ["})
    EXPECT_NE(e.find(part), std::string::npos) << part << "\n" << e;
  EXPECT_NE(e.find(std::to_string(tuned[0].gain).substr(0, 4)), std::string::npos) << e;
  ASSERT_EQ(c.warnings.size(), 2u);
  EXPECT_NE(c.warnings[0].find("cannot tune wx"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("keeps gain 0"), std::string::npos) << c.warnings[0];
  // A law every DOF of which tunes: nothing to say.
  const TuningCheck fine = check_tuned_gains("ibvs", ibvs, {true, true, true, true, true, true}, t, 1.0);
  EXPECT_TRUE(fine.errors.empty() && fine.warnings.empty());
  for (const TunedDof& d : ibvs) EXPECT_EQ(d.found, GainFound::kTuned);
}

}  // namespace
}  // namespace vs
