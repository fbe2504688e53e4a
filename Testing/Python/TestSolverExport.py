"""The whole conforming complex handed to tetrahedral meshers (issue 17 item 3): mmmesh
--format smesh|poly|mesh|msh on phantoms, then Debian's tetgen (run as a program) makes
tetrahedra from the .smesh, .poly and .mesh: every material must become a tetrahedral region
(the region attribute is its label) whose volume is the material's mesh volume (--stats) within
0.1 %, and every patch tag (facet marker) must survive on exactly the input's triangles. gmsh
reads the .msh back: the physical surfaces (one per patch) and volumes (one per material) and
the triangles of each patch; and gmsh -3 tetrahedralizes the --format geo pair: each physical
volume (a material) with the material's volume within 0.1 %, every surface triangle kept. Skipped (77) without tetgen or gmsh, failed instead under
MM_REQUIRE_ALL_TESTS=1 (CI).
usage: TestSolverExport.py MMMESH MMPHANTOM"""
import collections
import json
import os
import shutil
import subprocess
import sys
import tempfile

mmmesh, mmphantom = sys.argv[1], sys.argv[2]
for tool in ('tetgen', 'gmsh'):
    if shutil.which(tool) is None:
        if os.environ.get('MM_REQUIRE_ALL_TESTS') == '1':
            sys.exit('FAIL: %s missing (MM_REQUIRE_ALL_TESTS=1; scripts/setup.sh installs it)' % tool)
        print('SKIP: %s missing (scripts/setup.sh installs it)' % tool)
        sys.exit(77)


def rows(path):
    out = []
    for line in open(path):
        line = line.split('#')[0].split()
        if line:
            out.append(line)
    return out


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit('FAIL: %s exited %d: %s %s' % (' '.join(cmd), r.returncode, r.stdout[-400:], r.stderr[-400:]))
    return r


def input_markers(path):
    """Per marker, the number of input triangles (.smesh, .poly or .mesh)."""
    count = collections.Counter()
    r = rows(path)
    if path.endswith('.mesh'):
        i = [k for k, x in enumerate(r) if x[0] == 'Triangles'][0]
        for x in r[i + 2:i + 2 + int(r[i + 1][0])]:
            count[int(x[3])] += 1
        return count
    nn = int(r[0][0])
    k = 1 + nn
    nf = int(r[k][0])
    k += 1
    for _ in range(nf):
        if path.endswith('.smesh'):
            count[int(r[k][4])] += 1
            k += 1
        else:
            count[int(r[k][2])] += 1
            k += 2
    return count


def _read(reader):
    reader.Update()
    return reader.GetOutput()


def tet_volumes(base):
    """Per region attribute, the volume of tetgen's tetrahedra; per marker, the boundary faces."""
    node = rows(base + '.node')
    n = int(node[0][0])
    first = int(node[1][0])
    X = {int(x[0]): tuple(map(float, x[1:4])) for x in node[1:n + 1]}
    ele = rows(base + '.ele')
    m, per, attrs = int(ele[0][0]), int(ele[0][1]), int(ele[0][2])
    vol = collections.defaultdict(float)
    for x in ele[1:m + 1]:
        a, b, c, d = (X[int(v)] for v in x[1:1 + per][:4])
        u = [b[i] - a[i] for i in range(3)]
        v = [c[i] - a[i] for i in range(3)]
        w = [d[i] - a[i] for i in range(3)]
        det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
               + u[2] * (v[0] * w[1] - v[1] * w[0]))
        key = float(x[1 + per]) if attrs else None
        vol[key] += abs(det) / 6.0
    face = rows(base + '.face')
    nfc, marked = int(face[0][0]), int(face[0][1])
    markers = collections.Counter(int(x[4]) for x in face[1:nfc + 1]) if marked else collections.Counter()
    del first
    return vol, markers


