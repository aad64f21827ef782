#include "Energy.h"

#include "Mesh.h"
#include "SymmetricEigen.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
/// W, gradient and tangent of one cell with N vertices. elementTerms sets them all (the
/// tangent only when asked for): zeroing them first, a memset of 42 or 72 doubles, had been a
/// seventh of the assembly's time.
template <int N>
struct ElementTerms
{
  double energy;
  Eigen::Matrix<double, 2 * N, 1> gradient;
  Eigen::Matrix<double, 2 * N, 2 * N> tangent;
};

template <int N>
void elementTerms(const StrainTarget& target, const Points& V, Eigen::Index c, bool withTangent,
  ElementTerms<N>& terms)
{
  const ReferenceGeometry& geometry = *target.geometry;
  const double s = target.shearWeight;
  const int first = geometry.firstPoint[c];
  const bool onePoint = first + 1 == geometry.firstPoint[c + 1]; // a triangle
  terms.energy = 0.0;
  terms.gradient.setZero();
  if (withTangent && !onePoint)
  {
    terms.tangent.setZero(); // else the one point's terms are assigned
  }
  for (int p = first; p < geometry.firstPoint[c + 1]; ++p)
  {
    const QuadraturePoint& q = geometry.points[p];
    const Eigen::Matrix2d F = deformationGradient<N>(geometry, V, c, q);
    const StrainVector r = greenLagrangeStrain(F) - target.strain->row(p).transpose();
    const Eigen::Vector3d weightedResidual(r(0), r(1), s * r(2));
    terms.energy += 0.5 * q.weight * r.dot(weightedResidual);

    // Strain matrix B (Eq. 8): rows d(ex), d(ey), d(gxy) with respect to (x_j, y_j).
    Eigen::Matrix<double, 3, 2 * N> B;
    for (int j = 0; j < N; ++j)
    {
      const double gx = q.shapeGradients(j, 0);
      const double gy = q.shapeGradients(j, 1);
      B.template block<1, 2>(0, 2 * j) = gx * F.col(0).transpose();
      B.template block<1, 2>(1, 2 * j) = gy * F.col(1).transpose();
      B.template block<1, 2>(2, 2 * j) = gx * F.col(1).transpose() + gy * F.col(0).transpose();
    }
    terms.gradient.noalias() += q.weight * B.transpose() * weightedResidual;
    if (!withTangent)
    {
      continue;
    }
    const Eigen::Vector3d shear(1.0, 1.0, s);
    if (onePoint)
    {
      terms.tangent.noalias() = q.weight * B.transpose() * shear.asDiagonal() * B;
    }
    else
    {
      terms.tangent.noalias() += q.weight * B.transpose() * shear.asDiagonal() * B;
    }
    // Geometric term G^T (S' - S) G: the residual-weighted second derivatives of the strain.
    Eigen::Matrix2d stress;
    stress << weightedResidual(0), weightedResidual(2), weightedResidual(2), weightedResidual(1);
    const Eigen::Matrix<double, N, 2> g = q.shapeGradients.template topRows<N>();
    const Eigen::Matrix<double, N, N> geometric = q.weight * g * stress * g.transpose();
    for (int i = 0; i < N; ++i)
    {
      for (int j = 0; j < N; ++j)
      {
        terms.tangent(2 * i, 2 * j) += geometric(i, j);
        terms.tangent(2 * i + 1, 2 * j + 1) += geometric(i, j);
      }
    }
  }
}

