// SPDX-License-Identifier: BSD-3-Clause
// vtkConstrainedGeometricFlow on phantoms and the atlases: closed manifold shared meshes after
// the flow, volumes kept, displacement bound, no fold-over, no self-intersection (test-side
// grid + Moller-Trumbore check, independent of the filter's own), every voxel centre inside its
// own material's mesh and no other (test-side ray parity, mmVoxelSides.h, and winding numbers),
// a sphere getting rounder, a flat interface staying flat, junction points fixed, generic
// multiblocks without global ids.
#include "mmIntersections.h"
#include "mmMeshChecker.h"
#include "mmPhantoms.h"
#include "mmTestHelpers.h"
#include "mmVoxelSides.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

namespace
{
using mmtest::Mesh;

vtkSmartPointer<vtkImageData> ToImage(const mmdata::LabelVolume& v, double spacing = 1.0)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(v.Dims[0], v.Dims[1], v.Dims[2]);
  img->SetSpacing(spacing, spacing, spacing);
  auto arr = mmtest::MakeIntLabels(v);
  img->GetPointData()->SetScalars(arr);
  return img;
}

struct Chain
{
  vtkNew<vtkNonManifoldCure> Cure;
  vtkNew<vtkMultiMaterialPartition> Partition;
  vtkNew<vtkConstrainedGeometricFlow> Flow;
  explicit Chain(vtkImageData* img, long long minRegion = 8)
  {
    this->Cure->SetInputData(img);
    this->Cure->SetMinimumRegionSize(minRegion);
    this->Partition->SetInputConnection(this->Cure->GetOutputPort());
    this->Flow->SetInputConnection(this->Partition->GetOutputPort(0));
  }
};

using mmcheck::CountIntersections; // test-side check, shared with TestChainFuzz

std::vector<Mesh> Meshes(vtkMultiBlockDataSet* mb)
{
  std::vector<Mesh> out(mb->GetNumberOfBlocks());
  for (unsigned b = 0; b < mb->GetNumberOfBlocks(); ++b)
    EXPECT_TRUE(mmtest::ExtractTriangles(vtkPolyData::SafeDownCast(mb->GetBlock(b)), out[b]));
  return out;
}

// Every voxel centre of `labels` (the cured image the partition meshed: axis-aligned, point
// data) inside its own material's mesh in `out` and outside every other's.
void CheckVoxelCentres(vtkImageData* labels, vtkMultiBlockDataSet* out)
{
  ASSERT_NE(labels, nullptr);
  const double* dir = labels->GetDirectionMatrix()->GetData();
  for (int r = 0; r < 9; ++r)
    ASSERT_EQ(dir[r], r % 4 == 0 ? 1.0 : 0.0) << "the check needs an axis-aligned image";
  int dims[3];
  double origin[3], spacing[3];
  labels->GetDimensions(dims);
  labels->GetOrigin(origin);
  labels->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
    ASSERT_GT(spacing[a], 0);
  vtkDataArray* arr = labels->GetPointData()->GetScalars();
  ASSERT_NE(arr, nullptr);
  std::vector<long long> values(static_cast<std::size_t>(arr->GetNumberOfTuples()));
  for (vtkIdType p = 0; p < arr->GetNumberOfTuples(); ++p)
    values[static_cast<std::size_t>(p)] = static_cast<long long>(arr->GetComponent(p, 0));
  std::vector<Mesh> meshes;
  std::vector<long long> labelOfMesh;
  for (unsigned b = 0; b < out->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(out->GetBlock(b));
    ASSERT_NE(pd, nullptr);
    meshes.emplace_back();
    ASSERT_TRUE(mmtest::ExtractTriangles(pd, meshes.back()));
    labelOfMesh.push_back(
      static_cast<long long>(pd->GetFieldData()->GetArray("Label")->GetComponent(0, 0)));
  }
  const mmcheck::VoxelSides r =
    mmcheck::CheckVoxelCentreSides(meshes, labelOfMesh, values, dims, origin, spacing);
  std::cout << r.Tested << " (voxel centre, material) pairs by ray parity, " << r.Wrong
            << " wrong\n";
  EXPECT_EQ(r.Tested, static_cast<long long>(values.size() * meshes.size()));
  EXPECT_EQ(r.Wrong, 0) << "first wrong voxel " << r.FirstWrongVoxel;
}

