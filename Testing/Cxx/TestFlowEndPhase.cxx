// SPDX-License-Identifier: BSD-3-Clause
// Parts of the flow on a complex small enough to reason about (kernel level, no pipeline): after
// a repair-like move of one vertex, the local volume restore brings every kept volume back to its
// start within 1e-10 and moves only vertices within its rings of the changed one; the diagonal
// flips stay within their voxel faces, keep every material closed, and flip back exactly.
#include "Kernels/mmFlowParts.h"
#include "Kernels/mmInterfaceComplex.h"
#include "mmMeshChecker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace
{
// Two boxes, labels 1 | 2, in a background of 0: voxels 2..5 and 6..9 along x, 2..6 along y
// and z, in a 12 x 9 x 9 grid (lattice coordinates: voxel i spans [i, i + 1]), sharing the
// plane x = 6.
mm::InterfaceComplex TwoBoxes()
{
  mm::Dims d;
  d.nx = 12;
  d.ny = 9;
  d.nz = 9;
  std::vector<std::int32_t> ids(static_cast<std::size_t>(d.nx * d.ny * d.nz), 0);
  for (int k = 2; k <= 6; ++k)
    for (int j = 2; j <= 6; ++j)
      for (int i = 2; i <= 9; ++i)
        ids[static_cast<std::size_t>((k * d.ny + j) * d.nx + i)] = i <= 5 ? 1 : 2;
  mm::InterfaceComplex c;
  mm::BuildFromVoxels(ids.data(), d, 0, 3, mm::LatticeToWorld(), c);
  return c;
}

// The flow on TwoBoxes (background volume free), set up as RunGeometricFlow does before its
// steps: classes, start state, voxel band.
struct TwoBoxesFlow
{
  mm::InterfaceComplex C = TwoBoxes();
  mm::FlowParameters P;
  mm::FlowResult R;
  mm::flow::Flow F{ C, P, R };
  TwoBoxesFlow()
  {
    P.HasLattice = true;
    P.VoxelSize = 1;
    P.FreeVolumeLabels = { 0 };
    F.Classify();
    F.Start();
    F.SetUpBand();
  }
};

// Edge rings from vertex `v` (BFS over the triangles' edges).
std::vector<int> Rings(const mm::InterfaceComplex& c, std::int32_t v)
{
  mm::VertexTriangles vt;
  mm::BuildVertexTriangles(c, vt);
  std::vector<int> ring(c.NumberOfPoints(), -1);
  std::vector<std::int32_t> front{ v }, next;
  ring[static_cast<std::size_t>(v)] = 0;
  for (int r = 1; !front.empty(); ++r)
  {
    next.clear();
    for (const std::int32_t u : front)
      for (std::int64_t q = vt.Offsets[u]; q < vt.Offsets[u + 1]; ++q)
        for (int a = 0; a < 3; ++a)
        {
          const std::int32_t w = c.Triangles[3 * static_cast<std::size_t>(vt.Triangles[q]) + a];
          if (ring[static_cast<std::size_t>(w)] < 0)
          {
            ring[static_cast<std::size_t>(w)] = r;
            next.push_back(w);
          }
        }
    front.swap(next);
  }
  return ring;
}
} // namespace

TEST(FlowEndPhase, LocalVolumeRestoreStaysNearTheChange)
{
  TwoBoxesFlow fx;
  mm::InterfaceComplex& c = fx.C;
  mm::flow::Flow& f = fx.F;
  ASSERT_TRUE(f.Exact);
  // The surface vertex (4, 4, 7) inside box 1's top face (z = 7), pushed 0.3 voxel up, as a
  // repair would leave it: box 1 gains 0.3 * (area of its ring) / 3 of volume.
  std::int32_t v = -1;
  double best = 1e300;
  for (std::size_t u = 0; u < c.NumberOfPoints(); ++u)
  {
    const double* x = &c.Points[3 * u];
    const double d2 = (x[0] - 4) * (x[0] - 4) + (x[1] - 4) * (x[1] - 4) + (x[2] - 7) * (x[2] - 7);
    if (f.Class[u] == mm::flow::Surface && d2 < best)
    {
      best = d2;
      v = static_cast<std::int32_t>(u);
    }
  }
  ASSERT_GE(v, 0);
  ASSERT_EQ(best, 0.0); // a voxel corner of the top face
  const std::vector<double> reference = c.Points;
  c.Points[3 * static_cast<std::size_t>(v) + 2] += 0.3;
  const std::vector<double> moved = c.Points;
  const std::vector<double> V1 = mm::MaterialVolumes(c);
  ASSERT_GT(std::fabs(V1[2] - f.V0[2]), 0.05); // label 1 (index label + 1) changed
  ASSERT_TRUE(f.RestoreVolumesLocally(reference, mm::flow::Flow::LocalRings));
  const std::vector<double> V = mm::MaterialVolumes(c);
  for (const int l : { 1, 2 })
    EXPECT_NEAR(V[static_cast<std::size_t>(l) + 1], f.V0[static_cast<std::size_t>(l) + 1],
      1e-10 * f.V0[static_cast<std::size_t>(l) + 1]);
  // The changed vertex keeps its place; every vertex that moved is within the rings.
  const std::vector<int> ring = Rings(c, v);
  std::size_t movedCount = 0;
  for (std::size_t u = 0; u < c.NumberOfPoints(); ++u)
  {
    bool same = true;
    for (int k = 0; k < 3; ++k)
      same = same && c.Points[3 * u + k] == moved[3 * u + k];
    if (same)
      continue;
    ++movedCount;
    EXPECT_NE(static_cast<std::int32_t>(u), v);
    EXPECT_GE(ring[u], 1);
    EXPECT_LE(ring[u], mm::flow::Flow::LocalRings);
  }
  EXPECT_GT(movedCount, 5u);
  // Nothing changed since the reference: nothing to do, nothing moves.
  const std::vector<double> now = c.Points;
  EXPECT_TRUE(f.RestoreVolumesLocally(c.Points, mm::flow::Flow::LocalRings));
  EXPECT_EQ(now, c.Points);
}

