// SPDX-License-Identifier: BSD-3-Clause
// The voxel cure kernels (paper sections 4.1, 4.2) against the test-side voxel-surface checker:
// every 2x2x2 configuration of 2, 3 and 4 labels in several embeddings, hand-made cases with
// known answers, and a seeded property test (MM_FUZZ_COUNT volumes, default 3000).
#include "Kernels/mmParallel.h"
#include "Kernels/mmVoxelCures.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmVoxelTestHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
mm::Dims ToDims(const int d[3])
{
  return mm::Dims{ d[0], d[1], d[2] };
}

int NumLabels(const std::vector<std::int32_t>& ids)
{
  return ids.empty() ? 1 : 1 + *std::max_element(ids.begin(), ids.end());
}

/// Collects the first failures of a long loop instead of printing thousands.
struct Failures
{
  int Count = 0;
  std::ostringstream Text;
  void Add(const std::string& what)
  {
    if (++this->Count <= 10)
      this->Text << what << "\n";
  }
};

std::string Describe(const std::vector<std::int32_t>& ids, const int d[3])
{
  std::ostringstream s;
  s << d[0] << "x" << d[1] << "x" << d[2] << " [";
  for (std::size_t v = 0; v < ids.size(); ++v)
    s << (v ? " " : "") << ids[v];
  s << "]";
  return s.str();
}

/// Checker verdict on a volume: empty when every label's surface is closed, manifold, oriented.
std::string SurfaceProblems(const mmcheck::VoxelSurfaceReport& r)
{
  std::ostringstream s;
  for (const mmcheck::LabelSurface& l : r.Labels)
    if (!l.Surface.Ok())
      s << "label " << l.Label << ": " << l.Surface << "; ";
  return s.str();
}

/// The detection kernel must agree with the checker: same non-manifold vertices and edges.
std::string CompareDetection(const mmcheck::VoxelSurfaceReport& r,
  const std::vector<std::int32_t>& ids, const int d[3], std::int32_t background)
{
  const mm::NonManifoldCount k = mm::CountNonManifold(ids.data(), ToDims(d), background);
  std::ostringstream s;
  // Voxel surfaces are always closed and oriented; only the manifold property can fail.
  for (const mmcheck::LabelSurface& l : r.Labels)
    if (l.Surface.BoundaryEdges || l.Surface.OrientationErrors || l.Surface.DegenerateFaces)
      s << "checker: label " << l.Label << " surface not closed/oriented: " << l.Surface << "; ";
  const bool checkerBad = !r.BadVertices.empty() || !r.BadEdges.empty();
  if (checkerBad != (k.Total() > 0))
    s << "CountNonManifold says " << (k.Total() > 0 ? "non-manifold" : "manifold")
      << ", the checker says " << (checkerBad ? "non-manifold" : "manifold") << "; ";
  if (k.Vertices != static_cast<std::int64_t>(r.BadVertices.size()) ||
    k.Edges != static_cast<std::int64_t>(r.BadEdges.size()))
    s << "CountNonManifold " << k.Vertices << " vertices " << k.Edges << " edges, checker "
      << r.BadVertices.size() << " vertices " << r.BadEdges.size() << " edges; ";
  return s.str();
}

std::string CompareDetection(
  const std::vector<std::int32_t>& ids, const int d[3], std::int32_t background)
{
  return CompareDetection(
    mmcheck::CheckVoxelSurfaces(ids.data(), d, background), ids, d, background);
}

