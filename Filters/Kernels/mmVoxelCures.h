// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVoxelCures.h
 * @brief The voxel cures of the paper's sections 4.1 and 4.2 on compact label ids.
 *
 * - CureTinyRegions: voxel cluster growing. 6-connected regions of every label (background
 *   included) smaller than the threshold are absorbed voxel by voxel into their neighbours, for
 *   thresholds 2, 4, 8, ... up to the minimum region size.
 * - CureNonManifold: relabels voxels until no label (background included, the image's outside
 *   counting as background) has a non-manifold edge or vertex on the surface bounding its voxels.
 * - CureLabels: alternates both until both hold (the paper's outer iterations).
 *
 * All functions work in place on an int32 id array (x fastest), are deterministic, allocate
 * nothing per voxel, and report progress through a ProgressFunction.
 */
#ifndef mmVoxelCures_h
#define mmVoxelCures_h

#include "mmGrid.h"

#include <cstdint> // For int32_t, int64_t
#include <string>  // For std::string
#include <vector>  // For std::vector

namespace mm
{

//---------------------------------------------------------------- connected regions
/// Number of 6-connected regions (all labels, background included) and the smallest size.
struct RegionCount
{
  std::int64_t Regions = 0;
  std::int64_t SmallestSize = 0;
  std::int64_t SmallestUnkeptSize =
    0; ///< Smallest size among regions that are not the largest of their label.
};
RegionCount CountRegions(const std::int32_t* ids, const Dims& d, int numLabels);

//---------------------------------------------------------------- tiny regions
struct TinyRegionParameters
{
  /// Regions with fewer voxels than this are removed. 1 disables the cure. Default 64.
  std::int64_t MinimumRegionSize = 64;
  /// Keep the largest region of every label even when it is small, so no label disappears.
  bool KeepLargestRegion = true;
  /**
   * Id of the background, or -1. The image's outside is background, so background voxels on
   * the image border are one region with the outside: never small, never absorbed (else the
   * non-manifold cure, which sees the outside, and this cure could undo each other forever).
   */
  std::int32_t Background = -1;
};

/// One loop of voxel cluster growing (one row of the left half of the paper's Table 1).
struct TinyRegionLoop
{
  std::int64_t Threshold = 0;        ///< Regions below this size were removed in this loop.
  std::int64_t Regions = 0;          ///< 6-connected regions at the start of the loop.
  std::int64_t RegionsRemoved = 0;   ///< Regions absorbed in this loop.
  std::int64_t VoxelsRelabelled = 0; ///< Voxels whose label changed in this loop.
};

struct TinyRegionResult
{
  std::vector<TinyRegionLoop> Loops;
  std::int64_t VoxelsRelabelled = 0;
  std::int64_t FinalRegions = 0;
  bool Aborted = false;
};

/**
 * Voxel cluster growing, in place. Returns the per-loop statistics. At each threshold, passes
 * repeat until no region below it remains but the kept ones: the largest of each label
 * (recomputed every pass, since absorption grows regions) and the background's outside region.
 * A region with no neighbour inside the image (the image holds one region only) is kept.
 */
TinyRegionResult CureTinyRegions(std::int32_t* ids, const Dims& d, int numLabels,
  const TinyRegionParameters& p, const ProgressFunction& progress = {});

//---------------------------------------------------------------- non-manifold elements
/// Non-manifold elements of the voxel surfaces of all labels (the outside is background).
struct NonManifoldCount
{
  std::int64_t Vertices = 0; ///< Lattice vertices non-manifold for at least one label.
  std::int64_t Edges = 0;    ///< Lattice edges non-manifold for at least one label.
  std::int64_t Total() const { return Vertices + Edges; }
};

/// Count non-manifold vertices and edges (one full pass over the lattice vertices).
NonManifoldCount CountNonManifold(const std::int32_t* ids, const Dims& d, std::int32_t background);

/// True when the 8 labels of a 2x2x2 cube (bit 0: x, 1: y, 2: z) make its centre vertex
/// non-manifold for some label. Exposed for tests of the detection tables.
bool IsNonManifoldVertexCube(const std::int32_t cube[8]);
/// Number of the cube's 3 "+" edges (x: voxels with bit0 = 1 ...) that are non-manifold.
int NonManifoldPlusEdges(const std::int32_t cube[8]);

struct NonManifoldParameters
{
  /// Seed of the deterministic choice among equally good relabellings (the paper picks at random).
  unsigned int Seed = 0;
  /// Loops of the paper's rule (join the diagonal pair) before the monotone rule takes over.
  int JoinLoops = 16;
  /// Cap on loops; reaching it is an error. The monotone rule guarantees termination well before.
  int MaximumLoops = 100000;
};

/// One loop of the non-manifold cure (one row of the right half of the paper's Table 1).
struct NonManifoldLoop
{
  std::int64_t Vertices = 0; ///< Non-manifold vertices found at the start of the loop.
  std::int64_t Edges = 0;    ///< Non-manifold edges found at the start of the loop.
  std::int64_t VoxelsRelabelled = 0;
};

/// A label whose last voxel a cure relabelled: the label is gone from the volume.
struct LostLabel
{
  std::int32_t Label = -1; ///< Compact id.
  int I = 0, J = 0, K = 0; ///< Its last voxel.
};

struct NonManifoldResult
{
  std::vector<NonManifoldLoop> Loops; ///< The last loop found nothing (0, 0).
  /**
   * Labels whose last voxel had to go: only when a cube stays non-manifold with every label's
   * last voxel kept and no move of the monotone phase cures it otherwise (for instance
   * three single-voxel labels diagonally placed in one 2x2x2 cube at the image border). Empty
   * on every atlas and test volume we know of; the filters name such labels in a warning.
   */
  std::vector<LostLabel> Lost;
  std::int64_t VoxelsRelabelled = 0;
  NonManifoldCount Remaining; ///< After the cure (0 unless aborted or capped).
  bool Converged = false;
  bool Aborted = false;
};

/**
 * Non-manifold cure, in place. Phase 1 (JoinLoops loops) gives a voxel of each bad configuration
 * the label that joins the disconnected pair (the paper's rule), choosing deterministically
 * from `Seed` among equally good moves. Phase 2 only moves a voxel to a label of higher priority
 * (smaller labels higher, by voxel count at the start), which bounds the number of changes per
 * voxel and so guarantees termination. Neither phase moves the last voxel of a label while
 * another move cures its cube (see NonManifoldResult::Lost), so labels do not vanish.
 */
NonManifoldResult CureNonManifold(std::int32_t* ids, const Dims& d, std::int32_t background,
  int numLabels, const NonManifoldParameters& p, const ProgressFunction& progress = {});

//---------------------------------------------------------------- both, alternated
struct CureParameters
{
  TinyRegionParameters Tiny;
  NonManifoldParameters NonManifold;
  bool CureTinyRegions = true;
  bool CureNonManifold = true;
  /// Cap on outer iterations (tiny + non-manifold); reaching it is an error.
  int MaximumIterations = 50;
};

struct CureIteration
{
  TinyRegionResult Tiny;
  NonManifoldResult NonManifold;
};

struct CureResult
{
  std::vector<CureIteration> Iterations;
  std::int64_t VoxelsRelabelled = 0; ///< Voxels whose final label differs from the input's.
  std::int64_t FinalRegions = 0;
  NonManifoldCount Remaining;
  bool Converged = false;
  bool Aborted = false;
  std::string Error; ///< Non-empty when the cure failed (cap reached).
  /// A label of the input that has no voxel left, and why.
  struct Vanished
  {
    std::int32_t Label = -1; ///< Compact id.
    std::string Reason;      ///< One line, without the label's name.
  };
  /// Labels of the input (background excluded) with no voxel after the cures, ascending. Empty
  /// unless KeepLargestRegion is off or NonManifoldResult::Lost names the label.
  std::vector<Vanished> VanishedLabels;
};

/// The paper's alternation of both cures until no tiny region and no non-manifold element remain.
CureResult CureLabels(std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels,
  const CureParameters& p, const ProgressFunction& progress = {});

} // namespace mm

#endif
