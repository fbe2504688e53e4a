// SPDX-License-Identifier: BSD-3-Clause
#include "mmGeometricFlow.h"

#include "mmFlowParts.h"
#include "mmImplicitFairing.h"
#include "mmMeshChecks.h"
#include "mmParallel.h"
#include "mmTiming.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mm
{
namespace flow
{

void Flow::UpdateSurfaceWeights()
{
  const std::size_t nt = C.NumberOfTriangles();
  TriangleCot.resize(4 * nt);
  ParallelFor(static_cast<std::int64_t>(nt), 20000,
    [&](int, std::int64_t t0, std::int64_t t1)
    {
      for (std::int64_t t = t0; t < t1; ++t)
      {
        const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(t)];
        double ab[3], ac[3], bc[3], n[3];
        Edges(tri, ab, ac, bc, n);
        const double a2 = Norm(n);
        double* o = &TriangleCot[4 * static_cast<std::size_t>(t)];
        auto clampCot = [](double x) { return std::min(5.0, std::max(0.0, x)); };
        o[0] = a2 > 0 ? clampCot(Dot(ab, ac) / a2) : 0.0;
        o[1] = a2 > 0 ? clampCot(-Dot(ab, bc) / a2) : 0.0;
        o[2] = a2 > 0 ? clampCot(Dot(ac, bc) / a2) : 0.0;
        o[3] = 0.5 * a2;
      }
    });
  FairingGraph& g = SurfaceGraph;
  g.Weights.resize(g.Neighbours.size());
  g.Mass.resize(g.Rows.size());
  ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 10000,
    [&](int, std::int64_t r0, std::int64_t r1)
    {
      for (std::int64_t r = r0; r < r1; ++r)
      {
        const std::int32_t v = g.Rows[static_cast<std::size_t>(r)];
        const std::int64_t q0 = g.Offsets[static_cast<std::size_t>(r)],
                           q1 = g.Offsets[static_cast<std::size_t>(r) + 1];
        std::fill(g.Weights.begin() + q0, g.Weights.begin() + q1, 0.0);
        double area = 0;
        auto add = [&](std::int32_t u, double w)
        {
          for (std::int64_t q = q0; q < q1; ++q)
            if (g.Neighbours[static_cast<std::size_t>(q)] == u)
            {
              g.Weights[static_cast<std::size_t>(q)] += w;
              return;
            }
        };
        for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
        {
          const std::size_t t = static_cast<std::size_t>(VT.Triangles[q]);
          if (!InSheet(static_cast<std::size_t>(v), t))
            continue;
          const std::int32_t* tri = &C.Triangles[3 * t];
          const int s = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
          const int j = (s + 1) % 3, k = (s + 2) % 3;
          add(tri[j], 0.5 * TriangleCot[4 * t + k]);
          add(tri[k], 0.5 * TriangleCot[4 * t + j]);
          area += TriangleCot[4 * t + 3];
        }
        g.Mass[static_cast<std::size_t>(r)] = area > 0 ? area / 3.0 : 1e-12 * H * H;
      }
    });
}

void Flow::UpdateDirections()
{
  const std::size_t np = C.NumberOfPoints();
  Dir.resize(3 * np);
  ParallelFor(static_cast<std::int64_t>(np), 20000,
    [&](int, std::int64_t v0, std::int64_t v1)
    {
      for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
      {
        double n[3] = { 0, 0, 0 };
        if (Class[v] == Surface)
          for (std::int64_t q = VT.Offsets[v]; q < VT.Offsets[v + 1]; ++q)
          {
            const std::int32_t* tri = &C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q])];
            double e1[3], e2[3], e3[3], c[3];
            Edges(tri, e1, e2, e3, c);
            for (int k = 0; k < 3; ++k)
              n[k] += c[k];
          }
        else if (Class[v] == Curve)
          Sub(X(CurveB[v]), X(CurveA[v]), n);
        const double len = Norm(n);
        for (int k = 0; k < 3; ++k)
          Dir[3 * v + k] = len > 0 ? n[k] / len : 0.0;
      }
    });
}

