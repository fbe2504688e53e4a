// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkConstrainedGeometricFlow
 * @brief   Volume-preserving, self-intersection-free smoothing of a shared multi-material complex.
 *
 * The paper's section 4.4 on the shared interface complex of vtkMultiMaterialPartition's
 * output (or of any multiblock of per-material closed triangle meshes, shared vertices being
 * recognised by "GlobalIds" or else by identical coordinates; the vertex classes are then
 * recomputed from the triangles):
 * - vertices where 2 labels meet: surface diffusion flow with tangential regularisation,
 *   dx/dt = (Laplace-Beltrami of H) n + v t, Xu's cotangent discretisation, forward Euler;
 * - vertices on a junction curve (3 labels): the 0.2 / 0.6 / 0.2 average along the curve,
 *   processed before the patch interiors;
 * - vertices where 4 or more labels meet, and curve vertices without exactly two curve
 *   neighbours: fixed.
 * Every shared vertex moves once, so all blocks holding it get the same new position.
 *
 * Beyond the paper: per-material volume correction (PreserveVolume), step control (moves that
 * flip a triangle against its start normal or collapse it are halved, then rejected; counted in
 * NumberOfRejectedMoves), a displacement bound (MaximumDisplacement, in voxels) and a final
 * self-intersection repair (PreventIntersections).
 *
 * Output: the same blocks, connectivity and arrays with new point positions. Each block's field
 * data gets "MinimumAngleBefore/After", "MedianMinimumAngleBefore/After",
 * "ShareBelow25DegreesBefore/After", "MinimumRadiusRatioBefore/After",
 * "MeanRadiusRatioBefore/After" and "MinimumAngleHistogramBefore/After" (12 bins of 5 degrees);
 * the multiblock's field data gets the same for all triangles plus "FlowIterations",
 * "RejectedMoves", "IntersectionRepairs", "MaximumRelativeVolumeError".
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
  /// Forward Euler iterations. Default 16; range [0, 10000].
  vtkSetClampMacro(NumberOfIterations, int, 0, 10000);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// Time step of the surface diffusion term, in units of h^4. Default 0.02; range [0, 0.05].
  vtkSetClampMacro(TimeStep, double, 0.0, 0.05);
  vtkGetMacro(TimeStep, double);
  ///@}

  ///@{
  /// Tangential regularisation: fraction of the tangential offset to the ring centroid applied
  /// per iteration. Default 0.5; range [0, 1].
  vtkSetClampMacro(TangentialWeight, double, 0.0, 1.0);
  vtkGetMacro(TangentialWeight, double);
  ///@}

  ///@{
  /// Fraction of the 0.2/0.6/0.2 junction curve average applied per iteration; 0 keeps the
  /// curves fixed. Default 1; range [0, 1].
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
  /// No vertex ends farther than this from its start, in voxels. Default 0.5; range [0.01, 10].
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
  /// Quality guard in degrees: a move that would take a triangle's smallest angle below this
  /// (and below its current value) is halved, then rejected. Default 25; range [0, 40];
  /// 0 disables.
  vtkSetClampMacro(MinimumAngle, double, 0.0, 40.0);
  vtkGetMacro(MinimumAngle, double);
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

protected:
  vtkConstrainedGeometricFlow();
  ~vtkConstrainedGeometricFlow() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfIterations = 16;
  double TimeStep = 0.02;
  double TangentialWeight = 0.5;
  double CurveSmoothing = 1.0;
  bool PreserveVolume = true;
  double MaximumDisplacement = 0.5;
  double ConvergenceTolerance = 1e-4;
  bool PreventIntersections = true;
  double MinimumAngle = 25.0;
  vtkTypeInt64 BackgroundLabel = 0;

  int NumberOfIterationsDone = 0;
  vtkIdType NumberOfRejectedMoves = 0;
  vtkIdType NumberOfIntersectionRepairs = 0;
  vtkIdType NumberOfRemainingIntersections = 0;
  double MaximumRelativeVolumeError = 0;
  double MaximumDisplacementDone = 0;

private:
  vtkConstrainedGeometricFlow(const vtkConstrainedGeometricFlow&) = delete;
  void operator=(const vtkConstrainedGeometricFlow&) = delete;
};

#endif
