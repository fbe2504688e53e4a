// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmPhantoms.h
 * @brief Synthetic label volumes with known topology, for tests, benchmarks and examples.
 *
 * Plain C++ (no VTK). Every generator returns a LabelVolume: int32 labels, x fastest, with the
 * background label 0 unless stated otherwise. Random generators are deterministic for a given
 * seed on every platform (own SplitMix64 generator, no <random> distributions).
 *
 * Phantoms (name for MakePhantom, what `size` means):
 * - "two-cubes-face", "two-cubes-edge", "two-cubes-vertex": cubes of side `size` with labels 1
 *   and 2 sharing a face / only an edge / only a vertex, one voxel of background around them.
 *   The "-same" variants give both cubes label 1 (non-manifold edge / vertex for label 1).
 * - "sphere": a ball of label 1 (radius 0.4 size) in a size^3 grid.
 * - "nested-shells": concentric shells 1, 2, 3 (innermost 1) in a size^3 grid.
 * - "blobs": 5 labels, overlapping random balls (seed 1) in a size^3 grid.
 * - "noise": 3 labels, every voxel random (density 0.5, seed 1) in a size^3 grid.
 * - "checkerboard": cells of 2 voxels, labels 1 and 2 alternating, filling a size^3 grid.
 * - "capsid60": a spherical shell split into 60 congruent pieces (labels 1..60): each shell
 *   voxel takes the nearest of 60 directions, the orbit of a generic point under the
 *   icosahedral rotation group.
 * - "capsid72": a spherical shell split into 12 pentamers (labels 1..12, nearest icosahedron
 *   vertex direction) and 60 hexamers (labels 13..72, the orbit of the T=7 lattice point
 *   (4A + 2B + C) / 7 of a face ABC).
 */
#ifndef mmPhantoms_h
#define mmPhantoms_h

#include <array>   // For std::array
#include <cstddef> // For std::size_t
#include <cstdint> // For int32_t, uint64_t
#include <string>  // For std::string
#include <vector>  // For std::vector

namespace mmdata
{

/// A dense label volume: Labels[Index(i, j, k)], x fastest.
struct LabelVolume
{
  int Dims[3] = { 0, 0, 0 };
  std::vector<std::int32_t> Labels;
  std::int32_t Background = 0;

  LabelVolume() = default;
  LabelVolume(int nx, int ny, int nz, std::int32_t fill = 0);
  std::size_t Size() const
  {
    return static_cast<std::size_t>(Dims[0]) * static_cast<std::size_t>(Dims[1]) *
      static_cast<std::size_t>(Dims[2]);
  }
  std::size_t Index(int i, int j, int k) const
  {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(Dims[1]) +
             static_cast<std::size_t>(j)) *
      static_cast<std::size_t>(Dims[0]) +
      static_cast<std::size_t>(i);
  }
  bool Inside(int i, int j, int k) const
  {
    return i >= 0 && j >= 0 && k >= 0 && i < Dims[0] && j < Dims[1] && k < Dims[2];
  }
  std::int32_t& At(int i, int j, int k) { return Labels[Index(i, j, k)]; }
  std::int32_t At(int i, int j, int k) const { return Labels[Index(i, j, k)]; }
  /// Label at (i, j, k), or Background outside the grid.
  std::int32_t Get(int i, int j, int k) const
  {
    return Inside(i, j, k) ? Labels[Index(i, j, k)] : Background;
  }
  /// Voxels holding `label`.
  std::size_t Count(std::int32_t label) const;
  /// Distinct labels present, ascending.
  std::vector<std::int32_t> DistinctLabels() const;
};

