// SPDX-License-Identifier: BSD-3-Clause
// Bad and odd inputs through every filter: vtkTinyRegionCure, vtkNonManifoldCure,
// vtkMultiMaterialPartition, vtkMultiMaterialMesh and vtkConstrainedGeometricFlow (downstream of
// the partition). Each case asserts one of two outcomes, stated in its comment:
// - ERROR: every filter fires an ErrorEvent (filter or executive), does not crash, and leaves an
//   empty output (no points for the image filters, no block for the multiblock filters);
// - CORRECT: no error; the partition gives exactly one block per non-background label (the count
//   is stated), each a closed oriented 2-manifold with the exact voxel volume (relative 1e-9) and
//   shared interfaces; the cures leave no non-manifold voxel configuration and no region below
//   the threshold but each label's kept largest; after the flow (and vtkMultiMaterialMesh, whose
//   labels must be those of vtkNonManifoldCure with the same size) the same topology, volumes
//   within 0.5 %, the displacement bound, no fold-over and no self-intersection
//   (mmIntersections.h).
#include "mmBlockChecks.h"
#include "mmIntersections.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkShortArray.h"
#include "vtkSmartPointer.h"
#include "vtkTinyRegionCure.h"
#include "vtkTypeInt64Array.h"
#include "vtkTypeUInt64Array.h"
#include "vtkUnsignedShortArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace
{
using mmtest::ErrorObserver;
using mmtest::ImageGeometry;

using mmtest::Watch;

/// A label array of type A (any vtkAOSDataArrayTemplate) from values, one per voxel.
template <typename A, typename T>
vtkSmartPointer<vtkDataArray> Labels(const std::vector<T>& values, int components = 1)
{
  auto a = vtkSmartPointer<A>::New();
  a->SetName("labels");
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  for (std::size_t v = 0; v < values.size(); ++v)
    a->SetValue(static_cast<vtkIdType>(v), values[v]);
  return a;
}

/// values[volume label] for every voxel.
template <typename T>
std::vector<T> Map(const mmdata::LabelVolume& v, const std::vector<T>& values)
{
  std::vector<T> out(v.Size());
  for (std::size_t x = 0; x < v.Size(); ++x)
    out[x] = values[static_cast<std::size_t>(v.Labels[x])];
  return out;
}

std::vector<int> Identity(int n)
{
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i)
    v[i] = i;
  return v;
}

//------------------------------------------------------------------------------ ERROR
/// Every filter fires an error, survives, and outputs nothing.
void ExpectErrorEverywhere(vtkImageData* image, const std::string& reason)
{
  SCOPED_TRACE("expected error: " + reason);
  {
    vtkNew<ErrorObserver> o;
    vtkNew<vtkTinyRegionCure> t;
    t->SetMinimumRegionSize(8);
    t->SetInputData(image);
    Watch(t, o);
    t->Update();
    EXPECT_GT(o->Errors, 0) << "vtkTinyRegionCure";
    EXPECT_NE(o->ErrorText.find(reason), std::string::npos) << o->ErrorText;
    EXPECT_EQ(t->GetOutput()->GetNumberOfPoints(), 0) << "vtkTinyRegionCure output not empty";
  }
  {
    vtkNew<ErrorObserver> o;
    vtkNew<vtkNonManifoldCure> n;
    n->SetMinimumRegionSize(8);
    n->SetInputData(image);
    Watch(n, o);
    n->Update();
    EXPECT_GT(o->Errors, 0) << "vtkNonManifoldCure";
    EXPECT_NE(o->ErrorText.find(reason), std::string::npos) << o->ErrorText;
    EXPECT_EQ(n->GetOutput()->GetNumberOfPoints(), 0) << "vtkNonManifoldCure output not empty";
  }
  {
    vtkNew<ErrorObserver> o, of;
    vtkNew<vtkMultiMaterialPartition> p;
    p->SetInputData(image);
    Watch(p, o);
    vtkNew<vtkConstrainedGeometricFlow> f;
    f->SetInputConnection(p->GetOutputPort(0));
    f->SetNumberOfIterations(2);
    Watch(f, of);
    f->Update();
    EXPECT_GT(o->Errors, 0) << "vtkMultiMaterialPartition";
    EXPECT_NE(o->ErrorText.find(reason), std::string::npos) << o->ErrorText;
    EXPECT_EQ(p->GetOutput(0)->GetNumberOfBlocks(), 0u);
    EXPECT_EQ(p->GetOutput(1)->GetNumberOfBlocks(), 0u);
    EXPECT_EQ(f->GetOutput()->GetNumberOfBlocks(), 0u) << "flow downstream of a failed partition";
  }
  {
    vtkNew<ErrorObserver> o;
    vtkNew<vtkMultiMaterialMesh> m;
    m->SetNumberOfIterations(2);
    m->SetInputData(image);
    Watch(m, o);
    m->Update();
    EXPECT_GT(o->Errors, 0) << "vtkMultiMaterialMesh";
    EXPECT_NE(o->ErrorText.find(reason), std::string::npos) << o->ErrorText;
    EXPECT_EQ(m->GetOutput()->GetNumberOfBlocks(), 0u);
  }
}

