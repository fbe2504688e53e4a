// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmUnionFind.h
 * @brief The union-find of the kernels (voxel regions, triangle components, vertex links).
 *
 * Path halving; the root of a set is always its smallest element, so the same sets give the
 * same roots whatever the order of the unions (deterministic, and with threads: slabs joined
 * later give the roots of the sequential loop). With `WithSizes`, Size[root] is the set's size.
 */
#ifndef mmUnionFind_h
#define mmUnionFind_h

#include <cstddef> // For std::size_t
#include <numeric> // For std::iota
#include <utility> // For std::swap
#include <vector>  // For std::vector

namespace mm
{
template <typename Index, bool WithSizes = false>
struct UnionFind
{
  std::vector<Index> Parent;
  std::vector<Index> Size; ///< Valid at roots; empty unless WithSizes.

  /// `n` singletons (keeps the storage: no allocation once large enough).
  void Reset(std::size_t n)
  {
    this->Parent.resize(n);
    std::iota(this->Parent.begin(), this->Parent.end(), Index(0));
    if constexpr (WithSizes)
      this->Size.assign(n, Index(1));
  }
  Index Find(Index x)
  {
    while (this->Parent[x] != x)
    {
      this->Parent[x] = this->Parent[this->Parent[x]];
      x = this->Parent[x];
    }
    return x;
  }
  /// Join the sets of `a` and `b` under the smaller root.
  void Unite(Index a, Index b)
  {
    a = this->Find(a);
    b = this->Find(b);
    if (a == b)
      return;
    if (b < a)
      std::swap(a, b);
    this->Parent[b] = a;
    if constexpr (WithSizes)
      this->Size[a] += this->Size[b];
  }
};
} // namespace mm

#endif
