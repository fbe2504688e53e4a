// Mesh a synthetic two-material label volume with the whole chain and print each material's
// closedness and volume error. Usage: mm_example [OUT.vtm]
#include "vtkConstrainedGeometricFlow.h"
#include "vtkImageData.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVariant.h"
#include "vtkXMLMultiBlockDataWriter.h"

#include <cmath>
#include <iostream>

int main(int argc, char* argv[])
{
  // Two touching balls (labels 1 and 2) in a 32^3 volume.
  vtkNew<vtkImageData> image;
  image->SetDimensions(32, 32, 32);
  vtkNew<vtkUnsignedCharArray> labels;
  labels->SetName("labels");
  labels->SetNumberOfTuples(32 * 32 * 32);
  for (int k = 0, v = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i, ++v)
      {
        const double a = std::hypot(std::hypot(i - 11.0, j - 15.5), k - 15.5);
        const double b = std::hypot(std::hypot(i - 21.0, j - 15.5), k - 15.5);
        labels->SetValue(v, a < 8 ? 1 : (b < 8 ? 2 : 0));
      }
  image->GetPointData()->SetScalars(labels);

  vtkNew<vtkNonManifoldCure> cure; // alternates with the tiny-region cure
  cure->SetInputData(image);
  cure->SetMinimumRegionSize(16);
  vtkNew<vtkMultiMaterialPartition> partition;
  partition->SetInputConnection(cure->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(partition->GetOutputPort(0));
  vtkNew<vtkMultiMaterialMeshQuality> quality;
  quality->SetInputConnection(flow->GetOutputPort());
  quality->Update();

  vtkTable* t = quality->GetOutput();
  int bad = 0;
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
  {
    const bool closed = t->GetValueByName(r, "Closed").ToInt() == 1;
    const double err = t->GetValueByName(r, "RelativeVolumeError").ToDouble();
    std::cout << "material " << t->GetValueByName(r, "Name").ToString() << ": "
              << t->GetValueByName(r, "Triangles").ToInt() << " triangles, closed " << closed
              << ", volume error " << 100 * err << " %\n";
    bad += !closed || std::fabs(err) > 0.005;
  }
  if (argc > 1)
  {
    vtkNew<vtkXMLMultiBlockDataWriter> w;
    w->SetInputConnection(flow->GetOutputPort());
    w->SetFileName(argv[1]);
    w->Write();
  }
  return (t->GetNumberOfRows() == 2 && bad == 0) ? 0 : 1;
}
