#include "homography/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "camera/features.h"
#include "geometry/angles.h"
#include "camera/pixel_noise.h"

namespace vs {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 form: accurate for small and large angles alike.
  return deg_from_rad(std::atan2(a.cross(b).norm(), a.dot(b)));
}

// Angle of R_a R_b^T from the chordal distance |R_a - R_b|_F = 2 sqrt(2) sin(theta/2): unlike
// acos((trace - 1)/2) it resolves angles down to round-off.
double rotation_error_deg(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  const double s = std::min(1.0, (Ra - Rb).norm() / (2.0 * std::sqrt(2.0)));
  return deg_from_rad(2.0 * std::asin(s));
}


// The study on a target of Cols points (Cols == Eigen::Dynamic: any N up to MaxCols): the
// paper's four points keep their fixed-size types, so its rows are those of a 4-point study.
template <int Cols, int MaxCols>
void run_on_target(const HomographyStudyConfig& cfg, std::vector<HomographyStudyRow>* out) {
  using P3 = Eigen::Matrix<double, 3, Cols, 0, 3, MaxCols>;
  using P2 = Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>;
  std::vector<HomographyStudyRow>& rows = *out;
  const Intrinsics& K = cfg.intrinsics;
  const P3 P_goal = cfg.target.all_points_goal();
  const int N = static_cast<int>(P_goal.cols());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d n_true = cfg.target.normal_goal();
  const double d_true = cfg.target.distance_goal_m();
  const Eigen::Vector3d n_first =
      cfg.first_normal == FirstNormal::kGoalNormal ? n_true : Eigen::Vector3d::UnitZ();

  P2 goal_px(2, N);
  for (int i = 0; i < N; ++i) goal_px.col(i) = K.project(P_goal.col(i));
  P2 goal_xy(2, N);
  for (int i = 0; i < N; ++i) goal_xy.col(i) = K.normalize(goal_px.col(i));

  for (size_t p = 0; p < cfg.poses.size(); ++p) {
    const Pose& T = cfg.poses[p].T_goal_cam;
    const Eigen::Matrix3d R_true = T.R.transpose();       // R_cur_goal (decompose.h)
    const Eigen::Vector3d t_true = T.t / d_true;          // camera centre / d*
    const P3 P_cam = points_in_camera(P_goal, T);
    P2 true_px(2, N);
    for (int i = 0; i < N; ++i) true_px.col(i) = K.project(P_cam.col(i));
    P2 true_xy(2, N);
    for (int i = 0; i < N; ++i) true_xy.col(i) = K.normalize(true_px.col(i));

    for (size_t s = 0; s < cfg.sigmas_px.size(); ++s) {
      for (int trial = 0; trial < cfg.trials; ++trial) {
        if (cfg.stop && cfg.stop->load()) return;
        const std::uint64_t seed = splitmix64(
            splitmix64(splitmix64(splitmix64(cfg.seed) ^ p) ^ s) ^ static_cast<std::uint64_t>(trial));
        PixelNoise noise(cfg.sigmas_px[s], seed);
        P2 meas_px = true_px;
        noise.apply(meas_px);
        P2 meas_xy(2, N);
        for (int i = 0; i < N; ++i) meas_xy.col(i) = K.normalize(meas_px.col(i));

        for (HomographyMethod method : cfg.methods) {
          HomographyStudyRow row;
          row.method = method;
          row.task = cfg.poses[p].task;
          row.magnitude = cfg.poses[p].magnitude;
          row.sigma_px = cfg.sigmas_px[s];
          row.trial = trial;

          const auto t0 = std::chrono::steady_clock::now();
          Eigen::Matrix3d H;
          HomographyDecomposition dec;
          int k = -1;
          const bool ok = estimate_homography(goal_xy, meas_xy, method, &H) == HomographyStatus::kOk &&
                          decompose_homography(H, n_first, &dec) &&
                          (k = select_solution(dec, goal_xy, meas_xy, n_first)) >= 0;
          const auto t1 = std::chrono::steady_clock::now();
          row.time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();

          if (!ok) {
            row.failed = true;
            row.rotation_error_deg = row.translation_direction_error_deg = row.translation_error =
                row.normal_error_deg = row.transfer_error_px = row.true_transfer_error_px = nan;
          } else {
            const PlanarMotion& m = dec.solutions[k];
            row.rotation_error_deg = rotation_error_deg(m.R, R_true);
            row.translation_direction_error_deg =
                t_true.norm() > 0 ? angle_deg(m.t_over_d, t_true) : nan;
            row.translation_error = (m.t_over_d - t_true).norm();
            // With t = 0 the homography carries no information on the plane (eq. 2): the
            // normal error is reported only where the true translation is not zero.
            row.normal_error_deg = t_true.norm() > 0 ? angle_deg(m.n, n_true) : nan;
            row.transfer_error_px = K.focal_px * symmetric_transfer_error(H, goal_xy, meas_xy);
            row.true_transfer_error_px = K.focal_px * symmetric_transfer_error(H, goal_xy, true_xy);
          }
          rows.push_back(std::move(row));
        }
      }
    }
  }
}

}  // namespace

std::vector<HomographyStudyRow> run_homography_study(const HomographyStudyConfig& cfg) {
  std::vector<HomographyStudyRow> rows;
  rows.reserve(cfg.poses.size() * cfg.sigmas_px.size() * static_cast<size_t>(cfg.trials) *
               cfg.methods.size());
  if (cfg.target.size() == kNumPoints)
    run_on_target<kNumPoints, kNumPoints>(cfg, &rows);
  else
    run_on_target<Eigen::Dynamic, kMaxTargetPoints>(cfg, &rows);
  return rows;
}

}  // namespace vs
