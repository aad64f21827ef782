// Hermite weights of the warm starts: exact on polynomials of their degree.
#include "Extrapolation.h"

#include <catch2/catch.hpp>

#include <random>

using namespace strainmorph;

namespace
{
/// A polynomial with coefficients c (c[k] multiplies t^k) and its derivative at t.
double polynomial(const std::vector<double>& c, double t)
{
  double value = 0.0;
  for (size_t k = c.size(); k-- > 0;)
  {
    value = value * t + c[k];
  }
  return value;
}

double derivative(const std::vector<double>& c, double t)
{
  double value = 0.0;
  for (size_t k = c.size(); k-- > 1;)
  {
    value = value * t + static_cast<double>(k) * c[k];
  }
  return value;
}
} // namespace

TEST_CASE("Hermite weights reproduce every polynomial of their degree", "[extrapolation]")
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
  // Node layouts as the warm starts meet them: steps h apart, nearest first, either way in
  // time, with the slope of an end of the path after its value; and plain Lagrange nodes.
  struct Layout
  {
    std::vector<double> times;
    std::vector<bool> isSlope;
  };
  for (const double h : { 1.0 / 30.0, 0.25, -0.1 })
  {
    const std::vector<Layout> layouts = {
      { { 0.0, 0.0 }, { false, true } },
      { { h, 0.0, 0.0 }, { false, false, true } },
      { { 2 * h, h, 0.0, 0.0 }, { false, false, false, true } },
      { { 3 * h, 2 * h, h, 0.0 }, { false, false, false, false } },
      { { 1.0, 1.0, 1.0 - h }, { false, true, false } },
      { { h, h, 0.0, 0.0 }, { false, true, false, true } },
    };
    for (const Layout& layout : layouts)
    {
      const size_t m = layout.times.size();
      for (int trial = 0; trial < 20; ++trial)
      {
        std::vector<double> c(m);
        for (double& value : c)
        {
          value = coefficient(random);
        }
        for (const double t : { layout.times[0] + h, layout.times[0] + 0.5 * h, 0.3, -1.0 })
        {
          const Eigen::VectorXd weights = hermiteWeights(layout.times, layout.isSlope, t);
          REQUIRE(weights.size() == static_cast<Eigen::Index>(m));
          double value = 0.0;
          for (size_t i = 0; i < m; ++i)
          {
            value += weights(static_cast<Eigen::Index>(i)) *
              (layout.isSlope[i] ? derivative(c, layout.times[i]) : polynomial(c, layout.times[i]));
          }
          INFO("h " << h << ", " << m << " data, t " << t);
          CHECK(value == Approx(polynomial(c, t)).margin(1e-9));
        }
      }
    }
  }
  // The line from a value and its slope is Euler's step.
  const Eigen::VectorXd euler = hermiteWeights({ 0.0, 0.0 }, { false, true }, 0.25);
  REQUIRE(euler.size() == 2);
  CHECK(euler(0) == 1.0);
  CHECK(euler(1) == 0.25);
}

TEST_CASE("Hermite weights refuse repeated times that carry no slope", "[extrapolation]")
{
  CHECK(hermiteWeights({ 0.5, 0.5 }, { false, false }, 1.0).size() == 0);
  CHECK(hermiteWeights({ 0.0, 0.0, 0.0 }, { false, true, true }, 1.0).size() == 0);
  CHECK(hermiteWeights({ 0.2, 0.1, 0.2 }, { false, false, false }, 1.0).size() == 0);
  CHECK(hermiteWeights({ 0.2 }, { false }, 1.0) == Eigen::VectorXd::Ones(1));
}
