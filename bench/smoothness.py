#!/usr/bin/python3
"""Smoothness benchmark: our pipeline (mmmesh) against the two peers on analytic phantoms.

  /usr/bin/python3 bench/smoothness.py [--quick] [--tools ours,slicer,dmc]
      builds analytic label phantoms (.vti), meshes them with each tool and measures, against
      the exact analytic interfaces: area-weighted triangle normal error (mean, p90, share of
      area over 10 degrees), vertex distance to the true surface (RMS, max, in voxels),
      triangle count, smallest angle, and for ours the voxel centres that end on the wrong
      side of the meshes and the junction-curve tangent error. Prints a markdown table and
      writes it to bench/smoothness.md.
  /usr/bin/python3 bench/smoothness.py brodmann OUT.vtm
      dihedral angles between the normals of neighbouring triangles inside one interface patch
      of our output (junction edges left out): mean, median, share over 20 degrees.

Environment: SMOOTH_DIR (work folder, default /tmp/mm-smooth), MMMESH_ARGS (extra mmmesh
options), MMMESH (path to the binary, default build/bin/mmmesh).
Needs only VTK's Python modules and numpy: run with /usr/bin/python3 (Debian's python3-paraview).
"""
import math
import os
import shlex
import subprocess
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersCore import vtkTriangleFilter, vtkWindowedSincPolyDataFilter
from vtkmodules.vtkFiltersGeneral import vtkDiscreteFlyingEdges3D, vtkDiscreteMarchingCubes
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLImageDataWriter, vtkXMLMultiBlockDataReader

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WORK = os.environ.get("SMOOTH_DIR", "/tmp/mm-smooth")
MMMESH = os.environ.get("MMMESH", os.path.join(ROOT, "build", "bin", "mmmesh"))


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def rownorm(a):
    return np.sqrt(np.einsum("ij,ij->i", a, a))


def safe_dir(w, n):
    """Rows of w normalised; rows of (near) zero length get some direction perpendicular to n."""
    l = rownorm(w)
    bad = l < 1e-12
    if np.any(bad):
        perp = np.cross(n, [1.0, 0.0, 0.0])
        if np.linalg.norm(perp) < 1e-6:
            perp = np.cross(n, [0.0, 1.0, 0.0])
        w = w.copy()
        w[bad] = unit(perp)
        l = np.where(bad, 1.0, l)
    return w / l[:, None]


# ----------------------------------------------------------------------------------------------
# Analytic interface pieces. closest(P) -> (Q, N): the closest point of the piece to each row of
# P and the piece's unit normal there.


class Circle:
    def __init__(self, centre, normal, radius):
        self.c, self.n, self.r = np.asarray(centre, float), unit(normal), float(radius)

    def closest(self, P):
        q = P - np.outer((P - self.c) @ self.n, self.n)
        d = safe_dir(q - self.c, self.n)
        return self.c + self.r * d, np.cross(self.n, d)  # point, unit tangent


def plane_circle(c, R, n, d):
    """Circle where the sphere (c, R) meets the plane n.x = d."""
    h = d - n @ c
    return Circle(c + h * n, n, math.sqrt(R * R - h * h))


class SpherePiece:
    """The part of the sphere (c, R) where s * (n.x - d) >= 0 for every cut (n, d, s)."""

    def __init__(self, c, R, cuts=()):
        self.c, self.R = np.asarray(c, float), float(R)
        self.cuts = [(unit(n), float(d), s) for n, d, s in cuts]

    def inside(self, Q):
        ok = np.ones(len(Q), bool)
        for n, d, s in self.cuts:
            ok &= s * (Q @ n - d) >= -1e-9
        return ok

    def closest(self, P):
        u = safe_dir(P - self.c, np.array([0.0, 0.0, 1.0]))
        Q = self.c + self.R * u
        bad = ~self.inside(Q)
        if np.any(bad):
            Pb = P[bad]
            best = np.full(len(Pb), np.inf)
            Qb = Q[bad].copy()
            for n, d, s in self.cuts:
                cq, _ = plane_circle(self.c, self.R, n, d).closest(Pb)
                dist = np.where(self.inside(cq), rownorm(Pb - cq), np.inf)
                take = dist < best
                best[take], Qb[take] = dist[take], cq[take]
            Q[bad] = Qb
        return Q, (Q - self.c) / self.R


class DiscPiece:
    """The part of the plane n.x = d inside the ball (c, R)."""

    def __init__(self, c, R, n, d):
        self.n, self.d = unit(n), float(d)
        self.circle = plane_circle(np.asarray(c, float), R, self.n, self.d)

    def closest(self, P):
        Q = P - np.outer(P @ self.n - self.d, self.n)
        w = Q - self.circle.c
        out = rownorm(w) > self.circle.r
        if np.any(out):
            Q[out] = self.circle.closest(P[out])[0]
        return Q, np.tile(self.n, (len(P), 1))


