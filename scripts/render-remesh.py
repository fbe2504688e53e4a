"""Before / after picture of the remesh: the flow's output and its remesh side by side, the same
close-up camera, each material in its label-table colour, triangle edges drawn.

usage: xvfb-run -a -s '-screen 0 1280x1024x24' /usr/bin/python3 scripts/render-remesh.py \
           FLOW.vtm REMESH.vtm OUT.png
(FLOW.vtm: mmmesh without --edge-length; REMESH.vtm: with it, same input.)
"""
import sys

from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataReader
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkTextActor, vtkWindowToImageFilter)
from vtkmodules.vtkIOImage import vtkPNGWriter
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the OpenGL back end)
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (text)


def read(path):
    r = vtkXMLMultiBlockDataReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def add_materials(renderer, mb):
    for b in range(mb.GetNumberOfBlocks()):
        pd = mb.GetBlock(b)
        if pd is None or pd.GetNumberOfCells() == 0:
            continue
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(pd)
        mapper.ScalarVisibilityOff()
        actor = vtkActor()
        actor.SetMapper(mapper)
        color = pd.GetFieldData().GetArray("Color")
        if color is not None:
            actor.GetProperty().SetColor(*[color.GetComponent(0, k) / 255.0 for k in range(3)])
        actor.GetProperty().EdgeVisibilityOn()
        actor.GetProperty().SetEdgeColor(0.15, 0.15, 0.15)
        actor.GetProperty().SetLineWidth(1.0)
        renderer.AddActor(actor)


def main(flow_path, remesh_path, png):
    flow, remesh = read(flow_path), read(remesh_path)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(1200, 600)
    renderers = []
    for i, (mb, title) in enumerate(((flow, "flow output (before)"),
                                     (remesh, "remesh, L = 2 voxels (after)"))):
        r = vtkRenderer()
        r.SetViewport(0.5 * i, 0, 0.5 * (i + 1), 1)
        r.SetBackground(1, 1, 1)
        add_materials(r, mb)
        text = vtkTextActor()
        text.SetInput(title)
        text.GetTextProperty().SetColor(0.1, 0.1, 0.1)
        text.GetTextProperty().SetFontSize(20)
        text.GetTextProperty().SetBackgroundColor(1, 1, 1)
        text.GetTextProperty().SetBackgroundOpacity(0.85)
        text.SetPosition(15, 15)
        r.AddViewProp(text)
        window.AddRenderer(r)
        renderers.append(r)
    # Lateral view of a head-first volume, a close-up so the triangles show.
    first = renderers[0]
    first.ResetCamera()
    cam = first.GetActiveCamera()
    fp = cam.GetFocalPoint()
    cam.SetPosition(fp[0] - 500.0, fp[1], fp[2])
    cam.SetViewUp(0, 0, 1)
    cam.Azimuth(-30)
    cam.Elevation(15)
    first.ResetCamera()
    cam.Zoom(4.0)
    for r in renderers[1:]:
        r.SetActiveCamera(cam)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    w = vtkPNGWriter()
    w.SetFileName(png)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()
    try:  # 128 colours: a quarter of the file, the same picture
        from PIL import Image
        Image.open(png).convert("RGB").quantize(
            colors=128, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
                png, optimize=True)
    except ImportError:
        pass


if __name__ == "__main__":
    main(*sys.argv[1:4])
