// SPDX-License-Identifier: BSD-3-Clause
#include "mmLabelTable.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace
{
constexpr std::size_t LutSize = 768;
constexpr long long MaximumTableBytes = 64LL << 20;

bool IsRegularFile(const std::string& path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// Text: no NUL and no control character but tab, CR, LF, FF, VT.
bool LooksLikeText(const std::string& bytes)
{
  for (const unsigned char c : bytes)
    if (c == 0 || (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') ||
      c == 0x7f)
      return false;
  return true;
}

std::vector<std::string> Tokens(const std::string& line)
{
  std::vector<std::string> t;
  std::istringstream in(line);
  for (std::string s; in >> s;)
    t.push_back(s);
  return t;
}

bool ParseInteger(const std::string& s, long long& v)
{
  if (s.empty())
    return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

bool ParseByte(const std::string& s, unsigned char& b)
{
  long long v = 0;
  if (!ParseInteger(s, v) || v < 0 || v > 255)
    return false;
  b = static_cast<unsigned char>(v);
  return true;
}

bool IsNumber(const std::string& s)
{
  if (s.empty())
    return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

struct Row
{
  long long Id = 0;
  mmLabelTable::Entry Entry;
};

/// ITK-SNAP: IDX R G B A VIS MSH "LABEL" (7 numbers, then the quoted label).
bool ParseITKSnap(const std::string& line, Row& row)
{
  const std::size_t q0 = line.find('"');
  const std::size_t q1 = line.rfind('"');
  if (q0 == std::string::npos || q1 == q0)
    return false;
  const std::vector<std::string> t = Tokens(line.substr(0, q0));
  if (t.size() != 7 || !ParseInteger(t[0], row.Id))
    return false;
  for (int c = 0; c < 3; ++c)
    if (!ParseByte(t[1 + c], row.Entry.Color[c]))
      return false;
  for (int c = 4; c < 7; ++c)
    if (!IsNumber(t[c]))
      return false;
  row.Entry.HasColor = true;
  row.Entry.Name = line.substr(q0 + 1, q1 - q0 - 1);
  row.Entry.HasName = !row.Entry.Name.empty();
  return true;
}

/// FreeSurfer, 3D Slicer: ID NAME R G B A.
bool ParseFreeSurfer(const std::string& line, Row& row)
{
  const std::vector<std::string> t = Tokens(line);
  if (t.size() < 6 || !ParseInteger(t[0], row.Id) || IsNumber(t[1]) || !IsNumber(t[5]))
    return false;
  for (int c = 0; c < 3; ++c)
    if (!ParseByte(t[2 + c], row.Entry.Color[c]))
      return false;
  row.Entry.HasColor = true;
  row.Entry.Name = t[1];
  row.Entry.HasName = true;
  return true;
}

/// MRIcron names: ID NAME [anything].
bool ParseMRIcronNames(const std::string& line, Row& row)
{
  const std::vector<std::string> t = Tokens(line);
  if (t.size() < 2 || !ParseInteger(t[0], row.Id) || IsNumber(t[1]))
    return false;
  row.Entry.Name = t[1];
  row.Entry.HasName = true;
  return true;
}

using LineParser = bool (*)(const std::string&, Row&);

LineParser ParserOf(mmLabelTableFormat f)
{
  switch (f)
  {
    case mmLabelTableFormat::ITKSnap:
      return ParseITKSnap;
    case mmLabelTableFormat::FreeSurfer:
      return ParseFreeSurfer;
    case mmLabelTableFormat::MRIcronNames:
      return ParseMRIcronNames;
    default:
      return nullptr;
  }
}

/// The format of a text table's first data line.
mmLabelTableFormat DetectLine(const std::string& line)
{
  Row row;
  if (line.find('"') != std::string::npos && ParseITKSnap(line, row))
    return mmLabelTableFormat::ITKSnap;
  if (ParseFreeSurfer(line, row))
    return mmLabelTableFormat::FreeSurfer;
  if (ParseMRIcronNames(line, row))
    return mmLabelTableFormat::MRIcronNames;
  return mmLabelTableFormat::Unknown;
}

/// Add `e` to `table` where the table has no name / no colour for `id` yet.
void Merge(mmLabelTable& table, long long id, const mmLabelTable::Entry& e)
{
  mmLabelTable::Entry& t = table.Entries[id];
  if (e.HasName && !t.HasName)
  {
    t.Name = e.Name;
    t.HasName = true;
  }
  if (e.HasColor && !t.HasColor)
  {
    t.Color = e.Color;
    t.HasColor = true;
  }
}

std::string Quote(const std::string& name)
{
  return "label table '" + name + "'";
}
} // namespace

//------------------------------------------------------------------------------
const mmLabelTable::Entry* mmLabelTable::Find(long long label) const
{
  const auto it = this->Entries.find(label);
  return it == this->Entries.end() ? nullptr : &it->second;
}

const char* mmLabelTableFormatName(mmLabelTableFormat format)
{
  switch (format)
  {
    case mmLabelTableFormat::MRIcronNames:
      return "MRIcron names";
    case mmLabelTableFormat::MRIcronLut:
      return "MRIcron LUT";
    case mmLabelTableFormat::ITKSnap:
      return "ITK-SNAP";
    case mmLabelTableFormat::FreeSurfer:
      return "FreeSurfer/Slicer";
    default:
      return "unknown";
  }
}

bool mmParseLabelTable(const std::string& bytes, const std::string& name, mmLabelTable& table,
  std::vector<std::string>& warnings, mmLabelTableFormat* format)
{
  if (format)
    *format = mmLabelTableFormat::Unknown;
  const bool text = LooksLikeText(bytes);
  if (!text || (bytes.size() == LutSize && bytes.find('\n') == std::string::npos))
  {
    if (bytes.size() != LutSize)
    {
      warnings.push_back(Quote(name) + ": unknown format (binary, " + std::to_string(bytes.size()) +
        " bytes; an MRIcron .lut has 768); ignored");
      return false;
    }
    // MRIcron: 256 red, 256 green, 256 blue bytes; index = label value.
    for (int i = 0; i < 256; ++i)
    {
      mmLabelTable::Entry e;
      e.HasColor = true;
      for (int c = 0; c < 3; ++c)
        e.Color[c] = static_cast<unsigned char>(bytes[static_cast<std::size_t>(256 * c + i)]);
      Merge(table, i, e);
    }
    if (format)
      *format = mmLabelTableFormat::MRIcronLut;
    return true;
  }
  std::istringstream in(bytes);
  std::string line;
  mmLabelTableFormat f = mmLabelTableFormat::Unknown;
  LineParser parse = nullptr;
  std::map<long long, long long> firstLine; // id -> line number in this file
  long long lineNumber = 0, bad = 0, firstBad = 0, duplicates = 0;
  std::string firstDuplicate;
  std::vector<Row> rows;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (lineNumber == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3); // UTF-8 byte order mark
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t\f\v");
    if (first == std::string::npos || line[first] == '#')
      continue;
    if (!parse)
    {
      f = DetectLine(line);
      parse = ParserOf(f);
      if (!parse)
      {
        warnings.push_back(Quote(name) + ": unknown format (line " + std::to_string(lineNumber) +
          " is none of ID NAME ..., ID NAME R G B A, IDX R G B A VIS MSH \"LABEL\"); ignored");
        return false;
      }
    }
    Row row;
    if (!parse(line, row))
    {
      if (bad++ == 0)
        firstBad = lineNumber;
      continue;
    }
    const auto seen = firstLine.emplace(row.Id, lineNumber);
    if (!seen.second)
    {
      if (duplicates++ == 0)
        firstDuplicate = "id " + std::to_string(row.Id) + " at lines " +
          std::to_string(seen.first->second) + " and " + std::to_string(lineNumber);
      continue;
    }
    rows.push_back(row);
  }
  if (format)
    *format = f;
  if (bad > 0)
    warnings.push_back(Quote(name) + ": " + std::to_string(bad) + " line" + (bad > 1 ? "s" : "") +
      " not understood as " + mmLabelTableFormatName(f) + " (first: line " +
      std::to_string(firstBad) + "); skipped");
  if (duplicates > 0)
    warnings.push_back(Quote(name) + ": " + std::to_string(duplicates) + " duplicate id" +
      (duplicates > 1 ? "s" : "") + " (first: " + firstDuplicate +
      "); the first line of each id is kept");
  if (rows.empty())
  {
    warnings.push_back(Quote(name) + ": no labels in it; ignored");
    return false;
  }
  for (const Row& r : rows)
    Merge(table, r.Id, r.Entry);
  return true;
}

bool mmReadLabelTable(const std::string& path, mmLabelTable& table,
  std::vector<std::string>& warnings, mmLabelTableFormat* format)
{
  if (format)
    *format = mmLabelTableFormat::Unknown;
  struct stat st;
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
  {
    warnings.push_back(Quote(path) + ": no such file; ignored");
    return false;
  }
  if (st.st_size > MaximumTableBytes)
  {
    warnings.push_back(Quote(path) + ": " + std::to_string(static_cast<long long>(st.st_size)) +
      " bytes, more than a label table has (64 MB); ignored");
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in.good() && !in.eof())
  {
    warnings.push_back(Quote(path) + ": cannot be read; ignored");
    return false;
  }
  if (!mmParseLabelTable(bytes.str(), path, table, warnings, format))
    return false;
  table.Files.push_back(path);
  return true;
}

bool mmReadLabelTables(
  const std::string& files, mmLabelTable& table, std::vector<std::string>& warnings)
{
  bool any = false;
  std::size_t start = 0;
  while (start <= files.size())
  {
    const std::size_t end = std::min(files.find(';', start), files.size());
    const std::string file = files.substr(start, end - start);
    if (!file.empty())
      any = mmReadLabelTable(file, table, warnings) || any;
    start = end + 1;
  }
  return any;
}

std::vector<std::string> mmFindLabelTables(const std::string& volume)
{
  std::string base = volume;
  const std::size_t slash = base.rfind('/');
  auto endsWith = [](const std::string& s, const char* e)
  {
    const std::size_t n = std::strlen(e);
    return s.size() > n && s.compare(s.size() - n, n, e) == 0;
  };
  if (endsWith(base, ".gz") || endsWith(base, ".GZ"))
    base.erase(base.size() - 3);
  const std::size_t dot = base.rfind('.');
  const std::string stem =
    dot != std::string::npos && (slash == std::string::npos || dot > slash + 1)
    ? base.substr(0, dot)
    : base;
  std::vector<std::string> found;
  for (const char* ext : { ".txt", ".lut" })
    for (const std::string& s : { base, stem })
    {
      const std::string candidate = s + ext;
      if (candidate != volume && IsRegularFile(candidate))
      {
        found.push_back(candidate);
        break;
      }
    }
  return found;
}

std::array<unsigned char, 3> mmCategoricalColor(long long label)
{
  // Golden-angle hues: consecutive labels are 0.382 of the circle apart, and no two of the
  // first few dozen labels share a hue closely; lightness and saturation in three levels.
  const double golden = 0.6180339887498949;
  double h = std::fmod(static_cast<double>(label % 1000003) * golden, 1.0);
  if (h < 0)
    h += 1.0;
  const int level = static_cast<int>(((label % 3) + 3) % 3);
  const double sat[3] = { 0.65, 0.9, 0.45 };
  const double val[3] = { 0.95, 0.75, 0.85 };
  const double s = sat[level], v = val[level];
  const double hh = h * 6.0;
  const int sector = static_cast<int>(hh) % 6;
  const double f = hh - std::floor(hh);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double rgb[3];
  switch (sector)
  {
    case 0:
      rgb[0] = v, rgb[1] = t, rgb[2] = p;
      break;
    case 1:
      rgb[0] = q, rgb[1] = v, rgb[2] = p;
      break;
    case 2:
      rgb[0] = p, rgb[1] = v, rgb[2] = t;
      break;
    case 3:
      rgb[0] = p, rgb[1] = q, rgb[2] = v;
      break;
    case 4:
      rgb[0] = t, rgb[1] = p, rgb[2] = v;
      break;
    default:
      rgb[0] = v, rgb[1] = p, rgb[2] = q;
      break;
  }
  std::array<unsigned char, 3> out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<unsigned char>(std::lround(255.0 * rgb[c]));
  return out;
}

std::string mmSanitizeFileName(const std::string& name)
{
  std::string s = name;
  for (char& c : s)
  {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!((u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') || c == '-' ||
          c == '_' || c == '.'))
      c = '_';
  }
  if (s.empty())
    return "_";
  if (s[0] == '.')
    s[0] = '_';
  return s;
}
