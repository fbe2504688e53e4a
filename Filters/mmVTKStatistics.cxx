// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKStatistics.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkTable.h"
#include "vtkTypeInt64Array.h"

#include <initializer_list>
#include <string>
#include <vector>

namespace
{
vtkTypeInt64Array* Column(vtkTable* t, const char* name)
{
  vtkNew<vtkTypeInt64Array> a;
  a->SetName(name);
  t->AddColumn(a);
  return a;
}

/// The table of one kind of cure loop (cleared first): a row per loop of every outer iteration,
/// columns Iteration, Loop (both from 1), then `names`, the values row(loop) in that order.
template <typename LoopsOf, typename Row>
void LoopTable(const mm::CureResult& r, vtkTable* t, std::initializer_list<const char*> names,
  LoopsOf loopsOf, Row row)
{
  t->Initialize();
  std::vector<vtkTypeInt64Array*> columns{ Column(t, "Iteration"), Column(t, "Loop") };
  for (const char* name : names)
    columns.push_back(Column(t, name));
  for (std::size_t i = 0; i < r.Iterations.size(); ++i)
  {
    const auto& loops = loopsOf(r.Iterations[i]);
    for (std::size_t l = 0; l < loops.size(); ++l)
    {
      columns[0]->InsertNextValue(static_cast<vtkTypeInt64>(i + 1));
      columns[1]->InsertNextValue(static_cast<vtkTypeInt64>(l + 1));
      const std::vector<vtkTypeInt64> values = row(loops[l]);
      for (std::size_t c = 0; c < values.size(); ++c)
        columns[2 + c]->InsertNextValue(values[c]);
    }
  }
}
}

void mmTinyRegionTable(const mm::CureResult& r, vtkTable* t)
{
  LoopTable(
    r, t, { "Threshold", "Regions", "RegionsRemoved", "VoxelsRelabelled" },
    [](const mm::CureIteration& it) -> const auto& { return it.Tiny.Loops; },
    [](const auto& loop)
    {
      return std::vector<vtkTypeInt64>{ loop.Threshold, loop.Regions, loop.RegionsRemoved,
        loop.VoxelsRelabelled };
    });
}

void mmNonManifoldTable(const mm::CureResult& r, vtkTable* t)
{
  LoopTable(
    r, t, { "NonManifoldVertices", "NonManifoldEdges", "VoxelsRelabelled" },
    [](const mm::CureIteration& it) -> const auto& { return it.NonManifold.Loops; },
    [](const auto& loop) {
      return std::vector<vtkTypeInt64>{ loop.Vertices, loop.Edges, loop.VoxelsRelabelled };
    });
}

void mmAddTableToFieldData(vtkTable* table, const char* prefix, vtkFieldData* fd)
{
  for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c)
  {
    vtkAbstractArray* col = table->GetColumn(c);
    vtkAbstractArray* copy = col->NewInstance();
    copy->DeepCopy(col);
    const std::string name = std::string(prefix) + col->GetName();
    copy->SetName(name.c_str());
    fd->RemoveArray(name.c_str());
    fd->AddArray(copy);
    copy->Delete();
  }
}

void mmSetScalar(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->RemoveArray(name);
  fd->AddArray(a);
}

void mmAddFlowFigures(vtkFieldData* fd, const mm::FlowResult& r)
{
  mmSetScalar(fd, "FlowIterations", r.Iterations);
  mmSetScalar(fd, "RejectedMoves", static_cast<double>(r.RejectedMoves));
  mmSetScalar(fd, "IntersectionRepairs", static_cast<double>(r.IntersectionRepairs));
  mmSetScalar(fd, "RemainingIntersections", static_cast<double>(r.RemainingIntersections));
  mmSetScalar(fd, "MaximumRelativeVolumeError", r.MaximumRelativeVolumeError);
  mmSetScalar(fd, "MaximumDisplacementVoxels", r.MaximumDisplacement);
}

void mmAddQuality(vtkFieldData* fd, const mm::QualitySummary& q, const char* suffix)
{
  const std::string s = suffix;
  mmSetScalar(fd, ("MinimumAngle" + s).c_str(), q.MinimumAngle);
  mmSetScalar(fd, ("MedianMinimumAngle" + s).c_str(), q.MedianMinimumAngle);
  mmSetScalar(fd, ("ShareBelow25Degrees" + s).c_str(), q.ShareBelow25);
  mmSetScalar(fd, ("MinimumRadiusRatio" + s).c_str(), q.MinimumRadiusRatio);
  mmSetScalar(fd, ("MeanRadiusRatio" + s).c_str(), q.MeanRadiusRatio);
  vtkNew<vtkIdTypeArray> h;
  h->SetName((std::string("MinimumAngleHistogram") + suffix).c_str());
  for (const auto c : q.AngleHistogram)
    h->InsertNextValue(c);
  fd->RemoveArray(h->GetName());
  fd->AddArray(h);
}