/// The barrier of a cell's corners (see Energy.h), added to its terms when any corner is in the
/// barrier zone; energy only when tangent is null. Returns false when a corner is at or below
/// its minimum (the barrier is infinite there).
template <int N>
bool addCornerBarrier(const StrainTarget& target, const Points& V, Eigen::Index c,
  double& energy, Eigen::Matrix<double, 2 * N, 1>* gradient,
  Eigen::Matrix<double, 2 * N, 2 * N>* tangent)
{
  if (target.barrierActivation <= 1.0 || !target.minimumCornerArea)
  {
    return true;
  }
  const ReferenceGeometry& geometry = *target.geometry;
  const double minimum = (*target.minimumCornerArea)(c);
  const double zone = (target.barrierActivation - 1.0) * minimum;
  // Most cells are clear of the zone: one test of the smallest corner (one cross product for a
  // triangle) clears all of them.
  if (minCornerArea(V, geometry.cells, c) - minimum >= zone)
  {
    return true;
  }
  double cellArea = -1.0; // the reference area, summed once a corner is in the zone
  for (int k = 0; k < N; ++k)
  {
    // Corner area a = (q - p) x (r - p) of corner p with next vertex q and previous vertex r.
    const int ids[3] = { k, (k + 1) % N, (k + N - 1) % N };
    const Eigen::Vector2d p = V.row(geometry.cells(c, ids[0]));
    const Eigen::Vector2d u = V.row(geometry.cells(c, ids[1])).transpose() - p;
    const Eigen::Vector2d v = V.row(geometry.cells(c, ids[2])).transpose() - p;
    const double a = u(0) * v(1) - u(1) * v(0);
    const double d = (a - minimum) / zone;
    if (d >= 1.0)
    {
      continue;
    }
    if (d <= 0.0)
    {
      return false;
    }
    if (cellArea < 0.0)
    {
      cellArea = 0.0;
      for (int p = geometry.firstPoint[c]; p < geometry.firstPoint[c + 1]; ++p)
      {
        cellArea += geometry.points[p].weight;
      }
    }
    const double log = std::log(d);
    energy += -cellArea * (d - 1.0) * (d - 1.0) * log;
    if (!gradient)
    {
      continue;
    }
    const double first = -cellArea * (2.0 * (d - 1.0) * log + (d - 1.0) * (d - 1.0) / d) / zone;
    // da/d(q, r); d(p) is minus their sum.
    const Eigen::Vector2d dq(v(1), -v(0)), dr(-u(1), u(0));
    Eigen::Matrix<double, 6, 1> da;
    da << -(dq + dr), dq, dr;
    for (int i = 0; i < 3; ++i)
    {
      gradient->template segment<2>(2 * ids[i]) += first * da.segment<2>(2 * i);
    }
    if (!tangent)
    {
      continue;
    }
    const double second = -cellArea *
      (2.0 * log + 4.0 * (d - 1.0) / d - (d - 1.0) * (d - 1.0) / (d * d)) / (zone * zone);
    // a is bilinear in u = q - p and v = r - p: d2a/du dv = [[0, 1], [-1, 0]].
    Eigen::Matrix2d J;
    J << 0.0, 1.0, -1.0, 0.0;
    Eigen::Matrix<double, 6, 6> d2a = Eigen::Matrix<double, 6, 6>::Zero();
    d2a.block<2, 2>(2, 4) = J;
    d2a.block<2, 2>(4, 2) = J.transpose();
    d2a.block<2, 2>(0, 2) = -J.transpose();
    d2a.block<2, 2>(2, 0) = -J;
    d2a.block<2, 2>(0, 4) = -J;
    d2a.block<2, 2>(4, 0) = -J.transpose();
    const Eigen::Matrix<double, 6, 6> local = second * da * da.transpose() + first * d2a;
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        tangent->template block<2, 2>(2 * ids[i], 2 * ids[j]) += local.block<2, 2>(2 * i, 2 * j);
      }
    }
  }
  return true;
}

/// An orthonormal basis of the relative motions of an element's N vertices: the 2N - 2
/// displacements (x and y of each vertex) orthogonal to the two translations, from the Helmert
/// contrasts (1, ..., 1, -k, 0, ..., 0) / sqrt(k (k + 1)), k = 1 .. N - 1, for each axis.
template <int N>
Eigen::Matrix<double, 2 * N, 2 * N - 2> relativeMotionBasis()
{
  Eigen::Matrix<double, 2 * N, 2 * N - 2> basis = Eigen::Matrix<double, 2 * N, 2 * N - 2>::Zero();
  for (int k = 1; k < N; ++k)
  {
    const double scale = 1.0 / std::sqrt(static_cast<double>(k * (k + 1)));
    for (int axis = 0; axis < 2; ++axis)
    {
      for (int j = 0; j < k; ++j)
      {
        basis(2 * j + axis, 2 * (k - 1) + axis) = scale;
      }
      basis(2 * k + axis, 2 * (k - 1) + axis) = -k * scale;
    }
  }
  return basis;
}

/// Makes an element tangent positive semi-definite: its negative eigenvalues l become
/// negativeCurvatureReflection |l| (Energy.h). Strains and corner areas do not see
/// translations, so the tangent vanishes on them and its other eigenpairs are those of its
/// restriction to the relative motions: a 2N - 2 square problem, a third of the work of the
/// full one for triangles.
template <int N>
void makePositiveSemidefinite(Eigen::Matrix<double, 2 * N, 2 * N>& matrix)
{
  // A constant table, built once (thread-safe) rather than for every element.
  static const Eigen::Matrix<double, 2 * N, 2 * N - 2> basis = relativeMotionBasis<N>();
  using Reduced = Eigen::Matrix<double, 2 * N - 2, 2 * N - 2>;
  Reduced diagonalized = basis.transpose() * matrix * basis;
  if (Eigen::LLT<Reduced>(diagonalized).info() == Eigen::Success)
  {
    return; // positive definite already
  }
  Reduced vectors;
  jacobiEigenDecomposition(diagonalized, vectors);
  const Eigen::Matrix<double, 2 * N - 2, 1> values = diagonalized.diagonal();
  if (values.minCoeff() >= 0.0)
  {
    return;
  }
  const Eigen::Matrix<double, 2 * N, 2 * N - 2> lifted = basis * vectors;
  const Eigen::Array<double, 2 * N - 2, 1> reflected =
    (values.array() < 0.0).select(-negativeCurvatureReflection * values.array(), values.array());
  matrix = lifted * reflected.matrix().asDiagonal() * lifted.transpose();
}

