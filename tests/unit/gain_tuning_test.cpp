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
  if (hi_iters < 0) return {best_any, best_any_iters};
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
  return {hi, hi_iters};
}

void expect_same(const std::array<TunedDof, 6>& a, const std::array<TunedDof, 6>& b,
                 const std::string& what) {
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(a[j].gain, b[j].gain) << what << " dof " << j;  // bit for bit
    EXPECT_EQ(a[j].iterations, b[j].iterations) << what << " dof " << j;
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

}  // namespace
}  // namespace vs