void Flow::MeetWalls(std::vector<double>& x)
{
  if (SheetRows.empty())
    return;
  // Each fit triangle's area normal, area times centroid and area, at the solved positions.
  std::vector<double>& fit = WorkWallFit;
  fit.resize(7 * WallFitTriangles.size());
  ParallelFor(static_cast<std::int64_t>(WallFitTriangles.size()), 20000,
    [&](int, std::int64_t i0, std::int64_t i1)
    {
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::int32_t* tri =
          &C.Triangles[3 * static_cast<std::size_t>(WallFitTriangles[static_cast<std::size_t>(i)])];
        const double* a = &x[3 * static_cast<std::size_t>(tri[0])];
        const double* b = &x[3 * static_cast<std::size_t>(tri[1])];
        const double* d = &x[3 * static_cast<std::size_t>(tri[2])];
        double e1[3], e2[3], cr[3];
        Sub(b, a, e1);
        Sub(d, a, e2);
        Cross(e1, e2, cr);
        const double w = Norm(cr);
        double* f = &fit[7 * static_cast<std::size_t>(i)];
        for (int k = 0; k < 3; ++k)
        {
          f[k] = cr[k];
          f[3 + k] = w * (a[k] + b[k] + d[k]) / 3;
        }
        f[6] = w;
      }
    });
  std::vector<double>& shift = WorkWall;
  shift.assign(3 * SheetRows.size(), 0.0);
  ParallelFor(static_cast<std::int64_t>(SheetRows.size()), 20000,
    [&](int, std::int64_t i0, std::int64_t i1)
    {
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::size_t r = static_cast<std::size_t>(i);
        if (WallOffsets[r] == WallOffsets[r + 1])
          continue;
        const std::size_t v = static_cast<std::size_t>(SheetRows[r]);
        // The wall's plane: area-weighted normal and centroid of the fit triangles.
        double nw[3] = { 0, 0, 0 }, c[3] = { 0, 0, 0 }, area = 0;
        for (std::int64_t q = WallOffsets[r]; q < WallOffsets[r + 1]; ++q)
        {
          const double* f =
            &fit[7 * static_cast<std::size_t>(WallTriangles[static_cast<std::size_t>(q)])];
          for (int k = 0; k < 3; ++k)
          {
            nw[k] += f[k];
            c[k] += f[3 + k];
          }
          area += f[6];
        }
        const double lw = Norm(nw);
        if (!(lw > 0 && area > 0) || lw < WallCoherence * area)
          continue;
        // Across the curve within the sheet: the sheet normal (the across step's) crossed with
        // the curve tangent.
        const double* n = &WorkSheetNormal[3 * r];
        double t[3], d[3];
        Sub(&x[3 * static_cast<std::size_t>(CurveB[v])],
          &x[3 * static_cast<std::size_t>(CurveA[v])], t);
        Cross(n, t, d);
        const double ld = Norm(d);
        if (!(ld > 0))
          continue;
        double off[3];
        for (int k = 0; k < 3; ++k)
        {
          nw[k] /= lw;
          d[k] /= ld;
          off[k] = x[3 * v + k] - c[k] / area;
        }
        const double dn = Dot(d, nw);
        if (std::fabs(dn) < 0.5) // a wall within 30 degrees of the sheet: no crossing to follow
          continue;
        const double s =
          std::max(-WallStep * H, std::min(WallStep * H, -WallWeight * Dot(off, nw) / dn));
        for (int k = 0; k < 3; ++k)
          shift[3 * r + k] = s * d[k];
      }
    });
  // The sheet rows' surface neighbours follow: by WallDrag of the mean in-sheet move of their
  // sheet rows that the patch solve did not see (the curve solve's and the wall's), then the
  // rows take their wall moves.
  ParallelFor(static_cast<std::int64_t>(DragVertices.size()), 20000,
    [&](int, std::int64_t i0, std::int64_t i1)
    {
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::size_t u = static_cast<std::size_t>(DragVertices[static_cast<std::size_t>(i)]);
        const std::int64_t q0 = DragOffsets[static_cast<std::size_t>(i)],
                           q1 = DragOffsets[static_cast<std::size_t>(i) + 1];
        double m[3] = { 0, 0, 0 };
        for (std::int64_t q = q0; q < q1; ++q)
        {
          const std::size_t r = static_cast<std::size_t>(DragRows[static_cast<std::size_t>(q)]);
          const std::size_t v = static_cast<std::size_t>(SheetRows[r]);
          for (int k = 0; k < 3; ++k)
            m[k] += x[3 * v + k] + shift[3 * r + k] - WorkSheetSolved[3 * r + k];
        }
        for (int k = 0; k < 3; ++k)
          x[3 * u + k] += WallDrag * m[k] / static_cast<double>(q1 - q0);
      }
    });
  for (std::size_t r = 0; r < SheetRows.size(); ++r)
    for (int k = 0; k < 3; ++k)
      x[3 * static_cast<std::size_t>(SheetRows[r]) + k] += shift[3 * r + k];
}

