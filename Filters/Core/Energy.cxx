#include "Energy.h"

#include "Mesh.h"
#include "SymmetricEigen.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
/// W, gradient and tangent of one cell with N vertices. elementTerms sets them all (the
/// tangent only when asked for): zeroing the tangent first, a memset of 36 or 64 doubles, had
/// been a seventh of the assembly's time.
template <int N>
struct ElementTerms
{
  double energy;
  Eigen::Matrix<double, 2 * N, 1> gradient;
  Eigen::Matrix<double, 2 * N, 2 * N> tangent;
};

/// The 2 x 2 symmetric stress with its negative eigenvalues l replaced by
/// negativeCurvatureReflection |l| (closed form).
Eigen::Matrix2d reflectNegativeStress(const Eigen::Matrix2d& stress)
{
  const double a = stress(0, 0), b = stress(0, 1), d = stress(1, 1);
  const double mean = 0.5 * (a + d);
  const double radius = std::hypot(0.5 * (a - d), b);
  const double smaller = mean - radius;
  if (smaller >= 0.0)
  {
    return stress;
  }
  if (mean + radius <= 0.0)
  {
    return -negativeCurvatureReflection * stress; // no positive eigenvalue
  }
  // The unit eigenvector v of the smaller eigenvalue is normal to the rows of stress - smaller I,
  // which are not both zero (their first and second entries add up to 2 radius > 0).
  Eigen::Vector2d v = a - smaller >= d - smaller ? Eigen::Vector2d(-b, a - smaller)
                                                   : Eigen::Vector2d(d - smaller, -b);
  v.normalize();
  return stress - (1.0 + negativeCurvatureReflection) * smaller * v * v.transpose();
}

/// reflectStress replaces the stress of the geometric term by reflectNegativeStress's: the
/// projected tangent of a cell clear of the barrier (see TangentKind::Projected).
template <int N>
void elementTerms(const StrainTarget& target, const Points& V, Eigen::Index c, bool withTangent,
  bool reflectStress, ElementTerms<N>& terms)
{
  const ReferenceGeometry& geometry = *target.geometry;
  const double s = target.shearWeight;
  const int first = geometry.firstPoint[c];
  terms.energy = 0.0;
  terms.gradient.setZero();
  for (int p = first; p < geometry.firstPoint[c + 1]; ++p)
  {
    const QuadraturePoint& q = geometry.points[p];
    const Eigen::Matrix2d F = deformationGradient<N>(geometry, V, c, q);
    const StrainVector r = greenLagrangeStrain(F) - target.strain->row(p).transpose();
    const Eigen::Vector3d weightedResidual(r(0), r(1), s * r(2));
    terms.energy += 0.5 * q.weight * r.dot(weightedResidual);

    // With f0, f1 the columns of F and (gx_j, gy_j) vertex j's shape gradient, the strain
    // matrix of Eq. 8 has for vertex j the rows gx_j f0^T, gy_j f1^T and gx_j f1^T + gy_j f0^T.
    // Its products are taken in closed form, 2 x 2 block by block, rather than as dense
    // products of the 3 x 2N matrix (a tenth of the exact assembly's time saved).
    const Eigen::Vector2d f0 = F.col(0), f1 = F.col(1);
    const Eigen::Vector2d alongX = q.weight * (weightedResidual(0) * f0 + weightedResidual(2) * f1);
    const Eigen::Vector2d alongY = q.weight * (weightedResidual(1) * f1 + weightedResidual(2) * f0);
    const auto gx = q.shapeGradients.col(0), gy = q.shapeGradients.col(1);
    for (int j = 0; j < N; ++j)
    {
      terms.gradient.template segment<2>(2 * j) += gx(j) * alongX + gy(j) * alongY;
    }
    if (!withTangent)
    {
      continue;
    }
    // Block (i, j) of B^T diag(1, 1, s) B: gx_i gx_j xx + gy_i gy_j yy + gx_i gy_j xy +
    // gy_i gx_j xy^T; plus the geometric term g_i^T S g_j I, S the weighted residual as a
    // symmetric 2 x 2 stress (the residual-weighted second derivatives of the strain).
    const Eigen::Matrix2d xx = q.weight * (f0 * f0.transpose() + s * f1 * f1.transpose());
    const Eigen::Matrix2d yy = q.weight * (f1 * f1.transpose() + s * f0 * f0.transpose());
    const Eigen::Matrix2d xy = q.weight * s * f1 * f0.transpose();
    Eigen::Matrix2d stress;
    stress << weightedResidual(0), weightedResidual(2), weightedResidual(2), weightedResidual(1);
    stress *= q.weight;
    if (reflectStress)
    {
      stress = reflectNegativeStress(stress);
    }
    for (int i = 0; i < N - 1; ++i)
    {
      const Eigen::Vector2d stressG = stress * q.shapeGradients.row(i).transpose();
      for (int j = 0; j <= i; ++j)
      {
        Eigen::Matrix2d block = (gx(i) * gx(j)) * xx + (gy(i) * gy(j)) * yy +
          (gx(i) * gy(j)) * xy + (gy(i) * gx(j)) * xy.transpose();
        block.diagonal().array() += q.shapeGradients.row(j).dot(stressG);
        // Assigned at the first point (a triangle has only that one), added at the others.
        if (p == first)
        {
          terms.tangent.template block<2, 2>(2 * i, 2 * j) = block;
          terms.tangent.template block<2, 2>(2 * j, 2 * i) = block.transpose();
        }
        else
        {
          terms.tangent.template block<2, 2>(2 * i, 2 * j) += block;
          if (i != j)
          {
            terms.tangent.template block<2, 2>(2 * j, 2 * i) += block.transpose();
          }
        }
      }
    }
  }
  if (!withTangent)
  {
    return;
  }
  // Strains do not see translations: every block row and column of the tangent sums to zero,
  // so the last vertex's blocks follow from the others'.
  Eigen::Matrix2d last = Eigen::Matrix2d::Zero();
  for (int j = 0; j < N - 1; ++j)
  {
    Eigen::Matrix2d column = Eigen::Matrix2d::Zero();
    for (int i = 0; i < N - 1; ++i)
    {
      column -= terms.tangent.template block<2, 2>(2 * i, 2 * j);
    }
    terms.tangent.template block<2, 2>(2 * (N - 1), 2 * j) = column;
    terms.tangent.template block<2, 2>(2 * j, 2 * (N - 1)) = column.transpose();
    last -= column;
  }
  terms.tangent.template block<2, 2>(2 * (N - 1), 2 * (N - 1)) = last;
}

