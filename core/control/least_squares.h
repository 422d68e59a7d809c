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

#include "camera/features.h"

namespace vs {

// The type T in a position template arguments are not deduced from (std::type_identity_t).
template <class T>
struct NotDeduced { using type = T; };

// Rows is fixed (the paper's 4 points: 8) or Eigen::Dynamic with storage for MaxRows (N
// points at run time); A^T A is then formed coefficient by coefficient (lazyProduct), which
// needs no workspace, so neither case allocates. Rows and Cols are given, never deduced: an
// expression converts to the matrix as to any parameter.
template <int Rows, int Cols,
          int MaxRows = Rows == Eigen::Dynamic ? 2 * kMaxTargetPoints : Rows>
Eigen::Matrix<double, Cols, 1> pinv_solve(
    const typename NotDeduced<Eigen::Matrix<double, Rows, Cols, 0, MaxRows, Cols>>::type& A,
    const typename NotDeduced<Eigen::Matrix<double, Rows, 1, 0, MaxRows, 1>>::type& b) {
  Eigen::Matrix<double, Cols, Cols> AtA;
  if constexpr (Rows == Eigen::Dynamic)
    AtA = A.transpose().lazyProduct(A);
  else
    AtA = A.transpose() * A;
  Eigen::LDLT<Eigen::Matrix<double, Cols, Cols>> ldlt(AtA);
  const auto d = ldlt.vectorD();
  const double dmax = d.cwiseAbs().maxCoeff();
  if (ldlt.info() == Eigen::Success && dmax > 0 && d.minCoeff() > 1e-10 * dmax) {
    if constexpr (Rows == Eigen::Dynamic)
      return ldlt.solve(Eigen::Matrix<double, Cols, 1>(A.transpose().lazyProduct(b)));
    else
      return ldlt.solve(A.transpose() * b);
  }
  return A.completeOrthogonalDecomposition().solve(b);
}

}  // namespace vs
