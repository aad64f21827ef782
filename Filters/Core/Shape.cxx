#include "Shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace strainmorph
{
namespace
{
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a(0) * b(1) - a(1) * b(0);
}

/// Whether every point of loop lies on the line through its first point and the point farthest
/// from it (within 1e-12 of the loop's size).
bool collinear(const Points& loop)
{
  Eigen::Index farthest = 0;
  (loop.rowwise() - loop.row(0)).rowwise().squaredNorm().maxCoeff(&farthest);
  const Eigen::Vector2d origin = loop.row(0), direction = loop.row(farthest).transpose() - origin;
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
  {
    if (std::abs(cross(loop.row(i).transpose() - origin, direction)) > 1e-12 * direction.squaredNorm())
    {
      return false;
    }
  }
  return true;
}

/// Whether closed segments pq and rs share a point.
bool segmentsIntersect(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
  const Eigen::Vector2d& s)
{
  const double d1 = cross(q - p, r - p);
  const double d2 = cross(q - p, s - p);
  const double d3 = cross(s - r, p - r);
  const double d4 = cross(s - r, q - r);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
  {
    return true;
  }
  auto onSegment = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return std::min(a(0), b(0)) <= c(0) && c(0) <= std::max(a(0), b(0)) &&
      std::min(a(1), b(1)) <= c(1) && c(1) <= std::max(a(1), b(1));
  };
  return (d1 == 0 && onSegment(p, q, r)) || (d2 == 0 && onSegment(p, q, s)) ||
    (d3 == 0 && onSegment(r, s, p)) || (d4 == 0 && onSegment(r, s, q));
}

struct Segment
{
  Eigen::Vector2d a, b;
  int loop, index;
};

/// Finds two boundary edges that cross or touch, other than neighbours sharing their common
/// vertex. Uses a uniform grid so that shapes of thousands of points stay fast.
bool findIntersection(const Shape& shape, int& loopA, int& edgeA, int& loopB, int& edgeB)
{
  std::vector<Segment> segments;
  Eigen::Vector2d lo = shape.loops[0].colwise().minCoeff();
  Eigen::Vector2d hi = shape.loops[0].colwise().maxCoeff();
  for (size_t l = 0; l < shape.loops.size(); ++l)
  {
    const Points& loop = shape.loops[l];
    lo = lo.cwiseMin(loop.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(loop.colwise().maxCoeff().transpose());
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      segments.push_back({ loop.row(i), loop.row((i + 1) % loop.rows()), static_cast<int>(l),
        static_cast<int>(i) });
    }
  }
  const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(segments.size()))));
  const Eigen::Vector2d size = ((hi - lo) / cells).cwiseMax(1e-300);
  std::vector<std::vector<int>> grid(static_cast<size_t>(cells * cells));
  auto cellOf = [&](const Eigen::Vector2d& p, int axis) {
    return std::clamp(static_cast<int>((p(axis) - lo(axis)) / size(axis)), 0, cells - 1);
  };
  for (size_t s = 0; s < segments.size(); ++s)
  {
    const Segment& seg = segments[s];
    for (int x = cellOf(seg.a.cwiseMin(seg.b), 0); x <= cellOf(seg.a.cwiseMax(seg.b), 0); ++x)
    {
      for (int y = cellOf(seg.a.cwiseMin(seg.b), 1); y <= cellOf(seg.a.cwiseMax(seg.b), 1); ++y)
      {
        for (const int other : grid[x * cells + y])
        {
          const Segment& o = segments[other];
          const int n = static_cast<int>(shape.loops[seg.loop].rows());
          const bool neighbours = o.loop == seg.loop &&
            ((o.index + 1) % n == seg.index || (seg.index + 1) % n == o.index);
          if (neighbours)
          {
            // Adjacent edges meet at their shared vertex; they must not overlap beyond it.
            const Eigen::Vector2d shared = (o.index + 1) % n == seg.index ? seg.a : seg.b;
            const Eigen::Vector2d u = (seg.a == shared ? seg.b : seg.a) - shared;
            const Eigen::Vector2d v = (o.a == shared ? o.b : o.a) - shared;
            if (n > 2 && std::abs(cross(u, v)) <= 1e-14 * u.norm() * v.norm() && u.dot(v) > 0)
            {
              loopA = seg.loop, edgeA = seg.index, loopB = o.loop, edgeB = o.index;
              return true;
            }
            continue;
          }
          if (segmentsIntersect(seg.a, seg.b, o.a, o.b))
          {
            loopA = seg.loop, edgeA = seg.index, loopB = o.loop, edgeB = o.index;
            return true;
          }
        }
        grid[x * cells + y].push_back(static_cast<int>(s));
      }
    }
  }
  return false;
}
} // namespace

