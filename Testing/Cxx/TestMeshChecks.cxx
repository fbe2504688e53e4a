// SPDX-License-Identifier: BSD-3-Clause
// The mesh-check kernels on their own (no pipeline): AnalyzeTopology on hand-made meshes with
// known counts and against a plain map-based edge count on random meshes; the intersection
// search against every pair tested on its own, on random triangle soups (small and long thin
// triangles, shared vertices), with and without a selection.
#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmParallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace
{
using Tris = std::vector<std::int64_t>;

// Tetrahedron 0..3 (+ offset), outward.
void AddTetrahedron(Tris& t, std::int64_t o)
{
  const std::int64_t f[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 } };
  for (const auto& x : f)
    for (int a = 0; a < 3; ++a)
      t.push_back(x[a] + o);
}

// n x n grid on a torus: n^2 vertices, 2 n^2 triangles, genus 1.
Tris Torus(int n)
{
  Tris t;
  auto id = [n](int i, int j)
  { return static_cast<std::int64_t>(((i + n) % n) * n + (j + n) % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
    {
      const std::int64_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      t.insert(t.end(), { a, b, c, a, c, d });
    }
  return t;
}

// Reference edge counts: a map from undirected edge to its directed uses.
mm::MeshTopology ReferenceEdges(std::size_t np, const Tris& t)
{
  mm::MeshTopology m;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<bool>> uses;
  std::set<std::int64_t> used;
  for (std::size_t k = 0; k < t.size() / 3; ++k)
    for (int a = 0; a < 3; ++a)
    {
      const std::int64_t u = t[3 * k + a], w = t[3 * k + (a + 1) % 3];
      uses[{ std::min(u, w), std::max(u, w) }].push_back(u < w);
      used.insert(u);
    }
  (void)np;
  m.Vertices = static_cast<std::int64_t>(used.size());
  for (const auto& e : uses)
  {
    ++m.Edges;
    if (e.second.size() == 1)
      ++m.BoundaryEdges;
    else if (e.second.size() > 2)
      ++m.NonManifoldEdges;
    else if (e.second[0] == e.second[1])
      ++m.MisorientedEdges;
  }
  return m;
}

void ExpectEdgesMatch(std::size_t np, const Tris& t)
{
  const mm::MeshTopology a = mm::AnalyzeTopology(np, t), r = ReferenceEdges(np, t);
  EXPECT_EQ(a.Vertices, r.Vertices);
  EXPECT_EQ(a.Edges, r.Edges);
  EXPECT_EQ(a.BoundaryEdges, r.BoundaryEdges);
  EXPECT_EQ(a.NonManifoldEdges, r.NonManifoldEdges);
  EXPECT_EQ(a.MisorientedEdges, r.MisorientedEdges);
}
} // namespace

TEST(MeshChecks, TopologyOfKnownMeshes)
{
  Tris tet;
  AddTetrahedron(tet, 0);
  mm::MeshTopology m = mm::AnalyzeTopology(4, tet);
  EXPECT_EQ(m.Vertices, 4);
  EXPECT_EQ(m.Edges, 6);
  EXPECT_TRUE(m.Closed());
  EXPECT_EQ(m.MisorientedEdges, 0);
  EXPECT_EQ(m.NonManifoldVertices, 0);
  EXPECT_EQ(m.Components, 1);
  EXPECT_EQ(m.Genus, 0);

  Tris flipped = tet; // one face reversed: its 3 edges are used twice the same way
  std::swap(flipped[1], flipped[2]);
  m = mm::AnalyzeTopology(4, flipped);
  EXPECT_EQ(m.MisorientedEdges, 3);
  EXPECT_TRUE(m.Closed());

  Tris open(tet.begin(), tet.end() - 3); // one face missing
  m = mm::AnalyzeTopology(4, open);
  EXPECT_EQ(m.BoundaryEdges, 3);
  EXPECT_FALSE(m.Closed());
  EXPECT_EQ(m.NonManifoldVertices, 0); // boundary vertices have a path as link

  const Tris fan = { 0, 1, 2, 1, 0, 3, 0, 1, 4 }; // three triangles on edge 0-1
  m = mm::AnalyzeTopology(5, fan);
  EXPECT_EQ(m.NonManifoldEdges, 1);
  EXPECT_EQ(m.Components, 1);

  Tris bowtie; // two tetrahedra sharing vertex 0
  AddTetrahedron(bowtie, 0);
  const std::int64_t other[4] = { 0, 4, 5, 6 };
  Tris second;
  AddTetrahedron(second, 0);
  for (auto& v : second)
    v = other[v];
  bowtie.insert(bowtie.end(), second.begin(), second.end());
  m = mm::AnalyzeTopology(7, bowtie);
  EXPECT_TRUE(m.Closed());
  EXPECT_EQ(m.NonManifoldVertices, 1);
  EXPECT_EQ(m.Components, 2);

  Tris two; // two separate tetrahedra, ids 0..3 and 10..13, unused ids between
  AddTetrahedron(two, 0);
  AddTetrahedron(two, 10);
  m = mm::AnalyzeTopology(14, two);
  EXPECT_EQ(m.Vertices, 8);
  EXPECT_EQ(m.Components, 2);
  EXPECT_EQ(m.Genus, 0);

  m = mm::AnalyzeTopology(16, Torus(4));
  EXPECT_EQ(m.Vertices, 16);
  EXPECT_EQ(m.Edges, 48);
  EXPECT_TRUE(m.Closed());
  EXPECT_EQ(m.EulerCharacteristic, 0);
  EXPECT_EQ(m.Genus, 1);

  const Tris degenerate = { 0, 0, 1, 0, 1, 2 }; // a triangle with a repeated vertex
  ExpectEdgesMatch(3, degenerate);
  m = mm::AnalyzeTopology(0, Tris());
  EXPECT_EQ(m.Vertices, 0);
  EXPECT_EQ(m.Edges, 0);
}

TEST(MeshChecks, TopologyMatchesReferenceOnRandomMeshes)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const int np = 3 + static_cast<int>(rng() % 12), nt = 1 + static_cast<int>(rng() % 30);
    Tris t;
    for (int k = 0; k < nt; ++k)
      for (int a = 0; a < 3; ++a)
        t.push_back(static_cast<std::int64_t>(rng() % np)); // repeats and duplicates included
    ExpectEdgesMatch(static_cast<std::size_t>(np), t);
  }
  // Every closed torus and tetrahedron pair stays consistent with the reference too.
  ExpectEdgesMatch(64, Torus(8));
}

