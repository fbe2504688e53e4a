// The pipelines a user would pick instead of ours, built from this VTK, for the benchmark.
//   mmpeers slicer|dmc INPUT [THREADS]
// slicer: per label vtkDiscreteFlyingEdges3D + vtkWindowedSincPolyDataFilter with 3D Slicer's
//         defaults (20 iterations, pass band 0.01, non-manifold smoothing on, normalized
//         coordinates); dmc: one vtkDiscreteMarchingCubes pass for all labels + one joint
//         windowed-sinc smoothing with the same settings. Prints seconds and triangles.
#include "vtkDiscreteFlyingEdges3D.h"
#include "vtkDiscreteMarchingCubes.h"
#include "vtkImageData.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkWindowedSincPolyDataFilter.h"
#include "vtkXMLImageDataReader.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace
{
void Smooth(vtkWindowedSincPolyDataFilter* s)
{
  s->SetNumberOfIterations(20);
  s->SetPassBand(0.01);
  s->BoundarySmoothingOff();
  s->FeatureEdgeSmoothingOff();
  s->NonManifoldSmoothingOn();
  s->NormalizeCoordinatesOn();
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: mmpeers slicer|dmc INPUT [THREADS]\n");
    return 2;
  }
  const std::string mode = argv[1], input = argv[2];
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(argc > 3 ? std::atoi(argv[3]) : 0);
  const auto t0 = std::chrono::steady_clock::now();
  vtkSmartPointer<vtkImageData> image;
  if (input.size() > 4 && input.substr(input.size() - 4) == ".vti")
  {
    vtkNew<vtkXMLImageDataReader> r;
    r->SetFileName(input.c_str());
    r->Update();
    image = r->GetOutput();
  }
  else
  {
    vtkNew<vtkNIFTIImageReader> r;
    r->SetFileName(input.c_str());
    r->Update();
    image = r->GetOutput();
  }
  vtkDataArray* labels = image->GetPointData()->GetScalars();
  if (!labels)
  {
    std::fprintf(stderr, "mmpeers: no scalars\n");
    return 2;
  }
  std::set<double> values;
  for (vtkIdType i = 0; i < labels->GetNumberOfTuples(); ++i)
    values.insert(labels->GetComponent(i, 0));
  values.erase(0.0);
  long long triangles = 0;
  if (mode == "slicer")
  {
    for (const double v : values)
    {
      vtkNew<vtkDiscreteFlyingEdges3D> fe;
      fe->SetInputData(image);
      fe->ComputeGradientsOff();
      fe->ComputeNormalsOff();
      fe->ComputeScalarsOff();
      fe->SetValue(0, v);
      vtkNew<vtkWindowedSincPolyDataFilter> s;
      s->SetInputConnection(fe->GetOutputPort());
      Smooth(s);
      s->Update();
      triangles += s->GetOutput()->GetNumberOfPolys();
    }
  }
  else
  {
    vtkNew<vtkDiscreteMarchingCubes> dmc;
    dmc->SetInputData(image);
    int i = 0;
    for (const double v : values)
      dmc->SetValue(i++, v);
    dmc->ComputeGradientsOff();
    dmc->ComputeNormalsOff();
    vtkNew<vtkWindowedSincPolyDataFilter> s;
    s->SetInputConnection(dmc->GetOutputPort());
    Smooth(s);
    s->Update();
    triangles = s->GetOutput()->GetNumberOfPolys();
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
    "%s %.3f s %lld triangles %zu labels\n", mode.c_str(), secs, triangles, values.size());
  return 0;
}