// Every invariant the flow promises, on one run. `reach`: the flow's MaximumDisplacement (each
// vertex within it of its start, in voxels).
void CheckFlowOutput(vtkMultiBlockDataSet* before, vtkMultiBlockDataSet* after, double voxel,
  double reach, bool checkIntersections)
{
  ASSERT_EQ(before->GetNumberOfBlocks(), after->GetNumberOfBlocks());
  const std::vector<Mesh> m0 = Meshes(before), m1 = Meshes(after);
  for (std::size_t b = 0; b < m1.size(); ++b)
  {
    SCOPED_TRACE("block " + std::to_string(b));
    ASSERT_EQ(mmtest::DiagonalFlipsOnly(m0[b], m1[b]), "");
    const auto r = mmcheck::CheckTriangleMesh(m1[b].Points.data(), m1[b].NumberOfPoints(),
      m1[b].Triangles.data(), m1[b].NumberOfTriangles());
    EXPECT_EQ(r.Surface.BoundaryEdges, 0);
    EXPECT_EQ(r.Surface.NonManifoldEdges, 0);
    EXPECT_EQ(r.Surface.NonManifoldVertices, 0);
    EXPECT_EQ(r.Surface.OrientationErrors, 0);
    EXPECT_EQ(r.Surface.DegenerateFaces, 0);
    EXPECT_EQ(r.CoincidentPoints, 0);
    vtkDataArray* vv =
      vtkPolyData::SafeDownCast(after->GetBlock(b))->GetFieldData()->GetArray("VoxelVolume");
    ASSERT_NE(vv, nullptr);
    EXPECT_LT(std::fabs(r.SignedVolume - vv->GetComponent(0, 0)) / vv->GetComponent(0, 0), 0.005);
    // The displacement bound, no normal flipped against its start.
    for (std::size_t p = 0; p < m1[b].NumberOfPoints(); ++p)
    {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += std::pow(m1[b].Points[3 * p + a] - m0[b].Points[3 * p + a], 2);
      EXPECT_LE(std::sqrt(d2), reach * voxel * (1 + 1e-9));
    }
    for (std::size_t t = 0; t < m1[b].NumberOfTriangles(); ++t)
    {
      double n[2][3];
      for (int w = 0; w < 2; ++w)
      {
        const Mesh& m = w ? m1[b] : m0[b];
        const double* a = &m.Points[3 * m.Triangles[3 * t]];
        const double* c1 = &m.Points[3 * m.Triangles[3 * t + 1]];
        const double* c2 = &m.Points[3 * m.Triangles[3 * t + 2]];
        const double u[3] = { c1[0] - a[0], c1[1] - a[1], c1[2] - a[2] };
        const double v[3] = { c2[0] - a[0], c2[1] - a[1], c2[2] - a[2] };
        n[w][0] = u[1] * v[2] - u[2] * v[1];
        n[w][1] = u[2] * v[0] - u[0] * v[2];
        n[w][2] = u[0] * v[1] - u[1] * v[0];
      }
      EXPECT_GT(n[0][0] * n[1][0] + n[0][1] * n[1][1] + n[0][2] * n[1][2], 0) << "fold-over";
    }
  }
  // Interfaces still shared: every triangle of a block that has another material on its other
  // side (BoundaryLabels) is in that material's block, reversed, bit-identical.
  std::map<long long, std::size_t> blockOfLabel;
  for (std::size_t b = 0; b < m1.size(); ++b)
    blockOfLabel[static_cast<long long>(vtkPolyData::SafeDownCast(after->GetBlock(b))
                                          ->GetFieldData()
                                          ->GetArray("Label")
                                          ->GetComponent(0, 0))] = b;
  for (std::size_t b = 0; b < m1.size(); ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(after->GetBlock(b));
    vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels");
    ASSERT_NE(bl, nullptr);
    std::map<std::size_t, long long> expected;
    for (vtkIdType t = 0; t < bl->GetNumberOfTuples(); ++t)
    {
      auto it = blockOfLabel.find(static_cast<long long>(bl->GetComponent(t, 1)));
      if (it != blockOfLabel.end())
        ++expected[it->second];
    }
    const auto kb = mmcheck::TriangleKeys(
      m1[b].Points.data(), m1[b].Triangles.data(), m1[b].NumberOfTriangles(), false);
    for (const auto& e : expected)
    {
      const auto ko = mmcheck::TriangleKeys(m1[e.first].Points.data(), m1[e.first].Triangles.data(),
        m1[e.first].NumberOfTriangles(), false);
      EXPECT_EQ(mmcheck::CompareTriangles(kb, ko).Opposite, e.second)
        << "interface " << b << "/" << e.first;
    }
  }
  if (checkIntersections)
  {
    EXPECT_EQ(CountIntersections(m1, voxel), 0);
  }
}
} // namespace

