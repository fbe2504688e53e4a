"""The filters under MPI: what the ranks output together must be what one rank outputs.

Run by TestMPI.sh in these steps:
  pvbatch TestMPI.py prepare DIR
      writes DIR/phantom.vti (mm_synthetic.three_materials) and, when the atlas is installed,
      DIR/brodmann.vti (binary inline data: Debian's expat rejects large appended sections);
  mpirun -np N pvbatch --symmetric TestMPI.py run PLUGIN DIR TAG
      every rank reads the .vti files with XMLImageDataReader (which really reads only the
      rank's piece of the extent when asked for one), runs the one-click Multi-Material Mesh and
      the four-step chain, and writes DIR/TAG-rank<R>.json: per output, every leaf block of its
      local piece (name, cells, points, md5 of points + connectivity) and table rows; then
      SaveData writes the phantom's one-click output on all ranks as DIR/TAG-saved.vtm;
  pvpython TestMPI.py client PLUGIN DIR TAG PORT
      a client of `mpirun -np N pvserver --server-port=PORT` on this machine: builds the same
      pipelines on the server and fetches each rank's piece of every output (what that rank's
      representation renders), written as N rank files like run's;
  /usr/bin/python3 TestMPI.py compare DIR SERIAL_TAG PARALLEL_TAG
      the union over the parallel ranks against the serial run: same blocks (count, names) on
      every rank, per-block and total cells, and the non-empty pieces' digests equal the serial
      block's, table rows in total; and the two TAG-saved.vtm sets, when both exist, read back
      whole and equal block for block. Exit 1 with the differences.
"""
import glob
import hashlib
import json
import os
import sys


def prepare(d):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from mm_synthetic import three_materials
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

    def write(image, name):
        w = vtkXMLImageDataWriter()
        w.SetFileName(os.path.join(d, name))
        w.SetInputData(image)
        w.SetDataModeToBinary()
        assert w.Write() == 1, name

    write(three_materials(), 'phantom.vti')
    brodmann = '/usr/share/mricron/templates/brodmann.nii.gz'
    if os.path.exists(brodmann):
        from vtkmodules.vtkIOImage import vtkNIFTIImageReader
        r = vtkNIFTIImageReader()
        r.SetFileName(brodmann)
        r.Update()
        write(r.GetOutput(), 'brodmann.vti')


def summarize_blocks(mb):
    from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
    it = mb.NewTreeIterator()
    it.VisitOnlyLeavesOn()
    it.SkipEmptyNodesOff()
    blocks = []
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        pd = it.GetCurrentDataObject()
        md = it.GetCurrentMetaData() if it.HasCurrentMetaData() else None
        name = md.Get(vtkCompositeDataSet.NAME()) if md and md.Has(vtkCompositeDataSet.NAME()) \
            else str(it.GetCurrentFlatIndex())
        b = {'name': name, 'cells': 0, 'points': 0, 'digest': ''}
        if pd is not None:
            b['cells'] = pd.GetNumberOfCells()
            b['points'] = pd.GetNumberOfPoints()
            h = hashlib.md5()
            if pd.GetNumberOfPoints():
                h.update(memoryview(pd.GetPoints().GetData()).tobytes())
            polys = pd.GetPolys()
            if polys and polys.GetNumberOfCells():
                h.update(memoryview(polys.GetConnectivityArray()).tobytes())
                h.update(memoryview(polys.GetOffsetsArray()).tobytes())
            b['digest'] = h.hexdigest()
        blocks.append(b)
        it.GoToNextItem()
    return blocks


