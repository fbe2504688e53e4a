// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmLabels.h
 * @brief Compact label ids: the one place where arbitrary integral labels become dense ids.
 *
 * Every kernel works on int32 ids in [0, K) where K is the number of distinct labels (plus the
 * background label when it is absent from the data, because the image's outside is background).
 * Ids are ordered like the label values, so "smallest id" means "smallest label".
 */
#ifndef mmLabels_h
#define mmLabels_h

#include "mmGrid.h"

#include <algorithm> // For std::sort, std::lower_bound
#include <cstdint>   // For int32_t
#include <stdexcept> // For std::length_error
#include <vector>    // For std::vector

namespace mm
{

/// Dense ids of a label volume and the table back to the original label values.
template <typename T>
struct CompactLabels
{
  std::vector<std::int32_t> Ids;    ///< One id per voxel, x fastest.
  std::vector<T> Values;            ///< Values[id]: the original label; ascending.
  std::int32_t Background = 0;      ///< Id of the background label (always present in Values).
  std::vector<std::int64_t> Counts; ///< Voxels per id (the background's may be 0).
};

/**
 * Map `n` labels of type T to dense ids. The background value is always given an id. Throws
 * std::length_error when there are more than 2^31-1 distinct labels (impossible in practice).
 */
template <typename T>
void Compact(const T* labels, std::size_t n, T background, CompactLabels<T>& out)
{
  out.Values.clear();
  out.Ids.assign(n, 0);
  // Distinct values: sort a copy of the run heads (consecutive equal labels are common).
  std::vector<T> distinct;
  distinct.reserve(1024);
  distinct.push_back(background);
  T last = background;
  for (std::size_t v = 0; v < n; ++v)
  {
    if (labels[v] != last)
    {
      last = labels[v];
      distinct.push_back(last);
      if (distinct.size() > (1u << 20))
      {
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      }
    }
  }
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() > 0x7fffffffu)
  {
    throw std::length_error("too many distinct labels");
  }
  out.Values = distinct;
  out.Counts.assign(distinct.size(), 0);
  out.Background = static_cast<std::int32_t>(
    std::lower_bound(distinct.begin(), distinct.end(), background) - distinct.begin());
  // Map: binary search, cached on runs of equal values.
  T cachedValue = background;
  std::int32_t cachedId = out.Background;
  for (std::size_t v = 0; v < n; ++v)
  {
    if (labels[v] != cachedValue)
    {
      cachedValue = labels[v];
      cachedId = static_cast<std::int32_t>(
        std::lower_bound(distinct.begin(), distinct.end(), cachedValue) - distinct.begin());
    }
    out.Ids[v] = cachedId;
    ++out.Counts[cachedId];
  }
}

/// Write the labels back from ids: out[v] = values[ids[v]].
template <typename T>
void Expand(const std::int32_t* ids, std::size_t n, const std::vector<T>& values, T* out)
{
  for (std::size_t v = 0; v < n; ++v)
  {
    out[v] = values[ids[v]];
  }
}

} // namespace mm

#endif