TEST(Flow, DiagonalFlipsOnlyWhenAsked)
{
  // A sphere's voxel faces flip their diagonals by default, each output cell stays on its own
  // voxel face (CheckFlowOutput), and off, the partition's connectivity is kept to the last id.
  mmdata::LabelVolume v = mmdata::Sphere(20, 6.5);
  auto img = ToImage(v);
  for (const bool flips : { true, false })
  {
    SCOPED_TRACE(flips);
    Chain c(img);
    c.Flow->SetFlipDiagonals(flips);
    c.Flow->Update();
    vtkMultiBlockDataSet* before = c.Partition->GetOutput(0);
    vtkMultiBlockDataSet* after = c.Flow->GetOutput();
    CheckFlowOutput(before, after, 1.0, c.Flow->GetMaximumDisplacement(), true);
    CheckVoxelCentres(c.Cure->GetOutput(), after);
    std::size_t changedCells = 0;
    const std::vector<Mesh> m0 = Meshes(before), m1 = Meshes(after);
    for (std::size_t b = 0; b < m0.size(); ++b)
      for (std::size_t q = 0; q < m0[b].Triangles.size(); ++q)
        changedCells += m0[b].Triangles[q] != m1[b].Triangles[q];
    if (flips)
    {
      EXPECT_GT(c.Flow->GetNumberOfDiagonalFlips(), 0);
      EXPECT_GT(changedCells, 0u);
    }
    else
    {
      EXPECT_EQ(c.Flow->GetNumberOfDiagonalFlips(), 0);
      EXPECT_EQ(changedCells, 0u);
    }
  }
}

TEST(Flow, SphereGetsRounderAndKeepsVolume)
{
  mmdata::LabelVolume v = mmdata::Sphere(28, 9.5);
  auto img = ToImage(v);
  Chain c(img);
  c.Flow->SetNumberOfIterations(30);
  c.Flow->Update();
  vtkMultiBlockDataSet* before = c.Partition->GetOutput(0);
  vtkMultiBlockDataSet* after = c.Flow->GetOutput();
  CheckFlowOutput(before, after, 1.0, c.Flow->GetMaximumDisplacement(), true);
  CheckVoxelCentres(c.Cure->GetOutput(), after);
  // Rounder: the spread of the vertices' distances to the centre drops.
  auto spread = [](vtkPolyData* pd)
  {
    double ctr[3] = { 0, 0, 0 };
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
      for (int a = 0; a < 3; ++a)
        ctr[a] += pd->GetPoint(p)[a] / pd->GetNumberOfPoints();
    double s = 0, s2 = 0;
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      const double* x = pd->GetPoint(p);
      const double r = std::sqrt(
        std::pow(x[0] - ctr[0], 2) + std::pow(x[1] - ctr[1], 2) + std::pow(x[2] - ctr[2], 2));
      s += r;
      s2 += r * r;
    }
    const double n = pd->GetNumberOfPoints();
    return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n))) / (s / n);
  };
  const double s0 = spread(vtkPolyData::SafeDownCast(before->GetBlock(0)));
  const double s1 = spread(vtkPolyData::SafeDownCast(after->GetBlock(0)));
  std::cout << "relative radial spread: voxel " << s0 << ", after flow " << s1 << "\n";
  EXPECT_LT(s1, 0.7 * s0);
  EXPECT_LT(c.Flow->GetMaximumRelativeVolumeError(), 1e-4);
}