def build(d, record, record_table):
    """The pipelines of the comparison, each output handed to record / record_table (key, proxy,
    port). Returns the phantom's one-click filter."""
    from paraview.simple import XMLImageDataReader
    first = None
    cases = [('phantom', 'labels', 8, 10)]
    if os.path.exists(os.path.join(d, 'brodmann.vti')):
        cases.append(('brodmann', 'NIFTI', 64, 8))
    for name, array, min_region, iterations in cases:
        reader = XMLImageDataReader(FileName=[os.path.join(d, name + '.vti')])
        mesh = MultiMaterialMesh(Input=reader)  # noqa: F821 (from the plugin)
        mesh.Labels = ['POINTS', array]
        mesh.MinimumRegionSize = min_region
        mesh.NumberOfIterations = iterations
        record(name + ' one-click', mesh)
        first = first or mesh
        record_table(name + ' one-click quality', mesh, 2)
        tiny = TinyRegionCure(Input=reader)  # noqa: F821
        tiny.Labels = ['POINTS', array]
        tiny.MinimumRegionSize = min_region
        nm = NonManifoldCure(Input=tiny)  # noqa: F821
        nm.Labels = ['POINTS', array]
        nm.MinimumRegionSize = min_region
        part = MultiMaterialPartition(Input=nm)  # noqa: F821
        part.Labels = ['POINTS', array]
        flow = ConstrainedGeometricFlow(Input=part)  # noqa: F821
        flow.NumberOfIterations = iterations
        record(name + ' chain flow', flow)
        if name == 'phantom':  # the partition, the report and the remesh (each re-runs upstream)
            record(name + ' chain partition', part)
            record(name + ' chain partition patches', part, 1)
            quality = MultiMaterialMeshQuality(Input=flow)  # noqa: F821
            record_table(name + ' chain quality', quality)
            remesh = MultiMaterialRemesh(Input=flow)  # noqa: F821
            remesh.TargetEdgeLength = 2.0
            record(name + ' chain remesh', remesh)
            remeshed = MultiMaterialMesh(Input=reader)  # noqa: F821
            remeshed.Labels = ['POINTS', array]
            remeshed.MinimumRegionSize = min_region
            remeshed.NumberOfIterations = iterations
            remeshed.RemeshEdgeLength = 2.0
            record(name + ' one-click remeshed', remeshed)
    return first


def save(d, tag, out):
    with open(os.path.join(d, '%s-rank%d.json' % (tag, out['rank'])), 'w') as f:
        json.dump(out, f, indent=1)
    print('rank %d of %d: %s' % (out['rank'], out['size'], ', '.join(
        '%s %d blocks/%d cells' % (k, len(v['blocks']), sum(b['cells'] for b in v['blocks']))
        if 'blocks' in v else '%s %d rows' % (k, v['rows']) for k, v in out['outputs'].items())))


def run(plugin, d, tag):
    from paraview.simple import LoadPlugin
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    LoadPlugin(plugin, remote=False, ns=globals())
    ctrl = vtkMultiProcessController.GetGlobalController()
    rank, size = ctrl.GetLocalProcessId(), ctrl.GetNumberOfProcesses()
    out = {'rank': rank, 'size': size, 'outputs': {}}

    def local(proxy, port=0):
        proxy.UpdatePipeline()
        # What a representation asks for: this rank's piece. ParaView skips UpdatePipeline()
        # for a proxy it updated before, though a consumer may have asked its algorithm for
        # another piece since (the flow asks the partition for piece 0 of 1).
        alg = proxy.GetClientSideObject()
        alg.UpdatePiece(rank, size, 0)
        return alg.GetOutputDataObject(port)

    def record(key, proxy, port=0):
        out['outputs'][key] = {'blocks': summarize_blocks(local(proxy, port))}

    def record_table(key, proxy, port=0):
        out['outputs'][key] = {'rows': local(proxy, port).GetNumberOfRows()}

    mesh = build(d, record, record_table)
    save(d, tag, out)
    # ParaView's own writer on all ranks: one .vtm set of the whole mesh (compare reads it).
    from paraview.simple import SaveData
    SaveData(os.path.join(d, '%s-saved.vtm' % tag), proxy=mesh)


def client(plugin, d, tag, port):
    """A client of `mpirun -np N pvserver` on localhost:port: the same pipelines built on the
    server, each rank's piece of every output fetched (what that rank's representation shows),
    written as N rank files for compare."""
    from paraview import servermanager
    from paraview.simple import Connect, Disconnect, LoadPlugin
    Connect('localhost', int(port))
    LoadPlugin(plugin, remote=True, ns=globals())
    size = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    outs = [{'rank': r, 'size': size, 'outputs': {}} for r in range(size)]

    def piece(proxy, r, port):
        proxy.UpdatePipeline()
        return servermanager.Fetch(proxy, r, None, port)

    def record(key, proxy, port=0):
        for r in range(size):
            outs[r]['outputs'][key] = {'blocks': summarize_blocks(piece(proxy, r, port))}

    def record_table(key, proxy, port=0):
        for r in range(size):
            outs[r]['outputs'][key] = {'rows': piece(proxy, r, port).GetNumberOfRows()}

    build(d, record, record_table)
    for out in outs:
        save(d, tag, out)
    Disconnect()


