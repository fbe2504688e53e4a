// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmRunReport.h
 * @brief What a run of the pipeline reports: the `--stats` JSON of mmmesh and its console
 * summary, from the stage filters' figures and the quality table.
 *
 * JSON (written with jsoncpp): "input", "threads", "times" (seconds per stage and "total"),
 * when the cures ran "tinyRegionLoops" and "nonManifoldLoops" (the rows of the cure filter's
 * tables) and "voxelsRelabelled", when the flow ran "flow" (iterations, rejectedMoves,
 * intersectionRepairs, remainingIntersections, maximumRelativeVolumeError,
 * maximumDisplacementVoxels and the Before/After quality figures of the multiblock's field
 * data), "materials" (the rows of vtkMultiMaterialMeshQuality's table), and when label tables
 * were used "labelTable" (files, namedMaterials, warnings). Integer columns are
 * JSON integers, NaN and infinities null.
 */
#ifndef mmRunReport_h
#define mmRunReport_h

#include "MultiMaterialFiltersModule.h" // For export macro

#include <string>  // For std::string
#include <utility> // For std::pair
#include <vector>  // For std::vector

class vtkConstrainedGeometricFlow;
class vtkMultiBlockDataSet;
class vtkNonManifoldCure;
class vtkTable;
class mmOutputFiles;

struct mmRunReport
{
  std::string Input;
  std::string Output;
  int Threads = 1;
  std::vector<std::pair<std::string, double>> Times; ///< Stage name, seconds, in order.
  vtkNonManifoldCure* Cure = nullptr;                ///< Null when the cures did not run.
  vtkConstrainedGeometricFlow* Flow = nullptr;       ///< Null when the flow did not run.
  vtkMultiBlockDataSet* Meshes = nullptr;
  vtkTable* Quality = nullptr;                 ///< vtkMultiMaterialMeshQuality's output for Meshes.
  std::vector<std::string> LabelTables;        ///< The label tables used (none: no key).
  long long NamedMaterials = 0;                ///< Material blocks named from them.
  std::vector<std::string> LabelTableWarnings; ///< Their warnings, one line each.
};

/// The report as JSON text.
MULTIMATERIALFILTERS_EXPORT std::string mmRunReportJson(const mmRunReport& report);
/// Write mmRunReportJson to `file`, staged in `files` (mmOutputFiles); false with a one-line
/// reason.
MULTIMATERIALFILTERS_EXPORT bool mmWriteRunReport(
  const mmRunReport& report, const std::string& file, mmOutputFiles& files, std::string& error);
/// The console summary: times, cure figures, mesh checks, flow figures (several lines).
MULTIMATERIALFILTERS_EXPORT std::string mmRunReportSummary(const mmRunReport& report);

#endif
