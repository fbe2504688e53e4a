// SPDX-License-Identifier: BSD-3-Clause
#include "mmVTKComplex.h"

#include "Kernels/mmParallel.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

namespace
{
vtkSmartPointer<vtkDataArray> LabelTuple(
  const mmComplexLabels& labels, const char* name, std::int32_t a, std::int32_t b, int components)
{
  vtkSmartPointer<vtkDataArray> arr;
  if (labels.Values)
  {
    arr = vtkSmartPointer<vtkDataArray>::Take(labels.Values->NewInstance());
  }
  else
  {
    arr = vtkSmartPointer<vtkIntArray>::New();
  }
  arr->SetName(name);
  arr->SetNumberOfComponents(components);
  arr->SetNumberOfTuples(1);
  const std::int32_t ids[2] = { a, b };
  for (int c = 0; c < components; ++c)
  {
    if (labels.Values && ids[c] >= 0)
      arr->SetComponent(0, c, labels.Values->GetComponent(ids[c], 0));
    else
      arr->SetComponent(0, c, ids[c]);
  }
  // Exact copy for 64-bit labels (SetComponent goes through double).
  if (labels.Values && labels.Values->GetDataTypeSize() == 8)
  {
    for (int c = 0; c < components; ++c)
      if (ids[c] >= 0)
        std::memcpy(static_cast<char*>(arr->GetVoidPointer(0)) + 8 * c,
          labels.Values->GetVoidPointer(ids[c]), 8);
  }
  return arr;
}

std::string Name(const mmComplexLabels& labels, std::int32_t id)
{
  if (id >= 0 && static_cast<std::size_t>(id) < labels.Names.size())
    return labels.Names[id];
  return id < 0 ? std::string("exterior") : std::to_string(id);
}

// Material l's block name: the table's name when there is a table, else the label number.
std::string MaterialName(const mmComplexLabels& labels, std::int32_t id)
{
  if (id >= 0 && static_cast<std::size_t>(id) < labels.MaterialNames.size())
    return labels.MaterialNames[id];
  return Name(labels, id);
}

// Build one polydata from a list of (triangle, flipped) entries.
vtkSmartPointer<vtkPolyData> MakeMesh(const mm::InterfaceComplex& c, const std::int64_t* entries,
  std::int64_t count, std::vector<std::int32_t>& local, std::vector<std::int32_t>& stamp,
  std::int32_t stampValue, const mmComplexLabels& labels, std::int32_t self, bool boundaryLabels)
{
  std::vector<std::int32_t> used;
  for (std::int64_t e = 0; e < count; ++e)
  {
    const std::int64_t t = entries[e] >> 1;
    for (int a = 0; a < 3; ++a)
    {
      const std::int32_t v = c.Triangles[3 * t + a];
      if (stamp[v] != stampValue)
      {
        stamp[v] = stampValue;
        used.push_back(v);
      }
    }
  }
  std::sort(used.begin(), used.end()); // local order follows the complex's (deterministic)
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(used.size()));
  double* p = static_cast<double*>(points->GetVoidPointer(0));
  vtkNew<vtkIdTypeArray> gids;
  gids->SetName("GlobalIds");
  gids->SetNumberOfTuples(static_cast<vtkIdType>(used.size()));
  vtkNew<vtkUnsignedCharArray> classes;
  classes->SetName("LabelCount");
  classes->SetNumberOfTuples(static_cast<vtkIdType>(used.size()));
  for (std::size_t q = 0; q < used.size(); ++q)
  {
    const std::int32_t v = used[q];
    local[v] = static_cast<std::int32_t>(q);
    std::memcpy(p + 3 * q, &c.Points[3 * static_cast<std::size_t>(v)], 3 * sizeof(double));
    gids->SetValue(static_cast<vtkIdType>(q), v);
    classes->SetValue(static_cast<vtkIdType>(q), c.LabelCount[v]);
  }
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfTuples(count + 1);
  conn->SetNumberOfTuples(3 * count);
  vtkSmartPointer<vtkDataArray> bl;
  if (boundaryLabels)
  {
    bl = labels.Values ? vtkSmartPointer<vtkDataArray>::Take(labels.Values->NewInstance())
                       : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkIntArray>::New());
    bl->SetName("BoundaryLabels");
    bl->SetNumberOfComponents(2);
    bl->SetNumberOfTuples(count);
  }
  const int es = labels.Values ? labels.Values->GetDataTypeSize() : 4;
  for (std::int64_t e = 0; e < count; ++e)
  {
    const std::int64_t t = entries[e] >> 1;
    const bool flip = entries[e] & 1;
    const std::int32_t* tri = &c.Triangles[3 * t];
    offsets->SetValue(e, 3 * e);
    conn->SetValue(3 * e, local[tri[0]]);
    conn->SetValue(3 * e + 1, local[flip ? tri[2] : tri[1]]);
    conn->SetValue(3 * e + 2, local[flip ? tri[1] : tri[2]]);
    if (bl)
    {
      const std::int32_t other = flip ? c.Inner[t] : c.Outer[t];
      const std::int32_t two[2] = { self, other };
      for (int k = 0; k < 2; ++k)
      {
        if (labels.Values && two[k] >= 0)
          std::memcpy(static_cast<char*>(bl->GetVoidPointer(0)) + es * (2 * e + k),
            labels.Values->GetVoidPointer(two[k]), es);
        else
          bl->SetComponent(e, k, two[k]);
      }
    }
  }
  offsets->SetValue(count, 3 * count);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  mesh->GetPointData()->SetGlobalIds(gids);
  mesh->GetPointData()->AddArray(classes);
  if (bl)
    mesh->GetCellData()->AddArray(bl);
  if (labels.VoxelSize > 0)
  {
    vtkNew<vtkDoubleArray> vs;
    vs->SetName("VoxelSize");
    vs->InsertNextValue(labels.VoxelSize);
    mesh->GetFieldData()->AddArray(vs);
  }
  if (labels.HasLattice)
  {
    vtkNew<vtkDoubleArray> lat;
    lat->SetName("LatticeToWorld");
    lat->SetNumberOfComponents(12);
    lat->SetNumberOfTuples(1);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        lat->SetComponent(0, 4 * r + c, labels.Lattice.M[r][c]);
    mesh->GetFieldData()->AddArray(lat);
  }
  return mesh;
}

