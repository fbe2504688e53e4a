// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialMeshQuality.h"

#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmParallel.h"
#include "mmVTKComplex.h"
#include "mmVTKFilter.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTypeInt64Array.h"

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMultiMaterialMeshQuality);

vtkMultiMaterialMeshQuality::vtkMultiMaterialMeshQuality() = default;
vtkMultiMaterialMeshQuality::~vtkMultiMaterialMeshQuality() = default;

int vtkMultiMaterialMeshQuality::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

int vtkMultiMaterialMeshQuality::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  return mmRequestWholeInputExtent(inputVector);
}

int vtkMultiMaterialMeshQuality::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMultiBlockDataSet* input = vtkMultiBlockDataSet::GetData(inputVector[0]);
  vtkTable* output = vtkTable::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("Input must be a vtkMultiBlockDataSet.");
    return 0;
  }
  output->Initialize();
  vtkNew<vtkStringArray> name, shares;
  name->SetName("Name");
  shares->SetName("SharesWith");
  const char* intNames[] = { "Label", "Triangles", "Vertices", "Closed", "BoundaryEdges",
    "NonManifoldEdges", "NonManifoldVertices", "MisorientedEdges", "Components", "Genus" };
  const char* dblNames[] = { "Volume", "VoxelVolume", "RelativeVolumeError", "Area", "MinimumAngle",
    "MedianMinimumAngle", "ShareBelow25Degrees", "MeanRadiusRatio" };
  std::vector<vtkSmartPointer<vtkTypeInt64Array>> ints;
  std::vector<vtkSmartPointer<vtkDoubleArray>> dbls;
  output->AddColumn(name);
  for (const char* n : intNames)
  {
    ints.push_back(vtkSmartPointer<vtkTypeInt64Array>::New());
    ints.back()->SetName(n);
    output->AddColumn(ints.back());
  }
  for (const char* n : dblNames)
  {
    dbls.push_back(vtkSmartPointer<vtkDoubleArray>::New());
    dbls.back()->SetName(n);
    output->AddColumn(dbls.back());
  }
  output->AddColumn(shares);
  if (mmOutputPiece(request, outputVector) > 0)
  {
    return 1; // piece 0 has the rows
  }

  // The leaves in order (names from the tree), then every block's figures in parallel (each
  // task reads one block only), then the rows in order.
  std::vector<vtkPolyData*> blocks;
  std::vector<std::string> blockNames;
  {
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(input->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
      if (!pd)
      {
        vtkErrorMacro("Every block must be a vtkPolyData.");
        output->Initialize();
        return 0;
      }
      const char* blockName = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
      blocks.push_back(pd);
      blockNames.push_back(blockName ? blockName : std::to_string(blocks.size() - 1));
    }
  }
  struct Figures
  {
    mm::MeshTopology Topology;
    mm::QualitySummary Quality;
    double Volume = 0, Area = 0;
    bool OnlyTriangles = true;
    bool BadPointIds = false;
    std::set<long double> Others; ///< Exact for every 64-bit label (mmExactLabelValue).
  };
  std::vector<Figures> figures(blocks.size());
  // Largest blocks first, one block per task (blocks differ in size by orders of magnitude).
  std::vector<std::size_t> order(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b)
    order[b] = b;
  std::stable_sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b)
    { return blocks[a]->GetNumberOfPolys() > blocks[b]->GetNumberOfPolys(); });
  mm::ParallelForEach(static_cast<std::int64_t>(blocks.size()),
    [&](int, std::int64_t i)
    {
      const std::size_t b = order[static_cast<std::size_t>(i)];
      vtkPolyData* pd = blocks[b];
      Figures& f = figures[b];
      const vtkIdType np = pd->GetNumberOfPoints();
      std::vector<double> pts(3 * static_cast<std::size_t>(np));
      auto* d =
        pd->GetPoints() ? vtkDoubleArray::SafeDownCast(pd->GetPoints()->GetData()) : nullptr;
      if (d)
        std::copy_n(d->GetPointer(0), pts.size(), pts.data());
      else
        for (vtkIdType q = 0; q < np; ++q)
          pd->GetPoint(q, &pts[3 * q]);
      vtkCellArray* polys = pd->GetPolys();
      std::vector<std::int64_t> tris;
      std::vector<std::int32_t> tris32;
      tris.reserve(3 * static_cast<std::size_t>(polys->GetNumberOfCells()));
      tris32.reserve(tris.capacity());
      vtkNew<vtkIdList> scratch;
      for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
      {
        vtkIdType n;
        const vtkIdType* ids;
        polys->GetCellAtId(c, n, ids, scratch);
        if (n != 3)
        {
          f.OnlyTriangles = false;
          continue;
        }
        for (int a = 0; a < 3; ++a)
        {
          if (ids[a] < 0 || ids[a] >= np)
          {
            f.BadPointIds = true;
            return;
          }
          tris.push_back(ids[a]);
          tris32.push_back(static_cast<std::int32_t>(ids[a]));
        }
      }
      f.Topology = mm::AnalyzeTopology(pts.size() / 3, tris);
      f.Quality = mm::SummarizeQuality(pts, tris32);
      for (std::size_t t = 0; t < tris.size() / 3; ++t)
      {
        const double* a = &pts[3 * tris[3 * t]];
        const double* bb = &pts[3 * tris[3 * t + 1]];
        const double* c = &pts[3 * tris[3 * t + 2]];
        f.Volume += (a[0] * (bb[1] * c[2] - bb[2] * c[1]) - a[1] * (bb[0] * c[2] - bb[2] * c[0]) +
                      a[2] * (bb[0] * c[1] - bb[1] * c[0])) /
          6.0;
        const double u[3] = { bb[0] - a[0], bb[1] - a[1], bb[2] - a[2] };
        const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
        const double cr[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
          u[0] * w[1] - u[1] * w[0] };
        f.Area += 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
      }
      // The neighbours: runs of equal values are common (faces come in patches), so a value is
      // inserted only when it differs from the one before.
      if (vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels"))
        if (bl->GetNumberOfComponents() == 2)
        {
          bool first = true;
          long double last = 0;
          for (vtkIdType t = 0; t < bl->GetNumberOfTuples(); ++t)
          {
            const long double o = mmExactLabelValue(bl, t, 1);
            if (first || o != last)
              f.Others.insert(o);
            first = false;
            last = o;
          }
        }
    });
  for (const Figures& f : figures)
    if (f.BadPointIds)
    {
      vtkErrorMacro("A block has a polygon naming a point it does not have.");
      output->Initialize();
      return 0;
    }
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    vtkPolyData* pd = blocks[b];
    const Figures& f = figures[b];
    const mm::MeshTopology& topo = f.Topology;
    const mm::QualitySummary& q = f.Quality;
    const int leaf = static_cast<int>(b);
    if (!f.OnlyTriangles)
      vtkWarningMacro("Block " << leaf << " has non-triangle polygons; they are not counted.");
    name->InsertNextValue(blockNames[b]);
    vtkDataArray* lab = pd->GetFieldData()->GetArray("Label");
    vtkDataArray* vv = pd->GetFieldData()->GetArray("VoxelVolume");
    const double voxelVolume = vv && vv->GetNumberOfTuples() ? vv->GetComponent(0, 0) : 0.0;
    const std::int64_t label =
      lab && lab->GetNumberOfTuples() ? static_cast<std::int64_t>(mmExactLabelValue(lab)) : leaf;
    const std::int64_t iv[] = { label, q.Triangles, topo.Vertices, topo.Closed() ? 1 : 0,
      topo.BoundaryEdges, topo.NonManifoldEdges, topo.NonManifoldVertices, topo.MisorientedEdges,
      topo.Components, topo.Genus };
    for (std::size_t c = 0; c < ints.size(); ++c)
      ints[c]->InsertNextValue(iv[c]);
    const double dv[] = { f.Volume, voxelVolume,
      voxelVolume > 0 ? (f.Volume - voxelVolume) / voxelVolume : 0.0, f.Area, q.MinimumAngle,
      q.MedianMinimumAngle, q.ShareBelow25, q.MeanRadiusRatio };
    for (std::size_t c = 0; c < dbls.size(); ++c)
      dbls[c]->InsertNextValue(dv[c]);
    std::ostringstream s;
    for (auto o = f.Others.begin(); o != f.Others.end(); ++o)
      s << (o == f.Others.begin() ? "" : " ") << mmExactLabelText(*o);
    shares->InsertNextValue(s.str());
  }
  return 1;
}

void vtkMultiMaterialMeshQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
