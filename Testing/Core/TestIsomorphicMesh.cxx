// Isomorphic meshes of two shapes: validity in both, exact boundaries, anchors, sizes, errors.
#include "BoundaryCorrespondence.h"
#include "IsomorphicMesh.h"
#include "Morph.h"
#include "Slit.h"
#include "TestShapes.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <thread>
#include <tuple>

using namespace strainmorph;
using namespace strainmorph::test;
using Catch::Matchers::Contains;

namespace
{
constexpr double pi = 3.14159265358979323846;

double shapeArea(const Shape& shape)
{
  double area = std::abs(polygonArea(shape.loops[0]));
  for (size_t h = 1; h < shape.loops.size(); ++h)
  {
    area -= std::abs(polygonArea(shape.loops[h]));
  }
  return area;
}

int pointCount(const Shape& shape)
{
  int count = 0;
  for (const Points& loop : shape.loops)
  {
    count += static_cast<int>(loop.rows());
  }
  return count;
}

/// The properties every pair of isomorphic meshes must have; and, unless told otherwise, the
/// point budget of the automatic density (inner anchors' chords can need more points).
void checkMeshes(const Shape& source, const Shape& target, const IsomorphicMeshes& meshes,
  bool withinBudget = true)
{
  const Triangles& T = meshes.triangles;
  REQUIRE(meshes.source.rows() == meshes.target.rows());
  for (const auto& [V, shape, name] :
    { std::tuple{ &meshes.source, &source, "source" }, std::tuple{ &meshes.target, &target, "target" } })
  {
    INFO(name << " mesh");
    const double scale = boundingBoxDiagonal(shape->loops[0]);
    double area = 0.0;
    double smallest = std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < T.rows(); ++t)
    {
      const Eigen::Vector2d a = V->row(T(t, 0)), b = V->row(T(t, 1)), c = V->row(T(t, 2));
      const double triangle = 0.5 * ((b - a)(0) * (c - a)(1) - (b - a)(1) * (c - a)(0));
      smallest = std::min(smallest, triangle);
      area += triangle;
    }
    // Positive triangles that add up to the shape's area cover it exactly once.
    CHECK(smallest > 1e-12 * scale * scale);
    CHECK(area == Approx(shapeArea(*shape)).epsilon(1e-9));
    // Every input boundary point is a vertex at its exact position.
    std::set<std::pair<double, double>> vertices;
    for (Eigen::Index v = 0; v < V->rows(); ++v)
    {
      vertices.emplace((*V)(v, 0), (*V)(v, 1));
    }
    int missing = 0;
    for (const Points& loop : shape->loops)
    {
      for (Eigen::Index p = 0; p < loop.rows(); ++p)
      {
        missing += vertices.count({ loop(p, 0), loop(p, 1) }) ? 0 : 1;
      }
    }
    CHECK(missing == 0);
  }
  if (withinBudget)
  {
    CHECK(meshes.source.rows() <= 2 * (pointCount(source) + pointCount(target)));
  }
  CHECK(meshes.sourceBoundaryPoints == pointCount(source));
  CHECK(meshes.targetBoundaryPoints == pointCount(target));
  CHECK(meshes.patchIds.size() == static_cast<size_t>(T.rows()));
}

IsomorphicMeshes mesh(const Shape& source, const Shape& target)
{
  IsomorphicMeshes meshes;
  const Status status = buildIsomorphicMeshes(source, target, {}, meshes);
  INFO(status.message);
  REQUIRE(status.ok);
  CHECK(meshes.pointBudget == 2 * (pointCount(source) + pointCount(target)));
  return meshes;
}

/// The meshes morph without any inverted cell.
void checkMorph(const IsomorphicMeshes& meshes)
{
  Cells cells(meshes.triangles.rows(), 4);
  cells.leftCols<3>() = meshes.triangles;
  cells.col(3).setConstant(-1);
  Morph morph;
  MorphOptions options;
  options.numberOfTimeSteps = 11;
  const Status status = createMorph(meshes.source, meshes.target, cells, options, morph);
  INFO(status.message);
  REQUIRE(status.ok);
  for (int k = 0; k < options.numberOfTimeSteps; ++k)
  {
    CHECK(morphFrame(morph, stepTime(morph, k)).invalidCells == 0);
  }
}

std::vector<std::pair<std::string, Shape>> sampleShapes()
{
  std::mt19937 random(21);
  std::vector<std::pair<std::string, Shape>> shapes;
  shapes.emplace_back("circle", shapeOf(circle(48, 1.0)));
  shapes.emplace_back("square", shapeOf(circle(4, 1.3)));
  for (int k = 0; k < 3; ++k)
  {
    shapes.emplace_back("star " + std::to_string(k), shapeOf(randomStar(30 + 20 * k, 0.5, 1.0, random)));
    shapes.emplace_back("comb " + std::to_string(k), shapeOf(randomComb(3 + k, random)));
  }
  return shapes;
}
/// The mean length of the triangles' edges at positions V (an edge counted once per triangle).
double meanEdgeLength(const Points& V, const Triangles& T)
{
  double sum = 0.0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      sum += (V.row(T(t, k)) - V.row(T(t, (k + 1) % 3))).norm();
    }
  }
  return sum / static_cast<double>(3 * T.rows());
}

/// A counter-clockwise length x width rectangle from the origin, its sides cut into pieces of
/// about spacing.
Points rectangle(double length, double width, double spacing)
{
  const Eigen::Vector2d corners[4] = { { 0.0, 0.0 }, { length, 0.0 }, { length, width }, { 0.0, width } };
  Points loop(0, 2);
  for (int side = 0; side < 4; ++side)
  {
    const Eigen::Vector2d a = corners[side], b = corners[(side + 1) % 4];
    const int pieces = std::max(1, static_cast<int>(std::round((b - a).norm() / spacing)));
    for (int k = 0; k < pieces; ++k)
    {
      loop.conservativeResize(loop.rows() + 1, 2);
      loop.bottomRows<1>() = (a + (b - a) * k / pieces).transpose();
    }
  }
  return loop;
}

/// loop with every edge split into pieces equal parts (the corners kept, in order).
Points splitEdges(const Points& loop, int pieces)
{
  Points split(loop.rows() * pieces, 2);
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
  {
    for (int k = 0; k < pieces; ++k)
    {
      split.row(i * pieces + k) =
        loop.row(i) + (loop.row((i + 1) % loop.rows()) - loop.row(i)) * (static_cast<double>(k) / pieces);
    }
  }
  return split;
}

/// shape with every loop's edges split into pieces equal parts.
Shape splitEdges(const Shape& shape, int pieces)
{
  Shape split = shape;
  for (Points& loop : split.loops)
  {
    loop = splitEdges(loop, pieces);
  }
  return split;
}

/// A smooth wavy outline of n points (counter-clockwise): radius 1 plus three random harmonics
/// of orders 2-6 and amplitudes up to amplitude, stretched by stretch along x.
Points wavy(int n, double amplitude, double stretch, std::mt19937& random)
{
  std::uniform_int_distribution<int> order(2, 6);
  std::uniform_real_distribution<double> size(0.2 * amplitude, amplitude), phase(0.0, 2.0 * pi);
  std::vector<std::tuple<int, double, double>> harmonics;
  for (int k = 0; k < 3; ++k)
  {
    harmonics.emplace_back(order(random), size(random), phase(random));
  }
  Points loop(n, 2);
  for (int i = 0; i < n; ++i)
  {
    const double angle = 2.0 * pi * i / n;
    double radius = 1.0;
    for (const auto& [m, a, p] : harmonics)
    {
      radius += a * std::sin(m * angle + p);
    }
    loop.row(i) << stretch * radius * std::cos(angle), radius * std::sin(angle);
  }
  return loop;
}
} // namespace

TEST_CASE("isomorphic meshes of star-shaped and comb-shaped pairs are valid", "[isomorphic]")
{
  const auto shapes = sampleShapes();
  for (size_t i = 0; i < shapes.size(); ++i)
  {
    for (size_t j = 0; j < shapes.size(); ++j)
    {
      if (i == j)
      {
        continue;
      }
      INFO(shapes[i].first << " -> " << shapes[j].first);
      checkMeshes(shapes[i].second, shapes[j].second, mesh(shapes[i].second, shapes[j].second));
    }
  }
}

