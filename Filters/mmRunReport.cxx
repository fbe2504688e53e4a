// SPDX-License-Identifier: BSD-3-Clause
#include "mmRunReport.h"
#include "mmOutputFiles.h"

#include "vtkAbstractArray.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNonManifoldCure.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkVariant.h"
#include "vtk_jsoncpp.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace
{
Json::Value Number(double v)
{
  return std::isfinite(v) ? Json::Value(v) : Json::Value(Json::nullValue);
}

/// One JSON object per row; integer columns as integers, strings as strings.
Json::Value TableRows(vtkTable* t)
{
  Json::Value rows(Json::arrayValue);
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
  {
    Json::Value row(Json::objectValue);
    for (vtkIdType c = 0; c < t->GetNumberOfColumns(); ++c)
    {
      vtkAbstractArray* col = t->GetColumn(c);
      vtkDataArray* numbers = vtkDataArray::SafeDownCast(col);
      if (auto* s = vtkStringArray::SafeDownCast(col))
        row[col->GetName()] = s->GetValue(r);
      else if (numbers && numbers->GetDataType() != VTK_FLOAT &&
        numbers->GetDataType() != VTK_DOUBLE)
        row[col->GetName()] = Json::Int64(numbers->GetVariantValue(r).ToTypeInt64());
      else if (numbers)
        row[col->GetName()] = Number(numbers->GetComponent(r, 0));
      else
        row[col->GetName()] = col->GetVariantValue(r).ToString();
    }
    rows.append(row);
  }
  return rows;
}

double TotalTime(const mmRunReport& r)
{
  double total = 0;
  for (const auto& t : r.Times)
    total += t.second;
  return total;
}

/// The sums over the quality table's rows the summary prints.
struct QualityTotals
{
  long long Materials = 0, Triangles = 0, NotClosed = 0, NonManifoldEdges = 0,
            NonManifoldVertices = 0;
  double WorstVolumeError = 0, MinimumAngle = 180, Below25 = 0;
};
QualityTotals Totals(vtkTable* table)
{
  QualityTotals q;
  if (!table)
    return q;
  q.Materials = table->GetNumberOfRows();
  for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
  {
    const long long n = table->GetValueByName(r, "Triangles").ToLongLong();
    q.Triangles += n;
    q.NotClosed += table->GetValueByName(r, "Closed").ToInt() ? 0 : 1;
    q.NonManifoldEdges += table->GetValueByName(r, "NonManifoldEdges").ToLongLong();
    q.NonManifoldVertices += table->GetValueByName(r, "NonManifoldVertices").ToLongLong();
    q.WorstVolumeError = std::max(
      q.WorstVolumeError, std::fabs(table->GetValueByName(r, "RelativeVolumeError").ToDouble()));
    q.MinimumAngle = std::min(q.MinimumAngle, table->GetValueByName(r, "MinimumAngle").ToDouble());
    q.Below25 += table->GetValueByName(r, "ShareBelow25Degrees").ToDouble() * n;
  }
  return q;
}

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}
} // namespace

