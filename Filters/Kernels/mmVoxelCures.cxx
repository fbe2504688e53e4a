// SPDX-License-Identifier: BSD-3-Clause
#include "mmVoxelCures.h"

#include "mmParallel.h"
#include "mmTiming.h"
#include "mmUnionFind.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <numeric>

namespace mm
{
namespace
{

//---------------------------------------------------------------- union-find on voxels
// Roots are always the smallest voxel index of their set (deterministic, and the root doubles
// as the seed of a flood fill).
using VoxelSets = UnionFind<std::int32_t, true>;

// Build the 6-connected components of equal labels. A fresh voxel joins its -x neighbour's set
// directly; its -y (-z) union is skipped when the -x, -y and -x-y (-x, -z, -x-z) neighbours all
// share its label, because the -y (-z) neighbour is then already in the -x neighbour's set. In
// uniform regions that leaves one cheap union per voxel. The slabs of z planes are labelled in
// parallel (every union of a slab stays inside it), then joined across the planes between
// slabs. Roots are the smallest index of their set, so the sets, roots and sizes are those of
// the sequential loop for any number of slabs.
void BuildComponents(const std::int32_t* ids, const Dims& d, VoxelSets& uf)
{
  const std::size_t n = d.Size();
  uf.Parent.resize(n);
  uf.Size.resize(n);
  const std::int64_t sy = d.nx, sz = static_cast<std::int64_t>(d.nx) * d.ny;
  std::int32_t* parent = uf.Parent.data();
  std::int32_t* size = uf.Size.data();
  const int slabs = ParallelChunks(d.nz, 8);
  std::vector<std::int64_t> firstPlane(static_cast<std::size_t>(slabs), 0);
  ParallelFor(d.nz, 8,
    [&](int chunk, std::int64_t k0, std::int64_t k1)
    {
      firstPlane[static_cast<std::size_t>(chunk)] = k0;
      std::int64_t v = k0 * sz;
      // Find and Unite touch the sets of this slab only: the threads share the arrays, not
      // their elements.
      for (std::int64_t k = k0; k < k1; ++k)
        for (int j = 0; j < d.ny; ++j)
          for (int i = 0; i < d.nx; ++i, ++v)
          {
            const std::int32_t l = ids[v];
            const bool left = i > 0 && ids[v - 1] == l;
            if (left)
            {
              const std::int32_t r = uf.Find(static_cast<std::int32_t>(v - 1));
              parent[v] = r;
              size[v] = 1;
              ++size[r];
            }
            else
            {
              parent[v] = static_cast<std::int32_t>(v);
              size[v] = 1;
            }
            if (j > 0 && ids[v - sy] == l && !(left && ids[v - sy - 1] == l))
              uf.Unite(static_cast<std::int32_t>(v - sy), static_cast<std::int32_t>(v));
            if (k > k0 && ids[v - sz] == l && !(left && ids[v - sz - 1] == l))
              uf.Unite(static_cast<std::int32_t>(v - sz), static_cast<std::int32_t>(v));
          }
    });
  // Join the slabs: every voxel of a slab's first plane with its -z neighbour.
  for (int c = 1; c < slabs; ++c)
  {
    const std::int64_t b = firstPlane[static_cast<std::size_t>(c)] * sz;
    for (std::int64_t v = b; v < b + sz; ++v)
      if (ids[v - sz] == ids[v])
        uf.Unite(static_cast<std::int32_t>(v - sz), static_cast<std::int32_t>(v));
  }
}

// The 6 face neighbours of voxel v; returns how many are inside the image.
inline int FaceNeighbours(const Dims& d, std::int64_t v, std::int64_t out[6])
{
  const int i = static_cast<int>(v % d.nx);
  const int j = static_cast<int>((v / d.nx) % d.ny);
  const int k = static_cast<int>(v / (static_cast<std::int64_t>(d.nx) * d.ny));
  const std::int64_t sy = d.nx, sz = static_cast<std::int64_t>(d.nx) * d.ny;
  int c = 0;
  if (i > 0)
    out[c++] = v - 1;
  if (i + 1 < d.nx)
    out[c++] = v + 1;
  if (j > 0)
    out[c++] = v - sy;
  if (j + 1 < d.ny)
    out[c++] = v + sy;
  if (k > 0)
    out[c++] = v - sz;
  if (k + 1 < d.nz)
    out[c++] = v + sz;
  return c;
}

//---------------------------------------------------------------- 2x2x2 tables
// Cube voxel c has bits (x, y, z). Two cube voxels are face neighbours when they differ in one bit.
struct CubeTables
{
  std::array<bool, 256> VertexBad{};
  std::array<std::uint8_t, 256> EdgeBad{}; // bit e set: edge e is diagonal for this mask
  // Edges: 0..2 = +x,+y,+z (counted at this vertex), 3..5 = -x,-y,-z.
  CubeTables()
  {
    auto connected = [](int m)
    {
      if (m == 0)
        return true;
      int first = 0;
      while (!(m & (1 << first)))
        ++first;
      int seen = 1 << first, frontier = seen;
      while (frontier)
      {
        int next = 0;
        for (int c = 0; c < 8; ++c)
        {
          if (frontier & (1 << c))
          {
            for (int b = 0; b < 3; ++b)
            {
              const int nb = c ^ (1 << b);
              if ((m & (1 << nb)) && !(seen & (1 << nb)))
              {
                next |= 1 << nb;
              }
            }
          }
        }
        seen |= next;
        frontier = next;
      }
      return seen == m;
    };
    // Diagonal pairs of the 4 voxels around each edge.
    const int diag[6][2][2] = {
      { { 1, 7 }, { 3, 5 } }, // +x: voxels 1,3,5,7
      { { 2, 7 }, { 3, 6 } }, // +y: voxels 2,3,6,7
      { { 4, 7 }, { 5, 6 } }, // +z: voxels 4,5,6,7
      { { 0, 6 }, { 2, 4 } }, // -x: voxels 0,2,4,6
      { { 0, 5 }, { 1, 4 } }, // -y: voxels 0,1,4,5
      { { 0, 3 }, { 1, 2 } }, // -z: voxels 0,1,2,3
    };
    const int ring[6] = { 0xAA, 0xCC, 0xF0, 0x55, 0x33, 0x0F };
    for (int m = 0; m < 256; ++m)
    {
      VertexBad[m] = m != 0 && m != 255 && (!connected(m) || !connected(~m & 255));
      std::uint8_t e = 0;
      for (int k = 0; k < 6; ++k)
      {
        const int sub = m & ring[k];
        for (int p = 0; p < 2; ++p)
        {
          if (sub == ((1 << diag[k][p][0]) | (1 << diag[k][p][1])))
          {
            e |= static_cast<std::uint8_t>(1 << k);
          }
        }
      }
      EdgeBad[m] = e;
    }
  }
};
const CubeTables& Tables()
{
  static const CubeTables t;
  return t;
}

struct CubeState
{
  bool Vertex = false;
  std::uint8_t Edges = 0; // 6 bits
  int Score() const { return (Vertex ? 1 : 0) + __builtin_popcount(Edges); }
  bool Bad() const { return Vertex || Edges; }
};

// Evaluate a cube of 8 labels; badLabels (optional) receives the masks of labels that are bad.
inline CubeState EvaluateCube(
  const std::int32_t c[8], std::int32_t* badLabels = nullptr, int* numBadLabels = nullptr)
{
  CubeState s;
  if (numBadLabels)
    *numBadLabels = 0;
  if (c[0] == c[1] && c[0] == c[2] && c[0] == c[3] && c[0] == c[4] && c[0] == c[5] &&
    c[0] == c[6] && c[0] == c[7])
  {
    return s;
  }
  const CubeTables& t = Tables();
  int done = 0;
  for (int a = 0; a < 8; ++a)
  {
    if (done & (1 << a))
      continue;
    int m = 0;
    for (int b = a; b < 8; ++b)
    {
      if (c[b] == c[a])
        m |= 1 << b;
    }
    done |= m;
    const bool vb = t.VertexBad[m];
    const std::uint8_t eb = t.EdgeBad[m];
    s.Vertex = s.Vertex || vb;
    s.Edges |= eb;
    if ((vb || eb) && badLabels)
    {
      badLabels[(*numBadLabels)++] = c[a];
    }
  }
  return s;
}

// Gather the cube around lattice vertex (i,j,k) with a fast path inside the grid.
inline void Gather(const std::int32_t* ids, const Dims& d, int i, int j, int k,
  std::int32_t outside, std::int32_t c[8])
{
  if (i > 0 && j > 0 && k > 0 && i < d.nx && j < d.ny && k < d.nz)
  {
    const std::int64_t v = d.Index(i - 1, j - 1, k - 1);
    const std::int64_t sy = d.nx, sz = static_cast<std::int64_t>(d.nx) * d.ny;
    c[0] = ids[v];
    c[1] = ids[v + 1];
    c[2] = ids[v + sy];
    c[3] = ids[v + sy + 1];
    c[4] = ids[v + sz];
    c[5] = ids[v + sz + 1];
    c[6] = ids[v + sz + sy];
    c[7] = ids[v + sz + sy + 1];
  }
  else
  {
    GatherCube(ids, d, i, j, k, outside, c);
  }
}

inline std::uint32_t Hash(std::uint32_t a, std::uint32_t b, std::uint32_t c)
{
  std::uint32_t h =
    a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return h;
}

struct Lattice
{
  int Lx, Ly, Lz; // lattice vertices per axis (voxels + 1)
  explicit Lattice(const Dims& d)
    : Lx(d.nx + 1)
    , Ly(d.ny + 1)
    , Lz(d.nz + 1)
  {
  }
  std::int64_t Index(int i, int j, int k) const
  {
    return (static_cast<std::int64_t>(k) * Ly + j) * Lx + i;
  }
  void Coords(std::int64_t v, int& i, int& j, int& k) const
  {
    i = static_cast<int>(v % Lx);
    j = static_cast<int>((v / Lx) % Ly);
    k = static_cast<int>(v / (static_cast<std::int64_t>(Lx) * Ly));
  }
};

} // namespace

//---------------------------------------------------------------- public: detection
bool IsNonManifoldVertexCube(const std::int32_t cube[8])
{
  return EvaluateCube(cube).Vertex;
}

int NonManifoldPlusEdges(const std::int32_t cube[8])
{
  return __builtin_popcount(EvaluateCube(cube).Edges & 7);
}

// Every bad lattice vertex (non-manifold vertex or + edge) in lattice order, with the counts;
// slabs of k in parallel, merged in slab order (the same for every thread count).
static void ScanNonManifold(const std::int32_t* ids, const Dims& d, std::int32_t background,
  NonManifoldCount& count, std::vector<std::int64_t>* bad)
{
  // Slabs (and threads) only when the volume is large enough to pay for them.
  const int slabs = d.Size() < (std::size_t(1) << 20) ? 1 : std::min(d.nz + 1, 64);
  std::vector<NonManifoldCount> counts(static_cast<std::size_t>(slabs));
  std::vector<std::vector<std::int64_t>> lists(static_cast<std::size_t>(slabs));
  ParallelFor(slabs, 1,
    [&](int, std::int64_t s0, std::int64_t s1)
    {
      for (std::int64_t s = s0; s < s1; ++s)
      {
        const int k0 = static_cast<int>(s * (d.nz + 1) / slabs);
        const int k1 = static_cast<int>((s + 1) * (d.nz + 1) / slabs);
        std::int32_t c[8];
        for (int k = k0; k < k1; ++k)
          for (int j = 0; j <= d.ny; ++j)
            for (int i = 0; i <= d.nx; ++i)
            {
              Gather(ids, d, i, j, k, background, c);
              const CubeState st = EvaluateCube(c);
              if (!st.Bad())
                continue;
              counts[s].Vertices += st.Vertex ? 1 : 0;
              counts[s].Edges += __builtin_popcount(st.Edges & 7);
              if (bad)
                lists[s].push_back(
                  (static_cast<std::int64_t>(k) * (d.ny + 1) + j) * (d.nx + 1) + i);
            }
      }
    });
  for (int s = 0; s < slabs; ++s)
  {
    count.Vertices += counts[s].Vertices;
    count.Edges += counts[s].Edges;
    if (bad)
      bad->insert(bad->end(), lists[s].begin(), lists[s].end());
  }
}

NonManifoldCount CountNonManifold(const std::int32_t* ids, const Dims& d, std::int32_t background)
{
  NonManifoldCount n;
  if (!d.Empty())
    ScanNonManifold(ids, d, background, n, nullptr);
  return n;
}

RegionCount CountRegions(const std::int32_t* ids, const Dims& d, int numLabels)
{
  RegionCount r;
  if (d.Empty())
    return r;
  VoxelSets uf;
  BuildComponents(ids, d, uf);
  std::vector<std::int64_t> largest(static_cast<std::size_t>(numLabels), 0);
  const std::size_t n = d.Size();
  r.SmallestSize = static_cast<std::int64_t>(n);
  for (std::size_t v = 0; v < n; ++v)
  {
    if (uf.Parent[v] == static_cast<std::int32_t>(v))
    {
      ++r.Regions;
      r.SmallestSize = std::min<std::int64_t>(r.SmallestSize, uf.Size[v]);
      largest[ids[v]] = std::max<std::int64_t>(largest[ids[v]], uf.Size[v]);
    }
  }
  // Smallest region that is not the (first) largest of its label.
  std::vector<bool> keptSeen(static_cast<std::size_t>(numLabels), false);
  r.SmallestUnkeptSize = 0;
  for (std::size_t v = 0; v < n; ++v)
  {
    if (uf.Parent[v] == static_cast<std::int32_t>(v))
    {
      const std::int32_t l = ids[v];
      if (!keptSeen[l] && uf.Size[v] == largest[l])
      {
        keptSeen[l] = true;
        continue;
      }
      if (r.SmallestUnkeptSize == 0 || uf.Size[v] < r.SmallestUnkeptSize)
        r.SmallestUnkeptSize = uf.Size[v];
    }
  }
  return r;
}

//---------------------------------------------------------------- public: tiny regions
TinyRegionResult CureTinyRegions(std::int32_t* ids, const Dims& d, int numLabels,
  const TinyRegionParameters& p, const ProgressFunction& progress)
{
  TinyRegionResult result;
  if (d.Empty() || p.MinimumRegionSize <= 1)
  {
    return result;
  }
  const std::size_t n = d.Size();
  VoxelSets uf;
  BuildComponents(ids, d, uf);

  // The region being absorbed is marked in place: its voxels hold ~label (negative) until they
  // are relabelled, so no per-voxel work array is needed.
  std::vector<std::int32_t> region;  // voxels of the region being absorbed
  std::vector<std::int32_t> pending; // not yet relabelled
  std::vector<std::pair<std::int32_t, std::int32_t>> layer;
  std::vector<std::int32_t> small;
  std::vector<std::int32_t> keptRoot(static_cast<std::size_t>(numLabels), -1);

  std::vector<std::int64_t> thresholds;
  for (std::int64_t t = 2;; t *= 2)
  {
    const std::int64_t te = std::min(t, p.MinimumRegionSize);
    thresholds.push_back(te);
    if (te == p.MinimumRegionSize)
      break;
  }

  // Background voxels on the border are connected through the outside: one region.
  std::int32_t outside = -1;
  auto joinOutside = [&](std::int64_t v)
  {
    if (outside < 0)
      outside = static_cast<std::int32_t>(v);
    else
      uf.Unite(outside, static_cast<std::int32_t>(v));
  };
  auto onBorder = [&](std::int64_t v)
  {
    const int i = static_cast<int>(v % d.nx);
    const int j = static_cast<int>((v / d.nx) % d.ny);
    const int k = static_cast<int>(v / (static_cast<std::int64_t>(d.nx) * d.ny));
    return i == 0 || j == 0 || k == 0 || i == d.nx - 1 || j == d.ny - 1 || k == d.nz - 1;
  };
  if (p.Background >= 0)
  {
    // The border voxels only, in ascending order (the first one found is the outside's seed).
    for (int k = 0; k < d.nz; ++k)
      for (int j = 0; j < d.ny; ++j)
      {
        const std::int64_t row = (static_cast<std::int64_t>(k) * d.ny + j) * d.nx;
        const bool face = k == 0 || j == 0 || k == d.nz - 1 || j == d.ny - 1;
        const int step = face ? 1 : std::max(1, d.nx - 1);
        for (int i = 0; i < d.nx; i += step)
          if (ids[row + i] == p.Background)
            joinOutside(row + i);
      }
  }

  std::vector<std::int32_t> roots;
  for (std::size_t v = 0; v < n; ++v)
    if (uf.Parent[v] == static_cast<std::int32_t>(v))
      roots.push_back(static_cast<std::int32_t>(v));

  for (std::size_t loop = 0; loop < thresholds.size(); ++loop)
  {
    if (!ReportProgress(progress, static_cast<double>(loop) / thresholds.size()))
    {
      result.Aborted = true;
      return result;
    }
    const std::int64_t threshold = thresholds[loop];
    TinyRegionLoop stats;
    stats.Threshold = threshold;
    for (int pass = 0;; ++pass)
    {
      // Regions, the current largest of each label (ties: the smallest root), the small ones.
      // The root list is kept up to date (no scan of the whole volume per pass): stale entries
      // are dropped, roots made by absorptions were appended; ascending order as a full scan.
      std::fill(keptRoot.begin(), keptRoot.end(), -1);
      small.clear();
      const std::int32_t outsideRoot = outside >= 0 ? uf.Find(outside) : -1;
      {
        std::size_t w = 0;
        for (const std::int32_t r : roots)
          if (uf.Parent[r] == r)
            roots[w++] = r;
        roots.resize(w);
        std::sort(roots.begin(), roots.end());
        roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
      }
      for (const std::int32_t rv : roots)
      {
        const std::size_t v = static_cast<std::size_t>(rv);
        if (pass == 0)
          ++stats.Regions;
        const std::int32_t l = ids[v];
        if (keptRoot[l] < 0 || uf.Size[v] > uf.Size[keptRoot[l]])
          keptRoot[l] = static_cast<std::int32_t>(v);
        if (uf.Size[v] < threshold && static_cast<std::int32_t>(v) != outsideRoot)
          small.push_back(static_cast<std::int32_t>(v));
      }
      const std::int64_t removedBefore = stats.RegionsRemoved;
      for (const std::int32_t seed : small)
      {
        const std::int32_t root = uf.Find(seed);
        const std::int32_t label = ids[root];
        if (uf.Size[root] >= threshold)
          continue;
        if (outside >= 0 && root == uf.Find(outside))
          continue;
        if (p.KeepLargestRegion && keptRoot[label] >= 0 && uf.Find(keptRoot[label]) == root)
          continue;
        // Flood fill the region (6-connected, same label) from its root.
        const std::int32_t marker = ~label;
        region.clear();
        region.push_back(root);
        ids[root] = marker;
        for (std::size_t q = 0; q < region.size(); ++q)
        {
          std::int64_t nb[6];
          const int cnt = FaceNeighbours(d, region[q], nb);
          for (int a = 0; a < cnt; ++a)
          {
            if (ids[nb[a]] == label)
            {
              ids[nb[a]] = marker;
              region.push_back(static_cast<std::int32_t>(nb[a]));
            }
          }
        }
        // Peel: every layer of voxels with a neighbour outside the region takes the most frequent
        // outside label (ties: smallest id); relabelled voxels count as outside for the next layer.
        pending = region;
        bool absorbed = true;
        while (!pending.empty())
        {
          layer.clear();
          for (const std::int32_t v : pending)
          {
            std::int64_t nb[6];
            const int cnt = FaceNeighbours(d, v, nb);
            std::int32_t lab[6];
            int num[6];
            int distinct = 0;
            for (int a = 0; a < cnt; ++a)
            {
              const std::int32_t u = static_cast<std::int32_t>(nb[a]);
              if (ids[u] == marker)
                continue; // still part of the region
              const std::int32_t l = ids[u];
              int b = 0;
              while (b < distinct && lab[b] != l)
                ++b;
              if (b == distinct)
              {
                lab[distinct] = l;
                num[distinct++] = 0;
              }
              ++num[b];
            }
            if (distinct == 0)
              continue;
            int best = 0;
            for (int b = 1; b < distinct; ++b)
            {
              if (num[b] > num[best] || (num[b] == num[best] && lab[b] < lab[best]))
                best = b;
            }
            layer.emplace_back(v, lab[best]);
          }
          if (layer.empty())
          {
            absorbed = false; // the region has no neighbour at all: the image is this region
            break;
          }
          for (const auto& a : layer)
            ids[a.first] = a.second;
          std::size_t w = 0;
          for (const std::int32_t v : pending)
          {
            if (ids[v] == marker)
              pending[w++] = v;
          }
          pending.resize(w);
        }
        if (!absorbed)
        {
          for (const std::int32_t v : region)
            ids[v] = label;
          continue;
        }
        // Rebuild the union-find for the relabelled voxels: singletons, then join equal neighbours.
        for (const std::int32_t v : region)
        {
          uf.Parent[v] = v;
          uf.Size[v] = 1;
        }
        for (const std::int32_t v : region)
        {
          std::int64_t nb[6];
          const int cnt = FaceNeighbours(d, v, nb);
          for (int a = 0; a < cnt; ++a)
          {
            if (ids[nb[a]] == ids[v])
              uf.Unite(v, static_cast<std::int32_t>(nb[a]));
          }
        }
        if (p.Background >= 0)
          for (const std::int32_t v : region)
            if (ids[v] == p.Background && onBorder(v))
              joinOutside(v);
        for (const std::int32_t v : region)
          if (uf.Parent[v] == v)
            roots.push_back(v);
        ++stats.RegionsRemoved;
        stats.VoxelsRelabelled += static_cast<std::int64_t>(region.size());
      }
      if (stats.RegionsRemoved == removedBefore)
        break; // a pass that removed nothing: only kept regions are below the threshold
    }
    result.VoxelsRelabelled += stats.VoxelsRelabelled;
    result.Loops.push_back(stats);
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  for (const std::int32_t r : roots)
    result.FinalRegions += uf.Parent[r] == r ? 1 : 0;
  ReportProgress(progress, 1.0);
  return result;
}

/**
 * The monotone phase's cure of the bad cube `c` around lattice vertex (i, j, k) when no single
 * raise helps (CureNonManifold). `distinct` holds the cube's `nd` labels; `count`, `ids`,
 * `rescues`, `lost` and `changed` are updated.
 */
static void MonotoneCubeFallback(std::int32_t* ids, const Dims& d, int i, int j, int k,
  std::int32_t background, const std::int32_t c[8], const std::int32_t distinct[8], int nd,
  const std::vector<std::int32_t>& priority, std::vector<std::int64_t>& count,
  std::int64_t& rescues, std::vector<LostLabel>& lost, std::vector<std::int64_t>& changed)
{
  // No single raise helps: raise the cube's voxels to its top label. Inside voxels all
  // of one label and outside ones background split the cube into two boxes, which is
  // manifold, so the cube is cured. A material whose voxels all lie in this cube keeps
  // one of them: the first choice (in cube order) that leaves the cube manifold. Only
  // when no choice does are they raised too, and those materials are lost.
  std::int32_t top = c[0];
  for (int q = 1; q < 8; ++q)
    if (priority[c[q]] > priority[top])
      top = c[q];
  bool inside[8];
  int endangered[8]; // per voxel: index of its endangered label, or -1
  int choices[8], numEndangered = 0;
  std::int32_t endangeredLabel[8];
  for (int q = 0; q < 8; ++q)
  {
    inside[q] = d.Inside(i - 1 + (q & 1), j - 1 + ((q >> 1) & 1), k - 1 + ((q >> 2) & 1));
    endangered[q] = -1;
  }
  for (int q = 0; q < 8; ++q)
  {
    const std::int32_t l = c[q];
    if (!inside[q] || l == background)
      continue;
    int here = 0, first = -1;
    for (int r = 0; r < 8; ++r)
      if (inside[r] && c[r] == l)
      {
        here++;
        first = first < 0 ? r : first;
      }
    if (count[l] != here || first != q)
      continue;
    for (int r = 0; r < 8; ++r)
      if (inside[r] && c[r] == l)
        endangered[r] = numEndangered;
    endangeredLabel[numEndangered] = l;
    choices[numEndangered++] = here;
  }
  // First, the smallest set of 2 or 3 raises (each voxel to a higher label of the cube)
  // that cures the cube and empties no material, in a fixed order.
  std::int32_t trial[8];
  std::memcpy(trial, c, sizeof(trial));
  int found = 0;
  std::function<bool(int, int)> raise = [&](int from, int todo) -> bool
  {
    if (todo == 0)
      return !EvaluateCube(trial).Bad();
    for (int q = from; q < 8; ++q)
    {
      const std::int32_t old = c[q];
      if (!inside[q])
        continue;
      int raised = 0; // voxels of `old` already raised in this trial
      for (int r = 0; r < q; ++r)
        raised += c[r] == old && trial[r] != old ? 1 : 0;
      if (old != background && count[old] - raised <= 1)
        continue;
      for (int b = 0; b < nd; ++b)
      {
        const std::int32_t l = distinct[b];
        if (priority[l] <= priority[old])
          continue;
        trial[q] = l;
        if (raise(q + 1, todo - 1))
          return true;
      }
      trial[q] = old;
    }
    return false;
  };
  for (int size = 2; size <= 3 && !found; ++size)
    found = raise(0, size) ? size : 0;
  // Then the top label. Mixed-radix enumeration: digit e picks which voxel of endangered
  // label e stays, or (digit == choices[e]) none. The good combination with the fewest
  // labels lost wins; all lost always works (the cube becomes two boxes).
  if (!found)
  {
    int combinations = 1;
    for (int e = 0; e < numEndangered; ++e)
      combinations *= choices[e] + 1;
    // The good combination with the fewest losses when the cube's voxels go to `t`.
    auto search = [&](std::int32_t t, int& bestOut)
    {
      int bestLost = 9;
      for (int comb = 0; comb < combinations && bestLost > 0; ++comb)
      {
        int digit[8], rest = comb, seen[8] = { 0 }, lost = 0;
        for (int e = 0; e < numEndangered; ++e)
        {
          digit[e] = rest % (choices[e] + 1);
          rest /= choices[e] + 1;
          lost += digit[e] == choices[e] && endangeredLabel[e] != t ? 1 : 0;
        }
        if (lost >= bestLost)
          continue;
        for (int q = 0; q < 8; ++q)
        {
          trial[q] = c[q];
          const int e = inside[q] && c[q] != t ? endangered[q] : -2;
          if (e == -2)
            continue;
          if (e < 0 || seen[e]++ != digit[e])
            trial[q] = t;
        }
        if (!EvaluateCube(trial).Bad())
        {
          bestOut = comb;
          bestLost = lost;
        }
      }
      return bestLost;
    };
    int best = -1;
    int bestLost = search(top, best);
    // A loss is the last resort: first a bounded number of rescues, which give the cube
    // to a lower label of it (not a raise; the budget keeps the cure finite).
    for (int b = 0; b < nd && bestLost > 0 && rescues > 0; ++b)
    {
      const std::int32_t t = distinct[b];
      int comb = -1;
      if (t != top && search(t, comb) == 0)
      {
        top = t;
        best = comb;
        bestLost = 0;
        --rescues;
      }
    }
    int rest = best, seen[8] = { 0 };
    for (int e = 0; e < numEndangered; ++e)
    {
      const int digit = rest % (choices[e] + 1);
      rest /= choices[e] + 1;
      for (int q = 0; q < 8; ++q)
        if (inside[q] && endangered[q] == e && endangeredLabel[e] != top &&
          seen[e]++ == (digit == choices[e] ? 0 : -1))
          lost.push_back({ endangeredLabel[e], i - 1 + (q & 1), j - 1 + ((q >> 1) & 1),
            k - 1 + ((q >> 2) & 1) });
      seen[e] = 0;
      for (int q = 0; q < 8; ++q)
      {
        if (!inside[q] || c[q] == top)
          trial[q] = c[q];
        else if (endangered[q] == e)
          trial[q] = seen[e]++ == digit ? c[q] : top;
      }
    }
    for (int q = 0; q < 8; ++q)
      if (inside[q] && c[q] != top && endangered[q] < 0)
        trial[q] = top;
  }
  for (int q = 0; q < 8; ++q)
  {
    if (trial[q] == c[q])
      continue;
    const std::int64_t v = d.Index(i - 1 + (q & 1), j - 1 + ((q >> 1) & 1), k - 1 + ((q >> 2) & 1));
    --count[c[q]];
    ++count[trial[q]];
    ids[v] = trial[q];
    changed.push_back(v);
  }
}

//---------------------------------------------------------------- public: non-manifold cure
NonManifoldResult CureNonManifold(std::int32_t* ids, const Dims& d, std::int32_t background,
  int numLabels, const NonManifoldParameters& p, const ProgressFunction& progress)
{
  NonManifoldResult result;
  if (d.Empty())
  {
    result.Converged = true;
    return result;
  }
  const Lattice lat(d);
  const std::size_t n = d.Size();

  // Voxels per label, kept current: a material's last voxel is never moved while another cure
  // of its cube exists, so no material vanishes (KeepLargestRegion's promise).
  std::vector<std::int64_t> count(static_cast<std::size_t>(numLabels), 0);
  for (std::size_t v = 0; v < n; ++v)
    ++count[ids[v]];
  // Priority of the monotone phase, fixed at the start: smaller labels higher (by voxel count,
  // then id), so the monotone phase grows small labels instead of eating them, and a relabelled
  // voxel costs the least in relative volume. Any fixed order bounds the moves per voxel.
  std::vector<std::int32_t> order(static_cast<std::size_t>(numLabels));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](std::int32_t a, std::int32_t b)
    {
      if (count[a] != count[b])
        return count[a] > count[b];
      return a < b;
    });
  // Rescues left: fallback moves that are not raises, allowed only to save a material's last
  // voxel; the budget keeps the number of moves finite.
  std::int64_t rescues = numLabels;
  std::vector<std::int32_t> priority(static_cast<std::size_t>(numLabels));
  for (std::size_t r = 0; r < order.size(); ++r)
    priority[order[r]] = static_cast<std::int32_t>(r);

