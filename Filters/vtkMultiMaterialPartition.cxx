// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialPartition.h"

#include "Kernels/mmTiming.h"
#include "Kernels/mmVoxelCures.h"
#include "mmLabelTable.h"
#include "mmVTKComplex.h"
#include "mmVTKFilter.h"
#include "mmVTKLabels.h"

#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkStringArray.h"

#include <set>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMultiMaterialPartition);

namespace
{
/**
 * Names and colours of the ids of `labels` from `table`: MaterialNames (the table's name, else
 * the label number) and Colors (the table's, else mmCategoricalColor). Returns the number of
 * ids of `field` named by the table; `missing` gets the table's named ids that are no label of
 * the volume.
 */
vtkIdType ApplyLabelTable(const mmLabelTable& table, const mmLabelField& field,
  mmComplexLabels& labels, std::vector<long long>& missing)
{
  vtkIdType named = 0;
  std::set<long long> present;
  labels.MaterialNames.resize(static_cast<std::size_t>(field.NumberOfLabels));
  labels.Colors.resize(static_cast<std::size_t>(field.NumberOfLabels));
  for (int l = 0; l < field.NumberOfLabels; ++l)
  {
    const long double v = mmExactLabelValue(field.Values, l);
    const bool fits = v >= -9.2e18L && v <= 9.2e18L;
    const long long value = fits ? static_cast<long long>(v) : 0;
    if (fits)
      present.insert(value);
    const mmLabelTable::Entry* e = fits ? table.Find(value) : nullptr;
    labels.MaterialNames[l] = e && e->HasName ? e->Name : mmLabelText(field, l);
    labels.Colors[l] = e && e->HasColor ? e->Color : mmCategoricalColor(value);
    named += e && e->HasName && l != field.Background ? 1 : 0;
  }
  for (const auto& entry : table.Entries)
    if (entry.second.HasName && !present.count(entry.first))
      missing.push_back(entry.first);
  return named;
}
} // namespace

vtkMultiMaterialPartition::vtkMultiMaterialPartition()
{
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkMultiMaterialPartition::~vtkMultiMaterialPartition() = default;

int vtkMultiMaterialPartition::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkMultiMaterialPartition::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkMultiMaterialPartition::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkMultiBlockDataSet* materials = vtkMultiBlockDataSet::GetData(outputVector, 0);
  vtkMultiBlockDataSet* patches = vtkMultiBlockDataSet::GetData(outputVector, 1);
  this->NumberOfNonManifoldVertices = this->NumberOfNonManifoldEdges = 0;
  if (!input || !materials || !patches)
  {
    vtkErrorMacro("Input must be vtkImageData; outputs are vtkMultiBlockDataSet.");
    return 0;
  }
  materials->Initialize();
  patches->Initialize();
  mm::PhaseTimer timer("partition", "MM_PARTITION_TIMING");
  mmLabelField field;
  std::string error;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = mmSelectsPointOrCellData(this)
    ? this->GetInputArrayToProcess(0, inputVector, association)
    : nullptr;
  if (!mmGetSelectedLabels(this, array, association, input, this->BackgroundLabel, field, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  timer.Lap("labels");
  if (field.Dims.Empty())
  {
    return 1;
  }
  this->SetProgressText("Partition: shared interface complex");
  const mm::NonManifoldCount nm =
    mm::CountNonManifold(field.Ids.data(), field.Dims, field.Background);
  this->NumberOfNonManifoldVertices = nm.Vertices;
  this->NumberOfNonManifoldEdges = nm.Edges;
  timer.Lap("non-manifold count");
  const int piece = mmOutputPiece(request, outputVector);
  if (nm.Total() > 0 && piece == 0)
  {
    vtkWarningMacro(<< "input is not manifold-cured: " << nm.Vertices
                    << " non-manifold vertices and " << nm.Edges
                    << " non-manifold edges; the meshes will not be 2-manifolds "
                    << "there (run vtkNonManifoldCure first)");
  }
  mmComplexLabels labels = mmComplexLabelsOf(field);
  this->NumberOfNamedMaterials = 0;
  // The table: LabelTableFileName, else the files vtkMultiMaterialLabelReader found beside the
  // volume (the input's field data LabelTableFiles).
  std::string tableFiles = this->LabelTableFileName;
  if (tableFiles.empty())
    if (vtkStringArray* files =
          vtkStringArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("LabelTableFiles")))
      for (vtkIdType i = 0; i < files->GetNumberOfValues(); ++i)
        tableFiles += (tableFiles.empty() ? "" : ";") + files->GetValue(i);
  if (!tableFiles.empty())
  {
    // A bad table warns and never stops the meshing.
    mmLabelTable table;
    std::vector<std::string> warnings;
    mmReadLabelTables(tableFiles, table, warnings);
    std::vector<long long> missing;
    if (!table.Empty()) // else as without a table
      this->NumberOfNamedMaterials = ApplyLabelTable(table, field, labels, missing);
    if (!missing.empty())
    {
      std::string ids;
      for (std::size_t i = 0; i < missing.size() && i < 10; ++i)
        ids += (i ? ", " : "") + std::to_string(missing[i]);
      warnings.push_back("label table '" + tableFiles + "': " + std::to_string(missing.size()) +
        " named id" + (missing.size() > 1 ? "s are" : " is") + " not a label of the volume (" +
        ids + (missing.size() > 10 ? ", ..." : "") + "); ignored");
    }
    if (piece == 0)
      for (const std::string& w : warnings)
        vtkWarningMacro(<< w);
  }
  if (piece > 0)
  {
    // Piece 0 holds the meshes; this piece gets the same blocks, empty.
    const auto interfaces =
      mm::InterfacePairs(field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels);
    mmEmptyMaterials(interfaces, labels, this->IncludeBackground, materials);
    if (this->GenerateInterfacePatches)
      mmEmptyPatches(interfaces, labels, patches);
    timer.Lap("empty blocks (piece > 0)");
  }
  else
  {
    mm::InterfaceComplex complex;
    bool aborted = false;
    mm::BuildFromVoxels(field.Ids.data(), field.Dims, field.Background, field.NumberOfLabels,
      field.Map, complex, mmProgress(this, 0.0, 0.8, &aborted));
    if (aborted)
    {
      return 1;
    }
    timer.Lap("faces (complex)");
    mmComplexToMaterials(complex, labels, this->IncludeBackground, materials);
    this->UpdateProgress(0.9);
    timer.Lap("material blocks");
    if (this->GenerateInterfacePatches)
    {
      mmComplexToPatches(complex, labels, patches);
      timer.Lap("patch blocks");
    }
  }
  for (vtkMultiBlockDataSet* out : { materials, patches })
  {
    vtkNew<vtkIdTypeArray> v, e;
    v->SetName("NonManifoldVertices");
    v->InsertNextValue(nm.Vertices);
    e->SetName("NonManifoldEdges");
    e->InsertNextValue(nm.Edges);
    out->GetFieldData()->AddArray(v);
    out->GetFieldData()->AddArray(e);
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMultiMaterialPartition::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "IncludeBackground: " << this->IncludeBackground << "\n";
  os << indent << "GenerateInterfacePatches: " << this->GenerateInterfacePatches << "\n";
  os << indent << "LabelTableFileName: " << this->LabelTableFileName << "\n";
  os << indent << "NumberOfNamedMaterials: " << this->NumberOfNamedMaterials << "\n";
  os << indent << "NumberOfNonManifoldVertices: " << this->NumberOfNonManifoldVertices << "\n";
  os << indent << "NumberOfNonManifoldEdges: " << this->NumberOfNonManifoldEdges << "\n";
}