double Flow::Step()
{
  PhaseTimer stopwatch("flow step", nullptr);
  std::vector<double>& x = Work;
  x = C.Points;
  // The patches' cotangent operator is in world units: tau h^4 there. The curves' umbrella is
  // in edges: CurveTimeScale gives it the same damping per wavelength.
  const double tau = P.TimeStep;
  if (P.CurveSmoothing > 0)
    SolverIterations +=
      CurveSystem.Step(CurveGraph, x, P.CurveSmoothing * tau * CurveTimeScale, 100, SolverTolerance)
        .Iterations;
  UpdateSurfaceWeights();
  // Curve vertices in a sheet are rows of the surface solve too: keep their curve-solve
  // positions, then take from the surface solve only the part across the sheet.
  std::vector<double>& xc = WorkSheet;
  xc.resize(3 * SheetRows.size());
  for (std::size_t i = 0; i < SheetRows.size(); ++i)
    std::copy_n(&x[3 * static_cast<std::size_t>(SheetRows[i])], 3, &xc[3 * i]);
  // The vertices the last step control rejected are pinned (Pinned).
  SolverIterations +=
    SurfaceSystem.Step(SurfaceGraph, x, tau * H * H * H * H, 100, SolverTolerance, Pinned.data())
      .Iterations;
  const std::size_t np = C.NumberOfPoints();
  // The sheet rows where the patch solve put them (their neighbours were solved with that).
  std::vector<double>& xs = WorkSheetSolved;
  xs.resize(3 * SheetRows.size());
  WorkSheetNormal.resize(3 * SheetRows.size());
  for (std::size_t i = 0; i < SheetRows.size(); ++i)
    std::copy_n(&x[3 * static_cast<std::size_t>(SheetRows[i])], 3, &xs[3 * i]);
  ParallelFor(static_cast<std::int64_t>(SheetRows.size()), 20000,
    [&](int, std::int64_t i0, std::int64_t i1)
    {
      for (std::int64_t i = i0; i < i1; ++i)
      {
        const std::size_t v = static_cast<std::size_t>(SheetRows[static_cast<std::size_t>(i)]);
        double* n = &WorkSheetNormal[3 * static_cast<std::size_t>(i)];
        double d[3];
        SheetNormal(v, n);
        Sub(&x[3 * v], &xc[3 * static_cast<std::size_t>(i)], d);
        const double across = Dot(d, n);
        for (int k = 0; k < 3; ++k)
          x[3 * v + k] = xc[3 * static_cast<std::size_t>(i) + k] + across * n[k];
      }
    });
  MeetWalls(x);
  // Proposals: the solves' positions plus the tangential regularisation (the paper's v t: a
  // share of the tangential offset to the ring's centroid, at the solved positions, tangential
  // to the current surface). The volume correction is computed at the proposed positions
  // (C.Points swapped with them meanwhile) and added to the patch interiors.
  UpdateDirections();
  if (P.TangentialWeight > 0)
  {
    std::vector<double>& t = WorkTangent;
    t.resize(3 * np);
    const FairingGraph& g = SurfaceGraph;
    ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 20000,
      [&](int, std::int64_t r0, std::int64_t r1)
      {
        for (std::int64_t r = r0; r < r1; ++r)
        {
          const std::size_t v = static_cast<std::size_t>(g.Rows[static_cast<std::size_t>(r)]);
          if (Class[v] != Surface)
          {
            t[3 * v] = t[3 * v + 1] = t[3 * v + 2] = 0;
            continue;
          }
          // The ring's centroid over v's edges now (its closed fan: every neighbour twice).
          const std::int64_t q0 = VT.Offsets[v], q1 = VT.Offsets[v + 1];
          double c[3] = { 0, 0, 0 };
          for (std::int64_t q = q0; q < q1; ++q)
            for (int a = 0; a < 3; ++a)
            {
              const std::size_t u = static_cast<std::size_t>(
                C.Triangles[3 * static_cast<std::size_t>(VT.Triangles[q]) + a]);
              if (u != v)
                for (int k = 0; k < 3; ++k)
                  c[k] += x[3 * u + k];
            }
          const double* n = &Dir[3 * v];
          for (int k = 0; k < 3; ++k)
            c[k] =
              c[k] / static_cast<double>(std::max<std::int64_t>(1, 2 * (q1 - q0))) - x[3 * v + k];
          const double cn = Dot(c, n);
          for (int k = 0; k < 3; ++k)
            t[3 * v + k] = P.TangentialWeight * (c[k] - cn * n[k]);
        }
      });
    ParallelFor(static_cast<std::int64_t>(g.Rows.size()), 20000,
      [&](int, std::int64_t r0, std::int64_t r1)
      {
        for (std::int64_t r = r0; r < r1; ++r)
        {
          const std::size_t v = static_cast<std::size_t>(g.Rows[static_cast<std::size_t>(r)]);
          for (int k = 0; k < 3; ++k)
            x[3 * v + k] += t[3 * v + k];
        }
      });
  }
  C.Points.swap(x); // C.Points: proposed, x: current
  std::vector<double>& offset = WorkOffset;
  const bool correct = P.PreserveVolume && ComputeCorrection(offset);
  C.Points.swap(x);
  ParallelFor(static_cast<std::int64_t>(np), 20000,
    [&](int, std::int64_t v0, std::int64_t v1)
    {
      for (std::size_t v = static_cast<std::size_t>(v0); v < static_cast<std::size_t>(v1); ++v)
        if (Class[v] != Fixed)
          for (int k = 0; k < 3; ++k)
            Proposed[3 * v + k] =
              x[3 * v + k] + (correct && Class[v] == Surface ? offset[3 * v + k] : 0.0);
    });
  for (std::size_t v = 0; v < np; ++v)
    if (Class[v] != Fixed && VT.Offsets[v] != VT.Offsets[v + 1])
      MarkMoved(static_cast<std::int32_t>(v));
  ProposeSeconds += stopwatch.Lap("propose");
  const double m = Apply();
  if (P.FlipDiagonals && !FacePartner.empty())
    R.DiagonalFlips += FlipDiagonals();
  ApplySeconds += stopwatch.Lap("step control");
  return m;
}

} // namespace flow

