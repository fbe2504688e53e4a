// SPDX-License-Identifier: BSD-3-Clause
// The flow's self-intersection repair.
#include "mmFlowParts.h"

#include "mmMeshChecks.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace mm
{
namespace flow
{

void Flow::RepairIntersections()
{
  const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
  // After a search that found none, only pairs with a triangle moved since can intersect.
  const bool partial = IntersectionVerified.size() == C.Points.size();
  std::vector<std::uint8_t> only;
  if (partial)
    only = TrianglesMovedSince(IntersectionVerified);
  bool first = !partial;
  for (int round = 0; round < 1000; ++round)
  {
    const auto t0 = std::chrono::steady_clock::now();
    const auto pairs = FindIntersectingTriangles(C.Points, C.Triangles, H, first ? nullptr : &only);
    first = false;
    R.RemainingIntersections = static_cast<std::int64_t>(pairs.size());
    if (std::getenv("MM_FLOW_TIMING"))
      std::fprintf(stderr, "flow: intersection repair round %d: %zu pairs, %.3f s\n", round,
        pairs.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (pairs.empty())
    {
      IntersectionVerified = C.Points;
      return;
    }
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

} // namespace flow
} // namespace mm
