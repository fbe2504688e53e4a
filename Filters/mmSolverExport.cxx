// SPDX-License-Identifier: BSD-3-Clause
#include "mmSolverExport.h"

#include "Kernels/mmUnionFind.h"
#include "mmOutputFiles.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace
{
using Tri = std::array<long long, 3>;

/// Edges as keys of hash maps (lookups only: no iteration order is used).
struct PairHash
{
  std::size_t operator()(const std::pair<long long, long long>& p) const
  {
    const unsigned long long h = static_cast<unsigned long long>(p.first) * 0x9E3779B97F4A7C15ull ^
      (static_cast<unsigned long long>(p.second) + 0x7F4A7C159E3779B9ull);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

void Sub(const double* a, const double* b, double* o)
{
  o[0] = a[0] - b[0];
  o[1] = a[1] - b[1];
  o[2] = a[2] - b[2];
}
void Cross(const double* a, const double* b, double* o)
{
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}
double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// True when the segment p-q crosses triangle (a, b, c) (Moller-Trumbore, closed triangle).
bool SegmentHitsTriangle(
  const double* p, const double* q, const double* a, const double* b, const double* c)
{
  double d[3], e1[3], e2[3], h[3], s[3], qq[3];
  Sub(q, p, d);
  Sub(b, a, e1);
  Sub(c, a, e2);
  Cross(d, e2, h);
  const double det = Dot(e1, h);
  if (std::fabs(det) < 1e-300)
    return false;
  const double inv = 1.0 / det;
  Sub(p, a, s);
  const double u = inv * Dot(s, h);
  if (u < -1e-12 || u > 1 + 1e-12)
    return false;
  Cross(s, e1, qq);
  const double v = inv * Dot(d, qq);
  if (v < -1e-12 || u + v > 1 + 1e-12)
    return false;
  const double t = inv * Dot(e2, qq);
  return t >= -1e-12 && t <= 1 + 1e-12;
}

/// The triangles of one block with their vertices' GlobalIds and the labels on both sides.
struct BlockTriangles
{
  long long Label = 0;
  std::vector<Tri> Ids;            ///< GlobalIds, block orientation (outward)
  std::vector<long long> Other;    ///< label on the other side
  std::vector<double> Points;      ///< per point of the block
  std::vector<long long> PointIds; ///< GlobalIds per point of the block
  bool Closed = true;              ///< every edge in exactly two triangles
  bool Bounded = true;             ///< encloses a positive volume
};

bool ReadBlock(vtkPolyData* pd, BlockTriangles& out, std::string& error)
{
  vtkDataArray* gid = pd->GetPointData()->GetArray("GlobalIds");
  vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels");
  vtkDataArray* lab = pd->GetFieldData()->GetArray("Label");
  if (!gid || !bl || bl->GetNumberOfComponents() != 2 || !lab)
  {
    error = "a block lacks GlobalIds, BoundaryLabels or Label (not a vtkMultiMaterialPartition "
            "or vtkConstrainedGeometricFlow output)";
    return false;
  }
  out.Label = lab->GetVariantValue(0).ToTypeInt64();
  const vtkIdType np = pd->GetNumberOfPoints();
  out.Points.resize(3 * static_cast<std::size_t>(np));
  out.PointIds.resize(static_cast<std::size_t>(np));
  for (vtkIdType p = 0; p < np; ++p)
  {
    pd->GetPoint(p, &out.Points[3 * static_cast<std::size_t>(p)]);
    out.PointIds[static_cast<std::size_t>(p)] = gid->GetVariantValue(p).ToTypeInt64();
  }
  vtkCellArray* polys = pd->GetPolys();
  vtkIdType n;
  const vtkIdType* pts;
  vtkIdType cell = pd->GetNumberOfVerts() + pd->GetNumberOfLines();
  for (polys->InitTraversal(); polys->GetNextCell(n, pts); ++cell)
  {
    if (n != 3)
    {
      error = "a block has a polygon that is not a triangle";
      return false;
    }
    out.Ids.push_back({ out.PointIds[pts[0]], out.PointIds[pts[1]], out.PointIds[pts[2]] });
    // Exact for every integral label type (through double, labels above 2^53 would merge).
    out.Other.push_back(bl->GetVariantValue(2 * cell + 1).ToTypeInt64());
  }
  // Closed (every edge in two of its triangles)? An open block, such as the background's with
  // IncludeBackground (the image's outside counts as background), is no material region.
  std::unordered_map<std::pair<long long, long long>, int, PairHash> uses;
  for (const Tri& t : out.Ids)
    for (int e = 0; e < 3; ++e)
      ++uses[std::minmax(t[e], t[(e + 1) % 3])];
  out.Closed = true;
  for (const auto& u : uses)
    out.Closed = out.Closed && u.second == 2;
  // A closed block that encloses no volume (its triangles face inwards) is the unbounded
  // outside, e.g. the background around an object that does not touch the image border.
  double volume = 0;
  for (polys->InitTraversal(); polys->GetNextCell(n, pts);)
  {
    double a[3], b[3], c[3], bc[3];
    pd->GetPoint(pts[0], a);
    pd->GetPoint(pts[1], b);
    pd->GetPoint(pts[2], c);
    Cross(b, c, bc);
    volume += Dot(a, bc) / 6.0;
  }
  out.Bounded = volume > 0;
  return true;
}

/**
 * A point strictly on the inner side of the triangles `tris` of `cx` (inner = against their
 * normal when `side` is 1, along it when -1): a quarter of the inradius from the centre of one
 * of the 64 largest, certified when the segment from that centre crosses no other triangle.
 */
bool InsidePoint(
  const mmSolverComplex& cx, const std::vector<long long>& tris, double side, double* out)
{
  const double* P = cx.Points.data();
  std::vector<std::pair<double, long long>> byArea;
  for (const long long t : tris)
  {
    const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(t)];
    double e1[3], e2[3], n[3];
    Sub(P + 3 * v[1], P + 3 * v[0], e1);
    Sub(P + 3 * v[2], P + 3 * v[0], e2);
    Cross(e1, e2, n);
    byArea.emplace_back(-std::sqrt(Dot(n, n)), t);
  }
  std::sort(byArea.begin(), byArea.end());
  const std::size_t nt = cx.Triangles.size() / 3;
  for (std::size_t k = 0; k < byArea.size() && k < 64; ++k)
  {
    const long long t = byArea[k].second;
    const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(t)];
    const double *a = P + 3 * v[0], *b = P + 3 * v[1], *c = P + 3 * v[2];
    double e1[3], e2[3], e3[3], n[3];
    Sub(b, a, e1);
    Sub(c, a, e2);
    Sub(c, b, e3);
    Cross(e1, e2, n);
    const double area2 = std::sqrt(Dot(n, n));
    if (!(area2 > 0))
      continue;
    const double inradius =
      area2 / (std::sqrt(Dot(e1, e1)) + std::sqrt(Dot(e2, e2)) + std::sqrt(Dot(e3, e3)));
    const double step = 0.25 * inradius / area2 * side;
    const double centre[3] = { (a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
      (a[2] + b[2] + c[2]) / 3 };
    const double point[3] = { centre[0] - step * n[0], centre[1] - step * n[1],
      centre[2] - step * n[2] };
    bool clear = true;
    double lo[3], hi[3]; // the segment's box: triangles apart from it cannot cross it
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(centre[a], point[a]);
      hi[a] = std::max(centre[a], point[a]);
    }
    for (std::size_t u = 0; u < nt && clear; ++u)
    {
      if (static_cast<long long>(u) == t)
        continue;
      const long long* w = &cx.Triangles[3 * u];
      const double *p0 = P + 3 * w[0], *p1 = P + 3 * w[1], *p2 = P + 3 * w[2];
      bool apart = false;
      for (int a = 0; a < 3 && !apart; ++a)
        apart =
          std::max({ p0[a], p1[a], p2[a] }) < lo[a] || std::min({ p0[a], p1[a], p2[a] }) > hi[a];
      clear = apart || !SegmentHitsTriangle(centre, point, p0, p1, p2);
    }
    if (clear)
    {
      std::copy(point, point + 3, out);
      return true;
    }
  }
  return false;
}

/// The signed volume of the tetrahedron of triangle `t` of `cx` and the origin.
double TriangleVolume(const mmSolverComplex& cx, long long t)
{
  const double* P = cx.Points.data();
  const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(t)];
  double bc[3];
  Cross(P + 3 * v[1], P + 3 * v[2], bc);
  return Dot(P + 3 * v[0], bc) / 6.0;
}

