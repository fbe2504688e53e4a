// SPDX-License-Identifier: BSD-3-Clause
// Property test of the whole chain on random label volumes: vtkNonManifoldCure (MinimumRegionSize
// random in 1..16) -> vtkMultiMaterialPartition -> vtkConstrainedGeometricFlow (1..4
// iterations). Volumes: 1..40 voxels per axis, 1..12 labels, patterns blobs / noise /
// checkerboard / mixtures, random spacing (isotropic or anisotropic up to 4:1), sometimes cell
// labels or a rotated direction; every volume comes from its seed alone (SplitMix64).
// Invariants, checked test-side after every stage (mmBlockChecks.h, mmIntersections.h,
// mmVoxelSides.h):
//   cure       no error; no region below the threshold but each label's kept largest (and the
//              background's outside region); no non-manifold voxel configuration;
//   partition  no error or warning; one block per label; each block closed, oriented, 2-manifold;
//              volume exact (1e-9); interfaces shared exactly;
//   flow       no error or warning (but "volume is off": judged by the volumes); the same;
//              volume within 0.5 %; connectivity unchanged,
//              displacement bound, no fold-over; no self-intersection (independent check);
//              every voxel centre of the cured labels inside its own material's mesh and no
//              other (ray parity in index space, exact).
// MM_FUZZ_COUNT volumes (default 40, 10 to 20 s) from seed MM_FUZZ_FIRST (default 1). A
// violating volume prints its reproducer (MM_FUZZ_FIRST=seed MM_FUZZ_COUNT=1) and, with
// MM_FUZZ_DUMP=DIR, is written to DIR/fuzz-SEED.vti; MM_FUZZ_VERBOSE=1 names each volume first.
// The last line sums up:
//   "fuzz: N volumes tried, V volumes with violations, T invariant violations" + per invariant.
#include "mmBlockChecks.h"
#include "mmIO.h"
#include "mmIntersections.h"
#include "mmMeshChecker.h"
#include "mmVoxelSides.h"
#include "mmOutputFiles.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"

#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLMultiBlockDataReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
enum class Pattern
{
  Blobs,
  Noise,
  Checkerboard,
  Mixture
};
const char* PatternName(Pattern p)
{
  switch (p)
  {
    case Pattern::Blobs:
      return "blobs";
    case Pattern::Noise:
      return "noise";
    case Pattern::Checkerboard:
      return "checkerboard";
    default:
      return "mixture";
  }
}

/// Everything about one random volume, drawn from its seed.
struct FuzzCase
{
  std::uint64_t Seed = 0;
  int Dims[3] = { 1, 1, 1 };
  int Labels = 1;
  Pattern Kind = Pattern::Blobs;
  double Density = 0.5; // noise
  double Radius = 3;    // blobs
  int Cell = 2;         // checkerboard
  mmtest::ImageGeometry Geometry;
  bool Rotated = false;
  long long MinimumRegionSize = 1;
  int Iterations = 2;

  std::string Text() const
  {
    std::ostringstream s;
    s << "seed " << Seed << ": " << Dims[0] << "x" << Dims[1] << "x" << Dims[2] << " "
      << PatternName(Kind) << ", " << Labels << " labels, spacing " << Geometry.Spacing[0] << " "
      << Geometry.Spacing[1] << " " << Geometry.Spacing[2]
      << (Geometry.CellData ? ", cell data" : "") << (Rotated ? ", rotated" : "")
      << ", MinimumRegionSize " << MinimumRegionSize << ", flow iterations " << Iterations;
    return s.str();
  }
};

