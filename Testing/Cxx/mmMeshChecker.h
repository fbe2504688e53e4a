// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmMeshChecker.h
 * @brief Test-side topology checks, independent of the project's detection and complex code.
 *
 * Header-only, plain C++. Nothing here includes a project header: the tests compare the
 * project's answers with these, so they must not share code.
 *
 * - CheckPolygons: the topological core for closed polygon surfaces given as vertex ids: edges
 *   used once (boundary), more than twice (non-manifold), twice in the same direction
 *   (orientation), vertices whose link (the graph of the polygons around the vertex: one arc per
 *   polygon corner, between the corner's two neighbours) is not one cycle, and V, E, F per
 *   connected component.
 * - CheckVoxelSurfaces: for every label of a label volume (the outside counting as background),
 *   its voxel-face surface (one quad per face between the label and another label, oriented
 *   outward) through CheckPolygons.
 * - CheckTriangleMesh: one triangle mesh trusting only geometry: points are identified by their
 *   bit-identical coordinates (not by index), then CheckPolygons, plus the signed volume.
 * - Triangle keys: triangles as coordinate triples (bit-identical), to compare meshes exactly.
 */
#ifndef mmMeshChecker_h
#define mmMeshChecker_h

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <numeric>
#include <ostream>
#include <tuple>
#include <utility>
#include <vector>

namespace mmcheck
{

//------------------------------------------------------------------------------ core
/// Vertices, edges and faces of one connected component (polygons joined through vertices).
struct ComponentTopology
{
  std::int64_t Vertices = 0;
  std::int64_t Edges = 0;
  std::int64_t Faces = 0;
  std::int64_t Euler() const { return Vertices - Edges + Faces; }
  bool operator<(const ComponentTopology& o) const
  {
    return std::tie(Vertices, Edges, Faces) < std::tie(o.Vertices, o.Edges, o.Faces);
  }
  bool operator==(const ComponentTopology& o) const
  {
    return Vertices == o.Vertices && Edges == o.Edges && Faces == o.Faces;
  }
};

inline std::ostream& operator<<(std::ostream& os, const ComponentTopology& c)
{
  return os << "{V " << c.Vertices << " E " << c.Edges << " F " << c.Faces << " chi " << c.Euler()
            << "}";
}

struct SurfaceReport
{
  std::int64_t Faces = 0;
  std::int64_t Vertices = 0;
  std::int64_t Edges = 0;
  std::int64_t BoundaryEdges = 0;            ///< Used by one face.
  std::int64_t NonManifoldEdges = 0;         ///< Used by more than two faces.
  std::int64_t NonManifoldVertices = 0;      ///< Link is not a single cycle.
  std::int64_t OrientationErrors = 0;        ///< Edges used by two faces in the same direction
                                             ///< (edges with more than two faces are not judged).
  std::int64_t DegenerateFaces = 0;          ///< A vertex repeated in a face.
  std::vector<ComponentTopology> Components; ///< Sorted.

  std::int64_t Euler() const { return Vertices - Edges + Faces; }
  /// Closed, 2-manifold, consistently oriented, no degenerate face.
  bool Ok() const
  {
    return BoundaryEdges == 0 && NonManifoldEdges == 0 && NonManifoldVertices == 0 &&
      OrientationErrors == 0 && DegenerateFaces == 0;
  }
};

inline std::ostream& operator<<(std::ostream& os, const SurfaceReport& r)
{
  return os << "faces " << r.Faces << " vertices " << r.Vertices << " edges " << r.Edges
            << " boundary " << r.BoundaryEdges << " nm-edges " << r.NonManifoldEdges
            << " nm-vertices " << r.NonManifoldVertices << " orientation " << r.OrientationErrors
            << " degenerate " << r.DegenerateFaces << " components " << r.Components.size();
}

namespace detail
{
struct UnionFind
{
  std::vector<std::int64_t> P;
  UnionFind() = default;
  explicit UnionFind(std::size_t n) { this->Reset(n); }
  /// n singletons; keeps the storage (no allocation once large enough).
  void Reset(std::size_t n)
  {
    P.resize(n);
    std::iota(P.begin(), P.end(), 0);
  }
  std::int64_t Find(std::int64_t x)
  {
    while (P[x] != x)
    {
      P[x] = P[P[x]];
      x = P[x];
    }
    return x;
  }
  void Unite(std::int64_t a, std::int64_t b)
  {
    a = Find(a);
    b = Find(b);
    if (a != b)
      P[std::max(a, b)] = std::min(a, b);
  }
};
} // namespace detail

/**
 * Check a set of polygons with `k` vertices each (ids[k * p + c], any int64 vertex ids, corners
 * in orientation order). When given, `badVertices` receives the ids of non-manifold vertices and
 * `badEdges` the (min, max) id pairs of edges used more than twice.
 */
inline SurfaceReport CheckPolygons(const std::int64_t* ids, std::size_t numPolygons, int k,
  std::vector<std::int64_t>* badVertices = nullptr,
  std::vector<std::pair<std::int64_t, std::int64_t>>* badEdges = nullptr)
{
  SurfaceReport r;
  r.Faces = static_cast<std::int64_t>(numPolygons);
  if (numPolygons == 0)
    return r;
  // Corners: (vertex, previous, next, polygon), sorted by vertex: vertex numbering and links.
  struct Corner
  {
    std::int64_t V, Prev, Next, Poly;
  };
  std::vector<Corner> corners;
  corners.reserve(numPolygons * k);
  for (std::size_t p = 0; p < numPolygons; ++p)
  {
    const std::int64_t* f = ids + k * p;
    bool degenerate = false;
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b)
        degenerate = degenerate || f[a] == f[b];
    r.DegenerateFaces += degenerate ? 1 : 0;
    for (int c = 0; c < k; ++c)
      corners.push_back(
        Corner{ f[c], f[(c + k - 1) % k], f[(c + 1) % k], static_cast<std::int64_t>(p) });
  }
  std::sort(corners.begin(), corners.end(),
    [](const Corner& a, const Corner& b) { return a.V < b.V || (a.V == b.V && a.Poly < b.Poly); });
  detail::UnionFind uf(numPolygons);
  std::vector<std::int64_t> nodes;
  std::vector<int> degree;
  detail::UnionFind link;
  for (std::size_t s = 0; s < corners.size();)
  {
    std::size_t e = s;
    while (e < corners.size() && corners[e].V == corners[s].V)
      ++e;
    ++r.Vertices;
    // Link graph on the neighbours.
    nodes.clear();
    for (std::size_t q = s; q < e; ++q)
    {
      nodes.push_back(corners[q].Prev);
      nodes.push_back(corners[q].Next);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    degree.assign(nodes.size(), 0);
    link.Reset(nodes.size());
    bool ok = true;
    for (std::size_t q = s; q < e; ++q)
    {
      const std::int64_t a =
        std::lower_bound(nodes.begin(), nodes.end(), corners[q].Prev) - nodes.begin();
      const std::int64_t b =
        std::lower_bound(nodes.begin(), nodes.end(), corners[q].Next) - nodes.begin();
      ok = ok && a != b;
      ++degree[a];
      ++degree[b];
      link.Unite(a, b);
      // Polygons sharing this vertex are in one component.
      uf.Unite(corners[s].Poly, corners[q].Poly);
    }
    for (std::size_t n = 0; n < nodes.size(); ++n)
      ok = ok && degree[n] == 2 && link.Find(static_cast<std::int64_t>(n)) == 0;
    if (!ok)
    {
      ++r.NonManifoldVertices;
      if (badVertices)
        badVertices->push_back(corners[s].V);
    }
    s = e;
  }
  // Edges: (min, max, forward?, polygon).
  struct Edge
  {
    std::int64_t A, B;
    int Forward;
    std::int64_t Poly;
  };
  std::vector<Edge> edges;
  edges.reserve(numPolygons * k);
  for (std::size_t p = 0; p < numPolygons; ++p)
  {
    const std::int64_t* f = ids + k * p;
    for (int c = 0; c < k; ++c)
    {
      const std::int64_t a = f[c], b = f[(c + 1) % k];
      edges.push_back(
        Edge{ std::min(a, b), std::max(a, b), a < b ? 1 : 0, static_cast<std::int64_t>(p) });
    }
  }
  std::sort(edges.begin(), edges.end(),
    [](const Edge& x, const Edge& y) { return x.A < y.A || (x.A == y.A && x.B < y.B); });
  // Components: roots of the polygon union-find, numbered in order.
  std::vector<std::int64_t> componentOf(numPolygons);
  std::vector<std::int64_t> rootToComponent(numPolygons, -1);
  std::int64_t numComponents = 0;
  for (std::size_t p = 0; p < numPolygons; ++p)
  {
    const std::int64_t root = uf.Find(static_cast<std::int64_t>(p));
    if (rootToComponent[root] < 0)
      rootToComponent[root] = numComponents++;
    componentOf[p] = rootToComponent[root];
  }
  std::vector<ComponentTopology> comps(static_cast<std::size_t>(numComponents));
  for (std::size_t p = 0; p < numPolygons; ++p)
    ++comps[componentOf[p]].Faces;
  // Vertices per component: each vertex's component is that of any of its polygons.
  for (std::size_t s = 0; s < corners.size();)
  {
    std::size_t e = s;
    while (e < corners.size() && corners[e].V == corners[s].V)
      ++e;
    ++comps[componentOf[corners[s].Poly]].Vertices;
    s = e;
  }
  for (std::size_t s = 0; s < edges.size();)
  {
    std::size_t e = s;
    int forward = 0;
    while (e < edges.size() && edges[e].A == edges[s].A && edges[e].B == edges[s].B)
      forward += edges[e++].Forward;
    const std::size_t count = e - s;
    ++r.Edges;
    ++comps[componentOf[edges[s].Poly]].Edges;
    if (count == 1)
      ++r.BoundaryEdges;
    else if (count > 2)
    {
      ++r.NonManifoldEdges;
      if (badEdges)
        badEdges->emplace_back(edges[s].A, edges[s].B);
    }
    else if (forward != 1)
      ++r.OrientationErrors;
    s = e;
  }
  std::sort(comps.begin(), comps.end());
  r.Components = std::move(comps);
  return r;
}

//------------------------------------------------------------------------------ voxel surfaces
struct LabelSurface
{
  std::int32_t Label = 0;
  std::int64_t Voxels = 0; ///< Voxels of the label inside the image.
  SurfaceReport Surface;
};

struct VoxelSurfaceReport
{
  /// Every label with voxels or faces, ascending (the background has faces whenever some
  /// voxel is not background, since the outside is background).
  std::vector<LabelSurface> Labels;
  /// Lattice vertices bad for at least one label (vertex id (k * (ny + 1) + j) * (nx + 1) + i).
  std::vector<std::int64_t> BadVertices;
  /// Lattice edges with more than two faces for at least one label, as (min, max) vertex ids.
  std::vector<std::pair<std::int64_t, std::int64_t>> BadEdges;

  bool Ok() const
  {
    for (const LabelSurface& l : Labels)
      if (!l.Surface.Ok())
        return false;
    return true;
  }
  const LabelSurface* Find(std::int32_t label) const
  {
    for (const LabelSurface& l : Labels)
      if (l.Label == label)
        return &l;
    return nullptr;
  }
};

/**
 * Voxel-face surfaces of every label of `labels` (dims[0] x dims[1] x dims[2], x fastest); the
 * outside of the image is `background`. A face between voxels of labels a != b is a quad of a's
 * surface (normal from a to b) and of b's surface (reversed).
 */
inline VoxelSurfaceReport CheckVoxelSurfaces(
  const std::int32_t* labels, const int dims[3], std::int32_t background)
{
  VoxelSurfaceReport out;
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  if (nx <= 0 || ny <= 0 || nz <= 0)
    return out;
  const std::int64_t Lx = nx + 1, Ly = ny + 1;
  auto at = [&](int i, int j, int k) -> std::int32_t
  {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz)
      return background;
    return labels[(static_cast<std::int64_t>(k) * ny + j) * nx + i];
  };
  auto lv = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return (k * Ly + j) * Lx + i; };
  struct Quad
  {
    std::int32_t Label;
    std::int64_t V[4];
  };
  std::vector<Quad> quads;
  auto emit = [&](std::int32_t a, std::int32_t b, std::int64_t v0, std::int64_t v1, std::int64_t v2,
                std::int64_t v3)
  {
    // v0..v3 has its normal from a to b: outward for a, reversed for b.
    quads.push_back(Quad{ a, { v0, v1, v2, v3 } });
    quads.push_back(Quad{ b, { v0, v3, v2, v1 } });
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
      {
        const std::int32_t here = at(i, j, k);
        if (j < ny && k < nz)
        {
          const std::int32_t a = at(i - 1, j, k); // face x = i, normal +x
          if (a != here)
            emit(a, here, lv(i, j, k), lv(i, j + 1, k), lv(i, j + 1, k + 1), lv(i, j, k + 1));
        }
        if (i < nx && k < nz)
        {
          const std::int32_t a = at(i, j - 1, k); // face y = j, normal +y
          if (a != here)
            emit(a, here, lv(i, j, k), lv(i, j, k + 1), lv(i + 1, j, k + 1), lv(i + 1, j, k));
        }
        if (i < nx && j < ny)
        {
          const std::int32_t a = at(i, j, k - 1); // face z = k, normal +z
          if (a != here)
            emit(a, here, lv(i, j, k), lv(i + 1, j, k), lv(i + 1, j + 1, k), lv(i, j + 1, k));
        }
      }
  std::stable_sort(
    quads.begin(), quads.end(), [](const Quad& a, const Quad& b) { return a.Label < b.Label; });
  // Voxel counts per label.
  std::vector<std::int32_t> present(labels, labels + static_cast<std::int64_t>(nx) * ny * nz);
  std::sort(present.begin(), present.end());
  std::vector<std::int64_t> ids;
  std::size_t s = 0;
  auto voxelCount = [&](std::int32_t l)
  {
    return static_cast<std::int64_t>(std::upper_bound(present.begin(), present.end(), l) -
      std::lower_bound(present.begin(), present.end(), l));
  };
  std::vector<std::int32_t> allLabels(present);
  allLabels.erase(std::unique(allLabels.begin(), allLabels.end()), allLabels.end());
  for (const Quad& q : quads)
    if (!std::binary_search(allLabels.begin(), allLabels.end(), q.Label))
      allLabels.insert(std::lower_bound(allLabels.begin(), allLabels.end(), q.Label), q.Label);
  for (const std::int32_t l : allLabels)
  {
    while (s < quads.size() && quads[s].Label < l)
      ++s;
    std::size_t e = s;
    ids.clear();
    while (e < quads.size() && quads[e].Label == l)
    {
      ids.insert(ids.end(), quads[e].V, quads[e].V + 4);
      ++e;
    }
    LabelSurface ls;
    ls.Label = l;
    ls.Voxels = voxelCount(l);
    ls.Surface = CheckPolygons(ids.data(), e - s, 4, &out.BadVertices, &out.BadEdges);
    out.Labels.push_back(std::move(ls));
    s = e;
  }
  std::sort(out.BadVertices.begin(), out.BadVertices.end());
  out.BadVertices.erase(
    std::unique(out.BadVertices.begin(), out.BadVertices.end()), out.BadVertices.end());
  std::sort(out.BadEdges.begin(), out.BadEdges.end());
  out.BadEdges.erase(std::unique(out.BadEdges.begin(), out.BadEdges.end()), out.BadEdges.end());
  return out;
}

//------------------------------------------------------------------------------ triangle meshes
/// Bit pattern of a point: equality means bit-identical coordinates.
using PointKey = std::array<std::uint64_t, 3>;
inline PointKey MakePointKey(const double* p)
{
  PointKey k;
  std::memcpy(k.data(), p, sizeof(k));
  return k;
}

/// Canonical ids of `numPoints` points: equal ids <=> bit-identical coordinates.
inline std::vector<std::int64_t> GeometricPointIds(
  const double* points, std::size_t numPoints, std::int64_t* distinct = nullptr)
{
  std::vector<std::int64_t> order(numPoints);
  std::iota(order.begin(), order.end(), 0);
  std::vector<PointKey> keys(numPoints);
  for (std::size_t p = 0; p < numPoints; ++p)
    keys[p] = MakePointKey(points + 3 * p);
  std::sort(
    order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) { return keys[a] < keys[b]; });
  std::vector<std::int64_t> id(numPoints, -1);
  std::int64_t next = -1;
  for (std::size_t q = 0; q < numPoints; ++q)
  {
    if (q == 0 || keys[order[q]] != keys[order[q - 1]])
      ++next;
    id[order[q]] = next;
  }
  if (distinct)
    *distinct = next + 1;
  return id;
}

