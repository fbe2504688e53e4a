// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmBlockChecks.h
 * @brief Test-side checks of a material multiblock against the label voxels it came from.
 *
 * Each check returns a list of violations (empty: it holds), so a gtest can EXPECT it empty and
 * the property test can count them. Only geometry and the documented arrays are trusted:
 * - CheckMaterials: one block per label present but the background, named after its label
 *   (exact decimal text, every integral type), field data "Label" and "VoxelVolume" exact, each
 *   block closed, 2-manifold, consistently oriented, no coincident or unused point, no
 *   degenerate triangle (CheckTriangleMesh, points identified by coordinates), enclosed volume
 *   within a relative tolerance of voxels x voxel volume, every triangle's "BoundaryLabels"
 *   (this label, other side) naming this block and a block or the background, and each interface
 *   shared: the triangles of block A facing B are exactly B's facing A, reversed, bit-identical.
 * - CheckFlowMotion: same blocks and connectivity before and after, no vertex farther than the
 *   bound from its start, no triangle whose normal turned against its start.
 * - CheckRegionRule: the tiny-region guarantee on label voxels (see there).
 * - CheckManifoldVoxels: every label's voxel-face surface is a closed oriented 2-manifold.
 * Uses mmMeshChecker.h, never a project header.
 */
#ifndef mmBlockChecks_h
#define mmBlockChecks_h

#include "mmMeshChecker.h"
#include "mmTestHelpers.h"

