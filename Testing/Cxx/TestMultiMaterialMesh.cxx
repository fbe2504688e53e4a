// SPDX-License-Identifier: BSD-3-Clause
// vtkMultiMaterialMesh is the stage chain: its three outputs are byte-identical to those of
// vtkNonManifoldCure -> vtkMultiMaterialPartition -> vtkConstrainedGeometricFlow ->
// vtkMultiMaterialMeshQuality chained by hand with the same parameters (defaults, stage
// parameters set through the owned filters, cell-data labels chosen by name, no cure, no flow);
// a stage parameter changed through the owned filter re-executes it, nothing else does; a
// stage's error is the filter's error. With RemeshEdgeLength (and RemeshAdaptive) the chain
// ends in vtkMultiMaterialRemesh (with Adaptive).
#include "mmPhantoms.h"
#include "mmSnapshot.h"
#include "mmTestHelpers.h"

#include "vtkConstrainedGeometricFlow.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkMultiMaterialRemesh.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace
{
using mmtest::FirstDifference;
using mmtest::Snapshot;

/// Blobs of 6 labels with noise (cure work), anisotropic spacing.
vtkSmartPointer<vtkImageData> Phantom(bool cellData = false)
{
  const mmdata::LabelVolume v = mmtest::NoisyBlobs(26, 22, 20, 6, 11, 4.0, 0.03);
  mmtest::ImageGeometry g;
  g.Spacing[0] = 0.8;
  g.Spacing[2] = 1.3;
  g.CellData = cellData;
  return mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v, "materials"), !cellData);
}

void AddTable(Snapshot& s, vtkTable* t)
{
  for (vtkIdType c = 0; c < t->GetNumberOfColumns(); ++c)
  {
    vtkAbstractArray* col = t->GetColumn(c);
    if (vtkDataArray* a = vtkDataArray::SafeDownCast(col))
      s.Add(std::string("quality ") + col->GetName(), a);
    else
      for (vtkIdType r = 0; r < col->GetNumberOfTuples(); ++r)
      {
        const std::string v = col->GetVariantValue(r).ToString();
        s.Add(std::string("quality ") + col->GetName(), v.data(), v.size());
      }
  }
}

struct ChainSetup
{
  bool Cure = true, Smooth = true;
  double RemeshEdgeLength = 0; // > 0: vtkMultiMaterialRemesh on the flow's output
  bool RemeshAdaptive = false; // its Adaptive
  std::function<void(vtkNonManifoldCure*)> CureSetup = [](vtkNonManifoldCure*) {};
  std::function<void(vtkConstrainedGeometricFlow*)> FlowSetup = [](vtkConstrainedGeometricFlow*) {};
  std::function<void(vtkAlgorithm*)> Select = [](vtkAlgorithm*) {};
};

/// The stages chained by hand (cure: MinimumRegionSize 64, as the one-click filter's default).
Snapshot Chain(vtkImageData* image, const ChainSetup& s)
{
  vtkNew<vtkNonManifoldCure> cure;
  cure->SetInputData(image);
  cure->SetMinimumRegionSize(64);
  s.Select(cure);
  s.CureSetup(cure);
  vtkNew<vtkMultiMaterialPartition> part;
  if (s.Cure)
    part->SetInputConnection(cure->GetOutputPort());
  else
    part->SetInputData(image);
  s.Select(part);
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(part->GetOutputPort(0));
  s.FlowSetup(flow);
  vtkNew<vtkMultiMaterialRemesh> remesh;
  remesh->SetInputConnection(flow->GetOutputPort());
  remesh->SetTargetEdgeLength(s.RemeshEdgeLength);
  remesh->SetAdaptive(s.RemeshAdaptive);
  const bool remeshed = s.Smooth && s.RemeshEdgeLength > 0;
  vtkAlgorithm* last = remeshed ? static_cast<vtkAlgorithm*>(remesh)
    : s.Smooth                  ? static_cast<vtkAlgorithm*>(flow)
                                : static_cast<vtkAlgorithm*>(part);
  vtkNew<vtkMultiMaterialMeshQuality> quality;
  quality->SetInputConnection(last->GetOutputPort(0));
  quality->Update();
  Snapshot snap;
  snap.AddBlocks(vtkMultiBlockDataSet::SafeDownCast(last->GetOutputDataObject(0)));
  vtkImageData* labels = s.Cure ? cure->GetOutput() : image;
  snap.Add("labels", labels->GetPointData()->GetScalars());
  snap.Add("cell labels", labels->GetCellData()->GetScalars());
  snap.AddAttributes("labels field data", labels->GetFieldData(), false);
  AddTable(snap, quality->GetOutput());
  return snap;
}