TEST_CASE("isomorphic meshes of shapes with holes keep the holes", "[isomorphic]")
{
  const Shape ring = shapeOf(circle(40, 2.0), { circle(20, 0.7) });
  const Shape squareRing = shapeOf(circle(4, 2.0), { circle(12, 0.5, Eigen::Vector2d(0.4, 0.3)) });
  const Shape twoHoles =
    shapeOf(circle(50, 3.0), { circle(16, 0.6, Eigen::Vector2d(-1.2, 0.0)), circle(16, 0.6, Eigen::Vector2d(1.2, 0.2)) });
  const Shape twoHolesOther =
    shapeOf(circle(8, 3.0), { circle(10, 0.8, Eigen::Vector2d(-1.0, 0.5)), circle(24, 0.5, Eigen::Vector2d(1.4, -0.3)) });
  for (const auto& [a, b] : { std::pair{ ring, squareRing }, std::pair{ twoHoles, twoHolesOther } })
  {
    const IsomorphicMeshes meshes = mesh(a, b);
    checkMeshes(a, b, meshes);
    checkMorph(meshes);
    // Two cuts per hole: a ring falls into two patches, a shape with two holes into three.
    CHECK(meshes.patches == static_cast<int>(a.loops.size()));
    std::set<int> used(meshes.patchIds.begin(), meshes.patchIds.end());
    CHECK(static_cast<int>(used.size()) == meshes.patches);
  }
}

/// Signed areas of the boundary loops of the triangles T over V (edges in one triangle only).
std::vector<double> boundaryLoopAreas(const Points& V, const Triangles& T)
{
  std::set<std::pair<int, int>> directed;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      directed.emplace(T(t, k), T(t, (k + 1) % 3));
    }
  }
  std::map<int, int> next;
  for (const auto& [a, b] : directed)
  {
    if (!directed.count({ b, a }))
    {
      next[a] = b;
    }
  }
  std::vector<double> areas;
  std::set<int> seen;
  for (const auto& [start, unused] : next)
  {
    if (seen.count(start))
    {
      continue;
    }
    double area = 0.0;
    for (int v = start; seen.insert(v).second; v = next.at(v))
    {
      const int w = next.at(v);
      area += 0.5 * (V(v, 0) * V(w, 1) - V(w, 0) * V(v, 1));
    }
    areas.push_back(area);
  }
  std::sort(areas.begin(), areas.end());
  return areas;
}

TEST_CASE("matched corners pair a square's corners with a rectangle's", "[isomorphic]")
{
  // A w x 1 rectangle, 6 points per side, counter-clockwise from (0, 0): its corners are at
  // normalized arc lengths 0, w / (2w + 2), 1/2, ... A square's are at 0, 1/4, 1/2, 3/4; plain
  // arc length puts a square corner on a long side of a 1.5 x 1 rectangle.
  const auto rectangle = [](double w) {
    Points P(24, 2);
    const Eigen::Vector2d corners[4] = { { 0, 0 }, { w, 0 }, { w, 1 }, { 0, 1 } };
    for (int side = 0; side < 4; ++side)
    {
      for (int k = 0; k < 6; ++k)
      {
        const Eigen::Vector2d edge = corners[(side + 1) % 4] - corners[side];
        P.row(6 * side + k) = (corners[side] + k / 6.0 * edge).transpose();
      }
    }
    return P;
  };
  const auto isCorner = [](const Eigen::RowVector2d& p, const Points& loop) {
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      if (i % 6 == 0 && (p - loop.row(i)).norm() < 1e-12 * (1.0 + loop.row(i).norm()))
      {
        return true;
      }
    }
    return false;
  };
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const double turn : { 0.0, 0.7, 2.0 })
    {
      INFO("scale " << scale << ", turn " << turn);
      Shape square = shapeOf(rectangle(1.0));
      const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(turn).toRotationMatrix();
      Shape oblong = shapeOf(scale * (rectangle(1.5) * rotation.transpose()));
      REQUIRE(normalizeShape(square, "square").ok);
      REQUIRE(normalizeShape(oblong, "rectangle").ok);
      for (const bool withCorners : { false, true })
      {
        BoundaryCorrespondence correspondence;
        REQUIRE(correspondBoundaries(
          square, oblong, correspondence, SlitPlacement::NearestRoomy, withCorners).ok);
        const LoopPair& pair = correspondence.loops[0];
        int cornersOnCorners = 0;
        for (Eigen::Index k = 0; k < pair.source.rows(); ++k)
        {
          if (isCorner(pair.source.row(k), square.loops[0]))
          {
            cornersOnCorners += isCorner(pair.target.row(k), oblong.loops[0]) ? 1 : 0;
          }
        }
        CHECK(correspondence.cornerAnchors == (withCorners ? 4 : 0));
        CHECK((cornersOnCorners == 4) == withCorners);
      }
    }
  }
}

/// The outline of a stroke of the given width along an S-shaped centreline (two half turns the
/// other way round, radius 1, from the top right to the bottom left end), or along its mirror
/// image; ends gets the stroke's four end corners.
Points sStroke(double width, bool mirrored, Points& ends)
{
  constexpr int perTurn = 40;
  std::vector<Eigen::Vector2d> centre;
  for (int k = 0; k <= perTurn; ++k) // the upper turn, counter-clockwise from 30 degrees
  {
    const double a = pi / 6.0 + k * (4.0 * pi / 3.0) / perTurn;
    centre.emplace_back(std::cos(a), 1.0 + std::sin(a));
  }
  for (int k = 1; k <= perTurn; ++k) // the lower turn, clockwise from 90 degrees
  {
    const double a = pi / 2.0 - k * (4.0 * pi / 3.0) / perTurn;
    centre.emplace_back(std::cos(a), -1.0 + std::sin(a));
  }
  const int n = static_cast<int>(centre.size());
  Points outline(2 * n, 2);
  for (int k = 0; k < n; ++k)
  {
    const Eigen::Vector2d along = centre[std::min(k + 1, n - 1)] - centre[std::max(k - 1, 0)];
    const Eigen::Vector2d normal = Eigen::Vector2d(-along(1), along(0)).normalized();
    outline.row(k) = (centre[k] + 0.5 * width * normal).transpose();
    outline.row(2 * n - 1 - k) = (centre[k] - 0.5 * width * normal).transpose();
  }
  if (mirrored)
  {
    outline.col(0) *= -1.0;
  }
  ends.resize(4, 2);
  ends << outline.row(0), outline.row(n - 1), outline.row(n), outline.row(2 * n - 1);
  return outline;
}

/// Whether each end corner of one stroke corresponds, along the loops of pair, to a point
/// within reach of an end corner of the other.
bool endsMatched(const LoopPair& pair, const Points& sourceEnds, const Points& targetEnds, double reach)
{
  int matched = 0;
  for (Eigen::Index k = 0; k < pair.source.rows(); ++k)
  {
    for (Eigen::Index e = 0; e < 4; ++e)
    {
      if ((pair.source.row(k) - sourceEnds.row(e)).norm() < 1e-12)
      {
        const double nearest =
          (targetEnds.rowwise() - pair.target.row(k)).rowwise().norm().minCoeff();
        matched += nearest < reach ? 1 : 0;
      }
    }
  }
  return matched == 4;
}

TEST_CASE("the least distorted shift matches the stroke ends of an S and of its mirror image",
  "[isomorphic]")
{
  // No rotation takes an S onto its mirror image: aligned by position (turned by half a turn),
  // the S's top end lands on the other's lower arc, about 2 from its nearest end. The least
  // distorted boundary map takes each stroke end near a stroke end, at any scale and turn: within
  // reach, an eighth of the stroke's length (arc length along the two sides of a bending stroke
  // differs, so the map slides the ends a little, about 0.5 here, to spread that difference).
  constexpr double width = 0.3;
  constexpr double reach = 1.0;
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const double turn : { 0.0, 0.7, 2.0 })
    {
      INFO("scale " << scale << ", turn " << turn);
      Points sourceEnds, targetEnds;
      Shape source = shapeOf(sStroke(width, false, sourceEnds));
      const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(turn).toRotationMatrix();
      Shape target = shapeOf(scale * (sStroke(width, true, targetEnds) * rotation.transpose()));
      targetEnds = scale * (targetEnds * rotation.transpose());
      REQUIRE(normalizeShape(source, "S").ok);
      REQUIRE(normalizeShape(target, "mirrored S").ok);
      for (const ShiftChoice choice : { ShiftChoice::Aligned, ShiftChoice::LeastDistorted })
      {
        BoundaryCorrespondence correspondence;
        REQUIRE(correspondBoundaries(source, target, correspondence, SlitPlacement::NearestRoomy,
          false, choice).ok);
        const bool matched = endsMatched(correspondence.loops[0], sourceEnds, targetEnds, reach * scale);
        CHECK(matched == (choice == ShiftChoice::LeastDistorted));
        CHECK((correspondence.shiftGain > 1.0) == (choice == ShiftChoice::LeastDistorted));
      }
      // The meshes keep the matched ends (one case: meshing takes about a second).
      if (scale != 1.0 || turn != 0.7)
      {
        continue;
      }
      const IsomorphicMeshes meshes = mesh(source, target);
      checkMeshes(source, target, meshes);
      LoopPair boundary;
      boundary.source = meshes.source;
      boundary.target = meshes.target;
      CHECK(endsMatched(boundary, sourceEnds, targetEnds, reach * scale));
    }
  }
}