/// Run CureLabels and check everything the cure promises. Returns the problems found.
std::string CureAndCheck(std::vector<std::int32_t> ids, const int d[3], std::int32_t background,
  const mm::CureParameters& p, mm::CureResult* resultOut = nullptr,
  std::vector<std::int32_t>* curedOut = nullptr)
{
  const std::vector<std::int32_t> input = ids;
  const int numLabels = std::max(NumLabels(ids), background + 1);
  const mm::CureResult result = mm::CureLabels(ids.data(), ToDims(d), background, numLabels, p);
  std::ostringstream s;
  if (!result.Converged || !result.Error.empty() || result.Aborted)
    s << "did not converge: '" << result.Error << "'; ";
  const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(ids.data(), d, background);
  s << SurfaceProblems(r);
  if (p.CureNonManifold && result.Remaining.Total() != 0)
    s << "Remaining " << result.Remaining.Total() << "; ";
  if (p.CureNonManifold && mm::CountNonManifold(ids.data(), ToDims(d), background).Total() != 0)
    s << "CountNonManifold after the cure is not 0; ";
  // Only labels of the input appear.
  std::set<std::int32_t> before(input.begin(), input.end());
  before.insert(background);
  for (const std::int32_t l : ids)
    if (!before.count(l))
    {
      s << "label " << l << " invented; ";
      break;
    }
  std::int64_t changed = 0;
  for (std::size_t v = 0; v < ids.size(); ++v)
    changed += ids[v] != input[v] ? 1 : 0;
  if (changed != result.VoxelsRelabelled)
    s << "VoxelsRelabelled " << result.VoxelsRelabelled << " but " << changed << " changed; ";
  const std::vector<mmtest::Region> regions = mmtest::Regions6(ids.data(), d);
  if (result.FinalRegions != static_cast<std::int64_t>(regions.size()))
    s << "FinalRegions " << result.FinalRegions << " but " << regions.size() << " regions; ";
  // No label of the input disappears unless the tiny-region cure may drop it, and
  // VanishedLabels names exactly the labels that disappeared.
  {
    std::set<std::int32_t> after(ids.begin(), ids.end());
    std::vector<std::int32_t> gone;
    for (const std::int32_t l : before)
      if (l != background && !after.count(l) && std::count(input.begin(), input.end(), l) > 0)
        gone.push_back(l);
    std::vector<std::int32_t> reported;
    for (const auto& x : result.VanishedLabels)
      reported.push_back(x.Label);
    if (gone != reported)
      s << gone.size() << " labels gone but " << reported.size() << " reported; ";
    const bool mayDrop = p.CureTinyRegions && !p.Tiny.KeepLargestRegion;
    if (!mayDrop && !gone.empty())
      s << gone.size() << " labels vanished (first " << gone.front() << ": "
        << result.VanishedLabels.front().Reason << "); ";
  }
  if (p.CureTinyRegions && p.Tiny.MinimumRegionSize > 1)
  {
    const std::string t = mmtest::CheckMinimumRegionSize(
      ids.data(), d, p.Tiny.MinimumRegionSize, p.Tiny.KeepLargestRegion, background);
    if (!t.empty())
      s << "tiny: " << t << "; ";
  }
  if (resultOut)
    *resultOut = result;
  if (curedOut)
    *curedOut = ids;
  return s.str();
}

//------------------------------------------------------------------------------ 2x2x2 cubes
struct Embedding
{
  const char* Name;
  int Dims[3];
  int Offset[3];
  bool Surround; ///< Fill the rest of the image with an extra label instead of background.
};

const Embedding Embeddings[] = {
  { "padded", { 4, 4, 4 }, { 1, 1, 1 }, false },
  { "alone", { 2, 2, 2 }, { 0, 0, 0 }, false },     // every voxel touches the border
  { "corner", { 3, 3, 3 }, { 0, 0, 0 }, false },    // touches three faces of the border
  { "slab", { 4, 2, 3 }, { 1, 0, 1 }, false },      // touches two opposite faces
  { "surrounded", { 4, 4, 4 }, { 1, 1, 1 }, true }, // in a material, not background
};

void Embed(const std::int32_t cube[8], const Embedding& e, std::int32_t surround,
  std::vector<std::int32_t>& ids)
{
  const int nx = e.Dims[0], ny = e.Dims[1], nz = e.Dims[2];
  ids.assign(static_cast<std::size_t>(nx) * ny * nz, e.Surround ? surround : 0);
  for (int c = 0; c < 8; ++c)
  {
    const int i = e.Offset[0] + (c & 1), j = e.Offset[1] + ((c >> 1) & 1),
              k = e.Offset[2] + ((c >> 2) & 1);
    ids[(static_cast<std::size_t>(k) * ny + j) * nx + i] = cube[c];
  }
}

void RunAllCubes(int labels, const std::vector<const Embedding*>& embeddings)
{
  int total = 1;
  for (int c = 0; c < 8; ++c)
    total *= labels;
  Failures failures;
  std::int64_t nonManifoldInputs = 0, runs = 0;
  std::vector<std::int32_t> ids;
  for (int code = 0; code < total; ++code)
  {
    std::int32_t cube[8];
    for (int c = 0, x = code; c < 8; ++c, x /= labels)
      cube[c] = x % labels;
    for (const Embedding* e : embeddings)
    {
      Embed(cube, *e, labels, ids);
      const std::string what = std::string(e->Name) + " " + Describe(ids, e->Dims) + ": ";
      const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(ids.data(), e->Dims, 0);
      const std::string detection = CompareDetection(r, ids, e->Dims, 0);
      if (!detection.empty())
        failures.Add(what + detection);
      nonManifoldInputs += !r.BadVertices.empty() || !r.BadEdges.empty();
      // The 2x2x2 tables: the centre vertex of the padded cube (lattice vertex (2,2,2)).
      if (e == &Embeddings[0])
      {
        const std::int64_t centre = (2 * 5 + 2) * 5 + 2;
        const bool checkerVertex =
          std::binary_search(r.BadVertices.begin(), r.BadVertices.end(), centre);
        if (checkerVertex != mm::IsNonManifoldVertexCube(cube))
          failures.Add(what + "IsNonManifoldVertexCube disagrees with the checker");
        int plus = 0;
        for (const std::int64_t other : { centre + 1, centre + 5, centre + 25 })
          plus +=
            std::binary_search(r.BadEdges.begin(), r.BadEdges.end(), std::make_pair(centre, other));
        if (plus != mm::NonManifoldPlusEdges(cube))
          failures.Add(what + "NonManifoldPlusEdges " +
            std::to_string(mm::NonManifoldPlusEdges(cube)) + " but the checker finds " +
            std::to_string(plus));
      }
      for (int variant = 0; variant < 2; ++variant)
      {
        mm::CureParameters p;
        p.CureTinyRegions = variant == 1;
        p.Tiny.MinimumRegionSize = 3;
        p.NonManifold.Seed = static_cast<unsigned>(code);
        const std::string cure = CureAndCheck(ids, e->Dims, 0, p);
        ++runs;
        if (!cure.empty())
          failures.Add(what + (variant ? "tiny(3)+nm: " : "nm: ") + cure);
      }
    }
  }
  EXPECT_EQ(failures.Count, 0) << failures.Text.str();
  // Sanity of the enumeration itself: many inputs are non-manifold, not all.
  EXPECT_GT(nonManifoldInputs, 0);
  EXPECT_LT(nonManifoldInputs, static_cast<std::int64_t>(total) * embeddings.size());
  std::cout << labels << " labels: " << total << " cubes, " << runs << " cures, "
            << nonManifoldInputs << " non-manifold inputs\n";
}

