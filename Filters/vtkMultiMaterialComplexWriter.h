// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialComplexWriter
 * @brief   Write the whole conforming complex once, for tetrahedral meshers and solvers.
 *
 * The input is vtkMultiMaterialPartition's or vtkConstrainedGeometricFlow's output (one closed
 * mesh per material, shared vertices by `GlobalIds`, `BoundaryLabels` per triangle). The file
 * holds every vertex and every triangle once, each interface patch tagged by its two labels and
 * every material component identified as a region (see mmSolverExport.h):
 * - `.smesh` / `.poly`: TetGen (facet markers = patches, region attribute = label, holes in the
 *   background's cavities): `tetgen -pAY FILE` gives one tetrahedral region per material;
 * - `.msh`: Gmsh 4.1 (physical surfaces per patch, physical volumes per material);
 * - `.geo`: a Gmsh script and `NAME-surfaces.msh` beside it: `gmsh -3 FILE.geo` meshes every
 *   material;
 * - `.mesh`: MEDIT (triangle references = patches).
 *
 * The file appears only when it is completely written (a temporary name renamed into place).
 *
 * @sa vtkMultiMaterialPartition vtkConstrainedGeometricFlow
 */
#ifndef vtkMultiMaterialComplexWriter_h
#define vtkMultiMaterialComplexWriter_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkWriter.h"

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialComplexWriter : public vtkWriter
{
public:
  static vtkMultiMaterialComplexWriter* New();
  vtkTypeMacro(vtkMultiMaterialComplexWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The file to write. Default: none (an error).
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /**
   * `smesh`, `poly`, `msh`, `geo` or `mesh`; empty (the default) takes the FileName's extension.
   */
  vtkSetStringMacro(FileFormat);
  vtkGetStringMacro(FileFormat);
  ///@}

protected:
  vtkMultiMaterialComplexWriter();
  ~vtkMultiMaterialComplexWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  char* FileFormat = nullptr;

private:
  vtkMultiMaterialComplexWriter(const vtkMultiMaterialComplexWriter&) = delete;
  void operator=(const vtkMultiMaterialComplexWriter&) = delete;
};

#endif