TEST_CASE("a slit whose hole lands outside the shape goes to the roomy point nearest it",
  "[isomorphic]")
{
  // A dumbbell: two 2 x 2 rooms joined by a thin corridor. The hole lands above the room on
  // one side; its slit belongs in that room, whichever side it is, at every scale.
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const double side : { -1.0, 1.0 })
    {
      Points dumbbell(12, 2);
      dumbbell << -5, -1, -3, -1, -3, -0.1, 3, -0.1, 3, -1, 5, -1, 5, 1, 3, 1, 3, 0.1, -3, 0.1,
        -3, 1, -5, 1;
      const Shape host = shapeOf(scale * dumbbell);
      const Points hole = scale * circle(12, 0.5, Eigen::Vector2d(4.0 * side, 3.0));
      INFO("scale " << scale << ", side " << side);
      for (const SlitPlacement placement : { SlitPlacement::NearestRoomy, SlitPlacement::Roomiest })
      {
        const SlitLoop slit = placeSlit(host, hole, {}, placement);
        const Eigen::Vector2d middle = 0.5 * (slit.path.front() + slit.path.back()) / scale;
        // The roomiest point is in either room (they tie); the nearest roomy one in the right one.
        CHECK(middle.x() * (placement == SlitPlacement::Roomiest ? std::copysign(1.0, middle.x()) : side) > 3.0);
        CHECK(std::abs(middle.y()) < 1.0);
        CHECK(slit.closed.rows() == hole.rows());
      }
    }
  }
}

/// A C: the annulus between radii 2 and 3 from angle 40 to 320 degrees, counter-clockwise,
/// turned by angle.
Points annularSector(double angle)
{
  const int outerPoints = 70, innerPoints = 48;
  Points c(outerPoints + innerPoints, 2);
  for (int k = 0; k < outerPoints; ++k)
  {
    const double a = angle + (40.0 + 280.0 * k / (outerPoints - 1)) * pi / 180.0;
    c.row(k) << 3.0 * std::cos(a), 3.0 * std::sin(a);
  }
  for (int k = 0; k < innerPoints; ++k)
  {
    const double a = angle + (320.0 - 280.0 * k / (innerPoints - 1)) * pi / 180.0;
    c.row(outerPoints + k) << 2.0 * std::cos(a), 2.0 * std::sin(a);
  }
  return c;
}

TEST_CASE("a slit along a curved stroke's spine runs its length, both sides on one line", "[isomorphic]")
{
  // The C's centre line (radius 2.5 over 280 degrees) is 12.2 long, its room 0.5; a straight
  // slit fits only across a short stretch of it.
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const double angle : { 0.0, 2.0 })
    {
      const Shape host = shapeOf(scale * annularSector(angle));
      // Holes clockwise: a polygon of many points and a triangle, whose long edges need points.
      Points triangle(3, 2);
      triangle << 0.0, 1.0, 0.9, -0.5, -0.9, -0.5;
      const Points round = circle(24, 1.5).colwise().reverse();
      for (const Points& unscaled : { round, triangle })
      {
        const Points hole = scale * unscaled;
        INFO("scale " << scale << ", angle " << angle << ", hole of " << hole.rows() << " points");
        const SlitLoop slit = placeSlit(host, hole, {}, SlitPlacement::Spine);
        // Near the centre line (within a quarter of the room) and most of its length.
        double length = 0.0;
        for (size_t i = 0; i < slit.path.size(); ++i)
        {
          length += i > 0 ? (slit.path[i] - slit.path[i - 1]).norm() : 0.0;
          CHECK(std::abs(slit.path[i].norm() - 2.5 * scale) < 0.125 * scale);
          CHECK(insideShape(host, slit.path[i]));
        }
        CHECK(length > 0.7 * 12.2 * scale);
        const SlitLoop straight = placeSlit(host, hole, {}, SlitPlacement::NearestRoomy);
        CHECK((straight.path.front() - straight.path.back()).norm() < 0.5 * length);
        // Every hole point once, in order; points added strictly inside the hole's edges.
        Eigen::Index own = 0;
        for (size_t i = 0; i < slit.holePoints.size(); ++i)
        {
          const auto [point, fraction] = slit.holePoints[i];
          if (fraction == 0.0)
          {
            CHECK(point == own++);
          }
          else
          {
            CHECK(point == own - 1);
            CHECK(fraction > 0.0);
            CHECK(fraction < 1.0);
          }
        }
        CHECK(own == hole.rows());
        REQUIRE(slit.closed.rows() == static_cast<Eigen::Index>(slit.holePoints.size()));
        REQUIRE(slit.open.rows() == slit.closed.rows());
        // The open loop is a clockwise hole clear of the C; closed, its two sides coincide.
        Shape opened = host;
        opened.loops.push_back(slit.open);
        CHECK_FALSE(loopsIntersect(opened));
        CHECK(polygonArea(slit.open) < 0.0);
        CHECK(std::abs(polygonArea(slit.closed)) <= 1e-9 * length * length);
      }
    }
  }
}

TEST_CASE("a hole of one shape only opens from a zero-width slit in the other", "[isomorphic]")
{
  std::mt19937 random(12);
  const Shape disk = shapeOf(circle(40, 2.0));
  const Shape star = shapeOf(randomStar(50, 1.4, 2.2, random));
  const Shape ring = shapeOf(circle(40, 2.0), { circle(18, 0.6, Eigen::Vector2d(0.3, -0.2)) });
  const Shape twoHoles =
    shapeOf(circle(48, 3.0), { circle(16, 0.6, Eigen::Vector2d(-1.2, 0.0)), circle(12, 0.7, Eigen::Vector2d(1.2, 0.4)) });
  // A C against a ring: the slit may follow the C's spine.
  const Shape stroke = shapeOf(annularSector(0.0));
  const Shape wideRing = shapeOf(circle(60, 3.0), { circle(40, 2.0).colwise().reverse() });
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    for (const auto& [a, b, name] : { std::tuple{ disk, ring, "disk -> ring" },
           std::tuple{ ring, star, "ring -> star" }, std::tuple{ ring, twoHoles, "ring -> two holes" },
           std::tuple{ twoHoles, disk, "two holes -> disk" }, std::tuple{ star, twoHoles, "star -> two holes" },
           std::tuple{ stroke, wideRing, "C -> ring" }, std::tuple{ wideRing, stroke, "ring -> C" } })
    {
      INFO(name << " at scale " << scale);
      Shape source = a, target = b;
      for (Shape* shape : { &source, &target })
      {
        for (Points& loop : shape->loops)
        {
          loop *= scale;
        }
      }
      const IsomorphicMeshes meshes = mesh(source, target);
      checkMeshes(source, target, meshes);
      // Both meshes have a boundary loop per hole of either shape: the shape's own holes
      // (negative areas, as the input's) and, for the other's holes, slits enclosing no area.
      const size_t holes = std::max(source.loops.size(), target.loops.size()) - 1;
      for (const auto& [V, shape] : { std::pair{ &meshes.source, &source }, std::pair{ &meshes.target, &target } })
      {
        const std::vector<double> areas = boundaryLoopAreas(*V, meshes.triangles);
        REQUIRE(areas.size() == holes + 1);
        std::vector<double> expected{ std::abs(polygonArea(shape->loops[0])) };
        for (size_t h = 1; h < shape->loops.size(); ++h)
        {
          expected.push_back(-std::abs(polygonArea(shape->loops[h])));
        }
        expected.resize(holes + 1, 0.0);
        std::sort(expected.begin(), expected.end());
        for (size_t l = 0; l < areas.size(); ++l)
        {
          CHECK(areas[l] == Approx(expected[l]).margin(1e-9 * expected.back()));
        }
      }
      if (scale == 1.0)
      {
        checkMorph(meshes);
      }
    }
  }
}

