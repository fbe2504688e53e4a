// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmMeshChecks.h
 * @brief Geometric checks on triangle soups: self-intersections and triangle quality.
 *
 * Used by the flow's step control (no self-intersection) and by the quality report. Two
 * triangles intersect when an edge of one crosses the other away from shared vertices; pairs
 * sharing an edge are left to the fold-over test of the flow (normals never flip).
 */
#ifndef mmMeshChecks_h
#define mmMeshChecks_h

#include <cstdint> // For int32_t
#include <utility> // For std::pair
#include <vector>  // For std::vector

namespace mm
{

/**
 * All pairs (s < t) of intersecting triangles. `edgeLength` is about the edge length: it sets
 * the tolerance below which a contact counts as touching, not crossing (an orientation volume
 * of 1e-9 edgeLength^3), and the hashing grid (cubic cells of 2 edgeLength, faster than 1 on
 * voxel meshes: fewer cells per triangle). Triangles are indices into `points` (3 doubles
 * each). With `onlyTriangles`, only pairs with at least one flagged triangle are tested.
 */
std::vector<std::pair<std::int32_t, std::int32_t>> FindIntersectingTriangles(
  const std::vector<double>& points, const std::vector<std::int32_t>& triangles, double edgeLength,
  const std::vector<std::uint8_t>* onlyTriangles = nullptr);

/**
 * The pair test of FindIntersectingTriangles alone (no grid): do triangles t and u (3 ids
 * each into `points`) cross, with the same tolerance for `edgeLength`? Edge neighbours never
 * count. For testing the search against every pair.
 */
bool TrianglesCross(const std::vector<double>& points, const std::int32_t* t, const std::int32_t* u,
  double edgeLength);

/// Smallest angle of a triangle, in degrees.
double MinimumAngle(const double a[3], const double b[3], const double c[3]);
/// Radius ratio 2 r / R of a triangle (1 for equilateral, 0 when degenerate).
double RadiusRatio(const double a[3], const double b[3], const double c[3]);

/// Distribution of triangle quality over a triangle set.
struct QualitySummary
{
  std::int64_t Triangles = 0;
  double MinimumAngle = 0;       ///< Smallest angle of all triangles, degrees.
  double MedianMinimumAngle = 0; ///< Median of the per-triangle smallest angle.
  double ShareBelow25 = 0;       ///< Fraction of triangles with an angle below 25 degrees.
  double MinimumRadiusRatio = 0;
  double MeanRadiusRatio = 0;
  std::vector<std::int64_t> AngleHistogram; ///< 12 bins of 5 degrees over [0, 60].
};
/// Quality of all triangles (or those with select[t] != 0 when select is given).
QualitySummary SummarizeQuality(const std::vector<double>& points,
  const std::vector<std::int32_t>& triangles, const std::vector<std::uint8_t>* select = nullptr);

/**
 * Quality of every label's triangles in one pass: result[l + 1] summarises the triangles with
 * label l on either side (index 0: the exterior pseudo-label -1); `overall` all triangles.
 */
std::vector<QualitySummary> SummarizeQualityByLabel(const std::vector<double>& points,
  const std::vector<std::int32_t>& triangles, const std::vector<std::int32_t>& inner,
  const std::vector<std::int32_t>& outer, int numberOfLabels, QualitySummary& overall);

/// Topology of one triangle mesh (trusting only its connectivity).
struct MeshTopology
{
  std::int64_t Vertices = 0; ///< Vertices used by triangles.
  std::int64_t Edges = 0;
  std::int64_t BoundaryEdges = 0;       ///< Edges with one triangle.
  std::int64_t NonManifoldEdges = 0;    ///< Edges with more than two triangles.
  std::int64_t NonManifoldVertices = 0; ///< Vertices whose triangle link is not one cycle/path.
  std::int64_t MisorientedEdges = 0;    ///< Edges used twice in the same direction.
  std::int64_t Components = 0;          ///< Edge-connected components of triangles.
  std::int64_t EulerCharacteristic = 0;
  /// Sum over components of (2 - chi) / 2 (valid for closed orientable components).
  std::int64_t Genus = 0;
  bool Closed() const { return BoundaryEdges == 0 && NonManifoldEdges == 0; }
};
/// Topology of the mesh of `numberOfPoints` points and `triangles` (3 ids each).
MeshTopology AnalyzeTopology(
  std::size_t numberOfPoints, const std::vector<std::int64_t>& triangles);

} // namespace mm

#endif