namespace
{
// Every material's triangles (oriented outward of it) form a closed, 2-manifold, consistently
// oriented mesh, by the independent checker.
bool MaterialsClosed(const mm::InterfaceComplex& c)
{
  for (std::int32_t label = 0; label < c.NumberOfLabels; ++label)
  {
    std::vector<std::int64_t> tris;
    for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
      if (c.Inner[t] == label || c.Outer[t] == label)
      {
        const std::int32_t* tri = &c.Triangles[3 * t];
        const bool outer = c.Outer[t] == label;
        tris.insert(tris.end(), { tri[0], outer ? tri[2] : tri[1], outer ? tri[1] : tri[2] });
      }
    if (!mmcheck::CheckTriangleMesh(
          c.Points.data(), c.NumberOfPoints(), tris.data(), tris.size() / 3)
           .Surface.Ok())
      return false;
  }
  return true;
}
} // namespace

TEST(FlowEndPhase, DiagonalFlipsStayOnTheirFacesAndFlipBack)
{
  TwoBoxesFlow fx;
  mm::InterfaceComplex& c = fx.C;
  mm::flow::Flow& f = fx.F;
  f.FindFaces();
  // Every partition triangle lies on a voxel face with its partner.
  for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
  {
    ASSERT_GE(f.FacePartner[t], 0);
    EXPECT_EQ(
      f.FacePartner[static_cast<std::size_t>(f.FacePartner[t])], static_cast<std::int32_t>(t));
  }
  const std::vector<std::int32_t> start = c.Triangles;
  EXPECT_EQ(f.FlipDiagonals(), 0); // unit squares: both diagonals alike, nothing to gain
  EXPECT_EQ(c.Triangles, start);
  // The top face's vertex (4, 4, 7) slides 0.4 along x: the faces around it are skewed, and
  // the flips that raise their smallest angle keep each face's four corners.
  std::size_t v = 0;
  for (std::size_t u = 0; u < c.NumberOfPoints(); ++u)
    if (c.Points[3 * u] == 4 && c.Points[3 * u + 1] == 4 && c.Points[3 * u + 2] == 7)
      v = u;
  c.Points[3 * v] += 0.4;
  f.SyncProposed();
  const std::int64_t flips = f.FlipDiagonals();
  EXPECT_GT(flips, 0);
  std::int64_t changed = 0;
  for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
  {
    const std::size_t u = static_cast<std::size_t>(f.FacePartner[t]);
    std::set<std::int32_t> before{ start[3 * t], start[3 * t + 1], start[3 * t + 2], start[3 * u],
      start[3 * u + 1], start[3 * u + 2] };
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(before.count(c.Triangles[3 * t + a]), 1u);
    changed += !std::equal(&start[3 * t], &start[3 * t] + 3, &c.Triangles[3 * t]);
    EXPECT_EQ(
      f.Flipped[t] != 0, !std::equal(&start[3 * t], &start[3 * t] + 3, &c.Triangles[3 * t]));
  }
  EXPECT_EQ(changed, 2 * flips);
  EXPECT_TRUE(MaterialsClosed(c));
  // Skewed the other way (-0.4 from the start), faces flip back: each face back on its start
  // diagonal has its two start triangles in their slots exactly, as they were.
  const std::vector<std::uint8_t> wasFlipped = f.Flipped;
  c.Points[3 * v] -= 0.8;
  f.SyncProposed();
  EXPECT_GT(f.FlipDiagonals(), 0);
  std::int64_t back = 0;
  for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
  {
    const bool same = std::equal(&start[3 * t], &start[3 * t] + 3, &c.Triangles[3 * t]);
    EXPECT_EQ(f.Flipped[t] == 0, same);
    back += wasFlipped[t] && !f.Flipped[t];
  }
  EXPECT_GT(back, 0);
  EXPECT_TRUE(MaterialsClosed(c));
}

TEST(FlowEndPhase, CurveTimeScaleFromTheCurveEdges)
{
  // The two boxes' junction curves run along voxel edges (length h = 1): the curve solve's tau is
  // 4 (h / e)^4 = 4 times the patches' TimeStep (ImplicitFairing.CurveTimeScaleMatchesThePatchDamping).
  TwoBoxesFlow f;
  f.F.FindFaces();
  f.F.BuildGraphs();
  ASSERT_FALSE(f.F.CurveVertices.empty());
  EXPECT_NEAR(f.F.CurveTimeScale, 4.0, 1e-12);
}
