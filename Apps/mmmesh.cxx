// SPDX-License-Identifier: BSD-3-Clause
// mmmesh: label volume -> one closed, shared, smoothed triangle mesh per material.
//   mmmesh [options] INPUT OUTPUT
// Exit status: 0 success, 2 bad usage or bad input (one-line reason on stderr), 1 failure.

#include "Kernels/mmParallel.h"

#include "mmNiftiCheck.h"

#include "vtkCommand.h"
#include "vtkCompositeDataSet.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMetaImageReader.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMeshQuality.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkNonManifoldCure.h"
#include "vtkNrrdReader.h"
#include "vtkLogger.h"
#include "vtkOBJWriter.h"
#include "vtkOutputWindow.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkCellData.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSTLWriter.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"
#include "vtkVariant.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLMultiBlockDataWriter.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkXMLDataElement.h"
#include "vtkDataCompressor.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <malloc.h>
#include <iostream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace
{

#if defined(__SANITIZE_ADDRESS__)
#define MM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MM_ASAN 1
#endif
#endif

/// Lowers the soft address-space limit to what is mapped now plus `budget` bytes, for the
/// lifetime of the object (never raises it; nothing under AddressSanitizer).
struct AddressSpaceCap
{
  struct rlimit Saved;
  bool Active = false;
  explicit AddressSpaceCap(double budget)
  {
#ifndef MM_ASAN
    long pages = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r"))
    {
      if (std::fscanf(f, "%ld", &pages) != 1)
        pages = 0;
      std::fclose(f);
    }
    if (pages <= 0 || getrlimit(RLIMIT_AS, &this->Saved) != 0)
      return;
    const double want = static_cast<double>(pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) + budget;
    if (this->Saved.rlim_cur != RLIM_INFINITY && want >= static_cast<double>(this->Saved.rlim_cur))
      return;
    struct rlimit capped = this->Saved;
    capped.rlim_cur = static_cast<rlim_t>(std::min(want, 1.8e19));
    this->Active = setrlimit(RLIMIT_AS, &capped) == 0;
#else
    (void)budget;
#endif
  }
  ~AddressSpaceCap()
  {
    if (this->Active)
      setrlimit(RLIMIT_AS, &this->Saved);
  }
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;
};
const char* Usage =
  "usage: mmmesh [options] INPUT OUTPUT\n"
  "  INPUT   label volume: .nii .nii.gz .mha .mhd .vti .nrrd (integral labels)\n"
  "  OUTPUT  .vtm (one block per material) or a directory (one file per material)\n"
  "options:\n"
  "  --min-region N       tiny-region threshold in voxels (default 64; 1 disables)\n"
  "  --iterations N       geometric flow iterations (default 8)\n"
  "  --no-smooth          stop after the partition (voxel-face meshes)\n"
  "  --no-cure            skip the tiny-region and non-manifold cures\n"
  "  --background L       background label (default 0)\n"
  "  --format F           per-material file format for a directory OUTPUT: vtp|stl|ply|obj\n"
  "  --write-labels FILE  write the cured label volume (.vti or .nii/.nii.gz)\n"
  "  --stats FILE.json    write per-stage times, cure loops, per-material statistics\n"
  "  --threads N          threads (default: all cores)\n"
  "  --quiet              print nothing but errors\n"
  "  -h, --help           this help\n";

bool EndsWith(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() && std::equal(e.rbegin(), e.rend(), s.rbegin(),
    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

int Fail(int code, const std::string& message)
{
  std::cerr << "mmmesh: " << message << "\n";
  return code;
}

// Collects the first error message of a VTK object.
class ErrorCatcher : public vtkCommand
{
public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent && this->Message.empty())
    {
      std::string m = data ? static_cast<const char*>(data) : "error";
      // VTK messages: "ERROR: In file, line N\nclass (ptr): text" -> keep the text.
      const std::size_t colon = m.rfind("): ");
      if (colon != std::string::npos)
        m = m.substr(colon + 3);
      while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
        m.pop_back();
      std::replace(m.begin(), m.end(), '\n', ' ');
      this->Message = m;
    }
  }
  std::string Message;
};

// The .vtm writer: VTK's multiblock writer writes the collection file as always, but its
// pieces (one .vtp per material, the bulk of the time) are only recorded, then WritePieces
// writes them in parallel, largest first, each with a writer set up as the multiblock writer
// sets up its own (same settings, so the same bytes).
class ParallelMultiBlockWriter : public vtkXMLMultiBlockDataWriter
{
public:
  static ParallelMultiBlockWriter* New();
  vtkTypeMacro(ParallelMultiBlockWriter, vtkXMLMultiBlockDataWriter);

  /// Write the recorded pieces (mm's thread count); returns an error message, or "".
  std::string WritePieces()
  {
    const std::size_t n = this->Pieces.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return this->Pieces[a].first->GetNumberOfCells() > this->Pieces[b].first->GetNumberOfCells();
    });
    std::vector<std::string> errors(n);
    mm::ParallelForEach(static_cast<std::int64_t>(n), [&](int, std::int64_t k) {
      const std::size_t i = order[static_cast<std::size_t>(k)];
      vtkNew<vtkXMLPolyDataWriter> w;
      w->SetFileName(this->Pieces[i].second.c_str());
      w->SetInputData(this->Pieces[i].first);
      w->SetByteOrder(this->GetByteOrder());
      if (vtkDataCompressor* c = this->GetCompressor())
      {
        // A compressor of the same kind and level for each thread (the multiblock writer
        // shares one among its sequential writers).
        auto own = vtkSmartPointer<vtkDataCompressor>::Take(c->NewInstance());
        own->SetCompressionLevel(c->GetCompressionLevel());
        w->SetCompressor(own);
      }
      else
        w->SetCompressor(nullptr);
      w->SetBlockSize(this->GetBlockSize());
      w->SetDataMode(this->GetDataMode());
      w->SetEncodeAppendedData(this->GetEncodeAppendedData());
      w->SetHeaderType(this->GetHeaderType());
      w->SetIdType(this->GetIdType());
      vtkNew<ErrorCatcher> we;
      w->AddObserver(vtkCommand::ErrorEvent, we);
      if (!w->Write() || !we->Message.empty())
        errors[i] = "cannot write '" + this->Pieces[i].second + "'" +
          (we->Message.empty() ? "" : ": " + we->Message);
    });
    for (const auto& e : errors)
      if (!e.empty())
        return e;
    return std::string();
  }