/**
 * The components of the triangles `tris` of `cx` joined through shared edges: per triangle,
 * its component, numbered in the order of their first triangle. `count` gets their number.
 */
std::vector<int> EdgeComponents(
  const mmSolverComplex& cx, const std::vector<long long>& tris, int& count)
{
  mm::UnionFind<std::int64_t> uf;
  uf.Reset(tris.size());
  std::unordered_map<std::pair<long long, long long>, long long, PairHash> edgeOwner;
  for (std::size_t k = 0; k < tris.size(); ++k)
  {
    const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(tris[k])];
    for (int e = 0; e < 3; ++e)
    {
      auto ins = edgeOwner.emplace(std::minmax(v[e], v[(e + 1) % 3]), static_cast<long long>(k));
      if (!ins.second)
        uf.Unite(static_cast<std::int64_t>(k), static_cast<std::int64_t>(ins.first->second));
    }
  }
  // A root is its component's smallest index, so a root's number is given at its first triangle.
  std::vector<int> component(tris.size()), number(tris.size(), -1);
  count = 0;
  for (std::size_t k = 0; k < tris.size(); ++k)
  {
    const std::size_t root = static_cast<std::size_t>(uf.Find(static_cast<std::int64_t>(k)));
    if (number[root] < 0)
      number[root] = count++;
    component[k] = number[root];
  }
  return component;
}

