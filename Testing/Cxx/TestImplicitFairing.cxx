// SPDX-License-Identifier: BSD-3-Clause
// mm::ImplicitFairingStep on graphs small enough to reason about: the minimiser of
// sum m |x - y|^2 + tau sum m |L x|^2 against a dense solve of the normal equations, fixed
// vertices untouched, planes (linear fields) reproduced exactly, noise damped as 1 / (1 + tau k^4),
// the same bits for any thread count, and a FairingSystem kept over steps the same bits as fresh
// steps.
#include "Kernels/mmImplicitFairing.h"
#include "Kernels/mmParallel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
// A closed chain of n vertices (rows 0..n-1) or an open one whose two end vertices are fixed
// (the graph's last two ids, n and n + 1).
mm::FairingGraph Chain(int n, bool closed)
{
  mm::FairingGraph g;
  g.Offsets.push_back(0);
  for (int r = 0; r < n; ++r)
  {
    g.Rows.push_back(r);
    const int prev = r > 0 ? r - 1 : (closed ? n - 1 : n);
    const int next = r + 1 < n ? r + 1 : (closed ? 0 : n + 1);
    g.Neighbours.push_back(prev);
    g.Neighbours.push_back(next);
    g.Offsets.push_back(static_cast<std::int64_t>(g.Neighbours.size()));
  }
  return g;
}

// Positions for the open chain of n rows: row r at (r, +-0.5, bend r^2), a zig-zag; its fixed
// ends (ids n and n + 1) at (-1, 0, 0) and (12, 0, 0).
std::vector<double> ZigZag(int n, double bend)
{
  std::vector<double> p(3 * static_cast<std::size_t>(n + 2), 0.0);
  for (int r = 0; r < n; ++r)
  {
    p[3 * r] = r;
    p[3 * r + 1] = r % 2 ? 0.5 : -0.5;
    p[3 * r + 2] = bend * r * r;
  }
  p[3 * n] = -1;
  p[3 * (n + 1)] = 12;
  return p;
}

// Dense reference: (M + tau B^T M^-1 B) x = M y - tau B^T M^-1 b, Gaussian elimination; a
// pinned row (flag per vertex id) gains 1000 times its diagonal on both sides.
std::vector<double> DenseSolve(const mm::FairingGraph& g, const std::vector<double>& points,
  double tau, const std::vector<std::uint8_t>& pinned = {})
{
  const std::size_t n = g.Rows.size(), nv = points.size() / 3;
  std::vector<int> rowOf(nv, -1);
  for (std::size_t r = 0; r < n; ++r)
    rowOf[g.Rows[r]] = static_cast<int>(r);
  const bool weighted = !g.Weights.empty();
  std::vector<double> B(n * n, 0.0), m(n), b(3 * n, 0.0);
  for (std::size_t r = 0; r < n; ++r)
  {
    m[r] = weighted ? g.Mass[r] : static_cast<double>(g.Offsets[r + 1] - g.Offsets[r]);
    for (std::int64_t q = g.Offsets[r]; q < g.Offsets[r + 1]; ++q)
    {
      const double w = weighted ? g.Weights[q] : 1.0;
      const int u = g.Neighbours[q];
      B[r * n + r] -= w;
      if (rowOf[u] >= 0)
        B[r * n + rowOf[u]] += w;
      else
        for (int k = 0; k < 3; ++k)
          b[3 * r + k] += w * points[3 * u + k];
    }
  }
  std::vector<double> x(3 * n);
  for (int k = 0; k < 3; ++k)
  {
    std::vector<double> A(n * n, 0.0), rhs(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      A[i * n + i] += m[i];
      rhs[i] = m[i] * points[3 * g.Rows[i] + k];
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t r = 0; r < n; ++r)
          A[i * n + j] += tau * B[r * n + i] * B[r * n + j] / m[r];
      for (std::size_t r = 0; r < n; ++r)
        rhs[i] -= tau * B[r * n + i] * b[3 * r + k] / m[r];
    }
    if (!pinned.empty())
      for (std::size_t i = 0; i < n; ++i)
        if (pinned[g.Rows[i]])
        {
          const double pin = 1e3 * A[i * n + i];
          A[i * n + i] += pin;
          rhs[i] += pin * points[3 * g.Rows[i] + k];
        }
    for (std::size_t c = 0; c < n; ++c)
      for (std::size_t i = c + 1; i < n; ++i)
      {
        const double f = A[i * n + c] / A[c * n + c];
        for (std::size_t j = c; j < n; ++j)
          A[i * n + j] -= f * A[c * n + j];
        rhs[i] -= f * rhs[c];
      }
    for (std::size_t i = n; i-- > 0;)
    {
      double s = rhs[i];
      for (std::size_t j = i + 1; j < n; ++j)
        s -= A[i * n + j] * x[3 * j + k];
      x[3 * i + k] = s / A[i * n + i];
    }
  }
  return x;
}
} // namespace