protected:
  int WriteNonCompositeData(
    vtkDataObject* dObj, vtkXMLDataElement* element, int& writerIdx, const char* fileName) override
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(dObj);
    if (!pd || !fileName)
      return this->Superclass::WriteNonCompositeData(dObj, element, writerIdx, fileName);
    ++writerIdx;
    if (element)
      element->SetAttribute("file", fileName);
    this->Pieces.emplace_back(pd, std::string(this->GetFilePath()) + fileName);
    return 1;
  }

private:
  std::vector<std::pair<vtkPolyData*, std::string>> Pieces;
};
vtkStandardNewMacro(ParallelMultiBlockWriter);

// Keeps VTK's own messages (readers' parsers, ...) off the terminal; the last error is kept as
// the reason when no observed filter reported one.
class QuietOutputWindow : public vtkOutputWindow
{
public:
  static QuietOutputWindow* New() { return new QuietOutputWindow; }
  void DisplayText(const char* text) override
  {
    if (text && std::string(text).find("ERR|") != std::string::npos && this->LastError.empty())
      this->LastError = text;
  }
  void DisplayErrorText(const char* text) override
  {
    if (text && this->LastError.empty())
      this->LastError = text;
  }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}
  std::string LastError;
};

// Progress bar on stderr (only when it is a terminal).
class ProgressBar : public vtkCommand
{
public:
  static ProgressBar* New() { return new ProgressBar; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    const double f = *static_cast<double*>(data);
    const int width = 30, filled = static_cast<int>(f * width);
    std::fprintf(stderr, "\r%-34s [%.*s%*s] %3d%%", this->Stage.c_str(), filled,
      "##############################", width - filled, "", static_cast<int>(100 * f));
    std::fflush(stderr);
  }
  std::string Stage;
};

std::string JsonEscape(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    if (c == '"' || c == '\\')
      o += '\\';
    o += c;
  }
  return o;
}

void TableToJson(vtkTable* t, std::ostream& os)
{
  os << "[";
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
  {
    os << (r ? ",\n    " : "\n    ") << "{";
    for (vtkIdType c = 0; c < t->GetNumberOfColumns(); ++c)
    {
      vtkAbstractArray* col = t->GetColumn(c);
      const vtkVariant v = t->GetValue(r, c);
      os << (c ? ", " : "") << "\"" << col->GetName() << "\": ";
      if (v.IsString())
        os << "\"" << JsonEscape(v.ToString()) << "\"";
      else
      {
        std::ostringstream n;
        n.precision(12);
        n << v.ToDouble();
        std::string s = n.str();
        if (s == "nan" || s == "inf" || s == "-inf")
          s = "null";
        os << s;
      }
    }
    os << "}";
  }
  os << "]";
}
} // namespace