std::string LabelText(long long l)
{
  return std::to_string(l);
}
} // namespace

bool mmBuildSolverComplex(vtkMultiBlockDataSet* meshes, mmSolverComplex& cx, std::string& error)
{
  cx = mmSolverComplex();
  if (!meshes)
  {
    error = "no meshes";
    return false;
  }
  std::vector<BlockTriangles> blocks;
  for (unsigned int b = 0; b < meshes->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(meshes->GetBlock(b));
    if (!pd || pd->GetNumberOfPolys() == 0)
      continue;
    BlockTriangles one;
    if (!ReadBlock(pd, one, error))
      return false;
    if (one.Closed && one.Bounded)
      blocks.push_back(std::move(one));
  }
  if (blocks.empty())
  {
    error = "no closed material mesh in the input (an empty volume, or not the blocks of "
            "vtkMultiMaterialPartition / vtkConstrainedGeometricFlow)";
    return false;
  }
  std::set<long long> meshed;
  for (const BlockTriangles& b : blocks)
    meshed.insert(b.Label);
  // Vertices: one per GlobalId, in the order of the ids.
  std::map<long long, long long> vertexOf;
  for (const BlockTriangles& b : blocks)
    for (const long long id : b.PointIds)
      vertexOf.emplace(id, 0);
  {
    long long next = 0;
    for (auto& v : vertexOf)
      v.second = next++;
    cx.Points.assign(3 * vertexOf.size(), 0.0);
    for (const BlockTriangles& b : blocks)
      for (std::size_t p = 0; p < b.PointIds.size(); ++p)
      {
        const long long v = vertexOf[b.PointIds[p]];
        std::copy(&b.Points[3 * p], &b.Points[3 * p] + 3, &cx.Points[3 * v]);
      }
  }
  // Triangles: once each, oriented out of the first label of the pair.
  std::map<std::pair<long long, long long>, int> patchOf;
  std::map<Tri, long long> triangleOf;             // sorted vertex triple -> triangle
  std::vector<std::array<long long, 2>> sideBlock; // per triangle: block on first / second side
  for (std::size_t bi = 0; bi < blocks.size(); ++bi)
  {
    const BlockTriangles& b = blocks[bi];
    for (std::size_t t = 0; t < b.Ids.size(); ++t)
    {
      const long long other = b.Other[t];
      const bool otherMeshed = meshed.count(other) != 0;
      // The pair: (smaller, larger) when both sides are meshed, else (material, unmeshed).
      const std::pair<long long, long long> pair = otherMeshed
        ? std::make_pair(std::min(b.Label, other), std::max(b.Label, other))
        : std::make_pair(b.Label, other);
      Tri v = { vertexOf[b.Ids[t][0]], vertexOf[b.Ids[t][1]], vertexOf[b.Ids[t][2]] };
      Tri key = v;
      std::sort(key.begin(), key.end());
      const bool first = pair.first == b.Label;
      auto found = triangleOf.find(key);
      if (found == triangleOf.end())
      {
        const long long index = static_cast<long long>(cx.Patch.size());
        triangleOf.emplace(key, index);
        if (!first)
          std::swap(v[1], v[2]); // oriented out of the pair's first material
        cx.Triangles.insert(cx.Triangles.end(), v.begin(), v.end());
        auto p = patchOf.emplace(pair, static_cast<int>(patchOf.size()));
        cx.Patch.push_back(p.first->second);
        sideBlock.push_back({ -1, -1 });
        found = triangleOf.find(key);
      }
      sideBlock[static_cast<std::size_t>(found->second)][first ? 0 : 1] =
        static_cast<long long>(bi);
    }
  }
  // Patch numbers in the order of their pairs.
  {
    std::vector<int> renumber(patchOf.size());
    int next = 0;
    for (auto& p : patchOf)
    {
      renumber[static_cast<std::size_t>(p.second)] = next++;
      cx.Patches.push_back(p.first);
    }
    for (int& p : cx.Patch)
      p = renumber[static_cast<std::size_t>(p)];
  }
  const std::size_t nt = cx.Patch.size();
  // Regions: connected components of each material (triangles joined through shared edges).
  std::vector<std::vector<long long>> trianglesOfBlock(blocks.size());
  for (std::size_t t = 0; t < nt; ++t)
    for (int s = 0; s < 2; ++s)
      if (sideBlock[t][s] >= 0)
        trianglesOfBlock[static_cast<std::size_t>(sideBlock[t][s])].push_back(
          static_cast<long long>(t));
  std::vector<std::array<int, 2>> regionOf(nt, { -1, -1 });
  for (std::size_t bi = 0; bi < blocks.size(); ++bi)
  {
    const std::vector<long long>& tris = trianglesOfBlock[bi];
    int shells = 0;
    const std::vector<int> shellOf = EdgeComponents(cx, tris, shells);
    const int first = static_cast<int>(cx.Regions.size());
    mmSolverComplex::Region r;
    r.Label = blocks[bi].Label;
    cx.Regions.resize(cx.Regions.size() + static_cast<std::size_t>(shells), r);
    for (std::size_t k = 0; k < tris.size(); ++k)
    {
      const std::size_t t = static_cast<std::size_t>(tris[k]);
      regionOf[t][sideBlock[t][0] == static_cast<long long>(bi) ? 0 : 1] = first + shellOf[k];
    }
  }
  // So far one "region" per closed surface component (shell) of each material. A material's
  // volume component is bounded by one outer shell (positive enclosed volume) and the shells of
  // its cavities (negative): attach each cavity to the smallest outer shell of the same
  // material that contains it (ray parity).
  {
    const std::size_t nshell = cx.Regions.size();
    std::vector<std::vector<long long>> trianglesOfShell(nshell);
    std::vector<std::vector<int>> sideOfShell(nshell);
    for (std::size_t t = 0; t < nt; ++t)
      for (int s = 0; s < 2; ++s)
        if (regionOf[t][s] >= 0)
        {
          trianglesOfShell[static_cast<std::size_t>(regionOf[t][s])].push_back(
            static_cast<long long>(t));
          sideOfShell[static_cast<std::size_t>(regionOf[t][s])].push_back(s);
        }
    const double* X = cx.Points.data();
    std::vector<double> shellVolume(nshell, 0.0);
    for (std::size_t r = 0; r < nshell; ++r)
      for (std::size_t k = 0; k < trianglesOfShell[r].size(); ++k)
        shellVolume[r] +=
          (sideOfShell[r][k] == 0 ? 1 : -1) * TriangleVolume(cx, trianglesOfShell[r][k]);
    // Parity of the crossings of a ray from `q` in a fixed, generic direction with a shell.
    auto inside = [&](const double* q, std::size_t shell)
    {
      const double far[3] = { q[0] + 1.0e7 * 0.5773502691896258, q[1] + 1.0e7 * 0.6123724356957945,
        q[2] + 1.0e7 * 0.5400617248673217 };
      int crossings = 0;
      for (const long long t : trianglesOfShell[shell])
      {
        const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(t)];
        crossings += SegmentHitsTriangle(q, far, X + 3 * v[0], X + 3 * v[1], X + 3 * v[2]) ? 1 : 0;
      }
      return crossings % 2 == 1;
    };
    std::vector<int> regionOfShell(nshell, -1);
    std::vector<mmSolverComplex::Region> regions;
    for (std::size_t r = 0; r < nshell; ++r)
      if (shellVolume[r] > 0)
      {
        regionOfShell[r] = static_cast<int>(regions.size());
        regions.push_back(cx.Regions[r]);
      }
    for (std::size_t r = 0; r < nshell; ++r)
    {
      if (shellVolume[r] > 0)
        continue;
      // A vertex of the cavity's shell: inside its container, on no other shell of the material
      // (the shells of one material are disjoint).
      const long long* v = &cx.Triangles[3 * static_cast<std::size_t>(trianglesOfShell[r][0])];
      const double* q = X + 3 * v[0];
      int best = -1;
      for (std::size_t o = 0; o < nshell; ++o)
        if (shellVolume[o] > 0 && cx.Regions[o].Label == cx.Regions[r].Label &&
          (best < 0 || shellVolume[o] < shellVolume[static_cast<std::size_t>(best)]) &&
          inside(q, o))
          best = static_cast<int>(o);
      if (best < 0)
      {
        error = "a cavity of material " + LabelText(cx.Regions[r].Label) +
          " lies in none of its outer surfaces";
        return false;
      }
      regionOfShell[r] = regionOfShell[static_cast<std::size_t>(best)];
    }
    for (auto& sides : regionOf)
      for (int& g : sides)
        if (g >= 0)
          g = regionOfShell[static_cast<std::size_t>(g)];
    cx.Regions = regions;
  }
  // Per region: the enclosed volume and an inside point, certified by a segment test.
  std::vector<std::vector<long long>> trianglesOfRegion(cx.Regions.size());
  for (std::size_t t = 0; t < nt; ++t)
    for (int s = 0; s < 2; ++s)
      if (regionOf[t][s] >= 0)
        trianglesOfRegion[static_cast<std::size_t>(regionOf[t][s])].push_back(
          static_cast<long long>(t));
  for (std::size_t r = 0; r < cx.Regions.size(); ++r)
  {
    mmSolverComplex::Region& region = cx.Regions[r];
    double volume = 0;
    for (const long long t : trianglesOfRegion[r])
      volume += (regionOf[static_cast<std::size_t>(t)][0] == static_cast<int>(r) ? 1 : -1) *
        TriangleVolume(cx, t);
    region.Volume = volume;
    // Triangles whose first side is this region point out of it: step against their normal.
    std::vector<long long> outward, inward;
    for (const long long t : trianglesOfRegion[r])
      (regionOf[static_cast<std::size_t>(t)][0] == static_cast<int>(r) ? outward : inward)
        .push_back(t);
    const bool placed =
      InsidePoint(cx, outward, 1.0, region.Point) || InsidePoint(cx, inward, -1.0, region.Point);
    if (!placed)
    {
      error = "no inside point found for a component of material " + LabelText(region.Label);
      return false;
    }
  }
  // Holes: the shells of the unmeshed side (triangles whose second side has no region) that
  // enclose it (negative volume: their triangles point into the region they enclose).
  {
    std::vector<long long> open;
    for (std::size_t t = 0; t < nt; ++t)
      if (regionOf[t][1] < 0)
        open.push_back(static_cast<long long>(t));
    int count = 0;
    const std::vector<int> shellOf = EdgeComponents(cx, open, count);
    std::vector<std::vector<long long>> shells(static_cast<std::size_t>(count));
    for (std::size_t k = 0; k < open.size(); ++k)
      shells[static_cast<std::size_t>(shellOf[k])].push_back(open[k]);
    for (const std::vector<long long>& shell : shells)
    {
      double volume = 0;
      for (const long long t : shell)
        volume += TriangleVolume(cx, t);
      if (volume >= 0)
        continue; // the outer skin (or an island's): not a cavity
      double point[3];
      if (!InsidePoint(cx, shell, -1.0, point))
      {
        error = "no point found inside a cavity of the background";
        return false;
      }
      cx.Holes.push_back({ point[0], point[1], point[2] });
    }
  }
  // Surface pieces: the triangles of one patch between the same two regions.
  std::map<std::array<int, 3>, int> pieceOf;
  cx.Piece.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const std::array<int, 3> key = { cx.Patch[t], regionOf[t][0], regionOf[t][1] };
    auto ins = pieceOf.emplace(key, static_cast<int>(cx.Pieces.size()));
    if (ins.second)
    {
      mmSolverComplex::SurfacePiece s;
      s.Patch = key[0];
      s.Region[0] = key[1];
      s.Region[1] = key[2];
      cx.Pieces.push_back(s);
    }
    cx.Piece[t] = ins.first->second;
  }
  return true;
}

