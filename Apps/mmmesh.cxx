// SPDX-License-Identifier: BSD-3-Clause
// mmmesh: label volume -> one closed, shared, smoothed triangle mesh per material.
//   mmmesh [options] INPUT OUTPUT
// Exit status: 0 success, 2 bad usage or bad input (one-line reason on stderr), 1 failure.
// Argument parsing only: reading, the pipeline (vtkMultiMaterialMesh), writing and the report
// are the library's (mmIO.h, mmRunReport.h).

#include "Kernels/mmParallel.h"
#include "Kernels/mmTiming.h"

#include "mmIO.h"
#include "mmLabelTable.h"
#include "mmOutputFiles.h"
#include "mmRunReport.h"
#include "mmSolverExport.h"

#include "vtkCommand.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkMultiMaterialRemesh.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkOutputWindow.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <malloc.h>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace
{

const char* Usage =
  "usage: mmmesh [options] INPUT OUTPUT\n"
  "  INPUT   label volume: .nii .nii.gz .mha .mhd .vti .nrrd (integral labels)\n"
  "  OUTPUT  .vtm (one block per material), a directory (one file per material) or, with\n"
  "          --format smesh|poly|msh|geo|mesh, one file holding the whole complex\n"
  "options:\n"
  "  --min-region N       tiny-region threshold in voxels (default 64; 1 disables)\n"
  "  --iterations N       geometric flow iterations (default 8)\n"
  "  --no-smooth          stop after the partition (voxel-face meshes)\n"
  "  --edge-length L      remesh after the flow: conforming isotropic remeshing with target\n"
  "                       edge length L voxels (0.5 to 100; default: no remeshing)\n"
  "  --adaptive           with --edge-length: local edge lengths follow curvature (L the\n"
  "                       longest, down to 0.4 L where the radius of curvature is small)\n"
  "                       and thickness (at most half of it on thin sheets and gaps)\n"
  "  --no-cure            skip the tiny-region and non-manifold cures\n"
  "  --background L       background label (default 0)\n"
  "  --format F           per-material file format for a directory OUTPUT: vtp|stl|ply|obj;\n"
  "                       or the whole complex in one file for tet meshers and solvers:\n"
  "                       smesh|poly (TetGen), msh (Gmsh 4.1), geo (for gmsh -3: OUT.geo and\n"
  "                       OUT-surfaces.msh), mesh (MEDIT); patches tagged by their two\n"
  "                       labels, one region per material component\n"
  "  --write-labels FILE  write the cured label volume (.vti or .nii/.nii.gz)\n"
  "  --labels-table FILE  label names and colours (MRIcron .txt/.lut, ITK-SNAP, FreeSurfer,\n"
  "                       Slicer .ctbl; repeat to combine); default: INPUT's own tables,\n"
  "                       X.nii.txt or X.txt and X.nii.lut or X.lut beside X.nii.gz\n"
  "  --no-labels-table    no label table (blocks and files named by label number)\n"
  "  --stats FILE.json    write per-stage times, cure loops, per-material statistics\n"
  "  --threads N          threads (default: the cores this process may run on)\n"
  "  --quiet              print nothing but errors and warnings\n"
  "  -h, --help           this help\n";

int Fail(int code, const std::string& message)
{
  std::cerr << "mmmesh: " << message << "\n";
  return code;
}

// Keeps VTK's own messages (readers' parsers, ...) off the terminal: the reasons come from the
// observed objects.
class QuietOutputWindow : public vtkOutputWindow
{
public:
  static QuietOutputWindow* New() { return new QuietOutputWindow; }
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char*) override {}
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}
};

// Progress bar of one stage on stderr (only when it is a terminal).
class ProgressBar : public vtkCommand
{
public:
  static ProgressBar* New() { return new ProgressBar; }
  /// A bar for `stage`, ended by a new line when the stage ends (the stage keeps it alive).
  static void On(vtkAlgorithm* stage, const char* name)
  {
    vtkNew<ProgressBar> bar;
    bar->Stage = name;
    stage->AddObserver(vtkCommand::ProgressEvent, bar);
    stage->AddObserver(vtkCommand::EndEvent, bar);
  }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::EndEvent)
    {
      std::fprintf(stderr, "\n");
      return;
    }
    const double f = *static_cast<double*>(data);
    const int width = 30, filled = static_cast<int>(f * width);
    std::fprintf(stderr, "\r%-34s [%.*s%*s] %3d%%", this->Stage.c_str(), filled,
      "##############################", width - filled, "", static_cast<int>(100 * f));
    std::fflush(stderr);
  }
  std::string Stage;
};

