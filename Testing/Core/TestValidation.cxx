// Bad input is refused with a message naming the problem.
#include "Morph.h"
#include "TestMeshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace strainmorph;
using namespace strainmorph::test;

namespace
{
std::string errorOf(const MeshPair& pair, const MorphOptions& options = {})
{
  Morph morph;
  const Status status = createMorph(pair.source, pair.target, pair.cells, options, morph);
  return status.ok ? std::string("no error") : status.message;
}

MeshPair square()
{
  const Grid grid = makeGrid(3, 3, 1.0, 1.0, CellKind::Mixed);
  return { "square", grid.points, 2.0 * grid.points, grid.cells };
}
} // namespace

using Catch::Matchers::Contains;

TEST_CASE("mismatched point counts", "[validation]")
{
  MeshPair pair = square();
  pair.target.conservativeResize(pair.target.rows() - 1, 2);
  CHECK_THAT(errorOf(pair), Contains("16 points but target has 15"));
}

TEST_CASE("cell ids out of range or repeated", "[validation]")
{
  MeshPair pair = square();
  pair.cells(2, 1) = 99;
  CHECK_THAT(errorOf(pair), Contains("cell 2 refers to point 99"));
  pair = square();
  pair.cells(0, 2) = pair.cells(0, 0);
  CHECK_THAT(errorOf(pair), Contains("cell 0 uses point"));
}

TEST_CASE("non-finite coordinates", "[validation]")
{
  MeshPair pair = square();
  pair.target(5, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(errorOf(pair), Contains("target point 5 has a non-finite coordinate"));
  pair = square();
  pair.source(3, 0) = std::numeric_limits<double>::infinity();
  CHECK_THAT(errorOf(pair), Contains("source point 3 has a non-finite coordinate"));
}

TEST_CASE("degenerate and non-convex cells", "[validation]")
{
  MeshPair pair = square();
  // Collapse the first cell (a quad on the corner) onto a line in the target.
  pair.target.row(pair.cells(0, 3)) = pair.target.row(pair.cells(0, 0));
  pair.target.row(pair.cells(0, 2)) = pair.target.row(pair.cells(0, 1));
  CHECK_THAT(errorOf(pair), Contains("target cell 0 is degenerate"));

  pair = square();
  // Push a quad's corner inwards past its diagonal: a dart, not convex.
  pair.source.row(pair.cells(0, 2)) << 0.1, 0.1;
  CHECK_THAT(errorOf(pair), Contains("not strictly convex"));
}

TEST_CASE("cells reversed between source and target", "[validation]")
{
  MeshPair pair = square();
  pair.target.col(0) *= -1.0; // a mirror image
  CHECK_THAT(errorOf(pair), Contains("every cell is reversed (mirrored) between source and target: "
                                     "the target is a mirror image"));
  // Two unit squares of two triangles each; the target's corner (0, 0) pushed to (2, 0.5),
  // across its square: the triangle through it and (1, 0) folds, the others stay positive.
  const Grid grid = makeGrid(2, 1, 2.0, 1.0, CellKind::Triangles);
  MeshPair folded{ "folded", grid.points, grid.points, grid.cells };
  folded.target.row(0) << 2.0, 0.5;
  CHECK_THAT(errorOf(folded), Contains("is reversed (mirrored) between source and target (1 of 4 "
                                       "cells): the target folds over itself there"));
}

TEST_CASE("a folded or inconsistently ordered source", "[validation]")
{
  MeshPair pair = square();
  std::swap(pair.cells(4, 0), pair.cells(4, 1));
  CHECK_THAT(errorOf(pair), Contains("source cell 4 is oriented opposite"));
}

TEST_CASE("clockwise meshes are accepted and morphed as such", "[validation]")
{
  MeshPair pair = square();
  for (Eigen::Index c = 0; c < pair.cells.rows(); ++c)
  {
    std::reverse(pair.cells.row(c).data(), pair.cells.row(c).data() + cellSize(pair.cells, c));
  }
  CHECK(errorOf(pair) == "no error");
}

TEST_CASE("unused points and pieces that share no edge", "[validation]")
{
  MeshPair pair = square();
  pair.source.conservativeResize(17, 2);
  pair.target.conservativeResize(17, 2);
  pair.source.row(16) << 5.0, 5.0;
  pair.target.row(16) << 5.0, 5.0;
  CHECK_THAT(errorOf(pair), Contains("point 16 is not used by any cell"));

  Grid a = makeGrid(1, 1, 1.0, 1.0, CellKind::Quads);
  MeshPair two{ "two squares", Points(8, 2), Points(8, 2), Cells(2, 4) };
  two.source << a.points, a.points.array() + 3.0;
  two.target = two.source;
  two.cells << 0, 1, 3, 2, 4, 5, 7, 6;
  CHECK_THAT(errorOf(two), Contains("falls into 2 pieces"));
  CHECK_THAT(errorOf(two), !Contains("lie where other points are"));

  // A square's two triangles, each with points of its own (as written without merging them).
  MeshPair unmerged{ "unmerged", Points(6, 2), Points(6, 2), Cells(2, 4) };
  unmerged.source << 0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1;
  unmerged.target = 2.0 * unmerged.source;
  unmerged.cells << 0, 1, 2, -1, 3, 4, 5, -1;
  CHECK_THAT(errorOf(unmerged),
    Contains("falls into 2 pieces") && Contains("2 of its points lie where other points are"));
}

TEST_CASE("invalid or coincident reference points", "[validation]")
{
  const MeshPair pair = square();
  MorphOptions options;
  options.reference = { 3, 3 };
  CHECK_THAT(errorOf(pair, options), Contains("A and B are the same point"));
  options.reference = { 0, 16 };
  CHECK_THAT(errorOf(pair, options), Contains("reference point id 16 is out of range"));
  options.reference = { -7, 2 };
  CHECK_THAT(errorOf(pair, options), Contains("reference point id -7 is out of range"));

  // A strip bent into a full ring: its two end corners meet in the target.
  constexpr double pi = 3.14159265358979323846;
  const Grid strip = makeGrid(12, 1, 12.0, 1.0, CellKind::Quads);
  MeshPair ring{ "ring", strip.points, strip.points, strip.cells };
  for (Eigen::Index p = 0; p < strip.points.rows(); ++p)
  {
    const double angle = 2.0 * pi * strip.points(p, 0) / 12.0;
    const double r = 3.0 - strip.points(p, 1);
    ring.target.row(p) << r * std::cos(angle), r * std::sin(angle);
  }
  options.reference = { 0, 12 };
  CHECK_THAT(errorOf(ring, options), Contains("(id 0) and B (id 12) coincide in the target"));
}

TEST_CASE("options out of range", "[validation]")
{
  const MeshPair pair = square();
  MorphOptions options;
  options.numberOfTimeSteps = 1;
  CHECK_THAT(errorOf(pair, options), Contains("NumberOfTimeSteps must be at least 2"));
  options = {};
  options.tolerance = -1.0;
  CHECK_THAT(errorOf(pair, options), Contains("Tolerance must be a positive number"));
  options = {};
  options.maximumIterations = 0;
  CHECK_THAT(errorOf(pair, options), Contains("MaximumNumberOfIterations"));
  options = {};
  options.continuationSteps = 0;
  CHECK_THAT(errorOf(pair, options), Contains("ContinuationSteps"));
}
