// SPDX-License-Identifier: BSD-3-Clause
// vtkTinyRegionCure and vtkNonManifoldCure on vtkImageData: every integral label type, point and
// cell labels, array selection, geometry kept, degenerate images, error paths, and the Brodmann
// atlas (the paper's Table 1) when /usr/share/mricron/templates/brodmann.nii.gz is present.
#include "Kernels/mmVoxelCures.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"
#include "vtkNonManifoldCure.h"
#include "vtkTinyRegionCure.h"

#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageAlgorithm.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkLongArray.h"
#include "vtkLongLongArray.h"
#include "vtkMatrix3x3.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkShortArray.h"
#include "vtkSignedCharArray.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedIntArray.h"
#include "vtkUnsignedLongArray.h"
#include "vtkUnsignedLongLongArray.h"
#include "vtkUnsignedShortArray.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLImageDataWriter.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <unistd.h>

namespace
{
enum class Which
{
  Tiny,        // vtkTinyRegionCure, MinimumRegionSize 8
  NonManifold, // vtkNonManifoldCure, no tiny-region cure
  Both         // vtkNonManifoldCure, MinimumRegionSize 8
};

const char* Name(Which w)
{
  return w == Which::Tiny ? "tiny" : (w == Which::NonManifold ? "nm" : "nm+tiny");
}

/// A cure filter configured for `w`, with an error observer on it and on its executive.
vtkSmartPointer<vtkImageAlgorithm> MakeFilter(Which w, mmtest::ErrorObserver* obs)
{
  vtkSmartPointer<vtkImageAlgorithm> f;
  if (w == Which::Tiny)
  {
    auto t = vtkSmartPointer<vtkTinyRegionCure>::New();
    t->SetMinimumRegionSize(8);
    f = t;
  }
  else
  {
    auto n = vtkSmartPointer<vtkNonManifoldCure>::New();
    n->SetMinimumRegionSize(w == Which::Both ? 8 : 1);
    f = n;
  }
  if (obs)
  {
    f->AddObserver(vtkCommand::ErrorEvent, obs);
    f->AddObserver(vtkCommand::WarningEvent, obs);
    f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, obs);
  }
  return f;
}

/// What the kernel gives on the compact ids (test-side compaction) of a label array.
std::vector<std::int32_t> KernelReference(
  const mmtest::CompactVolume& c, Which w, std::int32_t background)
{
  std::vector<std::int32_t> ids = c.Ids;
  mm::CureParameters p;
  p.CureTinyRegions = w != Which::NonManifold;
  p.CureNonManifold = w != Which::Tiny;
  p.Tiny.MinimumRegionSize = 8;
  const int numLabels = static_cast<int>(c.Names.size());
  const mm::CureResult r = mm::CureLabels(
    ids.data(), mm::Dims{ c.Dims[0], c.Dims[1], c.Dims[2] }, background, numLabels, p);
  EXPECT_TRUE(r.Error.empty()) << r.Error;
  return ids;
}

/// A test volume with tiny regions and non-manifold configurations, labels 0..3.
mmdata::LabelVolume TestVolume()
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(11, 9, 7, 3, 7, 0, 2.5);
  const mmdata::LabelVolume n = mmdata::RandomNoise(11, 9, 7, 3, 0.08, 8);
  for (std::size_t x = 0; x < v.Size(); ++x)
    if (n.Labels[x])
      v.Labels[x] = n.Labels[x];
  return v;
}

bool SameBytes(vtkDataArray* a, vtkDataArray* b)
{
  return a && b && a->GetDataType() == b->GetDataType() &&
    a->GetNumberOfTuples() == b->GetNumberOfTuples() &&
    a->GetNumberOfComponents() == b->GetNumberOfComponents() &&
    std::memcmp(a->GetVoidPointer(0), b->GetVoidPointer(0),
      static_cast<std::size_t>(a->GetDataSize()) * a->GetDataTypeSize()) == 0;
}

vtkSmartPointer<vtkDataArray> DeepCopyOf(vtkDataArray* a)
{
  auto c = vtkSmartPointer<vtkDataArray>::Take(a->NewInstance());
  c->DeepCopy(a);
  return c;
}

void ExpectSameGeometry(vtkImageData* in, vtkImageData* out)
{
  int e0[6], e1[6];
  in->GetExtent(e0);
  out->GetExtent(e1);
  for (int a = 0; a < 6; ++a)
    EXPECT_EQ(e0[a], e1[a]);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_EQ(in->GetSpacing()[a], out->GetSpacing()[a]);
    EXPECT_EQ(in->GetOrigin()[a], out->GetOrigin()[a]);
  }
  for (int a = 0; a < 9; ++a)
    EXPECT_EQ(in->GetDirectionMatrix()->GetData()[a], out->GetDirectionMatrix()->GetData()[a]);
}

