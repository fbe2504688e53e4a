// SPDX-License-Identifier: BSD-3-Clause
// Conforming isotropic remeshing of the shared interface complex (see mmRemesh.h).
#include "mmRemesh.h"

#include "mmMeshChecks.h"
#include "mmParallel.h"
#include "mmTiming.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

namespace mm
{
namespace
{
using P3 = std::array<double, 3>;

inline P3 Sub(const P3& a, const P3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
inline P3 Add(const P3& a, const P3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}
inline P3 Scale(const P3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
inline double Dot(const P3& a, const P3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline P3 Cross(const P3& a, const P3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
inline double Norm(const P3& a)
{
  return std::sqrt(Dot(a, a));
}
inline double Dist2(const P3& a, const P3& b)
{
  const P3 d = Sub(a, b);
  return Dot(d, d);
}
inline P3 Unit(const P3& a)
{
  const double n = Norm(a);
  return n > 0 ? Scale(a, 1.0 / n) : P3{ 0, 0, 0 };
}
inline double MinAngle(const P3& a, const P3& b, const P3& c)
{
  return MinimumAngle(a.data(), b.data(), c.data());
}
/// A triangle's smallest angle as atan2(S, D) (S >= 0), found as MinimumAngle finds it: the
/// corner facing the shortest edge, S = |u x w|, D = u . w. Angles compare without atan2.
struct AngleKey
{
  double S = 0, D = 1;
  /// Degrees; the same bits as MinimumAngle of the triangle.
  double Degrees() const { return std::atan2(S, D) * 180.0 / M_PI; }
  /// Whether this angle is smaller than o's (cot is decreasing on (0, 180)).
  bool Below(const AngleKey& o) const { return D * o.S > o.D * S; }
  /// Whether this angle is below `degrees` (in [0, 90); tanNeed its tangent).
  static bool BelowTan(const AngleKey& k, double degrees, double tanNeed)
  {
    return degrees > 0 && k.D > 0 && k.S < k.D * tanNeed;
  }
};
inline AngleKey MinAngleKey(const P3& a, const P3& b, const P3& c)
{
  const P3* v[3] = { &a, &b, &c };
  const double l[3] = { Dist2(b, c), Dist2(c, a), Dist2(a, b) }; // l[k]: edge facing vertex k
  const int k = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
  const P3 u = Sub(*v[(k + 1) % 3], *v[k]), w = Sub(*v[(k + 2) % 3], *v[k]);
  return { Norm(Cross(u, w)), Dot(u, w) };
}

/// Closest point to p on triangle (a, b, c) (Voronoi regions of the vertices, edges, face).
P3 ClosestOnTriangle(const P3& p, const P3& a, const P3& b, const P3& c)
{
  const P3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return a;
  const P3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return Add(a, Scale(ab, d1 / (d1 - d3)));
  const P3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return Add(a, Scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return Add(b, Scale(Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double den = 1.0 / (va + vb + vc);
  return Add(a, Add(Scale(ab, vb * den), Scale(ac, vc * den)));
}

P3 ClosestOnSegment(const P3& p, const P3& a, const P3& b)
{
  const P3 ab = Sub(b, a);
  const double l2 = Dot(ab, ab);
  double t = l2 > 0 ? Dot(Sub(p, a), ab) / l2 : 0;
  t = std::min(1.0, std::max(0.0, t));
  return Add(a, Scale(ab, t));
}

/// Uniform grid of primitives (triangles or segments) by bounding box, compressed rows.
struct UniformGrid
{
  double Cell = 1;
  P3 Origin{ 0, 0, 0 };
  int N[3] = { 1, 1, 1 };
  std::vector<std::int64_t> Offsets;
  std::vector<std::int32_t> Items;

  void CellOf(const P3& p, int c[3]) const
  {
    for (int k = 0; k < 3; ++k)
      c[k] = std::min(N[k] - 1, std::max(0, static_cast<int>((p[k] - Origin[k]) / Cell)));
  }
  /// boxes: 6 per item (min, max).
  void Build(const std::vector<double>& boxes, double cell)
  {
    const std::size_t n = boxes.size() / 6;
    Cell = cell;
    P3 lo{ std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
      std::numeric_limits<double>::max() };
    P3 hi = Scale(lo, -1);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], boxes[6 * i + k]);
        hi[k] = std::max(hi[k], boxes[6 * i + 3 + k]);
      }
    if (n == 0)
      lo = hi = P3{ 0, 0, 0 };
    for (int k = 0; k < 3; ++k)
    {
      Origin[k] = lo[k] - cell;
      N[k] = std::max(1, static_cast<int>((hi[k] - Origin[k]) / cell) + 2);
    }
    const std::size_t cells = static_cast<std::size_t>(N[0]) * N[1] * N[2];
    Offsets.assign(cells + 1, 0);
    auto visit = [&](std::size_t i, auto&& f)
    {
      int a[3], b[3];
      CellOf({ boxes[6 * i], boxes[6 * i + 1], boxes[6 * i + 2] }, a);
      CellOf({ boxes[6 * i + 3], boxes[6 * i + 4], boxes[6 * i + 5] }, b);
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x)
            f((static_cast<std::size_t>(z) * N[1] + y) * N[0] + x);
    };
    for (std::size_t i = 0; i < n; ++i)
      visit(i, [&](std::size_t c) { ++Offsets[c + 1]; });
    for (std::size_t c = 0; c < cells; ++c)
      Offsets[c + 1] += Offsets[c];
    Items.resize(static_cast<std::size_t>(Offsets[cells]));
    std::vector<std::int64_t> fill(Offsets.begin(), Offsets.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      visit(i, [&](std::size_t c) { Items[fill[c]++] = static_cast<std::int32_t>(i); });
  }
  /// Visit the items of the cells that overlap the box of half-width r around p (an item may
  /// be visited more than once).
  template <typename F>
  void Box(const P3& p, double r, F&& f) const
  {
    int a[3], b[3];
    CellOf({ p[0] - r, p[1] - r, p[2] - r }, a);
    CellOf({ p[0] + r, p[1] + r, p[2] + r }, b);
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x)
        {
          const std::size_t cell = (static_cast<std::size_t>(z) * N[1] + y) * N[0] + x;
          for (std::int64_t q = Offsets[cell]; q < Offsets[cell + 1]; ++q)
            f(Items[q]);
        }
  }
  /// Visit the items of the cells within Chebyshev ring r of p's cell.
  template <typename F>
  void Ring(const P3& p, int r, F&& f) const
  {
    int c[3];
    CellOf(p, c);
    for (int z = c[2] - r; z <= c[2] + r; ++z)
      for (int y = c[1] - r; y <= c[1] + r; ++y)
        for (int x = c[0] - r; x <= c[0] + r; ++x)
        {
          if (x < 0 || y < 0 || z < 0 || x >= N[0] || y >= N[1] || z >= N[2])
            continue;
          if (std::max({ std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2]) }) != r)
            continue;
          const std::size_t cell = (static_cast<std::size_t>(z) * N[1] + y) * N[0] + x;
          for (std::int64_t q = Offsets[cell]; q < Offsets[cell + 1]; ++q)
            f(Items[q]);
        }
  }
};

/**
 * The voxel centres of the lattice (lattice coordinates (i + 1/2, j + 1/2, k + 1/2)) that a
 * change of the mesh moves to the other side of it. Every operation is a sequence of
 * one-vertex moves and insertions: a corner moving from p to y sweeps the tetrahedron of its
 * old triangle and y (relaxation, collapse, volume offset), a split sweeps the tetrahedra of
 * the old triangles and the new vertex, a flip the tetrahedron of its four corners. A centre's
 * winding number in the closed surface (old triangles, new ones reversed) is the sum of the
 * orientations of the tetrahedra that contain it, counted per material (a triangle is on the
 * surface of its Inner material as it is oriented, of its Outer one reversed); the change
 * moves the centre into or out of a material iff that material's sum is not 0. Exact but for the
 * centres within ~1e-9 voxel of a tetrahedron's face (and of flat tetrahedra), which count as
 * moved, so no centre ever lies on the surface either.
 */
struct CentreGuard
{
  bool On = false;
  double Ainv[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  double T[3] = { 0, 0, 0 };
  mutable std::int64_t Rejected = 0;
  mutable std::vector<std::pair<std::array<long, 4>, int>> Sums; // scratch

  void Init(const LatticeToWorld& l)
  {
    On = l.Inverse(Ainv);
    for (int r = 0; r < 3; ++r)
      T[r] = l.M[r][3];
  }
  P3 ToLattice(const P3& x) const
  {
    const double d[3] = { x[0] - T[0], x[1] - T[1], x[2] - T[2] };
    P3 u;
    for (int r = 0; r < 3; ++r)
      u[r] = Ainv[r][0] * d[0] + Ainv[r][1] * d[1] + Ainv[r][2] * d[2];
    return u;
  }
  /// 6 x the signed volume of (a, b, c, d).
  static double Orient(const P3& a, const P3& b, const P3& c, const P3& d)
  {
    return Dot(Sub(b, a), Cross(Sub(c, a), Sub(d, a)));
  }
  /// Whether the swept tetrahedra `tets` (4 world points each: the old triangle, oriented,
  /// and the new point) move a centre into or out of a material (or onto the surface);
  /// `sides` holds the Inner and Outer labels of each tetrahedron's triangle.
  bool Sweeps(const std::vector<P3>& tets, const std::vector<std::int32_t>& sides) const
  {
    return this->Sweeps(tets, sides, Sums, Rejected);
  }
  /// The same with the caller's scratch and refusal counter (one per thread).
  bool Sweeps(const std::vector<P3>& tets, const std::vector<std::int32_t>& sides,
    std::vector<std::pair<std::array<long, 4>, int>>& sums, std::int64_t& rejected) const
  {
    if (!On)
      return false;
    auto Reject = [&rejected]()
    {
      ++rejected;
      return true;
    };
    sums.clear();
    constexpr double m = 1e-9, eps = 1e-9;
    for (std::size_t t = 0; t + 3 < tets.size(); t += 4)
    {
      const P3 q[4] = { ToLattice(tets[t]), ToLattice(tets[t + 1]), ToLattice(tets[t + 2]),
        ToLattice(tets[t + 3]) };
      long lo[3], hi[3];
      bool empty = false;
      for (int k = 0; k < 3; ++k)
      {
        const double l = std::min({ q[0][k], q[1][k], q[2][k], q[3][k] });
        const double h = std::max({ q[0][k], q[1][k], q[2][k], q[3][k] });
        lo[k] = static_cast<long>(std::ceil(l - 0.5 - m));
        hi[k] = static_cast<long>(std::floor(h - 0.5 + m));
        empty = empty || hi[k] < lo[k];
      }
      if (empty)
        continue;
      const double o = Orient(q[0], q[1], q[2], q[3]);
      const bool flat = std::fabs(o) <= eps;
      const double s = o < 0 ? -1.0 : 1.0;
      for (long k = lo[2]; k <= hi[2]; ++k)
        for (long j = lo[1]; j <= hi[1]; ++j)
          for (long i = lo[0]; i <= hi[0]; ++i)
          {
            const P3 p{ i + 0.5, j + 0.5, k + 0.5 };
            // The side of the old triangle's plane first: most centres in the box are beyond it
            // (a thin tetrahedron), and one face that has p outside decides.
            const double v3 = Orient(q[0], q[1], q[2], p);
            if (!flat && s * v3 < -eps)
              continue;
            const double v[4] = { Orient(p, q[1], q[2], q[3]), Orient(q[0], p, q[2], q[3]),
              Orient(q[0], q[1], p, q[3]), v3 };
            if (flat)
            {
              bool pos = true, neg = true;
              for (const double x : v)
              {
                pos = pos && x >= -eps;
                neg = neg && x <= eps;
              }
              if (pos || neg)
                return Reject(); // a centre on a flat tetrahedron: on the surface
              continue;
            }
            bool outside = false, onFace = false;
            for (const double x : v)
            {
              outside = outside || s * x < -eps;
              onFace = onFace || s * x <= eps;
            }
            if (outside)
              continue;
            if (onFace)
              return Reject();
            for (int side = 0; side < 2; ++side)
            {
              const std::array<long, 4> key{ i, j, k, sides[t / 2 + side] };
              const int w = (o < 0) == (side == 0) ? -1 : 1;
              auto it = std::find_if(sums.begin(), sums.end(),
                [&](const std::pair<std::array<long, 4>, int>& e) { return e.first == key; });
              if (it == sums.end())
                sums.emplace_back(key, w);
              else
                it->second += w;
            }
          }
    }
    for (const auto& e : sums)
      if (e.second != 0)
        return Reject();
    return false;
  }
};

enum VertexClass : std::uint8_t
{
  Surface = 0,
  Curve = 1,
  Fixed = 2
};

/// The input: its triangles by patch, its junction segments by curve, the vertex classes.
struct Reference
{
  const InterfaceComplex* In = nullptr;
  std::vector<std::pair<std::int32_t, std::int32_t>> PatchPairs;
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> PatchOfPair;
  std::map<std::vector<std::int32_t>, std::int32_t> CurveOfSignature;
  std::vector<std::int32_t> TriPatch;
  std::vector<P3> TriNormal;
  std::vector<std::int32_t> Segments; // 2 per segment
  std::vector<std::int32_t> SegCurve;
  std::vector<std::uint8_t> Class;
  std::vector<std::int32_t> ClassId; // patch (Surface) or curve (Curve) id; -1 for Fixed
  UniformGrid TriGrid, SegGrid;
  std::vector<double> TriBoxes, SegBoxes; // 6 per item: min, max

  P3 X(std::int32_t v) const
  {
    const double* p = &In->Points[3 * static_cast<std::size_t>(v)];
    return { p[0], p[1], p[2] };
  }

  /// Distance squared from p to box i of `boxes` (6 per item).
  static double BoxDist2(const std::vector<double>& boxes, std::int32_t i, const P3& p)
  {
    double d = 0;
    for (int k = 0; k < 3; ++k)
    {
      const double lo = boxes[6 * static_cast<std::size_t>(i) + k],
                   hi = boxes[6 * static_cast<std::size_t>(i) + 3 + k];
      const double e = p[k] < lo ? lo - p[k] : p[k] > hi ? p[k] - hi : 0.0;
      d += e * e;
    }
    return d;
  }

  /// Nearest point to p of the items (boxes `boxes`) in `grid` that `keep` accepts, searching up
  /// to `radius`: boxes of growing half-width r; a point found within r is the nearest (every
  /// item within r of p overlaps a cell of the box). `closest(i)` is item i's point nearest p.
  template <typename Grid, typename Keep, typename Closest>
  bool Nearest(const Grid& grid, const std::vector<double>& boxes, const P3& p, double radius,
    Keep keep, Closest closest, P3& out, double& d2, std::int32_t* item = nullptr) const
  {
    d2 = std::numeric_limits<double>::max();
    bool found = false;
    double r0 = 0.25 * grid.Cell;
    // A starting item (a hint, *item >= 0): its distance bounds the search from the start.
    if (item && *item >= 0 && keep(*item))
    {
      out = closest(*item);
      d2 = Dist2(p, out);
      found = true;
      r0 = std::min(r0, std::sqrt(d2));
    }
    for (double r = r0;; r *= 2)
    {
      const double rr = std::min(r, radius);
      grid.Box(p, rr,
        [&](std::int32_t i)
        {
          if (!keep(i) || BoxDist2(boxes, i, p) >= d2)
            return;
          const P3 q = closest(i);
          const double e = Dist2(p, q);
          if (e < d2)
          {
            d2 = e;
            out = q;
            found = true;
            if (item)
              *item = i;
          }
        });
      if ((found && d2 <= rr * rr) || rr >= radius)
        break;
      if (!(r > 0))
        r = 0.25 * grid.Cell; // a hint at distance 0: found, d2 = 0 <= 0 ended above
    }
    return found && d2 <= radius * radius;
  }

  /// Nearest point of the input triangles of `patch` (-1: any) to p, up to `radius`.
  bool NearestOnPatch(const P3& p, std::int32_t patch, double radius, P3& out, double& d2,
    std::int32_t* triangle = nullptr) const
  {
    return Nearest(
      TriGrid, TriBoxes, p, radius,
      [&](std::int32_t t) { return patch < 0 || TriPatch[t] == patch; },
      [&](std::int32_t t)
      {
        const std::int32_t* tri = &In->Triangles[3 * static_cast<std::size_t>(t)];
        return ClosestOnTriangle(p, X(tri[0]), X(tri[1]), X(tri[2]));
      },
      out, d2, triangle);
  }
  /// Adaptive: the local target length per input vertex (empty: isotropic).
  std::vector<double> Sizing;
  /// The local target length at p: the mean of its nearest input triangle's corners'.
  double SizeAt(const P3& p, double radius, double fallback) const
  {
    P3 q;
    double d2;
    std::int32_t t = -1;
    if (!NearestOnPatch(p, -1, radius, q, d2, &t) || t < 0)
      return fallback;
    const std::int32_t* tri = &In->Triangles[3 * static_cast<std::size_t>(t)];
    return (Sizing[tri[0]] + Sizing[tri[1]] + Sizing[tri[2]]) / 3.0;
  }

  /// Nearest point of the input segments of junction curve `curve` to p, up to `radius`.
  bool NearestOnCurve(const P3& p, std::int32_t curve, double radius, P3& out) const
  {
    double d2;
    return Nearest(
      SegGrid, SegBoxes, p, radius, [&](std::int32_t s) { return SegCurve[s] == curve; },
      [&](std::int32_t s)
      { return ClosestOnSegment(p, X(Segments[2 * s]), X(Segments[2 * s + 1])); },
      out, d2);
  }
};

bool Contains(const std::int32_t* t, std::int32_t v)
{
  return t[0] == v || t[1] == v || t[2] == v;
}

/// The mesh being remeshed, with its vertex -> triangle lists.
/// The worker (a share of a parallel phase of the remesh) running on this thread; 0 outside.
thread_local int CurrentWorker = 0;

struct Remesher
{
  const Reference& R;
  const RemeshParameters& Par;
  double H = 1;                      // voxel size
  double L = 2, Lo = 1.6, Hi = 2.67; // world units
  double Guard = 20;
  double EarlyGuard = 20;  // the guard of the first rounds (all but the last two)
  double OpGuard = 20;     // the guard in force
  bool EarlyRound = false; // a round but the last two (see Run)
  double Improve = 0;      // > 0 (the clean-up): an operation must raise the smallest angle
  /// The clean-up's target: triangles below it get flips, collapses and relaxations that
  /// raise the smallest angle around them (or reach the target) and keep every guard.
  static constexpr double QualityTarget = 30;
  RemeshResult& Res;
  CentreGuard Centres; // off without a lattice

  std::vector<double> P;
  std::vector<std::uint8_t> Cls;
  std::vector<std::int32_t> Id;
  std::vector<std::uint8_t> VAlive, Frozen;
  std::vector<std::uint8_t> Dirty; // ring changed since the vertex was last relaxed
  /// Adaptive: each vertex's local target length (world units); empty: L everywhere.
  std::vector<double> S;
  /// Split above / collapse below these, for edge (a, b) (the mean of its ends' lengths).
  double HiOf(std::int32_t a, std::int32_t b) const
  {
    return S.empty() ? Hi : 4.0 / 3.0 * (0.5 * (S[a] + S[b]));
  }
  double LoOf(std::int32_t a, std::int32_t b) const
  {
    return S.empty() ? Lo : 0.8 * (0.5 * (S[a] + S[b]));
  }
  std::vector<std::uint8_t> CollapseDirty; // ring changed since the last collapse phase
  std::vector<std::int32_t> Origin;        // input vertex id, -1 for new vertices
  /// Patch vertices: an input triangle of their patch near them (the last projection's), the
  /// start of the next projection's search; -1 for the others.
  std::vector<std::int32_t> Hint;
  std::vector<std::int32_t> T, TPatch;
  std::vector<std::uint8_t> TAlive;
  std::vector<P3> TRef;
  std::vector<std::vector<std::int32_t>> VT;
  std::vector<std::int64_t> PatchTriangles;

  Remesher(const Reference& r, const RemeshParameters& p, RemeshResult& res)
    : R(r)
    , Par(p)
    , Res(res)
  {
  }

  P3 X(std::int32_t v) const
  {
    const double* p = &P[3 * static_cast<std::size_t>(v)];
    return { p[0], p[1], p[2] };
  }
  void SetX(std::int32_t v, const P3& x)
  {
    std::copy(x.begin(), x.end(), &P[3 * static_cast<std::size_t>(v)]);
  }
  const std::int32_t* Tri(std::int32_t t) const { return &T[3 * static_cast<std::size_t>(t)]; }
  P3 TriCross(std::int32_t t) const
  {
    const std::int32_t* q = Tri(t);
    return Cross(Sub(X(q[1]), X(q[0])), Sub(X(q[2]), X(q[0])));
  }

  void Init(const std::vector<std::uint8_t>& frozen)
  {
    const InterfaceComplex& in = *R.In;
    P = in.Points;
    T = in.Triangles;
    const std::size_t np = in.NumberOfPoints(), nt = in.NumberOfTriangles();
    Cls = R.Class;
    Id = R.ClassId;
    VAlive.assign(np, 1);
    Dirty.assign(np, 1);
    CollapseDirty.assign(np, 1);
    Frozen = frozen;
    Origin.resize(np);
    for (std::size_t v = 0; v < np; ++v)
      Origin[v] = static_cast<std::int32_t>(v);
    TPatch = R.TriPatch;
    TAlive.assign(nt, 1);
    TRef = R.TriNormal;
    VT.assign(np, {});
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        VT[T[3 * t + k]].push_back(static_cast<std::int32_t>(t));
    Hint.assign(np, -1);
    for (std::size_t v = 0; v < np; ++v)
      if (Cls[v] == Surface && !VT[v].empty())
        Hint[v] = VT[v][0];
    PatchTriangles.assign(R.PatchPairs.size(), 0);
    for (std::size_t t = 0; t < nt; ++t)
      ++PatchTriangles[TPatch[t]];
  }

  void EdgeTris(std::int32_t a, std::int32_t b, std::vector<std::int32_t>& out) const
  {
    out.clear();
    for (const std::int32_t t : VT[a])
      if (Contains(Tri(t), b))
        out.push_back(t);
  }
  bool IsFeature(const std::vector<std::int32_t>& e) const
  {
    return !(e.size() == 2 && TPatch[e[0]] == TPatch[e[1]]);
  }
  std::int32_t CurveOf(const std::vector<std::int32_t>& e) const
  {
    std::vector<std::int32_t> sig;
    for (const std::int32_t t : e)
      sig.push_back(TPatch[t]);
    std::sort(sig.begin(), sig.end());
    sig.erase(std::unique(sig.begin(), sig.end()), sig.end());
    const auto it = R.CurveOfSignature.find(sig);
    return it == R.CurveOfSignature.end() ? -1 : it->second;
  }
  void Neighbours(std::int32_t v, std::vector<std::int32_t>& out) const
  {
    out.clear();
    for (const std::int32_t t : VT[v])
      for (int k = 0; k < 3; ++k)
        if (Tri(t)[k] != v)
          out.push_back(Tri(t)[k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  bool AnyFrozen(const std::vector<std::int32_t>& tris) const
  {
    for (const std::int32_t t : tris)
      for (int k = 0; k < 3; ++k)
        if (Frozen[Tri(t)[k]])
          return true;
    return false;
  }

  /// Project x onto the input where vertex class / id says it belongs.
  /// `hint` (patch vertices; may be null): an input triangle near x, updated to the nearest.
  bool Project(
    std::uint8_t cls, std::int32_t id, const P3& x, P3& out, std::int32_t* hint = nullptr) const
  {
    const double radius = 2 * L + H;
    if (cls == Surface)
    {
      double d2;
      return R.NearestOnPatch(x, id, radius, out, d2, hint);
    }
    if (cls == Curve)
      return R.NearestOnCurve(x, id, radius, out);
    return false;
  }

  /// A triangle after an operation: its vertex positions, the normal it had before (unit) and
  /// its input normal.
  struct Candidate
  {
    P3 A, B, C;
    P3 Before, Ref;
  };
  bool Count(int k) const
  {
    ++W().GuardWhy[k];
    return false;
  }
  /// A triangle of an operation's result: its corners (NewVertex for a vertex a split inserts)
  /// and its patch.
  static constexpr std::int32_t NewVertex = -2;
  struct NewTriangle
  {
    std::int32_t V[3];
    std::int32_t Patch;
  };
  /// The smallest cosine between a triangle of w's fan and the mean normal of w's fan in that
  /// triangle's patch, with triangles `removed` replaced by `added` and positions `pos`
  /// (-1 for a degenerate fan).
  template <typename Pos>
  double FanCosine(std::int32_t w, const std::vector<std::int32_t>& removed,
    const std::vector<NewTriangle>& added, Pos pos) const
  {
    std::vector<std::pair<std::int32_t, P3>>& fan = W().Fan; // (patch, normal)
    fan.clear();
    auto take = [&](const std::int32_t* q, std::int32_t patch)
    { fan.emplace_back(patch, Cross(Sub(pos(q[1]), pos(q[0])), Sub(pos(q[2]), pos(q[0])))); };
    if (w >= 0)
      for (const std::int32_t t : VT[w])
        if (std::find(removed.begin(), removed.end(), t) == removed.end())
          take(Tri(t), TPatch[t]);
    for (const NewTriangle& t : added)
      if (t.V[0] == w || t.V[1] == w || t.V[2] == w)
        take(t.V, t.Patch);
    // The mean normal of each patch of the fan (summed in fan order), then each triangle's.
    std::vector<std::pair<std::int32_t, P3>>& means = W().Mean;
    means.clear();
    for (const auto& f : fan)
    {
      auto it = std::find_if(means.begin(), means.end(),
        [&](const std::pair<std::int32_t, P3>& m) { return m.first == f.first; });
      if (it == means.end())
        means.push_back(f);
      else
        it->second = Add(it->second, f.second);
    }
    double worst = 1;
    for (const auto& f : fan)
    {
      const P3& mean = std::find_if(means.begin(), means.end(),
        [&](const std::pair<std::int32_t, P3>& m) {
          return m.first == f.first;
        })->second;
      const double len = Norm(mean), li = Norm(f.second);
      if (!(len > 0) || !(li > 0))
        return -1;
      worst = std::min(worst, Dot(mean, f.second) / (len * li));
    }
    return worst;
  }
  /// Whether, after the operation, two triangles of w's fan (one of them added) cross: the
  /// exact pair test of the final check, for the corners on junction curves and points, whose
  /// fans span several patches.
  template <typename Pos>
  bool FanCrosses(std::int32_t w, const std::vector<std::int32_t>& removed,
    const std::vector<NewTriangle>& added, Pos pos) const
  {
    Scratch& scratch = W();
    std::vector<std::int32_t>& ids = scratch.Cross.Ids;   // global ids of the local points
    std::vector<double>& pts = scratch.Cross.Points;      // local points
    std::vector<std::int32_t>& tris = scratch.Cross.Tris; // 3 local ids each
    std::vector<std::uint8_t>& isNew = scratch.Cross.IsNew;
    ids.clear();
    pts.clear();
    tris.clear();
    isNew.clear();
    auto local = [&](std::int32_t g)
    {
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids[i] == g)
          return static_cast<std::int32_t>(i);
      ids.push_back(g);
      const P3 x = pos(g);
      pts.insert(pts.end(), x.begin(), x.end());
      return static_cast<std::int32_t>(ids.size() - 1);
    };
    auto take = [&](const std::int32_t* q, bool fresh)
    {
      for (int k = 0; k < 3; ++k)
        tris.push_back(local(q[k]));
      isNew.push_back(fresh);
    };
    if (w >= 0)
      for (const std::int32_t t : VT[w])
        if (std::find(removed.begin(), removed.end(), t) == removed.end())
          take(Tri(t), false);
    for (const NewTriangle& t : added)
      if (t.V[0] == w || t.V[1] == w || t.V[2] == w)
        take(t.V, true);
    const std::size_t n = isNew.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if ((isNew[i] || isNew[j]) && TrianglesCross(pts, &tris[3 * i], &tris[3 * j], L))
          return true;
    return false;
  }
  /// The fold guard: after the operation (triangles `removed` replaced by `added`, vertex
  /// positions `pos`), the fan of every corner of an added triangle, in each patch, has all
  /// its triangles within FoldCosine of the fan's mean normal, or no worse than before; and
  /// no two triangles of a junction corner's fan cross. Such
  /// a fan projects onto the plane of that normal without overlap, so its triangles cannot
  /// cross each other; without this guard the intersections the final check finds are almost
  /// all pairs in one fan (a fold).
  template <typename Pos>
  bool Folds(
    const std::vector<std::int32_t>& removed, const std::vector<NewTriangle>& added, Pos pos) const
  {
    std::vector<std::int32_t>& corners = W().Cross.Corners;
    corners.clear();
    for (const NewTriangle& t : added)
      corners.insert(corners.end(), t.V, t.V + 3);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    for (const std::int32_t w : corners)
      if ((w >= 0 ? Cls[w] : NewClass) != Surface && FanCrosses(w, removed, added, pos))
      {
        ++W().FoldRefusals;
        return true;
      }
    double after = 1;
    for (const std::int32_t w : corners)
      after = std::min(after, FanCosine(w, removed, added, pos));
    if (after >= FoldCosine)
      return false;
    double before = 1;
    for (const std::int32_t w : corners)
      if (w >= 0)
        before = std::min(before, FanCosine(w, {}, {}, [&](std::int32_t v) { return X(v); }));
    if (after >= before && after > 0)
      return false;
    ++W().FoldRefusals;
    return true;
  }
  std::uint8_t NewClass = Surface;          // the class of the vertex a split inserts
  static constexpr double FoldCosine = 0.2; // about 78 degrees
  /// The guards of every operation.
  bool Acceptable(const std::vector<Candidate>& cands, double oldMin, double guard) const
  {
    const double need = std::min(guard, oldMin + Improve) - 1e-9;
    const double tanNeed = std::tan(need * M_PI / 180.0);
    const double tiny = 1e-12 * L * L;
    for (const Candidate& c : cands)
    {
      const P3 n = Cross(Sub(c.B, c.A), Sub(c.C, c.A));
      const double len = Norm(n);
      if (len <= tiny)
        return Count(0);
      const P3 u = Scale(n, 1.0 / len);
      if (Dot(u, c.Before) < 0.5)
        return Count(1);
      if (Dot(u, c.Ref) < 0.2)
        return Count(2);
      if (AngleKey::BelowTan(MinAngleKey(c.A, c.B, c.C), need, tanNeed))
        return Count(3);
    }
    return true;
  }
  /// The tetrahedron triangle t sweeps when one of its corners moves to (or a new vertex
  /// appears at) y.
  void AddTet(
    std::vector<P3>& tets, std::vector<std::int32_t>& sides, std::int32_t t, const P3& y) const
  {
    const std::int32_t* q = Tri(t);
    tets.push_back(X(q[0]));
    tets.push_back(X(q[1]));
    tets.push_back(X(q[2]));
    tets.push_back(y);
    sides.push_back(R.PatchPairs[TPatch[t]].first);
    sides.push_back(R.PatchPairs[TPatch[t]].second);
  }
  /// The tetrahedra triangles `tris` (but those in `skip`) sweep when a corner moves to y,
  /// gathered for Swept().
  void AddTets(const std::vector<std::int32_t>& tris, const P3& y,
    const std::vector<std::int32_t>* skip = nullptr) const
  {
    for (const std::int32_t t : tris)
      if (!skip || std::find(skip->begin(), skip->end(), t) == skip->end())
        AddTet(W().SweepTets, W().SweepSides, t, y);
  }
  /// Whether the tetrahedra gathered by AddTets move a voxel centre (CentreGuard::Sweeps);
  /// empties the gathering.
  bool Swept() const
  {
    Scratch& w = W();
    const bool swept = Centres.Sweeps(w.SweepTets, w.SweepSides, w.Sums, w.CentreRejected);
    w.SweepTets.clear();
    w.SweepSides.clear();
    return swept;
  }
  /// Normal offsets tried when the voxel-centre guard refuses a patch vertex's position.
  std::array<double, 4> Offsets() const
  {
    const double d = Par.MaximumDistance * H;
    return { 0.3 * d, -0.3 * d, 0.6 * d, -0.6 * d };
  }
  /// The unit sum of the (area-weighted) normals of the triangles around `vs`.
  P3 RingNormal(std::initializer_list<std::int32_t> vs) const
  {
    P3 n{ 0, 0, 0 };
    for (const std::int32_t v : vs)
      for (const std::int32_t t : VT[v])
        n = Add(n, TriCross(t));
    return Unit(n);
  }
  double MinAngleOf(const std::vector<std::int32_t>& tris) const
  {
    if (tris.empty())
      return 180;
    AngleKey m;
    for (std::size_t i = 0; i < tris.size(); ++i)
    {
      const std::int32_t* q = Tri(tris[i]);
      const AngleKey k = MinAngleKey(X(q[0]), X(q[1]), X(q[2]));
      if (i == 0 || k.Below(m))
        m = k;
    }
    return m.Degrees();
  }

  /// v's ring changed: v and its neighbours are relaxed again.
  void Touch(std::int32_t v)
  {
    Dirty[v] = CollapseDirty[v] = 1;
    if (!TouchStamp.empty())
      TouchStamp[v] = TouchClock;
    for (const std::int32_t t : VT[v])
      for (int k = 0; k < 3; ++k)
      {
        Dirty[Tri(t)[k]] = CollapseDirty[Tri(t)[k]] = 1;
        if (!TouchStamp.empty())
          TouchStamp[Tri(t)[k]] = TouchClock;
      }
  }
  /// The clean-up's pass (from 1) when each vertex's ring last changed (empty before it).
  std::vector<std::uint32_t> TouchStamp;
  std::uint32_t TouchClock = 0;
  std::vector<std::uint32_t> Failed; // per triangle: the clean-up pass it was tried in vain
  void RemoveFrom(std::int32_t v, std::int32_t t)
  {
    auto& l = VT[v];
    l.erase(std::find(l.begin(), l.end(), t));
  }

  //------------------------------------------------------------------ edges of the mesh
  /// Every edge (a, b), a < b, sorted: each vertex's larger neighbours in vertex order (no
  /// global sort), by blocks of vertices on all threads, the blocks joined in order.
  void Edges(std::vector<std::pair<std::int32_t, std::int32_t>>& out) const
  {
    constexpr std::int64_t block = 16384;
    const std::int64_t nv = static_cast<std::int64_t>(VT.size());
    std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> parts(
      static_cast<std::size_t>((nv + block - 1) / block));
    ParallelForEach(static_cast<std::int64_t>(parts.size()),
      [&](int, std::int64_t p)
      {
        std::vector<std::int32_t> nb;
        std::vector<std::pair<std::int32_t, std::int32_t>>& part =
          parts[static_cast<std::size_t>(p)];
        for (std::int64_t v = p * block; v < std::min(nv, (p + 1) * block); ++v)
        {
          if (VT[static_cast<std::size_t>(v)].empty())
            continue;
          const std::int32_t a = static_cast<std::int32_t>(v);
          Neighbours(a, nb);
          for (const std::int32_t b : nb)
            if (b > a)
              part.emplace_back(a, b);
        }
      });
    out.clear();
    for (const auto& part : parts)
      out.insert(out.end(), part.begin(), part.end());
  }

  //------------------------------------------------------------------ split
  bool Split(std::int32_t a, std::int32_t b)
  {
    std::vector<std::int32_t> e;
    EdgeTris(a, b, e);
    if (e.empty() || AnyFrozen(e))
      return false;
    std::uint8_t cls;
    std::int32_t id;
    if (IsFeature(e))
    {
      if (Cls[a] == Surface || Cls[b] == Surface)
        return false;
      cls = Curve;
      id = CurveOf(e);
      if (id < 0)
        return false;
    }
    else
    {
      cls = Surface;
      id = TPatch[e[0]];
    }
    P3 m;
    std::int32_t hint = cls == Surface ? Hint[a] : -1;
    if (!Project(cls, id, Scale(Add(X(a), X(b)), 0.5), m, &hint))
      return false;
    std::vector<Candidate> cands;
    for (const std::int32_t t : e)
    {
      const std::int32_t* q = Tri(t);
      int i = 0;
      while (!((q[i] == a || q[i] == b) && (q[(i + 1) % 3] == a || q[(i + 1) % 3] == b)))
        ++i;
      const P3 before = Unit(TriCross(t));
      const P3 u = X(q[i]), w = X(q[(i + 1) % 3]), o = X(q[(i + 2) % 3]);
      cands.push_back({ u, m, o, before, TRef[t] });
      cands.push_back({ m, w, o, before, TRef[t] });
    }
    if (!Acceptable(cands, MinAngleOf(e), OpGuard))
      return false;
    {
      std::vector<NewTriangle> added;
      for (const std::int32_t t : e)
      {
        const std::int32_t* q = Tri(t);
        int i = 0;
        while (!((q[i] == a || q[i] == b) && (q[(i + 1) % 3] == a || q[(i + 1) % 3] == b)))
          ++i;
        const std::int32_t u = q[i], w = q[(i + 1) % 3], o = q[(i + 2) % 3];
        added.push_back({ { u, NewVertex, o }, TPatch[t] });
        added.push_back({ { NewVertex, w, o }, TPatch[t] });
      }
      NewClass = cls;
      if (Folds(e, added, [&](std::int32_t v) { return v == NewVertex ? m : X(v); }))
        return false;
    }
    if (Centres.On)
    {
      AddTets(e, m);
      if (Swept())
        return false;
    }
    const std::int32_t mv = static_cast<std::int32_t>(VAlive.size());
    P.insert(P.end(), m.begin(), m.end());
    Cls.push_back(cls);
    Id.push_back(id);
    VAlive.push_back(1);
    if (!S.empty())
      S.push_back(R.SizeAt(m, 2 * L + H, 0.5 * (S[a] + S[b])));
    Dirty.push_back(1);
    CollapseDirty.push_back(1);
    Frozen.push_back(0);
    Origin.push_back(-1);
    Hint.push_back(cls == Surface ? hint : -1);
    VT.emplace_back();
    for (const std::int32_t t : e)
    {
      std::int32_t q[3] = { Tri(t)[0], Tri(t)[1], Tri(t)[2] };
      int i = 0;
      while (!((q[i] == a || q[i] == b) && (q[(i + 1) % 3] == a || q[(i + 1) % 3] == b)))
        ++i;
      const std::int32_t u = q[i], w = q[(i + 1) % 3], o = q[(i + 2) % 3];
      const std::int32_t nt = static_cast<std::int32_t>(TAlive.size());
      T[3 * static_cast<std::size_t>(t) + (i + 1) % 3] = mv; // (u, m, o)
      (void)u;
      const std::int32_t add[3] = { mv, w, o };
      T.insert(T.end(), add, add + 3);
      TPatch.push_back(TPatch[t]);
      TAlive.push_back(1);
      TRef.push_back(TRef[t]);
      ++PatchTriangles[TPatch[t]];
      RemoveFrom(w, t);
      VT[w].push_back(nt);
      VT[o].push_back(nt);
      VT[mv].push_back(t);
      VT[mv].push_back(nt);
    }
    Touch(mv);
    return true;
  }

  //------------------------------------------------------------------ collapse
  bool Reject(int why)
  {
    ++W().Why[why];
    return false;
  }
  /// The part of collapsing a into b that does not depend on where b ends: the edge's
  /// triangles, the triangles that change (and what they become), the smallest angle they
  /// replace, and the guards that read only the connectivity (classes, frozen vertices, the link
  /// condition, curve loops, vanishing patches, copies). TryCollapse tries up to nine positions
  /// for one edge; each (a, b, whether b moves) is planned once per TryCollapse.
  struct CollapsePlan
  {
    std::int32_t A = -1, B = -1;
    bool MoveB = false;
    int Why = -1;         // the refusal (Reject's reason), -1: the plan holds
    bool Checked = false; // CheckCollapse has run
    std::vector<std::int32_t> E, Changed, Old;
    std::vector<NewTriangle> Added;
    double OldMin = -1; // the smallest angle of Old, once needed (-1: not yet)
  };
  /// Per worker (the thread running one share of a parallel phase; 0 outside them): the
  /// scratch of the operations (none allocates per attempt) and the counters they keep, summed
  /// where they are reported.
  struct Scratch
  {
    // Collapse (its plans: moved b, kept b, b into a) and MoveTo.
    std::array<CollapsePlan, 3> Plans;
    std::vector<std::int32_t> Na, Nb, Common, Opposite, Oa, Ob;
    std::vector<Candidate> Cands;
    std::vector<NewTriangle> Added;
    // The fold guard (FanCosine, FanCrosses, Folds).
    std::vector<std::pair<std::int32_t, P3>> Fan, Mean;
    struct
    {
      std::vector<std::int32_t> Ids, Tris, Corners;
      std::vector<double> Points;
      std::vector<std::uint8_t> IsNew;
    } Cross;
    // The voxel-centre guard (AddTets, Swept).
    std::vector<P3> SweepTets;
    std::vector<std::int32_t> SweepSides;
    std::vector<std::pair<std::array<long, 4>, int>> Sums;
    // Relax.
    std::vector<std::int32_t> Relax[3];
    // Counters: refusals by the voxel-centre guard, by the guards of Acceptable (degenerate,
    // turned, off-input, angle), by the fold guard, collapse refusals by reason (Reject).
    std::int64_t CentreRejected = 0;
    std::int64_t GuardWhy[4] = { 0, 0, 0, 0 };
    std::int64_t FoldRefusals = 0;
    std::int64_t Why[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
    // A parallel phase's operations done and refused, and triangles removed per patch.
    std::int64_t Done = 0, Refused = 0;
    // Flip in a parallel phase: the cell it runs in (-1: none), and whether it stopped there
    // for want of ownership.
    std::int64_t Gate = -1;
    bool Gated = false;
    std::vector<std::int64_t> PatchRemoved;
    std::vector<std::size_t> Deferred; // items left to the serial pass after the phases
  };
  mutable std::vector<Scratch> Workers = std::vector<Scratch>(1);
  Scratch& W() const { return Workers[static_cast<std::size_t>(CurrentWorker)]; }
  /// A counter summed over the workers.
  template <typename F>
  std::int64_t Total(F&& f) const
  {
    std::int64_t n = 0;
    for (const Scratch& w : Workers)
      n += f(w);
    return n;
  }
  std::int64_t CentreRejections() const
  {
    return Total([](const Scratch& w) { return w.CentreRejected; });
  }
  /// The diagnostics' sums (MM_REMESH_TIMING): collapse refusals by reason, guard refusals by
  /// reason, fold refusals.
  long long WhyTotal(int k) const
  {
    return static_cast<long long>(Total([k](const Scratch& w) { return w.Why[k]; }));
  }
  long long GuardTotal(int k) const
  {
    return static_cast<long long>(Total([k](const Scratch& w) { return w.GuardWhy[k]; }));
  }
  long long FoldTotal() const
  {
    return static_cast<long long>(Total([](const Scratch& w) { return w.FoldRefusals; }));
  }
  /// Plan (a, b, moveB) into p, the cheap part: false (p.Why set) when the classes or frozen
  /// vertices refuse; the triangles that change (the smallest angle they replace: on first need).
  bool PlanCollapse(std::int32_t a, std::int32_t b, bool moveB, CollapsePlan& p)
  {
    p.A = a;
    p.B = b;
    p.MoveB = moveB;
    p.Why = 0;
    if (Cls[a] == Fixed || Frozen[a] || Frozen[b])
      return false;
    std::vector<std::int32_t>& e = p.E;
    EdgeTris(a, b, e);
    if (e.empty())
      return false;
    const bool feature = IsFeature(e);
    if (Cls[a] == Curve)
    {
      if (!feature || Cls[b] == Surface)
        return false;
      if (Cls[b] == Curve && Id[b] != Id[a])
        return false;
      if (CurveOf(e) != Id[a])
        return false;
    }
    else if (feature)
      return false;
    if (moveB && Cls[b] == Fixed)
      return false;
    if (AnyFrozen(VT[a]) || (moveB && AnyFrozen(VT[b])))
      return false;
    p.Why = -1;
    p.Checked = false;
    std::vector<std::int32_t>& changed = p.Changed;
    changed.clear();
    for (const std::int32_t t : VT[a])
      if (std::find(e.begin(), e.end(), t) == e.end())
        changed.push_back(t);
    if (moveB)
      for (const std::int32_t t : VT[b])
        if (std::find(e.begin(), e.end(), t) == e.end())
          changed.push_back(t);
    p.Old.assign(changed.begin(), changed.end());
    p.Old.insert(p.Old.end(), e.begin(), e.end());
    p.OldMin = -1; // found when a position first passes the length guard
    return true;
  }
  /// The rest of the plan, when a position has passed the cheap guards: false (p.Why set)
  /// when the link condition, a curve loop, a vanishing patch or a copy refuses; what the
  /// changed triangles become.
  bool CheckCollapse(CollapsePlan& p)
  {
    const std::int32_t a = p.A, b = p.B;
    const std::vector<std::int32_t>& e = p.E;
    p.Checked = true;
    // Link condition: the common neighbours of a and b are the opposite vertices of the edge.
    p.Why = 1;
    Scratch& w = W();
    std::vector<std::int32_t>&na = w.Na, &nb = w.Nb, &common = w.Common, &opposite = w.Opposite;
    common.clear();
    opposite.clear();
    Neighbours(a, na);
    Neighbours(b, nb);
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    for (const std::int32_t t : e)
      for (int k = 0; k < 3; ++k)
        if (Tri(t)[k] != a && Tri(t)[k] != b)
          opposite.push_back(Tri(t)[k]);
    std::sort(opposite.begin(), opposite.end());
    if (std::adjacent_find(opposite.begin(), opposite.end()) != opposite.end())
      return false;
    if (common != opposite)
      return false;
    // A curve loop of 3 edges (a-b, a-o, b-o all on curves) would degenerate.
    p.Why = 2;
    if (Cls[a] == Curve)
      for (const std::int32_t o : opposite)
        if (Cls[o] != Surface)
        {
          std::vector<std::int32_t>&oa = w.Oa, &ob = w.Ob;
          EdgeTris(a, o, oa);
          EdgeTris(b, o, ob);
          if (IsFeature(oa) && IsFeature(ob))
            return false;
        }
    // No patch may vanish.
    p.Why = 3;
    for (const std::int32_t t : e)
    {
      int lost = 0;
      for (const std::int32_t u : e)
        lost += TPatch[u] == TPatch[t];
      // (In a parallel phase the count at the colour's start less what this worker removed
      // since: exact where one cell owns all the patch's removable triangles, and where
      // several do, never below the 2 that PatchSafe leaves.)
      const std::size_t pt = static_cast<std::size_t>(TPatch[t]);
      if (PatchTriangles[pt] - (Colour >= 0 ? W().PatchRemoved[pt] : 0) - lost < 2)
        return false;
    }
    // No triangle may become a copy of another.
    p.Why = 6;
    for (const std::int32_t t : VT[a])
    {
      if (std::find(e.begin(), e.end(), t) != e.end())
        continue;
      std::array<std::int32_t, 3> s{ Tri(t)[0], Tri(t)[1], Tri(t)[2] };
      for (auto& v : s)
        if (v == a)
          v = b;
      std::sort(s.begin(), s.end());
      for (const std::int32_t u : VT[b])
      {
        std::array<std::int32_t, 3> r{ Tri(u)[0], Tri(u)[1], Tri(u)[2] };
        std::sort(r.begin(), r.end());
        if (r == s)
          return false;
      }
    }
    p.Why = -1;
    p.Added.clear();
    for (const std::int32_t t : p.Changed)
    {
      NewTriangle n{ { Tri(t)[0], Tri(t)[1], Tri(t)[2] }, TPatch[t] };
      for (auto& v : n.V)
        if (v == a)
          v = b;
      p.Added.push_back(n);
    }
    return true;
  }
  /// Collapse a into b, the kept vertex b ending at x (only inside TryCollapse: its plans are
  /// valid until the mesh changes).
  bool Collapse(std::int32_t a, std::int32_t b, const P3& x)
  {
    const bool moveB = x != X(b);
    Scratch& w = W();
    // This (a, b, moveB)'s plan, else the first free one (TryCollapse frees all three, and
    // plans at most three).
    CollapsePlan* plan = nullptr;
    for (CollapsePlan& p : w.Plans)
      if ((p.A == a && p.B == b && p.MoveB == moveB) || (!plan && p.A < 0))
        plan = &p;
    if (plan->A < 0)
      PlanCollapse(a, b, moveB, *plan);
    if (plan->Why >= 0)
      return Reject(plan->Why);
    const std::vector<std::int32_t>& e = plan->E;
    // No edge may grow longer than Hi (adaptive: of the mean of the kept vertex's length, b's
    // or, moved, the mean of both, and the neighbour's).
    const double kept = S.empty() ? 0 : moveB ? 0.5 * (S[a] + S[b]) : S[b];
    auto tooLong = [&](std::int32_t v)
    {
      const double hi = S.empty() ? Hi : 4.0 / 3.0 * (0.5 * (S[v] + kept));
      return Dist2(X(v), x) > hi * hi;
    };
    // (These guards refuse most collapses and are cheap: before the angles.)
    for (const std::int32_t t : VT[a])
      for (int k = 0; k < 3; ++k)
        if (Tri(t)[k] != a && Tri(t)[k] != b && tooLong(Tri(t)[k]))
          return Reject(4);
    if (moveB)
      for (const std::int32_t t : VT[b])
        for (int k = 0; k < 3; ++k)
          if (Tri(t)[k] != a && Tri(t)[k] != b && tooLong(Tri(t)[k]))
            return Reject(4);
    std::vector<Candidate>& cands = w.Cands;
    cands.clear();
    auto pos = [&](std::int32_t v) { return (v == a || v == b) ? x : X(v); };
    for (const std::int32_t t : plan->Changed)
    {
      const std::int32_t* q = Tri(t);
      cands.push_back({ pos(q[0]), pos(q[1]), pos(q[2]), Unit(TriCross(t)), TRef[t] });
    }
    // A junction curve's vertices move only along it and its edges never flip, so a curve
    // refuses most collapses under the 30-degree target and keeps edges well under L (on AAL
    // at L = 2: 1.51 on average). The early rounds hold collapses along curves only to
    // EarlyGuard (the MinimumAngle floor); the last two rounds and the clean-up, with the
    // target again, repair the patches around them.
    const double guard = Cls[a] == Curve && EarlyRound ? std::min(Guard, EarlyGuard) : OpGuard;
    if (plan->OldMin < 0)
      plan->OldMin = MinAngleOf(plan->Old);
    if (!Acceptable(cands, plan->OldMin, guard))
      return Reject(5);
    if (!plan->Checked && !CheckCollapse(*plan))
      return Reject(plan->Why);
    // (Before the fold guard: it refuses about 7 times as often and costs half as much.)
    // No voxel centre changes side: a moves to x (every triangle of a), then b does (the
    // triangles of b but the edge's, which are flat by then).
    if (Centres.On)
    {
      AddTets(VT[a], x);
      if (moveB)
        AddTets(VT[b], x, &e);
      if (Swept())
        return Reject(7);
    }
    if (Folds(plan->Old, plan->Added, pos))
      return Reject(8);
    // Apply.
    for (const std::int32_t t : e)
    {
      TAlive[t] = 0;
      if (Colour >= 0)
        ++w.PatchRemoved[static_cast<std::size_t>(TPatch[t])]; // summed after the phase
      else
        --PatchTriangles[TPatch[t]];
      for (int k = 0; k < 3; ++k)
        RemoveFrom(Tri(t)[k], t);
    }
    for (const std::int32_t t : VT[a])
    {
      for (int k = 0; k < 3; ++k)
        if (T[3 * static_cast<std::size_t>(t) + k] == a)
          T[3 * static_cast<std::size_t>(t) + k] = b;
      VT[b].push_back(t);
    }
    VT[a].clear();
    VAlive[a] = 0;
    if (!S.empty())
      S[b] = R.SizeAt(x, 2 * L + H, kept);
    SetX(b, x);
    Touch(b);
    return true;
  }

  bool TryCollapse(std::int32_t a, std::int32_t b)
  {
    for (CollapsePlan& p : W().Plans)
      p.A = -1; // the plans of the last edge are stale
    if (Cls[a] > Cls[b])
      std::swap(a, b);
    if (Cls[a] == Fixed)
      return false;
    if (Cls[a] < Cls[b])
      return Collapse(a, b, X(b));
    // Same class: the midpoint on the input, else either end; for patch vertices refused by
    // the voxel-centre guard, the midpoint offset along the normal (a vertex may sit up to
    // MaximumDistance off the input: the chord then wraps the centre instead of cutting it).
    P3 m;
    std::int32_t hint = Cls[a] == Surface ? Hint[a] : -1;
    const bool projected = Project(Cls[a], Id[a], Scale(Add(X(a), X(b)), 0.5), m, &hint);
    const std::int64_t refusals = W().CentreRejected;
    if (projected && Collapse(a, b, m))
    {
      if (hint >= 0)
        Hint[b] = hint;
      return true;
    }
    if (Collapse(a, b, X(b)) || Collapse(b, a, X(a)))
      return true;
    // Then a quarter of the way from either end, on the input.
    if (projected)
      for (const double w : { 0.25, 0.75 })
      {
        P3 y;
        std::int32_t h = hint;
        if (Project(Cls[a], Id[a], Add(Scale(X(a), w), Scale(X(b), 1 - w)), y, &h) &&
          Collapse(a, b, y))
          return true;
      }
    if (projected && Cls[a] == Surface && W().CentreRejected > refusals)
    {
      const P3 n = RingNormal({ a, b });
      for (const double d : Offsets())
        if (Collapse(a, b, Add(m, Scale(n, d))))
          return true;
    }
    return false;
  }

  //------------------------------------------------------------------ flip
  bool Flip(std::int32_t a, std::int32_t b)
  {
    std::vector<std::int32_t> e;
    EdgeTris(a, b, e);
    if (e.size() != 2 || IsFeature(e) || AnyFrozen(e))
      return false;
    // t1 holds the directed edge a -> b.
    std::int32_t t1 = e[0], t2 = e[1];
    auto hasDirected = [&](std::int32_t t, std::int32_t u, std::int32_t w)
    {
      const std::int32_t* q = Tri(t);
      for (int k = 0; k < 3; ++k)
        if (q[k] == u && q[(k + 1) % 3] == w)
          return true;
      return false;
    };
    if (!hasDirected(t1, a, b))
      std::swap(t1, t2);
    if (!hasDirected(t1, a, b) || !hasDirected(t2, b, a))
      return false;
    auto third = [&](std::int32_t t)
    {
      const std::int32_t* q = Tri(t);
      for (int k = 0; k < 3; ++k)
        if (q[k] != a && q[k] != b)
          return q[k];
      return std::int32_t(-1);
    };
    const std::int32_t c = third(t1), d = third(t2);
    if (c == d || c < 0 || d < 0)
      return false;
    if ((Cls[a] == Surface && VT[a].size() <= 3) || (Cls[b] == Surface && VT[b].size() <= 3))
      return false;
    for (const std::int32_t t : VT[c])
      if (Contains(Tri(t), d))
        return false; // c-d is already an edge
    const P3 xa = X(a), xb = X(b), xc = X(c), xd = X(d);
    // The smallest angles before and after, compared first without atan2 (most edges end here).
    const AngleKey o1 = MinAngleKey(xa, xb, xc), o2 = MinAngleKey(xb, xa, xd);
    const AngleKey k1 = MinAngleKey(xc, xa, xd), k2 = MinAngleKey(xd, xb, xc);
    const AngleKey oldKey = o2.Below(o1) ? o2 : o1, newKey = k2.Below(k1) ? k2 : k1;
    if (!oldKey.Below(newKey))
      return false;
    const double oldMin = oldKey.Degrees(), newMin = newKey.Degrees();
    if (newMin <= oldMin + 0.5)
      return false;
    const P3 n1 = Unit(TriCross(t1)), n2 = Unit(TriCross(t2));
    const P3 before = Unit(Add(n1, n2));
    const P3 ref = Unit(Add(TRef[t1], TRef[t2]));
    const P3 m1 = Unit(Cross(Sub(xa, xc), Sub(xd, xc))), m2 = Unit(Cross(Sub(xb, xd), Sub(xc, xd)));
    if (Dot(m1, m2) < 0.5 || Dot(m1, before) < 0.5 || Dot(m2, before) < 0.5)
      return false;
    if (!Acceptable({ { xc, xa, xd, before, ref }, { xd, xb, xc, before, ref } }, oldMin, OpGuard))
      return false;
    // In a parallel phase (Gate: the cell) what follows reads and writes the rings of b, c and
    // d: left to the serial pass unless the cell owns them whole (a's ring it owns already).
    {
      Scratch& w = W();
      if (w.Gate >= 0 && !(Inner(b, w.Gate) && Inner(c, w.Gate) && Inner(d, w.Gate)))
      {
        w.Gated = true;
        return false;
      }
    }
    if (Folds({ t1, t2 }, { { { c, a, d }, TPatch[t1] }, { { d, b, c }, TPatch[t1] } },
          [&](std::int32_t v) { return X(v); }))
      return false;
    // The tetrahedron of the four corners: t1 = (a, b, c) and d.
    if (Centres.On &&
      Centres.Sweeps({ xa, xb, xc, xd },
        { R.PatchPairs[TPatch[t1]].first, R.PatchPairs[TPatch[t1]].second }, W().Sums,
        W().CentreRejected))
      return false;
    // (a, b, c), (b, a, d) -> (c, a, d), (d, b, c)
    const std::int32_t q1[3] = { c, a, d }, q2[3] = { d, b, c };
    std::copy(q1, q1 + 3, &T[3 * static_cast<std::size_t>(t1)]);
    std::copy(q2, q2 + 3, &T[3 * static_cast<std::size_t>(t2)]);
    TRef[t1] = TRef[t2] = ref;
    RemoveFrom(a, t2);
    RemoveFrom(b, t1);
    VT[c].push_back(t2);
    VT[d].push_back(t1);
    Touch(c);
    Touch(d);
    return true;
  }

  /// A curve vertex's two neighbours along its curve (of its neighbours `nb`, those across a
  /// feature edge) into `out`; false unless there are exactly two. `e`: scratch.
  bool CurveNeighbours(std::int32_t v, const std::vector<std::int32_t>& nb,
    std::vector<std::int32_t>& out, std::vector<std::int32_t>& e) const
  {
    out.clear();
    for (const std::int32_t u : nb)
    {
      EdgeTris(v, u, e);
      if (IsFeature(e))
        out.push_back(u);
    }
    return out.size() == 2;
  }

  //------------------------------------------------------------------ relaxation
  bool Relax(std::int32_t v)
  {
    if (Cls[v] == Fixed || Frozen[v] || VT[v].empty())
      return false;
    std::vector<std::int32_t>& nb = W().Relax[0];
    Neighbours(v, nb);
    for (const std::int32_t u : nb)
      if (Frozen[u])
        return false;
    const P3 x = X(v);
    const std::int64_t refusalsBefore = W().CentreRejected;
    P3 target;
    if (Cls[v] == Surface)
    {
      // Area-weighted centroid of the ring's triangles, moved in the tangent plane.
      P3 c{ 0, 0, 0 }, n{ 0, 0, 0 };
      double w = 0;
      for (const std::int32_t t : VT[v])
      {
        const std::int32_t* q = Tri(t);
        const P3 cr = TriCross(t);
        const double area = Norm(cr);
        c = Add(c, Scale(Add(Add(X(q[0]), X(q[1])), X(q[2])), area / 3.0));
        w += area;
        n = Add(n, cr);
      }
      if (w <= 0)
        return false;
      c = Scale(c, 1.0 / w);
      n = Unit(n);
      const P3 d = Sub(c, x);
      target = Add(x, Sub(d, Scale(n, Dot(d, n))));
    }
    else
    {
      std::vector<std::int32_t>& curveNb = W().Relax[1];
      if (!CurveNeighbours(v, nb, curveNb, W().Relax[2]))
        return false;
      target = Add(x, Scale(Sub(Scale(Add(X(curveNb[0]), X(curveNb[1])), 0.5), x), 0.5));
    }
    // A vertex whose move toward its target is under 2 % of L is relaxed already (tested
    // before the projections too: most of the calls in the later rounds end here).
    if (Dist2(x, target) < 4e-4 * L * L)
      return false;
    const double oldMin = MinAngleOf(VT[v]);
    const P3 n = RingNormal({ v });
    // The target, then half way, each projected onto the input; then (a patch vertex the
    // voxel-centre guard refused) the projected target offset along the normal.
    const std::array<double, 4> offsets = Offsets();
    P3 projected{ 0, 0, 0 };
    bool hasProjected = false;
    std::int32_t h = -1, projectedHint = -1;
    for (std::size_t c = 0; c < 2 + offsets.size(); ++c)
    {
      P3 y;
      if (c < 2)
      {
        h = Cls[v] == Surface ? Hint[v] : -1;
        if (!Project(Cls[v], Id[v], Add(x, Scale(Sub(target, x), c == 0 ? 1.0 : 0.5)), y, &h))
          continue;
        if (c == 0)
        {
          projected = y;
          hasProjected = true;
          projectedHint = h;
        }
      }
      else
      {
        if (!hasProjected || Cls[v] != Surface || W().CentreRejected == refusalsBefore)
          return false;
        y = Add(projected, Scale(n, offsets[c - 2]));
        h = projectedHint;
      }
      // A vertex whose full move is under 2 % of L is relaxed already.
      if (Dist2(x, y) < (c == 0 ? 4e-4 : 1e-12) * L * L)
        return false;
      if (MoveTo(v, y, oldMin))
      {
        if (h >= 0)
          Hint[v] = h;
        return true;
      }
    }
    return false;
  }

  /// Move v to y if every guard of a move holds (angles against oldMin, fold, voxel centres).
  bool MoveTo(std::int32_t v, const P3& y, double oldMin)
  {
    std::vector<Candidate>& cands = W().Cands;
    cands.clear();
    for (const std::int32_t t : VT[v])
    {
      const std::int32_t* q = Tri(t);
      auto pos = [&](std::int32_t u) { return u == v ? y : X(u); };
      cands.push_back({ pos(q[0]), pos(q[1]), pos(q[2]), Unit(TriCross(t)), TRef[t] });
    }
    if (!Acceptable(cands, oldMin, OpGuard))
      return false;
    // The voxel-centre guard before the fold guard (cheaper, and refuses more often).
    if (Centres.On)
    {
      AddTets(VT[v], y);
      if (Swept())
        return false;
    }
    {
      std::vector<NewTriangle>& added = W().Added;
      added.clear();
      for (const std::int32_t t : VT[v])
        added.push_back({ { Tri(t)[0], Tri(t)[1], Tri(t)[2] }, TPatch[t] });
      if (Folds(VT[v], added, [&](std::int32_t u) { return u == v ? y : X(u); }))
        return false;
    }
    SetX(v, y);
    if (!S.empty())
      S[v] = R.SizeAt(y, 2 * L + H, S[v]);
    Touch(v);
    return true;
  }

  /// The clean-up's relaxation of a vertex by its ring's smallest angle: positions around it
  /// (a patch vertex: in its tangent plane, 8 directions; a curve vertex: along the curve,
  /// both ways; 3 step lengths each) ranked by the smallest angle of its ring there, the best
  /// few that raise it projected onto the input (its patch or its curve) and tried (every
  /// guard of a move).
  bool Optimize(std::int32_t v)
  {
    if (Cls[v] == Fixed || Frozen[v] || VT[v].empty())
      return false;
    std::vector<std::int32_t> nb;
    Neighbours(v, nb);
    double mean = 0;
    for (const std::int32_t u : nb)
    {
      if (Frozen[u])
        return false;
      mean += std::sqrt(Dist2(X(u), X(v)));
    }
    mean /= std::max<std::size_t>(1, nb.size());
    const P3 x = X(v);
    // The directions to try: two in the tangent plane (each at 8 angles), or the curve's
    // tangent (both ways).
    std::vector<P3> dirs;
    if (Cls[v] == Surface)
    {
      const P3 n = RingNormal({ v });
      const P3 ref = std::fabs(n[0]) < 0.9 ? P3{ 1, 0, 0 } : P3{ 0, 1, 0 };
      const P3 e1 = Unit(Cross(n, ref)), e2 = Cross(n, e1);
      for (int k = 0; k < 8; ++k)
      {
        const double a = k * M_PI / 4;
        dirs.push_back(Add(Scale(e1, std::cos(a)), Scale(e2, std::sin(a))));
      }
    }
    else
    {
      std::vector<std::int32_t> curveNb, e;
      if (!CurveNeighbours(v, nb, curveNb, e))
        return false;
      const P3 t = Unit(Sub(X(curveNb[1]), X(curveNb[0])));
      dirs = { t, Scale(t, -1.0) };
    }
    auto ringMin = [&](const P3& y)
    {
      AngleKey m;
      for (std::size_t i = 0; i < VT[v].size(); ++i)
      {
        const std::int32_t* q = Tri(VT[v][i]);
        auto pos = [&](std::int32_t u) { return u == v ? y : X(u); };
        const AngleKey k = MinAngleKey(pos(q[0]), pos(q[1]), pos(q[2]));
        if (i == 0 || k.Below(m))
          m = k;
      }
      return m.Degrees();
    };
    const double oldMin = ringMin(x);
    std::vector<std::pair<double, P3>> ranked;
    for (const double step : { 0.3, 0.15, 0.05 })
      for (const P3& d : dirs)
      {
        const P3 y = Add(x, Scale(d, step * mean));
        const double m = ringMin(y);
        if (m > oldMin + 0.1)
          ranked.emplace_back(-m, y);
      }
    std::sort(ranked.begin(), ranked.end(),
      [](const std::pair<double, P3>& p, const std::pair<double, P3>& q)
      { return p.first < q.first; });
    for (std::size_t i = 0; i < ranked.size() && i < 4; ++i)
    {
      P3 y;
      std::int32_t h = Cls[v] == Surface ? Hint[v] : -1;
      if (Project(Cls[v], Id[v], ranked[i].second, y, &h) && MoveTo(v, y, oldMin))
      {
        if (Cls[v] == Surface)
          Hint[v] = h;
        return true;
      }
    }
    return false;
  }

  //------------------------------------------------------------------ parallel phases
  // The rounds' collapses, flips and relaxations run on all threads, with the same result for
  // any thread count. Space is cut into cubic cells of side 3 M (M = max(8 voxels, 4 L)),
  // coloured by the parities of their indices (8 colours). An operation phase snapshots the
  // vertex positions, gives each item (an edge or a vertex) the cell of its vertex, and runs
  // the colours in turn; within a colour, its cells in parallel, each cell's items in the
  // phase's order. A colour's cell K owns the vertices whose snapshot lies in K grown by M
  // (RegionOf: at most one cell of a colour per vertex, so two cells of a colour never share
  // a vertex), and an operation runs there only if it reads and writes owned vertices and
  // triangles alone: its vertices and every corner of their triangles are Inner (themselves
  // and their whole ring owned). Every guard then sees only K's data, which no other cell of
  // the colour touches, so each cell computes what it would alone. A collapse that could
  // take a patch below 2 triangles within the colour (the patch has fewer than 2 triangles
  // outside the colour's owned ones) waits too. The items refused this way (near the cells'
  // boundaries, or by the patch rule) run after the 8 colours, serially, in order.
  struct CellGrid
  {
    double Origin[3] = { 0, 0, 0 };
    double Side = 1, Margin = 0;
    std::int32_t N[3] = { 1, 1, 1 };
  } Cells;
  std::vector<std::int32_t> HomeCell; // 3 per vertex: the snapshot's cell indices
  // Per vertex and axis k: bit 2k near the low side of its cell, bit 2k + 1 near the high side.
  std::vector<std::uint8_t> NearSide;
  int Colour = -1; // the colour running (-1: serial)
  std::uint32_t PhaseStamp = 0;
  std::vector<std::uint32_t> InnerStamp;
  std::vector<std::uint8_t> InnerValue;
  std::vector<std::uint8_t> PatchSafe; // per patch, during a collapse colour

  void SetUpCells()
  {
    const InterfaceComplex& in = *R.In;
    double lo[3] = { 0, 0, 0 }, hi[3] = { 0, 0, 0 };
    for (std::size_t v = 0; v < in.NumberOfPoints(); ++v)
      for (int k = 0; k < 3; ++k)
      {
        const double x = in.Points[3 * v + k];
        lo[k] = v == 0 ? x : std::min(lo[k], x);
        hi[k] = v == 0 ? x : std::max(hi[k], x);
      }
    Cells.Margin = std::max(8 * H, 4 * L);
    Cells.Side = 3 * Cells.Margin;
    for (int k = 0; k < 3; ++k)
    {
      Cells.Origin[k] = lo[k] - Cells.Margin;
      Cells.N[k] = 1 +
        static_cast<std::int32_t>(
          std::min(1e6, std::floor((hi[k] - lo[k] + 2 * Cells.Margin) / Cells.Side)));
    }
  }
  /// Each vertex's cell at its current position.
  void Snapshot()
  {
    const std::size_t np = VAlive.size();
    HomeCell.resize(3 * np);
    NearSide.resize(np);
    InnerStamp.resize(np, 0);
    InnerValue.resize(np, 0);
    const double m = Cells.Margin / Cells.Side;
    ParallelFor(static_cast<std::int64_t>(np), 20000,
      [&](int, std::int64_t v0, std::int64_t v1)
      {
        for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        {
          std::uint8_t near = 0;
          for (int k = 0; k < 3; ++k)
          {
            const double f = (P[3 * v + k] - Cells.Origin[k]) / Cells.Side;
            const double c = std::floor(f);
            const std::int32_t i = static_cast<std::int32_t>(
              std::min<double>(Cells.N[k] - 1, std::max(0.0, std::isfinite(c) ? c : 0.0)));
            const double frac = f - i;
            HomeCell[3 * v + k] = i;
            if (frac < m)
              near |= static_cast<std::uint8_t>(1u << (2 * k));
            else if (frac > 1 - m)
              near |= static_cast<std::uint8_t>(2u << (2 * k));
          }
          NearSide[v] = near;
        }
      });
  }
  /// Cell c (x fastest) of the grid: its indices, its colour (the parities), its region id (the
  /// numbering RegionOf uses).
  void CellOf(std::size_t c, std::size_t ijk[3]) const
  {
    ijk[0] = c % static_cast<std::size_t>(Cells.N[0]);
    ijk[1] = (c / static_cast<std::size_t>(Cells.N[0])) % static_cast<std::size_t>(Cells.N[1]);
    ijk[2] = c / (static_cast<std::size_t>(Cells.N[0]) * static_cast<std::size_t>(Cells.N[1]));
  }
  static int ColourOf(const std::size_t ijk[3])
  {
    return static_cast<int>((ijk[0] & 1) | (ijk[1] & 1) << 1 | (ijk[2] & 1) << 2);
  }
  std::int64_t RegionId(const std::size_t ijk[3]) const
  {
    std::int64_t id = 0;
    for (int k = 2; k >= 0; --k)
      id = id * (Cells.N[k] + 2) + static_cast<std::int64_t>(ijk[k] + 1);
    return id;
  }
  /// The cell id of colour `colour` whose grown region holds v's snapshot, or -1.
  std::int64_t RegionOf(std::int32_t v, int colour) const
  {
    std::int64_t id = 0;
    for (int k = 2; k >= 0; --k)
    {
      const std::int32_t i = HomeCell[3 * static_cast<std::size_t>(v) + k];
      const int parity = (colour >> k) & 1;
      std::int32_t j;
      if ((i & 1) == parity)
        j = i;
      else if (NearSide[v] & (1u << (2 * k)))
        j = i - 1;
      else if (NearSide[v] & (2u << (2 * k)))
        j = i + 1;
      else
        return -1;
      id = id * (Cells.N[k] + 2) + (j + 1);
    }
    return id;
  }
  /// Whether v is owned by K and has its whole ring owned by K (cached for the colour, by v's
  /// owner only: a ring changes only by its owner's operations, which keep it owned; a vertex
  /// K does not own is not Inner, and its ring and cache are not touched).
  bool Inner(std::int32_t v, std::int64_t K)
  {
    if (RegionOf(v, Colour) != K)
      return false;
    if (InnerStamp[v] != PhaseStamp)
    {
      bool inner = true;
      for (const std::int32_t t : VT[v])
        for (int k = 0; k < 3 && inner; ++k)
          inner = RegionOf(Tri(t)[k], Colour) == K;
      InnerValue[v] = inner;
      InnerStamp[v] = PhaseStamp;
    }
    return InnerValue[v] != 0;
  }
  /// Whether an operation on a (owned by K) and, if b >= 0, on edge (a, b) reads and writes
  /// K's vertices and triangles alone: a, b and every corner of their triangles Inner.
  bool Local(std::int32_t a, std::int32_t b, std::int64_t K)
  {
    if (!Inner(a, K))
      return false;
    if (b >= 0 && !Inner(b, K))
      return false; // (b not a neighbour of a: the operation fails anyway, run it serially)
    for (const std::int32_t v : { a, b })
      if (v >= 0)
        for (const std::int32_t t : VT[v])
          for (int k = 0; k < 3; ++k)
            if (!Inner(Tri(t)[k], K))
              return false;
    return true;
  }
  /// Runs op(item, K) for items [0, n), item i at the cell of vertex vertexOf(i), by colours
  /// as above (K: the cell id; -1 in the serial pass). op returns false to leave its item to
  /// the serial pass. `collapses`: the phase removes triangles (the patch rule).
  template <typename VertexOf, typename Op>
  void RunByCells(std::size_t n, VertexOf vertexOf, Op op, bool collapses)
  {
    Snapshot();
    const std::size_t cells =
      static_cast<std::size_t>(Cells.N[0]) * Cells.N[1] * static_cast<std::size_t>(Cells.N[2]);
    // The items of each cell, in order (a counting sort).
    std::vector<std::int64_t> start(cells + 1, 0);
    std::vector<std::uint32_t> cellOf(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t v = static_cast<std::size_t>(vertexOf(i));
      cellOf[i] = static_cast<std::uint32_t>(
        (static_cast<std::size_t>(HomeCell[3 * v + 2]) * Cells.N[1] + HomeCell[3 * v + 1]) *
          Cells.N[0] +
        HomeCell[3 * v]);
      ++start[cellOf[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
      start[c + 1] += start[c];
    std::vector<std::size_t> items(n);
    {
      std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        items[static_cast<std::size_t>(fill[cellOf[i]]++)] = i;
    }
    const int threads = std::max(1, GetNumberOfThreads());
    if (Workers.size() < static_cast<std::size_t>(threads))
      Workers.resize(static_cast<std::size_t>(threads));
    for (Scratch& w : Workers)
      w.PatchRemoved.assign(PatchTriangles.size(), 0);
    for (int colour = 0; colour < 8; ++colour)
    {
      std::vector<std::size_t> todo;
      for (std::size_t c = 0; c < cells; ++c)
      {
        std::size_t ijk[3];
        CellOf(c, ijk);
        if (ColourOf(ijk) == colour && start[c + 1] > start[c])
          todo.push_back(c);
      }
      if (todo.empty())
        continue;
      Colour = colour;
      ++PhaseStamp;
      if (collapses)
      {
        // Triangles the colour may remove: all three corners owned by one of its cells. A
        // patch is safe when 2 of its triangles are not among them, or when one cell owns all
        // of those (then that cell alone counts the patch down, exactly).
        const std::size_t np = PatchTriangles.size();
        std::vector<std::vector<std::int64_t>> part(static_cast<std::size_t>(threads)),
          owners(static_cast<std::size_t>(threads));
        auto join = [](std::int64_t a, std::int64_t b)
        { return a == -1 ? b : (b == -1 || a == b ? a : -2); };
        ParallelFor(static_cast<std::int64_t>(TAlive.size()), 50000,
          [&](int worker, std::int64_t t0, std::int64_t t1)
          {
            std::vector<std::int64_t>& owned = part[static_cast<std::size_t>(worker)];
            std::vector<std::int64_t>& owner = owners[static_cast<std::size_t>(worker)];
            owned.assign(np, 0);
            owner.assign(np, -1);
            for (std::int64_t t = t0; t < t1; ++t)
              if (TAlive[static_cast<std::size_t>(t)])
              {
                const std::int32_t* q = Tri(static_cast<std::int32_t>(t));
                const std::int64_t k0 = RegionOf(q[0], colour);
                if (k0 >= 0 && RegionOf(q[1], colour) == k0 && RegionOf(q[2], colour) == k0)
                {
                  const std::size_t pt =
                    static_cast<std::size_t>(TPatch[static_cast<std::size_t>(t)]);
                  ++owned[pt];
                  owner[pt] = join(owner[pt], k0);
                }
              }
          });
        std::vector<std::int64_t> owned(np, 0), owner(np, -1);
        for (std::size_t w = 0; w < part.size(); ++w)
          for (std::size_t q = 0; q < part[w].size(); ++q)
          {
            owned[q] += part[w][q];
            owner[q] = join(owner[q], owners[w][q]);
          }
        PatchSafe.resize(np);
        for (std::size_t q = 0; q < np; ++q)
          PatchSafe[q] = PatchTriangles[q] - owned[q] >= 2 || owner[q] >= 0;
      }
      ParallelForEach(static_cast<std::int64_t>(todo.size()),
        [&](int worker, std::int64_t ti)
        {
          CurrentWorker = worker;
          const std::size_t c = todo[static_cast<std::size_t>(ti)];
          std::size_t ijk[3];
          CellOf(c, ijk);
          const std::int64_t K = RegionId(ijk);
          for (std::int64_t q = start[c]; q < start[c + 1]; ++q)
          {
            const std::size_t i = items[static_cast<std::size_t>(q)];
            if (!op(i, K))
              W().Deferred.push_back(i);
          }
          CurrentWorker = 0;
        });
      Colour = -1;
      for (Scratch& w : Workers)
        for (std::size_t q = 0; q < w.PatchRemoved.size(); ++q)
        {
          PatchTriangles[q] -= w.PatchRemoved[q];
          w.PatchRemoved[q] = 0;
        }
    }
    std::vector<std::size_t> deferred;
    for (Scratch& w : Workers)
    {
      deferred.insert(deferred.end(), w.Deferred.begin(), w.Deferred.end());
      w.Deferred.clear();
    }
    std::sort(deferred.begin(), deferred.end());
    Res.CellItems += static_cast<std::int64_t>(n - deferred.size());
    Res.SerialItems += static_cast<std::int64_t>(deferred.size());
    for (const std::size_t i : deferred)
      op(i, -1);
  }
  /// The operations done and refused in the phases, summed over the workers and reset.
  std::pair<std::int64_t, std::int64_t> TakeCounts()
  {
    std::pair<std::int64_t, std::int64_t> n{ 0, 0 };
    for (Scratch& w : Workers)
    {
      n.first += w.Done;
      n.second += w.Refused;
      w.Done = w.Refused = 0;
    }
    return n;
  }

  //------------------------------------------------------------------ the loop
  bool Run(const ProgressFunction& progress, double lo, double hi)
  {
    std::vector<std::pair<std::int32_t, std::int32_t>> edges;
    const int n = Par.Iterations;
    // MM_REMESH_TIMING=1 prints the phases to stderr.
    PhaseTimer timer("remesh", "MM_REMESH_TIMING");
    SetUpCells();
    for (int it = 0; it < n; ++it)
    {
      // No operation leaves a changed triangle below the smaller of QualityTarget and the
      // smallest angle it replaces (MinimumAngle is the hard floor under that).
      EarlyRound = it < n - 2;
      OpGuard = std::max(EarlyRound ? std::min(Guard, EarlyGuard) : Guard, QualityTarget);
      auto report = [&](int phase)
      { return ReportProgress(progress, lo + (hi - lo) * (it * 4 + phase) / (4.0 * n)); };
      if (!report(0))
        return false;
      // Split long edges, longest first.
      Edges(edges);
      {
        std::vector<std::tuple<double, std::int32_t, std::int32_t>> order;
        for (const auto& ab : edges)
        {
          const double l2 = Dist2(X(ab.first), X(ab.second));
          const double hi = HiOf(ab.first, ab.second);
          if (l2 > hi * hi)
            order.emplace_back(S.empty() ? -l2 : -l2 / (hi * hi), ab.first, ab.second);
        }
        std::sort(order.begin(), order.end());
        for (const auto& o : order)
        {
          const std::int32_t a = std::get<1>(o), b = std::get<2>(o);
          if (!VAlive[a] || !VAlive[b] || Dist2(X(a), X(b)) <= HiOf(a, b) * HiOf(a, b))
            continue;
          if (Split(a, b))
            ++Res.Splits;
          else
            ++Res.RejectedOperations;
        }
      }
      timer.Lap(("split, centre refusals " + std::to_string(CentreRejections())).c_str());
      if (!report(1))
        return false;
      // Collapse short edges, shortest first; an edge tried before is tried again only when
      // the ring of one of its ends changed since.
      Edges(edges);
      {
        std::vector<std::tuple<double, std::int32_t, std::int32_t>> order;
        const std::vector<std::uint8_t> changed = CollapseDirty;
        std::fill(CollapseDirty.begin(), CollapseDirty.end(), 0);
        for (const auto& ab : edges)
        {
          if (!changed[ab.first] && !changed[ab.second])
            continue;
          const double l2 = Dist2(X(ab.first), X(ab.second));
          const double lo = LoOf(ab.first, ab.second);
          if (l2 < lo * lo)
            order.emplace_back(S.empty() ? l2 : l2 / (lo * lo), ab.first, ab.second);
        }
        std::sort(order.begin(), order.end());
        RunByCells(
          order.size(), [&](std::size_t i) { return std::get<1>(order[i]); },
          [&](std::size_t i, std::int64_t K)
          {
            const std::int32_t a = std::get<1>(order[i]), b = std::get<2>(order[i]);
            if (!VAlive[a])
              return true;
            if (K >= 0)
            {
              if (!Local(a, b, K))
                return false;
              for (const std::int32_t t : VT[a])
                if (Contains(Tri(t), b) && !PatchSafe[static_cast<std::size_t>(TPatch[t])])
                  return false;
            }
            if (!VAlive[b] || Dist2(X(a), X(b)) >= LoOf(a, b) * LoOf(a, b))
              return true;
            if (TryCollapse(a, b))
              ++W().Done;
            else
              ++W().Refused;
            return true;
          },
          true);
        const auto counts = TakeCounts();
        Res.Collapses += counts.first;
        Res.RejectedOperations += counts.second;
      }
      if (std::getenv("MM_REMESH_TIMING"))
        std::fprintf(stderr,
          "remesh: collapse refusals: class %lld link %lld curve %lld patch %lld long %lld guard "
          "%lld copy %lld centre %lld fold %lld\n",
          WhyTotal(0), WhyTotal(1), WhyTotal(2), WhyTotal(3), WhyTotal(4), WhyTotal(5), WhyTotal(6),
          WhyTotal(7), WhyTotal(8));
      if (std::getenv("MM_REMESH_TIMING"))
        std::fprintf(stderr,
          "remesh: guard refusals (all ops): degenerate %lld turned %lld off-input %lld angle "
          "%lld\n",
          GuardTotal(0), GuardTotal(1), GuardTotal(2), GuardTotal(3));
      timer.Lap(("collapse, centre refusals " + std::to_string(CentreRejections())).c_str());
      if (!report(2))
        return false;
      // Flips that raise the smallest angle.
      for (int pass = 0; pass < 2; ++pass)
      {
        Edges(edges);
        RunByCells(
          edges.size(), [&](std::size_t i) { return edges[i].first; },
          [&](std::size_t i, std::int64_t K)
          {
            const std::int32_t a = edges[i].first, b = edges[i].second;
            if (!VAlive[a])
              return true;
            // a's ring owned: Flip's cheap tests read only that (and its ring vertices'
            // triangles), then Flip asks the cell for the rest (Gate) before its guards.
            if (K >= 0 && !Inner(a, K))
              return false;
            Scratch& w = W();
            w.Gate = K;
            w.Gated = false;
            const bool flipped = Flip(a, b);
            w.Gate = -1;
            if (w.Gated)
            {
              w.Gated = false;
              return false;
            }
            if (flipped)
              ++w.Done;
            return true;
          },
          false);
        Res.Flips += TakeCounts().first;
      }
      timer.Lap(("flip, centre refusals " + std::to_string(CentreRejections())).c_str());
      if (!report(3))
        return false;
      // Tangential relaxation with projection, one pass over the vertices whose ring changed
      // since they were last tried (all of them in the first round). A second pass gave the
      // same fidelity on the phantoms (mean 3.17 degrees over the ten at L = 2 either way) for
      // 8 % more time on Brodmann.
      RunByCells(
        VAlive.size(), [](std::size_t v) { return static_cast<std::int32_t>(v); },
        [&](std::size_t i, std::int64_t K)
        {
          const std::int32_t v = static_cast<std::int32_t>(i);
          if (!VAlive[v] || !Dirty[v])
            return true;
          if (K >= 0 && !Local(v, -1, K))
            return false;
          Dirty[v] = 0;
          if (Relax(v))
            ++W().Done;
          return true;
        },
        false);
      Res.Relaxations += TakeCounts().first;
      timer.Lap(("relax, centre refusals " + std::to_string(CentreRejections())).c_str());
    }
    // Clean-up toward QualityTarget: each triangle below it gets, in turn, flips of its
    // edges, the collapse of its shortest edge, relaxations of its corners; each accepted
    // only if no changed triangle ends below the smaller of QualityTarget and the smallest
    // angle it replaces plus Improve (so the worst around it rises, or all reach the target),
    // and every guard holds (MinimumAngle, fold, voxel centres, distance).
    EarlyRound = false;
    OpGuard = std::max(Guard, QualityTarget);
    Improve = 0.1;
    for (int pass = 0; pass < 8; ++pass)
    {
      // The triangles below the target, found on all threads (by blocks, joined in order),
      // then taken in order, each tested again when its turn comes.
      if (pass == 0)
      {
        TouchStamp.assign(VAlive.size(), 0);
        Failed.assign(TAlive.size(), 0);
      }
      constexpr std::int64_t block = 65536;
      const std::int64_t nt = static_cast<std::int64_t>(TAlive.size());
      std::vector<std::vector<std::int32_t>> found(
        static_cast<std::size_t>((nt + block - 1) / block));
      ParallelForEach(static_cast<std::int64_t>(found.size()),
        [&](int, std::int64_t b)
        {
          for (std::int64_t t = b * block; t < std::min(nt, (b + 1) * block); ++t)
          {
            const std::int32_t* q = &T[3 * static_cast<std::size_t>(t)];
            if (TAlive[static_cast<std::size_t>(t)] &&
              MinAngle(X(q[0]), X(q[1]), X(q[2])) < QualityTarget)
              found[static_cast<std::size_t>(b)].push_back(static_cast<std::int32_t>(t));
          }
        });
      bool any = false;
      TouchClock = static_cast<std::uint32_t>(pass + 1);
      for (const std::vector<std::int32_t>& list : found)
        for (const std::int32_t t : list)
        {
          if (!TAlive[t])
            continue;
          const std::int32_t* q = &T[3 * static_cast<std::size_t>(t)];
          // Tried in vain in an earlier pass and no corner's ring changed since: skipped.
          if (Failed[t] != 0 && TouchStamp[q[0]] < Failed[t] && TouchStamp[q[1]] < Failed[t] &&
            TouchStamp[q[2]] < Failed[t])
            continue;
          if (MinAngle(X(q[0]), X(q[1]), X(q[2])) >= QualityTarget)
            continue;
          const std::int32_t vs[3] = { q[0], q[1], q[2] };
          bool done = false;
          for (int k = 0; k < 3 && !done; ++k)
            if (Flip(vs[k], vs[(k + 1) % 3]))
            {
              ++Res.Flips;
              done = true;
            }
          if (done)
          {
            any = true;
            continue;
          }
          int shortest = 0;
          for (int k = 1; k < 3; ++k)
            if (Dist2(X(vs[k]), X(vs[(k + 1) % 3])) <
              Dist2(X(vs[shortest]), X(vs[(shortest + 1) % 3])))
              shortest = k;
          if (TryCollapse(vs[shortest], vs[(shortest + 1) % 3]))
          {
            ++Res.Collapses;
            any = true;
            continue;
          }
          bool moved = false;
          for (const std::int32_t v : vs)
            if (Optimize(v) || Relax(v))
            {
              ++Res.Relaxations;
              any = moved = true;
              break;
            }
          if (!moved)
            Failed[t] = TouchClock;
        }
      if (std::getenv("MM_REMESH_TIMING"))
        std::fprintf(stderr,
          "clean-up pass %d: flips %lld collapses %lld relax %lld; guard: deg %lld turned %lld off "
          "%lld angle %lld; centre %lld fold %lld\n",
          pass, (long long)Res.Flips, (long long)Res.Collapses, (long long)Res.Relaxations,
          GuardTotal(0), GuardTotal(1), GuardTotal(2), GuardTotal(3), (long long)CentreRejections(),
          FoldTotal());
      if (!any)
        break;
    }
    Improve = 0;
    OpGuard = Guard;
    if (std::getenv("MM_REMESH_TIMING"))
      std::fprintf(stderr, "remesh: %lld items in the cells, %lld in the serial passes\n",
        static_cast<long long>(Res.CellItems), static_cast<long long>(Res.SerialItems));
    timer.Lap(("clean-up, centre refusals " + std::to_string(CentreRejections()) +
      ", fold refusals " + std::to_string(FoldTotal()))
                .c_str());
    return ReportProgress(progress, hi);
  }

  /// Compact into `out`; origins of the kept vertices.
  void Extract(
    InterfaceComplex& out, std::vector<std::int32_t>& origin, std::vector<std::uint8_t>& cls) const
  {
    const InterfaceComplex& in = *R.In;
    out.Clear();
    out.NumberOfLabels = in.NumberOfLabels;
    std::vector<std::int32_t> map(VAlive.size(), -1);
    origin.clear();
    cls.clear();
    for (std::size_t v = 0; v < VAlive.size(); ++v)
      if (VAlive[v] && !VT[v].empty())
      {
        map[v] = static_cast<std::int32_t>(origin.size());
        origin.push_back(Origin[v]);
        cls.push_back(Frozen[v] ? static_cast<std::uint8_t>(Fixed) : Cls[v]); // frozen: kept
        out.Points.insert(out.Points.end(), &P[3 * v], &P[3 * v] + 3);
      }
    for (std::size_t t = 0; t < TAlive.size(); ++t)
      if (TAlive[t])
      {
        for (int k = 0; k < 3; ++k)
          out.Triangles.push_back(map[T[3 * t + k]]);
        out.Inner.push_back(R.PatchPairs[TPatch[t]].first);
        out.Outer.push_back(R.PatchPairs[TPatch[t]].second);
      }
    VertexTriangles vt;
    BuildVertexTriangles(out, vt);
    ComputeLabelCounts(out, vt);
  }
};

/// Vertex classes and the curves of the input.
// Every triangle edge as (smaller end, larger end, triangle), sorted: each edge's triangles
// next to each other, in triangle order.
std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t>> EdgeTriangles(
  const InterfaceComplex& in)
{
  // Bucketed by the smaller end (a counting sort), each vertex's few entries then sorted: the
  // order of one global sort of the tuples, without it.
  const std::size_t nt = in.NumberOfTriangles(), np = in.NumberOfPoints();
  std::vector<std::int64_t> start(np + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      ++start[static_cast<std::size_t>(
                std::min(in.Triangles[3 * t + k], in.Triangles[3 * t + (k + 1) % 3])) +
        1];
  for (std::size_t v = 0; v < np; ++v)
    start[v + 1] += start[v];
  std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t>> e(3 * nt);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
      {
        const std::int32_t a = in.Triangles[3 * t + k], b = in.Triangles[3 * t + (k + 1) % 3];
        e[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] =
          std::make_tuple(std::min(a, b), std::max(a, b), static_cast<std::int32_t>(t));
      }
  }
  ParallelFor(static_cast<std::int64_t>(np), 16384,
    [&](int, std::int64_t v0, std::int64_t v1)
    {
      for (std::int64_t v = v0; v < v1; ++v)
        std::sort(e.begin() + start[static_cast<std::size_t>(v)],
          e.begin() + start[static_cast<std::size_t>(v) + 1]);
    });
  return e;
}

void Classify(const InterfaceComplex& in, Reference& R)
{
  const std::size_t np = in.NumberOfPoints(), nt = in.NumberOfTriangles();
  R.In = &in;
  R.TriPatch.resize(nt);
  R.TriNormal.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const auto key = std::make_pair(in.Inner[t], in.Outer[t]);
    auto it = R.PatchOfPair.find(key);
    if (it == R.PatchOfPair.end())
    {
      it = R.PatchOfPair.emplace(key, static_cast<std::int32_t>(R.PatchPairs.size())).first;
      R.PatchPairs.push_back(key);
    }
    R.TriPatch[t] = it->second;
    const std::int32_t* q = &in.Triangles[3 * t];
    R.TriNormal[t] = Unit(Cross(Sub(R.X(q[1]), R.X(q[0])), Sub(R.X(q[2]), R.X(q[0]))));
  }
  // Edges with their triangles.
  const std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t>> e = EdgeTriangles(in);
  std::vector<int> featureCount(np, 0);
  std::vector<std::int32_t> firstCurve(np, -1);
  std::vector<std::uint8_t> mixed(np, 0);
  for (std::size_t i = 0; i < e.size();)
  {
    std::size_t j = i;
    std::vector<std::int32_t> sig;
    while (j < e.size() && std::get<0>(e[j]) == std::get<0>(e[i]) &&
      std::get<1>(e[j]) == std::get<1>(e[i]))
    {
      sig.push_back(R.TriPatch[std::get<2>(e[j])]);
      ++j;
    }
    const bool feature = !(j - i == 2 && sig[0] == sig[1]);
    if (feature)
    {
      std::sort(sig.begin(), sig.end());
      sig.erase(std::unique(sig.begin(), sig.end()), sig.end());
      auto it = R.CurveOfSignature.find(sig);
      if (it == R.CurveOfSignature.end())
        it = R.CurveOfSignature.emplace(sig, static_cast<std::int32_t>(R.CurveOfSignature.size()))
               .first;
      const std::int32_t a = std::get<0>(e[i]), b = std::get<1>(e[i]);
      R.Segments.push_back(a);
      R.Segments.push_back(b);
      R.SegCurve.push_back(it->second);
      for (const std::int32_t v : { a, b })
      {
        ++featureCount[v];
        if (firstCurve[v] < 0)
          firstCurve[v] = it->second;
        else if (firstCurve[v] != it->second)
          mixed[v] = 1;
      }
    }
    i = j;
  }
  R.Class.assign(np, Fixed);
  R.ClassId.assign(np, -1);
  std::vector<std::int32_t> patchOf(np, -2);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t v = in.Triangles[3 * t + k];
      if (patchOf[v] == -2)
        patchOf[v] = R.TriPatch[t];
      else if (patchOf[v] != R.TriPatch[t])
        patchOf[v] = -1;
    }
  for (std::size_t v = 0; v < np; ++v)
  {
    if (in.LabelCount.size() == np && in.LabelCount[v] >= 4)
      continue;
    if (featureCount[v] == 0 && patchOf[v] >= 0)
    {
      R.Class[v] = Surface;
      R.ClassId[v] = patchOf[v];
    }
    else if (featureCount[v] == 2 && !mixed[v])
    {
      R.Class[v] = Curve;
      R.ClassId[v] = firstCurve[v];
    }
  }
}

struct MaterialShape
{
  bool Present = false, Closed = false, Manifold = false, Oriented = false;
  std::int64_t Components = 0, Genus = 0;
};

std::vector<MaterialShape> Shapes(const InterfaceComplex& c)
{
  MaterialTriangles mt;
  GroupByMaterial(c, mt);
  std::vector<MaterialShape> out(static_cast<std::size_t>(c.NumberOfLabels) + 1);
  // Each material's triangles, oriented outward, its vertices numbered locally (in order of
  // first use), so that each analysis costs its own material's size; the analyses run on all
  // threads (each material's on its own).
  std::vector<std::vector<std::int64_t>> tris(out.size());
  std::vector<std::size_t> vertices(out.size(), 0);
  std::vector<std::int64_t> local(c.NumberOfPoints(), -1);
  std::vector<std::int32_t> used;
  for (int l = -1; l < c.NumberOfLabels; ++l)
  {
    std::vector<std::int64_t>& t3 = tris[static_cast<std::size_t>(l + 1)];
    auto add = [&](std::int32_t v)
    {
      if (local[v] < 0)
      {
        local[v] = static_cast<std::int64_t>(used.size());
        used.push_back(v);
      }
      t3.push_back(local[v]);
    };
    for (std::int64_t q = mt.Begin(l); q < mt.End(l); ++q)
    {
      const std::int64_t t = mt.Triangles[q] >> 1;
      const bool flip = mt.Triangles[q] & 1;
      const std::int32_t* v = &c.Triangles[3 * t];
      add(v[0]);
      add(flip ? v[2] : v[1]);
      add(flip ? v[1] : v[2]);
    }
    vertices[static_cast<std::size_t>(l + 1)] = used.size();
    for (const std::int32_t v : used)
      local[v] = -1;
    used.clear();
  }
  ParallelForEach(static_cast<std::int64_t>(out.size()),
    [&](int, std::int64_t m)
    {
      const std::size_t i = static_cast<std::size_t>(m);
      if (tris[i].empty())
        return;
      const MeshTopology topo = AnalyzeTopology(vertices[i], tris[i]);
      MaterialShape& s = out[i];
      s.Present = true;
      s.Closed = topo.Closed();
      s.Manifold = topo.NonManifoldVertices == 0 && topo.NonManifoldEdges == 0;
      s.Oriented = topo.MisorientedEdges == 0;
      s.Components = topo.Components;
      s.Genus = topo.Genus;
    });
  return out;
}

/// Minimum-norm normal offsets of the patch vertices that bring the kept volumes back.
/// A vertex whose move would take a triangle below `guard`, or whose total offset would pass
/// `maxOffset[v]` (the distance it may still go from the input), or that would move a voxel
/// centre to the other side, or that would make one of its triangles cross a triangle around a
/// neighbour on a junction curve or point (`edge`: the target edge length, for the pair test),
/// stays where it is and no longer moves.
void CorrectVolumes(InterfaceComplex& c, const std::vector<std::uint8_t>& cls,
  const std::vector<std::uint8_t>& keep, const std::vector<double>& target, double guard,
  const std::vector<double>& maxOffset, const CentreGuard& centres, double edge)
{
  std::vector<double> moved(c.NumberOfPoints(), 0.0); // total offset so far
  VertexTriangles vt;
  BuildVertexTriangles(c, vt);
  std::vector<std::uint8_t> movable(c.NumberOfPoints());
  for (std::size_t v = 0; v < movable.size(); ++v)
    movable[v] = cls[v] == Surface;
  auto X = [&](std::int32_t v) {
    return P3{ c.Points[3 * v], c.Points[3 * v + 1], c.Points[3 * v + 2] };
  };
  auto ringMin = [&](std::size_t v)
  {
    double m = 180;
    for (std::int64_t q = vt.Offsets[v]; q < vt.Offsets[v + 1]; ++q)
    {
      const std::int32_t* t = &c.Triangles[3 * static_cast<std::size_t>(vt.Triangles[q])];
      m = std::min(m, MinAngle(X(t[0]), X(t[1]), X(t[2])));
    }
    return m;
  };
  const std::size_t np = c.NumberOfPoints(), nt = c.NumberOfTriangles();
  const int nl = c.NumberOfLabels + 1;
  // Patch of each surface vertex (its first triangle's pair).
  std::map<std::pair<std::int32_t, std::int32_t>, int> patchId;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  std::vector<int> tp(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const auto key = std::make_pair(c.Inner[t], c.Outer[t]);
    auto it = patchId.find(key);
    if (it == patchId.end())
    {
      it = patchId.emplace(key, static_cast<int>(pairs.size())).first;
      pairs.push_back(key);
    }
    tp[t] = it->second;
  }
  std::vector<int> vp(np, -1);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      vp[c.Triangles[3 * t + k]] = tp[t];
  for (int round = 0; round < 6; ++round)
  {
    const std::vector<double> V = MaterialVolumes(c);
    std::vector<double> err(nl, 0.0);
    double worst = 0;
    for (int l = 0; l < nl; ++l)
      if (keep[l] && target[l] != 0)
      {
        err[l] = target[l] - V[l];
        worst = std::max(worst, std::fabs(err[l] / target[l]));
      }
    if (worst < 1e-7)
      return;
    // g_v: gradient of the Inner volume of the vertex's patch.
    std::vector<P3> g(np, P3{ 0, 0, 0 });
    for (std::size_t t = 0; t < nt; ++t)
    {
      const std::int32_t* q = &c.Triangles[3 * t];
      const P3 cr = Scale(Cross(Sub(X(q[1]), X(q[0])), Sub(X(q[2]), X(q[0]))), 1.0 / 6.0);
      for (int k = 0; k < 3; ++k)
        g[q[k]] = Add(g[q[k]], cr);
    }
    std::vector<double> W(pairs.size(), 0.0);
    for (std::size_t v = 0; v < np; ++v)
      if (movable[v] && vp[v] >= 0)
        W[vp[v]] += Norm(g[v]);
    // M lambda = err over kept labels, M = sum_p W_p a_p a_p^T (a_p: +1 inner, -1 outer).
    std::vector<int> row(nl, -1);
    int k = 0;
    for (int l = 0; l < nl; ++l)
      if (keep[l])
        row[l] = k++;
    std::vector<double> M(static_cast<std::size_t>(k) * k, 0.0), rhs(k, 0.0);
    for (std::size_t p = 0; p < pairs.size(); ++p)
    {
      const int i = row[pairs[p].first + 1], o = row[pairs[p].second + 1];
      if (i >= 0)
        M[i * k + i] += W[p];
      if (o >= 0)
        M[o * k + o] += W[p];
      if (i >= 0 && o >= 0)
      {
        M[i * k + o] -= W[p];
        M[o * k + i] -= W[p];
      }
    }
    for (int l = 0; l < nl; ++l)
      if (row[l] >= 0)
        rhs[row[l]] = err[l];
    double diag = 0;
    for (int i = 0; i < k; ++i)
      diag = std::max(diag, M[i * k + i]);
    for (int i = 0; i < k; ++i)
      M[i * k + i] += 1e-12 * diag + 1e-300;
    // Gaussian elimination with partial pivoting.
    std::vector<double> lam = rhs;
    for (int col = 0; col < k; ++col)
    {
      int piv = col;
      for (int r = col + 1; r < k; ++r)
        if (std::fabs(M[r * k + col]) > std::fabs(M[piv * k + col]))
          piv = r;
      if (piv != col)
      {
        for (int j = 0; j < k; ++j)
          std::swap(M[col * k + j], M[piv * k + j]);
        std::swap(lam[col], lam[piv]);
      }
      const double d = M[col * k + col];
      if (d == 0)
        continue;
      for (int r = col + 1; r < k; ++r)
      {
        const double f = M[r * k + col] / d;
        if (f == 0)
          continue;
        for (int j = col; j < k; ++j)
          M[r * k + j] -= f * M[col * k + j];
        lam[r] -= f * lam[col];
      }
    }
    for (int col = k - 1; col >= 0; --col)
    {
      double s = lam[col];
      for (int j = col + 1; j < k; ++j)
        s -= M[col * k + j] * lam[j];
      lam[col] = M[col * k + col] != 0 ? s / M[col * k + col] : 0;
    }
    std::vector<double> sp(pairs.size(), 0.0);
    for (std::size_t p = 0; p < pairs.size(); ++p)
    {
      const int i = row[pairs[p].first + 1], o = row[pairs[p].second + 1];
      sp[p] = (i >= 0 ? lam[i] : 0) - (o >= 0 ? lam[o] : 0);
    }
    // Unit normal offsets, one vertex at a time; a vertex whose move would take a triangle's
    // smallest angle below the guard stays (and no longer moves).
    std::vector<P3> tets;
    std::vector<std::int32_t> sides;
    for (std::size_t v = 0; v < np; ++v)
    {
      if (!movable[v] || vp[v] < 0)
        continue;
      if (std::fabs(moved[v] + sp[vp[v]]) > maxOffset[v])
      {
        movable[v] = 0;
        continue;
      }
      const P3 old = X(static_cast<std::int32_t>(v));
      const P3 n = Unit(g[v]);
      for (int q = 0; q < 3; ++q)
        c.Points[3 * v + q] += sp[vp[v]] * n[q];
      const P3 now = X(static_cast<std::int32_t>(v));
      bool swept = false;
      if (centres.On)
      {
        tets.clear();
        sides.clear();
        for (std::int64_t q = vt.Offsets[v]; q < vt.Offsets[v + 1]; ++q)
        {
          const std::int32_t* t = &c.Triangles[3 * static_cast<std::size_t>(vt.Triangles[q])];
          for (int k = 0; k < 3; ++k)
            tets.push_back(t[k] == static_cast<std::int32_t>(v) ? old : X(t[k]));
          tets.push_back(now);
          sides.push_back(c.Inner[static_cast<std::size_t>(vt.Triangles[q])]);
          sides.push_back(c.Outer[static_cast<std::size_t>(vt.Triangles[q])]);
        }
        swept = centres.Sweeps(tets, sides);
      }
      // The fans of v's neighbours on junction curves and points span several patches: no
      // triangle of v may cross one of theirs (the final check's exact pair test).
      bool crosses = false;
      for (std::int64_t q = vt.Offsets[v]; q < vt.Offsets[v + 1] && !crosses && !swept; ++q)
      {
        const std::int32_t t = vt.Triangles[q];
        const std::int32_t* tv = &c.Triangles[3 * static_cast<std::size_t>(t)];
        for (int j = 0; j < 3 && !crosses; ++j)
        {
          const std::int32_t w = tv[j];
          if (w == static_cast<std::int32_t>(v) || cls[w] == Surface)
            continue;
          for (std::int64_t r = vt.Offsets[w]; r < vt.Offsets[w + 1] && !crosses; ++r)
          {
            const std::int32_t u = vt.Triangles[r];
            crosses = u != t &&
              TrianglesCross(c.Points, tv, &c.Triangles[3 * static_cast<std::size_t>(u)], edge);
          }
        }
      }
      // The angle guard: the ring's smallest angle after the move below the guard and below
      // its value before (found only then, at the old position).
      bool worse = false;
      if (!swept && !crosses)
      {
        const double after = ringMin(v);
        if (after < guard)
        {
          std::copy(old.begin(), old.end(), &c.Points[3 * v]);
          const double before = ringMin(v);
          std::copy(now.begin(), now.end(), &c.Points[3 * v]);
          worse = after < std::min(guard, before);
        }
      }
      if (swept || crosses || worse)
      {
        std::copy(old.begin(), old.end(), &c.Points[3 * v]);
        movable[v] = 0;
      }
      else
        moved[v] += sp[vp[v]];
    }
  }
}

/// The adaptive length's share of the local feature size: at most half the thickness measured
/// at a vertex, so a sheet's rim (a half cylinder of diameter t) gets at least pi / (2 f) ~ 3
/// edges around it and a chord there sags t / 16 at most (l^2 / (8 r), r = t / 2).
constexpr double FeatureFraction = 0.5;

/**
 * The distance from o along unit direction d to the first input triangle that bounds
 * `material` from the inside (the opposite wall of the material the ray runs through), up to
 * `reach`; infinity if none. Triangles around vertex v (the ray's origin) are skipped, and so are
 * grazing hits (the ray within 60 degrees of the triangle's plane: the surface curving away
 * next to v, not its opposite wall) and triangles of other materials or facing the other way.
 * A 3D DDA walk through the cells of R.TriGrid, stopping at the first cell that holds a hit
 * nearer than its exit.
 */
double FirstWallHit(const InterfaceComplex& in, const Reference& R, std::int32_t v, const P3& o,
  const P3& d, std::int32_t material, double reach)
{
  const UniformGrid& g = R.TriGrid;
  constexpr double inf = std::numeric_limits<double>::infinity();
  int c[3], step[3];
  double next[3], delta[3];
  g.CellOf(o, c);
  for (int k = 0; k < 3; ++k)
  {
    step[k] = d[k] > 0 ? 1 : d[k] < 0 ? -1 : 0;
    if (step[k] == 0)
    {
      next[k] = delta[k] = inf;
      continue;
    }
    const double wall = g.Origin[k] + (c[k] + (step[k] > 0 ? 1 : 0)) * g.Cell;
    next[k] = (wall - o[k]) / d[k];
    delta[k] = g.Cell / std::fabs(d[k]);
  }
  double best = inf;
  for (;;)
  {
    const std::size_t cell = (static_cast<std::size_t>(c[2]) * g.N[1] + c[1]) * g.N[0] + c[0];
    for (std::int64_t q = g.Offsets[cell]; q < g.Offsets[cell + 1]; ++q)
    {
      const std::int32_t t = g.Items[q];
      const std::int32_t* tri = &in.Triangles[3 * static_cast<std::size_t>(t)];
      if (Contains(tri, v))
        continue;
      const P3& n = R.TriNormal[t];
      const double cn = Dot(n, d);
      if (std::fabs(cn) < 0.5)
        continue; // grazing
      if (!((in.Inner[t] == material && cn > 0) || (in.Outer[t] == material && cn < 0)))
        continue; // not the inside of the ray's material
      // Moller-Trumbore, with a small tolerance so that no ray slips between two triangles.
      const P3 a = R.X(tri[0]), e1 = Sub(R.X(tri[1]), a), e2 = Sub(R.X(tri[2]), a);
      const P3 pv = Cross(d, e2);
      const double det = Dot(e1, pv);
      if (det == 0)
        continue;
      const double inv = 1.0 / det;
      const P3 s = Sub(o, a);
      const double u = Dot(s, pv) * inv;
      if (u < -1e-9 || u > 1 + 1e-9)
        continue;
      const P3 qv = Cross(s, e1);
      const double w = Dot(d, qv) * inv;
      if (w < -1e-9 || u + w > 1 + 1e-9)
        continue;
      const double h = Dot(e2, qv) * inv;
      if (h > 0 && h < best)
        best = h;
    }
    const double exit = std::min({ next[0], next[1], next[2] });
    if (best <= exit || exit > reach)
      break;
    const int k = next[0] <= next[1] && next[0] <= next[2] ? 0 : next[1] <= next[2] ? 1 : 2;
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= g.N[k])
      break;
    next[k] += delta[k];
  }
  return best <= reach ? best : inf;
}

/**
 * The local feature size at every input vertex (world units; infinity where none is found
 * within `reach`): the thickness of the materials on both sides of it, measured by rays from
 * the vertex along its normal and against it (per patch around it: junction vertices cast along
 * the mean normal of each of their patches) to the first wall of the material each ray runs
 * through (FirstWallHit): the other side of a sheet, of a narrow gyrus, of a gap.
 */
std::vector<double> FeatureSize(const InterfaceComplex& in, const Reference& R, double reach)
{
  const std::size_t np = in.NumberOfPoints();
  VertexTriangles vt;
  BuildVertexTriangles(in, vt);
  std::vector<double> out(np, std::numeric_limits<double>::infinity());
  std::vector<std::pair<std::int32_t, P3>> normals; // per patch around the vertex
  for (std::size_t v = 0; v < np; ++v)
  {
    normals.clear();
    for (std::int64_t q = vt.Offsets[v]; q < vt.Offsets[v + 1]; ++q)
    {
      const std::int32_t t = vt.Triangles[q], p = R.TriPatch[t];
      const std::int32_t* tri = &in.Triangles[3 * static_cast<std::size_t>(t)];
      const P3 a = Cross(Sub(R.X(tri[1]), R.X(tri[0])), Sub(R.X(tri[2]), R.X(tri[0])));
      auto it = std::find_if(normals.begin(), normals.end(),
        [&](const std::pair<std::int32_t, P3>& e) { return e.first == p; });
      if (it == normals.end())
        normals.emplace_back(p, a);
      else
        it->second = Add(it->second, a);
    }
    const P3 o = R.X(static_cast<std::int32_t>(v));
    for (const auto& e : normals)
    {
      const P3 n = Unit(e.second);
      if (Dot(n, n) == 0)
        continue;
      const auto& pair = R.PatchPairs[e.first];
      const std::int32_t id = static_cast<std::int32_t>(v);
      out[v] = std::min({ out[v], FirstWallHit(in, R, id, o, n, pair.second, reach),
        FirstWallHit(in, R, id, o, Scale(n, -1), pair.first, reach) });
    }
  }
  return out;
}

/// Three passes of averaging each value with its ring's (`nb`: each vertex's neighbours);
/// `downOnly`: a value never rises (the mean only where it is lower).
void RingSmooth(
  std::vector<double>& values, const std::vector<std::vector<std::int32_t>>& nb, bool downOnly)
{
  const std::size_t np = values.size();
  for (int pass = 0; pass < 3; ++pass)
  {
    std::vector<double> next(np, 0.0);
    for (std::size_t v = 0; v < np; ++v)
    {
      double s = values[v];
      for (const std::int32_t u : nb[v])
        s += values[u];
      const double mean = s / static_cast<double>(1 + nb[v].size());
      next[v] = downOnly ? std::min(values[v], mean) : mean;
    }
    values.swap(next);
  }
}

/**
 * Adaptive local target lengths, one per input vertex (world units), the smaller of two:
 * - curvature: the chord of length l on a surface of curvature k sags l^2 k / 8; lengths are L
 *   where the radius of curvature is 4 L or more and shrink as sqrt(radius) below that (the sag
 *   held at L / 32), down to 0.4 L. The curvature of an in-patch edge is the angle between its
 *   two triangles' normals over the distance of their centroids; a vertex takes the
 *   length-weighted mean of its in-patch edges, averaged over its ring three times (the flow's
 *   surface is smooth only at a scale of a few voxels); vertices without in-patch edges take L.
 * - local feature size: FeatureFraction (1/2) of the thickness t at the vertex (FeatureSize,
 *   rays up to L / FeatureFraction, beyond which it cannot bind), at most L, at least
 *   min(0.4 L, h) (the input resolves nothing thinner than a voxel); then three ring passes
 *   that only lower it (each vertex takes the smaller of its own and its ring's mean), so the
 *   length grades away from a thin part and never exceeds max(min(0.4 L, h), t / 2) where a wall
 *   was found.
 * `thickness`, when given, receives FeatureSize's thickness (infinity: none within reach).
 */
std::vector<double> SizingField(const InterfaceComplex& in, const Reference& R, double L, double h,
  std::vector<double>* thickness = nullptr)
{
  const std::size_t np = in.NumberOfPoints();
  const std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t>> e = EdgeTriangles(in);
  std::vector<double> sum(np, 0.0), weight(np, 0.0);
  std::vector<std::vector<std::int32_t>> nb(np);
  auto centroid = [&](std::int32_t t)
  {
    const std::int32_t* q = &in.Triangles[3 * static_cast<std::size_t>(t)];
    return Scale(Add(Add(R.X(q[0]), R.X(q[1])), R.X(q[2])), 1.0 / 3.0);
  };
  for (std::size_t i = 0; i < e.size();)
  {
    std::size_t j = i;
    while (j < e.size() && std::get<0>(e[j]) == std::get<0>(e[i]) &&
      std::get<1>(e[j]) == std::get<1>(e[i]))
      ++j;
    const std::int32_t a = std::get<0>(e[i]), b = std::get<1>(e[i]);
    nb[a].push_back(b);
    nb[b].push_back(a);
    if (j - i == 2)
    {
      const std::int32_t s = std::get<2>(e[i]), t = std::get<2>(e[i + 1]);
      if (R.TriPatch[s] == R.TriPatch[t])
      {
        const double c = std::max(-1.0, std::min(1.0, Dot(R.TriNormal[s], R.TriNormal[t])));
        const double d = std::sqrt(Dist2(centroid(s), centroid(t)));
        if (d > 0)
        {
          const double k = std::acos(c) / d, w = std::sqrt(Dist2(R.X(a), R.X(b)));
          for (const std::int32_t v : { a, b })
          {
            sum[v] += w * k;
            weight[v] += w;
          }
        }
      }
    }
    i = j;
  }
  std::vector<double> k(np, 0.0);
  for (std::size_t v = 0; v < np; ++v)
    k[v] = weight[v] > 0 ? sum[v] / weight[v] : 0.0;
  RingSmooth(k, nb, false);
  std::vector<double> out(np, L);
  for (std::size_t v = 0; v < np; ++v)
    if (k[v] > 0)
      out[v] = std::max(0.4 * L, L * std::min(1.0, std::sqrt(1.0 / (4.0 * L * k[v]))));
  // Local feature size.
  const std::vector<double> t = FeatureSize(in, R, L / FeatureFraction);
  const double floor = std::min(0.4 * L, h);
  std::vector<double> f(np, L);
  for (std::size_t v = 0; v < np; ++v)
    if (std::isfinite(t[v]))
      f[v] = std::max(floor, std::min(L, FeatureFraction * t[v]));
  RingSmooth(f, nb, true);
  for (std::size_t v = 0; v < np; ++v)
    out[v] = std::min(out[v], f[v]);
  if (thickness)
    *thickness = t;
  return out;
}

/// The voxel size h: p.VoxelSize, or the mean edge length of the input.
double VoxelSizeOf(const InterfaceComplex& in, const Reference& R, const RemeshParameters& p)
{
  if (p.VoxelSize > 0)
    return p.VoxelSize;
  double sum = 0;
  for (std::size_t t = 0; t < in.NumberOfTriangles(); ++t)
    for (int k = 0; k < 3; ++k)
      sum += std::sqrt(Dist2(R.X(in.Triangles[3 * t + k]), R.X(in.Triangles[3 * t + (k + 1) % 3])));
  return sum / (3.0 * in.NumberOfTriangles());
}

/// The uniform grids (cell h) of the input's triangles and junction segments.
void BuildGrids(const InterfaceComplex& in, Reference& R, double h)
{
  std::vector<double> boxes;
  const std::size_t nt = in.NumberOfTriangles();
  boxes.reserve(6 * nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    P3 lo = R.X(in.Triangles[3 * t]), hi = lo;
    for (int k = 1; k < 3; ++k)
    {
      const P3 x = R.X(in.Triangles[3 * t + k]);
      for (int q = 0; q < 3; ++q)
      {
        lo[q] = std::min(lo[q], x[q]);
        hi[q] = std::max(hi[q], x[q]);
      }
    }
    boxes.insert(boxes.end(), lo.begin(), lo.end());
    boxes.insert(boxes.end(), hi.begin(), hi.end());
  }
  R.TriGrid.Build(boxes, h);
  R.TriBoxes = boxes;
  boxes.clear();
  for (std::size_t s = 0; s < R.SegCurve.size(); ++s)
  {
    const P3 a = R.X(R.Segments[2 * s]), b = R.X(R.Segments[2 * s + 1]);
    for (int q = 0; q < 3; ++q)
      boxes.push_back(std::min(a[q], b[q]));
    for (int q = 0; q < 3; ++q)
      boxes.push_back(std::max(a[q], b[q]));
  }
  R.SegGrid.Build(boxes, h);
  R.SegBoxes = boxes;
}

} // namespace

RemeshResult RemeshComplex(
  InterfaceComplex& c, const RemeshParameters& p, const ProgressFunction& progress)
{
  RemeshResult res;
  res.InputTriangles = static_cast<std::int64_t>(c.NumberOfTriangles());
  res.InputVertices = static_cast<std::int64_t>(c.NumberOfPoints());
  if (c.NumberOfTriangles() == 0)
  {
    res.Valid = true;
    return res;
  }
  PhaseTimer setup("remesh", "MM_REMESH_TIMING");
  const InterfaceComplex input = c; // the reference every vertex is projected onto
  Reference R;
  Classify(input, R);
  setup.Lap("classify");
  const double h = VoxelSizeOf(input, R, p);
  const double L = p.TargetEdgeLength * h;
  BuildGrids(input, R, h);
  setup.Lap("grids");
  for (std::size_t v = 0; v < input.NumberOfPoints(); ++v)
  {
    res.FixedVertices += R.Class[v] == Fixed;
    res.CurveVertices += R.Class[v] == Curve;
  }
  const std::vector<double> V0 = MaterialVolumes(input);
  const int nl = input.NumberOfLabels + 1;
  std::vector<std::uint8_t> keep(nl, 1);
  keep[0] = 0;
  for (const std::int32_t l : p.FreeVolumeLabels)
    if (l >= 0 && l + 1 < nl)
      keep[l + 1] = 0;
  const std::vector<MaterialShape> shape0 = Shapes(input);
  setup.Lap("input volumes and shapes");

  std::vector<std::uint8_t> frozen(input.NumberOfPoints(), 0);
  if (p.Adaptive)
  {
    PhaseTimer timer("remesh", "MM_REMESH_TIMING");
    R.Sizing = SizingField(input, R, L, h);
    timer.Lap("adaptive sizing");
  }
  const std::vector<double>& sizing = R.Sizing;
  const int runs = 1 + std::max(0, p.IntersectionRetries);
  for (int run = 0; run < runs; ++run)
  {
    res.Runs = run + 1;
    res.Splits = res.Collapses = res.Flips = res.Relaxations = res.RejectedOperations = 0;
    res.CellItems = res.SerialItems = 0;
    Remesher m(R, p, res);
    m.H = h;
    m.L = L;
    m.Lo = 0.8 * L;
    m.Hi = 4.0 / 3.0 * L;
    m.Guard = p.MinimumAngle;
    m.EarlyGuard = p.MinimumAngle;
    m.Init(frozen);
    setup.Lap("init");
    if (p.Adaptive)
      m.S = sizing;
    if (p.HasLattice)
      m.Centres.Init(p.Lattice);
    const double span = 0.9 / runs;
    if (!m.Run(progress, run * span, (run + 0.8) * span))
    {
      res.Aborted = true;
      return res;
    }
    std::vector<std::int32_t> origin;
    std::vector<std::uint8_t> cls;
    PhaseTimer timer("remesh", "MM_REMESH_TIMING");
    m.Extract(c, origin, cls);
    timer.Lap("extract");
    if (p.PreserveVolume)
    {
      // Each vertex's offset budget: 0.9 MaximumDistance less its distance to the input.
      std::vector<double> budget(c.NumberOfPoints(), 0.0);
      ParallelFor(static_cast<std::int64_t>(c.NumberOfPoints()), 4096,
        [&](int, std::int64_t v0, std::int64_t v1)
        {
          for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
          {
            const P3 x{ c.Points[3 * v], c.Points[3 * v + 1], c.Points[3 * v + 2] };
            P3 y;
            double d2;
            if (R.NearestOnPatch(x, -1, 4 * h, y, d2))
              budget[v] = std::max(0.0, 0.9 * p.MaximumDistance * h - std::sqrt(d2));
          }
        });
      timer.Lap("budgets");
      CorrectVolumes(c, cls, keep, V0, p.MinimumAngle, budget, m.Centres, L);
    }
    res.CentreRejections = m.CentreRejections() + m.Centres.Rejected; // (the correction's)
    timer.Lap("extract and volume correction");
    // Final checks.
    res.OutputTriangles = static_cast<std::int64_t>(c.NumberOfTriangles());
    res.OutputVertices = static_cast<std::int64_t>(c.NumberOfPoints());
    const auto pairs = FindIntersectingTriangles(c.Points, c.Triangles, L);
    res.Intersections = static_cast<std::int64_t>(pairs.size());
    timer.Lap(("intersections (" + std::to_string(pairs.size()) + " pairs)").c_str());
    if (std::getenv("MM_REMESH_TIMING"))
      for (const auto& st : pairs)
      {
        const std::int32_t *u = &c.Triangles[3 * static_cast<std::size_t>(st.first)],
                           *w = &c.Triangles[3 * static_cast<std::size_t>(st.second)];
        int shared = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            shared += u[i] == w[j];
        std::fprintf(stderr,
          "  pair: shared %d, (%d,%d) vs (%d,%d), cls %d%d%d %d%d%d at %.1f %.1f %.1f\n", shared,
          c.Inner[st.first], c.Outer[st.first], c.Inner[st.second], c.Outer[st.second], cls[u[0]],
          cls[u[1]], cls[u[2]], cls[w[0]], cls[w[1]], cls[w[2]], c.Points[3 * u[0]],
          c.Points[3 * u[0] + 1], c.Points[3 * u[0] + 2]);
      }
    // Materials whose volume the correction could not bring back (small ones at a long target
    // length): their whole input surface is kept in the next run.
    std::vector<std::uint8_t> badLabel(nl, 0);
    bool anyBadLabel = false;
    if (p.PreserveVolume)
    {
      const std::vector<double> V = MaterialVolumes(c);
      for (int l = 0; l < nl; ++l)
        if (keep[l] && V0[l] != 0 && std::fabs(V[l] - V0[l]) > p.VolumeTolerance * std::fabs(V0[l]))
        {
          badLabel[l] = 1;
          anyBadLabel = true;
        }
    }
    if (anyBadLabel && run + 1 < runs)
      for (std::size_t t = 0; t < input.NumberOfTriangles(); ++t)
        if (badLabel[input.Inner[t] + 1] || badLabel[input.Outer[t] + 1])
          for (int k = 0; k < 3; ++k)
            frozen[input.Triangles[3 * t + k]] = 1;
    if (anyBadLabel && pairs.empty() && run + 1 < runs)
      continue;
    if (!pairs.empty() && run + 1 < runs)
    {
      // Freeze the input around the intersecting triangles and run again.
      std::vector<double> bad;
      for (const auto& st : pairs)
        for (const std::int32_t t : { st.first, st.second })
          for (int k = 0; k < 3; ++k)
          {
            const double* x = &c.Points[3 * static_cast<std::size_t>(c.Triangles[3 * t + k])];
            bad.insert(bad.end(), x, x + 3);
            bad.insert(bad.end(), x, x + 3);
          }
      UniformGrid g;
      const double radius = (2.0 + run) * L;
      g.Build(bad, radius);
      for (std::size_t v = 0; v < input.NumberOfPoints(); ++v)
      {
        if (frozen[v])
          continue;
        const P3 x = R.X(static_cast<std::int32_t>(v));
        for (int r = 0; r <= 1 && !frozen[v]; ++r)
          g.Ring(x, r,
            [&](std::int32_t i)
            {
              const P3 y{ bad[6 * i], bad[6 * i + 1], bad[6 * i + 2] };
              if (Dist2(x, y) <= radius * radius)
                frozen[v] = 1;
            });
      }
      continue;
    }
    res.FrozenVertices = std::count(frozen.begin(), frozen.end(), 1);
    const QualitySummary q = SummarizeQuality(c.Points, c.Triangles);
    res.MinimumAngle = q.MinimumAngle;
    {
      std::int64_t below = 0;
      for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
      {
        const std::int32_t* v = &c.Triangles[3 * t];
        below += MinimumAngle(&c.Points[3 * static_cast<std::size_t>(v[0])],
                   &c.Points[3 * static_cast<std::size_t>(v[1])],
                   &c.Points[3 * static_cast<std::size_t>(v[2])]) < 30.0;
      }
      res.ShareBelow30Degrees =
        static_cast<double>(below) / std::max<std::size_t>(1, c.NumberOfTriangles());
      if (std::getenv("MM_REMESH_TIMING"))
      {
        std::int64_t nearJunction = 0, allJunction = 0, hist[7] = { 0, 0, 0, 0, 0, 0, 0 };
        for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
        {
          const std::int32_t* v = &c.Triangles[3 * t];
          const double a = MinimumAngle(&c.Points[3 * static_cast<std::size_t>(v[0])],
            &c.Points[3 * static_cast<std::size_t>(v[1])],
            &c.Points[3 * static_cast<std::size_t>(v[2])]);
          if (a < 30.0)
          {
            nearJunction += cls[v[0]] != Surface || cls[v[1]] != Surface || cls[v[2]] != Surface;
            allJunction += cls[v[0]] != Surface && cls[v[1]] != Surface && cls[v[2]] != Surface;
            ++hist[std::min(6, static_cast<int>(a / 5))];
          }
        }
        std::fprintf(stderr, "remesh: %lld with all 3 corners on curves or junction points\n",
          static_cast<long long>(allJunction));
        std::fprintf(stderr,
          "remesh: %lld below 30 deg, %lld of them touch a curve or a junction point; by 5 deg: "
          "%lld %lld %lld %lld %lld %lld\n",
          static_cast<long long>(below), static_cast<long long>(nearJunction),
          static_cast<long long>(hist[0]), static_cast<long long>(hist[1]),
          static_cast<long long>(hist[2]), static_cast<long long>(hist[3]),
          static_cast<long long>(hist[4]), static_cast<long long>(hist[5]));
      }
    }
    const std::vector<double> V = MaterialVolumes(c);
    res.MaximumRelativeVolumeError = 0;
    for (int l = 0; l < nl; ++l)
      if (keep[l] && V0[l] != 0)
        res.MaximumRelativeVolumeError =
          std::max(res.MaximumRelativeVolumeError, std::fabs(V[l] - V0[l]) / std::fabs(V0[l]));
    res.MaximumDistance = 0;
    for (std::size_t v = 0; v < c.NumberOfPoints(); ++v)
    {
      const P3 x{ c.Points[3 * v], c.Points[3 * v + 1], c.Points[3 * v + 2] };
      P3 y;
      double d2;
      if (R.NearestOnPatch(x, -1, 4 * h, y, d2))
        res.MaximumDistance = std::max(res.MaximumDistance, std::sqrt(d2) / h);
      else
        res.MaximumDistance = std::max(res.MaximumDistance, 4.0);
    }
    timer.Lap("quality and distance");
    const std::vector<MaterialShape> shape = Shapes(c);
    res.TopologyErrors = 0;
    for (int l = 0; l < nl; ++l)
    {
      const MaterialShape &a = shape0[l], &b = shape[l];
      if (a.Present != b.Present || (b.Present && (a.Closed && !b.Closed)) ||
        (b.Present && a.Manifold && !b.Manifold) || (b.Present && a.Oriented && !b.Oriented) ||
        a.Components != b.Components || a.Genus != b.Genus)
        ++res.TopologyErrors;
    }
    {
      std::vector<std::uint8_t> seen(input.NumberOfPoints(), 0);
      for (std::size_t v = 0; v < origin.size(); ++v)
        if (origin[v] >= 0 && R.Class[origin[v]] == Fixed)
        {
          seen[origin[v]] = 1;
          const P3 a = R.X(origin[v]);
          const P3 b{ c.Points[3 * v], c.Points[3 * v + 1], c.Points[3 * v + 2] };
          res.MovedJunctionPoints += a != b;
        }
      for (std::size_t v = 0; v < input.NumberOfPoints(); ++v)
        res.MovedJunctionPoints += R.Class[v] == Fixed && !seen[v];
    }
    timer.Lap("topology");
    break;
  }
  std::ostringstream why;
  if (res.Intersections > 0)
    why << res.Intersections << " intersecting triangle pairs; ";
  if (res.TopologyErrors > 0)
    why << res.TopologyErrors << " materials changed topology; ";
  if (res.MovedJunctionPoints > 0)
    why << res.MovedJunctionPoints << " junction points moved or lost; ";
  if (p.PreserveVolume && res.MaximumRelativeVolumeError > p.VolumeTolerance)
    why << "a volume is off by " << 100 * res.MaximumRelativeVolumeError << " %; ";
  if (res.MaximumDistance > p.MaximumDistance)
    why << "a vertex is " << res.MaximumDistance << " voxels from the input; ";
  res.Failure = why.str();
  res.Valid = res.Failure.empty();
  ReportProgress(progress, 1.0);
  return res;
}

std::vector<double> AdaptiveEdgeLengths(
  const InterfaceComplex& c, const RemeshParameters& p, std::vector<double>* thickness)
{
  if (c.NumberOfTriangles() == 0)
    return std::vector<double>(c.NumberOfPoints(), p.TargetEdgeLength);
  Reference R;
  Classify(c, R);
  const double h = VoxelSizeOf(c, R, p);
  BuildGrids(c, R, h);
  std::vector<double> s = SizingField(c, R, p.TargetEdgeLength * h, h, thickness);
  for (double& x : s)
    x /= h;
  if (thickness)
    for (double& x : *thickness)
      x /= h;
  return s;
}

} // namespace mm
