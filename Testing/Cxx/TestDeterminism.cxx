// SPDX-License-Identifier: BSD-3-Clause
// Determinism: the same input and parameters give byte-identical outputs (cured labels, every
// block's points, connectivity, point / cell / field data, block names) across two runs and
// across kernel thread counts (mm::SetNumberOfThreads 1, 2, 4), for the stage chain
// vtkNonManifoldCure -> vtkMultiMaterialPartition -> vtkConstrainedGeometricFlow and for
// vtkMultiMaterialMesh, on a random phantom with cure work and on the Brodmann atlas (skipped
// when /usr/share/mricron/templates/brodmann.nii.gz is absent).
#include "Kernels/mmParallel.h"
#include "mmPhantoms.h"
#include "mmSnapshot.h"
#include "mmTestHelpers.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using mmtest::FirstDifference;
using mmtest::Snapshot;

/// The stage chain with the README's parameters (MinimumRegionSize 64, 16 flow iterations).
Snapshot RunChain(vtkAlgorithmOutput* input, vtkImageData* image)
{
  vtkNew<vtkNonManifoldCure> cure;
  if (input)
    cure->SetInputConnection(input);
  else
    cure->SetInputData(image);
  cure->SetMinimumRegionSize(64);
  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputConnection(cure->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(part->GetOutputPort(0));
  flow->Update();
  Snapshot s;
  s.Add("cured labels", cure->GetOutput()->GetPointData()->GetScalars());
  const vtkIdType relabelled = cure->GetNumberOfVoxelsRelabelled();
  s.Add("relabelled", &relabelled, sizeof relabelled);
  part->Update();
  s.AddBlocks(part->GetOutput(0));
  s.AddBlocks(part->GetOutput(1));
  s.AddBlocks(flow->GetOutput());
  const vtkIdType rejected = flow->GetNumberOfRejectedMoves();
  s.Add("rejected moves", &rejected, sizeof rejected);
  return s;
}

Snapshot RunMesh(vtkAlgorithmOutput* input, vtkImageData* image)
{
  vtkNew<vtkMultiMaterialMesh> mesh;
  if (input)
    mesh->SetInputConnection(input);
  else
    mesh->SetInputData(image);
  mesh->Update();
  Snapshot s;
  s.AddBlocks(mesh->GetOutput());
  return s;
}

/// Runs `run` twice with the default thread count, then with 1, 2 and 4 threads; all equal.
template <typename F>
void ExpectDeterministic(F&& run, const char* what)
{
  SCOPED_TRACE(what);
  const int saved = mm::GetNumberOfThreads();
  const Snapshot reference = run();
  ASSERT_GT(reference.Bytes.size(), 10u);
  EXPECT_EQ(FirstDifference(reference, run()), "") << "second run, " << saved << " threads";
  for (int threads : { 1, 2, 4 })
  {
    mm::SetNumberOfThreads(threads);
    EXPECT_EQ(FirstDifference(reference, run()), "")
      << threads << " threads vs " << saved << " threads";
  }
  mm::SetNumberOfThreads(saved);
}

/// Blobs of 8 labels with noise: tiny regions and non-manifold configurations to cure.
vtkSmartPointer<vtkImageData> Phantom()
{
  const mmdata::LabelVolume v = mmtest::NoisyBlobs(40, 36, 32, 8, 5, 5.0, 0.04);
  mmtest::ImageGeometry g;
  g.Spacing[0] = 0.9;
  g.Spacing[1] = 1.1;
  g.Spacing[2] = 1.0;
  return mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
}
} // namespace

TEST(Determinism, PhantomChain)
{
  auto image = Phantom();
  ExpectDeterministic([&]() { return RunChain(nullptr, image); }, "stage chain on the phantom");
}

TEST(Determinism, PhantomMultiMaterialMesh)
{
  auto image = Phantom();
  ExpectDeterministic(
    [&]() { return RunMesh(nullptr, image); }, "vtkMultiMaterialMesh on the phantom");
}

TEST(Determinism, Capsid72Chain)
{
  mmdata::LabelVolume v = mmdata::IcosahedralShell72(48);
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
  ExpectDeterministic([&]() { return RunChain(nullptr, image); }, "stage chain on capsid72");
}

TEST(Determinism, Brodmann)
{
  const std::string path = std::string(MM_ATLAS_DIR) + "/brodmann.nii.gz";
  if (!std::ifstream(path))
    GTEST_SKIP() << path << " missing";
  vtkNew<vtkNIFTIImageReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkNew<vtkImageData> image;
  image->ShallowCopy(r->GetOutput());
  ExpectDeterministic([&]() { return RunChain(nullptr, image); }, "stage chain on Brodmann");
}

// The comparison sees a one-bit change of one coordinate.
TEST(Determinism, SnapshotsSeeOneBit)
{
  mmdata::LabelVolume v = mmdata::Sphere(12, 4.0);
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  mesh->Update();
  Snapshot a;
  a.AddBlocks(mesh->GetOutput());
  vtkPolyData* pd = vtkPolyData::SafeDownCast(mesh->GetOutput()->GetBlock(0));
  ASSERT_NE(pd, nullptr);
  double* x = static_cast<double*>(pd->GetPoints()->GetData()->GetVoidPointer(0));
  std::uint64_t bits;
  std::memcpy(&bits, x + 7, sizeof bits);
  bits ^= 1;
  std::memcpy(x + 7, &bits, sizeof bits);
  Snapshot b;
  b.AddBlocks(mesh->GetOutput());
  EXPECT_NE(FirstDifference(a, b), "");
  EXPECT_EQ(FirstDifference(a, a), "");
}
