// SPDX-License-Identifier: BSD-3-Clause
#include "mmInterfaceComplex.h"

#include "mmParallel.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <unordered_set>

namespace mm
{

void InterfaceComplex::Clear()
{
  this->Points.clear();
  this->Triangles.clear();
  this->Inner.clear();
  this->Outer.clear();
  this->LabelCount.clear();
  this->NumberOfLabels = 0;
}

//------------------------------------------------------------------------------
void BuildFromVoxels(const std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels,
  const LatticeToWorld& map, InterfaceComplex& out, const ProgressFunction& progress)
{
  out.Clear();
  out.NumberOfLabels = numLabels;
  if (d.Empty())
    return;
  const std::int64_t Lx = d.nx + 1, Ly = d.ny + 1, Lz = d.nz + 1;
  auto lattice = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return (k * Ly + j) * Lx + i; };
  // A face: its lowest lattice vertex, its normal axis, the labels behind (lower index side)
  // and in front. Its four corners follow from the base and the axis (see Corners).
  struct Quad
  {
    std::int64_t Base;
    std::int32_t A, B;
    std::int32_t Axis;
  };
  const std::int64_t step[3] = { 1, Lx, Lx * Ly };
  // Corners in the winding of the +axis normal: x (i,j,k) (i,j+1,k) (i,j+1,k+1) (i,j,k+1);
  // y (i,j,k) (i,j,k+1) (i+1,j,k+1) (i+1,j,k); z (i,j,k) (i+1,j,k) (i+1,j+1,k) (i,j+1,k).
  auto corners = [&](const Quad& q, std::int64_t v[4])
  {
    const std::int64_t u = step[(q.Axis + 1) % 3], w = step[(q.Axis + 2) % 3];
    v[0] = q.Base;
    v[1] = q.Base + u;
    v[2] = q.Base + u + w;
    v[3] = q.Base + w;
  };
  std::vector<std::int32_t> vertexId(static_cast<std::size_t>(Lx * Ly * Lz), -1);
  // Used lattice vertices are marked with relaxed atomic stores: slabs share their boundary
  // planes, and every mark writes the same value.
  auto mark = [&](std::int64_t v) { __atomic_store_n(&vertexId[v], 0, __ATOMIC_RELAXED); };
  std::atomic<bool> stop{ false };
  // Progress and abort from the calling thread (chunk 0) only; the other chunks follow `stop`.
  auto report = [&](int chunk, double fraction)
  {
    if (chunk == 0 && !ReportProgress(progress, fraction))
      stop = true;
    return !stop.load(std::memory_order_relaxed);
  };

  // 1. Faces, by slabs of k (in parallel): the lower face of every voxel along the three axes,
  // plus the upper faces on the far border, all labels together. Slab order is k order, so
  // the concatenated lists are the sequential sweep's.
  const std::int64_t planes = d.nz + 1;
  const int slabs = ParallelChunks(planes, 4);
  std::vector<std::vector<Quad>> quads(static_cast<std::size_t>(slabs));
  ParallelFor(planes, 4,
    [&](int chunk, std::int64_t k0, std::int64_t k1)
    {
      std::vector<Quad>& q = quads[static_cast<std::size_t>(chunk)];
      q.reserve(static_cast<std::size_t>(d.Size() / 8 / slabs + 16));
      for (std::int64_t kk = k0; kk < k1; ++kk)
      {
        if (!report(chunk, 0.6 * static_cast<double>(kk - k0) / static_cast<double>(k1 - k0)))
          return;
        const int k = static_cast<int>(kk);
        for (int j = 0; j <= d.ny; ++j)
          for (int i = 0; i <= d.nx; ++i)
          {
            const std::int32_t here = LabelAt(ids, d, i, j, k, background);
            const std::int64_t base = lattice(i, j, k);
            const bool inX = i < d.nx, inY = j < d.ny, inZ = k < d.nz;
            const std::int32_t behind[3] = { inY && inZ ? LabelAt(ids, d, i - 1, j, k, background)
                                                        : here,
              inX && inZ ? LabelAt(ids, d, i, j - 1, k, background) : here,
              inX && inY ? LabelAt(ids, d, i, j, k - 1, background) : here };
            for (std::int32_t axis = 0; axis < 3; ++axis)
              if (behind[axis] != here)
              {
                const Quad f{ base, behind[axis], here, axis };
                std::int64_t v[4];
                corners(f, v);
                for (const std::int64_t c : v)
                  mark(c);
                q.push_back(f);
              }
          }
      }
    });
  if (stop)
    return;