struct Options
{
  long long MinRegion = 64;
  int Iterations = -1;   // -1: the flow filter's default
  double EdgeLength = 0; // --edge-length; 0: no remeshing
  bool Adaptive = false; // --adaptive
  bool Smooth = true, Cure = true, Quiet = false, NoLabelTables = false;
  std::vector<std::string> LabelTables; // --labels-table, in order
  long long Background = 0;
  int Threads = mm::AvailableCores(); // the cores this process may run on
  std::string Format, LabelsFile, StatsFile, Input, Output;
};

/// True when path `out` names the file `in` (after resolving links, `..` and the like): writing
/// it would destroy the input.
bool SameFile(const std::string& in, const std::string& out)
{
  std::error_code ec;
  if (std::filesystem::equivalent(in, out, ec))
    return true;
  const auto a = std::filesystem::weakly_canonical(in, ec);
  if (ec)
    return false;
  const auto b = std::filesystem::weakly_canonical(out, ec);
  return !ec && a == b;
}

/// Parse the command line into `o`: -1 to go on, else the exit status (0 after --help).
int Parse(int argc, char* argv[], Options& o)
{
  std::vector<std::string> positional;
  auto number = [&](int& i, const std::string& opt, long long lo, long long hi, long long& out)
  {
    if (i + 1 >= argc)
      return opt + " needs a value";
    char* end = nullptr;
    const long long v = std::strtoll(argv[++i], &end, 10);
    if (!end || *end || v < lo || v > hi)
      return opt + ": '" + argv[i] + "' is not an integer in [" + std::to_string(lo) + ", " +
        std::to_string(hi) + "]";
    out = v;
    return std::string();
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    std::string err;
    long long v = 0;
    if (a == "-h" || a == "--help")
    {
      std::cout << Usage;
      return 0;
    }
    else if (a == "--min-region")
      err = number(i, a, 1, 1LL << 40, o.MinRegion);
    else if (a == "--iterations")
      err = number(i, a, 0, 10000, v), o.Iterations = static_cast<int>(v);
    else if (a == "--adaptive")
      o.Adaptive = true;
    else if (a == "--edge-length")
    {
      char* end = nullptr;
      const double v = i + 1 < argc ? std::strtod(argv[++i], &end) : 0;
      if (!end || *end || !(v >= 0.5 && v <= 100))
        err = a + " needs a number of voxels in [0.5, 100]";
      else
        o.EdgeLength = v;
    }
    else if (a == "--threads")
      err = number(i, a, 1, 1024, v), o.Threads = static_cast<int>(v);
    else if (a == "--background")
      err = number(i, a, -(1LL << 62), 1LL << 62, o.Background);
    else if (a == "--no-smooth")
      o.Smooth = false;
    else if (a == "--no-cure")
      o.Cure = false;
    else if (a == "--quiet")
      o.Quiet = true;
    else if (a == "--no-labels-table")
      o.NoLabelTables = true;
    else if (a == "--labels-table")
    {
      if (i + 1 >= argc)
        err = a + " needs a value";
      else
        o.LabelTables.emplace_back(argv[++i]);
    }
    else if (a == "--format" || a == "--write-labels" || a == "--stats")
    {
      if (i + 1 >= argc)
        err = a + " needs a value";
      else
        (a == "--format" ? o.Format : a == "--stats" ? o.StatsFile : o.LabelsFile) = argv[++i];
    }
    else if (a.size() > 1 && a[0] == '-')
      err = "unknown option " + a + " (see --help)";
    else
      positional.push_back(a);
    if (!err.empty())
      return Fail(2, err);
  }
  if (positional.size() != 2)
    return Fail(2, "expected INPUT and OUTPUT (see --help)");
  if (o.Adaptive && !(o.EdgeLength > 0))
    return Fail(2, "--adaptive needs --edge-length L");
  o.Input = positional[0];
  o.Output = positional[1];
  // One rule for every output: none may be the input.
  for (const auto& out : { std::make_pair("OUTPUT", o.Output),
         std::make_pair("--write-labels", o.LabelsFile), std::make_pair("--stats", o.StatsFile) })
    if (!out.second.empty() && SameFile(o.Input, out.second))
      return Fail(2,
        std::string(out.first) + " " + out.second + " is the input file: refusing to overwrite it");
  if (!o.Format.empty() && !mmIsMeshFormat(o.Format) && !mmIsSolverFormat(o.Format))
    return Fail(2,
      "--format must be " + mmMeshFormatList() + " (per material) or " + mmSolverFormatList() +
        " (the whole complex)");
  if (mmEndsWith(o.Output, ".vtm") && !o.Format.empty())
    return Fail(2, "--format applies to a directory OUTPUT, not to .vtm");
  if (!o.LabelsFile.empty() && !mmIsLabelVolumeOutput(o.LabelsFile))
    return Fail(2, "--write-labels must end in .vti, .nii or .nii.gz");
  if (o.NoLabelTables && !o.LabelTables.empty())
    return Fail(2, "--labels-table and --no-labels-table exclude each other");
  for (const auto& t : o.LabelTables)
  {
    // A table that is not there is a typo: refused before any work. A table that is there but
    // bad only warns (the meshing goes on).
    std::error_code ec;
    if (!std::filesystem::is_regular_file(t, ec))
      return Fail(2, "--labels-table " + t + ": no such file");
    if (t.find(';') != std::string::npos)
      return Fail(2, "--labels-table " + t + ": ';' in a file name is not supported");
  }
  return -1;
}
/// Process-wide settings: VTK's messages off the terminal, the thread count.
void SetUp(const Options& o)
{
  vtkNew<QuietOutputWindow> quietWindow;
  vtkOutputWindow::SetInstance(quietWindow);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(o.Threads);
  mm::SetNumberOfThreads(o.Threads);
}

