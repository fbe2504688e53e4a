// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKFilter.h"

#include "mmVTKLabels.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkSetGet.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <algorithm>

bool mmSelectsPointOrCellData(vtkAlgorithm* self)
{
  vtkInformation* request = self->GetInputArrayInformation(0);
  if (!request || !request->Has(vtkDataObject::FIELD_ASSOCIATION()))
    return true;
  const int a = request->Get(vtkDataObject::FIELD_ASSOCIATION());
  return a == vtkDataObject::FIELD_ASSOCIATION_POINTS ||
    a == vtkDataObject::FIELD_ASSOCIATION_CELLS ||
    a == vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS;
}

bool mmGetSelectedLabels(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkImageData* image, long long backgroundLabel, mmLabelField& field, std::string& error)
{
  vtkInformation* request = self->GetInputArrayInformation(0);
  const char* name = request && request->Has(vtkDataObject::FIELD_NAME())
    ? request->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  if (name && *name && !mmIsLabelArray(array))
  {
    // A selection that names no label array of this input (a stale property default in
    // ParaView, an array of another dataset): use the obvious one, and say so.
    int fallbackAssociation = association;
    std::string which;
    if (vtkDataArray* fallback = mmFallbackLabelArray(image, fallbackAssociation, which))
    {
      vtkWarningWithObjectMacro(
        self, << (array ? "label array '" : "no label array named '") << name
              << (array ? "' is not integral with one component" : "' in the input") << "; using '"
              << (fallback->GetName() ? fallback->GetName() : "") << "' (" << which << ")");
      return mmGetLabels(
        fallback, fallbackAssociation, image, backgroundLabel, field, error, nullptr);
    }
  }
  return mmGetLabels(array, association, image, backgroundLabel, field, error, name);
}

mm::ProgressFunction mmProgress(vtkAlgorithm* self, double lo, double hi, bool* aborted)
{
  return [self, lo, hi, aborted](double f)
  {
    self->UpdateProgress(lo + (hi - lo) * f);
    const bool abort = self->GetAbortExecute() != 0;
    if (aborted)
      *aborted = abort;
    return !abort;
  };
}

int mmCureRequest(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkInformationVector** inputVector, vtkInformationVector* outputVector, long long background,
  const mm::CureParameters& p, const char* progressText, mm::CureResult& result)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorWithObjectMacro(self, "Input and output must be vtkImageData.");
    return 0;
  }
  mmLabelField field;
  std::string error;
  if (!mmGetSelectedLabels(self, array, association, input, background, field, error))
  {
    vtkErrorWithObjectMacro(self, << error);
    return 0;
  }
  output->ShallowCopy(input);
  if (field.Dims.Empty())
    return 1;
  self->SetProgressText(progressText);
  result = mm::CureLabels(
    field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels, p, mmProgress(self));
  if (result.Aborted)
  {
    output->Initialize();
    return 1;
  }
  if (!result.Error.empty())
  {
    output->Initialize();
    vtkErrorWithObjectMacro(self, << result.Error);
    return 0;
  }
  mmReplaceLabelArray(output, field, mmMakeLabelArray(field, field.Ids.data()));
  if (!result.VanishedLabels.empty())
  {
    // Named, never silent: the label values (input type) and why, in the output's field data
    // and as warnings.
    vtkSmartPointer<vtkDataArray> values =
      vtkSmartPointer<vtkDataArray>::Take(field.Values->NewInstance());
    vtkNew<vtkStringArray> reasons;
    // An upstream cure's (TinyRegionCure -> NonManifoldCure) come first: copies, not the input's
    // arrays, which the shallow copy shares.
    vtkFieldData* fd = output->GetFieldData();
    vtkDataArray* earlier = fd->GetArray("VanishedLabels");
    vtkStringArray* earlierReasons =
      vtkStringArray::SafeDownCast(fd->GetAbstractArray("VanishedLabelReasons"));
    if (earlier && earlierReasons && earlier->GetDataType() == values->GetDataType())
    {
      values->DeepCopy(earlier);
      reasons->DeepCopy(earlierReasons);
    }
    values->SetName("VanishedLabels");
    reasons->SetName("VanishedLabelReasons");
    const std::size_t shown = 20;
    for (std::size_t i = 0; i < result.VanishedLabels.size(); ++i)
    {
      const mm::CureResult::Vanished& x = result.VanishedLabels[i];
      values->InsertNextTuple(x.Label, field.Values);
      reasons->InsertNextValue(x.Reason);
      if (i < shown)
      {
        vtkWarningWithObjectMacro(
          self, << "label " << mmLabelText(field, x.Label)
                << " has no voxel left after the cures and gets no mesh: " << x.Reason);
      }
    }
    if (result.VanishedLabels.size() > shown)
    {
      vtkWarningWithObjectMacro(self, << (result.VanishedLabels.size() - shown)
                                      << " more labels have no voxel left (field data "
                                         "VanishedLabels names them all)");
    }
    fd->AddArray(values);
    fd->AddArray(reasons);
  }
  return 2;
}

int mmRequestWholeInputExtent(vtkInformationVector** inputVector)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  if (!in)
    return 1;
  if (in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int whole[6];
    in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), whole, 6);
  }
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  return 1;
}

int mmOutputPiece(vtkInformation* request, vtkInformationVector* outputVector, int* numberOfPieces)
{
  if (numberOfPieces)
    *numberOfPieces = 1;
  int port = request && request->Has(vtkExecutive::FROM_OUTPUT_PORT())
    ? request->Get(vtkExecutive::FROM_OUTPUT_PORT())
    : 0;
  if (port < 0 || port >= outputVector->GetNumberOfInformationObjects())
    port = 0;
  vtkInformation* out = outputVector->GetInformationObject(port);
  if (!out || !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) ||
    !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()))
    return 0;
  const int pieces = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  const int piece = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  if (pieces <= 1 || piece <= 0)
    return 0;
  if (numberOfPieces)
    *numberOfPieces = pieces;
  return piece;
}
