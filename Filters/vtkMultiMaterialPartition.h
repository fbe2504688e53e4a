// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialPartition
 * @brief   The shared interface complex of a label image: one closed triangle mesh per material.
 *
 * The paper's section 4.3. Every voxel face between two different labels becomes two triangles
 * (a fixed diagonal), the same two for both materials with opposite orientations; the image's
 * outside counts as background, so materials touching the border are closed there. All labels
 * are meshed in one pass over the voxel faces.
 *
 * Labels: the array chosen with SetInputArrayToProcess(0, ...), point data (each grid point is
 * the centre of its voxel: the voxel spans the point -/+ half a spacing) or cell data (each cell
 * is a voxel: its corners are grid points); integral, one component. World coordinates apply
 * the spacing, origin and direction matrix.
 *
 * Output port 0: a vtkMultiBlockDataSet with one vtkPolyData block per material present (the
 * background only when IncludeBackground is on), in label order, each named after its label
 * (vtkCompositeDataSet::NAME()) and with field data "Label". Each block is closed, oriented
 * outward, and a 2-manifold when the input is manifold (see vtkNonManifoldCure). Point data:
 * "GlobalIds" (one id per complex vertex, identical in every block; the global-ids attribute)
 * and "LabelCount" (labels meeting at the vertex: 2 on a patch, 3 on a junction curve, 4 or
 * more at a junction point). Cell data "BoundaryLabels" (this material, the other side).
 * Field data "VoxelSize" (cube root of the voxel volume).
 *
 * Label table (LabelTableFileName, see mmLabelTable.h for the formats): each material block is
 * named after its label's name in the table (e.g. "Precentral_L") instead of its label number,
 * and gets field data "LabelName" (a vtkStringArray, one value: the name, or the label number
 * for a label the table does not name) and "Color" (a vtkUnsignedCharArray, 3 components, RGB
 * 0-255: the table's colour, or for a label without one a deterministic categorical colour,
 * mmCategoricalColor). "Label" stays the label value. Without a table the output is as before
 * (no "LabelName", no "Color"), and so it is when no table could be read. A bad table (no such
 * file, unknown format, duplicate ids, ids that are not labels of the input) gives a warning
 * and never stops the meshing. The interface patches (port 1) keep the label numbers in their
 * names.
 *
 * Output port 1: each interface patch (A, B) once, as its own block named "A_B", normals from A
 * to B, field data "BoundaryLabels" (A, B); for boundary-element solvers.
 *
 * The multiblock's field data holds "NonManifoldVertices" and "NonManifoldEdges" (voxel surface
 * counts, all labels); when they are not 0 a warning says so and the meshes are not manifold.
 *
 * Pieces (MPI, streaming): the partition is global. It asks its input for the whole extent,
 * piece 0 of 1, no ghost levels, whatever it is asked for. Piece 0 of its output (and a request
 * for 1 piece) gets all the meshes; every other piece p > 0 of N gets the same blocks in the
 * same order, with the same names, arrays and field data, but no points and no cells (it only
 * finds which interfaces exist, one pass over the voxel faces, and skips the meshing). So the
 * pieces together are exactly the serial output, and ParaView shows each mesh once under any
 * number of ranks.
 *
 * @warning Every rank still reads the whole label image and runs the cures upstream; the meshing
 * itself is not distributed yet (piece 0 does all of it).
 *
 * @sa vtkTinyRegionCure vtkNonManifoldCure vtkConstrainedGeometricFlow
 */
#ifndef vtkMultiMaterialPartition_h
#define vtkMultiMaterialPartition_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkMultiBlockDataSetAlgorithm.h"

#include <string> // For std::string

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialPartition : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkMultiMaterialPartition* New();
  vtkTypeMacro(vtkMultiMaterialPartition, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The background label (also the label of the image's outside). Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  ///@{
  /// Output a block for the background too. Default off.
  vtkSetMacro(IncludeBackground, bool);
  vtkGetMacro(IncludeBackground, bool);
  vtkBooleanMacro(IncludeBackground, bool);
  ///@}

  ///@{
  /// Produce the interface patches on output port 1. Default on.
  vtkSetMacro(GenerateInterfacePatches, bool);
  vtkGetMacro(GenerateInterfacePatches, bool);
  vtkBooleanMacro(GenerateInterfacePatches, bool);
  ///@}

  ///@{
  /**
   * The label table(s) naming and colouring the materials: a file name, or several separated
   * by ';' (e.g. "aal.nii.txt;aal.nii.lut": names from the first, colours from the second; the
   * first file's entries win). Empty (the default): no table, blocks named by label number.
   */
  vtkSetStdStringFromCharMacro(LabelTableFileName);
  vtkGetCharFromStdStringMacro(LabelTableFileName);
  ///@}

  /// Blocks named from the label table in the last execution (0 without a table).
  vtkGetMacro(NumberOfNamedMaterials, vtkIdType);

  /// Non-manifold vertices / edges of the input's voxel surfaces in the last execution.
  vtkGetMacro(NumberOfNonManifoldVertices, vtkIdType);
  vtkGetMacro(NumberOfNonManifoldEdges, vtkIdType);

protected:
  vtkMultiMaterialPartition();
  ~vtkMultiMaterialPartition() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The partition is global: the whole input extent, whatever piece or extent is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkTypeInt64 BackgroundLabel = 0;
  bool IncludeBackground = false;
  bool GenerateInterfacePatches = true;
  vtkIdType NumberOfNonManifoldVertices = 0;
  vtkIdType NumberOfNonManifoldEdges = 0;
  std::string LabelTableFileName;
  vtkIdType NumberOfNamedMaterials = 0;

private:
  vtkMultiMaterialPartition(const vtkMultiMaterialPartition&) = delete;
  void operator=(const vtkMultiMaterialPartition&) = delete;
};

#endif
