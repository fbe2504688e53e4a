"""pvpython, headless: load the built plugin, check the proxies, run the chain on a synthetic
volume and (when present) on the Brodmann atlas, and check the quality report."""
import sys
import os
from paraview.simple import (LoadPlugin, TrivialProducer, servermanager, OpenDataFile,  # noqa: F401
                             UpdatePipeline)
plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
names = ['TinyRegionCure', 'NonManifoldCure', 'MultiMaterialPartition', 'ConstrainedGeometricFlow',
         'MultiMaterialMesh', 'MultiMaterialMeshQuality', 'MultiMaterialRemesh']
for n in names:
    assert n in globals(), 'missing proxy ' + n
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mm_synthetic import three_materials  # noqa: E402


def check(table, expected_rows):
    assert table.GetNumberOfRows() == expected_rows, table.GetNumberOfRows()
    cols = [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())]
    for r in range(table.GetNumberOfRows()):
        row = dict(zip(cols, [table.GetValue(r, c).ToString() for c in range(len(cols))]))
        assert int(row['Closed']) == 1, row
        assert int(row['NonManifoldEdges']) == 0 and int(row['NonManifoldVertices']) == 0, row
        assert abs(float(row['RelativeVolumeError'])) < 0.005, row


src = TrivialProducer()
src.GetClientSideObject().SetOutput(three_materials())
tiny = TinyRegionCure(Input=src)
tiny.Labels = ['POINTS', 'labels']
tiny.MinimumRegionSize = 8
nm = NonManifoldCure(Input=tiny)
nm.Labels = ['POINTS', 'labels']
part = MultiMaterialPartition(Input=nm)
part.Labels = ['POINTS', 'labels']
flow = ConstrainedGeometricFlow(Input=part)
flow.NumberOfIterations = 10
q = MultiMaterialMeshQuality(Input=flow)
q.UpdatePipeline()
check(servermanager.Fetch(q), 4)
# The remesh on the flow's output keeps the four closed materials.
remesh = MultiMaterialRemesh(Input=flow)
remesh.TargetEdgeLength = 2.0
qr = MultiMaterialMeshQuality(Input=remesh)
qr.UpdatePipeline()
check(servermanager.Fetch(qr), 4)

# Issue 16 item 6: after the one-click filter has run once, the four-step chain built in one
# expression gets a stale default array ('GlobalIds', not in its input) from ParaView; the
# filters fall back to the active scalars (with a warning) and mesh as the explicit chain does.
once = MultiMaterialMesh(Input=src)
once.UpdatePipeline()
assert servermanager.Fetch(once).GetNumberOfBlocks() == 4
chain = ConstrainedGeometricFlow(Input=MultiMaterialPartition(Input=NonManifoldCure(
    Input=TinyRegionCure(Input=src, MinimumRegionSize=8))), NumberOfIterations=10)
q1 = MultiMaterialMeshQuality(Input=chain)
q1.UpdatePipeline()
check(servermanager.Fetch(q1), 4)
assert servermanager.Fetch(chain).GetNumberOfBlocks() == 4
# The default pvpython gives a filter made after the quality reports is ROWS 'BoundaryEdges' (a
# table's column); VTK raises an error if that reaches GetInputArrayToProcess on an image. The
# one-click filter falls back to the labels, with a warning, and meshes the four materials.
stale = MultiMaterialMesh(Input=src, MinimumRegionSize=8, NumberOfIterations=10)
stale.Labels = ['ROWS', 'BoundaryEdges']
stale.UpdatePipeline()
assert servermanager.Fetch(stale).GetNumberOfBlocks() == 4
check(servermanager.Fetch(MultiMaterialMeshQuality(Input=stale)), 4)


# Issue 15: the one-click filter's remesh, adaptive through one property (off by default):
# each wedge of the ball (radius 9.6 voxels, under 4 L) gets more triangles than the isotropic
# remesh gives it at the same Remesh Edge Length (118, 172, 124 -> 140, 216, 142 at L = 4; the
# 4-voxel cube is not compared: the isotropic remesh keeps its input surface there), and the
# four materials stay closed.
def wedge_triangles(source):
    mb = servermanager.Fetch(source)
    counts = {}
    for b in range(mb.GetNumberOfBlocks()):
        label = int(mb.GetBlock(b).GetFieldData().GetArray('Label').GetTuple1(0))
        counts[label] = mb.GetBlock(b).GetNumberOfCells()
    return [counts[label] for label in (1, 2, 3)]


