// The loops of a shape from the cells other tools give it in: contour segments, repeated loops,
// meshes of the shape.
#include "ConstrainedTriangulation.h"
#include "OutlineLoops.h"
#include "TestShapes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

using namespace strainmorph;
using namespace strainmorph::test;
using Catch::Matchers::Contains;

namespace
{
/// A star with a square hole, scaled: loop 0 its points 0 .. n - 1, loop 1 the next four.
Points starWithHole(int n, double scale, std::mt19937& random, std::vector<std::vector<long long>>& loops)
{
  const Points star = randomStar(n, 0.8, 1.2, random);
  Points positions(n + 4, 2);
  positions.topRows(n) = star;
  positions.bottomRows(4) << -0.2, -0.2, -0.2, 0.2, 0.2, 0.2, 0.2, -0.2;
  positions *= scale;
  loops.assign(2, {});
  for (int k = 0; k < n + 4; ++k)
  {
    loops[k < n ? 0 : 1].push_back(k);
  }
  return positions;
}

/// loop rotated to its smallest id and turned the lexicographically smaller way round.
std::vector<long long> canonical(std::vector<long long> loop)
{
  std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
  std::vector<long long> reversed(loop.rbegin(), loop.rend());
  std::rotate(reversed.begin(), reversed.end() - 1, reversed.end());
  return std::min(loop, reversed);
}

/// Whether found holds exactly the loops expected, each either way round from any start.
bool sameLoops(const std::vector<std::vector<long long>>& found, const std::vector<std::vector<long long>>& expected)
{
  std::vector<std::vector<long long>> a, b;
  for (const auto& loop : found)
  {
    a.push_back(canonical(loop));
  }
  for (const auto& loop : expected)
  {
    b.push_back(canonical(loop));
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

/// Calls check(shape, loops, random, scale) for 30 random stars with a hole (3 to 80 points)
/// at each of three scales.
template <typename Check>
void forRandomStarsWithHoles(unsigned seed, const Check& check)
{
  std::mt19937 random(seed);
  for (int trial = 0; trial < 30; ++trial)
  {
    for (const double scale : { 1e-3, 1.0, 1e3 })
    {
      std::vector<std::vector<long long>> loops;
      const int n = std::uniform_int_distribution<int>(3, 80)(random);
      const Points shape = starWithHole(n, scale, random, loops);
      check(shape, loops, random, scale);
    }
  }
}

std::string errorOf(const Points& positions, const PointIdLists& polygons, const PointIdLists& lines)
{
  OutlineLoops outline;
  const Status status = findOutlineLoops(positions, polygons, lines, outline);
  return status.ok ? std::string("no error") : status.message;
}
} // namespace

TEST_CASE("contour segments in any order and direction chain into the shape's loops", "[outline]")
{
  forRandomStarsWithHoles(11, [](const Points& shape, const auto& loops, std::mt19937& random, double) {
    // As a contour of an image makes them: every point also a second time (a second id at
    // the same position), two-point lines between either copy, a zero-length line from each
    // point to its copy, all shuffled and each turned either way.
    const Eigen::Index count = shape.rows();
    Points positions(2 * count, 2);
    positions << shape, shape;
    PointIdLists lines;
    std::bernoulli_distribution coin(0.5);
    for (const auto& loop : loops)
    {
      for (size_t k = 0; k < loop.size(); ++k)
      {
        const long long a = loop[k] + (coin(random) ? count : 0);
        const long long b = loop[(k + 1) % loop.size()] + (coin(random) ? count : 0);
        lines.push_back(coin(random) ? std::vector<long long>{ a, b } : std::vector<long long>{ b, a });
        lines.push_back({ loop[k], loop[k] + count });
      }
    }
    std::shuffle(lines.begin(), lines.end(), random);
    OutlineLoops outline;
    REQUIRE(findOutlineLoops(positions, {}, lines, outline).ok);
    CHECK(sameLoops(outline.loops, loops));
    CHECK(outline.interiorPoints.empty());
    for (Eigen::Index p = 0; p < 2 * count; ++p)
    {
      CHECK(outline.representative[p] == p % count);
    }
  });
}

TEST_CASE("a triangulated shape gives back its loops and its interior points", "[outline]")
{
  forRandomStarsWithHoles(12, [](const Points& shape, const auto& loops, std::mt19937& random, double scale) {
    // Interior points on a ring between the hole and the star.
    const int inner = std::uniform_int_distribution<int>(0, 12)(random);
    Points V(shape.rows() + inner, 2);
    V << shape, scale * circle(inner, 0.5, Eigen::Vector2d::Zero());
    std::vector<std::pair<int, int>> constraints;
    for (const auto& loop : loops)
    {
      for (size_t k = 0; k < loop.size(); ++k)
      {
        constraints.emplace_back(loop[k], loop[(k + 1) % loop.size()]);
      }
    }
    const Triangles triangles = constrainedDelaunay(V, constraints);
    REQUIRE(triangles.rows() > 0);
    // Some triangles turned the other way round: orientation is not needed.
    PointIdLists polygons;
    std::bernoulli_distribution coin(0.2);
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      polygons.push_back({ triangles(t, 0), triangles(t, 1), triangles(t, 2) });
      if (coin(random))
      {
        std::reverse(polygons.back().begin(), polygons.back().end());
      }
    }
    OutlineLoops outline;
    REQUIRE(findOutlineLoops(V, polygons, {}, outline).ok);
    CHECK(sameLoops(outline.loops, loops));
    std::vector<long long> interior = outline.interiorPoints;
    std::sort(interior.begin(), interior.end());
    std::vector<long long> expected;
    for (int k = 0; k < inner; ++k)
    {
      expected.push_back(shape.rows() + k);
    }
    CHECK(interior == expected);
  });
}

TEST_CASE("polygons that are loops stay as given, and a repeated loop counts once", "[outline]")
{
  std::mt19937 random(13);
  std::vector<std::vector<long long>> loops;
  const Points positions = starWithHole(9, 1.0, random, loops);
  // The star as a polygon (its first point repeated at the end), again as a polygon from
  // another start, as a closed polyline the other way round, and the hole as a polyline.
  std::vector<long long> repeated = loops[0];
  repeated.push_back(loops[0][0]);
  std::vector<long long> shifted = loops[0];
  std::rotate(shifted.begin(), shifted.begin() + 4, shifted.end());
  std::vector<long long> backwards(repeated.rbegin(), repeated.rend());
  std::vector<long long> hole = loops[1];
  hole.push_back(loops[1][0]);
  OutlineLoops outline;
  REQUIRE(findOutlineLoops(positions, { repeated, shifted }, { backwards, hole }, outline).ok);
  REQUIRE(outline.loops.size() == 2);
  CHECK(outline.loops[0] == loops[0]);
  CHECK(outline.loops[1] == loops[1]);
}

TEST_CASE("cells that bound no loop are refused with the point that shows it", "[outline]")
{
  Points square(6, 2);
  square << 0, 0, 1, 0, 1, 1, 0, 1, 2, 2, 2, 0;
  CHECK_THAT(errorOf(square, {}, { { 0, 1, 2, 3 } }), Contains("open loop") && Contains("point 0 (0, 0)"));
  // A branch from a corner of a closed square.
  CHECK_THAT(errorOf(square, {}, { { 0, 1, 2, 3, 0 }, { 2, 4 } }), Contains("touch or cross"));
  // A triangle meeting a meshed square at one corner only: the boundary pinches there.
  CHECK_THAT(errorOf(square, { { 0, 1, 2 }, { 0, 2, 3 }, { 2, 5, 4 } }, {}),
    Contains("touch or cross") && Contains("point 2 (1, 1)"));
  // Three triangles on one edge.
  CHECK_THAT(errorOf(square, { { 0, 1, 2 }, { 0, 2, 3 }, { 0, 2, 4 } }, {}),
    Contains("an edge in 3 cells"));
}