/// Run one filter on an image whose labels are `volume` mapped to type T, and compare with the
/// kernel, the checker and the invariants of the output.
template <typename T>
void CheckType(int vtkType, Which w, bool cellData, const mmtest::ImageGeometry& geometry)
{
  SCOPED_TRACE(std::string("type ") + vtkImageScalarTypeNameMacro(vtkType) + ", " + Name(w) +
    (cellData ? ", cell data" : ", point data"));
  const mmdata::LabelVolume volume = TestVolume();
  int zero = 0;
  const std::vector<T> spread = mmtest::SpreadValues<T>(4, zero);
  // Volume label 0 (background) -> 0; labels 1..3 -> the other values, ascending.
  std::vector<T> values;
  values.push_back(spread[zero]);
  for (int l = 0; l < 4; ++l)
    if (l != zero)
      values.push_back(spread[l]);
  auto labels = mmtest::MakeTypedLabels<T>(vtkType, volume, values, "labels");
  mmtest::ImageGeometry g = geometry;
  g.CellData = cellData;
  auto image = mmtest::MakeImage(volume.Dims, g, labels);
  // Another array on the same attributes and one on the other attributes: left alone.
  vtkNew<vtkFloatArray> other;
  other->SetName("other");
  other->SetNumberOfTuples(static_cast<vtkIdType>(volume.Size()));
  for (vtkIdType v = 0; v < other->GetNumberOfTuples(); ++v)
    other->SetValue(v, 0.5f * static_cast<float>(v));
  (cellData ? static_cast<vtkDataSetAttributes*>(image->GetCellData())
            : static_cast<vtkDataSetAttributes*>(image->GetPointData()))
    ->AddArray(other);
  vtkNew<vtkIntArray> elsewhere;
  elsewhere->SetName("elsewhere");
  elsewhere->SetNumberOfTuples(cellData ? image->GetNumberOfPoints() : image->GetNumberOfCells());
  elsewhere->FillValue(42);
  (cellData ? static_cast<vtkDataSetAttributes*>(image->GetPointData())
            : static_cast<vtkDataSetAttributes*>(image->GetCellData()))
    ->AddArray(elsewhere);
  const auto original = DeepCopyOf(labels);

  vtkNew<mmtest::ErrorObserver> obs;
  auto filter = MakeFilter(w, obs);
  filter->SetInputData(image);
  if (cellData)
    filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "labels");
  ASSERT_EQ(filter->GetExecutive()->Update(), 1);
  EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
  EXPECT_EQ(obs->Warnings, 0) << obs->WarningText;
  vtkImageData* out = vtkImageData::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  ExpectSameGeometry(image, out);
  vtkDataSetAttributes* attributes = cellData
    ? static_cast<vtkDataSetAttributes*>(out->GetCellData())
    : static_cast<vtkDataSetAttributes*>(out->GetPointData());
  vtkDataArray* cured = attributes->GetArray("labels");
  ASSERT_NE(cured, nullptr);
  EXPECT_EQ(cured->GetDataType(), vtkType);
  EXPECT_EQ(cured->GetNumberOfComponents(), 1);
  EXPECT_EQ(attributes->GetScalars(), cured); // it was the active scalars, it still is
  EXPECT_TRUE(SameBytes(labels, original)) << "the input was modified";
  EXPECT_TRUE(SameBytes(attributes->GetArray("other"), other));
  vtkDataSetAttributes* otherAttributes = cellData
    ? static_cast<vtkDataSetAttributes*>(out->GetPointData())
    : static_cast<vtkDataSetAttributes*>(out->GetCellData());
  EXPECT_TRUE(SameBytes(otherAttributes->GetArray("elsewhere"), elsewhere));
  EXPECT_EQ(attributes->GetNumberOfArrays(), 2);
  EXPECT_EQ(otherAttributes->GetNumberOfArrays(), 1);

  // Same as the kernel on the test-side compact ids, value for value.
  mmtest::CompactVolume in;
  ASSERT_TRUE(mmtest::ToCompactVolume(labels, volume.Dims, in));
  ASSERT_EQ(in.Names.size(), 4u);
  const std::vector<std::int32_t> reference = KernelReference(in, w, in.Background);
  const T* o = static_cast<const T*>(cured->GetVoidPointer(0));
  std::vector<T> distinct(values);
  std::sort(distinct.begin(), distinct.end());
  std::size_t mismatches = 0;
  for (std::size_t v = 0; v < reference.size(); ++v)
    mismatches += o[v] != distinct[reference[v]];
  EXPECT_EQ(mismatches, 0u);
  // Checker on the output.
  mmtest::CompactVolume c;
  ASSERT_TRUE(mmtest::ToCompactVolume(cured, volume.Dims, c));
  if (w != Which::Tiny)
  {
    const mmcheck::VoxelSurfaceReport r =
      mmcheck::CheckVoxelSurfaces(c.Ids.data(), c.Dims, c.Background);
    EXPECT_TRUE(r.Ok());
    EXPECT_TRUE(r.BadVertices.empty());
    EXPECT_TRUE(r.BadEdges.empty());
  }
  if (w != Which::NonManifold)
  {
    EXPECT_EQ(mmtest::CheckMinimumRegionSize(c.Ids.data(), c.Dims, 8, true, c.Background), "");
  }
  // Statistics as field data.
  vtkFieldData* fd = out->GetFieldData();
  if (w != Which::NonManifold)
  {
    vtkDataArray* thr = fd->GetArray("TinyRegionThreshold");
    ASSERT_NE(thr, nullptr);
    EXPECT_EQ(thr->GetTuple1(0), 2);
    vtkDataArray* regions = fd->GetArray("TinyRegionRegions");
    ASSERT_NE(regions, nullptr);
    EXPECT_EQ(
      regions->GetTuple1(0), static_cast<double>(mmtest::Regions6(in.Ids.data(), in.Dims).size()));
  }
  if (w != Which::Tiny)
  {
    vtkDataArray* nv = fd->GetArray("NonManifoldNonManifoldVertices");
    vtkDataArray* ne = fd->GetArray("NonManifoldNonManifoldEdges");
    ASSERT_NE(nv, nullptr);
    ASSERT_NE(ne, nullptr);
    const vtkIdType last = nv->GetNumberOfTuples() - 1;
    EXPECT_EQ(nv->GetTuple1(last), 0);
    EXPECT_EQ(ne->GetTuple1(last), 0);
    if (w == Which::NonManifold)
    {
      // The first loop sees the input's non-manifold elements, as the checker counts them.
      const mmcheck::VoxelSurfaceReport r0 =
        mmcheck::CheckVoxelSurfaces(in.Ids.data(), in.Dims, in.Background);
      EXPECT_EQ(nv->GetTuple1(0), static_cast<double>(r0.BadVertices.size()));
      EXPECT_EQ(ne->GetTuple1(0), static_cast<double>(r0.BadEdges.size()));
      auto* nm = vtkNonManifoldCure::SafeDownCast(filter);
      EXPECT_EQ(nm->GetInitialNonManifoldVertices(), static_cast<vtkIdType>(r0.BadVertices.size()));
      EXPECT_EQ(nm->GetInitialNonManifoldEdges(), static_cast<vtkIdType>(r0.BadEdges.size()));
      EXPECT_GT(r0.BadVertices.size(), 0u); // the test volume does need the cure
    }
  }
  std::size_t changed = 0;
  for (std::size_t v = 0; v < reference.size(); ++v)
    changed += reference[v] != in.Ids[v];
  EXPECT_GT(changed, 0u);
  if (auto* t = vtkTinyRegionCure::SafeDownCast(filter))
  {
    EXPECT_EQ(t->GetNumberOfVoxelsRelabelled(), static_cast<vtkIdType>(changed));
  }
  if (auto* n = vtkNonManifoldCure::SafeDownCast(filter))
  {
    EXPECT_EQ(n->GetNumberOfVoxelsRelabelled(), static_cast<vtkIdType>(changed));
  }
}