oneclick = MultiMaterialMesh(Input=src, MinimumRegionSize=8, NumberOfIterations=10)
oneclick.Labels = ['POINTS', 'labels']  # (the default here is the stale one above)
assert oneclick.RemeshEdgeLength == 0 and oneclick.RemeshAdaptive == 0
oneclick.RemeshEdgeLength = 4.0
oneclick.UpdatePipeline()
isotropic = wedge_triangles(oneclick)
oneclick.RemeshAdaptive = 1
oneclick.UpdatePipeline()
adaptive = wedge_triangles(oneclick)
assert all(a > i for a, i in zip(adaptive, isotropic)), (isotropic, adaptive)
assert sum(adaptive) > 1.1 * sum(isotropic), (isotropic, adaptive)
check(servermanager.Fetch(MultiMaterialMeshQuality(Input=oneclick)), 4)
print('one-click remesh at L = 4, the wedges: %s triangles isotropic, %s adaptive'
      % (isotropic, adaptive))
# The label property lists integral arrays only, so a float array that is the active scalars
# is neither listed nor the default.
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
img = three_materials()
density = vtkFloatArray()
density.SetName('density')
density.SetNumberOfTuples(img.GetNumberOfPoints())
density.Fill(1.0)
img.GetPointData().AddArray(density)
img.GetPointData().SetActiveScalars('density')
src3 = TrivialProducer()
src3.GetClientSideObject().SetOutput(img)
src3.UpdatePipeline()
for proxy in (TinyRegionCure(Input=src3), MultiMaterialMesh(Input=src3)):
    dom = proxy.GetProperty('SelectInputScalars').SMProperty.GetDomain('array_list')
    listed = [dom.GetString(i) for i in range(dom.GetNumberOfStrings())]
    assert listed == ['labels'], listed
    assert list(proxy.Labels) == ['POINTS', 'labels'], proxy.Labels
# A label table through the proxy property (issue 17 item 1): names and colours on the blocks.
import tempfile  # noqa: E402
with tempfile.NamedTemporaryFile('w', suffix='.txt', delete=False) as t:
    t.write('1 First 10 20 30 0\n2 Second 40 50 60 0\n')
assert part.LabelTableFileName == ''
part.LabelTableFileName = t.name
part.UpdatePipeline()
mb = servermanager.Fetch(part)
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet  # noqa: E402
assert mb.GetMetaData(0).Get(vtkCompositeDataSet.NAME()) == 'First', mb.GetMetaData(0).Get(vtkCompositeDataSet.NAME())
fd = mb.GetBlock(1).GetFieldData()
assert fd.GetAbstractArray('LabelName').GetValue(0) == 'Second'
assert [fd.GetArray('Color').GetComponent(0, k) for k in range(3)] == [40, 50, 60]
os.unlink(t.name)
part.LabelTableFileName = ''

# The complex writer (issue 17 item 3) is a ParaView writer: File > Save Data as .smesh.
import tempfile as _tf  # noqa: E402
from paraview.simple import SaveData  # noqa: E402
smesh = os.path.join(_tf.mkdtemp(), 'chain.smesh')
SaveData(smesh, proxy=flow)
with open(smesh) as f:
    text = f.read()
assert text.startswith('# MultiMaterialMeshing'), text[:80]
assert '# patch 1 = ' in text
os.unlink(smesh)

# File > Open on a NIfTI atlas (issue 17 item 2): the plugin's reader, with the atlas's own
# label table, so the one-click filter names the blocks after the areas.
aal = '/usr/share/mricron/templates/aal.nii.gz'
if os.path.exists(aal):
    opened = OpenDataFile(aal)
    assert opened.GetXMLName() == 'MultiMaterialLabelReader', opened.GetXMLName()
    named = MultiMaterialMesh(Input=opened)
    named.Smooth = 0
    named.UpdatePipeline()
    amb = servermanager.Fetch(named)
    assert amb.GetNumberOfBlocks() == 116, amb.GetNumberOfBlocks()
    assert amb.GetMetaData(0).Get(vtkCompositeDataSet.NAME()) == 'Precentral_L'
    assert amb.GetBlock(0).GetFieldData().GetArray('Color').GetNumberOfComponents() == 3

brodmann = '/usr/share/mricron/templates/brodmann.nii.gz'
if os.path.exists(brodmann) and os.environ.get('MM_SKIP_BRODMANN') is None:
    from vtkmodules.vtkIOImage import vtkNIFTIImageReader
    r = vtkNIFTIImageReader()
    r.SetFileName(brodmann)
    r.Update()
    src2 = TrivialProducer()
    src2.GetClientSideObject().SetOutput(r.GetOutput())
    mesh = MultiMaterialMesh(Input=src2)
    mesh.Labels = ['POINTS', 'NIFTI']
    q2 = MultiMaterialMeshQuality(Input=mesh)
    q2.UpdatePipeline()
    check(servermanager.Fetch(q2), 41)
    print('Brodmann: 41 closed manifold areas')
print('plugin OK')
