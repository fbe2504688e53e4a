// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmSnapshot.h
 * @brief Test-side: the bytes of a pipeline's outputs (arrays, block names, connectivity, point /
 * cell / field data) in a fixed order, and where two snapshots first differ. Two snapshots are
 * equal iff the outputs are byte-identical.
 */
#ifndef mmSnapshot_h
#define mmSnapshot_h

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace mmtest
{
/// The bytes of an output, labelled, in a fixed order; two snapshots are equal iff the outputs
/// are byte-identical.
struct Snapshot
{
  std::vector<std::string> Names;
  std::vector<std::string> Bytes;
  void Add(const std::string& name, const void* p, std::size_t n)
  {
    this->Names.push_back(name);
    this->Bytes.emplace_back(static_cast<const char*>(p), n);
  }
  void Add(const std::string& name, vtkDataArray* a)
  {
    if (!a)
    {
      this->Add(name + " (none)", "", 0);
      return;
    }
    this->Add(name + " [" + a->GetDataTypeAsString() + " x" +
        std::to_string(a->GetNumberOfComponents()) + "]",
      a->GetVoidPointer(0),
      static_cast<std::size_t>(a->GetDataSize()) * static_cast<std::size_t>(a->GetDataTypeSize()));
  }
  void AddAttributes(const std::string& where, vtkFieldData* fd, bool skipTimes)
  {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = fd->GetArray(i);
      const std::string n = fd->GetArrayName(i) ? fd->GetArrayName(i) : "";
      if (a && !(skipTimes && n.find("Time") != std::string::npos))
        this->Add(where + "/" + n, a);
    }
  }
  void AddBlocks(vtkMultiBlockDataSet* mb)
  {
    const unsigned nb = mb->GetNumberOfBlocks();
    this->Add("blocks", &nb, sizeof nb);
    for (unsigned b = 0; b < nb; ++b)
    {
      const char* name =
        mb->HasMetaData(b) ? mb->GetMetaData(b)->Get(vtkCompositeDataSet::NAME()) : nullptr;
      const std::string where = "block " + std::to_string(b) + " '" + (name ? name : "") + "'";
      this->Add(where + " name", name ? name : "", name ? std::strlen(name) : 0);
      vtkPolyData* pd = vtkPolyData::SafeDownCast(mb->GetBlock(b));
      if (!pd)
      {
        this->Add(where + " not polydata", "", 0);
        continue;
      }
      this->Add(where + " points", pd->GetPoints() ? pd->GetPoints()->GetData() : nullptr);
      this->Add(where + " offsets", pd->GetPolys()->GetOffsetsArray());
      this->Add(where + " connectivity", pd->GetPolys()->GetConnectivityArray());
      this->AddAttributes(where + " point data", pd->GetPointData(), false);
      this->AddAttributes(where + " cell data", pd->GetCellData(), false);
      this->AddAttributes(where + " field data", pd->GetFieldData(), false);
    }
    this->AddAttributes("multiblock field data", mb->GetFieldData(), true);
  }
};

/// Where two snapshots first differ ("" when identical).
inline std::string FirstDifference(const Snapshot& a, const Snapshot& b)
{
  if (a.Names != b.Names)
  {
    for (std::size_t i = 0; i < std::min(a.Names.size(), b.Names.size()); ++i)
      if (a.Names[i] != b.Names[i])
        return "item " + std::to_string(i) + ": '" + a.Names[i] + "' vs '" + b.Names[i] + "'";
    return std::to_string(a.Names.size()) + " items vs " + std::to_string(b.Names.size());
  }
  std::size_t differing = 0;
  std::string first;
  for (std::size_t i = 0; i < a.Bytes.size(); ++i)
    if (a.Bytes[i] != b.Bytes[i])
    {
      if (first.empty())
      {
        std::size_t k = 0;
        while (k < a.Bytes[i].size() && k < b.Bytes[i].size() && a.Bytes[i][k] == b.Bytes[i][k])
          ++k;
        first = a.Names[i] + " (" + std::to_string(a.Bytes[i].size()) + " vs " +
          std::to_string(b.Bytes[i].size()) + " bytes, first difference at byte " +
          std::to_string(k) + ")";
      }
      ++differing;
    }
  return differing ? std::to_string(differing) + " items differ, first " + first : "";
}

} // namespace mmtest

#endif
