// SPDX-License-Identifier: BSD-3-Clause
#include "mmMeshChecks.h"

#include "mmParallel.h"

#include <algorithm>
#include <cmath>

namespace mm
{
namespace
{
inline double Orient(const double* a, const double* b, const double* c, const double* d)
{
  const double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
  const double bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
  const double cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

// Does segment pq cross the interior of triangle abc? Proper crossings only: an orientation
// within `eps` (a volume, 1e-9 edge^3) of zero counts as touching, not crossing, so that
// the many touching configurations of a voxel complex under rounding (rotated grids) are not
// taken for intersections.
bool SegmentCrossesTriangle(const double* p, const double* q, const double* a, const double* b,
  const double* c, double eps)
{
  const double o1 = Orient(a, b, c, p), o2 = Orient(a, b, c, q);
  if (!((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)))
    return false;
  const double s1 = Orient(p, q, a, b), s2 = Orient(p, q, b, c), s3 = Orient(p, q, c, a);
  return (s1 > eps && s2 > eps && s3 > eps) || (s1 < -eps && s2 < -eps && s3 < -eps);
}

// Separating planes: SegmentCrossesTriangle needs an edge's ends on opposite sides of the
// other triangle's plane, beyond eps. When every vertex of u lies within eps / 2 of one closed
// side of t's plane (n_t . (x - a_t), n_t = (b_t - a_t) x (c_t - a_t) unnormalised: the scale of
// Orient), no edge of u can cross t; likewise with t and u swapped. Half the tolerance covers
// the rounding difference between the two formulas, so this only rejects pairs the full test
// would reject, at the cost of 2 cross and 6 dot products instead of up to 30 orientations.
bool SeparatedByPlanes(const std::vector<double>& P, const std::int32_t* t, const std::int32_t* u,
  double eps)
{
  auto oneSide = [&](const std::int32_t* plane, const std::int32_t* tri) {
    const double* a = &P[3 * static_cast<std::size_t>(plane[0])];
    const double* b = &P[3 * static_cast<std::size_t>(plane[1])];
    const double* c = &P[3 * static_cast<std::size_t>(plane[2])];
    const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0] };
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 3; ++k)
    {
      const double* x = &P[3 * static_cast<std::size_t>(tri[k])];
      const double s = n[0] * (x[0] - a[0]) + n[1] * (x[1] - a[1]) + n[2] * (x[2] - a[2]);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    return lo >= -0.5 * eps || hi <= 0.5 * eps;
  };
  return oneSide(t, u) && oneSide(u, t);
}

bool TrianglesIntersect(
  const std::vector<double>& P, const std::int32_t* t, const std::int32_t* u, double eps)
{
  int shared = 0, ti = -1, ui = -1;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (t[a] == u[b])
      {
        ++shared;
        ti = a;
        ui = b;
      }
  if (shared >= 2)
    return false;
  auto X = [&](std::int32_t v) { return &P[3 * static_cast<std::size_t>(v)]; };
  if (shared == 1)
  {
    // Only the edges opposite the shared vertex can cross the other triangle.
    return SegmentCrossesTriangle(
             X(t[(ti + 1) % 3]), X(t[(ti + 2) % 3]), X(u[0]), X(u[1]), X(u[2]), eps) ||
      SegmentCrossesTriangle(X(u[(ui + 1) % 3]), X(u[(ui + 2) % 3]), X(t[0]), X(t[1]), X(t[2]), eps);
  }
  for (int e = 0; e < 3; ++e)
  {
    if (SegmentCrossesTriangle(X(t[e]), X(t[(e + 1) % 3]), X(u[0]), X(u[1]), X(u[2]), eps) ||
      SegmentCrossesTriangle(X(u[e]), X(u[(e + 1) % 3]), X(t[0]), X(t[1]), X(t[2]), eps))
      return true;
  }
  return false;
}
} // namespace

