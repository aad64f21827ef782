/**
 * @file SymmetricEigen.h
 * @brief Eigen-decomposition of small symmetric matrices by cyclic Jacobi rotations.
 *
 * Light to compile and accurate for the 6 x 6 and 8 x 8 element tangents; works for any size.
 */
#ifndef strainmorph_SymmetricEigen_h
#define strainmorph_SymmetricEigen_h

#include <Eigen/Core>

#include <cmath>

namespace strainmorph
{
/// Diagonalizes symmetric A in place (its diagonal ends as the eigenvalues) and returns the
/// orthogonal eigenvectors as the columns of vectors: A_in = vectors diag(A_out) vectors^T.
template <typename Matrix>
void jacobiEigenDecomposition(Matrix& A, Matrix& vectors)
{
  const Eigen::Index n = A.rows();
  vectors.setIdentity(n, n);
  for (int sweep = 0; sweep < 64; ++sweep)
  {
    double off = 0.0;
    for (Eigen::Index p = 0; p < n; ++p)
    {
      for (Eigen::Index q = p + 1; q < n; ++q)
      {
        off += A(p, q) * A(p, q);
      }
    }
    if (off <= 1e-32 * A.squaredNorm())
    {
      return;
    }
    for (Eigen::Index p = 0; p < n; ++p)
    {
      for (Eigen::Index q = p + 1; q < n; ++q)
      {
        if (A(p, q) == 0.0)
        {
          continue;
        }
        const double theta = (A(q, q) - A(p, p)) / (2.0 * A(p, q));
        const double t =
          (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (Eigen::Index k = 0; k < n; ++k)
        {
          const double akp = A(k, p);
          const double akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (Eigen::Index k = 0; k < n; ++k)
        {
          const double apk = A(p, k);
          const double aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
        for (Eigen::Index k = 0; k < n; ++k)
        {
          const double vkp = vectors(k, p);
          const double vkq = vectors(k, q);
          vectors(k, p) = c * vkp - s * vkq;
          vectors(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
}

/// Eigenvalues of symmetric A, unsorted.
template <typename Matrix>
Eigen::VectorXd symmetricEigenvalues(Matrix A)
{
  Matrix vectors(A.rows(), A.cols());
  jacobiEigenDecomposition(A, vectors);
  return A.diagonal();
}
} // namespace strainmorph

#endif