std::vector<const Embedding*> AllEmbeddings()
{
  std::vector<const Embedding*> e;
  for (const Embedding& x : Embeddings)
    e.push_back(&x);
  return e;
}
} // namespace

//------------------------------------------------------------------------------ the checker
TEST(VoxelChecker, KnownSurfaces)
{
  // One voxel: a cube, 6 quads, 8 vertices, 12 edges, chi 2.
  {
    const std::int32_t one[1] = { 1 };
    const int d[3] = { 1, 1, 1 };
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(one, d, 0);
    ASSERT_EQ(r.Labels.size(), 2u); // background (outside) and 1
    const mmcheck::LabelSurface* l = r.Find(1);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->Voxels, 1);
    EXPECT_EQ(l->Surface.Faces, 6);
    EXPECT_EQ(l->Surface.Vertices, 8);
    EXPECT_EQ(l->Surface.Edges, 12);
    ASSERT_EQ(l->Surface.Components.size(), 1u);
    EXPECT_EQ(l->Surface.Components[0].Euler(), 2);
    EXPECT_TRUE(r.Ok());
  }
  // Two cubes of one label sharing an edge: 4 edges with 4 faces, 5 bad vertices.
  {
    const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Edge, 4, true);
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, 0);
    const mmcheck::LabelSurface* l = r.Find(1);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->Surface.NonManifoldEdges, 4);
    EXPECT_EQ(l->Surface.NonManifoldVertices, 5);
    EXPECT_EQ(l->Surface.BoundaryEdges, 0);
    EXPECT_EQ(l->Surface.OrientationErrors, 0);
    EXPECT_EQ(r.BadEdges.size(), 4u);
    EXPECT_EQ(r.BadVertices.size(), 5u);
    EXPECT_FALSE(r.Ok());
  }
  // Sharing a vertex: the vertex link has two cycles; no bad edge.
  {
    const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Vertex, 3, true);
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, 0);
    EXPECT_EQ(r.Find(1)->Surface.NonManifoldVertices, 1);
    EXPECT_EQ(r.Find(1)->Surface.NonManifoldEdges, 0);
    EXPECT_EQ(r.Find(0)->Surface.NonManifoldVertices, 1); // the background sees it too
    EXPECT_EQ(r.BadVertices.size(), 1u);
    EXPECT_TRUE(r.BadEdges.empty());
  }
  // Two labels sharing a face: both manifold, one component each, chi 2.
  {
    const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Face, 3);
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, 0);
    EXPECT_TRUE(r.Ok());
    for (std::int32_t l : { 1, 2 })
    {
      EXPECT_EQ(r.Find(l)->Surface.Faces, 6 * 9);
      ASSERT_EQ(r.Find(l)->Surface.Components.size(), 1u);
      EXPECT_EQ(r.Find(l)->Surface.Components[0].Euler(), 2);
    }
  }
  // A hollow cube (shell of label 1 around a background cavity): two components, chi 2 each,
  // for label 1 and for the background.
  {
    mmdata::LabelVolume v(5, 5, 5, 1);
    v.At(2, 2, 2) = 0;
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, 0);
    EXPECT_TRUE(r.Ok());
    ASSERT_EQ(r.Find(1)->Surface.Components.size(), 2u);
    EXPECT_EQ(r.Find(1)->Surface.Euler(), 4);
  }
  // A solid torus (a 3x3 ring of voxels around a hole): chi 0.
  {
    mmdata::LabelVolume v(5, 5, 3);
    for (int j = 1; j <= 3; ++j)
      for (int i = 1; i <= 3; ++i)
        if (i != 2 || j != 2)
          v.At(i, j, 1) = 1;
    const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, 0);
    EXPECT_TRUE(r.Ok());
    ASSERT_EQ(r.Find(1)->Surface.Components.size(), 1u);
    EXPECT_EQ(r.Find(1)->Surface.Components[0].Euler(), 0);
  }
}