int Run(int argc, char* argv[])
{
  // Keep freed memory for reuse instead of returning it to the system: the stages allocate
  // and free mesh- and volume-sized arrays, each fresh mapping costs page faults.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  long long minRegion = 64;
  int iterations = 8;
  bool smooth = true, cure = true, quiet = false;
  long long background = 0;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string format, labelsFile, statsFile;
  std::vector<std::string> positional;
  auto number = [&](int& i, const char* opt, long long lo, long long hi, long long& out) {
    if (i + 1 >= argc)
      return std::string(opt) + " needs a value";
    char* end = nullptr;
    const long long v = std::strtoll(argv[++i], &end, 10);
    if (!end || *end || v < lo || v > hi)
      return std::string(opt) + ": '" + argv[i] + "' is not an integer in [" + std::to_string(lo) +
        ", " + std::to_string(hi) + "]";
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
    {
      err = number(i, "--min-region", 1, 1LL << 40, v);
      minRegion = v;
    }
    else if (a == "--iterations")
    {
      err = number(i, "--iterations", 0, 10000, v);
      iterations = static_cast<int>(v);
    }
    else if (a == "--threads")
    {
      err = number(i, "--threads", 1, 1024, v);
      threads = static_cast<int>(v);
    }
    else if (a == "--background")
    {
      err = number(i, "--background", -(1LL << 62), 1LL << 62, v);
      background = v;
    }
    else if (a == "--no-smooth")
      smooth = false;
    else if (a == "--no-cure")
      cure = false;
    else if (a == "--quiet")
      quiet = true;
    else if (a == "--format" || a == "--write-labels" || a == "--stats")
    {
      if (i + 1 >= argc)
        err = a + " needs a value";
      else
        (a == "--format" ? format : a == "--stats" ? statsFile : labelsFile) = argv[++i];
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
  const std::string input = positional[0], output = positional[1];
  const bool toVtm = EndsWith(output, ".vtm");
  if (!format.empty() && format != "vtp" && format != "stl" && format != "ply" && format != "obj")
    return Fail(2, "--format must be vtp, stl, ply or obj");
  if (toVtm && !format.empty())
    return Fail(2, "--format applies to a directory OUTPUT, not to .vtm");
  if (format.empty())
    format = "vtp";
  if (!labelsFile.empty() && !EndsWith(labelsFile, ".vti") && !EndsWith(labelsFile, ".nii") &&
    !EndsWith(labelsFile, ".nii.gz"))
    return Fail(2, "--write-labels must end in .vti, .nii or .nii.gz");

  vtkNew<QuietOutputWindow> quietWindow;
  vtkOutputWindow::SetInstance(quietWindow);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(threads);
  mm::SetNumberOfThreads(threads);
  const bool bar = !quiet && isatty(2);

  // Read.
  struct stat st;
  if (stat(input.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return Fail(2, "cannot read '" + input + "': no such file");
  vtkSmartPointer<vtkAlgorithm> reader;
  if (EndsWith(input, ".nii") || EndsWith(input, ".nii.gz"))
  {
    // VTK's NIfTI reader crashes on some corrupt headers: check the header first.
    const std::string why = mmCheckNiftiHeader(input);
    if (!why.empty())
      return Fail(2, "cannot read '" + input + "': " + why);
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(input.c_str());
    reader = r;
  }
  else if (EndsWith(input, ".mha") || EndsWith(input, ".mhd"))
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(input.c_str());
    reader = r;
  }
  else if (EndsWith(input, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(input.c_str());
    reader = r;
  }
  else if (EndsWith(input, ".nrrd"))
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    r->SetFileName(input.c_str());
    reader = r;
  }
  else
    return Fail(2, "unsupported input '" + input + "' (use .nii .nii.gz .mha .mhd .vti .nrrd)");
  using Clock = std::chrono::steady_clock;
  std::vector<std::pair<std::string, double>> times;
  auto t0 = Clock::now();
  auto lap = [&](const std::string& name) {
    const auto t1 = Clock::now();
    times.emplace_back(name, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
  };
  vtkNew<ErrorCatcher> readErrors;
  reader->AddObserver(vtkCommand::ErrorEvent, readErrors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, readErrors);
  // The header first: refuse extents no volume of labels can have before allocating them.
  long long headerPoints = 0;
  reader->UpdateInformation();
  if (!readErrors->Message.empty())
    return Fail(2, "cannot read '" + input + "': " + readErrors->Message);
  {
    int we[6] = { 0, -1, 0, -1, 0, -1 };
    vtkInformation* info = reader->GetOutputInformation(0);
    if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), we);
    long double points = 1;
    for (int a = 0; a < 3; ++a)
      points *= std::max<long double>(0, static_cast<long double>(we[2 * a + 1]) - we[2 * a] + 1);
    headerPoints = static_cast<long long>(std::min<long double>(points, 9e18L));
    if (points > 2147483647.0L)
      return Fail(2, "cannot read '" + input + "': its header claims " +
          std::to_string(static_cast<long long>(std::min<long double>(points, 9e18L))) +
          " voxels (more than 2^31-1); the file is corrupt or too large");
  }
  {
    // A corrupt file can make VTK's readers ask for far more memory than the extent in its
    // header needs (libFuzzer: a 1 KB .vti whose compression header claims 10 GB, which took a
    // minute of page faults before failing). During the read, the address space is capped at
    // what is mapped now plus 2 GB or 64 bytes per point of that extent, whichever is more, so
    // such a request fails at once. Not under AddressSanitizer (it maps its own shadow memory).
    AddressSpaceCap cap(2.0e9 + 64.0 * static_cast<double>(headerPoints));
    try
    {
      reader->Update();
    }
    catch (const std::bad_alloc&)
    {
      return Fail(2, "cannot read '" + input + "': it asks for more memory than its extent " +
          "needs (a corrupt file?)");
    }
  }
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!readErrors->Message.empty())
    return Fail(2, "cannot read '" + input + "': " + readErrors->Message);
  if (!image || image->GetNumberOfPoints() == 0 ||
    (!image->GetPointData()->GetScalars() && !image->GetCellData()->GetScalars()))
    return Fail(2, "cannot read '" + input + "': no label scalars in the file");
  lap("read");

  // Pipeline stages, each checked for errors.
  vtkNew<ErrorCatcher> errors;
  vtkNew<ProgressBar> progress;
  auto watch = [&](vtkAlgorithm* alg, const char* stage) {
    alg->AddObserver(vtkCommand::ErrorEvent, errors);
    alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    if (bar)
    {
      alg->AddObserver(vtkCommand::ProgressEvent, progress);
      progress->Stage = stage;
    }
  };
  auto endBar = [&]() {
    if (bar)
      std::fprintf(stderr, "\n");
  };
  vtkNew<vtkNonManifoldCure> cureFilter;
  vtkSmartPointer<vtkImageData> labels = image;
  if (cure)
  {
    cureFilter->SetInputData(image);
    cureFilter->SetMinimumRegionSize(minRegion);
    cureFilter->SetBackgroundLabel(background);
    watch(cureFilter, "cures (tiny regions, non-manifold)");
    cureFilter->Update();
    endBar();
    if (!errors->Message.empty())
      return Fail(2, errors->Message);
    labels = cureFilter->GetOutput();
    lap("cure");
  }
  if (!labelsFile.empty())
  {
    int ok = 0;
    if (EndsWith(labelsFile, ".vti"))
    {
      vtkNew<vtkXMLImageDataWriter> w;
      w->SetFileName(labelsFile.c_str());
      w->SetDataModeToBinary(); // no appended section, see below
      w->SetInputData(labels);
      vtkNew<ErrorCatcher> we;
      w->AddObserver(vtkCommand::ErrorEvent, we);
      ok = w->Write() && we->Message.empty();
    }
    else
    {
      vtkNew<vtkNIFTIImageWriter> w;
      w->SetFileName(labelsFile.c_str());
      w->SetInputData(labels);
      vtkNew<ErrorCatcher> we;
      w->AddObserver(vtkCommand::ErrorEvent, we);
      w->Write();
      ok = we->Message.empty();
    }
    struct stat lst;
    if (!ok || stat(labelsFile.c_str(), &lst) != 0 || lst.st_size == 0)
      return Fail(2, "cannot write '" + labelsFile + "'");
  }
  vtkNew<vtkMultiMaterialPartition> partition;
  partition->SetInputData(labels);
  partition->SetBackgroundLabel(background);
  partition->GenerateInterfacePatchesOff(); // port 1 is not written: save its time and memory
  watch(partition, "partition (shared interfaces)");
  partition->Update();
  endBar();
  if (!errors->Message.empty())
    return Fail(2, errors->Message);
  lap("partition");
  vtkSmartPointer<vtkMultiBlockDataSet> meshes = partition->GetOutput(0);
  vtkNew<vtkConstrainedGeometricFlow> flow;
  if (smooth)
  {
    flow->SetInputData(meshes);
    flow->SetNumberOfIterations(iterations);
    flow->SetBackgroundLabel(background);
    watch(flow, "constrained geometric flow");
    flow->Update();
    endBar();
    if (!errors->Message.empty())
      return Fail(1, errors->Message);
    meshes = flow->GetOutput();
    lap("flow");
  }

  // Write.
  if (toVtm && meshes->GetNumberOfBlocks() == 0)
  {
    // No material: VTK's writer writes nothing for an empty multiblock; write a valid empty one.
    std::ofstream vtm(output);
    vtm << "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" "
           "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <vtkMultiBlockDataSet>\n"
           "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
    if (!vtm.good())
      return Fail(2, "cannot write '" + output + "'");
  }
  else if (toVtm)
  {
    vtkNew<ParallelMultiBlockWriter> w;
    w->SetFileName(output.c_str());
    // LZ4: about 4 times faster to write than zlib level 1 for a few percent more bytes; every
    // VTK reader since 8.0 reads it.
    w->SetCompressorTypeToLZ4();
    // Inline binary, not the default appended section: Debian 12's security update of expat
    // (2.5.0-1+deb12u2, reparse deferral) makes ParaView 5.11's reader fail on large appended
    // sections ("not well-formed (invalid token)"); inline data reads everywhere.
    w->SetDataModeToBinary();
    w->SetInputData(meshes);
    vtkNew<ErrorCatcher> we;
    w->AddObserver(vtkCommand::ErrorEvent, we);
    if (!w->Write() || !we->Message.empty())
      return Fail(2, "cannot write '" + output + "'" + (we->Message.empty() ? "" : ": " + we->Message));
    const std::string pieceError = w->WritePieces();
    if (!pieceError.empty())
      return Fail(2, pieceError);
  }
  else
  {
    struct stat ost;
    if (stat(output.c_str(), &ost) != 0)
    {
      if (mkdir(output.c_str(), 0777) != 0)
        return Fail(2, "cannot create directory '" + output + "'");
    }
    else if (!S_ISDIR(ost.st_mode))
      return Fail(2, "'" + output + "' exists and is not a directory (use a .vtm name or a directory)");
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(meshes->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
      const char* nm = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
      const std::string file = output + "/material_" + (nm ? nm : "block") + "." + format;
      vtkSmartPointer<vtkAlgorithm> w;
      if (format == "vtp")
      {
        auto x = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
        x->SetFileName(file.c_str());
        x->SetDataModeToBinary(); // see the .vtm writer
        x->SetCompressorTypeToLZ4();
        w = x;
      }
      else if (format == "stl")
      {
        auto x = vtkSmartPointer<vtkSTLWriter>::New();
        x->SetFileName(file.c_str());
        x->SetFileTypeToBinary();
        w = x;
      }
      else if (format == "ply")
      {
        auto x = vtkSmartPointer<vtkPLYWriter>::New();
        x->SetFileName(file.c_str());
        x->SetFileTypeToBinary();
        w = x;
      }
      else
      {
        auto x = vtkSmartPointer<vtkOBJWriter>::New();
        x->SetFileName(file.c_str());
        w = x;
      }
      w->SetInputDataObject(pd);
      vtkNew<ErrorCatcher> we;
      w->AddObserver(vtkCommand::ErrorEvent, we);
      w->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, we);
      w->Update();
      struct stat fst;
      if (!we->Message.empty() || stat(file.c_str(), &fst) != 0)
        return Fail(2, "cannot write '" + file + "'");
    }
  }
  lap("write");

  // Statistics.
  vtkNew<vtkMultiMaterialMeshQuality> quality;
  quality->SetInputData(meshes);
  quality->Update();
  vtkTable* table = quality->GetOutput();
  lap("check");
  double total = 0;
  for (const auto& t : times)
    total += t.second;
  long long tris = 0, notClosed = 0, nmEdges = 0, nmVerts = 0;
  double worstVol = 0, minAngle = 180, below25 = 0;
  for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
  {
    const long long n = table->GetValueByName(r, "Triangles").ToLongLong();
    tris += n;
    notClosed += table->GetValueByName(r, "Closed").ToInt() ? 0 : 1;
    nmEdges += table->GetValueByName(r, "NonManifoldEdges").ToLongLong();
    nmVerts += table->GetValueByName(r, "NonManifoldVertices").ToLongLong();
    worstVol = std::max(worstVol, std::fabs(table->GetValueByName(r, "RelativeVolumeError").ToDouble()));
    minAngle = std::min(minAngle, table->GetValueByName(r, "MinimumAngle").ToDouble());
    below25 += table->GetValueByName(r, "ShareBelow25Degrees").ToDouble() * n;
  }
  if (!quiet)
  {
    std::printf("mmmesh: %s -> %s\n", input.c_str(), output.c_str());
    for (const auto& t : times)
      std::printf("  %-10s %8.3f s\n", t.first.c_str(), t.second);
    std::printf("  %-10s %8.3f s (%d threads)\n", "total", total, threads);
    if (cure)
      std::printf("  cures: %d outer iterations, %lld voxels relabelled, %lld non-manifold "
                  "vertices and %lld edges in the input\n",
        cureFilter->GetNumberOfIterations(), static_cast<long long>(cureFilter->GetNumberOfVoxelsRelabelled()),
        static_cast<long long>(cureFilter->GetInitialNonManifoldVertices()),
        static_cast<long long>(cureFilter->GetInitialNonManifoldEdges()));
    std::printf("  materials: %lld, triangles (per-material sum): %lld, not closed: %lld, "
                "non-manifold edges: %lld, vertices: %lld\n",
      static_cast<long long>(table->GetNumberOfRows()), tris, notClosed, nmEdges, nmVerts);
    std::printf("  worst relative volume error: %.3g %%, smallest angle: %.2f deg, below 25 deg: "
                "%.2f %%\n",
      100 * worstVol, minAngle, tris ? 100.0 * below25 / tris : 0.0);
    if (smooth)
      std::printf("  flow: %d iterations, %lld rejected moves, %lld intersection repairs, "
                  "%lld intersecting pairs left\n",
        flow->GetNumberOfIterationsDone(), static_cast<long long>(flow->GetNumberOfRejectedMoves()),
        static_cast<long long>(flow->GetNumberOfIntersectionRepairs()),
        static_cast<long long>(flow->GetNumberOfRemainingIntersections()));
  }
  if (!statsFile.empty())
  {
    std::ofstream js(statsFile);
    if (!js)
      return Fail(2, "cannot write '" + statsFile + "'");
    js << "{\n  \"input\": \"" << JsonEscape(input) << "\",\n  \"threads\": " << threads
       << ",\n  \"times\": {";
    for (std::size_t i = 0; i < times.size(); ++i)
      js << (i ? ", " : "") << "\"" << times[i].first << "\": " << times[i].second;
    js << ", \"total\": " << total << "},\n";
    if (cure)
    {
      js << "  \"tinyRegionLoops\": ";
      TableToJson(cureFilter->GetTinyRegionStatistics(), js);
      js << ",\n  \"nonManifoldLoops\": ";
      TableToJson(cureFilter->GetNonManifoldStatistics(), js);
      js << ",\n  \"voxelsRelabelled\": " << cureFilter->GetNumberOfVoxelsRelabelled() << ",\n";
    }
    if (smooth)
    {
      js << "  \"flow\": {\"iterations\": " << flow->GetNumberOfIterationsDone()
         << ", \"rejectedMoves\": " << flow->GetNumberOfRejectedMoves()
         << ", \"intersectionRepairs\": " << flow->GetNumberOfIntersectionRepairs()
         << ", \"remainingIntersections\": " << flow->GetNumberOfRemainingIntersections()
         << ", \"maximumRelativeVolumeError\": " << flow->GetMaximumRelativeVolumeError()
         << ", \"maximumDisplacementVoxels\": " << flow->GetMaximumDisplacementDone();
      vtkFieldData* fd = meshes->GetFieldData();
      for (const char* q : { "MinimumAngle", "MedianMinimumAngle", "ShareBelow25Degrees",
             "MinimumRadiusRatio", "MeanRadiusRatio" })
        for (const char* when : { "Before", "After" })
          if (vtkDataArray* a = fd->GetArray((std::string(q) + when).c_str()))
            js << ", \"" << q << when << "\": " << a->GetComponent(0, 0);
      js << "},\n";
    }
    js << "  \"materials\": ";
    TableToJson(table, js);
    js << "\n}\n";
  }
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
#ifndef MM_ASAN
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
#else
  (void)argv;
#endif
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