//------------------------------------------------------------------------------ CORRECT
struct Correct
{
  int Blocks = -1;      ///< Blocks of the partition of the input as given (-1: not stated).
  int CuredBlocks = -1; ///< Blocks after vtkNonManifoldCure (-1: not stated).
  long long MinimumRegionSize = 8;
  long long Background = 0; ///< BackgroundLabel of every filter.
  int Iterations = 4;       ///< Flow iterations.
  bool CellData = false;
  bool SameLabelsAfterCure = false; ///< The cures must not change any voxel.
};

/// Compact ids of a label array (test-side) and the id of the background value.
mmtest::CompactVolume Compacted(
  vtkDataArray* a, const int dims[3], long long background, std::int32_t& bg)
{
  mmtest::CompactVolume c;
  EXPECT_TRUE(mmtest::ToCompactVolume(a, dims, c));
  const auto it = std::find(c.Names.begin(), c.Names.end(), std::to_string(background));
  bg = it == c.Names.end() ? -1 : static_cast<std::int32_t>(it - c.Names.begin());
  if (bg < 0)
  {
    // The background value is absent from the voxels: no voxel has its id, any unused id works.
    bg = static_cast<std::int32_t>(c.Names.size());
  }
  return c;
}

vtkDataArray* LabelArray(vtkImageData* image, bool cellData)
{
  return cellData ? image->GetCellData()->GetScalars() : image->GetPointData()->GetScalars();
}

/// The flow's invariants on `flow` after `partition`.
void CheckFlow(vtkMultiBlockDataSet* before, vtkConstrainedGeometricFlow* flow,
  const mmtest::ExpectedMaterials& e)
{
  vtkMultiBlockDataSet* after = flow->GetOutput();
  const double h = std::cbrt(e.VoxelVolume);
  EXPECT_EQ(mmtest::CheckMaterials(after, e, 0.005), std::vector<std::string>())
    << "after the flow";
  EXPECT_EQ(mmtest::CheckFlowMotion(before, after, flow->GetMaximumDisplacement() * h),
    std::vector<std::string>());
  EXPECT_EQ(mmcheck::CountIntersections(mmtest::MeshesOf(after), h), 0);
}