FuzzCase Draw(std::uint64_t seed)
{
  mmdata::Random r(seed * 0x9E3779B97F4A7C15ull + 12345);
  FuzzCase c;
  c.Seed = seed;
  for (int a = 0; a < 3; ++a)
    c.Dims[a] = r.Integer(1, 40);
  c.Labels = r.Integer(1, 12);
  c.Kind = static_cast<Pattern>(r.Integer(0, 3));
  c.Density = 0.05 + 0.9 * r.Uniform();
  c.Radius = 1 + 5 * r.Uniform();
  c.Cell = r.Integer(1, 4);
  // Spacing: half isotropic (scale 0.1 .. 10), half anisotropic (each axis x 0.5 .. 2).
  const double scale = std::pow(10.0, -1 + 2 * r.Uniform());
  const bool anisotropic = r.Integer(0, 1) == 1;
  for (int a = 0; a < 3; ++a)
    c.Geometry.Spacing[a] = scale * (anisotropic ? std::pow(2.0, -1 + 2 * r.Uniform()) : 1.0);
  for (int a = 0; a < 3; ++a)
    c.Geometry.Origin[a] = 20 * (r.Uniform() - 0.5);
  c.Geometry.CellData = r.Integer(0, 3) == 0;
  c.Rotated = r.Integer(0, 7) == 0;
  if (c.Rotated)
    mmtest::RotationMatrix(r.Uniform() - 0.5, r.Uniform() - 0.5, r.Uniform() + 0.1,
      6.283185307179586 * r.Uniform(), c.Geometry.Direction);
  c.MinimumRegionSize = r.Integer(1, 16);
  c.Iterations = r.Integer(1, 4);
  return c;
}

mmdata::LabelVolume Generate(const FuzzCase& c)
{
  const int nx = c.Dims[0], ny = c.Dims[1], nz = c.Dims[2];
  const std::uint64_t s = c.Seed * 7919 + 1;
  auto checker = [&](mmdata::LabelVolume& v, int i0, int i1, int j0, int j1, int k0, int k1)
  {
    // Labels 0..L cycling, so the background takes part.
    for (int k = k0; k < k1; ++k)
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i)
          v.At(i, j, k) = (i / c.Cell + j / c.Cell + k / c.Cell) % (c.Labels + 1);
  };
  switch (c.Kind)
  {
    case Pattern::Blobs:
      return mmdata::RandomBlobs(nx, ny, nz, c.Labels, s, 0, c.Radius);
    case Pattern::Noise:
      return mmdata::RandomNoise(nx, ny, nz, c.Labels, c.Density, s);
    case Pattern::Checkerboard:
    {
      mmdata::LabelVolume v(nx, ny, nz, 0);
      checker(v, 0, nx, 0, ny, 0, nz);
      return v;
    }
    default:
    {
      // Blobs, sparse noise over them, a checkerboard box in one corner.
      mmdata::LabelVolume v = mmdata::RandomBlobs(nx, ny, nz, c.Labels, s, 0, c.Radius);
      const mmdata::LabelVolume n =
        mmdata::RandomNoise(nx, ny, nz, c.Labels, 0.25 * c.Density, s + 1);
      for (std::size_t x = 0; x < v.Size(); ++x)
        if (n.Labels[x])
          v.Labels[x] = n.Labels[x];
      checker(v, 0, (nx + 1) / 2, 0, (ny + 1) / 2, 0, (nz + 1) / 2);
      return v;
    }
  }
}

using mmtest::Watch;

/// The invariant a violation belongs to (for the summary).
std::string Category(const std::string& stage, const std::string& v)
{
  std::string what = "other";
  if (v.find("(test-side check)") != std::string::npos)
    what = "intersection";
  else if (v.rfind("error", 0) == 0)
    what = "error";
  else if (v.rfind("warning", 0) == 0)
    what = v.find("intersect") != std::string::npos ? "warning-intersections" : "warning";
  else if (v.find("volume ") != std::string::npos)
    what = "volume";
  else if (v.find("manifold") != std::string::npos)
    what = "topology";
  else if (v.find("interface") != std::string::npos || v.find(" faces ") != std::string::npos)
    what = "interface";
  else if (v.find("region") != std::string::npos)
    what = "regions";
  else if (v.find("blocks") != std::string::npos || v.find("material") != std::string::npos ||
    v.find("field data") != std::string::npos)
    what = "blocks";
  else if (v.find("moved") != std::string::npos)
    what = "displacement";
  else if (v.find("folded") != std::string::npos)
    what = "fold-over";
  else if (v.find("connectivity") != std::string::npos)
    what = "connectivity";
  return stage + "." + what;
}

