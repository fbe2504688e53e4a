// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialMesh
 * @brief   The whole chain in one filter: label image -> smoothed shared per-material meshes.
 *
 * Runs, on the label array chosen with SetInputArrayToProcess(0, ...): the tiny-region and
 * non-manifold cures alternated until both hold (vtkTinyRegionCure, vtkNonManifoldCure), the
 * shared interface partition (vtkMultiMaterialPartition) and the constrained geometric flow
 * (vtkConstrainedGeometricFlow), all on one in-memory shared complex. Output: the material
 * multiblock of vtkMultiMaterialPartition with smoothed positions (same blocks, names and
 * arrays); the field data also carries the cure and flow statistics of the stages.
 *
 * For a user who wants one click from an atlas to smoothed meshes; the stage filters expose
 * every knob.
 *
 * @sa vtkTinyRegionCure vtkNonManifoldCure vtkMultiMaterialPartition vtkConstrainedGeometricFlow
 */
#ifndef vtkMultiMaterialMesh_h
#define vtkMultiMaterialMesh_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkMultiBlockDataSetAlgorithm.h"

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialMesh : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkMultiMaterialMesh* New();
  vtkTypeMacro(vtkMultiMaterialMesh, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Tiny-region threshold in voxels (see vtkTinyRegionCure). Default 64; 1 disables.
  vtkSetClampMacro(MinimumRegionSize, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MinimumRegionSize, vtkIdType);
  ///@}

  ///@{
  /// Run the cures. Default on; off meshes the labels as they are.
  vtkSetMacro(Cure, bool);
  vtkGetMacro(Cure, bool);
  vtkBooleanMacro(Cure, bool);
  ///@}

  ///@{
  /// Flow iterations (see vtkConstrainedGeometricFlow); 0 outputs the voxel-face meshes.
  /// Default 8; range [0, 10000].
  vtkSetClampMacro(NumberOfIterations, int, 0, 10000);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// The background label. Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  ///@{
  /// Output a block for the background too. Default off.
  vtkSetMacro(IncludeBackground, bool);
  vtkGetMacro(IncludeBackground, bool);
  vtkBooleanMacro(IncludeBackground, bool);
  ///@}

protected:
  vtkMultiMaterialMesh();
  ~vtkMultiMaterialMesh() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType MinimumRegionSize = 64;
  bool Cure = true;
  int NumberOfIterations = 8;
  vtkTypeInt64 BackgroundLabel = 0;
  bool IncludeBackground = false;

private:
  vtkMultiMaterialMesh(const vtkMultiMaterialMesh&) = delete;
  void operator=(const vtkMultiMaterialMesh&) = delete;
};

#endif