TEST(TriangleChecker, KnownMeshes)
{
  // A tetrahedron, outward; then reversed, with a duplicated point and a pinched double cone.
  const double pts[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  const std::int64_t tet[] = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3 };
  mmcheck::TriangleMeshReport r = mmcheck::CheckTriangleMesh(pts, 4, tet, 4);
  EXPECT_TRUE(r.Ok()) << r.Surface;
  EXPECT_DOUBLE_EQ(r.SignedVolume, 1.0 / 6.0);
  ASSERT_EQ(r.Surface.Components.size(), 1u);
  EXPECT_EQ(r.Surface.Components[0].Euler(), 2);
  const std::int64_t inward[] = { 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2 };
  EXPECT_DOUBLE_EQ(mmcheck::CheckTriangleMesh(pts, 4, inward, 4).SignedVolume, -1.0 / 6.0);
  const std::int64_t flipped[] = { 0, 1, 2, 0, 1, 3, 0, 3, 2, 1, 2, 3 };
  EXPECT_EQ(mmcheck::CheckTriangleMesh(pts, 4, flipped, 4).Surface.OrientationErrors, 3);
  const std::int64_t open[] = { 0, 2, 1, 0, 1, 3, 0, 3, 2 };
  EXPECT_EQ(mmcheck::CheckTriangleMesh(pts, 4, open, 3).Surface.BoundaryEdges, 3);
  // Two tetrahedra glued at a vertex through two distinct point indices at the same place:
  // geometry says the vertex is non-manifold even though the indices differ.
  const double two[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, -1, 0, 0, 0,
    -1 };
  const std::int64_t tets[] = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 5, 6, 4, 7, 5, 4, 6, 7, 5, 7,
    6 };
  r = mmcheck::CheckTriangleMesh(two, 8, tets, 8);
  EXPECT_EQ(r.CoincidentPoints, 1);
  EXPECT_EQ(r.Surface.NonManifoldVertices, 1);
  EXPECT_EQ(r.Surface.Components.size(), 1u);
  // Keys: a triangle and its rotation are equal, its reversal is not.
  const mmcheck::TriangleKey a = mmcheck::MakeTriangleKey(pts, pts + 3, pts + 6);
  EXPECT_EQ(a, mmcheck::MakeTriangleKey(pts + 3, pts + 6, pts));
  EXPECT_NE(a, mmcheck::MakeTriangleKey(pts, pts + 6, pts + 3));
  EXPECT_EQ(mmcheck::Reversed(a), mmcheck::MakeTriangleKey(pts, pts + 6, pts + 3));
}

//------------------------------------------------------------------------------ exhaustive
TEST(VoxelCures, AllCubesTwoLabels)
{
  RunAllCubes(2, AllEmbeddings());
}

TEST(VoxelCures, AllCubesThreeLabels)
{
  RunAllCubes(3, AllEmbeddings());
}

TEST(VoxelCures, AllCubesFourLabels)
{
  RunAllCubes(4, { &Embeddings[0], &Embeddings[1], &Embeddings[4] });
}

//------------------------------------------------------------------------------ known cases
TEST(VoxelCures, DetectionOnPhantoms)
{
  struct Case
  {
    mmdata::LabelVolume V;
    std::int64_t Vertices, Edges;
  };
  const Case cases[] = {
    { mmdata::TwoCubes(mmdata::Contact::Face, 4), 0, 0 },
    // Labels 1 and 2 are manifold, but the background meets itself across the edge / vertex.
    { mmdata::TwoCubes(mmdata::Contact::Edge, 4), 5, 4 },
    { mmdata::TwoCubes(mmdata::Contact::Vertex, 4), 1, 0 },
    { mmdata::TwoCubes(mmdata::Contact::Edge, 4, true), 5, 4 },
    { mmdata::TwoCubes(mmdata::Contact::Vertex, 4, true), 1, 0 },
    { mmdata::Sphere(16, 6.0), 0, 0 },
  };
  for (const Case& c : cases)
  {
    const mm::NonManifoldCount k = mm::CountNonManifold(c.V.Labels.data(), ToDims(c.V.Dims), 0);
    EXPECT_EQ(k.Vertices, c.Vertices);
    EXPECT_EQ(k.Edges, c.Edges);
    EXPECT_EQ(CompareDetection(c.V.Labels, c.V.Dims, 0), "");
  }
  // Larger phantoms: detection agrees with the checker exactly.
  for (const std::string name : { "checkerboard", "capsid60", "capsid72", "blobs", "noise" })
  {
    mmdata::LabelVolume v;
    ASSERT_TRUE(
      mmdata::MakePhantom(name, name == "capsid72" ? 32 : (name == "capsid60" ? 24 : 12), v));
    EXPECT_EQ(CompareDetection(v.Labels, v.Dims, 0), "") << name;
    EXPECT_GT(mm::CountNonManifold(v.Labels.data(), ToDims(v.Dims), 0).Total(), 0) << name;
  }
}