TEST(Flow, FlatInterfaceStaysFlat)
{
  // Two equal boxes 1 | 2 sharing the plane x = 10 (lattice), background around.
  mmdata::LabelVolume v(20, 12, 12, 0);
  for (int k = 2; k < 10; ++k)
    for (int j = 2; j < 10; ++j)
      for (int i = 2; i < 18; ++i)
        v.Labels[(k * 12 + j) * 20 + i] = i < 10 ? 1 : 2;
  auto img = ToImage(v);
  Chain c(img, 1);
  c.Flow->Update();
  vtkPolyData* one = vtkPolyData::SafeDownCast(c.Flow->GetOutput()->GetBlock(0));
  vtkDataArray* bl = one->GetCellData()->GetArray("BoundaryLabels");
  vtkDataArray* lc = one->GetPointData()->GetArray("LabelCount");
  // Point-data labels: voxel i spans [i - 0.5, i + 0.5], the interface plane is x = 9.5.
  int checked = 0;
  for (vtkIdType t = 0; t < one->GetNumberOfCells(); ++t)
  {
    if (bl->GetComponent(t, 1) != 2)
      continue;
    vtkIdType npts;
    const vtkIdType* pts;
    one->GetCellPoints(t, npts, pts);
    for (int k = 0; k < 3; ++k)
    {
      if (lc->GetComponent(pts[k], 0) != 2)
        continue;
      // The rim is a junction curve in the sheet of the two boxes' side walls, and follows that
      // sheet's smoothing across it; the walls' triangles (fixed diagonals) are not mirror
      // images of each other, nor are the vertices the step control holds back (and the next
      // step pins) on the two sides, so the rim, and the interface with it, may drift off the
      // plane by a few thousandths of a voxel near the corners (5.3e-3 measured; 2.7e-3 before
      // the pins), never more than 1e-2.
      EXPECT_NEAR(one->GetPoint(pts[k])[0], 9.5, 1e-2);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
  CheckFlowOutput(c.Partition->GetOutput(0), c.Flow->GetOutput(), 1.0, 1.0, true);
  CheckVoxelCentres(c.Cure->GetOutput(), c.Flow->GetOutput());
}

namespace
{
// A box (voxels 2..23 x 2..15 x 2..15 of 26 x 18 x 18) split by the tilted plane
// n.(x - c) = 0 into 1 | 2, background around; n (unit) and c returned.
mmdata::LabelVolume TiltedWallInABox(double n[3], double c[3])
{
  const double raw[3] = { 1.0, 0.35, 0.2 };
  const double len = std::sqrt(raw[0] * raw[0] + raw[1] * raw[1] + raw[2] * raw[2]);
  for (int a = 0; a < 3; ++a)
    n[a] = raw[a] / len;
  c[0] = 13;
  c[1] = c[2] = 9;
  mmdata::LabelVolume v(26, 18, 18, 0);
  for (int k = 2; k < 16; ++k)
    for (int j = 2; j < 16; ++j)
      for (int i = 2; i < 24; ++i)
        v.Labels[(k * 18 + j) * 26 + i] =
          (i - c[0]) * n[0] + (j - c[1]) * n[1] + (k - c[2]) * n[2] < 0 ? 1 : 2;
  return v;
}
} // namespace

TEST(Flow, CurvesFollowAFlatWall)
{
  // A box split by a tilted plane (the wall, n.x = n.c) into 1 | 2, background around: the wall
  // meets the box's faces (each a sheet of the background's two patches) on four junction
  // lines. The voxel staircase puts them up to ~0.7 voxel off the plane; a curve vertex that
  // follows the wall's plane a few rings in lies close to it (0.046 voxel RMS measured; before
  // the curves followed their walls 0.139, the wall's own vertices 0.046 against 0.024 now).
  double n[3], c[3];
  auto img = ToImage(TiltedWallInABox(n, c));
  Chain ch(img);
  ch.Flow->Update();
  vtkPolyData* one = vtkPolyData::SafeDownCast(ch.Flow->GetOutput()->GetBlock(0));
  ASSERT_NE(one, nullptr);
  vtkDataArray* bl = one->GetCellData()->GetArray("BoundaryLabels");
  vtkDataArray* lc = one->GetPointData()->GetArray("LabelCount");
  // Each vertex of material 1's wall triangles once: curve vertices (3 labels) and the wall's
  // own (2 labels), by their signed distance to the plane.
  std::set<vtkIdType> seen;
  double curve2 = 0, wall2 = 0;
  int curves = 0, walls = 0;
  for (vtkIdType t = 0; t < one->GetNumberOfCells(); ++t)
  {
    if (bl->GetComponent(t, 0) + bl->GetComponent(t, 1) != 3)
      continue;
    vtkIdType npts;
    const vtkIdType* pts;
    one->GetCellPoints(t, npts, pts);
    for (int a = 0; a < 3; ++a)
    {
      if (!seen.insert(pts[a]).second)
        continue;
      const double* x = one->GetPoint(pts[a]);
      const double d = (x[0] - c[0]) * n[0] + (x[1] - c[1]) * n[1] + (x[2] - c[2]) * n[2];
      const int labels = static_cast<int>(lc->GetComponent(pts[a], 0));
      if (labels == 3)
      {
        curve2 += d * d;
        ++curves;
      }
      else if (labels == 2)
      {
        wall2 += d * d;
        ++walls;
      }
    }
  }
  ASSERT_GT(curves, 40);
  ASSERT_GT(walls, 150);
  const double curveRms = std::sqrt(curve2 / curves), wallRms = std::sqrt(wall2 / walls);
  std::cout << curves << " curve vertices " << curveRms << " voxel RMS off the wall's plane, "
            << walls << " wall vertices " << wallRms << "\n";
  EXPECT_LT(curveRms, 0.08);
  EXPECT_LT(wallRms, 0.035);
  CheckFlowOutput(ch.Partition->GetOutput(0), ch.Flow->GetOutput(), 1.0, 1.0, true);
  CheckVoxelCentres(ch.Cure->GetOutput(), ch.Flow->GetOutput());
}

TEST(Flow, CurveSmoothingZeroKeepsTheCurves)
{
  // The tilted wall in a box of CurvesFollowAFlatWall: with CurveSmoothing 0 no junction-curve
  // vertex moves (not across its sheet, not toward its wall), while the patches still do.
  double n[3], c[3];
  auto img = ToImage(TiltedWallInABox(n, c));
  Chain ch(img);
  ch.Flow->SetCurveSmoothing(0);
  ch.Flow->Update();
  for (unsigned b = 0; b < ch.Flow->GetOutput()->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* before = vtkPolyData::SafeDownCast(ch.Partition->GetOutput(0)->GetBlock(b));
    vtkPolyData* after = vtkPolyData::SafeDownCast(ch.Flow->GetOutput()->GetBlock(b));
    ASSERT_NE(before, nullptr);
    ASSERT_NE(after, nullptr);
    ASSERT_EQ(before->GetNumberOfPoints(), after->GetNumberOfPoints());
    vtkDataArray* lc = after->GetPointData()->GetArray("LabelCount");
    ASSERT_NE(lc, nullptr);
    int curves = 0, moved = 0;
    for (vtkIdType p = 0; p < after->GetNumberOfPoints(); ++p)
    {
      const double* x0 = before->GetPoint(p);
      const double x0c[3] = { x0[0], x0[1], x0[2] };
      const double* x1 = after->GetPoint(p);
      const bool same = x0c[0] == x1[0] && x0c[1] == x1[1] && x0c[2] == x1[2];
      if (lc->GetComponent(p, 0) >= 3)
      {
        ++curves;
        EXPECT_TRUE(same) << "block " << b << " curve vertex " << p << " moved";
      }
      else
        moved += !same;
    }
    EXPECT_GT(curves, 20);
    EXPECT_GT(moved, 100);
  }
  CheckFlowOutput(ch.Partition->GetOutput(0), ch.Flow->GetOutput(), 1.0, 1.0, true);
  CheckVoxelCentres(ch.Cure->GetOutput(), ch.Flow->GetOutput());
}

TEST(Flow, JunctionPointsDoNotMove)
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(20, 20, 20, 5, 7);
  auto img = ToImage(v, 0.8);
  Chain c(img);
  c.Flow->SetNumberOfIterations(10);
  c.Flow->Update();
  vtkMultiBlockDataSet* before = c.Partition->GetOutput(0);
  vtkMultiBlockDataSet* after = c.Flow->GetOutput();
  long long fixedSeen = 0;
  for (unsigned b = 0; b < after->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* p0 = vtkPolyData::SafeDownCast(before->GetBlock(b));
    vtkPolyData* p1 = vtkPolyData::SafeDownCast(after->GetBlock(b));
    vtkDataArray* lc = p1->GetPointData()->GetArray("LabelCount");
    for (vtkIdType p = 0; p < p1->GetNumberOfPoints(); ++p)
      if (lc->GetComponent(p, 0) >= 4)
      {
        ++fixedSeen;
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(p0->GetPoint(p)[a], p1->GetPoint(p)[a]);
      }
  }
  EXPECT_GT(fixedSeen, 0);
  CheckFlowOutput(before, after, 0.8, 1.0, true);
  CheckVoxelCentres(c.Cure->GetOutput(), after);
}

TEST(Flow, GenericMultiblockWithoutGlobalIds)
{
  mmdata::LabelVolume v = mmdata::NestedShells(20, 3);
  auto img = ToImage(v);
  Chain c(img);
  c.Partition->Update();
  vtkNew<vtkMultiBlockDataSet> stripped;
  stripped->DeepCopy(c.Partition->GetOutput(0));
  for (unsigned b = 0; b < stripped->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(stripped->GetBlock(b));
    pd->GetPointData()->SetGlobalIds(nullptr);
    pd->GetPointData()->RemoveArray("LabelCount");
  }
  vtkNew<vtkConstrainedGeometricFlow> generic;
  generic->SetInputData(stripped);
  generic->Update();
  c.Flow->Update();
  for (unsigned b = 0; b < stripped->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* p0 = vtkPolyData::SafeDownCast(c.Flow->GetOutput()->GetBlock(b));
    vtkPolyData* p1 = vtkPolyData::SafeDownCast(generic->GetOutput()->GetBlock(b));
    ASSERT_EQ(p0->GetNumberOfPoints(), p1->GetNumberOfPoints());
    for (vtkIdType p = 0; p < p0->GetNumberOfPoints(); ++p)
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(p0->GetPoint(p)[a], p1->GetPoint(p)[a], 1e-6);
  }
  CheckFlowOutput(c.Partition->GetOutput(0), generic->GetOutput(), 1.0, 1.0, true);
  CheckVoxelCentres(c.Cure->GetOutput(), generic->GetOutput());
}

// Blocks whose cell arrays use 32-bit storage (as many VTK filters and readers produce) give
// the same result, bit for bit, as the partition's 64-bit ones.
TEST(Flow, ThirtyTwoBitCellArrays)
{
  mmdata::LabelVolume v = mmdata::NestedShells(16, 3);
  auto img = ToImage(v);
  Chain c(img);
  c.Flow->Update();
  vtkNew<vtkMultiBlockDataSet> narrow;
  narrow->DeepCopy(c.Partition->GetOutput(0));
  ASSERT_GT(narrow->GetNumberOfBlocks(), 1u);
  for (unsigned b = 0; b < narrow->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(narrow->GetBlock(b));
    ASSERT_TRUE(pd->GetPolys()->ConvertTo32BitStorage());
    ASSERT_FALSE(pd->GetPolys()->IsStorage64Bit());
  }
  vtkNew<vtkConstrainedGeometricFlow> f;
  f->SetInputData(narrow);
  f->Update();
  for (unsigned b = 0; b < narrow->GetNumberOfBlocks(); ++b)
  {
    vtkPolyData* p0 = vtkPolyData::SafeDownCast(c.Flow->GetOutput()->GetBlock(b));
    vtkPolyData* p1 = vtkPolyData::SafeDownCast(f->GetOutput()->GetBlock(b));
    ASSERT_EQ(p0->GetNumberOfPoints(), p1->GetNumberOfPoints());
    for (vtkIdType p = 0; p < p0->GetNumberOfPoints(); ++p)
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(p0->GetPoint(p)[a], p1->GetPoint(p)[a]);
  }
}

// vtkMultiMaterialMeshQuality on the flow's output: one row per block, every block closed and
// manifold with its voxel volume; the counts agree with the test-side checker. A polygon that
// names a missing point is an error, not a crash.
TEST(Flow, QualityTable)
{
  mmdata::LabelVolume v = mmdata::NestedShells(18, 3);
  auto img = ToImage(v);
  Chain c(img);
  vtkNew<vtkMultiMaterialMeshQuality> q;
  q->SetInputConnection(c.Flow->GetOutputPort());
  q->Update();
  vtkTable* t = q->GetOutput();
  vtkMultiBlockDataSet* out = c.Flow->GetOutput();
  ASSERT_EQ(t->GetNumberOfRows(), static_cast<vtkIdType>(out->GetNumberOfBlocks()));
  ASSERT_GE(t->GetNumberOfRows(), 3);
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(out->GetBlock(static_cast<unsigned>(r)));
    EXPECT_EQ(t->GetValueByName(r, "Triangles").ToLongLong(), pd->GetNumberOfPolys());
    EXPECT_EQ(t->GetValueByName(r, "Closed").ToInt(), 1);
    EXPECT_EQ(t->GetValueByName(r, "BoundaryEdges").ToLongLong(), 0);
    EXPECT_EQ(t->GetValueByName(r, "NonManifoldEdges").ToLongLong(), 0);
    EXPECT_EQ(t->GetValueByName(r, "NonManifoldVertices").ToLongLong(), 0);
    EXPECT_EQ(t->GetValueByName(r, "MisorientedEdges").ToLongLong(), 0);
    EXPECT_EQ(t->GetValueByName(r, "Genus").ToLongLong(), 0);
    EXPECT_LT(std::fabs(t->GetValueByName(r, "RelativeVolumeError").ToDouble()), 1e-9);
    // Euler: V - E + F = 2 per component of a closed genus-0 surface, E = 3F / 2.
    const long long V = t->GetValueByName(r, "Vertices").ToLongLong();
    const long long F = t->GetValueByName(r, "Triangles").ToLongLong();
    EXPECT_EQ(V - 3 * F / 2 + F, 2 * t->GetValueByName(r, "Components").ToLongLong());
  }
  // The innermost ball is one component; a shell is bounded by two spheres.
  EXPECT_EQ(t->GetValueByName(0, "Components").ToLongLong(), 1);
  EXPECT_EQ(t->GetValueByName(1, "Components").ToLongLong(), 2);

  vtkNew<vtkMultiBlockDataSet> bad;
  bad->DeepCopy(out);
  vtkPolyData* pd = vtkPolyData::SafeDownCast(bad->GetBlock(0));
  const vtkIdType ids[3] = { 0, 1, pd->GetNumberOfPoints() + 5 };
  pd->GetPolys()->ReplaceCellAtId(0, 3, ids);
  vtkNew<vtkMultiMaterialMeshQuality> qb;
  qb->SetInputData(bad);
  vtkNew<mmtest::ErrorObserver> errors;
  qb->AddObserver(vtkCommand::ErrorEvent, errors);
  qb->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  qb->Update();
  EXPECT_GT(errors->Errors, 0);
  EXPECT_NE(errors->ErrorText.find("does not have"), std::string::npos) << errors->ErrorText;
}

