// `study: homography` specs: linear vs refined vs OpenCV homographies against ground truth
// (core/homography/study.h), written as homography.csv (one row per call) and summary.csv
// (per method, task, magnitude and sigma).
#include "homography_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/grid_value.h"
#include "homography/study.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/sweep.h"

namespace vs::cli {

namespace {

struct Stats {
  std::vector<double> v;
  void add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  double mean() const {
    if (v.empty()) return NAN;
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
  }
  double median() {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

// The study of a spec: the target, camera and noise of the spec, one pose per magnitude.
HomographyStudyConfig study_config(const spec::Spec& s) {
  HomographyStudyConfig cfg;
  cfg.target = target_of(s);
  cfg.intrinsics = spec::intrinsics_of(s.camera);
  cfg.sigmas_px = s.noise.sigma_px.values;
  cfg.trials = s.noise.trials;
  cfg.seed = s.seed;
  cfg.first_normal = s.homography().options.first_normal == "goal_normal" ? FirstNormal::kGoalNormal
                                                             : FirstNormal::kGoalAxis;
  const std::string task = task_name(s.task.kind);
  const Task t = task_of(s);
  for (double m : s.task.magnitudes.values)
    cfg.poses.push_back({task, m, initial_camera_pose(t, m, cfg.target)});
  return cfg;
}

// homography.csv: one row per call.
std::string homography_csv(const std::vector<HomographyStudyRow>& rows) {
  std::ostringstream h;
  h << "method,task,magnitude,sigma_px,trial,failed,rotation_error_deg,"
       "translation_direction_error_deg,translation_error,normal_error_deg,transfer_error_px,"
       "true_transfer_error_px,time_us\n";
  for (const auto& r : rows)
    h << homography_method_name(r.method) << ',' << r.task << ',' << fmt(r.magnitude) << ','
      << fmt(r.sigma_px) << ',' << r.trial << ',' << (r.failed ? 1 : 0) << ','
      << fmt(r.rotation_error_deg) << ',' << fmt(r.translation_direction_error_deg) << ','
      << fmt(r.translation_error) << ',' << fmt(r.normal_error_deg) << ','
      << fmt(r.transfer_error_px) << ',' << fmt(r.true_transfer_error_px) << ','
      << fmt(std::round(r.time_us * 1000) / 1000) << '\n';
  return h.str();
}

// summary.csv: per (method, magnitude, sigma) cell, in the order of the grid.
std::string homography_summary_csv(const HomographyStudyConfig& cfg, const std::string& task,
                                   const std::vector<HomographyStudyRow>& rows) {
  struct Cell {
    int n = 0, failures = 0;
    Stats rot, tdir, terr, normal, transfer, true_transfer, time;
  };
  std::map<std::tuple<int, int, int>, Cell> cells;  // (magnitude index, sigma index, method)
  // A row's cell: the grid values its magnitude and sigma are (geometry/grid_value.h).
  std::vector<double> magnitudes;
  for (const auto& pose : cfg.poses) magnitudes.push_back(pose.magnitude);
  auto index_of = [](const std::vector<double>& grid, double v) {
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (same_grid_value(v, grid[i])) return static_cast<int>(i);
    return -1;
  };
  for (const auto& r : rows) {
    Cell& c = cells[{index_of(magnitudes, r.magnitude), index_of(cfg.sigmas_px, r.sigma_px),
                     static_cast<int>(r.method)}];
    ++c.n;
    c.failures += r.failed;
    if (r.failed) continue;
    c.rot.add(r.rotation_error_deg);
    c.tdir.add(r.translation_direction_error_deg);
    c.terr.add(r.translation_error);
    c.normal.add(r.normal_error_deg);
    c.transfer.add(r.transfer_error_px);
    c.true_transfer.add(r.true_transfer_error_px);
    c.time.add(r.time_us);
  }
  std::ostringstream sum;
  sum << "method,task,magnitude,sigma_px,n,failures,mean_rotation_error_deg,"
         "median_rotation_error_deg,mean_translation_direction_error_deg,mean_translation_error,"
         "mean_normal_error_deg,mean_transfer_error_px,mean_true_transfer_error_px,"
         "median_time_us\n";
  for (auto& [key, c] : cells) {
    const auto [mi, si, method] = key;
    sum << homography_method_name(static_cast<HomographyMethod>(method)) << ',' << task << ','
        << fmt(cfg.poses[mi].magnitude) << ',' << fmt(cfg.sigmas_px[si]) << ',' << c.n << ','
        << c.failures << ',' << fmt(c.rot.mean()) << ',' << fmt(c.rot.median()) << ','
        << fmt(c.tdir.mean()) << ',' << fmt(c.terr.mean()) << ',' << fmt(c.normal.mean()) << ','
        << fmt(c.transfer.mean()) << ',' << fmt(c.true_transfer.mean()) << ','
        << fmt(std::round(c.time.median() * 1000) / 1000) << '\n';
  }
  return sum.str();
}

}  // namespace

int run_homography_study_spec(const spec::Spec& s, const RunArgs& args) {
  HomographyStudyConfig cfg = study_config(s);
  cfg.stop = args.stop;
  ResultsDir dir(args.out_root, s.name, args.force);
  if (!dir.ok()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<HomographyStudyRow> rows = run_homography_study(cfg);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (args.stop && args.stop->load()) {  // staging is removed as `dir` goes: nothing written
    std::cerr << "vsrun: " << s.name << ": interrupted, nothing written\n";
    return 130;
  }

  const std::string resolved = spec::to_yaml_string(s);
  Manifest m;
  m.name = s.name;
  m.version = VS_VERSION;
  m.study = "homography";
  m.spec = spec::to_json(s);
  m.spec_sha256 = spec_hash(resolved, {});
  m.target_points_m = manifest_target_points(spec::target_of(s.target));
  m.calls = static_cast<std::int64_t>(rows.size());
  m.wall_s = wall;
  bool ok = dir.write("homography.csv", homography_csv(rows)) &&
            dir.write("summary.csv", homography_summary_csv(cfg, task_name(s.task.kind), rows)) &&
            dir.write("resolved_spec.yaml", resolved);
  // The poses the study measured at, as the servo study lists them (kinds poses, random_pose).
  if (const std::string poses = initial_poses_csv(s); !poses.empty())
    ok = ok && dir.write("poses.csv", poses);
  m.files = dir.written();
  ok = ok && dir.write("manifest.json", manifest_json(m));
  if (!ok || !dir.commit()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return 1;
  }
  std::cout << s.name << ": homography study, " << rows.size() << " calls in " << wall
            << " s -> " << dir.destination() << "\n";
  return 0;
}

}  // namespace vs::cli