using flow::Flow;
using flow::Norm;
using flow::Sub;

FlowResult RunGeometricFlow(
  InterfaceComplex& c, const FlowParameters& p0, const ProgressFunction& progress)
{
  const FlowParameters& p = p0;
  FlowResult r;
  if (c.NumberOfTriangles() == 0)
    return r;
  // MM_FLOW_TIMING=1 prints the time of each phase to stderr (for benchmarks).
  const bool timing = std::getenv("MM_FLOW_TIMING") != nullptr;
  PhaseTimer stopwatch("flow", nullptr); // summed up in one line below
  Flow f(c, p, r);
  PhaseTimer setup("flow setup", "MM_FLOW_TIMING");
  f.Classify();
  setup.Lap("classify");
  f.Start();
  setup.Lap("start");
  f.SetUpBand();
  setup.Lap("band");
  f.FindFaces();
  setup.Lap("faces");
  f.BuildGraphs();
  setup.Lap("graphs");
  const double tSetup = stopwatch.Lap("setup");
  if (timing)
    std::fprintf(stderr, "flow: %lld surface, %lld curve (%zu in a sheet), %lld fixed vertices\n",
      static_cast<long long>(r.SurfaceVertices), static_cast<long long>(r.CurveVertices),
      f.SheetRows.size(), static_cast<long long>(r.FixedVertices));
  const int n = std::max(0, p.NumberOfIterations);
  for (int it = 0; it < n; ++it)
  {
    if (!ReportProgress(progress, 0.9 * it / std::max(1, n)))
    {
      r.Aborted = true;
      return r;
    }
    const double moved = f.Step();
    r.Iterations = it + 1;
    if (moved < p.ConvergenceTolerance * f.H)
      break;
  }
  const double tSteps = stopwatch.Lap("steps");
  r.SolverIterations = f.SolverIterations;
  // The end phase. The volume correction first (through the step control), then until all hold
  // at once: no intersecting pair, every kept volume within 0.1 %, no triangle folded or below
  // its quality bound. Each repair moves vertices toward their start only, and the start
  // satisfies all three, so this ends (at worst with the offending vertices at their start).
  ReportProgress(progress, 0.92);
  std::vector<double>().swap(f.Work);
  std::vector<double>().swap(f.WorkTangent);
  f.CurveSystem.ReleaseMemory();
  f.SurfaceSystem.ReleaseMemory();
  if (p.PreserveVolume)
  {
    // Passes stop at 1e-10; where the step control holds most vertices back (a lone,
    // anisotropic voxel) each pass gains a fifth of the error, and 100 passes still get there.
    f.CorrectVolumes(100);
    f.VolumeReference = c.Points;
  }
  bool pulledBack = false; // by the last round's quality check
  for (int round = 0; round < 20; ++round)
  {
    bool changed = false;
    bool repaired = false;
    if (p.PreventIntersections)
    {
      const std::int64_t before = r.IntersectionRepairs;
      f.RepairIntersections();
      repaired = r.IntersectionRepairs != before;
      changed = changed || repaired;
    }
    // The correction moves vertices away from their start: only in the first rounds, so that
    // the later ones only pull back. It restores what the pull-backs of the repairs (this
    // round's intersections, the last round's quality) took from the volumes.
    if (p.PreserveVolume && (repaired || pulledBack) && round < 3)
    {
      // Near the repaired vertices first (the next search then sees only those), else all.
      if (!f.RestoreVolumesLocally(f.VolumeReference, Flow::LocalRings) &&
        !f.RestoreVolumesLocally(f.VolumeReference, Flow::WideRings))
        f.CorrectVolumes(30);
      f.VolumeReference = c.Points;
      changed = true; // the next round checks the corrected positions for intersections
    }
    if (p.PreserveVolume)
      changed = f.EnforceVolumeTolerance(1e-3) || changed;
    pulledBack = f.EnforceQuality();
    changed = pulledBack || changed;
    if (timing)
      std::fprintf(stderr,
        "flow: end round %d: %lld intersection, %d volume, %lld quality repairs\n", round,
        static_cast<long long>(r.IntersectionRepairs), r.VolumeFallbacks,
        static_cast<long long>(r.AngleRepairs));
    if (!changed)
      break;
  }
  const double tEnd = stopwatch.Lap("end");
  if (timing)
    std::fprintf(stderr,
      "flow: setup %.3f steps %.3f end %.3f s; %lld solver iterations; step control %lld rounds, "
      "%lld triangle checks; propose %.3f s, step control %.3f s\n",
      tSetup, tSteps, tEnd, static_cast<long long>(f.SolverIterations),
      static_cast<long long>(f.Rounds), static_cast<long long>(f.Checked), f.ProposeSeconds,
      f.ApplySeconds);
  // Final figures.
  const std::vector<double> V = MaterialVolumes(c);
  for (std::size_t l = 0; l < V.size(); ++l)
    if (!f.FreeVolume[l] && f.V0[l] != 0)
      r.MaximumRelativeVolumeError =
        std::max(r.MaximumRelativeVolumeError, std::fabs(V[l] - f.V0[l]) / std::fabs(f.V0[l]));
  for (std::size_t v = 0; v < c.NumberOfPoints(); ++v)
  {
    double d[3];
    Sub(&c.Points[3 * v], &f.X0[3 * v], d);
    r.MaximumDisplacement = std::max(r.MaximumDisplacement, Norm(d) / f.H);
  }
  ReportProgress(progress, 1.0);
  return r;
}

} // namespace mm
