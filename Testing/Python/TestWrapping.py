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
# The one-click filter gives the same blocks.
one = vtkMultiMaterialMesh()
one.SetInputData(img)
one.SetMinimumRegionSize(8)
one.Update()
assert one.GetOutput().GetNumberOfBlocks() == 4
print('wrapping OK')
