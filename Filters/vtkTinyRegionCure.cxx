// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTinyRegionCure.h"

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

vtkStandardNewMacro(vtkTinyRegionCure);

vtkTinyRegionCure::vtkTinyRegionCure()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkTinyRegionCure::~vtkTinyRegionCure() = default;

vtkTable* vtkTinyRegionCure::GetLoopStatistics()
{
  return this->LoopStatistics;
}

int vtkTinyRegionCure::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkTinyRegionCure::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->LoopStatistics->Initialize();
  this->NumberOfVoxelsRelabelled = 0;
  this->NumberOfRegions = 0;
  mm::CureParameters p;
  p.CureNonManifold = false;
  p.Tiny.MinimumRegionSize = this->MinimumRegionSize;
  p.Tiny.KeepLargestRegion = this->KeepLargestRegion;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = mmSelectsPointOrCellData(this)
    ? this->GetInputArrayToProcess(0, inputVector, association)
    : nullptr;
  mm::CureResult r;
  const int status = mmCureRequest(this, array, association, inputVector, outputVector,
    this->BackgroundLabel, p, "Tiny-region cure", r);
  if (status < 2)
  {
    return status; // 0: error (reported), 1: nothing to add (empty image, abort)
  }
  vtkImageData* output = vtkImageData::GetData(outputVector);
  this->NumberOfVoxelsRelabelled = r.VoxelsRelabelled;
  this->NumberOfRegions = r.FinalRegions;
  mmTinyRegionTable(r, this->LoopStatistics);
  mmAddTableToFieldData(this->LoopStatistics, "TinyRegion", output->GetFieldData());
  return 1;
}

void vtkTinyRegionCure::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MinimumRegionSize: " << this->MinimumRegionSize << "\n";
  os << indent << "KeepLargestRegion: " << this->KeepLargestRegion << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "NumberOfVoxelsRelabelled: " << this->NumberOfVoxelsRelabelled << "\n";
  os << indent << "NumberOfRegions: " << this->NumberOfRegions << "\n";
}
