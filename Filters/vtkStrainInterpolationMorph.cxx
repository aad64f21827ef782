#include "vtkStrainInterpolationMorph.h"

#include "Core/Morph.h"
#include "vtkStrainMorphConversion.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"

#include <string>
#include <vector>

VTK_ABI_NAMESPACE_BEGIN
struct vtkStrainInterpolationMorph::Internals
{
  strainmorph::Morph Morph;
  /// When Morph was built; it is stale once the filter or an input is modified after this.
  vtkTimeStamp BuildTime;
  bool Built = false;
  /// The coordinate planes of the inputs (the same constant axis, at two offsets).
  strainmorph::CoordinatePlane SourcePlane;
  strainmorph::CoordinatePlane TargetPlane;
};

vtkStandardNewMacro(vtkStrainInterpolationMorph);

namespace
{
template <typename Array>
void addFieldValue(vtkFieldData* fields, const char* name, typename Array::ValueType value)
{
  vtkNew<Array> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fields->AddArray(array);
}

void addCellValues(vtkCellData* cellData, const char* name, const Eigen::VectorXd& values)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfValues(values.size());
  for (Eigen::Index c = 0; c < values.size(); ++c)
  {
    array->SetValue(c, values(c));
  }
  cellData->AddArray(array);
}

void addCellStrain(vtkCellData* cellData, const strainmorph::StrainField& strain)
{
  const char* names[3] = { "epsilon_x", "epsilon_y", "gamma_xy" };
  for (int component = 0; component < 3; ++component)
  {
    addCellValues(cellData, names[component], strain.col(component));
  }
}

strainmorph::MorphOptions coreOptions(vtkStrainInterpolationMorph* filter)
{
  strainmorph::MorphOptions options;
  options.method = filter->GetMethod() == vtkStrainInterpolationMorph::LINEAR_VERTEX
    ? strainmorph::MorphMethod::LinearVertex
    : strainmorph::MorphMethod::StrainField;
  switch (filter->GetInterpolation())
  {
    case vtkStrainInterpolationMorph::LINEAR:
      options.interpolation = strainmorph::Interpolation::Linear;
      break;
    case vtkStrainInterpolationMorph::PRINCIPAL_STRETCH:
      options.interpolation = strainmorph::Interpolation::PrincipalStretch;
      break;
    default:
      options.interpolation = strainmorph::Interpolation::Modified;
  }
  const vtkIdType* ids = filter->GetReferencePointIds();
  options.reference = { static_cast<int>(ids[0]), static_cast<int>(ids[1]) };
  options.numberOfTimeSteps = filter->GetNumberOfTimeSteps();
  options.tolerance = filter->GetTolerance();
  options.maximumIterations = filter->GetMaximumNumberOfIterations();
  options.continuationSteps = filter->GetContinuationSteps();
  options.blockStartStep = filter->GetBlockStartStep();
  options.threads = filter->GetNumberOfThreads();
  return options;
}
/// out gets the frame's attributes at t: each array that source and target both have (by name,
/// with the same type, components and tuples) between the two, linearly for floating-point
/// values and the nearer end's for integers (ids, labels), so that t = 1 has the target's; the
/// source's other arrays as they are.
void interpolateAttributes(
  vtkDataSetAttributes* source, vtkDataSetAttributes* target, double t, vtkDataSetAttributes* out)
{
  out->PassData(source);
  for (int i = 0; t > 0.0 && i < source->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* from = source->GetArray(i); // null for string arrays
    vtkDataArray* to = from && from->GetName() ? target->GetArray(from->GetName()) : nullptr;
    if (!to || to->GetDataType() != from->GetDataType() ||
      to->GetNumberOfComponents() != from->GetNumberOfComponents() ||
      to->GetNumberOfTuples() != from->GetNumberOfTuples())
    {
      continue;
    }
    const bool floating = from->GetDataType() == VTK_FLOAT || from->GetDataType() == VTK_DOUBLE;
    if (t >= 1.0 || !floating)
    {
      // An end's own array, shared as PassData shares the source's; AddArray puts it in the
      // place of the source's, keeping its attribute role.
      out->AddArray(t < 0.5 ? from : to);
      continue;
    }
    vtkSmartPointer<vtkDataArray> mixed = vtk::TakeSmartPointer(from->NewInstance());
    mixed->SetNumberOfComponents(from->GetNumberOfComponents());
    mixed->SetNumberOfTuples(from->GetNumberOfTuples());
    const int components = from->GetNumberOfComponents();
    for (vtkIdType tuple = 0; tuple < from->GetNumberOfTuples(); ++tuple)
    {
      for (int component = 0; component < components; ++component)
      {
        mixed->SetComponent(tuple, component,
          (1.0 - t) * from->GetComponent(tuple, component) + t * to->GetComponent(tuple, component));
      }
    }
    mixed->SetName(from->GetName());
    out->AddArray(mixed);
  }
}
} // namespace

