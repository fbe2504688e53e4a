"""Run inside the ParaView GUI (--script): one-click mesh of the Brodmann atlas (or a synthetic
volume), coloured by material, then signal readiness for the screenshot."""
import os
import sys
from paraview.simple import *  # noqa: F401,F403
sys.path.insert(0, os.environ.get('MM_TEST_DIR', '.'))  # __file__ is not set in GUI scripts
brodmann = '/usr/share/mricron/templates/brodmann.nii.gz'
if os.path.exists(brodmann):
    from vtkmodules.vtkIOImage import vtkNIFTIImageReader
    r = vtkNIFTIImageReader()
    r.SetFileName(brodmann)
    r.Update()
    img = r.GetOutput()
    arr = 'NIFTI'
else:
    from mm_synthetic import three_materials
    img = three_materials()
    arr = 'labels'
src = TrivialProducer(registrationName='Label volume')
src.GetClientSideObject().SetOutput(img)
mesh = MultiMaterialMesh(registrationName='Multi-Material Mesh', Input=src)
mesh.Labels = ['POINTS', arr]
view = GetActiveViewOrCreate('RenderView')
d = Show(mesh, view)
ColorBy(d, ('CELLS', 'BoundaryLabels', 'Component 0'))
lut = GetColorTransferFunction('BoundaryLabels')
lut.VectorMode = 'Component'
lut.VectorComponent = 0
lut.ApplyPreset('Rainbow Uniform', True)
d.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
cam = view.GetActiveCamera()
cam.SetViewUp(0, 0, 1)
fp = cam.GetFocalPoint()
cam.SetPosition(fp[0] - 400, fp[1], fp[2])
view.ResetCamera()
Render()
open('/tmp/mm_gui_ready', 'w').write('ready')
