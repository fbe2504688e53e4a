// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKLabels.h"

#include "Kernels/mmLabels.h"
#include "mmVTKComplex.h"

#include "vtkAlgorithm.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSetAttributes.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkPointData.h"
#include "vtkType.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace
{
template <typename T>
bool CompactTyped(vtkDataArray* array, long long background, mmLabelField& out, std::string& error)
{
  const T bg = static_cast<T>(background);
  if (static_cast<long long>(bg) != background)
  {
    error = "BackgroundLabel " + std::to_string(background) +
      " cannot be represented in the label array's type " + array->GetDataTypeAsString();
    return false;
  }
  mm::CompactLabels<T> c;
  const T* data = static_cast<const T*>(array->GetVoidPointer(0));
  mm::Compact(data, static_cast<std::size_t>(array->GetNumberOfTuples()), bg, c);
  out.Ids = std::move(c.Ids);
  out.Background = c.Background;
  out.NumberOfLabels = static_cast<int>(c.Values.size());
  out.Counts = std::move(c.Counts);
  out.Values = vtkSmartPointer<vtkDataArray>::Take(array->NewInstance());
  out.Values->SetNumberOfComponents(1);
  out.Values->SetNumberOfTuples(static_cast<vtkIdType>(c.Values.size()));
  T* v = static_cast<T*>(out.Values->GetVoidPointer(0));
  std::copy(c.Values.begin(), c.Values.end(), v);
  return true;
}

template <typename T>
void ExpandTyped(const mmLabelField& f, const std::int32_t* ids, vtkDataArray* out)
{
  const T* values = static_cast<const T*>(f.Values->GetVoidPointer(0));
  T* o = static_cast<T*>(out->GetVoidPointer(0));
  const std::size_t n = f.Dims.Size();
  for (std::size_t v = 0; v < n; ++v)
    o[v] = values[ids[v]];
}

template <typename T>
std::string TextTyped(const mmLabelField& f, std::int32_t id)
{
  std::ostringstream s;
  s << +static_cast<const T*>(f.Values->GetVoidPointer(0))[id];
  return s.str();
}

bool IsIntegral(int type)
{
  switch (type)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE:
      return true;
    default:
      return false;
  }
}

// vtkTemplateMacro restricted to the integral types.
#define mmIntegralTemplateMacro(call)                                                              \
  vtkTemplateMacroCase(VTK_CHAR, char, call);                                                      \
  vtkTemplateMacroCase(VTK_SIGNED_CHAR, signed char, call);                                        \
  vtkTemplateMacroCase(VTK_UNSIGNED_CHAR, unsigned char, call);                                    \
  vtkTemplateMacroCase(VTK_SHORT, short, call);                                                    \
  vtkTemplateMacroCase(VTK_UNSIGNED_SHORT, unsigned short, call);                                  \
  vtkTemplateMacroCase(VTK_INT, int, call);                                                        \
  vtkTemplateMacroCase(VTK_UNSIGNED_INT, unsigned int, call);                                      \
  vtkTemplateMacroCase(VTK_LONG, long, call);                                                      \
  vtkTemplateMacroCase(VTK_UNSIGNED_LONG, unsigned long, call);                                    \
  vtkTemplateMacroCase(VTK_LONG_LONG, long long, call);                                            \
  vtkTemplateMacroCase(VTK_UNSIGNED_LONG_LONG, unsigned long long, call);                          \
  vtkTemplateMacroCase(VTK_ID_TYPE, vtkIdType, call)
} // namespace

