// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmRemesh.h
 * @brief Conforming isotropic remeshing of the shared interface complex as one object.
 *
 * The loop of isotropic remeshing (split edges longer than 4/3 L, collapse edges shorter than
 * 4/5 L, flip edges to raise the smallest angle, tangential relaxation, projection back onto the
 * input), applied to the whole complex at once, so every interface stays shared by its two
 * materials by construction (the triangles carry their Inner / Outer labels).
 *
 * Vertex classes, from the connectivity of the input (not from LabelCount alone):
 * - patch vertices: every incident triangle in one patch (one (Inner, Outer) pair) and no
 *   junction edge (an edge that is not shared by exactly two triangles of one patch);
 * - curve vertices: exactly two junction edges, both on the same curve (the same set of
 *   patches around them);
 * - fixed vertices (junction points): everything else, including LabelCount >= 4 and the ends
 *   of curves. They never move and are never removed.
 * Operations: a patch operation touches one patch only; a junction edge is split or collapsed
 * only along its curve (the new or kept vertex stays on the input curve); no collapse between
 * two curves or onto a fixed vertex from off its curve; the link condition is checked for every
 * collapse; junction edges are never flipped. Every accepted operation keeps: no triangle turned
 * by more than 60 degrees from its normal before the operation nor more than ~78 degrees from the
 * input normal it came from, every changed triangle's smallest angle at least MinimumAngle or at
 * least the smallest angle of the triangles it replaces, every vertex on the input (patch
 * vertices projected onto the nearest input triangle of their patch, curve vertices onto the
 * nearest input segment of their curve; uniform grids).
 *
 * The rounds also hold a soft quality target of 30 degrees: no changed triangle below the
 * smaller of 30 and the smallest angle it replaces (MinimumAngle stays the hard floor). The fold
 * guard: around every corner of a changed triangle, each triangle of the fan (per patch) within
 * ~78 degrees of the fan's mean normal, or no worse than before (such a fan cannot cross
 * itself; the intersections found at the end were nearly all folds). With the voxel lattice
 * (HasLattice), no operation moves a voxel centre into or out of a material (see
 * CentreGuard in the .cxx); a patch vertex so refused tries positions offset along the normal.
 * After the rounds, a clean-up toward 30 degrees: every triangle below it gets flips of its
 * edges, the collapse of its shortest edge, then an optimised move of a corner (positions in
 * the tangent plane ranked by the ring's smallest angle) or a relaxation, each only when the
 * smallest angle around it rises (or all reach 30) and every guard holds.
 * Then: per-material volume correction (normal offsets of patch vertices, the minimum
 * norm solution of the linear volume constraints over the patches, a few rounds; an offset is
 * refused if it takes an angle below the guard, sweeps a voxel centre or makes a triangle cross
 * one around a neighbour on a junction curve or point), then the final checks. If some triangles intersect, the remesh is run again from the input with every
 * operation forbidden near them (the input there is kept), up to a few times. The result says
 * which guarantee failed, if any; callers must not present a failed result as valid.
 *
 * Serial and deterministic (no dependence on threads).
 */
#ifndef mmRemesh_h
#define mmRemesh_h

#include "mmGrid.h"             // For ProgressFunction, LatticeToWorld
#include "mmInterfaceComplex.h" // For InterfaceComplex

#include <cstdint> // For int64_t
#include <string>  // For std::string
#include <vector>  // For std::vector

namespace mm
{

struct RemeshParameters
{
  /// Target edge length L, in voxels. Range [0.5, 100].
  double TargetEdgeLength = 2.0;
  /// Adaptive edge length (default off): TargetEdgeLength L is the longest; the local length
  /// (per input vertex, see SizingField in the .cxx, AdaptiveEdgeLengths below) is the smaller of
  /// - curvature: where the input's radius of curvature is below 4 L, L times the square root
  ///   of radius / (4 L), down to 0.4 L;
  /// - local feature size: half the thickness t measured at the vertex (rays along and against
  ///   its normal to the first opposite wall of the material on each side: a sheet, a narrow
  ///   gyrus, a gap), within [min(0.4 L, 1 voxel), L], so a sheet keeps ~3 edges around its rim.
  /// Both smoothed over the vertex's ring three times (the feature size only downwards). The
  /// fraction 1/2, the 4 L radius, the floors and the rays' reach (2 L) are fixed constants.
  bool Adaptive = false;
  /// Rounds of split / collapse / flip / relax. Range [1, 100].
  int Iterations = 5;
  /// Quality guard, degrees: no operation leaves a changed triangle's smallest angle below this
  /// unless the triangles it replaced were already worse. Above it every operation also holds a
  /// soft target of 30 degrees (against the smallest angle it replaces), but for the collapses
  /// along junction curves in all rounds but the last two, which this guard alone holds.
  /// Range [0, 40].
  double MinimumAngle = 20.0;
  /// Every vertex stays within this distance of the input surface, in voxels. Range (0, 2].
  double MaximumDistance = 0.5;
  /// Voxel size h (world units per voxel); 0: the mean edge length of the input.
  double VoxelSize = 0;
  /// Correct every kept material's volume back to the input's (within VolumeTolerance).
  bool PreserveVolume = true;
  /// Relative volume tolerance of the correction and of the final check.
  double VolumeTolerance = 0.005;
  /// Labels whose volume is not kept (the background); -1 (the exterior) never is.
  std::vector<std::int32_t> FreeVolumeLabels;
  /// Re-runs with the neighbourhood of intersecting triangles frozen. Range [0, 10].
  int IntersectionRetries = 3;
  /// The voxel lattice of the labels the input was meshed from (voxel corner (i, j, k) ->
  /// world; the centres at (i + 1/2, j + 1/2, k + 1/2)). With it, no operation (nor the volume
  /// correction) sweeps a triangle across a voxel centre: every centre stays in the material
  /// the input put it in (the flow's output has every centre in its own material).
  bool HasLattice = false;
  LatticeToWorld Lattice;
};

struct RemeshResult
{
  std::int64_t InputTriangles = 0, OutputTriangles = 0;
  std::int64_t InputVertices = 0, OutputVertices = 0;
  std::int64_t Splits = 0, Collapses = 0, Flips = 0, Relaxations = 0;
  std::int64_t RejectedOperations = 0; ///< Operations refused by a guard.
  std::int64_t FixedVertices = 0, CurveVertices = 0;
  int Runs = 0;                          ///< 1 + re-runs with frozen neighbourhoods.
  std::int64_t FrozenVertices = 0;       ///< Input vertices kept as they were in the last run.
  std::int64_t CentreRejections = 0;     ///< Operations refused: they swept a voxel centre.
  /// Items (edges, vertices) of the rounds' parallel phases: run in the spatial cells, and left
  /// to the serial passes (their neighbourhood crosses a cell's region, or the patch rule).
  std::int64_t CellItems = 0, SerialItems = 0;
  double MinimumAngle = 0;               ///< Smallest angle of the output, degrees.
  double ShareBelow30Degrees = 0;        ///< Fraction of output triangles with an angle below 30.
  double MaximumRelativeVolumeError = 0; ///< Over kept labels, against the input complex.
  double MaximumDistance = 0;            ///< Largest vertex distance to the input, in voxels.
  std::int64_t Intersections = 0;        ///< Intersecting triangle pairs of the output.
  std::int64_t TopologyErrors = 0;       ///< Materials not closed, manifold, oriented, or whose
                                         ///< components / genus differ from the input's.
  std::int64_t MovedJunctionPoints = 0;  ///< Fixed vertices moved or missing (must be 0).
  bool Valid = false;                    ///< Every guarantee holds.
  std::string Failure;                   ///< What failed, when !Valid.
  bool Aborted = false;
};

/**
 * Remesh `c` in place (points, triangles, labels, label counts). On failure (!Valid) `c` holds
 * the failed remesh, for inspection; the caller keeps its own copy of the input.
 */
RemeshResult RemeshComplex(
  InterfaceComplex& c, const RemeshParameters& p, const ProgressFunction& progress = {});

/**
 * The adaptive mode's local target length at every vertex of `c`, in voxels (what
 * RemeshComplex uses with p.Adaptive; p's TargetEdgeLength and VoxelSize). `thickness`, when
 * given, receives the local feature size measured at each vertex, in voxels (infinity where no
 * opposite wall lies within 2 L). For tests and inspection.
 */
std::vector<double> AdaptiveEdgeLengths(
  const InterfaceComplex& c, const RemeshParameters& p, std::vector<double>* thickness = nullptr);

} // namespace mm

#endif
