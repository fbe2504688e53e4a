// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmIntersections.h
 * @brief Test-side self-intersection check, independent of the project's (mmMeshChecks.h).
 *
 * All triangles of all meshes are merged by bit-identical coordinates (a triangle shared by two
 * materials counts once), hashed into a uniform grid of cubic cells, and every pair in a cell
 * that shares fewer than two vertices is tested: an edge of one triangle that does not touch a
 * shared vertex crossing the other triangle strictly inside both (Moller-Trumbore; coplanar
 * configurations, which rounding makes common in flat voxel patches, by an exact-in-the-plane
 * overlap test instead of the ill-conditioned 3D one). Pairs
 * sharing an edge are left to the fold-over test (normals never flip). Any cell size gives the
 * same answer; about the edge length is fastest. Header-only; used by TestFlow and
 * TestChainFuzz. Nothing here includes a project header.
 */
#ifndef mmIntersections_h
#define mmIntersections_h

#include "mmMeshChecker.h" // For PointKey
#include "mmTestHelpers.h" // For Mesh

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace mmcheck
{

/// Coplanar case: segment (p, q) and triangle (a, b, c) in one plane of normal n; true when the
/// segment enters the triangle's interior (an endpoint strictly inside, or an edge crossed
/// properly), with tolerances relative to `length2` (a squared length of the configuration).
inline bool CoplanarSegmentHits(const double* p, const double* q, const double* a, const double* b,
  const double* c, const double n[3], double length2)
{
  int drop = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(n[k]) > std::fabs(n[drop]))
      drop = k;
  const int x = drop == 0 ? 1 : 0, y = drop == 2 ? 1 : 2;
  auto orient = [&](const double* u, const double* v, const double* w)
  { return (v[x] - u[x]) * (w[y] - u[y]) - (v[y] - u[y]) * (w[x] - u[x]); };
  const double eps = 1e-9 * length2;
  const double s = orient(a, b, c) > 0 ? 1.0 : -1.0;
  auto inside = [&](const double* w)
  { return s * orient(a, b, w) > eps && s * orient(b, c, w) > eps && s * orient(c, a, w) > eps; };
  if (inside(p) || inside(q))
    return true;
  const double* tri[3] = { a, b, c };
  for (int e = 0; e < 3; ++e)
  {
    const double* u = tri[e];
    const double* w = tri[(e + 1) % 3];
    const double o1 = orient(p, q, u), o2 = orient(p, q, w), o3 = orient(u, w, p),
                 o4 = orient(u, w, q);
    if (((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) &&
      ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps)))
      return true;
  }
  return false;
}

/// Segment (p, q) crossing triangle (a, b, c) strictly inside both (Moller-Trumbore); a segment
/// parallel to the triangle's plane (relative to the lengths) crosses only when it lies in the
/// plane and enters the triangle (CoplanarSegmentHits).
inline bool SegmentHits(
  const double* p, const double* q, const double* a, const double* b, const double* c)
{
  double d[3], e1[3], e2[3], h[3], s[3], qq[3];
  for (int i = 0; i < 3; ++i)
  {
    d[i] = q[i] - p[i];
    e1[i] = b[i] - a[i];
    e2[i] = c[i] - a[i];
  }
  h[0] = d[1] * e2[2] - d[2] * e2[1];
  h[1] = d[2] * e2[0] - d[0] * e2[2];
  h[2] = d[0] * e2[1] - d[1] * e2[0];
  const double det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
  auto norm = [](const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
  const double ld = norm(d), l1 = norm(e1), l2 = norm(e2);
  if (std::fabs(det) <= 1e-12 * ld * l1 * l2)
  {
    const double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0] };
    const double nn = norm(n);
    const double L = std::max(ld, std::max(l1, l2));
    if (!(nn > 0))
      return false; // degenerate triangle: the topology checks report it
    double dp = 0, dq = 0;
    for (int i = 0; i < 3; ++i)
    {
      dp += (p[i] - a[i]) * n[i] / nn;
      dq += (q[i] - a[i]) * n[i] / nn;
    }
    if (std::fabs(dp) > 1e-9 * L || std::fabs(dq) > 1e-9 * L)
      return false; // parallel, off the plane
    return CoplanarSegmentHits(p, q, a, b, c, n, L * L);
  }
  const double inv = 1.0 / det;
  for (int i = 0; i < 3; ++i)
    s[i] = p[i] - a[i];
  const double u = inv * (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]);
  if (u <= 1e-12 || u >= 1 - 1e-12)
    return false;
  qq[0] = s[1] * e1[2] - s[2] * e1[1];
  qq[1] = s[2] * e1[0] - s[0] * e1[2];
  qq[2] = s[0] * e1[1] - s[1] * e1[0];
  const double v = inv * (d[0] * qq[0] + d[1] * qq[1] + d[2] * qq[2]);
  if (v <= 1e-12 || u + v >= 1 - 1e-12)
    return false;
  const double t = inv * (e2[0] * qq[0] + e2[1] * qq[1] + e2[2] * qq[2]);
  return t > 1e-12 && t < 1 - 1e-12;
}

