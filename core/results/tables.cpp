#include "results/tables.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <thread>

namespace vs {

namespace {

// fmt(v) into `buf` (at least 32 chars); returns the end.
char* put_fmt(char* buf, double v) {
  if (!std::isfinite(v)) {
    const char* s = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    const std::size_t n = std::strlen(s);
    std::memcpy(buf, s, n);
    return buf + n;
  }
  if (v == 0) {
    *buf = '0';
    return buf + 1;
  }
  return std::to_chars(buf, buf + 32, v).ptr;
}

// One row of episodes.csv, as write_episodes_csv writes it, appended to `out`.
void append_episode_row(std::string* out, const Episode& e, const EpisodeResult& r) {
  char buf[32];
  const auto number = [&](double v) {
    out->push_back(',');
    out->append(buf, put_fmt(buf, v));
  };
  const auto count = [&](auto n) {
    out->push_back(',');
    out->append(buf, std::to_chars(buf, buf + sizeof buf, n).ptr);
  };
  const auto word = [&](const char* w) {
    out->push_back(',');
    out->append(w);
  };
  out->append(e.controller);
  word(e.task.c_str());
  number(e.magnitude);
  word(depth_name(e.depth));
  number(e.sigma_px);
  count(e.trial);
  count(e.seed);
  word(outcome_name(r.outcome));
  for (const MetricInfo& m : metric_table()) {
    const double v = metric_value(r, m.id);
    if (m.type == MetricType::kReal)
      number(v);
    else
      count(static_cast<std::int64_t>(v));
  }
  out->push_back('\n');
}

bool stopped(const std::atomic<bool>* stop) {
  return stop && stop->load(std::memory_order_relaxed);
}

}  // namespace

const std::string& episodes_header() {
  static const std::string header = [] {
    std::string h = "controller,task,magnitude,depth,sigma_px,trial,seed,outcome";
    for (const MetricInfo& m : metric_table()) h += std::string(",") + m.name;
    return h;
  }();
  return header;
}

std::string fmt(double v) {
  char buf[32];
  return std::string(buf, put_fmt(buf, v));
}

std::string episodes_csv(const std::vector<Episode>& episodes,
                         const std::vector<EpisodeResult>& results,
                         const std::function<bool(std::int64_t)>& include, int threads,
                         const std::atomic<bool>* stop) {
  // Each thread formats one contiguous slice of the grid; the slices are joined in order, so
  // the bytes are those of one thread.
  const std::size_t n = episodes.size();
  const std::size_t parts = static_cast<std::size_t>(std::clamp<std::int64_t>(
      threads, 1, std::max<std::int64_t>(1, static_cast<std::int64_t>(n / 1024))));
  std::vector<std::string> slices(parts);
  const auto format = [&](std::size_t k) {
    const std::size_t begin = n * k / parts, end = n * (k + 1) / parts;
    std::string& out = slices[k];
    out.reserve(160 * (end - begin));
    for (std::size_t i = begin; i < end; ++i) {
      if (i % 4096 == 0 && stopped(stop)) return;
      if (!include || include(static_cast<std::int64_t>(i)))
        append_episode_row(&out, episodes[i], results[i]);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < parts; ++k) pool.emplace_back(format, k);
  format(0);
  for (std::thread& t : pool) t.join();
  std::size_t bytes = episodes_header().size() + 1;
  for (const std::string& s : slices) bytes += s.size();
  std::string csv;
  csv.reserve(bytes);
  csv += episodes_header();
  csv += '\n';
  for (const std::string& s : slices) csv += s;
  return csv;
}

void write_episodes_csv(std::ostream& os, const std::vector<Episode>& episodes,
                        const std::vector<EpisodeResult>& results,
                        const std::function<bool(std::int64_t)>& include) {
  os << episodes_csv(episodes, results, include, 1);
}

void write_summary_csv(std::ostream& os, const std::vector<Episode>& episodes,
                       const std::vector<EpisodeResult>& results,
                       const std::function<bool(std::int64_t)>& include,
                       const std::atomic<bool>* stop) {
  std::vector<Metric> metrics;  // the summarised ones, in table order
  for (const MetricInfo& m : metric_table())
    if (m.summary == Summary::kMeanStd) metrics.push_back(m.id);
  os << "controller,task,magnitude,depth,sigma_px,n,success_rate,zeroed_rate";
  for (Metric m : metrics) os << ",mean_" << metric_info(m).name << ",std_" << metric_info(m).name;
  for (int o = 0; o < kNumOutcomes; ++o) os << ",n_" << outcome_name(static_cast<Outcome>(o));
  os << '\n';

  // Cells are contiguous runs of the grid order (trials are innermost).
  std::size_t i = 0;
  while (i < episodes.size() && !stopped(stop)) {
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
      // Zeroed: the error fell below halt.converged_px. The paper's success also counts a
      // steady stall, which halting tests after convergence, so at or above converged_px.
      const int zeroed = counts[static_cast<int>(Outcome::kConverged)];
      os << first.controller << ',' << first.task << ',' << fmt(first.magnitude) << ','
         << depth_name(first.depth) << ',' << fmt(first.sigma_px) << ',' << cell.size() << ','
         << fmt(successes / n) << ',' << fmt(zeroed / n);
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

std::string trajectory_header(int np, int nj) {
  std::string h = "iteration,mean_error_px";
  for (int i = 0; i < np; ++i) h += ",u" + std::to_string(i) + ",v" + std::to_string(i);
  for (int i = 0; i < np; ++i) h += ",gu" + std::to_string(i) + ",gv" + std::to_string(i);
  h += ",vx,vy,vz,wx,wy,wz,tx,ty,tz,rx,ry,rz";
  for (int j = 0; j < nj; ++j) h += ",q" + std::to_string(j + 1);
  return h + '\n';
}

void append_trajectory_row(std::string* out, const TrajectoryRow& r) {
  char buf[32];
  const auto number = [&](double v) {
    out->push_back(',');
    out->append(buf, put_fmt(buf, v));
  };
  out->append(buf, std::to_chars(buf, buf + sizeof buf, r.iteration).ptr);
  number(r.mean_error_px);
  const int np = static_cast<int>(r.goal_px.cols());
  for (int i = 0; i < np; ++i) {
    number(r.measured_px(0, i));
    number(r.measured_px(1, i));
  }
  for (int i = 0; i < np; ++i) {
    number(r.goal_px(0, i));
    number(r.goal_px(1, i));
  }
  for (int k = 0; k < 3; ++k) number(r.twist.v(k));
  for (int k = 0; k < 3; ++k) number(r.twist.w(k));
  for (int k = 0; k < 3; ++k) number(r.position_m(k));
  for (int k = 0; k < 3; ++k) number(r.theta_u_rad(k));
  for (int j = 0; j < r.num_joints; ++j) number(r.joints_rad(j));
  out->push_back('\n');
}

void write_trajectory_csv(std::ostream& os, const Trajectory& t) {
  // One u, v and gu, gv pair per point of the target (the paper's square: 4).
  os << trajectory_header(t.empty() ? kNumPoints : static_cast<int>(t.front().goal_px.cols()),
                          t.empty() ? 0 : t.front().num_joints);
  std::string row;
  for (const TrajectoryRow& r : t) {
    row.clear();
    append_trajectory_row(&row, r);
    os << row;
  }
}

}  // namespace vs