template <typename T>
void CheckTypeAllModes(int vtkType)
{
  mmtest::ImageGeometry g;
  for (const Which w : { Which::Tiny, Which::NonManifold, Which::Both })
    for (const bool cell : { false, true })
      CheckType<T>(vtkType, w, cell, g);
}

mmtest::ImageGeometry SkewGeometry(bool mirror)
{
  mmtest::ImageGeometry g;
  g.Spacing[0] = 0.5;
  g.Spacing[1] = 1.25;
  g.Spacing[2] = 2.0;
  g.Origin[0] = -3.7;
  g.Origin[1] = 12.1;
  g.Origin[2] = 100.3;
  g.ExtentStart[0] = 3;
  g.ExtentStart[1] = -2;
  g.ExtentStart[2] = 1;
  mmtest::RotationMatrix(1, 2, 3, 0.7, g.Direction);
  if (mirror)
    for (int r = 0; r < 3; ++r)
      g.Direction[3 * r + 1] = -g.Direction[3 * r + 1];
  return g;
}

/// Run a filter expecting an error; returns the observer's text.
std::string ExpectError(
  Which w, vtkImageData* image, const std::function<void(vtkImageAlgorithm*)>& setup = {})
{
  vtkNew<mmtest::ErrorObserver> obs;
  auto filter = MakeFilter(w, obs);
  filter->SetInputData(image);
  if (setup)
    setup(filter);
  EXPECT_EQ(filter->GetExecutive()->Update(), 0);
  EXPECT_GT(obs->Errors, 0);
  return obs->ErrorText;
}

std::string BrodmannPath()
{
  return std::string(MM_ATLAS_DIR) + "/brodmann.nii.gz";
}

bool Exists(const std::string& path)
{
  return std::ifstream(path).good();
}
} // namespace

//------------------------------------------------------------------------------ types
TEST(CureFilters, Char)
{
  CheckTypeAllModes<char>(VTK_CHAR);
}
TEST(CureFilters, SignedChar)
{
  CheckTypeAllModes<signed char>(VTK_SIGNED_CHAR);
}
TEST(CureFilters, UnsignedChar)
{
  CheckTypeAllModes<unsigned char>(VTK_UNSIGNED_CHAR);
}
TEST(CureFilters, Short)
{
  CheckTypeAllModes<short>(VTK_SHORT);
}
TEST(CureFilters, UnsignedShort)
{
  CheckTypeAllModes<unsigned short>(VTK_UNSIGNED_SHORT);
}
TEST(CureFilters, Int)
{
  CheckTypeAllModes<int>(VTK_INT);
}
TEST(CureFilters, UnsignedInt)
{
  CheckTypeAllModes<unsigned int>(VTK_UNSIGNED_INT);
}
TEST(CureFilters, Long)
{
  CheckTypeAllModes<long>(VTK_LONG);
}
TEST(CureFilters, UnsignedLong)
{
  CheckTypeAllModes<unsigned long>(VTK_UNSIGNED_LONG);
}
TEST(CureFilters, LongLong)
{
  CheckTypeAllModes<long long>(VTK_LONG_LONG);
}
TEST(CureFilters, UnsignedLongLong)
{
  CheckTypeAllModes<unsigned long long>(VTK_UNSIGNED_LONG_LONG);
}
TEST(CureFilters, IdType)
{
  CheckTypeAllModes<vtkIdType>(VTK_ID_TYPE);
}

