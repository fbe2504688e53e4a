// SPDX-License-Identifier: BSD-3-Clause
// vtkMultiMaterialPartition (paper section 4.3) checked against the voxels it came from, trusting
// only geometry on the mesh side: per material block closed, manifold exactly where the voxel
// surface is, oriented outward, exact volume, Euler characteristic per component, interfaces
// shared bit-identically with opposite orientations, GlobalIds, names, the paper's criteria
// 2a/2b/2c, and the interface patches of port 1. On phantoms, random cured volumes (point and
// cell labels, spacing, rotated and mirrored directions) and the Brodmann and AAL atlases.
#include "Kernels/mmVoxelCures.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNonManifoldCure.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace
{
using LabelPair = std::pair<std::int32_t, std::int32_t>;

//------------------------------------------------------------------------------ lattice <-> world
/// Test-side map between voxel-corner lattice coordinates and world coordinates.
struct WorldMap
{
  double A[9];   // linear part, row-major: direction * diag(spacing)
  double O[3];   // world position of lattice corner (0, 0, 0)
  double Inv[9]; // inverse of A
  double VoxelVolume = 1;
  double MinSpacing = 1;

  explicit WorldMap(const mmtest::ImageGeometry& g)
  {
    // Point labels: voxel i is centred on point e0 + i, its corners at -/+ half a spacing.
    // Cell labels: voxel i is cell e0 + i, its corners are points e0 + i and e0 + i + 1.
    const double shift = g.CellData ? 0.0 : -0.5;
    for (int r = 0; r < 3; ++r)
    {
      O[r] = g.Origin[r];
      for (int c = 0; c < 3; ++c)
      {
        A[3 * r + c] = g.Direction[3 * r + c] * g.Spacing[c];
        O[r] += A[3 * r + c] * (g.ExtentStart[c] + shift);
      }
    }
    const double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
      A[2] * (A[3] * A[7] - A[4] * A[6]);
    Inv[0] = (A[4] * A[8] - A[5] * A[7]) / det;
    Inv[1] = (A[2] * A[7] - A[1] * A[8]) / det;
    Inv[2] = (A[1] * A[5] - A[2] * A[4]) / det;
    Inv[3] = (A[5] * A[6] - A[3] * A[8]) / det;
    Inv[4] = (A[0] * A[8] - A[2] * A[6]) / det;
    Inv[5] = (A[2] * A[3] - A[0] * A[5]) / det;
    Inv[6] = (A[3] * A[7] - A[4] * A[6]) / det;
    Inv[7] = (A[1] * A[6] - A[0] * A[7]) / det;
    Inv[8] = (A[0] * A[4] - A[1] * A[3]) / det;
    VoxelVolume = std::fabs(det);
    MinSpacing =
      std::min({ std::fabs(g.Spacing[0]), std::fabs(g.Spacing[1]), std::fabs(g.Spacing[2]) });
  }
  void ToLattice(const double x[3], double u[3]) const
  {
    const double d[3] = { x[0] - O[0], x[1] - O[1], x[2] - O[2] };
    for (int r = 0; r < 3; ++r)
      u[r] = Inv[3 * r] * d[0] + Inv[3 * r + 1] * d[1] + Inv[3 * r + 2] * d[2];
  }
};

//------------------------------------------------------------------------------ voxel truth
/// Everything the meshes must match, computed from the voxels on the test side.
struct VoxelTruth
{
  mmdata::LabelVolume V; ///< Label values; the background is V.Background.
  std::int32_t Background = 0;
  std::vector<std::int32_t> Labels; ///< Present labels and the background, ascending.
  std::map<std::int32_t, std::int64_t> Count;
  std::map<LabelPair, std::int64_t> Faces;               ///< (a < b): voxel faces between a and b.
  std::set<LabelPair> TouchFace, TouchEdge, TouchVertex; ///< (a < b) voxels meeting so.
  mmcheck::VoxelSurfaceReport Surfaces;

  explicit VoxelTruth(const mmdata::LabelVolume& v)
    : V(v)
    , Background(v.Background)
  {
    for (const std::int32_t l : v.Labels)
      ++Count[l];
    Labels = v.DistinctLabels();
    if (!std::binary_search(Labels.begin(), Labels.end(), Background))
      Labels.insert(std::lower_bound(Labels.begin(), Labels.end(), Background), Background);
    // The 13 "positive" offsets of the 26-neighbourhood, through the padded grid (outside is
    // background).
    std::vector<std::array<int, 3>> offsets;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (std::make_tuple(dk, dj, di) > std::make_tuple(0, 0, 0))
            offsets.push_back({ di, dj, dk });
    for (int k = -1; k <= v.Dims[2]; ++k)
      for (int j = -1; j <= v.Dims[1]; ++j)
        for (int i = -1; i <= v.Dims[0]; ++i)
        {
          const bool inside = v.Inside(i, j, k);
          const std::int32_t a = v.Get(i, j, k);
          for (const auto& o : offsets)
          {
            const int x = i + o[0], y = j + o[1], z = k + o[2];
            if (!inside && !v.Inside(x, y, z))
              continue;
            const std::int32_t b = v.Get(x, y, z);
            if (a == b)
              continue;
            const LabelPair p(std::min(a, b), std::max(a, b));
            const int type = std::abs(o[0]) + std::abs(o[1]) + std::abs(o[2]);
            if (type == 1)
            {
              ++Faces[p];
              TouchFace.insert(p);
            }
            else if (type == 2)
              TouchEdge.insert(p);
            else
              TouchVertex.insert(p);
          }
        }
    Surfaces = mmcheck::CheckVoxelSurfaces(v.Labels.data(), v.Dims, Background);
  }

  std::int64_t FacesOf(std::int32_t l) const
  {
    std::int64_t n = 0;
    for (const auto& f : Faces)
      if (f.first.first == l || f.first.second == l)
        n += f.second;
    return n;
  }
  std::int64_t FacesBetween(std::int32_t a, std::int32_t b) const
  {
    const auto it = Faces.find(LabelPair(std::min(a, b), std::max(a, b)));
    return it == Faces.end() ? 0 : it->second;
  }
  /// Label of the voxel holding lattice point u (outside: background).
  std::int32_t LabelAt(const double u[3]) const
  {
    return V.Get(static_cast<int>(std::floor(u[0])), static_cast<int>(std::floor(u[1])),
      static_cast<int>(std::floor(u[2])));
  }
};

//------------------------------------------------------------------------------ blocks
struct Block
{
  std::string Name;
  std::int32_t Label = 0;
  mmtest::Mesh Mesh;
  std::vector<std::int32_t> Other; ///< Per triangle: the label on the other side.
  vtkPolyData* Data = nullptr;
};

std::string BlockName(vtkMultiBlockDataSet* mb, unsigned int b)
{
  vtkInformation* info = mb->HasMetaData(b) ? mb->GetMetaData(b) : nullptr;
  return info && info->Has(vtkCompositeDataSet::NAME()) ? info->Get(vtkCompositeDataSet::NAME())
                                                        : std::string();
}

/// Lattice-coordinate triangle probe: the labels just behind and just in front of triangle t.
void Probe(const VoxelTruth& T, const WorldMap& W, const mmtest::Mesh& m, std::size_t t,
  std::int32_t& behind, std::int32_t& front)
{
  const double* a = &m.Points[3 * m.Triangles[3 * t]];
  const double* b = &m.Points[3 * m.Triangles[3 * t + 1]];
  const double* c = &m.Points[3 * m.Triangles[3 * t + 2]];
  const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
    e1[0] * e2[1] - e1[1] * e2[0] };
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double delta = 0.25 * W.MinSpacing / len;
  double p[3], u[3];
  for (int s = 0; s < 2; ++s)
  {
    const double sign = s == 0 ? -1.0 : 1.0;
    for (int x = 0; x < 3; ++x)
      p[x] = (a[x] + b[x] + c[x]) / 3.0 + sign * delta * n[x];
    W.ToLattice(p, u);
    (s == 0 ? behind : front) = T.LabelAt(u);
  }
}