TEST(Flow, Capsid60)
{
  mmdata::LabelVolume v = mmdata::IcosahedralShell60(40);
  auto img = ToImage(v);
  Chain c(img);
  c.Flow->Update();
  CheckFlowOutput(c.Partition->GetOutput(0), c.Flow->GetOutput(), 1.0, 1.0, true);
  CheckVoxelCentres(c.Cure->GetOutput(), c.Flow->GetOutput());
  EXPECT_EQ(c.Flow->GetOutput()->GetNumberOfBlocks(), 60u);
}

TEST(Flow, BadInput)
{
  vtkNew<vtkMultiBlockDataSet> mb;
  vtkNew<vtkPolyData> quads; // a polygon with 4 points: not a triangle mesh
  vtkNew<vtkPoints> pts;
  for (int i = 0; i < 4; ++i)
    pts->InsertNextPoint(i & 1, i >> 1, 0);
  quads->SetPoints(pts);
  vtkNew<vtkCellArray> cells;
  const vtkIdType q[4] = { 0, 1, 3, 2 };
  cells->InsertNextCell(4, q);
  quads->SetPolys(cells);
  mb->SetBlock(0, quads);
  vtkNew<vtkConstrainedGeometricFlow> f;
  f->SetInputData(mb);
  vtkNew<mmtest::ErrorObserver> errors;
  f->AddObserver(vtkCommand::ErrorEvent, errors);
  f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  f->Update();
  EXPECT_GT(errors->Errors, 0);
  // A triangle naming a point its block does not have (ids 0..2 exist, 7 does not).
  {
    vtkNew<vtkMultiBlockDataSet> bad;
    vtkNew<vtkPolyData> tri;
    vtkNew<vtkPoints> p3;
    for (int i = 0; i < 3; ++i)
      p3->InsertNextPoint(i == 1, i == 2, 0);
    tri->SetPoints(p3);
    vtkNew<vtkCellArray> c3;
    const vtkIdType ids[3] = { 0, 1, 7 };
    c3->InsertNextCell(3, ids);
    tri->SetPolys(c3);
    bad->SetBlock(0, tri);
    vtkNew<vtkConstrainedGeometricFlow> h;
    h->SetInputData(bad);
    vtkNew<mmtest::ErrorObserver> e3;
    h->AddObserver(vtkCommand::ErrorEvent, e3);
    h->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, e3);
    h->Update();
    EXPECT_GT(e3->Errors, 0);
    EXPECT_NE(e3->ErrorText.find("point the block does not have"), std::string::npos)
      << e3->ErrorText;
  }
  // Empty multiblock: empty output, no error.
  vtkNew<vtkMultiBlockDataSet> empty;
  vtkNew<vtkConstrainedGeometricFlow> g;
  g->SetInputData(empty);
  vtkNew<mmtest::ErrorObserver> e2;
  g->AddObserver(vtkCommand::ErrorEvent, e2);
  g->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, e2);
  g->Update();
  EXPECT_EQ(e2->Errors, 0);
  EXPECT_EQ(g->GetOutput()->GetNumberOfBlocks(), 0u);
}

