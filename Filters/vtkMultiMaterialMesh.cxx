// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialMesh.h"

#include "Kernels/mmGeometricFlow.h"
#include "Kernels/mmVoxelCures.h"
#include "mmVTKComplex.h"
#include "mmVTKLabels.h"
#include "mmVTKStatistics.h"

#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkTable.h"

vtkStandardNewMacro(vtkMultiMaterialMesh);

vtkMultiMaterialMesh::vtkMultiMaterialMesh()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkMultiMaterialMesh::~vtkMultiMaterialMesh() = default;

int vtkMultiMaterialMesh::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkMultiMaterialMesh::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("Input must be vtkImageData; output is vtkMultiBlockDataSet.");
    return 0;
  }
  output->Initialize();
  mmLabelField field;
  std::string error;
  if (!mmGetLabelsOfFilter(inputVector, input, field, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  if (field.Dims.Empty())
  {
    return 1;
  }
  bool aborted = false;
  auto stage = [this, &aborted](double lo, double hi) {
    return [this, &aborted, lo, hi](double f) {
      this->UpdateProgress(lo + (hi - lo) * f);
      aborted = this->GetAbortExecute() != 0;
      return !aborted;
    };
  };
  mm::CureResult cure;
  if (this->Cure)
  {
    this->SetProgressText("Cures: tiny regions and non-manifold elements");
    mm::CureParameters p;
    p.Tiny.MinimumRegionSize = this->MinimumRegionSize;
    p.CureTinyRegions = this->MinimumRegionSize > 1;
    cure = mm::CureLabels(
      field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels, p, stage(0.0, 0.3));
    if (aborted || cure.Aborted)
      return 1;
    if (!cure.Error.empty())
    {
      vtkErrorMacro(<< cure.Error);
      return 0;
    }
    // Labels may have disappeared (KeepLargestRegion keeps them by default): recount.
    std::fill(field.Counts.begin(), field.Counts.end(), 0);
    for (const std::int32_t id : field.Ids)
      ++field.Counts[id];
  }
  this->SetProgressText("Partition: shared interface complex");
  mm::InterfaceComplex complex;
  mm::BuildFromVoxels(field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels,
    field.Map, complex, stage(0.3, 0.45));
  if (aborted)
    return 1;
  mm::FlowResult flow;
  if (this->NumberOfIterations > 0)
  {
    this->SetProgressText("Constrained geometric flow");
    mm::FlowParameters p;
    p.NumberOfIterations = this->NumberOfIterations;
    p.VoxelSize = field.VoxelSize;
    p.HasLattice = true;
    p.Lattice = field.Map;
    p.FreeVolumeLabels.push_back(field.Background);
    flow = mm::RunGeometricFlow(complex, p, stage(0.45, 0.95));
    if (aborted || flow.Aborted)
      return 1;
  }
  const mmComplexLabels labels = mmComplexLabelsOf(field);
  mmComplexToMaterials(complex, labels, this->IncludeBackground, output);
  if (this->Cure)
  {
    vtkNew<vtkTable> t;
    mmTinyRegionTable(cure, t);
    mmAddTableToFieldData(t, "TinyRegion", output->GetFieldData());
    mmNonManifoldTable(cure, t);
    mmAddTableToFieldData(t, "NonManifold", output->GetFieldData());
  }
  vtkFieldData* fd = output->GetFieldData();
  mmAddFlowFigures(fd, flow);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMultiMaterialMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MinimumRegionSize: " << this->MinimumRegionSize << "\n";
  os << indent << "Cure: " << this->Cure << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "IncludeBackground: " << this->IncludeBackground << "\n";
}
