#include "TestShapes.h"

#include <cmath>

namespace strainmorph::test
{
namespace
{
constexpr double pi = 3.14159265358979323846;
}

Points circle(int n, double r, const Eigen::Vector2d& c)
{
  Points loop(n, 2);
  for (int k = 0; k < n; ++k)
  {
    loop.row(k) << c(0) + r * std::cos(2 * pi * k / n), c(1) + r * std::sin(2 * pi * k / n);
  }
  return loop;
}

Points randomStar(int n, double inner, double outer, std::mt19937& random)
{
  std::uniform_real_distribution<double> radius(inner, outer);
  Points loop(n, 2);
  for (int k = 0; k < n; ++k)
  {
    const double r = radius(random);
    loop.row(k) << r * std::cos(2 * pi * k / n), r * std::sin(2 * pi * k / n);
  }
  return loop;
}

Points randomComb(int teeth, std::mt19937& random)
{
  std::uniform_real_distribution<double> length(0.5, 2.0);
  std::vector<Eigen::Vector2d> points;
  const double width = 1.0;
  // Along the bottom from left to right, down and up each tooth.
  for (int t = 0; t < teeth; ++t)
  {
    const double x = 2.0 * width * t;
    const double depth = length(random);
    points.emplace_back(x, -depth);
    points.emplace_back(x + width, -depth);
    points.emplace_back(x + width, 0.0);
    if (t + 1 < teeth)
    {
      points.emplace_back(x + 2.0 * width, 0.0);
    }
  }
  points.emplace_back(2.0 * width * teeth - width, 1.0);
  points.emplace_back(0.0, 1.0);
  Points loop(static_cast<Eigen::Index>(points.size()), 2);
  for (size_t k = 0; k < points.size(); ++k)
  {
    loop.row(static_cast<Eigen::Index>(k)) = points[k].transpose();
  }
  return loop;
}

Shape shapeOf(const Points& outer)
{
  return shapeOf(outer, {});
}

Shape shapeOf(const Points& outer, const std::vector<Points>& holes)
{
  Shape shape;
  shape.loops.push_back(outer);
  shape.loops.insert(shape.loops.end(), holes.begin(), holes.end());
  return shape;
}
} // namespace strainmorph::test