namespace
{
struct SolverFormat
{
  const char* Name;
  std::string (*Text)(const mmSolverComplex& cx);
};

std::string PatchTable(const mmSolverComplex& cx, const char* comment)
{
  std::ostringstream s;
  s << comment << " MultiMaterialMeshing: the conforming multi-material complex\n"
    << comment << " patch numbers (facet markers / references): patch = first|second label; "
    << "triangles point out of the first\n";
  for (std::size_t p = 0; p < cx.Patches.size(); ++p)
    s << comment << " patch " << p + 1 << " = " << cx.Patches[p].first << "|"
      << cx.Patches[p].second << "\n";
  return s.str();
}

void Nodes(std::ostringstream& s, const mmSolverComplex& cx, bool withIndex, const char* tail)
{
  char buf[128];
  for (std::size_t v = 0; v < cx.Points.size() / 3; ++v)
  {
    if (withIndex)
      s << v + 1 << " ";
    std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g", cx.Points[3 * v], cx.Points[3 * v + 1],
      cx.Points[3 * v + 2]);
    s << buf << tail << "\n";
  }
}

std::string Regions(const mmSolverComplex& cx)
{
  std::ostringstream s;
  char buf[160];
  s << "# regions: index, a point inside, attribute = the material's label\n"
    << cx.Regions.size() << "\n";
  for (std::size_t r = 0; r < cx.Regions.size(); ++r)
  {
    std::snprintf(buf, sizeof(buf), "%zu %.17g %.17g %.17g %lld\n", r + 1, cx.Regions[r].Point[0],
      cx.Regions[r].Point[1], cx.Regions[r].Point[2], cx.Regions[r].Label);
    s << buf;
  }
  return s.str();
}

