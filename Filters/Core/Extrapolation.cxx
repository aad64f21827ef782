#include "Extrapolation.h"

namespace strainmorph
{
Eigen::VectorXd hermiteWeights(
  const std::vector<double>& times, const std::vector<bool>& isSlope, double t)
{
  const int m = static_cast<int>(times.size());
  // level.col(i) holds the divided difference f[z_(i-k) .. z_i] of the current level k, as
  // weights over the data; a slope's node starts with its value's.
  Eigen::MatrixXd level = Eigen::MatrixXd::Identity(m, m);
  for (int i = 1; i < m; ++i)
  {
    if (isSlope[i])
    {
      level.col(i) = level.col(i - 1);
    }
  }
  // coefficients.col(k) = f[z_0 .. z_k], the Newton form's coefficients.
  Eigen::MatrixXd coefficients(m, m);
  coefficients.col(0) = level.col(0);
  for (int k = 1; k < m; ++k)
  {
    for (int i = m - 1; i >= k; --i)
    {
      const double span = times[i] - times[i - k];
      if (span != 0.0)
      {
        level.col(i) = (level.col(i) - level.col(i - 1)) / span;
      }
      else if (k == 1 && isSlope[i])
      {
        level.col(i) = Eigen::VectorXd::Unit(m, i);
      }
      else
      {
        return Eigen::VectorXd();
      }
    }
    coefficients.col(k) = level.col(k);
  }
  // Horner's rule on p(t) = f[z_0] + (t - z_0) (f[z_0, z_1] + (t - z_1) (...)).
  Eigen::VectorXd weights = coefficients.col(m - 1);
  for (int k = m - 2; k >= 0; --k)
  {
    weights = coefficients.col(k) + (t - times[k]) * weights;
  }
  return weights;
}
} // namespace strainmorph