TEST_CASE("clusters of holes arranged differently in the two shapes are cut consistently", "[isomorphic]")
{
  // Three holes close together in a different arrangement in each shape (a random pair that
  // failed when holes could only be cut to the outer loop: the second hole's cuts must end on
  // the first hole).
  struct Harmonic
  {
    int order;
    double amplitude, phase;
  };
  struct Hole
  {
    Eigen::Vector2d centre;
    double radius;
    int points;
  };
  auto wavy = [](int n, double size, const std::vector<Harmonic>& harmonics, const std::vector<Hole>& holes) {
    Points outer(n, 2);
    for (int k = 0; k < n; ++k)
    {
      const double t = 2.0 * std::acos(-1.0) * k / n;
      double r = 1.0;
      for (const Harmonic& h : harmonics)
      {
        r += h.amplitude * std::sin(h.order * t + h.phase);
      }
      outer.row(k) << size * r * std::cos(t), size * r * std::sin(t);
    }
    std::vector<Points> loops;
    for (const Hole& h : holes)
    {
      loops.push_back(circle(h.points, h.radius, h.centre));
    }
    return shapeOf(outer, loops);
  };
  const Shape a = wavy(89, 1.7888, { { 5, 0.1112, 1.0446 }, { 3, 0.0355, 3.4776 }, { 2, 0.1400, 5.4718 } },
    { { { -0.0367, 0.3294 }, 0.2265, 29 }, { { -0.4278, -0.5156 }, 0.2132, 21 }, { { 0.3249, -0.4209 }, 0.2554, 11 } });
  const Shape b = wavy(97, 0.7085, { { 3, 0.0521, 1.6277 }, { 4, 0.1153, 5.6882 }, { 2, 0.1329, 0.8531 } },
    { { { -0.3241, -0.0065 }, 0.0738, 9 }, { { -0.0509, 0.0466 }, 0.1098, 6 }, { { -0.1613, 0.2841 }, 0.0923, 6 } });
  checkMeshes(a, b, mesh(a, b), false);
  checkMeshes(b, a, mesh(b, a), false);
}

TEST_CASE("isomorphic meshes morph without inverting a cell", "[isomorphic]")
{
  const auto shapes = sampleShapes();
  for (size_t i = 0; i + 1 < shapes.size(); ++i)
  {
    INFO(shapes[i].first << " -> " << shapes[i + 1].first);
    checkMorph(mesh(shapes[i].second, shapes[i + 1].second));
  }
}

TEST_CASE("loops in any orientation and scale give valid meshes", "[isomorphic]")
{
  std::mt19937 random(5);
  for (const double scale : { 1e-3, 1.0, 1e3 })
  {
    Shape star = shapeOf(scale * randomStar(40, 0.4, 1.0, random));
    Shape comb = shapeOf(scale * randomComb(4, random));
    comb.loops[0] = comb.loops[0].colwise().reverse().eval(); // clockwise
    INFO("scale " << scale);
    checkMeshes(star, comb, mesh(star, comb));
  }
}

/// Anchor ids 10, 11, ... on the given points of source's and target's outer loops land on one
/// vertex each, at those points' exact positions in both meshes.
void checkAnchorsLand(Shape source, Shape target, const std::vector<int>& sourceAnchors,
  const std::vector<int>& targetAnchors)
{
  source.anchors = { std::vector<int>(static_cast<size_t>(source.loops[0].rows()), -1) };
  target.anchors = { std::vector<int>(static_cast<size_t>(target.loops[0].rows()), -1) };
  for (size_t a = 0; a < sourceAnchors.size(); ++a)
  {
    source.anchors[0][static_cast<size_t>(sourceAnchors[a])] = 10 + static_cast<int>(a);
    target.anchors[0][static_cast<size_t>(targetAnchors[a])] = 10 + static_cast<int>(a);
  }
  const IsomorphicMeshes meshes = mesh(source, target);
  checkMeshes(source, target, meshes);
  for (size_t a = 0; a < sourceAnchors.size(); ++a)
  {
    const int id = 10 + static_cast<int>(a);
    const auto found = std::find(meshes.anchorIds.begin(), meshes.anchorIds.end(), id);
    REQUIRE(found != meshes.anchorIds.end());
    CHECK(std::count(meshes.anchorIds.begin(), meshes.anchorIds.end(), id) == 1);
    const Eigen::Index v = found - meshes.anchorIds.begin();
    CHECK(meshes.source.row(v) == source.loops[0].row(sourceAnchors[a]));
    CHECK(meshes.target.row(v) == target.loops[0].row(targetAnchors[a]));
  }
}

TEST_CASE("anchors land on one vertex in both meshes", "[isomorphic]")
{
  std::mt19937 random(8);
  const Shape source = shapeOf(randomStar(40, 0.5, 1.0, random));
  const Shape target = shapeOf(randomComb(4, random));
  checkAnchorsLand(source, target, { 0, 13, 27 }, { 2, 7, 12 });
}

TEST_CASE("anchors that turn the outline pair the holes by that turn", "[isomorphic]")
{
  // A 4 x 2 rectangle with a large and a small hole, and the same rectangle (the same points in
  // the same order) with the holes turned by half a turn about its centre. Unanchored, the
  // outlines fit best unturned; the anchors pair each point with its image under the half turn,
  // and so must the holes: the large with the large.
  const auto turned = [](const Points& loop) {
    Points image(loop.rows(), 2);
    image.col(0) = 4.0 - loop.col(0).array();
    image.col(1) = 2.0 - loop.col(1).array();
    return image;
  };
  const Points outer = rectangle(4.0, 2.0, 0.5);
  const Points large = circle(16, 0.5, Eigen::Vector2d(1.0, 1.0));
  const Points small = circle(12, 0.25, Eigen::Vector2d(3.0, 1.3));
  Shape source = shapeOf(outer, { large, small });
  Shape target = shapeOf(outer, { turned(large), turned(small) });
  const Eigen::Index n = outer.rows();
  REQUIRE(n % 2 == 0);
  source.anchors = { std::vector<int>(static_cast<size_t>(n), -1) };
  target.anchors = source.anchors;
  for (const int a : { 0, 1, 2 })
  {
    const Eigen::Index p = a * n / 3;
    REQUIRE((turned(outer.row(p)) - outer.row((p + n / 2) % n)).norm() < 1e-12);
    source.anchors[0][static_cast<size_t>(p)] = a;
    target.anchors[0][static_cast<size_t>((p + n / 2) % n)] = a;
  }
  const IsomorphicMeshes meshes = mesh(source, target);
  checkMeshes(source, target, meshes);
  // Every boundary point of the source meets its image under the half turn in the target.
  for (const Points& loop : source.loops)
  {
    for (Eigen::Index p = 0; p < loop.rows(); ++p)
    {
      Eigen::Index v = 0;
      while (v < meshes.source.rows() && meshes.source.row(v) != loop.row(p))
      {
        ++v;
      }
      REQUIRE(v < meshes.source.rows());
      CHECK((meshes.target.row(v) - turned(loop.row(p))).norm() < 1e-9);
    }
  }
}

