"""Render a multi-material .vtm coloured by material, the label table's colours and names in the
legend (run with pvbatch).

usage: pvbatch --force-offscreen-rendering scripts/render.py IN.vtm OUT.png
"""
import os
import sys
from paraview.simple import (XMLMultiBlockDataReader, GetActiveViewOrCreate, GetScalarBar,
                             SaveScreenshot, Render)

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
# One colour per material: the label table's (block field data Color, names in the legend),
# a categorical colour where there is none (multimaterial.color_by_material).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'build', 'lib',
                                'python3', 'dist-packages'))
import multimaterial  # noqa: E402
lut = multimaterial.color_by_material(reader, view)
bar = GetScalarBar(lut, view)
bar.Title = 'area'
bar.ComponentTitle = ''
bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
bar.TitleFontSize = bar.LabelFontSize = 11
bar.WindowLocation = 'Any Location'
bar.Position = [0.88, 0.05]
bar.ScalarBarLength = 0.9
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
