// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmSolverExport.h
 * @brief The whole conforming complex in one file for tetrahedral meshers and solvers.
 *
 * The material blocks (vtkMultiMaterialPartition's or vtkConstrainedGeometricFlow's output:
 * one closed mesh per material, shared vertices by the point data `GlobalIds`, cell data
 * `BoundaryLabels` = this material, the other side; field data `Label`) become one complex:
 * every vertex once, every triangle once (an interface triangle is in both materials' blocks),
 * each triangle tagged by its patch (the pair of labels it separates), and one region per
 * connected component of each material with a point strictly inside it.
 *
 * Formats (the FORMAT of mmWriteComplex):
 * - `smesh`, `poly`: TetGen's surface mesh and PLC. Facet markers are patch numbers (1, 2, ...;
 *   the table of pairs is in the file's comments), one region per material component with the
 *   material's label as its attribute, a hole in each enclosed cavity of the unmeshed
 *   background. `tetgen -pAY FILE` keeps every triangle and tags each tetrahedron with its
 *   material's label.
 * - `msh`: Gmsh 4.1 ASCII. One discrete surface entity per connected piece of a patch, physical
 *   surfaces per patch ("A|B"), one volume entity per material component bounded by its surface
 *   entities, physical volumes per material (named by label).
 * - `geo`: for tetrahedralizing with Gmsh (`gmsh -3 FILE.geo`): `FILE.geo` merges
 *   `FILE-surfaces.msh` (the `msh` file's surfaces and physical surfaces, without volumes) and
 *   defines one volume per material component and the physical volumes (Gmsh 4.8 meshes no
 *   volume of discrete surfaces that a .msh defines itself).
 * - `mesh`: MEDIT. Triangles with the patch number as reference (the table in comments); the
 *   format has no regions or holes.
 *
 * Orientation: each triangle is oriented out of the first material of its patch's pair; pairs
 * are (smaller label, larger label), except a pair with an unmeshed side (the background when
 * it has no block) which is (material, background).
 */
#ifndef mmSolverExport_h
#define mmSolverExport_h

#include "MultiMaterialFiltersModule.h" // For export macro

#include <array>   // For std::array
#include <string>  // For std::string
#include <utility> // For std::pair
#include <vector>  // For std::vector

class vtkMultiBlockDataSet;
class mmOutputFiles;

/// The complex of a set of material blocks, ready to write.
struct MULTIMATERIALFILTERS_EXPORT mmSolverComplex
{
  std::vector<double> Points;                           ///< x y z per vertex
  std::vector<long long> Triangles;                     ///< 3 vertex indices (0-based) per triangle
  std::vector<int> Patch;                               ///< per triangle: index into Patches
  std::vector<int> Piece;                               ///< per triangle: index into Pieces
  std::vector<std::pair<long long, long long>> Patches; ///< (first, second) label per patch
  struct SurfacePiece
  {
    int Patch = 0;              ///< index into Patches
    int Region[2] = { -1, -1 }; ///< regions on the first / second side (-1: unmeshed side)
  };
  std::vector<SurfacePiece> Pieces; ///< connected pieces of the patches between two regions
  struct Region
  {
    long long Label = 0;
    double Point[3] = { 0, 0, 0 }; ///< strictly inside the component
    double Volume = 0;             ///< enclosed by the component's triangles
  };
  std::vector<Region> Regions; ///< one per connected component of each material
  /// A point in each cavity of the unmeshed side (background enclosed by materials): TetGen's
  /// holes, so that `tetgen -pA` leaves them empty as they are in the meshes.
  std::vector<std::array<double, 3>> Holes;
};

/**
 * Build the complex of `meshes`. Blocks that are not closed or enclose no volume (the
 * background's, with the partition's IncludeBackground: open where it meets the image border,
 * else the unbounded outside) are left out: their side of a triangle is unmeshed. Returns
 * false with a one-line reason when a block lacks GlobalIds, BoundaryLabels or Label, when no
 * closed block remains, or when a component has no triangle whose inward point can be
 * certified inside it.
 */
MULTIMATERIALFILTERS_EXPORT bool mmBuildSolverComplex(
  vtkMultiBlockDataSet* meshes, mmSolverComplex& complex, std::string& error);

/// True when `format` is a whole-complex format: smesh, poly, msh, geo, mesh.
MULTIMATERIALFILTERS_EXPORT bool mmIsSolverFormat(const std::string& format);
/// "smesh, poly, msh, geo or mesh", for messages.
MULTIMATERIALFILTERS_EXPORT std::string mmSolverFormatList();

/**
 * Write the complex of `meshes` as one `file` in `format` (see the file comment), staged in
 * `files` (mmOutputFiles). Returns false with a one-line reason.
 */
MULTIMATERIALFILTERS_EXPORT bool mmWriteSolverComplex(vtkMultiBlockDataSet* meshes,
  const std::string& file, const std::string& format, mmOutputFiles& files, std::string& error);

#endif