//------------------------------------------------------------------------------ geometry
TEST(CureFilters, SpacingOriginDirectionExtentKept)
{
  for (const bool mirror : { false, true })
    for (const Which w : { Which::Tiny, Which::Both })
      for (const bool cell : { false, true })
        CheckType<short>(VTK_SHORT, w, cell, SkewGeometry(mirror));
}

TEST(CureFilters, SelectArrayByNameAndFallbacks)
{
  const mmdata::LabelVolume v = TestVolume();
  // Active point scalars are a float image; the labels are a named, non-active int array.
  for (const bool cell : { false, true })
  {
    mmtest::ImageGeometry g;
    g.CellData = cell;
    auto labels = mmtest::MakeIntLabels(v, "labels");
    vtkNew<vtkFloatArray> intensity;
    intensity->SetName("intensity");
    intensity->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
    intensity->FillValue(1.5f);
    auto image = mmtest::MakeImage(v.Dims, g, intensity);
    (cell ? static_cast<vtkDataSetAttributes*>(image->GetCellData())
          : static_cast<vtkDataSetAttributes*>(image->GetPointData()))
      ->AddArray(labels);
    vtkNew<mmtest::ErrorObserver> obs;
    auto f = MakeFilter(Which::NonManifold, obs);
    f->SetInputData(image);
    f->SetInputArrayToProcess(0, 0, 0,
      cell ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS,
      "labels");
    ASSERT_EQ(f->GetExecutive()->Update(), 1) << obs->ErrorText;
    vtkImageData* out = vtkImageData::SafeDownCast(f->GetOutputDataObject(0));
    vtkDataSetAttributes* a = cell ? static_cast<vtkDataSetAttributes*>(out->GetCellData())
                                   : static_cast<vtkDataSetAttributes*>(out->GetPointData());
    ASSERT_NE(a->GetArray("labels"), nullptr);
    EXPECT_EQ(a->GetScalars(), a->GetArray("intensity")); // still the active scalars
    EXPECT_TRUE(SameBytes(a->GetArray("intensity"), intensity));
    mmtest::CompactVolume in, c;
    ASSERT_TRUE(mmtest::ToCompactVolume(labels, v.Dims, in));
    ASSERT_TRUE(mmtest::ToCompactVolume(a->GetArray("labels"), v.Dims, c));
    EXPECT_EQ(c.Ids, KernelReference(in, Which::NonManifold, in.Background));
    EXPECT_NE(c.Ids, in.Ids);
  }
  // No point scalars: the active cell scalars are used without any selection.
  {
    mmtest::ImageGeometry g;
    g.CellData = true;
    auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v, "cells"));
    auto f = MakeFilter(Which::NonManifold, nullptr);
    f->SetInputData(image);
    ASSERT_EQ(f->GetExecutive()->Update(), 1);
    vtkImageData* out = vtkImageData::SafeDownCast(f->GetOutputDataObject(0));
    mmtest::CompactVolume in, c;
    ASSERT_TRUE(mmtest::ToCompactVolume(image->GetCellData()->GetScalars(), v.Dims, in));
    ASSERT_TRUE(mmtest::ToCompactVolume(out->GetCellData()->GetArray("cells"), v.Dims, c));
    EXPECT_EQ(c.Ids, KernelReference(in, Which::NonManifold, in.Background));
  }
}

TEST(CureFilters, BackgroundLabel)
{
  // Background 2: the outside is label 2 for the non-manifold cure.
  const mmdata::LabelVolume v = TestVolume();
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
  vtkNew<vtkNonManifoldCure> f;
  f->SetBackgroundLabel(2);
  f->SetInputData(image);
  ASSERT_EQ(f->GetExecutive()->Update(), 1);
  mmtest::CompactVolume in, c;
  ASSERT_TRUE(mmtest::ToCompactVolume(image->GetPointData()->GetScalars(), v.Dims, in));
  ASSERT_TRUE(mmtest::ToCompactVolume(f->GetOutput()->GetPointData()->GetScalars(), v.Dims, c));
  EXPECT_EQ(c.Ids, KernelReference(in, Which::NonManifold, 2));
  const mmcheck::VoxelSurfaceReport r = mmcheck::CheckVoxelSurfaces(c.Ids.data(), c.Dims, 2);
  EXPECT_TRUE(r.Ok());
  // A background that the label type cannot hold is an error.
  std::vector<unsigned char> values = { 0, 1, 2, 3 };
  auto uc = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(),
    mmtest::MakeTypedLabels<unsigned char>(VTK_UNSIGNED_CHAR, v, values, "labels"));
  const std::string e = ExpectError(Which::NonManifold, uc,
    [](vtkImageAlgorithm* a) { vtkNonManifoldCure::SafeDownCast(a)->SetBackgroundLabel(-1); });
  EXPECT_NE(e.find("BackgroundLabel"), std::string::npos) << e;
}