TEST_CASE("inner anchors land on one vertex at their exact positions in both meshes", "[isomorphic]")
{
  std::mt19937 random(17);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  const Shape ring = shapeOf(circle(40, 2.0), { circle(16, 0.5, Eigen::Vector2d(0.6, 0.5)) });
  const Shape star = shapeOf(randomStar(50, 1.5, 2.2, random));
  const Shape comb = shapeOf(2.0 * randomComb(4, random));
  for (const auto& [a, b, name] :
    { std::tuple{ star, comb, "star -> comb" }, std::tuple{ ring, star, "ring -> star" },
      std::tuple{ star, ring, "star -> ring" } })
  {
    for (const int count : { 1, 2, 3 })
    {
      INFO(name << " with " << count << " inner anchors");
      Shape source = a, target = b;
      // Anchors near the middle of each shape's bounding box, where each shape has room.
      for (Shape* shape : { &source, &target })
      {
        const Eigen::Vector2d lo = shape->loops[0].colwise().minCoeff(), hi = shape->loops[0].colwise().maxCoeff();
        shape->innerAnchors.resize(0, 2);
        for (int k = 0; k < 40 && static_cast<int>(shape->innerAnchorIds.size()) < count; ++k)
        {
          const Eigen::Vector2d p = 0.5 * (lo + hi) +
            Eigen::Vector2d(jitter(random), jitter(random)).cwiseProduct(hi - lo) * 2.0;
          bool clear = insideShape(*shape, p);
          for (const Points& loop : shape->loops)
          {
            for (Eigen::Index i = 0; clear && i < loop.rows(); ++i)
            {
              clear = segmentDistance(p, loop.row(i), loop.row((i + 1) % loop.rows())) > 0.15;
            }
          }
          for (Eigen::Index j = 0; clear && j < shape->innerAnchors.rows(); ++j)
          {
            clear = (shape->innerAnchors.row(j).transpose() - p).norm() > 0.3;
          }
          if (clear)
          {
            shape->innerAnchors.conservativeResize(shape->innerAnchors.rows() + 1, 2);
            shape->innerAnchors.bottomRows<1>() = p.transpose();
            shape->innerAnchorIds.push_back(100 + static_cast<int>(shape->innerAnchorIds.size()));
          }
        }
      }
      REQUIRE(static_cast<int>(source.innerAnchorIds.size()) == count);
      REQUIRE(static_cast<int>(target.innerAnchorIds.size()) == count);
      const IsomorphicMeshes meshes = mesh(source, target);
      checkMeshes(source, target, meshes, false);
      for (int k = 0; k < count; ++k)
      {
        const auto found = std::find(meshes.anchorIds.begin(), meshes.anchorIds.end(), 100 + k);
        REQUIRE(found != meshes.anchorIds.end());
        CHECK(std::count(meshes.anchorIds.begin(), meshes.anchorIds.end(), 100 + k) == 1);
        const Eigen::Index v = found - meshes.anchorIds.begin();
        CHECK(meshes.source.row(v) == source.innerAnchors.row(k));
        CHECK(meshes.target.row(v) == target.innerAnchors.row(k));
      }
      if (count == 2)
      {
        checkMorph(meshes);
      }
    }
  }
}

TEST_CASE("inner anchors along a strip are reached in any order", "[isomorphic][slow]")
{
  // Three anchors along a strip, turned one place on in the target: a chord through one
  // crosses the strip, and the others lie on different sides of it in the two shapes, so no
  // order of one chord per anchor is consistent; one chain of cuts through all of them is.
  const Points places = (Points(3, 2) << 1.5, 0.5, 5.0, 0.5, 8.5, 0.5).finished();
  const Shape strip = shapeOf(rectangle(10.0, 1.0, 0.5));
  for (const double scale : { 0.01, 1.0, 100.0 })
  {
    INFO("scale " << scale);
    Shape source = strip, target = strip;
    for (Shape* s : { &source, &target })
    {
      for (Points& loop : s->loops)
      {
        loop *= scale;
      }
      s->innerAnchors.resize(3, 2);
      s->innerAnchorIds = { 100, 101, 102 };
    }
    source.innerAnchors = scale * places;
    target.innerAnchors = scale * (Points(3, 2) << places.row(1), places.row(2), places.row(0)).finished();
    const IsomorphicMeshes meshes = mesh(source, target);
    checkMeshes(source, target, meshes, false);
    for (int k = 0; k < 3; ++k)
    {
      const auto found = std::find(meshes.anchorIds.begin(), meshes.anchorIds.end(), 100 + k);
      REQUIRE(found != meshes.anchorIds.end());
      const Eigen::Index v = found - meshes.anchorIds.begin();
      CHECK(meshes.source.row(v) == source.innerAnchors.row(k));
      CHECK(meshes.target.row(v) == target.innerAnchors.row(k));
    }
    if (scale == 1.0)
    {
      checkMorph(meshes);
    }
  }
}

TEST_CASE("bad shapes are refused with a message naming the problem", "[isomorphic]")
{
  auto errorOf = [](const Shape& source, const Shape& target) {
    IsomorphicMeshes meshes;
    const Status status = buildIsomorphicMeshes(source, target, {}, meshes);
    return status.ok ? std::string("no error") : status.message;
  };
  const Shape good = shapeOf(circle(12, 1.0));
  Points bowtie(4, 2);
  bowtie << 0, 0, 2, 1, 2, 0, 0, 1.5;
  CHECK_THAT(errorOf(shapeOf(bowtie), good), Contains("source shape boundary intersects itself"));
  CHECK_THAT(errorOf(good, shapeOf(circle(12, 2.0), { circle(8, 0.5, Eigen::Vector2d(1.8, 0.0)) })),
    Contains("target shape has loops that touch or cross"));
  // A bow tie whose two halves cancel: zero area, named by its crossing.
  Points symmetricBowtie(4, 2);
  symmetricBowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  CHECK_THAT(errorOf(shapeOf(symmetricBowtie), good),
    Contains("source shape boundary intersects itself: edge 2 of loop 0 meets edge 0"));
  Points onALine(4, 2);
  onALine << 0, 0, 1, 1, 3, 3, 2, 2;
  CHECK_THAT(errorOf(good, shapeOf(onALine)), Contains("target shape loop 0 has zero area (its points lie on one line)"));
  CHECK_THAT(errorOf(shapeOf(circle(12, 1.0), { circle(6, 0.2, Eigen::Vector2d(5.0, 0.0)) }), good),
    Contains("source shape has more than one piece: loop 1 lies outside its outer loop (loop 0"));
  // An island in a hole, given first: the loops are named as the input numbers them.
  Shape island = shapeOf(circle(6, 0.2), { circle(12, 1.0), circle(12, 2.0) });
  CHECK_THAT(errorOf(island, good),
    Contains("source shape has loop 0 inside loop 1, a hole: a piece inside a hole"));
  Points two(2, 2);
  two << 0, 0, 1, 0;
  CHECK_THAT(errorOf(good, shapeOf(two)), Contains("fewer than 3 distinct points"));
  Points nan = circle(5, 1.0);
  nan(2, 0) = std::nan("");
  CHECK_THAT(errorOf(shapeOf(nan), good), Contains("non-finite coordinate"));

  Shape a = shapeOf(circle(12, 1.0)), b = shapeOf(circle(12, 1.0));
  a.anchors = { std::vector<int>(12, -1) };
  b.anchors = { std::vector<int>(12, -1) };
  a.anchors[0][3] = 5;
  CHECK_THAT(errorOf(a, b), Contains("anchor id 5 is on the source shape only"));
  a.anchors[0][0] = 1, a.anchors[0][4] = 2, a.anchors[0][8] = 3, a.anchors[0][3] = -1;
  b.anchors[0][0] = 1, b.anchors[0][4] = 3, b.anchors[0][8] = 2;
  CHECK_THAT(errorOf(a, b), Contains("different order along the boundary"));
  Shape ringA = shapeOf(circle(12, 2.0), { circle(8, 0.5, Eigen::Vector2d(-1.0, 0.0)),
                                          circle(8, 0.5, Eigen::Vector2d(1.0, 0.0)) });
  Shape ringB = ringA;
  ringA.anchors = { std::vector<int>(12, -1), std::vector<int>(8, -1), std::vector<int>(8, -1) };
  ringB.anchors = ringA.anchors;
  ringA.anchors[0][0] = 7;
  ringB.anchors[1][0] = 7;
  CHECK_THAT(errorOf(ringA, ringB),
    Contains("anchor id 7 is on the outer loop of the source but on a hole of the target"));
  ringA.anchors[0][0] = -1, ringA.anchors[1][0] = 7, ringA.anchors[1][4] = 8;
  ringB.anchors[2][4] = 8;
  CHECK_THAT(errorOf(ringA, ringB), Contains("the anchors of one hole of the source lie on different holes of the target"));

  Shape inner = shapeOf(circle(12, 1.0)), boundary = shapeOf(circle(12, 1.0));
  inner.innerAnchors = Points(1, 2);
  inner.innerAnchors << 0.1, 0.2;
  inner.innerAnchorIds = { 4 };
  CHECK_THAT(errorOf(inner, boundary), Contains("anchor id 4 is on the source shape only"));
  boundary.anchors = { std::vector<int>(12, -1) };
  boundary.anchors[0][2] = 4;
  CHECK_THAT(errorOf(inner, boundary), Contains("anchor id 4 is inside the source shape but on the boundary of the target"));
  Shape outside = inner;
  outside.innerAnchors << 3.0, 0.0;
  CHECK_THAT(errorOf(outside, good), Contains("source shape has an inner anchor outside the shape (AnchorId 4)"));
  outside.innerAnchors << 1.0, 0.0; // on the boundary: a vertex of the circle
  CHECK_THAT(errorOf(outside, good), Contains("inner anchor outside the shape"));
  Shape twice = inner;
  twice.innerAnchors = Points(2, 2);
  twice.innerAnchors << 0.1, 0.2, 0.1, 0.2;
  twice.innerAnchorIds = { 4, 5 };
  CHECK_THAT(errorOf(twice, good), Contains("two inner anchors at the same point"));
}

