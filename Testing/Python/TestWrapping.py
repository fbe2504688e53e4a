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
print('wrapping OK')
