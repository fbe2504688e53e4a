// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmGeometricFlow.h
 * @brief Constrained geometric flow on the shared interface complex (paper section 4.4).
 *
 * Vertex classes (from InterfaceComplex::LabelCount and the junction edges, edges whose incident
 * triangles carry 3 or more labels):
 * - surface vertices (2 labels): surface diffusion flow with tangential regularisation,
 *   dx/dt = (Laplace-Beltrami of H) n + v t, with Xu's cotangent discretisation of the
 *   Laplace-Beltrami operator and of the mean curvature, forward Euler in time; the patch
 *   boundary is insulating (zero flux of H), which keeps the flow volume-preserving per patch;
 * - curve vertices (3 labels, exactly 2 junction neighbours): 0.2 / 0.6 / 0.2 average along the
 *   curve, processed before the surface vertices;
 * - fixed vertices (4 or more labels, or curve vertices without exactly 2 curve neighbours).
 * Each vertex of the complex moves once, so every material sharing it sees the same position.
 *
 * Beyond the paper: per-material volume correction (a graph-Laplacian solve over the patches,
 * normal offsets of the patch interiors), step control (a move that flips a triangle's normal
 * against its start or collapses it is halved, then rejected), a displacement bound, and a final
 * self-intersection repair (vertices of intersecting triangles are pulled back toward their
 * start until no pair intersects).
 */
#ifndef mmGeometricFlow_h
#define mmGeometricFlow_h

#include "mmInterfaceComplex.h"

#include <cstdint>
#include <vector>

namespace mm
{

struct FlowParameters
{
  int NumberOfIterations = 16;       ///< Forward Euler steps. Range [0, 10000].
  double TimeStep = 0.02;            ///< In units of h^4 (h: voxel size). Range (0, 0.05].
  double TangentialWeight = 0.5;     ///< Tangential regularisation per step. Range [0, 1].
  double CurveSmoothing = 1.0;       ///< Fraction of the 0.2/0.6/0.2 step per iteration. [0, 1].
  bool PreserveVolume = true;        ///< Per-material volume correction.
  double MaximumDisplacement = 0.5;  ///< Bound on |x - x0|, in voxels. Range (0, 10].
  double ConvergenceTolerance = 1e-4; ///< Stop when no vertex moved more (in voxels). [0, 1].
  bool PreventIntersections = true;  ///< Final self-intersection repair.
  /// Quality guard, degrees: a move that would take a triangle's smallest angle below this
  /// (and below its current value) is halved, then rejected. Range [0, 40]; 0 disables.
  double MinimumAngle = 25.0;
  double VoxelSize = 0;              ///< h; 0: estimated from the mesh (shortest edges).
  std::vector<std::int32_t> FreeVolumeLabels; ///< Labels whose volume is not kept (background).
};

struct FlowResult
{
  int Iterations = 0;
  std::int64_t SurfaceVertices = 0, CurveVertices = 0, FixedVertices = 0;
  std::int64_t RejectedMoves = 0;        ///< Moves halved to nothing by the step control.
  std::int64_t IntersectionRepairs = 0;  ///< Vertices pulled back by the intersection repair.
  std::int64_t RemainingIntersections = 0;
  int VolumeFallbacks = 0; ///< Times vertices were blended back to keep a volume within 0.1 %.
  double MaximumDisplacement = 0;        ///< Largest |x - x0| at the end, in voxels.
  double MaximumRelativeVolumeError = 0; ///< Over kept labels, at the end.
  double VoxelSize = 0;
  bool Aborted = false;
};

/// Run the flow in place on the complex's points.
FlowResult RunGeometricFlow(
  InterfaceComplex& c, const FlowParameters& p, const ProgressFunction& progress = {});

} // namespace mm

#endif
