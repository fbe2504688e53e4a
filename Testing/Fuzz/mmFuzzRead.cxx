// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: file reading + the pipeline entry points (scripts/fuzz-libfuzzer.sh).
// Input: one mode byte, then the bytes of a file.
//   mode bit 0      0: .vti (vtkXMLImageDataReader, ReadFromInputString), 1: NIfTI (written to a
//                   temporary file and read by mmReadLabelVolume's vtkNIFTIImageReader)
//   mode bit 1      NIfTI file name .nii.gz (else .nii)
//   mode bits 2..5  MinimumRegionSize - 1 of the cures (1..16)
//   mode bit 6      labels from the cell scalars (else the point scalars)
// The file is read by mmReadLabelVolume, mmmesh's reading (NIfTI header check, extent guard),
// with limits of 8192 voxels and 48 per axis; an image read goes through vtkTinyRegionCure and
// through vtkMultiMaterialMesh, mmmesh's pipeline (vtkNonManifoldCure -> vtkMultiMaterialPartition
// with interface patches -> vtkConstrainedGeometricFlow -> vtkMultiMaterialMeshQuality).
// Errors are expected (bad input); crashes, sanitizer reports, leaks of the project's own
// objects and hangs are findings.
#include "mmIO.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkTinyRegionCure.h"
#include "vtkXMLImageDataReader.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace
{
const long long MaxVoxels = 8192;
const int MaxAxis = 48;

struct Quiet
{
  Quiet()
  {
    vtkObject::GlobalWarningDisplayOff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
} quiet;

/// The limits of the fuzz target: small images only (known from the header).
mmReadLimits Limits()
{
  mmReadLimits limits;
  limits.MaximumPoints = MaxVoxels;
  limits.MaximumAxis = MaxAxis;
  return limits;
}

void Pipeline(vtkImageData* image, int minRegion, bool cells)
{
  const int association =
    cells ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* scalars =
    cells ? image->GetCellData()->GetScalars() : image->GetPointData()->GetScalars();
  const char* name = scalars && scalars->GetName() ? scalars->GetName() : nullptr;
  auto select = [&](vtkAlgorithm* a)
  {
    if (name)
      a->SetInputArrayToProcess(0, 0, 0, association, name);
  };
  {
    vtkNew<vtkTinyRegionCure> tiny;
    tiny->SetInputData(image);
    tiny->SetMinimumRegionSize(minRegion);
    select(tiny);
    tiny->Update();
  }
  // The pipeline mmmesh runs (cures, partition, flow, quality), with the interface patches.
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  mesh->SetMinimumRegionSize(minRegion);
  mesh->SetNumberOfIterations(2);
  mesh->GetPartitionFilter()->GenerateInterfacePatchesOn();
  select(mesh);
  mesh->Update();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 2)
    return 0;
  const std::uint8_t mode = data[0];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  const int minRegion = 1 + ((mode >> 2) & 15);
  const bool cells = (mode & 64) != 0;
  // Reading may fail for want of memory on a corrupt file (ASAN_OPTIONS max_allocation_size_mb,
  // set by scripts/fuzz-libfuzzer.sh, stands for mmmesh's address-space cap while reading): that
  // input is refused, as mmmesh refuses it. An exception out of the pipeline is a finding.
  std::string error;
  vtkSmartPointer<vtkImageData> image;
  if ((mode & 1) == 0)
  {
    vtkNew<vtkXMLImageDataReader> reader;
    reader->ReadFromInputStringOn();
    reader->SetInputString(bytes);
    image = mmReadLabelVolume(reader, "input.vti", error, Limits());
  }
  else
  {
    const std::string file =
      "/tmp/mmFuzzRead-" + std::to_string(getpid()) + ((mode & 2) ? ".nii.gz" : ".nii");
    if (FILE* f = std::fopen(file.c_str(), "wb"))
    {
      std::fwrite(bytes.data(), 1, bytes.size(), f);
      std::fclose(f);
    }
    // mmmesh's reading: the header check first (VTK's reader crashes on some corrupt headers).
    image = mmReadLabelVolume(file, error, Limits());
    std::remove(file.c_str());
  }
  if (image)
    Pipeline(image, minRegion, cells);
  return 0;
}