/// Intersecting pairs among all triangles of all meshes (vertices merged by coordinates).
inline long long CountIntersections(const std::vector<mmtest::Mesh>& meshes, double cell)
{
  std::map<PointKey, int> ids;
  std::vector<std::array<double, 3>> pts;
  std::set<std::array<int, 3>> seenTriangles;
  std::vector<std::array<int, 3>> tris;
  for (const mmtest::Mesh& m : meshes)
    for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
    {
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k)
      {
        const double* x = &m.Points[3 * m.Triangles[3 * t + k]];
        auto it = ids.emplace(MakePointKey(x), static_cast<int>(pts.size()));
        if (it.second)
          pts.push_back({ x[0], x[1], x[2] });
        tri[k] = it.first->second;
      }
      std::array<int, 3> key = tri;
      std::sort(key.begin(), key.end());
      if (seenTriangles.insert(key).second)
        tris.push_back(tri);
    }
  // (cell, triangle) pairs sorted by cell: one run per occupied cell.
  std::vector<std::pair<std::array<long long, 3>, int>> entries;
  std::vector<std::array<double, 6>> boxes(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
  {
    double* lo = boxes[t].data();
    double* hi = lo + 3;
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = 1e300;
      hi[a] = -1e300;
    }
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], pts[tris[t][k]][a]);
        hi[a] = std::max(hi[a], pts[tris[t][k]][a]);
      }
    long long c0[3], c1[3];
    for (int a = 0; a < 3; ++a)
    {
      c0[a] = static_cast<long long>(std::floor(lo[a] / cell));
      c1[a] = static_cast<long long>(std::floor(hi[a] / cell));
    }
    for (long long x = c0[0]; x <= c1[0]; ++x)
      for (long long y = c0[1]; y <= c1[1]; ++y)
        for (long long z = c0[2]; z <= c1[2]; ++z)
          entries.push_back({ { x, y, z }, static_cast<int>(t) });
  }
  std::sort(entries.begin(), entries.end());
  std::set<std::pair<int, int>> found;
  for (std::size_t s = 0; s < entries.size();)
  {
    std::size_t e = s + 1;
    while (e < entries.size() && entries[e].first == entries[s].first)
      ++e;
    for (std::size_t i = s; i < e; ++i)
      for (std::size_t j = i + 1; j < e; ++j)
      {
        const auto& bi = boxes[entries[i].second];
        const auto& bj = boxes[entries[j].second];
        if (bi[0] > bj[3] || bj[0] > bi[3] || bi[1] > bj[4] || bj[1] > bi[4] || bi[2] > bj[5] ||
          bj[2] > bi[5])
          continue; // disjoint boxes: no crossing possible
        const auto& A = tris[entries[i].second];
        const auto& B = tris[entries[j].second];
        int shared = 0;
        for (int a : A)
          for (int b : B)
            shared += a == b;
        if (shared >= 2)
          continue;
        bool hit = false;
        for (int k = 0; k < 3 && !hit; ++k)
        {
          const int p = A[k], q = A[(k + 1) % 3];
          const bool touches =
            std::count(B.begin(), B.end(), p) || std::count(B.begin(), B.end(), q);
          if (!touches)
            hit = SegmentHits(
              pts[p].data(), pts[q].data(), pts[B[0]].data(), pts[B[1]].data(), pts[B[2]].data());
          const int r = B[k], w = B[(k + 1) % 3];
          const bool touches2 =
            std::count(A.begin(), A.end(), r) || std::count(A.begin(), A.end(), w);
          if (!hit && !touches2)
            hit = SegmentHits(
              pts[r].data(), pts[w].data(), pts[A[0]].data(), pts[A[1]].data(), pts[A[2]].data());
        }
        if (hit)
          found.insert({ std::min(entries[i].second, entries[j].second),
            std::max(entries[i].second, entries[j].second) });
      }
    s = e;
  }
  return static_cast<long long>(found.size());
}

} // namespace mmcheck

#endif
