// SPDX-License-Identifier: BSD-3-Clause
// vtkMultiMaterialRemesh on small label volumes whose result can be reasoned about (a cube split
// in two, three slabs, a junction of 4 materials, a one-voxel sheet) and on Brodmann: after
// cure, partition, flow and remesh, every material closed, 2-manifold and oriented with the
// topology of its input, every interface triangle in both materials with opposite orientation,
// no intersecting pair (test-side search), volumes within 0.5 %, junction points in place,
// smallest angle >= 20 degrees, every vertex within 0.5 voxel of the input surface, fewer
// triangles, the same bytes on a second run and with 1 or 2 kernel threads. Error paths too.
#include "mmIntersections.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"
#include "mmVoxelSides.h"

#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmParallel.h"
#include "Kernels/mmRemesh.h"
#include "mmVTKComplex.h"

#include "vtkCellArray.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkMultiMaterialRemesh.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

namespace
{
using mmtest::Mesh;
using P3 = std::array<double, 3>;

vtkSmartPointer<vtkImageData> ToImage(const mmdata::LabelVolume& v)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(v.Dims[0], v.Dims[1], v.Dims[2]);
  img->GetPointData()->SetScalars(mmtest::MakeIntLabels(v));
  return img;
}

/// cure -> partition -> flow -> remesh.
struct Chain
{
  vtkNew<vtkNonManifoldCure> Cure;
  vtkNew<vtkMultiMaterialPartition> Partition;
  vtkNew<vtkConstrainedGeometricFlow> Flow;
  vtkNew<vtkMultiMaterialRemesh> Remesh;
  Chain(vtkImageData* img, double edgeLength, long long minRegion = 1)
  {
    this->Cure->SetInputData(img);
    this->Cure->SetMinimumRegionSize(minRegion);
    this->Partition->SetInputConnection(this->Cure->GetOutputPort());
    this->Flow->SetInputConnection(this->Partition->GetOutputPort(0));
    this->Remesh->SetInputConnection(this->Flow->GetOutputPort());
    this->Remesh->SetTargetEdgeLength(edgeLength);
  }
};

std::vector<Mesh> Meshes(vtkMultiBlockDataSet* mb)
{
  std::vector<Mesh> out(mb->GetNumberOfBlocks());
  for (unsigned b = 0; b < mb->GetNumberOfBlocks(); ++b)
    EXPECT_TRUE(mmtest::ExtractTriangles(vtkPolyData::SafeDownCast(mb->GetBlock(b)), out[b]));
  return out;
}

double BlockLabel(vtkMultiBlockDataSet* mb, unsigned b)
{
  vtkDataArray* a = vtkPolyData::SafeDownCast(mb->GetBlock(b))->GetFieldData()->GetArray("Label");
  return a ? a->GetComponent(0, 0) : -1;
}

P3 At(const Mesh& m, std::int64_t v)
{
  return { m.Points[3 * v], m.Points[3 * v + 1], m.Points[3 * v + 2] };
}

/// Adds to `sum` the edge lengths (and to `n` their number) of the triangles of `m` whose
/// centroid `inside` accepts.
template <typename Inside>
void AddEdgesWhere(const Mesh& m, Inside inside, double& sum, int& n)
{
  for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
  {
    P3 g{ 0, 0, 0 };
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        g[i] += At(m, m.Triangles[3 * t + k])[i] / 3;
    if (!inside(g))
      continue;
    for (int k = 0; k < 3; ++k)
    {
      const P3 a = At(m, m.Triangles[3 * t + k]), b = At(m, m.Triangles[3 * t + (k + 1) % 3]);
      sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
        (a[2] - b[2]) * (a[2] - b[2]));
      ++n;
    }
  }
}

/// Voxel centres of `labels` (axis-aligned, point data) not inside their own material's mesh
/// alone, by ray parity (mmVoxelSides.h); -1 when the image does not suit the check.
long long WrongSideCentres(vtkImageData* labels, vtkMultiBlockDataSet* out, long long* tested)
{
  const double* dir = labels->GetDirectionMatrix()->GetData();
  for (int r = 0; r < 9; ++r)
    if (dir[r] != (r % 4 == 0 ? 1.0 : 0.0))
      return -1;
  int dims[3];
  double origin[3], spacing[3];
  labels->GetDimensions(dims);
  labels->GetOrigin(origin);
  labels->GetSpacing(spacing);
  vtkDataArray* arr = labels->GetPointData()->GetScalars();
  if (!arr)
    return -1;
  std::vector<long long> values(static_cast<std::size_t>(arr->GetNumberOfTuples()));
  for (vtkIdType p = 0; p < arr->GetNumberOfTuples(); ++p)
    values[static_cast<std::size_t>(p)] = static_cast<long long>(arr->GetComponent(p, 0));
  std::vector<Mesh> meshes = Meshes(out);
  std::vector<long long> labelOfMesh;
  for (unsigned b = 0; b < out->GetNumberOfBlocks(); ++b)
    labelOfMesh.push_back(static_cast<long long>(BlockLabel(out, b)));
  const mmcheck::VoxelSides r =
    mmcheck::CheckVoxelCentreSides(meshes, labelOfMesh, values, dims, origin, spacing);
  if (tested)
    *tested = r.Tested;
  return r.Wrong;
}