def load(d, tag):
    ranks = []
    for p in sorted(glob.glob(os.path.join(d, tag + '-rank*.json'))):
        with open(p) as f:
            ranks.append(json.load(f))
    assert ranks and len(ranks) == ranks[0]['size'], 'missing rank files for ' + tag
    return sorted(ranks, key=lambda r: r['rank'])


def compare(d, serial_tag, parallel_tag):
    serial, = load(d, serial_tag)
    ranks = load(d, parallel_tag)
    failures = []
    for key, ref in serial['outputs'].items():
        pieces = [r['outputs'][key] for r in ranks]
        if 'rows' in ref:
            rows = [p['rows'] for p in pieces]
            print('%-34s serial %d rows; %d ranks %d rows %s' % (key, ref['rows'], len(ranks),
                                                                 sum(rows), rows))
            if sum(rows) != ref['rows']:
                failures.append('%s: %d rows, serial %d' % (key, sum(rows), ref['rows']))
            continue
        sb = ref['blocks']
        names = []
        for p in pieces:
            names += [b['name'] for b in p['blocks'] if b['name'] not in names]
        cells = sum(b['cells'] for p in pieces for b in p['blocks'])
        print('%-34s serial %d blocks/%d cells; %d ranks %d blocks/%d cells (%s)' % (
            key, len(sb), sum(b['cells'] for b in sb), len(ranks), len(names), cells,
            ', '.join('%d/%d' % (len(p['blocks']), sum(b['cells'] for b in p['blocks']))
                      for p in pieces)))
        for r, p in enumerate(pieces):
            if [b['name'] for b in p['blocks']] != [b['name'] for b in sb]:
                failures.append('%s: rank %d has blocks %s, serial %s' % (
                    key, r, [b['name'] for b in p['blocks']], [b['name'] for b in sb]))
        if cells != sum(b['cells'] for b in sb):
            failures.append('%s: %d cells, serial %d' % (key, cells, sum(b['cells'] for b in sb)))
        for b in sb:
            mine = [m for p in pieces for m in p['blocks'] if m['name'] == b['name'] and m['cells']]
            if [m['digest'] for m in mine] != [b['digest']]:
                failures.append('%s: block %s: %d cells in %d pieces, serial %d (points or '
                                'connectivity differ)' % (key, b['name'], sum(m['cells'] for m in mine),
                                                          len(mine), b['cells']))
    # The .vtm sets SaveData wrote on all ranks (run): read back whole, block for block.
    saved = [os.path.join(d, '%s-saved.vtm' % t) for t in (serial_tag, parallel_tag)]
    if all(os.path.exists(p) for p in saved):
        from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataReader
        sets = []
        for p in saved:
            reader = vtkXMLMultiBlockDataReader()
            reader.SetFileName(p)
            reader.Update()
            sets.append(summarize_blocks(reader.GetOutput()))
        print('%-34s serial %d blocks/%d cells; written on %d ranks %d blocks/%d cells' % (
            'phantom one-click, SaveData', len(sets[0]), sum(b['cells'] for b in sets[0]),
            len(ranks), len(sets[1]), sum(b['cells'] for b in sets[1])))
        if sets[0] != sets[1]:
            failures.append('the .vtm set SaveData wrote on %d ranks differs from the serial one'
                            % len(ranks))
    for f in failures[:40]:
        print('FAIL ' + f)
    if len(failures) > 40:
        print('FAIL ... %d more' % (len(failures) - 40))
    return 1 if failures else 0


if __name__ == '__main__':
    what = sys.argv[1]
    if what == 'prepare':
        prepare(sys.argv[2])
    elif what == 'run':
        run(*sys.argv[2:5])
    elif what == 'client':
        client(*sys.argv[2:6])
    elif what == 'compare':
        sys.exit(compare(*sys.argv[2:5]))
    else:
        sys.exit('usage: TestMPI.py prepare DIR | run PLUGIN DIR TAG | client PLUGIN DIR TAG PORT | '
                 'compare DIR SERIAL PARALLEL')