/// Components a voxel quad surface becomes once each quad is split into two triangles.
std::vector<mmcheck::ComponentTopology> Triangulated(
  const std::vector<mmcheck::ComponentTopology>& q)
{
  std::vector<mmcheck::ComponentTopology> t;
  for (const mmcheck::ComponentTopology& c : q)
  {
    mmcheck::ComponentTopology x;
    x.Vertices = c.Vertices;
    x.Edges = c.Edges + c.Faces;
    x.Faces = 2 * c.Faces;
    t.push_back(x);
  }
  std::sort(t.begin(), t.end());
  return t;
}

std::string PairsText(const std::set<LabelPair>& s)
{
  std::ostringstream o;
  for (const auto& p : s)
    o << "(" << p.first << "," << p.second << ")";
  return o.str();
}

struct PartitionStats
{
  std::size_t Blocks = 0, Patches = 0, Triangles = 0;
};

/**
 * All checks of one partition output. Failures are reported with gtest; returns statistics.
 */
PartitionStats CheckPartition(const VoxelTruth& T, const WorldMap& W,
  vtkMultiBlockDataSet* materials, vtkMultiBlockDataSet* patches, bool includeBackground)
{
  PartitionStats stats;
  // Expected blocks: the labels present with a surface, in order.
  std::vector<std::int32_t> expected;
  for (const std::int32_t l : T.Labels)
    if ((l != T.Background || includeBackground) && T.FacesOf(l) > 0)
      expected.push_back(l);
  EXPECT_EQ(materials->GetNumberOfBlocks(), expected.size());
  if (materials->GetNumberOfBlocks() != expected.size())
    return stats;
  std::vector<Block> blocks(expected.size());
  for (unsigned int b = 0; b < expected.size(); ++b)
  {
    Block& B = blocks[b];
    B.Label = expected[b];
    B.Name = BlockName(materials, b);
    EXPECT_EQ(B.Name, std::to_string(B.Label));
    B.Data = vtkPolyData::SafeDownCast(materials->GetBlock(b));
    EXPECT_NE(B.Data, nullptr);
    if (!B.Data)
      return stats;
    vtkDataArray* label = B.Data->GetFieldData()->GetArray("Label");
    EXPECT_NE(label, nullptr);
    if (label)
    {
      EXPECT_EQ(label->GetTuple1(0), B.Label);
    }
    vtkDataArray* vs = B.Data->GetFieldData()->GetArray("VoxelSize");
    EXPECT_NE(vs, nullptr);
    if (vs)
    {
      EXPECT_NEAR(vs->GetTuple1(0), std::cbrt(W.VoxelVolume), 1e-12 * std::cbrt(W.VoxelVolume));
    }
    if (vtkDataArray* vv = B.Data->GetFieldData()->GetArray("VoxelVolume"))
    {
      const double inside = T.Count.count(B.Label) ? static_cast<double>(T.Count.at(B.Label)) : 0.0;
      EXPECT_NEAR(vv->GetTuple1(0), inside * W.VoxelVolume, 1e-12 * inside * W.VoxelVolume);
    }
    EXPECT_TRUE(mmtest::ExtractTriangles(B.Data, B.Mesh))
      << "block " << B.Name << " is not all triangles";
    vtkDataArray* bl = B.Data->GetCellData()->GetArray("BoundaryLabels");
    EXPECT_NE(bl, nullptr);
    if (!bl)
      return stats;
    EXPECT_EQ(bl->GetNumberOfComponents(), 2);
    EXPECT_EQ(bl->GetNumberOfTuples(), static_cast<vtkIdType>(B.Mesh.NumberOfTriangles()));
    std::int64_t selfMismatch = 0;
    for (vtkIdType t = 0; t < bl->GetNumberOfTuples(); ++t)
    {
      selfMismatch += bl->GetComponent(t, 0) != B.Label;
      B.Other.push_back(static_cast<std::int32_t>(bl->GetComponent(t, 1)));
    }
    EXPECT_EQ(selfMismatch, 0) << "BoundaryLabels[0] is not the block's label in " << B.Name;
    EXPECT_NE(B.Data->GetPointData()->GetGlobalIds(), nullptr);
    EXPECT_NE(B.Data->GetPointData()->GetArray("LabelCount"), nullptr);
  }

  for (Block& B : blocks)
  {
    SCOPED_TRACE("material " + B.Name);
    const mmcheck::LabelSurface* voxel = T.Surfaces.Find(B.Label);
    EXPECT_NE(voxel, nullptr);
    if (!voxel)
      continue;
    const mmtest::Mesh& m = B.Mesh;
    stats.Triangles += m.NumberOfTriangles();
    // Counts: two triangles per voxel face, per neighbour label.
    EXPECT_EQ(static_cast<std::int64_t>(m.NumberOfTriangles()), 2 * T.FacesOf(B.Label));
    std::map<std::int32_t, std::int64_t> perOther;
    for (const std::int32_t o : B.Other)
      ++perOther[o];
    for (const auto& po : perOther)
      EXPECT_EQ(po.second, 2 * T.FacesBetween(B.Label, po.first)) << "other side " << po.first;
    // Topology, by geometry only.
    const mmcheck::TriangleMeshReport r = mmcheck::CheckTriangleMesh(
      m.Points.data(), m.NumberOfPoints(), m.Triangles.data(), m.NumberOfTriangles());
    EXPECT_EQ(r.CoincidentPoints, 0);
    EXPECT_EQ(r.UnusedPoints, 0);
    EXPECT_EQ(r.Surface.DegenerateFaces, 0);
    EXPECT_EQ(r.Surface.BoundaryEdges, 0);
    EXPECT_EQ(r.Surface.OrientationErrors, 0);
    // 2-manifold exactly where the voxel surface is (0 everywhere for a cured input).
    EXPECT_EQ(r.Surface.NonManifoldEdges, voxel->Surface.NonManifoldEdges);
    EXPECT_EQ(r.Surface.NonManifoldVertices, voxel->Surface.NonManifoldVertices);
    EXPECT_EQ(r.Surface.Vertices, voxel->Surface.Vertices);
    // Euler characteristic (and V, E, F) of every component, as the voxel surface's.
    EXPECT_EQ(r.Surface.Components, Triangulated(voxel->Surface.Components));
    // Outward, enclosing exactly the voxels.
    // (the background's surface bounds the union of the materials, oriented into them).
    const std::int64_t backgroundInside =
      T.Count.count(T.Background) ? T.Count.at(T.Background) : 0;
    const double expectedVolume = W.VoxelVolume *
      (B.Label == T.Background
          ? -static_cast<double>(static_cast<std::int64_t>(T.V.Size()) - backgroundInside)
          : static_cast<double>(T.Count.at(B.Label)));
    EXPECT_NEAR(r.SignedVolume, expectedVolume, 1e-9 * std::fabs(expectedVolume));
    // Every triangle lies between its block's label (behind) and BoundaryLabels[1] (in front).
    std::int64_t wrongBehind = 0, wrongFront = 0;
    for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
    {
      std::int32_t behind, front;
      Probe(T, W, m, t, behind, front);
      wrongBehind += behind != B.Label;
      wrongFront += front != B.Other[t];
    }
    EXPECT_EQ(wrongBehind, 0) << "triangles not oriented outward (or misplaced)";
    EXPECT_EQ(wrongFront, 0) << "BoundaryLabels[1] is not the label in front";
    // LabelCount: labels among the 8 voxels at each vertex.
    vtkDataArray* lc = B.Data->GetPointData()->GetArray("LabelCount");
    std::int64_t wrongCount = 0, offLattice = 0;
    for (std::size_t p = 0; lc && p < m.NumberOfPoints(); ++p)
    {
      double u[3];
      W.ToLattice(&m.Points[3 * p], u);
      int q[3];
      for (int x = 0; x < 3; ++x)
      {
        q[x] = static_cast<int>(std::lround(u[x]));
        offLattice += std::fabs(u[x] - q[x]) > 1e-6;
      }
      std::set<std::int32_t> around;
      for (int c = 0; c < 8; ++c)
        around.insert(
          T.V.Get(q[0] - 1 + (c & 1), q[1] - 1 + ((c >> 1) & 1), q[2] - 1 + ((c >> 2) & 1)));
      wrongCount +=
        static_cast<std::size_t>(lc->GetTuple1(static_cast<vtkIdType>(p))) != around.size();
    }
    EXPECT_EQ(offLattice, 0) << "vertices not on voxel corners";
    EXPECT_EQ(wrongCount, 0) << "LabelCount differs from the labels around the vertex";
  }

  // GlobalIds: same id <=> same coordinates, across all blocks (and the patches).
  std::map<long long, mmcheck::PointKey> idToPoint;
  std::map<mmcheck::PointKey, long long> pointToId;
  std::int64_t idConflicts = 0;
  auto addIds = [&](vtkPolyData* pd)
  {
    vtkDataArray* g = pd->GetPointData()->GetGlobalIds();
    if (!g)
      return;
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      double x[3];
      pd->GetPoint(p, x);
      const mmcheck::PointKey k = mmcheck::MakePointKey(x);
      const long long id = static_cast<long long>(g->GetTuple1(p));
      const auto a = idToPoint.emplace(id, k);
      const auto b = pointToId.emplace(k, id);
      idConflicts += a.first->second != k;
      idConflicts += b.first->second != id;
    }
  };
  for (const Block& B : blocks)
    addIds(B.Data);

  // Interfaces: every triangle is in exactly two blocks with opposite orientations, or in one
  // when the other side is the background and it has no block.
  struct Entry
  {
    mmcheck::TriangleKey Unoriented;
    mmcheck::TriangleKey Oriented;
    std::int32_t Block;
    std::int32_t Other;
  };
  std::vector<Entry> entries;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    const mmtest::Mesh& m = blocks[b].Mesh;
    for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
    {
      const double* p0 = &m.Points[3 * m.Triangles[3 * t]];
      const double* p1 = &m.Points[3 * m.Triangles[3 * t + 1]];
      const double* p2 = &m.Points[3 * m.Triangles[3 * t + 2]];
      Entry e;
      e.Oriented = mmcheck::MakeTriangleKey(p0, p1, p2);
      e.Unoriented = e.Oriented;
      std::sort(e.Unoriented.begin(), e.Unoriented.end());
      e.Block = static_cast<std::int32_t>(b);
      e.Other = blocks[b].Other[t];
      entries.push_back(e);
    }
  }
  std::sort(entries.begin(), entries.end(),
    [](const Entry& x, const Entry& y)
    { return x.Unoriented < y.Unoriented || (x.Unoriented == y.Unoriented && x.Block < y.Block); });
  std::int64_t unmatched = 0, sameOrientation = 0, wrongPairs = 0, overused = 0;
  std::set<LabelPair> shareTriangle;
  const bool backgroundBlock = includeBackground;
  for (std::size_t s = 0; s < entries.size();)
  {
    std::size_t e = s;
    while (e < entries.size() && entries[e].Unoriented == entries[s].Unoriented)
      ++e;
    if (e - s == 1)
      unmatched += !(entries[s].Other == T.Background && !backgroundBlock);
    else if (e - s == 2)
    {
      const Entry& x = entries[s];
      const Entry& y = entries[s + 1];
      sameOrientation += mmcheck::Reversed(x.Oriented) != y.Oriented;
      const std::int32_t lx = blocks[x.Block].Label, ly = blocks[y.Block].Label;
      wrongPairs += x.Block == y.Block || x.Other != ly || y.Other != lx;
      shareTriangle.insert(LabelPair(std::min(lx, ly), std::max(lx, ly)));
    }
    else
      ++overused;
    s = e;
  }
  EXPECT_EQ(unmatched, 0) << "interface triangles missing from the other material";
  EXPECT_EQ(sameOrientation, 0) << "shared triangles with the same orientation";
  EXPECT_EQ(wrongPairs, 0);
  EXPECT_EQ(overused, 0) << "triangles in more than two blocks";

  // Criteria 2a, 2b, 2c: which materials share a face / an edge / a vertex.
  std::set<LabelPair> shareEdge, shareVertex;
  {
    std::vector<std::pair<std::array<mmcheck::PointKey, 2>, std::int32_t>> edges;
    std::vector<std::pair<mmcheck::PointKey, std::int32_t>> vertices;
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
      const mmtest::Mesh& m = blocks[b].Mesh;
      for (std::size_t p = 0; p < m.NumberOfPoints(); ++p)
        vertices.emplace_back(
          mmcheck::MakePointKey(&m.Points[3 * p]), static_cast<std::int32_t>(b));
      for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
        for (int c = 0; c < 3; ++c)
        {
          mmcheck::PointKey k0 = mmcheck::MakePointKey(&m.Points[3 * m.Triangles[3 * t + c]]);
          mmcheck::PointKey k1 =
            mmcheck::MakePointKey(&m.Points[3 * m.Triangles[3 * t + (c + 1) % 3]]);
          if (k1 < k0)
            std::swap(k0, k1);
          edges.push_back({ { k0, k1 }, static_cast<std::int32_t>(b) });
        }
    }
    auto pairs = [&](auto& v, std::set<LabelPair>& out)
    {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      for (std::size_t s = 0; s < v.size();)
      {
        std::size_t e = s;
        while (e < v.size() && v[e].first == v[s].first)
          ++e;
        for (std::size_t x = s; x < e; ++x)
          for (std::size_t y = x + 1; y < e; ++y)
          {
            const std::int32_t a = blocks[v[x].second].Label, b = blocks[v[y].second].Label;
            out.insert(LabelPair(std::min(a, b), std::max(a, b)));
          }
        s = e;
      }
    };
    pairs(edges, shareEdge);
    pairs(vertices, shareVertex);
  }
  std::set<LabelPair> face, faceEdge, all;
  auto hasBlock = [&](std::int32_t l)
  { return std::binary_search(expected.begin(), expected.end(), l); };
  for (const auto* s : { &T.TouchFace, &T.TouchEdge, &T.TouchVertex })
    for (const LabelPair& p : *s)
      if (hasBlock(p.first) && hasBlock(p.second))
      {
        if (s == &T.TouchFace)
          face.insert(p);
        if (s != &T.TouchVertex)
          faceEdge.insert(p);
        all.insert(p);
      }
  EXPECT_EQ(shareTriangle, face) << "2a: meshes sharing triangles " << PairsText(shareTriangle)
                                 << ", voxels sharing faces " << PairsText(face);
  EXPECT_EQ(shareEdge, faceEdge) << "2b: meshes sharing edges " << PairsText(shareEdge)
                                 << ", voxels sharing faces or edges " << PairsText(faceEdge);
  EXPECT_EQ(shareVertex, all) << "2c: meshes sharing vertices " << PairsText(shareVertex)
                              << ", voxels touching " << PairsText(all);

  // Port 1: each interface patch once, oriented from the smaller label to the larger.
  stats.Blocks = blocks.size();
  if (patches)
  {
    EXPECT_EQ(patches->GetNumberOfBlocks(), T.Faces.size());
    stats.Patches = patches->GetNumberOfBlocks();
    std::size_t q = 0;
    std::int64_t patchTriangles = 0;
    for (const auto& f : T.Faces)
    {
      if (q >= patches->GetNumberOfBlocks())
        break;
      const std::int32_t a = f.first.first, b = f.first.second;
      SCOPED_TRACE("patch " + std::to_string(a) + "_" + std::to_string(b));
      EXPECT_EQ(
        BlockName(patches, static_cast<unsigned>(q)), std::to_string(a) + "_" + std::to_string(b));
      vtkPolyData* pd = vtkPolyData::SafeDownCast(patches->GetBlock(static_cast<unsigned>(q)));
      ++q;
      EXPECT_NE(pd, nullptr);
      if (!pd)
        continue;
      addIds(pd);
      vtkDataArray* bl = pd->GetFieldData()->GetArray("BoundaryLabels");
      EXPECT_NE(bl, nullptr);
      if (bl)
      {
        EXPECT_EQ(bl->GetNumberOfComponents(), 2);
        EXPECT_EQ(bl->GetComponent(0, 0), a);
        EXPECT_EQ(bl->GetComponent(0, 1), b);
      }
      mmtest::Mesh m;
      EXPECT_TRUE(mmtest::ExtractTriangles(pd, m));
      EXPECT_EQ(static_cast<std::int64_t>(m.NumberOfTriangles()), 2 * f.second);
      patchTriangles += static_cast<std::int64_t>(m.NumberOfTriangles());
      const mmcheck::TriangleMeshReport r = mmcheck::CheckTriangleMesh(
        m.Points.data(), m.NumberOfPoints(), m.Triangles.data(), m.NumberOfTriangles());
      EXPECT_EQ(r.CoincidentPoints, 0);
      EXPECT_EQ(r.UnusedPoints, 0);
      EXPECT_EQ(r.Surface.OrientationErrors, 0);
      if (T.Surfaces.BadEdges.empty())
      {
        EXPECT_EQ(r.Surface.NonManifoldEdges, 0);
      }
      std::int64_t wrong = 0;
      for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
      {
        std::int32_t behind, front;
        Probe(T, W, m, t, behind, front);
        wrong += behind != a || front != b;
      }
      EXPECT_EQ(wrong, 0) << "patch triangles not between " << a << " and " << b;
      // The same triangles as the material meshes.
      const std::vector<mmcheck::TriangleKey> keys =
        mmcheck::TriangleKeys(m.Points.data(), m.Triangles.data(), m.NumberOfTriangles(), false);
      for (std::size_t x = 0; x < blocks.size(); ++x)
      {
        const Block& B = blocks[x];
        if (B.Label != a && B.Label != b)
          continue;
        const std::int32_t other = B.Label == a ? b : a;
        mmtest::Mesh sub;
        sub.Points = B.Mesh.Points;
        for (std::size_t t = 0; t < B.Mesh.NumberOfTriangles(); ++t)
          if (B.Other[t] == other)
            sub.Triangles.insert(sub.Triangles.end(), B.Mesh.Triangles.begin() + 3 * t,
              B.Mesh.Triangles.begin() + 3 * t + 3);
        const std::vector<mmcheck::TriangleKey> mk = mmcheck::TriangleKeys(
          sub.Points.data(), sub.Triangles.data(), sub.NumberOfTriangles(), B.Label == b);
        EXPECT_TRUE(mmcheck::SameTriangles(keys, mk)) << "patch differs from material " << B.Name;
      }
    }
    EXPECT_EQ(patches->GetFieldData()->GetArray("NonManifoldVertices") != nullptr, true);
    std::int64_t total = 0;
    for (const auto& f : T.Faces)
      total += 2 * f.second;
    EXPECT_EQ(patchTriangles, total);
  }
  EXPECT_EQ(idConflicts, 0) << "GlobalIds do not match coordinates one to one";

  // Field data: the voxel non-manifold counts.
  vtkDataArray* nv = materials->GetFieldData()->GetArray("NonManifoldVertices");
  vtkDataArray* ne = materials->GetFieldData()->GetArray("NonManifoldEdges");
  EXPECT_NE(nv, nullptr);
  EXPECT_NE(ne, nullptr);
  if (nv && ne)
  {
    EXPECT_EQ(nv->GetTuple1(0), static_cast<double>(T.Surfaces.BadVertices.size()));
    EXPECT_EQ(ne->GetTuple1(0), static_cast<double>(T.Surfaces.BadEdges.size()));
  }
  return stats;
}

