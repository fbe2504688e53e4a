// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmFlowParts.h
 * @brief Private to the flow kernel: the state of one run of RunGeometricFlow and its parts.
 *
 * One struct holds the run's state; its member functions live by topic:
 * - mmFlowClassify.cxx: vertex classes (surface, curve, fixed), start state, fairing graphs;
 * - mmGeometricFlow.cxx: one iteration (cotangent weights, directions, the implicit solves of
 *   mmImplicitFairing.h, proposals) and RunGeometricFlow with its end phase;
 * - mmFlowStepControl.cxx: the voxel band, the fold-over / collapse / quality test and the step
 *   control that applies proposals (halving, then rejecting); the end phase's quality check;
 * - mmFlowVolume.cxx: the per-material volume correction (global, and local after the end
 *   phase's repairs) and the 0.1 % fallback;
 * - mmFlowIntersections.cxx: the self-intersection repair;
 * - mmFlowFlips.cxx: the voxel faces and their diagonal flips.
 * Not installed; include it only from those files.
 */
#ifndef mmFlowParts_h
#define mmFlowParts_h

#include "mmGeometricFlow.h"
#include "mmImplicitFairing.h"

#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace mm
{
namespace flow
{
enum VertexClass : std::uint8_t
{
  Surface = 0,
  Curve = 1,
  Fixed = 2
};

inline void Sub(const double* a, const double* b, double* r)
{
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
inline double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void Cross(const double* a, const double* b, double* r)
{
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}
inline double Norm(const double* a)
{
  return std::sqrt(Dot(a, a));
}

/// The step control's fixed thresholds (the guard angle and the band are parameters).
struct StepControlLimits
{
  /// A triangle whose area is under this (in h^2) has collapsed.
  static constexpr double CollapsedArea = 1e-6;
  /// cos^2 of ~87 degrees: a triangle whose normal turned further from its start has folded.
  static constexpr double FoldedCos2 = 0.0025;
  /// A bad move is halved this many times (one round each), then rejected.
  static constexpr std::uint32_t Halvings = 2;
  /// A triangle below the guard at its start may lose this share of its smallest angle's sine
  /// squared (so that the volume correction can move it); measured against the start, so it
  /// never accumulates. Triangles at or above the guard at the start never go below it.
  static constexpr double QualitySlack = 1e-3;
  /// The end phase pulls a vertex halfway back to its start this many rounds, then all the way.
  static constexpr int HalfwayRounds = 2;
  /// A vertex that may leave its voxel band (ExactVoxelCentres) stays within this many lattice
  /// units of its start corner along each axis.
  static constexpr double OuterHalfWidth = 1.0;
  /// A triangle's hull holding more candidate voxel centres than this (only on degenerate
  /// lattices) counts as sweeping one.
  static constexpr long MaximumHullCentres = 125;
};

struct Flow
{
  InterfaceComplex& C;
  const FlowParameters& P;
  FlowResult& R;
  VertexTriangles VT;
  std::vector<std::uint8_t> Class;
  std::vector<std::int32_t> CurveA, CurveB;
  std::vector<std::int32_t> CurveVertices;
  std::vector<std::int32_t> Patch;                            // per vertex, -1 unless surface
  std::vector<std::pair<std::int32_t, std::int32_t>> Patches; // (inner, outer)
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> PatchOfPair; // its inverse
  std::vector<double> X0;
  std::vector<double> N0; // unit start normal per triangle
  std::vector<double> V0; // start volume per label (+1)
  std::vector<bool> FreeVolume;
  double H = 1;
  // Reused work arrays of the step control (no per-call allocation of mesh-sized arrays).
  std::vector<double> Proposed;
  std::vector<std::uint8_t> Moved;
  // Vertices whose move the last step control rejected. They sit out the next step: its patch
  // solve pins them where they are (FairingSystem::Step's pins), so that their neighbours fair
  // around them instead of running ahead and leaving a crease at each held vertex.
  std::vector<std::uint8_t> Pinned;
  std::vector<std::int32_t> MovedList;
  std::vector<std::uint32_t> TriStamp, VertStamp;
  // Reused work arrays of the flow steps (fresh mesh-sized allocations cost page faults).
  std::vector<double> WorkOffset, WorkGradient, WorkGradientNorm, WorkCross, WorkTangent, WorkSheet;
  std::vector<std::int32_t> WorkBad, WorkChanged;
  std::uint32_t Stamp = 0;
  std::int64_t Rounds = 0, Checked = 0; // step-control statistics (MM_FLOW_TIMING)
  double ProposeSeconds = 0, ApplySeconds = 0;

  Flow(InterfaceComplex& c, const FlowParameters& p, FlowResult& r)
    : C(c)
    , P(p)
    , R(r)
  {
  }

  const double* X(std::int32_t v) const { return &C.Points[3 * static_cast<std::size_t>(v)]; }
  // Triangle (a, b, c) at the current positions: ab = b - a, ac = c - a, bc = c - b, n = ab x ac.
  void Edges(const std::int32_t* tri, double* ab, double* ac, double* bc, double* n) const
  {
    Sub(X(tri[1]), X(tri[0]), ab);
    Sub(X(tri[2]), X(tri[0]), ac);
    Sub(X(tri[2]), X(tri[1]), bc);
    Cross(ab, ac, n);
  }

  // The voxel band: world = A u + t (u lattice coordinates, A the lattice axes); each vertex
  // stays in the box |u - u0| <= BandHalfWidth (per lattice axis) around its start u0, unless
  // it may leave it (MayLeave, below).
  double A[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, Ainv[3][3] = {}, T[3] = { 0, 0, 0 };
  bool Band = false;
  void SetUpBand();
  void ToLattice(const double* x, double* u) const;
  // Bring proposal p of vertex v (at x now, inside its band) into the band. Dir[v] splits the
  // move: for a surface vertex its normal (the part to keep), for a curve vertex the curve's
  // tangent (the part to drop). The other part is shortened first, so that a vertex held by its
  // box keeps its place across the surface and gives up sliding along it.
  std::vector<double> Dir;
  void ClampToBand(std::size_t v, double* p) const;

  // Beyond the band, where the lattice is the voxel grid (Exact): a vertex with MayLeave set is
  // not held in its box; a triangle with a vertex out of its box is accepted only if no voxel
  // centre (lattice points + 1/2) lies in the convex hull of its start and current corners
  // (SweepsVoxelCentre). Then along the straight path from the start to the current positions
  // every triangle stays in that hull or (all corners in their boxes) in its slab between two
  // voxel centres, so no surface ever crosses a voxel centre: every centre keeps its material.
  // Moves back toward the start only shrink the hulls, so the end phase's repairs keep this.
  bool Exact = false;
  std::vector<std::uint8_t> MayLeave;
  std::vector<double> U0; // start positions in lattice coordinates
  // Whether Proposed[v] is out of v's band (kept by Apply and CorrectVolumes).
  std::vector<std::uint8_t> OutProposed;
  // Proposed = the current positions (after the end phase's repairs moved vertices directly).
  void SyncProposed();
  bool InBox(std::size_t v, const double* x) const;
  bool SweepsVoxelCentre(const double* const x[3], std::int32_t t) const;

  // Diagonal flips (FlipDiagonals, with the band): FacePartner[t] is the other triangle of t's
  // partition voxel face (same labels, the four corners a unit square of one lattice plane at
  // the start), -1 when there is none; Flipped[t] whether the face has the other diagonal now.
  std::vector<std::int32_t> FacePartner;
  std::vector<std::uint8_t> Flipped;
  std::vector<std::int32_t> StartTriangles; // the partition's, to flip back to exactly
  void FindFaces();
  // After a step: every face (in triangle order) whose pair gets a larger smallest angle from
  // the other diagonal, the new pair passing TriangleBad against the start (the voxel centres
  // included), takes it; VT is rebuilt when any did. The new triangles reuse the two slots,
  // the labels and start normals; a face flipping back gets its two start triangles, in their
  // slots, as they were. Returns the number of flips.
  std::int64_t FlipDiagonals();
  // One face of FlipDiagonals (t its first triangle): whether it took the other diagonal.
  bool FlipFace(std::size_t t);

  // mmFlowClassify.cxx: vertex classes and curve neighbours; start positions, normals, volumes,
  // the voxel size h.
  void Classify();
  void Start();

  // Propose position p for vertex v (Proposed holds the current position of every vertex not
  // proposed in this batch).
  void Propose(std::int32_t v, const double* p);
  // List v among the moved vertices (once), its proposal being in Proposed already.
  void MarkMoved(std::int32_t v);

  // Product of the squared lengths of a triangle's two longer edges: the smallest angle's sine
  // squared is |n|^2 / that (n the edge cross product), compared without roots or divisions.
  static double LongerEdgesProduct(const double* a, const double* b, const double* c);
  // Triangle t at positions `pts` is bad when it collapsed, flipped (> ~87 degrees) against its
  // start normal, or has its smallest angle below the guard and below its value at `ref` (the
  // start, X0) less the relative `slack`; a triangle at or above the guard at `ref` is bad as
  // soon as it is below the guard.
  bool TriangleBad(const std::vector<double>& pts, const std::vector<double>& ref, std::int32_t t,
    double slack = 1e-6) const;
  // The same with the triangle's corners at x.
  bool TriangleBadAt(const double* const x[3], const std::vector<double>& ref, std::int32_t t,
    double slack = 1e-6) const;
  double Sin2Guard = 0;

  // Step control: apply the batch of proposals (MovedList, positions in Proposed). Every move is
  // brought into its voxel band; a move that leaves a triangle bad (TriangleBad against the
  // start) is halved StepControlLimits::Halvings times, then rejected (RejectedMoves). Rounds 2+
  // re-check only the triangles around the vertices changed in the round before. Returns the
  // largest accepted move.
  double Apply();

  // The fairing graphs (built once): junction curves (rows: curve vertices, neighbours: their
  // two curve neighbours) and patch interiors (rows: surface vertices, neighbours: every vertex
  // sharing an edge with them; curve and fixed vertices are the patches' fixed boundary).
  FairingGraph CurveGraph, SurfaceGraph;
  // Their solvers: the connectivity analysed once (in BuildGraphs), the values refilled by
  // each step.
  FairingSystem CurveSystem, SurfaceSystem;
  void BuildGraphs();

  // The sheet a junction curve lies in. Where three patches meet on a curve, the two of one
  // material often continue each other smoothly (a T-junction: a wall meeting a smooth surface,
  // the cortex cut by the boundary of two areas). Sheet[v] is that material for curve vertex v
  // (its two patches' start normals, averaged over two rings, within 60 degrees of each other:
  // SheetCos), else NoSheet. Such a curve vertex is also a row of the surface graph (its
  // neighbours: the sheet's triangles), and each step takes its motion across the sheet from that
  // solve and the rest from the curve solve: the curve settles where the smooth sheet runs, not
  // where the voxel staircase put it.
  static constexpr std::int32_t NoSheet = INT32_MIN;
  static constexpr double SheetCos = 0.5;
  std::vector<std::int32_t> Sheet;
  std::vector<std::int32_t> SheetRows; // curve vertices with a sheet, ascending
  void ChooseSheets();
  bool InSheet(std::size_t v, std::size_t t) const
  {
    return Class[v] != Curve || C.Inner[t] == Sheet[v] || C.Outer[t] == Sheet[v];
  }
  // Unit normal of v's sheet triangles at the current positions (zero if degenerate).
  void SheetNormal(std::size_t v, double* n) const;

  // Where the wall meets the sheet. At a sheet row v the third patch (the wall) ends on the
  // curve, its fixed boundary in the patch solve: nothing there says where, across the wall,
  // the wall runs, and the curve kept the voxel staircase's offset (on the phantoms 0.2-0.3
  // voxel RMS off the true junction, mostly across the wall). A few rings in, a flat wall is
  // smooth and close to the truth. So each step moves v within the sheet, across the curve,
  // WallWeight of the way onto the plane of its wall-fit triangles (the wall's triangles with
  // every corner WallNear..WallFar edges from the nearest curve or fixed vertex, within
  // WallReach edges of v; their area-weighted normal and centroid at the solved positions), at
  // most WallStep voxels per step. And every sheet row's in-sheet position comes from the curve
  // solve (and the wall), not from the patch solve its neighbours were solved with: the surface
  // vertices of its sheet triangles follow by WallDrag of the mean of that difference over
  // their sheet rows, so that the triangles beside the curve keep their shape instead of
  // thinning under the quality guard (junction lo 1.99 -> 1.94 degrees against following the
  // wall moves alone, Brodmann's end-phase repairs 16 -> 5 vertices). Only where that extrapolation
  // is sound: at least WallMinTriangles fit triangles, their normals coherent (|sum of area
  // normals| >= WallCoherence times their area: a flat wall; on a curved one a plane misplaces
  // the curve, Brodmann's in-patch dihedral angle rose 9.80 -> 10.15 degrees without the
  // test), and the wall at more than 30 degrees to the sheet (its normal within 60 degrees of
  // the move's direction).
  static constexpr int WallNear = 2, WallFar = 4, WallReach = 6, WallMinTriangles = 6;
  static constexpr double WallWeight = 0.5, WallDrag = 0.5, WallStep = 0.25, WallCoherence = 0.995;
  // The wall-fit triangles (ascending ids), and per sheet row (SheetRows order) its fit
  // triangles as indices into them (CSR; empty: no wall to follow).
  std::vector<std::int32_t> WallFitTriangles;
  std::vector<std::int64_t> WallOffsets;
  std::vector<std::int32_t> WallTriangles;
  // The surface vertices of the sheet rows' sheet triangles (ascending), each with its sheet
  // rows (indices into SheetRows, ascending; CSR).
  std::vector<std::int32_t> DragVertices;
  std::vector<std::int64_t> DragOffsets;
  std::vector<std::int32_t> DragRows;
  // Work: the rows' wall moves; per fit triangle its area normal, area x centroid and area; the
  // sheet rows where the patch solve put them, and their sheet normals (SheetNormal, this step).
  std::vector<double> WorkWall, WorkWallFit, WorkSheetSolved, WorkSheetNormal;
  void FindWalls();
  void MeetWalls(std::vector<double>& x);

  // Cotangent weights (clamped to [0, 5], half per triangle) and vertex areas (a third of
  // each incident triangle's) of the patch interiors at the current positions.
  std::vector<double> TriangleCot;
  void UpdateSurfaceWeights();
  // The curve solve's tau per TimeStep: 4 (h / e)^4, e the mean curve edge at the start.
  double CurveTimeScale = 1.0;

  // Dir (see ClampToBand) at the current positions: surface vertices' area-weighted normals,
  // curve vertices' tangents (from one curve neighbour to the other).
  void UpdateDirections();

  // One iteration: an implicit fairing step of the junction curves, then one of the patch
  // interiors (seeing the new curves), the volume correction at the new positions, then one
  // step control (voxel band, fold-over and quality guard) for all of it.
  std::vector<double> Work;
  std::int64_t SolverIterations = 0;
  // Each solve stops at 3 % of its starting residual: tighter solves change the benchmark's
  // normal errors by under 0.1 degree and cost 1.6 (1e-2) to 3 (1e-3) times the iterations.
  static constexpr double SolverTolerance = 3e-2;
  double Step();

  // Per-material volume correction by normal offsets of the patch interiors: fills `offset`
  // (3 per vertex, surface vertices only) so that every kept material regains its start
  // volume to first order. Returns false when all volumes are already within 1e-10.
  // `crosses` (stride doubles apart) holds each triangle's (b - a) x (c - a) at the current
  // positions when the caller has them; else (nullptr) they are computed here.
  bool ComputeCorrection(
    std::vector<double>& offset, const double* crosses = nullptr, std::size_t stride = 3);

  // Correct until every kept volume is within 1e-10 (relative) or `passes` passes: vertices the
  // step control holds back leave part of the error to the next pass.
  void CorrectVolumes(int passes);

  // The end phase's repairs pull a few vertices back: restore the volumes near them only, so
  // that the next intersection search sees only that neighbourhood moved. Per patch (pair of
  // labels) the change of its triangles' signed volume since `reference` (where the volumes
  // were corrected) is undone by normal offsets of its surface vertices within `rings` rings
  // of the changed vertices (not those themselves), through the step control; the patch sums
  // of a material add up to its volume, so restoring each patch restores every material.
  // Passes repeat (moves the step control halves leave a remainder) until each patch is
  // within 1e-13 h^3, at most LocalPasses. Returns false (positions as the step control left
  // them) when some kept volume is then off by more than 1e-10 (relative): the caller widens
  // the rings (LocalRings, then WideRings) and at last corrects globally.
  static constexpr int LocalRings = 3, WideRings = 12, LocalPasses = 12;
  bool RestoreVolumesLocally(const std::vector<double>& reference, int rings);
  std::vector<double> VolumeReference;

  // Last resort for the volume guarantee: when a kept material is still off by more than
  // `tolerance` (its patches have too few movable vertices), blend the vertices of the
  // offending materials back toward their start, X0 + a (X - X0), with the largest a that
  // keeps every kept material within the tolerance (bisection). At a = 0 those materials are
  // exact; a neighbour pushed out of tolerance joins the set, so this ends, at worst with
  // every vertex at its start. Returns true when positions changed.
  bool EnforceVolumeTolerance(double tolerance);

  // The end phase's quality check: the repairs move vertices without the step control.
  // Vertices of triangles that are bad against their start (the step control's own test) are
  // pulled halfway back to their start, after StepControlLimits::HalfwayRounds rounds all the
  // way, until no triangle is bad. Returns true when any moved.
  bool EnforceQuality();

  // Pull vertices of intersecting triangles back toward their start until none intersect.
  void RepairIntersections();

  // The positions at which the last intersection search (quality check) found nothing: the
  // next one looks only at the triangles moved since (empty: everything).
  std::vector<double> IntersectionVerified, QualityVerified;
  // Per triangle: has a corner moved since `ref` (all, when `ref` is empty)?
  std::vector<std::uint8_t> TrianglesMovedSince(const std::vector<double>& ref) const;
};
} // namespace flow
} // namespace mm

#endif
