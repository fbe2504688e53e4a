// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialLabelReader
 * @brief   Read a label volume (NIfTI .nii/.nii.gz, .mha/.mhd, .vti, .nrrd) and its label table.
 *
 * The volume is read as mmmesh reads it: NIfTI headers checked before VTK's reader sees them,
 * the extent bounded before any voxel is read, a clear error (and an empty output) for a
 * corrupt or unsupported file. The label table (names and colours: MRIcron .txt/.lut, ITK-SNAP,
 * FreeSurfer, Slicer) is LabelTableFileName, or found beside the volume (`X.nii.txt` or `X.txt`,
 * `X.nii.lut` or `X.lut`) when AutoDetectLabelTable is on. The output image carries it as field
 * data: `LabelTableFiles` (the files, one string each; vtkMultiMaterialPartition and
 * vtkMultiMaterialMesh use them when their own LabelTableFileName is empty) and
 * `LabelTableValues` (int64), `LabelTableNames` (strings, "" for none), `LabelTableColors`
 * (3 unsigned chars; the categorical colour where the table has none).
 *
 * The whole volume is read at once (a label volume is global to the meshing pipeline).
 *
 * @sa vtkMultiMaterialMesh vtkMultiMaterialPartition
 */
#ifndef vtkMultiMaterialLabelReader_h
#define vtkMultiMaterialLabelReader_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h" // For vtkSmartPointer
#include "vtkTimeStamp.h"    // For vtkTimeStamp

#include <string> // For std::string

class vtkImageData;

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialLabelReader : public vtkImageAlgorithm
{
public:
  static vtkMultiMaterialLabelReader* New();
  vtkTypeMacro(vtkMultiMaterialLabelReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The label volume. Default: none (an error).
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

  ///@{
  /// Label table file(s), several separated by ';'. Default empty: see AutoDetectLabelTable.
  vtkSetStdStringFromCharMacro(LabelTableFileName);
  vtkGetCharFromStdStringMacro(LabelTableFileName);
  ///@}

  ///@{
  /// With LabelTableFileName empty, look for the tables beside the volume. Default on.
  vtkSetMacro(AutoDetectLabelTable, bool);
  vtkGetMacro(AutoDetectLabelTable, bool);
  vtkBooleanMacro(AutoDetectLabelTable, bool);
  ///@}

  /// True when `file` has an extension this reader reads (for ParaView's reader factory).
  static bool CanReadFile(const char* file);

protected:
  vtkMultiMaterialLabelReader();
  ~vtkMultiMaterialLabelReader() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;
  std::string LabelTableFileName;
  bool AutoDetectLabelTable = true;

private:
  vtkMultiMaterialLabelReader(const vtkMultiMaterialLabelReader&) = delete;
  void operator=(const vtkMultiMaterialLabelReader&) = delete;
  bool Read();
  vtkSmartPointer<vtkImageData> Image; ///< The volume read, until a property changes.
  vtkTimeStamp ReadTime;
  std::string Error;
};

#endif