struct Outcome
{
  std::vector<std::pair<std::string, std::string>> Violations; // (category, text)
  void Add(const std::string& stage, const std::vector<std::string>& list)
  {
    for (const std::string& v : list)
      this->Violations.emplace_back(Category(stage, v), stage + ": " + v);
  }
  void Add(const std::string& stage, const std::string& v)
  {
    this->Violations.emplace_back(Category(stage, v), stage + ": " + v);
  }
};

/// Writes checked by CheckWrites: [0] succeeded, [1] refused (unwritable), [2] full disk.
long long WritesChecked[3] = { 0, 0, 0 };

/// Files under `dir`, recursively, relative names.
std::vector<std::string> FilesUnder(const std::string& dir)
{
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    out.push_back(std::filesystem::relative(it->path(), dir, ec).string());
  std::sort(out.begin(), out.end());
  return out;
}

/**
 * Writing (issue 16 item 1), on every 4th volume: the meshes (a .vtm, or a directory of one of
 * the formats) and the cured labels, staged in one mmOutputFiles set, (1) into a fresh folder:
 * must succeed, with no temporary file left and the .vtm reading back with every block; (2)
 * under an unwritable path: must fail with one line and leave nothing; (3) into
 * MM_FUZZ_FULL_DIR when set (scripts/fuzz.sh mounts a small tmpfs there as root): either every
 * file or, with "no space left on device", none.
 */