std::vector<std::pair<std::int32_t, std::int32_t>> FindIntersectingTriangles(
  const std::vector<double>& points, const std::vector<std::int32_t>& triangles, double edgeLength,
  const std::vector<std::uint8_t>* only)
{
  std::vector<std::pair<std::int32_t, std::int32_t>> result;
  const std::size_t nt = triangles.size() / 3;
  if (nt < 2 || !(edgeLength > 0) || !std::isfinite(edgeLength))
    return result;
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (std::size_t v = 0; v < points.size() / 3; ++v)
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], points[3 * v + a]);
      hi[a] = std::max(hi[a], points[3 * v + a]);
    }
  // Cells of 2 edge lengths, but at most 2^20 per axis (the cell ids below hold 21 bits per
  // axis, and cell coordinates must fit an int) and at most about 16 cells per triangle in all
  // (long thin triangles on very anisotropic grids would otherwise cover billions).
  double cellSize = 2 * edgeLength;
  for (int a = 0; a < 3; ++a)
    cellSize = std::max(cellSize, (hi[a] - lo[a]) / 1048576.0);
  const double eps = 1e-9 * edgeLength * edgeLength * edgeLength;
  // Boxes in float, clamped to the float range (monotone, so overlaps are kept); the cells
  // below are computed from these same floats.
  auto toFloat = [](double x) {
    return static_cast<float>(std::max(-3.0e38, std::min(3.0e38, x)));
  };
  std::vector<float> box(6 * nt);
  ParallelFor(static_cast<std::int64_t>(nt), 65536, [&](int, std::int64_t t0, std::int64_t t1) {
    for (std::size_t t = static_cast<std::size_t>(t0); t < static_cast<std::size_t>(t1); ++t)
      for (int a = 0; a < 3; ++a)
      {
        double bl = 1e300, bh = -1e300;
        for (int k = 0; k < 3; ++k)
        {
          const double x = points[3 * static_cast<std::size_t>(triangles[3 * t + k]) + a];
          bl = std::min(bl, x);
          bh = std::max(bh, x);
        }
        box[6 * t + a] = toFloat(bl);
        box[6 * t + 3 + a] = toFloat(bh);
      }
  });
  // Cell ranges, computed from the boxes when needed (not stored: memory is page faults).
  double inv = 1.0 / cellSize;
  auto cellRange = [&](std::size_t t, std::int32_t r[6]) {
    const float* bx = &box[6 * t];
    for (int a = 0; a < 3; ++a)
    {
      r[a] = static_cast<int>((bx[a] - lo[a]) * inv);
      r[3 + a] = static_cast<int>((bx[3 + a] - lo[a]) * inv);
    }
  };
  for (int round = 0; round < 64; ++round, cellSize *= 2, inv = 1.0 / cellSize)
  {
    long double covered = 0;
    for (std::size_t t = 0; t < nt; ++t)
    {
      std::int32_t r[6];
      cellRange(t, r);
      covered += static_cast<long double>(r[3] - r[0] + 1) * (r[4] - r[1] + 1) * (r[5] - r[2] + 1);
    }
    if (covered <= 16.0L * nt + 1024)
      break;
  }
  auto forCells = [&](std::size_t t, auto&& f) {
    std::int32_t r[6];
    cellRange(t, r);
    for (int z = r[2]; z <= r[5]; ++z)
      for (int y = r[1]; y <= r[4]; ++y)
        for (int x = r[0]; x <= r[3]; ++x)
          f((static_cast<std::uint64_t>(z) * 2097143u + static_cast<std::uint64_t>(y)) * 2097143u +
            static_cast<std::uint64_t>(x));
  };
  // Restricting to pairs with a selected triangle: only cells those triangles cover.
  std::vector<std::uint64_t> wanted;
  if (only)
  {
    for (std::size_t t = 0; t < nt; ++t)
      if ((*only)[t])
        forCells(t, [&](std::uint64_t c) { wanted.push_back(c); });
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    if (wanted.empty())
      return result;
  }
  auto keep = [&](std::uint64_t c) {
    return !only || std::binary_search(wanted.begin(), wanted.end(), c);
  };
  // Hash grid as compressed rows (counting sort by hash bucket).
  std::size_t total = 0;
  for (std::size_t t = 0; t < nt; ++t)
    forCells(t, [&](std::uint64_t c) { total += keep(c); });
  int bits = 4;
  while ((std::size_t(1) << bits) < total)
    ++bits;
  const std::size_t M = std::size_t(1) << bits;
  auto bucket = [&](std::uint64_t c) {
    return static_cast<std::size_t>((c * 0x9E3779B97F4A7C15ull) >> (64 - bits));
  };
  std::vector<std::uint32_t> start(M + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
    forCells(t, [&](std::uint64_t c) {
      if (keep(c))
        ++start[bucket(c) + 1];
    });
  for (std::size_t b = 0; b < M; ++b)
    start[b + 1] += start[b];
  std::vector<std::uint64_t> cellOfEntry(total);
  std::vector<std::int32_t> triOfEntry(total);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      forCells(t, [&](std::uint64_t c) {
        if (keep(c))
        {
          const std::uint32_t e = fill[bucket(c)]++;
          cellOfEntry[e] = c;
          triOfEntry[e] = static_cast<std::int32_t>(t);
        }
      });
  }
  // Per bucket: the entries' triangles, boxes and low cell corners gathered into a small local
  // array, grouped by cell, then every pair of a cell tested on that local copy (one random
  // access per entry instead of per pair).
  struct Local
  {
    std::uint64_t Cell;
    std::int32_t T;
    std::int32_t V[3];
    float Box[6];
    std::int32_t Lo[3];
  };
  const int chunks = ParallelChunks(static_cast<std::int64_t>(M), 4096);
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> found(chunks);
  ParallelFor(static_cast<std::int64_t>(M), 4096, [&](int chunk, std::int64_t b0, std::int64_t b1) {
    auto& out = found[chunk];
    std::vector<Local> local;
    for (std::int64_t b = b0; b < b1; ++b)
    {
      const std::uint32_t s = start[b], e = start[b + 1];
      if (e - s < 2)
        continue;
      local.resize(e - s);
      for (std::uint32_t i = s; i < e; ++i)
      {
        Local& l = local[i - s];
        const std::size_t t = static_cast<std::size_t>(triOfEntry[i]);
        l.Cell = cellOfEntry[i];
        l.T = triOfEntry[i];
        std::copy_n(&triangles[3 * t], 3, l.V);
        std::copy_n(&box[6 * t], 6, l.Box);
        std::int32_t r[6];
        cellRange(t, r);
        std::copy_n(r, 3, l.Lo);
      }
      // Entries were filled in ascending triangle order: a stable sort by cell keeps it.
      std::stable_sort(local.begin(), local.end(),
        [](const Local& x, const Local& y) { return x.Cell < y.Cell; });
      const std::size_t k = local.size();
      for (std::size_t g = 0; g < k;)
      {
        std::size_t h = g + 1;
        while (h < k && local[h].Cell == local[g].Cell)
          ++h;
        for (std::size_t i = g; i < h; ++i)
        {
          const Local& lt = local[i];
          const std::int32_t t = lt.T;
          const float* bt = lt.Box;
          for (std::size_t j = i + 1; j < h; ++j)
          {
            const Local& lu = local[j];
            const std::int32_t u = lu.T;
            if (only && !(*only)[t] && !(*only)[u])
              continue;
            const float* bu = lu.Box;
            if (bt[0] > bu[3] || bu[0] > bt[3] || bt[1] > bu[4] || bu[1] > bt[4] ||
              bt[2] > bu[5] || bu[2] > bt[5])
              continue;
            // Test each pair once: in the cell holding the low corner of the boxes' overlap,
            // whose coordinates are the larger of the two low cell corners.
            const std::uint64_t lowCell =
              (static_cast<std::uint64_t>(std::max(lt.Lo[2], lu.Lo[2])) * 2097143u +
                static_cast<std::uint64_t>(std::max(lt.Lo[1], lu.Lo[1]))) *
                2097143u +
              static_cast<std::uint64_t>(std::max(lt.Lo[0], lu.Lo[0]));
            if (lowCell != lt.Cell)
              continue;
            const std::int32_t* tt = lt.V;
            const std::int32_t* uu = lu.V;
            const int shared = (tt[0] == uu[0]) + (tt[0] == uu[1]) + (tt[0] == uu[2]) +
              (tt[1] == uu[0]) + (tt[1] == uu[1]) + (tt[1] == uu[2]) + (tt[2] == uu[0]) +
              (tt[2] == uu[1]) + (tt[2] == uu[2]);
            if (shared >= 2)
              continue; // edge neighbours: the fold-over test's business
            if (!SeparatedByPlanes(points, tt, uu, eps) &&
              TrianglesIntersect(points, tt, uu, eps))
              out.emplace_back(std::min(t, u), std::max(t, u));
          }
        }
        g = h;
      }
    }
  });
  for (const auto& f : found)
    result.insert(result.end(), f.begin(), f.end());
  std::sort(result.begin(), result.end());
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