/// Every filter on `image` (labels of geometry `g`), every invariant; returns nothing.
void ExpectCorrect(vtkImageData* image, const ImageGeometry& g, const Correct& s)
{
  const double vv = mmtest::VoxelVolumeOf(g);
  int dims[3];
  mmtest::VoxelDims(image, s.CellData, dims);
  vtkDataArray* input = LabelArray(image, s.CellData);
  ASSERT_NE(input, nullptr);
  const std::string bgText = std::to_string(s.Background);
  std::int32_t bgIn = 0;
  const mmtest::CompactVolume in = Compacted(input, dims, s.Background, bgIn);
  const bool inputManifold = mmtest::CheckManifoldVoxels(in.Ids.data(), dims, bgIn).empty();

  // The partition of the input as given: exact, manifold when the input is.
  {
    SCOPED_TRACE("vtkMultiMaterialPartition on the input");
    vtkNew<ErrorObserver> o;
    vtkNew<vtkMultiMaterialPartition> p;
    p->SetInputData(image);
    p->SetBackgroundLabel(s.Background);
    Watch(p, o);
    p->Update();
    EXPECT_EQ(o->Errors, 0) << o->ErrorText;
    if (inputManifold)
    {
      EXPECT_EQ(o->Warnings, 0) << o->WarningText;
    }
    const mmtest::ExpectedMaterials e = mmtest::ExpectedFromLabels(input, vv, bgText);
    EXPECT_EQ(
      mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9, inputManifold), std::vector<std::string>());
    if (s.Blocks >= 0)
    {
      EXPECT_EQ(p->GetOutput(0)->GetNumberOfBlocks(), static_cast<unsigned>(s.Blocks));
    }
  }
  // The tiny-region cure alone: its guarantee.
  {
    SCOPED_TRACE("vtkTinyRegionCure");
    vtkNew<ErrorObserver> o;
    vtkNew<vtkTinyRegionCure> t;
    t->SetInputData(image);
    t->SetMinimumRegionSize(s.MinimumRegionSize);
    t->SetBackgroundLabel(s.Background);
    Watch(t, o);
    t->Update();
    EXPECT_EQ(o->Errors, 0) << o->ErrorText;
    vtkDataArray* out = LabelArray(t->GetOutput(), s.CellData);
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->GetDataType(), input->GetDataType());
    std::int32_t bg = 0;
    const mmtest::CompactVolume c = Compacted(out, dims, s.Background, bg);
    EXPECT_EQ(mmtest::CheckRegionRule(c.Ids.data(), dims, bg, s.MinimumRegionSize),
      std::vector<std::string>());
  }
  // The alternated cures, then partition and flow, every stage checked.
  vtkNew<ErrorObserver> o;
  vtkNew<vtkNonManifoldCure> n;
  n->SetInputData(image);
  n->SetMinimumRegionSize(s.MinimumRegionSize);
  n->SetBackgroundLabel(s.Background);
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputConnection(n->GetOutputPort());
  p->SetBackgroundLabel(s.Background);
  vtkNew<vtkConstrainedGeometricFlow> f;
  f->SetInputConnection(p->GetOutputPort(0));
  f->SetNumberOfIterations(s.Iterations);
  f->SetBackgroundLabel(s.Background);
  for (vtkAlgorithm* a :
    { static_cast<vtkAlgorithm*>(n), static_cast<vtkAlgorithm*>(p), static_cast<vtkAlgorithm*>(f) })
    Watch(a, o);
  f->Update();
  EXPECT_EQ(o->Errors, 0) << o->ErrorText;
  EXPECT_EQ(o->Warnings, 0) << o->WarningText;
  vtkDataArray* cured = LabelArray(n->GetOutput(), s.CellData);
  ASSERT_NE(cured, nullptr);
  ASSERT_EQ(cured->GetNumberOfTuples(), input->GetNumberOfTuples());
  EXPECT_EQ(cured->GetDataType(), input->GetDataType());
  std::int32_t bg = 0;
  const mmtest::CompactVolume c = Compacted(cured, dims, s.Background, bg);
  EXPECT_EQ(mmtest::CheckManifoldVoxels(c.Ids.data(), dims, bg), std::vector<std::string>())
    << "after vtkNonManifoldCure";
  EXPECT_EQ(mmtest::CheckRegionRule(c.Ids.data(), dims, bg, s.MinimumRegionSize),
    std::vector<std::string>())
    << "after vtkNonManifoldCure";
  if (s.SameLabelsAfterCure)
  {
    for (vtkIdType v = 0; v < input->GetNumberOfTuples(); ++v)
      if (mmtest::ValueText(input, v) != mmtest::ValueText(cured, v))
      {
        ADD_FAILURE() << "the cure changed voxel " << v;
        break;
      }
  }
  const mmtest::ExpectedMaterials e = mmtest::ExpectedFromLabels(cured, vv, bgText);
  EXPECT_EQ(mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9), std::vector<std::string>())
    << "partition of the cured labels";
  if (s.CuredBlocks >= 0)
  {
    EXPECT_EQ(p->GetOutput(0)->GetNumberOfBlocks(), static_cast<unsigned>(s.CuredBlocks));
  }
  CheckFlow(p->GetOutput(0), f, e);

  // vtkMultiMaterialMesh: the same labels as vtkNonManifoldCure with the same size.
  {
    SCOPED_TRACE("vtkMultiMaterialMesh");
    vtkNew<ErrorObserver> om;
    vtkNew<vtkMultiMaterialMesh> m;
    m->SetInputData(image);
    m->SetMinimumRegionSize(s.MinimumRegionSize);
    m->SetBackgroundLabel(s.Background);
    m->SetNumberOfIterations(s.Iterations);
    Watch(m, om);
    m->Update();
    EXPECT_EQ(om->Errors, 0) << om->ErrorText;
    EXPECT_EQ(mmtest::CheckMaterials(m->GetOutput(), e, 0.005), std::vector<std::string>());
    EXPECT_EQ(mmcheck::CountIntersections(mmtest::MeshesOf(m->GetOutput()), std::cbrt(vv)), 0);
  }
}