Snapshot OneClick(vtkMultiMaterialMesh* mesh)
{
  mesh->Update();
  Snapshot snap;
  snap.AddBlocks(mesh->GetOutput());
  vtkImageData* labels = mesh->GetCuredLabels();
  snap.Add("labels", labels->GetPointData()->GetScalars());
  snap.Add("cell labels", labels->GetCellData()->GetScalars());
  snap.AddAttributes("labels field data", labels->GetFieldData(), false);
  AddTable(snap, mesh->GetQuality());
  return snap;
}

/// The number of triangles in all blocks.
vtkIdType Triangles(vtkMultiBlockDataSet* mb)
{
  vtkIdType n = 0;
  for (unsigned b = 0; b < mb->GetNumberOfBlocks(); ++b)
    if (vtkPolyData* pd = vtkPolyData::SafeDownCast(mb->GetBlock(b)))
      n += pd->GetNumberOfPolys();
  return n;
}
} // namespace

TEST(MultiMaterialMesh, EqualsTheStageChain)
{
  auto image = Phantom();
  const Snapshot chain = Chain(image, ChainSetup());
  ASSERT_GT(chain.Bytes.size(), 50u);
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  EXPECT_EQ(FirstDifference(chain, OneClick(mesh)), "");
  EXPECT_GT(mesh->GetOutput()->GetNumberOfBlocks(), 3u);
  EXPECT_EQ(mesh->GetQuality()->GetNumberOfRows(), mesh->GetOutput()->GetNumberOfBlocks());
  EXPECT_GT(mesh->GetCureFilter()->GetNumberOfVoxelsRelabelled(), 0) << "no cure work";
  EXPECT_GT(mesh->GetFlowTime(), 0.0);
}

// Stage parameters set through the owned filters; changing one re-executes, nothing else does.
TEST(MultiMaterialMesh, StageParametersByComposition)
{
  auto image = Phantom();
  ChainSetup s;
  s.CureSetup = [](vtkNonManifoldCure* c)
  {
    c->SetSeed(7);
    c->SetMinimumRegionSize(16);
  };
  s.FlowSetup = [](vtkConstrainedGeometricFlow* f)
  {
    f->SetTimeStep(0.01);
    f->SetMinimumAngle(20);
    f->SetNumberOfIterations(5);
  };
  const Snapshot chain = Chain(image, s);
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  const Snapshot defaults = OneClick(mesh);
  EXPECT_NE(FirstDifference(chain, defaults), "") << "the parameters change nothing";
  s.CureSetup(mesh->GetCureFilter());
  s.FlowSetup(mesh->GetFlowFilter());
  EXPECT_EQ(FirstDifference(chain, OneClick(mesh)), "");
  // Up to date: no re-execution.
  const vtkMTimeType executed = mesh->GetOutput()->GetMTime();
  mesh->Update();
  EXPECT_EQ(mesh->GetOutput()->GetMTime(), executed) << "re-executed without a change";
  vtkNew<vtkConstrainedGeometricFlow> flowDefaults;
  mesh->GetFlowFilter()->SetNumberOfIterations(flowDefaults->GetNumberOfIterations());
  mesh->GetCureFilter()->SetSeed(0);
  mesh->GetCureFilter()->SetMinimumRegionSize(64);
  mesh->GetFlowFilter()->SetTimeStep(flowDefaults->GetTimeStep());
  mesh->GetFlowFilter()->SetMinimumAngle(flowDefaults->GetMinimumAngle());
  EXPECT_EQ(FirstDifference(defaults, OneClick(mesh)), "") << "back to the defaults";
  EXPECT_GT(mesh->GetOutput()->GetMTime(), executed);
  // The shortcuts are the stages' parameters.
  mesh->SetNumberOfIterations(3);
  EXPECT_EQ(mesh->GetFlowFilter()->GetNumberOfIterations(), 3);
  mesh->SetMinimumRegionSize(9);
  EXPECT_EQ(mesh->GetCureFilter()->GetMinimumRegionSize(), 9);
  mesh->IncludeBackgroundOn();
  EXPECT_TRUE(mesh->GetPartitionFilter()->GetIncludeBackground());
}