double MinimumAngle(const double a[3], const double b[3], const double c[3])
{
  // The smallest angle is opposite the shortest edge: one atan2 (of |u x w| and u . w, the
  // well-conditioned form) at the vertex facing it.
  const double* v[3] = { a, b, c };
  auto len2 = [](const double* p, const double* q) {
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
      (p[2] - q[2]) * (p[2] - q[2]);
  };
  const double l[3] = { len2(b, c), len2(c, a), len2(a, b) }; // l[k]: edge facing vertex k
  const int k = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
  const double* p = v[k];
  const double* q = v[(k + 1) % 3];
  const double* r = v[(k + 2) % 3];
  double u[3], w[3];
  for (int x = 0; x < 3; ++x)
  {
    u[x] = q[x] - p[x];
    w[x] = r[x] - p[x];
  }
  const double cr[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
    u[0] * w[1] - u[1] * w[0] };
  const double s = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  const double d = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  return std::atan2(s, d) * 180.0 / M_PI;
}

double RadiusRatio(const double a[3], const double b[3], const double c[3])
{
  auto dist = [](const double* p, const double* q) {
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
      (p[2] - q[2]) * (p[2] - q[2]));
  };
  const double la = dist(b, c), lb = dist(c, a), lc = dist(a, b);
  const double s = 0.5 * (la + lb + lc);
  const double area2 = s * (s - la) * (s - lb) * (s - lc);
  if (area2 <= 0 || la * lb * lc <= 0)
    return 0.0;
  const double area = std::sqrt(area2);
  const double r = area / s, R = la * lb * lc / (4 * area);
  return 2 * r / R;
}