// Generalised winding number of a closed triangle mesh around q (solid angles, Van Oosterom and
// Strackee): 1 inside, 0 outside, whatever the mesh's shape.
double WindingNumber(const Mesh& m, const double* q)
{
  double sum = 0;
  for (std::size_t t = 0; t < m.NumberOfTriangles(); ++t)
  {
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = m.Points[3 * m.Triangles[3 * t] + k] - q[k];
      b[k] = m.Points[3 * m.Triangles[3 * t + 1] + k] - q[k];
      c[k] = m.Points[3 * m.Triangles[3 * t + 2] + k] - q[k];
    }
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
      a[2] * (b[0] * c[1] - b[1] * c[0]);
    const double den = la * lb * lc + (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * lc +
      (b[0] * c[0] + b[1] * c[1] + b[2] * c[2]) * la +
      (c[0] * a[0] + c[1] * a[1] + c[2] * a[2]) * lb;
    sum += 2 * std::atan2(det, den);
  }
  return sum / (4 * M_PI);
}

// The labels were sampled at voxel centres: after the flow every voxel centre (of the cured
// labels) is inside its own material's mesh and outside every other's. Checked by winding
// numbers on phantoms with junction curves and points, spacing 0.8.
TEST(Flow, VoxelCentresStayInTheirMaterial)
{
  for (int which = 0; which < 2; ++which)
  {
    SCOPED_TRACE(which ? "blobs" : "sphere");
    mmdata::LabelVolume v =
      which ? mmdata::RandomBlobs(16, 16, 16, 4, 11) : mmdata::Sphere(16, 5.3);
    auto img = ToImage(v, 0.8);
    Chain c(img);
    c.Flow->Update();
    vtkImageData* cured = c.Cure->GetOutput();
    vtkMultiBlockDataSet* out = c.Flow->GetOutput();
    const std::vector<Mesh> meshes = Meshes(out);
    std::vector<long long> labelOfBlock;
    for (unsigned b = 0; b < out->GetNumberOfBlocks(); ++b)
      labelOfBlock.push_back(static_cast<long long>(vtkPolyData::SafeDownCast(out->GetBlock(b))
                                                      ->GetFieldData()
                                                      ->GetArray("Label")
                                                      ->GetComponent(0, 0)));
    vtkDataArray* labels = cured->GetPointData()->GetScalars();
    long long wrong = 0, tested = 0;
    double maxMoved = 0;
    for (vtkIdType p = 0; p < cured->GetNumberOfPoints(); ++p)
    {
      double q[3];
      cured->GetPoint(p, q);
      const long long own = static_cast<long long>(labels->GetComponent(p, 0));
      for (std::size_t b = 0; b < meshes.size(); ++b)
      {
        const double w = WindingNumber(meshes[b], q);
        const double expected = labelOfBlock[b] == own ? 1.0 : 0.0;
        wrong += std::fabs(w - expected) > 0.5;
        ++tested;
      }
    }
    // The flow did move the surfaces (the check is not of the voxel faces).
    const std::vector<Mesh> start = Meshes(c.Partition->GetOutput(0));
    for (std::size_t b = 0; b < meshes.size(); ++b)
      for (std::size_t i = 0; i < meshes[b].Points.size(); ++i)
        maxMoved = std::max(maxMoved, std::fabs(meshes[b].Points[i] - start[b].Points[i]));
    std::cout << tested << " (voxel centre, material) pairs, " << wrong << " wrong; largest move "
              << maxMoved / 0.8 << " voxel\n";
    EXPECT_EQ(wrong, 0);
    CheckVoxelCentres(cured, out); // the ray-parity check used on the atlases agrees
    EXPECT_GT(maxMoved, 0.3 * 0.8);
  }
}

