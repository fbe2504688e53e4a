"""Plain VTK Python (/usr/bin/python3 or pvpython) with the wrapped module `multimaterial`:
mesh the Brodmann atlas and print the quality report.

  PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 Examples/python_brodmann.py
"""
from vtkmodules.vtkIOImage import vtkNIFTIImageReader
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter
from multimaterial import (vtkNonManifoldCure, vtkMultiMaterialPartition,
                           vtkConstrainedGeometricFlow, vtkMultiMaterialMeshQuality)

reader = vtkNIFTIImageReader()
reader.SetFileName('/usr/share/mricron/templates/brodmann.nii.gz')
cure = vtkNonManifoldCure()
cure.SetInputConnection(reader.GetOutputPort())
cure.SetMinimumRegionSize(64)
partition = vtkMultiMaterialPartition()
partition.SetInputConnection(cure.GetOutputPort())
flow = vtkConstrainedGeometricFlow()
flow.SetInputConnection(partition.GetOutputPort(0))
quality = vtkMultiMaterialMeshQuality()
quality.SetInputConnection(flow.GetOutputPort())
quality.Update()

table = quality.GetOutput()
columns = ['Name', 'Triangles', 'Closed', 'Genus', 'Volume', 'VoxelVolume', 'MinimumAngle']
print(' '.join('%12s' % c for c in columns))
for r in range(table.GetNumberOfRows()):
    print(' '.join('%12s' % table.GetValueByName(r, c).ToString()[:12] for c in columns))
writer = vtkXMLMultiBlockDataWriter()
writer.SetInputConnection(flow.GetOutputPort())
writer.SetFileName('brodmann-py.vtm')
writer.Write()
