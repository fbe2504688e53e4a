// SPDX-License-Identifier: BSD-3-Clause
// Files in and out (mmIO.h) and the run report (mmRunReport.h): reading round trips and its
// one-line refusals (missing file, unknown extension, corrupt NIfTI header, extent limits), the
// parallel .vtm writer against VTK's own vtkXMLMultiBlockDataWriter (every file byte for byte),
// every per-material format, the cured-label writer, and the --stats JSON parsed back.
#include "Kernels/mmParallel.h"
#include "mmIO.h"
#include "mmOutputFiles.h"
#include "mmPhantoms.h"
#include "mmRunReport.h"
#include "mmTestHelpers.h"

#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLMultiBlockDataReader.h"
#include "vtkXMLMultiBlockDataWriter.h"
#include "vtk_jsoncpp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
/// A fresh temporary directory, removed with its files (one level of subdirectories).
struct TempDir
{
  std::string Path;
  TempDir()
  {
    char name[] = "/tmp/mmTestIO-XXXXXX";
    Path = mkdtemp(name) ? name : "/tmp";
  }
  ~TempDir() { std::system(("rm -rf '" + Path + "'").c_str()); }
  std::string operator/(const std::string& f) const { return Path + "/" + f; }
};

std::string Bytes(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every regular file under `dir` (one level of subdirectories), relative names, sorted.
std::vector<std::string> Files(const std::string& dir, const std::string& prefix = "")
{
  std::vector<std::string> out;
  if (DIR* d = opendir((dir + "/" + prefix).c_str()))
  {
    while (dirent* e = readdir(d))
    {
      const std::string n = e->d_name;
      if (n == "." || n == "..")
        continue;
      struct stat st;
      const std::string rel = prefix.empty() ? n : prefix + "/" + n;
      if (stat((dir + "/" + rel).c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      {
        const auto sub = Files(dir, rel);
        out.insert(out.end(), sub.begin(), sub.end());
      }
      else
        out.push_back(rel);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

vtkSmartPointer<vtkImageData> Phantom()
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(20, 18, 16, 6, 3, 0, 4.0);
  mmtest::ImageGeometry g;
  g.Spacing[0] = 0.9;
  g.Origin[2] = -3.0;
  return mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
}

vtkSmartPointer<vtkMultiBlockDataSet> Meshes(vtkImageData* image)
{
  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputData(image);
  part->Update();
  return part->GetOutput(0);
}

/// The labels of an image as a string of bytes, with its geometry.
std::string LabelBytes(vtkImageData* image)
{
  vtkDataArray* a = image->GetPointData()->GetScalars();
  std::ostringstream s;
  int e[6];
  image->GetExtent(e);
  double sp[3], o[3];
  image->GetSpacing(sp);
  image->GetOrigin(o);
  for (int i = 0; i < 6; ++i)
    s << e[i] << " ";
  for (int i = 0; i < 3; ++i)
    s << sp[i] << " " << o[i] << " ";
  for (vtkIdType t = 0; a && t < a->GetNumberOfTuples(); ++t)
    s << a->GetTuple1(t) << ",";
  return s.str();
}
} // namespace

TEST(Read, VtiAndNiftiRoundTrip)
{
  TempDir dir;
  auto image = Phantom();
  std::string error;
  ASSERT_TRUE(mmWriteLabelVolume(image, dir / "a.vti", error)) << error;
  ASSERT_TRUE(mmWriteLabelVolume(image, dir / "a.nii.gz", error)) << error;
  ASSERT_TRUE(mmWriteLabelVolume(image, dir / "a.nii", error)) << error;
  for (const char* f : { "a.vti", "a.nii.gz", "a.nii" })
  {
    SCOPED_TRACE(f);
    vtkSmartPointer<vtkImageData> back = mmReadLabelVolume(dir / f, error);
    ASSERT_NE(back, nullptr) << error;
    vtkDataArray* a = back->GetPointData()->GetScalars();
    ASSERT_NE(a, nullptr);
    ASSERT_EQ(a->GetNumberOfTuples(), image->GetNumberOfPoints());
    vtkDataArray* ref = image->GetPointData()->GetScalars();
    for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
      ASSERT_EQ(a->GetTuple1(t), ref->GetTuple1(t)) << "voxel " << t;
  }
  vtkSmartPointer<vtkImageData> vti = mmReadLabelVolume(dir / "a.vti", error);
  EXPECT_EQ(LabelBytes(vti), LabelBytes(image)) << "geometry and labels of the .vti";
}

TEST(Read, OneLineRefusals)
{
  TempDir dir;
  std::string error;
  EXPECT_EQ(mmReadLabelVolume(dir / "missing.vti", error), nullptr);
  EXPECT_EQ(error, "cannot read '" + (dir / "missing.vti") + "': no such file");
  std::ofstream(dir / "x.txt") << "labels";
  EXPECT_EQ(mmReadLabelVolume(dir / "x.txt", error), nullptr);
  EXPECT_EQ(
    error, "unsupported input '" + (dir / "x.txt") + "' (use .nii .nii.gz .mha .mhd .vti .nrrd)");
  std::ofstream(dir / "bad.nii") << std::string(400, 'x');
  EXPECT_EQ(mmReadLabelVolume(dir / "bad.nii", error), nullptr);
  EXPECT_EQ(error.rfind("cannot read '" + (dir / "bad.nii") + "': not a NIfTI file", 0), 0u)
    << error;
  std::ofstream(dir / "bad.vti") << "<VTKFile type=\"ImageData\"";
  EXPECT_EQ(mmReadLabelVolume(dir / "bad.vti", error), nullptr);
  EXPECT_EQ(error.rfind("cannot read '" + (dir / "bad.vti") + "': ", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  // An image without scalars.
  vtkNew<vtkImageData> empty;
  empty->SetDimensions(2, 2, 2);
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(empty);
  w->SetFileName((dir / "empty.vti").c_str());
  w->Write();
  EXPECT_EQ(mmReadLabelVolume(dir / "empty.vti", error), nullptr);
  EXPECT_EQ(error, "cannot read '" + (dir / "empty.vti") + "': no label scalars in the file");
}

TEST(Read, ExtentLimitsBeforeReading)
{
  TempDir dir;
  auto image = Phantom(); // 20 x 18 x 16 = 5760 points
  std::string error;
  ASSERT_TRUE(mmWriteLabelVolume(image, dir / "a.nii.gz", error)) << error;
  mmReadLimits limits;
  limits.MaximumPoints = 5759;
  EXPECT_EQ(mmReadLabelVolume(dir / "a.nii.gz", error, limits), nullptr);
  EXPECT_EQ(error,
    "cannot read '" + (dir / "a.nii.gz") +
      "': its header claims 5760 voxels (more than 5759); the file is corrupt or too large");
  limits.MaximumPoints = 5760;
  EXPECT_NE(mmReadLabelVolume(dir / "a.nii.gz", error, limits), nullptr) << error;
  limits.MaximumAxis = 19;
  EXPECT_EQ(mmReadLabelVolume(dir / "a.nii.gz", error, limits), nullptr);
  EXPECT_EQ(error,
    "cannot read '" + (dir / "a.nii.gz") +
      "': its header claims 20 points along an axis (more than 19)");
  limits.MaximumAxis = 20;
  EXPECT_NE(mmReadLabelVolume(dir / "a.nii.gz", error, limits), nullptr) << error;
  // The default limit, 2^31-1 points, on a header that claims 2^32 (the data is never read).
  vtkNew<vtkImageData> huge;
  huge->SetExtent(0, 65535, 0, 65535, 0, 0);
  vtkNew<vtkXMLImageDataWriter> w; // writes nothing but the header: no point data
  w->SetInputData(huge);
  w->SetFileName((dir / "huge.vti").c_str());
  w->Write();
  EXPECT_EQ(mmReadLabelVolume(dir / "huge.vti", error), nullptr);
  EXPECT_EQ(error,
    "cannot read '" + (dir / "huge.vti") +
      "': its header claims 4294967296 voxels (more than 2^31-1); the file is corrupt or too "
      "large");
}

// The parallel .vtm writer writes the files VTK's multiblock writer writes with the same
// settings, byte for byte, for 1 and 3 threads.
TEST(Write, VtmEqualsVTKWriterBytes)
{
  auto meshes = Meshes(Phantom());
  ASSERT_GT(meshes->GetNumberOfBlocks(), 3u);
  TempDir vtk;
  vtkNew<vtkXMLMultiBlockDataWriter> w;
  mmSetXMLWriterDefaults(w);
  w->SetInputData(meshes);
  w->SetFileName((vtk / "m.vtm").c_str());
  ASSERT_TRUE(w->Write());
  const std::vector<std::string> files = Files(vtk.Path);
  ASSERT_EQ(files.size(), meshes->GetNumberOfBlocks() + 1);
  const int saved = mm::GetNumberOfThreads();
  for (int threads : { 1, 3 })
  {
    SCOPED_TRACE(threads);
    mm::SetNumberOfThreads(threads);
    TempDir ours;
    std::string error;
    ASSERT_TRUE(mmWriteVtm(meshes, ours / "m.vtm", error)) << error;
    ASSERT_EQ(Files(ours.Path), files);
    for (const auto& f : files)
      EXPECT_EQ(Bytes(ours / f), Bytes(vtk / f)) << f;
  }
  mm::SetNumberOfThreads(saved);
}

TEST(Write, EmptyVtmReadsBack)
{
  TempDir dir;
  vtkNew<vtkMultiBlockDataSet> none;
  std::string error;
  ASSERT_TRUE(mmWriteVtm(none, dir / "e.vtm", error)) << error;
  vtkNew<vtkXMLMultiBlockDataReader> r;
  r->SetFileName((dir / "e.vtm").c_str());
  r->Update();
  ASSERT_NE(r->GetOutput(), nullptr);
  EXPECT_EQ(vtkMultiBlockDataSet::SafeDownCast(r->GetOutput())->GetNumberOfBlocks(), 0u);
}

TEST(Write, EveryFormatOneFilePerMaterial)
{
  auto meshes = Meshes(Phantom());
  EXPECT_EQ(mmMeshFormatList(), "vtp, stl, ply or obj");
  for (const char* format : { "vtp", "stl", "ply", "obj" })
  {
    SCOPED_TRACE(format);
    EXPECT_TRUE(mmIsMeshFormat(format));
    TempDir dir;
    std::string error;
    ASSERT_TRUE(mmWriteMeshes(meshes, dir / "out", format, error)) << error;
    const auto files = Files(dir / "out");
    ASSERT_EQ(files.size(), meshes->GetNumberOfBlocks());
    for (const auto& f : files)
    {
      EXPECT_EQ(f.rfind("material_", 0), 0u) << f;
      EXPECT_TRUE(mmEndsWith(f, std::string(".") + format)) << f;
      EXPECT_GT(Bytes(dir / ("out/" + f)).size(), 100u) << f;
    }
  }
  EXPECT_FALSE(mmIsMeshFormat("vtm"));
  TempDir dir;
  std::string error;
  EXPECT_FALSE(mmWriteMeshes(meshes, dir / "out", "xyz", error));
  EXPECT_EQ(error, "--format must be vtp, stl, ply or obj");
  EXPECT_FALSE(mmWriteMeshes(meshes, dir / "m.vtm", "stl", error));
  std::ofstream(dir / "afile") << "x";
  EXPECT_FALSE(mmWriteMeshes(meshes, dir / "afile", "", error));
  EXPECT_EQ(error,
    "'" + (dir / "afile") + "' exists and is not a directory (use a .vtm name or a directory)");
  EXPECT_FALSE(mmWriteLabelVolume(Phantom(), dir / "afile/x.vti", error));
  EXPECT_EQ(error, "cannot write '" + (dir / "afile/x.vti") + "': Not a directory");
  EXPECT_FALSE(mmIsLabelVolumeOutput("x.mha"));
}

// The JSON report parses back and holds the stage filters' figures.
TEST(Report, JsonHoldsTheFigures)
{
  auto image = Phantom();
  vtkNew<vtkNonManifoldCure> cure;
  cure->SetInputData(image);
  cure->SetMinimumRegionSize(8);
  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputConnection(cure->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(part->GetOutputPort(0));
  flow->SetNumberOfIterations(3);
  vtkNew<vtkMultiMaterialMeshQuality> quality;
  quality->SetInputConnection(flow->GetOutputPort());
  quality->Update();
  mmRunReport r;
  r.Input = "in \"quoted\" \\ name.vti";
  r.Threads = 3;
  r.Times = { { "read", 0.25 }, { "cure", 0.5 } };
  r.Cure = cure;
  r.Flow = flow;
  r.Meshes = flow->GetOutput();
  r.Quality = quality->GetOutput();
  Json::Value root;
  Json::CharReaderBuilder builder;
  std::string errors;
  std::istringstream in(mmRunReportJson(r));
  ASSERT_TRUE(Json::parseFromStream(builder, in, &root, &errors)) << errors;
  EXPECT_EQ(root["input"].asString(), r.Input);
  EXPECT_EQ(root["threads"].asInt(), 3);
  EXPECT_DOUBLE_EQ(root["times"]["total"].asDouble(), 0.75);
  EXPECT_EQ(root["voxelsRelabelled"].asInt64(), cure->GetNumberOfVoxelsRelabelled());
  EXPECT_EQ(root["nonManifoldLoops"].size(),
    static_cast<Json::ArrayIndex>(cure->GetNonManifoldStatistics()->GetNumberOfRows()));
  EXPECT_EQ(root["tinyRegionLoops"].size(),
    static_cast<Json::ArrayIndex>(cure->GetTinyRegionStatistics()->GetNumberOfRows()));
  EXPECT_EQ(root["flow"]["iterations"].asInt(), flow->GetNumberOfIterationsDone());
  EXPECT_EQ(root["flow"]["rejectedMoves"].asInt64(), flow->GetNumberOfRejectedMoves());
  EXPECT_TRUE(root["flow"]["MinimumAngleBefore"].isDouble());
  vtkTable* t = quality->GetOutput();
  ASSERT_EQ(root["materials"].size(), static_cast<Json::ArrayIndex>(t->GetNumberOfRows()));
  for (vtkIdType row = 0; row < t->GetNumberOfRows(); ++row)
  {
    const Json::Value& m = root["materials"][static_cast<Json::ArrayIndex>(row)];
    EXPECT_EQ(m["Name"].asString(), t->GetValueByName(row, "Name").ToString());
    EXPECT_TRUE(m["Triangles"].isIntegral());
    EXPECT_EQ(m["Triangles"].asInt64(), t->GetValueByName(row, "Triangles").ToTypeInt64());
    EXPECT_NEAR(m["Volume"].asDouble(), t->GetValueByName(row, "Volume").ToDouble(),
      1e-10 * std::abs(t->GetValueByName(row, "Volume").ToDouble()));
  }
  // Without cures and flow, their keys are absent.
  r.Cure = nullptr;
  r.Flow = nullptr;
  std::istringstream in2(mmRunReportJson(r));
  ASSERT_TRUE(Json::parseFromStream(builder, in2, &root, &errors)) << errors;
  EXPECT_FALSE(root.isMember("flow"));
  EXPECT_FALSE(root.isMember("nonManifoldLoops"));
  const std::string summary = mmRunReportSummary(r);
  EXPECT_NE(summary.find("materials: " + std::to_string(t->GetNumberOfRows())), std::string::npos)
    << summary;
}

// mmOutputFiles: nothing is visible before Commit, Commit renames everything (the `last` ones
// after the others), an uncommitted set removes its temporary files and the folders it
// created, and files that existed are untouched until Commit replaces them.
TEST(OutputFiles, StagedUntilCommit)
{
  TempDir dir;
  {
    std::ofstream(dir / "old.txt") << "old";
    mmOutputFiles files;
    std::string error;
    ASSERT_TRUE(files.Write(dir / "old.txt", "new", error)) << error;
    ASSERT_TRUE(files.Write(dir / "c.vtm", "collection", error, true)) << error;
    ASSERT_EQ(mkdir((dir / "sub").c_str(), 0777), 0);
    files.AddCreatedFolder(dir / "sub");
    ASSERT_TRUE(files.Write(dir / "sub/p.vtp", "piece", error)) << error;
    EXPECT_EQ(files.GetNumberOfFiles(), 3u);
    // Before Commit: only hidden temporary names, and the old file as it was.
    for (const std::string& f : Files(dir.Path))
      EXPECT_TRUE(f == "old.txt" || f.find("/.") != std::string::npos || f[0] == '.') << f;
    EXPECT_EQ(Bytes(dir / "old.txt"), "old");
    ASSERT_TRUE(files.Commit(error)) << error;
  }
  EXPECT_EQ(Files(dir.Path), (std::vector<std::string>{ "c.vtm", "old.txt", "sub/p.vtp" }));
  EXPECT_EQ(Bytes(dir / "old.txt"), "new");
  EXPECT_EQ(Bytes(dir / "sub/p.vtp"), "piece");
  {
    mmOutputFiles files;
    std::string error;
    ASSERT_EQ(mkdir((dir / "made").c_str(), 0777), 0);
    files.AddCreatedFolder(dir / "made");
    ASSERT_TRUE(files.Write(dir / "made/x.vtp", "x", error)) << error;
    ASSERT_TRUE(files.Write(dir / "old.txt", "newer", error)) << error;
    // A write that fails: the folder does not exist.
    EXPECT_FALSE(files.Write(dir / "nofolder/y.vtp", "y", error));
    EXPECT_NE(error.find("cannot write '" + (dir / "nofolder/y.vtp") + "'"), std::string::npos)
      << error;
  } // destroyed without Commit
  EXPECT_EQ(Files(dir.Path), (std::vector<std::string>{ "c.vtm", "old.txt", "sub/p.vtp" }));
  EXPECT_EQ(Bytes(dir / "old.txt"), "new");
  struct stat st;
  EXPECT_NE(stat((dir / "made").c_str(), &st), 0) << "the created folder is still there";
  // A target that is a folder is refused before the first rename: nothing of the set appears.
  {
    mmOutputFiles files;
    std::string error;
    ASSERT_TRUE(files.Write(dir / "first.txt", "1", error)) << error;
    ASSERT_TRUE(files.Write(dir / "sub", "a folder's name", error)) << error;
    EXPECT_FALSE(files.Commit(error));
    EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
  }
  EXPECT_EQ(Files(dir.Path), (std::vector<std::string>{ "c.vtm", "old.txt", "sub/p.vtp" }));
  // The temporary name keeps the extensions (writers choose by them) and hides the file.
  mmOutputFiles files;
  const std::string t = files.Stage(dir / "l.nii.gz");
  EXPECT_EQ(t.rfind(dir / ".l.part-", 0), 0u) << t;
  EXPECT_TRUE(mmEndsWith(t, ".nii.gz")) << t;
  EXPECT_EQ(mmWriteFailure("/x/y.vtp", ENOSPC), "no space left on device while writing '/x/y.vtp'");
}

// The writers stage into the set: nothing appears before Commit, everything after, with the
// bytes a direct write gives.
TEST(OutputFiles, WritersStage)
{
  TempDir dir;
  auto image = Phantom();
  auto meshes = Meshes(image);
  std::string error;
  ASSERT_TRUE(mmWriteVtm(meshes, dir / "direct.vtm", error)) << error;
  mmOutputFiles files;
  ASSERT_TRUE(mmWriteVtm(meshes, dir / "direct2.vtm", files, error)) << error;
  ASSERT_TRUE(mmWriteLabelVolume(image, dir / "l.vti", files, error)) << error;
  ASSERT_TRUE(mmWriteMeshes(meshes, dir / "stl", "stl", files, error)) << error;
  for (const std::string& f : Files(dir.Path))
    EXPECT_TRUE(f.rfind("direct/", 0) == 0 || f == "direct.vtm" ||
      f.find("/.") != std::string::npos || f[0] == '.')
      << f;
  ASSERT_TRUE(files.Commit(error)) << error;
  const auto all = Files(dir.Path);
  for (const std::string& f : all)
    EXPECT_EQ(f.find(".part-"), std::string::npos) << f;
  EXPECT_EQ(std::count(all.begin(), all.end(), "l.vti"), 1);
  EXPECT_EQ(std::count_if(all.begin(), all.end(),
              [](const std::string& f) { return f.rfind("direct2/", 0) == 0; }),
    static_cast<long>(meshes->GetNumberOfBlocks()));
  for (unsigned int b = 0; b < meshes->GetNumberOfBlocks(); ++b)
  {
    const std::string n = std::to_string(b);
    EXPECT_EQ(
      Bytes(dir / ("direct/direct_" + n + ".vtp")), Bytes(dir / ("direct2/direct2_" + n + ".vtp")));
  }
}