bool isSimple(const Points& loop)
{
  Shape shape;
  shape.loops = { loop };
  return !loopsIntersect(shape);
}

bool loopsIntersect(const Shape& shape)
{
  int loopA, edgeA, loopB, edgeB;
  return findIntersection(shape, loopA, edgeA, loopB, edgeB);
}

double polygonArea(const Points& loop)
{
  double twice = 0.0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
  {
    const Eigen::Index j = (i + 1) % loop.rows();
    twice += loop(i, 0) * loop(j, 1) - loop(j, 0) * loop(i, 1);
  }
  return 0.5 * twice;
}

double polygonPerimeter(const Points& loop)
{
  double length = 0.0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
  {
    length += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  }
  return length;
}

std::vector<double> arcParameters(const Points& loop, Eigen::Index start)
{
  const Eigen::Index n = loop.rows();
  std::vector<double> s(static_cast<size_t>(n));
  double length = 0.0;
  for (Eigen::Index k = 0; k < n; ++k)
  {
    s[k] = length;
    length += (loop.row((start + k + 1) % n) - loop.row((start + k) % n)).norm();
  }
  for (double& value : s)
  {
    value /= length;
  }
  return s;
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - a - t * d).norm();
}

bool insidePolygon(const Points& loop, const Eigen::Vector2d& p)
{
  bool inside = false;
  for (Eigen::Index i = 0, j = loop.rows() - 1; i < loop.rows(); j = i++)
  {
    const double yi = loop(i, 1), yj = loop(j, 1);
    if ((yi > p(1)) != (yj > p(1)))
    {
      const double x = loop(j, 0) + (p(1) - yj) * (loop(i, 0) - loop(j, 0)) / (yi - yj);
      inside = inside != (p(0) < x);
    }
  }
  return inside;
}

bool insideShape(const Shape& shape, const Eigen::Vector2d& p)
{
  bool inside = false;
  for (const Points& loop : shape.loops)
  {
    inside = inside != insidePolygon(loop, p);
  }
  return inside;
}

