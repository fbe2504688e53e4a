// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmGrid.h
 * @brief Voxel grid geometry shared by every kernel: dimensions, indexing, the lattice-to-world
 * map, the 2x2x2 cube.
 *
 * Kernels work on a dense voxel array of compact label ids (int32, x fastest). The image's
 * outside counts as the background label: the helpers below return the background id for
 * indices outside the grid, so voxels on the border are closed against the background.
 * No VTK include here: kernels are plain C++ testable without a pipeline.
 */
#ifndef mmGrid_h
#define mmGrid_h

#include <cmath>      // For std::fabs, std::isfinite
#include <cstddef>    // For std::size_t
#include <cstdint>    // For int32_t, int64_t
#include <functional> // For std::function

namespace mm
{

/// Dimensions of a voxel grid (number of voxels along x, y, z) and index helpers.
struct Dims
{
  int nx = 0;
  int ny = 0;
  int nz = 0;

  std::size_t Size() const
  {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
      static_cast<std::size_t>(nz);
  }
  bool Empty() const { return nx <= 0 || ny <= 0 || nz <= 0; }
  std::int64_t Index(int i, int j, int k) const
  {
    return (static_cast<std::int64_t>(k) * ny + j) * nx + i;
  }
  bool Inside(int i, int j, int k) const
  {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz;
  }
};

/**
 * Affine map from lattice coordinates (voxel corner (i,j,k), 0 <= i <= nx) to world
 * coordinates: x = M[r][0]*i + M[r][1]*j + M[r][2]*k + M[r][3].
 */
struct LatticeToWorld
{
  double M[3][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 } };
  double Determinant() const
  {
    return this->M[0][0] * (this->M[1][1] * this->M[2][2] - this->M[1][2] * this->M[2][1]) -
      this->M[0][1] * (this->M[1][0] * this->M[2][2] - this->M[1][2] * this->M[2][0]) +
      this->M[0][2] * (this->M[1][0] * this->M[2][1] - this->M[1][1] * this->M[2][0]);
  }
  /// The inverse of the 3 x 3 part (world offsets -> lattice offsets), by cofactors; false
  /// (and `inv` untouched) when the map is singular or not finite.
  bool Inverse(double inv[3][3]) const
  {
    const double det = this->Determinant();
    if (!(std::fabs(det) > 0) || !std::isfinite(det))
      return false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
      {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        inv[r][c] = (this->M[r1][c1] * this->M[r2][c2] - this->M[r1][c2] * this->M[r2][c1]) / det;
      }
    return true;
  }
};

/// Label of voxel (i,j,k), or `outside` when the index lies outside the grid.
inline std::int32_t LabelAt(
  const std::int32_t* ids, const Dims& d, int i, int j, int k, std::int32_t outside)
{
  return d.Inside(i, j, k) ? ids[d.Index(i, j, k)] : outside;
}

/**
 * The 8 voxels around lattice vertex (i,j,k) (0 <= i <= nx, ...): voxel c (bit 0: x, bit 1: y,
 * bit 2: z) is voxel (i-1+bx, j-1+by, k-1+bz). Outside voxels take `outside`.
 */
inline void GatherCube(const std::int32_t* ids, const Dims& d, int i, int j, int k,
  std::int32_t outside, std::int32_t cube[8])
{
  for (int c = 0; c < 8; ++c)
  {
    cube[c] =
      LabelAt(ids, d, i - 1 + (c & 1), j - 1 + ((c >> 1) & 1), k - 1 + ((c >> 2) & 1), outside);
  }
}

/**
 * Progress callback of the kernels: called with a fraction in [0,1]; returning false asks the
 * kernel to stop as soon as it can (abort). An empty function means no reporting.
 */
using ProgressFunction = std::function<bool(double)>;

/// Call `progress` if set; return false when the caller asked to abort.
inline bool ReportProgress(const ProgressFunction& progress, double fraction)
{
  return !progress || progress(fraction);
}

} // namespace mm

#endif