/// A triangle as its three corners, rotated so the smallest comes first (orientation kept).
std::array<P3, 3> Key(const P3& a, const P3& b, const P3& c)
{
  std::array<P3, 3> k{ a, b, c };
  const int m = (k[1] < k[0] && k[1] < k[2]) ? 1 : (k[2] < k[0] && k[2] < k[1]) ? 2 : 0;
  std::rotate(k.begin(), k.begin() + m, k.end());
  return k;
}

double SmallestAngle(const P3& a, const P3& b, const P3& c)
{
  auto angle = [](const P3& o, const P3& p, const P3& q)
  {
    const P3 u{ p[0] - o[0], p[1] - o[1], p[2] - o[2] }, v{ q[0] - o[0], q[1] - o[1], q[2] - o[2] };
    const double d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return std::acos(std::max(-1.0, std::min(1.0, d / (nu * nv)))) * 180.0 / M_PI;
  };
  return std::min({ angle(a, b, c), angle(b, c, a), angle(c, a, b) });
}

/// Distance from p to triangle (a, b, c), test-side: the plane when the foot is inside,
/// else the nearest edge.
double PointTriangleDistance(const P3& p, const P3& a, const P3& b, const P3& c)
{
  auto sub = [](const P3& x, const P3& y) { return P3{ x[0] - y[0], x[1] - y[1], x[2] - y[2] }; };
  auto dot = [](const P3& x, const P3& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  auto cross = [](const P3& x, const P3& y) {
    return P3{ x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0] };
  };
  auto segment = [&](const P3& u, const P3& w)
  {
    const P3 d = sub(w, u);
    const double l2 = dot(d, d);
    const double t = l2 > 0 ? std::max(0.0, std::min(1.0, dot(sub(p, u), d) / l2)) : 0.0;
    const P3 q{ u[0] + t * d[0], u[1] + t * d[1], u[2] + t * d[2] };
    return std::sqrt(dot(sub(p, q), sub(p, q)));
  };
  const P3 n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  if (nn > 0)
  {
    const double s = dot(sub(p, a), n) / nn;
    const P3 f{ p[0] - s * n[0], p[1] - s * n[1], p[2] - s * n[2] };
    const bool inside = dot(cross(sub(b, a), sub(f, a)), n) >= 0 &&
      dot(cross(sub(c, b), sub(f, b)), n) >= 0 && dot(cross(sub(a, c), sub(f, c)), n) >= 0;
    if (inside)
      return std::fabs(s) * std::sqrt(nn);
  }
  return std::min({ segment(a, b), segment(b, c), segment(c, a) });
}

/// Sorted Euler characteristics of a mesh's components (its topology, component by component).
std::vector<std::int64_t> Topology(const Mesh& m)
{
  const auto r = mmcheck::CheckTriangleMesh(
    m.Points.data(), m.NumberOfPoints(), m.Triangles.data(), m.NumberOfTriangles());
  std::vector<std::int64_t> e;
  for (const auto& c : r.Surface.Components)
    e.push_back(c.Euler());
  std::sort(e.begin(), e.end());
  return e;
}

struct Figures
{
  std::int64_t TrianglesBefore = 0, TrianglesAfter = 0;
  double MinimumAngle = 180, WorstVolumeError = 0, MaximumDistance = 0;
};

