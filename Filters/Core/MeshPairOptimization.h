/**
 * @file MeshPairOptimization.h
 * @brief What improves a mesh pair (MeshPair.h) while every triangle stays valid in both
 * meshes: edge flips, vertex moves, splits of sharp triangles, collapses of spare vertices and
 * the untangling of inverted ones.
 *
 * Internal to the isomorphic meshing (namespace meshing).
 */
#ifndef strainmorph_MeshPairOptimization_h
#define strainmorph_MeshPairOptimization_h

#include "MeshPair.h"

#include <set>
#include <vector>

namespace strainmorph
{
namespace meshing
{
/// The smallest triangle angle the optimization aims at, in degrees, and its sine.
constexpr double targetMinimumAngle = 15.0;
constexpr double targetMinimumAngleSine = 0.25881904510252074;

/// The two triangles made by flipping the edge shared by triangles s and t, or false.
bool flipped(const Eigen::Vector3i& s, const Eigen::Vector3i& t, const EdgeKey& edge,
  Eigen::Vector3i& a, Eigen::Vector3i& b);

/// Flips edges (not in fixed) while a flip makes invalid triangles valid or, when improve is
/// set, raises the smaller minimum angle of the two triangles in both meshes; at most
/// maximumPasses passes over the edges.
int flipPass(MeshPair& mesh, const std::set<EdgeKey>& fixed, bool improve, int maximumPasses = 8);

/// Moves the vertices not pinned of one mesh to their neighbours' centroid when that keeps
/// every incident triangle valid in that mesh and does not lower its smallest angle, or, when
/// repair is set, when it makes valid a star that was not.
void smooth(Points& V, double minimumArea, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned, bool repair = false);

/// The line each slidable vertex (slidable: #V or fewer flags) of V may move along: the straight
/// boundary between its two boundary neighbours, when it lies on that line, as a unit vector;
/// else zero.
std::vector<Eigen::Vector2d> slideDirections(
  const Points& V, const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& slidable);

/// Moves the vertices not pinned of one mesh V, one at a time and a few sweeps over all, to the
/// minimum over their star of the sum of q^12, q = (sum of squared edge lengths) / (4 sqrt(3)
/// area) being a triangle's distortion from an equilateral one (1 for equilateral, infinite at
/// zero area). Per vertex, q is convex (a convex quadratic over a positive affine function), and
/// so is q^12: each star has one minimum, found by Newton steps backtracked to keep every
/// triangle of the star above minimumArea. The high power makes the sum weigh the star's worst
/// triangle most (on the sample stars and letters, q^12 left the smallest angles larger than q^2,
/// q^4 or q^8 did). Unlike Laplacian smoothing, which can only average, this shapes each triangle
/// in the mesh it is in, whatever the other mesh made of its neighbours. A move may not change a
/// star triangle's share of the total area, against its share in the other mesh, by more than
/// 10 times or than the star already does. Vertices not pinned move freely; the slidable ones
/// (#V or fewer flags, for boundary points of the other shape) move along the straight boundary
/// between their boundary neighbours, and by at most 3 times in area share: where a point of
/// the other shape lands next to one of this shape's own, the triangle between them is a
/// sliver whatever the interior does.
void relaxDistortion(Points& V, const Points& other, double minimumArea,
  const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& pinned,
  const std::vector<char>& slidable, int sweeps);

/// Moves the vertices not pinned of one mesh V, by a compass search from where they are, to
/// raise the smallest angle of their star in that mesh, every triangle of the star kept above
/// minimumArea; vertices whose star's smallest angle has a sine of goal or more stay. Laplacian
/// smoothing only averages; this climbs the max-min angle objective itself, which is what the
/// angle target measures. A move may not raise the star's largest change of area share between
/// V and the other mesh (both meshes move independently; the morph pays for such changes).
/// Returns the number of vertices moved.
int raiseSmallestAngles(Points& V, const Points& other, double minimumArea,
  const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& pinned, double goal);

/// passes passes over both meshes of flips (of edges not in fixed) and vertex moves
/// (relaxDistortion, raiseSmallestAngles; pinned vertices stay, a mesh's slidable boundary
/// points slide), each mesh's minimum area its degeneracy threshold; with finish, a last flip
/// pass.
void optimizeMeshPair(MeshPair& mesh, const std::set<EdgeKey>& fixed, const std::vector<char>& pinned,
  const std::vector<char> (&slidable)[2], int passes, bool finish);

/// Splits, in both meshes alike, the longest edge of each triangle whose smallest angle (in the
/// mesh where it is smaller) has a sine below smallest, in that mesh, at its midpoint: sharpest
/// triangles first, an edge's two triangles at most once per pass. A split border edge stays a
/// border in its halves; a boundary edge's midpoint is pinned. At most maximumSplits edges are
/// split. Returns the number of splits.
int splitSharpTriangles(MeshPair& mesh, std::vector<int>& patchIds, std::set<EdgeKey>& borders,
  std::vector<char>& pinned, double smallest, Eigen::Index maximumSplits);

/// Collapses spare vertices (spare[v] set) into a neighbour, in both meshes alike, where that
/// keeps every triangle of the vertex's star valid in both and the star's smallest angle (the
/// smaller of the two meshes) does not drop; shortest edges first. Removes the collapsed
/// vertices (renumbering the others, and spare with them; vertices before the first spare one
/// keep their ids) and their degenerate triangles, with their patch ids; survivors gets the old
/// id of each vertex kept, in the new order. Only edges shorter than maximumLength in both
/// meshes collapse. settled (renumbered like spare; all 0 before the first pass) marks the
/// vertices that failed to collapse and whose star and neighbours' stars have not changed
/// since: they would fail again, and are not tried (passes after the first with the same
/// maximumLength). Returns the number of vertices removed.
int collapsePass(MeshPair& mesh, std::vector<int>& patchIds, std::vector<char>& spare,
  std::vector<char>& settled, double maximumLength, std::vector<int>& survivors);

/// Moves each vertex not pinned (#V flags) of one mesh V that is a corner of a triangle at or
/// below minimumArea to the centroid of its star's kernel (where every triangle of the star is
/// above minimumArea), when that kernel is not empty; a few sweeps, since one vertex's move can
/// open its neighbour's kernel. A move never makes a triangle invalid. Returns the vertices moved.
int untangle(Points& V, double minimumArea, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned);
} // namespace meshing
} // namespace strainmorph

#endif