TEST(CureFilters, KeepLargestRegionOff)
{
  // Labels 1 and 2 have only small regions; without KeepLargestRegion they disappear.
  mmdata::LabelVolume v(6, 6, 6);
  v.At(1, 1, 1) = 1;
  v.At(4, 4, 4) = 2;
  v.At(4, 4, 3) = 2;
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
  for (const bool keep : { true, false })
  {
    vtkNew<vtkTinyRegionCure> f;
    f->SetMinimumRegionSize(3);
    f->SetKeepLargestRegion(keep);
    f->SetInputData(image);
    ASSERT_EQ(f->GetExecutive()->Update(), 1);
    vtkDataArray* out = f->GetOutput()->GetPointData()->GetScalars();
    int ones = 0, twos = 0;
    for (vtkIdType p = 0; p < out->GetNumberOfTuples(); ++p)
    {
      ones += out->GetTuple1(p) == 1;
      twos += out->GetTuple1(p) == 2;
    }
    EXPECT_EQ(ones, keep ? 1 : 0);
    EXPECT_EQ(twos, keep ? 2 : 0);
    EXPECT_EQ(f->GetNumberOfVoxelsRelabelled(), keep ? 0 : 3);
    EXPECT_EQ(f->GetNumberOfRegions(), keep ? 3 : 1);
    vtkTable* t = f->GetLoopStatistics();
    ASSERT_EQ(t->GetNumberOfRows(), 2); // thresholds 2, 3
    EXPECT_EQ(t->GetValueByName(0, "Threshold").ToInt(), 2);
    EXPECT_EQ(t->GetValueByName(1, "Threshold").ToInt(), 3);
    EXPECT_EQ(t->GetValueByName(0, "Regions").ToInt(), 3);
    EXPECT_EQ(t->GetValueByName(0, "RegionsRemoved").ToInt(), keep ? 0 : 1);
    EXPECT_EQ(t->GetValueByName(1, "RegionsRemoved").ToInt(), keep ? 0 : 1);
    EXPECT_EQ(t->GetValueByName(1, "VoxelsRelabelled").ToInt(), keep ? 0 : 2);
  }
}

//------------------------------------------------------------------------------ degenerate
TEST(CureFilters, AllBackground)
{
  mmdata::LabelVolume v(5, 4, 3);
  for (const bool cell : { false, true })
    for (const Which w : { Which::Tiny, Which::NonManifold, Which::Both })
    {
      mmtest::ImageGeometry g;
      g.CellData = cell;
      auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
      vtkNew<mmtest::ErrorObserver> obs;
      auto f = MakeFilter(w, obs);
      f->SetInputData(image);
      ASSERT_EQ(f->GetExecutive()->Update(), 1);
      EXPECT_EQ(obs->Errors + obs->Warnings, 0);
      vtkImageData* out = vtkImageData::SafeDownCast(f->GetOutputDataObject(0));
      vtkDataArray* a = cell ? out->GetCellData()->GetScalars() : out->GetPointData()->GetScalars();
      ASSERT_NE(a, nullptr);
      EXPECT_EQ(a->GetNumberOfTuples(), 60);
      EXPECT_EQ(a->GetRange()[0], 0);
      EXPECT_EQ(a->GetRange()[1], 0);
      if (auto* n = vtkNonManifoldCure::SafeDownCast(f))
      {
        EXPECT_EQ(n->GetNumberOfVoxelsRelabelled(), 0);
        EXPECT_EQ(n->GetInitialNonManifoldVertices(), 0);
        EXPECT_EQ(n->GetNonManifoldStatistics()->GetNumberOfRows(), 1);
      }
      if (auto* t = vtkTinyRegionCure::SafeDownCast(f))
      {
        EXPECT_EQ(t->GetNumberOfRegions(), 1);
        EXPECT_EQ(t->GetNumberOfVoxelsRelabelled(), 0);
      }
    }
}

TEST(CureFilters, OneVoxel)
{
  for (const int label : { 0, 5 })
    for (const bool cell : { false, true })
      for (const Which w : { Which::Tiny, Which::NonManifold, Which::Both })
      {
        mmdata::LabelVolume v(1, 1, 1, label);
        mmtest::ImageGeometry g;
        g.CellData = cell;
        auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v));
        EXPECT_EQ(cell ? image->GetNumberOfCells() : image->GetNumberOfPoints(), 1);
        vtkNew<mmtest::ErrorObserver> obs;
        auto f = MakeFilter(w, obs);
        f->SetInputData(image);
        ASSERT_EQ(f->GetExecutive()->Update(), 1) << obs->ErrorText;
        EXPECT_EQ(obs->Errors, 0);
        vtkImageData* out = vtkImageData::SafeDownCast(f->GetOutputDataObject(0));
        vtkDataArray* a =
          cell ? out->GetCellData()->GetScalars() : out->GetPointData()->GetScalars();
        ASSERT_NE(a, nullptr);
        ASSERT_EQ(a->GetNumberOfTuples(), 1);
        EXPECT_EQ(a->GetTuple1(0), label);
      }
}

TEST(CureFilters, EmptyImage)
{
  vtkNew<vtkImageData> image; // no points at all
  for (const Which w : { Which::Tiny, Which::NonManifold })
  {
    vtkNew<mmtest::ErrorObserver> obs;
    auto f = MakeFilter(w, obs);
    f->SetInputData(image);
    EXPECT_EQ(f->GetExecutive()->Update(), 1) << obs->ErrorText;
    EXPECT_EQ(obs->Errors, 0);
  }
}