/// Every guarantee of the remesh, checked test-side. `before`: the flow's output.
Figures CheckRemesh(vtkMultiBlockDataSet* before, vtkMultiBlockDataSet* after, double voxel,
  bool bruteForceDistance = true)
{
  Figures f;
  EXPECT_EQ(before->GetNumberOfBlocks(), after->GetNumberOfBlocks());
  if (before->GetNumberOfBlocks() != after->GetNumberOfBlocks())
    return f;
  const std::vector<Mesh> m0 = Meshes(before), m1 = Meshes(after);
  std::map<double, unsigned> blockOf;
  for (unsigned b = 0; b < m1.size(); ++b)
    blockOf[BlockLabel(after, b)] = b;
  std::map<unsigned, std::set<std::array<P3, 3>>> reversed; // block -> triangles it must hold
  for (unsigned b = 0; b < m1.size(); ++b)
  {
    SCOPED_TRACE("block " + std::to_string(b));
    const Mesh& m = m1[b];
    f.TrianglesBefore += static_cast<std::int64_t>(m0[b].NumberOfTriangles());
    f.TrianglesAfter += static_cast<std::int64_t>(m.NumberOfTriangles());
    const auto r = mmcheck::CheckTriangleMesh(
      m.Points.data(), m.NumberOfPoints(), m.Triangles.data(), m.NumberOfTriangles());
    EXPECT_TRUE(r.Ok()) << r.Surface;
    EXPECT_EQ(Topology(m0[b]), Topology(m)) << "components / genus changed";
    const auto r0 = mmcheck::CheckTriangleMesh(m0[b].Points.data(), m0[b].NumberOfPoints(),
      m0[b].Triangles.data(), m0[b].NumberOfTriangles());
    if (BlockLabel(after, b) != 0) // the background's volume is free
    {
      const double e = std::fabs(r.SignedVolume - r0.SignedVolume) / std::fabs(r0.SignedVolume);
      EXPECT_LE(e, 0.005);
      f.WorstVolumeError = std::max(f.WorstVolumeError, e);
    }
    // Shared interfaces: a triangle of this block with (this, other) in BoundaryLabels is in
    // the other block, reversed.
    vtkPolyData* pd = vtkPolyData::SafeDownCast(after->GetBlock(b));
    vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels");
    EXPECT_NE(bl, nullptr);
    if (!bl)
      return f;
    for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
    {
      const P3 a = At(m, m.Triangles[3 * t]), c1 = At(m, m.Triangles[3 * t + 1]),
               c2 = At(m, m.Triangles[3 * t + 2]);
      f.MinimumAngle = std::min(f.MinimumAngle, SmallestAngle(a, c1, c2));
    }
    for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
    {
      const double other = bl->GetComponent(static_cast<vtkIdType>(t), 1);
      EXPECT_EQ(bl->GetComponent(static_cast<vtkIdType>(t), 0), BlockLabel(after, b));
      const auto it = blockOf.find(other);
      if (it == blockOf.end())
        continue; // the outside of a generic multiblock
      const P3 a = At(m, m.Triangles[3 * t]), c1 = At(m, m.Triangles[3 * t + 1]),
               c2 = At(m, m.Triangles[3 * t + 2]);
      reversed[it->second].insert(Key(a, c2, c1)); // must be in the other block
    }
  }
  // Every interface triangle is in the other block, reversed.
  {
    std::int64_t missing = 0;
    for (const auto& kv : reversed)
    {
      std::set<std::array<P3, 3>> owned;
      const Mesh& m = m1[kv.first];
      for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
        owned.insert(Key(
          At(m, m.Triangles[3 * t]), At(m, m.Triangles[3 * t + 1]), At(m, m.Triangles[3 * t + 2])));
      for (const auto& k : kv.second)
        missing += owned.count(k) == 0;
    }
    EXPECT_EQ(missing, 0) << "interface triangles not shared with opposite orientation";
  }
  EXPECT_EQ(mmcheck::CountIntersections(m1, 2.0 * voxel), 0);
  EXPECT_GE(f.MinimumAngle, 20.0 - 1e-6);
  EXPECT_LT(f.TrianglesAfter, f.TrianglesBefore);
  // Junction points (LabelCount >= 4 in the flow's output) are all there, unmoved.
  {
    std::set<P3> outPoints;
    for (const Mesh& m : m1)
      for (std::size_t v = 0; v < m.NumberOfPoints(); ++v)
        outPoints.insert(At(m, static_cast<std::int64_t>(v)));
    std::int64_t lost = 0, junctions = 0;
    for (unsigned b = 0; b < m0.size(); ++b)
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(before->GetBlock(b));
      vtkDataArray* lc = pd->GetPointData()->GetArray("LabelCount");
      EXPECT_NE(lc, nullptr);
      if (!lc)
        continue;
      for (vtkIdType v = 0; v < pd->GetNumberOfPoints(); ++v)
        if (lc->GetComponent(v, 0) >= 4)
        {
          ++junctions;
          lost += outPoints.count(At(m0[b], v)) == 0;
        }
    }
    EXPECT_EQ(lost, 0) << "of " << junctions << " junction point entries";
  }
  // Every vertex within 0.5 voxel of the input surface (brute force over the input).
  if (bruteForceDistance)
    for (unsigned b = 0; b < m1.size(); ++b)
    {
      const Mesh &in = m0[b], &out = m1[b];
      for (std::size_t v = 0; v < out.NumberOfPoints(); ++v)
      {
        const P3 p = At(out, static_cast<std::int64_t>(v));
        double d = 1e300;
        for (std::size_t t = 0; t < in.NumberOfTriangles() && d > 1e-12; ++t)
          d = std::min(d,
            PointTriangleDistance(p, At(in, in.Triangles[3 * t]), At(in, in.Triangles[3 * t + 1]),
              At(in, in.Triangles[3 * t + 2])));
        f.MaximumDistance = std::max(f.MaximumDistance, d / voxel);
      }
    }
  EXPECT_LE(f.MaximumDistance, 0.5);
  return f;
}

