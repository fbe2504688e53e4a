"""Run inside the ParaView GUI (--script): File > Open of the AAL atlas (the plugin's reader, with
the atlas's own label table), the one-click mesh, coloured by material with the table's colours
and names (multimaterial.color_by_material), then write what it checked to the ready file and
signal readiness for the screenshot. Without the atlas: a synthetic volume."""
import os
import sys
from paraview.simple import *  # noqa: F401,F403
sys.path.insert(0, os.environ.get('MM_TEST_DIR', '.'))  # __file__ is not set in GUI scripts
sys.path.insert(0, os.environ.get('MM_PYTHONPATH', '.'))
import multimaterial  # noqa: E402
aal = '/usr/share/mricron/templates/aal.nii.gz'
if os.path.exists(aal):
    src = OpenDataFile(aal, registrationName='aal.nii.gz')
    reader = src.GetXMLName()
else:
    from mm_synthetic import three_materials
    src = TrivialProducer(registrationName='Label volume')
    src.GetClientSideObject().SetOutput(three_materials())
    reader = 'TrivialProducer'
mesh = MultiMaterialMesh(registrationName='Multi-Material Mesh', Input=src)
view = GetActiveViewOrCreate('RenderView')
lut = multimaterial.color_by_material(mesh, view)
blocks = servermanager.Fetch(mesh).GetNumberOfBlocks()
names = list(lut.Annotations)[1::2]
view.ResetCamera()
cam = view.GetActiveCamera()
cam.SetViewUp(0, 0, 1)
fp = cam.GetFocalPoint()
cam.SetPosition(fp[0] - 400, fp[1], fp[2])
view.ResetCamera()
Render()
with open('/tmp/mm_gui_ready', 'w') as f:
    f.write('reader %s\nblocks %d\nannotations %d\nnames %s\n'
            % (reader, blocks, len(names), ' '.join(names[:4])))