/// Partition an image of `v` (int labels) with geometry `g`; check everything; returns stats.
PartitionStats RunAndCheck(const mmdata::LabelVolume& v, const mmtest::ImageGeometry& g,
  bool includeBackground, int* warnings = nullptr, bool expectManifold = false)
{
  auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
  vtkNew<mmtest::ErrorObserver> obs;
  vtkNew<vtkMultiMaterialPartition> p;
  p->AddObserver(vtkCommand::ErrorEvent, obs);
  p->AddObserver(vtkCommand::WarningEvent, obs);
  p->SetInputData(image);
  p->SetIncludeBackground(includeBackground);
  if (g.CellData)
    p->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "labels");
  EXPECT_EQ(p->GetExecutive()->Update(), 1) << obs->ErrorText;
  EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
  const VoxelTruth T(v);
  const bool manifold = T.Surfaces.BadVertices.empty() && T.Surfaces.BadEdges.empty();
  if (expectManifold)
  {
    EXPECT_TRUE(manifold && T.Surfaces.Ok()) << "the cured input is not manifold";
  }
  EXPECT_EQ(obs->Warnings > 0, !manifold) << "a non-manifold input must be warned about, only it";
  EXPECT_EQ(
    p->GetNumberOfNonManifoldVertices(), static_cast<vtkIdType>(T.Surfaces.BadVertices.size()));
  EXPECT_EQ(p->GetNumberOfNonManifoldEdges(), static_cast<vtkIdType>(T.Surfaces.BadEdges.size()));
  if (warnings)
    *warnings = obs->Warnings;
  const WorldMap W(g);
  return CheckPartition(T, W, vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0)),
    vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1)), includeBackground);
}

