// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultiMaterialMeshQuality.h"

#include "Kernels/mmMeshChecks.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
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

vtkStandardNewMacro(vtkMultiMaterialMeshQuality);

vtkMultiMaterialMeshQuality::vtkMultiMaterialMeshQuality() = default;
vtkMultiMaterialMeshQuality::~vtkMultiMaterialMeshQuality() = default;

int vtkMultiMaterialMeshQuality::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

int vtkMultiMaterialMeshQuality::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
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
  const char* dblNames[] = { "Volume", "VoxelVolume", "RelativeVolumeError", "Area",
    "MinimumAngle", "MedianMinimumAngle", "ShareBelow25Degrees", "MeanRadiusRatio" };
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

  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(input->NewTreeIterator());
  it->VisitOnlyLeavesOn();
  int leaf = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++leaf)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
    if (!pd)
    {
      vtkErrorMacro("Every block must be a vtkPolyData.");
      output->Initialize();
      return 0;
    }
    std::vector<double> pts(3 * static_cast<std::size_t>(pd->GetNumberOfPoints()));
    for (vtkIdType q = 0; q < pd->GetNumberOfPoints(); ++q)
      pd->GetPoint(q, &pts[3 * q]);
    std::vector<std::int64_t> tris;
    std::vector<std::int32_t> tris32;
    vtkIdType npts;
    const vtkIdType* ids;
    vtkCellArray* polys = pd->GetPolys();
    bool triangles = true;
    for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
    {
      if (npts != 3)
      {
        triangles = false;
        continue;
      }
      for (int a = 0; a < 3; ++a)
      {
        tris.push_back(ids[a]);
        tris32.push_back(static_cast<std::int32_t>(ids[a]));
      }
    }
    if (!triangles)
      vtkWarningMacro("Block " << leaf << " has non-triangle polygons; they are not counted.");
    const mm::MeshTopology topo = mm::AnalyzeTopology(pts.size() / 3, tris);
    const mm::QualitySummary q = mm::SummarizeQuality(pts, tris32);
    double volume = 0, area = 0;
    for (std::size_t t = 0; t < tris.size() / 3; ++t)
    {
      const double* a = &pts[3 * tris[3 * t]];
      const double* b = &pts[3 * tris[3 * t + 1]];
      const double* c = &pts[3 * tris[3 * t + 2]];
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double cr[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      area += 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    }
    const char* blockName = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
    name->InsertNextValue(blockName ? blockName : std::to_string(leaf));
    vtkDataArray* lab = pd->GetFieldData()->GetArray("Label");
    vtkDataArray* vv = pd->GetFieldData()->GetArray("VoxelVolume");
    const double voxelVolume = vv && vv->GetNumberOfTuples() ? vv->GetComponent(0, 0) : 0.0;
    const std::int64_t iv[] = { lab && lab->GetNumberOfTuples() ? static_cast<std::int64_t>(lab->GetComponent(0, 0)) : leaf,
      q.Triangles, topo.Vertices, topo.Closed() ? 1 : 0, topo.BoundaryEdges, topo.NonManifoldEdges,
      topo.NonManifoldVertices, topo.MisorientedEdges, topo.Components, topo.Genus };
    for (std::size_t c = 0; c < ints.size(); ++c)
      ints[c]->InsertNextValue(iv[c]);
    const double dv[] = { volume, voxelVolume,
      voxelVolume > 0 ? (volume - voxelVolume) / voxelVolume : 0.0, area, q.MinimumAngle,
      q.MedianMinimumAngle, q.ShareBelow25, q.MeanRadiusRatio };
    for (std::size_t c = 0; c < dbls.size(); ++c)
      dbls[c]->InsertNextValue(dv[c]);
    std::set<long long> others;
    if (vtkDataArray* bl = pd->GetCellData()->GetArray("BoundaryLabels"))
      if (bl->GetNumberOfComponents() == 2)
        for (vtkIdType t = 0; t < bl->GetNumberOfTuples(); ++t)
          others.insert(static_cast<long long>(bl->GetComponent(t, 1)));
    std::ostringstream s;
    for (auto o = others.begin(); o != others.end(); ++o)
      s << (o == others.begin() ? "" : " ") << *o;
    shares->InsertNextValue(s.str());
  }
  return 1;
}

void vtkMultiMaterialMeshQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
