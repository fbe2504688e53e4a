"""The wrapped module in plain VTK Python: import, run the chain, check the invariants."""
import sys
import os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mm_synthetic import three_materials  # noqa: E402
from multimaterial import (vtkTinyRegionCure, vtkNonManifoldCure, vtkMultiMaterialPartition,  # noqa: E402
                           vtkConstrainedGeometricFlow, vtkMultiMaterialMeshQuality,
                           vtkMultiMaterialMesh)

img = three_materials()
tiny = vtkTinyRegionCure()
tiny.SetInputData(img)
tiny.SetMinimumRegionSize(8)
cure = vtkNonManifoldCure()
cure.SetInputConnection(tiny.GetOutputPort())
cure.SetMinimumRegionSize(8)
part = vtkMultiMaterialPartition()
part.SetInputConnection(cure.GetOutputPort())
flow = vtkConstrainedGeometricFlow()
flow.SetInputConnection(part.GetOutputPort())
qual = vtkMultiMaterialMeshQuality()
qual.SetInputConnection(flow.GetOutputPort())
qual.Update()
t = qual.GetOutput()
assert t.GetNumberOfRows() == 4, t.GetNumberOfRows()
for r in range(t.GetNumberOfRows()):
    row = {t.GetColumnName(c): t.GetValue(r, c).ToString() for c in range(t.GetNumberOfColumns())}
    assert int(row['Closed']) == 1, row
    assert int(row['NonManifoldEdges']) == 0 and int(row['NonManifoldVertices']) == 0, row
    assert int(row['MisorientedEdges']) == 0, row
    assert abs(float(row['RelativeVolumeError'])) < 0.005, row
    assert float(row['MinimumAngle']) >= 15.0, row
assert flow.GetNumberOfRemainingIntersections() == 0
# The remesh, wrapped like the others: fewer triangles, the same four closed materials.
from multimaterial import vtkMultiMaterialRemesh  # noqa: E402
remesh = vtkMultiMaterialRemesh()
remesh.SetInputConnection(flow.GetOutputPort())
remesh.SetTargetEdgeLength(2.0)
remesh.Update()
assert remesh.GetValid()
assert remesh.GetNumberOfOutputTriangles() < remesh.GetNumberOfInputTriangles()
qr = vtkMultiMaterialMeshQuality()
qr.SetInputConnection(remesh.GetOutputPort())
qr.Update()
assert qr.GetOutput().GetNumberOfRows() == 4
for r in range(qr.GetOutput().GetNumberOfRows()):
    t2 = qr.GetOutput()
    row = {t2.GetColumnName(c): t2.GetValue(r, c).ToString() for c in range(t2.GetNumberOfColumns())}
    assert int(row['Closed']) == 1 and int(row['MisorientedEdges']) == 0, row
    assert abs(float(row['RelativeVolumeError'])) < 0.005, row
# The one-click filter is the stage chain: the same blocks (names, labels, points and
# triangles, bit for bit) as vtkNonManifoldCure -> vtkMultiMaterialPartition ->
# vtkConstrainedGeometricFlow with the same parameters; its stage parameters are the stages'.
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
import numpy  # noqa: E402


def run_chain(time_step):
    c = vtkNonManifoldCure()
    c.SetInputData(img)
    c.SetMinimumRegionSize(8)
    p = vtkMultiMaterialPartition()
    p.SetInputConnection(c.GetOutputPort())
    f = vtkConstrainedGeometricFlow()
    f.SetInputConnection(p.GetOutputPort())
    f.SetTimeStep(time_step)
    f.Update()
    return f.GetOutput()


def blocks(mb):
    out = []
    for b in range(mb.GetNumberOfBlocks()):
        pd = mb.GetBlock(b)
        name = mb.GetMetaData(b).Get(vtkCompositeDataSet.NAME())
        label = pd.GetFieldData().GetArray('Label').GetValue(0)
        pts = vtk_to_numpy(pd.GetPoints().GetData())
        conn = vtk_to_numpy(pd.GetPolys().GetConnectivityArray())
        out.append((name, label, pts, conn))
    return out