// The ray-parity check fails where it should: one voxel centre given another label than the
// one the mesh was made from is reported once per mesh that disagrees.
TEST(Flow, VoxelCentreCheckCatchesAWrongCentre)
{
  mmdata::LabelVolume v = mmdata::NestedShells(14, 3);
  auto img = ToImage(v, 0.8);
  Chain c(img);
  c.Partition->Update();
  vtkNew<vtkImageData> wrong;
  wrong->DeepCopy(c.Cure->GetOutput());
  vtkDataArray* a = wrong->GetPointData()->GetScalars();
  // The centre voxel (inside the innermost material) relabelled to the next one outward.
  const vtkIdType centre = (7 * 14 + 7) * 14 + 7;
  const double own = a->GetComponent(centre, 0);
  ASSERT_NE(own, 0.0);
  vtkMultiBlockDataSet* out = c.Partition->GetOutput(0);
  std::vector<Mesh> meshes = Meshes(out);
  std::vector<long long> labelOfMesh;
  double other = -1;
  for (unsigned b = 0; b < out->GetNumberOfBlocks(); ++b)
  {
    labelOfMesh.push_back(static_cast<long long>(vtkPolyData::SafeDownCast(out->GetBlock(b))
                                                   ->GetFieldData()
                                                   ->GetArray("Label")
                                                   ->GetComponent(0, 0)));
    if (labelOfMesh.back() != own && other < 0)
      other = labelOfMesh.back();
  }
  ASSERT_GE(other, 0);
  int dims[3];
  double origin[3], spacing[3];
  wrong->GetDimensions(dims);
  wrong->GetOrigin(origin);
  wrong->GetSpacing(spacing);
  std::vector<long long> values(static_cast<std::size_t>(a->GetNumberOfTuples()));
  for (vtkIdType p = 0; p < a->GetNumberOfTuples(); ++p)
    values[static_cast<std::size_t>(p)] = static_cast<long long>(a->GetComponent(p, 0));
  EXPECT_EQ(
    mmcheck::CheckVoxelCentreSides(meshes, labelOfMesh, values, dims, origin, spacing).Wrong, 0);
  values[static_cast<std::size_t>(centre)] = static_cast<long long>(other);
  const mmcheck::VoxelSides r =
    mmcheck::CheckVoxelCentreSides(meshes, labelOfMesh, values, dims, origin, spacing);
  EXPECT_EQ(r.Wrong, 2); // inside its own mesh, expected in the other's
  EXPECT_EQ(r.FirstWrongVoxel, centre);
}

