/**
 * @file Dissection.h
 * @brief The cuts and chords that dissect two corresponding shapes alike into genus-0 patches
 * (the isomorphic meshing's internals): shortest interior paths between boundary points found
 * in both shapes' triangulations, and the patches the loops and cuts bound.
 *
 * Internal to the isomorphic meshing (namespace meshing).
 */
#ifndef strainmorph_Dissection_h
#define strainmorph_Dissection_h

#include "ConstrainedTriangulation.h"
#include "HelperThread.h"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace strainmorph
{
namespace meshing
{
/// One shape prepared for meshing: vertices are the boundary points (loops one after the
/// other), then the cut points, then interior points.
struct ShapeMesh
{
  Points vertices;
  std::vector<int> loopStart; // size #loops + 1, into the boundary ids
  int boundaryCount = 0;
  Triangles triangles;
  std::vector<std::pair<int, int>> constraints;
};

struct Cut
{
  int outer;  // boundary id on the outer loop
  int hole;   // boundary id on the hole
  int first;  // first cut point id; the cut runs outer, first .. first + count - 1, hole
  int count;
};

/// One patch of a shape as a disk-like mesh of its own.
struct Disk
{
  Points vertices;           // #local by 2 positions
  Triangles triangles;       // local vertex ids
  std::vector<int> original; // for each local vertex, its shape vertex id
  std::vector<int> walk;     // counter-clockwise boundary walk, local vertex ids
};

/// Vertex adjacency of a triangulation.
std::vector<std::vector<int>> adjacency(Eigen::Index vertexCount, const Triangles& T);

/// Shortest edge paths from start: boundary vertices (ids < boundaryCount) other than start
/// are reached but not passed through; blocked vertices are never entered. Only the vertices
/// within radius of start are settled (their distance and parent final); the others' distance
/// is above radius (an upper bound, or infinite).
void shortestPaths(const Points& V, const std::vector<std::vector<int>>& neighbours, int start,
  int boundaryCount, const std::vector<char>& blocked, double radius, std::vector<double>& distance,
  std::vector<int>& parent);

/// Chooses a cut from a hole (or an inner anchor) to the boundary in both shapes: among the
/// hole points holeCandidates and the boundary points ends marks, the
/// corresponding pair joined by the shortest interior edge paths (relative to each shape's
/// size) that avoid blocked vertices; returns both paths (as positions and vertex ids, from the
/// boundary end to the hole).
bool chooseCut(const ShapeMesh* meshes[2], const std::vector<char>* blocked[2],
  const std::vector<int>& holeCandidates, const std::vector<char>& ends,
  const std::vector<std::vector<int>> neighbours[2], Points paths[2], int& outerId, int& holeId,
  std::vector<int> pathIds[2], HelperThread* helper);

/// Chooses a chord: an interior path between two outer-loop points, in both shapes, that is
/// much shorter than the boundary it cuts off on either side (a bottleneck, where the paper
/// dissects a concave shape): shorter than maximumRatio times the boundary it separates in both
/// shapes, the shortest so by the larger ratio; else, when oneSidedRatio is positive, shorter
/// than oneSidedRatio times it in one shape and than it in the other, the shortest so by the
/// smaller ratio (oneSided tells which kind was chosen). Returns false when there is no such
/// chord.
bool chooseChord(const ShapeMesh* meshes[2], const std::vector<char>* blocked[2],
  const std::vector<std::vector<int>> neighbours[2], double maximumRatio, double oneSidedRatio,
  Points paths[2], int& fromId, int& toId, std::vector<int> pathIds[2], bool& oneSided,
  HelperThread* helper);

/// The patches of a shape mesh, the pieces its constraints (loops and cuts) bound, each as a
/// disk with its counter-clockwise boundary walk; a patch whose boundary is not one simple loop
/// gets an empty walk.
std::vector<Disk> splitIntoPatches(const ShapeMesh& mesh);
} // namespace meshing
} // namespace strainmorph

#endif