// Material l's block: its triangles (entries) as MakeMesh builds them, plus field data "Label"
// and "VoxelVolume".
vtkSmartPointer<vtkPolyData> MaterialMesh(const mm::InterfaceComplex& c,
  const std::int64_t* entries, std::int64_t count, std::vector<std::int32_t>& local,
  std::vector<std::int32_t>& stamp, const mmComplexLabels& labels, std::int32_t l)
{
  auto mesh = MakeMesh(c, entries, count, local, stamp, l, labels, l, true);
  mesh->GetFieldData()->AddArray(LabelTuple(labels, "Label", l, 0, 1));
  if (static_cast<std::size_t>(l) < labels.Counts.size())
  {
    vtkNew<vtkDoubleArray> vv;
    vv->SetName("VoxelVolume");
    vv->InsertNextValue(static_cast<double>(labels.Counts[l]) * labels.VoxelVolume);
    mesh->GetFieldData()->AddArray(vv);
  }
  if (static_cast<std::size_t>(l) < labels.MaterialNames.size())
  {
    vtkNew<vtkStringArray> name;
    name->SetName("LabelName");
    name->InsertNextValue(labels.MaterialNames[l]);
    mesh->GetFieldData()->AddArray(name);
  }
  if (static_cast<std::size_t>(l) < labels.Colors.size())
  {
    vtkNew<vtkUnsignedCharArray> color;
    color->SetName("Color");
    color->SetNumberOfComponents(3);
    color->InsertNextTypedTuple(labels.Colors[l].data());
    mesh->GetFieldData()->AddArray(color);
  }
  return mesh;
}

