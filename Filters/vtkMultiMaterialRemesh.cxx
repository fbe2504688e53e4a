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

namespace
{

/// Material `self`'s mesh from the complex, as mmComplexToMaterials lays it out; `values[l]`
/// (l a compact label) points at the bytes of label l's value in `proto`'s type, or is null.
vtkSmartPointer<vtkPolyData> MaterialBlock(const mm::InterfaceComplex& c, std::int32_t self,
  vtkDataArray* proto, const std::vector<const void*>& values,
  const std::vector<long double>& numeric)
{
  std::vector<std::int64_t> entries;
  for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
  {
    if (c.Inner[t] == self)
      entries.push_back(2 * static_cast<std::int64_t>(t));
    else if (c.Outer[t] == self)
      entries.push_back(2 * static_cast<std::int64_t>(t) + 1);
  }
  std::vector<std::int32_t> used;
  for (const std::int64_t e : entries)
    for (int k = 0; k < 3; ++k)
      used.push_back(c.Triangles[3 * (e >> 1) + k]);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<std::int32_t> local(c.NumberOfPoints(), -1);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(used.size()));
  vtkNew<vtkIdTypeArray> gids;
  gids->SetName("GlobalIds");
  gids->SetNumberOfTuples(static_cast<vtkIdType>(used.size()));
  vtkNew<vtkUnsignedCharArray> classes;
  classes->SetName("LabelCount");
  classes->SetNumberOfTuples(static_cast<vtkIdType>(used.size()));
  double* p = static_cast<double*>(points->GetVoidPointer(0));
  for (std::size_t q = 0; q < used.size(); ++q)
  {
    const std::int32_t v = used[q];
    local[v] = static_cast<std::int32_t>(q);
    std::memcpy(p + 3 * q, &c.Points[3 * static_cast<std::size_t>(v)], 3 * sizeof(double));
    gids->SetValue(static_cast<vtkIdType>(q), v);
    classes->SetValue(static_cast<vtkIdType>(q), c.LabelCount[v]);
  }
  const vtkIdType n = static_cast<vtkIdType>(entries.size());
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfTuples(n + 1);
  conn->SetNumberOfTuples(3 * n);
  auto bl = proto ? vtkSmartPointer<vtkDataArray>::Take(proto->NewInstance())
                  : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkIntArray>::New());
  bl->SetName("BoundaryLabels");
  bl->SetNumberOfComponents(2);
  bl->SetNumberOfTuples(n);
  const int es = bl->GetDataTypeSize();
  for (vtkIdType e = 0; e < n; ++e)
  {
    const std::int64_t t = entries[e] >> 1;
    const bool flip = entries[e] & 1;
    const std::int32_t* tri = &c.Triangles[3 * t];
    offsets->SetValue(e, 3 * e);
    conn->SetValue(3 * e, local[tri[0]]);
    conn->SetValue(3 * e + 1, local[flip ? tri[2] : tri[1]]);
    conn->SetValue(3 * e + 2, local[flip ? tri[1] : tri[2]]);
    const std::int32_t two[2] = { self, flip ? c.Inner[t] : c.Outer[t] };
    for (int k = 0; k < 2; ++k)
    {
      const std::size_t l = static_cast<std::size_t>(two[k] + 1);
      if (proto && l < values.size() && values[l])
        std::memcpy(static_cast<char*>(bl->GetVoidPointer(0)) + es * (2 * e + k), values[l], es);
      else
        bl->SetComponent(
          e, k, l < numeric.size() && two[k] >= 0 ? static_cast<double>(numeric[l]) : -1.0);
    }
  }
  offsets->SetValue(n, 3 * n);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  mesh->GetPointData()->SetGlobalIds(gids);
  mesh->GetPointData()->AddArray(classes);
  mesh->GetCellData()->AddArray(bl);
  return mesh;
}
} // namespace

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
  if (this->Adaptive)
  {
    vtkErrorMacro("Adaptive remeshing is not implemented yet; turn Adaptive off.");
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
  p.Adaptive = false;
  p.Iterations = this->NumberOfIterations;
  p.MinimumAngle = this->MinimumAngle;
  p.MaximumDistance = this->MaximumDistance;
  p.VoxelSize = mapping.VoxelSize;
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
  // The value bytes of every compact label, from the input blocks' "BoundaryLabels".
  vtkDataArray* proto = nullptr;
  std::vector<const void*> values(static_cast<std::size_t>(complex.NumberOfLabels) + 1, nullptr);
  std::vector<long double> numeric(values.size(), -1);
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
  {
    const std::size_t l = static_cast<std::size_t>(mapping.BlockLabel[b] + 1);
    if (l < numeric.size())
      numeric[l] = mapping.BlockLabelValue[b];
    vtkDataArray* a =
      mapping.Blocks[b] ? mapping.Blocks[b]->GetCellData()->GetArray("BoundaryLabels") : nullptr;
    if (a && a->GetNumberOfComponents() == 2 && a->GetNumberOfTuples() > 0)
    {
      if (!proto)
        proto = a;
      if (a->GetDataType() == proto->GetDataType() && l < values.size())
        values[l] = a->GetVoidPointer(0);
    }
  }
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
      vtkSmartPointer<vtkPolyData> mesh = MaterialBlock(complex, label, proto, values, numeric);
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