/// SplitMix64: small, fast, identical on every platform.
class Random
{
public:
  explicit Random(std::uint64_t seed)
    : State(seed)
  {
  }
  std::uint64_t Next()
  {
    std::uint64_t z = (this->State += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(this->Next() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [lo, hi] (inclusive).
  int Integer(int lo, int hi)
  {
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(this->Next() % span);
  }

private:
  std::uint64_t State;
};

//------------------------------------------------------------------------------ simple shapes
enum class Contact
{
  Face,
  Edge,
  Vertex
};

/**
 * Two cubes of side `side` (>= 1), labels 1 and 2 (both 1 when sameLabel), touching across a
 * face, only along an edge, or only at a vertex; one voxel of background padding around.
 * Grid: face (2 side + 2, side + 2, side + 2), edge (2 side + 2, 2 side + 2, side + 2),
 * vertex (2 side + 2)^3.
 */
LabelVolume TwoCubes(Contact contact, int side = 4, bool sameLabel = false);

/// A ball of `label` with the given radius (voxels) centred in a size^3 grid of background.
LabelVolume Sphere(int size, double radius, std::int32_t label = 1);

/**
 * Concentric shells in a size^3 grid: label s (1..shells) for radii in
 * [(s-1) R / shells, s R / shells) with R = 0.45 size; background outside.
 */
LabelVolume NestedShells(int size, int shells = 3);

/**
 * Random overlapping balls with labels 1..numLabels on background, painted in order. `blobs`
 * balls (0: about one per 64 voxels, at least 1), radii uniform in [0.5, maxRadius] voxels.
 */
LabelVolume RandomBlobs(
  int nx, int ny, int nz, int numLabels, std::uint64_t seed, int blobs = 0, double maxRadius = 3.0);

/// Every voxel is non-background with probability `density`, then a uniform label 1..numLabels.
LabelVolume RandomNoise(int nx, int ny, int nz, int numLabels, double density, std::uint64_t seed);

/**
 * A size^3 grid filled by cubic cells of `cell` voxels; cell (a, b, c) has label
 * 1 + (a + b + c) mod numLabels. With 2 labels every cell corner is non-manifold.
 */
LabelVolume Checkerboard(int size, int cell = 2, int numLabels = 2);

//------------------------------------------------------------------------------ icosahedral
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>; ///< Row-major.

/// The 60 rotations of the icosahedral group, for the icosahedron of IcosahedronVertices().
/// The identity comes first; the order is deterministic.
std::vector<Mat3> IcosahedralRotations();

/// The 12 unit vertex directions of the icosahedron (0, +-1, +-phi) and cyclic permutations.
std::vector<Vec3> IcosahedronVertices();

/// The orbit of a direction under the rotation group (duplicates within 1e-9 removed), unit.
std::vector<Vec3> Orbit(const Vec3& direction);

/// The generic point whose orbit defines the 60 pieces of "capsid60".
Vec3 MonomerSeedDirection();
/// The T=7 lattice point whose orbit defines the 60 hexamers of "capsid72".
Vec3 HexamerSeedDirection();

/**
 * A spherical shell (radii [0.3, 0.46] size around the grid centre) in a size^3 grid, each shell
 * voxel labelled 1 + the index of the nearest of `directions` (largest dot product, ties: the
 * smallest index). Background 0 elsewhere.
 */
LabelVolume NearestDirectionShell(int size, const std::vector<Vec3>& directions,
  double innerFraction = 0.30, double outerFraction = 0.46);

/// Shell split into the 60 congruent pieces of Orbit(MonomerSeedDirection()).
LabelVolume IcosahedralShell60(int size);
/// Shell split into 12 pentamers (labels 1..12) and 60 hexamers (labels 13..72).
LabelVolume IcosahedralShell72(int size);

//------------------------------------------------------------------------------ by name
/// Names accepted by MakePhantom, in a fixed order.
const std::vector<std::string>& PhantomNames();
/// Default `size` of a phantom (see the file documentation for what it means).
int DefaultPhantomSize(const std::string& name);
/// Build a phantom by name; size <= 0 takes the default. False for an unknown name.
bool MakePhantom(const std::string& name, int size, LabelVolume& out);

} // namespace mmdata

#endif