// Interface (inner, outer)'s block, block number `block`, and its name.
vtkSmartPointer<vtkPolyData> PatchMesh(const mm::InterfaceComplex& c, const std::int64_t* entries,
  std::int64_t count, std::vector<std::int32_t>& local, std::vector<std::int32_t>& stamp,
  std::int32_t block, const mmComplexLabels& labels, std::int32_t inner, std::int32_t outer)
{
  auto mesh = MakeMesh(c, entries, count, local, stamp, block, labels, inner, false);
  mesh->GetFieldData()->AddArray(LabelTuple(labels, "BoundaryLabels", inner, outer, 2));
  return mesh;
}

std::string PatchName(const mmComplexLabels& labels, std::int32_t inner, std::int32_t outer)
{
  return Name(labels, inner) + "_" + Name(labels, outer);
}
} // namespace

vtkSmartPointer<vtkPolyData> mmMaterialGeometry(
  const mm::InterfaceComplex& c, const mmComplexLabels& labels, std::int32_t self)
{
  std::vector<std::int64_t> entries;
  for (std::size_t t = 0; t < c.NumberOfTriangles(); ++t)
  {
    if (c.Inner[t] == self)
      entries.push_back(2 * static_cast<std::int64_t>(t));
    else if (c.Outer[t] == self)
      entries.push_back(2 * static_cast<std::int64_t>(t) + 1);
  }
  std::vector<std::int32_t> local(c.NumberOfPoints(), -1), stamp(c.NumberOfPoints(), -1);
  return MakeMesh(c, entries.data(), static_cast<std::int64_t>(entries.size()), local, stamp, 0,
    labels, self, true);
}

void mmComplexToMaterials(const mm::InterfaceComplex& c, const mmComplexLabels& labels,
  bool includeBackground, vtkMultiBlockDataSet* out)
{
  out->Initialize();
  mm::MaterialTriangles groups;
  mm::GroupByMaterial(c, groups);
  std::vector<std::int32_t> materials;
  for (std::int32_t l = 0; l < c.NumberOfLabels; ++l)
    if (groups.Begin(l) != groups.End(l) && (l != labels.Background || includeBackground))
      materials.push_back(l);
  // One mesh per material, built in parallel (largest first), each thread with its own
  // vertex maps; the blocks are then set in label order.
  std::vector<std::int32_t> order(materials.begin(), materials.end());
  std::stable_sort(order.begin(), order.end(),
    [&](std::int32_t a, std::int32_t b)
    { return groups.End(a) - groups.Begin(a) > groups.End(b) - groups.Begin(b); });
  std::vector<vtkSmartPointer<vtkPolyData>> meshes(static_cast<std::size_t>(c.NumberOfLabels));
  const int workers = mm::ParallelWorkers(static_cast<std::int64_t>(order.size()));
  std::vector<std::vector<std::int32_t>> local(workers), stamp(workers);
  mm::ParallelForEach(static_cast<std::int64_t>(order.size()),
    [&](int w, std::int64_t i)
    {
      const std::int32_t l = order[static_cast<std::size_t>(i)];
      if (stamp[w].empty())
      {
        local[w].assign(c.NumberOfPoints(), -1);
        stamp[w].assign(c.NumberOfPoints(), -2);
      }
      const std::int64_t b = groups.Begin(l), e = groups.End(l);
      meshes[static_cast<std::size_t>(l)] =
        MaterialMesh(c, groups.Triangles.data() + b, e - b, local[w], stamp[w], labels, l);
    });
  unsigned int block = 0;
  for (const std::int32_t l : materials)
  {
    out->SetBlock(block, meshes[static_cast<std::size_t>(l)]);
    out->GetMetaData(block)->Set(vtkCompositeDataSet::NAME(), MaterialName(labels, l).c_str());
    ++block;
  }
}