/// All points and connectivity of every block, as bytes.
std::string Bytes(vtkMultiBlockDataSet* mb)
{
  std::string s;
  for (unsigned b = 0; b < mb->GetNumberOfBlocks(); ++b)
  {
    Mesh m;
    EXPECT_TRUE(mmtest::ExtractTriangles(vtkPolyData::SafeDownCast(mb->GetBlock(b)), m));
    s.append(reinterpret_cast<const char*>(m.Points.data()), m.Points.size() * sizeof(double));
    s.append(
      reinterpret_cast<const char*>(m.Triangles.data()), m.Triangles.size() * sizeof(std::int64_t));
  }
  return s;
}

/// Run the chain on `v`, check everything, print the figures; the flow's output and the
/// remeshed bytes for determinism checks.
Figures RunAndCheck(const mmdata::LabelVolume& v, double edgeLength, std::string* bytes = nullptr,
  bool adaptive = false)
{
  auto img = ToImage(v);
  Chain c(img, edgeLength);
  c.Remesh->SetAdaptive(adaptive);
  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(c.Remesh, errors);
  c.Remesh->Update();
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
  EXPECT_TRUE(c.Remesh->GetValid());
  const Figures f = CheckRemesh(c.Flow->GetOutput(), c.Remesh->GetOutput(), 1.0);
  std::cout << "  triangles " << f.TrianglesBefore << " -> " << f.TrianglesAfter
            << ", smallest angle " << f.MinimumAngle << ", worst volume error "
            << 100 * f.WorstVolumeError << " %, max distance " << f.MaximumDistance << " voxel\n";
  if (bytes)
    *bytes = Bytes(c.Remesh->GetOutput());
  return f;
}

mmdata::LabelVolume Box(int n)
{
  return mmdata::LabelVolume(n, n, n, 0);
}

void Fill(mmdata::LabelVolume& v, int x0, int x1, int y0, int y1, int z0, int z1, int label)
{
  for (int k = z0; k < z1; ++k)
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i)
        v.Labels[v.Index(i, j, k)] = label;
}

TEST(Remesh, CubeSplitInTwo)
{
  mmdata::LabelVolume v = Box(16);
  Fill(v, 2, 8, 2, 14, 2, 14, 1);
  Fill(v, 8, 14, 2, 14, 2, 14, 2);
  RunAndCheck(v, 2.0);
}

TEST(Remesh, ThreeSlabs)
{
  mmdata::LabelVolume v = Box(16);
  Fill(v, 2, 14, 2, 14, 2, 6, 1);
  Fill(v, 2, 14, 2, 14, 6, 10, 2);
  Fill(v, 2, 14, 2, 14, 10, 14, 3);
  RunAndCheck(v, 2.0);
}

TEST(Remesh, JunctionOfFourMaterials)
{
  mmdata::LabelVolume v = Box(16);
  Fill(v, 2, 8, 2, 8, 2, 14, 1);
  Fill(v, 8, 14, 2, 8, 2, 14, 2);
  Fill(v, 2, 8, 8, 14, 2, 14, 3);
  Fill(v, 8, 14, 8, 14, 2, 14, 4);
  RunAndCheck(v, 2.0);
}

TEST(Remesh, OneVoxelSheet)
{
  // A one-voxel sheet of material 2 between two blocks of 1 and 3, and a free one-voxel plate.
  mmdata::LabelVolume v = Box(18);
  Fill(v, 2, 16, 2, 16, 2, 6, 1);
  Fill(v, 2, 16, 2, 16, 6, 7, 2);
  Fill(v, 2, 16, 2, 16, 7, 11, 3);
  Fill(v, 3, 15, 3, 15, 14, 15, 4);
  RunAndCheck(v, 2.0);
}

TEST(Remesh, EdgeLengthsAndDeterminism)
{
  mmdata::LabelVolume v = Box(20);
  Fill(v, 2, 18, 2, 18, 2, 18, 1);
  Fill(v, 6, 14, 6, 14, 6, 14, 2); // a cube inside a cube
  Fill(v, 9, 18, 9, 18, 9, 18, 3); // and a third material cutting into both
  const int saved = mm::GetNumberOfThreads();
  std::string one, again, two;
  mm::SetNumberOfThreads(1);
  const Figures f15 = RunAndCheck(v, 1.5, &one);
  RunAndCheck(v, 1.5, &again);
  mm::SetNumberOfThreads(2);
  RunAndCheck(v, 1.5, &two);
  mm::SetNumberOfThreads(saved);
  EXPECT_TRUE(one == again) << "two runs differ";
  EXPECT_TRUE(one == two) << "1 and 2 threads differ";
  // The adaptive mode too (its sizing: curvature and the feature-size rays).
  std::string adaptiveOne, adaptiveTwo;
  mm::SetNumberOfThreads(1);
  RunAndCheck(v, 1.5, &adaptiveOne, true);
  mm::SetNumberOfThreads(2);
  RunAndCheck(v, 1.5, &adaptiveTwo, true);
  mm::SetNumberOfThreads(saved);
  EXPECT_TRUE(adaptiveOne == adaptiveTwo) << "adaptive: 1 and 2 threads differ";
  EXPECT_FALSE(adaptiveOne == one) << "adaptive gives the isotropic mesh";
  const Figures f3 = RunAndCheck(v, 3.0);
  EXPECT_LT(f3.TrianglesAfter, f15.TrianglesAfter) << "a longer target gives fewer triangles";
}