std::string Holes(const mmSolverComplex& cx)
{
  std::ostringstream s;
  char buf[160];
  s << "# holes: cavities of the background\n" << cx.Holes.size() << "\n";
  for (std::size_t h = 0; h < cx.Holes.size(); ++h)
  {
    std::snprintf(buf, sizeof(buf), "%zu %.17g %.17g %.17g\n", h + 1, cx.Holes[h][0],
      cx.Holes[h][1], cx.Holes[h][2]);
    s << buf;
  }
  return s.str();
}

/// TetGen's .smesh (`poly` false) or .poly: the same nodes, facets, holes and regions; a .poly
/// facet is a polygon list of one triangle.
std::string TetGenText(const mmSolverComplex& cx, bool poly)
{
  std::ostringstream s;
  s << PatchTable(cx, "#");
  s << "# nodes\n" << cx.Points.size() / 3 << " 3 0 0\n";
  Nodes(s, cx, true, "");
  s << "# facets, with markers\n" << cx.Patch.size() << " 1\n";
  for (std::size_t t = 0; t < cx.Patch.size(); ++t)
  {
    const std::string corners = std::to_string(cx.Triangles[3 * t] + 1) + " " +
      std::to_string(cx.Triangles[3 * t + 1] + 1) + " " +
      std::to_string(cx.Triangles[3 * t + 2] + 1);
    if (poly)
      s << "1 0 " << cx.Patch[t] + 1 << "\n3 " << corners << "\n";
    else
      s << "3 " << corners << " " << cx.Patch[t] + 1 << "\n";
  }
  s << Holes(cx) << Regions(cx);
  return s.str();
}

