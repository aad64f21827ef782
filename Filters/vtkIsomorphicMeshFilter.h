/**
 * @class   vtkIsomorphicMeshFilter
 * @brief   two triangle meshes with identical connectivity over two shapes
 *
 * vtkIsomorphicMeshFilter meshes a source shape (input port 0) and a target shape (input
 * port 1) with the same triangles, so that vtkStrainInterpolationMorph can morph one into the
 * other, after Yan, Hu & Martin, "Morphing based on strain field interpolation" (from objects to
 * isomorphic meshes).
 *
 * Inputs are vtkPolyData (or vtkUnstructuredGrid) whose closed boundary loops are polygon
 * cells, or polylines that close (their last point repeats the first, by id or position) or
 * chain into closed loops, in any order and direction (a contour's two-point lines): one outer
 * loop and any number of holes, in any orientation, in a plane of constant z (or y or x; each
 * output mesh lies in its input's plane). Polygons (triangles, quads, pixels, triangle
 * strips) that share edges are a mesh of the shape: its boundary is the outline, and its
 * interior points with an AnchorId are inner anchors. Points at one position are one point, and
 * a loop given twice (as a polygon and a polyline) counts once. An optional integer point array
 * `AnchorId` marks corresponding boundary points (equal ids >= 0 on both shapes; -1 = none).
 * Without anchors the correspondence is found automatically: the target is aligned to the source
 * by a similarity and each loop pair is matched by the best cyclic arc-length shift; holes are
 * paired by position. The shapes are meshed again with the loops' corners (turns over 50 degrees) that
 * lie close along the aligned loops and turn alike paired as anchors, and the better meshes are
 * kept.
 *
 * Output port 0 is the source mesh, port 1 the target mesh: vtkPolyData of triangles with the
 * same points (by count and order) and identical connectivity. Every input boundary point is a
 * vertex at its exact position; every triangle is counter-clockwise and non-degenerate in both.
 * Point array `AnchorId`, cell array `PatchId`, and field data `InputBoundaryPoints`,
 * `SteinerPoints`, `Triangles`, `Patches`, `MinimumAngle` (degrees) describe each mesh. At the
 * automatic density the meshes aim at no more points than twice the boundary points of both
 * shapes; meshes above that come with a warning (very different shapes, slower morphs). Meshes
 * over it are made again with chords across bottlenecks of one shape alone, then with the two
 * shapes' roles exchanged (the meshing is not symmetric in them), and the fewer points kept
 * unless their smallest angle is clearly smaller; meshes within it but sharper than 15 degrees
 * are made again with the roles exchanged in the kept correspondence, then wholly, and the less
 * sharp kept.
 *
 * Inner anchors are vertex cells whose points carry an `AnchorId` >= 0: each lands on one vertex
 * of both meshes, at its exact position in each (two cuts from it to the outer boundary make it a
 * point of a chord). A hole present in one shape only opens from a zero-width slit in the other:
 * that mesh has a boundary loop of zero area there. The slit goes near where the hole lands after
 * the alignment, at the roomiest point of the shape, or (in a shape without holes that needs one
 * slit) along the shape's spine from end to end, whichever meshes within the point budget (else
 * with less distortion).
 */

#ifndef vtkIsomorphicMeshFilter_h
#define vtkIsomorphicMeshFilter_h

#include "StrainMorphFiltersModule.h" // For export macro
#include "vtkPolyDataAlgorithm.h"

VTK_ABI_NAMESPACE_BEGIN
class STRAINMORPHFILTERS_EXPORT vtkIsomorphicMeshFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkIsomorphicMeshFilter* New();
  vtkTypeMacro(vtkIsomorphicMeshFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Set the target shape (input port 1); the source is input port 0.
  void SetTargetConnection(vtkAlgorithmOutput* output);
  void SetTargetData(vtkDataObject* target);

  ///@{
  /// Spacing of the interior points; 0 (default) chooses it from the boundary so that the
  /// meshes have at most twice as many points as the two boundaries together. At a requested
  /// spacing finer than the automatic one, the automatic meshes with every triangle split into
  /// four until as fine; at a coarser one, meshes made directly at it (longer boundary edges
  /// split in both shapes alike) unless clearly sharper than the automatic meshes.
  vtkSetMacro(TargetEdgeLength, double);
  vtkGetMacro(TargetEdgeLength, double);
  ///@}

  ///@{
  /// Interior points of the two shapes closer in the common n-gon than this fraction of the
  /// local spacing are merged (default 0.5, in [0, 1]).
  vtkSetMacro(MergeThreshold, double);
  vtkGetMacro(MergeThreshold, double);
  ///@}

  ///@{
  /// Improve both meshes together by edge flips and interior vertex moves (default on).
  vtkSetMacro(Optimize, vtkTypeBool);
  vtkGetMacro(Optimize, vtkTypeBool);
  vtkBooleanMacro(Optimize, vtkTypeBool);
  ///@}

  ///@{
  /// Threads to mesh with (default 0 = one per core; at most two are used). Two mesh the
  /// candidate correspondences two at a time, or, for a single one, the independent steps of
  /// the two shapes and two trial optimizations at once; the meshes do not depend on it.
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  vtkIsomorphicMeshFilter(const vtkIsomorphicMeshFilter&) = delete;
  void operator=(const vtkIsomorphicMeshFilter&) = delete;

protected:
  vtkIsomorphicMeshFilter();
  ~vtkIsomorphicMeshFilter() override = default;

  /// Both inputs are vtkPointSet: polydata, or unstructured grids of the same cells.
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double TargetEdgeLength = 0.0;
  double MergeThreshold = 0.5;
  vtkTypeBool Optimize = 1;
  int NumberOfThreads = 0;
};
VTK_ABI_NAMESPACE_END

#endif