//------------------------------------------------------------------------------ errors
TEST(CureFilters, FloatLabelsAreAnError)
{
  const mmdata::LabelVolume v = TestVolume();
  vtkNew<vtkFloatArray> f;
  f->SetName("labels");
  f->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
  for (std::size_t p = 0; p < v.Size(); ++p)
    f->SetValue(static_cast<vtkIdType>(p), static_cast<float>(v.Labels[p]));
  for (const Which w : { Which::Tiny, Which::NonManifold })
  {
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), f);
    const std::string e = ExpectError(w, image);
    EXPECT_NE(e.find("integral"), std::string::npos) << e;
  }
}

TEST(CureFilters, TwoComponentsAreAnError)
{
  const mmdata::LabelVolume v = TestVolume();
  vtkNew<vtkIntArray> a;
  a->SetName("labels");
  a->SetNumberOfComponents(2);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
  a->FillValue(1);
  for (const Which w : { Which::Tiny, Which::NonManifold })
  {
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), a);
    const std::string e = ExpectError(w, image);
    EXPECT_NE(e.find("components"), std::string::npos) << e;
  }
}

TEST(CureFilters, MissingScalarsAreAnError)
{
  const mmdata::LabelVolume v = TestVolume();
  for (const Which w : { Which::Tiny, Which::NonManifold })
  {
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), nullptr);
    const std::string e = ExpectError(w, image);
    EXPECT_NE(e.find("no label array"), std::string::npos) << e;
  }
}

// Issue 16 item 6: a selection that names no label array of the input (ParaView's stale
// property defaults 'GlobalIds' and ROWS 'BoundaryEdges', a float array) falls back to the obvious
// label array and says so in a warning: the active integral scalars, else the only integral array.
// Without such an array it stays an error: nothing is cured silently.
TEST(CureFilters, MissingNamedArrayFallsBackWithAWarning)
{
  const mmdata::LabelVolume v = TestVolume();
  vtkNew<vtkFloatArray> intensity;
  intensity->SetName("intensity");
  intensity->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
  intensity->FillValue(1.5f);
  for (const Which w : { Which::Tiny, Which::NonManifold })
  {
    for (const bool active : { true, false })
    {
      SCOPED_TRACE(active);
      // active: the labels are the active scalars; else the float array is, and the labels are
      // the only integral array.
      auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(),
        active ? mmtest::MakeIntLabels(v, "labels") : vtkSmartPointer<vtkDataArray>(intensity));
      image->GetPointData()->AddArray(
        active ? vtkSmartPointer<vtkDataArray>(intensity) : mmtest::MakeIntLabels(v, "labels"));
      // (ROWS 'BoundaryEdges': the stale default pvpython gives a filter made after a table
      // filter; VTK itself raises an error if such a selection reaches GetInputArrayToProcess.)
      const std::pair<int, const char*> selections[] = { { vtkDataObject::FIELD_ASSOCIATION_POINTS,
                                                           "GlobalIds" },
        { vtkDataObject::FIELD_ASSOCIATION_POINTS, "intensity" },
        { vtkDataObject::FIELD_ASSOCIATION_ROWS, "BoundaryEdges" } };
      for (const auto& selection : selections)
      {
        const char* name = selection.second;
        SCOPED_TRACE(name);
        vtkNew<mmtest::ErrorObserver> obs;
        auto f = MakeFilter(w, obs);
        f->SetInputData(image);
        f->SetInputArrayToProcess(0, 0, 0, selection.first, name);
        ASSERT_EQ(f->GetExecutive()->Update(), 1) << obs->ErrorText;
        EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
        EXPECT_EQ(obs->Warnings, 1) << obs->WarningText;
        EXPECT_NE(obs->WarningText.find(std::string("'") + name + "'"), std::string::npos)
          << obs->WarningText;
        EXPECT_NE(obs->WarningText.find(active ? "using 'labels' (the active point scalars)"
                                               : "using 'labels' (the only integral point array)"),
          std::string::npos)
          << obs->WarningText;
        vtkImageData* out = vtkImageData::SafeDownCast(f->GetOutputDataObject(0));
        mmtest::CompactVolume in, c;
        ASSERT_TRUE(mmtest::ToCompactVolume(image->GetPointData()->GetArray("labels"), v.Dims, in));
        ASSERT_TRUE(mmtest::ToCompactVolume(out->GetPointData()->GetArray("labels"), v.Dims, c));
        EXPECT_EQ(c.Ids, KernelReference(in, w, in.Background));
      }
    }
    // Two integral arrays, neither active: which one is meant is not obvious, so an error.
    auto two = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), intensity);
    two->GetPointData()->AddArray(mmtest::MakeIntLabels(v, "a"));
    two->GetPointData()->AddArray(mmtest::MakeIntLabels(v, "b"));
    const std::string e = ExpectError(w, two,
      [](vtkImageAlgorithm* f)
      { f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "nope"); });
    EXPECT_NE(e.find("no label array named 'nope'"), std::string::npos) << e;
  }
}

