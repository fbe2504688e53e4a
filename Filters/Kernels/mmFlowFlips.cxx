// SPDX-License-Identifier: BSD-3-Clause
// The flow's diagonal flips: the two triangles of a partition voxel face take the face's other
// diagonal when that gives them a larger smallest angle.
#include "mmFlowParts.h"

#include "mmParallel.h"

#include <algorithm>
#include <cmath>

namespace mm
{
namespace flow
{

void Flow::FindFaces()
{
  const std::size_t nt = C.NumberOfTriangles();
  FacePartner.assign(nt, -1);
  Flipped.assign(nt, 0);
  if (!Band || !P.FlipDiagonals)
    return;
  StartTriangles = C.Triangles;
  ParallelFor(static_cast<std::int64_t>(nt), 20000,
    [&](int, std::int64_t t0, std::int64_t t1)
    {
      for (std::int64_t t = t0; t < t1; ++t)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        for (int e = 0; e < 3 && FacePartner[static_cast<std::size_t>(t)] < 0; ++e)
        {
          const std::int32_t a = tri[e], b = tri[(e + 1) % 3], c = tri[(e + 2) % 3];
          // The other triangle on edge (a, b) with the same labels.
          std::int32_t other = -1, d = -1;
          for (std::int64_t q = VT.Offsets[a]; q < VT.Offsets[a + 1]; ++q)
          {
            const std::int32_t u = VT.Triangles[q];
            if (u == t || C.Inner[u] != C.Inner[t] || C.Outer[u] != C.Outer[t])
              continue;
            const std::int32_t* w = &C.Triangles[3 * static_cast<std::size_t>(u)];
            if (w[0] != b && w[1] != b && w[2] != b)
              continue;
            other = u;
            d = w[0] != a && w[0] != b ? w[0] : (w[1] != a && w[1] != b ? w[1] : w[2]);
          }
          if (other < 0)
            continue;
          // a, b, c, d: the corners of one unit square of a lattice plane at the start, with
          // (a, b) its diagonal.
          const double* u[4] = { &U0[3 * static_cast<std::size_t>(a)],
            &U0[3 * static_cast<std::size_t>(b)], &U0[3 * static_cast<std::size_t>(c)],
            &U0[3 * static_cast<std::size_t>(d)] };
          constexpr double tol = 1e-9;
          int plane = -1;
          for (int k = 0; k < 3 && plane < 0; ++k)
          {
            bool flat = true;
            for (int i = 1; i < 4; ++i)
              flat = flat && std::fabs(u[i][k] - u[0][k]) <= tol;
            if (flat)
              plane = k;
          }
          if (plane < 0)
            continue;
          bool square = true;
          for (int k = 0; k < 3 && square; ++k)
          {
            if (k == plane)
              continue;
            // Along each in-plane axis: the diagonal's ends a unit apart, c and d one at
            // each end, on different ends from each other.
            const double lo = std::min(u[0][k], u[1][k]), hi = std::max(u[0][k], u[1][k]);
            square = std::fabs(hi - lo - 1) <= tol;
            for (int i = 2; i < 4 && square; ++i)
              square = std::fabs(u[i][k] - lo) <= tol || std::fabs(u[i][k] - hi) <= tol;
          }
          // c and d on the two other corners: each a unit from a along exactly one in-plane
          // axis, and from each other along both.
          for (int i = 2; i < 4 && square; ++i)
          {
            int off = 0;
            for (int k = 0; k < 3; ++k)
              off += k != plane && std::fabs(u[i][k] - u[0][k]) > tol;
            square = off == 1;
          }
          for (int k = 0; k < 3 && square; ++k)
            if (k != plane)
              square = std::fabs(std::fabs(u[2][k] - u[3][k]) - 1) <= tol;
          if (square)
            FacePartner[static_cast<std::size_t>(t)] = other;
        }
      }
    });
  // A face found from one side only (rounding at a tolerance) is no face.
  for (std::size_t t = 0; t < nt; ++t)
    if (FacePartner[t] >= 0 &&
      FacePartner[static_cast<std::size_t>(FacePartner[t])] != static_cast<std::int32_t>(t))
      FacePartner[t] = -1;
}

bool Flow::FlipFace(std::size_t t)
{
  // The smallest angle's sine squared of triangle (a, b, c) at the current positions.
  auto sin2 = [&](std::int32_t a, std::int32_t b, std::int32_t c)
  {
    double e1[3], e2[3], n[3];
    Sub(X(b), X(a), e1);
    Sub(X(c), X(a), e2);
    Cross(e1, e2, n);
    const double den = LongerEdgesProduct(X(a), X(b), X(c));
    return den > 0 ? Dot(n, n) / den : 0.0;
  };
  const std::int32_t partner = FacePartner[t];
  if (partner < static_cast<std::int32_t>(t))
    return false; // no face, or handled from its first triangle
  std::int32_t* T1 = &C.Triangles[3 * t];
  std::int32_t* T2 = &C.Triangles[3 * static_cast<std::size_t>(partner)];
  // t = (p, q, r) with (p, q) the diagonal; the partner (q, p, s), by the shared orientation.
  int k = 0;
  while (k < 3 && (T1[k] == T2[0] || T1[k] == T2[1] || T1[k] == T2[2]))
    ++k;
  if (k == 3)
    return false;
  const std::int32_t r = T1[k], p = T1[(k + 1) % 3], q = T1[(k + 2) % 3];
  int m = 0;
  while (m < 3 && T2[m] != q)
    ++m;
  if (m == 3 || T2[(m + 1) % 3] != p)
    return false; // not the orientation of one face (never from the partition)
  const std::int32_t s = T2[(m + 2) % 3];
  const double before = std::min(sin2(p, q, r), sin2(q, p, s));
  const double after = std::min(sin2(p, s, r), sin2(s, q, r));
  // Only to a pair at or above the guard (a flip never hands the step control a triangle it
  // must then hold against its start's worse shape), and only if strictly better.
  if (!(after > before * (1 + 1e-6)) || after < Sin2Guard)
    return false;
  const std::int32_t old1[3] = { T1[0], T1[1], T1[2] }, old2[3] = { T2[0], T2[1], T2[2] };
  if (Flipped[t])
  {
    // Back to the start diagonal: the start triangles, in their slots.
    std::copy_n(&StartTriangles[3 * t], 3, T1);
    std::copy_n(&StartTriangles[3 * static_cast<std::size_t>(partner)], 3, T2);
  }
  else
  {
    T1[0] = p, T1[1] = s, T1[2] = r;
    T2[0] = s, T2[1] = q, T2[2] = r;
  }
  if (TriangleBad(C.Points, X0, static_cast<std::int32_t>(t), StepControlLimits::QualitySlack) ||
    TriangleBad(C.Points, X0, partner, StepControlLimits::QualitySlack))
  {
    std::copy_n(old1, 3, T1);
    std::copy_n(old2, 3, T2);
    return false;
  }
  Flipped[t] ^= 1;
  Flipped[static_cast<std::size_t>(partner)] ^= 1;
  return true;
}

std::int64_t Flow::FlipDiagonals()
{
  const std::size_t nt = C.NumberOfTriangles();
  if (FacePartner.size() != nt)
    return 0;
  // Each face decides on its own two triangles from positions no face changes: the faces run
  // on all threads, the same result for any thread count.
  constexpr std::int64_t block = 32768;
  std::vector<std::int64_t> counts(static_cast<std::size_t>((nt + block - 1) / block), 0);
  ParallelForEach(static_cast<std::int64_t>(counts.size()),
    [&](int, std::int64_t b)
    {
      const std::size_t t1 = std::min(nt, static_cast<std::size_t>((b + 1) * block));
      for (std::size_t t = static_cast<std::size_t>(b * block); t < t1; ++t)
        counts[static_cast<std::size_t>(b)] += FlipFace(t);
    });
  std::int64_t flips = 0;
  for (const std::int64_t c : counts)
    flips += c;
  if (flips > 0)
    BuildVertexTriangles(C, VT);
  return flips;
}

} // namespace flow
} // namespace mm