std::string Smesh(const mmSolverComplex& cx)
{
  return TetGenText(cx, false);
}

std::string Poly(const mmSolverComplex& cx)
{
  return TetGenText(cx, true);
}

std::string Medit(const mmSolverComplex& cx)
{
  std::ostringstream s;
  s << PatchTable(cx, "#");
  s << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << cx.Points.size() / 3 << "\n";
  Nodes(s, cx, false, " 0");
  s << "Triangles\n" << cx.Patch.size() << "\n";
  for (std::size_t t = 0; t < cx.Patch.size(); ++t)
    s << cx.Triangles[3 * t] + 1 << " " << cx.Triangles[3 * t + 1] + 1 << " "
      << cx.Triangles[3 * t + 2] + 1 << " " << cx.Patch[t] + 1 << "\n";
  s << "End\n";
  return s.str();
}

/// The Gmsh 4.1 file; `volumes` false: the surfaces only (the volumes are then a .geo's).
std::string MshText(const mmSolverComplex& cx, bool volumes)
{
  // Physical tags: surfaces 1..P (patches), volumes P+1.. (one per material label).
  std::map<long long, int> volumeTag;
  for (const auto& r : cx.Regions)
    volumeTag.emplace(r.Label, 0);
  {
    int next = static_cast<int>(cx.Patches.size()) + 1;
    for (auto& v : volumeTag)
      v.second = next++;
  }
  std::ostringstream s;
  s << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  s << "$PhysicalNames\n" << cx.Patches.size() + (volumes ? volumeTag.size() : 0) << "\n";
  for (std::size_t p = 0; p < cx.Patches.size(); ++p)
    s << "2 " << p + 1 << " \"" << cx.Patches[p].first << "|" << cx.Patches[p].second << "\"\n";
  for (const auto& v : volumeTag)
    if (volumes)
      s << "3 " << v.second << " \"" << v.first << "\"\n";
  s << "$EndPhysicalNames\n";
  // Bounding boxes of the surface pieces and regions.
  const std::size_t ns = cx.Pieces.size(), nr = volumes ? cx.Regions.size() : 0;
  std::vector<std::array<double, 6>> box(
    ns + cx.Regions.size(), { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 });
  std::vector<std::vector<long long>> trianglesOfPiece(ns);
  for (std::size_t t = 0; t < cx.Piece.size(); ++t)
    trianglesOfPiece[static_cast<std::size_t>(cx.Piece[t])].push_back(static_cast<long long>(t));
  auto grow = [&](std::size_t b, long long v)
  {
    for (int a = 0; a < 3; ++a)
    {
      box[b][a] = std::min(box[b][a], cx.Points[3 * v + a]);
      box[b][3 + a] = std::max(box[b][3 + a], cx.Points[3 * v + a]);
    }
  };
  std::vector<std::vector<int>> boundary(cx.Regions.size()); // signed surface tags per region
  for (std::size_t p = 0; p < ns; ++p)
  {
    for (const long long t : trianglesOfPiece[p])
      for (int k = 0; k < 3; ++k)
      {
        grow(p, cx.Triangles[3 * t + k]);
        for (int side = 0; side < 2; ++side)
          if (cx.Pieces[p].Region[side] >= 0)
            grow(ns + static_cast<std::size_t>(cx.Pieces[p].Region[side]), cx.Triangles[3 * t + k]);
      }
    for (int side = 0; side < 2; ++side)
      if (cx.Pieces[p].Region[side] >= 0)
        boundary[static_cast<std::size_t>(cx.Pieces[p].Region[side])].push_back(
          side == 0 ? static_cast<int>(p) + 1 : -(static_cast<int>(p) + 1));
  }
  char buf[200];
  s << "$Entities\n0 0 " << ns << " " << nr << "\n";
  for (std::size_t p = 0; p < ns; ++p)
  {
    std::snprintf(buf, sizeof(buf), "%zu %.17g %.17g %.17g %.17g %.17g %.17g 1 %d 0\n", p + 1,
      box[p][0], box[p][1], box[p][2], box[p][3], box[p][4], box[p][5], cx.Pieces[p].Patch + 1);
    s << buf;
  }
  for (std::size_t r = 0; r < nr; ++r)
  {
    const auto& b = box[ns + r];
    std::snprintf(buf, sizeof(buf), "%zu %.17g %.17g %.17g %.17g %.17g %.17g 1 %d %zu", r + 1, b[0],
      b[1], b[2], b[3], b[4], b[5], volumeTag[cx.Regions[r].Label], boundary[r].size());
    s << buf;
    for (const int tag : boundary[r])
      s << " " << tag;
    s << "\n";
  }
  s << "$EndEntities\n";
  // Nodes: each in the block of the first surface piece that uses it.
  const std::size_t nv = cx.Points.size() / 3;
  std::vector<int> owner(nv, -1);
  for (std::size_t p = 0; p < ns; ++p)
    for (const long long t : trianglesOfPiece[p])
      for (int k = 0; k < 3; ++k)
        if (owner[static_cast<std::size_t>(cx.Triangles[3 * t + k])] < 0)
          owner[static_cast<std::size_t>(cx.Triangles[3 * t + k])] = static_cast<int>(p);
  std::vector<std::vector<std::size_t>> nodesOfPiece(ns);
  for (std::size_t v = 0; v < nv; ++v)
    if (owner[v] >= 0)
      nodesOfPiece[static_cast<std::size_t>(owner[v])].push_back(v);
  std::size_t blocksWithNodes = 0;
  for (const auto& n : nodesOfPiece)
    blocksWithNodes += n.empty() ? 0 : 1;
  s << "$Nodes\n" << blocksWithNodes << " " << nv << " 1 " << nv << "\n";
  for (std::size_t p = 0; p < ns; ++p)
  {
    if (nodesOfPiece[p].empty())
      continue;
    s << "2 " << p + 1 << " 0 " << nodesOfPiece[p].size() << "\n";
    for (const std::size_t v : nodesOfPiece[p])
      s << v + 1 << "\n";
    for (const std::size_t v : nodesOfPiece[p])
    {
      std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g\n", cx.Points[3 * v], cx.Points[3 * v + 1],
        cx.Points[3 * v + 2]);
      s << buf;
    }
  }
  s << "$EndNodes\n";
  s << "$Elements\n" << ns << " " << cx.Piece.size() << " 1 " << cx.Piece.size() << "\n";
  std::size_t element = 1;
  for (std::size_t p = 0; p < ns; ++p)
  {
    s << "2 " << p + 1 << " 2 " << trianglesOfPiece[p].size() << "\n";
    for (const long long t : trianglesOfPiece[p])
      s << element++ << " " << cx.Triangles[3 * t] + 1 << " " << cx.Triangles[3 * t + 1] + 1 << " "
        << cx.Triangles[3 * t + 2] + 1 << "\n";
  }
  s << "$EndElements\n";
  return s.str();
}

