// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialRemesh.h"

#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmRemesh.h"
#include "mmVTKComplex.h"
#include "mmVTKFilter.h"
#include "mmVTKStatistics.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cstring>

vtkStandardNewMacro(vtkMultiMaterialRemesh);

vtkMultiMaterialRemesh::vtkMultiMaterialRemesh() = default;
vtkMultiMaterialRemesh::~vtkMultiMaterialRemesh() = default;

int vtkMultiMaterialRemesh::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkMultiMaterialRemesh::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMultiBlockDataSet* input = vtkMultiBlockDataSet::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector);
  this->NumberOfInputTriangles = this->NumberOfOutputTriangles = 0;
  this->RemeshedMinimumAngle = this->ShareBelow30Degrees = 0;
  this->MaximumRelativeVolumeError = this->MaximumDistanceDone = 0;
  this->NumberOfIntersections = 0;
  this->Valid = false;
  if (!input || !output)
  {
    vtkErrorMacro("Input and output must be vtkMultiBlockDataSet.");
    return 0;
  }
  if (mmOutputPiece(request, outputVector) > 0)
  {
    mmEmptyLike(input, output);
    return 1;
  }
  mm::InterfaceComplex complex;
  mmComplexMapping mapping;
  std::string error;
  if (!mmMaterialsToComplex(input, complex, mapping, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  // Leaves of the input, in traversal order (mapping.Blocks' order).
  output->CopyStructure(input);
  output->GetFieldData()->ShallowCopy(input->GetFieldData());
  std::vector<vtkPolyData*> inBlocks;
  {
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(input->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto copy = vtkSmartPointer<vtkPolyData>::New();
      copy->ShallowCopy(it->GetCurrentDataObject());
      output->SetDataSet(it, copy);
      inBlocks.push_back(vtkPolyData::SafeDownCast(it->GetCurrentDataObject()));
    }
  }
  this->NumberOfInputTriangles = static_cast<vtkIdType>(complex.NumberOfTriangles());
  if (complex.NumberOfTriangles() == 0)
  {
    this->Valid = true;
    return 1;
  }
  mm::RemeshParameters p;
  p.TargetEdgeLength = this->TargetEdgeLength;
  p.Adaptive = this->Adaptive;
  p.Iterations = this->NumberOfIterations;
  p.MinimumAngle = this->MinimumAngle;
  p.MaximumDistance = this->MaximumDistance;
  p.VoxelSize = mapping.VoxelSize;
  p.HasLattice = mapping.HasLattice; // the voxel centres stay on their side
  p.Lattice = mapping.Lattice;
  p.PreserveVolume = this->PreserveVolume;
  for (std::size_t b = 0; b < mapping.BlockLabel.size(); ++b)
    if (mapping.BlockLabelValue[b] == static_cast<long double>(this->BackgroundLabel))
      p.FreeVolumeLabels.push_back(mapping.BlockLabel[b]);
  this->SetProgressText("Multi-material remesh");
  mm::QualitySummary before;
  const std::vector<mm::QualitySummary> blockBefore = mm::SummarizeQualityByLabel(complex.Points,
    complex.Triangles, complex.Inner, complex.Outer, complex.NumberOfLabels, before);
  const mm::RemeshResult r = mm::RemeshComplex(complex, p, mmProgress(this));
  if (r.Aborted)
  {
    output->Initialize();
    return 1;
  }
  this->NumberOfOutputTriangles = r.OutputTriangles;
  this->RemeshedMinimumAngle = r.MinimumAngle;
  this->ShareBelow30Degrees = r.ShareBelow30Degrees;
  this->MaximumRelativeVolumeError = r.MaximumRelativeVolumeError;
  this->MaximumDistanceDone = r.MaximumDistance;
  this->NumberOfIntersections = r.Intersections;
  this->Valid = r.Valid;
  if (!r.Valid)
  {
    if (this->FallBackToInput)
    {
      vtkErrorMacro(<< "remeshing failed its final checks (" << r.Failure
                    << "); the input is passed through unchanged");
      return 1; // the output already holds shallow copies of the input
    }
    vtkErrorMacro(<< "remeshing failed its final checks (" << r.Failure << ")");
    output->Initialize();
    return 0;
  }
  // Each compact label's value (tuple = compact id), in the type of the input blocks'
  // "BoundaryLabels" (their first tuple's own label, bytes copied), else as a number.
  vtkDataArray* proto = nullptr;
  for (std::size_t b = 0; b < mapping.Blocks.size() && !proto; ++b)
  {
    vtkDataArray* a =
      mapping.Blocks[b] ? mapping.Blocks[b]->GetCellData()->GetArray("BoundaryLabels") : nullptr;
    if (a && a->GetNumberOfComponents() == 2 && a->GetNumberOfTuples() > 0)
      proto = a;
  }
  auto values = proto ? vtkSmartPointer<vtkDataArray>::Take(proto->NewInstance())
                      : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkIntArray>::New());
  values->SetNumberOfTuples(std::max(0, complex.NumberOfLabels));
  values->Fill(-1);
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
  {
    const std::int32_t l = mapping.BlockLabel[b];
    if (l < 0 || l >= complex.NumberOfLabels)
      continue;
    vtkDataArray* a =
      mapping.Blocks[b] ? mapping.Blocks[b]->GetCellData()->GetArray("BoundaryLabels") : nullptr;
    if (proto && a && a->GetNumberOfComponents() == 2 && a->GetNumberOfTuples() > 0 &&
      a->GetDataType() == proto->GetDataType())
      std::memcpy(values->GetVoidPointer(l), a->GetVoidPointer(0), values->GetDataTypeSize());
    else
      values->SetComponent(l, 0, static_cast<double>(mapping.BlockLabelValue[b]));
  }
  mmComplexLabels geometryLabels;
  geometryLabels.Values = values;
  mm::QualitySummary after;
  const std::vector<mm::QualitySummary> blockAfter = mm::SummarizeQualityByLabel(
    complex.Points, complex.Triangles, complex.Inner, complex.Outer, complex.NumberOfLabels, after);
  {
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(output->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    std::size_t b = 0;
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++b)
    {
      if (b >= mapping.BlockLabel.size() || !inBlocks[b])
        continue;
      const std::int32_t label = mapping.BlockLabel[b];
      vtkSmartPointer<vtkPolyData> mesh = mmMaterialGeometry(complex, geometryLabels, label);
      vtkNew<vtkFieldData> fd;
      fd->DeepCopy(inBlocks[b]->GetFieldData());
      mesh->SetFieldData(fd);
      mmAddQuality(fd, blockBefore[label + 1], "Before");
      mmAddQuality(fd, blockAfter[label + 1], "After");
      output->SetDataSet(it, mesh);
    }
  }
  vtkFieldData* fd = output->GetFieldData();
  mmAddQuality(fd, before, "Before");
  mmAddQuality(fd, after, "After");
  mmSetScalar(fd, "RemeshTrianglesBefore", static_cast<double>(r.InputTriangles));
  mmSetScalar(fd, "RemeshTrianglesAfter", static_cast<double>(r.OutputTriangles));
  mmSetScalar(fd, "RemeshShareBelow30Degrees", r.ShareBelow30Degrees);
  mmSetScalar(fd, "RemeshMaximumRelativeVolumeError", r.MaximumRelativeVolumeError);
  mmSetScalar(fd, "RemeshMaximumDistance", r.MaximumDistance);
  mmSetScalar(fd, "RemeshIntersections", static_cast<double>(r.Intersections));
  mmSetScalar(fd, "RemeshRuns", r.Runs);
  return 1;
}

void vtkMultiMaterialRemesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetEdgeLength: " << this->TargetEdgeLength << "\n";
  os << indent << "Adaptive: " << this->Adaptive << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "MinimumAngle: " << this->MinimumAngle << "\n";
  os << indent << "MaximumDistance: " << this->MaximumDistance << "\n";
  os << indent << "PreserveVolume: " << this->PreserveVolume << "\n";
  os << indent << "FallBackToInput: " << this->FallBackToInput << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
}
