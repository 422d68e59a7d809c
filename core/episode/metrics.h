// The metrics of an episode (section 3.2, plus the noise-free final error and the wall time).
// Each metric is declared once, as a row of episode/metrics.csv: its name, type, unit, how it is
// accumulated over the iterations and how it is summarised. The build turns the table into
// episode/metric_table.inc (one VS_METRIC(cxx_type, name, unit, accumulate, summary) line per
// row), from which EpisodeResult's fields, the results tables, the journal, the expectation
// evaluator and the LCM episode_t message are written; vsplot reads the CSV itself. What each
// metric samples at an iteration is metric_sample() in metrics.cpp. Adding one:
// docs/EXTENDING.md, "Adding a metric".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "camera/features.h"
#include "geometry/pose.h"

namespace vs {

// One enumerator per metric, named as its column, in table order.
enum class Metric {
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) name,
#include "episode/metric_table.inc"
#undef VS_METRIC
};

constexpr int kNumMetrics = 0
#define VS_METRIC(...) +1
#include "episode/metric_table.inc"
#undef VS_METRIC
    ;

enum class MetricType { kInt, kInt64, kReal };
enum class Accumulate {
  kCommands,   // the number of commands issued before halting (set by the loop)
  kWallClock,  // wall time of the episode, microseconds (set by the loop)
  kFinal,      // the sample at the last iteration whose numbers were finite
  kMax,        // the largest sample over the iterations (0 when none)
  kSum,        // the sum of the samples over the iterations
};
enum class Summary {
  kMeanStd,  // mean_<name> and std_<name> in summary.csv; expectations may test it
  kNone,     // episodes.csv, the journal and LCM only
};

// The words of metrics.csv, as the generated table spells them.
namespace metric_words {
constexpr Accumulate commands = Accumulate::kCommands, wall_clock = Accumulate::kWallClock,
                     final = Accumulate::kFinal, max = Accumulate::kMax, sum = Accumulate::kSum;
constexpr Summary mean_std = Summary::kMeanStd, none = Summary::kNone;
}  // namespace metric_words

struct MetricInfo {
  Metric id;
  const char* name;  // column name
  const char* unit;  // px, m, deg, us or "" (a count)
  MetricType type;
  Accumulate accumulate;
  Summary summary;
};

// Every metric, in table (episodes.csv column) order.
const std::array<MetricInfo, kNumMetrics>& metric_table();
inline const MetricInfo& metric_info(Metric m) { return metric_table()[static_cast<int>(m)]; }
// The metric called `name`, or null.
const MetricInfo* find_metric(std::string_view name);

// What one iteration offers the metrics: the true camera pose and, once the camera has imaged
// the target, the measured and exact features of its points (Cols of camera/features.h: the
// paper's 4, or N; every metric over the points is over all N).
template <int Cols>
struct MetricSampleOf {
  Pose T_goal_cam;                  // true camera pose in the goal frame
  bool imaged = false;              // measured_px and true_px are this iteration's image
  bool features_found = false;      // the sensor found every feature (measured_px are detections)
  FeaturesOf<Cols> measured_px;
  FeaturesOf<Cols> true_px;
  FeaturesOf<Cols> goal_px;
  Eigen::Vector2d principal_point_px = Eigen::Vector2d::Zero();

  MetricSampleOf() : MetricSampleOf(Cols == Eigen::Dynamic ? 0 : Cols) {}
  explicit MetricSampleOf(int num_points)
      : measured_px(FeaturesOf<Cols>::Zero(2, num_points)),
        true_px(FeaturesOf<Cols>::Zero(2, num_points)),
        goal_px(FeaturesOf<Cols>::Zero(2, num_points)) {}
};
using MetricSample = MetricSampleOf<kNumPoints>;

// The value metric `m` samples at this iteration (`previous`: the last sample accumulated, null
// at the first), or nothing when this iteration has none (no image yet, a lost feature). Only
// for the kFinal, kMax and kSum metrics.
template <int Cols>
std::optional<double> metric_sample(Metric m, const MetricSampleOf<Cols>& now,
                                    const MetricSampleOf<Cols>* previous);

struct EpisodeResult;  // episode/episode.h: outcome and one field per metric

// Metric `m` of `r` as a double (the int types convert exactly), and back.
double metric_value(const EpisodeResult& r, Metric m);
void set_metric_value(EpisodeResult* r, Metric m, double v);

// Folds one iteration into the kFinal, kMax and kSum metrics of `r`.
template <int Cols>
void accumulate_metrics(const MetricSampleOf<Cols>& now, const MetricSampleOf<Cols>* previous,
                        EpisodeResult* r);

}  // namespace vs
