// Cost of one least-squares solve of each control law's fixed-size system, by the normal
// equations the laws use (control/least_squares.h) and by Eigen's orthogonal decompositions,
// side by side in one run:
//   vsbench_micro --benchmark_filter=LeastSquares
// The systems are the laws' own: the stacked interaction matrix (6) of the paper's target seen
// from task 4 (feature rotation 40 deg, 0.5 px noise): IBVS solves L (8x6), PC&SH its xy
// partition J_xy (8x4, twice per command), KD J_w (8x3, twice per command).
#include <benchmark/benchmark.h>

#include <Eigen/QR>

#include "bench_scene.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"

namespace vs {
namespace {

struct Systems {
  StackedInteraction L;
  Eigen::Matrix<double, 2 * kNumPoints, 4> Jxy;
  Eigen::Matrix<double, 2 * kNumPoints, 3> Jw;
  StackedError e;
  Systems() {
    const bench::BenchScene s;
    L = stacked_interaction(s.xy, s.z_m);
    Jxy << L.col(0), L.col(1), L.col(3), L.col(4);
    Jw = L.rightCols<3>();
    e = stacked_error(s.xy, s.goal_xy);
  }
  template <int Cols> const Eigen::Matrix<double, 2 * kNumPoints, Cols>& A() const;
};
template <> const Eigen::Matrix<double, 2 * kNumPoints, 6>& Systems::A<6>() const { return L; }
template <> const Eigen::Matrix<double, 2 * kNumPoints, 4>& Systems::A<4>() const { return Jxy; }
template <> const Eigen::Matrix<double, 2 * kNumPoints, 3>& Systems::A<3>() const { return Jw; }

enum class Method { kNormalEquations, kHouseholderQr, kColPivQr, kCompleteOrthogonal };

template <int Cols, Method M> void BM_LeastSquares(benchmark::State& state) {
  const Systems s;
  Eigen::Matrix<double, 2 * kNumPoints, Cols> A = s.A<Cols>();
  StackedError b = s.e;
  for (auto _ : state) {
    benchmark::DoNotOptimize(A.data());
    benchmark::DoNotOptimize(b.data());
    Eigen::Matrix<double, Cols, 1> x;
    if constexpr (M == Method::kNormalEquations) x = pinv_solve<2 * kNumPoints, Cols>(A, b);
    if constexpr (M == Method::kHouseholderQr) x = A.householderQr().solve(b);
    if constexpr (M == Method::kColPivQr) x = A.colPivHouseholderQr().solve(b);
    if constexpr (M == Method::kCompleteOrthogonal) x = A.completeOrthogonalDecomposition().solve(b);
    benchmark::DoNotOptimize(x);
  }
}

#define VS_LS_BENCH(cols, law)                                                                  \
  BENCHMARK_TEMPLATE(BM_LeastSquares, cols, Method::kNormalEquations)->Name("LeastSquares/" law "/normal_equations_ldlt"); \
  BENCHMARK_TEMPLATE(BM_LeastSquares, cols, Method::kHouseholderQr)->Name("LeastSquares/" law "/householder_qr"); \
  BENCHMARK_TEMPLATE(BM_LeastSquares, cols, Method::kColPivQr)->Name("LeastSquares/" law "/col_piv_householder_qr"); \
  BENCHMARK_TEMPLATE(BM_LeastSquares, cols, Method::kCompleteOrthogonal)->Name("LeastSquares/" law "/complete_orthogonal")

VS_LS_BENCH(6, "ibvs_8x6");
VS_LS_BENCH(4, "pcsh_8x4");
VS_LS_BENCH(3, "kd_8x3");

}  // namespace
}  // namespace vs
