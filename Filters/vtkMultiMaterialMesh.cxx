// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialMesh.h"

#include "Kernels/mmTiming.h"
#include "mmIO.h"
#include "mmVTKFilter.h"

#include "vtkCommand.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataSetAttributes.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkMultiMaterialRemesh.h"
#include "vtkNonManifoldCure.h"
#include "vtkObjectFactory.h"
#include "vtkTable.h"

#include <algorithm>

vtkStandardNewMacro(vtkMultiMaterialMesh);

namespace
{
/// A stage's progress as a part [Lo, Hi] of the whole filter's; the whole filter's abort flag
/// passed to the stage.
class StageProgress : public vtkCommand
{
public:
  static StageProgress* New() { return new StageProgress; }
  void Execute(vtkObject* caller, unsigned long, void* data) override
  {
    const double f = *static_cast<double*>(data);
    this->Whole->UpdateProgress(this->Lo + (this->Hi - this->Lo) * f);
    if (this->Whole->GetAbortExecute())
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
  }
  vtkAlgorithm* Whole = nullptr;
  double Lo = 0, Hi = 1;
};
} // namespace

vtkMultiMaterialMesh::vtkMultiMaterialMesh()
{
  this->SetNumberOfOutputPorts(3);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
  this->CureFilter->SetMinimumRegionSize(64);
  this->PartitionFilter->GenerateInterfacePatchesOff(); // not an output here
}

vtkMultiMaterialMesh::~vtkMultiMaterialMesh() = default;

vtkNonManifoldCure* vtkMultiMaterialMesh::GetCureFilter()
{
  return this->CureFilter;
}
vtkMultiMaterialPartition* vtkMultiMaterialMesh::GetPartitionFilter()
{
  return this->PartitionFilter;
}
vtkMultiMaterialRemesh* vtkMultiMaterialMesh::GetRemeshFilter()
{
  return this->RemeshFilter;
}
vtkConstrainedGeometricFlow* vtkMultiMaterialMesh::GetFlowFilter()
{
  return this->FlowFilter;
}
vtkMultiMaterialMeshQuality* vtkMultiMaterialMesh::GetQualityFilter()
{
  return this->QualityFilter;
}

void vtkMultiMaterialMesh::SetMinimumRegionSize(vtkIdType size)
{
  this->CureFilter->SetMinimumRegionSize(size);
}
vtkIdType vtkMultiMaterialMesh::GetMinimumRegionSize()
{
  return this->CureFilter->GetMinimumRegionSize();
}
void vtkMultiMaterialMesh::SetNumberOfIterations(int n)
{
  this->FlowFilter->SetNumberOfIterations(n);
}
int vtkMultiMaterialMesh::GetNumberOfIterations()
{
  return this->FlowFilter->GetNumberOfIterations();
}
void vtkMultiMaterialMesh::SetIncludeBackground(bool include)
{
  this->PartitionFilter->SetIncludeBackground(include);
}
bool vtkMultiMaterialMesh::GetIncludeBackground()
{
  return this->PartitionFilter->GetIncludeBackground();
}

void vtkMultiMaterialMesh::SetLabelTableFileName(const char* files)
{
  this->PartitionFilter->SetLabelTableFileName(files);
}
const char* vtkMultiMaterialMesh::GetLabelTableFileName()
{
  return this->PartitionFilter->GetLabelTableFileName();
}

vtkImageData* vtkMultiMaterialMesh::GetCuredLabels()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(1));
}
vtkTable* vtkMultiMaterialMesh::GetQuality()
{
  return vtkTable::SafeDownCast(this->GetOutputDataObject(2));
}

vtkMTimeType vtkMultiMaterialMesh::StagesMTime()
{
  vtkMTimeType t = 0;
  for (vtkObject* stage :
    { static_cast<vtkObject*>(this->CureFilter), static_cast<vtkObject*>(this->PartitionFilter),
      static_cast<vtkObject*>(this->FlowFilter), static_cast<vtkObject*>(this->QualityFilter),
      static_cast<vtkObject*>(this->RemeshFilter) })
    t = std::max(t, stage->GetMTime());
  return t;
}

vtkMTimeType vtkMultiMaterialMesh::GetMTime()
{
  // RequestData sets the stages' inputs and label selection, which modifies them; only what
  // changed them since is a change of parameters.
  const vtkMTimeType stages = this->StagesMTime();
  const vtkMTimeType own = this->Superclass::GetMTime();
  return stages > this->StageSetUpTime ? std::max(own, stages) : own;
}

int vtkMultiMaterialMesh::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkMultiMaterialMesh::FillOutputPortInformation(int port, vtkInformation* info)
{
  const char* types[] = { "vtkMultiBlockDataSet", "vtkImageData", "vtkTable" };
  info->Set(vtkDataObject::DATA_TYPE_NAME(), types[port]);
  return 1;
}

int vtkMultiMaterialMesh::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

bool vtkMultiMaterialMesh::RunStage(
  vtkAlgorithm* stage, double lo, double hi, double& seconds, int piece, int pieces)
{
  mm::PhaseTimer stopwatch("multi-material mesh", nullptr);
  vtkNew<StageProgress> progress;
  progress->Whole = this;
  progress->Lo = lo;
  progress->Hi = hi;
  vtkNew<mmErrorCatcher> errors;
  errors->Watch(stage);
  const unsigned long progressTag = stage->AddObserver(vtkCommand::ProgressEvent, progress);
  stage->SetAbortExecute(0);
  if (pieces > 1)
    stage->UpdatePiece(piece, pieces, 0);
  else
    stage->Update();
  stage->RemoveObserver(progressTag);
  stage->RemoveObservers(vtkCommand::ErrorEvent, errors);
  stage->GetExecutive()->RemoveObservers(vtkCommand::ErrorEvent, errors);
  seconds = stopwatch.Lap(stage->GetClassName());
  if (!errors->Message.empty())
  {
    vtkErrorMacro(<< errors->Message);
    return false;
  }
  return !this->GetAbortExecute();
}