/// Whether a corner of cell c is in the barrier's zone (or below it): one test of the smallest
/// corner (one cross product for a triangle) clears most cells.
bool nearBarrier(const StrainTarget& target, const Points& V, Eigen::Index c)
{
  if (target.barrierActivation <= 1.0 || !target.minimumCornerArea)
  {
    return false;
  }
  const double minimum = (*target.minimumCornerArea)(c);
  return minCornerArea(V, target.geometry->cells, c) - minimum <
    (target.barrierActivation - 1.0) * minimum;
}

/// The barrier of a cell's corners (see Energy.h), added to its terms when any corner is in the
/// barrier zone; energy only when tangent is null. Returns false when a corner is at or below
/// its minimum (the barrier is infinite there).
template <int N>
bool addCornerBarrier(const StrainTarget& target, const Points& V, Eigen::Index c,
  double& energy, Eigen::Matrix<double, 2 * N, 1>* gradient,
  Eigen::Matrix<double, 2 * N, 2 * N>* tangent)
{
  if (!nearBarrier(target, V, c))
  {
    return true;
  }
  const ReferenceGeometry& geometry = *target.geometry;
  const double minimum = (*target.minimumCornerArea)(c);
  const double zone = (target.barrierActivation - 1.0) * minimum;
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
  // The barrier's own curvature can be negative: the tangent of a cell in its zone is projected
  // as a whole, the others' by their stresses.
  const bool projectWhole = kind == TangentKind::Projected && nearBarrier(target, V, c);
  const bool reflectStress = kind == TangentKind::Projected && !projectWhole;
  elementTerms<N>(target, V, c, kind != TangentKind::None, reflectStress, terms);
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
  if (projectWhole)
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

CellMeasures cellMeasures(const StrainTarget& target, const Points& V)
{
  const ReferenceGeometry& geometry = *target.geometry;
  const Eigen::Index cellCount = geometry.cells.rows();
  CellMeasures measures{ StrainField(cellCount, 3), Eigen::VectorXd(cellCount),
    Eigen::VectorXd(cellCount) };
  for (Eigen::Index c = 0; c < cellCount; ++c)
  {
    StrainVector strain = StrainVector::Zero();
    double squaredResidual = 0.0, area = 0.0, deformedArea = 0.0;
    for (int p = geometry.firstPoint[c]; p < geometry.firstPoint[c + 1]; ++p)
    {
      const QuadraturePoint& q = geometry.points[p];
      const Eigen::Matrix2d F = deformationGradient(geometry, V, c, q);
      const StrainVector e = greenLagrangeStrain(F);
      const StrainVector r = e - target.strain->row(p).transpose();
      strain += q.weight * e;
      squaredResidual += q.weight * (r(0) * r(0) + r(1) * r(1) + target.shearWeight * r(2) * r(2));
      area += q.weight;
      deformedArea += q.weight * F.determinant();
    }
    measures.strain.row(c) = (strain / area).transpose();
    measures.mismatch(c) = std::sqrt(squaredResidual / area);
    measures.areaRatio(c) = deformedArea / area;
  }
  return measures;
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
