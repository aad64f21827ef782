/**
 * @file Energy.h
 * @brief The objective W of Eq. 4, its gradient (Eq. 9) and tangent matrix (Eq. 10).
 *
 * W(V) = 1/2 sum_q w_q [ (ex' - ex)^2 + (ey' - ey)^2 + s (gxy' - gxy)^2 ], summed over the
 * quadrature points q of the reference geometry, with e' the strain of positions V and e the
 * target. s is the shear weight (1 in the paper).
 *
 * W cannot see a mirrored cell (it has the same strain), so where the interpolated strains are
 * incompatible the minimizer may want to fold a cell through zero area; the solver forbids that
 * (corner areas stay above a minimum a_min). Against that bound alone Newton crawls: every step
 * is cut short by the cell it would invert. A barrier makes the bound smooth: each corner area a
 * below barrierActivation * a_min adds A_c * phi(d), with A_c the cell's reference area,
 * d = (a - a_min) / ((barrierActivation - 1) a_min) in (0, 1) and phi(d) = -(d - 1)^2 ln d (zero
 * with its first two derivatives at d = 1, infinite at d = 0; the clamped barrier of incremental
 * potential contact). Cells clear of the zone are unaffected: there the objective is W exactly.
 */
#ifndef strainmorph_Energy_h
#define strainmorph_Energy_h

#include "Assembly.h"
#include "Strain.h"

#include "HelperThread.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace strainmorph
{
/// The strain field a configuration should match.
struct StrainTarget
{
  /// Reference shape the strains are measured against.
  const ReferenceGeometry* geometry = nullptr;
  /// Target strain per quadrature point, #Q by 3.
  const StrainField* strain = nullptr;
  /// Weight of the squared shear error (see shearWeight()).
  double shearWeight = 1.0;
  /// Per cell (#C), the smallest corner area a configuration may give it; null means 0 (and
  /// no barrier).
  const Eigen::VectorXd* minimumCornerArea = nullptr;
  /// Corner areas below this many times their minimum feel the barrier (see above); 0 turns
  /// the barrier off.
  double barrierActivation = 0.0;
};

/// Which tangent matrix evaluateObjective assembles.
enum class TangentKind
{
  /// No tangent.
  None,
  /// Eq. 10: B^T B + G^T (S' - S) G, indefinite where a cell is less strained than its target.
  Exact,
  /// Eq. 10 made positive semi-definite element by element: the geometric term's stress (the
  /// weighted strain residual, a symmetric 2 x 2 matrix at each quadrature point) has its
  /// negative eigenvalues l replaced by negativeCurvatureReflection |l|, so that each point
  /// adds B^T B plus a positive semi-definite term. A cell with a corner in the barrier's zone
  /// instead has its whole matrix's negative eigenvalues so replaced.
  Projected
};

/// What the projected tangent keeps of negative curvature, reflected: an eigenvalue l < 0 of a
/// stress (or of a cell's matrix, in the barrier's zone) becomes this times |l|. Measured when
/// the projection was of every element's matrix: clamping to 0 (the nearest positive
/// semi-definite matrix) leaves directions with no curvature at all, along which only the line
/// search bounds the step; reflecting at full size (the absolute-value filtering of Chen et
/// al., "Trust-Region Eigenvalue Filtering for Projected Newton", 2024) over-damps them. Half
/// of it: the 56 letter morphs took 21,486 Newton steps (25,744 clamped, 22,373 at full size,
/// 21,567 at a quarter). For the stress, clamping took fewer steps but left more frames
/// unconverged on five hard random pairs (7 of their 45 frames, 5 at half and at a quarter).
constexpr double negativeCurvatureReflection = 0.5;

/// The cells split for evaluation on two threads: no free dof belongs to cells of both
/// groups[0] and groups[1], so that the two fill the gradient and the tangent at once; the
/// cells of groups[2] follow on one thread.
struct CellPartition
{
  std::array<std::vector<Eigen::Index>, 3> groups;
  /// The thread that evaluates groups[1]; null for no partition (one thread, cells in order).
  HelperThread* helper = nullptr;
};

/// The partition of cells by the parts of their free dofs (unknownPart: 0, 1 or 2 for each
/// free dof, as BlockCholesky::unknownParts gives): a cell whose free dofs all lie in part 0
/// (or that has none) goes to group 0, one whose free dofs all lie in part 1 to group 1, any
/// other to group 2; groups[1] evaluated on helper.
CellPartition partitionCells(
  const Cells& cells, const DofMap& dofs, const std::vector<int>& unknownPart, HelperThread* helper);

/// What positions V show cell by cell against a strain target (#C rows each).
struct CellMeasures
{
  /// The quadrature-weighted mean strain of each cell (cellStrains of Strain.h), #C by 3.
  StrainField strain;
  /// How far the strain is from the target's: the root of the quadrature-weighted mean over the
  /// cell of W's squared residual, sqrt(2 W_c / A_c) with W_c the cell's share of W (the
  /// barrier left out) and A_c its reference area. A strain, 0 where V matches the target
  /// field; sum_c A_c m_c^2 / 2 is W.
  Eigen::VectorXd mismatch;
  /// The cell's area at V over its reference area (the quadrature of det F: exact for linear
  /// triangles and bilinear quadrilaterals).
  Eigen::VectorXd areaRatio;
};

/// The measures of positions V (#V by 2) against target, in one pass over the cells.
CellMeasures cellMeasures(const StrainTarget& target, const Points& V);

/// Evaluates W (with the barrier, when active) at positions V (#V by 2). When gradient is
/// given, it is resized to dofs.freeCount and receives dW/dV over the free dofs. When kind is
/// not None, pattern->matrix receives the lower triangle of the tangent over the free dofs.
/// With a partition (its helper not null), on two threads. Returns W, infinite when a corner
/// area is at or below its minimum with the barrier on.
double evaluateObjective(const StrainTarget& target, const Points& V, const DofMap& dofs,
  Eigen::VectorXd* gradient, TangentKind kind = TangentKind::None,
  TangentPattern* pattern = nullptr, const CellPartition* partition = nullptr);
} // namespace strainmorph

#endif
