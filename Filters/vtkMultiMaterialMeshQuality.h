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
 * Pieces (MPI, streaming): the report asks its input for piece 0 of 1, no ghost levels, so a
 * material's row always describes its whole mesh. Piece 0 of the output (and a request for 1
 * piece) gets every row; every other piece p > 0 of N gets the same columns with no rows, so
 * the pieces together are the serial table (ParaView's spreadsheet shows each row once).
 *
 * @warning Upstream filters run whole on every rank for this request.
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
  /// The report is global: piece 0 of 1 of the input, whatever piece is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMultiMaterialMeshQuality(const vtkMultiMaterialMeshQuality&) = delete;
  void operator=(const vtkMultiMaterialMeshQuality&) = delete;
};

#endif
