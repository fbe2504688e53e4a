// SPDX-License-Identifier: BSD-3-Clause
// The flow's set-up: vertex classes, start state (positions, normals, volumes), fairing graphs.
#include "mmFlowParts.h"

#include "mmParallel.h"

#include <algorithm>
#include <map>

namespace mm
{
namespace flow
{

void Flow::Classify()
{
  BuildVertexTriangles(C, VT);
  const std::size_t np = C.NumberOfPoints();
  Class.assign(np, Fixed);
  CurveA.assign(np, -1);
  CurveB.assign(np, -1);
  Patch.assign(np, -1);
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t>& patchIds = PatchOfPair;
  patchIds.clear();
  std::vector<std::int32_t> nbrs, labels;
  for (std::size_t v = 0; v < np; ++v)
  {
    const std::int64_t b = VT.Offsets[v], e = VT.Offsets[v + 1];
    if (b == e)
      continue;
    if (C.LabelCount[v] == 2)
    {
      const std::int32_t t = VT.Triangles[b];
      const auto key = std::make_pair(C.Inner[t], C.Outer[t]);
      auto it = patchIds.emplace(key, static_cast<std::int32_t>(Patches.size()));
      if (it.second)
        Patches.push_back(key);
      Patch[v] = it.first->second;
      Class[v] = Surface;
      continue;
    }
    if (C.LabelCount[v] != 3)
      continue;
    // Junction neighbours: edges whose incident triangles carry 3 or more labels.
    nbrs.clear();
    for (std::int64_t q = b; q < e; ++q)
      for (int a = 0; a < 3; ++a)
      {
        const std::int32_t u = C.Triangles[3 * VT.Triangles[q] + a];
        if (u != static_cast<std::int32_t>(v) && C.LabelCount[u] >= 3)
          nbrs.push_back(u);
      }
    std::sort(nbrs.begin(), nbrs.end());
    nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
    std::int32_t found[3];
    int nf = 0;
    for (const std::int32_t u : nbrs)
    {
      labels.clear();
      for (std::int64_t q = b; q < e; ++q)
      {
        const std::int32_t t = VT.Triangles[q];
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        if (tri[0] == u || tri[1] == u || tri[2] == u)
        {
          labels.push_back(C.Inner[t]);
          labels.push_back(C.Outer[t]);
        }
      }
      std::sort(labels.begin(), labels.end());
      if (std::unique(labels.begin(), labels.end()) - labels.begin() >= 3 && nf < 3)
        found[nf++] = u;
    }
    if (nf == 2)
    {
      Class[v] = Curve;
      CurveA[v] = found[0];
      CurveB[v] = found[1];
    }
  }
  // A patch without interior vertices cannot move to give back the volume its bounding
  // curves would take (a one-voxel-wide strip, a single face): the curve vertices around such
  // a patch stay fixed, so every material's volume can be kept.
  std::vector<std::int64_t> interior(Patches.size(), 0);
  for (std::size_t v = 0; v < np; ++v)
    if (Class[v] == Surface)
      ++interior[Patch[v]];
  for (std::size_t v = 0; v < np; ++v)
  {
    if (Class[v] != Curve)
      continue;
    for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
    {
      const std::int32_t t = VT.Triangles[q];
      auto it = patchIds.find(std::make_pair(C.Inner[t], C.Outer[t]));
      if (it == patchIds.end() || interior[it->second] == 0)
      {
        Class[v] = Fixed;
        break;
      }
    }
  }
  for (std::size_t v = 0; v < np; ++v)
    if (Class[v] == Curve)
      CurveVertices.push_back(static_cast<std::int32_t>(v));
  for (std::size_t v = 0; v < np; ++v)
  {
    R.SurfaceVertices += Class[v] == Surface;
    R.CurveVertices += Class[v] == Curve;
    R.FixedVertices += Class[v] == Fixed && VT.Offsets[v] != VT.Offsets[v + 1];
  }
}

void Flow::Start()
{
  X0 = C.Points;
  const std::size_t nt = C.NumberOfTriangles();
  N0.resize(3 * nt);
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const std::int32_t* tri = &C.Triangles[3 * t];
    double e1[3], e2[3], e3[3], n[3];
    Edges(tri, e1, e2, e3, n);
    const double len = Norm(n);
    for (int a = 0; a < 3; ++a)
      N0[3 * t + a] = len > 0 ? n[a] / len : 0;
    sum += std::min(Norm(e1), std::min(Norm(e2), Norm(e3)));
  }
  H = P.VoxelSize > 0 ? P.VoxelSize : (nt ? sum / nt : 1.0);
  if (!(H > 0))
    H = 1;
  R.VoxelSize = H;
  Proposed = C.Points;
  Moved.assign(C.NumberOfPoints(), 0);
  Pinned.assign(C.NumberOfPoints(), 0);
  TriStamp.assign(nt, 0);
  VertStamp.assign(C.NumberOfPoints(), 0);
  V0 = MaterialVolumes(C);
  FreeVolume.assign(V0.size(), false);
  FreeVolume[0] = true; // exterior
  for (const std::int32_t l : P.FreeVolumeLabels)
    if (l + 1 >= 0 && static_cast<std::size_t>(l + 1) < FreeVolume.size())
      FreeVolume[l + 1] = true;
}

void Flow::BuildGraphs()
{
  const std::size_t np = C.NumberOfPoints();
  CurveGraph.Rows = CurveVertices;
  CurveGraph.Offsets.assign(1, 0);
  double curveLength = 0;
  for (const std::int32_t v : CurveVertices)
  {
    double d[3];
    Sub(X(CurveA[v]), X(v), d);
    curveLength += Norm(d);
    CurveGraph.Neighbours.push_back(CurveA[v]);
    CurveGraph.Neighbours.push_back(CurveB[v]);
    CurveGraph.Offsets.push_back(static_cast<std::int64_t>(CurveGraph.Neighbours.size()));
  }
  // The umbrella of a curve with edges of about e is (e^2 / 2) d^2/ds^2, its square
  // (e^4 / 4) d^4/ds^4: tau 4 (h / e)^4 in its units damps a wavelength as the patches' tau h^4.
  const double e = CurveVertices.empty() ? H : curveLength / CurveVertices.size();
  CurveTimeScale = e > 0 ? 4 * std::pow(H / e, 4) : 1.0;
  ChooseSheets();
  FindWalls();
  SurfaceGraph.Offsets.assign(1, 0);
  std::vector<std::int32_t> nbrs;
  for (std::size_t v = 0; v < np; ++v)
  {
    if (Class[v] != Surface && !(Class[v] == Curve && Sheet[v] != NoSheet))
      continue;
    nbrs.clear();
    for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
    {
      const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
      if (!InSheet(v, t))
        continue;
      // Every corner of the voxel face t lies on (when it is one): the face may flip its
      // diagonal, the connectivity analysed once must hold both (weights of non-edges are 0).
      const std::int32_t face[2] = { static_cast<std::int32_t>(t),
        FacePartner.empty() ? -1 : FacePartner[t] };
      for (const std::int32_t f : face)
        if (f >= 0)
          for (int a = 0; a < 3; ++a)
          {
            const std::int32_t u = C.Triangles[3 * static_cast<std::size_t>(f) + a];
            if (u != static_cast<std::int32_t>(v))
              nbrs.push_back(u);
          }
    }
    std::sort(nbrs.begin(), nbrs.end());
    nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
    SurfaceGraph.Rows.push_back(static_cast<std::int32_t>(v));
    SurfaceGraph.Neighbours.insert(SurfaceGraph.Neighbours.end(), nbrs.begin(), nbrs.end());
    SurfaceGraph.Offsets.push_back(static_cast<std::int64_t>(SurfaceGraph.Neighbours.size()));
  }
  CurveSystem.SetGraph(CurveGraph, np);
  SurfaceSystem.SetGraph(SurfaceGraph, np);
}

namespace
{
// Breadth-first rings around a vertex: each triangle that a vertex of the current ring lies on
// and `enter` accepts is handed to `visit` once, and its corners that `follow` accepts make the
// next ring. Marks are stamps, kept from walk to walk.
struct RingWalk
{
  std::vector<std::uint32_t> SeenV, SeenT;
  std::uint32_t Stamp = 0;
  std::vector<std::int32_t> Ring, Next;
  RingWalk(std::size_t vertices, std::size_t triangles)
    : SeenV(vertices, 0)
    , SeenT(triangles, 0)
  {
  }
  template <typename Enter, typename Visit, typename Follow>
  void Walk(const VertexTriangles& vt, const std::vector<std::int32_t>& triangles, std::int32_t v,
    int depth, Enter enter, Visit visit, Follow follow)
  {
    ++Stamp;
    Ring.assign(1, v);
    SeenV[v] = Stamp;
    for (int d = 0; d < depth && !Ring.empty(); ++d)
    {
      Next.clear();
      for (const std::int32_t u : Ring)
        for (std::int64_t q = vt.Offsets[u]; q < vt.Offsets[u + 1]; ++q)
        {
          const std::int32_t t = vt.Triangles[q];
          if (!enter(t))
            continue;
          if (SeenT[t] != Stamp)
          {
            SeenT[t] = Stamp;
            visit(t);
          }
          for (int a = 0; a < 3; ++a)
          {
            const std::int32_t w = triangles[3 * static_cast<std::size_t>(t) + a];
            if (follow(w) && SeenV[w] != Stamp)
            {
              SeenV[w] = Stamp;
              Next.push_back(w);
            }
          }
        }
      Ring.swap(Next);
    }
  }
};
} // namespace

void Flow::ChooseSheets()
{
  const std::size_t np = C.NumberOfPoints();
  Sheet.assign(np, NoSheet);
  SheetRows.clear();
  // CurveSmoothing 0 fixes the curves: none is a row of a sheet's solve, all stay the patches'
  // fixed boundary (no motion across a sheet, none toward a wall).
  if (!(P.CurveSmoothing > 0))
    return;
  std::vector<std::int32_t> tris;
  RingWalk walk(np, C.NumberOfTriangles());
  for (const std::int32_t v : CurveVertices)
  {
    // The triangles within two rings of v.
    tris.clear();
    walk.Walk(
      VT, C.Triangles, v, 2, [](std::int32_t) { return true; },
      [&](std::int32_t t) { tris.push_back(t); }, [](std::int32_t) { return true; });
    // v's three labels, and per label the summed normals (outward of it) of its two patches.
    std::int32_t labels[3];
    int nl = 0;
    for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
      for (const std::int32_t l : { C.Inner[VT.Triangles[q]], C.Outer[VT.Triangles[q]] })
        if (std::find(labels, labels + nl, l) == labels + nl && nl < 3)
          labels[nl++] = l;
    if (nl != 3)
      continue;
    double bestCos = SheetCos;
    for (int i = 0; i < 3; ++i)
    {
      const std::int32_t m = labels[i];
      double n[2][3] = { { 0, 0, 0 }, { 0, 0, 0 } };
      for (const std::int32_t t : tris)
      {
        const std::int32_t in = C.Inner[t], out = C.Outer[t];
        if (in != m && out != m)
          continue;
        const std::int32_t other = in == m ? out : in;
        const int which =
          other == labels[(i + 1) % 3] ? 0 : (other == labels[(i + 2) % 3] ? 1 : -1);
        if (which < 0)
          continue;
        double e1[3], e2[3], e3[3], c[3];
        Edges(&C.Triangles[3 * static_cast<std::size_t>(t)], e1, e2, e3, c);
        const double s = in == m ? 1.0 : -1.0;
        for (int k = 0; k < 3; ++k)
          n[which][k] += s * c[k];
      }
      const double l0 = Norm(n[0]), l1 = Norm(n[1]);
      if (!(l0 > 0 && l1 > 0))
        continue;
      const double cs = Dot(n[0], n[1]) / (l0 * l1);
      if (cs > bestCos)
      {
        bestCos = cs;
        Sheet[v] = m;
      }
    }
    if (Sheet[v] != NoSheet)
      SheetRows.push_back(v);
  }
}

void Flow::FindWalls()
{
  WallOffsets.assign(1, 0);
  WallTriangles.clear();
  if (SheetRows.empty())
    return;
  const std::size_t np = C.NumberOfPoints();
  // Distance (in edges, over surface vertices) of each surface vertex from the nearest curve or
  // fixed vertex, up to WallFar.
  constexpr std::int32_t far = INT32_MAX;
  std::vector<std::int32_t> dist(np, far), front, next;
  for (std::size_t v = 0; v < np; ++v)
    if (Class[v] != Surface && VT.Offsets[v] != VT.Offsets[v + 1])
    {
      dist[v] = 0;
      front.push_back(static_cast<std::int32_t>(v));
    }
  for (std::int32_t d = 0; d < WallFar && !front.empty(); ++d)
  {
    next.clear();
    for (const std::int32_t v : front)
      for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        for (int a = 0; a < 3; ++a)
        {
          const std::int32_t u = C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q]) + a];
          if (Class[u] == Surface && dist[u] == far)
          {
            dist[u] = d + 1;
            next.push_back(u);
          }
        }
    front.swap(next);
  }
  // Per sheet row: the wall's triangles with every corner WallNear..WallFar from the curves,
  // within WallReach edges of the row over the wall's surface vertices (breadth first, so the
  // order is fixed); the rows split between the threads, each with its own marks, the rows'
  // triangles then appended in row order.
  const std::int64_t rows = static_cast<std::int64_t>(SheetRows.size());
  std::vector<std::vector<std::int32_t>> fits(SheetRows.size());
  ParallelFor(rows, 512,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      RingWalk walk(np, C.NumberOfTriangles());
      for (std::int64_t r = r0; r < r1; ++r)
      {
        const std::int32_t v = SheetRows[static_cast<std::size_t>(r)];
        std::vector<std::int32_t>& fit = fits[static_cast<std::size_t>(r)];
        bool found = false;
        std::int32_t in = 0, out = 0;
        for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1] && !found; ++q)
        {
          const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
          if (!InSheet(static_cast<std::size_t>(v), t))
          {
            found = true;
            in = C.Inner[t];
            out = C.Outer[t];
          }
        }
        if (!found)
          continue;
        walk.Walk(
          VT, C.Triangles, v, WallReach,
          [&](std::int32_t t) { return C.Inner[t] == in && C.Outer[t] == out; },
          [&](std::int32_t t)
          {
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
            bool inRange = true;
            for (int k = 0; k < 3; ++k)
              inRange = inRange && dist[tri[k]] >= WallNear && dist[tri[k]] <= WallFar;
            if (inRange)
              fit.push_back(t);
          },
          [&](std::int32_t w) { return Class[w] == Surface; });
        if (fit.size() < static_cast<std::size_t>(WallMinTriangles))
          fit.clear();
      }
    });
  for (const std::vector<std::int32_t>& fit : fits)
  {
    WallTriangles.insert(WallTriangles.end(), fit.begin(), fit.end());
    WallOffsets.push_back(static_cast<std::int64_t>(WallTriangles.size()));
  }
  // The fit triangles once each (ascending), the rows' entries as indices into them.
  WallFitTriangles = WallTriangles;
  std::sort(WallFitTriangles.begin(), WallFitTriangles.end());
  WallFitTriangles.erase(
    std::unique(WallFitTriangles.begin(), WallFitTriangles.end()), WallFitTriangles.end());
  for (std::int32_t& t : WallTriangles)
    t = static_cast<std::int32_t>(
      std::lower_bound(WallFitTriangles.begin(), WallFitTriangles.end(), t) -
      WallFitTriangles.begin());
  // The drag: (surface vertex, sheet row) pairs of the rows' sheet triangles, grouped by vertex.
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (std::size_t r = 0; r < SheetRows.size(); ++r)
  {
    const std::size_t v = static_cast<std::size_t>(SheetRows[r]);
    for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
    {
      const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
      if (!InSheet(v, t))
        continue;
      for (int a = 0; a < 3; ++a)
      {
        const std::int32_t u = C.Triangles[3 * t + a];
        if (Class[u] == Surface)
          pairs.emplace_back(u, static_cast<std::int32_t>(r));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  DragVertices.clear();
  DragRows.clear();
  DragOffsets.assign(1, 0);
  for (std::size_t i = 0; i < pairs.size(); ++i)
  {
    if (i == 0 || pairs[i].first != pairs[i - 1].first)
    {
      if (i > 0)
        DragOffsets.push_back(static_cast<std::int64_t>(DragRows.size()));
      DragVertices.push_back(pairs[i].first);
    }
    DragRows.push_back(pairs[i].second);
  }
  if (!pairs.empty())
    DragOffsets.push_back(static_cast<std::int64_t>(DragRows.size()));
}

void Flow::SheetNormal(std::size_t v, double* n) const
{
  n[0] = n[1] = n[2] = 0;
  for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
  {
    const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
    if (!InSheet(v, t))
      continue;
    double e1[3], e2[3], e3[3], c[3];
    Edges(&C.Triangles[3 * t], e1, e2, e3, c);
    const double s = C.Inner[t] == Sheet[v] ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k)
      n[k] += s * c[k];
  }
  const double len = Norm(n);
  for (int k = 0; k < 3; ++k)
    n[k] = len > 0 ? n[k] / len : 0.0;
}

} // namespace flow
} // namespace mm