TEST_CASE("meshing reports rising progress that ends at 1 and stops when told to", "[isomorphic]")
{
  std::mt19937 random(5);
  const Shape star = shapeOf(randomStar(60, 0.5, 1.0, random));
  const Shape comb = shapeOf(randomComb(4, random));
  const Shape wavySource = shapeOf(wavy(600, 0.3, 1.0, random)), wavyTarget = shapeOf(wavy(600, 0.3, 1.5, random));
  // As given, densely sampled along straight edges (meshed from the corners first), and
  // densely sampled curves (meshed from coarser outlines first).
  for (const auto& [source, target] : { std::pair{ star, comb },
         std::pair{ splitEdges(star, 10), splitEdges(comb, 10) }, std::pair{ wavySource, wavyTarget } })
  {
    INFO(pointCount(source) << " -> " << pointCount(target) << " points");
    // On two threads the candidates the calling thread meshes, and so the number of reports,
    // depend on timing: the exact count is checked on one thread.
    for (const int threads : { 1, 2 })
    {
      INFO(threads << " thread(s)");
      IsomorphicMeshOptions options;
      options.threads = threads;
      std::vector<double> fractions;
      IsomorphicMeshes meshes;
      const Status status = buildIsomorphicMeshes(source, target, options, meshes, [&](double fraction) {
        fractions.push_back(fraction);
        return true;
      });
      REQUIRE(status.ok);
      REQUIRE(fractions.size() >= 2);
      CHECK(std::is_sorted(fractions.begin(), fractions.end()));
      CHECK(fractions.front() > 0.0);
      CHECK(fractions.back() == 1.0);

      const std::vector<size_t> stops = threads == 1
        ? std::vector<size_t>{ 1, fractions.size() - 1, fractions.size() }
        : std::vector<size_t>{ 1 };
      for (const size_t stopAfter : stops)
      {
        INFO("stop after " << stopAfter << " of " << fractions.size() << " reports");
        size_t calls = 0;
        IsomorphicMeshes stopped;
        const Status aborted = buildIsomorphicMeshes(source, target, options, stopped, [&](double) {
          return ++calls < stopAfter;
        });
        CHECK_FALSE(aborted.ok);
        CHECK(aborted.message == "meshing was aborted");
        CHECK(calls == stopAfter);
      }
    }
  }
}

TEST_CASE("meshes are the same on one thread and on two", "[isomorphic]")
{
  // Pairs without holes, with holes on both sides (cuts) and with a hole on one side (a slit),
  // with chords across combs' bottlenecks, one sampled densely along straight edges and one
  // along curves; the two-thread steps are independent, so the meshes must agree to the bit.
  const auto shapes = sampleShapes();
  std::mt19937 random(34);
  const Shape ring = shapeOf(circle(40, 2.0), { circle(18, 0.6, Eigen::Vector2d(0.3, -0.2)) });
  const Shape twoHoles =
    shapeOf(circle(50, 3.0), { circle(16, 0.6, Eigen::Vector2d(-1.2, 0.0)), circle(16, 0.6, Eigen::Vector2d(1.2, 0.2)) });
  std::vector<std::tuple<Shape, Shape, std::string>> pairs = { { shapes[2].second, shapes[3].second, "star -> comb" },
    { shapes[7].second, shapes[6].second, "comb -> star" }, { ring, twoHoles, "ring -> two holes" },
    { shapes[4].second, ring, "star -> ring" },
    { splitEdges(shapes[2].second, 6), splitEdges(ring, 6), "densely sampled star -> ring" },
    { shapeOf(wavy(600, 0.3, 1.4, random)), shapeOf(wavy(600, 0.2, 1.0, random), { circle(200, 0.3) }),
      "densely sampled wavy -> wavy ring" } };
  for (const auto& [source, target, name] : pairs)
  {
    INFO(name);
    IsomorphicMeshes meshes[2];
    for (const int threads : { 1, 2 })
    {
      IsomorphicMeshOptions options;
      options.threads = threads;
      REQUIRE(buildIsomorphicMeshes(source, target, options, meshes[threads - 1]).ok);
    }
    REQUIRE(meshes[0].source.rows() == meshes[1].source.rows());
    REQUIRE(meshes[0].triangles.rows() == meshes[1].triangles.rows());
    CHECK(meshes[0].source == meshes[1].source);
    CHECK(meshes[0].target == meshes[1].target);
    CHECK(meshes[0].triangles == meshes[1].triangles);
    CHECK(meshes[0].patchIds == meshes[1].patchIds);
  }
  // Several candidate correspondences (a slit pair) meshed two at a time: progress still rises
  // to 1 from the calling thread, and an abort stops both threads.
  IsomorphicMeshOptions two;
  two.threads = 2;
  std::vector<double> fractions;
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  IsomorphicMeshes slit;
  REQUIRE(buildIsomorphicMeshes(ring, shapes[4].second, two, slit, [&](double fraction) {
    fractions.push_back(fraction);
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    return true;
  }).ok);
  CHECK_FALSE(elsewhere);
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));
  CHECK(fractions.back() == 1.0);
  int calls = 0;
  const Status stopped = buildIsomorphicMeshes(ring, shapes[4].second, two, slit, [&](double) { return ++calls < 2; });
  CHECK_FALSE(stopped.ok);
  CHECK(stopped.message == "meshing was aborted");
  CHECK(calls == 2);

  IsomorphicMeshOptions negative;
  negative.threads = -1;
  IsomorphicMeshes meshes;
  const Status refused = buildIsomorphicMeshes(shapes[0].second, shapes[1].second, negative, meshes);
  CHECK_FALSE(refused.ok);
  CHECK_THAT(refused.message, Contains("number of threads must be 0 (one per core) or positive"));
}

TEST_CASE("outlines sampled densely along straight edges are meshed from their corners, every point put back",
  "[isomorphic]")
{
  // Most points on straight runs: the corners are meshed, the runs' points put back on the
  // boundary edges of those meshes and the meshes refined. Pairs without holes, with holes in
  // both (cuts), with a hole in one (a slit, along which no point is put back), and with a hole
  // of 90-degree corners in one only; each at two densities.
  std::mt19937 random(31);
  const Shape star = shapeOf(randomStar(12, 0.5, 1.0, random));
  const Shape comb = shapeOf(randomComb(3, random));
  const Shape squareRing = shapeOf(circle(4, 2.0), { circle(4, 0.7, Eigen::Vector2d(0.2, 0.1)) });
  const Shape hexagonRing = shapeOf(circle(6, 2.2), { circle(6, 0.6) });
  const Shape square = shapeOf(circle(4, 2.0));
  for (const int pieces : { 8, 25 })
  {
    for (const auto& [a, b, name] : { std::tuple{ star, comb, "star -> comb" }, std::tuple{ comb, star, "comb -> star" },
           std::tuple{ squareRing, hexagonRing, "square ring -> hexagon ring" },
           std::tuple{ star, squareRing, "star -> square ring" }, std::tuple{ squareRing, square, "square ring -> square" } })
    {
      INFO(name << ", edges in " << pieces);
      const Shape source = splitEdges(a, pieces), target = splitEdges(b, pieces);
      const IsomorphicMeshes meshes = mesh(source, target);
      checkMeshes(source, target, meshes);
      checkMorph(meshes);
    }
  }
}