/// An image of `volume` with labels values[label] of array type A.
template <typename A, typename T>
vtkSmartPointer<vtkImageData> Image(
  const mmdata::LabelVolume& volume, const std::vector<T>& values, const ImageGeometry& g)
{
  return mmtest::MakeImage(volume.Dims, g, Labels<A>(Map(volume, values)));
}

/// Random blobs with labels 1..4, and noise sprinkled in, for the geometry cases.
mmdata::LabelVolume Blobs(int nx, int ny, int nz, std::uint64_t seed)
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(nx, ny, nz, 4, seed, 0, 2.5);
  const mmdata::LabelVolume noise = mmdata::RandomNoise(nx, ny, nz, 4, 0.03, seed + 1);
  for (std::size_t x = 0; x < v.Size(); ++x)
    if (noise.Labels[x])
      v.Labels[x] = noise.Labels[x];
  return v;
}
} // namespace

//------------------------------------------------------------------------------ ERROR cases
// ERROR: an image with points but no label array at all.
TEST(BadInput, NoArrays)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(4, 4, 4);
  ExpectErrorEverywhere(image, "no label array");
}

// ERROR: a label array that is neither the active scalars nor selected.
TEST(BadInput, NoScalars)
{
  mmdata::LabelVolume v = Blobs(6, 5, 4, 3);
  auto image = mmtest::MakeImage(v.Dims, ImageGeometry(), mmtest::MakeIntLabels(v), false);
  ExpectErrorEverywhere(image, "no label array");
}

// ERROR: float and double labels, integer-valued or not (README: float arrays are an error).
TEST(BadInput, FloatLabels)
{
  mmdata::LabelVolume v = Blobs(6, 5, 4, 4);
  {
    SCOPED_TRACE("float, integer values");
    std::vector<float> f = Map(v, std::vector<float>{ 0, 1, 2, 3, 4 });
    ExpectErrorEverywhere(
      mmtest::MakeImage(v.Dims, ImageGeometry(), Labels<vtkFloatArray>(f)), "integral");
  }
  {
    SCOPED_TRACE("double, integer values");
    std::vector<double> d = Map(v, std::vector<double>{ 0, 1, 2, 3, 4 });
    ExpectErrorEverywhere(
      mmtest::MakeImage(v.Dims, ImageGeometry(), Labels<vtkDoubleArray>(d)), "integral");
  }
  {
    SCOPED_TRACE("float, fractional values");
    std::vector<float> f = Map(v, std::vector<float>{ 0, 0.5f, 1.25f, 2.75f, -3.5f });
    ExpectErrorEverywhere(
      mmtest::MakeImage(v.Dims, ImageGeometry(), Labels<vtkFloatArray>(f)), "integral");
  }
  {
    SCOPED_TRACE("double, cell data, fractional values");
    ImageGeometry g;
    g.CellData = true;
    std::vector<double> d = Map(v, std::vector<double>{ 0, 1e-3, 7.5, 1e30, -2.5 });
    ExpectErrorEverywhere(mmtest::MakeImage(v.Dims, g, Labels<vtkDoubleArray>(d)), "integral");
  }
}

// ERROR: two-component labels.
TEST(BadInput, TwoComponentLabels)
{
  mmdata::LabelVolume v = Blobs(6, 5, 4, 5);
  std::vector<int> two;
  for (std::int32_t l : v.Labels)
    two.insert(two.end(), { l, 1 });
  ExpectErrorEverywhere(
    mmtest::MakeImage(v.Dims, ImageGeometry(), Labels<vtkIntArray>(two, 2)), "components");
}