/// The options as the pipeline's parameters.
void Configure(vtkMultiMaterialMesh* mesh, const Options& o)
{
  mesh->SetCure(o.Cure);
  mesh->SetMinimumRegionSize(o.MinRegion);
  mesh->SetBackgroundLabel(o.Background);
  mesh->SetSmooth(o.Smooth);
  if (o.Iterations >= 0)
    mesh->SetNumberOfIterations(o.Iterations);
}

/// The label tables of the run: --labels-table's, else those beside the input (none with
/// --no-labels-table).
std::vector<std::string> LabelTables(const Options& o)
{
  if (o.NoLabelTables)
    return {};
  if (!o.LabelTables.empty())
    return o.LabelTables;
  std::vector<std::string> found = mmFindLabelTables(o.Input);
  found.erase(std::remove_if(found.begin(), found.end(),
                [](const std::string& f) { return f.find(';') != std::string::npos; }),
    found.end());
  return found;
}

/// Prints the label-table warnings of a stage ("mmmesh: warning: ...", one line each, also
/// under --quiet) and keeps them for --stats; other warnings stay off the terminal as before.
class LabelTableWarnings : public vtkCommand
{
public:
  static LabelTableWarnings* New() { return new LabelTableWarnings; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    std::string m = data ? static_cast<const char*>(data) : "";
    // VTK's "Warning: In FILE, line N\nclass (ptr): text\n\n" -> text.
    const std::size_t nl = m.find('\n');
    const std::size_t colon = m.find("): ", nl == std::string::npos ? 0 : nl);
    if (colon != std::string::npos)
      m = m.substr(colon + 3);
    while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
      m.pop_back();
    std::replace(m.begin(), m.end(), '\n', ' ');
    if (m.compare(0, 11, "label table") != 0)
      return;
    std::cerr << "mmmesh: warning: " << m << "\n";
    this->Lines.push_back(m);
  }
  std::vector<std::string> Lines;
};