std::string mmRunReportJson(const mmRunReport& r)
{
  Json::Value root(Json::objectValue);
  root["input"] = r.Input;
  root["threads"] = r.Threads;
  Json::Value times(Json::objectValue);
  for (const auto& t : r.Times)
    times[t.first] = t.second;
  times["total"] = TotalTime(r);
  root["times"] = times;
  if (r.Cure)
  {
    root["tinyRegionLoops"] = TableRows(r.Cure->GetTinyRegionStatistics());
    root["nonManifoldLoops"] = TableRows(r.Cure->GetNonManifoldStatistics());
    root["voxelsRelabelled"] = Json::Int64(r.Cure->GetNumberOfVoxelsRelabelled());
    Json::Value vanished(Json::arrayValue);
    vtkFieldData* fd = r.Cure->GetOutput() ? r.Cure->GetOutput()->GetFieldData() : nullptr;
    vtkDataArray* values = fd ? fd->GetArray("VanishedLabels") : nullptr;
    vtkStringArray* reasons =
      fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray("VanishedLabelReasons")) : nullptr;
    for (vtkIdType i = 0; values && i < values->GetNumberOfTuples(); ++i)
    {
      Json::Value one(Json::objectValue);
      one["label"] = Json::Int64(values->GetVariantValue(i).ToTypeInt64());
      one["reason"] = reasons && i < reasons->GetNumberOfValues() ? reasons->GetValue(i) : "";
      vanished.append(one);
    }
    root["vanishedLabels"] = vanished;
  }
  if (r.Flow)
  {
    Json::Value flow(Json::objectValue);
    flow["iterations"] = r.Flow->GetNumberOfIterationsDone();
    flow["rejectedMoves"] = Json::Int64(r.Flow->GetNumberOfRejectedMoves());
    flow["intersectionRepairs"] = Json::Int64(r.Flow->GetNumberOfIntersectionRepairs());
    flow["remainingIntersections"] = Json::Int64(r.Flow->GetNumberOfRemainingIntersections());
    flow["maximumRelativeVolumeError"] = Number(r.Flow->GetMaximumRelativeVolumeError());
    flow["maximumDisplacementVoxels"] = Number(r.Flow->GetMaximumDisplacementDone());
    if (r.Meshes)
    {
      vtkFieldData* fd = r.Meshes->GetFieldData();
      for (const char* q : { "MinimumAngle", "MedianMinimumAngle", "ShareBelow25Degrees",
             "MinimumRadiusRatio", "MeanRadiusRatio" })
        for (const char* when : { "Before", "After" })
          if (vtkDataArray* a = fd->GetArray((std::string(q) + when).c_str()))
            flow[std::string(q) + when] = Number(a->GetComponent(0, 0));
    }
    root["flow"] = flow;
  }
  root["materials"] = r.Quality ? TableRows(r.Quality) : Json::Value(Json::arrayValue);
  if (!r.LabelTables.empty())
  {
    Json::Value table(Json::objectValue), files(Json::arrayValue), warnings(Json::arrayValue);
    for (const auto& f : r.LabelTables)
      files.append(f);
    for (const auto& w : r.LabelTableWarnings)
      warnings.append(w);
    table["files"] = files;
    table["namedMaterials"] = Json::Int64(r.NamedMaterials);
    table["warnings"] = warnings;
    root["labelTable"] = table;
  }
  Json::StreamWriterBuilder builder;
  builder["indentation"] = "  ";
  builder["precision"] = 12;
  return Json::writeString(builder, root) + "\n";
}

bool mmWriteRunReport(
  const mmRunReport& report, const std::string& file, mmOutputFiles& files, std::string& error)
{
  return files.Write(file, mmRunReportJson(report), error);
}

std::string mmRunReportSummary(const mmRunReport& r)
{
  std::string s = "mmmesh: " + r.Input + " -> " + r.Output + "\n";
  for (const auto& t : r.Times)
    s += Format("  %-10s %8.3f s\n", t.first.c_str(), t.second);
  s += Format("  %-10s %8.3f s (%d threads)\n", "total", TotalTime(r), r.Threads);
  if (r.Cure)
    s += Format("  cures: %d outer iterations, %lld voxels relabelled, %lld non-manifold "
                "vertices and %lld edges in the input\n",
      r.Cure->GetNumberOfIterations(),
      static_cast<long long>(r.Cure->GetNumberOfVoxelsRelabelled()),
      static_cast<long long>(r.Cure->GetInitialNonManifoldVertices()),
      static_cast<long long>(r.Cure->GetInitialNonManifoldEdges()));
  const QualityTotals q = Totals(r.Quality);
  s += Format("  materials: %lld, triangles (per-material sum): %lld, not closed: %lld, "
              "non-manifold edges: %lld, vertices: %lld\n",
    q.Materials, q.Triangles, q.NotClosed, q.NonManifoldEdges, q.NonManifoldVertices);
  s += Format("  worst relative volume error: %.3g %%, smallest angle: %.2f deg, below 25 deg: "
              "%.2f %%\n",
    100 * q.WorstVolumeError, q.MinimumAngle, q.Triangles ? 100.0 * q.Below25 / q.Triangles : 0.0);
  if (!r.LabelTables.empty())
  {
    std::string files;
    for (const auto& f : r.LabelTables)
      files += (files.empty() ? "" : ", ") + f;
    s += Format("  label table: %lld materials named from ", r.NamedMaterials) + files + "\n";
  }
  if (r.Flow)
    s += Format("  flow: %d iterations, %lld rejected moves, %lld intersection repairs, "
                "%lld intersecting pairs left\n",
      r.Flow->GetNumberOfIterationsDone(),
      static_cast<long long>(r.Flow->GetNumberOfRejectedMoves()),
      static_cast<long long>(r.Flow->GetNumberOfIntersectionRepairs()),
      static_cast<long long>(r.Flow->GetNumberOfRemainingIntersections()));
  return s;
}
