// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialLabelReader.h"

#include "mmIO.h"
#include "mmLabelTable.h"

#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"

#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkMultiMaterialLabelReader);

vtkMultiMaterialLabelReader::vtkMultiMaterialLabelReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkMultiMaterialLabelReader::~vtkMultiMaterialLabelReader() = default;

bool vtkMultiMaterialLabelReader::CanReadFile(const char* file)
{
  if (!file)
    return false;
  const std::string f = file;
  for (const char* e : { ".nii", ".nii.gz", ".mha", ".mhd", ".vti", ".nrrd" })
    if (mmEndsWith(f, e))
      return true;
  return false;
}

bool vtkMultiMaterialLabelReader::Read()
{
  if (this->Image && this->ReadTime.GetMTime() > this->GetMTime())
    return true;
  this->Image = nullptr;
  this->Error.clear();
  if (this->FileName.empty())
  {
    this->Error = "no FileName";
    return false;
  }
  vtkSmartPointer<vtkImageData> image = mmReadLabelVolume(this->FileName, this->Error);
  if (!image)
    return false;
  std::string files = this->LabelTableFileName;
  if (files.empty() && this->AutoDetectLabelTable)
    for (const std::string& f : mmFindLabelTables(this->FileName))
      files += (files.empty() ? "" : ";") + f;
  if (!files.empty())
  {
    mmLabelTable table;
    std::vector<std::string> warnings;
    mmReadLabelTables(files, table, warnings);
    for (const std::string& w : warnings)
      vtkWarningMacro(<< w);
    vtkNew<vtkStringArray> used, names;
    used->SetName("LabelTableFiles");
    for (const std::string& f : table.Files)
      used->InsertNextValue(f);
    vtkNew<vtkTypeInt64Array> values;
    values->SetName("LabelTableValues");
    names->SetName("LabelTableNames");
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName("LabelTableColors");
    colors->SetNumberOfComponents(3);
    for (const auto& e : table.Entries)
    {
      values->InsertNextValue(e.first);
      names->InsertNextValue(e.second.HasName ? e.second.Name : std::string());
      const std::array<unsigned char, 3> c =
        e.second.HasColor ? e.second.Color : mmCategoricalColor(e.first);
      colors->InsertNextTypedTuple(c.data());
    }
    if (!table.Empty())
    {
      image->GetFieldData()->AddArray(used);
      image->GetFieldData()->AddArray(values);
      image->GetFieldData()->AddArray(names);
      image->GetFieldData()->AddArray(colors);
    }
  }
  this->Image = image;
  this->ReadTime.Modified();
  return true;
}

int vtkMultiMaterialLabelReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->Read())
  {
    vtkErrorMacro(<< this->Error);
    return 0;
  }
  vtkInformation* out = outputVector->GetInformationObject(0);
  int extent[6];
  this->Image->GetExtent(extent);
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  out->Set(vtkDataObject::SPACING(), this->Image->GetSpacing(), 3);
  out->Set(vtkDataObject::ORIGIN(), this->Image->GetOrigin(), 3);
  out->Set(vtkDataObject::DIRECTION(), this->Image->GetDirectionMatrix()->GetData(), 9);
  return 1;
}

int vtkMultiMaterialLabelReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!this->Read())
  {
    vtkErrorMacro(<< this->Error);
    return 0;
  }
  output->ShallowCopy(this->Image);
  return 1;
}

void vtkMultiMaterialLabelReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "LabelTableFileName: " << this->LabelTableFileName << "\n";
  os << indent << "AutoDetectLabelTable: " << this->AutoDetectLabelTable << "\n";
}