TEST(VoxelCures, TinyRegionExactStatistics)
{
  // One voxel of label 1 in a 3x3x3 background.
  mmdata::LabelVolume v(3, 3, 3);
  v.At(1, 1, 1) = 1;
  mm::TinyRegionParameters p;
  p.MinimumRegionSize = 2;
  p.KeepLargestRegion = false;
  std::vector<std::int32_t> ids = v.Labels;
  mm::TinyRegionResult r = mm::CureTinyRegions(ids.data(), ToDims(v.Dims), 2, p);
  ASSERT_EQ(r.Loops.size(), 1u);
  EXPECT_EQ(r.Loops[0].Threshold, 2);
  EXPECT_EQ(r.Loops[0].Regions, 2);
  EXPECT_EQ(r.Loops[0].RegionsRemoved, 1);
  EXPECT_EQ(r.Loops[0].VoxelsRelabelled, 1);
  EXPECT_EQ(r.VoxelsRelabelled, 1);
  EXPECT_EQ(r.FinalRegions, 1);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 0), 27);
  // Kept when it is the largest region of its label.
  ids = v.Labels;
  p.KeepLargestRegion = true;
  r = mm::CureTinyRegions(ids.data(), ToDims(v.Dims), 2, p);
  EXPECT_EQ(r.VoxelsRelabelled, 0);
  EXPECT_EQ(ids, v.Labels);
  // Thresholds 2, 4, 8, 10 for a minimum size of 10; 1 disables the cure.
  p.MinimumRegionSize = 10;
  r = mm::CureTinyRegions(ids.data(), ToDims(v.Dims), 2, p);
  ASSERT_EQ(r.Loops.size(), 4u);
  EXPECT_EQ(r.Loops[0].Threshold, 2);
  EXPECT_EQ(r.Loops[1].Threshold, 4);
  EXPECT_EQ(r.Loops[2].Threshold, 8);
  EXPECT_EQ(r.Loops[3].Threshold, 10);
  p.MinimumRegionSize = 1;
  EXPECT_TRUE(mm::CureTinyRegions(ids.data(), ToDims(v.Dims), 2, p).Loops.empty());
  // The most frequent neighbour label wins: a voxel of 3 with five neighbours 2, one 1.
  mmdata::LabelVolume w(3, 3, 3, 2);
  w.At(1, 1, 1) = 3;
  w.At(0, 1, 1) = 1;
  ids = w.Labels;
  p.MinimumRegionSize = 2;
  p.KeepLargestRegion = false;
  r = mm::CureTinyRegions(ids.data(), ToDims(w.Dims), 4, p);
  EXPECT_EQ(ids[w.Index(1, 1, 1)], 2);
  EXPECT_EQ(ids[w.Index(0, 1, 1)], 2); // the single 1 at the border is absorbed too
  EXPECT_EQ(r.Loops[0].RegionsRemoved, 2);
  // A uniform image is one region that cannot be absorbed.
  mmdata::LabelVolume u(4, 4, 4, 1);
  ids = u.Labels;
  p.MinimumRegionSize = 1000;
  r = mm::CureTinyRegions(ids.data(), ToDims(u.Dims), 2, p);
  EXPECT_EQ(ids, u.Labels);
  EXPECT_EQ(r.FinalRegions, 1);
}

TEST(VoxelCures, TinyRegionCureAlone)
{
  // Without the non-manifold cure: regions only merge (never split, no new label, no hole),
  // and every region left is at least the minimum size.
  Failures failures;
  for (int seed = 0; seed < 400; ++seed)
  {
    mmdata::Random rng(1000 + seed);
    const int d[3] = { rng.Integer(2, 12), rng.Integer(2, 12), rng.Integer(2, 12) };
    const int materials = rng.Integer(1, 5);
    const mmdata::LabelVolume v = rng.Integer(0, 1)
      ? mmdata::RandomNoise(d[0], d[1], d[2], materials, 0.2 + 0.6 * rng.Uniform(), seed)
      : mmdata::RandomBlobs(d[0], d[1], d[2], materials, seed, 0, 1 + 3 * rng.Uniform());
    for (const bool keep : { true, false })
    {
      std::vector<std::int32_t> ids = v.Labels;
      mm::TinyRegionParameters p;
      p.MinimumRegionSize = rng.Integer(2, 16);
      p.KeepLargestRegion = keep;
      const int nl = materials + 1;
      const mm::TinyRegionResult r = mm::CureTinyRegions(ids.data(), ToDims(d), nl, p);
      const std::string what = "seed " + std::to_string(seed) + (keep ? " keep" : "") + ": ";
      const std::string t =
        mmtest::CheckMinimumRegionSize(ids.data(), d, p.MinimumRegionSize, keep);
      if (!t.empty())
        failures.Add(what + t);
      const auto before = mmtest::Regions6(v.Labels.data(), d);
      const auto after = mmtest::Regions6(ids.data(), d);
      if (after.size() > before.size())
        failures.Add(what + "regions grew in number");
      if (r.FinalRegions != static_cast<std::int64_t>(after.size()))
        failures.Add(what + "FinalRegions wrong");
      if (!r.Loops.empty() && r.Loops[0].Regions != static_cast<std::int64_t>(before.size()))
        failures.Add(what + "first loop's region count wrong");
      std::set<std::int32_t> labelsBefore(v.Labels.begin(), v.Labels.end()),
        labelsAfter(ids.begin(), ids.end());
      if (!std::includes(
            labelsBefore.begin(), labelsBefore.end(), labelsAfter.begin(), labelsAfter.end()))
        failures.Add(what + "a label was invented");
      if (keep && labelsAfter != labelsBefore)
        failures.Add(what + "a label disappeared although its largest region is kept");
      std::int64_t removed = 0, relabelled = 0;
      for (const mm::TinyRegionLoop& l : r.Loops)
      {
        removed += l.RegionsRemoved;
        relabelled += l.VoxelsRelabelled;
      }
      std::int64_t changed = 0;
      for (std::size_t x = 0; x < ids.size(); ++x)
        changed += ids[x] != v.Labels[x];
      if (relabelled != r.VoxelsRelabelled || changed > relabelled)
        failures.Add(what + "relabelled counts inconsistent");
    }
  }
  EXPECT_EQ(failures.Count, 0) << failures.Text.str();
}

