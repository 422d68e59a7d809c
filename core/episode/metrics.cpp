#include "episode/metrics.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "episode/episode.h"
#include "geometry/angles.h"

namespace vs {

namespace {

template <typename T>
constexpr MetricType metric_type_of() {
  if constexpr (std::is_same_v<T, int>) return MetricType::kInt;
  else if constexpr (std::is_same_v<T, std::int64_t>) return MetricType::kInt64;
  else return MetricType::kReal;
}

}  // namespace

const std::array<MetricInfo, kNumMetrics>& metric_table() {
  using namespace metric_words;
  static const std::array<MetricInfo, kNumMetrics> table = {{
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) \
  {Metric::name, #name, unit, metric_type_of<cxx_type>(), accumulate, summary},
#include "episode/metric_table.inc"
#undef VS_METRIC
  }};
  return table;
}

const MetricInfo* find_metric(std::string_view name) {
  for (const MetricInfo& m : metric_table())
    if (name == m.name) return &m;
  return nullptr;
}

// The samples of the kFinal, kMax and kSum metrics ("at each iteration", section 3.2; the
// initial pose counts).
template <int Cols>
std::optional<double> metric_sample(Metric m, const MetricSampleOf<Cols>& now,
                                    const MetricSampleOf<Cols>* previous) {
  switch (m) {
    case Metric::final_error_px:
      if (!now.imaged) return std::nullopt;
      return mean_error_px(now.measured_px, now.goal_px);
    case Metric::final_true_error_px:
      if (!now.imaged) return std::nullopt;
      return mean_error_px(now.true_px, now.goal_px);
    case Metric::max_feature_radius_px:  // distance of a detected point from the principal point
      if (!now.imaged || !now.features_found) return std::nullopt;
      return (now.measured_px.colwise() - now.principal_point_px).colwise().norm().maxCoeff();
    case Metric::max_camera_distance_m:
      return now.T_goal_cam.t.norm();
    case Metric::max_camera_rotation_deg:
      return deg_from_rad(rotation_angle(now.T_goal_cam.R));
    case Metric::camera_path_length_m:  // the step since the previous sample
      if (!previous) return std::nullopt;
      return (now.T_goal_cam.t - previous->T_goal_cam.t).norm();
    case Metric::feature_path_length_px:  // of the exact projections: noise is not motion
      if (!now.imaged || !previous || !previous->imaged) return std::nullopt;
      return (now.true_px - previous->true_px).colwise().norm().sum();
    case Metric::iterations:
    case Metric::wall_us:
      break;  // set by the loop
  }
  return std::nullopt;
}

double metric_value(const EpisodeResult& r, Metric m) {
  switch (m) {
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) \
  case Metric::name: return static_cast<double>(r.name);
#include "episode/metric_table.inc"
#undef VS_METRIC
  }
  return 0;
}

void set_metric_value(EpisodeResult* r, Metric m, double v) {
  switch (m) {
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) \
  case Metric::name: r->name = static_cast<cxx_type>(v); return;
#include "episode/metric_table.inc"
#undef VS_METRIC
  }
}

template <int Cols>
void accumulate_metrics(const MetricSampleOf<Cols>& now, const MetricSampleOf<Cols>* previous,
                        EpisodeResult* r) {
  for (const MetricInfo& info : metric_table()) {
    if (info.accumulate == Accumulate::kCommands || info.accumulate == Accumulate::kWallClock)
      continue;
    const std::optional<double> v = metric_sample(info.id, now, previous);
    if (!v) continue;
    switch (info.accumulate) {
      case Accumulate::kFinal: set_metric_value(r, info.id, *v); break;
      case Accumulate::kMax:
        set_metric_value(r, info.id, std::max(metric_value(*r, info.id), *v));
        break;
      case Accumulate::kSum: set_metric_value(r, info.id, metric_value(*r, info.id) + *v); break;
      case Accumulate::kCommands:
      case Accumulate::kWallClock: break;
    }
  }
}

template std::optional<double> metric_sample(Metric, const MetricSampleOf<kNumPoints>&,
                                             const MetricSampleOf<kNumPoints>*);
template std::optional<double> metric_sample(Metric, const MetricSampleOf<Eigen::Dynamic>&,
                                             const MetricSampleOf<Eigen::Dynamic>*);
template void accumulate_metrics(const MetricSampleOf<kNumPoints>&,
                                 const MetricSampleOf<kNumPoints>*, EpisodeResult*);
template void accumulate_metrics(const MetricSampleOf<Eigen::Dynamic>&,
                                 const MetricSampleOf<Eigen::Dynamic>*, EpisodeResult*);

}  // namespace vs