/// A progress bar per stage on a terminal (none with --quiet).
void ProgressBars(vtkMultiMaterialMesh* mesh, const Options& o)
{
  if (!o.Quiet && isatty(2))
  {
    ProgressBar::On(mesh->GetCureFilter(), "cures (tiny regions, non-manifold)");
    ProgressBar::On(mesh->GetPartitionFilter(), "partition (shared interfaces)");
    ProgressBar::On(mesh->GetFlowFilter(), "constrained geometric flow");
  }
}
} // namespace

int Run(int argc, char* argv[])
{
  // Keep freed memory for reuse instead of returning it to the system: the stages allocate
  // and free mesh- and volume-sized arrays, each fresh mapping costs page faults.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  Options o;
  const int parsed = Parse(argc, argv, o);
  if (parsed >= 0)
    return parsed;
  SetUp(o);
  mmRunReport report;
  report.Input = o.Input;
  report.Output = o.Output;
  report.Threads = o.Threads;
  mm::PhaseTimer clock("mmmesh", nullptr);
  auto lap = [&](const char* name) { report.Times.emplace_back(name, clock.Lap(name)); };
  std::string error;
  vtkSmartPointer<vtkImageData> image = mmReadLabelVolume(o.Input, error);
  if (!image)
    return Fail(2, error);
  lap("read");
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(image);
  Configure(mesh, o);
  vtkNew<mmErrorCatcher> errors, flowErrors;
  errors->Watch(mesh);
  flowErrors->Watch(mesh->GetFlowFilter()); // a failing flow exits 1, bad input 2
  ProgressBars(mesh, o);
  const std::vector<std::string> tables = LabelTables(o);
  std::string joined;
  for (const auto& t : tables)
    joined += (joined.empty() ? "" : ";") + t;
  mesh->SetLabelTableFileName(joined.c_str());
  vtkNew<LabelTableWarnings> tableWarnings;
  mesh->GetPartitionFilter()->AddObserver(vtkCommand::WarningEvent, tableWarnings);
  mesh->Update();
  if (!errors->Message.empty())
    return Fail(flowErrors->Message.empty() ? 2 : 1, errors->Message);
  if (o.Cure)
    report.Times.emplace_back("cure", mesh->GetCureTime());
  report.Times.emplace_back("partition", mesh->GetPartitionTime());
  if (o.Smooth)
    report.Times.emplace_back("flow", mesh->GetFlowTime());
  vtkMultiBlockDataSet* meshes = mesh->GetOutput();
  vtkNew<vtkMultiMaterialRemesh> remesh;
  if (o.EdgeLength > 0)
  {
    if (!o.Smooth)
      return Fail(2, "--edge-length remeshes the flow's output: it cannot go with --no-smooth");
    clock.Lap("pipeline");
    remesh->SetInputData(mesh->GetOutput());
    remesh->SetTargetEdgeLength(o.EdgeLength);
    remesh->SetAdaptive(o.Adaptive);
    remesh->SetBackgroundLabel(o.Background);
    vtkNew<mmErrorCatcher> remeshErrors;
    remeshErrors->Watch(remesh);
    if (!o.Quiet && isatty(2))
      ProgressBar::On(remesh, "multi-material remesh");
    remesh->Update();
    report.Times.emplace_back("remesh", clock.Lap("remesh"));
    if (!remeshErrors->Message.empty() || !remesh->GetValid())
      return Fail(1, "remesh: " + remeshErrors->Message);
    meshes = remesh->GetOutput();
    if (!o.Quiet)
      std::printf("remesh: %lld -> %lld triangles, smallest angle %.2f deg, %.3f %% below 30 deg, "
                  "worst volume error %.4f %%, max vertex distance %.3f voxel, %lld "
                  "intersecting pairs\n",
        static_cast<long long>(remesh->GetNumberOfInputTriangles()),
        static_cast<long long>(remesh->GetNumberOfOutputTriangles()),
        remesh->GetRemeshedMinimumAngle(), 100 * remesh->GetShareBelow30Degrees(),
        100 * remesh->GetMaximumRelativeVolumeError(), remesh->GetMaximumDistanceDone(),
        static_cast<long long>(remesh->GetNumberOfIntersections()));
  }
  report.Cure = o.Cure ? mesh->GetCureFilter() : nullptr;
  report.Flow = o.Smooth ? mesh->GetFlowFilter() : nullptr;
  report.Meshes = mesh->GetOutput(); // the flow's figures (field data)
  report.Quality = mesh->GetQuality();
  vtkNew<vtkMultiMaterialMeshQuality> remeshQuality;
  if (o.EdgeLength > 0)
  {
    // "materials" and the summary describe what is written: the remeshed meshes.
    remeshQuality->SetInputData(meshes);
    remeshQuality->Update();
    report.Quality = remeshQuality->GetOutput();
  }
  report.LabelTables = tables;
  report.NamedMaterials = mesh->GetPartitionFilter()->GetNumberOfNamedMaterials();
  report.LabelTableWarnings = tableWarnings->Lines;
  clock.Lap("pipeline"); // its stages' times are the filter's
  // Every output is staged and appears only when all are written (the .vtm last); a failure
  // leaves none of them, and the files that were there before untouched.
  mmOutputFiles files;
  // VTK's XML writers run their array ranges through vtkSMPTools, whose STDThread backend in
  // VTK 9.2 starts its threads for every call (about 2,000 for Brodmann's 41 files): sequential
  // while writing, the same bytes (Brodmann: 0.42 -> 0.24 s).
  const std::string backend = vtkSMPTools::GetBackend();
  vtkSMPTools::SetBackend("Sequential");
  if (!o.LabelsFile.empty() &&
    !mmWriteLabelVolume(mesh->GetCuredLabels(), o.LabelsFile, files, error))
    return Fail(2, error);
  if (mmIsSolverFormat(o.Format))
  {
    if (!mmWriteSolverComplex(meshes, o.Output, o.Format, files, error))
      return Fail(2, error);
  }
  else if (!mmWriteMeshes(meshes, o.Output, o.Format, files, error))
    return Fail(2, error);
  vtkSMPTools::SetBackend(backend.c_str());
  lap("write");
  report.Times.emplace_back("check", mesh->GetQualityTime());
  if (!o.StatsFile.empty() && !mmWriteRunReport(report, o.StatsFile, files, error))
    return Fail(2, error);
  if (!files.Commit(error))
    return Fail(2, error);
  if (!o.Quiet)
    std::fputs(mmRunReportSummary(report).c_str(), stdout);
  return 0;
}