int vtkMultiMaterialMesh::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector, 0);
  vtkImageData* labels = vtkImageData::GetData(outputVector, 1);
  vtkTable* quality = vtkTable::GetData(outputVector, 2);
  this->CureTime = this->PartitionTime = this->FlowTime = this->QualityTime = 0;
  this->RemeshTime = 0;
  if (!input || !output || !labels || !quality)
  {
    vtkErrorMacro("Input must be vtkImageData; outputs are vtkMultiBlockDataSet, vtkImageData "
                  "and vtkTable.");
    return 0;
  }
  output->Initialize();
  labels->Initialize();
  quality->Initialize();
  // Piece p > 0 of N: the stages for that piece (the partition, the flow and the report then
  // give the blocks and columns without the meshes); piece 0 or a whole request: as always.
  int pieces = 1;
  const int piece = mmOutputPiece(request, outputVector, &pieces);
  // The stages read a copy: their pipelines stay apart from the one this filter is in.
  vtkNew<vtkImageData> image;
  image->ShallowCopy(input);
  vtkInformation* selection = this->GetInputArrayInformation(0);
  vtkImageData* cured = image;
  if (this->Cure)
  {
    this->CureFilter->SetInputData(image);
    this->CureFilter->SetInputArrayToProcess(0, selection);
    this->CureFilter->SetBackgroundLabel(this->BackgroundLabel);
    if (!this->RunStage(this->CureFilter, 0.0, 0.3, this->CureTime, piece, pieces))
      return this->GetAbortExecute() ? 1 : 0;
    cured = this->CureFilter->GetOutput();
  }
  labels->ShallowCopy(cured);
  this->PartitionFilter->SetInputData(cured);
  this->PartitionFilter->SetInputArrayToProcess(0, selection);
  this->PartitionFilter->SetBackgroundLabel(this->BackgroundLabel);
  if (!this->RunStage(this->PartitionFilter, 0.3, 0.45, this->PartitionTime, piece, pieces))
    return this->GetAbortExecute() ? 1 : 0;
  vtkMultiBlockDataSet* meshes = this->PartitionFilter->GetOutput(0);
  if (this->Smooth)
  {
    this->FlowFilter->SetInputData(meshes);
    this->FlowFilter->SetBackgroundLabel(this->BackgroundLabel);
    const bool remesh = this->RemeshEdgeLength > 0;
    if (!this->RunStage(
          this->FlowFilter, 0.45, remesh ? 0.7 : 0.95, this->FlowTime, piece, pieces))
      return this->GetAbortExecute() ? 1 : 0;
    meshes = this->FlowFilter->GetOutput();
    if (remesh)
    {
      this->RemeshFilter->SetInputData(meshes);
      this->RemeshFilter->SetTargetEdgeLength(std::max(0.5, this->RemeshEdgeLength));
      this->RemeshFilter->SetAdaptive(this->RemeshAdaptive);
      this->RemeshFilter->SetBackgroundLabel(this->BackgroundLabel);
      if (!this->RunStage(this->RemeshFilter, 0.7, 0.95, this->RemeshTime, piece, pieces))
        return this->GetAbortExecute() ? 1 : 0;
      meshes = this->RemeshFilter->GetOutput();
    }
  }
  output->ShallowCopy(meshes);
  if (this->ComputeQuality)
  {
    this->QualityFilter->SetInputData(meshes);
    if (!this->RunStage(this->QualityFilter, 0.95, 1.0, this->QualityTime, piece, pieces))
      return this->GetAbortExecute() ? 1 : 0;
    quality->ShallowCopy(this->QualityFilter->GetOutput());
  }
  this->StageSetUpTime = this->StagesMTime();
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMultiMaterialMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Cure: " << this->Cure << "\n";
  os << indent << "Smooth: " << this->Smooth << "\n";
  os << indent << "ComputeQuality: " << this->ComputeQuality << "\n";
  os << indent << "RemeshEdgeLength: " << this->RemeshEdgeLength << "\n";
  os << indent << "RemeshAdaptive: " << this->RemeshAdaptive << "\n";
  os << indent << "RemeshTime: " << this->RemeshTime << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "CureTime: " << this->CureTime << "\n";
  os << indent << "PartitionTime: " << this->PartitionTime << "\n";
  os << indent << "FlowTime: " << this->FlowTime << "\n";
  os << indent << "QualityTime: " << this->QualityTime << "\n";
  os << indent << "CureFilter:\n";
  this->CureFilter->PrintSelf(os, indent.GetNextIndent());
  os << indent << "PartitionFilter:\n";
  this->PartitionFilter->PrintSelf(os, indent.GetNextIndent());
  os << indent << "FlowFilter:\n";
  this->FlowFilter->PrintSelf(os, indent.GetNextIndent());
  os << indent << "QualityFilter:\n";
  this->QualityFilter->PrintSelf(os, indent.GetNextIndent());
  os << indent << "RemeshFilter:\n";
  this->RemeshFilter->PrintSelf(os, indent.GetNextIndent());
}
