// SPDX-License-Identifier: BSD-3-Clause
#include "mmGeometricFlow.h"

#include "mmMeshChecks.h"
#include "mmParallel.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace mm
{
namespace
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

struct Flow
{
  InterfaceComplex& C;
  const FlowParameters& P;
  FlowResult& R;
  VertexTriangles VT;
  std::vector<std::uint8_t> Class;
  std::vector<std::int32_t> CurveA, CurveB;
  std::vector<std::int32_t> CurveVertices;
  std::vector<std::int32_t> Patch;                         // per vertex, -1 unless surface
  std::vector<std::pair<std::int32_t, std::int32_t>> Patches; // (inner, outer)
  std::vector<double> X0;
  std::vector<double> N0; // unit start normal per triangle
  std::vector<double> V0; // start volume per label (+1)
  std::vector<bool> FreeVolume;
  double H = 1;
  // Reused work arrays of the step control (no per-call allocation of mesh-sized arrays).
  std::vector<double> Pn;
  std::vector<std::uint8_t> Moved;
  std::vector<std::int32_t> MovedList;
  std::vector<std::uint32_t> TriStamp, VertStamp;
  // Reused work arrays of the flow steps (fresh mesh-sized allocations cost page faults).
  std::vector<double> WorkTriangle, WorkH, WorkArea, WorkNormal, WorkTangent, WorkOffset,
    WorkGradient, WorkGradientNorm, WorkCross;
  std::vector<std::uint8_t> WorkActive;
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

  void Classify()
  {
    BuildVertexTriangles(C, VT);
    const std::size_t np = C.NumberOfPoints();
    Class.assign(np, Fixed);
    CurveA.assign(np, -1);
    CurveB.assign(np, -1);
    Patch.assign(np, -1);
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> patchIds;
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

  void Start()
  {
    X0 = C.Points;
    const std::size_t nt = C.NumberOfTriangles();
    N0.resize(3 * nt);
    double sum = 0;
    for (std::size_t t = 0; t < nt; ++t)
    {
      const std::int32_t* tri = &C.Triangles[3 * t];
      double e1[3], e2[3], e3[3], n[3];
      Sub(X(tri[1]), X(tri[0]), e1);
      Sub(X(tri[2]), X(tri[0]), e2);
      Sub(X(tri[2]), X(tri[1]), e3);
      Cross(e1, e2, n);
      const double len = Norm(n);
      for (int a = 0; a < 3; ++a)
        N0[3 * t + a] = len > 0 ? n[a] / len : 0;
      sum += std::min(Norm(e1), std::min(Norm(e2), Norm(e3)));
    }
    H = P.VoxelSize > 0 ? P.VoxelSize : (nt ? sum / nt : 1.0);
    if (!(H > 0))
      H = 1;
    R.VoxelSize = H;
    Pn = C.Points;
    Moved.assign(C.NumberOfPoints(), 0);
    TriStamp.assign(nt, 0);
    VertStamp.assign(C.NumberOfPoints(), 0);
    V0 = MaterialVolumes(C);
    FreeVolume.assign(V0.size(), false);
    FreeVolume[0] = true; // exterior
    for (const std::int32_t l : P.FreeVolumeLabels)
      if (l + 1 >= 0 && static_cast<std::size_t>(l + 1) < FreeVolume.size())
        FreeVolume[l + 1] = true;
  }

  // Step control: apply proposed positions Pn (for vertices flagged in `moved`): a move that
  // flips or collapses a triangle, or takes its smallest angle below the guard (and below its
  // current value), is halved twice, then rejected. Only triangles around vertices
  // changed in the previous round are re-checked. Returns the largest accepted move.
  // Start a batch of proposals: Pn holds current positions for the vertices to be proposed.
  void Propose(std::int32_t v, const double* p)
  {
    MarkMoved(v);
    std::copy_n(p, 3, &Pn[3 * static_cast<std::size_t>(v)]);
  }
  // List v among the moved vertices (once), its proposal being in Pn already.
  void MarkMoved(std::int32_t v)
  {
    if (!Moved[v])
    {
      Moved[v] = 1;
      MovedList.push_back(v);
    }
  }

  double Apply()
  {
    std::vector<std::uint8_t>& moved = Moved;
    const std::size_t np = C.NumberOfPoints();
    const double minArea2 = 1e-6 * H * H;
    const double maxD = P.MaximumDisplacement * H;
    std::vector<std::int32_t>& changed = WorkChanged;
    // Clamp every proposal to the displacement bound (in parallel: each vertex its own).
    ParallelFor(static_cast<std::int64_t>(MovedList.size()), 20000,
      [&](int, std::int64_t i0, std::int64_t i1) {
        for (std::int64_t i = i0; i < i1; ++i)
        {
          const std::size_t v = static_cast<std::size_t>(MovedList[static_cast<std::size_t>(i)]);
          double d[3];
          Sub(&Pn[3 * v], &X0[3 * v], d);
          const double len = Norm(d);
          if (len > maxD)
            for (int a = 0; a < 3; ++a)
              Pn[3 * v + a] = X0[3 * v + a] + d[a] * (maxD / len);
        }
      });
    changed.assign(MovedList.begin(), MovedList.end());
    // sin^2 of the smallest angle (opposite the shortest edge): |n|^2 / (l_b^2 l_c^2), n the
    // edge cross product and l_b, l_c the two longer edges. No square root, no division.
    const double sinGuard = std::sin(P.MinimumAngle * M_PI / 180.0);
    const double sin2Guard = sinGuard * sinGuard;
    auto sin2Ratio = [](const double* a, const double* b, const double* c, double n2, double& den) {
      double e0[3], e1[3], e2[3];
      Sub(b, a, e0);
      Sub(c, b, e1);
      Sub(a, c, e2);
      const double l0 = Dot(e0, e0), l1 = Dot(e1, e1), l2 = Dot(e2, e2);
      const double shortest = std::min(l0, std::min(l1, l2));
      den = shortest > 0 ? (l0 * l1 * l2) / shortest : 0.0; // product of the two longer
      return n2;
    };
    auto pn = [&](std::int32_t v) { return &Pn[3 * static_cast<std::size_t>(v)]; };
    auto badTriangle = [&](std::int32_t t) {
      const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
      double e1[3], e2[3], n[3];
      Sub(pn(tri[1]), pn(tri[0]), e1);
      Sub(pn(tri[2]), pn(tri[0]), e2);
      Cross(e1, e2, n);
      const double n2 = Dot(n, n);
      const double d = Dot(n, &N0[3 * static_cast<std::size_t>(t)]);
      if (n2 < minArea2 * minArea2 || d < 0 || d * d < 0.0025 * n2)
        return true; // collapsed, or flipped (> ~87 degrees) against its start
      if (P.MinimumAngle > 0)
      {
        double den = 0;
        sin2Ratio(pn(tri[0]), pn(tri[1]), pn(tri[2]), n2, den);
        if (n2 >= sin2Guard * den)
          return false; // smallest angle at or above the guard
        // Below the guard: bad only if worse than now (ratios compared without division).
        double f1[3], f2[3], m[3], den0 = 0;
        Sub(X(tri[1]), X(tri[0]), f1);
        Sub(X(tri[2]), X(tri[0]), f2);
        Cross(f1, f2, m);
        const double m2 = Dot(m, m);
        sin2Ratio(X(tri[0]), X(tri[1]), X(tri[2]), m2, den0);
        // A relative slack of 1e-6 lets the tiny volume-correction offsets through.
        return n2 * den0 < m2 * den * (1 - 1e-6);
      }
      return false;
    };
    std::vector<std::uint32_t>& vertStamp = VertStamp;
    std::vector<std::int32_t>& bad = WorkBad;
    for (std::uint32_t round = 1;; ++round)
    {
      const std::uint32_t stamp = ++Stamp;
      // Round 1, when most vertices moved: every triangle with a moved vertex, scanned in
      // parallel. Else the triangles around the vertices changed last round, in parallel over
      // those vertices, each triangle checked once: the first thread to stamp it checks it.
      // Which thread finds a bad triangle varies, the set of bad triangles does not, and what
      // follows depends only on that set (each bad vertex is halved or rejected on its own).
      const bool scanAll = round == 1 && changed.size() * 4 > np;
      const std::int64_t n = scanAll ? static_cast<std::int64_t>(C.NumberOfTriangles())
                                     : static_cast<std::int64_t>(changed.size());
      ++Rounds;
      const std::int64_t grain = scanAll ? 20000 : 4000;
      const int chunks = ParallelChunks(n, grain);
      std::vector<std::vector<std::int32_t>> found(chunks);
      std::vector<std::int64_t> checkedByChunk(chunks, 0);
      ParallelFor(n, grain, [&](int chunk, std::int64_t b, std::int64_t e) {
        std::int64_t checked = 0;
        for (std::int64_t q = b; q < e; ++q)
        {
          if (scanAll)
          {
            const std::int32_t t = static_cast<std::int32_t>(q);
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(q)];
            if (!(moved[tri[0]] | moved[tri[1]] | moved[tri[2]]))
              continue;
            ++checked;
            if (badTriangle(t))
              found[chunk].push_back(t);
            continue;
          }
          const std::int32_t v = changed[static_cast<std::size_t>(q)];
          for (std::int64_t r = VT.Offsets[v]; r < VT.Offsets[v + 1]; ++r)
          {
            const std::int32_t t = VT.Triangles[r];
            if (__atomic_exchange_n(&TriStamp[t], stamp, __ATOMIC_RELAXED) == stamp)
              continue; // claimed this round already (by this or another thread)
            ++checked;
            if (badTriangle(t))
              found[chunk].push_back(t);
          }
        }
        checkedByChunk[chunk] = checked;
      });
      for (const std::int64_t n : checkedByChunk)
        Checked += n;
      bad.clear();
      for (const auto& f : found)
        for (const std::int32_t t : f)
          for (int a = 0; a < 3; ++a)
          {
            const std::int32_t v = C.Triangles[3 * static_cast<std::size_t>(t) + a];
            if (moved[v] && vertStamp[v] != stamp)
            {
              vertStamp[v] = stamp;
              bad.push_back(v);
            }
          }
      if (bad.empty())
        break;
      // In vertex order, so that the next round walks the mesh arrays in order: a short list is
      // sorted, a long one read back from the stamps (a parallel scan).
      if (bad.size() < 8192)
        std::sort(bad.begin(), bad.end());
      else
      {
        const int scanChunks = ParallelChunks(static_cast<std::int64_t>(np), 65536);
        std::vector<std::vector<std::int32_t>> part(scanChunks);
        ParallelFor(static_cast<std::int64_t>(np), 65536, [&](int chunk, std::int64_t v0, std::int64_t v1) {
          for (std::int64_t v = v0; v < v1; ++v)
            if (vertStamp[static_cast<std::size_t>(v)] == stamp)
              part[chunk].push_back(static_cast<std::int32_t>(v));
        });
        bad.clear();
        for (const auto& q : part)
          bad.insert(bad.end(), q.begin(), q.end());
      }
      for (const std::int32_t v : bad)
      {
        double* p = &Pn[3 * static_cast<std::size_t>(v)];
        const double* x = X(v);
        if (round <= 2) // halve the move twice, then (round 3 on) reject it: rejections only shrink
        {
          for (int a = 0; a < 3; ++a)
            p[a] = x[a] + 0.5 * (p[a] - x[a]);
        }
        else
        {
          for (int a = 0; a < 3; ++a)
            p[a] = x[a];
          moved[v] = 0;
          ++R.RejectedMoves;
        }
      }
      changed.swap(bad);
    }
    // Commit the accepted moves (in parallel; the largest move is a maximum over chunks).
    const int chunks = ParallelChunks(static_cast<std::int64_t>(MovedList.size()), 20000);
    std::vector<double> maxByChunk(chunks, 0.0);
    ParallelFor(static_cast<std::int64_t>(MovedList.size()), 20000,
      [&](int chunk, std::int64_t i0, std::int64_t i1) {
        double m = 0;
        for (std::int64_t i = i0; i < i1; ++i)
        {
          const std::size_t v = static_cast<std::size_t>(MovedList[static_cast<std::size_t>(i)]);
          if (moved[v])
          {
            double d[3];
            Sub(&Pn[3 * v], &C.Points[3 * v], d);
            m = std::max(m, Norm(d));
            for (int a = 0; a < 3; ++a)
              C.Points[3 * v + a] = Pn[3 * v + a];
          }
          moved[v] = 0;
          std::copy_n(&C.Points[3 * v], 3, &Pn[3 * v]);
        }
        maxByChunk[chunk] = m;
      });
    const double maxMove = *std::max_element(maxByChunk.begin(), maxByChunk.end());
    MovedList.clear();
    return maxMove;
  }

  // Free the surface step's work arrays (about 60 bytes per triangle and 70 per vertex)
  // before the end phase, so the intersection search reuses their memory instead of new pages.
  void ReleaseStepArrays()
  {
    for (std::vector<double>* w : { &WorkTriangle, &WorkH, &WorkArea, &WorkNormal, &WorkTangent })
      std::vector<double>().swap(*w);
    std::vector<std::uint8_t>().swap(WorkActive);
  }

  // Junction curves first: propose the 0.2/0.6/0.2 averages and expose them (in C.Points) to
  // the patch interiors' step; Step() restores the start positions before the step control.
  std::vector<double> CurveStart;
  void CurveStep()
  {
    CurveStart.resize(3 * CurveVertices.size());
    for (std::size_t c = 0; c < CurveVertices.size(); ++c)
    {
      const std::int32_t v = CurveVertices[c];
      const double* a = X(CurveA[v]);
      const double* b = X(CurveB[v]);
      const double* x = X(v);
      double q[3];
      for (int k = 0; k < 3; ++k)
        q[k] = x[k] + P.CurveSmoothing * (0.2 * a[k] + 0.2 * b[k] - 0.4 * x[k]);
      Propose(v, q);
    }
    for (std::size_t c = 0; c < CurveVertices.size(); ++c)
    {
      double* x = &C.Points[3 * static_cast<std::size_t>(CurveVertices[c])];
      std::copy_n(x, 3, &CurveStart[3 * c]);
      std::copy_n(&Pn[3 * static_cast<std::size_t>(CurveVertices[c])], 3, x);
    }
  }

  // One iteration: curves, then patch interiors (seeing the new curves), one step control.
  double Step()
  {
    const auto t0 = std::chrono::steady_clock::now();
    CurveStep();
    SurfaceStep();
    for (std::size_t c = 0; c < CurveVertices.size(); ++c)
      std::copy_n(&CurveStart[3 * c], 3, &C.Points[3 * static_cast<std::size_t>(CurveVertices[c])]);
    const auto t1 = std::chrono::steady_clock::now();
    const double m = Apply();
    const auto t2 = std::chrono::steady_clock::now();
    ProposeSeconds += std::chrono::duration<double>(t1 - t0).count();
    ApplySeconds += std::chrono::duration<double>(t2 - t1).count();
    return m;
  }

  void SurfaceStep()
  {
    const std::size_t np = C.NumberOfPoints();
    std::vector<double>& Hc = WorkH;
    std::vector<double>& area = WorkArea;
    std::vector<double>& normal = WorkNormal;
    std::vector<double>& tang = WorkTangent;
    // Sized once; pass 1 writes every entry (zeros where nothing moves), so no clearing pass.
    Hc.resize(np);
    area.resize(np);
    normal.resize(3 * np);
    tang.resize(3 * np);
    // Pass 0, per triangle (a, b, c): n = (b - a) x (c - a), |n| (twice the area) and the
    // cotangents at a, b, c (clamped to [0, 5]), computed once instead of once per corner.
    const std::size_t nt = C.NumberOfTriangles();
    std::vector<double>& tri7 = WorkTriangle; // n[3], |n|, cot[3]
    tri7.resize(7 * nt);
    ParallelFor(static_cast<std::int64_t>(nt), 20000, [&](int, std::int64_t t0, std::int64_t t1) {
      for (std::int64_t t = t0; t < t1; ++t)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        const double* xa = X(tri[0]);
        const double* xb = X(tri[1]);
        const double* xc = X(tri[2]);
        double ab[3], ac[3], bc[3], n[3];
        Sub(xb, xa, ab);
        Sub(xc, xa, ac);
        Sub(xc, xb, bc);
        Cross(ab, ac, n);
        const double a2 = Norm(n);
        double* o = &tri7[7 * static_cast<std::size_t>(t)];
        o[0] = n[0];
        o[1] = n[1];
        o[2] = n[2];
        o[3] = a2;
        if (a2 <= 0)
        {
          o[4] = o[5] = o[6] = 0;
          continue;
        }
        auto clampCot = [](double x) { return std::min(5.0, std::max(0.0, x)); };
        o[4] = clampCot(Dot(ab, ac) / a2);  // at a: (b - a) . (c - a)
        o[5] = clampCot(-Dot(ab, bc) / a2); // at b: (a - b) . (c - b)
        o[6] = clampCot(Dot(ac, bc) / a2);  // at c: (a - c) . (b - c)
      }
    });
    // Pass 1: area, normal, mean curvature (cotangent Laplacian of the position), centroid.
    ParallelFor(static_cast<std::int64_t>(np), 10000, [&](int, std::int64_t v0, std::int64_t v1) {
    for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
    {
      Hc[v] = area[v] = 0;
      std::fill_n(&normal[3 * v], 3, 0.0);
      std::fill_n(&tang[3 * v], 3, 0.0);
      if (Class[v] != Surface)
        continue;
      double K[3] = { 0, 0, 0 }, n[3] = { 0, 0, 0 }, cen[3] = { 0, 0, 0 }, A = 0;
      const std::int64_t b = VT.Offsets[v], e = VT.Offsets[v + 1];
      for (std::int64_t q = b; q < e; ++q)
      {
        const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
        const std::int32_t* tri = &C.Triangles[3 * t];
        const int s = tri[0] == static_cast<std::int32_t>(v) ? 0 : (tri[1] == static_cast<std::int32_t>(v) ? 1 : 2);
        const double* xi = X(tri[s]);
        const double* xj = X(tri[(s + 1) % 3]);
        const double* xk = X(tri[(s + 2) % 3]);
        const double* o = &tri7[7 * t];
        double eij[3], eik[3];
        Sub(xj, xi, eij);
        Sub(xk, xi, eik);
        for (int k = 0; k < 3; ++k)
        {
          n[k] += 0.5 * o[k];
          cen[k] += 0.5 * (xj[k] + xk[k]);
        }
        A += 0.5 * o[3];
        const double cotJ = o[4 + (s + 1) % 3], cotK = o[4 + (s + 2) % 3];
        for (int k = 0; k < 3; ++k)
          K[k] += 0.5 * cotK * eij[k] + 0.5 * cotJ * eik[k];
      }
      const double nl = Norm(n);
      if (nl <= 0 || A <= 0)
        continue;
      const double Ai = A / 3.0;
      for (int k = 0; k < 3; ++k)
      {
        n[k] /= nl;
        normal[3 * v + k] = n[k];
        cen[k] = cen[k] / static_cast<double>(e - b) - X(static_cast<std::int32_t>(v))[k];
      }
      area[v] = Ai;
      Hc[v] = -0.5 * Dot(K, n) / Ai;
      const double cn = Dot(cen, n);
      for (int k = 0; k < 3; ++k)
        tang[3 * v + k] = cen[k] - cn * n[k];
    }
    });
    // Pass 2: Laplace-Beltrami of H (insulating patch boundary), forward Euler step.
    const double dt = P.TimeStep * H * H * H * H;
    const double maxNormal = 0.25 * H;
    std::vector<double>& delta = normal; // reused: per-vertex displacement after pass 2
    std::vector<std::uint8_t>& active = WorkActive;
    active.resize(np);
    ParallelFor(static_cast<std::int64_t>(np), 10000, [&](int, std::int64_t v0, std::int64_t v1) {
    for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
    {
      active[v] = 0;
      if (Class[v] != Surface || area[v] <= 0)
        continue;
      double lap = 0;
      const std::int64_t b = VT.Offsets[v], e = VT.Offsets[v + 1];
      for (std::int64_t q = b; q < e; ++q)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q])];
        const int s = tri[0] == static_cast<std::int32_t>(v) ? 0 : (tri[1] == static_cast<std::int32_t>(v) ? 1 : 2);
        const std::int32_t j = tri[(s + 1) % 3], k = tri[(s + 2) % 3];
        const double* o = &tri7[7 * static_cast<std::size_t>(VT.Triangles[q])];
        const double cotJ = o[4 + (s + 1) % 3], cotK = o[4 + (s + 2) % 3];
        const double hj = Class[j] == Surface ? Hc[j] : Hc[v];
        const double hk = Class[k] == Surface ? Hc[k] : Hc[v];
        lap += 0.5 * cotK * (hj - Hc[v]) + 0.5 * cotJ * (hk - Hc[v]);
      }
      lap /= area[v];
      const double step = std::max(-maxNormal, std::min(maxNormal, dt * lap));
      for (int k = 0; k < 3; ++k)
        delta[3 * v + k] = step * normal[3 * v + k] + P.TangentialWeight * tang[3 * v + k];
      active[v] = 1;
    }
    });
    // The volume correction rides along with the flow step (one step control for both).
    std::vector<double>& offset = WorkOffset;
    // Pass 0's cross products are the volume gradient's too (same positions, same formula).
    const bool correct = P.PreserveVolume && ComputeCorrection(offset, tri7.data(), 7);
    // Proposals in parallel (each vertex its own), then the list of moved vertices in order.
    ParallelFor(static_cast<std::int64_t>(np), 20000, [&](int, std::int64_t v0, std::int64_t v1) {
      for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        if (active[v])
          for (int k = 0; k < 3; ++k)
            Pn[3 * v + k] = C.Points[3 * v + k] + delta[3 * v + k] + (correct ? offset[3 * v + k] : 0.0);
    });
    for (std::size_t v = 0; v < np; ++v)
      if (active[v])
        MarkMoved(static_cast<std::int32_t>(v));
  }

  // Per-material volume correction by normal offsets of the patch interiors: fills `offset`
  // (3 per vertex, surface vertices only) so that every kept material regains its start
  // volume to first order. Returns false when all volumes are already within 1e-10.
  // `crosses` (stride doubles apart) holds each triangle's (b - a) x (c - a) at the current
  // positions when the caller has them; else (nullptr) they are computed here.
  bool ComputeCorrection(
    std::vector<double>& offset, const double* crosses = nullptr, std::size_t stride = 3)
  {
    const std::size_t np = C.NumberOfPoints(), nl = V0.size();
    offset.resize(3 * np); // every entry written below when the correction is needed
    {
      const std::vector<double> V = MaterialVolumes(C);
      std::vector<double> err(nl, 0.0);
      double worst = 0;
      for (std::size_t l = 0; l < nl; ++l)
      {
        if (FreeVolume[l] || V0[l] == 0)
          continue;
        err[l] = V0[l] - V[l];
        worst = std::max(worst, std::fabs(err[l]) / std::fabs(V0[l]));
      }
      if (worst < 1e-10)
        return false;
      // Volume gradients g_v (inner side) and patch weights G.
      // Per-triangle cross products, then per-vertex sums over the incident triangles in
      // ascending order (both in parallel; the sums are the same for every thread count).
      std::vector<double>& g = WorkGradient;
      g.resize(3 * np);
      std::vector<double> G(Patches.size(), 0.0);
      std::vector<double>& gradientNorm = WorkGradientNorm;
      gradientNorm.resize(np);
      if (!crosses)
      {
        const std::size_t nt = C.NumberOfTriangles();
        std::vector<double>& cross = WorkCross;
        cross.resize(3 * nt);
        ParallelFor(static_cast<std::int64_t>(nt), 20000, [&](int, std::int64_t t0, std::int64_t t1) {
          for (std::int64_t t = t0; t < t1; ++t)
          {
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
            double e1[3], e2[3];
            Sub(X(tri[1]), X(tri[0]), e1);
            Sub(X(tri[2]), X(tri[0]), e2);
            Cross(e1, e2, &cross[3 * static_cast<std::size_t>(t)]);
          }
        });
        crosses = cross.data();
        stride = 3;
      }
      ParallelFor(static_cast<std::int64_t>(np), 20000, [&](int, std::int64_t v0, std::int64_t v1) {
        for (std::int64_t v = v0; v < v1; ++v)
        {
          double* gv = &g[3 * static_cast<std::size_t>(v)];
          gv[0] = gv[1] = gv[2] = 0;
          gradientNorm[static_cast<std::size_t>(v)] = 0;
          if (Class[v] != Surface)
            continue;
          for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
          {
            const double* c = &crosses[stride * static_cast<std::size_t>(VT.Triangles[q])];
            for (int k = 0; k < 3; ++k)
              gv[k] += c[k] / 6.0;
          }
          gradientNorm[static_cast<std::size_t>(v)] = Norm(gv);
        }
      });
      // Patch weights: sums in vertex order (sequential: the same bits for any thread count).
      for (std::size_t v = 0; v < np; ++v)
        if (Class[v] == Surface)
          G[Patch[v]] += gradientNorm[v];
      // Solve L p = err over the kept labels (free labels grounded at 0) with Jacobi-CG.
      auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
        std::fill(y.begin(), y.end(), 0.0);
        for (std::size_t q = 0; q < Patches.size(); ++q)
        {
          const std::size_t a = Patches[q].first + 1, b = Patches[q].second + 1;
          const double xa = FreeVolume[a] ? 0 : x[a], xb = FreeVolume[b] ? 0 : x[b];
          const double f = G[q] * (xa - xb);
          y[a] += f;
          y[b] -= f;
        }
        for (std::size_t l = 0; l < nl; ++l)
          if (FreeVolume[l])
            y[l] = 0;
      };
      std::vector<double> diag(nl, 0.0);
      for (std::size_t q = 0; q < Patches.size(); ++q)
      {
        diag[Patches[q].first + 1] += G[q];
        diag[Patches[q].second + 1] += G[q];
      }
      std::vector<double> x(nl, 0.0), r(err), z(nl), pdir(nl), Ap(nl);
      for (std::size_t l = 0; l < nl; ++l)
        z[l] = diag[l] > 0 && !FreeVolume[l] ? r[l] / diag[l] : 0;
      pdir = z;
      double rz = 0;
      for (std::size_t l = 0; l < nl; ++l)
        rz += r[l] * z[l];
      const double r0 = std::sqrt(std::max(rz, 0.0));
      for (int it = 0; it < 1000 && rz > 0; ++it)
      {
        apply(pdir, Ap);
        double pAp = 0;
        for (std::size_t l = 0; l < nl; ++l)
          pAp += pdir[l] * Ap[l];
        if (!(pAp > 0))
          break;
        const double alpha = rz / pAp;
        double rzNew = 0;
        for (std::size_t l = 0; l < nl; ++l)
        {
          x[l] += alpha * pdir[l];
          r[l] -= alpha * Ap[l];
          z[l] = diag[l] > 0 && !FreeVolume[l] ? r[l] / diag[l] : 0;
          rzNew += r[l] * z[l];
        }
        if (std::sqrt(std::max(rzNew, 0.0)) < 1e-13 * r0)
          break;
        for (std::size_t l = 0; l < nl; ++l)
          pdir[l] = z[l] + (rzNew / rz) * pdir[l];
        rz = rzNew;
      }
      ParallelFor(static_cast<std::int64_t>(np), 20000, [&](int, std::int64_t v0, std::int64_t v1) {
        for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        {
          std::fill_n(&offset[3 * v], 3, 0.0);
          if (Class[v] != Surface)
            continue;
          const std::size_t a = Patches[Patch[v]].first + 1, b = Patches[Patch[v]].second + 1;
          const double s = (FreeVolume[a] ? 0 : x[a]) - (FreeVolume[b] ? 0 : x[b]);
          const double gl = gradientNorm[v];
          if (gl <= 0 || s == 0)
            continue;
          for (int k = 0; k < 3; ++k)
            offset[3 * v + k] = s * g[3 * v + k] / gl;
        }
      });
    }
    return true;
  }

  // Correct until every kept volume is within 1e-10 (relative) or `passes` passes: vertices the
  // step control holds back leave part of the error to the next pass.
  void CorrectVolumes(int passes)
  {
    std::vector<double> offset;
    for (int pass = 0; pass < passes; ++pass)
    {
      if (!ComputeCorrection(offset))
        return;
      for (std::size_t v = 0; v < C.NumberOfPoints(); ++v)
      {
        if (Class[v] != Surface)
          continue;
        double q[3];
        for (int k = 0; k < 3; ++k)
          q[k] = C.Points[3 * v + k] + offset[3 * v + k];
        Propose(static_cast<std::int32_t>(v), q);
      }
      Apply();
    }
  }

  // Last resort for the volume guarantee: when a kept material is still off by more than
  // `tolerance` (its patches have too few movable vertices), blend the vertices of the
  // offending materials back toward their start, X0 + a (X - X0), with the largest a that
  // keeps every kept material within the tolerance (bisection). At a = 0 those materials are
  // exact; a neighbour pushed out of tolerance joins the set, so this ends, at worst with
  // every vertex at its start. Returns true when positions changed.
  bool EnforceVolumeTolerance(double tolerance)
  {
    const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
    auto worstError = [&](std::vector<std::uint8_t>* badLabels) {
      const std::vector<double> V = MaterialVolumes(C);
      double worst = 0;
      for (std::size_t l = 0; l < V.size(); ++l)
      {
        if (FreeVolume[l] || V0[l] == 0)
          continue;
        const double e = std::fabs(V[l] - V0[l]) / std::fabs(V0[l]);
        worst = std::max(worst, e);
        if (badLabels && e > tolerance)
          (*badLabels)[l] = 1;
      }
      return worst;
    };
    std::vector<std::uint8_t> badLabels(V0.size(), 0), inSet(np, 0);
    if (worstError(&badLabels) <= tolerance)
      return false;
    const std::vector<double> end = C.Points;
    for (int expansion = 0; expansion < 1000; ++expansion)
    {
      for (std::size_t t = 0; t < nt; ++t)
        if (badLabels[C.Inner[t] + 1] || badLabels[C.Outer[t] + 1])
          for (int a = 0; a < 3; ++a)
            inSet[C.Triangles[3 * t + a]] = 1;
      auto place = [&](double alpha) {
        for (std::size_t v = 0; v < np; ++v)
          if (inSet[v])
            for (int k = 0; k < 3; ++k)
              C.Points[3 * v + k] = X0[3 * v + k] + alpha * (end[3 * v + k] - X0[3 * v + k]);
      };
      place(0.0);
      std::vector<std::uint8_t> newBad(V0.size(), 0);
      if (worstError(&newBad) > tolerance)
      {
        bool grew = false;
        for (std::size_t l = 0; l < V0.size(); ++l)
          if (newBad[l] && !badLabels[l])
            badLabels[l] = 1, grew = true;
        if (grew)
          continue; // a neighbour left the tolerance: take it in as well
      }
      double lo = 0, hi = 1;
      for (int it = 0; it < 30; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        place(mid);
        (worstError(nullptr) <= tolerance ? lo : hi) = mid;
      }
      place(lo);
      ++R.VolumeFallbacks;
      return true;
    }
    return true;
  }

  // Pull vertices of intersecting triangles back toward their start until none intersect.
  void RepairIntersections()
  {
    const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
    std::vector<std::uint8_t> only;
    bool first = true;
    for (int round = 0; round < 1000; ++round)
    {
      const auto t0 = std::chrono::steady_clock::now();
      const auto pairs =
        FindIntersectingTriangles(C.Points, C.Triangles, H, first ? nullptr : &only);
      first = false;
      R.RemainingIntersections = static_cast<std::int64_t>(pairs.size());
      if (std::getenv("MM_FLOW_TIMING"))
        std::fprintf(stderr, "flow: intersection repair round %d: %zu pairs, %.3f s\n", round,
          pairs.size(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (pairs.empty())
        return;
      std::vector<std::uint8_t> mark(np, 0);
      for (const auto& pr : pairs)
        for (const std::int32_t t : { pr.first, pr.second })
          for (int a = 0; a < 3; ++a)
            mark[C.Triangles[3 * static_cast<std::size_t>(t) + a]] = 1;
      bool reverted = false;
      for (std::size_t v = 0; v < np; ++v)
      {
        if (!mark[v])
          continue;
        reverted = reverted || C.Points[3 * v] != X0[3 * v] || C.Points[3 * v + 1] != X0[3 * v + 1] ||
          C.Points[3 * v + 2] != X0[3 * v + 2];
        ++R.IntersectionRepairs;
        const double f = round < 4 ? 0.5 : 0.0;
        for (int k = 0; k < 3; ++k)
          C.Points[3 * v + k] = X0[3 * v + k] + f * (C.Points[3 * v + k] - X0[3 * v + k]);
      }
      if (!reverted)
        return; // the pairs left intersect at the start positions: nothing to pull back
      only.assign(nt, 0);
      for (std::size_t t = 0; t < nt; ++t)
        for (int a = 0; a < 3; ++a)
          only[t] = only[t] || mark[C.Triangles[3 * t + a]];
    }
  }
};
} // namespace

