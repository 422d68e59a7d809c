// x = A^+ b for the small, tall systems of the control laws. The normal equations with a
// fixed-size LDLT are exact for full column rank and cost a fraction of an SVD; when A^T A is
// badly conditioned (near the IBVS retreat singularity) we fall back to Eigen's complete
// orthogonal decomposition, which gives the minimum-norm least-squares solution, i.e. A^+ b.
// The normal equations square the condition number (PC&SH's J_xy: ~400, so ~1e-11 relative
// instead of ~1e-14), but they keep the symmetry of a start exactly where an orthogonal
// factorization does not: A^T b of an error orthogonal to A's columns by symmetry cancels to
// exactly zero. Measured for each law in docs/CONTROLLERS.md ("Least squares") and
// docs/PERFORMANCE.md; tests/unit/least_squares_test.cpp holds both properties.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

namespace vs {

template <int Rows, int Cols>
Eigen::Matrix<double, Cols, 1> pinv_solve(const Eigen::Matrix<double, Rows, Cols>& A,
                                          const Eigen::Matrix<double, Rows, 1>& b) {
  const Eigen::Matrix<double, Cols, Cols> AtA = A.transpose() * A;
  Eigen::LDLT<Eigen::Matrix<double, Cols, Cols>> ldlt(AtA);
  const auto d = ldlt.vectorD();
  const double dmax = d.cwiseAbs().maxCoeff();
  if (ldlt.info() == Eigen::Success && dmax > 0 && d.minCoeff() > 1e-10 * dmax)
    return ldlt.solve(A.transpose() * b);
  return A.completeOrthogonalDecomposition().solve(b);
}

}  // namespace vs
