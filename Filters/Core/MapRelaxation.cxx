#include "MapRelaxation.h"

#include "SparseCholesky.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
/// Sufficient decrease of the line search (Armijo), and its halvings before it gives up.
constexpr double sufficientDecrease = 1e-4;
constexpr int halvings = 30;
/// A step goes at most this fraction of the way to the first triangle reaching the minimum area.
constexpr double stepToBarrier = 0.8;

double area(const Points& V, const Eigen::Vector3i& t)
{
  const Eigen::RowVector2d u = V.row(t(1)) - V.row(t(0)), v = V.row(t(2)) - V.row(t(0));
  return 0.5 * (u(0) * v(1) - u(1) * v(0));
}

/// One triangle's reference data: d vec(J) / d (its 6 coordinates), a 4 by 6 matrix with
/// vec(J) = (J00, J01, J10, J11), and its reference area.
struct Element
{
  Eigen::Matrix<double, 4, 6> jacobian;
  double area;
};

Element element(const Points& R, const Eigen::Vector3i& t)
{
  Eigen::Matrix2d edges;
  edges.col(0) = (R.row(t(1)) - R.row(t(0))).transpose();
  edges.col(1) = (R.row(t(2)) - R.row(t(0))).transpose();
  const Eigen::Matrix2d B = edges.inverse();
  // J = [x1 - x0, x2 - x0] B: J(r, c) = sum over corners k of x_k(r) G(k, c).
  Eigen::Matrix<double, 3, 2> G;
  G.row(1) = B.row(0);
  G.row(2) = B.row(1);
  G.row(0) = -B.row(0) - B.row(1);
  Element e{ Eigen::Matrix<double, 4, 6>::Zero(), 0.5 * edges.determinant() };
  for (int k = 0; k < 3; ++k)
  {
    for (int r = 0; r < 2; ++r)
    {
      for (int c = 0; c < 2; ++c)
      {
        e.jacobian(2 * r + c, 2 * k + r) = G(k, c);
      }
    }
  }
  return e;
}

/// The corner coordinates of triangle t, in the order of Element::jacobian's columns.
Eigen::Matrix<double, 6, 1> cornerCoordinates(const Points& V, const Eigen::Vector3i& t)
{
  Eigen::Matrix<double, 6, 1> x;
  x << V(t(0), 0), V(t(0), 1), V(t(1), 0), V(t(1), 1), V(t(2), 0), V(t(2), 1);
  return x;
}

double totalEnergy(const std::vector<Element>& elements, const Points& V,
  const std::vector<Eigen::Vector3i>& triangles, double minimumArea)
{
  double sum = 0.0;
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    if (!(area(V, triangles[t]) > minimumArea))
    {
      return std::numeric_limits<double>::infinity();
    }
    sum += elements[t].area *
      symmetricDirichletTerms(
        elements[t].jacobian * cornerCoordinates(V, triangles[t]), nullptr, nullptr);
  }
  return sum;
}

/// The largest alpha such that every triangle of V + alpha dV keeps an area above minimumArea
/// (infinite when none ever reaches it).
double stepToMinimumArea(const Points& V, const Points& dV, const std::vector<Eigen::Vector3i>& triangles,
  double minimumArea)
{
  double largest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : triangles)
  {
    // 2 area(alpha) - 2 minimumArea = c0 + c1 alpha + c2 alpha^2.
    const Eigen::RowVector2d a = V.row(t(1)) - V.row(t(0)), b = V.row(t(2)) - V.row(t(0));
    const Eigen::RowVector2d da = dV.row(t(1)) - dV.row(t(0)), db = dV.row(t(2)) - dV.row(t(0));
    const auto cross = [](const Eigen::RowVector2d& u, const Eigen::RowVector2d& v) {
      return u(0) * v(1) - u(1) * v(0);
    };
    const double c0 = cross(a, b) - 2.0 * minimumArea;
    const double c1 = cross(a, db) + cross(da, b);
    const double c2 = cross(da, db);
    double root = std::numeric_limits<double>::infinity();
    if (std::abs(c2) > 1e-14 * (std::abs(c1) + std::abs(c0)))
    {
      const double discriminant = c1 * c1 - 4.0 * c2 * c0;
      if (discriminant >= 0.0)
      {
        const double s = std::sqrt(discriminant);
        for (const double r : { (-c1 - s) / (2.0 * c2), (-c1 + s) / (2.0 * c2) })
        {
          root = r > 0.0 ? std::min(root, r) : root;
        }
      }
    }
    else if (c1 < 0.0)
    {
      root = -c0 / c1;
    }
    largest = std::min(largest, root);
  }
  return largest;
}
} // namespace