// Issue 15: RemeshAdaptive (with RemeshEdgeLength) is the chain ending in vtkMultiMaterialRemesh
// with Adaptive on, byte for byte (blocks and quality table). On a ball of radius 3.5 (radius of
// curvature under 4 L) at L = 3 the adaptive remesh gives at least 20 % more triangles than the
// isotropic one. Toggling it re-executes, nothing else does; without RemeshEdgeLength it
// changes nothing.
TEST(MultiMaterialMesh, RemeshAdaptive)
{
  const mmdata::LabelVolume v = mmdata::Sphere(14, 3.5);
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v, "m"));
  ChainSetup s;
  const Snapshot flowOnly = Chain(image, s);
  s.RemeshEdgeLength = 3.0;
  const Snapshot isotropic = Chain(image, s);
  s.RemeshAdaptive = true;
  const Snapshot adaptive = Chain(image, s);
  ASSERT_NE(FirstDifference(isotropic, adaptive), "") << "Adaptive changes nothing here";

  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  EXPECT_FALSE(mesh->GetRemeshAdaptive()) << "default off";
  mesh->RemeshAdaptiveOn(); // without RemeshEdgeLength: ignored
  EXPECT_EQ(FirstDifference(flowOnly, OneClick(mesh)), "");
  EXPECT_EQ(mesh->GetRemeshTime(), 0.0);
  mesh->RemeshAdaptiveOff();
  mesh->SetRemeshEdgeLength(3.0);
  EXPECT_EQ(FirstDifference(isotropic, OneClick(mesh)), "");
  const vtkIdType isotropicTriangles = Triangles(mesh->GetOutput());
  EXPECT_FALSE(mesh->GetRemeshFilter()->GetAdaptive());

  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(mesh, errors);
  const vtkMTimeType before = mesh->GetMTime();
  mesh->RemeshAdaptiveOn();
  EXPECT_GT(mesh->GetMTime(), before);
  EXPECT_EQ(FirstDifference(adaptive, OneClick(mesh)), "");
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;
  EXPECT_TRUE(mesh->GetRemeshFilter()->GetAdaptive());
  EXPECT_TRUE(mesh->GetRemeshFilter()->GetValid());
  EXPECT_GT(mesh->GetRemeshTime(), 0.0);
  const vtkIdType adaptiveTriangles = Triangles(mesh->GetOutput());
  std::cout << "  ball at L = 3: " << isotropicTriangles << " triangles isotropic, "
            << adaptiveTriangles << " adaptive\n";
  EXPECT_GT(adaptiveTriangles, isotropicTriangles * 6 / 5) << "at least 20 % more triangles";
  EXPECT_EQ(mesh->GetQuality()->GetNumberOfRows(), 1);

  // Up to date: no re-execution (setting the remesh filter's Adaptive is not a change).
  const vtkMTimeType executed = mesh->GetOutput()->GetMTime();
  mesh->Update();
  EXPECT_EQ(mesh->GetOutput()->GetMTime(), executed) << "re-executed without a change";
  mesh->SetRemeshAdaptive(true); // the same value: no change either
  mesh->Update();
  EXPECT_EQ(mesh->GetOutput()->GetMTime(), executed) << "re-executed without a change";

  mesh->RemeshAdaptiveOff();
  EXPECT_EQ(FirstDifference(isotropic, OneClick(mesh)), "") << "back to isotropic";
  EXPECT_GT(mesh->GetOutput()->GetMTime(), executed);
}

TEST(MultiMaterialMesh, CellLabelsByNameNoCureNoFlow)
{
  auto image = Phantom(true);
  for (int variant = 0; variant < 3; ++variant)
  {
    SCOPED_TRACE(variant);
    ChainSetup s;
    s.Select = [](vtkAlgorithm* a)
    { a->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "materials"); };
    s.Cure = variant != 1;
    s.Smooth = variant != 2;
    const Snapshot chain = Chain(image, s);
    vtkNew<vtkMultiMaterialMesh> mesh;
    mesh->SetInputData(image);
    s.Select(mesh);
    mesh->SetCure(s.Cure);
    mesh->SetSmooth(s.Smooth);
    EXPECT_EQ(FirstDifference(chain, OneClick(mesh)), "");
    EXPECT_GT(mesh->GetOutput()->GetNumberOfBlocks(), 3u);
  }
}

TEST(MultiMaterialMesh, StageErrorIsTheFiltersError)
{
  mmdata::LabelVolume v = mmdata::Sphere(8, 3.0);
  vtkNew<vtkDoubleArray> labels; // float labels: the cure refuses them
  labels->SetName("labels");
  for (std::size_t x = 0; x < v.Size(); ++x)
    labels->InsertNextValue(v.Labels[x]);
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), labels);
  vtkNew<mmtest::ErrorObserver> stage, whole;
  vtkNew<vtkNonManifoldCure> cure;
  cure->SetInputData(image);
  cure->AddObserver(vtkCommand::ErrorEvent, stage);
  cure->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, stage);
  cure->Update();
  ASSERT_GT(stage->Errors, 0);
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  mesh->AddObserver(vtkCommand::ErrorEvent, whole);
  mesh->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, whole);
  mesh->Update();
  ASSERT_GT(whole->Errors, 0);
  // The stage's first message, without VTK's "ERROR: In file, line N\nclass (ptr): " prefix.
  const std::string reason = stage->ErrorText.substr(stage->ErrorText.find("): ") + 3);
  const std::string first = reason.substr(0, reason.find('\n'));
  ASSERT_GT(first.size(), 10u) << stage->ErrorText;
  EXPECT_NE(whole->ErrorText.find(first), std::string::npos) << whole->ErrorText;
  EXPECT_EQ(mesh->GetOutput()->GetNumberOfBlocks(), 0u);
}

