// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKStatistics.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkTable.h"
#include "vtkTypeInt64Array.h"

#include <string>

namespace
{
vtkTypeInt64Array* Column(vtkTable* t, const char* name)
{
  vtkNew<vtkTypeInt64Array> a;
  a->SetName(name);
  t->AddColumn(a);
  return a;
}
}

void mmTinyRegionTable(const mm::CureResult& r, vtkTable* t)
{
  t->Initialize();
  auto* it = Column(t, "Iteration");
  auto* loop = Column(t, "Loop");
  auto* thr = Column(t, "Threshold");
  auto* reg = Column(t, "Regions");
  auto* rem = Column(t, "RegionsRemoved");
  auto* rel = Column(t, "VoxelsRelabelled");
  for (std::size_t i = 0; i < r.Iterations.size(); ++i)
  {
    const auto& loops = r.Iterations[i].Tiny.Loops;
    for (std::size_t l = 0; l < loops.size(); ++l)
    {
      it->InsertNextValue(static_cast<vtkTypeInt64>(i + 1));
      loop->InsertNextValue(static_cast<vtkTypeInt64>(l + 1));
      thr->InsertNextValue(loops[l].Threshold);
      reg->InsertNextValue(loops[l].Regions);
      rem->InsertNextValue(loops[l].RegionsRemoved);
      rel->InsertNextValue(loops[l].VoxelsRelabelled);
    }
  }
}

void mmNonManifoldTable(const mm::CureResult& r, vtkTable* t)
{
  t->Initialize();
  auto* it = Column(t, "Iteration");
  auto* loop = Column(t, "Loop");
  auto* nv = Column(t, "NonManifoldVertices");
  auto* ne = Column(t, "NonManifoldEdges");
  auto* rel = Column(t, "VoxelsRelabelled");
  for (std::size_t i = 0; i < r.Iterations.size(); ++i)
  {
    const auto& loops = r.Iterations[i].NonManifold.Loops;
    for (std::size_t l = 0; l < loops.size(); ++l)
    {
      it->InsertNextValue(static_cast<vtkTypeInt64>(i + 1));
      loop->InsertNextValue(static_cast<vtkTypeInt64>(l + 1));
      nv->InsertNextValue(loops[l].Vertices);
      ne->InsertNextValue(loops[l].Edges);
      rel->InsertNextValue(loops[l].VoxelsRelabelled);
    }
  }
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