TEST(VoxelCures, NonManifoldPhantoms)
{
  for (const std::string name : { "two-cubes-edge", "two-cubes-vertex", "two-cubes-edge-same",
         "two-cubes-vertex-same", "checkerboard", "capsid60", "capsid72", "blobs", "noise" })
  {
    mmdata::LabelVolume v;
    const int size = name == "capsid60" ? 28 : (name == "capsid72" ? 32 : 0);
    ASSERT_TRUE(mmdata::MakePhantom(name, size, v));
    for (const bool tiny : { false, true })
    {
      mm::CureParameters p;
      p.CureTinyRegions = tiny;
      p.Tiny.MinimumRegionSize = 8;
      mm::CureResult r;
      EXPECT_EQ(CureAndCheck(v.Labels, v.Dims, 0, p, &r), "") << name << (tiny ? " tiny" : "");
      ASSERT_FALSE(r.Iterations.empty());
      const auto& loops = r.Iterations.front().NonManifold.Loops;
      ASSERT_FALSE(loops.empty());
      if (!tiny)
      {
        const mm::NonManifoldCount k = mm::CountNonManifold(v.Labels.data(), ToDims(v.Dims), 0);
        EXPECT_EQ(loops.front().Vertices, k.Vertices) << name;
        EXPECT_EQ(loops.front().Edges, k.Edges) << name;
      }
      EXPECT_EQ(loops.back().Vertices, 0) << name;
      EXPECT_EQ(loops.back().Edges, 0) << name;
      EXPECT_GT(r.VoxelsRelabelled, 0) << name;
    }
  }
  // Manifold inputs are left alone by the non-manifold cure.
  for (const std::string name : { "two-cubes-face", "sphere", "nested-shells" })
  {
    mmdata::LabelVolume v;
    ASSERT_TRUE(mmdata::MakePhantom(name, name.rfind("two", 0) == 0 ? 4 : 20, v));
    mm::CureParameters p;
    p.CureTinyRegions = false;
    mm::CureResult r;
    std::vector<std::int32_t> cured;
    EXPECT_EQ(CureAndCheck(v.Labels, v.Dims, 0, p, &r, &cured), "") << name;
    EXPECT_EQ(r.VoxelsRelabelled, 0) << name;
    EXPECT_EQ(cured, v.Labels) << name;
  }
}