mmtest::ImageGeometry Geometry(int variant, bool cellData)
{
  mmtest::ImageGeometry g;
  g.CellData = cellData;
  if (variant == 0)
    return g; // identity
  g.Spacing[0] = 0.5;
  g.Spacing[1] = 1.25;
  g.Spacing[2] = 2.0;
  if (variant == 1)
    return g; // anisotropic spacing only
  g.Origin[0] = -3.7;
  g.Origin[1] = 12.1;
  g.Origin[2] = 100.3;
  g.ExtentStart[0] = 3;
  g.ExtentStart[1] = -2;
  g.ExtentStart[2] = 1;
  mmtest::RotationMatrix(1, 2, 3, 0.7, g.Direction);
  if (variant == 3) // mirrored: negate one column (determinant -1)
    for (int r = 0; r < 3; ++r)
      g.Direction[3 * r + 1] = -g.Direction[3 * r + 1];
  if (variant == 4) // a pure mirror with a permutation
  {
    const double m[9] = { 0, 1, 0, 1, 0, 0, 0, 0, -1 };
    std::copy(m, m + 9, g.Direction);
  }
  return g;
}

const char* GeometryName(int variant)
{
  static const char* names[] = { "identity", "spacing", "rotated", "rotated+mirrored", "mirror" };
  return names[variant];
}

