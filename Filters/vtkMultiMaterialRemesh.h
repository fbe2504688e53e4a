// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialRemesh
 * @brief   Conforming isotropic remeshing of a shared multi-material complex.
 *
 * Takes vtkConstrainedGeometricFlow's output (or any multiblock of per-material closed triangle
 * meshes, shared vertices recognised by "GlobalIds" or else by identical coordinates, each
 * block's label in its field data "Label") and remeshes the shared interface complex as one
 * object (mmRemesh.h): edge splits above 4/3 L, collapses below 4/5 L, flips that raise the
 * smallest angle, tangential relaxation, every vertex projected back onto the input (patch
 * vertices onto their own patch, junction-curve vertices onto their own curve). Junction points
 * (4 or more labels, curve ends) never move or vanish; each interface triangle stays shared by
 * its two materials (same vertices, opposite orientation) by construction. Then each material's
 * volume is corrected back to the input's (normal offsets of the patch vertices) and the result
 * is checked: every material closed, 2-manifold, oriented, with the components and genus of the
 * input, no intersecting triangle pair (within or between materials), volumes within 0.5 %,
 * every vertex within MaximumDistance of the input, junction points in place. Intersections are
 * first repaired by re-running with the input kept around them.
 *
 * Output: the same block structure as the input (block names, metadata, each block's field data
 * kept), every material block rebuilt from the remeshed complex: double points, triangles oriented
 * outward, point data "GlobalIds" (the complex vertex id) and "LabelCount", cell data
 * "BoundaryLabels" (this material, the other side; the input's array type). Other point and cell
 * arrays of the input are not carried over. Field data of every block and of the multiblock gets
 * the quality figures "MinimumAngleBefore/After", "MedianMinimumAngleBefore/After",
 * "ShareBelow25DegreesBefore/After", "MinimumRadiusRatioBefore/After",
 * "MeanRadiusRatioBefore/After", "MinimumAngleHistogramBefore/After" (12 bins of 5 degrees), and
 * the multiblock's "RemeshTrianglesBefore/After", "RemeshShareBelow30Degrees",
 * "RemeshMaximumRelativeVolumeError", "RemeshMaximumDistance", "RemeshIntersections",
 * "RemeshRuns".
 *
 * When a guarantee fails, the filter reports an error and, with FallBackToInput (default), passes
 * the input through unchanged (a warning says so); else it returns 0 with an empty output. It
 * never outputs a broken mesh as valid. Empty input gives empty output (same structure), no
 * error.
 *
 * Pieces: global like the flow: the whole input is requested; piece 0 gets the result, pieces
 * p > 0 the same structure with empty blocks.
 *
 * Serial and deterministic (the same bytes for any thread count); progress and abort.
 *
 * @sa vtkConstrainedGeometricFlow vtkMultiMaterialMeshQuality
 */
#ifndef vtkMultiMaterialRemesh_h
#define vtkMultiMaterialRemesh_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkMultiBlockDataSetAlgorithm.h"

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialRemesh : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkMultiMaterialRemesh* New();
  vtkTypeMacro(vtkMultiMaterialRemesh, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Target edge length, in voxels (field data "VoxelSize" of the input, else the mean input
  /// edge length). Default 2; range [0.5, 100].
  vtkSetClampMacro(TargetEdgeLength, double, 0.5, 100.0);
  vtkGetMacro(TargetEdgeLength, double);
  ///@}

  ///@{
  /// Adaptive edge length: TargetEdgeLength L is the longest; the local length follows
  /// curvature (where the input's radius of curvature is below 4 L it shrinks as its square
  /// root, down to 0.4 L) and the local feature size (at most half the thickness of the
  /// material on either side, found by rays to its opposite wall: thin sheets, narrow gyri,
  /// gaps; not below min(0.4 L, 1 voxel)). Default off. See mm::RemeshParameters::Adaptive.
  vtkSetMacro(Adaptive, bool);
  vtkGetMacro(Adaptive, bool);
  vtkBooleanMacro(Adaptive, bool);
  ///@}

  ///@{
  /// Rounds of split / collapse / flip / relax. Default 5; range [1, 100].
  vtkSetClampMacro(NumberOfIterations, int, 1, 100);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// Quality guard in degrees: no operation takes a triangle's smallest angle below this
  /// unless the triangles it replaces were already worse. Above it every operation also holds a
  /// soft 30-degree target, but for the collapses along junction curves in all rounds but the
  /// last two (which then repair around them). Default 20; range [0, 40].
  vtkSetClampMacro(MinimumAngle, double, 0.0, 40.0);
  vtkGetMacro(MinimumAngle, double);
  ///@}

  ///@{
  /// Largest distance of a vertex to the input surface, in voxels (checked at the end).
  /// Default 0.5; range [0.01, 2].
  vtkSetClampMacro(MaximumDistance, double, 0.01, 2.0);
  vtkGetMacro(MaximumDistance, double);
  ///@}

  ///@{
  /// Correct every material's volume back to the input's (not the background's). Default on.
  vtkSetMacro(PreserveVolume, bool);
  vtkGetMacro(PreserveVolume, bool);
  vtkBooleanMacro(PreserveVolume, bool);
  ///@}

  ///@{
  /// When a final check fails: pass the input through (with an error message) instead of
  /// returning 0 with an empty output. Default on.
  vtkSetMacro(FallBackToInput, bool);
  vtkGetMacro(FallBackToInput, bool);
  vtkBooleanMacro(FallBackToInput, bool);
  ///@}

  ///@{
  /// The background label: its block (if any) has no volume constraint. Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  /// Figures of the last execution.
  vtkGetMacro(NumberOfInputTriangles, vtkIdType);
  vtkGetMacro(NumberOfOutputTriangles, vtkIdType);
  vtkGetMacro(RemeshedMinimumAngle, double);
  vtkGetMacro(ShareBelow30Degrees, double);
  vtkGetMacro(MaximumRelativeVolumeError, double);
  vtkGetMacro(MaximumDistanceDone, double);
  vtkGetMacro(NumberOfIntersections, vtkIdType);
  /// True when the last execution's result passed every final check.
  vtkGetMacro(Valid, bool);

protected:
  vtkMultiMaterialRemesh();
  ~vtkMultiMaterialRemesh() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Global: piece 0 of 1 of the input, whatever piece is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double TargetEdgeLength = 2.0;
  bool Adaptive = false;
  int NumberOfIterations = 5;
  double MinimumAngle = 20.0;
  double MaximumDistance = 0.5;
  bool PreserveVolume = true;
  bool FallBackToInput = true;
  vtkTypeInt64 BackgroundLabel = 0;

  vtkIdType NumberOfInputTriangles = 0;
  vtkIdType NumberOfOutputTriangles = 0;
  double RemeshedMinimumAngle = 0;
  double ShareBelow30Degrees = 0;
  double MaximumRelativeVolumeError = 0;
  double MaximumDistanceDone = 0;
  vtkIdType NumberOfIntersections = 0;
  bool Valid = false;

private:
  vtkMultiMaterialRemesh(const vtkMultiMaterialRemesh&) = delete;
  void operator=(const vtkMultiMaterialRemesh&) = delete;
};

#endif
