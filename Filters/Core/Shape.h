/**
 * @file Shape.h
 * @brief A planar shape given by its boundary loops, and checks that it is one.
 */
#ifndef strainmorph_Shape_h
#define strainmorph_Shape_h

#include "Mesh.h"
#include "Status.h"

#include <vector>

namespace strainmorph
{
/// A shape: loop 0 is the outer boundary, the other loops are holes.
struct Shape
{
  /// Each loop #P by 2, first point not repeated.
  std::vector<Points> loops;
  /// For each loop and point, its anchor id (>= 0) or -1. Empty vectors mean no anchors.
  std::vector<std::vector<int>> anchors;
  /// #A by 2 anchor points inside the shape, and their anchor ids (>= 0).
  Points innerAnchors = Points(0, 2);
  std::vector<int> innerAnchorIds;
};

/// Signed area of a closed polygon (> 0 counter-clockwise).
double polygonArea(const Points& loop);

/// Perimeter of a closed polygon.
double polygonPerimeter(const Points& loop);

/// Cumulative arc length at each point of a closed loop, normalized to [0, 1), from point start.
std::vector<double> arcParameters(const Points& loop, Eigen::Index start);

/// Distance from p to the segment ab.
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// Whether the closed polygon loop is simple: no two edges cross or touch, other than
/// neighbours at their common point.
bool isSimple(const Points& loop);

/// Whether two edges of shape's loops (of one loop or of two) cross or touch, other than
/// neighbours at their common point.
bool loopsIntersect(const Shape& shape);

/// Whether p lies strictly inside the closed polygon loop (even-odd rule).
bool insidePolygon(const Points& loop, const Eigen::Vector2d& p);

/// Whether p lies inside shape: inside an odd number of its loops (so inside the outer loop and
/// outside every hole, whatever the order of the loops).
bool insideShape(const Shape& shape, const Eigen::Vector2d& p);

/// Checks a shape (named name in messages): at least 3 distinct points per loop, finite
/// coordinates, no repeated points, loops simple and not touching each other, holes inside the
/// outer loop and not nested, inner anchors finite, strictly inside the shape (clear of its
/// boundary) and apart. Then orients the outer loop counter-clockwise and holes clockwise
/// (reversing anchors with their points).
Status normalizeShape(Shape& shape, const char* name);
} // namespace strainmorph

#endif