std::vector<std::string> CheckWrites(vtkMultiBlockDataSet* meshes, vtkImageData* labels, int seed)
{
  std::vector<std::string> v;
  const char* formats[] = { "", "vtp", "stl", "ply", "obj" };
  const std::string format = formats[(seed / 4) % 5];
  const char* full = std::getenv("MM_FUZZ_FULL_DIR");
  char tmpl[] = "/tmp/mmChainFuzzWrite-XXXXXX";
  const std::string fresh = mkdtemp(tmpl) ? tmpl : "";
  if (fresh.empty())
    return { "error: no temporary folder" };
  const std::string targets[] = { fresh, "/proc/mmChainFuzz-nowhere", full ? full : "" };
  for (int t = 0; t < 3; ++t)
  {
    const std::string dir = targets[t];
    if (dir.empty())
      continue;
    const std::vector<std::string> before = t == 1 ? std::vector<std::string>() : FilesUnder(dir);
    const std::string out = dir + "/m" + std::to_string(seed) + (format.empty() ? ".vtm" : "");
    std::string error;
    bool ok;
    {
      mmOutputFiles files;
      ok = mmWriteLabelVolume(labels, dir + "/l" + std::to_string(seed) + ".vti", files, error) &&
        mmWriteMeshes(meshes, out, format, files, error) && files.Commit(error);
    }
    const std::vector<std::string> after = t == 1 ? std::vector<std::string>() : FilesUnder(dir);
    const std::string where = "write to " + out + (format.empty() ? "" : " (" + format + ")");
    if (!ok && error.find('\n') != std::string::npos)
      v.push_back(where + ": the reason is more than one line: " + error);
    if (t == 0 && !ok)
      v.push_back(where + " failed: " + error);
    if (t == 1 && ok)
      v.push_back(where + " succeeded under an unwritable path");
    ++WritesChecked[ok ? 0 : (t == 1 ? 1 : 2)];
    if (t == 2 && !ok && error.find("no space left on device while writing") == std::string::npos)
      v.push_back(where + ": not a full-disk message: " + error);
    if (!ok && after != before)
      v.push_back(where + " failed and left " + std::to_string(after.size() - before.size()) +
        " files or folders");
    for (const std::string& f : after)
      if (f.find(".part-") != std::string::npos)
        v.push_back(where + " left a temporary file " + f);
    if (ok && format.empty())
    {
      vtkNew<vtkXMLMultiBlockDataReader> r;
      r->SetFileName(out.c_str());
      r->Update();
      vtkMultiBlockDataSet* back = vtkMultiBlockDataSet::SafeDownCast(r->GetOutput());
      if (!back || back->GetNumberOfBlocks() != meshes->GetNumberOfBlocks())
        v.push_back(where + ": the .vtm reads back with other blocks");
    }
    if (t == 2 && ok)
    {
      // Make room for the next volume: remove what this one wrote.
      std::error_code ec;
      std::filesystem::remove_all(out, ec);
      std::filesystem::remove_all(dir + "/m" + std::to_string(seed), ec);
      std::filesystem::remove(dir + "/l" + std::to_string(seed) + ".vti", ec);
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(fresh, ec);
  return v;
}

/// One volume through the chain, every invariant after every stage.
/// One volume through the chain with the geometry and parameters of `c`.
Outcome RunVolume(const mmdata::LabelVolume& v, const FuzzCase& c,
  vtkSmartPointer<vtkImageData>* imageOut = nullptr)
{
  Outcome out;
  auto image = mmtest::MakeImage(v.Dims, c.Geometry, mmtest::MakeIntLabels(v));
  if (imageOut)
    *imageOut = image;
  const double vv = mmtest::VoxelVolumeOf(c.Geometry);
  const int* dims = v.Dims;

  vtkNew<mmtest::ErrorObserver> oc, op, of;
  vtkNew<vtkNonManifoldCure> cure;
  cure->SetInputData(image);
  cure->SetMinimumRegionSize(c.MinimumRegionSize);
  Watch(cure, oc);
  cure->Update();
  if (oc->Errors)
    out.Add("cure", "error: " + oc->ErrorText);
  if (oc->Warnings)
    out.Add("cure", "warning: " + oc->WarningText);
  vtkDataArray* cured = c.Geometry.CellData ? cure->GetOutput()->GetCellData()->GetScalars()
                                            : cure->GetOutput()->GetPointData()->GetScalars();
  if (!cured || cured->GetNumberOfTuples() != static_cast<vtkIdType>(v.Size()))
  {
    out.Add("cure", "error: no cured label array");
    return out;
  }
  mmtest::CompactVolume cv;
  if (!mmtest::ToCompactVolume(cured, dims, cv))
  {
    out.Add("cure", "error: cured labels unreadable");
    return out;
  }
  out.Add("cure", mmtest::CheckRegionRule(cv.Ids.data(), dims, cv.Background, c.MinimumRegionSize));
  out.Add("cure", mmtest::CheckManifoldVoxels(cv.Ids.data(), dims, cv.Background));
  {
    // KeepLargestRegion (on): every label of the input keeps a voxel (issue 16 item 3).
    const std::set<std::int32_t> before(v.Labels.begin(), v.Labels.end());
    std::set<long long> after;
    for (vtkIdType t = 0; t < cured->GetNumberOfTuples(); ++t)
      after.insert(static_cast<long long>(cured->GetTuple1(t)));
    for (const std::int32_t l : before)
      if (l != 0 && !after.count(l))
        out.Add("cure", "label " + std::to_string(l) + " vanished");
  }

  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputData(cure->GetOutput());
  Watch(part, op);
  part->Update();
  if (op->Errors)
    out.Add("partition", "error: " + op->ErrorText);
  if (op->Warnings)
    out.Add("partition", "warning: " + op->WarningText);
  const mmtest::ExpectedMaterials e = mmtest::ExpectedFromLabels(cured, vv);
  out.Add("partition", mmtest::CheckMaterials(part->GetOutput(0), e, 1e-9));

  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputData(part->GetOutput(0));
  flow->SetNumberOfIterations(c.Iterations);
  Watch(flow, of);
  flow->Update();
  if (of->Errors)
    out.Add("flow", "error: " + of->ErrorText);
  // The flow warns when it could not keep a volume: the measured volumes below judge that
  // (0.5 %); any other warning (intersections left) is a violation.
  int volumeWarnings = 0;
  for (std::size_t at = of->WarningText.find("volume is off"); at != std::string::npos;
       at = of->WarningText.find("volume is off", at + 1))
    ++volumeWarnings;
  if (of->Warnings > volumeWarnings)
    out.Add("flow", "warning: " + of->WarningText);
  out.Add("flow", mmtest::CheckMaterials(flow->GetOutput(), e, 0.005));
  const double h = std::cbrt(vv);
  out.Add("flow",
    mmtest::CheckFlowMotion(
      part->GetOutput(0), flow->GetOutput(), flow->GetMaximumDisplacement() * h));
  const long long crossings = mmcheck::CountIntersections(mmtest::MeshesOf(flow->GetOutput()), h);
  if (crossings)
    out.Add("flow", std::to_string(crossings) + " intersecting triangle pairs (test-side check)");
  {
    // Every voxel centre of the cured labels inside its own material's mesh and no other
    // (mmVoxelSides.h, by ray parity in index space: any spacing, direction, cell or point data).
    vtkMultiBlockDataSet* mb = flow->GetOutput();
    std::vector<mmtest::Mesh> meshes;
    std::vector<long long> labelOfMesh;
    for (unsigned b = 0; b < mb->GetNumberOfBlocks(); ++b)
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(mb->GetBlock(b));
      vtkDataArray* la = pd ? pd->GetFieldData()->GetArray("Label") : nullptr;
      meshes.emplace_back();
      if (!la || !mmtest::ExtractTriangles(pd, meshes.back()))
      {
        out.Add("flow", "block " + std::to_string(b) + " without triangles or Label");
        meshes.pop_back();
        continue;
      }
      labelOfMesh.push_back(static_cast<long long>(la->GetComponent(0, 0)));
    }
    std::vector<long long> values(static_cast<std::size_t>(cured->GetNumberOfTuples()));
    for (vtkIdType t = 0; t < cured->GetNumberOfTuples(); ++t)
      values[static_cast<std::size_t>(t)] = static_cast<long long>(cured->GetTuple1(t));
    vtkImageData* img = cure->GetOutput();
    int ext[6];
    img->GetExtent(ext);
    const double half = c.Geometry.CellData ? 0.5 : 0.0;
    const mmcheck::VoxelSides sides = mmcheck::CheckVoxelCentreSidesMapped(meshes, labelOfMesh,
      values, dims,
      [&](double i, double j, double k, double* xyz)
      { img->TransformContinuousIndexToPhysicalPoint(ext[0] + i + half, ext[2] + j + half, ext[4] + k + half, xyz); });
    if (sides.Wrong != 0)
      out.Add("flow", std::to_string(sides.Wrong) + " (voxel centre, material) pairs on the wrong side, first voxel " +
        std::to_string(sides.FirstWrongVoxel));
  }
  if (c.Seed % 4 == 0)
    out.Add("write", CheckWrites(flow->GetOutput(), cure->GetOutput(), static_cast<int>(c.Seed)));
  return out;
}

Outcome RunOne(const FuzzCase& c, vtkSmartPointer<vtkImageData>* imageOut = nullptr)
{
  return RunVolume(Generate(c), c, imageOut);
}

std::string Text(const Outcome& o)
{
  std::string t;
  for (const auto& v : o.Violations)
    t += "\n    " + v.second.substr(0, 300);
  return t;
}
} // namespace