/// Cure with the kernel (non-manifold, optionally tiny regions first).
mmdata::LabelVolume Cured(const mmdata::LabelVolume& v, std::int64_t minimumRegionSize)
{
  mmdata::LabelVolume c = v;
  int numLabels = 1;
  for (const std::int32_t l : v.Labels)
    numLabels = std::max(numLabels, l + 1);
  mm::CureParameters p;
  p.CureTinyRegions = minimumRegionSize > 1;
  p.Tiny.MinimumRegionSize = minimumRegionSize;
  mm::CureResult r = mm::CureLabels(
    c.Labels.data(), mm::Dims{ v.Dims[0], v.Dims[1], v.Dims[2] }, v.Background, numLabels, p);
  if (!r.Error.empty())
  {
    // The alternation may not settle (see TestVoxelCures); the non-manifold cure alone does.
    c = v;
    p.CureTinyRegions = false;
    r = mm::CureLabels(
      c.Labels.data(), mm::Dims{ v.Dims[0], v.Dims[1], v.Dims[2] }, v.Background, numLabels, p);
  }
  EXPECT_TRUE(r.Error.empty()) << r.Error;
  return c;
}

bool Exists(const std::string& path)
{
  return std::ifstream(path).good();
}

/// An atlas after vtkNonManifoldCure(MinimumRegionSize 64), partitioned and checked.
void CheckAtlas(const std::string& file, std::size_t expectedBlocks)
{
  const std::string path = std::string(MM_ATLAS_DIR) + "/" + file;
  if (!Exists(path))
    GTEST_SKIP() << path << " not found (Debian package mricron-data)";
  const auto t0 = std::chrono::steady_clock::now();
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path.c_str());
  vtkNew<vtkNonManifoldCure> cure;
  cure->SetMinimumRegionSize(64);
  cure->SetInputConnection(reader->GetOutputPort());
  vtkNew<mmtest::ErrorObserver> obs;
  vtkNew<vtkMultiMaterialPartition> p;
  p->AddObserver(vtkCommand::ErrorEvent, obs);
  p->AddObserver(vtkCommand::WarningEvent, obs);
  p->SetInputConnection(cure->GetOutputPort());
  ASSERT_EQ(p->GetExecutive()->Update(), 1) << obs->ErrorText;
  EXPECT_EQ(obs->Errors + obs->Warnings, 0) << obs->ErrorText << obs->WarningText;
  const double pipelineSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  vtkImageData* cured = cure->GetOutput();
  mmdata::LabelVolume v;
  cured->GetDimensions(v.Dims);
  vtkDataArray* a = cured->GetPointData()->GetScalars();
  ASSERT_NE(a, nullptr);
  v.Labels.resize(v.Size());
  for (std::size_t x = 0; x < v.Size(); ++x)
    v.Labels[x] = static_cast<std::int32_t>(a->GetTuple1(static_cast<vtkIdType>(x)));
  mmtest::ImageGeometry g;
  cured->GetOrigin(g.Origin);
  cured->GetSpacing(g.Spacing);
  std::copy(cured->GetDirectionMatrix()->GetData(), cured->GetDirectionMatrix()->GetData() + 9,
    g.Direction);
  int ext[6];
  cured->GetExtent(ext);
  g.ExtentStart[0] = ext[0];
  g.ExtentStart[1] = ext[2];
  g.ExtentStart[2] = ext[4];
  const VoxelTruth T(v);
  EXPECT_TRUE(T.Surfaces.BadVertices.empty());
  EXPECT_TRUE(T.Surfaces.BadEdges.empty());
  const PartitionStats s =
    CheckPartition(T, WorldMap(g), vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0)),
      vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1)), false);
  EXPECT_EQ(s.Blocks, expectedBlocks);
  const double totalSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << file << ": " << s.Blocks << " materials, " << s.Patches << " patches, "
            << s.Triangles << " triangles; cure + partition " << pipelineSeconds
            << " s, with checks " << totalSeconds << " s\n";
}
} // namespace

//------------------------------------------------------------------------------ the checks can fail
namespace
{
/// Failures that `f` reports, intercepted (they do not fail the calling test).
int CountFailures(const std::function<void()>& f)
{
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
      ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    f();
  }
  int n = 0;
  for (int i = 0; i < results.size(); ++i)
    n += results.GetTestPartResult(i).failed() ? 1 : 0;
  return n;
}
} // namespace