TEST(CureFilters, ErrorThenRecovery)
{
  // After an error the same filter works again once the input is fixed.
  const mmdata::LabelVolume v = TestVolume();
  vtkNew<vtkFloatArray> bad;
  bad->SetNumberOfTuples(static_cast<vtkIdType>(v.Size()));
  bad->FillValue(1.0f);
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), bad);
  vtkNew<mmtest::ErrorObserver> obs;
  auto f = MakeFilter(Which::Both, obs);
  f->SetInputData(image);
  EXPECT_EQ(f->GetExecutive()->Update(), 0);
  EXPECT_GT(obs->Errors, 0);
  obs->Clear();
  image->GetPointData()->SetScalars(mmtest::MakeIntLabels(v));
  EXPECT_EQ(f->GetExecutive()->Update(), 1);
  EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
}

TEST(CureFilters, MaximumLoopsReachedIsAnError)
{
  const mmdata::LabelVolume v = mmdata::Checkerboard(8, 2, 2); // non-manifold everywhere
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
  const std::string e = ExpectError(Which::NonManifold, image,
    [](vtkImageAlgorithm* f) { vtkNonManifoldCure::SafeDownCast(f)->SetMaximumLoops(1); });
  EXPECT_NE(e.find("did not converge"), std::string::npos) << e;
}

//------------------------------------------------------------------------------ progress, abort
using mmtest::ProgressRecorder;

TEST(CureFilters, ProgressAndAbort)
{
  const mmdata::LabelVolume v = mmdata::Checkerboard(12, 1, 3);
  for (const Which w : { Which::Tiny, Which::NonManifold, Which::Both })
  {
    SCOPED_TRACE(Name(w));
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v));
    vtkNew<ProgressRecorder> progress;
    auto f = MakeFilter(w, nullptr);
    f->AddObserver(vtkCommand::ProgressEvent, progress);
    f->SetInputData(image);
    ASSERT_EQ(f->GetExecutive()->Update(), 1);
    ASSERT_GE(progress->Values.size(), 2u);
    EXPECT_EQ(progress->Values.back(), 1.0);
    for (std::size_t i = 0; i < progress->Values.size(); ++i)
    {
      EXPECT_GE(progress->Values[i], 0.0);
      EXPECT_LE(progress->Values[i], 1.0);
      if (i > 0)
      {
        EXPECT_GE(progress->Values[i], progress->Values[i - 1]) << "progress goes back at " << i;
      }
    }
    // Abort at the second report: an empty output, no error, no crash.
    vtkNew<ProgressRecorder> aborter;
    aborter->AbortAfter = 1;
    vtkNew<mmtest::ErrorObserver> obs;
    auto g = MakeFilter(w, obs);
    g->AddObserver(vtkCommand::ProgressEvent, aborter);
    g->SetInputData(image);
    g->GetExecutive()->Update();
    EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
    vtkImageData* out = vtkImageData::SafeDownCast(g->GetOutputDataObject(0));
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->GetNumberOfPoints(), 0);
  }
}

//------------------------------------------------------------------------------ Brodmann
TEST(CureFilters, BrodmannTable1)
{
  const std::string path = BrodmannPath();
  if (!Exists(path))
    GTEST_SKIP() << path << " not found (Debian package mricron-data)";
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], 181);
  ASSERT_EQ(dims[1], 217);
  ASSERT_EQ(dims[2], 181);
  vtkDataArray* input = image->GetPointData()->GetScalars();
  ASSERT_NE(input, nullptr);
  mmtest::CompactVolume in;
  ASSERT_TRUE(mmtest::ToCompactVolume(input, dims, in));
  EXPECT_EQ(in.Names.size(), 42u); // background + 41 areas

  const auto t0 = std::chrono::steady_clock::now();
  vtkNew<mmtest::ErrorObserver> obs;
  vtkNew<vtkNonManifoldCure> cure;
  cure->AddObserver(vtkCommand::ErrorEvent, obs);
  cure->SetMinimumRegionSize(64);
  cure->SetInputConnection(reader->GetOutputPort());
  ASSERT_EQ(cure->GetExecutive()->Update(), 1) << obs->ErrorText;
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  vtkTable* tiny = cure->GetTinyRegionStatistics();
  vtkTable* nm = cure->GetNonManifoldStatistics();
  ASSERT_GT(tiny->GetNumberOfRows(), 0);
  ASSERT_GT(nm->GetNumberOfRows(), 0);
  // The paper's Table 1 starts with 993 components.
  EXPECT_EQ(tiny->GetValueByName(0, "Regions").ToInt(), 993);
  EXPECT_EQ(mmtest::Regions6(in.Ids.data(), dims).size(), 993u);
  std::cout << "Brodmann, MinimumRegionSize 64: " << cure->GetNumberOfIterations()
            << " iterations, " << cure->GetNumberOfVoxelsRelabelled() << " voxels relabelled, "
            << seconds
            << " s\nTiny-region loops (Iteration Loop Threshold Regions RegionsRemoved "
               "VoxelsRelabelled):\n";
  for (vtkIdType r = 0; r < tiny->GetNumberOfRows(); ++r)
  {
    for (vtkIdType c = 0; c < tiny->GetNumberOfColumns(); ++c)
      std::cout << std::setw(8) << tiny->GetValue(r, c).ToString();
    std::cout << "\n";
  }
  std::cout << "Non-manifold loops (Iteration Loop Vertices Edges VoxelsRelabelled):\n";
  for (vtkIdType r = 0; r < nm->GetNumberOfRows(); ++r)
  {
    for (vtkIdType c = 0; c < nm->GetNumberOfColumns(); ++c)
      std::cout << std::setw(8) << nm->GetValue(r, c).ToString();
    std::cout << "\n";
  }
  EXPECT_EQ(nm->GetValueByName(nm->GetNumberOfRows() - 1, "NonManifoldVertices").ToInt(), 0);
  EXPECT_EQ(nm->GetValueByName(nm->GetNumberOfRows() - 1, "NonManifoldEdges").ToInt(), 0);

  // The result, by the checker: every label's voxel surface is a closed 2-manifold.
  mmtest::CompactVolume out;
  ASSERT_TRUE(mmtest::ToCompactVolume(cure->GetOutput()->GetPointData()->GetScalars(), dims, out));
  const mmcheck::VoxelSurfaceReport r =
    mmcheck::CheckVoxelSurfaces(out.Ids.data(), dims, out.Background);
  EXPECT_EQ(r.BadVertices.size(), 0u);
  EXPECT_EQ(r.BadEdges.size(), 0u);
  EXPECT_TRUE(r.Ok());
  EXPECT_EQ(mmtest::CheckMinimumRegionSize(out.Ids.data(), dims, 64, true, out.Background), "");
  EXPECT_EQ(out.Names, in.Names); // no area disappears

  // The first non-manifold loop counts what the first tiny-region cure left: the checker agrees.
  vtkNew<vtkTinyRegionCure> tinyOnly;
  tinyOnly->SetMinimumRegionSize(64);
  tinyOnly->SetInputConnection(reader->GetOutputPort());
  tinyOnly->Update();
  mmtest::CompactVolume afterTiny;
  ASSERT_TRUE(
    mmtest::ToCompactVolume(tinyOnly->GetOutput()->GetPointData()->GetScalars(), dims, afterTiny));
  const mmcheck::VoxelSurfaceReport rt =
    mmcheck::CheckVoxelSurfaces(afterTiny.Ids.data(), dims, afterTiny.Background);
  EXPECT_EQ(
    nm->GetValueByName(0, "NonManifoldVertices").ToInt(), static_cast<int>(rt.BadVertices.size()));
  EXPECT_EQ(
    nm->GetValueByName(0, "NonManifoldEdges").ToInt(), static_cast<int>(rt.BadEdges.size()));
  vtkTable* t1 = tinyOnly->GetLoopStatistics();
  for (vtkIdType row = 0; row < t1->GetNumberOfRows(); ++row)
    for (const char* col : { "Threshold", "Regions", "RegionsRemoved", "VoxelsRelabelled" })
      EXPECT_EQ(t1->GetValueByName(row, col).ToInt(), tiny->GetValueByName(row, col).ToInt())
        << col;
  EXPECT_EQ(
    mmtest::CheckMinimumRegionSize(afterTiny.Ids.data(), dims, 64, true, afterTiny.Background), "");
}

