// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmGeometricFlow.h
 * @brief Constrained geometric flow on the shared interface complex (paper section 4.4).
 *
 * Vertex classes (from InterfaceComplex::LabelCount and the junction edges, edges whose incident
 * triangles carry 3 or more labels):
 * - surface vertices (2 labels): the fourth-order flow dx/dt = -L^2 x (L the cotangent
 *   Laplace-Beltrami operator, Xu's discretisation, at the current positions; its normal part is
 *   the paper's surface diffusion, Delta H n, to leading order), one backward-Euler step per
 *   iteration (mmImplicitFairing.h: a sparse solve, stable for any step), the patch boundary
 *   (curves and fixed vertices) held at its new position, plus the paper's tangential
 *   regularisation (a share of the tangential offset to the ring's centroid);
 * - curve vertices (3 labels, exactly 2 junction neighbours): the same implicit step along the
 *   curve with the curve umbrella ((a + b) / 2 - x; the paper's 0.2 / 0.6 / 0.2 average is its
 *   explicit step of weight 0.4), processed before the surface vertices. Where two of the three
 *   patches at a curve vertex continue each other (one material's two patches, start normals
 *   within 60 degrees: a T-junction, a wall meeting a smooth sheet) the vertex is also a row of
 *   the patches' solve over that sheet's triangles, and takes its motion across the sheet from
 *   it: the curve lies where the smooth sheet runs, not where the voxel staircase put it.
 *   Where the third patch (the wall) is flat a few rings from the curve, the vertex also moves
 *   within the sheet, across the curve, toward the plane of that part of the wall, and the
 *   sheet's vertices beside it follow by half: the curve lies where the wall meets the sheet
 *   (Flow::MeetWalls in mmFlowParts.h);
 * - fixed vertices (4 or more labels, or curve vertices without exactly 2 curve neighbours).
 * Each vertex of the complex moves once, so every material sharing it sees the same position.
 *
 * Constraints, applied to every move by the step control:
 * - voxel centres: every voxel centre stays inside its own material's mesh and outside every
 *   other. The voxel band: the box of half-width BandHalfWidth < 1/2 voxel (along the lattice
 *   axes) around each vertex's start corner. A triangle of the partition lies on one voxel face;
 *   its corners' boxes span a slab strictly between the two voxel centres beside the face and no
 *   other, so a triangle whose corners are in their boxes never reaches a voxel centre. With
 *   ExactVoxelCentres and a voxel lattice, a vertex may leave its box (up to
 *   MaximumDisplacement): a triangle with a corner out of its box is then accepted only if no
 *   voxel centre lies in the convex hull of its start and new corners (an exact test of the
 *   centres there). Along the straight path from the start every triangle stays in that hull
 *   or in its slab, so no surface ever crosses a voxel centre and no centre's winding number
 *   changes. Moves back toward the start only shrink the hulls: the end phase keeps this.
 *   Otherwise a move that leaves the band is shortened.
 * - fold-over and collapse: no triangle turns more than ~87 degrees from its start normal;
 * - quality: no triangle's smallest angle goes below MinimumAngle (or below its start value when
 *   that is lower); offending moves are halved twice, then rejected (RejectedMoves).
 * A vertex whose move was rejected sits out the next step: the patch solve pins it where it is,
 * so that its neighbours fair around it rather than run ahead and leave a crease at it.
 * Beyond the paper: per-material volume correction (a graph-Laplacian solve over the patches,
 * normal offsets of the patch interiors, computed at the proposed positions of each step), and an
 * end phase that repeats, until all hold at once: self-intersection repair (vertices of
 * intersecting triangles pulled back toward their start), every kept volume within 0.1 %
 * (vertices blended back toward their start), and the quality bound (vertices of offending
 * triangles pulled back). Every repair moves toward the start, which satisfies all three.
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
  int NumberOfIterations = 8; ///< Implicit steps. Range [0, 10000].
  /// tau of each implicit step, in units of h^4 (h: voxel size): a wavelength w (in voxels) is
  /// damped by 1 / (1 + tau (2 pi / w)^4) per step. Range [0, 100].
  double TimeStep = 0.7;
  /// Tangential regularisation: share of the tangential offset to the ring centroid added to
  /// each patch vertex's move per step. Range [0, 1].
  double TangentialWeight = 0.2;
  /// The junction curves' tau as a fraction of the patches': at 1 the curve umbrella (tau
  /// scaled by 4 (h / e)^4, e the mean curve edge at the start) damps a wavelength as the
  /// patches' operator does; 0 keeps the curves fixed (their sheet rows take no motion across
  /// their sheets and none toward their walls). Range [0, 1].
  double CurveSmoothing = 1.0;
  bool PreserveVolume = true; ///< Per-material volume correction.
  /// The voxel band: the box of this half-width (in voxels, along the lattice axes) around each
  /// vertex's start corner, where no triangle can reach a voxel centre. Range [0, 0.499]; 0
  /// disables the band and the voxel-centre guarantee.
  double BandHalfWidth = 0.49;
  /// With a voxel lattice (HasLattice): a vertex may leave its band, up to MaximumDisplacement,
  /// wherever no voxel centre would change side (an exact test of the centres near each moved
  /// triangle). Off, or without a lattice: every vertex stays in its band.
  bool ExactVoxelCentres = true;
  /// With the voxel band: after each step's moves, the two triangles of a partition voxel face
  /// take the face's other diagonal when that raises their smaller smallest angle and the new
  /// pair passes the step control's tests (a Delaunay flip within the face: both new triangles
  /// lie on that face at the start, so the voxel-centre argument holds as it is). Off: the
  /// partition's connectivity is kept.
  bool FlipDiagonals = true;
  bool HasLattice = false;            ///< Lattice below is the voxel grid (else boxes along
  LatticeToWorld Lattice;             ///< the world axes, VoxelSize wide).
  double MaximumDisplacement = 1.0;   ///< Bound on |x - x0|, in voxels. Range (0, 10].
  double ConvergenceTolerance = 1e-4; ///< Stop when no vertex moved more (in voxels). [0, 1].
  bool PreventIntersections = true;   ///< Final self-intersection repair.
  /// Quality guard, degrees: no triangle's smallest angle ends below this or below its start
  /// value, whichever is smaller (moves are halved, then rejected; the end phase pulls
  /// vertices back to their start). Range [0, 40]; 0 disables.
  double MinimumAngle = 25.0;
  double VoxelSize = 0;                       ///< h; 0: estimated from the mesh (shortest edges).
  std::vector<std::int32_t> FreeVolumeLabels; ///< Labels whose volume is not kept (background).
};

struct FlowResult
{
  int Iterations = 0;
  std::int64_t SurfaceVertices = 0, CurveVertices = 0, FixedVertices = 0;
  std::int64_t RejectedMoves = 0;       ///< Moves halved to nothing by the step control.
  std::int64_t IntersectionRepairs = 0; ///< Vertices pulled back by the intersection repair.
  std::int64_t RemainingIntersections = 0;
  int VolumeFallbacks = 0; ///< Times vertices were blended back to keep a volume within 0.1 %.
  std::int64_t AngleRepairs = 0;         ///< Vertices pulled back by the end phase's angle check.
  std::int64_t DiagonalFlips = 0;        ///< Voxel faces whose diagonal the steps flipped (net).
  std::int64_t SolverIterations = 0;     ///< Conjugate-gradient iterations of all implicit steps.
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