TEST(Partition, ChecksCatchDefects)
{
  // Each defect planted in a correct output must be reported by CheckPartition.
  const mmdata::LabelVolume v = Cured(mmdata::RandomBlobs(8, 7, 6, 3, 11, 0, 2.5), 1);
  const mmtest::ImageGeometry g = Geometry(2, false);
  auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputData(image);
  ASSERT_EQ(p->GetExecutive()->Update(), 1);
  const VoxelTruth T(v);
  ASSERT_TRUE(T.Surfaces.Ok());
  vtkMultiBlockDataSet* materials = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
  vtkMultiBlockDataSet* patches = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1));
  ASSERT_GE(materials->GetNumberOfBlocks(), 2u);
  auto run = [&](const std::function<void(vtkMultiBlockDataSet*, vtkMultiBlockDataSet*)>& plant,
               const VoxelTruth& truth, const WorldMap& w)
  {
    vtkNew<vtkMultiBlockDataSet> m, q;
    m->DeepCopy(materials);
    q->DeepCopy(patches);
    plant(m, q);
    return CountFailures([&]() { CheckPartition(truth, w, m, q, false); });
  };
  auto block = [](vtkMultiBlockDataSet* mb, unsigned b)
  { return vtkPolyData::SafeDownCast(mb->GetBlock(b)); };
  const WorldMap W(g);
  EXPECT_EQ(run([](vtkMultiBlockDataSet*, vtkMultiBlockDataSet*) {}, T, W), 0) << "clean output";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkPolyData* pd = block(m, 0); // one triangle flipped
                vtkIdType n;
                const vtkIdType* pts;
                pd->GetPolys()->GetCellAtId(0, n, pts);
                const vtkIdType flipped[3] = { pts[0], pts[2], pts[1] };
                pd->GetPolys()->ReplaceCellAtId(0, 3, flipped);
              },
              T, W),
    0)
    << "flipped triangle";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkPolyData* pd = block(m, 1); // one point moved by one ulp
                double x[3];
                pd->GetPoint(0, x);
                x[0] = std::nextafter(x[0], 1e300);
                pd->GetPoints()->SetPoint(0, x);
              },
              T, W),
    0)
    << "moved point";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkDataArray* gid = block(m, 0)->GetPointData()->GetGlobalIds(); // two ids swapped
                const double a = gid->GetTuple1(0), b = gid->GetTuple1(1);
                gid->SetTuple1(0, b);
                gid->SetTuple1(1, a);
              },
              T, W),
    0)
    << "swapped GlobalIds";
  EXPECT_GT(run([&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              { m->GetMetaData(1u)->Set(vtkCompositeDataSet::NAME(), "wrong"); },
              T, W),
    0)
    << "block name";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkPolyData* pd = block(m, 0); // a triangle replaced by a copy of another one
                vtkIdType n;
                const vtkIdType* pts;
                pd->GetPolys()->GetCellAtId(1, n, pts);
                const vtkIdType copy[3] = { pts[0], pts[1], pts[2] };
                pd->GetPolys()->ReplaceCellAtId(0, 3, copy);
              },
              T, W),
    0)
    << "duplicated triangle";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkDataArray* lc = block(m, 0)->GetPointData()->GetArray("LabelCount");
                lc->SetTuple1(3, lc->GetTuple1(3) + 1);
              },
              T, W),
    0)
    << "LabelCount";
  EXPECT_GT(run(
              [&](vtkMultiBlockDataSet* m, vtkMultiBlockDataSet*)
              {
                vtkDataArray* bl = block(m, 1)->GetCellData()->GetArray("BoundaryLabels");
                bl->SetComponent(5, 1, bl->GetComponent(5, 1) + 1);
              },
              T, W),
    0)
    << "BoundaryLabels";
  EXPECT_GT(run([&](vtkMultiBlockDataSet*, vtkMultiBlockDataSet* q)
              { q->SetNumberOfBlocks(q->GetNumberOfBlocks() - 1); },
              T, W),
    0)
    << "missing patch";
  EXPECT_GT(
    run([](vtkMultiBlockDataSet*, vtkMultiBlockDataSet*) {}, T, WorldMap(Geometry(3, false))), 0)
    << "mirrored geometry";
  EXPECT_GT(
    run([](vtkMultiBlockDataSet*, vtkMultiBlockDataSet*) {}, T, WorldMap(Geometry(2, true))), 0)
    << "cell instead of point convention";
  mmdata::LabelVolume w = v;
  w.Labels[w.Index(4, 3, 3)] = w.Labels[w.Index(4, 3, 3)] == 1 ? 2 : 1;
  EXPECT_GT(run([](vtkMultiBlockDataSet*, vtkMultiBlockDataSet*) {}, VoxelTruth(w), W), 0)
    << "one voxel differs";
}

//------------------------------------------------------------------------------ exact cases
TEST(Partition, TwoCubesSharingAFace)
{
  const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Face, 4);
  for (int geometry = 0; geometry < 5; ++geometry)
    for (const bool cell : { false, true })
    {
      SCOPED_TRACE(std::string(GeometryName(geometry)) + (cell ? " cells" : " points"));
      const mmtest::ImageGeometry g = Geometry(geometry, cell);
      auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
      vtkNew<vtkMultiMaterialPartition> p;
      p->SetInputData(image);
      ASSERT_EQ(p->GetExecutive()->Update(), 1);
      vtkMultiBlockDataSet* m = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
      vtkMultiBlockDataSet* q = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1));
      ASSERT_EQ(m->GetNumberOfBlocks(), 2u);
      ASSERT_EQ(q->GetNumberOfBlocks(), 3u);
      EXPECT_EQ(BlockName(q, 0), "0_1");
      EXPECT_EQ(BlockName(q, 1), "0_2");
      EXPECT_EQ(BlockName(q, 2), "1_2");
      const WorldMap W(g);
      for (unsigned b = 0; b < 2; ++b)
      {
        mmtest::Mesh mesh;
        ASSERT_TRUE(mmtest::ExtractTriangles(vtkPolyData::SafeDownCast(m->GetBlock(b)), mesh));
        EXPECT_EQ(mesh.NumberOfTriangles(), 192u); // 6 sides of 4x4 faces, 2 triangles each
        EXPECT_EQ(mesh.NumberOfPoints(), 98u);     // 6 n^2 + 2 lattice points on a cube of side n
        const mmcheck::TriangleMeshReport r = mmcheck::CheckTriangleMesh(mesh.Points.data(),
          mesh.NumberOfPoints(), mesh.Triangles.data(), mesh.NumberOfTriangles());
        EXPECT_TRUE(r.Ok());
        ASSERT_EQ(r.Surface.Components.size(), 1u);
        EXPECT_EQ(r.Surface.Components[0].Euler(), 2);
        EXPECT_NEAR(r.SignedVolume, 64 * W.VoxelVolume, 1e-12 * 64 * W.VoxelVolume);
      }
      for (unsigned b = 0; b < 3; ++b)
        EXPECT_EQ(vtkPolyData::SafeDownCast(q->GetBlock(b))->GetNumberOfCells(), b == 2 ? 32 : 160);
      RunAndCheck(v, g, false);
      RunAndCheck(v, g, true);
    }
}