TEST(ImplicitFairing, MatchesDenseSolveWithFixedEnds)
{
  // An open chain with a zig-zag, ends fixed at (-1, 0, 0) and (12, 0, 0).
  const int n = 11;
  mm::FairingGraph g = Chain(n, false);
  const std::vector<double> p = ZigZag(n, 0.1);
  for (const double tau : { 0.5, 4.0, 50.0 })
  {
    SCOPED_TRACE(tau);
    std::vector<double> q = p;
    const mm::FairingResult r = mm::ImplicitFairingStep(g, q, tau, 500, 1e-13);
    EXPECT_LE(r.RelativeResidual, 1e-13);
    const std::vector<double> x = DenseSolve(g, p, tau);
    for (int v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(q[3 * v + k], x[3 * v + k], 1e-9);
    for (int k = 0; k < 3; ++k) // fixed vertices keep their positions, bit for bit
    {
      EXPECT_EQ(q[3 * n + k], p[3 * n + k]);
      EXPECT_EQ(q[3 * (n + 1) + k], p[3 * (n + 1) + k]);
    }
  }
}

TEST(ImplicitFairing, WeightedMatchesDenseSolve)
{
  // A closed chain with uneven weights and masses: the general operator.
  const int n = 9;
  mm::FairingGraph g = Chain(n, true);
  for (std::size_t q = 0; q < g.Neighbours.size(); ++q)
    g.Weights.push_back(0.5 + 0.25 * static_cast<double>((q * 7) % 5));
  for (int r = 0; r < n; ++r)
    g.Mass.push_back(0.3 + 0.1 * r);
  std::vector<double> p(3 * n);
  for (int r = 0; r < n; ++r)
  {
    p[3 * r] = std::cos(2 * M_PI * r / n) + (r % 3 == 0 ? 0.2 : 0.0);
    p[3 * r + 1] = std::sin(2 * M_PI * r / n);
    p[3 * r + 2] = r % 2 ? 0.1 : -0.1;
  }
  std::vector<double> q = p;
  mm::ImplicitFairingStep(g, q, 3.0, 500, 1e-13);
  const std::vector<double> x = DenseSolve(g, p, 3.0);
  for (int i = 0; i < 3 * n; ++i)
    EXPECT_NEAR(q[i], x[i], 1e-9);
}

TEST(ImplicitFairing, PinnedRowsHoldTheirPlace)
{
  // The zig-zag chain with rows 3 and 6 pinned: the dense solve with their penalties, and the
  // pinned vertices move by under a hundredth of what they move free.
  const int n = 11;
  mm::FairingGraph g = Chain(n, false);
  const std::vector<double> p = ZigZag(n, 0.0);
  std::vector<std::uint8_t> pinned(n + 2, 0);
  pinned[3] = pinned[6] = 1;
  std::vector<double> free = p, held = p;
  mm::ImplicitFairingStep(g, free, 4.0, 500, 1e-13);
  mm::FairingSystem system;
  const mm::FairingResult r = system.Step(g, held, 4.0, 500, 1e-13, pinned.data());
  EXPECT_LE(r.RelativeResidual, 1e-13);
  const std::vector<double> x = DenseSolve(g, p, 4.0, pinned);
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(held[3 * v + k], x[3 * v + k], 1e-9);
  for (const int v : { 3, 6 })
  {
    const double moveFree = std::fabs(free[3 * v + 1] - p[3 * v + 1]);
    EXPECT_GT(moveFree, 0.1);
    EXPECT_LT(std::fabs(held[3 * v + 1] - p[3 * v + 1]), 1e-2 * moveFree);
  }
  // The neighbours still move: the pins shape them, they do not freeze them.
  EXPECT_GT(std::fabs(held[3 * 4 + 1] - p[3 * 4 + 1]), 0.1);
}

TEST(ImplicitFairing, PlanesStayAndNoiseIsDamped)
{
  // A 24 x 24 periodic grid of the tilted plane z = 0.3 x - 0.2 y (the umbrella of a linear field
  // on a regular grid is zero, periodicity via fixed copies: the border ring is fixed).
  const int s = 24;
  auto id = [&](int i, int j) { return j * s + i; };
  mm::FairingGraph g;
  g.Offsets.push_back(0);
  for (int j = 1; j + 1 < s; ++j)
    for (int i = 1; i + 1 < s; ++i)
    {
      g.Rows.push_back(id(i, j));
      for (const int u : { id(i - 1, j), id(i + 1, j), id(i, j - 1), id(i, j + 1) })
        g.Neighbours.push_back(u);
      g.Offsets.push_back(static_cast<std::int64_t>(g.Neighbours.size()));
    }
  std::vector<double> plane(3 * s * s);
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i)
    {
      plane[3 * id(i, j)] = i;
      plane[3 * id(i, j) + 1] = j;
      plane[3 * id(i, j) + 2] = 0.3 * i - 0.2 * j;
    }
  std::vector<double> q = plane;
  mm::ImplicitFairingStep(g, q, 10.0, 500, 1e-12);
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_NEAR(q[i], plane[i], 1e-9);
  // A checkerboard of +-0.2 in z on the interior (the highest frequency: umbrella eigenvalue
  // -2, so L^2 = 4 and the step damps it by about 1 / (1 + 4 tau) away from the border).
  std::vector<double> noisy = plane;
  for (int j = 1; j + 1 < s; ++j)
    for (int i = 1; i + 1 < s; ++i)
      noisy[3 * id(i, j) + 2] += (i + j) % 2 ? 0.2 : -0.2;
  q = noisy;
  const double tau = 2.0;
  mm::ImplicitFairingStep(g, q, tau, 500, 1e-12);
  const int c = id(s / 2, s / 2);
  const double amplitude = std::fabs(q[3 * c + 2] - plane[3 * c + 2]);
  EXPECT_NEAR(amplitude, 0.2 / (1 + 4 * tau), 0.02);
  double worst = 0;
  for (int j = 1; j + 1 < s; ++j)
    for (int i = 1; i + 1 < s; ++i)
      worst = std::max(worst, std::fabs(q[3 * id(i, j) + 2] - plane[3 * id(i, j) + 2]));
  EXPECT_LT(worst, 0.2);
}

