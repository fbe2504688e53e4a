// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKFilter.h"

#include "mmVTKLabels.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"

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

bool mmRunCure(vtkAlgorithm* self, vtkImageData* output, mmLabelField& field,
  const mm::CureParameters& p, mm::CureResult& result, std::string& error)
{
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
  return true;
}
