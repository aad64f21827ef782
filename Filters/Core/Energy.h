/**
 * @file Energy.h
 * @brief The objective W of Eq. 4, its gradient (Eq. 9) and tangent matrix (Eq. 10).
 *
 * W(V) = 1/2 sum_q w_q [ (ex' - ex)^2 + (ey' - ey)^2 + s (gxy' - gxy)^2 ], summed over the
 * quadrature points q of the reference geometry, with e' the strain of positions V and e the
 * target. s is the shear weight (1 in the paper).
 */
#ifndef strainmorph_Energy_h
#define strainmorph_Energy_h

#include "Assembly.h"
#include "Strain.h"

#include <Eigen/Core>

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
  /// Per cell (#C), the smallest corner area a configuration may give it; null means 0.
  const Eigen::VectorXd* minimumCornerArea = nullptr;
};

/// Which tangent matrix evaluateObjective assembles.
enum class TangentKind
{
  /// No tangent.
  None,
  /// Eq. 10: B^T B + G^T (S' - S) G, indefinite where a cell is less strained than its target.
  Exact,
  /// Each element's Eq. 10 matrix projected onto the positive semi-definite cone.
  Projected
};

/// Evaluates W at positions V (#V by 2). When gradient is given, it is resized to dofs.freeCount
/// and receives dW/dV over the free dofs. When kind is not None, pattern->matrix receives the
/// lower triangle of the tangent over the free dofs. Returns W.
double evaluateObjective(const StrainTarget& target, const Points& V, const DofMap& dofs,
  Eigen::VectorXd* gradient, TangentKind kind = TangentKind::None,
  TangentPattern* pattern = nullptr);
} // namespace strainmorph

#endif
