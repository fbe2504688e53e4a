// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVoxelTestHelpers.h
 * @brief Test-side helpers without VTK (the kernel tests use them): an integer from the
 * environment, the breadth-first search over 6-neighbours (Grow6) and the regions, border test
 * and minimum region size check built on it. No project code here.
 */
#ifndef mmVoxelTestHelpers_h
#define mmVoxelTestHelpers_h

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace mmtest
{

/// Integer from the environment, or `fallback`.
inline int EnvInt(const char* name, int fallback)
{
  const char* s = std::getenv(name);
  if (!s || !*s)
    return fallback;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  return (end && *end == '\0' && v >= 0 && v <= std::numeric_limits<int>::max())
    ? static_cast<int>(v)
    : fallback;
}

//------------------------------------------------------------------------------ regions
struct Region
{
  std::int32_t Label;
  std::int64_t Size;
  std::int64_t First; ///< Its first voxel (x fastest).
};

/**
 * The breadth-first search of these checks: grows `queue` (its seeds, already marked) to the
 * 6-connected voxels labelled `label`, marking each voxel it adds with `value` (voxels whose
 * mark is not `unmarked` are not entered), calling visit(v) for each voxel taken from the queue.
 * visit returning false ends the search: Grow6 then returns false.
 */
template <typename Mark, typename Visit>
bool Grow6(const std::int32_t* labels, const int dims[3], std::int32_t label,
  std::vector<std::int64_t>& queue, std::vector<Mark>& mark, Mark unmarked, Mark value,
  Visit&& visit)
{
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  const int di[6] = { -1, 1, 0, 0, 0, 0 }, dj[6] = { 0, 0, -1, 1, 0, 0 },
            dk[6] = { 0, 0, 0, 0, -1, 1 };
  for (std::size_t q = 0; q < queue.size(); ++q)
  {
    const std::int64_t v = queue[q];
    if (!visit(v))
      return false;
    const int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % ny),
              k = static_cast<int>(v / (static_cast<std::int64_t>(nx) * ny));
    for (int a = 0; a < 6; ++a)
    {
      const int x = i + di[a], y = j + dj[a], z = k + dk[a];
      if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz)
        continue;
      const std::int64_t u = (static_cast<std::int64_t>(z) * ny + y) * nx + x;
      if (mark[u] == unmarked && labels[u] == label)
      {
        mark[u] = value;
        queue.push_back(u);
      }
    }
  }
  return true;
}

/// 6-connected regions of equal labels, by breadth-first search, in order of first voxel.
inline std::vector<Region> Regions6(const std::int32_t* labels, const int dims[3])
{
  const std::int64_t n = static_cast<std::int64_t>(dims[0]) * dims[1] * dims[2];
  std::vector<char> seen(static_cast<std::size_t>(std::max<std::int64_t>(n, 0)), 0);
  std::vector<Region> regions;
  std::vector<std::int64_t> queue;
  for (std::int64_t v0 = 0; v0 < n; ++v0)
  {
    if (seen[v0])
      continue;
    queue.assign(1, v0);
    seen[v0] = 1;
    Grow6(
      labels, dims, labels[v0], queue, seen, char(0), char(1), [](std::int64_t) { return true; });
    regions.push_back(Region{ labels[v0], static_cast<std::int64_t>(queue.size()), v0 });
  }
  return regions;
}

/// True when the region of voxel v0 (6-connected, equal labels) touches the image border.
inline bool TouchesBorder(const std::int32_t* labels, const int dims[3], std::int64_t v0)
{
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  std::vector<char> seen(static_cast<std::size_t>(nx) * ny * nz, 0);
  std::vector<std::int64_t> queue{ v0 };
  seen[v0] = 1;
  return !Grow6(labels, dims, labels[v0], queue, seen, char(0), char(1),
    [&](std::int64_t v)
    {
      const int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % ny),
                k = static_cast<int>(v / (static_cast<std::int64_t>(nx) * ny));
      return !(i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1);
    });
}

/**
 * The tiny-region guarantee: every region has at least `minimumSize` voxels, except that a
 * label may keep one smaller region when it is the label's only region (its largest), and that
 * background regions touching the image border are part of the outside (the image's outside
 * is background) when `outsideBackground` is the background id (-1: no such exception).
 * Returns an empty string when it holds, else a description of the first violation.
 */
inline std::string CheckMinimumRegionSize(const std::int32_t* labels, const int dims[3],
  std::int64_t minimumSize, bool keepLargest, std::int32_t outsideBackground = -1)
{
  const std::vector<Region> regions = Regions6(labels, dims);
  std::map<std::int32_t, int> perLabel;
  for (const Region& r : regions)
    ++perLabel[r.Label];
  for (const Region& r : regions)
  {
    if (r.Size >= minimumSize)
      continue;
    if (r.Label == outsideBackground && TouchesBorder(labels, dims, r.First))
      continue; // connected to the outside
    if (regions.size() == 1)
      continue; // the whole image is one region: nothing to absorb it into
    if (keepLargest && perLabel[r.Label] == 1)
      continue;
    return "label " + std::to_string(r.Label) + " has a region of " + std::to_string(r.Size) +
      " voxels (< " + std::to_string(minimumSize) + ") and " + std::to_string(perLabel[r.Label]) +
      " regions";
  }
  return std::string();
}

} // namespace mmtest

#endif
