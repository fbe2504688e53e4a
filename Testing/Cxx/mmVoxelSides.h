// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVoxelSides.h
 * @brief Test-side check: is every voxel centre inside its own material's mesh and outside
 * every other's? Exact for every centre of the image, fast enough for the atlases.
 *
 * Each material's closed, outward-oriented mesh is cut by the lines through the voxel centres
 * along +x (one per row (j, k)). A row's crossings (x, sign of the triangle's normal x) give the
 * winding number of every centre on it: the signs of the crossings beyond it. A line through an
 * edge or a vertex is decided by a symbolic perturbation of the line, (y + e, z + e^2), with each
 * edge's test computed once in a canonical vertex order, so the two triangles beside an edge
 * never both (or neither) count it. A centre on a triangle counts as wrong. No project code.
 */
#ifndef mmVoxelSides_h
#define mmVoxelSides_h

#include "mmTestHelpers.h" // Mesh

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace mmcheck
{

struct VoxelSides
{
  long long Tested = 0; ///< (voxel centre, material mesh) pairs.
  long long Wrong = 0;  ///< Centres outside their own mesh, inside another, or on a triangle.
  long long FirstWrongVoxel = -1;
};

/**
 * `labels`: one per voxel, x fastest, `dims` voxels; voxel (i, j, k)'s centre is at
 * origin + (i, j, k) * spacing (an axis-aligned image). meshes[m] is the closed mesh of label
 * labelOfMesh[m]; voxels of labels without a mesh (the background) must be outside all.
 */
inline VoxelSides CheckVoxelCentreSides(const std::vector<mmtest::Mesh>& meshes,
  const std::vector<long long>& labelOfMesh, const std::vector<long long>& labels,
  const int dims[3], const double origin[3], const double spacing[3])
{
  VoxelSides out;
  const long long nx = dims[0], ny = dims[1], nz = dims[2];
  std::vector<std::vector<std::pair<double, int>>> rows(static_cast<std::size_t>(ny * nz));
  for (std::size_t m = 0; m < meshes.size(); ++m)
  {
    for (auto& r : rows)
      r.clear();
    const mmtest::Mesh& mesh = meshes[m];
    const double* P = mesh.Points.data();
    // Edge function of the directed edge u -> v at (py, pz), perturbed: its sign, or 0 when the
    // edge is a point. Computed for the lower vertex id first, negated otherwise.
    auto edgeSign = [&](std::int64_t u, std::int64_t v, double py, double pz, double& value)
    {
      const bool flip = u > v;
      if (flip)
        std::swap(u, v);
      const double uy = P[3 * u + 1], uz = P[3 * u + 2], vy = P[3 * v + 1], vz = P[3 * v + 2];
      double e = (vy - uy) * (pz - uz) - (vz - uz) * (py - uy);
      int s = e > 0 ? 1 : (e < 0 ? -1 : 0);
      if (s == 0)
        s = -(vz - uz) > 0 ? 1 : (-(vz - uz) < 0 ? -1 : 0);
      if (s == 0)
        s = (vy - uy) > 0 ? 1 : ((vy - uy) < 0 ? -1 : 0);
      value = flip ? -e : e;
      return flip ? -s : s;
    };
    for (std::size_t t = 0; t < mesh.NumberOfTriangles(); ++t)
    {
      const std::int64_t a = mesh.Triangles[3 * t], b = mesh.Triangles[3 * t + 1],
                         c = mesh.Triangles[3 * t + 2];
      const double area = (P[3 * b + 1] - P[3 * a + 1]) * (P[3 * c + 2] - P[3 * a + 2]) -
        (P[3 * b + 2] - P[3 * a + 2]) * (P[3 * c + 1] - P[3 * a + 1]);
      if (area == 0)
        continue; // parallel to the lines: the perturbed lines miss it
      const int want = area > 0 ? 1 : -1;
      double lo[2], hi[2];
      for (int d = 0; d < 2; ++d)
      {
        lo[d] = std::min(P[3 * a + 1 + d], std::min(P[3 * b + 1 + d], P[3 * c + 1 + d]));
        hi[d] = std::max(P[3 * a + 1 + d], std::max(P[3 * b + 1 + d], P[3 * c + 1 + d]));
      }
      const long long j0 = std::max(0LL, static_cast<long long>(std::floor((lo[0] - origin[1]) / spacing[1])));
      const long long j1 = std::min(ny - 1, static_cast<long long>(std::ceil((hi[0] - origin[1]) / spacing[1])));
      const long long k0 = std::max(0LL, static_cast<long long>(std::floor((lo[1] - origin[2]) / spacing[2])));
      const long long k1 = std::min(nz - 1, static_cast<long long>(std::ceil((hi[1] - origin[2]) / spacing[2])));
      for (long long k = k0; k <= k1; ++k)
        for (long long j = j0; j <= j1; ++j)
        {
          const double py = origin[1] + j * spacing[1], pz = origin[2] + k * spacing[2];
          double eab, ebc, eca;
          if (edgeSign(a, b, py, pz, eab) != want || edgeSign(b, c, py, pz, ebc) != want ||
            edgeSign(c, a, py, pz, eca) != want)
            continue;
          const double x = (ebc * P[3 * a] + eca * P[3 * b] + eab * P[3 * c]) / (ebc + eca + eab);
          rows[static_cast<std::size_t>(k * ny + j)].emplace_back(x, want);
        }
    }
    for (long long k = 0; k < nz; ++k)
      for (long long j = 0; j < ny; ++j)
      {
        auto& r = rows[static_cast<std::size_t>(k * ny + j)];
        std::sort(r.begin(), r.end());
        int total = 0;
        for (const auto& h : r)
          total += h.second;
        // Winding of a centre at x: the signs of the crossings beyond it.
        std::size_t q = 0;
        int before = 0;
        for (long long i = 0; i < nx; ++i)
        {
          const double x = origin[0] + i * spacing[0];
          bool onSurface = false;
          while (q < r.size() && r[q].first <= x)
          {
            onSurface = onSurface || r[q].first == x;
            before += r[q].second;
            ++q;
          }
          const long long voxel = (k * ny + j) * nx + i;
          const int w = total - before;
          const int expected = labels[static_cast<std::size_t>(voxel)] == labelOfMesh[m] ? 1 : 0;
          ++out.Tested;
          if (onSurface || w != expected)
          {
            if (out.Wrong++ == 0)
              out.FirstWrongVoxel = voxel;
          }
        }
      }
  }
  return out;
}

/**
 * The same for any image geometry: `centre(i, j, k, xyz)` gives voxel (i, j, k)'s centre in the
 * meshes' space (origin, spacing, a rotated or mirrored direction matrix, cell or point data).
 * The meshes are mapped into index space by the inverse of that affine map, where the centres
 * are the integers; a mirroring map turns outward meshes inward, so the windings are negated.
 * Returns Wrong = -1 when the map is singular.
 */
template <typename CentreFunction>
VoxelSides CheckVoxelCentreSidesMapped(const std::vector<mmtest::Mesh>& meshes,
  const std::vector<long long>& labelOfMesh, const std::vector<long long>& labels,
  const int dims[3], CentreFunction centre)
{
  double o[3], e[3][3];
  centre(0, 0, 0, o);
  for (int a = 0; a < 3; ++a)
  {
    double p[3];
    centre(a == 0, a == 1, a == 2, p);
    for (int r = 0; r < 3; ++r)
      e[r][a] = p[r] - o[r]; // column a: the step of index a
  }
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  VoxelSides bad;
  bad.Wrong = -1;
  if (!(std::fabs(det) > 0) || !std::isfinite(det))
    return bad;
  double inv[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
    {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[r][c] = (e[r1][c1] * e[r2][c2] - e[r1][c2] * e[r2][c1]) / det;
    }
  std::vector<mmtest::Mesh> mapped(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m)
  {
    mapped[m].Triangles = meshes[m].Triangles;
    if (det < 0) // mirrored: reverse every triangle so the meshes face outward in index space
      for (std::size_t t = 0; t < mapped[m].NumberOfTriangles(); ++t)
        std::swap(mapped[m].Triangles[3 * t + 1], mapped[m].Triangles[3 * t + 2]);
    mapped[m].Points.resize(meshes[m].Points.size());
    for (std::size_t v = 0; v < meshes[m].NumberOfPoints(); ++v)
    {
      const double d[3] = { meshes[m].Points[3 * v] - o[0], meshes[m].Points[3 * v + 1] - o[1],
        meshes[m].Points[3 * v + 2] - o[2] };
      for (int r = 0; r < 3; ++r)
        mapped[m].Points[3 * v + r] = inv[r][0] * d[0] + inv[r][1] * d[1] + inv[r][2] * d[2];
    }
  }
  const double zero[3] = { 0, 0, 0 }, one[3] = { 1, 1, 1 };
  return CheckVoxelCentreSides(mapped, labelOfMesh, labels, dims, zero, one);
}

} // namespace mmcheck

#endif
