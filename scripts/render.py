"""Render a multi-material .vtm coloured by material (run with pvbatch).

usage: pvbatch --force-offscreen-rendering scripts/render.py IN.vtm OUT.png
"""
import sys
from paraview.simple import (XMLMultiBlockDataReader, Show, GetActiveViewOrCreate, ColorBy,
                             GetColorTransferFunction, SaveScreenshot, Render)
from paraview.simple import MergeBlocks, GenerateIds  # noqa: F401

src, png = sys.argv[1], sys.argv[2]
reader = XMLMultiBlockDataReader(FileName=[src])
reader.UpdatePipeline()
view = GetActiveViewOrCreate('RenderView')
view.ViewSize = [1200, 900]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
disp = Show(reader, view)
# Colour by the material label (cell data BoundaryLabels component 0 = this material).
ColorBy(disp, ('CELLS', 'BoundaryLabels', 'Component 0'))
lut = GetColorTransferFunction('BoundaryLabels')
lut.ApplyPreset('Rainbow Uniform', True)
lut.VectorMode = 'Component'
lut.VectorComponent = 0
lut.RescaleTransferFunction(1.0, 41.0)
view.ResetCamera()
cam = view.GetActiveCamera()
cam.Azimuth(-60)
cam.Elevation(20)
view.ResetCamera()
Render(view)
SaveScreenshot(png, view, ImageResolution=[1200, 900])