double symmetricDirichletTerms(
  const Eigen::Vector4d& j, Eigen::Vector4d* gradient, Eigen::Matrix4d* hessian)
{
  const double d = j(0) * j(3) - j(1) * j(2);
  const double n = j.squaredNorm();
  const double value = symmetricDirichletDensity(n, d);
  if (gradient && !std::isfinite(value))
  {
    // No derivatives where J folds; the relaxation never asks there (every step keeps the
    // areas).
    gradient->setZero();
    hessian->setZero();
  }
  else if (gradient)
  {
    const Eigen::Vector4d g(j(3), -j(2), -j(1), j(0)); // d det / d j
    *gradient = 2.0 * (1.0 + 1.0 / (d * d)) * j - 2.0 * n / (d * d * d) * g;
    Eigen::Matrix4d determinantHessian = Eigen::Matrix4d::Zero();
    determinantHessian(0, 3) = determinantHessian(3, 0) = 1.0;
    determinantHessian(1, 2) = determinantHessian(2, 1) = -1.0;
    *hessian = 2.0 * (1.0 + 1.0 / (d * d)) * Eigen::Matrix4d::Identity() -
      4.0 / (d * d * d) * (j * g.transpose() + g * j.transpose()) +
      6.0 * n / (d * d * d * d) * g * g.transpose() - 2.0 * n / (d * d * d) * determinantHessian;
    // Made positive semi-definite in closed form (Smith, De Goes and Kim, "Analytic
    // Eigensystems for Isotropic Distortion Energies", 2019): of the density's four modes,
    // J = U diag(s1, s2) V^T, only the twist U [0 -1; 1 0] V^T = R90 Q (Q the rotation of J's
    // polar decomposition) can have a negative eigenvalue, 2 - 2 (s1^2 - s1 s2 + s2^2) /
    // (s1 s2)^3; the scalings' are 2 + 6 / s^4, the flip's 2 + 2 (s1^2 + s1 s2 + s2^2) /
    // (s1 s2)^3.
    const double twistEigenvalue = 2.0 - 2.0 * (n - d) / (d * d * d);
    if (twistEigenvalue < 0.0)
    {
      const double angle = std::atan2(j(2) - j(1), j(0) + j(3));
      const Eigen::Vector4d twist =
        Eigen::Vector4d(-std::sin(angle), -std::cos(angle), std::cos(angle), -std::sin(angle)) /
        std::sqrt(2.0);
      *hessian -= twistEigenvalue * twist * twist.transpose();
    }
  }
  return value;
}