//------------------------------------------------------------------------------ piece requests
// The cures are global: a consumer that asks for a sub-extent gets the labels of the whole
// volume's cure there, not those of a cure of the sub-volume (the reader honours extents, so
// the cure must ask it for the whole).
TEST(CureFilters, SubExtentRequestGivesTheWholeVolumesLabels)
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(24, 20, 18, 5, 3);
  vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(v.Dims[0], v.Dims[1], v.Dims[2]);
  image->GetPointData()->SetScalars(mmtest::MakeIntLabels(v));
  char dir[] = "/tmp/mmTestCureFilters-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/subextent.vti";
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  ASSERT_EQ(w->Write(), 1);
  for (int which = 0; which < 2; ++which)
  {
    SCOPED_TRACE(which ? "vtkNonManifoldCure" : "vtkTinyRegionCure");
    auto run = [&](const int* extent)
    {
      vtkNew<vtkXMLImageDataReader> r;
      r->SetFileName(path.c_str());
      vtkSmartPointer<vtkImageAlgorithm> cure;
      if (which)
      {
        auto c = vtkSmartPointer<vtkNonManifoldCure>::New();
        c->SetMinimumRegionSize(32);
        cure = c;
      }
      else
      {
        auto c = vtkSmartPointer<vtkTinyRegionCure>::New();
        c->SetMinimumRegionSize(32);
        cure = c;
      }
      cure->SetInputConnection(r->GetOutputPort());
      if (extent)
        cure->UpdateExtent(extent);
      else
        cure->Update();
      auto out = vtkSmartPointer<vtkImageData>::New();
      out->DeepCopy(cure->GetOutput());
      return out;
    };
    vtkSmartPointer<vtkImageData> whole = run(nullptr);
    const int sub[6] = { 0, 9, 2, 15, 0, 17 };
    vtkSmartPointer<vtkImageData> part = run(sub);
    long long differ = 0, compared = 0;
    for (int k = sub[4]; k <= sub[5]; ++k)
      for (int j = sub[2]; j <= sub[3]; ++j)
        for (int i = sub[0]; i <= sub[1]; ++i)
        {
          int ijk[3] = { i, j, k };
          const vtkIdType pw = whole->ComputePointId(ijk), pp = part->ComputePointId(ijk);
          ASSERT_GE(pp, 0);
          differ += whole->GetPointData()->GetScalars()->GetComponent(pw, 0) !=
            part->GetPointData()->GetScalars()->GetComponent(pp, 0);
          ++compared;
        }
    EXPECT_EQ(differ, 0) << "of " << compared << " voxels of the sub-extent";
  }
  std::remove(path.c_str());
  rmdir(dir);
}
