// The metric table (episode/metrics.csv) and what it drives: the episodes.csv header, the
// expectation names, the value accessors, and the path lengths against first principles.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "episode/metrics.h"
#include "plant/kinematic_plant.h"
#include "results/tables.h"
#include "spec/expectation.h"

namespace vs {
namespace {

TEST(Metrics, TableDrivesTheEpisodesHeaderAndTheExpectationNames) {
  std::string header = "controller,task,magnitude,depth,sigma_px,trial,seed,outcome";
  std::vector<std::string> summarised;
  std::set<std::string> names;
  for (const MetricInfo& m : metric_table()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_EQ(find_metric(m.name), &m);
    header += std::string(",") + m.name;
    if (m.summary == Summary::kMeanStd) summarised.push_back(m.name);
  }
  EXPECT_EQ(episodes_header(), header);
  EXPECT_EQ(spec::expectation_metric_names(), summarised);
  EXPECT_EQ(find_metric("no_such_metric"), nullptr);
  // The columns README promises, in its order, come first.
  EXPECT_EQ(header.rfind("controller,task,magnitude,depth,sigma_px,trial,seed,outcome,iterations,"
                         "final_error_px,max_feature_radius_px,max_camera_distance_m,"
                         "max_camera_rotation_deg,wall_us,final_true_error_px", 0), 0u);
}

TEST(Metrics, ValuesRoundTripThroughTheAccessors) {
  EpisodeResult r;
  for (const MetricInfo& m : metric_table())
    set_metric_value(&r, m.id, m.type == MetricType::kReal ? 0.1 * (1 + static_cast<int>(m.id))
                                                            : 1000.0 + static_cast<int>(m.id));
  EXPECT_EQ(r.iterations, 1000 + static_cast<int>(Metric::iterations));
  EXPECT_EQ(r.final_error_px, 0.1 * (1 + static_cast<int>(Metric::final_error_px)));
  for (const MetricInfo& m : metric_table()) {
    EpisodeResult copy;
    set_metric_value(&copy, m.id, metric_value(r, m.id));
    EXPECT_EQ(metric_value(copy, m.id), metric_value(r, m.id)) << m.name;
  }
}

// Commands the same twist every iteration.
class ConstantTwist final : public Controller {
 public:
  explicit ConstantTwist(Twist t) : t_(t) {}
  CommandStatus command(const Observation&, const Goal&, Twist* out) override {
    *out = t_;
    return CommandStatus::kOk;
  }

 private:
  Twist t_;
};

// Sums the path lengths from what the observers see at each iteration.
class PathSummer final : public EpisodeObserver {
 public:
  void on_iteration(const IterationState& s) override {
    if (have_) {
      camera_m += (s.T_goal_cam.t - t_).norm();
      features_px += (s.true_px - px_).colwise().norm().sum();
    }
    t_ = s.T_goal_cam.t;
    px_ = s.true_px;
    have_ = true;
  }
  double camera_m = 0, features_px = 0;

 private:
  bool have_ = false;
  Eigen::Vector3d t_;
  Features px_;
};

EpisodeResult run(const Twist& twist, const Pose& start, EpisodeObserver* observer,
                  double sigma_px = 0) {
  ConstantTwist c(twist);
  KinematicPlant plant;
  IdealCamera cam(Intrinsics{}, sigma_px);
  Episode ep;
  ep.T_goal_cam_initial = start;
  ep.seed = 11;
  return run_episode(ep, EpisodeSetup{}, c, plant, cam, observer);
}

TEST(Metrics, PathLengthsOfAStraightApproach) {
  // 1 m behind the goal, advancing 0.25 m per iteration: at the goal after 4 commands. The
  // camera travels 1 m; each corner moves radially from 780 * 0.1 sqrt(2) / 2.4 px to
  // 780 * 0.1 sqrt(2) / 1.4 px from the principal point.
  const EpisodeResult r =
      run(Twist{{0, 0, 0.25}, {0, 0, 0}}, Pose{Eigen::Matrix3d::Identity(), {0, 0, -1.0}}, nullptr);
  ASSERT_EQ(r.outcome, Outcome::kConverged);
  ASSERT_EQ(r.iterations, 4);
  EXPECT_NEAR(r.camera_path_length_m, 1.0, 1e-12);
  const double radius = 780 * 0.1 * std::sqrt(2.0);
  EXPECT_NEAR(r.feature_path_length_px, 4 * (radius / 1.4 - radius / 2.4), 1e-9);
}

TEST(Metrics, PathLengthsAgainstTheTrajectory) {
  // A screw motion away from the target that times out: the lengths equal the sums of
  // the steps the observer saw (noise does not enter: the feature path is of the exact image).
  for (double sigma : {0.0, 0.5}) {
    PathSummer seen;
    const EpisodeResult r = run(Twist{{0.01, -0.02, -0.01}, {0.0, 0.0, 0.02}},
                                Pose{rotation(Eigen::Vector3d::UnitZ(), 0.3), {0.1, 0, -0.2}},
                                &seen, sigma);
    ASSERT_EQ(r.outcome, Outcome::kTimeout);
    EXPECT_NEAR(r.camera_path_length_m, seen.camera_m, 1e-12 * seen.camera_m);
    EXPECT_NEAR(r.feature_path_length_px, seen.features_px, 1e-12 * seen.features_px);
  }
}

// A metric accumulated from samples whose metric_sample() case is missing would be 0 in every
// episode: at an iteration offering everything (imaged, every feature found, a previous sample,
// a camera moved and turned, features off their goals and moving), each such metric samples a
// value, and not 0.
TEST(Metrics, EverySampledMetricSamplesAValue) {
  MetricSample previous, now;
  previous.T_goal_cam = Pose{rotation(Eigen::Vector3d::UnitZ(), 0.1), {0.01, 0.02, -0.3}};
  now.T_goal_cam = Pose{rotation(Eigen::Vector3d(1, 2, 3).normalized(), 0.2), {0.02, 0.01, -0.2}};
  for (MetricSample* s : {&previous, &now}) {
    s->imaged = s->features_found = true;
    s->goal_px << -80, 80, 80, -80, -80, -80, 80, 80;
    s->principal_point_px << 1, 2;
  }
  previous.measured_px = previous.true_px = previous.goal_px.array() * 1.5;
  now.true_px = now.goal_px.array() * 1.2;
  now.measured_px = now.true_px.array() + 0.5;
  int sampled = 0;
  for (const MetricInfo& m : metric_table()) {
    if (m.accumulate == Accumulate::kCommands || m.accumulate == Accumulate::kWallClock) continue;
    ++sampled;
    const std::optional<double> v = metric_sample(m.id, now, &previous);
    ASSERT_TRUE(v.has_value()) << m.name << ": no metric_sample() case in episode/metrics.cpp?";
    EXPECT_TRUE(std::isfinite(*v)) << m.name;
    EXPECT_NE(*v, 0.0) << m.name;
  }
  EXPECT_GT(sampled, 0);
}

}  // namespace
}  // namespace vs