// Single-voxel labels that touch each other only at edges and corners: every configuration
// around them is non-manifold for the label that surrounds them, and the cheapest cure is to
// relabel them. None may vanish (KeepLargestRegion's promise).
TEST(VoxelCures, OneVoxelLabelsNeverVanish)
{
  Failures failures;
  int volumes = 0;
  std::int64_t singles = 0;
  for (int n = 2; n <= 9; ++n)
  {
    for (int pattern = 0; pattern < 4; ++pattern)
    {
      const int d[3] = { n, n + (pattern & 1), n };
      std::vector<std::int32_t> ids(static_cast<std::size_t>(d[0]) * d[1] * d[2], 0);
      std::int32_t next = 2;
      for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
          for (int i = 0; i < d[0]; ++i)
          {
            const std::size_t v = i + static_cast<std::size_t>(d[0]) * (j + d[1] * k);
            const bool even = (i + j + k) % 2 == 0;
            // 0, 1: a 3D checkerboard of distinct labels in background (0) or a material (2);
            // 2, 3: the same on every third voxel along diagonals only (corners touch).
            const bool single = pattern < 2 ? even
                                            : (i % 2 == 0 && j % 2 == 0 && k % 2 == 0) ||
                (i % 2 == 1 && j % 2 == 1 && k % 2 == 1);
            ids[v] = single ? next++ : (pattern % 2 == 1 ? 1 : 0);
          }
      singles += next - 2;
      for (const int joins : { 0, 16 })
        for (const bool tiny : { false, true })
        {
          mm::CureParameters p;
          p.CureTinyRegions = tiny;
          p.Tiny.MinimumRegionSize = 8;
          p.NonManifold.JoinLoops = joins;
          ++volumes;
          const std::string problems = CureAndCheck(ids, d, 0, p);
          if (!problems.empty())
            failures.Add(std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
              std::to_string(d[2]) + " pattern " + std::to_string(pattern) + " joins " +
              std::to_string(joins) + (tiny ? " tiny" : "") + ": " + problems);
        }
    }
  }
  // Random sparse single voxels of distinct labels in blobs.
  for (int seed = 0; seed < 300; ++seed)
  {
    mmdata::Random rng(0xD15A0000ull + static_cast<std::uint64_t>(seed));
    const int d[3] = { rng.Integer(2, 10), rng.Integer(2, 10), rng.Integer(2, 10) };
    mmdata::LabelVolume v = mmdata::RandomBlobs(
      d[0], d[1], d[2], rng.Integer(1, 3), rng.Next(), 0, 1 + 2 * rng.Uniform());
    const double density = 0.1 + 0.5 * rng.Uniform();
    std::int32_t next = 10;
    for (std::int32_t& l : v.Labels)
      if (rng.Uniform() < density)
        l = next++;
    singles += next - 10;
    mm::CureParameters p;
    p.Tiny.MinimumRegionSize = rng.Integer(1, 8);
    p.CureTinyRegions = p.Tiny.MinimumRegionSize > 1;
    p.NonManifold.JoinLoops = rng.Integer(0, 1) ? 16 : 0;
    p.NonManifold.Seed = static_cast<unsigned>(rng.Next());
    ++volumes;
    const std::string problems = CureAndCheck(v.Labels, d, 0, p);
    if (!problems.empty())
      failures.Add("random seed " + std::to_string(seed) + ": " + problems);
  }
  EXPECT_EQ(failures.Count, 0) << failures.Count << " of " << volumes << " volumes; first:\n"
                               << failures.Text.str();
  std::cout << volumes << " volumes, " << singles << " single-voxel labels\n";
}

TEST(VoxelCures, Deterministic)
{
  const mmdata::LabelVolume v = mmdata::IcosahedralShell60(24);
  mm::CureParameters p;
  p.Tiny.MinimumRegionSize = 16;
  std::vector<std::int32_t> a, b, c;
  EXPECT_EQ(CureAndCheck(v.Labels, v.Dims, 0, p, nullptr, &a), "");
  EXPECT_EQ(CureAndCheck(v.Labels, v.Dims, 0, p, nullptr, &b), "");
  EXPECT_EQ(a, b);
  p.NonManifold.Seed = 12345;
  EXPECT_EQ(CureAndCheck(v.Labels, v.Dims, 0, p, nullptr, &c), "");
}

