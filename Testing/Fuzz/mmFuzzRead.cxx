// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: file reading + the pipeline entry points (scripts/fuzz-libfuzzer.sh).
// Input: one mode byte, then the bytes of a file.
//   mode bit 0      0: .vti (vtkXMLImageDataReader, ReadFromInputString), 1: NIfTI (written to a
//                   temporary file and read by mmReadLabelVolume's vtkNIFTIImageReader)
//   mode bit 1      NIfTI file name .nii.gz (else .nii)
//   mode bits 2..5  MinimumRegionSize - 1 of the cures (1..16)
//   mode bit 6      labels from the cell scalars (else the point scalars)
//   mode bit 7      then write the meshes (a .vtm, or a directory of one format: bits 2..4) and
//                   the cured labels, staged in one mmOutputFiles set, to a fresh folder (must
//                   succeed), under an unwritable path (must fail) and into MM_FUZZ_FULL_DIR
//                   when set (scripts/fuzz-libfuzzer.sh mounts a small tmpfs there as root:
//                   all files or, with "no space left on device", none); else abort()
// The file is read by mmReadLabelVolume, mmmesh's reading (NIfTI header check, extent guard),
// with limits of 8192 voxels and 48 per axis; an image read goes through vtkTinyRegionCure and
// through vtkMultiMaterialMesh, mmmesh's pipeline (vtkNonManifoldCure -> vtkMultiMaterialPartition
// with interface patches -> vtkConstrainedGeometricFlow -> vtkMultiMaterialMeshQuality).
// Errors are expected (bad input); crashes, sanitizer reports, leaks of the project's own
// objects and hangs are findings.
#include "mmIO.h"
#include "mmOutputFiles.h"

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

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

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

/// Files and folders under `dir`, recursively.
std::vector<std::string> Under(const std::string& dir)
{
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    out.push_back(it->path().string());
  std::sort(out.begin(), out.end());
  return out;
}

[[noreturn]] void Finding(const std::string& what)
{
  std::fprintf(stderr, "mmFuzzRead: %s\n", what.c_str());
  std::abort();
}

/// Writing is all or nothing, with a one-line reason (mode bit 7).
void Write(vtkMultiMaterialMesh* mesh, int formatIndex)
{
  const char* formats[] = { "", "vtp", "stl", "ply", "obj" };
  const std::string format = formats[formatIndex % 5];
  char tmpl[] = "/tmp/mmFuzzWrite-XXXXXX";
  if (!mkdtemp(tmpl))
    return;
  const std::string fresh = tmpl;
  const char* full = std::getenv("MM_FUZZ_FULL_DIR");
  const std::string dirs[] = { fresh, "/proc/mmFuzz-nowhere", full ? full : "" };
  for (int t = 0; t < 3; ++t)
  {
    const std::string& dir = dirs[t];
    if (dir.empty())
      continue;
    const std::vector<std::string> before = t == 1 ? std::vector<std::string>() : Under(dir);
    const std::string out = dir + "/m" + (format.empty() ? ".vtm" : "");
    std::string error;
    bool ok;
    {
      mmOutputFiles files;
      ok = mmWriteLabelVolume(mesh->GetCuredLabels(), dir + "/l.nii.gz", files, error) &&
        mmWriteMeshes(mesh->GetOutput(), out, format, files, error) && files.Commit(error);
    }
    if (t == 0 && !ok)
      Finding("writing to a fresh folder failed: " + error);
    if (t == 1 && ok)
      Finding("writing under an unwritable path succeeded");
    if (!ok && (error.empty() || error.find('\n') != std::string::npos))
      Finding("the reason is not one line: '" + error + "'");
    if (t == 2 && !ok && error.find("no space left on device while writing") == std::string::npos)
      Finding("not a full-disk message: " + error);
    const std::vector<std::string> after = t == 1 ? std::vector<std::string>() : Under(dir);
    if (!ok && after != before)
      Finding("a failed write left files in " + dir);
    for (const std::string& f : after)
      if (f.find(".part-") != std::string::npos)
        Finding("a temporary file was left: " + f);
    std::error_code ec;
    if (t == 2)
      for (const std::string& f : after)
        if (std::find(before.begin(), before.end(), f) == before.end())
          std::filesystem::remove_all(f, ec);
  }
  std::error_code ec;
  std::filesystem::remove_all(fresh, ec);
}

vtkSmartPointer<vtkMultiMaterialMesh> Pipeline(vtkImageData* image, int minRegion, bool cells)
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
  return mesh;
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
  {
    vtkSmartPointer<vtkMultiMaterialMesh> mesh = Pipeline(image, minRegion, cells);
    if ((mode & 128) && mesh->GetOutput())
      Write(mesh, (mode >> 2) & 7);
  }
  return 0;
}
