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

namespace {

// Metric M's share of an iteration, chosen at compile time by its accumulation A: M's case of
// the sample's switch, and the result's field written directly (the loop sets kCommands and
// kWallClock itself).
template <Accumulate A, Metric M, int Cols, typename T>
void fold_metric(const MetricSampleOf<Cols>& now, const MetricSampleOf<Cols>* previous, T* field) {
  if constexpr (A == Accumulate::kFinal || A == Accumulate::kMax || A == Accumulate::kSum) {
    const std::optional<double> v = metric_sample(M, now, previous);
    if (!v) return;
    if constexpr (A == Accumulate::kFinal)
      *field = static_cast<T>(*v);
    else if constexpr (A == Accumulate::kMax)
      *field = static_cast<T>(std::max(static_cast<double>(*field), *v));
    else
      *field = static_cast<T>(static_cast<double>(*field) + *v);
  }
}

}  // namespace

// Every metric of the table in table order, each expanded from its VS_METRIC line. Flattened
// (every call inside inlined): metric_sample then sees its metric as a constant, and each of
// its calls folds to that metric's case.
template <int Cols>
[[gnu::flatten]] void accumulate_metrics(const MetricSampleOf<Cols>& now,
                                         const MetricSampleOf<Cols>* previous, EpisodeResult* r) {
  using namespace metric_words;
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) \
  fold_metric<accumulate, Metric::name>(now, previous, &r->name);
#include "episode/metric_table.inc"
#undef VS_METRIC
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