void mmComplexToPatches(
  const mm::InterfaceComplex& c, const mmComplexLabels& labels, vtkMultiBlockDataSet* out)
{
  out->Initialize();
  const std::size_t nt = c.NumberOfTriangles();
  std::vector<std::int64_t> order(nt);
  for (std::size_t t = 0; t < nt; ++t)
    order[t] = static_cast<std::int64_t>(t) * 2;
  std::stable_sort(order.begin(), order.end(),
    [&](std::int64_t x, std::int64_t y)
    {
      const std::int64_t a = x >> 1, b = y >> 1;
      return c.Inner[a] != c.Inner[b] ? c.Inner[a] < c.Inner[b] : c.Outer[a] < c.Outer[b];
    });
  std::vector<std::int32_t> local(c.NumberOfPoints(), -1), stamp(c.NumberOfPoints(), -2);
  unsigned int block = 0;
  for (std::size_t s = 0; s < nt;)
  {
    const std::int64_t t0 = order[s] >> 1;
    std::size_t e = s + 1;
    while (e < nt && c.Inner[order[e] >> 1] == c.Inner[t0] && c.Outer[order[e] >> 1] == c.Outer[t0])
      ++e;
    out->SetBlock(block,
      PatchMesh(c, order.data() + s, static_cast<std::int64_t>(e - s), local, stamp,
        static_cast<std::int32_t>(block), labels, c.Inner[t0], c.Outer[t0]));
    out->GetMetaData(block)->Set(
      vtkCompositeDataSet::NAME(), PatchName(labels, c.Inner[t0], c.Outer[t0]).c_str());
    ++block;
    s = e;
  }
}

void mmEmptyMaterials(const std::vector<std::pair<std::int32_t, std::int32_t>>& interfaces,
  const mmComplexLabels& labels, bool includeBackground, vtkMultiBlockDataSet* out)
{
  out->Initialize();
  // A material has a block when it has a triangle, i.e. when it is on a side of an interface.
  std::vector<std::int32_t> materials;
  for (const auto& ab : interfaces)
    for (const std::int32_t l : { ab.first, ab.second })
      if (l >= 0 && (l != labels.Background || includeBackground))
        materials.push_back(l);
  std::sort(materials.begin(), materials.end());
  materials.erase(std::unique(materials.begin(), materials.end()), materials.end());
  const mm::InterfaceComplex none;
  std::vector<std::int32_t> local, stamp;
  unsigned int block = 0;
  for (const std::int32_t l : materials)
  {
    out->SetBlock(block, MaterialMesh(none, nullptr, 0, local, stamp, labels, l));
    out->GetMetaData(block)->Set(vtkCompositeDataSet::NAME(), MaterialName(labels, l).c_str());
    ++block;
  }
}

void mmEmptyPatches(const std::vector<std::pair<std::int32_t, std::int32_t>>& interfaces,
  const mmComplexLabels& labels, vtkMultiBlockDataSet* out)
{
  out->Initialize();
  const mm::InterfaceComplex none;
  std::vector<std::int32_t> local, stamp;
  unsigned int block = 0;
  for (const auto& ab : interfaces)
  {
    out->SetBlock(block,
      PatchMesh(none, nullptr, 0, local, stamp, static_cast<std::int32_t>(block), labels, ab.first,
        ab.second));
    out->GetMetaData(block)->Set(
      vtkCompositeDataSet::NAME(), PatchName(labels, ab.first, ab.second).c_str());
    ++block;
  }
}

void mmEmptyLike(vtkMultiBlockDataSet* in, vtkMultiBlockDataSet* out)
{
  out->Initialize();
  out->CopyStructure(in);
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(in->NewTreeIterator());
  it->VisitOnlyLeavesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataSet* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (!leaf)
      continue;
    vtkSmartPointer<vtkDataSet> empty = vtkSmartPointer<vtkDataSet>::Take(leaf->NewInstance());
    if (auto* pd = vtkPolyData::SafeDownCast(empty))
    {
      vtkNew<vtkPoints> points;
      points->SetDataTypeToDouble();
      pd->SetPoints(points);
      vtkNew<vtkCellArray> polys;
      pd->SetPolys(polys);
    }
    // The same arrays (and attribute roles) with no tuples; the field data as it is.
    empty->GetPointData()->CopyAllOn();
    empty->GetPointData()->CopyAllocate(leaf->GetPointData(), 0);
    empty->GetCellData()->CopyAllOn();
    empty->GetCellData()->CopyAllocate(leaf->GetCellData(), 0);
    empty->GetFieldData()->ShallowCopy(leaf->GetFieldData());
    out->SetDataSet(it, empty);
  }
  out->GetFieldData()->ShallowCopy(in->GetFieldData());
}

