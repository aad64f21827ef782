// The map relaxation: a similarity is its minimum, displaced vertices return to it, sliding
// vertices stay on their lines, and no triangle ever drops below the minimum area.
#include "MapRelaxation.h"
#include "TestMeshes.h"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace strainmorph;
using namespace strainmorph::test;

namespace
{
std::vector<Eigen::Vector3i> trianglesOf(const Cells& cells)
{
  std::vector<Eigen::Vector3i> triangles;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    triangles.emplace_back(cells(c, 0), cells(c, 1), cells(c, 2));
  }
  return triangles;
}

/// Grid points on the border of [0, width] x [0, height] are pinned.
std::vector<char> borderPinned(const Points& V, double width, double height)
{
  std::vector<char> pinned(static_cast<size_t>(V.rows()), 0);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    const double x = V(v, 0), y = V(v, 1);
    pinned[v] = std::min({ x, y, width - x, height - y }) < 1e-12 ? 1 : 0;
  }
  return pinned;
}

double smallestTriangleArea(const Points& V, const std::vector<Eigen::Vector3i>& triangles)
{
  double smallest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : triangles)
  {
    const Eigen::RowVector2d u = V.row(t(1)) - V.row(t(0)), w = V.row(t(2)) - V.row(t(0));
    smallest = std::min(smallest, 0.5 * (u(0) * w(1) - u(1) * w(0)));
  }
  return smallest;
}
} // namespace

TEST_CASE("a similarity image is the relaxation's minimum, and displaced vertices return to it",
  "[maprelaxation]")
{
  std::mt19937 random(5);
  constexpr int nx = 8, ny = 5;
  constexpr double width = 2.0, height = 1.0;
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const double turn : { 0.0, 0.9, -2.5 })
    {
      INFO("scale " << scale << ", turn " << turn);
      Grid grid = makeGrid(nx, ny, width, height, CellKind::Triangles);
      jitterInterior(grid, nx, ny, 0.2, random);
      const std::vector<Eigen::Vector3i> triangles = trianglesOf(grid.cells);
      const std::vector<char> pinned = borderPinned(grid.points, width, height);
      const Eigen::Matrix2d similarity = scale * Eigen::Rotation2Dd(turn).toRotationMatrix();
      const Points image = affine(grid.points, similarity, Eigen::Vector2d(3.0, -1.0));
      const double minimumArea = 1e-9 * scale * scale;

      Points V = image;
      const MapRelaxationResult kept = relaxMap(grid.points, V, triangles, pinned, {}, minimumArea);
      CHECK(kept.initialEnergy == Approx(1.0).epsilon(1e-12));
      CHECK(kept.converged);
      CHECK((V - image).norm() <= 1e-12 * scale * image.rows());

      // Interior vertices moved by a tenth of a cell: the boundary fixes the similarity,
      // the energy's unique minimum, and the relaxation finds it.
      Points displaced = image;
      for (Eigen::Index v = 0; v < displaced.rows(); ++v)
      {
        if (!pinned[v])
        {
          const double angle = std::uniform_real_distribution<double>(0.0, 6.283185307179586)(random);
          displaced.row(v) += scale * (0.1 * width / nx) * Eigen::RowVector2d(std::cos(angle), std::sin(angle));
        }
      }
      REQUIRE(smallestTriangleArea(displaced, triangles) > minimumArea);
      const MapRelaxationResult returned =
        relaxMap(grid.points, displaced, triangles, pinned, {}, minimumArea, 50, 1e-14);
      CHECK(returned.initialEnergy > 1.01);
      CHECK(returned.energy == Approx(1.0).epsilon(1e-8));
      CHECK((displaced - image).rowwise().norm().maxCoeff() < 1e-5 * scale);
      // Pinned vertices keep their exact positions.
      for (Eigen::Index v = 0; v < image.rows(); ++v)
      {
        if (pinned[v])
        {
          CHECK(displaced.row(v) == image.row(v));
        }
      }
    }
  }
}

TEST_CASE("sliding vertices move along their lines back to where the map is a similarity",
  "[maprelaxation]")
{
  // The bottom side's inner points slide along it, shifted from their places.
  constexpr int nx = 6, ny = 4;
  constexpr double width = 1.5, height = 1.0;
  const Grid grid = makeGrid(nx, ny, width, height, CellKind::Triangles);
  const std::vector<Eigen::Vector3i> triangles = trianglesOf(grid.cells);
  const std::vector<char> pinned = borderPinned(grid.points, width, height);
  std::vector<Eigen::Vector2d> slides(static_cast<size_t>(grid.points.rows()), Eigen::Vector2d::Zero());
  Points V = grid.points;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    if (V(v, 1) == 0.0 && V(v, 0) > 0.0 && V(v, 0) < width)
    {
      slides[v] = Eigen::Vector2d::UnitX();
      V(v, 0) += 0.3 * width / nx * std::sin(3.0 * V(v, 0));
    }
  }
  REQUIRE(smallestTriangleArea(V, triangles) > 0.0);
  const MapRelaxationResult result = relaxMap(grid.points, V, triangles, pinned, slides, 1e-12, 50, 1e-14);
  CHECK(result.initialEnergy > 1.001);
  CHECK(result.energy == Approx(1.0).epsilon(1e-8));
  CHECK((V - grid.points).rowwise().norm().maxCoeff() < 1e-5);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    if (slides[v].squaredNorm() > 0.0)
    {
      CHECK(V(v, 1) == 0.0); // on the line, exactly
    }
  }
}