TEST(ImplicitFairing, CurveTimeScaleMatchesThePatchDamping)
{
  // The flow's curves use the umbrella on a chain of edges e, which is (e^2 / 2) d^2/ds^2: with
  // tau 4 (h / e)^4 times the patches' TimeStep, a wavelength w is damped as on the patches,
  // by 1 / (1 + tau h^4 (2 pi / w)^4) (flow::Flow::CurveTimeScale). A closed chain of 64
  // vertices 0.5 apart (h = 1), a sine of wavelength 8 across it; only the sine's coordinate
  // (y) is measured (the chain's x wraps around).
  const int n = 64, waves = 4;
  const double e = 0.5, tau = 0.7, pi = std::acos(-1.0);
  const mm::FairingGraph g = Chain(n, true);
  std::vector<double> p(3 * n, 0.0);
  for (int r = 0; r < n; ++r)
  {
    p[3 * r] = e * r;
    p[3 * r + 1] = 0.3 * std::sin(2 * pi * waves * r / n);
  }
  std::vector<double> q = p;
  mm::ImplicitFairingStep(g, q, tau * 4 / std::pow(e, 4), 500, 1e-12);
  const double w = n * e / waves;
  const double expected = 1 / (1 + tau * std::pow(2 * pi / w, 4));
  for (int r = 0; r < n; ++r)
  {
    if (std::fabs(p[3 * r + 1]) > 0.2)
    {
      EXPECT_NEAR(q[3 * r + 1] / p[3 * r + 1], expected, 0.01) << r;
    }
  }
  // Without the scale (tau alone, as the curves had before) the sine would keep 99.6 %.
  q = p;
  mm::ImplicitFairingStep(g, q, tau, 500, 1e-12);
  EXPECT_GT(q[3 * 4 + 1] / p[3 * 4 + 1], 0.99);
}

