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
lut.VectorMode = 'Component'
lut.VectorComponent = 0
# Categorical colours, golden-ratio hue steps: neighbouring labels get distinct colours.
import colorsys
info = reader.GetCellDataInformation().GetArray('BoundaryLabels')
lo, hi = info.GetRange(0)
annotations, colors = [], []
for i, label in enumerate(range(int(lo), int(hi) + 1)):
    r, g, b = colorsys.hsv_to_rgb((i * 0.61803398875) % 1.0, 0.55 + 0.35 * (i % 2), 0.95)
    annotations += [str(label), str(label)]
    colors += [r, g, b]
lut.InterpretValuesAsCategories = 1
lut.Annotations = annotations
lut.IndexedColors = colors
# Lateral view of a head-first volume: look along +x, z up, a little from the front.
view.ResetCamera()
cam = view.GetActiveCamera()
fp = cam.GetFocalPoint()
cam.SetPosition(fp[0] - 500.0, fp[1], fp[2])
cam.SetViewUp(0, 0, 1)
cam.Azimuth(-30)
cam.Elevation(15)
view.ResetCamera()
cam.Zoom(1.5)
Render(view)
SaveScreenshot(png, view, ImageResolution=[1200, 900])
