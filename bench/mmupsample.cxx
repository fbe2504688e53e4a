// Nearest-neighbour upsampling of a label volume by an integer factor (benchmark inputs).
//   mmupsample INPUT.nii.gz FACTOR OUTPUT.vti
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkXMLImageDataWriter.h"

#include <cstdio>
#include <cstdlib>

int main(int argc, char* argv[])
{
  if (argc != 4)
  {
    std::fprintf(stderr, "usage: mmupsample INPUT.nii.gz FACTOR OUTPUT.vti\n");
    return 2;
  }
  const int f = std::atoi(argv[2]);
  if (f < 1 || f > 8)
  {
    std::fprintf(stderr, "mmupsample: FACTOR must be 1..8\n");
    return 2;
  }
  vtkNew<vtkNIFTIImageReader> r;
  r->SetFileName(argv[1]);
  r->Update();
  vtkImageData* in = r->GetOutput();
  vtkDataArray* a = in->GetPointData()->GetScalars();
  int d[3];
  in->GetDimensions(d);
  vtkNew<vtkImageData> out;
  out->SetDimensions(d[0] * f, d[1] * f, d[2] * f);
  const double* s = in->GetSpacing();
  out->SetSpacing(s[0] / f, s[1] / f, s[2] / f);
  auto b = vtkSmartPointer<vtkDataArray>::Take(a->NewInstance());
  b->SetName("labels");
  b->SetNumberOfTuples(static_cast<vtkIdType>(d[0]) * d[1] * d[2] * f * f * f);
  vtkIdType o = 0;
  for (int k = 0; k < d[2] * f; ++k)
    for (int j = 0; j < d[1] * f; ++j)
      for (int i = 0; i < d[0] * f; ++i, ++o)
        b->SetTuple1(
          o, a->GetTuple1((static_cast<vtkIdType>(k / f) * d[1] + j / f) * d[0] + i / f));
  out->GetPointData()->SetScalars(b);
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(out);
  w->SetFileName(argv[3]);
  w->SetCompressorTypeToNone();
  w->SetDataModeToBinary(); // inline: large appended sections trip Debian 12's updated expat
  return w->Write() ? 0 : 1;
}