  // Candidate lattice vertices: all in the first loop, then those around changed voxels.
  std::vector<std::int64_t> candidates;
  bool all = true;
  std::vector<std::int64_t> bad;
  std::vector<std::int64_t> changed;

  auto scoreAroundVoxel = [&](int vi, int vj, int vk)
  {
    int s = 0;
    std::int32_t c[8];
    for (int q = 0; q < 8; ++q)
    {
      Gather(ids, d, vi + (q & 1), vj + ((q >> 1) & 1), vk + ((q >> 2) & 1), background, c);
      s += EvaluateCube(c).Score();
    }
    return s;
  };

  for (int loop = 0;; ++loop)
  {
    if (loop >= p.MaximumLoops)
    {
      result.Remaining = CountNonManifold(ids, d, background);
      return result; // not converged: the caller reports it as an error
    }
    const double frac = loop < 8 ? loop / 10.0 : 0.8 + 0.2 * (1.0 - 8.0 / (loop + 1));
    if (!ReportProgress(progress, frac))
    {
      result.Aborted = true;
      result.Remaining = CountNonManifold(ids, d, background);
      return result;
    }
    // 1. Detect.
    NonManifoldLoop stats;
    bad.clear();
    std::int32_t c[8];
    auto visit = [&](std::int64_t lv, int i, int j, int k)
    {
      Gather(ids, d, i, j, k, background, c);
      const CubeState s = EvaluateCube(c);
      if (s.Bad())
      {
        stats.Vertices += s.Vertex ? 1 : 0;
        stats.Edges += __builtin_popcount(s.Edges & 7);
        bad.push_back(lv);
      }
    };
    if (all)
    {
      NonManifoldCount found;
      ScanNonManifold(ids, d, background, found, &bad);
      stats.Vertices = found.Vertices;
      stats.Edges = found.Edges;
    }
    else
    {
      for (const std::int64_t lv : candidates)
      {
        int i, j, k;
        lat.Coords(lv, i, j, k);
        visit(lv, i, j, k);
      }
    }
    all = false;
    if (bad.empty())
    {
      result.Loops.push_back(stats);
      result.Converged = true;
      break;
    }
    // 2. Cure each bad vertex (re-evaluated: an earlier fix of this loop may have cured it).
    const bool monotone = loop >= p.JoinLoops;
    changed.clear();
    for (const std::int64_t lv : bad)
    {
      int i, j, k;
      lat.Coords(lv, i, j, k);
      Gather(ids, d, i, j, k, background, c);
      std::int32_t badLabels[8];
      int numBad = 0;
      const CubeState before = EvaluateCube(c, badLabels, &numBad);
      if (!before.Bad())
        continue;
      std::int32_t distinct[8];
      int nd = 0;
      for (int q = 0; q < 8; ++q)
      {
        int b = 0;
        while (b < nd && distinct[b] != c[q])
          ++b;
        if (b == nd)
          distinct[nd++] = c[q];
      }
      // Best single move: voxel q of the cube takes label l.
      int bestQ = -1;
      std::int32_t bestL = -1;
      long long bestKey = 0;
      for (int q = 0; q < 8; ++q)
      {
        const int vi = i - 1 + (q & 1), vj = j - 1 + ((q >> 1) & 1), vk = k - 1 + ((q >> 2) & 1);
        if (!d.Inside(vi, vj, vk))
          continue;
        const std::int64_t v = d.Index(vi, vj, vk);
        const std::int32_t old = ids[v];
        if (count[old] == 1 && old != background)
          continue; // the label's last voxel (the outside keeps the background alive)
        const int scoreBefore = scoreAroundVoxel(vi, vj, vk);
        for (int b = 0; b < nd; ++b)
        {
          const std::int32_t l = distinct[b];
          if (l == old || (monotone && priority[l] <= priority[old]))
            continue;
          std::int32_t trial[8];
          std::memcpy(trial, c, sizeof(trial));
          trial[q] = l;
          const int target = EvaluateCube(trial).Score();
          if (target >= before.Score())
            continue;
          ids[v] = l;
          const int delta = scoreAroundVoxel(vi, vj, vk) - scoreBefore;
          ids[v] = old;
          bool join = false;
          for (int a = 0; a < numBad; ++a)
            join = join || badLabels[a] == l;
          // Lexicographic key: total badness change, cured target, join preference, hash.
          const long long key = (static_cast<long long>(delta + 64) << 40) |
            (static_cast<long long>(target) << 36) | (static_cast<long long>(join ? 0 : 1) << 32) |
            Hash(p.Seed, static_cast<std::uint32_t>(lv), static_cast<std::uint32_t>(q * 8 + b));
          if (bestQ < 0 || key < bestKey)
          {
            bestQ = q;
            bestL = l;
            bestKey = key;
          }
        }
      }
      if (bestQ >= 0)
      {
        const int vi = i - 1 + (bestQ & 1), vj = j - 1 + ((bestQ >> 1) & 1),
                  vk = k - 1 + ((bestQ >> 2) & 1);
        const std::int64_t v = d.Index(vi, vj, vk);
        --count[ids[v]];
        ++count[bestL];
        ids[v] = bestL;
        changed.push_back(v);
      }
      else if (monotone)
        MonotoneCubeFallback(ids, d, i, j, k, background, c, distinct, nd, priority, count, rescues,
          result.Lost, changed);
    }
    stats.VoxelsRelabelled = static_cast<std::int64_t>(changed.size());
    result.VoxelsRelabelled += stats.VoxelsRelabelled;
    result.Loops.push_back(stats);
    // Next candidates: the 8 lattice vertices of every changed voxel, and the bad vertices
    // that were left unchanged (phase 1 may find no improving move for them).
    candidates.clear();
    for (const std::int64_t v : changed)
    {
      const int vi = static_cast<int>(v % d.nx);
      const int vj = static_cast<int>((v / d.nx) % d.ny);
      const int vk = static_cast<int>(v / (static_cast<std::int64_t>(d.nx) * d.ny));
      for (int q = 0; q < 8; ++q)
        candidates.push_back(lat.Index(vi + (q & 1), vj + ((q >> 1) & 1), vk + ((q >> 2) & 1)));
    }
    candidates.insert(candidates.end(), bad.begin(), bad.end());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }
  // Verify with a full pass, unless the first (full) pass found nothing to change.
  if (result.VoxelsRelabelled > 0)
    result.Remaining = CountNonManifold(ids, d, background);
  result.Converged = result.Remaining.Total() == 0;
  ReportProgress(progress, 1.0);
  return result;
}