// The rounds' collapses, flips and relaxations run in parallel over spatial cells of side
// 3 max(8, 4 L) voxels, 8 colours of them in turn. A ball of radius 27 cut into four materials,
// with a fifth ball of radius 8 inside, in a box of 64: at L = 2 the cells are 24 voxels, 4 per
// axis over the grown box, so every colour has several cells working at once. The output is
// the same to the byte with 1 and 2 threads, and every guarantee holds.
TEST(Remesh, CellsInParallel)
{
  const int n = 64;
  mmdata::LabelVolume v = Box(n);
  const double c = 0.5 * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double r2 = (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c);
        std::int32_t l = 0;
        if (r2 < 27.0 * 27.0)
          l = 1 + (i > c + 0.3 * (j - c) ? 1 : 0) + (k > c ? 2 : 0);
        if ((i - 19.2) * (i - 19.2) + (j - 38.4) * (j - 38.4) + (k - c) * (k - c) < 8.0 * 8.0)
          l = 5;
        v.Labels[v.Index(i, j, k)] = l;
      }
  const int saved = mm::GetNumberOfThreads();
  std::string one, two;
  mm::SetNumberOfThreads(1);
  RunAndCheck(v, 2.0, &one);
  mm::SetNumberOfThreads(2);
  RunAndCheck(v, 2.0, &two);
  mm::SetNumberOfThreads(saved);
  EXPECT_FALSE(one.empty());
  EXPECT_TRUE(one == two) << "1 and 2 threads differ";
}

// Adaptive: where the surface is curved the edges get shorter. A cube of 16 voxels (flat faces,
// edges rounded by the flow) and a ball of radius 3.5 (radius of curvature under 4 L): at L = 3
// the ball gets at least 20 % more triangles than the isotropic remesh gives it, the middle of a
// cube face keeps its edge length, and every guarantee holds for both.
TEST(Remesh, AdaptiveRefinesWhereCurved)
{
  mmdata::LabelVolume v = Box(32);
  Fill(v, 2, 18, 2, 18, 2, 18, 1);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
        if ((i - 25.3) * (i - 25.3) + (j - 24.8) * (j - 24.8) + (k - 25.1) * (k - 25.1) <=
          3.5 * 3.5)
          v.Labels[v.Index(i, j, k)] = 2;
  auto img = ToImage(v);
  std::map<double, std::int64_t> counts[2];
  double faceEdge[2] = { 0, 0 }; // mean edge length in the middle of the cube's face z = 1.5
  for (int adaptive = 0; adaptive < 2; ++adaptive)
  {
    SCOPED_TRACE(adaptive ? "adaptive" : "isotropic");
    Chain c(img, 3.0);
    c.Remesh->SetAdaptive(adaptive != 0);
    vtkNew<mmtest::ErrorObserver> errors;
    mmtest::Watch(c.Remesh, errors);
    c.Remesh->Update();
    EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
    ASSERT_TRUE(c.Remesh->GetValid());
    CheckRemesh(c.Flow->GetOutput(), c.Remesh->GetOutput(), 1.0);
    vtkMultiBlockDataSet* out = c.Remesh->GetOutput();
    const std::vector<Mesh> meshes = Meshes(out);
    for (unsigned b = 0; b < out->GetNumberOfBlocks(); ++b)
    {
      counts[adaptive][BlockLabel(out, b)] =
        vtkPolyData::SafeDownCast(out->GetBlock(b))->GetNumberOfCells();
      if (BlockLabel(out, b) != 1)
        continue;
      double sum = 0;
      int n = 0;
      AddEdgesWhere(
        meshes[b],
        [](const P3& c)
        { return !(c[2] > 2.0 || std::fabs(c[0] - 9.5) > 2.5 || std::fabs(c[1] - 9.5) > 2.5); },
        sum, n);
      faceEdge[adaptive] = n ? sum / n : 0;
    }
  }
  std::cout << "  ball " << counts[0][2] << " -> " << counts[1][2] << " triangles, cube "
            << counts[0][1] << " -> " << counts[1][1] << "\n";
  EXPECT_GT(counts[1][2], counts[0][2] * 6 / 5) << "the ball: at least 20 % more triangles";
  std::cout << "  mean edge in the middle of a cube face: " << faceEdge[0] << " -> " << faceEdge[1]
            << "\n";
  // Where the surface is flat the adaptive length is L, as the isotropic one.
  EXPECT_GT(faceEdge[1], 0.9 * faceEdge[0]);
}

