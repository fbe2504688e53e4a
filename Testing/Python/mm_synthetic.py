"""Small synthetic label volumes for the Python tests (plain VTK, no numpy needed)."""
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkCommonCore import vtkUnsignedShortArray


def three_materials(n=24, spacing=(1.0, 1.0, 1.0)):
    """A ball split into three wedges (labels 1, 2, 3) plus a small cube (label 4)."""
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetSpacing(*spacing)
    arr = vtkUnsignedShortArray()
    arr.SetName('labels')
    arr.SetNumberOfTuples(n * n * n)
    c = (n - 1) / 2.0
    idx = 0
    for k in range(n):
        for j in range(n):
            for i in range(n):
                x, y, z = i - c, j - c, k - c
                lab = 0
                if x * x + y * y + z * z < (0.4 * n) ** 2:
                    lab = 1 if x >= 0 and y >= 0 else (2 if x < 0 else 3)
                if 1 <= i <= 4 and 1 <= j <= 4 and 1 <= k <= 4:
                    lab = 4
                arr.SetValue(idx, lab)
                idx += 1
    img.GetPointData().SetScalars(arr)
    return img
