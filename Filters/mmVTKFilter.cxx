// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKFilter.h"

#include "mmVTKLabels.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"

bool mmGetSelectedLabels(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkImageData* image, long long backgroundLabel, mmLabelField& field, std::string& error)
{
  vtkInformation* request = self->GetInputArrayInformation(0);
  const char* name = request && request->Has(vtkDataObject::FIELD_NAME())
    ? request->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  return mmGetLabels(array, association, image, backgroundLabel, field, error, name);
}

mm::ProgressFunction mmProgress(vtkAlgorithm* self, double lo, double hi, bool* aborted)
{
  return [self, lo, hi, aborted](double f) {
    self->UpdateProgress(lo + (hi - lo) * f);
    const bool abort = self->GetAbortExecute() != 0;
    if (aborted)
      *aborted = abort;
    return !abort;
  };
}

bool mmCureRequest(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkInformationVector** inputVector, vtkInformationVector* outputVector, long long background,
  const mm::CureParameters& p, const char* progressText, mm::CureResult& result, bool& cured,
  std::string& error)
{
  cured = false;
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!input || !output)
  {
    error = "Input and output must be vtkImageData.";
    return false;
  }
  mmLabelField field;
  if (!mmGetSelectedLabels(self, array, association, input, background, field, error))
    return false;
  output->ShallowCopy(input);
  if (field.Dims.Empty())
    return true;
  self->SetProgressText(progressText);
  result = mm::CureLabels(
    field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels, p, mmProgress(self));
  if (result.Aborted)
  {
    output->Initialize();
    return true;
  }
  if (!result.Error.empty())
  {
    output->Initialize();
    error = result.Error;
    return false;
  }
  mmReplaceLabelArray(output, field, mmMakeLabelArray(field, field.Ids.data()));
  cured = true;
  return true;
}
