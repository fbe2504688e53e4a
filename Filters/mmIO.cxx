// SPDX-License-Identifier: BSD-3-Clause
#include "mmIO.h"

#include "Kernels/mmParallel.h"
#include "mmLabelTable.h"
#include "mmNiftiCheck.h"
#include "mmOutputFiles.h"
#include "mmVTKComplex.h"

#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataCompressor.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMetaImageReader.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkOBJWriter.h"
#include "vtkObjectFactory.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSTLWriter.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkXMLDataElement.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLMultiBlockDataWriter.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <new>
#include <set>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define MM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MM_ASAN 1
#endif
#endif

namespace
{
/// Lowers the soft address-space limit to what is mapped now plus `budget` bytes, for the
/// lifetime of the object (never raises it; nothing under AddressSanitizer).
struct AddressSpaceCap
{
  struct rlimit Saved;
  bool Active = false;
  AddressSpaceCap(double budget, bool on)
  {
#ifndef MM_ASAN
    if (!on)
      return;
    long pages = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r"))
    {
      if (std::fscanf(f, "%ld", &pages) != 1)
        pages = 0;
      std::fclose(f);
    }
    if (pages <= 0 || getrlimit(RLIMIT_AS, &this->Saved) != 0)
      return;
    const double want =
      static_cast<double>(pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) + budget;
    if (this->Saved.rlim_cur != RLIM_INFINITY && want >= static_cast<double>(this->Saved.rlim_cur))
      return;
    struct rlimit capped = this->Saved;
    capped.rlim_cur = static_cast<rlim_t>(std::min(want, 1.8e19));
    this->Active = setrlimit(RLIMIT_AS, &capped) == 0;
#else
    (void)budget;
    (void)on;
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

template <class Reader>
vtkSmartPointer<vtkAlgorithm> MakeReader(const std::string& file)
{
  auto r = vtkSmartPointer<Reader>::New();
  r->SetFileName(file.c_str());
  return r;
}

/// The readers: one row per input extension.
struct ReaderRow
{
  const char* Extension;
  bool NiftiHeader; ///< Check the header with mmCheckNiftiHeader first.
  vtkSmartPointer<vtkAlgorithm> (*Make)(const std::string& file);
};
const ReaderRow Readers[] = {
  { ".nii", true, MakeReader<vtkNIFTIImageReader> },
  { ".nii.gz", true, MakeReader<vtkNIFTIImageReader> },
  { ".mha", false, MakeReader<vtkMetaImageReader> },
  { ".mhd", false, MakeReader<vtkMetaImageReader> },
  { ".vti", false, MakeReader<vtkXMLImageDataReader> },
  { ".nrrd", false, MakeReader<vtkNrrdReader> },
};

/// Write `w` (an XML writer, input set) to a string and that as `file` (staged).
template <class W>
bool WriteThroughString(
  W* w, const std::string& file, mmOutputFiles& files, std::string& error, bool last = false)
{
  w->WriteToOutputStringOn();
  vtkNew<mmErrorCatcher> we;
  w->AddObserver(vtkCommand::ErrorEvent, we);
  if (!w->Write() || !we->Message.empty())
  {
    error = "cannot write '" + file + "'" + (we->Message.empty() ? "" : ": " + we->Message);
    return false;
  }
  return files.Write(file, w->GetOutputString(), error, last);
}

/**
 * Write `w` (a writer of files only, input set) to the staged temporary name of `file`, then
 * check: VTK's file writers report most failures (and delete the file), but some (OBJ, PLY) leave a
 * short file on a full disk and say nothing, so a file system left without a block counts as
 * a failed write too.
 */
template <class W>
bool WriteThroughFile(W* w, const std::string& file, mmOutputFiles& files, std::string& error)
{
  const std::string temporary = files.Stage(file);
  w->SetFileName(temporary.c_str());
  vtkNew<mmErrorCatcher> we;
  w->AddObserver(vtkCommand::ErrorEvent, we);
  w->Write();
  struct stat st;
  const bool full =
    w->GetErrorCode() == vtkErrorCode::OutOfDiskSpaceError || mmFileSystemFull(temporary);
  if (full || !we->Message.empty() || w->GetErrorCode() != vtkErrorCode::NoError ||
    stat(temporary.c_str(), &st) != 0)
  {
    error = full ? mmWriteFailure(file, ENOSPC)
                 : "cannot write '" + file + "'" + (we->Message.empty() ? "" : ": " + we->Message);
    return false;
  }
  return true;
}

/// The colour of a material block (field data "Color" of a label table: 3 components, 0-255).
bool MaterialColor(vtkDataObject* mesh, unsigned char rgb[3])
{
  vtkFieldData* fd = mesh ? mesh->GetFieldData() : nullptr;
  vtkDataArray* c = fd ? fd->GetArray("Color") : nullptr;
  if (!c || c->GetNumberOfComponents() != 3 || c->GetNumberOfTuples() < 1)
    return false;
  for (int k = 0; k < 3; ++k)
    rgb[k] = static_cast<unsigned char>(std::min(255.0, std::max(0.0, c->GetComponent(0, k))));
  return true;
}

/**
 * The OBJ of a coloured material (already written, staged, by vtkOBJWriter, which cannot write
 * materials in VTK 9.2): a `.mtl` beside it with one material (Kd: the colour), and the
 * `mtllib` / `usemtl` lines after the writer's header comment. Both through `files`.
 */
bool AddObjMaterial(
  const std::string& file, const unsigned char rgb[3], mmOutputFiles& files, std::string& error)
{
  const std::size_t slash = file.rfind('/');
  const std::string base = slash == std::string::npos ? file : file.substr(slash + 1);
  const std::string stem = base.size() > 4 ? base.substr(0, base.size() - 4) : base;
  const std::string mtl = file.substr(0, file.size() - base.size()) + stem + ".mtl";
  char kd[96];
  std::snprintf(
    kd, sizeof kd, "Kd %.6g %.6g %.6g\n", rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
  if (!files.Write(mtl,
        "# MultiMaterialMeshing: the label table's colour of " + base + "\nnewmtl " + stem + "\n" +
          kd + "Ka 0 0 0\nd 1\nillum 1\n",
        error))
    return false;
  // The staged OBJ (Stage gives the same temporary name again), rewritten with the lines.
  const std::string temporary = files.Stage(file);
  std::ifstream in(temporary, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  if (!in.good() && !in.eof())
  {
    error = "cannot write '" + file + "': cannot read back its staged copy";
    return false;
  }
  std::string obj = body.str();
  const std::size_t header = obj.compare(0, 1, "#") == 0 ? obj.find('\n') : std::string::npos;
  const std::size_t at = header == std::string::npos ? 0 : header + 1;
  obj.insert(at, "mtllib " + stem + ".mtl\nusemtl " + stem + "\n");
  return files.Write(file, obj, error);
}

/// The per-material writers: one row per format.
struct MeshFormatRow
{
  const char* Name;
  bool (*Write)(
    vtkDataObject* mesh, const std::string& file, mmOutputFiles& files, std::string& error);
};
const MeshFormatRow MeshFormats[] = {
  { "vtp",
    [](vtkDataObject* mesh, const std::string& file, mmOutputFiles& files, std::string& error)
    {
      vtkNew<vtkXMLPolyDataWriter> w;
      mmSetXMLWriterDefaults(w);
      w->SetInputDataObject(mesh);
      return WriteThroughString(w.Get(), file, files, error);
    } },
  { "stl",
    [](vtkDataObject* mesh, const std::string& file, mmOutputFiles& files, std::string& error)
    {
      vtkNew<vtkSTLWriter> w;
      w->SetFileTypeToBinary();
      w->SetInputDataObject(mesh);
      return WriteThroughFile(w.Get(), file, files, error);
    } },
  { "ply",
    [](vtkDataObject* mesh, const std::string& file, mmOutputFiles& files, std::string& error)
    {
      vtkNew<vtkPLYWriter> w; // its string output stays empty in binary mode (VTK 9.2)
      w->SetFileTypeToBinary();
      w->SetInputDataObject(mesh);
      unsigned char rgb[3];
      if (MaterialColor(mesh, rgb))
      {
        // The label table's colour on every vertex (red, green, blue vertex properties).
        w->SetColorModeToUniformPointColor();
        w->SetColor(rgb);
      }
      return WriteThroughFile(w.Get(), file, files, error);
    } },
  { "obj",
    [](vtkDataObject* mesh, const std::string& file, mmOutputFiles& files, std::string& error)
    {
      vtkNew<vtkOBJWriter> w;
      w->SetInputDataObject(mesh);
      unsigned char rgb[3];
      return WriteThroughFile(w.Get(), file, files, error) &&
        (!MaterialColor(mesh, rgb) || AddObjMaterial(file, rgb, files, error));
    } },
};

/// The label volume writers: one row per extension; Write returns false with a reason.
struct LabelWriterRow
{
  const char* Extension;
  bool (*Write)(
    vtkImageData* image, const std::string& file, mmOutputFiles& files, std::string& error);
};
bool WriteVti(
  vtkImageData* image, const std::string& file, mmOutputFiles& files, std::string& error)
{
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetDataModeToBinary(); // no appended section, see mmSetXMLWriterDefaults
  w->SetInputData(image);
  return WriteThroughString(w.Get(), file, files, error);
}
bool WriteNifti(
  vtkImageData* image, const std::string& file, mmOutputFiles& files, std::string& error)
{
  vtkNew<vtkNIFTIImageWriter> w;
  w->SetInputData(image);
  return WriteThroughFile(w.Get(), file, files, error);
}
const LabelWriterRow LabelWriters[] = {
  { ".vti", WriteVti },
  { ".nii", WriteNifti },
  { ".nii.gz", WriteNifti },
};

const ReaderRow* FindReader(const std::string& file)
{
  for (const auto& row : Readers)
    if (mmEndsWith(file, row.Extension))
      return &row;
  return nullptr;
}

const MeshFormatRow* FindMeshFormat(const std::string& name)
{
  for (const auto& row : MeshFormats)
    if (name == row.Name)
      return &row;
  return nullptr;
}

const LabelWriterRow* FindLabelWriter(const std::string& file)
{
  for (const auto& row : LabelWriters)
    if (mmEndsWith(file, row.Extension))
      return &row;
  return nullptr;
}

// The .vtm writer: VTK's multiblock writer writes the collection file as always, but its
// pieces (one .vtp per material, the bulk of the time) are only recorded, then WritePieces
// writes them in parallel, largest first, each with a writer set up as the multiblock writer
// sets up its own (same settings, so the same bytes).
class ParallelMultiBlockWriter : public vtkXMLMultiBlockDataWriter
{
public:
  static ParallelMultiBlockWriter* New();
  vtkTypeMacro(ParallelMultiBlockWriter, vtkXMLMultiBlockDataWriter);

  /// Write the recorded pieces (mm's thread count) into `files`; returns an error, or "".
  std::string WritePieces(mmOutputFiles& files)
  {
    const std::size_t n = this->Pieces.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(),
      [&](std::size_t a, std::size_t b) {
        return this->Pieces[a].first->GetNumberOfCells() >
          this->Pieces[b].first->GetNumberOfCells();
      });
    std::vector<std::string> errors(n);
    mm::ParallelForEach(static_cast<std::int64_t>(n),
      [&](int, std::int64_t k)
      {
        const std::size_t i = order[static_cast<std::size_t>(k)];
        vtkNew<vtkXMLPolyDataWriter> w;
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
        WriteThroughString(w.Get(), this->Pieces[i].second, files, errors[i]);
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

bool WriteDirectory(vtkMultiBlockDataSet* meshes, const std::string& output,
  const MeshFormatRow& format, mmOutputFiles& files, std::string& error)
{
  struct stat ost;
  if (stat(output.c_str(), &ost) != 0)
  {
    if (mkdir(output.c_str(), 0777) != 0)
    {
      error = errno == ENOSPC ? mmWriteFailure(output, ENOSPC)
                              : "cannot create directory '" + output + "'";
      return false;
    }
    files.AddCreatedFolder(output);
  }
  else if (!S_ISDIR(ost.st_mode))
  {
    error = "'" + output + "' exists and is not a directory (use a .vtm name or a directory)";
    return false;
  }
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(meshes->NewTreeIterator());
  it->VisitOnlyLeavesOn();
  // File names from the block names, sanitised; two blocks whose names give the same file
  // name (also differing in case only) get their label value appended, then a number.
  std::set<std::string> used;
  auto lower = [](std::string s)
  {
    std::transform(s.begin(), s.end(), s.begin(),
      [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  };
  int leaf = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++leaf)
  {
    const char* nm = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
    std::string stem = mmSanitizeFileName(nm ? nm : "block");
    if (used.count(lower(stem)))
    {
      vtkDataObject* d = it->GetCurrentDataObject();
      vtkDataArray* label = d && d->GetFieldData() ? d->GetFieldData()->GetArray("Label") : nullptr;
      const std::string suffix = label && label->GetNumberOfTuples() > 0
        ? mmSanitizeFileName(mmExactLabelText(mmExactLabelValue(label)))
        : std::to_string(leaf);
      std::string candidate = stem + "_" + suffix;
      for (int k = 2; used.count(lower(candidate)); ++k)
        candidate = stem + "_" + suffix + "_" + std::to_string(k);
      stem = candidate;
    }
    used.insert(lower(stem));
    const std::string file = output + "/material_" + stem + "." + format.Name;
    if (!format.Write(it->GetCurrentDataObject(), file, files, error))
      return false;
  }
  return true;
}
} // namespace

//------------------------------------------------------------------------------
void mmErrorCatcher::Execute(vtkObject*, unsigned long event, void* data)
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

void mmErrorCatcher::Watch(vtkAlgorithm* algorithm)
{
  algorithm->AddObserver(vtkCommand::ErrorEvent, this);
  algorithm->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, this);
}

bool mmBuiltWithAddressSanitizer()
{
#ifdef MM_ASAN
  return true;
#else
  return false;
#endif
}

bool mmEndsWith(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() &&
    std::equal(e.rbegin(), e.rend(), s.rbegin(),
      [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

//------------------------------------------------------------------------------
std::string mmLabelVolumeExtensions()
{
  std::string s;
  for (const auto& row : Readers)
    s += (s.empty() ? "" : " ") + std::string(row.Extension);
  return s;
}

vtkSmartPointer<vtkImageData> mmReadLabelVolume(
  const std::string& file, std::string& error, const mmReadLimits& limits)
{
  struct stat st;
  if (stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
  {
    error = "cannot read '" + file + "': no such file";
    return nullptr;
  }
  const ReaderRow* row = FindReader(file);
  if (!row)
  {
    error = "unsupported input '" + file + "' (use " + mmLabelVolumeExtensions() + ")";
    return nullptr;
  }
  if (row->NiftiHeader)
  {
    // VTK's NIfTI reader crashes on some corrupt headers: check the header first.
    const std::string why = mmCheckNiftiHeader(file);
    if (!why.empty())
    {
      error = "cannot read '" + file + "': " + why;
      return nullptr;
    }
  }
  return mmReadLabelVolume(row->Make(file), file, error, limits);
}

vtkSmartPointer<vtkImageData> mmReadLabelVolume(
  vtkAlgorithm* reader, const std::string& name, std::string& error, const mmReadLimits& limits)
{
  const std::string cannot = "cannot read '" + name + "': ";
  vtkNew<mmErrorCatcher> errors;
  errors->Watch(reader);
  // The header first: refuse extents no volume of labels can have before allocating them.
  reader->UpdateInformation();
  if (!errors->Message.empty())
  {
    error = cannot + errors->Message;
    return nullptr;
  }
  int we[6] = { 0, -1, 0, -1, 0, -1 };
  vtkInformation* info = reader->GetOutputInformation(0);
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), we);
  long double points = 1;
  for (int a = 0; a < 3; ++a)
  {
    const long double length =
      std::max<long double>(0, static_cast<long double>(we[2 * a + 1]) - we[2 * a] + 1);
    if (limits.MaximumAxis > 0 && length > limits.MaximumAxis)
    {
      error = cannot + "its header claims " + std::to_string(static_cast<long long>(length)) +
        " points along an axis (more than " + std::to_string(limits.MaximumAxis) + ")";
      return nullptr;
    }
    points *= length;
  }
  const long long headerPoints = static_cast<long long>(std::min<long double>(points, 9e18L));
  if (points > static_cast<long double>(limits.MaximumPoints))
  {
    error = cannot + "its header claims " + std::to_string(headerPoints) + " voxels (more than " +
      (limits.MaximumPoints == 2147483647 ? std::string("2^31-1")
                                          : std::to_string(limits.MaximumPoints)) +
      "); the file is corrupt or too large";
    return nullptr;
  }
  {
    // A corrupt file can make VTK's readers ask for far more memory than the extent in its
    // header needs (libFuzzer: a 1 KB .vti whose compression header claims 10 GB, which took a
    // minute of page faults before failing). During the read, the address space is capped at
    // what is mapped now plus 2 GB plus 64 bytes per point of that extent, so such a request
    // fails at once. Not under AddressSanitizer (it maps its own shadow memory).
    AddressSpaceCap cap(2.0e9 + 64.0 * static_cast<double>(headerPoints), limits.CapAddressSpace);
    try
    {
      reader->Update();
    }
    catch (const std::bad_alloc&)
    {
      error = cannot + "it asks for more memory than its extent needs (a corrupt file?)";
      return nullptr;
    }
  }
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!errors->Message.empty())
  {
    error = cannot + errors->Message;
    return nullptr;
  }
  if (!image || image->GetNumberOfPoints() == 0 ||
    (!image->GetPointData()->GetScalars() && !image->GetCellData()->GetScalars()))
  {
    error = cannot + "no label scalars in the file";
    return nullptr;
  }
  return image;
}

//------------------------------------------------------------------------------
void mmSetXMLWriterDefaults(vtkXMLWriter* w)
{
  // LZ4: about 4 times faster to write than zlib level 1 for a few percent more bytes; every
  // VTK reader since 8.0 reads it.
  w->SetCompressorTypeToLZ4();
  // Inline binary, not the default appended section: Debian 12's security update of expat
  // (2.5.0-1+deb12u2, reparse deferral) makes ParaView 5.11's reader fail on large appended
  // sections ("not well-formed (invalid token)"); inline data reads everywhere.
  w->SetDataModeToBinary();
}

bool mmIsMeshFormat(const std::string& format)
{
  return FindMeshFormat(format) != nullptr;
}

std::string mmMeshFormatList()
{
  const std::size_t n = sizeof(MeshFormats) / sizeof(MeshFormats[0]);
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(MeshFormats[i].Name);
  return s;
}

bool mmWriteVtm(
  vtkMultiBlockDataSet* meshes, const std::string& file, mmOutputFiles& files, std::string& error)
{
  if (meshes->GetNumberOfBlocks() == 0)
  {
    // No material: VTK's writer writes nothing for an empty multiblock; write a valid empty one.
    return files.Write(file,
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <vtkMultiBlockDataSet>\n"
      "  </vtkMultiBlockDataSet>\n</VTKFile>\n",
      error, true);
  }
  // The pieces' folder (FILE without .vtm), made by VTK's writer: removed again on failure
  // when this run created it.
  const std::string folder = file.substr(0, file.size() - 4);
  struct stat st;
  const bool folderExisted = stat(folder.c_str(), &st) == 0;
  vtkNew<ParallelMultiBlockWriter> w;
  w->SetFileName(file.c_str());
  mmSetXMLWriterDefaults(w);
  w->SetInputData(meshes);
  w->WriteToOutputStringOn();
  vtkNew<mmErrorCatcher> we;
  w->AddObserver(vtkCommand::ErrorEvent, we);
  const bool written = w->Write() && we->Message.empty();
  if (!folderExisted && stat(folder.c_str(), &st) == 0)
    files.AddCreatedFolder(folder);
  if (!written)
  {
    error = mmFileSystemFull(file)
      ? mmWriteFailure(file, ENOSPC)
      : "cannot write '" + file + "'" + (we->Message.empty() ? "" : ": " + we->Message);
    return false;
  }
  error = w->WritePieces(files);
  return error.empty() && files.Write(file, w->GetOutputString(), error, true);
}

bool mmWriteVtm(vtkMultiBlockDataSet* meshes, const std::string& file, std::string& error)
{
  mmOutputFiles files;
  return mmWriteVtm(meshes, file, files, error) && files.Commit(error);
}

bool mmWriteMeshes(vtkMultiBlockDataSet* meshes, const std::string& output,
  const std::string& format, mmOutputFiles& files, std::string& error)
{
  if (mmEndsWith(output, ".vtm"))
  {
    if (!format.empty())
    {
      error = "--format applies to a directory OUTPUT, not to .vtm";
      return false;
    }
    return mmWriteVtm(meshes, output, files, error);
  }
  if (const MeshFormatRow* row = FindMeshFormat(format.empty() ? "vtp" : format))
    return WriteDirectory(meshes, output, *row, files, error);
  error = "--format must be " + mmMeshFormatList();
  return false;
}

bool mmWriteMeshes(vtkMultiBlockDataSet* meshes, const std::string& output,
  const std::string& format, std::string& error)
{
  mmOutputFiles files;
  return mmWriteMeshes(meshes, output, format, files, error) && files.Commit(error);
}

//------------------------------------------------------------------------------
bool mmIsLabelVolumeOutput(const std::string& file)
{
  return FindLabelWriter(file) != nullptr;
}

bool mmWriteLabelVolume(
  vtkImageData* image, const std::string& file, mmOutputFiles& files, std::string& error)
{
  const LabelWriterRow* row = FindLabelWriter(file);
  if (!row)
  {
    error = "cannot write '" + file + "': not a .vti, .nii or .nii.gz name";
    return false;
  }
  return row->Write(image, file, files, error);
}

bool mmWriteLabelVolume(vtkImageData* image, const std::string& file, std::string& error)
{
  mmOutputFiles files;
  return mmWriteLabelVolume(image, file, files, error) && files.Commit(error);
}