TEST(Flow, AtlasesKeepEveryInvariant)
{
  for (const char* name : { "brodmann.nii.gz", "aal.nii.gz" })
  {
    const std::string path = std::string(MM_ATLAS_DIR) + "/" + name;
    // scripts/setup.sh installs mricron-data: a missing atlas is a failure, not a skip.
    ASSERT_TRUE(std::ifstream(path).good()) << path << " missing (apt-get install mricron-data)";
    SCOPED_TRACE(name);
    vtkNew<vtkNIFTIImageReader> r;
    r->SetFileName(path.c_str());
    vtkNew<vtkNonManifoldCure> cure;
    cure->SetInputConnection(r->GetOutputPort());
    cure->SetMinimumRegionSize(64);
    vtkNew<vtkMultiMaterialPartition> part;
    part->SetInputConnection(cure->GetOutputPort());
    vtkNew<vtkConstrainedGeometricFlow> flow;
    flow->SetInputConnection(part->GetOutputPort(0));
    flow->Update();
    EXPECT_EQ(flow->GetNumberOfRemainingIntersections(), 0);
    // The README's claims: every kept volume within 0.1 %, no triangle below 25 degrees.
    EXPECT_LE(flow->GetMaximumRelativeVolumeError(), 1e-3);
    vtkFieldData* fd = flow->GetOutput()->GetFieldData();
    EXPECT_GE(fd->GetArray("MinimumAngleAfter")->GetComponent(0, 0), 25.0 - 1e-9);
    EXPECT_EQ(fd->GetArray("ShareBelow25DegreesAfter")->GetComponent(0, 0), 0.0);
    // The test-side intersection check is quadratic per cell; on the atlases it runs too.
    CheckFlowOutput(part->GetOutput(0), flow->GetOutput(), 1.0, 1.0, true);
    CheckVoxelCentres(cure->GetOutput(), flow->GetOutput());
  }
}