TEST_CASE("densely sampled curved outlines are meshed from coarser ones, every point put back on them",
  "[isomorphic]")
{
  // Smooth outlines of hundreds of points: runs of points close to their chords are left out,
  // the coarser outlines meshed, the points put back and the meshes bent onto the curves, so
  // that the mesh boundary is the input boundary (the areas agree). Pairs without holes, with
  // holes in both (a cut), with a hole in one only (a slit), and a stretched one; each at two
  // densities (at 300 points two of the ring pairs, whose 100-point holes leave out too few
  // points, are meshed as given).
  std::mt19937 random(33);
  for (const int n : { 300, 900 })
  {
    INFO(n << " points on each outline");
    const Shape a = shapeOf(wavy(n, 0.3, 1.0, random)), b = shapeOf(wavy(n, 0.3, 1.6, random));
    const Shape ringA = shapeOf(wavy(n, 0.15, 1.0, random), { circle(n / 3, 0.3, Eigen::Vector2d(0.1, 0.0)) });
    const Shape ringB = shapeOf(wavy(n, 0.15, 1.3, random), { circle(n / 3, 0.25, Eigen::Vector2d(-0.1, 0.1)) });
    for (const auto& [source, target, name] : { std::tuple{ a, b, "wavy -> stretched wavy" },
           std::tuple{ ringA, ringB, "ring -> ring" }, std::tuple{ ringA, a, "ring -> wavy" },
           std::tuple{ b, ringB, "stretched wavy -> ring" } })
    {
      INFO(name);
      const IsomorphicMeshes meshes = mesh(source, target);
      checkMeshes(source, target, meshes);
      checkMorph(meshes);
    }
  }
}

TEST_CASE("anchors on straight and curved runs are kept and land on one vertex in both meshes", "[isomorphic]")
{
  std::mt19937 random(32);
  const Shape source = shapeOf(splitEdges(randomStar(10, 0.5, 1.0, random), 12));
  const Shape target = shapeOf(splitEdges(randomComb(3, random), 12));
  // Points inside the runs: the runs are cut at them.
  checkAnchorsLand(source, target, { 5, 40, 77 }, { 3, 50, 100 });
  checkAnchorsLand(shapeOf(wavy(800, 0.3, 1.0, random)), shapeOf(wavy(800, 0.3, 1.5, random)), { 7, 301, 555 },
    { 90, 350, 700 });
}

TEST_CASE("a point given twice is triangulated once, under its first id", "[isomorphic]")
{
  // The square's corners, its centre, then the centre and a corner again, the edges naming
  // either copy.
  for (const int copies : { 1, 2, 3 })
  {
    INFO(copies << " copies");
    Points V(5 + 2 * copies, 2);
    V.topRows<5>() << 0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5;
    for (int k = 0; k < copies; ++k)
    {
      V.row(5 + 2 * k) = V.row(4);
      V.row(6 + 2 * k) = V.row(2);
    }
    const std::vector<std::pair<int, int>> edges{ { 0, 1 }, { 1, 6 }, { 2, 3 }, { 3, 0 },
      { 0, 5 }, { 5, 2 } };
    const Triangles overlay = overlayTriangulation(V, edges);
    CHECK(V.rows() == 5 + 2 * copies); // no crossing
    REQUIRE(overlay.rows() == 4);
    CHECK(overlay.maxCoeff() == 4);
    CHECK(overlay.minCoeff() == 0);
  }
}

TEST_CASE("the overlay of two triangulations lies inside a triangle of each", "[isomorphic]")
{
  std::mt19937 random(31);
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  for (int trial = 0; trial < 5; ++trial)
  {
    // Two triangulations of the unit square with the same corners and different inner points.
    Points triangulated[2];
    Triangles triangles[2];
    Points all(4 + 2 * 20, 2);
    all.topRows<4>() << 0, 0, 1, 0, 1, 1, 0, 1;
    const std::vector<std::pair<int, int>> square{ { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 } };
    for (int s = 0; s < 2; ++s)
    {
      triangulated[s].resize(4 + 20, 2);
      triangulated[s].topRows<4>() = all.topRows<4>();
      for (int k = 0; k < 20; ++k)
      {
        triangulated[s].row(4 + k) << unit(random), unit(random);
        all.row(4 + 20 * s + k) = triangulated[s].row(4 + k);
      }
      triangles[s] = constrainedDelaunay(triangulated[s], square);
    }
    std::vector<std::pair<int, int>> edges;
    for (int s = 0; s < 2; ++s)
    {
      for (Eigen::Index t = 0; t < triangles[s].rows(); ++t)
      {
        for (int k = 0; k < 3; ++k)
        {
          auto id = [&](int v) { return v < 4 ? v : 4 + 20 * s + (v - 4); };
          edges.emplace_back(id(triangles[s](t, k)), id(triangles[s](t, (k + 1) % 3)));
        }
      }
    }
    Points V = all;
    const Triangles overlay = overlayTriangulation(V, edges);
    CHECK(V.rows() > all.rows()); // the triangulations cross
    double area = 0.0;
    int flat = 0;
    for (Eigen::Index t = 0; t < overlay.rows(); ++t)
    {
      const Eigen::Vector2d a = V.row(overlay(t, 0)), b = V.row(overlay(t, 1)), c = V.row(overlay(t, 2));
      const double signedArea = 0.5 * ((b - a)(0) * (c - a)(1) - (b - a)(1) * (c - a)(0));
      // Crossings are rounded to doubles: a sliver may come out flat, never inverted.
      REQUIRE(signedArea >= 0.0);
      flat += signedArea == 0.0 ? 1 : 0;
      area += signedArea;
      // The triangle of each triangulation holding the centroid holds all three corners.
      const Eigen::Vector2d centroid = (a + b + c) / 3.0;
      for (int s = 0; s < 2; ++s)
      {
        int holding = 0;
        for (Eigen::Index u = 0; u < triangles[s].rows(); ++u)
        {
          const Eigen::Vector2d p = triangulated[s].row(triangles[s](u, 0));
          const Eigen::Vector2d q = triangulated[s].row(triangles[s](u, 1));
          const Eigen::Vector2d r = triangulated[s].row(triangles[s](u, 2));
          auto inside = [&](const Eigen::Vector2d& x, double slack) {
            auto side = [&](const Eigen::Vector2d& m, const Eigen::Vector2d& n) {
              return (n - m)(0) * (x - m)(1) - (n - m)(1) * (x - m)(0);
            };
            return side(p, q) >= -slack && side(q, r) >= -slack && side(r, p) >= -slack;
          };
          if (inside(centroid, 0.0))
          {
            ++holding;
            CHECK((inside(a, 1e-12) && inside(b, 1e-12) && inside(c, 1e-12)));
          }
        }
        CHECK(holding >= 1);
      }
    }
    CHECK(area == Approx(1.0).epsilon(1e-12));
    CHECK(flat <= overlay.rows() / 100);
  }
}

TEST_CASE("a triangulation grown round by round is the one made at once", "[isomorphic]")
{
  // Each triangle from its smallest id on (its orientation kept), the triangles sorted.
  const auto canonical = [](const Triangles& triangles) {
    std::vector<std::array<int, 3>> sorted;
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      Eigen::Index first;
      triangles.row(t).minCoeff(&first);
      sorted.push_back({ triangles(t, first), triangles(t, (first + 1) % 3), triangles(t, (first + 2) % 3) });
    }
    std::sort(sorted.begin(), sorted.end());
    return sorted;
  };
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Regular n-gons (their corners cocircular, as the patches' n-gons are) and an L, which is not
  // convex; points strictly inside, added over a few rounds.
  for (const int corners : { 3, 6, 17, 64, 0 })
  {
    for (const int rounds : { 1, 2, 5 })
    {
      INFO(corners << " corners (0: the L), " << rounds << " rounds");
      Points boundary;
      if (corners > 0)
      {
        boundary.resize(corners, 2);
        for (int k = 0; k < corners; ++k)
        {
          boundary.row(k) << std::cos(2 * pi * k / corners), std::sin(2 * pi * k / corners);
        }
      }
      else
      {
        boundary.resize(6, 2);
        boundary << 0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2;
      }
      std::vector<std::pair<int, int>> edges;
      for (int k = 0; k < boundary.rows(); ++k)
      {
        edges.emplace_back(k, static_cast<int>((k + 1) % boundary.rows()));
      }
      // Inside: within 0.9 of the inradius (n-gon), or in one of the L's three unit squares.
      const auto inside = [&]() -> Eigen::RowVector2d {
        if (corners > 0)
        {
          const double r = 0.9 * std::cos(pi / corners) * std::sqrt(unit(random));
          const double angle = 2 * pi * unit(random);
          return { r * std::cos(angle), r * std::sin(angle) };
        }
        const int square = static_cast<int>(3 * unit(random)) % 3;
        return { (square == 1 ? 1.0 : 0.0) + 0.05 + 0.9 * unit(random),
          (square == 2 ? 1.0 : 0.0) + 0.05 + 0.9 * unit(random) };
      };
      Points V = boundary;
      std::optional<GrowingTriangulation> grown;
      for (int round = 0; round < rounds; ++round)
      {
        const Eigen::Index before = V.rows();
        V.conservativeResize(before + 10 + 20 * round, 2);
        for (Eigen::Index v = before; v < V.rows(); ++v)
        {
          V.row(v) = inside();
        }
        if (grown)
        {
          grown->insert(V);
        }
        else
        {
          grown.emplace(V, edges);
        }
        const Triangles triangles = grown->triangles();
        REQUIRE(canonical(triangles) == canonical(constrainedDelaunay(V, edges)));
        // Every point is a vertex; the triangles cover the domain.
        double area = 0.0;
        for (Eigen::Index t = 0; t < triangles.rows(); ++t)
        {
          const Eigen::RowVector2d ab = V.row(triangles(t, 1)) - V.row(triangles(t, 0));
          const Eigen::RowVector2d ac = V.row(triangles(t, 2)) - V.row(triangles(t, 0));
          area += 0.5 * (ab(0) * ac(1) - ab(1) * ac(0));
        }
        CHECK(area == Approx(std::abs(polygonArea(boundary))).epsilon(1e-12));
        CHECK(triangles.rows() == 2 * V.rows() - boundary.rows() - 2);
      }
    }
  }
}