// The checkers used below can fail: planted defects are seen.
TEST(ChainFuzz, CheckersSeeDefects)
{
  // Two voxels of label 1 sharing only an edge: non-manifold for label 1.
  mmdata::LabelVolume v(3, 3, 1, 0);
  v.At(0, 0, 0) = 1;
  v.At(1, 1, 0) = 1;
  EXPECT_FALSE(mmtest::CheckManifoldVoxels(v.Labels.data(), v.Dims, 0).empty());
  // Label 1 in two regions of 1 and 2 voxels inside a 5^3 volume, threshold 4: the 1-voxel one
  // is a violation (the 2-voxel one is the label's largest).
  mmdata::LabelVolume w(5, 5, 5, 0);
  w.At(1, 1, 1) = 1;
  w.At(3, 3, 2) = 1;
  w.At(3, 3, 3) = 1;
  EXPECT_EQ(mmtest::CheckRegionRule(w.Labels.data(), w.Dims, 0, 4).size(), 1u);
  EXPECT_TRUE(mmtest::CheckRegionRule(w.Labels.data(), w.Dims, 0, 1).empty());
  // Two triangles crossing: one intersecting pair.
  mmtest::Mesh m;
  m.Points = { 0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, -1, 0.5, 0.5, 1, 1.5, 1.5, 0 };
  m.Triangles = { 0, 1, 2, 3, 4, 5 };
  EXPECT_EQ(mmcheck::CountIntersections({ m }, 1.0), 1);
  m.Points[11] = 4; // the second triangle lifted above the first: none
  m.Points[14] = 6;
  m.Points[17] = 5;
  EXPECT_EQ(mmcheck::CountIntersections({ m }, 1.0), 0);
  // Coplanar triangles: overlapping is one pair, side by side (touching) is none.
  mmtest::Mesh flat;
  flat.Points = { 0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, 0, 3, 0.5, 0, 0.5, 3, 0 };
  flat.Triangles = { 0, 1, 2, 3, 4, 5 };
  EXPECT_EQ(mmcheck::CountIntersections({ flat }, 1.0), 1);
  flat.Points = { 0, 0, 0, 2, 0, 0, 0, 2, 0, 2, 2, 0, 0, 2.5, 0, 2.5, 0, 0 };
  EXPECT_EQ(mmcheck::CountIntersections({ flat }, 1.0), 0);
  // A partition checked against wrong voxel counts: volume and VoxelVolume violations.
  mmdata::LabelVolume cube(4, 4, 4, 0);
  cube.At(1, 1, 1) = cube.At(2, 1, 1) = 1;
  auto image = mmtest::MakeImage(cube.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(cube));
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputData(image);
  p->Update();
  mmtest::ExpectedMaterials e;
  e.Voxels["0"] = 61;
  e.Voxels["1"] = 3;
  EXPECT_EQ(mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9).size(), 2u);
  e.Voxels["1"] = 2;
  EXPECT_TRUE(mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9).empty());
  e.Voxels["2"] = 5; // a missing block
  EXPECT_FALSE(mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9).empty());
}

