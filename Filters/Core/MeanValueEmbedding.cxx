#include "MeanValueEmbedding.h"

#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>

namespace strainmorph
{
Points meanValueEmbedding(const Points& V, const Triangles& T, const std::vector<int>& boundary)
{
  constexpr double pi = 3.14159265358979323846;
  const Eigen::Index n = V.rows();
  std::vector<int> boundaryIndex(static_cast<size_t>(n), -1);
  for (size_t k = 0; k < boundary.size(); ++k)
  {
    boundaryIndex[boundary[k]] = static_cast<int>(k);
  }
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
  std::vector<double> diagonal(static_cast<size_t>(n), 0.0);
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    for (int corner = 0; corner < 3; ++corner)
    {
      const int i = T(t, corner), j = T(t, (corner + 1) % 3), k = T(t, (corner + 2) % 3);
      if (boundaryIndex[i] >= 0)
      {
        continue;
      }
      const Eigen::Vector2d a = V.row(j) - V.row(i);
      const Eigen::Vector2d b = V.row(k) - V.row(i);
      const double angle = std::atan2(std::abs(a(0) * b(1) - a(1) * b(0)), a.dot(b));
      const double half = std::tan(0.5 * angle);
      for (const auto& [other, length] : { std::pair{ j, a.norm() }, std::pair{ k, b.norm() } })
      {
        const double w = half / length;
        diagonal[i] += w;
        entries.emplace_back(static_cast<int>(i), other, -w);
      }
    }
  }
  for (Eigen::Index v = 0; v < n; ++v)
  {
    entries.emplace_back(static_cast<int>(v), static_cast<int>(v),
      boundaryIndex[v] >= 0 ? 1.0 : diagonal[v]);
    if (boundaryIndex[v] >= 0)
    {
      const double angle = 2.0 * pi * boundaryIndex[v] / boundary.size();
      rhs.row(v) << std::cos(angle), std::sin(angle);
    }
  }
  // Boundary rows are identities; drop their couplings so those rows hold fixed positions.
  entries.erase(std::remove_if(entries.begin(), entries.end(),
                  [&](const Eigen::Triplet<double>& e) {
                    return boundaryIndex[e.row()] >= 0 && e.row() != e.col();
                  }),
    entries.end());
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(A);
  const Eigen::MatrixXd solution = solver.solve(rhs);
  Points embedded(n, 2);
  embedded = solution;
  return embedded;
}

TriangleLocator::TriangleLocator(const Points& P, const Triangles& T)
  : Positions(P)
  , Faces(T)
{
  Low = P.colwise().minCoeff();
  const Eigen::Vector2d high = P.colwise().maxCoeff();
  Cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(T.rows()))));
  CellSize = ((high - Low) / Cells).cwiseMax(1e-300);
  Grid.resize(static_cast<size_t>(Cells * Cells));
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    Eigen::Vector2d lo = P.row(T(t, 0)), hi = P.row(T(t, 0));
    for (int c = 1; c < 3; ++c)
    {
      lo = lo.cwiseMin(P.row(T(t, c)).transpose());
      hi = hi.cwiseMax(P.row(T(t, c)).transpose());
    }
    const Eigen::Array2i a = ((lo - Low).array() / CellSize.array()).cast<int>().min(Cells - 1);
    const Eigen::Array2i b = ((hi - Low).array() / CellSize.array()).cast<int>().min(Cells - 1);
    for (int x = a(0); x <= b(0); ++x)
    {
      for (int y = a(1); y <= b(1); ++y)
      {
        Grid[x * Cells + y].push_back(static_cast<int>(t));
      }
    }
  }
}

int TriangleLocator::locate(const Eigen::Vector2d& p, Eigen::Vector3d& barycentric) const
{
  const Eigen::Array2i cell =
    ((p - Low).array() / CellSize.array()).cast<int>().max(0).min(Cells - 1);
  int best = -1;
  double bestScore = -std::numeric_limits<double>::infinity();
  auto visit = [&](int t) {
    const Eigen::Vector2d a = Positions.row(Faces(t, 0));
    const Eigen::Vector2d b = Positions.row(Faces(t, 1));
    const Eigen::Vector2d c = Positions.row(Faces(t, 2));
    const double area = (b - a)(0) * (c - a)(1) - (b - a)(1) * (c - a)(0);
    const double wb = ((p - a)(0) * (c - a)(1) - (p - a)(1) * (c - a)(0)) / area;
    const double wc = ((b - a)(0) * (p - a)(1) - (b - a)(1) * (p - a)(0)) / area;
    const Eigen::Vector3d w(1.0 - wb - wc, wb, wc);
    if (w.minCoeff() > bestScore)
    {
      bestScore = w.minCoeff();
      best = t;
      barycentric = w;
    }
  };
  // Rings of grid cells outwards; a point outside every triangle stops two rings after the
  // first candidate (its nearest triangle is close by).
  int lastRing = Cells;
  for (int ring = 0; ring < std::min(Cells, lastRing + 1) && bestScore < -1e-12; ++ring)
  {
    if (best >= 0)
    {
      lastRing = std::min(lastRing, ring + 1);
    }
    for (int x = std::max(0, cell(0) - ring); x <= std::min(Cells - 1, cell(0) + ring); ++x)
    {
      for (int y = std::max(0, cell(1) - ring); y <= std::min(Cells - 1, cell(1) + ring); ++y)
      {
        if (std::max(std::abs(x - cell(0)), std::abs(y - cell(1))) != ring)
        {
          continue;
        }
        for (const int t : Grid[x * Cells + y])
        {
          visit(t);
        }
      }
    }
  }
  Last = best;
  if (best >= 0 && bestScore < -1e-12)
  {
    barycentric = barycentric.cwiseMax(0.0);
    barycentric /= barycentric.sum();
    return -1;
  }
  return best;
}
} // namespace strainmorph
