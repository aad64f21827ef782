/**
 * @file Interpolation.h
 * @brief The strain a frame at time t in [0, 1] aims for, given the target strain.
 */
#ifndef strainmorph_Interpolation_h
#define strainmorph_Interpolation_h

#include "Strain.h"

namespace strainmorph
{
/// How the source-to-target strain is interpolated in time.
enum class Interpolation
{
  /// Eq. 2: epsilon(t) = t epsilon_n (the paper prints 1 - t; t = 0 is the source).
  Linear,
  /// Eq. 3: line lengths along the reference x and y axes, and the shear angle, change linearly.
  /// Depends on the reference axes (the A -> B direction): not frame-invariant.
  Modified,
  /// Right stretch U = sqrt(F^T F) blended as U(t) = (1 - t) I + t U, epsilon(t) = (U(t)^2 - I)/2:
  /// lengths along the principal directions change linearly; frame-invariant.
  PrincipalStretch
};

/// The interpolated strain at time t for target strain target.
StrainVector interpolateStrain(Interpolation mode, const StrainVector& target, double t);

/// A target strain field and the parts of its interpolation that do not depend on time (the
/// right stretch for PrincipalStretch, the line stretches and the shear angle for Modified),
/// computed once: a morph interpolates the field at every frame.
struct StrainPath
{
  Interpolation mode = Interpolation::PrincipalStretch;
  /// The target strain, #rows by 3.
  StrainField target;
  /// Per row, the time-independent part of the interpolation (#rows by 3; empty for Linear).
  StrainField invariant;
};

/// The path from zero strain to target (#rows by 3) in mode.
StrainPath strainPath(Interpolation mode, const StrainField& target);

/// interpolateStrain at time t applied to every row of the path's target (#rows by 3).
StrainField interpolateStrains(const StrainPath& path, double t);

/// interpolateStrain applied to every row of target (#rows by 3).
StrainField interpolateStrains(Interpolation mode, const StrainField& target, double t);

/// Weight of the squared shear error in the objective W. 1 reproduces Eq. 4 (Linear, Modified);
/// 1/2 gives the Frobenius norm of the Green-Lagrange tensor, which makes PrincipalStretch
/// independent of the reference axes.
double shearWeight(Interpolation mode);
} // namespace strainmorph

#endif
