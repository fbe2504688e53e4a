// SPDX-License-Identifier: BSD-3-Clause
#include "mmPhantoms.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mmdata
{
namespace
{
const double Phi = (1.0 + std::sqrt(5.0)) / 2.0;
const double Pi = 3.14159265358979323846;

Vec3 Normalized(const Vec3& v)
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return { v[0] / n, v[1] / n, v[2] / n };
}

Mat3 Multiply(const Mat3& a, const Mat3& b)
{
  Mat3 c{};
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      for (int k = 0; k < 3; ++k)
        c[3 * r + col] += a[3 * r + k] * b[3 * k + col];
  return c;
}

Vec3 Apply(const Mat3& m, const Vec3& v)
{
  return { m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2] };
}

// Rotation by `angle` about the unit axis `u` (Rodrigues).
Mat3 AxisRotation(const Vec3& u, double angle)
{
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  return { t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1],
    t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0],
    t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c };
}

bool Close(const double* a, const double* b, int n)
{
  for (int i = 0; i < n; ++i)
    if (std::fabs(a[i] - b[i]) > 1e-9)
      return false;
  return true;
}

// A face of the icosahedron: three mutually adjacent vertices (edge length 2 before scaling).
void ReferenceFace(Vec3& a, Vec3& b, Vec3& c)
{
  a = Normalized({ 0, 1, Phi });
  b = Normalized({ 0, -1, Phi });
  c = Normalized({ Phi, 0, 1 });
}
} // namespace

//------------------------------------------------------------------------------ LabelVolume
LabelVolume::LabelVolume(int nx, int ny, int nz, std::int32_t fill)
{
  this->Dims[0] = nx;
  this->Dims[1] = ny;
  this->Dims[2] = nz;
  this->Labels.assign(this->Size(), fill);
}

std::size_t LabelVolume::Count(std::int32_t label) const
{
  return static_cast<std::size_t>(std::count(this->Labels.begin(), this->Labels.end(), label));
}