def same(a, b):
    assert len(a) == len(b), (len(a), len(b))
    for x, y in zip(a, b):
        assert x[0] == y[0] and x[1] == y[1], (x[:2], y[:2])
        assert x[2].shape == y[2].shape and numpy.array_equal(x[2], y[2]), f"points of block {x[0]}"
        assert numpy.array_equal(x[3], y[3]), f"triangles of block {x[0]}"


one = vtkMultiMaterialMesh()
one.SetInputData(img)
one.SetMinimumRegionSize(8)
one.Update()
assert one.GetOutput().GetNumberOfBlocks() == 4
same(blocks(one.GetOutput()), blocks(run_chain(vtkConstrainedGeometricFlow().GetTimeStep())))
one.GetFlowFilter().SetTimeStep(0.01)
one.Update()
same(blocks(one.GetOutput()), blocks(run_chain(0.01)))
assert one.GetQuality().GetNumberOfRows() == 4
assert one.GetCuredLabels().GetNumberOfPoints() == img.GetNumberOfPoints()
# A label table (issue 17 item 1): a property of the partition, a shortcut here.
import tempfile  # noqa: E402
with tempfile.NamedTemporaryFile('w', suffix='.txt', delete=False) as t:
    t.write('1 First\n3 Third\n')
one.SetLabelTableFileName(t.name)
assert one.GetPartitionFilter().GetLabelTableFileName() == t.name
one.Update()
names = [one.GetOutput().GetMetaData(b).Get(vtkCompositeDataSet.NAME()) for b in range(4)]
assert names[0] == 'First' and names[2] == 'Third', names
assert one.GetPartitionFilter().GetNumberOfNamedMaterials() == 2
assert one.GetOutput().GetBlock(0).GetFieldData().GetAbstractArray('LabelName').GetValue(0) == 'First'
os.unlink(t.name)

# The one-call helpers (issue 17 item 4) and the label reader (item 2).
import multimaterial  # noqa: E402
assert 'volume' in multimaterial.mesh.__doc__ and 'label_table' in multimaterial.read_labels.__doc__
quick = multimaterial.mesh(img, iterations=3, TimeStep=0.5, KeepLargestRegion=True)
assert quick.GetNumberOfBlocks() == 4, quick.GetNumberOfBlocks()
ref = vtkMultiMaterialMesh()
ref.SetInputData(img)
ref.SetNumberOfIterations(3)
ref.GetFlowFilter().SetTimeStep(0.5)
ref.Update()
for b in range(4):
    assert quick.GetBlock(b).GetNumberOfCells() == ref.GetOutput().GetBlock(b).GetNumberOfCells()
for bad in ({'Bogus': 1},):
    try:
        multimaterial.mesh(img, **bad)
        raise AssertionError('an unknown stage parameter was accepted')
    except ValueError:
        pass
try:
    multimaterial.read_labels('/nonexistent/volume.nii.gz')
    raise AssertionError('a missing file was read')
except ValueError:
    pass
aal = '/usr/share/mricron/templates/aal.nii.gz'
if os.path.exists(aal):
    vol, table = multimaterial.read_labels(aal)
    assert vol.GetDimensions() == (181, 217, 181)
    assert table[1][0] == 'Precentral_L' and len(table[1][1]) == 3, table[1]
    assert table[2][0] == 'Precentral_R', table[2]
    fd = vol.GetFieldData()
    assert fd.GetAbstractArray('LabelTableFiles').GetNumberOfValues() == 2
    # The partition names the blocks from the reader's tables (no LabelTableFileName).
    part = vtkMultiMaterialPartition()
    part.SetInputData(vol)
    part.Update()
    assert part.GetOutput(0).GetNumberOfBlocks() == 116
    assert part.GetOutput(0).GetMetaData(0).Get(vtkCompositeDataSet.NAME()) == 'Precentral_L'
print('wrapping OK')
