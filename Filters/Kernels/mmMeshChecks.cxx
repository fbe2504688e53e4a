// SPDX-License-Identifier: BSD-3-Clause
#include "mmMeshChecks.h"

#include "mmParallel.h"
#include "mmUnionFind.h"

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
bool SegmentCrossesTriangle(
  const double* p, const double* q, const double* a, const double* b, const double* c, double eps)
{
  const double o1 = Orient(a, b, c, p), o2 = Orient(a, b, c, q);
  if (!((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)))
    return false;
  const double s1 = Orient(p, q, a, b), s2 = Orient(p, q, b, c), s3 = Orient(p, q, c, a);
  return (s1 > eps && s2 > eps && s3 > eps) || (s1 < -eps && s2 < -eps && s3 < -eps);
}

// A triangle as the pair search keeps it: vertex ids, corner coordinates, the unnormalised
// normal (b - a) x (c - a), its float box and its cell range (low corner, high corner).
struct SearchTriangle
{
  std::int32_t T;
  std::int32_t V[3];
  double X[9];
  double N[3];
  float Box[6];
  std::int32_t Range[6];
};

// The corner coordinates and the normal of t (its vertex ids V set).
void SetCorners(const std::vector<double>& points, SearchTriangle& t)
{
  for (int c = 0; c < 3; ++c)
    std::copy_n(&points[3 * static_cast<std::size_t>(t.V[c])], 3, &t.X[3 * c]);
  const double e1[3] = { t.X[3] - t.X[0], t.X[4] - t.X[1], t.X[5] - t.X[2] };
  const double e2[3] = { t.X[6] - t.X[0], t.X[7] - t.X[1], t.X[8] - t.X[2] };
  t.N[0] = e1[1] * e2[2] - e1[2] * e2[1];
  t.N[1] = e1[2] * e2[0] - e1[0] * e2[2];
  t.N[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

// Separating planes: SegmentCrossesTriangle needs an edge's ends on opposite sides of the
// other triangle's plane, beyond eps. When every vertex of u lies within eps / 2 of one closed
// side of t's plane (n_t . (x - a_t), n_t = (b_t - a_t) x (c_t - a_t) unnormalised: the scale of
// Orient), no edge of u can cross t; likewise with t and u swapped. Half the tolerance covers
// the rounding difference between the two formulas, so this only rejects pairs the full test
// would reject, at the cost of 6 dot products (the normals are kept per triangle) instead of
// up to 30 orientations.
bool SeparatedByPlanes(const SearchTriangle& t, const SearchTriangle& u, double eps)
{
  auto oneSide = [&](const SearchTriangle& plane, const SearchTriangle& tri)
  {
    const double* a = plane.X;
    const double* n = plane.N;
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 3; ++k)
    {
      const double* x = &tri.X[3 * k];
      const double s = n[0] * (x[0] - a[0]) + n[1] * (x[1] - a[1]) + n[2] * (x[2] - a[2]);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    return lo >= -0.5 * eps || hi <= 0.5 * eps;
  };
  return oneSide(t, u) && oneSide(u, t);
}

bool TrianglesIntersect(const SearchTriangle& tt, const SearchTriangle& uu, double eps)
{
  const std::int32_t* t = tt.V;
  const std::int32_t* u = uu.V;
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
  auto XT = [&](int k) { return &tt.X[3 * k]; };
  auto XU = [&](int k) { return &uu.X[3 * k]; };
  if (shared == 1)
  {
    // Only the edges opposite the shared vertex can cross the other triangle.
    return SegmentCrossesTriangle(XT((ti + 1) % 3), XT((ti + 2) % 3), XU(0), XU(1), XU(2), eps) ||
      SegmentCrossesTriangle(XU((ui + 1) % 3), XU((ui + 2) % 3), XT(0), XT(1), XT(2), eps);
  }
  for (int e = 0; e < 3; ++e)
  {
    if (SegmentCrossesTriangle(XT(e), XT((e + 1) % 3), XU(0), XU(1), XU(2), eps) ||
      SegmentCrossesTriangle(XU(e), XU((e + 1) % 3), XT(0), XT(1), XT(2), eps))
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
  // Bounding box of the points (per-chunk minima and maxima: the same for any thread count).
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  {
    const std::int64_t np = static_cast<std::int64_t>(points.size() / 3);
    const int chunks = ParallelChunks(np, 65536);
    std::vector<double> range(6 * static_cast<std::size_t>(chunks));
    ParallelFor(np, 65536,
      [&](int chunk, std::int64_t v0, std::int64_t v1)
      {
        double l[3] = { 1e300, 1e300, 1e300 }, h[3] = { -1e300, -1e300, -1e300 };
        for (std::int64_t v = v0; v < v1; ++v)
          for (int a = 0; a < 3; ++a)
          {
            l[a] = std::min(l[a], points[3 * static_cast<std::size_t>(v) + a]);
            h[a] = std::max(h[a], points[3 * static_cast<std::size_t>(v) + a]);
          }
        std::copy_n(l, 3, &range[6 * static_cast<std::size_t>(chunk)]);
        std::copy_n(h, 3, &range[6 * static_cast<std::size_t>(chunk) + 3]);
      });
    for (int c = 0; c < chunks; ++c)
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], range[6 * static_cast<std::size_t>(c) + a]);
        hi[a] = std::max(hi[a], range[6 * static_cast<std::size_t>(c) + 3 + a]);
      }
  }
  // Cells of 2 edge lengths, but at most 2^20 per axis (cell coordinates must fit an int) and
  // at most about 16 cells per triangle in all (long thin triangles on very anisotropic grids
  // would otherwise cover billions).
  double cellSize = 2 * edgeLength;
  for (int a = 0; a < 3; ++a)
    cellSize = std::max(cellSize, (hi[a] - lo[a]) / 1048576.0);
  const double eps = 1e-9 * edgeLength * edgeLength * edgeLength;
  // Boxes in float, clamped to the float range (monotone, so overlaps are kept); the cells
  // below are computed from these same floats.
  auto toFloat = [](double x)
  { return static_cast<float>(std::max(-3.0e38, std::min(3.0e38, x))); };
  std::vector<float> box(6 * nt);
  ParallelFor(static_cast<std::int64_t>(nt), 65536,
    [&](int, std::int64_t t0, std::int64_t t1)
    {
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
  auto cellRange = [&](std::size_t t, std::int32_t r[6])
  {
    const float* bx = &box[6 * t];
    for (int a = 0; a < 3; ++a)
    {
      r[a] = static_cast<int>((bx[a] - lo[a]) * inv);
      r[3 + a] = static_cast<int>((bx[3 + a] - lo[a]) * inv);
    }
  };
  // Coarser cells until the triangles cover at most about 16 cells each (integer counts, exact
  // in long double, so the sum does not depend on the chunks).
  for (int round = 0; round < 64; ++round, cellSize *= 2, inv = 1.0 / cellSize)
  {
    const int chunks = ParallelChunks(static_cast<std::int64_t>(nt), 65536);
    std::vector<long double> part(chunks, 0.0L);
    ParallelFor(static_cast<std::int64_t>(nt), 65536,
      [&](int chunk, std::int64_t t0, std::int64_t t1)
      {
        long double covered = 0;
        for (std::int64_t t = t0; t < t1; ++t)
        {
          std::int32_t r[6];
          cellRange(static_cast<std::size_t>(t), r);
          covered +=
            static_cast<long double>(r[3] - r[0] + 1) * (r[4] - r[1] + 1) * (r[5] - r[2] + 1);
        }
        part[chunk] = covered;
      });
    long double covered = 0;
    for (const long double c : part)
      covered += c;
    if (covered <= 16.0L * nt + 1024)
      break;
  }
  // The sweep: cell rows of constant z, each with the triangles whose cell range covers it
  // (a counting sort of (row, triangle) entries, in ascending triangle order per row). The
  // rows are independent and handed out to the threads; the pairs are sorted at the end.
  std::int32_t rows = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    std::int32_t r[6];
    cellRange(t, r);
    rows = std::max(rows, r[5] + 1);
  }
  std::vector<std::int64_t> rowStart(static_cast<std::size_t>(rows) + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
  {
    std::int32_t r[6];
    cellRange(t, r);
    for (std::int32_t z = r[2]; z <= r[5]; ++z)
      ++rowStart[static_cast<std::size_t>(z) + 1];
  }
  for (std::int32_t z = 0; z < rows; ++z)
    rowStart[z + 1] += rowStart[z];
  std::vector<std::int32_t> rowTriangles(static_cast<std::size_t>(rowStart[rows]));
  {
    std::vector<std::int64_t> fill(rowStart.begin(), rowStart.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
    {
      std::int32_t r[6];
      cellRange(t, r);
      for (std::int32_t z = r[2]; z <= r[5]; ++z)
        rowTriangles[static_cast<std::size_t>(fill[z]++)] = static_cast<std::int32_t>(t);
    }
  }
  // Per row: its triangles (ids, coordinates, normals, boxes, cell ranges) gathered once into
  // a local array, then (cell, triangle) entries sorted by cell, then every pair of a cell
  // tested on the local copies.
  using Local = SearchTriangle;
  struct CellBox
  {
    float X0, X1, Y0, Y1, Z0, Z1;
    std::uint32_t Index;
  };
  const int workers = ParallelWorkers(rows);
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> found(workers);
  std::vector<std::vector<Local>> locals(workers);
  std::vector<std::vector<std::pair<std::uint64_t, std::uint32_t>>> entries(workers);
  std::vector<std::vector<CellBox>> cells(workers);
  ParallelForEach(rows,
    [&](int w, std::int64_t z)
    {
      const std::int64_t s = rowStart[static_cast<std::size_t>(z)];
      const std::int64_t e = rowStart[static_cast<std::size_t>(z) + 1];
      if (e - s < 2)
        return;
      auto& out = found[w];
      auto& local = locals[w];
      auto& ent = entries[w];
      local.resize(static_cast<std::size_t>(e - s));
      ent.clear();
      bool anySelected = !only;
      for (std::int64_t i = s; i < e; ++i)
      {
        Local& l = local[static_cast<std::size_t>(i - s)];
        const std::size_t t = static_cast<std::size_t>(rowTriangles[static_cast<std::size_t>(i)]);
        l.T = static_cast<std::int32_t>(t);
        std::copy_n(&triangles[3 * t], 3, l.V);
        std::copy_n(&box[6 * t], 6, l.Box);
        cellRange(t, l.Range);
        SetCorners(points, l);
        anySelected = anySelected || (*only)[t];
        for (std::int32_t y = l.Range[1]; y <= l.Range[4]; ++y)
          for (std::int32_t x = l.Range[0]; x <= l.Range[3]; ++x)
            ent.emplace_back((static_cast<std::uint64_t>(y) << 32) | static_cast<std::uint32_t>(x),
              static_cast<std::uint32_t>(i - s));
      }
      if (!anySelected)
        return;
      std::sort(ent.begin(), ent.end());
      const std::size_t k = ent.size();
      for (std::size_t g = 0; g < k;)
      {
        std::size_t h = g + 1;
        while (h < k && ent[h].first == ent[g].first)
          ++h;
        const std::int32_t cx = static_cast<std::int32_t>(ent[g].first & 0xffffffffu);
        const std::int32_t cy = static_cast<std::int32_t>(ent[g].first >> 32);
        // The cell's boxes in a small contiguous array sorted by their low x: a sweep over x
        // meets only the pairs whose x ranges overlap.
        auto& cell = cells[w];
        cell.clear();
        for (std::size_t i = g; i < h; ++i)
        {
          const Local& l = local[ent[i].second];
          cell.push_back(
            CellBox{ l.Box[0], l.Box[3], l.Box[1], l.Box[4], l.Box[2], l.Box[5], ent[i].second });
        }
        std::sort(cell.begin(), cell.end(),
          [](const CellBox& a, const CellBox& b)
          { return a.X0 != b.X0 ? a.X0 < b.X0 : a.Index < b.Index; });
        for (std::size_t i = 0; i < cell.size(); ++i)
        {
          const CellBox& bt = cell[i];
          const Local& lt = local[bt.Index];
          const std::int32_t t = lt.T;
          for (std::size_t j = i + 1; j < cell.size() && cell[j].X0 <= bt.X1; ++j)
          {
            const CellBox& bu = cell[j];
            if (bt.Y0 > bu.Y1 || bu.Y0 > bt.Y1 || bt.Z0 > bu.Z1 || bu.Z0 > bt.Z1)
              continue;
            const Local& lu = local[bu.Index];
            const std::int32_t u = lu.T;
            if (only && !(*only)[t] && !(*only)[u])
              continue;
            // Test each pair once: in the cell holding the low corner of the boxes' overlap,
            // whose coordinates are the larger of the two low cell corners.
            if (std::max(lt.Range[0], lu.Range[0]) != cx ||
              std::max(lt.Range[1], lu.Range[1]) != cy || std::max(lt.Range[2], lu.Range[2]) != z)
              continue;
            const std::int32_t* tt = lt.V;
            const std::int32_t* uu = lu.V;
            const int shared = (tt[0] == uu[0]) + (tt[0] == uu[1]) + (tt[0] == uu[2]) +
              (tt[1] == uu[0]) + (tt[1] == uu[1]) + (tt[1] == uu[2]) + (tt[2] == uu[0]) +
              (tt[2] == uu[1]) + (tt[2] == uu[2]);
            if (shared >= 2)
              continue; // edge neighbours: the fold-over test's business
            if (!SeparatedByPlanes(lt, lu, eps) && TrianglesIntersect(lt, lu, eps))
              out.emplace_back(std::min(t, u), std::max(t, u));
          }
        }
        g = h;
      }
    });
  for (const auto& f : found)
    result.insert(result.end(), f.begin(), f.end());
  std::sort(result.begin(), result.end());
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

bool TrianglesCross(const std::vector<double>& points, const std::int32_t* t, const std::int32_t* u,
  double edgeLength)
{
  SearchTriangle s[2];
  const std::int32_t* ids[2] = { t, u };
  for (int k = 0; k < 2; ++k)
  {
    std::copy_n(ids[k], 3, s[k].V);
    SetCorners(points, s[k]);
  }
  int shared = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      shared += t[a] == u[b];
  const double eps = 1e-9 * edgeLength * edgeLength * edgeLength;
  return shared < 2 && !SeparatedByPlanes(s[0], s[1], eps) && TrianglesIntersect(s[0], s[1], eps);
}

double MinimumAngle(const double a[3], const double b[3], const double c[3])
{
  // The smallest angle is opposite the shortest edge: one atan2 (of |u x w| and u . w, the
  // well-conditioned form) at the vertex facing it.
  const double* v[3] = { a, b, c };
  auto len2 = [](const double* p, const double* q)
  {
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
  auto dist = [](const double* p, const double* q)
  {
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

namespace
{
/// One QualitySummary built triangle by triangle (the accumulation of both summaries below).
class QualityAccumulator
{
public:
  void Reserve(std::size_t n) { this->Angles.reserve(n); }
  void Add(double angle, double radiusRatio)
  {
    QualitySummary& q = this->Q;
    if (this->Angles.empty())
    {
      q.AngleHistogram.assign(12, 0);
      q.MinimumAngle = 180;
      q.MinimumRadiusRatio = 1;
    }
    this->Angles.push_back(angle);
    q.MeanRadiusRatio += radiusRatio; // the sum until Finish
    q.MinimumRadiusRatio = std::min(q.MinimumRadiusRatio, radiusRatio);
    q.MinimumAngle = std::min(q.MinimumAngle, angle);
    q.ShareBelow25 += angle < 25 ? 1 : 0;
    ++q.AngleHistogram[std::min(11, std::max(0, static_cast<int>(angle / 5.0)))];
  }
  /// The summary (all zero, 12 empty bins, without triangles).
  QualitySummary Finish()
  {
    QualitySummary& q = this->Q;
    q.Triangles = static_cast<std::int64_t>(this->Angles.size());
    if (this->Angles.empty())
    {
      q = QualitySummary();
      q.AngleHistogram.assign(12, 0);
      return q;
    }
    std::nth_element(
      this->Angles.begin(), this->Angles.begin() + this->Angles.size() / 2, this->Angles.end());
    q.MedianMinimumAngle = this->Angles[this->Angles.size() / 2];
    q.ShareBelow25 /= static_cast<double>(q.Triangles);
    q.MeanRadiusRatio /= static_cast<double>(q.Triangles);
    return q;
  }

private:
  QualitySummary Q;
  std::vector<double> Angles;
};
} // namespace

QualitySummary SummarizeQuality(const std::vector<double>& points,
  const std::vector<std::int32_t>& triangles, const std::vector<std::uint8_t>* select)
{
  QualityAccumulator q;
  const std::size_t nt = triangles.size() / 3;
  q.Reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (select && !(*select)[t])
      continue;
    const double* a = &points[3 * static_cast<std::size_t>(triangles[3 * t])];
    const double* b = &points[3 * static_cast<std::size_t>(triangles[3 * t + 1])];
    const double* c = &points[3 * static_cast<std::size_t>(triangles[3 * t + 2])];
    q.Add(MinimumAngle(a, b, c), RadiusRatio(a, b, c));
  }
  return q.Finish();
}

MeshTopology AnalyzeTopology(std::size_t np, const std::vector<std::int64_t>& tris)
{
  MeshTopology m;
  const std::size_t nt = tris.size() / 3;
  // Corners by vertex (counting sort): corner 3 t + a holds vertex tris[3 t + a].
  std::vector<std::int64_t> off(np + 1, 0);
  for (std::size_t t = 0; t < 3 * nt; ++t)
    ++off[tris[t] + 1];
  for (std::size_t v = 0; v < np; ++v)
    off[v + 1] += off[v];
  std::vector<std::int64_t> inc(3 * nt);
  {
    std::vector<std::int64_t> fill(off.begin(), off.end() - 1);
    for (std::size_t c = 0; c < 3 * nt; ++c)
      inc[fill[tris[c]]++] = static_cast<std::int64_t>(c);
  }
  for (std::size_t v = 0; v < np; ++v)
    m.Vertices += off[v] != off[v + 1];
  // Edges: each directed edge u -> w of a triangle is listed at its lower end min(u, w) (as
  // the corner's outgoing edge when u <= w, as an incoming edge when the other end is higher),
  // so every vertex sorts only its own few edges. Components: union-find over triangles
  // sharing an edge.
  UnionFind<std::int32_t> components;
  components.Reset(nt);
  struct E
  {
    std::int64_t Hi;
    std::int32_t T;
    bool Forward;
  };
  std::vector<E> edges; // reused per vertex
  for (std::size_t v = 0; v < np; ++v)
  {
    edges.clear();
    const std::int64_t vi = static_cast<std::int64_t>(v);
    for (std::int64_t q = off[v]; q < off[v + 1]; ++q)
    {
      const std::int64_t c = inc[q], t = c / 3, a = c % 3;
      const std::int64_t next = tris[3 * t + (a + 1) % 3], prev = tris[3 * t + (a + 2) % 3];
      if (vi <= next)
        edges.push_back(E{ next, static_cast<std::int32_t>(t), vi < next });
      if (prev > vi)
        edges.push_back(E{ prev, static_cast<std::int32_t>(t), false });
    }
    std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) { return x.Hi < y.Hi; });
    for (std::size_t s = 0; s < edges.size();)
    {
      std::size_t e = s + 1;
      while (e < edges.size() && edges[e].Hi == edges[s].Hi)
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
        components.Unite(edges[s].T, edges[q].T);
      s = e;
    }
  }
  // Non-manifold vertices: the link edges (opposite edges of incident triangles) must form a
  // single cycle (or a single path on a boundary).
  std::vector<std::pair<std::int64_t, std::int64_t>> link;
  std::vector<std::int64_t> lv;
  std::vector<std::int32_t> deg; // reused: no allocation per vertex
  UnionFind<std::int32_t> linked;
  for (std::size_t v = 0; v < np; ++v)
  {
    if (off[v] == off[v + 1])
      continue;
    link.clear();
    lv.clear();
    for (std::int64_t q = off[v]; q < off[v + 1]; ++q)
    {
      const std::int64_t* t = &tris[3 * static_cast<std::size_t>(inc[q] / 3)];
      const int s =
        t[0] == static_cast<std::int64_t>(v) ? 0 : (t[1] == static_cast<std::int64_t>(v) ? 1 : 2);
      link.emplace_back(t[(s + 1) % 3], t[(s + 2) % 3]);
      lv.push_back(t[(s + 1) % 3]);
      lv.push_back(t[(s + 2) % 3]);
    }
    std::sort(lv.begin(), lv.end());
    const std::size_t nlv =
      static_cast<std::size_t>(std::unique(lv.begin(), lv.end()) - lv.begin());
    lv.resize(nlv);
    // Union-find over link vertices; one component and degrees <= 2.
    linked.Reset(nlv);
    deg.assign(nlv, 0);
    for (const auto& e : link)
    {
      const auto a =
        static_cast<std::int32_t>(std::lower_bound(lv.begin(), lv.end(), e.first) - lv.begin());
      const auto b =
        static_cast<std::int32_t>(std::lower_bound(lv.begin(), lv.end(), e.second) - lv.begin());
      ++deg[a];
      ++deg[b];
      linked.Unite(a, b);
    }
    bool ok = true;
    int roots = 0;
    for (std::size_t q = 0; q < nlv; ++q)
    {
      ok = ok && deg[q] <= 2;
      roots += linked.Find(static_cast<std::int32_t>(q)) == static_cast<std::int32_t>(q);
    }
    if (!ok || roots != 1)
      ++m.NonManifoldVertices;
  }
  for (std::size_t t = 0; t < nt; ++t)
    m.Components += components.Find(static_cast<std::int32_t>(t)) == static_cast<std::int32_t>(t);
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
  ParallelFor(static_cast<std::int64_t>(nt), 50000,
    [&](int, std::int64_t b, std::int64_t e)
    {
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
  std::vector<QualityAccumulator> labels(nl);
  QualityAccumulator all;
  all.Reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    all.Add(angle[t], rr[t]);
    labels[inner[t] + 1].Add(angle[t], rr[t]);
    labels[outer[t] + 1].Add(angle[t], rr[t]);
  }
  overall = all.Finish();
  std::vector<QualitySummary> out(nl);
  for (std::size_t l = 0; l < nl; ++l)
    out[l] = labels[l].Finish();
  return out;
}

} // namespace mm
