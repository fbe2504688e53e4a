// SPDX-License-Identifier: BSD-3-Clause
// The synthetic data generator (Data/mmPhantoms) and the mmphantom writer.
#include "mmPhantoms.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkXMLImageDataReader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

namespace
{
double Det(const mmdata::Mat3& m)
{
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
    m[2] * (m[3] * m[7] - m[4] * m[6]);
}

mmdata::Vec3 Apply(const mmdata::Mat3& m, const mmdata::Vec3& v)
{
  return { m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2] };
}

double Distance(const mmdata::Vec3& a, const mmdata::Vec3& b)
{
  return std::sqrt(
    (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double MinimumPairDistance(const std::vector<mmdata::Vec3>& v)
{
  double m = 1e300;
  for (std::size_t a = 0; a < v.size(); ++a)
    for (std::size_t b = a + 1; b < v.size(); ++b)
      m = std::min(m, Distance(v[a], v[b]));
  return m;
}

/// The rotations of the group that are signed permutation matrices (lattice symmetries of a
/// cubic grid about its centre).
std::vector<std::array<int, 9>> LatticeRotations()
{
  std::vector<std::array<int, 9>> out;
  for (const mmdata::Mat3& m : mmdata::IcosahedralRotations())
  {
    std::array<int, 9> r{};
    bool integral = true;
    for (int e = 0; e < 9; ++e)
    {
      r[e] = static_cast<int>(std::lround(m[e]));
      integral = integral && std::fabs(m[e] - r[e]) < 1e-9;
    }
    if (integral)
      out.push_back(r);
  }
  return out;
}

/// True when the voxel's two nearest directions tie (it lies on a symmetry axis of the group, as
/// voxels on the grid's body diagonals do: those are 3-fold axes). Ties cannot be broken
/// symmetrically, so the congruence check skips them.
bool OnTie(const mmdata::LabelVolume& v, const std::vector<mmdata::Vec3>& dirs, int i, int j, int k)
{
  const double x = i - (v.Dims[0] - 1) / 2.0, y = j - (v.Dims[1] - 1) / 2.0,
               z = k - (v.Dims[2] - 1) / 2.0;
  double best = -1e300, second = -1e300;
  for (const mmdata::Vec3& d : dirs)
  {
    const double dot = x * d[0] + y * d[1] + z * d[2];
    if (dot > best)
    {
      second = best;
      best = dot;
    }
    else if (dot > second)
      second = dot;
  }
  return best - second < 1e-9;
}

/// Every lattice rotation maps each label's voxel set onto one label's voxel set (a bijection
/// of the labels), up to the voxels on ties: the pieces are congruent. Returns the tie voxels.
int ExpectLatticeSymmetric(const mmdata::LabelVolume& v, const std::vector<mmdata::Vec3>& dirs)
{
  int ties = 0;
  const int n = v.Dims[0];
  EXPECT_EQ(v.Dims[1], n);
  EXPECT_EQ(v.Dims[2], n);
  const std::vector<std::array<int, 9>> rotations = LatticeRotations();
  EXPECT_EQ(rotations.size(), 12u); // the tetrahedral subgroup
  std::vector<char> tie(v.Size(), 0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (v.At(i, j, k) != 0 && OnTie(v, dirs, i, j, k))
        {
          tie[v.Index(i, j, k)] = 1;
          ++ties;
        }
  for (const auto& r : rotations)
  {
    std::map<std::int32_t, std::int32_t> image;
    bool ok = true;
    for (int k = 0; k < n && ok; ++k)
      for (int j = 0; j < n && ok; ++j)
        for (int i = 0; i < n && ok; ++i)
        {
          // Centred coordinates 2i - (n - 1) are integers.
          const int c[3] = { 2 * i - (n - 1), 2 * j - (n - 1), 2 * k - (n - 1) };
          int t[3];
          for (int a = 0; a < 3; ++a)
            t[a] = (r[3 * a] * c[0] + r[3 * a + 1] * c[1] + r[3 * a + 2] * c[2] + (n - 1)) / 2;
          if (tie[v.Index(i, j, k)] || tie[v.Index(t[0], t[1], t[2])])
            continue;
          const std::int32_t from = v.At(i, j, k), to = v.At(t[0], t[1], t[2]);
          auto it = image.emplace(from, to).first;
          ok = it->second == to;
        }
    EXPECT_TRUE(ok) << "a lattice rotation does not map pieces onto pieces";
    std::set<std::int32_t> targets;
    for (const auto& p : image)
      targets.insert(p.second);
    EXPECT_EQ(targets.size(), image.size()) << "not a bijection of the labels";
    EXPECT_EQ(image[0], 0);
  }
  return ties;
}
} // namespace

TEST(Phantoms, IcosahedralGroup)
{
  const std::vector<mmdata::Mat3> g = mmdata::IcosahedralRotations();
  ASSERT_EQ(g.size(), 60u);
  for (const mmdata::Mat3& m : g)
  {
    EXPECT_NEAR(Det(m), 1.0, 1e-12);
    // Orthogonal: M M^T = I.
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
      {
        double s = 0;
        for (int k = 0; k < 3; ++k)
          s += m[3 * r + k] * m[3 * c + k];
        EXPECT_NEAR(s, r == c ? 1.0 : 0.0, 1e-12);
      }
  }
  // The group maps the icosahedron onto itself.
  const std::vector<mmdata::Vec3> vertices = mmdata::IcosahedronVertices();
  ASSERT_EQ(vertices.size(), 12u);
  EXPECT_NEAR(MinimumPairDistance(vertices), 4 / std::sqrt(10 + 2 * std::sqrt(5.0)), 1e-12);
  for (const mmdata::Mat3& m : g)
    for (const mmdata::Vec3& v : vertices)
    {
      double best = 1e300;
      for (const mmdata::Vec3& w : vertices)
        best = std::min(best, Distance(Apply(m, v), w));
      EXPECT_LT(best, 1e-12);
    }
  EXPECT_EQ(mmdata::Orbit(vertices[0]).size(), 12u);
  const std::vector<mmdata::Vec3> monomers = mmdata::Orbit(mmdata::MonomerSeedDirection());
  const std::vector<mmdata::Vec3> hexamers = mmdata::Orbit(mmdata::HexamerSeedDirection());
  EXPECT_EQ(monomers.size(), 60u);
  EXPECT_EQ(hexamers.size(), 60u);
  EXPECT_GT(MinimumPairDistance(monomers), 0.1);
  EXPECT_GT(MinimumPairDistance(hexamers), 0.1);
}

TEST(Phantoms, Capsid60)
{
  const mmdata::LabelVolume v = mmdata::IcosahedralShell60(32);
  const std::vector<std::int32_t> labels = v.DistinctLabels();
  ASSERT_EQ(labels.size(), 61u);
  EXPECT_EQ(labels.front(), 0);
  EXPECT_EQ(labels.back(), 60);
  const std::vector<mmdata::Vec3> dirs = mmdata::Orbit(mmdata::MonomerSeedDirection());
  const int ties = ExpectLatticeSymmetric(v, dirs);
  // Only voxels on the 8 body diagonals (3-fold axes) tie: at most 3 per diagonal here.
  EXPECT_GT(ties, 0);
  EXPECT_LE(ties, 24);
  std::size_t shell = 0, smallest = v.Size(), largest = 0;
  for (std::int32_t l = 1; l <= 60; ++l)
  {
    shell += v.Count(l);
    smallest = std::min(smallest, v.Count(l));
    largest = std::max(largest, v.Count(l));
  }
  // Congruent pieces: equal sizes but for the lattice's staircase (the 12 pieces of an orbit
  // of the lattice symmetries differ only by tie voxels).
  EXPECT_LT(static_cast<double>(largest), 1.3 * static_cast<double>(smallest));
  const double r0 = 0.30 * 32, r1 = 0.46 * 32, pi = std::acos(-1.0);
  EXPECT_NEAR(static_cast<double>(shell), 4.0 / 3.0 * pi * (r1 * r1 * r1 - r0 * r0 * r0),
    0.03 * 4.0 / 3.0 * pi * (r1 * r1 * r1 - r0 * r0 * r0));
}

TEST(Phantoms, Capsid72)
{
  const mmdata::LabelVolume v = mmdata::IcosahedralShell72(40);
  const std::vector<std::int32_t> labels = v.DistinctLabels();
  ASSERT_EQ(labels.size(), 73u);
  EXPECT_EQ(labels.back(), 72);
  std::vector<mmdata::Vec3> dirs = mmdata::IcosahedronVertices();
  const std::vector<mmdata::Vec3> hexamerDirs = mmdata::Orbit(mmdata::HexamerSeedDirection());
  dirs.insert(dirs.end(), hexamerDirs.begin(), hexamerDirs.end());
  const int ties = ExpectLatticeSymmetric(v, dirs);
  EXPECT_GT(ties, 0);
  EXPECT_LE(ties, 64);
  double pentamers = 0, hexamers = 0;
  for (std::int32_t l = 1; l <= 12; ++l)
    pentamers += static_cast<double>(v.Count(l)) / 12;
  for (std::int32_t l = 13; l <= 72; ++l)
    hexamers += static_cast<double>(v.Count(l)) / 60;
  // Pentamer cells (5 neighbours) are smaller than hexamer cells (6 neighbours).
  EXPECT_LT(pentamers, hexamers);
  EXPECT_GT(pentamers, 0.5 * hexamers);
}

TEST(Phantoms, TwoCubes)
{
  struct Case
  {
    mmdata::Contact C;
    int Dims[3];
    int Touching[3]; // (1,2) voxel pairs touching across a face / only an edge / only a vertex
  };
  const Case cases[] = { { mmdata::Contact::Face, { 8, 5, 5 }, { 9, 24, 16 } },
    { mmdata::Contact::Edge, { 8, 8, 5 }, { 0, 3, 4 } },
    { mmdata::Contact::Vertex, { 8, 8, 8 }, { 0, 0, 1 } } };
  for (const Case& c : cases)
  {
    const mmdata::LabelVolume v = mmdata::TwoCubes(c.C, 3);
    EXPECT_EQ(v.Dims[0], c.Dims[0]);
    EXPECT_EQ(v.Dims[1], c.Dims[1]);
    EXPECT_EQ(v.Dims[2], c.Dims[2]);
    EXPECT_EQ(v.Count(1), 27u);
    EXPECT_EQ(v.Count(2), 27u);
    int touching[4] = { 0, 0, 0, 0 }; // by number of differing coordinates
    for (int k = 0; k < v.Dims[2]; ++k)
      for (int j = 0; j < v.Dims[1]; ++j)
        for (int i = 0; i < v.Dims[0]; ++i)
          for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di)
                if (v.At(i, j, k) == 1 && v.Get(i + di, j + dj, k + dk) == 2)
                  ++touching[std::abs(di) + std::abs(dj) + std::abs(dk)];
    EXPECT_EQ(touching[1], c.Touching[0]);
    EXPECT_EQ(touching[2], c.Touching[1]);
    EXPECT_EQ(touching[3], c.Touching[2]);
    // The "-same" variant: one label.
    const mmdata::LabelVolume s = mmdata::TwoCubes(c.C, 3, true);
    EXPECT_EQ(s.Count(1), 54u);
    EXPECT_EQ(s.Count(2), 0u);
  }
}

TEST(Phantoms, SimpleShapes)
{
  const double pi = std::acos(-1.0);
  const mmdata::LabelVolume s = mmdata::Sphere(40, 15.0);
  EXPECT_NEAR(static_cast<double>(s.Count(1)), 4.0 / 3.0 * pi * 15 * 15 * 15,
    0.02 * 4.0 / 3.0 * pi * 15 * 15 * 15);
  EXPECT_EQ(s.Count(1) + s.Count(0), s.Size());
  const mmdata::LabelVolume n = mmdata::NestedShells(30, 3);
  EXPECT_EQ(n.DistinctLabels(), (std::vector<std::int32_t>{ 0, 1, 2, 3 }));
  EXPECT_EQ(n.At(15, 15, 15), 1);
  EXPECT_LT(n.Count(1), n.Count(2));
  EXPECT_LT(n.Count(2), n.Count(3));
  const mmdata::LabelVolume c = mmdata::Checkerboard(8, 2, 2);
  EXPECT_EQ(c.Count(1), 256u);
  EXPECT_EQ(c.Count(2), 256u);
  EXPECT_EQ(c.Count(0), 0u);
  EXPECT_EQ(c.At(0, 0, 0), 1);
  EXPECT_EQ(c.At(2, 0, 0), 2);
  EXPECT_EQ(c.At(2, 2, 0), 1);
  const mmdata::LabelVolume c3 = mmdata::Checkerboard(6, 1, 3);
  EXPECT_EQ(c3.Count(1), 72u);
  EXPECT_EQ(c3.Count(2), 72u);
  EXPECT_EQ(c3.Count(3), 72u);
}

TEST(Phantoms, RandomAreSeededAndDeterministic)
{
  const mmdata::LabelVolume a = mmdata::RandomBlobs(10, 9, 8, 4, 42);
  const mmdata::LabelVolume b = mmdata::RandomBlobs(10, 9, 8, 4, 42);
  const mmdata::LabelVolume c = mmdata::RandomBlobs(10, 9, 8, 4, 43);
  EXPECT_EQ(a.Labels, b.Labels);
  EXPECT_NE(a.Labels, c.Labels);
  for (const std::int32_t l : a.Labels)
  {
    EXPECT_GE(l, 0);
    EXPECT_LE(l, 4);
  }
  const mmdata::LabelVolume n1 = mmdata::RandomNoise(12, 12, 12, 3, 0.25, 7);
  const mmdata::LabelVolume n2 = mmdata::RandomNoise(12, 12, 12, 3, 0.25, 7);
  EXPECT_EQ(n1.Labels, n2.Labels);
  const double density = 1.0 - static_cast<double>(n1.Count(0)) / n1.Size();
  EXPECT_NEAR(density, 0.25, 0.05);
  EXPECT_EQ(mmdata::RandomNoise(5, 5, 5, 2, 1.0, 1).Count(0), 0u);
  EXPECT_EQ(mmdata::RandomNoise(5, 5, 5, 2, 0.0, 1).Count(0), 125u);
  // The generator itself: fixed first outputs of SplitMix64 with seed 0.
  mmdata::Random r(0);
  EXPECT_EQ(r.Next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(r.Next(), 0x6E789E6AA1B965F4ull);
}

TEST(Phantoms, ByName)
{
  for (const std::string& name : mmdata::PhantomNames())
  {
    mmdata::LabelVolume v;
    ASSERT_TRUE(mmdata::MakePhantom(name, 0, v)) << name;
    EXPECT_GT(v.Size(), 0u) << name;
    EXPECT_EQ(v.Labels.size(), v.Size()) << name;
    EXPECT_GT(v.DistinctLabels().size(), 1u) << name;
  }
  mmdata::LabelVolume v;
  EXPECT_FALSE(mmdata::MakePhantom("no-such-phantom", 8, v));
  ASSERT_TRUE(mmdata::MakePhantom("sphere", 10, v));
  EXPECT_EQ(v.Dims[0], 10);
}

// Run by ctest after `mmphantom capsid72 FILE 24` (MM_PHANTOM_VTI=FILE); skipped otherwise.
TEST(PhantomFile, ReadBack)
{
  const char* path = std::getenv("MM_PHANTOM_VTI");
  if (!path)
    GTEST_SKIP() << "MM_PHANTOM_VTI not set";
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path);
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  const mmdata::LabelVolume v = mmdata::IcosahedralShell72(24);
  ASSERT_EQ(dims[0], v.Dims[0]);
  ASSERT_EQ(dims[1], v.Dims[1]);
  ASSERT_EQ(dims[2], v.Dims[2]);
  vtkDataArray* labels = image->GetPointData()->GetArray("labels");
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(labels->GetDataType(), VTK_UNSIGNED_SHORT);
  EXPECT_EQ(image->GetPointData()->GetScalars(), labels);
  ASSERT_EQ(labels->GetNumberOfTuples(), static_cast<vtkIdType>(v.Size()));
  for (std::size_t p = 0; p < v.Size(); ++p)
    ASSERT_EQ(labels->GetTuple1(static_cast<vtkIdType>(p)), v.Labels[p]) << p;
}
