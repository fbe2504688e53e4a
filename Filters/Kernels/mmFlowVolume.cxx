// SPDX-License-Identifier: BSD-3-Clause
// The flow's per-material volume correction and its 0.1 % fallback.
#include "mmFlowParts.h"

#include "mmParallel.h"

#include <algorithm>

namespace mm
{
namespace flow
{

bool Flow::ComputeCorrection(std::vector<double>& offset, const double* crosses, std::size_t stride)
{
  const std::size_t np = C.NumberOfPoints(), nl = V0.size();
  offset.resize(3 * np); // every entry written below when the correction is needed
  {
    const std::vector<double> V = MaterialVolumes(C);
    std::vector<double> err(nl, 0.0);
    double worst = 0;
    for (std::size_t l = 0; l < nl; ++l)
    {
      if (FreeVolume[l] || V0[l] == 0)
        continue;
      err[l] = V0[l] - V[l];
      worst = std::max(worst, std::fabs(err[l]) / std::fabs(V0[l]));
    }
    if (worst < 1e-10)
      return false;
    // Volume gradients g_v (inner side) and patch weights (sums of |g_v| over each patch).
    // Per-triangle cross products, then per-vertex sums over the incident triangles in
    // ascending order (both in parallel; the sums are the same for every thread count).
    std::vector<double>& g = WorkGradient;
    g.resize(3 * np);
    std::vector<double> PatchWeight(Patches.size(), 0.0);
    std::vector<double>& gradientNorm = WorkGradientNorm;
    gradientNorm.resize(np);
    if (!crosses)
    {
      const std::size_t nt = C.NumberOfTriangles();
      std::vector<double>& cross = WorkCross;
      cross.resize(3 * nt);
      ParallelFor(static_cast<std::int64_t>(nt), 20000,
        [&](int, std::int64_t t0, std::int64_t t1)
        {
          for (std::int64_t t = t0; t < t1; ++t)
          {
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
            double e1[3], e2[3];
            Sub(X(tri[1]), X(tri[0]), e1);
            Sub(X(tri[2]), X(tri[0]), e2);
            Cross(e1, e2, &cross[3 * static_cast<std::size_t>(t)]);
          }
        });
      crosses = cross.data();
      stride = 3;
    }
    ParallelFor(static_cast<std::int64_t>(np), 20000,
      [&](int, std::int64_t v0, std::int64_t v1)
      {
        for (std::int64_t v = v0; v < v1; ++v)
        {
          double* gv = &g[3 * static_cast<std::size_t>(v)];
          gv[0] = gv[1] = gv[2] = 0;
          gradientNorm[static_cast<std::size_t>(v)] = 0;
          if (Class[v] != Surface)
            continue;
          for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
          {
            const double* c = &crosses[stride * static_cast<std::size_t>(VT.Triangles[q])];
            for (int k = 0; k < 3; ++k)
              gv[k] += c[k] / 6.0;
          }
          gradientNorm[static_cast<std::size_t>(v)] = Norm(gv);
        }
      });
    // Patch weights: sums in vertex order (sequential: the same bits for any thread count).
    for (std::size_t v = 0; v < np; ++v)
      if (Class[v] == Surface)
        PatchWeight[Patch[v]] += gradientNorm[v];
    // Solve L p = err over the kept labels (free labels grounded at 0) with Jacobi-CG.
    auto apply = [&](const std::vector<double>& x, std::vector<double>& y)
    {
      std::fill(y.begin(), y.end(), 0.0);
      for (std::size_t q = 0; q < Patches.size(); ++q)
      {
        const std::size_t a = Patches[q].first + 1, b = Patches[q].second + 1;
        const double xa = FreeVolume[a] ? 0 : x[a], xb = FreeVolume[b] ? 0 : x[b];
        const double f = PatchWeight[q] * (xa - xb);
        y[a] += f;
        y[b] -= f;
      }
      for (std::size_t l = 0; l < nl; ++l)
        if (FreeVolume[l])
          y[l] = 0;
    };
    std::vector<double> diag(nl, 0.0);
    for (std::size_t q = 0; q < Patches.size(); ++q)
    {
      diag[Patches[q].first + 1] += PatchWeight[q];
      diag[Patches[q].second + 1] += PatchWeight[q];
    }
    std::vector<double> x(nl, 0.0), r(err), z(nl), pdir(nl), Ap(nl);
    for (std::size_t l = 0; l < nl; ++l)
      z[l] = diag[l] > 0 && !FreeVolume[l] ? r[l] / diag[l] : 0;
    pdir = z;
    double rz = 0;
    for (std::size_t l = 0; l < nl; ++l)
      rz += r[l] * z[l];
    const double r0 = std::sqrt(std::max(rz, 0.0));
    for (int it = 0; it < 1000 && rz > 0; ++it)
    {
      apply(pdir, Ap);
      double pAp = 0;
      for (std::size_t l = 0; l < nl; ++l)
        pAp += pdir[l] * Ap[l];
      if (!(pAp > 0))
        break;
      const double alpha = rz / pAp;
      double rzNew = 0;
      for (std::size_t l = 0; l < nl; ++l)
      {
        x[l] += alpha * pdir[l];
        r[l] -= alpha * Ap[l];
        z[l] = diag[l] > 0 && !FreeVolume[l] ? r[l] / diag[l] : 0;
        rzNew += r[l] * z[l];
      }
      if (std::sqrt(std::max(rzNew, 0.0)) < 1e-13 * r0)
        break;
      for (std::size_t l = 0; l < nl; ++l)
        pdir[l] = z[l] + (rzNew / rz) * pdir[l];
      rz = rzNew;
    }
    ParallelFor(static_cast<std::int64_t>(np), 20000,
      [&](int, std::int64_t v0, std::int64_t v1)
      {
        for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        {
          std::fill_n(&offset[3 * v], 3, 0.0);
          if (Class[v] != Surface)
            continue;
          const std::size_t a = Patches[Patch[v]].first + 1, b = Patches[Patch[v]].second + 1;
          const double s = (FreeVolume[a] ? 0 : x[a]) - (FreeVolume[b] ? 0 : x[b]);
          const double gl = gradientNorm[v];
          if (gl <= 0 || s == 0)
            continue;
          for (int k = 0; k < 3; ++k)
            offset[3 * v + k] = s * g[3 * v + k] / gl;
        }
      });
  }
  return true;
}

void Flow::CorrectVolumes(int passes)
{
  SyncProposed();
  UpdateDirections();
  std::vector<double> offset;
  for (int pass = 0; pass < passes; ++pass)
  {
    if (!ComputeCorrection(offset))
      return;
    for (std::size_t v = 0; v < C.NumberOfPoints(); ++v)
    {
      if (Class[v] != Surface)
        continue;
      double q[3];
      for (int k = 0; k < 3; ++k)
        q[k] = C.Points[3 * v + k] + offset[3 * v + k];
      Propose(static_cast<std::int32_t>(v), q);
    }
    Apply();
  }
}

bool Flow::RestoreVolumesLocally(const std::vector<double>& reference, int rings)
{
  const std::size_t np = C.NumberOfPoints();
  if (reference.size() != C.Points.size())
    return false;
  auto differs = [&](std::size_t v)
  {
    return C.Points[3 * v] != reference[3 * v] || C.Points[3 * v + 1] != reference[3 * v + 1] ||
      C.Points[3 * v + 2] != reference[3 * v + 2];
  };
  std::vector<std::int32_t> changed;
  for (std::size_t v = 0; v < np; ++v)
    if (differs(v))
      changed.push_back(static_cast<std::int32_t>(v));
  if (changed.empty())
    return true;
  SyncProposed(); // the repairs moved vertices directly
  UpdateDirections();
  // One origin for every signed volume (near the changes, for the rounding).
  const double* o = &reference[3 * static_cast<std::size_t>(changed[0])];
  auto volume = [&](const std::vector<double>& pts, std::size_t t)
  {
    const std::int32_t* tri = &C.Triangles[3 * t];
    double a[3], b[3], c[3], bc[3];
    Sub(&pts[3 * static_cast<std::size_t>(tri[0])], o, a);
    Sub(&pts[3 * static_cast<std::size_t>(tri[1])], o, b);
    Sub(&pts[3 * static_cast<std::size_t>(tri[2])], o, c);
    Cross(b, c, bc);
    return Dot(a, bc) / 6.0;
  };
  // The correction vertices: surface vertices within `rings` rings of the changed ones.
  std::vector<std::uint8_t> ring(np, 0); // 1: changed, 2: to correct
  for (const std::int32_t v : changed)
    ring[v] = 1;
  std::vector<std::int32_t> front = changed, next, correct;
  for (int r = 0; r < rings; ++r)
  {
    next.clear();
    for (const std::int32_t v : front)
      for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        for (int a = 0; a < 3; ++a)
        {
          const std::int32_t u = C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q]) + a];
          if (ring[u])
            continue;
          ring[u] = 2;
          next.push_back(u);
          if (Class[u] == Surface)
            correct.push_back(u);
        }
    std::sort(next.begin(), next.end());
    front.swap(next);
  }
  std::sort(correct.begin(), correct.end());
  // The triangles whose signed volume can differ from the reference: those with a changed or
  // correction corner, each once, ascending.
  std::vector<std::int32_t> tris;
  for (std::size_t v = 0; v < np; ++v)
    if (ring[v])
      for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        tris.push_back(VT.Triangles[q]);
  std::sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
  std::vector<double> patchRef(Patches.size(), 0.0);
  std::vector<std::uint8_t> touched(Patches.size(), 0);
  std::vector<std::int32_t> triPatch(tris.size(), -1);
  for (std::size_t i = 0; i < tris.size(); ++i)
  {
    const std::size_t t = static_cast<std::size_t>(tris[i]);
    const auto it = PatchOfPair.find(std::make_pair(C.Inner[t], C.Outer[t]));
    if (it == PatchOfPair.end())
    {
      // A patch without surface vertices: its volume must not have changed.
      if (volume(C.Points, t) != volume(reference, t))
        return false;
      continue;
    }
    triPatch[i] = it->second;
    patchRef[static_cast<std::size_t>(it->second)] += volume(reference, t);
    touched[static_cast<std::size_t>(it->second)] = 1;
  }
  std::vector<double> g(3 * correct.size()), patchNow(Patches.size()), gg(Patches.size());
  for (int pass = 0; pass < LocalPasses; ++pass)
  {
    std::fill(patchNow.begin(), patchNow.end(), 0.0);
    for (std::size_t i = 0; i < tris.size(); ++i)
      if (triPatch[i] >= 0)
        patchNow[static_cast<std::size_t>(triPatch[i])] +=
          volume(C.Points, static_cast<std::size_t>(tris[i]));
    // Volume gradients of the correction vertices (their triangles are all in their patch).
    std::fill(gg.begin(), gg.end(), 0.0);
    for (std::size_t i = 0; i < correct.size(); ++i)
    {
      const std::int32_t v = correct[i];
      double* gv = &g[3 * i];
      gv[0] = gv[1] = gv[2] = 0;
      for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
      {
        double ab[3], ac[3], bc[3], n[3];
        Edges(&C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q])], ab, ac, bc, n);
        for (int k = 0; k < 3; ++k)
          gv[k] += n[k] / 6.0;
      }
      gg[static_cast<std::size_t>(Patch[v])] += Dot(gv, gv);
    }
    bool any = false;
    const double done = 1e-13 * H * H * H; // per patch, in world volume
    for (std::size_t i = 0; i < correct.size(); ++i)
    {
      const std::size_t q = static_cast<std::size_t>(Patch[correct[i]]);
      const double dv = patchRef[q] - patchNow[q];
      if (!touched[q] || std::fabs(dv) <= done || !(gg[q] > 0))
        continue;
      const double lambda = dv / gg[q];
      double x[3];
      for (int k = 0; k < 3; ++k)
        x[k] = C.Points[3 * static_cast<std::size_t>(correct[i]) + k] + lambda * g[3 * i + k];
      Propose(correct[i], x);
      any = true;
    }
    if (!any)
      break;
    Apply();
  }
  const std::vector<double> V = MaterialVolumes(C);
  for (std::size_t l = 0; l < V.size(); ++l)
    if (!FreeVolume[l] && V0[l] != 0 && std::fabs(V[l] - V0[l]) > 1e-10 * std::fabs(V0[l]))
      return false;
  return true;
}