// The quality table's labels are exact above 2^53 (they were read through double).
TEST(MultiMaterialMesh, QualityLabelsExact)
{
  mmdata::LabelVolume v = mmdata::TwoCubes(mmdata::Contact::Face, 3);
  const std::vector<vtkTypeInt64> values = { 0, (vtkTypeInt64(1) << 60) + 1,
    (vtkTypeInt64(1) << 60) + 3 };
  auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(),
    mmtest::MakeTypedLabels<vtkTypeInt64>(VTK_TYPE_INT64, v, values, "labels"));
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  mesh->SetMinimumRegionSize(1);
  mesh->Update();
  vtkTable* t = mesh->GetQuality();
  ASSERT_EQ(t->GetNumberOfRows(), 2);
  for (vtkIdType r = 0; r < 2; ++r)
  {
    EXPECT_EQ(t->GetValueByName(r, "Label").ToTypeInt64(), values[r + 1]);
    EXPECT_EQ(t->GetValueByName(r, "SharesWith").ToString(), "0 " + std::to_string(values[2 - r]));
  }
}

// Issue 16 item 3: single-voxel labels touching each other only at edges and corners (a 3D
// checkerboard of distinct labels in background, and in a material) each get a non-empty
// block: the cures relabel around them, never their last voxel. With KeepLargestRegion off the
// tiny-region cure removes them, and the cure names every one of them (field data and warning).
TEST(MultiMaterialMesh, EveryLabelGetsABlock)
{
  for (const int surround : { 0, 1 })
  {
    SCOPED_TRACE(surround);
    mmdata::LabelVolume v;
    v.Dims[0] = 7;
    v.Dims[1] = 6;
    v.Dims[2] = 5;
    v.Labels.assign(v.Size(), surround);
    int labels = surround; // the material around the singles counts
    for (int k = 0; k < v.Dims[2]; ++k)
      for (int j = 0; j < v.Dims[1]; ++j)
        for (int i = 0; i < v.Dims[0]; ++i)
          if ((i + j + k) % 2 == 0)
            v.Labels[i + v.Dims[0] * (j + v.Dims[1] * k)] = 2 + labels++ - surround;
    auto image = mmtest::MakeImage(v.Dims, mmtest::ImageGeometry(), mmtest::MakeIntLabels(v, "m"));
    vtkNew<vtkMultiMaterialMesh> mesh;
    mesh->SetInputData(image);
    vtkNew<mmtest::ErrorObserver> obs;
    mmtest::Watch(mesh->GetCureFilter(), obs);
    mesh->Update();
    vtkMultiBlockDataSet* out = mesh->GetOutput();
    ASSERT_EQ(static_cast<int>(out->GetNumberOfBlocks()), labels);
    for (unsigned int b = 0; b < out->GetNumberOfBlocks(); ++b)
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(out->GetBlock(b));
      ASSERT_NE(pd, nullptr);
      EXPECT_GE(pd->GetNumberOfCells(), 12) << "block " << b; // a cube at least
    }
    EXPECT_EQ(obs->Warnings, 0) << obs->WarningText;
    EXPECT_EQ(
      mesh->GetCureFilter()->GetOutput()->GetFieldData()->GetArray("VanishedLabels"), nullptr);

    // KeepLargestRegion off: every single is a tiny region and goes; each one is named.
    mesh->GetCureFilter()->SetKeepLargestRegion(false);
    mesh->Update();
    const int singles = labels - surround;
    vtkDataArray* vanished =
      mesh->GetCureFilter()->GetOutput()->GetFieldData()->GetArray("VanishedLabels");
    ASSERT_NE(vanished, nullptr);
    EXPECT_EQ(vanished->GetNumberOfTuples(), singles);
    EXPECT_EQ(vanished->GetTuple1(0), 2);
    EXPECT_EQ(static_cast<int>(mesh->GetOutput()->GetNumberOfBlocks()), surround);
    EXPECT_EQ(obs->Warnings, 21) << obs->WarningText; // 20 named, then "N more"
    EXPECT_NE(obs->WarningText.find("label 2 has no voxel left after the cures"), std::string::npos)
      << obs->WarningText;
    EXPECT_NE(obs->WarningText.find("KeepLargestRegion is off"), std::string::npos);
  }
}