struct TriangleMeshReport
{
  SurfaceReport Surface;
  double SignedVolume = 0;           ///< Positive for a closed mesh oriented outward.
  std::int64_t CoincidentPoints = 0; ///< Points with the coordinates of an earlier point.
  std::int64_t UnusedPoints = 0;     ///< Points no triangle uses.
  bool Ok() const { return Surface.Ok() && CoincidentPoints == 0 && UnusedPoints == 0; }
};

/**
 * One triangle mesh: `points` (3 doubles each), `triangles` (3 point indices each). Vertices
 * are identified by coordinates, not indices. The volume is computed relative to the first
 * point (less cancellation far from the origin).
 */
inline TriangleMeshReport CheckTriangleMesh(const double* points, std::size_t numPoints,
  const std::int64_t* triangles, std::size_t numTriangles)
{
  TriangleMeshReport r;
  std::int64_t distinct = 0;
  const std::vector<std::int64_t> gid = GeometricPointIds(points, numPoints, &distinct);
  r.CoincidentPoints = static_cast<std::int64_t>(numPoints) - distinct;
  std::vector<char> used(numPoints, 0);
  std::vector<std::int64_t> ids(3 * numTriangles);
  for (std::size_t t = 0; t < 3 * numTriangles; ++t)
  {
    used[triangles[t]] = 1;
    ids[t] = gid[triangles[t]];
  }
  r.UnusedPoints = static_cast<std::int64_t>(std::count(used.begin(), used.end(), 0));
  r.Surface = CheckPolygons(ids.data(), numTriangles, 3);
  if (numTriangles > 0)
  {
    const double* o = points + 3 * triangles[0];
    double vol = 0;
    for (std::size_t t = 0; t < numTriangles; ++t)
    {
      double a[3], b[3], c[3];
      for (int x = 0; x < 3; ++x)
      {
        a[x] = points[3 * triangles[3 * t] + x] - o[x];
        b[x] = points[3 * triangles[3 * t + 1] + x] - o[x];
        c[x] = points[3 * triangles[3 * t + 2] + x] - o[x];
      }
      vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
        a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    r.SignedVolume = vol / 6.0;
  }
  return r;
}

//------------------------------------------------------------------------------ triangle keys
/// A triangle as its three vertices' bit patterns, rotated so the smallest vertex comes first
/// (the orientation is kept: a triangle and its reversal have different keys).
using TriangleKey = std::array<PointKey, 3>;

inline TriangleKey MakeTriangleKey(const double* a, const double* b, const double* c)
{
  TriangleKey k = { MakePointKey(a), MakePointKey(b), MakePointKey(c) };
  const int m = (k[1] < k[0] && k[1] < k[2]) ? 1 : ((k[2] < k[0] && k[2] < k[1]) ? 2 : 0);
  std::rotate(k.begin(), k.begin() + m, k.end());
  return k;
}

inline TriangleKey Reversed(const TriangleKey& k)
{
  // (a, b, c) -> (a, c, b): a stays the smallest.
  return { k[0], k[2], k[1] };
}

/// Sorted keys of a mesh's triangles (optionally reversed).
inline std::vector<TriangleKey> TriangleKeys(
  const double* points, const std::int64_t* triangles, std::size_t numTriangles, bool reverse)
{
  std::vector<TriangleKey> keys(numTriangles);
  for (std::size_t t = 0; t < numTriangles; ++t)
  {
    const TriangleKey k = MakeTriangleKey(points + 3 * triangles[3 * t],
      points + 3 * triangles[3 * t + 1], points + 3 * triangles[3 * t + 2]);
    keys[t] = reverse ? Reversed(k) : k;
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// Triangles of two meshes compared as sets of coordinate triples.
struct SharedTriangles
{
  std::int64_t Same = 0;     ///< In both with the same orientation.
  std::int64_t Opposite = 0; ///< In both with opposite orientations.
};

/// Compare two sorted key sets (from TriangleKeys(..., false)).
inline SharedTriangles CompareTriangles(
  const std::vector<TriangleKey>& a, const std::vector<TriangleKey>& b)
{
  SharedTriangles s;
  std::vector<TriangleKey> rb(b.size());
  std::transform(b.begin(), b.end(), rb.begin(), Reversed);
  std::sort(rb.begin(), rb.end());
  std::vector<TriangleKey> tmp;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(tmp));
  s.Same = static_cast<std::int64_t>(tmp.size());
  tmp.clear();
  std::set_intersection(a.begin(), a.end(), rb.begin(), rb.end(), std::back_inserter(tmp));
  s.Opposite = static_cast<std::int64_t>(tmp.size());
  return s;
}

/// True when the two meshes hold exactly the same triangles (bit-identical coordinates, same
/// orientation, same multiplicity).
inline bool SameTriangles(const std::vector<TriangleKey>& a, const std::vector<TriangleKey>& b)
{
  return a == b;
}

} // namespace mmcheck

#endif