namespace
{
// Every pair on its own: the search's pair test without its grid.
std::vector<std::pair<std::int32_t, std::int32_t>> PairwiseReference(const std::vector<double>& pts,
  const std::vector<std::int32_t>& tris, double h, const std::vector<std::uint8_t>* only)
{
  std::vector<std::pair<std::int32_t, std::int32_t>> r;
  const std::int32_t nt = static_cast<std::int32_t>(tris.size() / 3);
  for (std::int32_t a = 0; a < nt; ++a)
    for (std::int32_t b = a + 1; b < nt; ++b)
    {
      if (only && !(*only)[a] && !(*only)[b])
        continue;
      if (mm::TrianglesCross(pts, &tris[3 * a], &tris[3 * b], h))
        r.emplace_back(a, b);
    }
  return r;
}
} // namespace

TEST(MeshChecks, IntersectionSearchFindsEveryPair)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int threadsBefore = mm::GetNumberOfThreads();
  std::size_t found = 0, foundSelected = 0;
  for (int trial = 0; trial < 30; ++trial)
  {
    // A soup in a 6 x 6 x 6 box: small triangles around random centres, a few long thin ones
    // crossing many cells, some sharing vertices with earlier ones.
    std::vector<double> pts;
    std::vector<std::int32_t> tris;
    const int nt = 30 + static_cast<int>(rng() % 70);
    for (int k = 0; k < nt; ++k)
    {
      const bool longThin = rng() % 10 == 0;
      const double size = longThin ? 4.0 : 0.6 + unit(rng);
      double c[3] = { 6 * unit(rng), 6 * unit(rng), 6 * unit(rng) };
      std::int32_t v[3];
      for (int a = 0; a < 3; ++a)
      {
        if (a == 0 && k > 0 && rng() % 4 == 0)
        {
          v[a] = tris[rng() % tris.size()]; // shared vertex
          continue;
        }
        v[a] = static_cast<std::int32_t>(pts.size() / 3);
        for (int x = 0; x < 3; ++x)
          pts.push_back(c[x] + size * (unit(rng) - 0.5));
      }
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
        continue;
      tris.insert(tris.end(), { v[0], v[1], v[2] });
    }
    const double h = 0.5 + unit(rng);
    std::vector<std::uint8_t> only(tris.size() / 3, 0);
    for (auto& f : only)
      f = rng() % 5 == 0;
    mm::SetNumberOfThreads(1);
    const auto allRef = PairwiseReference(pts, tris, h, nullptr);
    const auto someRef = PairwiseReference(pts, tris, h, &only);
    for (int threads : { 1, 2, 3 })
    {
      mm::SetNumberOfThreads(threads);
      const auto all = mm::FindIntersectingTriangles(pts, tris, h, nullptr);
      EXPECT_EQ(all, allRef) << "trial " << trial;
      const auto some = mm::FindIntersectingTriangles(pts, tris, h, &only);
      EXPECT_EQ(some, someRef) << "trial " << trial;
      found += all.size();
      foundSelected += some.size();
    }
  }
  mm::SetNumberOfThreads(threadsBefore);
  EXPECT_GT(found, 100u); // the soups do cross: the comparison is not between empty lists
  EXPECT_GT(foundSelected, 10u);
  EXPECT_LT(foundSelected, found);
}
