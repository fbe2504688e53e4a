// SPDX-License-Identifier: BSD-3-Clause
#include "mmImplicitFairing.h"

#include "mmParallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace mm
{
namespace
{
using Vec3 = std::array<double, 3>;

/// Sums over rows by fixed blocks (each block in row order, blocks in order): the same bits for
/// every thread count.
constexpr std::int64_t ReductionBlock = 8192;

/// A pinned row's penalty, relative to its Jacobi diagonal.
constexpr double PinWeight = 1e3;

template <typename F>
Vec3 BlockSum(std::int64_t n, F&& term)
{
  const std::int64_t blocks = (n + ReductionBlock - 1) / ReductionBlock;
  std::vector<Vec3> partial(static_cast<std::size_t>(blocks), Vec3{ 0, 0, 0 });
  ParallelFor(blocks, 4,
    [&](int, std::int64_t b0, std::int64_t b1)
    {
      for (std::int64_t b = b0; b < b1; ++b)
      {
        Vec3 s{ 0, 0, 0 };
        const std::int64_t e = std::min(n, (b + 1) * ReductionBlock);
        for (std::int64_t r = b * ReductionBlock; r < e; ++r)
          term(r, s);
        partial[static_cast<std::size_t>(b)] = s;
      }
    });
  Vec3 sum{ 0, 0, 0 };
  for (const Vec3& s : partial)
    for (int c = 0; c < 3; ++c)
      sum[c] += s[c];
  return sum;
}

struct System
{
  std::int64_t N = 0;
  std::vector<std::int64_t> Off, TOff;  // B's off-diagonal rows and their transpose
  std::vector<std::int32_t> Col, TCol;  // row indices (unknowns only)
  std::vector<float> W, TW;             // their weights (float: half the operator's memory traffic)
  bool Symmetric = false;               // B^T equals B, weights included (Apply reads B twice)
  std::vector<double> M, S, InvM, Diag; // mass, sum of the row's weights, 1 / mass, diag of A
  std::vector<double> Pin;              // per row: the weight holding it at y (0: free)
  double Tau = 0;
  std::vector<double> T; // work: (B x) / d, 3 per row

  // The connectivity's analysis (FairingSystem::SetGraph), kept across steps.
  std::size_t Vertices = 0;           // the vertex count it was made for
  std::size_t Entries = 0;            // the graph's neighbour entries
  std::vector<std::int32_t> EntryRow; // per graph entry: the neighbour's row, -1 when fixed
  std::vector<std::int64_t> TPos;     // per entry of B: its position in the transpose
  bool SymmetricPattern = false;      // TOff == Off and TCol == Col
  // Work arrays of a step (3 per row each): solution, right-hand side, residual,
  // preconditioned residual, search direction, A p. Before the iterations, Ap holds the fixed
  // neighbours' sums b and Z holds M^-1 b.
  std::vector<double> X, Rhs, Res, Z, P, Ap;

  // y = A x = M x + tau B^T M^-1 B x (3 columns); (B x)_r = sum_u w_ru x_u - S_r x_r.
  // Returns x . y per column (by fixed blocks of rows, the same bits for any thread count).
  Vec3 Apply(const std::vector<double>& x, std::vector<double>& y)
  {
    ParallelFor(N, 8192,
      [&](int, std::int64_t r0, std::int64_t r1)
      {
        for (std::int64_t r = r0; r < r1; ++r)
        {
          const std::size_t rr = static_cast<std::size_t>(r);
          double s[3] = { -S[rr] * x[3 * rr], -S[rr] * x[3 * rr + 1], -S[rr] * x[3 * rr + 2] };
          for (std::int64_t q = Off[rr]; q < Off[rr + 1]; ++q)
          {
            const std::size_t c = static_cast<std::size_t>(Col[static_cast<std::size_t>(q)]);
            const double w = W[static_cast<std::size_t>(q)];
            s[0] += w * x[3 * c];
            s[1] += w * x[3 * c + 1];
            s[2] += w * x[3 * c + 2];
          }
          for (int k = 0; k < 3; ++k)
            T[3 * rr + k] = s[k] * InvM[rr];
        }
      });
    return BlockSum(N,
      [&](std::int64_t r, Vec3& acc)
      {
        const std::size_t rr = static_cast<std::size_t>(r);
        double s[3] = { -S[rr] * T[3 * rr], -S[rr] * T[3 * rr + 1], -S[rr] * T[3 * rr + 2] };
        const std::vector<std::int64_t>& off = Symmetric ? Off : TOff;
        const std::vector<std::int32_t>& col = Symmetric ? Col : TCol;
        const std::vector<float>& wt = Symmetric ? W : TW;
        for (std::int64_t q = off[rr]; q < off[rr + 1]; ++q)
        {
          const std::size_t c = static_cast<std::size_t>(col[static_cast<std::size_t>(q)]);
          const double w = wt[static_cast<std::size_t>(q)];
          s[0] += w * T[3 * c];
          s[1] += w * T[3 * c + 1];
          s[2] += w * T[3 * c + 2];
        }
        for (int k = 0; k < 3; ++k)
        {
          y[3 * rr + k] = (M[rr] + Pin[rr]) * x[3 * rr + k] + Tau * s[k];
          acc[k] += x[3 * rr + k] * y[3 * rr + k];
        }
      });
  }
};
} // namespace

struct FairingSystem::Internals : System
{
};

FairingSystem::FairingSystem()
  : I(new Internals)
{
}

FairingSystem::~FairingSystem() = default;

void FairingSystem::ReleaseMemory()
{
  this->I.reset(new Internals);
}

void FairingSystem::SetGraph(const FairingGraph& g, std::size_t numberOfVertices)
{
  System& s = *this->I;
  const std::size_t n = g.Rows.size();
  s.N = static_cast<std::int64_t>(n);
  s.Vertices = numberOfVertices;
  s.Entries = g.Neighbours.size();
  std::vector<std::int32_t> rowOf(numberOfVertices, -1);
  for (std::size_t r = 0; r < n; ++r)
    rowOf[static_cast<std::size_t>(g.Rows[r])] = static_cast<std::int32_t>(r);
  // B's off-diagonal pattern (one entry per unknown neighbour, in the graph's order) and the
  // row of each graph entry.
  s.EntryRow.resize(s.Entries);
  s.Off.assign(n + 1, 0);
  std::vector<std::int64_t> tcount(n + 1, 0);
  for (std::size_t r = 0; r < n; ++r)
  {
    std::int64_t unknown = 0;
    for (std::int64_t q = g.Offsets[r]; q < g.Offsets[r + 1]; ++q)
    {
      const std::size_t qq = static_cast<std::size_t>(q);
      const std::int32_t c = rowOf[static_cast<std::size_t>(g.Neighbours[qq])];
      s.EntryRow[qq] = c;
      if (c >= 0)
      {
        ++unknown;
        ++tcount[static_cast<std::size_t>(c) + 1];
      }
    }
    s.Off[r + 1] = s.Off[r] + unknown;
  }
  s.Col.resize(static_cast<std::size_t>(s.Off[n]));
  for (std::size_t r = 0; r < n; ++r)
  {
    std::int64_t w = s.Off[r];
    for (std::int64_t q = g.Offsets[r]; q < g.Offsets[r + 1]; ++q)
    {
      const std::int32_t c = s.EntryRow[static_cast<std::size_t>(q)];
      if (c >= 0)
        s.Col[static_cast<std::size_t>(w++)] = c;
    }
  }
  // Transpose: for each unknown, the rows that list it (in row order); TPos maps B's entries
  // to it, so that a step fills its weights by one scatter.
  s.TOff.assign(n + 1, 0);
  for (std::size_t r = 0; r < n; ++r)
    s.TOff[r + 1] = s.TOff[r] + tcount[r + 1];
  s.TCol.resize(static_cast<std::size_t>(s.TOff[n]));
  s.TPos.resize(static_cast<std::size_t>(s.Off[n]));
  {
    std::vector<std::int64_t> fill(s.TOff.begin(), s.TOff.end() - 1);
    for (std::size_t r = 0; r < n; ++r)
      for (std::int64_t q = s.Off[r]; q < s.Off[r + 1]; ++q)
      {
        const std::size_t c = static_cast<std::size_t>(s.Col[static_cast<std::size_t>(q)]);
        s.TPos[static_cast<std::size_t>(q)] = fill[c];
        s.TCol[static_cast<std::size_t>(fill[c]++)] = static_cast<std::int32_t>(r);
      }
  }
  s.SymmetricPattern = s.TOff == s.Off && s.TCol == s.Col;
  s.W.resize(s.Col.size());
  s.TW.resize(s.TCol.size());
  s.M.resize(n);
  s.S.resize(n);
  s.InvM.resize(n);
  s.Diag.resize(n);
  s.Pin.assign(n, 0.0);
  for (std::vector<double>* a : { &s.T, &s.X, &s.Rhs, &s.Res, &s.Z, &s.P, &s.Ap })
    a->resize(3 * n);
}

FairingResult FairingSystem::Step(const FairingGraph& g, std::vector<double>& points, double tau,
  int maxIterations, double tolerance, const std::uint8_t* pinned)
{
  FairingResult result;
  const std::size_t n = g.Rows.size();
  if (n == 0 || !(tau > 0))
    return result;
  if (static_cast<std::size_t>(this->I->N) != n || this->I->Entries != g.Neighbours.size() ||
    this->I->Vertices != points.size() / 3)
    this->SetGraph(g, points.size() / 3);
  System& s = *this->I;
  s.Tau = tau;
  // The values at the current positions, row by row (each row's sums in its entries' order):
  // B's weights, the fixed neighbours' weighted sums b, the rows' weight sums S and masses M.
  const bool weighted = g.Weights.size() == g.Neighbours.size() && g.Mass.size() == n;
  auto weight = [&](std::int64_t q)
  {
    return weighted
      ? static_cast<double>(static_cast<float>(g.Weights[static_cast<std::size_t>(q)]))
      : 1.0;
  };
  std::vector<double>&b = s.Ap, &x = s.X, &rhs = s.Rhs, &tb = s.Z;
  ParallelFor(s.N, 8192,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::size_t r = static_cast<std::size_t>(r0); r < static_cast<std::size_t>(r1); ++r)
      {
        const std::int64_t q0 = g.Offsets[r], q1 = g.Offsets[r + 1];
        std::int64_t w = s.Off[r];
        double sum = 0, br[3] = { 0, 0, 0 };
        for (std::int64_t q = q0; q < q1; ++q)
        {
          const double wq = weight(q);
          sum += wq;
          if (s.EntryRow[static_cast<std::size_t>(q)] >= 0)
            s.W[static_cast<std::size_t>(w++)] = static_cast<float>(wq);
          else
          {
            const std::size_t u =
              static_cast<std::size_t>(g.Neighbours[static_cast<std::size_t>(q)]);
            for (int k = 0; k < 3; ++k)
              br[k] += wq * points[3 * u + k];
          }
        }
        s.S[r] = sum;
        for (int k = 0; k < 3; ++k)
          b[3 * r + k] = br[k];
        s.M[r] = weighted ? g.Mass[r] : static_cast<double>(q1 - q0);
        if (!(s.M[r] > 0))
          s.M[r] = 1;
        s.InvM[r] = 1.0 / s.M[r];
      }
    });
  ParallelFor(static_cast<std::int64_t>(s.W.size()), 65536,
    [&](int, std::int64_t q0, std::int64_t q1)
    {
      for (std::size_t q = static_cast<std::size_t>(q0); q < static_cast<std::size_t>(q1); ++q)
        s.TW[static_cast<std::size_t>(s.TPos[q])] = s.W[q];
    });
  s.Symmetric = s.SymmetricPattern && s.TW == s.W;
  // Jacobi diagonal: A_ss = m_s + tau (S_s^2 / m_s + sum over rows r listing s of w_rs^2 / m_r);
  // the start x = y and T = M^-1 b.
  ParallelFor(s.N, 8192,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::size_t r = static_cast<std::size_t>(r0); r < static_cast<std::size_t>(r1); ++r)
      {
        double t = s.S[r] * s.S[r] * s.InvM[r];
        for (std::int64_t q = s.TOff[r]; q < s.TOff[r + 1]; ++q)
        {
          const double w = s.TW[static_cast<std::size_t>(q)];
          t += w * w * s.InvM[static_cast<std::size_t>(s.TCol[static_cast<std::size_t>(q)])];
        }
        s.Diag[r] = s.M[r] + tau * t;
        if (!(s.Diag[r] > 0))
          s.Diag[r] = 1;
        s.Pin[r] = pinned && pinned[g.Rows[r]] ? PinWeight * s.Diag[r] : 0.0;
        s.Diag[r] += s.Pin[r];
        for (int k = 0; k < 3; ++k)
        {
          x[3 * r + k] = points[3 * static_cast<std::size_t>(g.Rows[r]) + k];
          tb[3 * r + k] = b[3 * r + k] * s.InvM[r];
        }
      }
    });
  // Right-hand side M y - tau B^T M^-1 b: with T = M^-1 b, (B^T T)_s = -S_s T_s + sum w_rs T_r.
  ParallelFor(s.N, 8192,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::size_t r = static_cast<std::size_t>(r0); r < static_cast<std::size_t>(r1); ++r)
        for (int k = 0; k < 3; ++k)
        {
          double t = -s.S[r] * tb[3 * r + k];
          for (std::int64_t q = s.TOff[r]; q < s.TOff[r + 1]; ++q)
            t += s.TW[static_cast<std::size_t>(q)] *
              tb[3 * static_cast<std::size_t>(s.TCol[static_cast<std::size_t>(q)]) + k];
          rhs[3 * r + k] = (s.M[r] + s.Pin[r]) * x[3 * r + k] - tau * t;
        }
    });
  // Preconditioned conjugate gradients, three columns in lockstep, each with its own scalars.
  // They start from y (the current positions) and stop at a residual relative to y's.
  std::vector<double>&res = s.Res, &z = s.Z, &p = s.P, &ap = s.Ap;
  s.Apply(x, ap);
  ParallelFor(s.N, 8192,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::size_t i = 3 * static_cast<std::size_t>(r0); i < 3 * static_cast<std::size_t>(r1);
           ++i)
        res[i] = rhs[i] - ap[i];
    });
  const Vec3 rrY = BlockSum(s.N, [&](std::int64_t r, Vec3& acc) { // at x = y
    for (int k = 0; k < 3; ++k)
      acc[k] += res[3 * static_cast<std::size_t>(r) + k] * res[3 * static_cast<std::size_t>(r) + k];
  });
  // z = res / diag and (res . z, res . res) per column, one pass; first (alpha != nullptr)
  // x += alpha p and res -= alpha A p.
  auto update = [&](const double* alpha)
  {
    const std::int64_t blocks = (s.N + ReductionBlock - 1) / ReductionBlock;
    std::vector<Vec3> part(2 * static_cast<std::size_t>(blocks), Vec3{ 0, 0, 0 });
    ParallelFor(blocks, 4,
      [&](int, std::int64_t b0, std::int64_t b1)
      {
        for (std::int64_t bl = b0; bl < b1; ++bl)
        {
          Vec3 rz{ 0, 0, 0 }, rr{ 0, 0, 0 };
          const std::int64_t e = std::min(s.N, (bl + 1) * ReductionBlock);
          for (std::int64_t r = bl * ReductionBlock; r < e; ++r)
            for (int k = 0; k < 3; ++k)
            {
              const std::size_t i = 3 * static_cast<std::size_t>(r) + static_cast<std::size_t>(k);
              if (alpha)
              {
                x[i] += alpha[k] * p[i];
                res[i] -= alpha[k] * ap[i];
              }
              z[i] = res[i] / s.Diag[static_cast<std::size_t>(r)];
              rz[k] += res[i] * z[i];
              rr[k] += res[i] * res[i];
            }
          part[2 * static_cast<std::size_t>(bl)] = rz;
          part[2 * static_cast<std::size_t>(bl) + 1] = rr;
        }
      });
    std::pair<Vec3, Vec3> sums{ Vec3{ 0, 0, 0 }, Vec3{ 0, 0, 0 } };
    for (std::size_t bl = 0; bl < static_cast<std::size_t>(blocks); ++bl)
      for (int k = 0; k < 3; ++k)
      {
        sums.first[k] += part[2 * bl][k];
        sums.second[k] += part[2 * bl + 1][k];
      }
    return sums;
  };
  auto pr = update(nullptr);
  p = z;
  Vec3 rz = pr.first;
  Vec3 rrLast = pr.second;
  bool active[3];
  for (int k = 0; k < 3; ++k)
    active[k] = rrY[k] > 0 && rrLast[k] > tolerance * tolerance * rrY[k];
  int it = 0;
  for (; it < maxIterations && (active[0] || active[1] || active[2]); ++it)
  {
    const Vec3 pap = s.Apply(p, ap);
    double alpha[3] = { 0, 0, 0 };
    for (int k = 0; k < 3; ++k)
    {
      if (active[k] && !(pap[k] > 0))
        active[k] = false;
      alpha[k] = active[k] ? rz[k] / pap[k] : 0.0;
    }
    pr = update(alpha);
    rrLast = pr.second;
    double beta[3];
    for (int k = 0; k < 3; ++k)
    {
      if (active[k] && rrLast[k] <= tolerance * tolerance * rrY[k])
        active[k] = false;
      beta[k] = active[k] && rz[k] > 0 ? pr.first[k] / rz[k] : 0.0;
      rz[k] = pr.first[k];
    }
    ParallelFor(s.N, 8192,
      [&](int, std::int64_t r0, std::int64_t r1)
      {
        for (std::size_t i = 3 * static_cast<std::size_t>(r0); i < 3 * static_cast<std::size_t>(r1);
             ++i)
          p[i] = z[i] + beta[i % 3] * p[i];
      });
  }
  result.Iterations = it;
  for (int k = 0; k < 3; ++k)
    if (rrY[k] > 0)
      result.RelativeResidual = std::max(result.RelativeResidual, std::sqrt(rrLast[k] / rrY[k]));
  ParallelFor(s.N, 8192,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::size_t r = static_cast<std::size_t>(r0); r < static_cast<std::size_t>(r1); ++r)
        for (int k = 0; k < 3; ++k)
          points[3 * static_cast<std::size_t>(g.Rows[r]) + k] = x[3 * r + k];
    });
  return result;
}

FairingResult ImplicitFairingStep(const FairingGraph& g, std::vector<double>& points, double tau,
  int maxIterations, double tolerance)
{
  if (g.Rows.empty() || !(tau > 0))
    return FairingResult();
  FairingSystem system;
  system.SetGraph(g, points.size() / 3);
  return system.Step(g, points, tau, maxIterations, tolerance);
}

} // namespace mm