/// W of cell c alone: what line searches need, without the strain matrix.
double cellEnergy(const StrainTarget& target, const Points& V, Eigen::Index c)
{
  const ReferenceGeometry& geometry = *target.geometry;
  double energy = 0.0;
  for (int p = geometry.firstPoint[c]; p < geometry.firstPoint[c + 1]; ++p)
  {
    const QuadraturePoint& q = geometry.points[p];
    const StrainVector r = greenLagrangeStrain(deformationGradient(geometry, V, c, q)) -
      target.strain->row(p).transpose();
    energy += 0.5 * q.weight * (r(0) * r(0) + r(1) * r(1) + target.shearWeight * r(2) * r(2));
  }
  const bool clear = cellSize(geometry.cells, c) == 3
    ? addCornerBarrier<3>(target, V, c, energy, nullptr, nullptr)
    : addCornerBarrier<4>(target, V, c, energy, nullptr, nullptr);
  return clear ? energy : std::numeric_limits<double>::infinity();
}

template <int N>
double accumulateCell(const StrainTarget& target, const Points& V, const DofMap& dofs,
  Eigen::Index c, Eigen::VectorXd* gradient, TangentKind kind, TangentPattern* pattern)
{
  ElementTerms<N> terms;
  elementTerms<N>(target, V, c, kind != TangentKind::None, terms);
  if (!addCornerBarrier<N>(target, V, c, terms.energy, &terms.gradient,
        kind != TangentKind::None ? &terms.tangent : nullptr))
  {
    return std::numeric_limits<double>::infinity();
  }
  const Cells& cells = target.geometry->cells;
  if (gradient)
  {
    for (int j = 0; j < N; ++j)
    {
      for (int axis = 0; axis < 2; ++axis)
      {
        const int dof = dofs.reduced[2 * cells(c, j) + axis];
        if (dof >= 0)
        {
          (*gradient)(dof) += terms.gradient(2 * j + axis);
        }
      }
    }
  }
  if (kind == TangentKind::None)
  {
    return terms.energy;
  }
  if (kind == TangentKind::Projected)
  {
    makePositiveSemidefinite<N>(terms.tangent);
  }
  double* values = pattern->matrix.valuePtr();
  const int* slot = pattern->slots.data() + pattern->firstSlot[c];
  for (int a = 0; a < 2 * N; ++a)
  {
    for (int b = 0; b <= a; ++b, ++slot)
    {
      if (*slot >= 0)
      {
        values[*slot] += terms.tangent(a, b);
      }
    }
  }
  return terms.energy;
}
} // namespace

CellPartition partitionCells(
  const Cells& cells, const DofMap& dofs, const std::vector<int>& unknownPart, HelperThread* helper)
{
  CellPartition partition;
  partition.helper = helper;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    // Parts met, as bits: 1 for part 0, 2 for part 1, 4 for the shared part.
    int parts = 0;
    for (int j = 0; j < cellSize(cells, c); ++j)
    {
      for (int axis = 0; axis < 2; ++axis)
      {
        const int dof = dofs.reduced[2 * cells(c, j) + axis];
        parts |= dof >= 0 ? 1 << unknownPart[dof] : 0;
      }
    }
    partition.groups[parts <= 1 ? 0 : parts == 2 ? 1 : 2].push_back(c);
  }
  return partition;
}

double evaluateObjective(const StrainTarget& target, const Points& V, const DofMap& dofs,
  Eigen::VectorXd* gradient, TangentKind kind, TangentPattern* pattern,
  const CellPartition* partition)
{
  if (gradient)
  {
    gradient->setZero(dofs.freeCount);
  }
  if (kind != TangentKind::None)
  {
    std::fill_n(pattern->matrix.valuePtr(), pattern->matrix.nonZeros(), 0.0);
  }
  const Cells& cells = target.geometry->cells;
  const bool energyOnly = !gradient && kind == TangentKind::None;
  const auto cellTerm = [&](Eigen::Index c) {
    if (energyOnly)
    {
      return cellEnergy(target, V, c);
    }
    return cellSize(cells, c) == 3 ? accumulateCell<3>(target, V, dofs, c, gradient, kind, pattern)
                                   : accumulateCell<4>(target, V, dofs, c, gradient, kind, pattern);
  };
  if (partition && partition->helper)
  {
    // Summed locally: the two threads' sums share a cache line, and writing it for every cell
    // made each thread wait on the other's (energy-only evaluations slower than on one).
    const auto sumOver = [&](const std::vector<Eigen::Index>& group, double& result) {
      double sum = 0.0;
      for (const Eigen::Index c : group)
      {
        sum += cellTerm(c);
      }
      result = sum;
    };
    double sums[3] = { 0.0, 0.0, 0.0 };
    partition->helper->runBoth([&] { sumOver(partition->groups[0], sums[0]); },
      [&] { sumOver(partition->groups[1], sums[1]); });
    sumOver(partition->groups[2], sums[2]);
    return sums[0] + sums[1] + sums[2];
  }
  double energy = 0.0;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    energy += cellTerm(c);
  }
  return energy;
}
} // namespace strainmorph
