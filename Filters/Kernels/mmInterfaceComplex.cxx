// SPDX-License-Identifier: BSD-3-Clause
#include "mmInterfaceComplex.h"

#include "mmParallel.h"

#include <algorithm>
#include <array>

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

double LatticeToWorld::Determinant() const
{
  return this->M[0][0] * (this->M[1][1] * this->M[2][2] - this->M[1][2] * this->M[2][1]) -
    this->M[0][1] * (this->M[1][0] * this->M[2][2] - this->M[1][2] * this->M[2][0]) +
    this->M[0][2] * (this->M[1][0] * this->M[2][1] - this->M[1][1] * this->M[2][0]);
}

//------------------------------------------------------------------------------
void BuildFromVoxels(const std::int32_t* ids, const Dims& d, std::int32_t background,
  int numLabels, const LatticeToWorld& map, InterfaceComplex& out,
  const ProgressFunction& progress)
{
  out.Clear();
  out.NumberOfLabels = numLabels;
  if (d.Empty())
    return;
  const std::int64_t Lx = d.nx + 1, Ly = d.ny + 1, Lz = d.nz + 1;
  auto lattice = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return (k * Ly + j) * Lx + i; };
  struct Quad
  {
    std::int64_t V[4];
    std::int32_t A, B; // A behind (lower index side), B in front
  };
  std::vector<Quad> quads;
  quads.reserve(d.Size() / 8 + 16);
  std::vector<std::int32_t> vertexId(static_cast<std::size_t>(Lx * Ly * Lz), -1);
  auto emit = [&](std::int64_t v0, std::int64_t v1, std::int64_t v2, std::int64_t v3,
                std::int32_t a, std::int32_t b) {
    quads.push_back(Quad{ { v0, v1, v2, v3 }, a, b });
    vertexId[v0] = vertexId[v1] = vertexId[v2] = vertexId[v3] = 0;
  };
  // One sweep over the voxel faces of the three axes (the lower face of every voxel, plus the
  // upper faces on the far border), all labels together.
  for (int k = 0; k <= d.nz; ++k)
  {
    if (!ReportProgress(progress, 0.6 * k / (d.nz + 1)))
      return;
    for (int j = 0; j <= d.ny; ++j)
    {
      for (int i = 0; i <= d.nx; ++i)
      {
        const std::int32_t here = LabelAt(ids, d, i, j, k, background);
        if (j < d.ny && k < d.nz)
        {
          const std::int32_t a = LabelAt(ids, d, i - 1, j, k, background);
          if (a != here) // normal +x: (i,j,k) (i,j+1,k) (i,j+1,k+1) (i,j,k+1)
            emit(lattice(i, j, k), lattice(i, j + 1, k), lattice(i, j + 1, k + 1),
              lattice(i, j, k + 1), a, here);
        }
        if (i < d.nx && k < d.nz)
        {
          const std::int32_t a = LabelAt(ids, d, i, j - 1, k, background);
          if (a != here) // normal +y: (i,j,k) (i,j,k+1) (i+1,j,k+1) (i+1,j,k)
            emit(lattice(i, j, k), lattice(i, j, k + 1), lattice(i + 1, j, k + 1),
              lattice(i + 1, j, k), a, here);
        }
        if (i < d.nx && j < d.ny)
        {
          const std::int32_t a = LabelAt(ids, d, i, j, k - 1, background);
          if (a != here) // normal +z: (i,j,k) (i+1,j,k) (i+1,j+1,k) (i,j+1,k)
            emit(lattice(i, j, k), lattice(i + 1, j, k), lattice(i + 1, j + 1, k),
              lattice(i, j + 1, k), a, here);
        }
      }
    }
  }
  // Number the used lattice vertices in lattice order; world coordinates and label counts.
  std::int32_t next = 0;
  for (std::int64_t k = 0; k < Lz; ++k)
  {
    if (!ReportProgress(progress, 0.6 + 0.3 * k / Lz))
      return;
    for (std::int64_t j = 0; j < Ly; ++j)
    {
      for (std::int64_t i = 0; i < Lx; ++i)
      {
        std::int32_t& id = vertexId[lattice(i, j, k)];
        if (id < 0)
          continue;
        id = next++;
        for (int r = 0; r < 3; ++r)
        {
          out.Points.push_back(map.M[r][0] * i + map.M[r][1] * j + map.M[r][2] * k + map.M[r][3]);
        }
        std::int32_t c[8];
        GatherCube(ids, d, static_cast<int>(i), static_cast<int>(j), static_cast<int>(k),
          background, c);
        std::sort(c, c + 8);
        out.LabelCount.push_back(static_cast<std::uint8_t>(std::unique(c, c + 8) - c));
      }
    }
  }
  // Triangles: fixed diagonal v0-v2; Inner < Outer; mirrored maps flip the winding.
  const bool mirror = map.Determinant() < 0;
  out.Triangles.reserve(quads.size() * 6);
  out.Inner.reserve(quads.size() * 2);
  out.Outer.reserve(quads.size() * 2);
  for (const Quad& q : quads)
  {
    const std::int32_t v[4] = { vertexId[q.V[0]], vertexId[q.V[1]], vertexId[q.V[2]],
      vertexId[q.V[3]] };
    const bool flip = (q.A > q.B) != mirror;
    const std::int32_t inner = std::min(q.A, q.B), outer = std::max(q.A, q.B);
    const std::int32_t tri[2][3] = { { v[0], v[1], v[2] }, { v[0], v[2], v[3] } };
    for (const auto& t : tri)
    {
      if (flip)
      {
        out.Triangles.insert(out.Triangles.end(), { t[0], t[2], t[1] });
      }
      else
      {
        out.Triangles.insert(out.Triangles.end(), { t[0], t[1], t[2] });
      }
      out.Inner.push_back(inner);
      out.Outer.push_back(outer);
    }
  }
  ReportProgress(progress, 1.0);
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
  ParallelFor(blocks, 1, [&](int, std::int64_t b0, std::int64_t b1) {
    for (std::int64_t b = b0; b < b1; ++b)
    {
      double* vol = &partial[static_cast<std::size_t>(b) * nl];
      const std::size_t t0 = nt * static_cast<std::size_t>(b) / static_cast<std::size_t>(blocks);
      const std::size_t t1 = nt * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(blocks);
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
  ParallelFor(static_cast<std::int64_t>(nv), 50000, [&](int, std::int64_t v0, std::int64_t v1) {
    for (std::int64_t v = v0; v < v1; ++v)
      std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1],
        [](const Entry& x, const Entry& y) {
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
    while (e < sorted.size() && std::equal(sorted[e].Sorted, sorted[e].Sorted + 3, sorted[s].Sorted))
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
