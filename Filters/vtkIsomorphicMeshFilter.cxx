#include "vtkIsomorphicMeshFilter.h"

#include "Core/IsomorphicMesh.h"
#include "vtkStrainMorphConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

VTK_ABI_NAMESPACE_BEGIN
vtkStandardNewMacro(vtkIsomorphicMeshFilter);

namespace
{
vtkSmartPointer<vtkPolyData> makeMesh(const strainmorph::Points& V,
  const strainmorph::IsomorphicMeshes& meshes, const strainmorph::CoordinatePlane& plane,
  int inputBoundaryPoints,
  double minimumAngle)
{
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  strainmorph::writePoints(V, plane, points);
  mesh->SetPoints(points);
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(meshes.triangles.rows(), 3 * meshes.triangles.rows());
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    const vtkIdType ids[3] = { meshes.triangles(t, 0), meshes.triangles(t, 1),
      meshes.triangles(t, 2) };
    triangles->InsertNextCell(3, ids);
  }
  mesh->SetPolys(triangles);

  vtkNew<vtkIntArray> anchors;
  anchors->SetName("AnchorId");
  anchors->SetNumberOfValues(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    anchors->SetValue(v, meshes.anchorIds[v]);
  }
  mesh->GetPointData()->AddArray(anchors);
  vtkNew<vtkIntArray> patches;
  patches->SetName("PatchId");
  patches->SetNumberOfValues(meshes.triangles.rows());
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    patches->SetValue(t, meshes.patchIds[t]);
  }
  mesh->GetCellData()->AddArray(patches);

  auto addCount = [&](const char* name, int value) {
    vtkNew<vtkIntArray> array;
    array->SetName(name);
    array->InsertNextValue(value);
    mesh->GetFieldData()->AddArray(array);
  };
  addCount("InputBoundaryPoints", inputBoundaryPoints);
  addCount("SteinerPoints", static_cast<int>(V.rows()) - inputBoundaryPoints);
  addCount("Triangles", static_cast<int>(meshes.triangles.rows()));
  addCount("Patches", meshes.patches);
  vtkNew<vtkDoubleArray> angle;
  angle->SetName("MinimumAngle");
  angle->InsertNextValue(minimumAngle);
  mesh->GetFieldData()->AddArray(angle);
  return mesh;
}
} // namespace

vtkIsomorphicMeshFilter::vtkIsomorphicMeshFilter()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
}

void vtkIsomorphicMeshFilter::SetTargetConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkIsomorphicMeshFilter::SetTargetData(vtkDataObject* target)
{
  this->SetInputData(1, target);
}

int vtkIsomorphicMeshFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkIsomorphicMeshFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* inputs[2] = { vtkPointSet::GetData(inputVector[0], 0),
    vtkPointSet::GetData(inputVector[1], 0) };
  if (!inputs[0] || !inputs[1])
  {
    vtkErrorMacro(<< "both a source (port 0) and a target (port 1) shape are required");
    return 0;
  }
  strainmorph::Shape shapes[2];
  strainmorph::CoordinatePlane planes[2];
  const char* names[2] = { "source", "target" };
  this->UpdateProgress(0.0);
  for (int s = 0; s < 2; ++s)
  {
    const strainmorph::Status status = strainmorph::readShape(inputs[s], names[s], shapes[s], planes[s]);
    if (!status.ok)
    {
      vtkErrorMacro(<< status.message);
      return 0;
    }
  }
  strainmorph::IsomorphicMeshOptions options;
  options.targetEdgeLength = this->TargetEdgeLength;
  options.mergeThreshold = this->MergeThreshold;
  options.optimize = this->Optimize != 0;
  options.threads = this->NumberOfThreads;
  strainmorph::IsomorphicMeshes meshes;
  // Meshing takes 95% of the progress bar, making the output datasets the rest.
  const auto progress = [this](double fraction) {
    this->UpdateProgress(0.95 * fraction);
    return !this->GetAbortExecute();
  };
  const strainmorph::Status status =
    strainmorph::buildIsomorphicMeshes(shapes[0], shapes[1], options, meshes, progress);
  if (this->GetAbortExecute())
  {
    vtkWarningMacro(<< "meshing was aborted; the outputs are empty");
    return 1;
  }
  if (!status.ok)
  {
    vtkErrorMacro(<< status.message);
    return 0;
  }
  // Shapes that differ strongly (a hole against a slit, a coarse outline against a detailed
  // one) can need more points than the budget, and their morphs are slower: the user hears of it.
  if (meshes.pointBudget > 0 && meshes.source.rows() > meshes.pointBudget)
  {
    vtkWarningMacro(<< "the meshes have " << meshes.source.rows()
                    << " points, more than the automatic density's target of "
                    << meshes.pointBudget
                    << " (twice the boundary points of both shapes): the shapes differ so much "
                       "that the map between them is strongly anisotropic (smallest angles "
                    << meshes.sourceMinimumAngle << " and " << meshes.targetMinimumAngle
                    << " degrees); morphs of these meshes take longer");
  }
  vtkPolyData::GetData(outputVector, 0)->ShallowCopy(makeMesh(meshes.source, meshes, planes[0],
    meshes.sourceBoundaryPoints, meshes.sourceMinimumAngle));
  vtkPolyData::GetData(outputVector, 1)->ShallowCopy(makeMesh(meshes.target, meshes, planes[1],
    meshes.targetBoundaryPoints, meshes.targetMinimumAngle));
  this->UpdateProgress(1.0);
  return 1;
}

void vtkIsomorphicMeshFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetEdgeLength: " << this->TargetEdgeLength << "\n";
  os << indent << "MergeThreshold: " << this->MergeThreshold << "\n";
  os << indent << "Optimize: " << this->Optimize << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
VTK_ABI_NAMESPACE_END