TEST(VoxelCures, ProgressAndAbort)
{
  const mmdata::LabelVolume v = mmdata::Checkerboard(10, 1, 3);
  std::vector<std::int32_t> ids = v.Labels;
  mm::CureParameters p;
  p.Tiny.MinimumRegionSize = 8;
  std::vector<double> reported;
  const mm::CureResult r = mm::CureLabels(ids.data(), ToDims(v.Dims), 0, 4, p,
    [&](double f)
    {
      reported.push_back(f);
      return true;
    });
  EXPECT_TRUE(r.Converged);
  ASSERT_FALSE(reported.empty());
  EXPECT_EQ(reported.back(), 1.0);
  for (const double f : reported)
  {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  ids = v.Labels;
  int calls = 0;
  const mm::CureResult aborted =
    mm::CureLabels(ids.data(), ToDims(v.Dims), 0, 4, p, [&](double) { return ++calls < 3; });
  EXPECT_TRUE(aborted.Aborted);
  EXPECT_FALSE(aborted.Converged);
}

//------------------------------------------------------------------------------ property test
TEST(VoxelCures, RandomVolumesProperty)
{
  const int count = mmtest::EnvInt("MM_FUZZ_COUNT", 3000);
  Failures failures;
  std::int64_t nonManifold = 0;
  for (int seed = 0; seed < count; ++seed)
  {
    mmdata::Random rng(0x5EED0000ull + static_cast<std::uint64_t>(seed));
    const int d[3] = { rng.Integer(2, 12), rng.Integer(2, 12), rng.Integer(2, 12) };
    const int labels = rng.Integer(2, 6); // background included
    const int materials = labels - 1;
    mmdata::LabelVolume v;
    const int kind = rng.Integer(0, 3);
    switch (kind)
    {
      case 0:
        v = mmdata::RandomBlobs(d[0], d[1], d[2], materials, rng.Next(), 0, 1 + 3 * rng.Uniform());
        break;
      case 1:
        v =
          mmdata::RandomNoise(d[0], d[1], d[2], materials, 0.05 + 0.9 * rng.Uniform(), rng.Next());
        break;
      case 2:
      {
        // Blobs with salt-and-pepper noise on top.
        v = mmdata::RandomBlobs(d[0], d[1], d[2], materials, rng.Next(), 0, 1 + 3 * rng.Uniform());
        const mmdata::LabelVolume n =
          mmdata::RandomNoise(d[0], d[1], d[2], materials, 0.1 + 0.2 * rng.Uniform(), rng.Next());
        for (std::size_t x = 0; x < v.Size(); ++x)
          if (n.Labels[x] != 0)
            v.Labels[x] = n.Labels[x];
        break;
      }
      default:
      {
        // Dense: no background inside, every voxel a material.
        v = mmdata::RandomNoise(d[0], d[1], d[2], materials, 1.0, rng.Next());
        break;
      }
    }
    nonManifold += mm::CountNonManifold(v.Labels.data(), ToDims(d), 0).Total() > 0;
    mm::CureParameters p;
    p.Tiny.MinimumRegionSize = rng.Integer(1, 8);
    p.CureTinyRegions = p.Tiny.MinimumRegionSize > 1;
    p.NonManifold.Seed = static_cast<unsigned>(rng.Next());
    const int joins[3] = { 0, 2, 16 };
    p.NonManifold.JoinLoops = joins[rng.Integer(0, 2)];
    const std::string what = "seed " + std::to_string(seed) + " (" + std::to_string(d[0]) + "x" +
      std::to_string(d[1]) + "x" + std::to_string(d[2]) + ", " + std::to_string(labels) +
      " labels, kind " + std::to_string(kind) + ", min " +
      std::to_string(p.Tiny.MinimumRegionSize) + ", joins " +
      std::to_string(p.NonManifold.JoinLoops) + "): ";
    const std::string detection = CompareDetection(v.Labels, d, 0);
    if (!detection.empty())
      failures.Add(what + detection);
    const std::string problems = CureAndCheck(v.Labels, d, 0, p);
    if (!problems.empty())
      failures.Add(what + problems);
  }
  EXPECT_EQ(failures.Count, 0) << failures.Count << " failures; first ones:\n"
                               << failures.Text.str();
  EXPECT_GT(nonManifold, count / 2);
  std::cout << count << " random volumes (MM_FUZZ_COUNT), " << nonManifold
            << " non-manifold inputs\n";
}

// The component labelling runs by slabs of z planes, one per thread, joined afterwards:
// regions that wind through many slabs (noise, blobs, a helix of one label) must come out the
// same for every thread count, and so must the tiny-region cure built on them.
TEST(VoxelCures, ComponentsAcrossSlabsForAnyThreadCount)
{
  std::vector<mmdata::LabelVolume> volumes = { mmdata::RandomNoise(9, 7, 61, 3, 0.6, 5),
    mmdata::RandomBlobs(12, 11, 48, 4, 9, 0, 3.0), mmdata::RandomNoise(5, 4, 90, 2, 0.5, 8) };
  mmdata::LabelVolume helix(11, 11, 64); // one label winding up through every plane
  for (int k = 0; k < 64; ++k)
  {
    const double a = 0.4 * k;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        helix.At(5 + static_cast<int>(std::lround(3 * std::cos(a))) + di,
          5 + static_cast<int>(std::lround(3 * std::sin(a))) + dj, k) = 1;
  }
  volumes.push_back(helix);
  const int threadsBefore = mm::GetNumberOfThreads();
  for (const auto& v : volumes)
  {
    const int numLabels = 1 + *std::max_element(v.Labels.begin(), v.Labels.end());
    mm::SetNumberOfThreads(1);
    const mm::RegionCount ref = mm::CountRegions(v.Labels.data(), ToDims(v.Dims), numLabels);
    std::vector<std::int32_t> cured = v.Labels;
    mm::TinyRegionParameters p;
    p.MinimumRegionSize = 6;
    p.Background = 0;
    const mm::TinyRegionResult r0 = mm::CureTinyRegions(cured.data(), ToDims(v.Dims), numLabels, p);
    EXPECT_GT(ref.Regions, 1);
    for (int threads : { 2, 3, 7 })
    {
      mm::SetNumberOfThreads(threads);
      const mm::RegionCount c = mm::CountRegions(v.Labels.data(), ToDims(v.Dims), numLabels);
      EXPECT_EQ(c.Regions, ref.Regions) << threads << " threads";
      EXPECT_EQ(c.SmallestSize, ref.SmallestSize);
      EXPECT_EQ(c.SmallestUnkeptSize, ref.SmallestUnkeptSize);
      std::vector<std::int32_t> ids = v.Labels;
      const mm::TinyRegionResult r = mm::CureTinyRegions(ids.data(), ToDims(v.Dims), numLabels, p);
      EXPECT_EQ(ids, cured) << threads << " threads";
      EXPECT_EQ(r.VoxelsRelabelled, r0.VoxelsRelabelled);
      EXPECT_EQ(r.FinalRegions, r0.FinalRegions);
    }
  }
  // The helix is one region, whatever the slabs.
  mm::SetNumberOfThreads(4);
  const mm::RegionCount h = mm::CountRegions(helix.Labels.data(), ToDims(helix.Dims), 2);
  EXPECT_EQ(h.Regions, 2); // the helix and the background around it
  mm::SetNumberOfThreads(threadsBefore);
}