TEST(ImplicitFairing, SameBitsForAnyThreadCount)
{
  // A long closed chain (several reduction blocks) with noise.
  const int n = 50000;
  mm::FairingGraph g = Chain(n, true);
  std::vector<double> p(3 * n);
  for (int r = 0; r < n; ++r)
  {
    const double t = 2 * M_PI * r / n;
    p[3 * r] = 1000 * std::cos(t) + ((r % 1000) * 7919 % 13) * 0.01;
    p[3 * r + 1] = 1000 * std::sin(t) + ((r % 1000) * 104729 % 11) * 0.01;
    p[3 * r + 2] = ((r * 31) % 7) * 0.02;
  }
  const int saved = mm::GetNumberOfThreads();
  std::vector<std::vector<double>> out;
  for (const int threads : { 1, 2, 3, 7 })
  {
    mm::SetNumberOfThreads(threads);
    std::vector<double> q = p;
    mm::ImplicitFairingStep(g, q, 5.0, 50, 1e-6);
    out.push_back(q);
  }
  mm::SetNumberOfThreads(saved);
  for (std::size_t k = 1; k < out.size(); ++k)
    EXPECT_TRUE(out[k] == out[0]) << "thread count " << k;
}

TEST(ImplicitFairing, SystemStepsMatchFreshSteps)
{
  // One FairingSystem over several steps (weights and masses changed in between: uneven, none,
  // symmetric) gives the bits of a fresh ImplicitFairingStep each time, for any thread count:
  // nothing of a step's values stays in the system for the next.
  const int n = 30000;
  mm::FairingGraph g = Chain(n, false);
  std::vector<double> p(3 * (n + 2));
  for (int v = 0; v < n + 2; ++v)
  {
    p[3 * v] = v + ((v % 100) * 7919 % 13) * 0.03;
    p[3 * v + 1] = ((v % 100) * 104729 % 11) * 0.05;
    p[3 * v + 2] = ((v * 31) % 7) * 0.02;
  }
  auto weigh = [&](int step)
  {
    g.Weights.clear();
    g.Mass.clear();
    if (step == 1)
      return; // the umbrella
    for (std::size_t q = 0; q < g.Neighbours.size(); ++q)
      g.Weights.push_back(step == 0 ? 0.5 + 0.25 * static_cast<double>((q * 7) % 5) : 1.5);
    for (int r = 0; r < n; ++r)
      g.Mass.push_back(0.3 + 0.1 * ((r + step) % 4));
  };
  const int saved = mm::GetNumberOfThreads();
  std::vector<std::vector<double>> out;
  for (const int threads : { 1, 3 })
  {
    mm::SetNumberOfThreads(threads);
    std::vector<double> fresh = p, kept = p;
    mm::FairingSystem system;
    system.SetGraph(g, p.size() / 3);
    for (int step = 0; step < 3; ++step)
    {
      SCOPED_TRACE(step);
      weigh(step);
      const mm::FairingResult a = mm::ImplicitFairingStep(g, fresh, 2.0, 40, 1e-8);
      const mm::FairingResult b = system.Step(g, kept, 2.0, 40, 1e-8);
      EXPECT_EQ(a.Iterations, b.Iterations);
      EXPECT_EQ(a.RelativeResidual, b.RelativeResidual);
      EXPECT_TRUE(fresh == kept);
    }
    out.push_back(kept);
  }
  mm::SetNumberOfThreads(saved);
  EXPECT_TRUE(out[1] == out[0]);
  // A graph with other counts is analysed anew by Step (one with the same counts is not told
  // apart: the caller keeps the connectivity).
  mm::FairingSystem system;
  system.SetGraph(g, p.size() / 3);
  mm::FairingGraph closed = Chain(n / 2, true);
  std::vector<double> fresh = p, kept = p;
  mm::ImplicitFairingStep(closed, fresh, 2.0, 40, 1e-8);
  system.Step(closed, kept, 2.0, 40, 1e-8);
  EXPECT_TRUE(fresh == kept);
}

TEST(ImplicitFairing, EmptyAndZeroStep)
{
  mm::FairingGraph g = Chain(5, true);
  std::vector<double> p(15, 1.5);
  p[4] = 3;
  std::vector<double> q = p;
  EXPECT_EQ(mm::ImplicitFairingStep(g, q, 0.0).Iterations, 0);
  EXPECT_TRUE(q == p);
  mm::FairingGraph empty;
  EXPECT_EQ(mm::ImplicitFairingStep(empty, q, 1.0).Iterations, 0);
  EXPECT_TRUE(q == p);
}
