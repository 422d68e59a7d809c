// x = A^+ b for the small, tall systems of the control laws. The normal equations with a
// fixed-size LDLT are exact for full column rank and cost a fraction of an SVD; when A^T A is
// badly conditioned (near the IBVS retreat singularity) we fall back to Eigen's complete
// orthogonal decomposition, which gives the minimum-norm least-squares solution, i.e. A^+ b.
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
