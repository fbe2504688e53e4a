// SPDX-License-Identifier: BSD-3-Clause
#include "vtkNonManifoldCure.h"

#include "Kernels/mmVoxelCures.h"
#include "mmVTKFilter.h"
#include "mmVTKLabels.h"
#include "mmVTKStatistics.h"

#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkTable.h"

vtkStandardNewMacro(vtkNonManifoldCure);

vtkNonManifoldCure::vtkNonManifoldCure()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkNonManifoldCure::~vtkNonManifoldCure() = default;

vtkTable* vtkNonManifoldCure::GetNonManifoldStatistics()
{
  return this->NonManifoldStatistics;
}

vtkTable* vtkNonManifoldCure::GetTinyRegionStatistics()
{
  return this->TinyRegionStatistics;
}

int vtkNonManifoldCure::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkNonManifoldCure::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->NonManifoldStatistics->Initialize();
  this->TinyRegionStatistics->Initialize();
  this->NumberOfIterations = 0;
  this->NumberOfVoxelsRelabelled = 0;
  this->InitialNonManifoldVertices = this->InitialNonManifoldEdges = 0;
  mm::CureParameters p;
  p.CureTinyRegions = this->MinimumRegionSize > 1;
  p.Tiny.MinimumRegionSize = this->MinimumRegionSize;
  p.Tiny.KeepLargestRegion = this->KeepLargestRegion;
  p.NonManifold.Seed = this->Seed;
  p.NonManifold.JoinLoops = this->JoinLoops;
  p.NonManifold.MaximumLoops = this->MaximumLoops;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = mmSelectsPointOrCellData(this)
    ? this->GetInputArrayToProcess(0, inputVector, association)
    : nullptr;
  mm::CureResult r;
  const char* text = p.CureTinyRegions ? "Tiny-region and non-manifold cures" : "Non-manifold cure";
  const int status = mmCureRequest(
    this, array, association, inputVector, outputVector, this->BackgroundLabel, p, text, r);
  if (status < 2)
  {
    return status; // 0: error (reported), 1: nothing to add (empty image, abort)
  }
  vtkImageData* output = vtkImageData::GetData(outputVector);
  this->NumberOfIterations = static_cast<int>(r.Iterations.size());
  this->NumberOfVoxelsRelabelled = r.VoxelsRelabelled;
  if (!r.Iterations.empty() && !r.Iterations[0].NonManifold.Loops.empty())
  {
    this->InitialNonManifoldVertices = r.Iterations[0].NonManifold.Loops[0].Vertices;
    this->InitialNonManifoldEdges = r.Iterations[0].NonManifold.Loops[0].Edges;
  }
  mmNonManifoldTable(r, this->NonManifoldStatistics);
  mmAddTableToFieldData(this->NonManifoldStatistics, "NonManifold", output->GetFieldData());
  if (p.CureTinyRegions)
  {
    mmTinyRegionTable(r, this->TinyRegionStatistics);
    mmAddTableToFieldData(this->TinyRegionStatistics, "TinyRegion", output->GetFieldData());
  }
  return 1;
}

void vtkNonManifoldCure::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "JoinLoops: " << this->JoinLoops << "\n";
  os << indent << "MaximumLoops: " << this->MaximumLoops << "\n";
  os << indent << "MinimumRegionSize: " << this->MinimumRegionSize << "\n";
  os << indent << "KeepLargestRegion: " << this->KeepLargestRegion << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "NumberOfVoxelsRelabelled: " << this->NumberOfVoxelsRelabelled << "\n";
}