  // 2. Number the used lattice vertices in lattice order: counts per slab of lattice planes,
  // their prefix sums, then ids, world coordinates and label counts (both in parallel, with
  // the same slabs).
  const int vslabs = ParallelChunks(Lz, 4);
  std::vector<std::int64_t> used(static_cast<std::size_t>(vslabs) + 1, 0);
  ParallelFor(Lz, 4,
    [&](int chunk, std::int64_t k0, std::int64_t k1)
    {
      std::int64_t n = 0;
      for (std::int64_t v = lattice(0, 0, k0); v < lattice(0, 0, k1); ++v)
        n += vertexId[v] >= 0;
      used[static_cast<std::size_t>(chunk) + 1] = n;
    });
  for (int c = 0; c < vslabs; ++c)
    used[c + 1] += used[c];
  const std::int64_t nv = used[vslabs];
  out.Points.resize(3 * static_cast<std::size_t>(nv));
  out.LabelCount.resize(static_cast<std::size_t>(nv));
  ParallelFor(Lz, 4,
    [&](int chunk, std::int64_t k0, std::int64_t k1)
    {
      std::int64_t next = used[static_cast<std::size_t>(chunk)];
      for (std::int64_t k = k0; k < k1; ++k)
      {
        if (!report(chunk, 0.6 + 0.3 * static_cast<double>(k - k0) / static_cast<double>(k1 - k0)))
          return;
        for (std::int64_t j = 0; j < Ly; ++j)
          for (std::int64_t i = 0; i < Lx; ++i)
          {
            std::int32_t& id = vertexId[lattice(i, j, k)];
            if (id < 0)
              continue;
            id = static_cast<std::int32_t>(next);
            for (int r = 0; r < 3; ++r)
              out.Points[3 * next + r] =
                map.M[r][0] * i + map.M[r][1] * j + map.M[r][2] * k + map.M[r][3];
            std::int32_t c[8];
            GatherCube(
              ids, d, static_cast<int>(i), static_cast<int>(j), static_cast<int>(k), background, c);
            std::sort(c, c + 8);
            out.LabelCount[next] = static_cast<std::uint8_t>(std::unique(c, c + 8) - c);
            ++next;
          }
      }
    });
  if (stop)
  {
    out.Clear();
    return;
  }

  // 3. Triangles, two per face with the fixed diagonal v0-v2, Inner < Outer; mirrored maps
  // flip the winding. Each slab writes its own range.
  std::vector<std::size_t> firstQuad(quads.size() + 1, 0);
  for (std::size_t c = 0; c < quads.size(); ++c)
    firstQuad[c + 1] = firstQuad[c] + quads[c].size();
  const std::size_t nq = firstQuad.back();
  out.Triangles.resize(6 * nq);
  out.Inner.resize(2 * nq);
  out.Outer.resize(2 * nq);
  const bool mirror = map.Determinant() < 0;
  ParallelFor(static_cast<std::int64_t>(quads.size()), 1,
    [&](int, std::int64_t c0, std::int64_t c1)
    {
      for (std::int64_t c = c0; c < c1; ++c)
      {
        std::size_t t = 2 * firstQuad[static_cast<std::size_t>(c)];
        for (const Quad& q : quads[static_cast<std::size_t>(c)])
        {
          std::int64_t lv[4];
          corners(q, lv);
          const std::int32_t v[4] = { vertexId[lv[0]], vertexId[lv[1]], vertexId[lv[2]],
            vertexId[lv[3]] };
          const bool flip = (q.A > q.B) != mirror;
          const std::int32_t inner = std::min(q.A, q.B), outer = std::max(q.A, q.B);
          const std::int32_t tri[2][3] = { { v[0], v[1], v[2] }, { v[0], v[2], v[3] } };
          for (const auto& tr : tri)
          {
            std::int32_t* o = &out.Triangles[3 * t];
            o[0] = tr[0];
            o[1] = flip ? tr[2] : tr[1];
            o[2] = flip ? tr[1] : tr[2];
            out.Inner[t] = inner;
            out.Outer[t] = outer;
            ++t;
          }
        }
        std::vector<Quad>().swap(quads[static_cast<std::size_t>(c)]);
      }
    });
  ReportProgress(progress, 1.0);
}