// Adaptive and the local feature size (issue 15): a slab of material 2, 3 voxels thick and
// 16 x 24 wide, against a block of material 1, 12 voxels thick. At L = 4 the slab's walls are
// 3 voxels apart (2 to 4 after the flow), so its local length is at most half the thickness
// measured at each vertex, while the middle of the block's top face (nearly flat, its opposite
// wall 12 voxels away: beyond the rays' 2 L) keeps about L.
// The remeshed slab has shorter edges than the block's face, and every guarantee holds.
TEST(Remesh, AdaptiveFollowsFeatureSize)
{
  mmdata::LabelVolume v(34, 30, 18, 0);
  Fill(v, 2, 16, 2, 28, 2, 14, 1); // the block: z 1.5 .. 13.5
  Fill(v, 16, 32, 2, 28, 2, 5, 2); // the slab: z 1.5 .. 4.5, x 15.5 .. 31.5
  auto img = ToImage(v);
  const double L = 4.0;
  Chain c(img, L);
  c.Remesh->SetAdaptive(true);
  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(c.Remesh, errors);
  c.Remesh->Update();
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
  ASSERT_TRUE(c.Remesh->GetValid());
  CheckRemesh(c.Flow->GetOutput(), c.Remesh->GetOutput(), 1.0);

  // The sizing on the flow's output (the remesh's input).
  mm::InterfaceComplex complex;
  mmComplexMapping mapping;
  std::string error;
  ASSERT_TRUE(mmMaterialsToComplex(c.Flow->GetOutput(), complex, mapping, error)) << error;
  mm::RemeshParameters p;
  p.TargetEdgeLength = L;
  p.VoxelSize = mapping.VoxelSize;
  p.Adaptive = true;
  std::vector<double> thickness;
  const std::vector<double> s = mm::AdaptiveEdgeLengths(complex, p, &thickness);
  ASSERT_EQ(s.size(), complex.NumberOfPoints());
  const double floor = std::min(0.4 * L, 1.0);
  double slabMax = 0, faceMin = 1e300;
  int slabN = 0, faceN = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    const double* x = &complex.Points[3 * i];
    EXPECT_GE(s[i], floor - 1e-12);
    EXPECT_LE(s[i], L + 1e-12);
    if (std::isfinite(thickness[i]))
    {
      EXPECT_LE(s[i], std::max(floor, 0.5 * thickness[i]) + 1e-12) << "at vertex " << i;
    }
    // The slab's walls, away from its rim and from the block.
    if (x[0] > 19 && x[0] < 28 && x[1] > 6 && x[1] < 24 &&
      (std::fabs(x[2] - 1.5) < 0.3 || std::fabs(x[2] - 4.5) < 0.3))
    {
      ++slabN;
      EXPECT_GT(thickness[i], 2.0); // each wall between its voxel centres: z 1 .. 2, 4 .. 5
      EXPECT_LT(thickness[i], 4.0);
      slabMax = std::max(slabMax, s[i]);
    }
    // The middle of the block's top face.
    if (x[0] > 5 && x[0] < 12 && x[1] > 9 && x[1] < 21 && std::fabs(x[2] - 13.5) < 0.3)
    {
      ++faceN;
      faceMin = std::min(faceMin, s[i]);
      EXPECT_FALSE(std::isfinite(thickness[i])) << "no wall within 2 L";
    }
  }
  std::cout << "  slab: " << slabN << " vertices, longest local length " << slabMax
            << "; block face: " << faceN << " vertices, shortest " << faceMin << "\n";
  ASSERT_GT(slabN, 50);
  ASSERT_GT(faceN, 20);
  EXPECT_LE(slabMax, 0.5 * 4.0);
  EXPECT_GE(faceMin, 0.9 * L); // the flow's face is not quite flat: curvature alone

  // The remesh follows it: the slab's mean edge well below the block face's.
  auto meanEdge = [&](auto inside)
  {
    double sum = 0;
    int n = 0;
    for (const Mesh& m : Meshes(c.Remesh->GetOutput()))
      AddEdgesWhere(m, inside, sum, n);
    return n ? sum / n : 0.0;
  };
  const double slabEdge = meanEdge(
    [](const P3& g) { return g[0] > 19 && g[0] < 28 && g[1] > 6 && g[1] < 24 && g[2] < 5.5; });
  const double faceEdge = meanEdge(
    [](const P3& g) { return g[0] > 4 && g[0] < 13 && g[1] > 8 && g[1] < 22 && g[2] > 13; });
  std::cout << "  mean remeshed edge: slab " << slabEdge << ", block face " << faceEdge << "\n";
  EXPECT_GT(slabEdge, 0);
  EXPECT_LT(slabEdge, 0.6 * faceEdge);
}