tmp = tempfile.mkdtemp()
failures = []
try:
    for name, size in (('nested-shells', 20), ('blobs', 24), ('two-cubes-face', 4), ('capsid60', 28)):
        vti = os.path.join(tmp, name + '.vti')
        run([mmphantom, name, vti, str(size)])
        stats = os.path.join(tmp, name + '.json')
        run([mmmesh, '--quiet', '--stats', stats, vti, os.path.join(tmp, name + '.vtm')])
        volume = {int(m['Label']): float(m['Volume']) for m in json.load(open(stats))['materials']}
        for fmt in ('smesh', 'poly', 'mesh', 'msh', 'geo'):
            out = os.path.join(tmp, '%s-%s.%s' % (name, fmt, fmt))
            run([mmmesh, '--quiet', '--format', fmt, vti, out])
            if fmt == 'geo':
                # gmsh -3 tetrahedralizes every material: tets per physical volume (named by
                # label) with the material's volume, the patches' triangles kept.
                tets = os.path.join(tmp, name + '-geo-tets.msh')
                run(['gmsh', '-3', out, '-o', tets, '-format', 'msh22'], cwd=tmp)
                r = rows(tets)
                i = [k for k, x in enumerate(r) if x[0] == '$PhysicalNames'][0]
                names = {(int(x[0]), int(x[1])): x[2].strip('"') for x in r[i + 2:i + 2 + int(r[i + 1][0])]}
                n = [k for k, x in enumerate(r) if x[0] == '$Nodes'][0]
                X = {int(x[0]): tuple(map(float, x[1:4])) for x in r[n + 2:n + 2 + int(r[n + 1][0])]}
                j = [k for k, x in enumerate(r) if x[0] == '$Elements'][0]
                vol = collections.defaultdict(float)
                tri = collections.Counter()
                for x in r[j + 2:j + 2 + int(r[j + 1][0])]:
                    ntags = int(x[2])
                    nodes = [int(v) for v in x[3 + ntags:]]
                    physical = int(x[3])
                    if x[1] == '4':
                        a, b, c, d = (X[v] for v in nodes)
                        u = [b[k] - a[k] for k in range(3)]
                        v = [c[k] - a[k] for k in range(3)]
                        w = [d[k] - a[k] for k in range(3)]
                        det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                               + u[2] * (v[0] * w[1] - v[1] * w[0]))
                        vol[int(names[(3, physical)])] += abs(det) / 6.0
                    elif x[1] == '2':
                        tri[names[(2, physical)]] += 1
                for label, v in volume.items():
                    if abs(vol.get(label, 0.0) - v) > 1e-3 * v:
                        failures.append('%s geo: gmsh gives material %d a tet volume %.6g, mesh volume %.6g'
                                        % (name, label, vol.get(label, 0.0), v))
                if sorted(vol) != sorted(volume):
                    failures.append('%s geo: physical volumes %s, materials %s' % (name, sorted(vol), sorted(volume)))
                smesh_tri = input_markers(os.path.join(tmp, '%s-smesh.smesh' % name))
                table = {}
                for line in open(os.path.join(tmp, '%s-smesh.smesh' % name)):
                    if line.startswith('# patch ') and line[len('# patch ')].isdigit():
                        k, v = line[len('# patch '):].split('=')
                        table[v.strip()] = int(k)
                if {table[nm]: c for nm, c in tri.items()} != dict(smesh_tri):
                    failures.append('%s geo: the triangles per physical surface after gmsh -3 differ from '
                                    'the .smesh markers' % name)
                continue
            if fmt == 'msh':
                back = os.path.join(tmp, name + '-back.msh')
                run(['gmsh', out, '-0', '-o', back, '-format', 'msh22'])
                r = rows(back)
                i = [k for k, x in enumerate(r) if x[0] == '$PhysicalNames'][0]
                names = {(int(x[0]), int(x[1])): x[2].strip('"') for x in r[i + 2:i + 2 + int(r[i + 1][0])]}
                surfaces = {t: nm for (dim, t), nm in names.items() if dim == 2}
                volumes = sorted(int(nm) for (dim, t), nm in names.items() if dim == 3)
                if volumes != sorted(volume):
                    failures.append('%s msh: physical volumes %s, materials %s' % (name, volumes, sorted(volume)))
                j = [k for k, x in enumerate(r) if x[0] == '$Elements'][0]
                tri = collections.Counter()
                for x in r[j + 2:j + 2 + int(r[j + 1][0])]:
                    if x[1] == '2':
                        tri[surfaces[int(x[3])]] += 1
                smesh = input_markers(os.path.join(tmp, '%s-smesh.smesh' % name))
                table = {}
                for line in open(os.path.join(tmp, '%s-smesh.smesh' % name)):
                    if line.startswith('# patch ') and line[len('# patch ')].isdigit():
                        k, v = line[len('# patch '):].split('=')
                        table[v.strip()] = int(k)
                if {table[nm]: c for nm, c in tri.items()} != dict(smesh):
                    failures.append('%s msh: triangles per physical surface differ from the .smesh markers' % name)
                continue
            cmd = ['tetgen', '-pAYQ' if fmt != 'mesh' else '-pYQ', out]
            run(cmd)
            base = out[:out.rfind('.')] + '.1'
            vol, markers = tet_volumes(base)
            want = input_markers(out)
            if markers != want:
                failures.append('%s %s: boundary face markers %s, input %s' % (name, fmt, dict(markers), dict(want)))
            if fmt == 'mesh':
                continue  # MEDIT has no regions or holes: the markers are what it carries
            for label, v in volume.items():
                got = vol.get(float(label), 0.0)
                if abs(got - v) > 1e-3 * v:
                    failures.append('%s %s: material %d has tet volume %.6g, mesh volume %.6g' % (name, fmt, label, got, v))
            extra = set(vol) - {float(l) for l in volume}
            if extra:
                failures.append('%s %s: tetrahedra with attributes %s that are no material' % (name, fmt, sorted(extra)))
        print('%s: %d materials, tetgen regions and patch markers, gmsh physical groups OK' % (name, len(volume))
              if not failures else '%s: checked' % name)
    # The writer class from Python gives the bytes mmmesh writes (same pipeline, defaults).
    sys.path.insert(0, os.environ.get('MM_PYTHONPATH', ''))
    import multimaterial
    from multimaterial import vtkMultiMaterialComplexWriter, vtkMultiMaterialMesh
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader
    reader = vtkXMLImageDataReader()
    reader.SetFileName(os.path.join(tmp, 'blobs.vti'))
    mesh = vtkMultiMaterialMesh()
    mesh.SetInputConnection(reader.GetOutputPort())
    writer = vtkMultiMaterialComplexWriter()
    writer.SetInputConnection(mesh.GetOutputPort())
    writer.SetFileName(os.path.join(tmp, 'py.smesh'))
    if writer.Write() != 1:
        failures.append('vtkMultiMaterialComplexWriter failed')
    elif open(os.path.join(tmp, 'py.smesh'), 'rb').read() != open(os.path.join(tmp, 'blobs-smesh.smesh'), 'rb').read():
        failures.append('vtkMultiMaterialComplexWriter and mmmesh --format smesh differ')
    else:
        print('vtkMultiMaterialComplexWriter (Python) writes the bytes of mmmesh --format smesh')
    # With the background meshed too (IncludeBackground), its block is no region: open where it
    # meets the image border, else the unbounded outside. The regions are the materials.
    for name in ('nested-shells', 'capsid60'):
        reader.SetFileName(os.path.join(tmp, name + '.vti'))
        with_bg = multimaterial.mesh(_read(reader), IncludeBackground=True)
        writer.SetInputData(with_bg)
        bg_file = os.path.join(tmp, name + '-bg.smesh')
        writer.SetFileName(bg_file)
        if writer.Write() != 1:
            failures.append('%s: the complex with the background block was not written' % name)
            continue
        run(['tetgen', '-pAYQ', bg_file])
        vol, _ = tet_volumes(bg_file[:-len('.smesh')] + '.1')
        labels = {int(m['Label']) for m in json.load(open(os.path.join(tmp, name + '.json')))['materials']}
        if {int(a) for a in vol} != labels:
            failures.append('%s with background: tetgen regions %s, materials %s' % (name, sorted(vol), sorted(labels)))
    # An empty complex is an error, not an empty file.
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    writer.SetInputData(vtkMultiBlockDataSet())
    writer.SetFileName(os.path.join(tmp, 'empty.smesh'))
    if writer.Write() != 0 or os.path.exists(os.path.join(tmp, 'empty.smesh')):
        failures.append('an empty multiblock was written')
finally:
    shutil.rmtree(tmp, ignore_errors=True)
if failures:
    print('FAIL:\n  ' + '\n  '.join(failures[:20]))
    sys.exit(1)
print('solver export OK')