TEST_CASE("optimization raises the smallest angle of star-shaped and comb-shaped pairs", "[isomorphic]")
{
  // Sharper than 15 degrees is common between such different shapes within the point budget;
  // the optimization must never lose angle and must lift nearly all pairs well clear of slivers
  // (Laplacian smoothing and flips alone left 2 degrees, and 8 degrees in under a third; with a
  // compass search on the angle too, 4.9 degrees, and 15 degrees in 12 of the 56 pairs; with
  // the boundary points of the other shape fixed where the arc length put them, 6.2 degrees).
  const auto shapes = sampleShapes();
  int pairs = 0, clear = 0, reached = 0;
  for (size_t i = 0; i < shapes.size(); ++i)
  {
    for (size_t j = 0; j < shapes.size(); ++j)
    {
      if (i == j)
      {
        continue;
      }
      INFO(shapes[i].first << " -> " << shapes[j].first);
      IsomorphicMeshOptions options;
      IsomorphicMeshes optimized, unoptimized;
      REQUIRE(buildIsomorphicMeshes(shapes[i].second, shapes[j].second, options, optimized).ok);
      options.optimize = false;
      REQUIRE(buildIsomorphicMeshes(shapes[i].second, shapes[j].second, options, unoptimized).ok);
      const double smallest = std::min(optimized.sourceMinimumAngle, optimized.targetMinimumAngle);
      CHECK(smallest >= std::min(unoptimized.sourceMinimumAngle, unoptimized.targetMinimumAngle));
      CHECK(smallest >= 6.5);
      ++pairs;
      clear += smallest >= 8.0 ? 1 : 0;
      reached += smallest >= 15.0 ? 1 : 0;
    }
  }
  CHECK(10 * clear >= 9 * pairs);
  CHECK(3 * reached >= pairs);
}

TEST_CASE("a spiral against a disc is cut across its arm to stay within the point budget",
  "[isomorphic][slow]")
{
  // Two turns of a spiral arm, 240 points, against a disc of 60: across the arm the spiral's
  // sides are close, in the disc the points they correspond to are not. Chords across
  // bottlenecks of both shapes leave the spiral whole, its map onto the disc crowds, and its
  // meshes took 1.5 times the point budget; cut across the arm where it is a bottleneck of the
  // spiral alone, they are within it.
  constexpr int perSide = 120;
  Points spiral(2 * perSide, 2);
  for (int k = 0; k < perSide; ++k)
  {
    const double outer = 4.0 * pi * k / (perSide - 1), inner = 4.0 * pi * (perSide - 1 - k) / (perSide - 1);
    const double outerRadius = 1.0 + 0.3 * outer, innerRadius = 0.8 * (1.0 + 0.3 * inner) + 0.15;
    spiral.row(k) << outerRadius * std::cos(outer), outerRadius * std::sin(outer);
    spiral.row(perSide + k) << innerRadius * std::cos(inner), innerRadius * std::sin(inner);
  }
  const Shape source = shapeOf(spiral), target = shapeOf(circle(60, 5.0));
  const IsomorphicMeshes meshes = mesh(source, target);
  checkMeshes(source, target, meshes);
  CHECK(std::set<int>(meshes.patchIds.begin(), meshes.patchIds.end()).size() > 1);
  // The second meshing is the same on one thread as on two.
  IsomorphicMeshOptions oneThread;
  oneThread.threads = 1;
  IsomorphicMeshes alone;
  REQUIRE(buildIsomorphicMeshes(source, target, oneThread, alone).ok);
  CHECK(alone.source == meshes.source);
  CHECK(alone.target == meshes.target);
  CHECK(alone.triangles == meshes.triangles);
}

TEST_CASE("a requested density finer than the input points splits long boundary edges", "[isomorphic]")
{
  // A square given by its 4 corners against a triangle given by its 3, at edges of a twentieth
  // and a fortieth of the square's side: interior points that fine beside the unsplit sides made
  // slivers along them (13.6 degrees at one of the two). Split in both shapes alike, the sides
  // keep their triangles well shaped.
  Points triangle(3, 2);
  triangle << 0.0, 0.0, 2.0, 0.0, 1.0, 1.6;
  const Shape source = shapeOf(circle(4, std::sqrt(2.0))), target = shapeOf(triangle);
  for (const double length : { 0.1, 0.05 })
  {
    INFO("target edge length " << length);
    IsomorphicMeshOptions fine;
    fine.targetEdgeLength = length;
    IsomorphicMeshes meshes;
    REQUIRE(buildIsomorphicMeshes(source, target, fine, meshes).ok);
    checkMeshes(source, target, meshes, false);
    CHECK(std::min(meshes.sourceMinimumAngle, meshes.targetMinimumAngle) >= 15.0);
  }
}

TEST_CASE("a finer requested density keeps the automatic density's angles", "[isomorphic][slow]")
{
  // Split into four, a triangle keeps its shape: at 0.3 times the automatic spacing the meshes
  // are the automatic ones subdivided (then optimized again), about as sharp as they were.
  // Direct meshes of stars and combs at that spacing had lost up to four fifths of their
  // smallest angle (12.7 -> 2.4 degrees).
  const auto shapes = sampleShapes();
  for (size_t i = 2; i < shapes.size(); ++i)
  {
    const size_t j = 2 + (i - 1) % (shapes.size() - 2); // the next star or comb
    INFO(shapes[i].first << " -> " << shapes[j].first);
    IsomorphicMeshes automatic, fine;
    REQUIRE(buildIsomorphicMeshes(shapes[i].second, shapes[j].second, {}, automatic).ok);
    IsomorphicMeshOptions options;
    options.targetEdgeLength = 0.3 * meanEdgeLength(automatic.source, automatic.triangles);
    REQUIRE(buildIsomorphicMeshes(shapes[i].second, shapes[j].second, options, fine).ok);
    checkMeshes(shapes[i].second, shapes[j].second, fine, false);
    CHECK(fine.source.rows() > 5 * automatic.source.rows());
    // The automatic triangles split into four, level after level (flips keep the count).
    Eigen::Index splitCount = automatic.triangles.rows();
    while (splitCount < fine.triangles.rows())
    {
      splitCount *= 4;
    }
    CHECK(splitCount == fine.triangles.rows());
    CHECK(1.25 * std::min(fine.sourceMinimumAngle, fine.targetMinimumAngle) >=
      std::min(automatic.sourceMinimumAngle, automatic.targetMinimumAngle));
  }
}

TEST_CASE("a requested density has no point budget", "[isomorphic]")
{
  // The budget is the automatic density's aim; finer meshes asked for exceed it by design.
  const Shape source = shapeOf(circle(24, 1.0)), target = shapeOf(circle(24, 1.5));
  IsomorphicMeshOptions fine;
  fine.targetEdgeLength = 0.05;
  IsomorphicMeshes meshes;
  REQUIRE(buildIsomorphicMeshes(source, target, fine, meshes).ok);
  CHECK(meshes.source.rows() > 2 * (24 + 24));
  CHECK(meshes.pointBudget == 0);
}