/// Winding number of closed mesh m around q (solid angles of its triangles, Van Oosterom and
/// Strackee's formula): 1 inside, 0 outside.
double Winding(const Mesh& m, const double* q)
{
  double sum = 0;
  for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
  {
    P3 r[3];
    double l[3];
    for (int k = 0; k < 3; ++k)
    {
      for (int i = 0; i < 3; ++i)
        r[k][i] = m.Points[3 * m.Triangles[3 * t + k] + i] - q[i];
      l[k] = std::sqrt(r[k][0] * r[k][0] + r[k][1] * r[k][1] + r[k][2] * r[k][2]);
    }
    auto dot = [](const P3& x, const P3& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
      r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
      r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    const double den =
      l[0] * l[1] * l[2] + dot(r[0], r[1]) * l[2] + dot(r[1], r[2]) * l[0] + dot(r[2], r[0]) * l[1];
    sum += 2 * std::atan2(det, den);
  }
  return sum / (4 * M_PI);
}

// Issue 15: fewer than 0.1 % of the voxel centres on the wrong side of the remeshed surfaces
// (a centre is wrong when it is not inside its own material's mesh alone), on a sphere and on
// random blobs with junction curves and points: none, by construction.
TEST(Remesh, VoxelCentresOnTheRightSide)
{
  for (int which = 0; which < 2; ++which)
  {
    SCOPED_TRACE(which ? "blobs" : "sphere");
    const mmdata::LabelVolume v =
      which ? mmdata::RandomBlobs(20, 20, 20, 4, 11) : mmdata::Sphere(20, 7.3);
    auto img = ToImage(v);
    Chain c(img, 2.0, 8);
    c.Remesh->Update();
    ASSERT_TRUE(c.Remesh->GetValid());
    CheckRemesh(c.Flow->GetOutput(), c.Remesh->GetOutput(), 1.0);
    vtkImageData* cured = c.Cure->GetOutput();
    for (int stage = 0; stage < 2; ++stage)
    {
      vtkMultiBlockDataSet* out = stage ? c.Remesh->GetOutput() : c.Flow->GetOutput();
      const std::vector<Mesh> meshes = Meshes(out);
      vtkDataArray* labels = cured->GetPointData()->GetScalars();
      long long wrong = 0, tested = 0;
      for (vtkIdType p = 0; p < cured->GetNumberOfPoints(); ++p)
      {
        double q[3];
        cured->GetPoint(p, q);
        const double own = labels->GetComponent(p, 0);
        bool bad = false;
        for (unsigned b = 0; b < meshes.size(); ++b)
          bad = bad || std::fabs(Winding(meshes[b], q) - (BlockLabel(out, b) == own ? 1 : 0)) > 0.5;
        wrong += bad;
        ++tested;
      }
      std::cout << "  " << (stage ? "remesh: " : "flow: ") << wrong << " of " << tested
                << " voxel centres on the wrong side (" << 100.0 * wrong / tested << " %)\n";
      if (stage == 0)
        EXPECT_EQ(wrong, 0) << "the flow's guarantee (checks the checker)";
      else
        // The remesh refuses every operation that would move a voxel centre to another
        // material (the input has none on the wrong side): none may be wrong, on the sphere
        // and on blobs of 3-6 voxels alike (2.8 % were before that guard).
        EXPECT_EQ(wrong, 0);
    }
  }
}

TEST(Remesh, OneClickFilter)
{
  // RemeshEdgeLength on the one-click filter: port 0 is the remesh of its own flow's output,
  // byte for byte as the remesh filter run by hand on it; off (0) leaves the flow's output.
  mmdata::LabelVolume v = Box(16);
  Fill(v, 2, 8, 2, 14, 2, 14, 1);
  Fill(v, 8, 14, 2, 14, 2, 14, 2);
  auto img = ToImage(v);
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(img);
  mesh->Update();
  const std::string flowOnly = Bytes(mesh->GetOutput());
  mesh->SetRemeshEdgeLength(2.0);
  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(mesh, errors);
  mesh->Update();
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
  EXPECT_GT(mesh->GetRemeshTime(), 0.0);
  vtkNew<vtkMultiMaterialRemesh> byHand;
  byHand->SetInputData(mesh->GetFlowFilter()->GetOutput());
  byHand->SetTargetEdgeLength(2.0);
  byHand->Update();
  EXPECT_TRUE(Bytes(mesh->GetOutput()) == Bytes(byHand->GetOutput()));
  EXPECT_FALSE(Bytes(mesh->GetOutput()) == flowOnly);
  CheckRemesh(mesh->GetFlowFilter()->GetOutput(), mesh->GetOutput(), 1.0);
  mesh->SetRemeshEdgeLength(0);
  mesh->Update();
  EXPECT_TRUE(Bytes(mesh->GetOutput()) == flowOnly);
}

TEST(Remesh, EmptyAndBadInput)
{
  {
    vtkNew<vtkMultiBlockDataSet> empty;
    vtkNew<vtkMultiMaterialRemesh> r;
    vtkNew<mmtest::ErrorObserver> errors;
    mmtest::Watch(r, errors);
    r->SetInputData(empty);
    r->Update();
    EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
    EXPECT_EQ(r->GetOutput()->GetNumberOfBlocks(), 0u);
  }
  {
    // A block with a quad: refused.
    vtkNew<vtkPoints> pts;
    for (int i = 0; i < 4; ++i)
      pts->InsertNextPoint(i & 1, i >> 1, 0);
    vtkNew<vtkCellArray> cells;
    const vtkIdType quad[4] = { 0, 1, 3, 2 };
    cells->InsertNextCell(4, quad);
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(cells);
    vtkNew<vtkMultiBlockDataSet> mb;
    mb->SetBlock(0, pd);
    vtkNew<vtkMultiMaterialRemesh> r;
    vtkNew<mmtest::ErrorObserver> errors;
    mmtest::Watch(r, errors);
    r->SetInputData(mb);
    r->Update();
    EXPECT_GT(errors->Errors, 0);
  }
}

// An atlas at 2 voxels: every guarantee, issue 15's quality target (under 1 % below 30
// degrees), one run, every voxel centre in its own material; and the triangle count against the
// issue's cap (a quarter of the voxel-face mesh's triangles).
void CheckAtlasAtTwoVoxels(const std::string& file, vtkIdType cap)
{
  const std::string path = std::string(MM_ATLAS_DIR) + "/" + file;
  if (!std::ifstream(path).good())
    GTEST_SKIP() << path << " missing (apt-get install mricron-data)";
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  Chain c(reader->GetOutput(), 2.0, 64);
  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(c.Remesh, errors);
  c.Remesh->Update();
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
  ASSERT_TRUE(c.Remesh->GetValid());
  EXPECT_EQ(c.Remesh->GetNumberOfIntersections(), 0);
  // The brute-force distance is quadratic: the filter's own grid figure is checked instead.
  EXPECT_LE(c.Remesh->GetMaximumDistanceDone(), 0.5);
  const Figures f = CheckRemesh(c.Flow->GetOutput(), c.Remesh->GetOutput(), 1.0, false);
  std::cout << "  " << file << " at 2 voxels: triangles (per-material sum) " << f.TrianglesBefore
            << " -> " << f.TrianglesAfter << " (cap " << cap << "), smallest angle "
            << f.MinimumAngle << ", below 30: " << 100 * c.Remesh->GetShareBelow30Degrees()
            << " %, worst volume error " << 100 * f.WorstVolumeError << " %, max distance "
            << c.Remesh->GetMaximumDistanceDone() << " voxel\n";
  EXPECT_LE(f.TrianglesAfter, cap);
  EXPECT_LT(c.Remesh->GetShareBelow30Degrees(), 0.01);
  // One run: no re-run to clear intersections (each costs the whole remesh again). Until the
  // volume correction tested its moves against the fans of junction vertices, it left 4 crossing
  // pairs at one junction curve vertex of Brodmann, and a second run was needed.
  vtkDataArray* runs = c.Remesh->GetOutput()->GetFieldData()->GetArray("RemeshRuns");
  ASSERT_NE(runs, nullptr);
  std::cout << "  runs: " << runs->GetComponent(0, 0) << "\n";
  EXPECT_EQ(runs->GetComponent(0, 0), 1);
  // Every voxel centre in its own material (the flow's output has them all there).
  long long tested = 0;
  const long long wrong = WrongSideCentres(c.Cure->GetOutput(), c.Remesh->GetOutput(), &tested);
  std::cout << "  voxel centres on the wrong side: " << wrong << " of " << tested
            << " (voxel centre, material) pairs\n";
  EXPECT_EQ(wrong, 0);
}

// The cap: a quarter of 1,230,068.
TEST(Remesh, Brodmann)
{
  CheckAtlasAtTwoVoxels("brodmann.nii.gz", 307517);
}

// The same guarantees on AAL (116 regions, more junction curves per area). The cap: a quarter of
// 1,354,864.
TEST(Remesh, AAL)
{
  CheckAtlasAtTwoVoxels("aal.nii.gz", 338716);
}
} // namespace