class TorusPiece:
    def __init__(self, c, axis, R, r):
        self.c, self.a, self.R, self.r = np.asarray(c, float), unit(axis), float(R), float(r)

    def closest(self, P):
        v = P - self.c
        w = v - np.outer(v @ self.a, self.a)
        ring = self.c + self.R * safe_dir(w, self.a)
        u = safe_dir(P - ring, self.a)
        return ring + self.r * u, u


# ----------------------------------------------------------------------------------------------
# Phantoms: labels at the voxel centres, interface pieces per unordered label pair, junction
# circles. Resolution "lo" and "hi"; centres off the lattice.

OFFSET = np.array([0.3, 0.17, 0.41])


class Phantom:
    def __init__(self, name, res, dims, label_fn, pieces, junctions=()):
        self.name, self.res, self.dims = name, res, dims
        self.label_fn, self.pieces, self.junctions = label_fn, pieces, list(junctions)

    def grid(self):
        nx, ny, nz = self.dims
        z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
        X = np.stack([x.ravel(), y.ravel(), z.ravel()], 1).astype(float)  # x fastest (VTK order)
        return X, self.label_fn(X).astype(np.int32)


def centre_of(n):
    return np.array([(n - 1) / 2.0] * 3) + OFFSET


def make_phantoms(resolutions):
    out = []
    for res in resolutions:
        hi = res == "hi"
        # sphere
        R = 20.0 if hi else 8.0
        n = int(2 * R + 8)
        c = centre_of(n)
        out.append(Phantom("sphere", res, (n, n, n),
                           lambda X, c=c, R=R: (rownorm(X - c) <= R).astype(int),
                           {(0, 1): [SpherePiece(c, R)]}))
        # nested spheres: 1 inner ball, 2 shell
        R1, R2 = (12.0, 20.0) if hi else (5.0, 8.5)
        n = int(2 * R2 + 8)
        c = centre_of(n)
        c1 = c + np.array([0.6, -0.4, 0.25]) * (R2 - R1) * 0.3  # inner ball a little off-centre

        def nested(X, c=c, c1=c1, R1=R1, R2=R2):
            lab = (rownorm(X - c) <= R2).astype(int) * 2
            lab[rownorm(X - c1) <= R1] = 1
            return lab
        out.append(Phantom("nested", res, (n, n, n), nested,
                           {(1, 2): [SpherePiece(c1, R1)], (0, 2): [SpherePiece(c, R2)]}))
        # tilted planes: a ball cut by two parallel tilted planes into three layers 1 / 2 / 3
        R = 20.0 if hi else 8.5
        n = int(2 * R + 8)
        c = centre_of(n)
        nrm = unit([1.0, 0.37, 0.21])
        t = 0.3 * R
        d1, d2 = nrm @ c - t, nrm @ c + t

        def layers(X, c=c, R=R, nrm=nrm, d1=d1, d2=d2):
            s = X @ nrm
            lab = np.where(s < d1, 1, np.where(s < d2, 2, 3))
            return np.where(rownorm(X - c) <= R, lab, 0)
        out.append(Phantom("planes", res, (n, n, n), layers, {
            (0, 1): [SpherePiece(c, R, [(nrm, d1, -1)])],
            (0, 2): [SpherePiece(c, R, [(nrm, d1, +1), (nrm, d2, -1)])],
            (0, 3): [SpherePiece(c, R, [(nrm, d2, +1)])],
            (1, 2): [DiscPiece(c, R, nrm, d1)],
            (2, 3): [DiscPiece(c, R, nrm, d2)]},
            [((0, 1, 2), plane_circle(c, R, nrm, d1)), ((0, 2, 3), plane_circle(c, R, nrm, d2))]))
        # torus, tilted axis
        Rt, rt = (16.0, 6.0) if hi else (8.0, 3.5)
        n = int(2 * (Rt + rt) + 8)
        c = centre_of(n)
        ax = unit([0.35, -0.2, 1.0])
        tor = TorusPiece(c, ax, Rt, rt)

        def torus(X, tor=tor):
            v = X - tor.c
            w = v - np.outer(v @ tor.a, tor.a)
            ring_d = np.sqrt((rownorm(w) - tor.R) ** 2 + (v @ tor.a) ** 2)
            return (ring_d <= tor.r).astype(int)
        out.append(Phantom("torus", res, (n, n, n), torus, {(0, 1): [tor]}))
        # junction: a ball cut by a tilted plane (off-centre) into 1 and 2
        R = 20.0 if hi else 8.5
        n = int(2 * R + 8)
        c = centre_of(n)
        nrm = unit([0.29, -0.53, 1.0])
        d = nrm @ c + 0.25 * R

        def junction(X, c=c, R=R, nrm=nrm, d=d):
            lab = np.where(X @ nrm < d, 1, 2)
            return np.where(rownorm(X - c) <= R, lab, 0)
        out.append(Phantom("junction", res, (n, n, n), junction, {
            (0, 1): [SpherePiece(c, R, [(nrm, d, -1)])],
            (0, 2): [SpherePiece(c, R, [(nrm, d, +1)])],
            (1, 2): [DiscPiece(c, R, nrm, d)]},
            [((0, 1, 2), plane_circle(c, R, nrm, d))]))
    return out


