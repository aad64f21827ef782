/**
 * @file MapRelaxation.h
 * @brief Moves one mesh's vertices so that the piecewise-linear map from another mesh of the same
 * connectivity is as close to a similarity as it can be: the symmetric Dirichlet energy
 * (Smith & Schaefer 2015), minimized by Newton steps with each triangle's Hessian made positive
 * semi-definite (in closed form) and a line search that keeps every triangle above a minimum area.
 *
 * With reference positions R and moving positions V (V scaled to R's total area), each triangle
 * t contributes area_R(t) (|J|^2 + |J^-1|^2), J being the triangle's affine map from R to V:
 * 4 area_R(t) for a rotation, growing with any stretch, infinite as the triangle folds. Where
 * the isomorphic meshes' map is far from a similarity, a triangle well shaped in one mesh is a
 * sliver in the other; relaxed, the moving mesh takes the reference's shapes wherever its
 * boundary lets it.
 */
#ifndef strainmorph_MapRelaxation_h
#define strainmorph_MapRelaxation_h

#include "Mesh.h"

#include <limits>
#include <vector>

namespace strainmorph
{
/// How the relaxation ended.
struct MapRelaxationResult
{
  /// Newton steps taken.
  int iterations = 0;
  /// The energy (of V scaled to R's area) before and after, over 4 times R's area: 1 for a
  /// similarity.
  double initialEnergy = 0.0;
  double energy = 0.0;
  /// Whether a step lowered the energy by less than the tolerance or there was no descent left
  /// (else the iteration budget ran out, or the line search found no lower energy).
  bool converged = false;
};

/// The symmetric Dirichlet energy density |J|^2 + |J^-1|^2 = |J|^2 (1 + det(J)^-2) of a 2 x 2 map
/// J, from its squared Frobenius norm and its determinant (4 for a rotation); infinite when J
/// folds (determinant not positive).
inline double symmetricDirichletDensity(double squaredNorm, double determinant)
{
  return determinant > 0.0 ? squaredNorm * (1.0 + 1.0 / (determinant * determinant))
                           : std::numeric_limits<double>::infinity();
}

/// The density at j = vec(J) = (J00, J01, J10, J11), infinite when J folds; with its gradient in
/// j and its Hessian made positive semi-definite (the nearest such matrix: negative
/// eigenvalues clamped to 0) when asked, both zero where J folds.
double symmetricDirichletTerms(
  const Eigen::Vector4d& j, Eigen::Vector4d* gradient, Eigen::Matrix4d* hessian);

/// Relaxes V (#V by 2, every triangle counter-clockwise with area above minimumArea) against the
/// reference R (#V by 2, every triangle counter-clockwise) over triangles (counter-clockwise
/// vertex ids). Vertices not pinned move freely; a pinned vertex with a non-zero slideDirection
/// (#V entries, unit vectors, or none at all) moves along that line only; the other pinned ones
/// stay. Every triangle stays above minimumArea. Stops when a step lowers the energy by less
/// than tolerance times itself, or after maximumIterations steps.
MapRelaxationResult relaxMap(const Points& R, Points& V, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned, const std::vector<Eigen::Vector2d>& slideDirection,
  double minimumArea, int maximumIterations = 20, double tolerance = 1e-4);
} // namespace strainmorph

#endif
