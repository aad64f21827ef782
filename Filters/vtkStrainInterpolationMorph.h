/**
 * @class   vtkStrainInterpolationMorph
 * @brief   morph one 2D mesh into another by strain-field interpolation
 *
 * vtkStrainInterpolationMorph produces the in-between shapes of a source mesh (input port 0)
 * and a target mesh (input port 1) with the same points and identical cell connectivity, after
 * Yan, Hu & Martin, "Morphing based on strain field interpolation". Rigid motion is removed with
 * reference points A (translation) and B (rotation); the Green-Lagrange strain from source to
 * target is interpolated in time; each frame is the configuration whose strain is closest to the
 * interpolated one (Newton-Raphson, warm-started from the frames before, never inverting a cell);
 * and the interpolated rigid motion is put back.
 *
 * Inputs are vtkPolyData or vtkUnstructuredGrid of triangles and/or quadrilaterals lying in a
 * plane z = constant (or both in planes of constant y, or of constant x). The output is a temporal vtkUnstructuredGrid: it publishes
 * NumberOfTimeSteps uniform times in [0, 1] (0 = source, 1 = target) and answers any requested
 * time in that range. Solved frames are cached, so requests in any order return exactly what a
 * sequential run does; the cache is dropped when an input or an option changes.
 *
 * Output arrays:
 * - cell `epsilon_x`, `epsilon_y`, `gamma_xy`: the frame's strain relative to the source
 *   (quadrature mean over a quadrilateral), in rigid-normalized axes where A -> B lies along +x;
 * - cell `strain_mismatch`: how far that strain is from the interpolated strain the frame was
 *   solved for, as a strain (the root of the cell's mean squared residual of W, sqrt(2 W_c /
 *   A_c)): small where the strain field is matched, large where it is incompatible;
 * - cell `area_ratio`: the cell's area over its area in the source;
 * - point `Displacement`: frame position minus source position, in world axes;
 * - the point and cell arrays of both inputs (by name, with the same type and size) from the
 *   source's values to the target's: linearly for floating-point values, the nearer end's for
 *   integers; the source's other arrays passed through;
 * - field `Time`, `NewtonIterations`, `Factorizations`, `ConjugateGradientIterations`,
 *   `Residual` (W of Eq. 4, plus the corner-area barrier where active), `Converged`,
 *   `ReferencePointIds` (A, B as used).
 *
 * The Modified interpolation (Eq. 3) depends on the A -> B axis; PrincipalStretch (the
 * default) does not.
 */

#ifndef vtkStrainInterpolationMorph_h
#define vtkStrainInterpolationMorph_h

#include "StrainMorphFiltersModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <memory> // For std::unique_ptr