QualitySummary SummarizeQuality(const std::vector<double>& points,
  const std::vector<std::int32_t>& triangles, const std::vector<std::uint8_t>* select)
{
  QualitySummary q;
  q.AngleHistogram.assign(12, 0);
  std::vector<double> angles;
  double rrSum = 0;
  q.MinimumRadiusRatio = 1;
  q.MinimumAngle = 180;
  const std::size_t nt = triangles.size() / 3;
  angles.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (select && !(*select)[t])
      continue;
    const double* a = &points[3 * static_cast<std::size_t>(triangles[3 * t])];
    const double* b = &points[3 * static_cast<std::size_t>(triangles[3 * t + 1])];
    const double* c = &points[3 * static_cast<std::size_t>(triangles[3 * t + 2])];
    const double ang = MinimumAngle(a, b, c);
    const double rr = RadiusRatio(a, b, c);
    angles.push_back(ang);
    rrSum += rr;
    q.MinimumRadiusRatio = std::min(q.MinimumRadiusRatio, rr);
    q.MinimumAngle = std::min(q.MinimumAngle, ang);
    q.ShareBelow25 += ang < 25 ? 1 : 0;
    ++q.AngleHistogram[std::min(11, std::max(0, static_cast<int>(ang / 5.0)))];
  }
  q.Triangles = static_cast<std::int64_t>(angles.size());
  if (angles.empty())
  {
    q.MinimumAngle = 0;
    q.MinimumRadiusRatio = 0;
    return q;
  }
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  q.MedianMinimumAngle = angles[angles.size() / 2];
  q.ShareBelow25 /= static_cast<double>(q.Triangles);
  q.MeanRadiusRatio = rrSum / static_cast<double>(q.Triangles);
  return q;
}