def write_vti(path, dims, labels):
    img = vtkImageData()
    img.SetDimensions(*dims)
    img.SetSpacing(1, 1, 1)
    img.SetOrigin(0, 0, 0)
    arr = numpy_to_vtk(labels, deep=1)
    arr.SetName("labels")
    img.GetPointData().SetScalars(arr)
    w = vtkXMLImageDataWriter()
    w.SetFileName(path)
    w.SetInputData(img)
    w.SetDataModeToBinary()
    w.Write()
    return img


# ----------------------------------------------------------------------------------------------
# Tools. Each returns a list of surfaces (points, triangles, group) where group is ("pair", (a,b))
# for ours (per triangle pairs given separately) or ("label", A) / ("any", None) for the peers.


def poly_arrays(pd):
    tf = vtkTriangleFilter()
    tf.SetInputData(pd)
    tf.PassVertsOff()
    tf.PassLinesOff()
    tf.Update()
    pd = tf.GetOutput()
    P = vtk_to_numpy(pd.GetPoints().GetData()).astype(float) if pd.GetNumberOfPoints() else np.zeros((0, 3))
    if pd.GetNumberOfPolys():
        c = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).astype(np.int64).reshape(-1, 3)
    else:
        c = np.zeros((0, 3), np.int64)
    return pd, P, c


def read_ours(vtm):
    """Our .vtm -> deduplicated interface triangles: points (by GlobalIds), triangles, per
    triangle the sorted pair and the orientation sign (+1 if from the smaller label's block),
    LabelCount per point, and the material blocks for the enclosure test."""
    r = vtkXMLMultiBlockDataReader()
    r.SetFileName(vtm)
    r.Update()
    mb = r.GetOutput()
    gid_all, pts_all, lc_all, tri_all, pair_all, sign_all, blocks = [], [], [], [], [], [], {}
    for b in range(mb.GetNumberOfBlocks()):
        pd = mb.GetBlock(b)
        if pd is None or pd.GetNumberOfPolys() == 0:
            continue
        lab = int(pd.GetFieldData().GetArray("Label").GetTuple1(0))
        blocks[lab] = pd
        P = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
        gid = vtk_to_numpy(pd.GetPointData().GetArray("GlobalIds")).astype(np.int64)
        lc = vtk_to_numpy(pd.GetPointData().GetArray("LabelCount")).astype(np.int64)
        polys = pd.GetPolys()
        off = vtk_to_numpy(polys.GetOffsetsArray())
        if np.any(np.diff(off) != 3):
            raise SystemExit("non-triangle cell in block %d" % lab)
        conn = vtk_to_numpy(polys.GetConnectivityArray()).astype(np.int64).reshape(-1, 3)
        bl = vtk_to_numpy(pd.GetCellData().GetArray("BoundaryLabels")).astype(np.int64).reshape(-1, 2)
        gid_all.append(gid), pts_all.append(P), lc_all.append(lc)
        tri_all.append(gid[conn])
        pair_all.append(np.sort(bl, 1))
        sign_all.append(np.where(bl[:, 0] < bl[:, 1], 1, -1))
    gid = np.concatenate(gid_all)
    ug, first = np.unique(gid, return_index=True)
    P = np.concatenate(pts_all)[first]
    lc = np.concatenate(lc_all)[first]
    T = np.searchsorted(ug, np.concatenate(tri_all))
    pair = np.concatenate(pair_all)
    sign = np.concatenate(sign_all)
    # dedupe by the sorted point triple: each interface triangle is in both materials' blocks
    key = np.sort(T, 1)
    _, keep = np.unique(key, axis=0, return_index=True)
    keep.sort()
    return P, T[keep], pair[keep], sign[keep], lc, blocks


def smooth(s):
    # mirrors bench/mmpeers.cxx (3D Slicer's defaults)
    s.SetNumberOfIterations(20)
    s.SetPassBand(0.01)
    s.BoundarySmoothingOff()
    s.FeatureEdgeSmoothingOff()
    s.NonManifoldSmoothingOn()
    s.NormalizeCoordinatesOn()


