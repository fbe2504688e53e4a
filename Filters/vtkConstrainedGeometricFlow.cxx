// SPDX-License-Identifier: BSD-3-Clause
#include "vtkConstrainedGeometricFlow.h"

#include "Kernels/mmGeometricFlow.h"
#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmTiming.h"
#include "mmVTKComplex.h"
#include "mmVTKFilter.h"
#include "mmVTKStatistics.h"

#include "vtkCellArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <algorithm>

vtkStandardNewMacro(vtkConstrainedGeometricFlow);

vtkConstrainedGeometricFlow::vtkConstrainedGeometricFlow() = default;
vtkConstrainedGeometricFlow::~vtkConstrainedGeometricFlow() = default;

int vtkConstrainedGeometricFlow::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkConstrainedGeometricFlow::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMultiBlockDataSet* input = vtkMultiBlockDataSet::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector);
  this->NumberOfIterationsDone = 0;
  this->NumberOfRejectedMoves = this->NumberOfIntersectionRepairs = 0;
  this->NumberOfRemainingIntersections = this->NumberOfDiagonalFlips = 0;
  this->MaximumRelativeVolumeError = this->MaximumDisplacementDone = 0;
  if (!input || !output)
  {
    vtkErrorMacro("Input and output must be vtkMultiBlockDataSet.");
    return 0;
  }
  if (mmOutputPiece(request, outputVector) > 0)
  {
    // Piece 0 holds the smoothed meshes; this piece gets the same blocks, empty.
    mmEmptyLike(input, output);
    return 1;
  }
  // MM_FLOW_TIMING=1 prints the filter's own phases (conversions, quality) to stderr.
  mm::PhaseTimer timer("flow filter", "MM_FLOW_TIMING");
  mm::InterfaceComplex complex;
  mmComplexMapping mapping;
  std::string error;
  if (!mmMaterialsToComplex(input, complex, mapping, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  timer.Lap("blocks to complex");
  // Output: same structure; every leaf a shallow copy that will get new points.
  output->CopyStructure(input);
  std::vector<vtkSmartPointer<vtkPolyData>> outBlocks;
  {
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(input->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto copy = vtkSmartPointer<vtkPolyData>::New();
      copy->ShallowCopy(it->GetCurrentDataObject());
      output->SetDataSet(it, copy);
      outBlocks.push_back(copy);
    }
  }
  output->GetFieldData()->ShallowCopy(input->GetFieldData());
  if (complex.NumberOfTriangles() == 0)
  {
    return 1;
  }
  // Free-volume labels: the background block, if present.
  mm::FlowParameters p;
  p.NumberOfIterations = this->NumberOfIterations;
  p.TimeStep = this->TimeStep;
  p.TangentialWeight = this->TangentialWeight;
  p.BandHalfWidth = this->BandHalfWidth;
  p.ExactVoxelCentres = this->ExactVoxelCentres;
  p.HasLattice = mapping.HasLattice;
  p.Lattice = mapping.Lattice;
  p.CurveSmoothing = this->CurveSmoothing;
  p.PreserveVolume = this->PreserveVolume;
  p.MaximumDisplacement = this->MaximumDisplacement;
  p.ConvergenceTolerance = this->ConvergenceTolerance;
  p.PreventIntersections = this->PreventIntersections;
  p.MinimumAngle = this->MinimumAngle;
  p.FlipDiagonals = this->FlipDiagonals;
  p.VoxelSize = mapping.VoxelSize;
  // Block b holds complex label mapping.BlockLabel[b]; the background block, if any, keeps no
  // volume.
  const std::vector<std::int32_t>& blockLabel = mapping.BlockLabel;
  for (std::size_t b = 0; b < blockLabel.size(); ++b)
    if (mapping.BlockLabelValue[b] == static_cast<long double>(this->BackgroundLabel))
      p.FreeVolumeLabels.push_back(blockLabel[b]);
  this->SetProgressText("Constrained geometric flow");
  mm::QualitySummary before;
  const std::vector<mm::QualitySummary> blockBefore = mm::SummarizeQualityByLabel(complex.Points,
    complex.Triangles, complex.Inner, complex.Outer, complex.NumberOfLabels, before);
  timer.Lap("quality before");
  const mm::FlowResult r = mm::RunGeometricFlow(complex, p, mmProgress(this));
  timer.Lap("flow kernel");
  if (r.Aborted)
  {
    output->Initialize();
    return 1;
  }
  this->NumberOfIterationsDone = r.Iterations;
  this->NumberOfRejectedMoves = r.RejectedMoves;
  this->NumberOfIntersectionRepairs = r.IntersectionRepairs;
  this->NumberOfRemainingIntersections = r.RemainingIntersections;
  this->MaximumRelativeVolumeError = r.MaximumRelativeVolumeError;
  this->MaximumDisplacementDone = r.MaximumDisplacement;
  this->NumberOfDiagonalFlips = r.DiagonalFlips;
  if (this->PreserveVolume && r.MaximumRelativeVolumeError > 1e-3)
  {
    vtkWarningMacro(<< "a material's volume is off by " << 100 * r.MaximumRelativeVolumeError
                    << " % after the flow (too few movable vertices)");
  }
  if (r.RemainingIntersections > 0)
  {
    vtkWarningMacro(<< r.RemainingIntersections << " triangle pairs still intersect");
  }
  mm::QualitySummary after;
  const std::vector<mm::QualitySummary> blockAfter = mm::SummarizeQualityByLabel(
    complex.Points, complex.Triangles, complex.Inner, complex.Outer, complex.NumberOfLabels, after);
  timer.Lap("quality after");
  // The faces whose diagonal flipped: each block's cells anew from their complex triangles,
  // in the block's own cell order (cell data stays with its cell: a face's two triangles keep
  // their labels) and orientation (outward of the block's label).
  std::vector<std::int32_t> localOf;
  if (r.DiagonalFlips > 0)
    localOf.assign(complex.NumberOfPoints(), -1);
  for (std::size_t b = 0; b < outBlocks.size() && r.DiagonalFlips > 0; ++b)
  {
    const auto& map = mapping.PointToVertex[b];
    const auto& cells = mapping.CellToTriangle[b];
    for (std::size_t q = 0; q < map.size(); ++q)
      localOf[static_cast<std::size_t>(map[q])] = static_cast<std::int32_t>(q);
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(cells.size()) + 1);
    connectivity->SetNumberOfValues(3 * static_cast<vtkIdType>(cells.size()));
    bool complete = true;
    vtkCellArray* old = outBlocks[b]->GetPolys();
    vtkNew<vtkIdList> scratch;
    for (std::size_t q = 0; q < cells.size(); ++q)
    {
      const std::size_t t = static_cast<std::size_t>(cells[q]);
      const std::int32_t* tri = &complex.Triangles[3 * t];
      // A cell whose face kept (or got back) its diagonal keeps its own point ids, as they were.
      vtkIdType npts = 0;
      const vtkIdType* pts = nullptr;
      old->GetCellAtId(static_cast<vtkIdType>(q), npts, pts, scratch);
      bool same = npts == 3;
      for (int a = 0; a < 3 && same; ++a)
      {
        const std::int32_t v = map[static_cast<std::size_t>(pts[a])];
        same = v == tri[0] || v == tri[1] || v == tri[2];
      }
      const bool inner = complex.Inner[t] == blockLabel[b];
      const std::int32_t order[3] = { tri[0], inner ? tri[1] : tri[2], inner ? tri[2] : tri[1] };
      for (int a = 0; a < 3; ++a)
      {
        const std::int32_t local =
          same ? static_cast<std::int32_t>(pts[a]) : localOf[static_cast<std::size_t>(order[a])];
        complete = complete && local >= 0;
        connectivity->SetValue(3 * static_cast<vtkIdType>(q) + a, local);
      }
      offsets->SetValue(static_cast<vtkIdType>(q), 3 * static_cast<vtkIdType>(q));
    }
    offsets->SetValue(
      static_cast<vtkIdType>(cells.size()), 3 * static_cast<vtkIdType>(cells.size()));
    for (const std::int32_t v : map)
      localOf[static_cast<std::size_t>(v)] = -1;
    if (!complete)
    {
      // A flipped face's corner missing from a block holding the face: no partition does this.
      vtkErrorMacro("a flipped voxel face has a corner outside a block that holds it");
      output->Initialize();
      return 0;
    }
    vtkNew<vtkCellArray> polys;
    polys->SetData(offsets, connectivity);
    outBlocks[b]->SetPolys(polys);
  }
  // New points: each block's points from the one complex position of their vertex.
  for (std::size_t b = 0; b < outBlocks.size(); ++b)
  {
    const auto& map = mapping.PointToVertex[b];
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(static_cast<vtkIdType>(map.size()));
    double* d = static_cast<double*>(pts->GetVoidPointer(0));
    for (std::size_t q = 0; q < map.size(); ++q)
      std::copy_n(&complex.Points[3 * static_cast<std::size_t>(map[q])], 3, d + 3 * q);
    outBlocks[b]->SetPoints(pts);
    vtkNew<vtkFieldData> fd;
    fd->ShallowCopy(outBlocks[b]->GetFieldData());
    outBlocks[b]->SetFieldData(fd);
    mmAddQuality(fd, blockBefore[blockLabel[b] + 1], "Before");
    mmAddQuality(fd, blockAfter[blockLabel[b] + 1], "After");
  }
  vtkFieldData* fd = output->GetFieldData();
  mmAddQuality(fd, before, "Before");
  mmAddQuality(fd, after, "After");
  mmAddFlowFigures(fd, r);
  timer.Lap("complex to blocks");
  return 1;
}

void vtkConstrainedGeometricFlow::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "TimeStep: " << this->TimeStep << "\n";
  os << indent << "TangentialWeight: " << this->TangentialWeight << "\n";
  os << indent << "BandHalfWidth: " << this->BandHalfWidth << "\n";
  os << indent << "ExactVoxelCentres: " << this->ExactVoxelCentres << "\n";
  os << indent << "CurveSmoothing: " << this->CurveSmoothing << "\n";
  os << indent << "PreserveVolume: " << this->PreserveVolume << "\n";
  os << indent << "MaximumDisplacement: " << this->MaximumDisplacement << "\n";
  os << indent << "ConvergenceTolerance: " << this->ConvergenceTolerance << "\n";
  os << indent << "PreventIntersections: " << this->PreventIntersections << "\n";
  os << indent << "MinimumAngle: " << this->MinimumAngle << "\n";
  os << indent << "FlipDiagonals: " << this->FlipDiagonals << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
}