MeshTopology AnalyzeTopology(std::size_t np, const std::vector<std::int64_t>& tris)
{
  MeshTopology m;
  const std::size_t nt = tris.size() / 3;
  // Directed edges (a, b, triangle), sorted by undirected key.
  struct E
  {
    std::int64_t Lo, Hi;
    std::int32_t T;
    bool Forward;
  };
  std::vector<E> edges;
  edges.reserve(3 * nt);
  std::vector<std::uint8_t> used(np, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int a = 0; a < 3; ++a)
    {
      const std::int64_t u = tris[3 * t + a], v = tris[3 * t + (a + 1) % 3];
      used[u] = 1;
      edges.push_back(E{ std::min(u, v), std::max(u, v), static_cast<std::int32_t>(t), u < v });
    }
  for (const auto u : used)
    m.Vertices += u;
  std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) {
    return x.Lo != y.Lo ? x.Lo < y.Lo : x.Hi < y.Hi;
  });
  // Components: union-find over triangles sharing an edge.
  std::vector<std::int32_t> parent(nt);
  for (std::size_t t = 0; t < nt; ++t)
    parent[t] = static_cast<std::int32_t>(t);
  auto find = [&](std::int32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t s = 0; s < edges.size();)
  {
    std::size_t e = s + 1;
    while (e < edges.size() && edges[e].Lo == edges[s].Lo && edges[e].Hi == edges[s].Hi)
      ++e;
    ++m.Edges;
    const std::size_t n = e - s;
    if (n == 1)
      ++m.BoundaryEdges;
    else if (n > 2)
      ++m.NonManifoldEdges;
    else if (edges[s].Forward == edges[s + 1].Forward)
      ++m.MisorientedEdges;
    for (std::size_t q = s + 1; q < e; ++q)
    {
      const std::int32_t a = find(edges[s].T), b = find(edges[q].T);
      if (a != b)
        parent[std::max(a, b)] = std::min(a, b);
    }
    s = e;
  }
  // Non-manifold vertices: the link edges (opposite edges of incident triangles) must form a
  // single cycle (or a single path on a boundary).
  std::vector<std::int64_t> off(np + 1, 0);
  for (std::size_t t = 0; t < 3 * nt; ++t)
    ++off[tris[t] + 1];
  for (std::size_t v = 0; v < np; ++v)
    off[v + 1] += off[v];
  std::vector<std::int32_t> inc(3 * nt);
  {
    std::vector<std::int64_t> fill(off.begin(), off.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int a = 0; a < 3; ++a)
        inc[fill[tris[3 * t + a]]++] = static_cast<std::int32_t>(t);
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> link;
  std::vector<std::int64_t> lv;
  std::vector<std::int32_t> lp, deg; // reused: no allocation per vertex
  for (std::size_t v = 0; v < np; ++v)
  {
    if (off[v] == off[v + 1])
      continue;
    link.clear();
    lv.clear();
    for (std::int64_t q = off[v]; q < off[v + 1]; ++q)
    {
      const std::int64_t* t = &tris[3 * static_cast<std::size_t>(inc[q])];
      const int s = t[0] == static_cast<std::int64_t>(v) ? 0 : (t[1] == static_cast<std::int64_t>(v) ? 1 : 2);
      link.emplace_back(t[(s + 1) % 3], t[(s + 2) % 3]);
      lv.push_back(t[(s + 1) % 3]);
      lv.push_back(t[(s + 2) % 3]);
    }
    std::sort(lv.begin(), lv.end());
    const std::size_t nlv = static_cast<std::size_t>(std::unique(lv.begin(), lv.end()) - lv.begin());
    lv.resize(nlv);
    // Union-find over link vertices; one component and degrees <= 2.
    lp.resize(nlv);
    deg.assign(nlv, 0);
    for (std::size_t q = 0; q < nlv; ++q)
      lp[q] = static_cast<std::int32_t>(q);
    auto lf = [&](std::int32_t x) {
      while (lp[x] != x)
        x = lp[x] = lp[lp[x]];
      return x;
    };
    for (const auto& e : link)
    {
      const auto a = static_cast<std::int32_t>(std::lower_bound(lv.begin(), lv.end(), e.first) - lv.begin());
      const auto b = static_cast<std::int32_t>(std::lower_bound(lv.begin(), lv.end(), e.second) - lv.begin());
      ++deg[a];
      ++deg[b];
      const auto ra = lf(a), rb = lf(b);
      if (ra != rb)
        lp[std::max(ra, rb)] = std::min(ra, rb);
    }
    bool ok = true;
    int roots = 0;
    for (std::size_t q = 0; q < nlv; ++q)
    {
      ok = ok && deg[q] <= 2;
      roots += lf(static_cast<std::int32_t>(q)) == static_cast<std::int32_t>(q);
    }
    if (!ok || roots != 1)
      ++m.NonManifoldVertices;
  }
  for (std::size_t t = 0; t < nt; ++t)
    m.Components += find(static_cast<std::int32_t>(t)) == static_cast<std::int32_t>(t);
  m.EulerCharacteristic = m.Vertices - m.Edges + static_cast<std::int64_t>(nt);
  m.Genus = (2 * m.Components - m.EulerCharacteristic) / 2;
  return m;
}

