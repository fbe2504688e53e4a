// SPDX-License-Identifier: BSD-3-Clause
// Piece requests (MPI ranks, streaming): the global steps never give piece-dependent output.
// Each reads its input whole (a vtkXMLImageDataReader honours extents and pieces, so a step that
// passed the request on would mesh a part); piece 0 of N is byte-identical to the whole output,
// pieces p > 0 have the same blocks (names, arrays, the materials' field data) with no points and
// no cells, or the same columns with no rows. mm::InterfacePairs, which gives those blocks
// without meshing, equals the interfaces of the complex the partition builds.
#include "Kernels/mmInterfaceComplex.h"
#include "mmPhantoms.h"
#include "mmSnapshot.h"
#include "mmTestHelpers.h"

#include "vtkCompositeDataSet.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLImageDataWriter.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

namespace
{
using mmtest::FirstDifference;
using mmtest::Snapshot;

/// A cured label volume (6 labels, anisotropic spacing) written as .vti in a temporary folder, so
/// that a reader that honours piece requests feeds the filters.
class PieceFile
{
public:
  PieceFile()
  {
    const mmdata::LabelVolume v = mmtest::NoisyBlobs(26, 22, 20, 6, 11, 4.0, 0.03);
    mmtest::ImageGeometry g;
    g.Spacing[0] = 0.8;
    g.Spacing[2] = 1.3;
    auto image = mmtest::MakeImage(v.Dims, g, mmtest::MakeIntLabels(v, "labels"));
    vtkNew<vtkNonManifoldCure> cure;
    cure->SetInputData(image);
    cure->SetMinimumRegionSize(16);
    cure->Update();
    char dir[] = "/tmp/mmTestPieces-XXXXXX";
    if (mkdtemp(dir))
      this->Dir = dir;
    this->Path = this->Dir + "/cured.vti";
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName(this->Path.c_str());
    w->SetInputData(cure->GetOutput());
    this->Written = !this->Dir.empty() && w->Write() == 1;
  }
  ~PieceFile()
  {
    std::remove(this->Path.c_str());
    rmdir(this->Dir.c_str());
  }
  PieceFile(const PieceFile&) = delete;
  void operator=(const PieceFile&) = delete;
  vtkSmartPointer<vtkXMLImageDataReader> Reader() const
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(this->Path.c_str());
    return r;
  }
  std::string Dir, Path;
  bool Written = false;
};

Snapshot Blocks(vtkMultiBlockDataSet* mb)
{
  Snapshot s;
  s.AddBlocks(mb);
  return s;
}

vtkIdType Cells(vtkMultiBlockDataSet* mb)
{
  vtkIdType n = 0;
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(mb->NewTreeIterator());
  it->VisitOnlyLeavesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    if (auto* pd = vtkPolyData::SafeDownCast(it->GetCurrentDataObject()))
      n += pd->GetNumberOfCells() + pd->GetNumberOfPoints();
  return n;
}

std::string Arrays(vtkFieldData* fd)
{
  std::ostringstream s;
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = fd->GetAbstractArray(i);
    s << (a->GetName() ? a->GetName() : "?") << ":" << a->GetDataTypeAsString() << "x"
      << a->GetNumberOfComponents() << " ";
  }
  return s.str();
}