std::string Msh(const mmSolverComplex& cx)
{
  return MshText(cx, true);
}

/// The surface pieces bounding each region, as signed tags (Gmsh's surface loops).
std::vector<std::vector<int>> RegionBoundaries(const mmSolverComplex& cx)
{
  std::vector<std::vector<int>> boundary(cx.Regions.size());
  for (std::size_t p = 0; p < cx.Pieces.size(); ++p)
    for (int side = 0; side < 2; ++side)
      if (cx.Pieces[p].Region[side] >= 0)
        boundary[static_cast<std::size_t>(cx.Pieces[p].Region[side])].push_back(
          side == 0 ? static_cast<int>(p) + 1 : -(static_cast<int>(p) + 1));
  return boundary;
}

/// The Gmsh script of the `geo` format: merges `surfaces` (MshText without volumes) and defines
/// one volume per region and the physical volumes, so that `gmsh -3 FILE.geo` meshes them.
std::string GeoText(const mmSolverComplex& cx, const std::string& surfaces)
{
  std::ostringstream s;
  s << "// MultiMaterialMeshing: the conforming multi-material complex for Gmsh.\n"
    << "// gmsh -3 THIS.geo: one tetrahedral volume per material component, physical volumes\n"
    << "// named by label, physical surfaces per patch (\"first|second\" label) from the .msh.\n"
    << "Merge \"" << surfaces << "\";\n";
  const std::vector<std::vector<int>> boundary = RegionBoundaries(cx);
  std::map<long long, std::vector<std::size_t>> regionsOf;
  for (std::size_t r = 0; r < cx.Regions.size(); ++r)
  {
    regionsOf[cx.Regions[r].Label].push_back(r);
    s << "Surface Loop(" << r + 1 << ") = {";
    for (std::size_t k = 0; k < boundary[r].size(); ++k)
      s << (k ? ", " : "") << std::abs(boundary[r][k]);
    s << "};\nVolume(" << r + 1 << ") = {" << r + 1 << "};\n";
  }
  int tag = static_cast<int>(cx.Patches.size()) + 1;
  for (const auto& m : regionsOf)
  {
    s << "Physical Volume(\"" << m.first << "\", " << tag++ << ") = {";
    for (std::size_t k = 0; k < m.second.size(); ++k)
      s << (k ? ", " : "") << m.second[k] + 1;
    s << "};\n";
  }
  return s.str();
}