std::vector<QualitySummary> SummarizeQualityByLabel(const std::vector<double>& points,
  const std::vector<std::int32_t>& triangles, const std::vector<std::int32_t>& inner,
  const std::vector<std::int32_t>& outer, int numberOfLabels, QualitySummary& overall)
{
  const std::size_t nt = triangles.size() / 3;
  std::vector<double> angle(nt), rr(nt);
  ParallelFor(static_cast<std::int64_t>(nt), 50000, [&](int, std::int64_t b, std::int64_t e) {
    for (std::int64_t t = b; t < e; ++t)
    {
      const double* a = &points[3 * static_cast<std::size_t>(triangles[3 * t])];
      const double* p = &points[3 * static_cast<std::size_t>(triangles[3 * t + 1])];
      const double* c = &points[3 * static_cast<std::size_t>(triangles[3 * t + 2])];
      angle[t] = MinimumAngle(a, p, c);
      rr[t] = RadiusRatio(a, p, c);
    }
  });
  const std::size_t nl = static_cast<std::size_t>(numberOfLabels) + 1;
  std::vector<std::vector<double>> angles(nl);
  std::vector<QualitySummary> out(nl);
  auto add = [](QualitySummary& q, std::vector<double>& list, double ang, double r) {
    if (q.AngleHistogram.empty())
    {
      q.AngleHistogram.assign(12, 0);
      q.MinimumAngle = 180;
      q.MinimumRadiusRatio = 1;
    }
    list.push_back(ang);
    q.MeanRadiusRatio += r;
    q.MinimumRadiusRatio = std::min(q.MinimumRadiusRatio, r);
    q.MinimumAngle = std::min(q.MinimumAngle, ang);
    q.ShareBelow25 += ang < 25 ? 1 : 0;
    ++q.AngleHistogram[std::min(11, std::max(0, static_cast<int>(ang / 5.0)))];
  };
  overall = QualitySummary();
  std::vector<double> all;
  all.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    add(overall, all, angle[t], rr[t]);
    add(out[inner[t] + 1], angles[inner[t] + 1], angle[t], rr[t]);
    add(out[outer[t] + 1], angles[outer[t] + 1], angle[t], rr[t]);
  }
  auto finish = [](QualitySummary& q, std::vector<double>& list) {
    q.Triangles = static_cast<std::int64_t>(list.size());
    if (list.empty())
    {
      q.AngleHistogram.assign(12, 0);
      return;
    }
    std::nth_element(list.begin(), list.begin() + list.size() / 2, list.end());
    q.MedianMinimumAngle = list[list.size() / 2];
    q.ShareBelow25 /= static_cast<double>(q.Triangles);
    q.MeanRadiusRatio /= static_cast<double>(q.Triangles);
  };
  finish(overall, all);
  for (std::size_t l = 0; l < nl; ++l)
    finish(out[l], angles[l]);
  return out;
}

} // namespace mm