vtkStrainInterpolationMorph::vtkStrainInterpolationMorph()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
}

vtkStrainInterpolationMorph::~vtkStrainInterpolationMorph() = default;

void vtkStrainInterpolationMorph::SetTargetConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkStrainInterpolationMorph::SetTargetData(vtkDataObject* target)
{
  this->SetInputData(1, target);
}

int vtkStrainInterpolationMorph::GetNumberOfFrameSolves() const
{
  return this->Internal->Built ? this->Internal->Morph.framesSolved : 0;
}

int vtkStrainInterpolationMorph::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkStrainInterpolationMorph::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int count = std::max(2, this->NumberOfTimeSteps);
  std::vector<double> times(count);
  for (int k = 0; k < count; ++k)
  {
    times[k] = static_cast<double>(k) / (count - 1);
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), count);
  const double range[2] = { 0.0, 1.0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkStrainInterpolationMorph::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The shapes are static: our time is not theirs.
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* inInfo = inputVector[port]->GetInformationObject(0))
    {
      inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
  }
  return 1;
}

int vtkStrainInterpolationMorph::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outInfo);
  if (!source || !target)
  {
    vtkErrorMacro(<< "both a source (port 0) and a target (port 1) mesh are required");
    return 0;
  }

  Internals& internal = *this->Internal;
  const vtkMTimeType built = internal.BuildTime.GetMTime();
  if (!internal.Built || this->GetMTime() > built || source->GetMTime() > built ||
    target->GetMTime() > built)
  {
    internal.Built = false;
    internal.BuildTime.Modified();
    strainmorph::VtkPlanarMesh sourceMesh;
    strainmorph::VtkPlanarMesh targetMesh;
    strainmorph::Status status = strainmorph::readPlanarMesh(source, "source", sourceMesh);
    if (status.ok)
    {
      status = strainmorph::readPlanarMesh(target, "target", targetMesh);
    }
    if (status.ok && sourceMesh.points.rows() != targetMesh.points.rows())
    {
      status = strainmorph::Status::failure("source has " +
        std::to_string(sourceMesh.points.rows()) + " points but target has " +
        std::to_string(targetMesh.points.rows()));
    }
    if (status.ok && sourceMesh.cells.rows() != targetMesh.cells.rows())
    {
      status = strainmorph::Status::failure("source has " +
        std::to_string(sourceMesh.cells.rows()) + " cells but target has " +
        std::to_string(targetMesh.cells.rows()) + ": the meshes must have identical connectivity");
    }
    if (status.ok && sourceMesh.plane.normalAxis != targetMesh.plane.normalAxis)
    {
      status = strainmorph::Status::failure(std::string("the source mesh lies in a plane of constant ") +
        sourceMesh.plane.normalName() + " but the target in one of constant " +
        targetMesh.plane.normalName() + ": give both in planes of one kind");
    }
    for (Eigen::Index c = 0; status.ok && c < sourceMesh.cells.rows(); ++c)
    {
      if (sourceMesh.cells.row(c) != targetMesh.cells.row(c))
      {
        status = strainmorph::Status::failure("cell " + std::to_string(c) +
          " has different points in source and target: the meshes must have identical "
          "connectivity");
      }
    }
    if (status.ok)
    {
      if (this->Interpolation < LINEAR || this->Interpolation > PRINCIPAL_STRETCH)
      {
        status = strainmorph::Status::failure("Interpolation must be 0 (Linear), 1 (Modified) or "
                                              "2 (PrincipalStretch), not " +
          std::to_string(this->Interpolation));
      }
      else if (this->Method < STRAIN_FIELD || this->Method > LINEAR_VERTEX)
      {
        status = strainmorph::Status::failure(
          "Method must be 0 (StrainField) or 1 (LinearVertex), not " + std::to_string(this->Method));
      }
    }
    if (status.ok)
    {
      status = strainmorph::createMorph(
        sourceMesh.points, targetMesh.points, sourceMesh.cells, coreOptions(this), internal.Morph);
    }
    if (!status.ok)
    {
      vtkErrorMacro(<< status.message);
      return 0;
    }
    internal.SourcePlane = sourceMesh.plane;
    internal.TargetPlane = targetMesh.plane;
    internal.Built = true;
  }

  double t = 0.0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  if (!(t >= 0.0 && t <= 1.0))
  {
    vtkWarningMacro(<< "requested time " << t << " is outside [0, 1]; clamped");
    t = std::clamp(t, 0.0, 1.0);
  }
  const strainmorph::Frame frame =
    strainmorph::morphFrame(internal.Morph, t, [this](double fraction) {
      this->UpdateProgress(fraction);
      return !this->GetAbortExecute();
    });
  if (frame.aborted)
  {
    // The output carries no DATA_TIME_STEP, so the pipeline asks again next time.
    vtkWarningMacro(<< "aborted at t = " << t << "; the frames solved so far are kept");
    return 1;
  }
  if (!frame.converged)
  {
    vtkWarningMacro(<< "the frame at t = " << t << " did not converge: residual W = "
                    << frame.residual << " after " << frame.work.iterations
                    << " Newton iterations; it is the best valid configuration found");
  }
  if (frame.invalidCells > 0)
  {
    vtkWarningMacro(<< frame.invalidCells << " cells are inverted or degenerate at t = " << t
                    << (this->Method == LINEAR_VERTEX ? " (LinearVertex does not prevent it)" : ""));
  }

  // Topology comes from the source, arrays from both inputs.
  vtkNew<vtkUnstructuredGrid> result;
  vtkNew<vtkPoints> points;
  strainmorph::CoordinatePlane plane = internal.SourcePlane;
  plane.offset = (1.0 - t) * internal.SourcePlane.offset + t * internal.TargetPlane.offset;
  strainmorph::writePoints(frame.positions, plane, points);
  result->SetPoints(points);
  const vtkIdType cellCount = source->GetNumberOfCells();
  result->Allocate(cellCount);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cellCount; ++c)
  {
    source->GetCellPoints(c, ids);
    result->InsertNextCell(source->GetCellType(c), ids);
  }
  interpolateAttributes(source->GetPointData(), target->GetPointData(), t, result->GetPointData());
  interpolateAttributes(source->GetCellData(), target->GetCellData(), t, result->GetCellData());
  addCellStrain(result->GetCellData(), frame.cellStrain);
  addCellValues(result->GetCellData(), "strain_mismatch", frame.strainMismatch);
  addCellValues(result->GetCellData(), "area_ratio", frame.areaRatio);

  vtkNew<vtkDoubleArray> displacement;
  displacement->SetName("Displacement");
  displacement->SetNumberOfComponents(3);
  displacement->SetNumberOfTuples(frame.positions.rows());
  const strainmorph::Points& start = internal.Morph.source;
  double moved[3];
  moved[plane.normalAxis] = t * (internal.TargetPlane.offset - internal.SourcePlane.offset);
  for (Eigen::Index p = 0; p < frame.positions.rows(); ++p)
  {
    moved[plane.xAxis()] = frame.positions(p, 0) - start(p, 0);
    moved[plane.yAxis()] = frame.positions(p, 1) - start(p, 1);
    displacement->SetTuple(p, moved);
  }
  result->GetPointData()->AddArray(displacement);

  vtkFieldData* fields = result->GetFieldData();
  addFieldValue<vtkDoubleArray>(fields, "Time", t);
  addFieldValue<vtkIntArray>(fields, "NewtonIterations", frame.work.iterations);
  addFieldValue<vtkIntArray>(fields, "Factorizations", frame.work.factorizations);
  addFieldValue<vtkIntArray>(
    fields, "ConjugateGradientIterations", frame.work.conjugateGradientIterations);
  addFieldValue<vtkDoubleArray>(fields, "Residual", frame.residual);
  addFieldValue<vtkIntArray>(fields, "Converged", frame.converged ? 1 : 0);
  vtkNew<vtkIdTypeArray> reference;
  reference->SetName("ReferencePointIds");
  reference->InsertNextValue(internal.Morph.reference.a);
  reference->InsertNextValue(internal.Morph.reference.b);
  fields->AddArray(reference);

  output->ShallowCopy(result);
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
  return 1;
}

void vtkStrainInterpolationMorph::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfTimeSteps: " << this->NumberOfTimeSteps << "\n";
  os << indent << "Interpolation: " << this->Interpolation << "\n";
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "ReferencePointIds: " << this->ReferencePointIds[0] << " "
     << this->ReferencePointIds[1] << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumNumberOfIterations: " << this->MaximumNumberOfIterations << "\n";
  os << indent << "ContinuationSteps: " << this->ContinuationSteps << "\n";
  os << indent << "BlockStartStep: " << this->BlockStartStep << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
VTK_ABI_NAMESPACE_END