// The same seed gives the same volume and case.
TEST(ChainFuzz, CasesAreDeterministic)
{
  for (std::uint64_t s : { 1ull, 77ull, 123456789ull })
  {
    EXPECT_EQ(Draw(s).Text(), Draw(s).Text());
    EXPECT_EQ(Generate(Draw(s)).Labels, Generate(Draw(s)).Labels);
  }
  EXPECT_NE(Draw(1).Text(), Draw(2).Text());
}

// Volumes the 10000-volume runs found, minimized by hand, and seeds that violated on earlier
// code: every invariant must hold on them.
TEST(ChainFuzz, FoundByTheFuzzCrossingsAfterVolumeCorrection)
{
  {
    // 3x13x9, label (i + j + k + 1) mod 3, spacing (1, 0.333, 1), MinimumRegionSize 9, 3 flow
    // iterations (from seed 4970): the flow left triangles crossing (the test-side check found
    // 8 pairs) and reported none. The volume correction made them after the intersection
    // repair had found nothing, and the repair did not run again.
    FuzzCase c;
    c.Geometry.Spacing[1] = 0.333;
    c.MinimumRegionSize = 9;
    c.Iterations = 3;
    mmdata::LabelVolume v(3, 13, 9, 0);
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 13; ++j)
        for (int i = 0; i < 3; ++i)
          v.At(i, j, k) = (i + j + k + 1) % 3;
    const Outcome o = RunVolume(v, c);
    EXPECT_TRUE(o.Violations.empty()) << "3x13x9 checkerboard, spacing 1 0.333 1" << Text(o);
  }
}

