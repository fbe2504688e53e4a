// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVTKComplex.h
 * @brief Private: the shared interface complex <-> VTK multiblocks of per-material meshes.
 *
 * Material blocks (vtkPolyData, one per label): double points, triangles oriented outward, point
 * data "GlobalIds" (the complex vertex id, set as global ids) and "LabelCount" (labels meeting at
 * the vertex), cell data "BoundaryLabels" (this material, the other side), field data "Label"
 * (and "LabelName", "Color" when the labels have a table: mmComplexLabels::MaterialNames).
 * Patch blocks: one per interface (A, B) with A < B, normals from A to B, field data
 * "BoundaryLabels" (A, B).
 */
#ifndef mmVTKComplex_h
#define mmVTKComplex_h

#include "Kernels/mmInterfaceComplex.h"
#include "vtkSmartPointer.h" // For the geometry block
#include "vtkType.h"         // For vtkIdType

#include <array> // For std::array
#include <string>
#include <utility> // For std::pair
#include <vector>

class vtkDataArray;
class vtkMultiBlockDataSet;
class vtkPolyData;

/// Labels of a complex: value array (compact id -> label value, any integral type) and names.
struct mmComplexLabels
{
  vtkDataArray* Values = nullptr;   ///< Tuple id = compact id; the exterior -1 has none.
  std::vector<std::string> Names;   ///< Names[id]
  std::int32_t Background = -1;     ///< Compact id of the background (-1: none)
  double VoxelSize = 0;             ///< Stored as field data "VoxelSize" when > 0
  std::vector<std::int64_t> Counts; ///< Voxels per id: field data "VoxelVolume" of each block
  double VoxelVolume = 0;           ///< Volume of one voxel
  bool HasLattice = false;          ///< Lattice is stored as field data "LatticeToWorld"
  mm::LatticeToWorld Lattice;       ///< Voxel corner (i, j, k) -> world (12 values, rows)
  /// A label table's names, by id: when not empty, the material blocks' names and their field
  /// data "LabelName" (a vtkStringArray); the patches keep the label numbers.
  std::vector<std::string> MaterialNames;
  /// With MaterialNames: each id's colour, field data "Color" (3 unsigned chars, 0-255).
  std::vector<std::array<unsigned char, 3>> Colors;
};

/// One block per material present (the background only when includeBackground).
void mmComplexToMaterials(const mm::InterfaceComplex& c, const mmComplexLabels& labels,
  bool includeBackground, vtkMultiBlockDataSet* out);

/// Material `self`'s mesh alone, as mmComplexToMaterials lays it out (points, "GlobalIds",
/// "LabelCount", "BoundaryLabels" from labels.Values), without the block's field data but
/// labels' VoxelSize and LatticeToWorld.
vtkSmartPointer<vtkPolyData> mmMaterialGeometry(
  const mm::InterfaceComplex& c, const mmComplexLabels& labels, std::int32_t self);

/// One block per interface patch (A, B), each interface once.
void mmComplexToPatches(
  const mm::InterfaceComplex& c, const mmComplexLabels& labels, vtkMultiBlockDataSet* out);

/**
 * The blocks mmComplexToMaterials / mmComplexToPatches would make from a complex whose
 * interfaces are `interfaces` (mm::InterfacePairs: the (Inner, Outer) pairs, ascending), with no
 * points and no cells: the same blocks in the same order, names, arrays (no tuples) and field
 * data. For a piece that leaves the meshes to piece 0 (see mmOutputPiece).
 */
void mmEmptyMaterials(const std::vector<std::pair<std::int32_t, std::int32_t>>& interfaces,
  const mmComplexLabels& labels, bool includeBackground, vtkMultiBlockDataSet* out);
void mmEmptyPatches(const std::vector<std::pair<std::int32_t, std::int32_t>>& interfaces,
  const mmComplexLabels& labels, vtkMultiBlockDataSet* out);

/// `out` gets `in`'s structure (block names and metadata, multiblock field data) with every leaf
/// dataset replaced by an empty one of its type: the same point and cell arrays with no tuples,
/// the same field data.
void mmEmptyLike(vtkMultiBlockDataSet* in, vtkMultiBlockDataSet* out);

/// The value of component `component` of tuple `tuple` of an integral label array, exact for
/// every 64-bit value (long double has a 64-bit mantissa on x86-64); other arrays through
/// GetComponent.
long double mmExactLabelValue(vtkDataArray* array, vtkIdType tuple = 0, int component = 0);
/// An integral value of mmExactLabelValue as decimal text.
std::string mmExactLabelText(long double value);

/// Where each point of each leaf block of a multiblock lives in the complex.
struct mmComplexMapping
{
  std::vector<vtkPolyData*> Blocks;
  std::vector<std::vector<std::int32_t>> PointToVertex;
  /// Block b's cell q is complex triangle CellToTriangle[b][q].
  std::vector<std::vector<std::int32_t>> CellToTriangle;
  /// Block b's label in the complex: the rank of its field data "Label" among the blocks'
  /// (else of its leaf index), so that Inner / Outer and the per-label results index by it.
  std::vector<std::int32_t> BlockLabel;
  /// Block b's "Label" value (exact for every 64-bit integer; the leaf index when absent).
  std::vector<long double> BlockLabelValue;
  double VoxelSize = 0;       ///< From field data "VoxelSize" when present.
  bool HasLattice = false;    ///< Field data "LatticeToWorld" (12 values) present and the same
  mm::LatticeToWorld Lattice; ///< in every block that has it.
};

/**
 * Rebuild the shared complex from a multiblock of per-material triangle meshes. Shared vertices
 * are identified by "GlobalIds" when every block has them, else by identical coordinates. Each
 * block's label is its field data "Label" (else its leaf index), ranked: mapping.BlockLabel.
 * Returns false with a reason on non-triangle cells or inconsistent sharing.
 */
bool mmMaterialsToComplex(
  vtkMultiBlockDataSet* in, mm::InterfaceComplex& c, mmComplexMapping& mapping, std::string& error);

#endif