def run_slicer(img, values):
    """Per label vtkDiscreteFlyingEdges3D + vtkWindowedSincPolyDataFilter, as bench/mmpeers.cxx."""
    surfaces = []
    for v in values:
        fe = vtkDiscreteFlyingEdges3D()
        fe.SetInputData(img)
        fe.ComputeGradientsOff()
        fe.ComputeNormalsOff()
        fe.ComputeScalarsOff()
        fe.SetValue(0, v)
        s = vtkWindowedSincPolyDataFilter()
        s.SetInputConnection(fe.GetOutputPort())
        smooth(s)
        s.Update()
        _, P, T = poly_arrays(s.GetOutput())
        surfaces.append((P, T, np.full(len(T), v)))
    return surfaces


def run_dmc(img, values):
    """One vtkDiscreteMarchingCubes for all labels + one joint windowed sinc, as bench/mmpeers.cxx.
    Its point scalars (the contour value) tell which label's surface a triangle belongs to."""
    dmc = vtkDiscreteMarchingCubes()
    dmc.SetInputData(img)
    for i, v in enumerate(values):
        dmc.SetValue(i, v)
    dmc.ComputeGradientsOff()
    dmc.ComputeNormalsOff()
    s = vtkWindowedSincPolyDataFilter()
    s.SetInputConnection(dmc.GetOutputPort())
    smooth(s)
    s.Update()
    pd, P, T = poly_arrays(s.GetOutput())
    sc = pd.GetPointData().GetScalars()
    if sc is not None and len(T):
        lab = vtk_to_numpy(sc).astype(np.int64)
        grp = lab[T[:, 0]]  # the point scalar of any of its vertices (all carry the value)
    else:
        grp = np.full(len(T), -1)
    return [(P, T, grp)]


# ----------------------------------------------------------------------------------------------
# Metrics


def tri_geometry(P, T):
    a, b, c = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    cr = np.cross(b - a, c - a)
    l = rownorm(cr)
    area = 0.5 * l
    normal = cr / np.where(l > 0, l, 1.0)[:, None]
    e0, e1, e2 = rownorm(c - b), rownorm(a - c), rownorm(b - a)  # opposite a, b, c

    def ang(o, s1, s2):
        return np.degrees(np.arccos(np.clip((s1 * s1 + s2 * s2 - o * o) / np.maximum(2 * s1 * s2, 1e-300), -1, 1)))
    minang = np.minimum(np.minimum(ang(e0, e1, e2), ang(e1, e2, e0)), ang(e2, e0, e1))
    return (a + b + c) / 3.0, normal, area, minang


def nearest_on(pieces, allowed, X):
    """Closest point / normal for each row of X among the pieces allowed for it (bool matrix)."""
    best = np.full(len(X), np.inf)
    Q = np.zeros_like(X)
    N = np.zeros_like(X)
    for j, pc in enumerate(pieces):
        if not np.any(allowed[:, j]):
            continue
        q, nn = pc.closest(X)
        d = np.where(allowed[:, j], rownorm(X - q), np.inf)
        take = d < best
        best[take], Q[take], N[take] = d[take], q[take], nn[take]
    return best, Q, N


def weighted_quantile(x, w, q):
    o = np.argsort(x)
    cw = np.cumsum(w[o])
    return float(x[o][min(np.searchsorted(cw, q * cw[-1]), len(x) - 1)])