namespace
{
// A cell array's offsets or connectivity as 64-bit ids: a view of its own storage when that is
// 64-bit, else a converted copy.
struct Ids64
{
  std::vector<std::int64_t> Copy;
  const std::int64_t* Data = nullptr;
  std::int64_t Size = 0;
  void Set(vtkCellArray* a, bool offsets)
  {
    if (a->IsStorage64Bit())
    {
      vtkTypeInt64Array* x = offsets ? a->GetOffsetsArray64() : a->GetConnectivityArray64();
      Data = reinterpret_cast<const std::int64_t*>(x->GetPointer(0));
      Size = x->GetNumberOfValues();
      return;
    }
    vtkTypeInt32Array* x = offsets ? a->GetOffsetsArray32() : a->GetConnectivityArray32();
    Copy.assign(x->GetPointer(0), x->GetPointer(0) + x->GetNumberOfValues());
    Data = Copy.data();
    Size = static_cast<std::int64_t>(Copy.size());
  }
};
} // namespace

long double mmExactLabelValue(vtkDataArray* a, vtkIdType tuple, int component)
{
  const vtkIdType index = tuple * a->GetNumberOfComponents() + component;
  switch (a->GetDataType())
  {
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      if (a->GetDataTypeSize() == 8)
      {
        std::int64_t v;
        std::memcpy(&v, static_cast<const char*>(a->GetVoidPointer(0)) + 8 * index, 8);
        return static_cast<long double>(v);
      }
      break;
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      if (a->GetDataTypeSize() == 8)
      {
        std::uint64_t v;
        std::memcpy(&v, static_cast<const char*>(a->GetVoidPointer(0)) + 8 * index, 8);
        return static_cast<long double>(v);
      }
      break;
    default:
      break;
  }
  return static_cast<long double>(a->GetComponent(tuple, component));
}

std::string mmExactLabelText(long double value)
{
  return value < 0 ? std::to_string(static_cast<long long>(value))
                   : std::to_string(static_cast<unsigned long long>(value));
}

