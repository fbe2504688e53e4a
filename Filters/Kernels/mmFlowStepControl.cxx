// SPDX-License-Identifier: BSD-3-Clause
// The flow's step control: the voxel band, the triangle test, applying proposals, the end quality
// check.
#include "mmFlowParts.h"

#include "mmParallel.h"

#include <algorithm>

namespace mm
{
namespace flow
{

void Flow::SetUpBand()
{
  const double sinGuard = std::sin(P.MinimumAngle * M_PI / 180.0);
  Sin2Guard = sinGuard * sinGuard;
  Band = P.BandHalfWidth > 0;
  LatticeToWorld map; // without a lattice: h times the identity
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      map.M[r][c] = P.HasLattice ? P.Lattice.M[r][c] : (r == c ? H : 0.0);
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
      A[r][c] = map.M[r][c];
    T[r] = map.M[r][3];
  }
  if (!map.Inverse(Ainv))
  {
    Band = false;
    return;
  }
  Exact = Band && P.HasLattice && P.ExactVoxelCentres;
  MayLeave.assign(C.NumberOfPoints(), 0);
  if (Exact)
    for (std::size_t v = 0; v < C.NumberOfPoints(); ++v)
      MayLeave[v] = Class[v] != Fixed;
  U0.resize(X0.size());
  for (std::size_t v = 0; v < C.NumberOfPoints(); ++v)
    ToLattice(&X0[3 * v], &U0[3 * v]);
  OutProposed.assign(C.NumberOfPoints(), 0);
}

void Flow::ToLattice(const double* x, double* u) const
{
  const double d[3] = { x[0] - T[0], x[1] - T[1], x[2] - T[2] };
  for (int r = 0; r < 3; ++r)
    u[r] = Ainv[r][0] * d[0] + Ainv[r][1] * d[1] + Ainv[r][2] * d[2];
}

bool Flow::InBox(std::size_t v, const double* x) const
{
  if (!Band)
    return false;
  double u[3];
  ToLattice(x, u);
  const double* u0 = &U0[3 * v];
  const double w = P.BandHalfWidth * (1 + 1e-12);
  return std::fabs(u[0] - u0[0]) <= w && std::fabs(u[1] - u0[1]) <= w &&
    std::fabs(u[2] - u0[2]) <= w;
}

namespace
{
// 6 x the signed volume of (a, b, c, d), from differences (lattice coordinates, about 1).
double Orient(const double* a, const double* b, const double* c, const double* d)
{
  const double b0 = b[0] - a[0], b1 = b[1] - a[1], b2 = b[2] - a[2];
  const double c0 = c[0] - a[0], c1 = c[1] - a[1], c2 = c[2] - a[2];
  const double d0 = d[0] - a[0], d1 = d[1] - a[1], d2 = d[2] - a[2];
  return b0 * (c1 * d2 - c2 * d1) - b1 * (c0 * d2 - c2 * d0) + b2 * (c0 * d1 - c1 * d0);
}

// Whether p may lie in the closed tetrahedron (q0, q1, q2, q3), conservatively: the four
// volumes with p in place of one corner all of one sign, within eps (a flat tetrahedron flags
// the points near its plane).
bool MayContain(const double* q0, const double* q1, const double* q2, const double* q3,
  const double* p)
{
  constexpr double eps = 1e-9;
  bool pos = true, neg = true; // all of one sign so far (within eps), either way
  auto take = [&](double d)
  {
    pos = pos && d >= -eps;
    neg = neg && d <= eps;
    return pos || neg;
  };
  return take(Orient(p, q1, q2, q3)) && take(Orient(q0, p, q2, q3)) &&
    take(Orient(q0, q1, p, q3)) && take(Orient(q0, q1, q2, p));
}
} // namespace

bool Flow::SweepsVoxelCentre(const double* const x[3], std::int32_t t) const
{
  const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
  bool allIn = true;
  for (int a = 0; a < 3 && allIn; ++a)
  {
    const std::size_t v = static_cast<std::size_t>(tri[a]);
    allIn = x[a] == &Proposed[3 * v] ? !OutProposed[v] : InBox(v, x[a]);
  }
  if (allIn)
    return false;
  // The six corners in lattice coordinates; voxel centres are at integers + 1/2 there.
  double q[6][3], lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    std::copy_n(&U0[3 * static_cast<std::size_t>(tri[a])], 3, q[a]);
    ToLattice(x[a], q[a + 3]);
  }
  for (int k = 0; k < 3; ++k)
  {
    lo[k] = hi[k] = q[0][k];
    for (int a = 1; a < 6; ++a)
    {
      lo[k] = std::min(lo[k], q[a][k]);
      hi[k] = std::max(hi[k], q[a][k]);
    }
  }
  // Two cheap separating directions first: the start and the current triangle's normals (most
  // centres near a triangle lie clearly on one side of both hulls' planes).
  double dirs[2][3];
  for (int h = 0; h < 2; ++h)
  {
    double e1[3], e2[3];
    Sub(q[3 * h + 1], q[3 * h], e1);
    Sub(q[3 * h + 2], q[3 * h], e2);
    Cross(e1, e2, dirs[h]);
  }
  auto separated = [&](const double* p)
  {
    for (const double* n : dirs)
    {
      const double len = Norm(n);
      if (!(len > 0))
        continue;
      const double tol = 1e-9 * len;
      int above = 0, below = 0;
      for (int a = 0; a < 6; ++a)
      {
        const double s = n[0] * (q[a][0] - p[0]) + n[1] * (q[a][1] - p[1]) + n[2] * (q[a][2] - p[2]);
        above += s > tol;
        below += s < -tol;
      }
      if (above == 6 || below == 6)
        return true;
    }
    return false;
  };
  const double m = 1e-9;
  const long i0 = static_cast<long>(std::ceil(lo[0] - 0.5 - m)),
             i1 = static_cast<long>(std::floor(hi[0] - 0.5 + m));
  const long j0 = static_cast<long>(std::ceil(lo[1] - 0.5 - m)),
             j1 = static_cast<long>(std::floor(hi[1] - 0.5 + m));
  const long k0 = static_cast<long>(std::ceil(lo[2] - 0.5 - m)),
             k1 = static_cast<long>(std::floor(hi[2] - 0.5 + m));
  // Vertices leave their band by at most StepControlLimits::OuterHalfWidth lattice units, so
  // a hull spans a few voxels at most; more (rounding on extreme lattices) counts as swept.
  if ((i1 - i0 + 1) * (j1 - j0 + 1) * (k1 - k0 + 1) > StepControlLimits::MaximumHullCentres)
    return true;
  for (long k = k0; k <= k1; ++k)
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i)
      {
        const double p[3] = { i + 0.5, j + 0.5, k + 0.5 };
        if (separated(p))
          continue;
        // Caratheodory: p is in the hull of the six corners iff it is in one of the
        // tetrahedra of four of them.
        for (int a = 0; a < 6; ++a)
          for (int b = a + 1; b < 6; ++b)
            for (int c = b + 1; c < 6; ++c)
              for (int d = c + 1; d < 6; ++d)
                if (MayContain(q[a], q[b], q[c], q[d], p))
                  return true;
      }
  return false;
}