FlowResult RunGeometricFlow(InterfaceComplex& c, const FlowParameters& p, const ProgressFunction& progress)
{
  FlowResult r;
  if (c.NumberOfTriangles() == 0)
    return r;
  // MM_FLOW_TIMING=1 prints the time of each phase to stderr (for benchmarks).
  const bool timing = std::getenv("MM_FLOW_TIMING") != nullptr;
  auto clock0 = std::chrono::steady_clock::now();
  double tCurve = 0, tSurface = 0, tVolume = 0;
  auto lap = [&]() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - clock0).count();
    clock0 = now;
    return s;
  };
  Flow f(c, p, r);
  f.Classify();
  f.Start();
  const double tSetup = lap();
  const int n = std::max(0, p.NumberOfIterations);
  for (int it = 0; it < n; ++it)
  {
    if (!ReportProgress(progress, 0.9 * it / std::max(1, n)))
    {
      r.Aborted = true;
      return r;
    }
    const double m1 = f.Step();
    const double m2 = 0;
    tSurface += lap();
    tVolume += lap();
    r.Iterations = it + 1;
    if (std::max(m1, m2) < p.ConvergenceTolerance * f.H)
      break;
  }
  // The volume correction first, then the intersection repair: the correction moves whole
  // patches along their normals and can make crossings, so the repair must see its result.
  // Only when the repair moved vertices (which changes volumes) is the pair run again.
  ReportProgress(progress, 0.92);
  f.ReleaseStepArrays();
  if (p.PreserveVolume)
    f.CorrectVolumes(30);
  if (p.PreventIntersections)
    f.RepairIntersections();
  if (p.PreserveVolume)
  {
    if (p.PreventIntersections && r.IntersectionRepairs > 0)
    {
      f.CorrectVolumes(30);
      f.RepairIntersections();
    }
    // The guarantee: every kept volume within 0.1 %, blending back where the flow could not.
    for (int round = 0; round < 3 && f.EnforceVolumeTolerance(1e-3); ++round)
      if (p.PreventIntersections)
        f.RepairIntersections();
  }
  const double tEnd = lap();
  if (timing)
    std::fprintf(stderr,
      "flow: setup %.3f curve %.3f surface %.3f volume %.3f end %.3f s; step control %lld "
      "rounds, %lld triangle checks; propose %.3f s, step control %.3f s\n",
      tSetup, tCurve, tSurface, tVolume, tEnd, static_cast<long long>(f.Rounds),
      static_cast<long long>(f.Checked), f.ProposeSeconds, f.ApplySeconds);
  // Final figures.
  const std::vector<double> V = MaterialVolumes(c);
  for (std::size_t l = 0; l < V.size(); ++l)
    if (!f.FreeVolume[l] && f.V0[l] != 0)
      r.MaximumRelativeVolumeError =
        std::max(r.MaximumRelativeVolumeError, std::fabs(V[l] - f.V0[l]) / std::fabs(f.V0[l]));
  for (std::size_t v = 0; v < c.NumberOfPoints(); ++v)
  {
    double d[3];
    Sub(&c.Points[3 * v], &f.X0[3 * v], d);
    r.MaximumDisplacement = std::max(r.MaximumDisplacement, Norm(d) / f.H);
  }
  ReportProgress(progress, 1.0);
  return r;
}

} // namespace mm