def surface_metrics(ph, P, T, tri_allowed):
    """tri_allowed: (ntri, npieces) bool, which analytic pieces each triangle may lie on."""
    pieces = [pc for pair in sorted(ph.pieces) for pc in ph.pieces[pair]]
    cen, nrm, area, minang = tri_geometry(P, T)
    _, _, Nt = nearest_on(pieces, tri_allowed, cen)
    err = np.degrees(np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", nrm, Nt)), 0, 1)))
    used = np.zeros(len(P), bool)
    used[T.ravel()] = True
    va = np.zeros((len(P), len(pieces)), np.int64)
    for k in range(3):
        np.add.at(va, T[:, k], tri_allowed.astype(np.int64))
    dist, _, _ = nearest_on(pieces, va[used] > 0, P[used])
    W = area.sum()
    return dict(triangles=len(T), nmean=float((err * area).sum() / W),
                np90=weighted_quantile(err, area, 0.9), over10=float(area[err > 10].sum() / W),
                rms=float(np.sqrt(np.mean(dist ** 2))), dmax=float(dist.max()),
                minang=float(minang.min()))


def allowed_by_pair(ph, pairs):
    keys = [pair for pair in sorted(ph.pieces) for _ in ph.pieces[pair]]
    A = np.zeros((len(pairs), len(keys)), bool)
    known = np.zeros(len(pairs), bool)
    for j, k in enumerate(keys):
        m = (pairs[:, 0] == k[0]) & (pairs[:, 1] == k[1])
        A[m, j] = True
        known |= m
    A[~known] = True  # a pair the truth does not have: nearest of all pieces
    return A


def allowed_by_label(ph, labels):
    keys = [pair for pair in sorted(ph.pieces) for _ in ph.pieces[pair]]
    A = np.zeros((len(labels), len(keys)), bool)
    for j, k in enumerate(keys):
        A[:, j] = (labels == k[0]) | (labels == k[1])
    A[~A.any(1)] = True  # unknown label: nearest of all pieces
    return A


def junction_metrics(ph, P, T, pair, lc):
    """Length-weighted tangent error (degrees) of our junction edges, and the junction vertices'
    RMS / max distance to the true junction circles."""
    if not ph.junctions:
        return None
    E = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    epair = np.concatenate([pair, pair, pair])
    E.sort(1)
    key = E[:, 0] * (len(P) + 1) + E[:, 1]
    o = np.argsort(key, kind="stable")
    ks = key[o]
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    counts = np.diff(np.r_[starts, len(ks)])
    # an edge where three patches meet: three triangles of three different pairs around it
    pk = (epair[:, 0] * 100003 + epair[:, 1])[o]
    e3 = []
    for s, c in zip(starts, counts):
        if c >= 3 and len(set(pk[s:s + c].tolist())) >= 3:
            e3.append(ks[s])
    if not e3:
        return dict(edges=0)
    e3 = np.array(e3)
    a, b = e3 // (len(P) + 1), e3 % (len(P) + 1)
    ok = (lc[a] >= 3) & (lc[b] >= 3)
    a, b = a[ok], b[ok]
    d = P[b] - P[a]
    L = rownorm(d)
    mid = 0.5 * (P[a] + P[b])
    best = np.full(len(a), np.inf)
    tan = np.zeros_like(mid)
    for _, circ in ph.junctions:
        q, t = circ.closest(mid)
        dd = rownorm(mid - q)
        take = dd < best
        best[take], tan[take] = dd[take], t[take]
    err = np.degrees(np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", d / L[:, None], tan)), 0, 1)))
    vid = np.unique(np.r_[a, b])
    vd = np.full(len(vid), np.inf)
    for _, circ in ph.junctions:
        vd = np.minimum(vd, rownorm(P[vid] - circ.closest(P[vid])[0]))
    return dict(edges=len(a), tmean=float((err * L).sum() / L.sum()), tmax=float(err.max()),
                vrms=float(np.sqrt(np.mean(vd ** 2))), vmax=float(vd.max()))


def patch_dihedrals(P, T, pair, sign, lc):
    """Angles (degrees) between the normals of the two triangles at each edge inside one
    interface patch (both triangles of one pair; junction edges, both ends LabelCount >= 3, left
    out), and those edges' lengths."""
    a, b, c = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    cr = np.cross(b - a, c - a) * sign[:, None]  # oriented out of the smaller label of the pair
    nrm = cr / np.maximum(rownorm(cr), 1e-300)[:, None]
    nt = len(T)
    E = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    E.sort(1)
    tri = np.tile(np.arange(nt), 3)
    key = E[:, 0] * (len(P) + 1) + E[:, 1]
    o = np.argsort(key, kind="stable")
    ks = key[o]
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    counts = np.diff(np.r_[starts, len(ks)])
    s2 = starts[counts == 2]
    t1, t2 = tri[o[s2]], tri[o[s2 + 1]]
    same = (pair[t1, 0] == pair[t2, 0]) & (pair[t1, 1] == pair[t2, 1])
    e = E[o[s2]]
    keep = same & ~((lc[e[:, 0]] >= 3) & (lc[e[:, 1]] >= 3))
    t1, t2, e = t1[keep], t2[keep], e[keep]
    ang = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", nrm[t1], nrm[t2]), -1, 1)))
    return ang, rownorm(P[e[:, 1]] - P[e[:, 0]])


def on_truth(ph, P, T, pair, lc, curves=True):
    """Our vertices moved onto the truth, our triangles kept: surface vertices (LabelCount 2) to
    the closest point of a true interface their triangles may lie on, junction-curve vertices
    (LabelCount 3, on phantoms with junction circles) to the closest point of the nearest true
    circle; junction points stay. The normal error of that mesh is what our triangles allow at
    best (about: closest points are not the optimal placement): the rest is where the flow put
    the vertices. curves=False moves only the surface vertices."""
    pieces = [pc for pr in sorted(ph.pieces) for pc in ph.pieces[pr]]
    A = allowed_by_pair(ph, pair)
    va = np.zeros((len(P), len(pieces)), np.int64)
    for k in range(3):
        np.add.at(va, T[:, k], A.astype(np.int64))
    Q = P.copy()
    s = (lc == 2) & (va.sum(1) > 0)
    _, q, _ = nearest_on(pieces, va[s] > 0, P[s])
    Q[s] = q
    if curves and ph.junctions:
        c = np.flatnonzero(lc == 3)
        best = np.full(len(c), np.inf)
        for _, circ in ph.junctions:
            q, _ = circ.closest(P[c])
            d = rownorm(P[c] - q)
            take = d < best
            best[take] = d[take]
            Q[c[take]] = q[take]
    return Q, A


def min_filter(a, r):
    for ax in range(3):
        p = np.pad(a, [(r, r) if i == ax else (0, 0) for i in range(3)], mode="edge")
        n = a.shape[ax]
        a = np.min(np.stack([np.take(p, range(k, k + n), axis=ax) for k in range(2 * r + 1)]), 0)
    return a


def winding_rows(P, T, dims):
    """Winding number of a closed outward mesh (points P, triangles T) at every voxel centre
    (i, j, k) of a grid of `dims` (spacing 1, origin 0), and where a centre lies on a triangle:
    the crossings of the lines through the centres along +x, each line perturbed to
    (y + e, z + e^2) so that a line through an edge or a vertex is counted once (each edge's
    test computed in a canonical vertex order). Returns (W, on) as (nz, ny, nx) arrays."""
    nx, ny, nz = dims
    W = np.zeros((nz, ny, nx + 1), np.int64)
    on = np.zeros((nz, ny, nx), bool)
    a, b, c = T[:, 0], T[:, 1], T[:, 2]
    Y, Z = P[:, 1], P[:, 2]
    area = (Y[b] - Y[a]) * (Z[c] - Z[a]) - (Z[b] - Z[a]) * (Y[c] - Y[a])
    keep = area != 0
    a, b, c, area = a[keep], b[keep], c[keep], area[keep]
    want = np.sign(area).astype(np.int64)
    ylo = np.floor(np.minimum(np.minimum(Y[a], Y[b]), Y[c])).astype(np.int64)
    zlo = np.floor(np.minimum(np.minimum(Z[a], Z[b]), Z[c])).astype(np.int64)
    yhi = np.ceil(np.maximum(np.maximum(Y[a], Y[b]), Y[c])).astype(np.int64)
    zhi = np.ceil(np.maximum(np.maximum(Z[a], Z[b]), Z[c])).astype(np.int64)

    def edge(u, v, py, pz):
        flip = u > v
        u, v = np.where(flip, v, u), np.where(flip, u, v)
        e = (Y[v] - Y[u]) * (pz - Z[u]) - (Z[v] - Z[u]) * (py - Y[u])
        s = np.sign(e)
        s = np.where(s == 0, np.sign(-(Z[v] - Z[u])), s)
        s = np.where(s == 0, np.sign(Y[v] - Y[u]), s)
        return np.where(flip, -s, s).astype(np.int64), np.where(flip, -e, e)

    span = int(max((yhi - ylo).max(initial=0), (zhi - zlo).max(initial=0))) + 1
    for dk in range(span):
        for dj in range(span):
            j, k = ylo + dj, zlo + dk
            ok = (j <= yhi) & (k <= zhi) & (j >= 0) & (j < ny) & (k >= 0) & (k < nz)
            if not ok.any():
                continue
            aa, bb, cc, ww, jj, kk = a[ok], b[ok], c[ok], want[ok], j[ok], k[ok]
            py, pz = jj.astype(float), kk.astype(float)
            sab, eab = edge(aa, bb, py, pz)
            sbc, ebc = edge(bb, cc, py, pz)
            sca, eca = edge(cc, aa, py, pz)
            hit = (sab == ww) & (sbc == ww) & (sca == ww)
            if not hit.any():
                continue
            x = (ebc * P[aa, 0] + eca * P[bb, 0] + eab * P[cc, 0]) / (ebc + eca + eab)
            x, ww, jj, kk = x[hit], ww[hit], jj[hit], kk[hit]
            # the crossing counts for every centre i < x
            last = np.clip(np.ceil(x).astype(np.int64) - 1, -1, nx - 1)
            np.add.at(W, (kk, jj, last + 1), ww)  # shifted by one: index 0 = no centre
            exact = (x == np.round(x)) & (x >= 0) & (x < nx)
            on[kk[exact], jj[exact], np.round(x[exact]).astype(np.int64)] = True
    W = np.cumsum(W[:, :, ::-1], axis=2)[:, :, ::-1][:, :, 1:]
    return W, on


def wrong_side(ph, X, labels, blocks, cured=None, background=0):
    """Voxel centres within 2 voxels of a label change that are outside their own material's
    mesh or inside another material's mesh (the background has no mesh of its own), against the
    phantom's labels, by exact winding numbers (winding_rows); also how many of those the cures
    relabelled (cured: mmmesh --write-labels)."""
    nx, ny, nz = ph.dims
    L = labels.reshape(nz, ny, nx)
    pad = np.pad(L, 3, constant_values=background)  # the outside counts as background
    near = (min_filter(pad, 2) != -min_filter(-pad, 2))[3:-3, 3:-3, 3:-3]
    wrong = np.zeros((nz, ny, nx), bool)
    own_in = np.zeros((nz, ny, nx), bool)
    for m, pd in blocks.items():
        if m == background:
            continue
        Pm = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
        Tm = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).astype(np.int64).reshape(-1, 3)
        W, on = winding_rows(Pm, Tm, ph.dims)
        wrong |= on | ((W != 0) & (W != 1)) | ((W == 1) & (L != m))
        own_in |= (W == 1) & (L == m)
    wrong |= ~own_in & (L != background)
    wrong &= near
    idx = np.flatnonzero(near.ravel())
    w = wrong.ravel()[idx]
    lab = labels[idx]
    relabelled = 0 if cured is None else int((cured[idx][w] != lab[w]).sum())
    return int(w.sum()), len(idx), relabelled


# ----------------------------------------------------------------------------------------------


def fmt_row(ph, tool, m):
    ws = m.get("wrong")
    return "| %s | %s | %s | %d | %.2f | %.2f | %.1f%% | %.3f | %.3f | %.1f | %s |" % (
        ph.name, ph.res, tool, m["triangles"], m["nmean"], m["np90"], 100 * m["over10"],
        m["rms"], m["dmax"], m["minang"], "-" if ws is None else "%d / %d (%d)" % ws)


def benchmark(argv):
    quick = "--quick" in argv
    tools = ["ours", "slicer", "dmc"]
    if "--tools" in argv:
        tools = argv[argv.index("--tools") + 1].split(",")
    os.makedirs(WORK, exist_ok=True)
    extra = shlex.split(os.environ.get("MMMESH_ARGS", ""))
    if "--threads" not in extra:
        extra += ["--threads", "2"]
    vtkSMPTools.SetBackend("STDThread")
    vtkSMPTools.Initialize(2)
    if "ours" in tools and not os.path.exists(MMMESH):
        raise SystemExit("no %s (build it first)" % MMMESH)
    rows, jrows, frows, results = [], [], [], []
    for ph in make_phantoms(["lo"] if quick else ["lo", "hi"]):
        X, labels = ph.grid()
        vti = os.path.join(WORK, "%s-%s.vti" % (ph.name, ph.res))
        img = write_vti(vti, ph.dims, labels)
        values = sorted(set(np.unique(labels).tolist()) - {0})
        for tool in tools:
            t0 = time.time()
            if tool == "ours":
                vtm = os.path.join(WORK, "%s-%s.vtm" % (ph.name, ph.res))
                cured_vti = os.path.join(WORK, "%s-%s-cured.vti" % (ph.name, ph.res))
                subprocess.run([MMMESH] + extra + ["--write-labels", cured_vti, vti, vtm, "--quiet"],
                               check=True)
                secs = time.time() - t0
                cr = vtkXMLImageDataReader()
                cr.SetFileName(cured_vti)
                cr.Update()
                cured = vtk_to_numpy(cr.GetOutput().GetPointData().GetArray(0)).astype(np.int32)
                P, T, pair, sign, lc, blocks = read_ours(vtm)
                m = surface_metrics(ph, P, T, allowed_by_pair(ph, pair))
                m["wrong"] = wrong_side(ph, X, labels, blocks, cured)
                j = junction_metrics(ph, P, T, pair, lc)
                if j:
                    jrows.append((ph, j))
                Q, A = on_truth(ph, P, T, pair, lc)
                mq = surface_metrics(ph, Q, T, A)
                ms = surface_metrics(ph, on_truth(ph, P, T, pair, lc, curves=False)[0], T, A)
                d0, d1 = patch_dihedrals(P, T, pair, sign, lc)[0], patch_dihedrals(Q, T, pair, sign, lc)[0]
                frows.append("| %s | %s | %.2f / %.2f | %s | %.2f / %.2f | %.2f | %.2f |" % (
                    ph.name, ph.res, m["nmean"], m["np90"],
                    "%.2f / %.2f" % (ms["nmean"], ms["np90"]) if ph.junctions else "-",
                    mq["nmean"], mq["np90"], d0.mean(), d1.mean()))
            elif tool in ("slicer", "dmc"):
                surfs = run_slicer(img, values) if tool == "slicer" else run_dmc(img, values)
                secs = time.time() - t0
                Ps, Ts, Gs, n0 = [], [], [], 0
                for P, T, g in surfs:
                    Ps.append(P), Ts.append(T + n0), Gs.append(g)
                    n0 += len(P)
                P, T, g = np.concatenate(Ps), np.concatenate(Ts), np.concatenate(Gs)
                m = surface_metrics(ph, P, T, allowed_by_label(ph, g))
            else:
                raise SystemExit("unknown tool %s" % tool)
            m["secs"] = secs
            results.append((ph, tool, m))
            rows.append(fmt_row(ph, tool, m))
            print(rows[-1], flush=True)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    cmd = "/usr/bin/python3 bench/smoothness.py " + " ".join(argv)
    if os.environ.get("MMMESH_ARGS"):
        cmd = "MMMESH_ARGS=%s " % shlex.quote(os.environ["MMMESH_ARGS"]) + cmd
    lines = ["# Smoothness benchmark", "",
             "commit %s; command: `%s` (mmmesh %s)" % (commit, cmd.strip(), " ".join(extra)), "",
             "Against the exact analytic interfaces. Normal error: angle between each triangle's "
             "normal and the true normal at the closest point of its true interface (orientation "
             "ignored), area-weighted. Distances: mesh vertices to the true surface, in voxels. "
             "Wrong side (exact winding numbers by ray parity): voxel centres within 2 voxels of a label change that lie outside their "
             "own material's mesh or inside another's / centres tested (in brackets: of those, voxels the "
             "cures relabelled; ours only). Peers mirror "
             "bench/mmpeers.cxx; slicer gives each interface twice (one surface per label), dmc's "
             "joint surface too.", "",
             "| phantom | res | tool | triangles | normal err mean (deg) | p90 (deg) | >10 deg | "
             "RMS dist | max dist | min angle (deg) | wrong side |",
             "|---|---|---|---|---|---|---|---|---|---|---|"] + rows + [""]
    if jrows:
        lines += ["Junction curves (ours): edges where three patches meet, both ends LabelCount >= 3.", "",
                  "| phantom | res | edges | tangent err mean (deg, length-weighted) | max (deg) | "
                  "vertex RMS dist | max dist |", "|---|---|---|---|---|---|---|"]
        for ph, j in jrows:
            if j["edges"]:
                lines.append("| %s | %s | %d | %.2f | %.2f | %.3f | %.3f |" % (
                    ph.name, ph.res, j["edges"], j["tmean"], j["tmax"], j["vrms"], j["vmax"]))
            else:
                lines.append("| %s | %s | 0 | - | - | - | - |" % (ph.name, ph.res))
        lines.append("")
    if frows:
        lines += ["Our triangles with their vertices on the truth (surface vertices to the closest "
                  "point of their true interface, junction-curve vertices to the true circle, "
                  "junction points kept): the normal error our connectivity allows, and the mean "
                  "angle between the normals across edges inside patches (as `brodmann` measures "
                  "it) for our mesh and for that one.", "",
                  "| phantom | res | ours mean / p90 (deg) | surface vertices on the truth, "
                  "curves ours | all on the truth | dihedral ours (deg) | dihedral on the truth |",
                  "|---|---|---|---|---|---|---|"]
        lines += frows + [""]
    lines += ["Summary per tool (over all phantom rows):", ""]
    for tool in tools:
        ms = [m for _, t, m in results if t == tool]
        lines.append("- %s: mean normal error %.2f deg, max p90 %.2f deg, max RMS %.3f voxels, "
                     "meshing time %.1f s total" % (
                         tool, np.mean([m["nmean"] for m in ms]), max(m["np90"] for m in ms),
                         max(m["rms"] for m in ms), sum(m["secs"] for m in ms)))
    text = "\n".join(lines) + "\n"
    print()
    print(text)
    with open(os.path.join(ROOT, "bench", "smoothness.md"), "w") as f:
        f.write(text)


def brodmann(vtm):
    t0 = time.time()
    P, T, pair, sign, lc, _ = read_ours(vtm)
    ang, _ = patch_dihedrals(P, T, pair, sign, lc)
    print("%s: %d interface triangles, %d patch edges (junction edges left out)" % (vtm, len(T), len(ang)))
    print("dihedral normal angle across patch edges: mean %.2f deg, median %.2f deg, over 20 deg %.2f%%"
          % (ang.mean(), np.median(ang), 100.0 * np.mean(ang > 20)))
    print("(%.1f s)" % (time.time() - t0))


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "brodmann":
        if len(sys.argv) != 3:
            raise SystemExit("usage: smoothness.py brodmann OUT.vtm")
        brodmann(sys.argv[2])
    else:
        benchmark(sys.argv[1:])