std::vector<std::int32_t> LabelVolume::DistinctLabels() const
{
  std::vector<std::int32_t> d(this->Labels);
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

//------------------------------------------------------------------------------ simple shapes
LabelVolume TwoCubes(Contact contact, int side, bool sameLabel)
{
  side = std::max(side, 1);
  const int two = 2 * side + 2, one = side + 2;
  LabelVolume v;
  switch (contact)
  {
    case Contact::Face:
      v = LabelVolume(two, one, one);
      break;
    case Contact::Edge:
      v = LabelVolume(two, two, one);
      break;
    case Contact::Vertex:
      v = LabelVolume(two, two, two);
      break;
  }
  // Cube 1 spans [1, side]^3; cube 2 is shifted by side along x, (x, y) or (x, y, z).
  const int sx = side, sy = contact == Contact::Face ? 0 : side,
            sz = contact == Contact::Vertex ? side : 0;
  for (int k = 1; k <= side; ++k)
    for (int j = 1; j <= side; ++j)
      for (int i = 1; i <= side; ++i)
      {
        v.At(i, j, k) = 1;
        v.At(i + sx, j + sy, k + sz) = sameLabel ? 1 : 2;
      }
  return v;
}

LabelVolume Sphere(int size, double radius, std::int32_t label)
{
  LabelVolume v(size, size, size);
  const double c = (size - 1) / 2.0;
  for (int k = 0; k < size; ++k)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
      {
        const double x = i - c, y = j - c, z = k - c;
        if (x * x + y * y + z * z <= radius * radius)
          v.At(i, j, k) = label;
      }
  return v;
}

LabelVolume NestedShells(int size, int shells)
{
  LabelVolume v(size, size, size);
  const double c = (size - 1) / 2.0, R = 0.45 * size;
  for (int k = 0; k < size; ++k)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
      {
        const double x = i - c, y = j - c, z = k - c;
        const double r = std::sqrt(x * x + y * y + z * z);
        if (r < R)
          v.At(i, j, k) = std::min(shells, 1 + static_cast<int>(r * shells / R));
      }
  return v;
}

LabelVolume RandomBlobs(
  int nx, int ny, int nz, int numLabels, std::uint64_t seed, int blobs, double maxRadius)
{
  LabelVolume v(nx, ny, nz);
  Random rng(seed);
  if (blobs <= 0)
    blobs = std::max<int>(1, static_cast<int>(v.Size() / 64));
  maxRadius = std::max(maxRadius, 0.5);
  for (int b = 0; b < blobs; ++b)
  {
    const double cx = rng.Uniform() * nx, cy = rng.Uniform() * ny, cz = rng.Uniform() * nz;
    const double r = 0.5 + rng.Uniform() * (maxRadius - 0.5);
    const std::int32_t label = rng.Integer(1, std::max(numLabels, 1));
    const int i0 = std::max(0, static_cast<int>(std::floor(cx - r))),
              i1 = std::min(nx - 1, static_cast<int>(std::ceil(cx + r)));
    const int j0 = std::max(0, static_cast<int>(std::floor(cy - r))),
              j1 = std::min(ny - 1, static_cast<int>(std::ceil(cy + r)));
    const int k0 = std::max(0, static_cast<int>(std::floor(cz - r))),
              k1 = std::min(nz - 1, static_cast<int>(std::ceil(cz + r)));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
        {
          const double x = i - cx, y = j - cy, z = k - cz;
          if (x * x + y * y + z * z <= r * r)
            v.At(i, j, k) = label;
        }
  }
  return v;
}

LabelVolume RandomNoise(int nx, int ny, int nz, int numLabels, double density, std::uint64_t seed)
{
  LabelVolume v(nx, ny, nz);
  Random rng(seed);
  for (auto& l : v.Labels)
  {
    const bool on = rng.Uniform() < density;
    const int label = rng.Integer(1, std::max(numLabels, 1));
    l = on ? label : 0;
  }
  return v;
}

LabelVolume Checkerboard(int size, int cell, int numLabels)
{
  cell = std::max(cell, 1);
  numLabels = std::max(numLabels, 1);
  LabelVolume v(size, size, size);
  for (int k = 0; k < size; ++k)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        v.At(i, j, k) = 1 + (i / cell + j / cell + k / cell) % numLabels;
  return v;
}

//------------------------------------------------------------------------------ icosahedral
std::vector<Mat3> IcosahedralRotations()
{
  // Generators: the half turn about x (an edge-midpoint axis of this icosahedron), the cyclic
  // permutation of the axes (a face axis) and the fifth of a turn about the vertex (0, 1, phi).
  const Mat3 halfTurn = { 1, 0, 0, 0, -1, 0, 0, 0, -1 };
  const Mat3 cyclic = { 0, 1, 0, 0, 0, 1, 1, 0, 0 };
  const Mat3 fifth = AxisRotation(Normalized({ 0, 1, Phi }), 2 * Pi / 5);
  const Mat3 generators[3] = { halfTurn, cyclic, fifth };
  std::vector<Mat3> group = { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  for (std::size_t q = 0; q < group.size() && group.size() < 1000; ++q)
  {
    for (const Mat3& g : generators)
    {
      const Mat3 m = Multiply(g, group[q]);
      bool known = false;
      for (const Mat3& h : group)
        known = known || Close(m.data(), h.data(), 9);
      if (!known)
        group.push_back(m);
    }
  }
  return group;
}

std::vector<Vec3> IcosahedronVertices()
{
  std::vector<Vec3> v;
  for (int s1 : { 1, -1 })
    for (int s2 : { 1, -1 })
    {
      v.push_back(Normalized({ 0.0, s1 * 1.0, s2 * Phi }));
      v.push_back(Normalized({ s1 * 1.0, s2 * Phi, 0.0 }));
      v.push_back(Normalized({ s2 * Phi, 0.0, s1 * 1.0 }));
    }
  return v;
}

std::vector<Vec3> Orbit(const Vec3& direction)
{
  const Vec3 d = Normalized(direction);
  std::vector<Vec3> orbit;
  for (const Mat3& g : IcosahedralRotations())
  {
    const Vec3 p = Apply(g, d);
    bool known = false;
    for (const Vec3& q : orbit)
      known = known || Close(p.data(), q.data(), 3);
    if (!known)
      orbit.push_back(p);
  }
  return orbit;
}

Vec3 MonomerSeedDirection()
{
  Vec3 a, b, c;
  ReferenceFace(a, b, c);
  // Inside the face triangle, off every symmetry axis.
  return Normalized({ 0.62 * a[0] + 0.25 * b[0] + 0.13 * c[0],
    0.62 * a[1] + 0.25 * b[1] + 0.13 * c[1], 0.62 * a[2] + 0.25 * b[2] + 0.13 * c[2] });
}

Vec3 HexamerSeedDirection()
{
  Vec3 a, b, c;
  ReferenceFace(a, b, c);
  return Normalized(
    { 4 * a[0] + 2 * b[0] + c[0], 4 * a[1] + 2 * b[1] + c[1], 4 * a[2] + 2 * b[2] + c[2] });
}

LabelVolume NearestDirectionShell(
  int size, const std::vector<Vec3>& directions, double innerFraction, double outerFraction)
{
  LabelVolume v(size, size, size);
  const double c = (size - 1) / 2.0;
  const double r0 = innerFraction * size, r1 = outerFraction * size;
  for (int k = 0; k < size; ++k)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
      {
        const double x = i - c, y = j - c, z = k - c;
        const double r = std::sqrt(x * x + y * y + z * z);
        if (r < r0 || r >= r1)
          continue;
        std::size_t best = 0;
        double bestDot = -2.0;
        for (std::size_t d = 0; d < directions.size(); ++d)
        {
          const double dot =
            (x * directions[d][0] + y * directions[d][1] + z * directions[d][2]) / r;
          if (dot > bestDot)
          {
            bestDot = dot;
            best = d;
          }
        }
        v.At(i, j, k) = static_cast<std::int32_t>(best + 1);
      }
  return v;
}

LabelVolume IcosahedralShell60(int size)
{
  return NearestDirectionShell(size, Orbit(MonomerSeedDirection()));
}

LabelVolume IcosahedralShell72(int size)
{
  std::vector<Vec3> directions = IcosahedronVertices();
  const std::vector<Vec3> hexamers = Orbit(HexamerSeedDirection());
  directions.insert(directions.end(), hexamers.begin(), hexamers.end());
  return NearestDirectionShell(size, directions);
}

//------------------------------------------------------------------------------ by name
const std::vector<std::string>& PhantomNames()
{
  static const std::vector<std::string> names = { "two-cubes-face", "two-cubes-edge",
    "two-cubes-vertex", "two-cubes-edge-same", "two-cubes-vertex-same", "sphere", "nested-shells",
    "blobs", "noise", "checkerboard", "capsid60", "capsid72" };
  return names;
}

int DefaultPhantomSize(const std::string& name)
{
  static const std::map<std::string, int> sizes = { { "two-cubes-face", 4 },
    { "two-cubes-edge", 4 }, { "two-cubes-vertex", 4 }, { "two-cubes-edge-same", 4 },
    { "two-cubes-vertex-same", 4 }, { "sphere", 32 }, { "nested-shells", 32 }, { "blobs", 32 },
    { "noise", 16 }, { "checkerboard", 8 }, { "capsid60", 40 }, { "capsid72", 48 } };
  const auto it = sizes.find(name);
  return it == sizes.end() ? 0 : it->second;
}

bool MakePhantom(const std::string& name, int size, LabelVolume& out)
{
  const int def = DefaultPhantomSize(name);
  if (def == 0)
    return false;
  if (size <= 0)
    size = def;
  if (name == "two-cubes-face")
    out = TwoCubes(Contact::Face, size);
  else if (name == "two-cubes-edge")
    out = TwoCubes(Contact::Edge, size);
  else if (name == "two-cubes-vertex")
    out = TwoCubes(Contact::Vertex, size);
  else if (name == "two-cubes-edge-same")
    out = TwoCubes(Contact::Edge, size, true);
  else if (name == "two-cubes-vertex-same")
    out = TwoCubes(Contact::Vertex, size, true);
  else if (name == "sphere")
    out = Sphere(size, 0.4 * size);
  else if (name == "nested-shells")
    out = NestedShells(size, 3);
  else if (name == "blobs")
    out = RandomBlobs(size, size, size, 5, 1, 0, std::max(2.0, size / 6.0));
  else if (name == "noise")
    out = RandomNoise(size, size, size, 3, 0.5, 1);
  else if (name == "checkerboard")
    out = Checkerboard(size, 2, 2);
  else if (name == "capsid60")
    out = IcosahedralShell60(size);
  else if (name == "capsid72")
    out = IcosahedralShell72(size);
  else
    return false;
  return true;
}

} // namespace mmdata
