// SPDX-License-Identifier: BSD-3-Clause
#include "vtkConstrainedGeometricFlow.h"

#include "Kernels/mmGeometricFlow.h"
#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmTiming.h"
#include "mmVTKComplex.h"
#include "mmVTKFilter.h"
#include "mmVTKStatistics.h"

#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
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
  this->NumberOfRemainingIntersections = 0;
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
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
}