//---------------------------------------------------------------- public: alternation
CureResult CureLabels(std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels,
  const CureParameters& p, const ProgressFunction& progress)
{
  CureResult result;
  if (d.Empty())
  {
    result.Converged = true;
    return result;
  }
  const std::size_t n = d.Size();
  // The input labels, kept to count the voxels relabelled: in 1 or 2 bytes per voxel when the
  // labels fit (every new page costs), else in 4.
  std::vector<std::uint8_t> input8;
  std::vector<std::uint16_t> input16;
  std::vector<std::int32_t> input32;
  if (numLabels <= 256)
    input8.assign(ids, ids + n);
  else if (numLabels <= 65536)
    input16.assign(ids, ids + n);
  else
    input32.assign(ids, ids + n);
  // MM_CURE_TIMING=1 prints the time of each phase to stderr (for benchmarks).
  PhaseTimer timer("cure", "MM_CURE_TIMING");
  auto lap = [&timer](const char* what, int it)
  { timer.Lap("iteration " + std::to_string(it) + " " + what); };
  for (int it = 0; it < p.MaximumIterations; ++it)
  {
    const double base = it == 0 ? 0.0 : 0.5 + 0.5 * (1.0 - 1.0 / (it + 1));
    const double span = it == 0 ? 0.5 : 0.5 / ((it + 1) * (it + 2));
    CureIteration iteration;
    if (p.CureTinyRegions)
    {
      TinyRegionParameters tiny = p.Tiny;
      tiny.Background = background;
      iteration.Tiny = mm::CureTinyRegions(ids, d, numLabels, tiny,
        [&](double f) { return ReportProgress(progress, base + 0.5 * span * f); });
      if (iteration.Tiny.Aborted)
      {
        result.Aborted = true;
        result.Iterations.push_back(iteration);
        return result;
      }
      lap("tiny regions", it);
    }
    if (p.CureNonManifold)
    {
      iteration.NonManifold = mm::CureNonManifold(ids, d, background, numLabels, p.NonManifold,
        [&](double f) { return ReportProgress(progress, base + span * (0.5 + 0.5 * f)); });
      lap("non-manifold", it);
      result.Iterations.push_back(iteration);
      if (iteration.NonManifold.Aborted)
      {
        result.Aborted = true;
        return result;
      }
      if (!iteration.NonManifold.Converged)
      {
        result.Remaining = iteration.NonManifold.Remaining;
        result.Error = "non-manifold cure did not converge within " +
          std::to_string(p.NonManifold.MaximumLoops) +
          " loops: " + std::to_string(result.Remaining.Vertices) + " vertices and " +
          std::to_string(result.Remaining.Edges) + " edges remain";
        return result;
      }
      if (iteration.NonManifold.VoxelsRelabelled == 0 || !p.CureTinyRegions)
      {
        result.Converged = true;
        break;
      }
    }
    else
    {
      result.Iterations.push_back(iteration);
      result.Converged = true;
      break;
    }
  }
  if (!result.Converged)
  {
    result.Error = "the tiny-region and non-manifold cures did not settle within " +
      std::to_string(p.MaximumIterations) + " iterations";
  }
  std::vector<std::int64_t> countBefore(static_cast<std::size_t>(numLabels), 0);
  std::vector<std::int64_t> countAfter(static_cast<std::size_t>(numLabels), 0);
  for (std::size_t v = 0; v < n; ++v)
  {
    const std::int32_t before = !input8.empty() ? input8[v]
      : !input16.empty()                        ? input16[v]
                                                : input32[v];
    result.VoxelsRelabelled += ids[v] != before ? 1 : 0;
    ++countBefore[before];
    ++countAfter[ids[v]];
  }
  for (std::int32_t l = 0; l < numLabels; ++l)
  {
    if (l == background || countBefore[l] == 0 || countAfter[l] != 0)
      continue;
    CureResult::Vanished lost;
    lost.Label = l;
    for (const CureIteration& it : result.Iterations)
      for (const LostLabel& x : it.NonManifold.Lost)
        if (x.Label == l)
          lost.Reason = "the non-manifold cure found no cure of the 2x2x2 cube at voxel (" +
            std::to_string(x.I) + ", " + std::to_string(x.J) + ", " + std::to_string(x.K) +
            ") that keeps its last voxel";
    if (lost.Reason.empty())
      lost.Reason = p.Tiny.KeepLargestRegion
        ? "its voxels were relabelled by the cures"
        : "all its regions were smaller than MinimumRegionSize (KeepLargestRegion is off)";
    result.VanishedLabels.push_back(lost);
  }
  result.FinalRegions = CountRegions(ids, d, numLabels).Regions;
  lap("final count", static_cast<int>(result.Iterations.size()));
  if (p.CureNonManifold && !result.Iterations.empty())
    result.Remaining = result.Iterations.back().NonManifold.Remaining;
  ReportProgress(progress, 1.0);
  return result;
}

} // namespace mm
