// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialMeshQuality
 * @brief   A quality report of a multi-material multiblock: one table row per material.
 *
 * Input: a vtkMultiBlockDataSet of per-material triangle meshes (vtkMultiMaterialPartition or
 * vtkConstrainedGeometricFlow output, or any such multiblock). Output: a vtkTable, one row per
 * leaf block, columns:
 * Name, Label, Triangles, Vertices, Closed (1 when no boundary and no non-manifold edge),
 * BoundaryEdges, NonManifoldEdges, NonManifoldVertices, MisorientedEdges, Components, Genus,
 * Volume (enclosed, signed: positive when outward), VoxelVolume (field data "VoxelVolume" of the
 * block, else 0), RelativeVolumeError, Area, MinimumAngle, MedianMinimumAngle (degrees),
 * ShareBelow25Degrees, MeanRadiusRatio, SharesWith (labels across "BoundaryLabels", as text).
 * Topology trusts only connectivity; shown in ParaView's spreadsheet view; mmmesh --stats uses it.
 *
 * @sa vtkMultiMaterialPartition vtkConstrainedGeometricFlow
 */
#ifndef vtkMultiMaterialMeshQuality_h
#define vtkMultiMaterialMeshQuality_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkTableAlgorithm.h"

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialMeshQuality : public vtkTableAlgorithm
{
public:
  static vtkMultiMaterialMeshQuality* New();
  vtkTypeMacro(vtkMultiMaterialMeshQuality, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkMultiMaterialMeshQuality();
  ~vtkMultiMaterialMeshQuality() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMultiMaterialMeshQuality(const vtkMultiMaterialMeshQuality&) = delete;
  void operator=(const vtkMultiMaterialMeshQuality&) = delete;
};

#endif