/// What a piece p > 0 must show of `whole`: block count and names, each block's point and cell
/// arrays (names, types, components) and its field data, values included, but for the quality
/// figures the flow adds to the whole meshes. Returns "" when `empty` is that skeleton with no
/// points and no cells.
std::string SkeletonDifference(vtkMultiBlockDataSet* whole, vtkMultiBlockDataSet* empty)
{
  std::ostringstream why;
  if (whole->GetNumberOfBlocks() != empty->GetNumberOfBlocks())
    return "blocks: " + std::to_string(whole->GetNumberOfBlocks()) + " vs " +
      std::to_string(empty->GetNumberOfBlocks());
  for (unsigned b = 0; b < whole->GetNumberOfBlocks(); ++b)
  {
    const char* wn = whole->GetMetaData(b)->Get(vtkCompositeDataSet::NAME());
    const char* en =
      empty->HasMetaData(b) ? empty->GetMetaData(b)->Get(vtkCompositeDataSet::NAME()) : nullptr;
    auto* w = vtkPolyData::SafeDownCast(whole->GetBlock(b));
    auto* e = vtkPolyData::SafeDownCast(empty->GetBlock(b));
    if (!wn || !en || std::string(wn) != en || !w || !e)
    {
      why << "block " << b << ": name or type ";
      continue;
    }
    if (e->GetNumberOfPoints() || e->GetNumberOfCells())
      why << "block " << wn << " not empty ";
    if (Arrays(w->GetPointData()) != Arrays(e->GetPointData()) ||
      Arrays(w->GetCellData()) != Arrays(e->GetCellData()))
      why << "block " << wn << ": arrays " << Arrays(e->GetPointData()) << "| "
          << Arrays(e->GetCellData()) << " ";
    if (e->GetPointData()->GetGlobalIds() == nullptr)
      why << "block " << wn << ": no global ids attribute ";
    // The blocks' field data as in `whole`, but for the quality figures the flow computes from
    // the meshes ("...Before", "...After").
    int kept = 0;
    for (int i = 0; i < w->GetFieldData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* wa = w->GetFieldData()->GetArray(i);
      const std::string n = wa && wa->GetName() ? wa->GetName() : "";
      const auto endsWith = [&](const std::string& x)
      { return n.size() >= x.size() && n.compare(n.size() - x.size(), x.size(), x) == 0; };
      if (!wa || endsWith("Before") || endsWith("After"))
        continue;
      ++kept;
      Snapshot se, sw;
      se.Add("", e->GetFieldData()->GetArray(n.c_str()));
      sw.Add("", wa);
      if (FirstDifference(se, sw) != "")
        why << "block " << wn << ": field data " << n << " ";
    }
    if (kept == 0 || e->GetFieldData()->GetNumberOfArrays() != kept)
      why << "block " << wn << ": field data " << Arrays(e->GetFieldData()) << " ";
  }
  return why.str();
}

std::string Columns(vtkTable* t)
{
  return Arrays(t->GetRowData());
}

Snapshot Rows(vtkTable* t)
{
  Snapshot s;
  for (vtkIdType c = 0; c < t->GetNumberOfColumns(); ++c)
    for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
    {
      const std::string v = t->GetValue(r, c).ToString();
      s.Add(t->GetColumnName(c), v.data(), v.size());
    }
  return s;
}
} // namespace

//------------------------------------------------------------------------------ kernel
TEST(Pieces, InterfacePairsAreTheComplexsInterfaces)
{
  for (int seed = 0; seed < 12; ++seed)
  {
    SCOPED_TRACE(seed);
    mmdata::LabelVolume v = seed < 10
      ? mmtest::NoisyBlobs(9 + seed, 7 + seed % 3, 5 + seed % 4, 2 + seed, 100 + seed, 2.5, 0.05)
      : mmdata::LabelVolume(4, 3, 5, seed == 10 ? 0 : 3); // all background; one non-background
    mm::Dims d;
    d.nx = v.Dims[0];
    d.ny = v.Dims[1];
    d.nz = v.Dims[2];
    int labels = 0;
    for (const std::int32_t l : v.Labels)
      labels = std::max(labels, l + 1);
    mm::InterfaceComplex c;
    mm::BuildFromVoxels(v.Labels.data(), d, 0, labels, mm::LatticeToWorld(), c);
    std::set<std::pair<std::int32_t, std::int32_t>> expected;
    for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
      expected.insert({ c.Inner[t], c.Outer[t] });
    const auto pairs = mm::InterfacePairs(v.Labels.data(), d, 0, labels);
    const std::vector<std::pair<std::int32_t, std::int32_t>> want(expected.begin(), expected.end());
    EXPECT_EQ(want, pairs);
    EXPECT_EQ(pairs.empty(), seed == 10);
  }
}