TEST(ChainFuzz, FoundByTheFuzz)
{
  {
    // 2x2x2, label 1 but voxel (0, 0, 1) label 3, 2 flow iterations: material 3 lost 28 % of
    // its volume.
    FuzzCase c;
    c.MinimumRegionSize = 1;
    c.Iterations = 2;
    mmdata::LabelVolume v(2, 2, 2, 1);
    v.At(0, 0, 1) = 3;
    const Outcome o = RunVolume(v, c);
    EXPECT_TRUE(o.Violations.empty()) << "2x2x2 with one corner voxel" << Text(o);
  }
  // Seeds that violated the volume invariant at commit 55b3782 (and 4970 an intersection).
  for (std::uint64_t seed : { 59ull, 112ull, 275ull, 349ull, 1029ull, 4970ull, 5195ull })
  {
    const FuzzCase c = Draw(seed);
    const Outcome o = RunOne(c);
    EXPECT_TRUE(o.Violations.empty()) << c.Text() << Text(o);
  }
}

TEST(ChainFuzz, RandomVolumes)
{
  const int count = mmtest::EnvInt("MM_FUZZ_COUNT", 40);
  const int first = mmtest::EnvInt("MM_FUZZ_FIRST", 1);
  const char* dump = std::getenv("MM_FUZZ_DUMP");
  const bool verbose = mmtest::EnvInt("MM_FUZZ_VERBOSE", 0) > 0; // names each seed first
  const auto t0 = std::chrono::steady_clock::now();
  long long tried = 0, badVolumes = 0, violations = 0, voxels = 0;
  std::map<std::string, long long> byCategory, volumesByCategory;
  for (int n = 0; n < count; ++n)
  {
    const FuzzCase c = Draw(static_cast<std::uint64_t>(first) + n);
    if (verbose)
    {
      std::printf("fuzz: running seed %s\n", c.Text().c_str());
      std::fflush(stdout);
    }
    vtkSmartPointer<vtkImageData> image;
    const Outcome o = RunOne(c, &image);
    ++tried;
    voxels += static_cast<long long>(c.Dims[0]) * c.Dims[1] * c.Dims[2];
    if (o.Violations.empty())
      continue;
    ++badVolumes;
    violations += static_cast<long long>(o.Violations.size());
    std::map<std::string, int> here;
    for (const auto& v : o.Violations)
    {
      ++byCategory[v.first];
      here[v.first] = 1;
    }
    std::string names;
    for (const auto& h : here)
    {
      ++volumesByCategory[h.first];
      names += (names.empty() ? "" : ",") + h.first;
    }
    std::printf("fuzz: violating %s [%s]\n", c.Text().c_str(), names.c_str());
    if (badVolumes <= 20)
    {
      std::string text;
      for (std::size_t i = 0; i < o.Violations.size() && i < 8; ++i)
        text += "\n    " + o.Violations[i].second.substr(0, 400);
      ADD_FAILURE() << c.Text() << " (" << o.Violations.size() << " violations; reproduce with "
                    << "MM_FUZZ_FIRST=" << c.Seed << " MM_FUZZ_COUNT=1)" << text;
    }
    if (dump && *dump)
    {
      vtkNew<vtkXMLImageDataWriter> w;
      const std::string file = std::string(dump) + "/fuzz-" + std::to_string(c.Seed) + ".vti";
      w->SetFileName(file.c_str());
      w->SetInputData(image);
      w->Write();
    }
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
    "fuzz: seeds %d..%d, %lld voxels, %.1f s\n", first, first + count - 1, voxels, seconds);
  for (const auto& b : byCategory)
    std::printf("fuzz:   %-24s %8lld violations in %6lld volumes\n", b.first.c_str(), b.second,
      volumesByCategory[b.first]);
  std::printf("fuzz: writes checked: %lld written, %lld refused (unwritable path), %lld refused "
              "(full disk, MM_FUZZ_FULL_DIR)\n",
    WritesChecked[0], WritesChecked[1], WritesChecked[2]);
  std::printf("fuzz: %lld volumes tried, %lld volumes with violations, %lld invariant violations\n",
    tried, badVolumes, violations);
  std::fflush(stdout);
  EXPECT_EQ(badVolumes, 0);
}
