/**
 * @file Extrapolation.h
 * @brief Weights of the polynomial through values and slopes at given times (Hermite).
 */
#ifndef strainmorph_Extrapolation_h
#define strainmorph_Extrapolation_h

#include <Eigen/Core>

#include <vector>

namespace strainmorph
{
/// The weights w of the polynomial p of degree m - 1 through m data, p(t) = sum w_i d_i: datum
/// i is the value p(times[i]), or, where isSlope[i], the slope p'(times[i]), whose time must
/// then repeat the one before it (a value). Newton's divided differences over unit data.
/// times and isSlope have m entries (m >= 1). Empty when two times repeat otherwise.
Eigen::VectorXd hermiteWeights(
  const std::vector<double>& times, const std::vector<bool>& isSlope, double t);
} // namespace strainmorph

#endif
