// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkConstrainedGeometricFlow
 * @brief   Volume-preserving, self-intersection-free smoothing of a shared multi-material complex.
 *
 * The paper's section 4.4 on the shared interface complex of vtkMultiMaterialPartition's
 * output (or of any multiblock of per-material closed triangle meshes, shared vertices being
 * recognised by "GlobalIds" or else by identical coordinates; the vertex classes are then
 * recomputed from the triangles):
 * - vertices where 2 labels meet: the fourth-order flow (surface diffusion to leading order),
 *   one backward-Euler step per iteration (a sparse solve with Xu's cotangent operator), so large
 *   steps are stable and few iterations reach a smooth surface;
 * - vertices on a junction curve (3 labels): the same implicit step along the curve (whose
 *   explicit step is the paper's 0.2 / 0.6 / 0.2 average), processed before the patch interiors;
 * - vertices where 4 or more labels meet, and curve vertices without exactly two curve
 *   neighbours: fixed.
 * Every shared vertex moves once, so all blocks holding it get the same new position.
 *
 * Constraints: every voxel centre stays inside its own material's mesh and no other (the voxel
 * band, BandHalfWidth: a box around each start corner where no triangle can reach a centre;
 * with ExactVoxelCentres a vertex may leave it, up to MaximumDisplacement, wherever an exact
 * test shows that no voxel centre changes side), fold-over and collapse
 * (no triangle turns more than ~87 degrees from its start), the quality guard (MinimumAngle;
 * moves are halved, then rejected, counted in NumberOfRejectedMoves), per-material volumes
 * (PreserveVolume: within 0.1 % guaranteed, about 1e-8 typical) and no self-intersection
 * (PreventIntersections), all checked again at the end.
 *
 * Output: the same blocks, connectivity and arrays with new point positions. Each block's field
 * data gets "MinimumAngleBefore/After", "MedianMinimumAngleBefore/After",
 * "ShareBelow25DegreesBefore/After", "MinimumRadiusRatioBefore/After",
 * "MeanRadiusRatioBefore/After" and "MinimumAngleHistogramBefore/After" (12 bins of 5 degrees);
 * the multiblock's field data gets the same for all triangles plus "FlowIterations",
 * "RejectedMoves", "IntersectionRepairs", "MaximumRelativeVolumeError".
 *
 * Pieces (MPI, streaming): the flow is global (every shared vertex moves once, for all the
 * blocks that hold it). It asks its input for piece 0 of 1, no ghost levels, whatever it is
 * asked for, so it always smooths the whole complex. Piece 0 of its output (and a request for
 * 1 piece) gets the smoothed meshes; every other piece p > 0 of N gets the input's structure
 * (blocks, names, multiblock field data) with empty blocks: no points and no cells, the same
 * point and cell arrays with no tuples, the blocks' field data as in the input (the quality
 * figures above are computed with the meshes, in piece 0 only); the flow does not run there.
 * Empty input blocks (the partition's pieces p > 0, for instance) give the same structure with
 * empty blocks, no error.
 *
 * @warning Upstream filters run whole on every rank for the flow's request; the flow itself is
 * not distributed yet (piece 0 does all of it).
 *
 * Time: TimeStep is in units of h^4, h the voxel size (field data "VoxelSize" of the partition,
 * else the mean shortest triangle edge), so results do not depend on the spacing's unit.
 *
 * @sa vtkMultiMaterialPartition
 */
#ifndef vtkConstrainedGeometricFlow_h
#define vtkConstrainedGeometricFlow_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkMultiBlockDataSetAlgorithm.h"

class MULTIMATERIALFILTERS_EXPORT vtkConstrainedGeometricFlow : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkConstrainedGeometricFlow* New();
  vtkTypeMacro(vtkConstrainedGeometricFlow, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Implicit steps. Default 8; range [0, 10000].
  vtkSetClampMacro(NumberOfIterations, int, 0, 10000);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// tau of each implicit (backward Euler) step of the fourth-order flow, in units of h^4
  /// (h: voxel size): a wavelength of w voxels is damped by 1 / (1 + tau (2 pi / w)^4) per step,
  /// so the default removes the voxel staircase in a few steps and leaves shapes of 20 voxels
  /// and more nearly untouched. Any value is stable. Default 0.7; range [0, 100].
  vtkSetClampMacro(TimeStep, double, 0.0, 100.0);
  vtkGetMacro(TimeStep, double);
  ///@}

  ///@{
  /// Tangential regularisation: share of the tangential offset to the ring centroid added to
  /// each patch vertex's move per step (spreads the vertices along the surface; larger values
  /// make the band hold more vertices back). Default 0.2; range [0, 1].
  vtkSetClampMacro(TangentialWeight, double, 0.0, 1.0);
  vtkGetMacro(TangentialWeight, double);
  ///@}

  ///@{
  /// The junction curves' tau as a fraction of the patches' (their operator is the curve
  /// umbrella, whose explicit step of weight 0.4 is the paper's 0.2/0.6/0.2 average; its tau is
  /// scaled by 4 (h / e)^4, e the mean curve edge, so that at 1 a wavelength is damped on the
  /// curves as on the patches); 0 keeps the curves fixed (also where they lie in a sheet or
  /// meet a wall, see mmGeometricFlow.h). Default 1; range [0, 1].
  vtkSetClampMacro(CurveSmoothing, double, 0.0, 1.0);
  vtkGetMacro(CurveSmoothing, double);
  ///@}

  ///@{
  /// Keep every material's enclosed volume (not the background's). Default on.
  vtkSetMacro(PreserveVolume, bool);
  vtkGetMacro(PreserveVolume, bool);
  vtkBooleanMacro(PreserveVolume, bool);
  ///@}

  ///@{
  /// The voxel band: the box of this half-width (in voxels, along the lattice axes of field data
  /// "LatticeToWorld", else along the world axes) around each vertex's start. For the
  /// partition's output a triangle whose corners are in their boxes stays between the voxel
  /// centres beside the face it came from, so no voxel centre crosses a surface: each stays
  /// inside its own material. Default 0.49; range [0, 0.499]; 0 disables.
  vtkSetClampMacro(BandHalfWidth, double, 0.0, 0.499);
  vtkGetMacro(BandHalfWidth, double);
  ///@}

  ///@{
  /// With field data "LatticeToWorld" (the partition's output): a vertex may leave its band, up
  /// to MaximumDisplacement, wherever no voxel centre would change side (an exact test of the
  /// voxel centres in the convex hull of each such triangle's start and new corners), so the
  /// surfaces can reach what the voxels sample. Off, or without a lattice: every vertex stays
  /// in its band. Default on.
  vtkSetMacro(ExactVoxelCentres, bool);
  vtkGetMacro(ExactVoxelCentres, bool);
  vtkBooleanMacro(ExactVoxelCentres, bool);
  ///@}

  ///@{
  /// No vertex ends farther than this from its start, in voxels. Default 1; range [0.01, 10].
  vtkSetClampMacro(MaximumDisplacement, double, 0.01, 10.0);
  vtkGetMacro(MaximumDisplacement, double);
  ///@}

  ///@{
  /// Stop when no vertex moved more than this in an iteration, in voxels. Default 1e-4;
  /// range [0, 1].
  vtkSetClampMacro(ConvergenceTolerance, double, 0.0, 1.0);
  vtkGetMacro(ConvergenceTolerance, double);
  ///@}

  ///@{
  /// Repair self-intersections at the end (pull vertices back). Default on.
  vtkSetMacro(PreventIntersections, bool);
  vtkGetMacro(PreventIntersections, bool);
  vtkBooleanMacro(PreventIntersections, bool);
  ///@}

  ///@{
  /// Quality guard in degrees: a move that would take a triangle's smallest angle below this is
  /// halved, then rejected (a triangle already below it at its start, as on anisotropic voxels:
  /// below its start value less 0.1 % of the sine squared); the end phase pulls back what its
  /// repairs broke, so no triangle ends below it. Default 25; range [0, 40]; 0 disables.
  vtkSetClampMacro(MinimumAngle, double, 0.0, 40.0);
  vtkGetMacro(MinimumAngle, double);
  ///@}

  ///@{
  /// With the voxel band (the partition's output): after each step, the two triangles of a
  /// voxel face take the face's other diagonal when that raises their smaller smallest angle
  /// and the new pair passes the step control's tests (a Delaunay flip within the face; both
  /// new triangles lie on the face at the start, so every guarantee holds as without). The
  /// output's cells keep their order and cell data; their points may change. Default on.
  vtkSetMacro(FlipDiagonals, bool);
  vtkGetMacro(FlipDiagonals, bool);
  vtkBooleanMacro(FlipDiagonals, bool);
  ///@}

  ///@{
  /// The background label: its block (if any) has no volume constraint. Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  /// Figures of the last execution.
  vtkGetMacro(NumberOfIterationsDone, int);
  vtkGetMacro(NumberOfRejectedMoves, vtkIdType);
  vtkGetMacro(NumberOfIntersectionRepairs, vtkIdType);
  vtkGetMacro(NumberOfRemainingIntersections, vtkIdType);
  vtkGetMacro(MaximumRelativeVolumeError, double);
  vtkGetMacro(MaximumDisplacementDone, double);
  vtkGetMacro(NumberOfDiagonalFlips, vtkIdType);

protected:
  vtkConstrainedGeometricFlow();
  ~vtkConstrainedGeometricFlow() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The flow is global: piece 0 of 1 of the input, whatever piece is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfIterations = 8;
  double TimeStep = 0.7;
  double TangentialWeight = 0.2;
  double CurveSmoothing = 1.0;
  bool PreserveVolume = true;
  double BandHalfWidth = 0.49;
  bool ExactVoxelCentres = true;
  double MaximumDisplacement = 1.0;
  double ConvergenceTolerance = 1e-4;
  bool PreventIntersections = true;
  double MinimumAngle = 25.0;
  bool FlipDiagonals = true;
  vtkTypeInt64 BackgroundLabel = 0;

  int NumberOfIterationsDone = 0;
  vtkIdType NumberOfRejectedMoves = 0;
  vtkIdType NumberOfIntersectionRepairs = 0;
  vtkIdType NumberOfRemainingIntersections = 0;
  double MaximumRelativeVolumeError = 0;
  double MaximumDisplacementDone = 0;
  vtkIdType NumberOfDiagonalFlips = 0;

private:
  vtkConstrainedGeometricFlow(const vtkConstrainedGeometricFlow&) = delete;
  void operator=(const vtkConstrainedGeometricFlow&) = delete;
};

#endif