TEST(Partition, ContactCriteria)
{
  // Two labels touching along an edge only / at a vertex only: the meshes share that edge /
  // vertex and no triangle (criteria 2b, 2c; checked exactly inside CheckPartition).
  for (const mmdata::Contact c : { mmdata::Contact::Edge, mmdata::Contact::Vertex })
  {
    const mmdata::LabelVolume v = mmdata::TwoCubes(c, 3);
    const VoxelTruth T(v);
    EXPECT_EQ(T.TouchFace.count(LabelPair(1, 2)), 0u);
    EXPECT_EQ(T.TouchEdge.count(LabelPair(1, 2)), c == mmdata::Contact::Edge ? 1u : 0u);
    EXPECT_EQ(T.TouchVertex.count(LabelPair(1, 2)), 1u);
    int warnings = 0;
    // The background is non-manifold there (it meets itself across the contact): warned.
    const PartitionStats s = RunAndCheck(v, Geometry(2, false), false, &warnings);
    EXPECT_EQ(s.Blocks, 2u);
    EXPECT_EQ(s.Patches, 2u); // 0_1 and 0_2 only
    EXPECT_GT(warnings, 0);
    // With the background as a block: it is non-manifold exactly as its voxel surface.
    RunAndCheck(v, Geometry(3, true), true);
    // Cured, the materials still touch in a way the meshes reproduce.
    RunAndCheck(Cured(v, 1), Geometry(2, true), true);
  }
  // One label, two cubes sharing an edge: non-manifold mesh, as its voxel surface.
  RunAndCheck(mmdata::TwoCubes(mmdata::Contact::Edge, 2, true), Geometry(0, false), false);
}

TEST(Partition, OneVoxelAndEmpty)
{
  for (const bool cell : { false, true })
  {
    mmdata::LabelVolume one(1, 1, 1, 7);
    const PartitionStats s = RunAndCheck(one, Geometry(3, cell), false);
    EXPECT_EQ(s.Blocks, 1u);
    EXPECT_EQ(s.Triangles, 12u);
    EXPECT_EQ(s.Patches, 1u);
    // All background: no block, no patch, no warning.
    mmdata::LabelVolume empty(3, 4, 5, 0);
    const PartitionStats e = RunAndCheck(empty, Geometry(2, cell), true);
    EXPECT_EQ(e.Blocks, 0u);
    EXPECT_EQ(e.Patches, 0u);
    // A full image of one label: closed at the image border.
    mmdata::LabelVolume full(3, 2, 4, 3);
    const PartitionStats f = RunAndCheck(full, Geometry(1, cell), true);
    EXPECT_EQ(f.Blocks, 2u); // the background (outside) and label 3
    EXPECT_EQ(f.Triangles, 2u * 2 * 2 * (3 * 2 + 2 * 4 + 3 * 4));
  }
}

TEST(Partition, Options)
{
  const mmdata::LabelVolume v = Cured(mmdata::RandomBlobs(9, 8, 7, 3, 3), 1);
  auto image = mmtest::MakeImage(v.Dims, Geometry(0, false), mmtest::MakeIntLabels(v));
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputData(image);
  p->SetGenerateInterfacePatches(false);
  ASSERT_EQ(p->GetExecutive()->Update(), 1);
  EXPECT_EQ(vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1))->GetNumberOfBlocks(), 0u);
  EXPECT_GT(vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0))->GetNumberOfBlocks(), 0u);
  // Background label 2: label 2 is not a block, 0 is.
  p->SetGenerateInterfacePatches(true);
  p->SetBackgroundLabel(2);
  ASSERT_EQ(p->GetExecutive()->Update(), 1);
  vtkMultiBlockDataSet* m = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
  std::set<std::string> names;
  for (unsigned b = 0; b < m->GetNumberOfBlocks(); ++b)
    names.insert(BlockName(m, b));
  EXPECT_EQ(names.count("2"), 0u);
  EXPECT_EQ(names.count("0"), 1u);
  mmdata::LabelVolume w = v;
  w.Background = 2;
  const VoxelTruth T(w);
  CheckPartition(T, WorldMap(Geometry(0, false)), m,
    vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1)), false);
}

TEST(Partition, LabelTypesAndNames)
{
  // Extreme label values keep their exact value in names, Label and BoundaryLabels.
  const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Face, 2);
  {
    const std::vector<unsigned long long> values = { 0, 18446744073709551615ull,
      9007199254740993ull };
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(),
      mmtest::MakeTypedLabels<unsigned long long>(VTK_UNSIGNED_LONG_LONG, v, values, "labels"));
    vtkNew<vtkMultiMaterialPartition> p;
    p->SetInputData(image);
    ASSERT_EQ(p->GetExecutive()->Update(), 1);
    vtkMultiBlockDataSet* m = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
    ASSERT_EQ(m->GetNumberOfBlocks(), 2u);
    // Ascending values: 9007199254740993 (label 2) first.
    EXPECT_EQ(BlockName(m, 0), "9007199254740993");
    EXPECT_EQ(BlockName(m, 1), "18446744073709551615");
    for (unsigned b = 0; b < 2; ++b)
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(m->GetBlock(b));
      vtkDataArray* label = pd->GetFieldData()->GetArray("Label");
      ASSERT_NE(label, nullptr);
      EXPECT_EQ(label->GetDataType(), VTK_UNSIGNED_LONG_LONG);
      const unsigned long long expect = b == 0 ? values[2] : values[1];
      EXPECT_EQ(*static_cast<unsigned long long*>(label->GetVoidPointer(0)), expect);
      vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels");
      ASSERT_NE(bl, nullptr);
      EXPECT_EQ(bl->GetDataType(), VTK_UNSIGNED_LONG_LONG);
      const unsigned long long* t = static_cast<unsigned long long*>(bl->GetVoidPointer(0));
      std::set<unsigned long long> others;
      for (vtkIdType c = 0; c < bl->GetNumberOfTuples(); ++c)
      {
        EXPECT_EQ(t[2 * c], expect);
        others.insert(t[2 * c + 1]);
      }
      EXPECT_EQ(others, (std::set<unsigned long long>{ 0, b == 0 ? values[1] : values[2] }));
    }
    vtkMultiBlockDataSet* q = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1));
    ASSERT_EQ(q->GetNumberOfBlocks(), 3u);
    EXPECT_EQ(BlockName(q, 2), "9007199254740993_18446744073709551615");
  }
  {
    const std::vector<signed char> values = { 0, -128, 127 };
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(),
      mmtest::MakeTypedLabels<signed char>(VTK_SIGNED_CHAR, v, values, "labels"));
    vtkNew<vtkMultiMaterialPartition> p;
    p->SetInputData(image);
    ASSERT_EQ(p->GetExecutive()->Update(), 1);
    vtkMultiBlockDataSet* m = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
    ASSERT_EQ(m->GetNumberOfBlocks(), 2u);
    EXPECT_EQ(BlockName(m, 0), "-128");
    EXPECT_EQ(BlockName(m, 1), "127");
    vtkMultiBlockDataSet* q = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1));
    ASSERT_EQ(q->GetNumberOfBlocks(), 3u);
    EXPECT_EQ(BlockName(q, 0), "-128_0");
    EXPECT_EQ(BlockName(q, 1), "-128_127");
    EXPECT_EQ(BlockName(q, 2), "0_127");
  }
}