Status normalizeShape(Shape& shape, const char* name)
{
  std::ostringstream message;
  message << "the " << name << " shape ";
  if (shape.loops.empty())
  {
    message << "has no boundary loop";
    return Status::failure(message.str());
  }
  shape.anchors.resize(shape.loops.size());
  int zeroArea = -1; // the first loop of zero area whose points do not lie on one line
  for (size_t l = 0; l < shape.loops.size(); ++l)
  {
    Points& loop = shape.loops[l];
    std::vector<int>& anchors = shape.anchors[l];
    if (anchors.empty())
    {
      anchors.assign(static_cast<size_t>(loop.rows()), -1);
    }
    if (!loop.allFinite())
    {
      message << "has a non-finite coordinate in loop " << l;
      return Status::failure(message.str());
    }
    if (loop.rows() < 3)
    {
      message << "loop " << l << " has fewer than 3 distinct points";
      return Status::failure(message.str());
    }
    const double scale = boundingBoxDiagonal(loop);
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      if ((loop.row(i) - loop.row((i + 1) % loop.rows())).norm() <= 1e-12 * scale)
      {
        message << "loop " << l << " repeats point " << i << " (consecutive points coincide)";
        return Status::failure(message.str());
      }
    }
    if (std::abs(polygonArea(loop)) <= 1e-12 * scale * scale)
    {
      if (collinear(loop))
      {
        message << "loop " << l << " has zero area (its points lie on one line)";
        return Status::failure(message.str());
      }
      // Else it crosses itself (a bow tie), which the intersection check names.
      zeroArea = zeroArea < 0 ? static_cast<int>(l) : zeroArea;
    }
  }
  int loopA = 0, edgeA = 0, loopB = 0, edgeB = 0;
  if (findIntersection(shape, loopA, edgeA, loopB, edgeB))
  {
    message << (loopA == loopB ? "boundary intersects itself" : "has loops that touch or cross")
            << ": edge " << edgeA << " of loop " << loopA << " meets edge " << edgeB << " of loop "
            << loopB;
    return Status::failure(message.str());
  }
  if (zeroArea >= 0)
  {
    message << "loop " << zeroArea << " has zero area";
    return Status::failure(message.str());
  }
  // The outer loop is the one of largest area; the others must lie inside it, not in each other.
  size_t outer = 0;
  for (size_t l = 1; l < shape.loops.size(); ++l)
  {
    if (std::abs(polygonArea(shape.loops[l])) > std::abs(polygonArea(shape.loops[outer])))
    {
      outer = l;
    }
  }
  std::swap(shape.loops[0], shape.loops[outer]);
  std::swap(shape.anchors[0], shape.anchors[outer]);
  // Messages name loops as the input numbers them (the swap moved two of them).
  const auto inputLoop = [outer](size_t l) { return l == 0 ? outer : l == outer ? 0 : l; };
  for (size_t h = 1; h < shape.loops.size(); ++h)
  {
    const Eigen::Vector2d p = shape.loops[h].row(0);
    if (!insidePolygon(shape.loops[0], p))
    {
      message << "has more than one piece: loop " << inputLoop(h)
              << " lies outside its outer loop (loop " << inputLoop(0)
              << ", the largest), not inside it as a hole (mesh each piece on its own)";
      return Status::failure(message.str());
    }
    for (size_t other = 1; other < shape.loops.size(); ++other)
    {
      if (other != h && insidePolygon(shape.loops[other], p))
      {
        message << "has loop " << inputLoop(h) << " inside loop " << inputLoop(other)
                << ", a hole: a piece inside a hole makes the shape more than one region "
                   "(mesh each region on its own)";
        return Status::failure(message.str());
      }
    }
  }
  for (size_t l = 0; l < shape.loops.size(); ++l)
  {
    const bool counterClockwise = polygonArea(shape.loops[l]) > 0;
    if (counterClockwise != (l == 0))
    {
      Points& loop = shape.loops[l];
      loop = loop.colwise().reverse().eval();
      std::reverse(shape.anchors[l].begin(), shape.anchors[l].end());
    }
  }
  // Inner anchors: inside, not on the boundary or on each other (relative to the shape's size).
  const double size = boundingBoxDiagonal(shape.loops[0]);
  if (shape.innerAnchorIds.size() != static_cast<size_t>(shape.innerAnchors.rows()))
  {
    message << "has " << shape.innerAnchors.rows() << " inner anchor points but "
            << shape.innerAnchorIds.size() << " inner anchor ids";
    return Status::failure(message.str());
  }
  for (Eigen::Index a = 0; a < shape.innerAnchors.rows(); ++a)
  {
    const Eigen::Vector2d p = shape.innerAnchors.row(a);
    double clearance = std::numeric_limits<double>::infinity();
    for (const Points& loop : shape.loops)
    {
      for (Eigen::Index i = 0; i < loop.rows(); ++i)
      {
        clearance = std::min(clearance,
          segmentDistance(p, loop.row(i), loop.row((i + 1) % loop.rows())));
      }
    }
    if (!p.allFinite() || !insideShape(shape, p) || clearance <= 1e-9 * size)
    {
      message << "has an inner anchor outside the shape (AnchorId " << shape.innerAnchorIds[a]
              << (p.allFinite() ? ")" : ", non-finite coordinate)");
      return Status::failure(message.str());
    }
    for (Eigen::Index b = 0; b < a; ++b)
    {
      if ((shape.innerAnchors.row(b) - shape.innerAnchors.row(a)).norm() <= 1e-9 * size)
      {
        message << "has two inner anchors at the same point (AnchorId " << shape.innerAnchorIds[b]
                << " and " << shape.innerAnchorIds[a] << ")";
        return Status::failure(message.str());
      }
    }
  }
  return Status::success();
}
} // namespace strainmorph
