// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVTKLabels.h
 * @brief Private glue between VTK label images and the kernels: the one label dispatch.
 *
 * Fetches the label array chosen by SetInputArrayToProcess(0, ...), validates it (integral,
 * one component, point or cell data of a vtkImageData), maps it to compact ids, and builds the
 * lattice-to-world map with the half-voxel convention:
 * - point labels: grid point p is the centre of its voxel, voxel corners at p -/+ spacing/2;
 * - cell labels: each cell is a voxel, its corners are grid points.
 * Spacing, origin and the direction matrix are applied.
 */
#ifndef mmVTKLabels_h
#define mmVTKLabels_h

#include "Kernels/mmGrid.h"  // For Dims, LatticeToWorld
#include "vtkDataObject.h"   // For FIELD_ASSOCIATION_POINTS
#include "vtkInformation.h"  // For the requested array name
#include "vtkSmartPointer.h" // For vtkSmartPointer

#include <string> // For std::string
#include <vector> // For std::vector

class vtkAlgorithm;
class vtkDataArray;
class vtkImageData;
class vtkInformationVector;

struct mmLabelField
{
  mm::Dims Dims;
  std::vector<std::int32_t> Ids;
  std::int32_t Background = 0;
  int NumberOfLabels = 0;
  std::vector<std::int64_t> Counts;     ///< Voxels per id.
  vtkSmartPointer<vtkDataArray> Values; ///< Distinct labels (input type), ascending; index = id.
  vtkDataArray* Input = nullptr;        ///< The input label array.
  bool CellData = false;
  mm::LatticeToWorld Map;
  double VoxelVolume = 1.0;
  double VoxelSize = 1.0; ///< Cube root of the voxel volume.
};

/**
 * Fetch and compact the labels of `image`. Returns false with a one-line reason in `error` when
 * the array is missing, not integral, not one component, or does not match the image. An image
 * with no voxels is valid: Dims is empty.
 */
bool mmGetLabels(vtkDataArray* array, int association, vtkImageData* image,
  long long backgroundLabel, mmLabelField& out, std::string& error,
  const char* requestedName = nullptr);

/**
 * The label array to use when none is selected or the selection is not one: the active point
 * scalars, else the active cell scalars, else the only array of point or cell data, when it is
 * integral with one component. Null when there is none; `association` and `which` (for
 * messages: "the active point scalars", "the only integral cell array") are set otherwise.
 */
vtkDataArray* mmFallbackLabelArray(vtkImageData* image, int& association, std::string& which);

/// True when `array` can be a label array: integral, one component.
bool mmIsLabelArray(vtkDataArray* array);

/// A new array like the input label array holding Values[ids[v]] for every voxel.
vtkSmartPointer<vtkDataArray> mmMakeLabelArray(const mmLabelField& field, const std::int32_t* ids);

/// The label value of compact id `id` as text (exact for every integral type).
std::string mmLabelText(const mmLabelField& field, std::int32_t id);

struct mmComplexLabels;
/// The labels of a complex built from `field`: values, names, background, voxel size/volume and
/// voxel counts (the blocks' field data).
mmComplexLabels mmComplexLabelsOf(const mmLabelField& field);

/// Replace the label array of `output` (a shallow copy of the input) by `labels`.
void mmReplaceLabelArray(vtkImageData* output, const mmLabelField& field, vtkDataArray* labels);

#endif