#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPolyData.h"
#include "vtkType.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace mmtest
{

/// Exact decimal text of value `i` (flat index) of an integral array (others: via double).
inline std::string ValueText(vtkDataArray* a, vtkIdType i)
{
  switch (a->GetDataType())
  {
    case VTK_CHAR:
      return std::to_string(+static_cast<const char*>(a->GetVoidPointer(0))[i]);
    case VTK_SIGNED_CHAR:
      return std::to_string(+static_cast<const signed char*>(a->GetVoidPointer(0))[i]);
    case VTK_UNSIGNED_CHAR:
      return std::to_string(+static_cast<const unsigned char*>(a->GetVoidPointer(0))[i]);
    case VTK_SHORT:
      return std::to_string(static_cast<const short*>(a->GetVoidPointer(0))[i]);
    case VTK_UNSIGNED_SHORT:
      return std::to_string(static_cast<const unsigned short*>(a->GetVoidPointer(0))[i]);
    case VTK_INT:
      return std::to_string(static_cast<const int*>(a->GetVoidPointer(0))[i]);
    case VTK_UNSIGNED_INT:
      return std::to_string(static_cast<const unsigned int*>(a->GetVoidPointer(0))[i]);
    case VTK_LONG:
      return std::to_string(static_cast<const long*>(a->GetVoidPointer(0))[i]);
    case VTK_UNSIGNED_LONG:
      return std::to_string(static_cast<const unsigned long*>(a->GetVoidPointer(0))[i]);
    case VTK_LONG_LONG:
      return std::to_string(static_cast<const long long*>(a->GetVoidPointer(0))[i]);
    case VTK_UNSIGNED_LONG_LONG:
      return std::to_string(static_cast<const unsigned long long*>(a->GetVoidPointer(0))[i]);
    case VTK_ID_TYPE:
      return std::to_string(static_cast<const vtkIdType*>(a->GetVoidPointer(0))[i]);
    default:
    {
      std::ostringstream s;
      s.precision(17);
      s << a->GetComponent(
        i / a->GetNumberOfComponents(), static_cast<int>(i % a->GetNumberOfComponents()));
      return s.str();
    }
  }
}

inline std::string BlockName(vtkMultiBlockDataSet* mb, unsigned int b)
{
  vtkInformation* info = mb->HasMetaData(b) ? mb->GetMetaData(b) : nullptr;
  const char* n = info ? info->Get(vtkCompositeDataSet::NAME()) : nullptr;
  return n ? n : "";
}

/// What the blocks must be: voxels per label text, the background's text, one voxel's volume.
struct ExpectedMaterials
{
  std::map<std::string, std::int64_t> Voxels;
  std::string Background = "0";
  double VoxelVolume = 1;
  /// Non-background labels present.
  std::size_t Blocks() const
  {
    std::size_t n = 0;
    for (const auto& v : Voxels)
      n += v.first != this->Background && v.second > 0;
    return n;
  }
};

/// Voxels per label value of an integral label array (exact, every type).
inline ExpectedMaterials ExpectedFromLabels(
  vtkDataArray* labels, double voxelVolume, const std::string& background = "0")
{
  ExpectedMaterials e;
  e.VoxelVolume = voxelVolume;
  e.Background = background;
  std::map<std::string, std::int64_t>& m = e.Voxels;
  // Count runs of equal text cheaply: compare raw bytes of consecutive values.
  const int size = labels->GetDataTypeSize();
  const unsigned char* raw = static_cast<const unsigned char*>(labels->GetVoidPointer(0));
  const vtkIdType n = labels->GetNumberOfTuples();
  for (vtkIdType v = 0; v < n;)
  {
    vtkIdType w = v + 1;
    while (w < n && std::memcmp(raw + size * w, raw + size * v, size) == 0)
      ++w;
    m[ValueText(labels, v)] += w - v;
    v = w;
  }
  return e;
}

/// |det(direction)| x spacing product.
inline double VoxelVolumeOf(const ImageGeometry& g)
{
  const double* d = g.Direction;
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
    d[2] * (d[3] * d[7] - d[4] * d[6]);
  return std::fabs(det) * g.Spacing[0] * g.Spacing[1] * g.Spacing[2];
}

/**
 * The blocks of a material multiblock against `e` (see the file documentation). When
 * `manifold` is false only closedness, orientation and volume are judged (an uncured input).
 */
inline std::vector<std::string> CheckMaterials(vtkMultiBlockDataSet* mb, const ExpectedMaterials& e,
  double volumeTolerance, bool manifold = true)
{
  std::vector<std::string> bad;
  auto fail = [&](const std::string& s)
  {
    if (bad.size() < 20)
      bad.push_back(s);
  };
  if (!mb)
  {
    fail("no multiblock");
    return bad;
  }
  const unsigned nb = mb->GetNumberOfBlocks();
  if (nb != e.Blocks())
    fail(std::to_string(nb) + " blocks, expected " + std::to_string(e.Blocks()));
  std::map<std::string, unsigned> blockOf;
  std::vector<Mesh> meshes(nb);
  for (unsigned b = 0; b < nb; ++b)
  {
    const std::string name = BlockName(mb, b);
    const std::string where = "block " + std::to_string(b) + " '" + name + "': ";
    vtkPolyData* pd = vtkPolyData::SafeDownCast(mb->GetBlock(b));
    if (!pd)
    {
      fail(where + "not a vtkPolyData");
      continue;
    }
    if (!blockOf.emplace(name, b).second)
      fail(where + "name used twice");
    auto it = e.Voxels.find(name);
    if (it == e.Voxels.end() || it->second == 0 || name == e.Background)
      fail(where + "no such material in the labels");
    vtkDataArray* lab = pd->GetFieldData()->GetArray("Label");
    if (!lab || lab->GetNumberOfTuples() != 1 || ValueText(lab, 0) != name)
      fail(where + "field data Label is not the name (" + (lab ? ValueText(lab, 0) : "none") + ")");
    const double expectedVolume =
      it == e.Voxels.end() ? 0.0 : static_cast<double>(it->second) * e.VoxelVolume;
    vtkDataArray* vv = pd->GetFieldData()->GetArray("VoxelVolume");
    if (!vv || std::fabs(vv->GetComponent(0, 0) - expectedVolume) > 1e-9 * expectedVolume)
      fail(where + "field data VoxelVolume " +
        (vv ? std::to_string(vv->GetComponent(0, 0)) : "none") + ", expected " +
        std::to_string(expectedVolume));
    if (!ExtractTriangles(pd, meshes[b]))
    {
      fail(where + "holds cells other than triangles");
      continue;
    }
    const Mesh& m = meshes[b];
    const auto r = mmcheck::CheckTriangleMesh(
      m.Points.data(), m.NumberOfPoints(), m.Triangles.data(), m.NumberOfTriangles());
    if (r.Surface.BoundaryEdges || r.Surface.OrientationErrors || r.Surface.DegenerateFaces ||
      (manifold && !r.Ok()) || m.NumberOfTriangles() == 0)
    {
      std::ostringstream s;
      s << where << "not a closed oriented manifold: " << r.Surface << " coincident "
        << r.CoincidentPoints << " unused " << r.UnusedPoints;
      fail(s.str());
    }
    if (!(std::fabs(r.SignedVolume - expectedVolume) <= volumeTolerance * expectedVolume))
    {
      std::ostringstream s;
      s.precision(12);
      s << where << "volume " << r.SignedVolume << ", voxels give " << expectedVolume
        << " (relative error " << (r.SignedVolume - expectedVolume) / expectedVolume << ")";
      fail(s.str());
    }
  }
  // Interfaces: BoundaryLabels and shared triangles.
  std::vector<std::vector<mmcheck::TriangleKey>> keys(nb);
  for (unsigned b = 0; b < nb; ++b)
    keys[b] = mmcheck::TriangleKeys(
      meshes[b].Points.data(), meshes[b].Triangles.data(), meshes[b].NumberOfTriangles(), false);
  for (unsigned b = 0; b < nb; ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(mb->GetBlock(b));
    if (!pd)
      continue;
    const std::string name = BlockName(mb, b);
    vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels");
    if (!bl || bl->GetNumberOfComponents() != 2 ||
      bl->GetNumberOfTuples() != static_cast<vtkIdType>(meshes[b].NumberOfTriangles()))
    {
      fail("block '" + name + "': no BoundaryLabels (2 components, one per triangle)");
      continue;
    }
    std::map<unsigned, std::int64_t> facing;
    for (vtkIdType t = 0; t < bl->GetNumberOfTuples(); ++t)
    {
      const std::string self = ValueText(bl, 2 * t), other = ValueText(bl, 2 * t + 1);
      if (self != name)
      {
        fail("block '" + name + "': triangle " + std::to_string(t) + " says it is of " + self);
        break;
      }
      auto o = blockOf.find(other);
      if (o != blockOf.end())
        ++facing[o->second];
      else if (other != e.Background)
      {
        fail("block '" + name + "': triangle " + std::to_string(t) + " faces " + other +
          ", neither a block nor the background");
        break;
      }
    }
    for (const auto& f : facing)
    {
      const auto s = mmcheck::CompareTriangles(keys[b], keys[f.first]);
      if (s.Opposite != f.second)
        fail("interface '" + name + "'/'" + BlockName(mb, f.first) +
          "': " + std::to_string(f.second) + " triangles face it, " + std::to_string(s.Opposite) +
          " are shared reversed");
    }
  }
  return bad;
}

/// The flow's motion: same blocks and connectivity (but for voxel faces that took their other
/// diagonal), displacement <= bound, no normal flipped.
inline std::vector<std::string> CheckFlowMotion(
  vtkMultiBlockDataSet* before, vtkMultiBlockDataSet* after, double bound)
{
  std::vector<std::string> bad;
  if (!before || !after || before->GetNumberOfBlocks() != after->GetNumberOfBlocks())
  {
    bad.push_back("the flow changed the number of blocks");
    return bad;
  }
  for (unsigned b = 0; b < after->GetNumberOfBlocks() && bad.size() < 20; ++b)
  {
    Mesh m0, m1;
    if (!ExtractTriangles(vtkPolyData::SafeDownCast(before->GetBlock(b)), m0) ||
      !ExtractTriangles(vtkPolyData::SafeDownCast(after->GetBlock(b)), m1))
    {
      bad.push_back("block " + std::to_string(b) + ": not triangles");
      continue;
    }
    const std::string flips = DiagonalFlipsOnly(m0, m1);
    if (!flips.empty())
    {
      bad.push_back("block " + std::to_string(b) + ": " + flips);
      continue;
    }
    double worst = 0;
    for (std::size_t p = 0; p < m1.NumberOfPoints(); ++p)
    {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += std::pow(m1.Points[3 * p + a] - m0.Points[3 * p + a], 2);
      worst = std::max(worst, std::sqrt(d2));
    }
    if (worst > bound * (1 + 1e-9))
      bad.push_back("block " + std::to_string(b) + ": a vertex moved " + std::to_string(worst) +
        " > " + std::to_string(bound));
    std::int64_t flipped = 0;
    for (std::size_t t = 0; t < m1.NumberOfTriangles(); ++t)
    {
      double n[2][3];
      for (int w = 0; w < 2; ++w)
      {
        const Mesh& m = w ? m1 : m0;
        const double* a = &m.Points[3 * m.Triangles[3 * t]];
        const double* c1 = &m.Points[3 * m.Triangles[3 * t + 1]];
        const double* c2 = &m.Points[3 * m.Triangles[3 * t + 2]];
        const double u[3] = { c1[0] - a[0], c1[1] - a[1], c1[2] - a[2] };
        const double v[3] = { c2[0] - a[0], c2[1] - a[1], c2[2] - a[2] };
        n[w][0] = u[1] * v[2] - u[2] * v[1];
        n[w][1] = u[2] * v[0] - u[0] * v[2];
        n[w][2] = u[0] * v[1] - u[1] * v[0];
      }
      flipped += !(n[0][0] * n[1][0] + n[0][1] * n[1][1] + n[0][2] * n[1][2] > 0);
    }
    if (flipped)
      bad.push_back("block " + std::to_string(b) + ": " + std::to_string(flipped) +
        " triangles folded over (normal against its start)");
  }
  return bad;
}

/// All blocks' triangles, for CountIntersections.
inline std::vector<Mesh> MeshesOf(vtkMultiBlockDataSet* mb)
{
  std::vector<Mesh> out(mb ? mb->GetNumberOfBlocks() : 0);
  for (unsigned b = 0; b < out.size(); ++b)
    ExtractTriangles(vtkPolyData::SafeDownCast(mb->GetBlock(b)), out[b]);
  return out;
}

/**
 * The tiny-region guarantee on compact ids (x fastest, `background` the outside's id):
 * 6-connected regions, background voxels on the image border joined into one region through the
 * outside (which is background). A region with fewer than `minimumSize` voxels is allowed only
 * when it is the whole image, the background's outside region, or strictly larger than every
 * other region of its label (the label's kept largest). Returns the violations.
 */
inline std::vector<std::string> CheckRegionRule(
  const std::int32_t* ids, const int dims[3], std::int32_t background, std::int64_t minimumSize)
{
  std::vector<std::string> bad;
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  const std::int64_t n = static_cast<std::int64_t>(nx) * ny * nz;
  if (n <= 0 || minimumSize <= 1)
    return bad;
  std::vector<std::int32_t> region(static_cast<std::size_t>(n), -1);
  std::vector<std::int64_t> size;
  std::vector<std::int32_t> labelOf;
  std::vector<std::int64_t> queue;
  auto coords = [&](std::int64_t v, int& i, int& j, int& k)
  {
    i = static_cast<int>(v % nx);
    j = static_cast<int>((v / nx) % ny);
    k = static_cast<int>(v / (static_cast<std::int64_t>(nx) * ny));
  };
  auto border = [&](std::int64_t v)
  {
    int i, j, k;
    coords(v, i, j, k);
    return i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
  };
  std::int32_t outsideRegion = -1;
  for (std::int64_t v0 = 0; v0 < n; ++v0)
  {
    if (region[v0] >= 0)
      continue;
    const std::int32_t l = ids[v0];
    const std::int32_t r = static_cast<std::int32_t>(size.size());
    const bool outside = l == background && border(v0);
    if (outside && outsideRegion >= 0)
      continue; // reached from the first border background voxel below
    queue.assign(1, v0);
    region[v0] = r;
    if (outside)
    {
      // Seed every border background voxel: they are one region through the outside.
      outsideRegion = r;
      for (std::int64_t v = v0 + 1; v < n; ++v)
        if (ids[v] == background && region[v] < 0 && border(v))
        {
          region[v] = r;
          queue.push_back(v);
        }
    }
    Grow6(ids, dims, l, queue, region, std::int32_t(-1), r, [](std::int64_t) { return true; });
    size.push_back(static_cast<std::int64_t>(queue.size()));
    labelOf.push_back(l);
  }
  if (size.size() == 1)
    return bad;
  // Largest and second largest region size per label.
  std::map<std::int32_t, std::pair<std::int64_t, std::int64_t>> top;
  for (std::size_t r = 0; r < size.size(); ++r)
  {
    auto& t = top[labelOf[r]];
    if (size[r] > t.first)
      t = { size[r], t.first };
    else if (size[r] > t.second)
      t.second = size[r];
  }
  for (std::size_t r = 0; r < size.size() && bad.size() < 10; ++r)
  {
    if (size[r] >= minimumSize || static_cast<std::int32_t>(r) == outsideRegion)
      continue;
    const auto& t = top[labelOf[r]];
    if (size[r] == t.first && t.second < t.first)
      continue; // the label's kept largest
    bad.push_back("label id " + std::to_string(labelOf[r]) + " has a region of " +
      std::to_string(size[r]) + " voxels (< " + std::to_string(minimumSize) +
      ") that is not its largest (largest " + std::to_string(t.first) + ")");
  }
  return bad;
}

/// Every label's voxel-face surface closed, 2-manifold, oriented (the outside is background).
inline std::vector<std::string> CheckManifoldVoxels(
  const std::int32_t* ids, const int dims[3], std::int32_t background)
{
  std::vector<std::string> bad;
  const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(ids, dims, background);
  for (const mmcheck::LabelSurface& l : r.Labels)
    if (!l.Surface.Ok() && bad.size() < 10)
    {
      std::ostringstream s;
      s << "label id " << l.Label << ": voxel surface not a manifold: " << l.Surface;
      bad.push_back(s.str());
    }
  return bad;
}

/// Violations as one text (for gtest messages).
inline std::string Joined(const std::vector<std::string>& v)
{
  std::string s;
  for (const std::string& x : v)
    s += "\n  " + x;
  return s;
}

} // namespace mmtest

#endif
