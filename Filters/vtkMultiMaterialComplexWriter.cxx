// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialComplexWriter.h"

#include "mmOutputFiles.h"
#include "mmSolverExport.h"

#include "vtkErrorCode.h"
#include "vtkInformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkObjectFactory.h"

#include <string>

vtkStandardNewMacro(vtkMultiMaterialComplexWriter);

vtkMultiMaterialComplexWriter::vtkMultiMaterialComplexWriter() = default;

vtkMultiMaterialComplexWriter::~vtkMultiMaterialComplexWriter()
{
  this->SetFileName(nullptr);
  this->SetFileFormat(nullptr);
}

int vtkMultiMaterialComplexWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

void vtkMultiMaterialComplexWriter::WriteData()
{
  vtkMultiBlockDataSet* input = vtkMultiBlockDataSet::SafeDownCast(this->GetInput());
  if (!input)
  {
    vtkErrorMacro("Input must be a vtkMultiBlockDataSet of material meshes.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  std::string format = this->FileFormat ? this->FileFormat : "";
  if (format.empty())
  {
    const std::string file = this->FileName;
    const std::size_t dot = file.rfind('.');
    format = dot == std::string::npos ? "" : file.substr(dot + 1);
  }
  if (!mmIsSolverFormat(format))
  {
    vtkErrorMacro("FileFormat (or the FileName's extension) must be "
      << mmSolverFormatList() << ", not '" << format << "'");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  mmOutputFiles files;
  std::string error;
  if (!mmWriteSolverComplex(input, this->FileName, format, files, error) || !files.Commit(error))
  {
    vtkErrorMacro(<< error);
    this->SetErrorCode(error.find("no space left") != std::string::npos
        ? vtkErrorCode::OutOfDiskSpaceError
        : vtkErrorCode::CannotOpenFileError);
  }
}

void vtkMultiMaterialComplexWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "FileFormat: " << (this->FileFormat ? this->FileFormat : "(from the name)")
     << "\n";
}
