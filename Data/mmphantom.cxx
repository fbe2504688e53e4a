// SPDX-License-Identifier: BSD-3-Clause
// mmphantom NAME OUTPUT.vti [size]: write a synthetic label volume (see mmPhantoms.h) as a .vti
// with unsigned short point scalars named "labels", unit spacing, origin 0.
#include "mmPhantoms.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkUnsignedShortArray.h"
#include "vtkXMLImageDataWriter.h"

#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

namespace
{
int Usage(const char* argv0)
{
  std::cerr << "usage: " << argv0 << " NAME OUTPUT.vti [size]\nphantoms:";
  for (const std::string& n : mmdata::PhantomNames())
    std::cerr << " " << n << " (size " << mmdata::DefaultPhantomSize(n) << ")";
  std::cerr << "\n";
  return 2;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 3 || argc > 4)
    return Usage(argv[0]);
  const std::string name = argv[1];
  int size = 0;
  if (argc == 4)
  {
    char* end = nullptr;
    const long s = std::strtol(argv[3], &end, 10);
    if (!end || *end != '\0' || s < 1 || s > 4096)
    {
      std::cerr << "mmphantom: size must be an integer in [1, 4096], got '" << argv[3] << "'\n";
      return 2;
    }
    size = static_cast<int>(s);
  }
  mmdata::LabelVolume volume;
  if (!mmdata::MakePhantom(name, size, volume))
  {
    std::cerr << "mmphantom: unknown phantom '" << name << "'\n";
    return Usage(argv[0]);
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(volume.Dims);
  vtkNew<vtkUnsignedShortArray> labels;
  labels->SetName("labels");
  labels->SetNumberOfTuples(static_cast<vtkIdType>(volume.Size()));
  for (std::size_t v = 0; v < volume.Size(); ++v)
  {
    const std::int32_t l = volume.Labels[v];
    if (l < 0 || l > std::numeric_limits<unsigned short>::max())
    {
      std::cerr << "mmphantom: label " << l << " does not fit in unsigned short\n";
      return 1;
    }
    labels->SetValue(static_cast<vtkIdType>(v), static_cast<unsigned short>(l));
  }
  image->GetPointData()->SetScalars(labels);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetDataModeToBinary(); // inline: large appended sections trip Debian 12's updated expat
  writer->SetFileName(argv[2]);
  writer->SetInputData(image);
  if (writer->Write() != 1)
  {
    std::cerr << "mmphantom: could not write '" << argv[2] << "'\n";
    return 1;
  }
  std::cout << name << ": " << volume.Dims[0] << "x" << volume.Dims[1] << "x" << volume.Dims[2]
            << ", " << volume.DistinctLabels().size() << " labels -> " << argv[2] << "\n";
  return 0;
}