TEST(Partition, Errors)
{
  const mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Face, 2);
  vtkNew<vtkFloatArray> f;
  f->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
  f->FillValue(1.0f);
  for (int c = 0; c < 3; ++c)
  {
    vtkSmartPointer<vtkImageData> image;
    if (c == 0)
      image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), f); // float
    else if (c == 1)
      image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), nullptr); // missing
    else
    {
      vtkNew<vtkIntArray> two;
      two->SetNumberOfComponents(2);
      two->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
      two->FillValue(1);
      image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), two);
    }
    vtkNew<mmtest::ErrorObserver> obs;
    vtkNew<vtkMultiMaterialPartition> p;
    p->AddObserver(vtkCommand::ErrorEvent, obs);
    p->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, obs);
    p->SetInputData(image);
    EXPECT_EQ(p->GetExecutive()->Update(), 0);
    EXPECT_GT(obs->Errors, 0);
  }
}

TEST(Partition, ProgressAndAbort)
{
  const mmdata::LabelVolume v = Cured(mmdata::RandomBlobs(12, 12, 12, 4, 5), 1);
  auto image = mmtest::MakeImage(v.Dims, Geometry(0, false), mmtest::MakeIntLabels(v));
  for (const bool abort : { false, true })
  {
    vtkNew<mmtest::ProgressRecorder> r;
    r->AbortAfter = abort ? 0 : -1;
    vtkNew<mmtest::ErrorObserver> obs;
    vtkNew<vtkMultiMaterialPartition> p;
    p->AddObserver(vtkCommand::ProgressEvent, r);
    p->AddObserver(vtkCommand::ErrorEvent, obs);
    p->SetInputData(image);
    p->GetExecutive()->Update();
    EXPECT_EQ(obs->Errors, 0);
    ASSERT_FALSE(r->Values.empty());
    for (std::size_t i = 0; i < r->Values.size(); ++i)
    {
      EXPECT_GE(r->Values[i], 0.0);
      EXPECT_LE(r->Values[i], 1.0);
      if (i > 0)
      {
        EXPECT_GE(r->Values[i], r->Values[i - 1]);
      }
    }
    vtkMultiBlockDataSet* m = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0));
    if (abort)
    {
      EXPECT_EQ(m->GetNumberOfBlocks(), 0u);
    }
    else
    {
      EXPECT_EQ(r->Values.back(), 1.0);
      EXPECT_GT(m->GetNumberOfBlocks(), 0u);
    }
  }
}

//------------------------------------------------------------------------------ phantoms
TEST(Partition, Phantoms)
{
  struct Case
  {
    const char* Name;
    int Size;
    std::size_t Blocks;
  };
  const Case cases[] = { { "two-cubes-face", 3, 2 }, { "two-cubes-edge", 3, 2 },
    { "two-cubes-vertex", 3, 2 }, { "two-cubes-edge-same", 3, 1 },
    { "two-cubes-vertex-same", 3, 1 }, { "sphere", 16, 1 }, { "nested-shells", 20, 3 },
    { "blobs", 16, 5 }, { "noise", 8, 3 }, { "checkerboard", 8, 2 }, { "capsid60", 26, 60 },
    { "capsid72", 32, 72 } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    mmdata::LabelVolume v;
    ASSERT_TRUE(mmdata::MakePhantom(c.Name, c.Size, v));
    // As they are (non-manifold where the voxels are) and cured.
    const PartitionStats raw = RunAndCheck(v, Geometry(2, false), false);
    EXPECT_EQ(raw.Blocks, c.Blocks);
    const mmdata::LabelVolume cured = Cured(v, 1);
    const VoxelTruth T(cured);
    EXPECT_TRUE(T.Surfaces.Ok());
    const PartitionStats s = RunAndCheck(cured, Geometry(3, true), true, nullptr, true);
    EXPECT_LE(s.Blocks, c.Blocks + 1);
  }
  // Known topology after the cure: a ball, and shells (two spheres each).
  const VoxelTruth ball(Cured(mmdata::Sphere(16, 6.0), 1));
  ASSERT_EQ(ball.Surfaces.Find(1)->Surface.Components.size(), 1u);
  EXPECT_EQ(ball.Surfaces.Find(1)->Surface.Components[0].Euler(), 2);
  const VoxelTruth shells(Cured(mmdata::NestedShells(24, 3), 8));
  for (const std::int32_t l : { 2, 3 })
  {
    const auto& comps = shells.Surfaces.Find(l)->Surface.Components;
    ASSERT_EQ(comps.size(), 2u) << "shell " << l;
    EXPECT_EQ(comps[0].Euler(), 2);
    EXPECT_EQ(comps[1].Euler(), 2);
  }
  RunAndCheck(shells.V, Geometry(4, false), false);
}

//------------------------------------------------------------------------------ random
TEST(Partition, RandomCuredVolumes)
{
  const int count = std::max(1, mmtest::EnvInt("MM_FUZZ_COUNT", 3000) / 10);
  int failedVolumes = 0;
  for (int seed = 0; seed < count; ++seed)
  {
    mmdata::Random rng(0xBA5Eull * 1000 + static_cast<std::uint64_t>(seed));
    const int d[3] = { rng.Integer(1, 10), rng.Integer(1, 10), rng.Integer(1, 10) };
    const int materials = rng.Integer(1, 5);
    mmdata::LabelVolume v = rng.Integer(0, 2) == 0
      ? mmdata::RandomNoise(d[0], d[1], d[2], materials, 0.1 + 0.9 * rng.Uniform(), rng.Next())
      : mmdata::RandomBlobs(d[0], d[1], d[2], materials, rng.Next(), 0, 1 + 3 * rng.Uniform());
    const bool cure = seed % 4 != 3; // one in four stays uncured (non-manifold)
    if (cure)
      v = Cured(v, rng.Integer(1, 4));
    const int geometry = rng.Integer(0, 4);
    const bool cell = rng.Integer(0, 1) == 1;
    const bool background = rng.Integer(0, 1) == 1;
    SCOPED_TRACE("seed " + std::to_string(seed) + " " + std::to_string(d[0]) + "x" +
      std::to_string(d[1]) + "x" + std::to_string(d[2]) + " " + GeometryName(geometry) +
      (cell ? " cells" : " points") + (background ? " +background" : "") +
      (cure ? " cured" : " uncured"));
    const bool before = ::testing::Test::HasFailure();
    RunAndCheck(v, Geometry(geometry, cell), background, nullptr, cure);
    if (!before && ::testing::Test::HasFailure() && ++failedVolumes >= 3)
      break; // enough to diagnose
  }
  std::cout << count << " random volumes partitioned and checked\n";
}

//------------------------------------------------------------------------------ atlases
TEST(Partition, Brodmann)
{
  CheckAtlas("brodmann.nii.gz", 41);
}

TEST(Partition, AAL)
{
  CheckAtlas("aal.nii.gz", 116);
}