VTK_ABI_NAMESPACE_BEGIN
class STRAINMORPHFILTERS_EXPORT vtkStrainInterpolationMorph : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkStrainInterpolationMorph* New();
  vtkTypeMacro(vtkStrainInterpolationMorph, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Strain interpolation in time.
  enum InterpolationModes
  {
    LINEAR = 0,           ///< Eq. 2: epsilon(t) = t epsilon_n
    MODIFIED = 1,         ///< Eq. 3: x/y line lengths and shear angle linear in t
    PRINCIPAL_STRETCH = 2 ///< principal stretches linear in t; frame-invariant
  };

  /// How in-between positions are made.
  enum Methods
  {
    STRAIN_FIELD = 0, ///< the paper's strain-field morph
    LINEAR_VERTEX = 1 ///< baseline: V(t) = (1 - t) X + t Y
  };

  /// Set the target mesh (input port 1); the source is input port 0.
  void SetTargetConnection(vtkAlgorithmOutput* output);
  void SetTargetData(vtkDataObject* target);

  ///@{
  /// Frames published, including source and target (at least 2; default 31).
  vtkSetMacro(NumberOfTimeSteps, int);
  vtkGetMacro(NumberOfTimeSteps, int);
  ///@}

  ///@{
  /// Strain interpolation mode (default PRINCIPAL_STRETCH: frame-invariant, and the one whose
  /// frames converge on strongly different shapes such as letter pairs).
  vtkSetMacro(Interpolation, int);
  vtkGetMacro(Interpolation, int);
  void SetInterpolationToLinear() { this->SetInterpolation(LINEAR); }
  void SetInterpolationToModified() { this->SetInterpolation(MODIFIED); }
  void SetInterpolationToPrincipalStretch() { this->SetInterpolation(PRINCIPAL_STRETCH); }
  ///@}

  ///@{
  /// Morph method (default STRAIN_FIELD).
  vtkSetMacro(Method, int);
  vtkGetMacro(Method, int);
  void SetMethodToStrainField() { this->SetMethod(STRAIN_FIELD); }
  void SetMethodToLinearVertex() { this->SetMethod(LINEAR_VERTEX); }
  ///@}

  ///@{
  /// Point ids of reference points A (translation) and B (rotation); -1 picks automatically:
  /// A nearest the source's area centroid, B farthest from A. Default (-1, -1).
  vtkSetVector2Macro(ReferencePointIds, vtkIdType);
  vtkGetVector2Macro(ReferencePointIds, vtkIdType);
  ///@}

  ///@{
  /// Newton stops when its step (or the error it predicts a step leaves) is below Tolerance
  /// times the larger of the source's and the target's bounding-box diagonals (default 1e-6).
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// Newton steps allowed per solve before the time step is halved (default 3000; up to 6
  /// halvings).
  vtkSetMacro(MaximumNumberOfIterations, int);
  vtkGetMacro(MaximumNumberOfIterations, int);
  ///@}

  ///@{
  /// Sub-steps each frame interval is split into before Newton runs (continuation; default 1).
  vtkSetMacro(ContinuationSteps, int);
  vtkGetMacro(ContinuationSteps, int);
  ///@}

  ///@{
  /// First time step of a block solved without the steps before it, for time-parallel runs
  /// (each process solves one contiguous block of frames; default 0 = no block). That step is
  /// solved straight from the source by continuation and the later ones follow on from it;
  /// earlier steps are still solved from the source in order. The frames of a block agree with
  /// a sequential run to the Newton tolerance.
  vtkSetMacro(BlockStartStep, int);
  vtkGetMacro(BlockStartStep, int);
  ///@}

  ///@{
  /// Threads that solve the frames (default 1; 0 = one per core). With more than one, meshes of
  /// 4,000 vertices or more with fewer than 70 frames per thread have each factorization and
  /// its solves split over two threads (frames solved in order, as sequentially). Otherwise,
  /// and with the threads left, the first request for a frame not yet solved solves every
  /// frame from there to the target at once, in contiguous blocks of time steps, each after
  /// the first started straight from the source as a time-parallel block is: the frames agree
  /// with a sequential run to the Newton tolerance, not bit for bit, and each block needs
  /// memory for a factorization of its own.
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// Frames solved since the cache was last dropped (each cached frame counts once).
  int GetNumberOfFrameSolves() const;

  vtkStrainInterpolationMorph(const vtkStrainInterpolationMorph&) = delete;
  void operator=(const vtkStrainInterpolationMorph&) = delete;

protected:
  vtkStrainInterpolationMorph();
  ~vtkStrainInterpolationMorph() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfTimeSteps = 31;
  int Interpolation = PRINCIPAL_STRETCH;
  int Method = STRAIN_FIELD;
  vtkIdType ReferencePointIds[2] = { -1, -1 };
  double Tolerance = 1e-6;
  int MaximumNumberOfIterations = 3000;
  int ContinuationSteps = 1;
  int BlockStartStep = 0;
  int NumberOfThreads = 1;

private:
  struct Internals;
  std::unique_ptr<Internals> Internal;
};
VTK_ABI_NAMESPACE_END

#endif