namespace
{
/// Each unknown's slot for the 2 x 2 block factorization (BlockCholesky): a vertex's unknowns
/// (firstUnknown, unknownCount) make one block, the blocks in a fill-reducing order of the graph
/// of the moving vertices that share a triangle.
std::vector<int> blockSlots(const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<int>& firstUnknown, const std::vector<int>& unknownCount, int unknowns)
{
  std::vector<int> blockOf(firstUnknown.size(), -1);
  int blocks = 0;
  for (size_t v = 0; v < firstUnknown.size(); ++v)
  {
    blockOf[v] = unknownCount[v] > 0 ? blocks++ : -1;
  }
  std::vector<Eigen::Triplet<double>> edges;
  edges.reserve(triangles.size() * 6 + static_cast<size_t>(blocks));
  for (int b = 0; b < blocks; ++b)
  {
    edges.emplace_back(b, b, 1.0);
  }
  for (const Eigen::Vector3i& t : triangles)
  {
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        const int a = blockOf[t(i)], b = blockOf[t(j)];
        if (a >= 0 && b >= 0 && a > b)
        {
          edges.emplace_back(a, b, 1.0);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> graph(blocks, blocks);
  graph.setFromTriplets(edges.begin(), edges.end());
  const std::vector<int> position = fillReducingOrder(graph);
  std::vector<int> slots(static_cast<size_t>(unknowns));
  for (size_t v = 0; v < firstUnknown.size(); ++v)
  {
    for (int k = 0; k < unknownCount[v]; ++k)
    {
      slots[firstUnknown[v] + k] = 2 * position[blockOf[v]] + k;
    }
  }
  return slots;
}
} // namespace

MapRelaxationResult relaxMap(const Points& R, Points& V, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned, const std::vector<Eigen::Vector2d>& slideDirection,
  double minimumArea, int maximumIterations, double tolerance)
{
  MapRelaxationResult result;
  const Eigen::Index vertexCount = V.rows();
  // Each vertex's unknowns: two for a free one, one along its line for a sliding one.
  std::vector<int> firstUnknown(static_cast<size_t>(vertexCount), -1);
  std::vector<int> unknownCount(static_cast<size_t>(vertexCount), 0);
  int unknowns = 0;
  for (Eigen::Index v = 0; v < vertexCount; ++v)
  {
    const bool slides = !slideDirection.empty() && slideDirection[v].squaredNorm() > 0.0;
    unknownCount[v] = !pinned[v] ? 2 : slides ? 1 : 0;
    firstUnknown[v] = unknowns;
    unknowns += unknownCount[v];
  }
  std::vector<Element> elements;
  elements.reserve(triangles.size());
  double referenceArea = 0.0, movingArea = 0.0;
  for (const Eigen::Vector3i& t : triangles)
  {
    elements.push_back(element(R, t));
    referenceArea += elements.back().area;
    movingArea += area(V, t);
  }
  // V scaled to R's area, so that a similarity is the minimum.
  const double scale = std::sqrt(referenceArea / movingArea);
  Points X = scale * V;
  const double scaledMinimumArea = scale * scale * minimumArea;
  const double unit = 4.0 * referenceArea;
  double energy = totalEnergy(elements, X, triangles, scaledMinimumArea);
  result.initialEnergy = result.energy = energy / unit;
  if (unknowns == 0 || !std::isfinite(energy))
  {
    result.converged = unknowns == 0;
    return result;
  }
  // d position / d unknown: the axes for a free vertex, the line for a sliding one.
  const auto basis = [&](int v, int k) -> Eigen::Vector2d {
    return unknownCount[v] == 2 ? Eigen::Vector2d::Unit(k) : slideDirection[v];
  };
  // The Hessian's lower triangle, factorized in 2 x 2 blocks (its pattern analysed once).
  SparseCholesky factorization(
    blockSlots(triangles, firstUnknown, unknownCount, unknowns), nullptr, FactorPrecision::Double);
  for (result.iterations = 0; result.iterations < maximumIterations;)
  {
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(unknowns);
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(triangles.size() * 21);
    for (size_t t = 0; t < triangles.size(); ++t)
    {
      const Element& e = elements[t];
      Eigen::Vector4d g;
      Eigen::Matrix4d H;
      symmetricDirichletTerms(e.jacobian * cornerCoordinates(X, triangles[t]), &g, &H);
      const Eigen::Matrix<double, 6, 1> localGradient = e.area * e.jacobian.transpose() * g;
      const Eigen::Matrix<double, 6, 6> localHessian = e.area * e.jacobian.transpose() * H * e.jacobian;
      for (int a = 0; a < 3; ++a)
      {
        const int va = triangles[t](a);
        for (int ka = 0; ka < unknownCount[va]; ++ka)
        {
          const Eigen::Vector2d ba = basis(va, ka);
          gradient(firstUnknown[va] + ka) += ba.dot(localGradient.segment<2>(2 * a));
          for (int b = 0; b < 3; ++b)
          {
            const int vb = triangles[t](b);
            for (int kb = 0; kb < unknownCount[vb]; ++kb)
            {
              if (firstUnknown[va] + ka >= firstUnknown[vb] + kb)
              {
                entries.emplace_back(firstUnknown[va] + ka, firstUnknown[vb] + kb,
                  ba.dot(localHessian.block<2, 2>(2 * a, 2 * b) * basis(vb, kb)));
              }
            }
          }
        }
      }
    }
    Eigen::SparseMatrix<double> hessian(unknowns, unknowns);
    hessian.setFromTriplets(entries.begin(), entries.end());
    // A little of the diagonal keeps the projected Hessian definite.
    double trace = 0.0;
    for (int i = 0; i < unknowns; ++i)
    {
      trace += hessian.coeff(i, i);
    }
    for (int i = 0; i < unknowns; ++i)
    {
      hessian.coeffRef(i, i) += 1e-9 * trace / unknowns;
    }
    if (!factorization.factorize(hessian))
    {
      break;
    }
    const Eigen::VectorXd step = factorization.solve(hessian, -gradient);
    Points dX = Points::Zero(vertexCount, 2);
    for (Eigen::Index v = 0; v < vertexCount; ++v)
    {
      for (int k = 0; k < unknownCount[v]; ++k)
      {
        dX.row(v) += step(firstUnknown[v] + k) * basis(static_cast<int>(v), k).transpose();
      }
    }
    const double slope = gradient.dot(step);
    if (!(slope < 0.0))
    {
      result.converged = true; // the projected Hessian is definite: no descent means no gradient
      break;
    }
    double alpha = std::min(1.0, stepToBarrier * stepToMinimumArea(X, dX, triangles, scaledMinimumArea));
    double trial = std::numeric_limits<double>::infinity();
    int halving = 0;
    for (; halving < halvings; ++halving, alpha *= 0.5)
    {
      trial = totalEnergy(elements, X + alpha * dX, triangles, scaledMinimumArea);
      if (trial <= energy + sufficientDecrease * alpha * slope)
      {
        break;
      }
    }
    if (halving == halvings)
    {
      break;
    }
    X += alpha * dX;
    ++result.iterations;
    const double decrease = energy - trial;
    energy = trial;
    if (decrease < tolerance * energy)
    {
      result.converged = true;
      break;
    }
  }
  // Only the moved vertices are written back: the others keep their exact positions.
  for (Eigen::Index v = 0; v < vertexCount; ++v)
  {
    if (unknownCount[v] > 0)
    {
      V.row(v) = X.row(v) / scale;
    }
  }
  result.energy = energy / unit;
  return result;
}
} // namespace strainmorph