const SolverFormat SolverFormats[] = {
  { "smesh", Smesh },
  { "poly", Poly },
  { "msh", Msh },
  { "geo", nullptr }, // two files: written by mmWriteSolverComplex
  { "mesh", Medit },
};

const SolverFormat* FindSolverFormat(const std::string& name)
{
  for (const auto& f : SolverFormats)
    if (name == f.Name)
      return &f;
  return nullptr;
}
} // namespace

bool mmIsSolverFormat(const std::string& format)
{
  return FindSolverFormat(format) != nullptr;
}

std::string mmSolverFormatList()
{
  return "smesh, poly, msh, geo or mesh";
}

bool mmWriteSolverComplex(vtkMultiBlockDataSet* meshes, const std::string& file,
  const std::string& format, mmOutputFiles& files, std::string& error)
{
  const SolverFormat* f = FindSolverFormat(format);
  if (!f)
  {
    error = "the whole-complex format must be " + mmSolverFormatList();
    return false;
  }
  mmSolverComplex cx;
  if (!mmBuildSolverComplex(meshes, cx, error))
    return false;
  if (!f->Text)
  {
    // geo: FILE.geo and its surfaces, FILE-surfaces.msh beside it.
    std::string stem = file;
    if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".geo") == 0)
      stem.resize(stem.size() - 4);
    const std::string surfaces = stem + "-surfaces.msh";
    const std::size_t slash = surfaces.rfind('/');
    const std::string base = slash == std::string::npos ? surfaces : surfaces.substr(slash + 1);
    return files.Write(surfaces, MshText(cx, false), error) &&
      files.Write(file, GeoText(cx, base), error);
  }
  return files.Write(file, f->Text(cx), error);
}