//------------------------------------------------------------------------------ partition
TEST(Pieces, PartitionPiecesTogetherAreTheWholeOutput)
{
  const PieceFile file;
  ASSERT_TRUE(file.Written);
  for (const bool background : { false, true })
  {
    SCOPED_TRACE(background ? "IncludeBackground" : "materials only");
    auto run = [&](int piece, int pieces)
    {
      vtkNew<vtkMultiMaterialPartition> part;
      part->SetInputConnection(file.Reader()->GetOutputPort());
      part->SetIncludeBackground(background);
      vtkNew<mmtest::ErrorObserver> errors;
      mmtest::Watch(part, errors);
      if (pieces > 1)
        part->UpdatePiece(piece, pieces, 0);
      else
        part->Update();
      EXPECT_EQ(errors->Errors + errors->Warnings, 0) << errors->ErrorText << errors->WarningText;
      std::pair<vtkSmartPointer<vtkMultiBlockDataSet>, vtkSmartPointer<vtkMultiBlockDataSet>> out{
        vtkSmartPointer<vtkMultiBlockDataSet>::New(), vtkSmartPointer<vtkMultiBlockDataSet>::New()
      };
      out.first->ShallowCopy(part->GetOutput(0));
      out.second->ShallowCopy(part->GetOutput(1));
      return out;
    };
    const auto whole = run(0, 1);
    ASSERT_GE(whole.first->GetNumberOfBlocks(), 5u);
    ASSERT_GT(whole.second->GetNumberOfBlocks(), whole.first->GetNumberOfBlocks());
    for (const int pieces : { 2, 3 })
    {
      SCOPED_TRACE(std::to_string(pieces) + " pieces");
      const auto first = run(0, pieces);
      EXPECT_EQ(FirstDifference(Blocks(whole.first), Blocks(first.first)), "");
      EXPECT_EQ(FirstDifference(Blocks(whole.second), Blocks(first.second)), "");
      for (int p = 1; p < pieces; ++p)
      {
        const auto other = run(p, pieces);
        EXPECT_EQ(SkeletonDifference(whole.first, other.first), "") << "piece " << p;
        EXPECT_EQ(SkeletonDifference(whole.second, other.second), "") << "piece " << p;
        EXPECT_EQ(Cells(other.first) + Cells(other.second), 0);
        // Same multiblock field data (the non-manifold counts), byte for byte.
        Snapshot a, b;
        a.AddAttributes("", whole.first->GetFieldData(), false);
        b.AddAttributes("", other.first->GetFieldData(), false);
        EXPECT_EQ(FirstDifference(a, b), "");
      }
    }
  }
}

//------------------------------------------------------------------------------ flow
TEST(Pieces, FlowPiecesTogetherAreTheWholeOutputAndEmptyBlocksFlowToEmptyBlocks)
{
  const PieceFile file;
  ASSERT_TRUE(file.Written);
  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputConnection(file.Reader()->GetOutputPort());
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(part->GetOutputPort(0));
  flow->SetNumberOfIterations(3);
  flow->Update();
  vtkNew<vtkMultiBlockDataSet> whole;
  whole->DeepCopy(flow->GetOutput());
  ASSERT_GT(Cells(whole), 0);
  ASSERT_GT(flow->GetNumberOfIterationsDone(), 0);
  flow->UpdatePiece(0, 2, 0);
  EXPECT_EQ(FirstDifference(Blocks(whole), Blocks(flow->GetOutput())), "");
  flow->UpdatePiece(1, 2, 0);
  EXPECT_EQ(SkeletonDifference(whole, flow->GetOutput()), "");
  EXPECT_EQ(Cells(flow->GetOutput()), 0);

  // The partition's piece 1 (empty blocks) given to a flow as data: no error, the same empty
  // blocks, whatever piece is asked of the flow.
  part->UpdatePiece(1, 2, 0);
  vtkNew<vtkMultiBlockDataSet> emptyBlocks;
  emptyBlocks->ShallowCopy(part->GetOutput(0));
  ASSERT_EQ(Cells(emptyBlocks), 0);
  ASSERT_GT(emptyBlocks->GetNumberOfBlocks(), 4u);
  for (const int pieces : { 1, 2 })
  {
    vtkNew<vtkConstrainedGeometricFlow> onEmpty;
    onEmpty->SetInputData(emptyBlocks);
    vtkNew<mmtest::ErrorObserver> errors;
    mmtest::Watch(onEmpty, errors);
    onEmpty->UpdatePiece(pieces - 1, pieces, 0);
    EXPECT_EQ(errors->Errors + errors->Warnings, 0) << errors->ErrorText << errors->WarningText;
    EXPECT_EQ(SkeletonDifference(whole, onEmpty->GetOutput()), "") << pieces;
    EXPECT_EQ(Cells(onEmpty->GetOutput()), 0);
  }
}