bool mmGetLabels(vtkDataArray* array, int association, vtkImageData* image,
  long long backgroundLabel, mmLabelField& out, std::string& error, const char* requestedName)
{
  if (!image)
  {
    error = "input is not a vtkImageData";
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  const bool emptyImage = dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0;
  if (!array && requestedName && *requestedName)
  {
    error = std::string("no label array named '") + requestedName + "' in the input";
    return false;
  }
  if (!array)
  {
    // Nothing named: fall back to the active point scalars, then the active cell scalars.
    array = image->GetPointData()->GetScalars();
    association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    if (!array)
    {
      array = image->GetCellData()->GetScalars();
      association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
    }
  }
  if (!array)
  {
    if (emptyImage)
    {
      out = mmLabelField();
      return true;
    }
    error = "no label array: select one with SetInputArrayToProcess(0, ...) or set point/cell "
            "scalars";
    return false;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
    association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    error = "the label array must be point data or cell data";
    return false;
  }
  if (!IsIntegral(array->GetDataType()))
  {
    error = std::string("label array '") + (array->GetName() ? array->GetName() : "") +
      "' has type " + array->GetDataTypeAsString() +
      "; labels must be integral (cast it, e.g. with vtkImageCast)";
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    error = std::string("label array '") + (array->GetName() ? array->GetName() : "") + "' has " +
      std::to_string(array->GetNumberOfComponents()) + " components; labels need 1";
    return false;
  }
  out = mmLabelField();
  out.Input = array;
  out.CellData = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  int ext[6];
  image->GetExtent(ext);
  int nd[3];
  for (int a = 0; a < 3; ++a)
  {
    const int np = ext[2 * a + 1] - ext[2 * a] + 1;
    nd[a] = out.CellData ? (np > 1 ? np - 1 : (np == 1 ? 1 : 0)) : np;
    if (np <= 0)
      nd[a] = 0;
  }
  out.Dims = mm::Dims{ nd[0], nd[1], nd[2] };
  if (static_cast<vtkIdType>(out.Dims.Size()) != array->GetNumberOfTuples())
  {
    error = "label array has " + std::to_string(array->GetNumberOfTuples()) +
      " values but the image has " + std::to_string(out.Dims.Size()) +
      (out.CellData ? " cells" : " points");
    return false;
  }
  if (out.Dims.Size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    error = "image has more than 2^31-1 voxels";
    return false;
  }
  // Lattice (voxel corner) to world.
  const double* o = image->GetOrigin();
  const double* s = image->GetSpacing();
  const double* dm = image->GetDirectionMatrix()->GetData();
  const double shift = out.CellData ? 0.0 : -0.5;
  for (int r = 0; r < 3; ++r)
  {
    out.Map.M[r][3] = o[r];
    for (int c = 0; c < 3; ++c)
    {
      out.Map.M[r][c] = dm[3 * r + c] * s[c];
      out.Map.M[r][3] += dm[3 * r + c] * s[c] * (ext[2 * c] + shift);
    }
  }
  out.VoxelVolume = std::fabs(out.Map.Determinant());
  out.VoxelSize = std::cbrt(out.VoxelVolume);
  if (!(out.VoxelVolume > 0) || !std::isfinite(out.VoxelVolume))
  {
    error = "image spacing or direction matrix is degenerate (zero voxel volume)";
    return false;
  }
  if (out.Dims.Empty())
    return true;
  try
  {
    switch (array->GetDataType())
    {
      mmIntegralTemplateMacro(
        if (!CompactTyped<VTK_TT>(array, backgroundLabel, out, error)) { return false; });
    }
  }
  catch (const std::exception& e)
  {
    error = e.what();
    return false;
  }
  return true;
}

bool mmIsLabelArray(vtkDataArray* array)
{
  return array && IsIntegral(array->GetDataType()) && array->GetNumberOfComponents() == 1;
}

vtkDataArray* mmFallbackLabelArray(vtkImageData* image, int& association, std::string& which)
{
  if (!image)
    return nullptr;
  vtkDataSetAttributes* point = image->GetPointData();
  vtkDataSetAttributes* cell = image->GetCellData();
  if (mmIsLabelArray(point->GetScalars()))
  {
    association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    which = "the active point scalars";
    return point->GetScalars();
  }
  if (mmIsLabelArray(cell->GetScalars()))
  {
    association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
    which = "the active cell scalars";
    return cell->GetScalars();
  }
  vtkDataArray* only = nullptr;
  int count = 0;
  for (vtkDataSetAttributes* a : { point, cell })
    for (int i = 0; i < a->GetNumberOfArrays(); ++i)
      if (mmIsLabelArray(a->GetArray(i)))
      {
        ++count;
        only = a->GetArray(i);
        association = a == point ? vtkDataObject::FIELD_ASSOCIATION_POINTS
                                 : vtkDataObject::FIELD_ASSOCIATION_CELLS;
      }
  if (count != 1)
    return nullptr;
  which = association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? "the only integral point array"
                                                                 : "the only integral cell array";
  return only;
}

vtkSmartPointer<vtkDataArray> mmMakeLabelArray(const mmLabelField& f, const std::int32_t* ids)
{
  auto out = vtkSmartPointer<vtkDataArray>::Take(f.Input->NewInstance());
  out->SetName(f.Input->GetName());
  out->SetNumberOfComponents(1);
  out->SetNumberOfTuples(static_cast<vtkIdType>(f.Dims.Size()));
  switch (f.Input->GetDataType())
  {
    mmIntegralTemplateMacro(ExpandTyped<VTK_TT>(f, ids, out));
  }
  return out;
}

std::string mmLabelText(const mmLabelField& f, std::int32_t id)
{
  switch (f.Values->GetDataType())
  {
    mmIntegralTemplateMacro(return TextTyped<VTK_TT>(f, id));
  }
  return std::to_string(id);
}

void mmReplaceLabelArray(vtkImageData* output, const mmLabelField& f, vtkDataArray* labels)
{
  vtkDataSetAttributes* attributes = f.CellData
    ? static_cast<vtkDataSetAttributes*>(output->GetCellData())
    : static_cast<vtkDataSetAttributes*>(output->GetPointData());
  const bool wasScalars = attributes->GetScalars() == f.Input;
  if (f.Input->GetName())
  {
    attributes->RemoveArray(f.Input->GetName());
  }
  if (wasScalars)
  {
    attributes->SetScalars(labels);
  }
  else
  {
    attributes->AddArray(labels);
  }
}

mmComplexLabels mmComplexLabelsOf(const mmLabelField& field)
{
  mmComplexLabels labels;
  labels.Values = field.Values;
  labels.Background = field.Background;
  labels.VoxelSize = field.VoxelSize;
  labels.HasLattice = true;
  labels.Lattice = field.Map;
  labels.Counts = field.Counts;
  labels.VoxelVolume = field.VoxelVolume;
  for (int l = 0; l < field.NumberOfLabels; ++l)
    labels.Names.push_back(mmLabelText(field, l));
  return labels;
}
