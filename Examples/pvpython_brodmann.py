"""pvpython: load the plugin, mesh the Brodmann atlas with the stage filters, save the meshes,
the quality report and a rendering coloured by area.

  pvpython Examples/pvpython_brodmann.py [PLUGIN.so] [OUTDIR]
(rendering needs X: xvfb-run -a pvbatch --force-offscreen-rendering Examples/pvpython_brodmann.py)
"""
import os
import sys
from paraview.simple import (LoadPlugin, TrivialProducer, SaveData, Show, ColorBy, Render,
                             GetActiveViewOrCreate, GetColorTransferFunction, SaveScreenshot)
from vtkmodules.vtkIOImage import vtkNIFTIImageReader

here = os.path.dirname(os.path.abspath(__file__))
plugin = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    here, '..', 'build', 'lib', 'paraview-5.11', 'plugins', 'MultiMaterialMeshing', 'MultiMaterialMeshing.so')
out = sys.argv[2] if len(sys.argv) > 2 else 'out'
os.makedirs(out, exist_ok=True)
LoadPlugin(plugin, remote=False, ns=globals())

reader = vtkNIFTIImageReader()  # ParaView's own NIfTI reader does not read .nii.gz
reader.SetFileName('/usr/share/mricron/templates/brodmann.nii.gz')
reader.Update()
atlas = TrivialProducer(registrationName='brodmann')
atlas.GetClientSideObject().SetOutput(reader.GetOutput())

cure = NonManifoldCure(Input=atlas, MinimumRegionSize=64)   # alternates with the tiny-region cure
cure.Labels = ['POINTS', 'NIFTI']
partition = MultiMaterialPartition(Input=cure)
partition.Labels = ['POINTS', 'NIFTI']
flow = ConstrainedGeometricFlow(Input=partition, NumberOfIterations=8)
quality = MultiMaterialMeshQuality(Input=flow)

SaveData(os.path.join(out, 'brodmann-pv.vtm'), proxy=flow)
SaveData(os.path.join(out, 'brodmann-quality.csv'), proxy=quality)
view = GetActiveViewOrCreate('RenderView')
display = Show(flow, view)
ColorBy(display, ('CELLS', 'BoundaryLabels', 'Component 0'))
lut = GetColorTransferFunction('BoundaryLabels')
lut.VectorMode = 'Component'
lut.VectorComponent = 0
display.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
Render(view)
try:
    SaveScreenshot(os.path.join(out, 'brodmann-pv.png'), view, ImageResolution=[1000, 800])
except RuntimeError as e:  # no display: pvpython without X
    print('no rendering:', e)
print('wrote', out)