//------------------------------------------------------------------------------ report
TEST(Pieces, MultiMaterialMeshQualityRowsOnPieceZeroOnly)
{
  const PieceFile file;
  ASSERT_TRUE(file.Written);
  vtkNew<vtkMultiMaterialPartition> part;
  part->SetInputConnection(file.Reader()->GetOutputPort());
  vtkNew<vtkMultiMaterialMeshQuality> quality;
  quality->SetInputConnection(part->GetOutputPort(0));
  quality->Update();
  vtkNew<vtkTable> whole;
  whole->DeepCopy(quality->GetOutput());
  ASSERT_GT(whole->GetNumberOfRows(), 4);
  quality->UpdatePiece(0, 3, 0);
  EXPECT_EQ(FirstDifference(Rows(whole), Rows(quality->GetOutput())), "");
  for (int p = 1; p < 3; ++p)
  {
    quality->UpdatePiece(p, 3, 0);
    EXPECT_EQ(quality->GetOutput()->GetNumberOfRows(), 0);
    EXPECT_EQ(Columns(quality->GetOutput()), Columns(whole));
  }
}

//------------------------------------------------------------------------------ one-click
TEST(Pieces, MultiMaterialMeshPiecesTogetherAreTheWholeOutput)
{
  const PieceFile file;
  ASSERT_TRUE(file.Written);
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputConnection(file.Reader()->GetOutputPort());
  mesh->SetMinimumRegionSize(16);
  mesh->SetNumberOfIterations(3);
  vtkNew<mmtest::ErrorObserver> errors;
  mmtest::Watch(mesh, errors);
  mesh->Update();
  vtkNew<vtkMultiBlockDataSet> whole;
  whole->DeepCopy(mesh->GetOutput());
  vtkNew<vtkTable> wholeQuality;
  wholeQuality->DeepCopy(mesh->GetQuality());
  vtkNew<vtkImageData> wholeLabels;
  wholeLabels->DeepCopy(mesh->GetCuredLabels());
  ASSERT_GE(whole->GetNumberOfBlocks(), 5u);
  ASSERT_EQ(wholeQuality->GetNumberOfRows(), whole->GetNumberOfBlocks());
  auto labelsOf = [](vtkImageData* image)
  {
    Snapshot s;
    s.Add("labels", image->GetPointData()->GetScalars());
    return s;
  };
  for (const int pieces : { 2, 3 })
  {
    SCOPED_TRACE(std::to_string(pieces) + " pieces");
    mesh->UpdatePiece(0, pieces, 0);
    EXPECT_EQ(FirstDifference(Blocks(whole), Blocks(mesh->GetOutput())), "");
    EXPECT_EQ(FirstDifference(Rows(wholeQuality), Rows(mesh->GetQuality())), "");
    for (int p = 1; p < pieces; ++p)
    {
      mesh->UpdatePiece(p, pieces, 0);
      EXPECT_EQ(SkeletonDifference(whole, mesh->GetOutput()), "") << "piece " << p;
      EXPECT_EQ(Cells(mesh->GetOutput()), 0);
      EXPECT_EQ(mesh->GetQuality()->GetNumberOfRows(), 0);
      EXPECT_EQ(Columns(mesh->GetQuality()), Columns(wholeQuality));
      // The cured labels are the whole image's on every piece.
      EXPECT_EQ(FirstDifference(labelsOf(wholeLabels), labelsOf(mesh->GetCuredLabels())), "");
      EXPECT_EQ(mesh->GetFlowFilter()->GetNumberOfIterationsDone(), 0) << "the flow ran";
    }
  }
  EXPECT_EQ(errors->Errors, 0) << errors->ErrorText;

  // A request through port 2 alone (a spreadsheet of the quality table): the piece is that
  // port's.
  for (const int piece : { 0, 1 })
  {
    vtkNew<vtkMultiMaterialMesh> byTable;
    byTable->SetInputConnection(file.Reader()->GetOutputPort());
    byTable->SetMinimumRegionSize(16);
    byTable->SetNumberOfIterations(3);
    vtkNew<vtkInformationVector> requests;
    requests->SetNumberOfInformationObjects(3);
    requests->GetInformationObject(2)->Set(
      vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
    requests->GetInformationObject(2)->Set(
      vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 2);
    byTable->Update(2, requests);
    EXPECT_EQ(byTable->GetQuality()->GetNumberOfRows(), piece ? 0 : wholeQuality->GetNumberOfRows())
      << "piece " << piece;
    EXPECT_EQ(Columns(byTable->GetQuality()), Columns(wholeQuality));
  }
}
