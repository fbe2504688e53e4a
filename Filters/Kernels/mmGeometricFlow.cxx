// SPDX-License-Identifier: BSD-3-Clause
#include "mmGeometricFlow.h"

#include "mmImplicitFairing.h"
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
  std::vector<double> WorkOffset, WorkGradient, WorkGradientNorm, WorkCross, WorkTangent;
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

  // The voxel band: world = A u + t (u lattice coordinates, A the lattice axes); each vertex
  // stays in the box |u - u0| <= BandHalfWidth (per lattice axis) around its start u0.
  double A[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, Ainv[3][3] = {}, T[3] = { 0, 0, 0 };
  bool Band = false;
  void SetUpBand()
  {
    const double sinGuard = std::sin(P.MinimumAngle * M_PI / 180.0);
    Sin2Guard = sinGuard * sinGuard;
    Band = P.BandHalfWidth > 0;
    if (P.HasLattice)
      for (int r = 0; r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
          A[r][c] = P.Lattice.M[r][c];
        T[r] = P.Lattice.M[r][3];
      }
    else
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          A[r][c] = r == c ? H : 0.0;
    const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
      A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
      A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    if (!(std::fabs(det) > 0) || !std::isfinite(det))
    {
      Band = false;
      return;
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
      {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        Ainv[r][c] = (A[r1][c1] * A[r2][c2] - A[r1][c2] * A[r2][c1]) / det;
      }
  }
  void ToLattice(const double* x, double* u) const
  {
    const double d[3] = { x[0] - T[0], x[1] - T[1], x[2] - T[2] };
    for (int r = 0; r < 3; ++r)
      u[r] = Ainv[r][0] * d[0] + Ainv[r][1] * d[1] + Ainv[r][2] * d[2];
  }
  // Bring proposal p of vertex v (at x now, inside its band) into the band. Dir[v] splits the
  // move: for a surface vertex its normal (the part to keep), for a curve vertex the curve's
  // tangent (the part to drop). The other part is shortened first, so that a vertex held by its
  // box keeps its place across the surface and gives up sliding along it.
  std::vector<double> Dir;
  void ClampToBand(std::size_t v, double* p) const
  {
    if (!Band)
      return;
    double u[3], u0[3];
    ToLattice(p, u);
    ToLattice(&X0[3 * v], u0);
    const double w = P.BandHalfWidth;
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && u[a] >= u0[a] - w && u[a] <= u0[a] + w;
    if (inside)
      return;
    const double* x = &C.Points[3 * v];
    const double* n = &Dir[3 * v];
    double d[3], keep[3], rest[3];
    Sub(p, x, d);
    const double dn = Dot(d, n);
    for (int k = 0; k < 3; ++k)
    {
      const double along = dn * n[k];
      keep[k] = Class[v] == Curve ? d[k] - along : along;
      rest[k] = d[k] - keep[k];
    }
    // Largest s in [0, 1] with ub + s * dl inside the box (ub inside), per lattice axis.
    auto reach = [&](const double* ub, const double* dWorld) {
      double dl[3];
      for (int r = 0; r < 3; ++r)
        dl[r] = Ainv[r][0] * dWorld[0] + Ainv[r][1] * dWorld[1] + Ainv[r][2] * dWorld[2];
      double s = 1;
      for (int a = 0; a < 3; ++a)
      {
        if (dl[a] > 0)
          s = std::min(s, (u0[a] + w - ub[a]) / dl[a]);
        else if (dl[a] < 0)
          s = std::min(s, (u0[a] - w - ub[a]) / dl[a]);
      }
      return std::max(0.0, s);
    };
    double ux[3];
    ToLattice(x, ux);
    const double s1 = reach(ux, keep);
    double q[3];
    if (s1 < 1)
      for (int k = 0; k < 3; ++k)
        q[k] = x[k] + s1 * keep[k];
    else
    {
      double ub[3], kl[3];
      for (int r = 0; r < 3; ++r)
        kl[r] = Ainv[r][0] * keep[0] + Ainv[r][1] * keep[1] + Ainv[r][2] * keep[2];
      for (int a = 0; a < 3; ++a)
        ub[a] = ux[a] + kl[a];
      const double s2 = reach(ub, rest);
      for (int k = 0; k < 3; ++k)
        q[k] = x[k] + keep[k] + s2 * rest[k];
    }
    // Rounding (or a start outside the box): the nearest point of the box.
    ToLattice(q, u);
    for (int a = 0; a < 3; ++a)
      u[a] = std::min(u0[a] + w, std::max(u0[a] - w, u[a]));
    for (int r = 0; r < 3; ++r)
      p[r] = A[r][0] * u[0] + A[r][1] * u[1] + A[r][2] * u[2] + T[r];
  }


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

  // Product of the squared lengths of a triangle's two longer edges: the smallest angle's sine
  // squared is |n|^2 / that (n the edge cross product), compared without roots or divisions.
  static double LongerEdgesProduct(const double* a, const double* b, const double* c)
  {
    double e0[3], e1[3], e2[3];
    Sub(b, a, e0);
    Sub(c, b, e1);
    Sub(a, c, e2);
    const double l0 = Dot(e0, e0), l1 = Dot(e1, e1), l2 = Dot(e2, e2);
    const double shortest = std::min(l0, std::min(l1, l2));
    return shortest > 0 ? (l0 * l1 * l2) / shortest : 0.0;
  }
  // Triangle t at positions `pts` is bad when it collapsed, flipped (> ~87 degrees) against its
  // start normal, or has its smallest angle below the guard and below its value at `ref` (the
  // start, X0) less the relative `slack`; a triangle at or above the guard at `ref` is bad as
  // soon as it is below the guard.
  bool TriangleBad(const std::vector<double>& pts, const std::vector<double>& ref, std::int32_t t,
    double slack = 1e-6) const
  {
    const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
    auto at = [&](const std::vector<double>& q, int a) { return &q[3 * static_cast<std::size_t>(tri[a])]; };
    double e1[3], e2[3], n[3];
    Sub(at(pts, 1), at(pts, 0), e1);
    Sub(at(pts, 2), at(pts, 0), e2);
    Cross(e1, e2, n);
    const double n2 = Dot(n, n);
    const double d = Dot(n, &N0[3 * static_cast<std::size_t>(t)]);
    const double minArea2 = 1e-6 * H * H;
    if (n2 < minArea2 * minArea2 || d < 0 || d * d < 0.0025 * n2)
      return true;
    if (!(P.MinimumAngle > 0))
      return false;
    const double den = LongerEdgesProduct(at(pts, 0), at(pts, 1), at(pts, 2));
    if (n2 >= Sin2Guard * den)
      return false; // smallest angle at or above the guard
    double f1[3], f2[3], m[3];
    Sub(at(ref, 1), at(ref, 0), f1);
    Sub(at(ref, 2), at(ref, 0), f2);
    Cross(f1, f2, m);
    const double m2 = Dot(m, m);
    const double den0 = LongerEdgesProduct(at(ref, 0), at(ref, 1), at(ref, 2));
    if (m2 >= Sin2Guard * den0)
      return true; // would cross the guard from above: never
    // Below the guard at ref already (anisotropic voxels, a generic input): bad only if worse
    // than at ref by more than the slack.
    return n2 * den0 < m2 * den * (1 - slack);
  }
  double Sin2Guard = 0;
  // A triangle below the guard at its start may lose this share of its smallest angle's sine
  // squared (so that the volume correction can move it); measured against the start, so the
  // share never accumulates. Triangles at or above the guard at the start never go below it.
  static constexpr double QualitySlack = 1e-3;

  double Apply()
  {
    std::vector<std::uint8_t>& moved = Moved;
    const std::size_t np = C.NumberOfPoints();
    const double maxD = P.MaximumDisplacement * H;
    std::vector<std::int32_t>& changed = WorkChanged;
    // Clamp every proposal to its voxel band (the box around its start corner, in lattice
    // coordinates) and to the displacement bound, in parallel: each vertex its own.
    ParallelFor(static_cast<std::int64_t>(MovedList.size()), 20000,
      [&](int, std::int64_t i0, std::int64_t i1) {
        for (std::int64_t i = i0; i < i1; ++i)
        {
          const std::size_t v = static_cast<std::size_t>(MovedList[static_cast<std::size_t>(i)]);
          ClampToBand(v, &Pn[3 * v]);
          double d[3];
          Sub(&Pn[3 * v], &X0[3 * v], d);
          const double len = Norm(d);
          if (len > maxD)
            for (int a = 0; a < 3; ++a)
              Pn[3 * v + a] = X0[3 * v + a] + d[a] * (maxD / len);
        }
      });
    changed.assign(MovedList.begin(), MovedList.end());
    auto badTriangle = [&](std::int32_t t) { return TriangleBad(Pn, X0, t, QualitySlack); };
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

  // The fairing graphs (built once): junction curves (rows: curve vertices, neighbours: their
  // two curve neighbours) and patch interiors (rows: surface vertices, neighbours: every vertex
  // sharing an edge with them; curve and fixed vertices are the patches' fixed boundary).
  FairingGraph CurveGraph, SurfaceGraph;
  void BuildGraphs()
  {
    const std::size_t np = C.NumberOfPoints();
    CurveGraph.Rows = CurveVertices;
    CurveGraph.Offsets.assign(1, 0);
    for (const std::int32_t v : CurveVertices)
    {
      CurveGraph.Neighbours.push_back(CurveA[v]);
      CurveGraph.Neighbours.push_back(CurveB[v]);
      CurveGraph.Offsets.push_back(static_cast<std::int64_t>(CurveGraph.Neighbours.size()));
    }
    SurfaceGraph.Offsets.assign(1, 0);
    std::vector<std::int32_t> nbrs;
    for (std::size_t v = 0; v < np; ++v)
    {
      if (Class[v] != Surface)
        continue;
      nbrs.clear();
      for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        for (int a = 0; a < 3; ++a)
        {
          const std::int32_t u = C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q]) + a];
          if (u != static_cast<std::int32_t>(v))
            nbrs.push_back(u);
        }
      std::sort(nbrs.begin(), nbrs.end());
      nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
      SurfaceGraph.Rows.push_back(static_cast<std::int32_t>(v));
      SurfaceGraph.Neighbours.insert(SurfaceGraph.Neighbours.end(), nbrs.begin(), nbrs.end());
      SurfaceGraph.Offsets.push_back(static_cast<std::int64_t>(SurfaceGraph.Neighbours.size()));
    }
  }

  // Cotangent weights (clamped to [0, 5], half per triangle) and vertex areas (a third of
  // each incident triangle's) of the patch interiors at the current positions.
  std::vector<double> TriangleCot;
  void UpdateSurfaceWeights()
  {
    const std::size_t nt = C.NumberOfTriangles();
    TriangleCot.resize(4 * nt);
    ParallelFor(static_cast<std::int64_t>(nt), 20000, [&](int, std::int64_t t0, std::int64_t t1) {
      for (std::int64_t t = t0; t < t1; ++t)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        double ab[3], ac[3], bc[3], n[3];
        Sub(X(tri[1]), X(tri[0]), ab);
        Sub(X(tri[2]), X(tri[0]), ac);
        Sub(X(tri[2]), X(tri[1]), bc);
        Cross(ab, ac, n);
        const double a2 = Norm(n);
        double* o = &TriangleCot[4 * static_cast<std::size_t>(t)];
        auto clampCot = [](double x) { return std::min(5.0, std::max(0.0, x)); };
        o[0] = a2 > 0 ? clampCot(Dot(ab, ac) / a2) : 0.0;
        o[1] = a2 > 0 ? clampCot(-Dot(ab, bc) / a2) : 0.0;
        o[2] = a2 > 0 ? clampCot(Dot(ac, bc) / a2) : 0.0;
        o[3] = 0.5 * a2;
      }
    });
    FairingGraph& g = SurfaceGraph;
    g.Weights.resize(g.Neighbours.size());
    g.Mass.resize(g.Rows.size());
    ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 10000, [&](int, std::int64_t r0, std::int64_t r1) {
      for (std::int64_t r = r0; r < r1; ++r)
      {
        const std::int32_t v = g.Rows[static_cast<std::size_t>(r)];
        const std::int64_t q0 = g.Offsets[static_cast<std::size_t>(r)], q1 = g.Offsets[static_cast<std::size_t>(r) + 1];
        std::fill(g.Weights.begin() + q0, g.Weights.begin() + q1, 0.0);
        double area = 0;
        auto add = [&](std::int32_t u, double w) {
          for (std::int64_t q = q0; q < q1; ++q)
            if (g.Neighbours[static_cast<std::size_t>(q)] == u)
            {
              g.Weights[static_cast<std::size_t>(q)] += w;
              return;
            }
        };
        for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        {
          const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
          const std::int32_t* tri = &C.Triangles[3 * t];
          const int s = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
          const int j = (s + 1) % 3, k = (s + 2) % 3;
          add(tri[j], 0.5 * TriangleCot[4 * t + k]);
          add(tri[k], 0.5 * TriangleCot[4 * t + j]);
          area += TriangleCot[4 * t + 3];
        }
        g.Mass[static_cast<std::size_t>(r)] = area > 0 ? area / 3.0 : 1e-12 * H * H;
      }
    });
  }

  // Dir (see ClampToBand) at the current positions: surface vertices' area-weighted normals,
  // curve vertices' tangents (from one curve neighbour to the other).
  void UpdateDirections()
  {
    const std::size_t np = C.NumberOfPoints();
    Dir.resize(3 * np);
    ParallelFor(static_cast<std::int64_t>(np), 20000, [&](int, std::int64_t v0, std::int64_t v1) {
      for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
      {
        double n[3] = { 0, 0, 0 };
        if (Class[v] == Surface)
          for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
          {
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q])];
            double e1[3], e2[3], c[3];
            Sub(X(tri[1]), X(tri[0]), e1);
            Sub(X(tri[2]), X(tri[0]), e2);
            Cross(e1, e2, c);
            for (int k = 0; k < 3; ++k)
              n[k] += c[k];
          }
        else if (Class[v] == Curve)
          Sub(X(CurveB[v]), X(CurveA[v]), n);
        const double len = Norm(n);
        for (int k = 0; k < 3; ++k)
          Dir[3 * v + k] = len > 0 ? n[k] / len : 0.0;
      }
    });
  }

  // One iteration: an implicit fairing step of the junction curves, then one of the patch
  // interiors (seeing the new curves), the volume correction at the new positions, then one
  // step control (voxel band, fold-over and quality guard) for all of it.
  std::vector<double> Work;
  std::int64_t SolverIterations = 0;
  // Each solve stops at 3 % of its starting residual: tighter solves change the benchmark's
  // normal errors by under 0.1 degree and cost 1.6 (1e-2) to 3 (1e-3) times the iterations.
  static constexpr double SolverTolerance = 3e-2;
  double Step()
  {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double>& x = Work;
    x = C.Points;
    // The curves' umbrella works in edge lengths (about h), the patches' cotangent operator in
    // world units: tau h^4 there.
    const double tau = P.TimeStep;
    if (P.CurveSmoothing > 0)
      SolverIterations +=
        ImplicitFairingStep(CurveGraph, x, P.CurveSmoothing * tau, 100, SolverTolerance).Iterations;
    UpdateSurfaceWeights();
    SolverIterations +=
      ImplicitFairingStep(SurfaceGraph, x, tau * H * H * H * H, 100, SolverTolerance).Iterations;
    // Proposals: the solves' positions plus the tangential regularisation (the paper's v t: a
    // share of the tangential offset to the ring's centroid, at the solved positions, tangential
    // to the current surface). The volume correction is computed at the proposed positions
    // (C.Points swapped with them meanwhile) and added to the patch interiors.
    UpdateDirections();
    const std::size_t np = C.NumberOfPoints();
    if (P.TangentialWeight > 0)
    {
      std::vector<double>& t = WorkTangent;
      t.resize(3 * np);
      const FairingGraph& g = SurfaceGraph;
      ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 20000, [&](int, std::int64_t r0, std::int64_t r1) {
        for (std::int64_t r = r0; r < r1; ++r)
        {
          const std::size_t v = static_cast<std::size_t>(g.Rows[static_cast<std::size_t>(r)]);
          const std::int64_t q0 = g.Offsets[static_cast<std::size_t>(r)], q1 = g.Offsets[static_cast<std::size_t>(r) + 1];
          double c[3] = { 0, 0, 0 };
          for (std::int64_t q = q0; q < q1; ++q)
            for (int k = 0; k < 3; ++k)
              c[k] += x[3 * static_cast<std::size_t>(g.Neighbours[static_cast<std::size_t>(q)]) + k];
          const double* n = &Dir[3 * v];
          for (int k = 0; k < 3; ++k)
            c[k] = c[k] / static_cast<double>(std::max<std::int64_t>(1, q1 - q0)) - x[3 * v + k];
          const double cn = Dot(c, n);
          for (int k = 0; k < 3; ++k)
            t[3 * v + k] = P.TangentialWeight * (c[k] - cn * n[k]);
        }
      });
      ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 20000, [&](int, std::int64_t r0, std::int64_t r1) {
        for (std::int64_t r = r0; r < r1; ++r)
        {
          const std::size_t v = static_cast<std::size_t>(g.Rows[static_cast<std::size_t>(r)]);
          for (int k = 0; k < 3; ++k)
            x[3 * v + k] += t[3 * v + k];
        }
      });
    }
    C.Points.swap(x); // C.Points: proposed, x: current
    std::vector<double>& offset = WorkOffset;
    const bool correct = P.PreserveVolume && ComputeCorrection(offset);
    C.Points.swap(x);
    ParallelFor(static_cast<std::int64_t>(np), 20000, [&](int, std::int64_t v0, std::int64_t v1) {
      for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        if (Class[v] != Fixed)
          for (int k = 0; k < 3; ++k)
            Pn[3 * v + k] = x[3 * v + k] + (correct && Class[v] == Surface ? offset[3 * v + k] : 0.0);
    });
    for (std::size_t v = 0; v < np; ++v)
      if (Class[v] != Fixed && VT.Offsets[v] != VT.Offsets[v + 1])
        MarkMoved(static_cast<std::int32_t>(v));
    const auto t1 = std::chrono::steady_clock::now();
    const double m = Apply();
    const auto t2 = std::chrono::steady_clock::now();
    ProposeSeconds += std::chrono::duration<double>(t1 - t0).count();
    ApplySeconds += std::chrono::duration<double>(t2 - t1).count();
    return m;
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
    UpdateDirections();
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

  // The end phase's quality check: the repairs above move vertices without the step control.
  // Vertices of triangles that are bad against their start (TriangleBad at X0, the step
  // control's own test) are pulled
  // halfway back to their start, from round 3 on all the way. Returns true when any moved.
  bool EnforceQuality()
  {
    const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
    bool any = false;
    std::vector<std::uint8_t> mark(np, 0), check(nt, 1);
    for (int round = 0; round < 1000; ++round)
    {
      const int chunks = ParallelChunks(static_cast<std::int64_t>(nt), 20000);
      std::vector<std::vector<std::int32_t>> found(chunks);
      ParallelFor(static_cast<std::int64_t>(nt), 20000, [&](int chunk, std::int64_t t0, std::int64_t t1) {
        for (std::int64_t t = t0; t < t1; ++t)
          if (check[static_cast<std::size_t>(t)] &&
            TriangleBad(C.Points, X0, static_cast<std::int32_t>(t), QualitySlack))
            found[chunk].push_back(static_cast<std::int32_t>(t));
      });
      std::fill(mark.begin(), mark.end(), 0);
      bool moved = false;
      for (const auto& f : found)
        for (const std::int32_t t : f)
          for (int a = 0; a < 3; ++a)
            mark[C.Triangles[3 * static_cast<std::size_t>(t) + a]] = 1;
      const double keep = round < 2 ? 0.5 : 0.0;
      for (std::size_t v = 0; v < np; ++v)
      {
        if (!mark[v])
          continue;
        bool atStart = true;
        for (int k = 0; k < 3; ++k)
          atStart = atStart && C.Points[3 * v + k] == X0[3 * v + k];
        if (atStart)
        {
          mark[v] = 0;
          continue;
        }
        moved = true;
        ++R.AngleRepairs;
        for (int k = 0; k < 3; ++k)
          C.Points[3 * v + k] = X0[3 * v + k] + keep * (C.Points[3 * v + k] - X0[3 * v + k]);
      }
      if (!moved)
        break;
      any = true;
      // Next round: the triangles around the vertices just pulled back.
      std::fill(check.begin(), check.end(), 0);
      for (std::size_t t = 0; t < nt; ++t)
        for (int a = 0; a < 3; ++a)
          check[t] = check[t] || mark[C.Triangles[3 * t + a]];
    }
    return any;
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

FlowResult RunGeometricFlow(InterfaceComplex& c, const FlowParameters& p0, const ProgressFunction& progress)
{
  const FlowParameters& p = p0;
  FlowResult r;
  if (c.NumberOfTriangles() == 0)
    return r;
  // MM_FLOW_TIMING=1 prints the time of each phase to stderr (for benchmarks).
  const bool timing = std::getenv("MM_FLOW_TIMING") != nullptr;
  auto clock0 = std::chrono::steady_clock::now();
  auto lap = [&]() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - clock0).count();
    clock0 = now;
    return s;
  };
  Flow f(c, p, r);
  f.Classify();
  f.Start();
  f.SetUpBand();
  f.BuildGraphs();
  const double tSetup = lap();
  const int n = std::max(0, p.NumberOfIterations);
  for (int it = 0; it < n; ++it)
  {
    if (!ReportProgress(progress, 0.9 * it / std::max(1, n)))
    {
      r.Aborted = true;
      return r;
    }
    const double moved = f.Step();
    r.Iterations = it + 1;
    if (moved < p.ConvergenceTolerance * f.H)
      break;
  }
  const double tSteps = lap();
  r.SolverIterations = f.SolverIterations;
  // The end phase. The volume correction first (through the step control), then until all hold
  // at once: no intersecting pair, every kept volume within 0.1 %, no triangle folded or below
  // its quality bound. Each repair moves vertices toward their start only, and the start
  // satisfies all three, so this ends (at worst with the offending vertices at their start).
  ReportProgress(progress, 0.92);
  std::vector<double>().swap(f.Work);
  std::vector<double>().swap(f.WorkTangent);
  if (p.PreserveVolume)
    f.CorrectVolumes(30);
  for (int round = 0; round < 20; ++round)
  {
    bool changed = false;
    if (p.PreventIntersections)
    {
      const std::int64_t before = r.IntersectionRepairs;
      f.RepairIntersections();
      changed = changed || r.IntersectionRepairs != before;
      // The correction moves vertices away from their start: only in the first rounds, so
      // that the later ones only pull back.
      if (p.PreserveVolume && r.IntersectionRepairs != before && round < 3)
        f.CorrectVolumes(30);
    }
    if (p.PreserveVolume)
      changed = f.EnforceVolumeTolerance(1e-3) || changed;
    changed = f.EnforceQuality() || changed;
    if (timing)
      std::fprintf(stderr, "flow: end round %d: %lld intersection, %d volume, %lld quality repairs\n",
        round, static_cast<long long>(r.IntersectionRepairs), r.VolumeFallbacks,
        static_cast<long long>(r.AngleRepairs));
    if (!changed)
      break;
  }
  const double tEnd = lap();
  if (timing)
    std::fprintf(stderr,
      "flow: setup %.3f steps %.3f end %.3f s; %lld solver iterations; step control %lld rounds, "
      "%lld triangle checks; propose %.3f s, step control %.3f s\n",
      tSetup, tSteps, tEnd, static_cast<long long>(f.SolverIterations),
      static_cast<long long>(f.Rounds), static_cast<long long>(f.Checked), f.ProposeSeconds,
      f.ApplySeconds);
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