void Flow::ClampToBand(std::size_t v, double* p) const
{
  if (!Band)
    return;
  if (Exact && MayLeave[v])
  {
    // The outer box: the hull test then sees a few voxel centres at most.
    double u[3];
    ToLattice(p, u);
    const double* u0 = &U0[3 * v];
    const double w = StepControlLimits::OuterHalfWidth;
    bool clamp = false;
    for (int a = 0; a < 3; ++a)
      if (u[a] < u0[a] - w || u[a] > u0[a] + w)
      {
        u[a] = std::min(u0[a] + w, std::max(u0[a] - w, u[a]));
        clamp = true;
      }
    if (clamp)
      for (int r = 0; r < 3; ++r)
        p[r] = A[r][0] * u[0] + A[r][1] * u[1] + A[r][2] * u[2] + T[r];
    return;
  }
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
  auto reach = [&](const double* ub, const double* dWorld)
  {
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

void Flow::SyncProposed()
{
  Proposed = C.Points;
  if (Exact)
    ParallelFor(static_cast<std::int64_t>(C.NumberOfPoints()), 20000,
      [&](int, std::int64_t v0, std::int64_t v1)
      {
        for (std::int64_t v = v0; v < v1; ++v)
          OutProposed[static_cast<std::size_t>(v)] = !InBox(
            static_cast<std::size_t>(v), &Proposed[3 * static_cast<std::size_t>(v)]);
      });
}

void Flow::Propose(std::int32_t v, const double* p)
{
  MarkMoved(v);
  std::copy_n(p, 3, &Proposed[3 * static_cast<std::size_t>(v)]);
}

void Flow::MarkMoved(std::int32_t v)
{
  if (!Moved[v])
  {
    Moved[v] = 1;
    MovedList.push_back(v);
  }
}

double Flow::LongerEdgesProduct(const double* a, const double* b, const double* c)
{
  double e0[3], e1[3], e2[3];
  Sub(b, a, e0);
  Sub(c, b, e1);
  Sub(a, c, e2);
  const double l0 = Dot(e0, e0), l1 = Dot(e1, e1), l2 = Dot(e2, e2);
  const double shortest = std::min(l0, std::min(l1, l2));
  return shortest > 0 ? (l0 * l1 * l2) / shortest : 0.0;
}

bool Flow::TriangleBad(const std::vector<double>& pts, const std::vector<double>& ref,
  std::int32_t t, double slack) const
{
  const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
  const double* x[3];
  for (int a = 0; a < 3; ++a)
    x[a] = &pts[3 * static_cast<std::size_t>(tri[a])];
  return TriangleBadAt(x, ref, t, slack);
}

bool Flow::TriangleBadAt(
  const double* const x[3], const std::vector<double>& ref, std::int32_t t, double slack) const
{
  const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
  auto at = [&](const std::vector<double>& q, int a)
  { return &q[3 * static_cast<std::size_t>(tri[a])]; };
  double e1[3], e2[3], n[3];
  Sub(x[1], x[0], e1);
  Sub(x[2], x[0], e2);
  Cross(e1, e2, n);
  const double n2 = Dot(n, n);
  const double d = Dot(n, &N0[3 * static_cast<std::size_t>(t)]);
  const double minArea2 = StepControlLimits::CollapsedArea * H * H;
  if (n2 < minArea2 * minArea2 || d < 0 || d * d < StepControlLimits::FoldedCos2 * n2)
    return true;
  // The quality guard before the voxel-centre test (cheaper, and most bad triangles fail it).
  if (!(P.MinimumAngle > 0))
    return Exact && SweepsVoxelCentre(x, t);
  const double den = LongerEdgesProduct(x[0], x[1], x[2]);
  if (n2 >= Sin2Guard * den)
    return Exact && SweepsVoxelCentre(x, t); // smallest angle at or above the guard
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
  return n2 * den0 < m2 * den * (1 - slack) || (Exact && SweepsVoxelCentre(x, t));
}

double Flow::Apply()
{
  std::vector<std::uint8_t>& moved = Moved;
  const std::size_t np = C.NumberOfPoints();
  const double maxD = P.MaximumDisplacement * H;
  std::vector<std::int32_t>& changed = WorkChanged;
  // Clamp every proposal to its voxel band (the box around its start corner, in lattice
  // coordinates) and to the displacement bound, in parallel: each vertex its own.
  ParallelFor(static_cast<std::int64_t>(MovedList.size()), 20000,
    [&](int, std::int64_t i0, std::int64_t i1)
    {
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::size_t v = static_cast<std::size_t>(MovedList[static_cast<std::size_t>(i)]);
        ClampToBand(v, &Proposed[3 * v]);
        double d[3];
        Sub(&Proposed[3 * v], &X0[3 * v], d);
        const double len = Norm(d);
        if (len > maxD)
          for (int a = 0; a < 3; ++a)
            Proposed[3 * v + a] = X0[3 * v + a] + d[a] * (maxD / len);
        if (Exact)
          OutProposed[v] = !InBox(v, &Proposed[3 * v]);
      }
    });
  changed.assign(MovedList.begin(), MovedList.end());
  Pinned.assign(np, 0);
  auto badTriangle = [&](std::int32_t t)
  { return TriangleBad(Proposed, X0, t, StepControlLimits::QualitySlack); };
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
    ParallelFor(n, grain,
      [&](int chunk, std::int64_t b, std::int64_t e)
      {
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
    // The vertices to hold back: every moved corner of a bad triangle while moves are halved;
    // when they are rejected, of a bad triangle with several moved corners only those whose
    // move alone, undone, makes it good (the others keep theirs), all of them if none does.
    // (Blaming in the halving rounds too gave the phantoms 0.1 degree and Brodmann 0.8 degree
    // more dihedral angle: single held corners make creases.)
    bad.clear();
    for (const auto& f : found)
      for (const std::int32_t t : f)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        int blame = 0, count = 0;
        for (int a = 0; a < 3; ++a)
          count += moved[tri[a]] != 0;
        if (count > 1 && round > StepControlLimits::Halvings)
          for (int a = 0; a < 3; ++a)
          {
            if (!moved[tri[a]])
              continue;
            const double* x[3];
            for (int b = 0; b < 3; ++b)
              x[b] = &(b == a ? C.Points : Proposed)[3 * static_cast<std::size_t>(tri[b])];
            if (!TriangleBadAt(x, X0, t, StepControlLimits::QualitySlack))
              blame |= 1 << a;
          }
        if (blame == 0)
          blame = 7;
        for (int a = 0; a < 3; ++a)
        {
          const std::int32_t v = tri[a];
          if ((blame >> a & 1) && moved[v] && vertStamp[v] != stamp)
          {
            vertStamp[v] = stamp;
            bad.push_back(v);
          }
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
      ParallelFor(static_cast<std::int64_t>(np), 65536,
        [&](int chunk, std::int64_t v0, std::int64_t v1)
        {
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
      double* p = &Proposed[3 * static_cast<std::size_t>(v)];
      const double* x = X(v);
      if (round <= StepControlLimits::Halvings) // halve, then reject: rejections only shrink
      {
        for (int a = 0; a < 3; ++a)
          p[a] = x[a] + 0.5 * (p[a] - x[a]);
      }
      else
      {
        for (int a = 0; a < 3; ++a)
          p[a] = x[a];
        moved[v] = 0;
        Pinned[v] = 1;
        ++R.RejectedMoves;
      }
      if (Exact)
        OutProposed[v] = !InBox(static_cast<std::size_t>(v), p);
    }
    changed.swap(bad);
  }
  // Commit the accepted moves (in parallel; the largest move is a maximum over chunks).
  const int chunks = ParallelChunks(static_cast<std::int64_t>(MovedList.size()), 20000);
  std::vector<double> maxByChunk(chunks, 0.0);
  ParallelFor(static_cast<std::int64_t>(MovedList.size()), 20000,
    [&](int chunk, std::int64_t i0, std::int64_t i1)
    {
      double m = 0;
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::size_t v = static_cast<std::size_t>(MovedList[static_cast<std::size_t>(i)]);
        if (moved[v])
        {
          double d[3];
          Sub(&Proposed[3 * v], &C.Points[3 * v], d);
          m = std::max(m, Norm(d));
          for (int a = 0; a < 3; ++a)
            C.Points[3 * v + a] = Proposed[3 * v + a];
        }
        moved[v] = 0;
        std::copy_n(&C.Points[3 * v], 3, &Proposed[3 * v]);
      }
      maxByChunk[chunk] = m;
    });
  const double maxMove = *std::max_element(maxByChunk.begin(), maxByChunk.end());
  MovedList.clear();
  return maxMove;
}

std::vector<std::uint8_t> Flow::TrianglesMovedSince(const std::vector<double>& ref) const
{
  const std::size_t nt = C.NumberOfTriangles();
  std::vector<std::uint8_t> out(nt, 1);
  if (ref.size() != C.Points.size())
    return out;
  ParallelFor(static_cast<std::int64_t>(nt), 20000,
    [&](int, std::int64_t t0, std::int64_t t1)
    {
      for (std::int64_t t = t0; t < t1; ++t)
      {
        bool moved = false;
        for (int a = 0; a < 3 && !moved; ++a)
        {
          const std::size_t v = static_cast<std::size_t>(C.Triangles[3 * static_cast<std::size_t>(t) + a]);
          moved = C.Points[3 * v] != ref[3 * v] || C.Points[3 * v + 1] != ref[3 * v + 1] ||
            C.Points[3 * v + 2] != ref[3 * v + 2];
        }
        out[static_cast<std::size_t>(t)] = moved;
      }
    });
  return out;
}

bool Flow::EnforceQuality()
{
  const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
  bool any = false;
  // Only the triangles that moved since the last check found none bad need a look.
  std::vector<std::uint8_t> mark(np, 0), check = TrianglesMovedSince(QualityVerified);
  for (int round = 0; round < 1000; ++round)
  {
    const int chunks = ParallelChunks(static_cast<std::int64_t>(nt), 20000);
    std::vector<std::vector<std::int32_t>> found(chunks);
    ParallelFor(static_cast<std::int64_t>(nt), 20000,
      [&](int chunk, std::int64_t t0, std::int64_t t1)
      {
        for (std::int64_t t = t0; t < t1; ++t)
          if (check[static_cast<std::size_t>(t)] &&
            TriangleBad(
              C.Points, X0, static_cast<std::int32_t>(t), StepControlLimits::QualitySlack))
            found[chunk].push_back(static_cast<std::int32_t>(t));
      });
    std::fill(mark.begin(), mark.end(), 0);
    bool moved = false;
    for (const auto& f : found)
      for (const std::int32_t t : f)
        for (int a = 0; a < 3; ++a)
          mark[C.Triangles[3 * static_cast<std::size_t>(t) + a]] = 1;
    const double keep = round < StepControlLimits::HalfwayRounds ? 0.5 : 0.0;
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
  QualityVerified = C.Points;
  return any;
}

} // namespace flow
} // namespace mm