//------------------------------------------------------------------------------
std::vector<std::pair<std::int32_t, std::int32_t>> InterfacePairs(
  const std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels)
{
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  if (d.Empty() || numLabels <= 0)
    return pairs;
  // BuildFromVoxels' face rule (a face wherever the labels on its two sides differ, the outside
  // being the background), by slabs of k, each with its set of seen pairs (faces come in
  // patches, so a pair is looked up only when it differs from the one before).
  const std::int64_t planes = d.nz + 1;
  const int slabs = ParallelChunks(planes, 4);
  std::vector<std::unordered_set<std::uint64_t>> seen(static_cast<std::size_t>(slabs));
  auto key = [](std::int32_t a, std::int32_t b)
  {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
      static_cast<std::uint32_t>(std::max(a, b));
  };
  ParallelFor(planes, 4,
    [&](int chunk, std::int64_t k0, std::int64_t k1)
    {
      std::unordered_set<std::uint64_t>& s = seen[static_cast<std::size_t>(chunk)];
      std::uint64_t last = ~std::uint64_t(0);
      for (std::int64_t kk = k0; kk < k1; ++kk)
      {
        const int k = static_cast<int>(kk);
        for (int j = 0; j <= d.ny; ++j)
          for (int i = 0; i <= d.nx; ++i)
          {
            const std::int32_t here = LabelAt(ids, d, i, j, k, background);
            const bool inX = i < d.nx, inY = j < d.ny, inZ = k < d.nz;
            const std::int32_t behind[3] = { inY && inZ ? LabelAt(ids, d, i - 1, j, k, background)
                                                        : here,
              inX && inZ ? LabelAt(ids, d, i, j - 1, k, background) : here,
              inX && inY ? LabelAt(ids, d, i, j, k - 1, background) : here };
            for (const std::int32_t b : behind)
              if (b != here && key(b, here) != last)
              {
                last = key(b, here);
                s.insert(last);
              }
          }
      }
    });
  std::vector<std::uint64_t> keys;
  for (const auto& s : seen)
    keys.insert(keys.end(), s.begin(), s.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  pairs.reserve(keys.size());
  for (const std::uint64_t k : keys)
    pairs.emplace_back(
      static_cast<std::int32_t>(k >> 32), static_cast<std::int32_t>(k & 0xffffffffu));
  return pairs;
}

//------------------------------------------------------------------------------
void GroupByMaterial(const InterfaceComplex& c, MaterialTriangles& out)
{
  const std::size_t nl = static_cast<std::size_t>(c.NumberOfLabels) + 1;
  out.Offsets.assign(nl + 2, 0);
  const std::size_t nt = c.NumberOfTriangles();
  for (std::size_t t = 0; t < nt; ++t)
  {
    ++out.Offsets[c.Inner[t] + 2];
    ++out.Offsets[c.Outer[t] + 2];
  }
  for (std::size_t l = 1; l < out.Offsets.size(); ++l)
    out.Offsets[l] += out.Offsets[l - 1];
  out.Triangles.resize(2 * nt);
  std::vector<std::int64_t> fill(out.Offsets);
  for (std::size_t t = 0; t < nt; ++t)
  {
    out.Triangles[fill[c.Inner[t] + 1]++] = static_cast<std::int64_t>(t) * 2;
    out.Triangles[fill[c.Outer[t] + 1]++] = static_cast<std::int64_t>(t) * 2 + 1;
  }
}

std::vector<double> MaterialVolumes(const InterfaceComplex& c)
{
  const std::size_t nl = static_cast<std::size_t>(c.NumberOfLabels) + 1;
  const std::size_t nt = c.NumberOfTriangles();
  // Partial sums over a fixed number of triangle blocks (a function of the triangle count
  // only), added in block order: the same sums for every thread count.
  const std::int64_t blocks =
    std::max<std::int64_t>(1, std::min<std::int64_t>(64, static_cast<std::int64_t>(nt / 32768)));
  std::vector<double> partial(static_cast<std::size_t>(blocks) * nl, 0.0);
  ParallelFor(blocks, 1,
    [&](int, std::int64_t b0, std::int64_t b1)
    {
      for (std::int64_t b = b0; b < b1; ++b)
      {
        double* vol = &partial[static_cast<std::size_t>(b) * nl];
        const std::size_t t0 = nt * static_cast<std::size_t>(b) / static_cast<std::size_t>(blocks);
        const std::size_t t1 =
          nt * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(blocks);
        for (std::size_t t = t0; t < t1; ++t)
        {
          const double* a = &c.Points[3 * c.Triangles[3 * t]];
          const double* bb = &c.Points[3 * c.Triangles[3 * t + 1]];
          const double* e = &c.Points[3 * c.Triangles[3 * t + 2]];
          const double det = a[0] * (bb[1] * e[2] - bb[2] * e[1]) -
            a[1] * (bb[0] * e[2] - bb[2] * e[0]) + a[2] * (bb[0] * e[1] - bb[1] * e[0]);
          // Outward for Inner (normal points away from it), inward for Outer.
          vol[c.Inner[t] + 1] += det / 6.0;
          vol[c.Outer[t] + 1] -= det / 6.0;
        }
      }
    });
  std::vector<double> vol(nl, 0.0);
  for (std::int64_t b = 0; b < blocks; ++b)
    for (std::size_t l = 0; l < nl; ++l)
      vol[l] += partial[static_cast<std::size_t>(b) * nl + l];
  return vol;
}

void BuildVertexTriangles(const InterfaceComplex& c, VertexTriangles& out)
{
  const std::size_t np = c.NumberOfPoints(), nt = c.NumberOfTriangles();
  out.Offsets.assign(np + 1, 0);
  for (std::size_t t = 0; t < 3 * nt; ++t)
    ++out.Offsets[c.Triangles[t] + 1];
  for (std::size_t v = 0; v < np; ++v)
    out.Offsets[v + 1] += out.Offsets[v];
  out.Triangles.resize(3 * nt);
  std::vector<std::int64_t> fill(out.Offsets.begin(), out.Offsets.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (int a = 0; a < 3; ++a)
      out.Triangles[fill[c.Triangles[3 * t + a]]++] = static_cast<std::int32_t>(t);
}

void ComputeLabelCounts(InterfaceComplex& c, const VertexTriangles& vt)
{
  const std::size_t np = c.NumberOfPoints();
  c.LabelCount.assign(np, 0);
  std::vector<std::int32_t> labels;
  for (std::size_t v = 0; v < np; ++v)
  {
    labels.clear();
    for (std::int64_t e = vt.Offsets[v]; e < vt.Offsets[v + 1]; ++e)
    {
      labels.push_back(c.Inner[vt.Triangles[e]]);
      labels.push_back(c.Outer[vt.Triangles[e]]);
    }
    std::sort(labels.begin(), labels.end());
    c.LabelCount[v] = static_cast<std::uint8_t>(
      std::min<std::ptrdiff_t>(255, std::unique(labels.begin(), labels.end()) - labels.begin()));
  }
}

//------------------------------------------------------------------------------
ComplexBuilder::ComplexBuilder(std::size_t numberOfPoints)
  : NumberOfPoints(numberOfPoints)
{
}

void ComplexBuilder::AddTriangle(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t label)
{
  this->SetTriangle(this->AddTriangles(1), a, b, c, label);
}

std::size_t ComplexBuilder::AddTriangles(std::size_t count)
{
  const std::size_t first = this->Entries.size();
  this->Entries.resize(first + count);
  return first;
}

void ComplexBuilder::SetTriangle(
  std::size_t i, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t label)
{
  Entry& e = this->Entries[i];
  e = Entry{ { a, b, c }, { a, b, c }, label, static_cast<std::int32_t>(i) };
  std::sort(e.Sorted, e.Sorted + 3);
}

bool ComplexBuilder::Finish(
  const std::vector<double>& points, int numberOfLabels, InterfaceComplex& out)
{
  out.Clear();
  out.Points = points;
  out.NumberOfLabels = numberOfLabels;
  // Entries in (sorted vertices, label) order: a counting sort by the smallest vertex, then
  // each vertex's few entries sorted in place (in parallel). Same order as one full sort.
  const std::size_t n = this->Entries.size();
  std::size_t nv = this->NumberOfPoints;
  for (const Entry& e : this->Entries)
    nv = std::max(nv, static_cast<std::size_t>(e.Sorted[0]) + 1);
  std::vector<std::int64_t> start(nv + 1, 0);
  for (const Entry& e : this->Entries)
    ++start[static_cast<std::size_t>(e.Sorted[0]) + 1];
  for (std::size_t v = 0; v < nv; ++v)
    start[v + 1] += start[v];
  std::vector<Entry> sorted(n);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (const Entry& e : this->Entries)
      sorted[fill[static_cast<std::size_t>(e.Sorted[0])]++] = e;
  }
  ParallelFor(static_cast<std::int64_t>(nv), 50000,
    [&](int, std::int64_t v0, std::int64_t v1)
    {
      for (std::int64_t v = v0; v < v1; ++v)
        std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1],
          [](const Entry& x, const Entry& y)
          {
            return x.Sorted[1] != y.Sorted[1] ? x.Sorted[1] < y.Sorted[1]
              : x.Sorted[2] != y.Sorted[2]    ? x.Sorted[2] < y.Sorted[2]
                                              : x.Label < y.Label;
          });
    });
  std::vector<std::int64_t>().swap(start);
  this->InputToComplex.assign(this->Entries.size(), -1);
  bool ok = true;
  for (std::size_t s = 0; s < sorted.size();)
  {
    std::size_t e = s + 1;
    while (
      e < sorted.size() && std::equal(sorted[e].Sorted, sorted[e].Sorted + 3, sorted[s].Sorted))
      ++e;
    const std::int32_t t = static_cast<std::int32_t>(out.Inner.size());
    const Entry& first = sorted[s];
    std::int32_t other = -1;
    if (e - s >= 2)
    {
      other = sorted[s + 1].Label;
      // The second copy must have the opposite orientation (a cyclic shift of the reversal).
      const Entry& second = sorted[s + 1];
      int shift = 0;
      while (shift < 3 && second.V[shift] != first.V[0])
        ++shift;
      ok = ok && shift < 3 && second.V[(shift + 1) % 3] == first.V[2] && other != first.Label;
    }
    ok = ok && e - s <= 2;
    // Store with the normal from the smaller label to the larger: `first` has the smaller label
    // (or is alone, then the exterior -1 is the smaller).
    if (other < 0 || other < first.Label)
    {
      // first's triangle is oriented outward from first.Label = the larger label: reverse it.
      out.Triangles.insert(out.Triangles.end(), { first.V[0], first.V[2], first.V[1] });
      out.Inner.push_back(other);
      out.Outer.push_back(first.Label);
    }
    else
    {
      out.Triangles.insert(out.Triangles.end(), { first.V[0], first.V[1], first.V[2] });
      out.Inner.push_back(first.Label);
      out.Outer.push_back(other);
    }
    for (std::size_t q = s; q < e; ++q)
      this->InputToComplex[sorted[q].Input] = t;
    s = e;
  }
  VertexTriangles vt;
  BuildVertexTriangles(out, vt);
  ComputeLabelCounts(out, vt);
  (void)this->NumberOfPoints;
  return ok;
}

} // namespace mm