// Transparent huge pages for the heap. On virtual machines like the one this was measured on,
// the first touch of a 4 KB page costs about 16 us (a 100 MB array: 0.4 s) and 2 MB pages make
// it 10 to 25 times cheaper. Linux in "madvise" mode gives them only to memory that asks, and
// glibc (2.35 and later) asks for all of its heap with the tunable glibc.malloc.hugetlb=1,
// which it reads at startup only: so mmmesh runs itself once more with the tunable set.
// MM_HUGE_PAGES=0 turns this off.
void UseHugePages(char* argv[])
{
  if (mmBuiltWithAddressSanitizer())
    return; // never under AddressSanitizer
  const char* opt = std::getenv("MM_HUGE_PAGES");
  if (opt && std::string(opt) == "0")
    return;
  const char* old = std::getenv("GLIBC_TUNABLES");
  std::string tunables = old ? old : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos)
    return; // set already (by the user, or by the first run)
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(mode, line) || line.find("[madvise]") == std::string::npos)
    return; // "always" needs no request, "never" grants none
  tunables += (tunables.empty() ? "" : ":") + std::string("glibc.malloc.hugetlb=1");
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0)
    return;
  execv("/proc/self/exe", argv);
  // exec failed: go on with 4 KB pages (and do not hand the tunable to anything else)
  if (old)
    setenv("GLIBC_TUNABLES", old, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

int main(int argc, char* argv[])
{
  UseHugePages(argv);
  try
  {
    return Run(argc, argv);
  }
  catch (const std::bad_alloc&)
  {
    return Fail(2, "out of memory (is the input much larger than it should be?)");
  }
  catch (const std::exception& e)
  {
    return Fail(1, std::string("internal error: ") + e.what());
  }
}
