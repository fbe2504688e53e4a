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

} // namespace mmcheck

#endif