bool Flow::EnforceVolumeTolerance(double tolerance)
{
  const std::size_t np = C.NumberOfPoints(), nt = C.NumberOfTriangles();
  auto worstError = [&](std::vector<std::uint8_t>* badLabels)
  {
    const std::vector<double> V = MaterialVolumes(C);
    double worst = 0;
    for (std::size_t l = 0; l < V.size(); ++l)
    {
      if (FreeVolume[l] || V0[l] == 0)
        continue;
      const double e = std::fabs(V[l] - V0[l]) / std::fabs(V0[l]);
      worst = std::max(worst, e);
      if (badLabels && e > tolerance)
        (*badLabels)[l] = 1;
    }
    return worst;
  };
  std::vector<std::uint8_t> badLabels(V0.size(), 0), inSet(np, 0);
  if (worstError(&badLabels) <= tolerance)
    return false;
  const std::vector<double> end = C.Points;
  for (int expansion = 0; expansion < 1000; ++expansion)
  {
    for (std::size_t t = 0; t < nt; ++t)
      if (badLabels[C.Inner[t] + 1] || badLabels[C.Outer[t] + 1])
        for (int a = 0; a < 3; ++a)
          inSet[C.Triangles[3 * t + a]] = 1;
    auto place = [&](double alpha)
    {
      for (std::size_t v = 0; v < np; ++v)
        if (inSet[v])
          for (int k = 0; k < 3; ++k)
            C.Points[3 * v + k] = X0[3 * v + k] + alpha * (end[3 * v + k] - X0[3 * v + k]);
    };
    place(0.0);
    std::vector<std::uint8_t> newBad(V0.size(), 0);
    if (worstError(&newBad) > tolerance)
    {
      bool grew = false;
      for (std::size_t l = 0; l < V0.size(); ++l)
        if (newBad[l] && !badLabels[l])
          badLabels[l] = 1, grew = true;
      if (grew)
        continue; // a neighbour left the tolerance: take it in as well
    }
    double lo = 0, hi = 1;
    for (int it = 0; it < 30; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      place(mid);
      (worstError(nullptr) <= tolerance ? lo : hi) = mid;
    }
    place(lo);
    ++R.VolumeFallbacks;
    return true;
  }
  return true;
}

} // namespace flow
} // namespace mm
