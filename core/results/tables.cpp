#include "results/tables.h"

#include <charconv>
#include <cmath>

namespace vs {

const std::string& episodes_header() {
  static const std::string header = [] {
    std::string h = "controller,task,magnitude,depth,sigma_px,trial,seed,outcome";
    for (const MetricInfo& m : metric_table()) h += std::string(",") + m.name;
    return h;
  }();
  return header;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (v == 0) return "0";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void write_episodes_csv(std::ostream& os, const std::vector<Episode>& episodes,
                        const std::vector<EpisodeResult>& results,
                        const std::function<bool(std::int64_t)>& include) {
  os << episodes_header() << '\n';
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    if (include && !include(static_cast<std::int64_t>(i))) continue;
    const Episode& e = episodes[i];
    const EpisodeResult& r = results[i];
    os << e.controller << ',' << e.task << ',' << fmt(e.magnitude) << ',' << depth_name(e.depth)
       << ',' << fmt(e.sigma_px) << ',' << e.trial << ',' << e.seed << ','
       << outcome_name(r.outcome);
    for (const MetricInfo& m : metric_table()) os << ',' << format_metric(r, m);
    os << '\n';
  }
}

void write_summary_csv(std::ostream& os, const std::vector<Episode>& episodes,
                       const std::vector<EpisodeResult>& results,
                       const std::function<bool(std::int64_t)>& include) {
  std::vector<Metric> metrics;  // the summarised ones, in table order
  for (const MetricInfo& m : metric_table())
    if (m.summary == Summary::kMeanStd) metrics.push_back(m.id);
  os << "controller,task,magnitude,depth,sigma_px,n,success_rate";
  for (Metric m : metrics) os << ",mean_" << metric_info(m).name << ",std_" << metric_info(m).name;
  for (int o = 0; o < kNumOutcomes; ++o) os << ",n_" << outcome_name(static_cast<Outcome>(o));
  os << '\n';

  // Cells are contiguous runs of the grid order (trials are innermost).
  std::size_t i = 0;
  while (i < episodes.size()) {
    const Episode& first = episodes[i];
    std::size_t j = i;
    std::vector<std::size_t> cell;
    while (j < episodes.size() && episodes[j].controller == first.controller &&
           episodes[j].magnitude == first.magnitude && episodes[j].depth == first.depth &&
           episodes[j].sigma_px == first.sigma_px) {
      if (!include || include(static_cast<std::int64_t>(j))) cell.push_back(j);
      ++j;
    }
    if (!cell.empty()) {
      const double n = static_cast<double>(cell.size());
      int counts[kNumOutcomes] = {};
      int successes = 0;
      for (std::size_t k : cell) {
        ++counts[static_cast<int>(results[k].outcome)];
        successes += is_success(results[k].outcome);
      }
      os << first.controller << ',' << first.task << ',' << fmt(first.magnitude) << ','
         << depth_name(first.depth) << ',' << fmt(first.sigma_px) << ',' << cell.size() << ','
         << fmt(successes / n);
      for (Metric m : metrics) {
        double sum = 0;
        for (std::size_t k : cell) sum += metric_value(results[k], m);
        const double mean = sum / n;
        double ss = 0;
        for (std::size_t k : cell)
          ss += (metric_value(results[k], m) - mean) * (metric_value(results[k], m) - mean);
        const double sd = cell.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
        os << ',' << fmt(mean) << ',' << fmt(sd);
      }
      for (int o = 0; o < kNumOutcomes; ++o) os << ',' << counts[o];
      os << '\n';
    }
    i = j;
  }
}

std::string format_metric(const EpisodeResult& r, const MetricInfo& m) {
  const double v = metric_value(r, m.id);
  if (m.type == MetricType::kReal) return fmt(v);
  return std::to_string(static_cast<std::int64_t>(v));
}

std::string trajectory_filename(const Episode& ep) {
  return ep.controller + "_" + ep.task + "_" + fmt(ep.magnitude) + "_" + depth_name(ep.depth) +
         "_" + fmt(ep.sigma_px) + "_" + std::to_string(ep.trial) + ".csv";
}

void write_trajectory_csv(std::ostream& os, const Trajectory& t) {
  const int nj = t.empty() ? 0 : t.front().num_joints;
  // One u, v and gu, gv pair per point of the target (the paper's square: 4).
  const int np = t.empty() ? kNumPoints : static_cast<int>(t.front().goal_px.cols());
  os << "iteration,mean_error_px";
  for (int i = 0; i < np; ++i) os << ",u" << i << ",v" << i;
  for (int i = 0; i < np; ++i) os << ",gu" << i << ",gv" << i;
  os << ",vx,vy,vz,wx,wy,wz,tx,ty,tz,rx,ry,rz";
  for (int j = 0; j < nj; ++j) os << ",q" << (j + 1);
  os << '\n';
  for (const TrajectoryRow& r : t) {
    os << r.iteration << ',' << fmt(r.mean_error_px);
    for (int i = 0; i < np; ++i)
      os << ',' << fmt(r.measured_px(0, i)) << ',' << fmt(r.measured_px(1, i));
    for (int i = 0; i < np; ++i)
      os << ',' << fmt(r.goal_px(0, i)) << ',' << fmt(r.goal_px(1, i));
    for (int k = 0; k < 3; ++k) os << ',' << fmt(r.twist.v(k));
    for (int k = 0; k < 3; ++k) os << ',' << fmt(r.twist.w(k));
    for (int k = 0; k < 3; ++k) os << ',' << fmt(r.position_m(k));
    for (int k = 0; k < 3; ++k) os << ',' << fmt(r.theta_u_rad(k));
    for (int j = 0; j < nj; ++j) os << ',' << fmt(r.joints_rad(j));
    os << '\n';
  }
}

}  // namespace vs