// ERROR: a label array shorter than the image.
TEST(BadInput, LabelArrayOfWrongLength)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(5, 5, 5);
  image->GetPointData()->SetScalars(Labels<vtkIntArray>(std::vector<int>(100, 1)));
  ExpectErrorEverywhere(image, "values but the image has");
}

// ERROR: zero spacing (a degenerate voxel).
TEST(BadInput, ZeroSpacing)
{
  mmdata::LabelVolume v = Blobs(6, 5, 4, 6);
  ImageGeometry g;
  g.Spacing[1] = 0;
  ExpectErrorEverywhere(mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v)), "degenerate");
}

//------------------------------------------------------------------------------ CORRECT cases
// CORRECT: an image without points or arrays gives empty outputs and no error (README).
TEST(BadInput, EmptyImage)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  vtkNew<ErrorObserver> o;
  vtkNew<vtkNonManifoldCure> n;
  n->SetInputData(image);
  n->SetMinimumRegionSize(8);
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputConnection(n->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> f;
  f->SetInputConnection(p->GetOutputPort(0));
  vtkNew<vtkTinyRegionCure> t;
  t->SetInputData(image);
  vtkNew<vtkMultiMaterialMesh> m;
  m->SetInputData(image);
  for (vtkAlgorithm* a :
    { static_cast<vtkAlgorithm*>(n), static_cast<vtkAlgorithm*>(p), static_cast<vtkAlgorithm*>(f),
      static_cast<vtkAlgorithm*>(t), static_cast<vtkAlgorithm*>(m) })
  {
    Watch(a, o);
    a->Update();
  }
  EXPECT_EQ(o->Errors, 0) << o->ErrorText;
  EXPECT_EQ(t->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(n->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(p->GetOutput(0)->GetNumberOfBlocks(), 0u);
  EXPECT_EQ(f->GetOutput()->GetNumberOfBlocks(), 0u);
  EXPECT_EQ(m->GetOutput()->GetNumberOfBlocks(), 0u);
}

// CORRECT: negative labels (short), background 0: 4 blocks (-300, -1, 5, 127), and the same
// labels with BackgroundLabel -1: 4 blocks (-300, 0, 5, 127); -1 is then the outside's label.
TEST(BadInput, NegativeLabels)
{
  mmdata::LabelVolume v = Blobs(12, 10, 9, 7);
  const std::vector<short> values = { 0, -300, -1, 5, 127 };
  Correct s;
  s.Blocks = 4;
  ExpectCorrect(Image<vtkShortArray>(v, values, ImageGeometry()), ImageGeometry(), s);
  s.Background = -1;
  ExpectCorrect(Image<vtkShortArray>(v, values, ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: int64 labels above 2^31 and below -2^31, 4 blocks; uint64 labels up to 2^64 - 1,
// 4 blocks. Names and field data Label exact.
TEST(BadInput, LabelsAbove2To31)
{
  mmdata::LabelVolume v = Blobs(12, 10, 9, 8);
  Correct s;
  s.Blocks = 4;
  {
    SCOPED_TRACE("int64");
    const std::vector<std::int64_t> values = { 0, 2147483648LL, 2147483649LL, 1LL << 40,
      -(1LL << 40) - 3 };
    ExpectCorrect(Image<vtkTypeInt64Array>(v, values, ImageGeometry()), ImageGeometry(), s);
  }
  {
    SCOPED_TRACE("uint64");
    const std::vector<std::uint64_t> values = { 0, 4294967296ULL, 1ULL << 63, (1ULL << 63) + 12345,
      18446744073709551615ULL };
    ExpectCorrect(Image<vtkTypeUInt64Array>(v, values, ImageGeometry()), ImageGeometry(), s);
  }
}

// CORRECT: int64 / uint64 labels that differ only beyond double precision (2^53 and 2^53 + 1;
// 2^64 - 2 and 2^64 - 1): 2 blocks after the partition and after the flow. README: labels of
// any integral type, the exact label in field data "Label".
TEST(BadInput, AdjacentLabelsAbove2To53)
{
  mmdata::LabelVolume v(10, 6, 6, 0);
  for (int k = 1; k < 5; ++k)
    for (int j = 1; j < 5; ++j)
      for (int i = 1; i < 9; ++i)
        v.At(i, j, k) = i < 5 ? 1 : 2;
  Correct s;
  s.Blocks = 2;
  s.CuredBlocks = 2;
  s.SameLabelsAfterCure = true;
  {
    SCOPED_TRACE("int64 2^53, 2^53 + 1");
    const std::vector<std::int64_t> values = { 0, 1LL << 53, (1LL << 53) + 1 };
    ExpectCorrect(Image<vtkTypeInt64Array>(v, values, ImageGeometry()), ImageGeometry(), s);
  }
  {
    SCOPED_TRACE("uint64 2^64 - 2, 2^64 - 1");
    const std::vector<std::uint64_t> values = { 0, 18446744073709551614ULL,
      18446744073709551615ULL };
    ExpectCorrect(Image<vtkTypeUInt64Array>(v, values, ImageGeometry()), ImageGeometry(), s);
  }
}

// CORRECT: 3000 labels (unsigned short), each a 2x2x2 cube filling a 60x50x8 grid, no
// background voxel: 3000 blocks of 8 voxels before and after the cures (each label's only
// region is kept, nothing is non-manifold), volumes exact.
TEST(BadInput, ThreeThousandLabels)
{
  mmdata::LabelVolume v(60, 50, 8, 0);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 60; ++i)
        v.At(i, j, k) = 1 + (i / 2) + 30 * ((j / 2) + 25 * (k / 2));
  std::vector<unsigned short> values(3001);
  for (int l = 0; l <= 3000; ++l)
    values[l] = static_cast<unsigned short>(l == 0 ? 0 : 20 * l + 7);
  Correct s;
  s.Blocks = 3000;
  s.CuredBlocks = 3000;
  s.MinimumRegionSize = 64;
  s.Iterations = 2;
  s.SameLabelsAfterCure = true;
  ExpectCorrect(Image<vtkUnsignedShortArray>(v, values, ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: every voxel background: 0 blocks, the cures change nothing.
TEST(BadInput, AllBackground)
{
  mmdata::LabelVolume v(7, 6, 5, 0);
  Correct s;
  s.Blocks = 0;
  s.CuredBlocks = 0;
  s.SameLabelsAfterCure = true;
  ExpectCorrect(Image<vtkIntArray>(v, Identity(1), ImageGeometry()), ImageGeometry(), s);
  ImageGeometry g;
  g.CellData = true;
  s.CellData = true;
  ExpectCorrect(Image<vtkIntArray>(v, Identity(1), g), g, s);
}

// CORRECT: a one-voxel image: label 7 gives 1 block (a cube of 12 triangles, volume = the
// spacing product), as point data and as cell data; the background alone gives 0 blocks.
TEST(BadInput, OneVoxel)
{
  mmdata::LabelVolume v(1, 1, 1, 1);
  Correct s;
  s.Blocks = 1;
  s.CuredBlocks = 1;
  s.MinimumRegionSize = 64;
  s.SameLabelsAfterCure = true;
  ImageGeometry g;
  g.Spacing[0] = 0.5;
  g.Spacing[1] = 2;
  g.Spacing[2] = 3;
  g.Origin[0] = -7;
  ExpectCorrect(Image<vtkIntArray>(v, std::vector<int>{ 0, 7 }, g), g, s);
  g.CellData = true;
  s.CellData = true;
  ExpectCorrect(Image<vtkIntArray>(v, std::vector<int>{ 0, 7 }, g), g, s);
  {
    vtkNew<vtkMultiMaterialPartition> p;
    p->SetInputData(Image<vtkIntArray>(v, std::vector<int>{ 0, 7 }, ImageGeometry()));
    p->Update();
    ASSERT_EQ(p->GetOutput(0)->GetNumberOfBlocks(), 1u);
    EXPECT_EQ(vtkPolyData::SafeDownCast(p->GetOutput(0)->GetBlock(0))->GetNumberOfCells(), 12);
  }
  s = Correct();
  s.Blocks = 0;
  s.CuredBlocks = 0;
  ExpectCorrect(
    Image<vtkIntArray>(v, std::vector<int>{ 0, 0 }, ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: one-voxel-thick plates inside a 12^3 image: label 1 the plane k = 5, label 2 the
// plane j = 3 (where they cross, label 2): 2 blocks, manifold as given (no cure needed), so the
// cures change nothing with MinimumRegionSize 8.
TEST(BadInput, OneVoxelThickSlab)
{
  mmdata::LabelVolume v(12, 12, 12, 0);
  for (int k = 1; k < 11; ++k)
    for (int j = 1; j < 11; ++j)
      for (int i = 1; i < 11; ++i)
      {
        if (k == 5)
          v.At(i, j, k) = 1;
        if (j == 3)
          v.At(i, j, k) = 2;
      }
  Correct s;
  s.Blocks = 2;
  ExpectCorrect(Image<vtkIntArray>(v, Identity(3), ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: 2D images (one voxel thick: nz = 1, and ny = 1), random labels 1..4 on background;
// every voxel touches the image's outside. Blocks: one per label present (derived).
TEST(BadInput, TwoDimensionalImage)
{
  for (int axis : { 2, 1 })
  {
    SCOPED_TRACE(axis == 2 ? "16x12x1" : "16x1x12");
    mmdata::LabelVolume flat = Blobs(16, 12, 1, 9);
    mmdata::LabelVolume v = flat;
    if (axis == 1)
    {
      v = mmdata::LabelVolume(16, 1, 12, 0);
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 16; ++i)
          v.At(i, 0, j) = flat.At(i, j, 0);
    }
    Correct s;
    ExpectCorrect(Image<vtkIntArray>(v, Identity(5), ImageGeometry()), ImageGeometry(), s);
    ImageGeometry g;
    g.CellData = true;
    s.CellData = true;
    ExpectCorrect(Image<vtkIntArray>(v, Identity(5), g), g, s);
  }
}

// CORRECT: a 1x1x20 column, runs 0 1 1 2 2 2 0 3 3 3 3 1 0 0 2 2 2 2 2 2: 3 blocks (1, 2, 3) as
// given and after the cures, with MinimumRegionSize 1 (nothing changes: a column is manifold)
// and 3 (the lone 1 at k = 11 is absorbed, label 1 keeps its 2-voxel run, its largest).
TEST(BadInput, OneByOneByN)
{
  const int runs[20] = { 0, 1, 1, 2, 2, 2, 0, 3, 3, 3, 3, 1, 0, 0, 2, 2, 2, 2, 2, 2 };
  mmdata::LabelVolume v(1, 1, 20, 0);
  for (int k = 0; k < 20; ++k)
    v.At(0, 0, k) = runs[k];
  Correct s;
  s.Blocks = 3;
  s.MinimumRegionSize = 1;
  s.CuredBlocks = 3;
  s.SameLabelsAfterCure = true; // a column is manifold: nothing to cure with size 1
  ExpectCorrect(Image<vtkIntArray>(v, Identity(4), ImageGeometry()), ImageGeometry(), s);
  s = Correct();
  s.Blocks = 3;
  s.CuredBlocks = 3;
  s.MinimumRegionSize = 3;
  ExpectCorrect(Image<vtkIntArray>(v, Identity(4), ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: the shortest column with a middle material, 1x1x3 labels 1 2 3: 3 blocks, the middle
// one a cube whose 8 vertices all lie on junction curves (3 labels); volumes within 0.5 % after
// the flow like every other material (README: volumes kept per material to 1e-6).
TEST(BadInput, OneByOneByThreeLabels)
{
  mmdata::LabelVolume v(1, 1, 3, 0);
  for (int k = 0; k < 3; ++k)
    v.At(0, 0, k) = k + 1;
  Correct s;
  s.Blocks = 3;
  s.CuredBlocks = 3;
  s.MinimumRegionSize = 1;
  s.Iterations = 16;
  s.SameLabelsAfterCure = true;
  ExpectCorrect(Image<vtkIntArray>(v, Identity(4), ImageGeometry()), ImageGeometry(), s);
}

// CORRECT: non-unit and anisotropic spacing (0.5, 2, 3.25), an origin and an extent not at 0,
// point and cell labels: volumes are voxels x 3.25 exactly.
TEST(BadInput, AnisotropicSpacing)
{
  mmdata::LabelVolume v = Blobs(14, 11, 9, 10);
  for (bool cells : { false, true })
  {
    SCOPED_TRACE(cells ? "cell data" : "point data");
    ImageGeometry g;
    g.Spacing[0] = 0.5;
    g.Spacing[1] = 2.0;
    g.Spacing[2] = 3.25;
    g.Origin[0] = 100;
    g.Origin[1] = -20;
    g.Origin[2] = 0.125;
    g.ExtentStart[0] = -3;
    g.ExtentStart[2] = 7;
    g.CellData = cells;
    Correct s;
    s.CellData = cells;
    ExpectCorrect(Image<vtkIntArray>(v, Identity(5), g), g, s);
  }
  // Non-unit but isotropic: 1e-3 (micrometres in millimetres) and 1e3.
  for (double h : { 1e-3, 1e3 })
  {
    SCOPED_TRACE("spacing " + std::to_string(h));
    ImageGeometry g;
    g.Spacing[0] = g.Spacing[1] = g.Spacing[2] = h;
    Correct s;
    ExpectCorrect(Image<vtkIntArray>(v, Identity(5), g), g, s);
  }
}

// CORRECT: extreme anisotropy. libFuzzer found spacing (1, 1.8e28, 1.7e25) in a NIfTI header:
// the flow's intersection search sized its grid by the edge length alone and asked for 64 GB.
// The chain must give closed manifold meshes with kept volumes and report no intersection.
// (The test-side intersection and motion checks are sized for sane spacings: their grid of
// cubic cells of the voxel size would need 1e11 cells per triangle here.)
TEST(BadInput, ExtremeAnisotropicSpacing)
{
  ImageGeometry g;
  g.Spacing[0] = 1;
  g.Spacing[1] = 1.7718e28;
  g.Spacing[2] = 1.7260e25;
  vtkSmartPointer<vtkImageData> image = Image<vtkIntArray>(Blobs(10, 10, 10, 12), Identity(5), g);
  vtkNew<ErrorObserver> o;
  vtkNew<vtkNonManifoldCure> n;
  n->SetInputData(image);
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputConnection(n->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> f;
  f->SetInputConnection(p->GetOutputPort(0));
  for (vtkAlgorithm* a :
    { static_cast<vtkAlgorithm*>(n), static_cast<vtkAlgorithm*>(p), static_cast<vtkAlgorithm*>(f) })
    Watch(a, o);
  f->Update();
  EXPECT_EQ(o->Errors, 0) << o->ErrorText;
  EXPECT_EQ(o->Warnings, 0) << o->WarningText;
  const mmtest::ExpectedMaterials e =
    mmtest::ExpectedFromLabels(LabelArray(n->GetOutput(), false), mmtest::VoxelVolumeOf(g), "0");
  EXPECT_EQ(mmtest::CheckMaterials(p->GetOutput(0), e, 1e-9), std::vector<std::string>());
  EXPECT_EQ(mmtest::CheckMaterials(f->GetOutput(), e, 0.005), std::vector<std::string>());
  EXPECT_GT(f->GetOutput()->GetNumberOfBlocks(), 1u);
  EXPECT_EQ(f->GetNumberOfRemainingIntersections(), 0);
}

// CORRECT: a rotated direction matrix (0.7 rad about (1, 2, 3)) and a mirrored one (det -1),
// with anisotropic spacing: closed outward meshes, exact volumes.
TEST(BadInput, RotatedDirection)
{
  mmdata::LabelVolume v = Blobs(12, 10, 9, 11);
  for (bool mirror : { false, true })
  {
    SCOPED_TRACE(mirror ? "mirrored" : "rotated");
    ImageGeometry g;
    mmtest::RotationMatrix(1, 2, 3, 0.7, g.Direction);
    if (mirror)
      for (int r = 0; r < 3; ++r)
        g.Direction[3 * r] = -g.Direction[3 * r];
    g.Spacing[0] = 1.5;
    g.Spacing[2] = 0.75;
    g.Origin[1] = 40;
    Correct s;
    ExpectCorrect(Image<vtkIntArray>(v, Identity(5), g), g, s);
  }
}