TEST_CASE("relaxing a strongly bent mesh lowers its energy and keeps every triangle above the "
          "minimum area",
  "[maprelaxation]")
{
  std::mt19937 random(9);
  for (const int resolution : { 2, 4, 8 })
  {
    INFO("resolution " << resolution);
    MeshPair bar = bentBar(8 * resolution, resolution, CellKind::Triangles);
    const std::vector<Eigen::Vector3i> triangles = trianglesOf(bar.cells);
    // Only the ends are pinned; the long sides move freely, so the bend can straighten only
    // as far as the ends allow.
    std::vector<char> pinned(static_cast<size_t>(bar.source.rows()), 0);
    for (Eigen::Index v = 0; v < bar.source.rows(); ++v)
    {
      pinned[v] = bar.source(v, 0) < 1e-12 || bar.source(v, 0) > 8.0 - 1e-12 ? 1 : 0;
    }
    const double minimumArea = 0.05 * smallestTriangleArea(bar.target, triangles);
    Points V = bar.target;
    const MapRelaxationResult result = relaxMap(bar.source, V, triangles, pinned, {}, minimumArea, 30);
    CHECK(result.iterations > 0);
    CHECK(result.energy < result.initialEnergy);
    CHECK(result.energy >= 1.0);
    CHECK(smallestTriangleArea(V, triangles) > minimumArea);
  }
}

TEST_CASE("the density's gradient matches differences and its Hessian is the nearest positive "
          "semi-definite one", "[maprelaxation]")
{
  std::mt19937 random(17);
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  int twisted = 0;
  for (int sample = 0; sample < 2000; ++sample)
  {
    const double scale = std::pow(10.0, static_cast<double>(sample % 5) - 2.0);
    const Eigen::Vector4d j = scale * Eigen::Vector4d(entry(random), entry(random), entry(random), entry(random));
    const double determinant = j(0) * j(3) - j(1) * j(2);
    // Differences are accurate only away from a fold (1/det^2 varies fast there).
    if (!(determinant > 0.05 * j.squaredNorm()))
    {
      // Folded or nearly so: infinite, with zero derivatives, when folded.
      if (!(determinant > 0.0))
      {
        Eigen::Vector4d gradient;
        Eigen::Matrix4d hessian;
        CHECK(std::isinf(symmetricDirichletTerms(j, &gradient, &hessian)));
        CHECK(gradient.isZero());
        CHECK(hessian.isZero());
      }
      continue;
    }
    INFO("J = " << j.transpose());
    Eigen::Vector4d gradient;
    Eigen::Matrix4d hessian;
    const double value = symmetricDirichletTerms(j, &gradient, &hessian);
    CHECK(value == Approx(j.squaredNorm() * (1.0 + 1.0 / (determinant * determinant))));
    // Central differences: of the value for the gradient, of the gradient for the Hessian.
    const double h = 1e-6 * std::sqrt(j.squaredNorm());
    Eigen::Vector4d differenceGradient;
    Eigen::Matrix4d differenceHessian;
    for (int k = 0; k < 4; ++k)
    {
      const Eigen::Vector4d step = h * Eigen::Vector4d::Unit(k);
      Eigen::Vector4d plus, minus;
      Eigen::Matrix4d unused;
      differenceGradient(k) = (symmetricDirichletTerms(j + step, nullptr, nullptr) -
                                symmetricDirichletTerms(j - step, nullptr, nullptr)) / (2.0 * h);
      symmetricDirichletTerms(j + step, &plus, &unused);
      symmetricDirichletTerms(j - step, &minus, &unused);
      differenceHessian.col(k) = (plus - minus) / (2.0 * h);
    }
    CHECK((gradient - differenceGradient).norm() <= 1e-6 * gradient.norm() + 1e-9 * value / h);
    // The nearest positive semi-definite matrix to the (symmetrized) exact Hessian.
    const Eigen::Matrix4d exact = 0.5 * (differenceHessian + differenceHessian.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(exact);
    twisted += eigen.eigenvalues().minCoeff() < 0.0 ? 1 : 0;
    const Eigen::Matrix4d nearest = eigen.eigenvectors() *
      eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
    CHECK((hessian - nearest).norm() <= 1e-5 * nearest.norm());
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(hessian).eigenvalues().minCoeff() >=
      -1e-12 * hessian.norm());
  }
  // Both kinds were met: exact Hessians indefinite and already positive semi-definite.
  CHECK(twisted > 50);
  CHECK(twisted < 1000);
}