bool mmMaterialsToComplex(
  vtkMultiBlockDataSet* in, mm::InterfaceComplex& c, mmComplexMapping& mapping, std::string& error)
{
  mapping = mmComplexMapping();
  c.Clear();
  // Leaves and their labels.
  std::vector<long double>& labelValues = mapping.BlockLabelValue;
  {
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(in->NewTreeIterator());
    it->VisitOnlyLeavesOn();
    int leaf = 0;
    bool latticeSeen = false, latticeConflict = false;
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++leaf)
    {
      vtkPolyData* pd = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
      if (!pd)
      {
        error = "every block must be a vtkPolyData of one material";
        return false;
      }
      mapping.Blocks.push_back(pd);
      vtkDataArray* lab = pd->GetFieldData()->GetArray("Label");
      labelValues.push_back(lab && lab->GetNumberOfTuples() > 0 ? mmExactLabelValue(lab)
                                                                : static_cast<long double>(leaf));
      vtkDataArray* vs = pd->GetFieldData()->GetArray("VoxelSize");
      if (vs && vs->GetNumberOfTuples() > 0)
        mapping.VoxelSize = vs->GetComponent(0, 0);
      vtkDataArray* lat = pd->GetFieldData()->GetArray("LatticeToWorld");
      if (lat && lat->GetNumberOfTuples() == 1 && lat->GetNumberOfComponents() == 12)
      {
        mm::LatticeToWorld m;
        bool finite = true;
        for (int r = 0; r < 3; ++r)
          for (int k = 0; k < 4; ++k)
          {
            m.M[r][k] = lat->GetComponent(0, 4 * r + k);
            finite = finite && std::isfinite(m.M[r][k]);
          }
        // The first block's lattice; blocks that disagree (not one voxel grid) drop it.
        bool same = true;
        for (int r = 0; r < 3; ++r)
          same = same && std::equal(m.M[r], m.M[r] + 4, mapping.Lattice.M[r]);
        if (!finite || (latticeSeen && !same))
          latticeConflict = true;
        else if (!latticeSeen)
          mapping.Lattice = m;
        latticeSeen = true;
      }
    }
    mapping.HasLattice = latticeSeen && !latticeConflict;
  }
  std::vector<long double> sortedValues = labelValues;
  std::sort(sortedValues.begin(), sortedValues.end());
  if (std::adjacent_find(sortedValues.begin(), sortedValues.end()) != sortedValues.end())
  {
    error = "two blocks have the same Label";
    return false;
  }
  for (const long double value : labelValues)
    mapping.BlockLabel.push_back(static_cast<std::int32_t>(
      std::lower_bound(sortedValues.begin(), sortedValues.end(), value) - sortedValues.begin()));
  bool haveGlobalIds = !mapping.Blocks.empty();
  for (vtkPolyData* pd : mapping.Blocks)
    haveGlobalIds =
      haveGlobalIds && (pd->GetNumberOfPoints() == 0 || pd->GetPointData()->GetGlobalIds());
  // Complex vertices.
  std::vector<double> points;
  std::unordered_map<long long, std::int32_t> byId;
  struct Key
  {
    double X[3];
    bool operator==(const Key& o) const { return std::memcmp(X, o.X, sizeof(X)) == 0; }
  };
  struct KeyHash
  {
    std::size_t operator()(const Key& k) const
    {
      std::size_t h = 1469598103934665603ull;
      const unsigned char* b = reinterpret_cast<const unsigned char*>(k.X);
      for (std::size_t i = 0; i < sizeof(k.X); ++i)
        h = (h ^ b[i]) * 1099511628211ull;
      return h;
    }
  };
  std::unordered_map<Key, std::int32_t, KeyHash> byCoord;
  mapping.PointToVertex.resize(mapping.Blocks.size());
  // Global ids in a compact range (the partition's: 0 .. vertices - 1) use a dense table
  // instead of the hash map.
  long long gidMin = 0, gidMax = -1, totalPoints = 0;
  if (haveGlobalIds)
  {
    bool first = true;
    for (vtkPolyData* pd : mapping.Blocks)
    {
      vtkDataArray* gid = pd->GetPointData()->GetGlobalIds();
      totalPoints += pd->GetNumberOfPoints();
      if (!gid || gid->GetNumberOfTuples() == 0)
        continue;
      // (A plain loop: vtkDataArray::GetRange runs on vtkSMPTools, whose STDThread backend in
      // VTK 9.2 starts its threads for every call.)
      double r[2] = { gid->GetComponent(0, 0), gid->GetComponent(0, 0) };
      for (vtkIdType q = 1; q < gid->GetNumberOfTuples(); ++q)
      {
        const double g = gid->GetComponent(q, 0);
        r[0] = std::min(r[0], g);
        r[1] = std::max(r[1], g);
      }
      if (first || r[0] < gidMin)
        gidMin = static_cast<long long>(r[0]);
      if (first || r[1] > gidMax)
        gidMax = static_cast<long long>(r[1]);
      first = false;
    }
  }
  std::vector<std::int32_t> dense;
  if (haveGlobalIds && gidMax >= gidMin && gidMax - gidMin < 4 * totalPoints + 1024)
    dense.assign(static_cast<std::size_t>(gidMax - gidMin + 1), -1);
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
  {
    vtkPolyData* pd = mapping.Blocks[b];
    const vtkIdType np = pd->GetNumberOfPoints();
    auto& map = mapping.PointToVertex[b];
    map.resize(static_cast<std::size_t>(np));
    vtkDataArray* gid = haveGlobalIds ? pd->GetPointData()->GetGlobalIds() : nullptr;
    for (vtkIdType q = 0; q < np; ++q)
    {
      Key k;
      pd->GetPoint(q, k.X);
      std::int32_t id;
      if (gid && !dense.empty())
      {
        const double g = gid->GetComponent(q, 0);
        if (!(g >= static_cast<double>(gidMin) && g <= static_cast<double>(gidMax)))
        {
          error = "the global ids must be finite numbers";
          return false;
        }
        std::int32_t& slot = dense[static_cast<std::size_t>(static_cast<long long>(g) - gidMin)];
        if (slot < 0)
        {
          slot = static_cast<std::int32_t>(points.size() / 3);
          points.insert(points.end(), k.X, k.X + 3);
        }
        id = slot;
      }
      else if (gid)
      {
        auto r = byId.emplace(static_cast<long long>(gid->GetComponent(q, 0)),
          static_cast<std::int32_t>(points.size() / 3));
        id = r.first->second;
        if (r.second)
          points.insert(points.end(), k.X, k.X + 3);
      }
      else
      {
        auto r = byCoord.emplace(k, static_cast<std::int32_t>(points.size() / 3));
        id = r.first->second;
        if (r.second)
          points.insert(points.end(), k.X, k.X + 3);
      }
      map[q] = id;
    }
  }
  // Triangles: every block's connectivity checked (triangles only, point ids in range), then
  // the builder's entries filled in parallel, each block into its own index range.
  mm::ComplexBuilder builder(points.size() / 3);
  std::vector<std::size_t> firstEntry(mapping.Blocks.size()), count(mapping.Blocks.size());
  std::vector<Ids64> connectivity(mapping.Blocks.size());
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
  {
    vtkPolyData* pd = mapping.Blocks[b];
    if (pd->GetNumberOfVerts() || pd->GetNumberOfLines() || pd->GetNumberOfStrips())
    {
      error = "blocks must hold triangles only (no vertices, lines or strips)";
      return false;
    }
    vtkCellArray* polys = pd->GetPolys();
    const vtkIdType nc = polys ? polys->GetNumberOfCells() : 0;
    Ids64 offsets;
    if (nc > 0)
    {
      offsets.Set(polys, true);
      connectivity[b].Set(polys, false);
    }
    for (vtkIdType q = 0; q < nc; ++q)
    {
      const std::int64_t npts = offsets.Data[q + 1] - offsets.Data[q];
      if (npts != 3)
      {
        error = "blocks must hold triangles only (found a polygon with " + std::to_string(npts) +
          " points)";
        return false;
      }
    }
    const vtkIdType np = static_cast<vtkIdType>(mapping.PointToVertex[b].size());
    const std::int64_t* ids = connectivity[b].Data;
    for (vtkIdType q = 0; q < 3 * nc; ++q)
      if (ids[q] < 0 || ids[q] >= np)
      {
        error = "a triangle refers to a point the block does not have";
        return false;
      }
    if (nc > 0 && (offsets.Data[0] != 0 || connectivity[b].Size != 3 * nc))
    {
      error = "a block's cell array is inconsistent (offsets and connectivity disagree)";
      return false;
    }
    count[b] = static_cast<std::size_t>(nc);
    firstEntry[b] = builder.AddTriangles(count[b]);
  }
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
  {
    const std::int32_t label = mapping.BlockLabel[b];
    const auto& map = mapping.PointToVertex[b];
    const std::int64_t* ids = connectivity[b].Data;
    const std::size_t first = firstEntry[b];
    mm::ParallelFor(static_cast<std::int64_t>(count[b]), 20000,
      [&](int, std::int64_t t0, std::int64_t t1)
      {
        for (std::int64_t t = t0; t < t1; ++t)
          builder.SetTriangle(first + static_cast<std::size_t>(t), map[ids[3 * t]],
            map[ids[3 * t + 1]], map[ids[3 * t + 2]], label);
      });
  }
  if (!builder.Finish(points, static_cast<int>(sortedValues.size()), c))
  {
    error = "the meshes do not form a shared interface complex (a triangle is shared by more "
            "than two blocks or with the same orientation)";
    return false;
  }
  const std::vector<std::int32_t>& toComplex = builder.TriangleOfInput();
  mapping.CellToTriangle.resize(mapping.Blocks.size());
  for (std::size_t b = 0; b < mapping.Blocks.size(); ++b)
    mapping.CellToTriangle[b].assign(toComplex.begin() + static_cast<std::ptrdiff_t>(firstEntry[b]),
      toComplex.begin() + static_cast<std::ptrdiff_t>(firstEntry[b] + count[b]));
  return true;
}
