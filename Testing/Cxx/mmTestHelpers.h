// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmTestHelpers.h
 * @brief Test-side helpers: error observer and Watch, progress recorder, label images of every
 * integral type, label arrays back to int32 volumes, triangles of a vtkPolyData (and, from
 * mmVoxelTestHelpers.h, 6-connected regions). No project code here.
 */
#ifndef mmTestHelpers_h
#define mmTestHelpers_h

#include "mmPhantoms.h"
#include "mmVoxelTestHelpers.h" // EnvInt, Regions6, CheckMinimumRegionSize

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace mmtest
{

//------------------------------------------------------------------------------ errors
/// Records ErrorEvent / WarningEvent (like vtkTest::ErrorObserver).
class ErrorObserver : public vtkCommand
{
public:
  static ErrorObserver* New() { return new ErrorObserver; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const char* text = data ? static_cast<const char*>(data) : "";
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      this->ErrorText += text;
    }
    else if (event == vtkCommand::WarningEvent)
    {
      ++this->Warnings;
      this->WarningText += text;
    }
  }
  void Clear()
  {
    this->Errors = this->Warnings = 0;
    this->ErrorText.clear();
    this->WarningText.clear();
  }
  int Errors = 0;
  int Warnings = 0;
  std::string ErrorText;
  std::string WarningText;
};

/// Observe the errors and warnings of `a` and the errors of its executive with `o`.
inline void Watch(vtkAlgorithm* a, ErrorObserver* o)
{
  a->AddObserver(vtkCommand::ErrorEvent, o);
  a->AddObserver(vtkCommand::WarningEvent, o);
  a->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, o);
}

//------------------------------------------------------------------------------ progress
/// Records ProgressEvent values; aborts its caller after AbortAfter reports (-1: never).
struct ProgressRecorder : public vtkCommand
{
  static ProgressRecorder* New() { return new ProgressRecorder; }
  void Execute(vtkObject* caller, unsigned long, void* data) override
  {
    this->Values.push_back(*static_cast<double*>(data));
    if (this->AbortAfter >= 0 && static_cast<int>(this->Values.size()) > this->AbortAfter)
      vtkAlgorithm::SafeDownCast(caller)->SetAbortExecute(1);
  }
  std::vector<double> Values;
  int AbortAfter = -1;
};

//------------------------------------------------------------------------------ label images
/// RandomBlobs (seed `seed`) with RandomNoise of the same labels (seed `seed` + 1) sprinkled in:
/// tiny regions and non-manifold configurations for the cures.
inline mmdata::LabelVolume NoisyBlobs(
  int nx, int ny, int nz, int numLabels, std::uint64_t seed, double radius, double noise)
{
  mmdata::LabelVolume v = mmdata::RandomBlobs(nx, ny, nz, numLabels, seed, 0, radius);
  const mmdata::LabelVolume n = mmdata::RandomNoise(nx, ny, nz, numLabels, noise, seed + 1);
  for (std::size_t x = 0; x < v.Size(); ++x)
    if (n.Labels[x])
      v.Labels[x] = n.Labels[x];
  return v;
}

/// Geometry of a test image.
struct ImageGeometry
{
  double Spacing[3] = { 1, 1, 1 };
  double Origin[3] = { 0, 0, 0 };
  double Direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  int ExtentStart[3] = { 0, 0, 0 };
  bool CellData = false;
};

/// Rotation by `angle` about the axis (x, y, z) (normalised here), row-major.
inline void RotationMatrix(double x, double y, double z, double angle, double m[9])
{
  const double n = std::sqrt(x * x + y * y + z * z);
  x /= n;
  y /= n;
  z /= n;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double r[9] = { t * x * x + c, t * x * y - s * z, t * x * z + s * y, t * x * y + s * z,
    t * y * y + c, t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c };
  std::copy(r, r + 9, m);
}

/// Label values of compact id l for the integral type `T`: value[l], ascending, with 0 at
/// index `zeroIndex` (the background), spread over the type's range (extremes included).
template <typename T>
std::vector<T> SpreadValues(int count, int& zeroIndex)
{
  std::vector<T> out;
  if (std::numeric_limits<T>::is_signed)
  {
    // min, then 0, then 1 .. up to max
    out.push_back(std::numeric_limits<T>::min());
    out.push_back(0);
    for (int l = 2; l < count; ++l)
      out.push_back(l + 1 == count ? std::numeric_limits<T>::max() : static_cast<T>(l - 1));
    zeroIndex = 1;
  }
  else
  {
    out.push_back(0);
    for (int l = 1; l < count; ++l)
      out.push_back(l + 1 == count ? std::numeric_limits<T>::max() : static_cast<T>(l));
    zeroIndex = 0;
  }
  out.resize(static_cast<std::size_t>(count));
  return out;
}

/// An image holding `array` as point or cell data (active scalars unless `asScalars` is off).
inline vtkSmartPointer<vtkImageData> MakeImage(
  const int dims[3], const ImageGeometry& g, vtkDataArray* array, bool asScalars = true)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int extra = g.CellData ? 1 : 0;
  image->SetExtent(g.ExtentStart[0], g.ExtentStart[0] + dims[0] - 1 + extra, g.ExtentStart[1],
    g.ExtentStart[1] + dims[1] - 1 + extra, g.ExtentStart[2],
    g.ExtentStart[2] + dims[2] - 1 + extra);
  image->SetSpacing(g.Spacing[0], g.Spacing[1], g.Spacing[2]);
  image->SetOrigin(g.Origin[0], g.Origin[1], g.Origin[2]);
  image->SetDirectionMatrix(g.Direction);
  vtkDataSetAttributes* attributes = g.CellData
    ? static_cast<vtkDataSetAttributes*>(image->GetCellData())
    : static_cast<vtkDataSetAttributes*>(image->GetPointData());
  if (array)
  {
    if (asScalars)
      attributes->SetScalars(array);
    else
      attributes->AddArray(array);
  }
  return image;
}

/// A label array of VTK type `vtkType` holding values[volume label] for every voxel.
template <typename T>
vtkSmartPointer<vtkDataArray> MakeTypedLabels(
  int vtkType, const mmdata::LabelVolume& volume, const std::vector<T>& values, const char* name)
{
  auto a = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(vtkType));
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(volume.Size()));
  T* p = static_cast<T*>(a->GetVoidPointer(0));
  for (std::size_t v = 0; v < volume.Size(); ++v)
    p[v] = values[static_cast<std::size_t>(volume.Labels[v])];
  return a;
}

/// Labels 0..n-1 of a volume as an int array named `name`.
inline vtkSmartPointer<vtkDataArray> MakeIntLabels(
  const mmdata::LabelVolume& volume, const char* name = "labels")
{
  std::vector<int> values;
  for (std::int32_t l = 0; l <= *std::max_element(volume.Labels.begin(), volume.Labels.end()); ++l)
    values.push_back(l);
  return MakeTypedLabels<int>(VTK_INT, volume, values, name);
}

/// Any integral label array as compact int32 ids (test-side: ordered like the values), with the
/// id of value 0 in `background` (0 is always given an id).
struct CompactVolume
{
  int Dims[3] = { 0, 0, 0 };
  std::vector<std::int32_t> Ids;
  std::int32_t Background = 0;
  std::vector<std::string> Names; ///< Decimal text of the value of each id.
};

template <typename T>
void CompactTyped(const T* p, std::size_t n, CompactVolume& out)
{
  std::vector<T> distinct(p, p + n);
  distinct.push_back(T(0));
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  out.Ids.resize(n);
  for (std::size_t v = 0; v < n; ++v)
    out.Ids[v] = static_cast<std::int32_t>(
      std::lower_bound(distinct.begin(), distinct.end(), p[v]) - distinct.begin());
  out.Background = static_cast<std::int32_t>(
    std::lower_bound(distinct.begin(), distinct.end(), T(0)) - distinct.begin());
  out.Names.clear();
  for (const T& d : distinct)
    out.Names.push_back(std::to_string(+d));
}

inline bool ToCompactVolume(vtkDataArray* a, const int dims[3], CompactVolume& out)
{
  std::copy(dims, dims + 3, out.Dims);
  const std::size_t n = static_cast<std::size_t>(a->GetNumberOfTuples());
  if (n != static_cast<std::size_t>(dims[0]) * dims[1] * dims[2] || a->GetNumberOfComponents() != 1)
    return false;
  switch (a->GetDataType())
  {
    vtkTemplateMacro(CompactTyped(static_cast<const VTK_TT*>(a->GetVoidPointer(0)), n, out));
  }
  return true;
}

/// Voxel dimensions of an image's labels (points, or cells).
inline void VoxelDims(vtkImageData* image, bool cellData, int dims[3])
{
  image->GetDimensions(dims);
  if (cellData)
    for (int a = 0; a < 3; ++a)
      dims[a] = std::max(dims[a] - 1, 1);
}

//------------------------------------------------------------------------------ meshes
struct Mesh
{
  std::vector<double> Points;
  std::vector<std::int64_t> Triangles;
  std::size_t NumberOfPoints() const { return Points.size() / 3; }
  std::size_t NumberOfTriangles() const { return Triangles.size() / 3; }
};

/// Empty when `after` has `before`'s connectivity but for voxel faces that took their other
/// diagonal (the flow's FlipDiagonals); else what differs. Each changed cell must pair with
/// another changed cell: in `before` the two share an edge (a diagonal) and span four
/// vertices that are coplanar with diagonals of equal length at `before`'s positions (a voxel
/// face's square); in `after` they use the same four vertices and share the other diagonal,
/// each with the orientation of the cell it replaces.
inline std::string DiagonalFlipsOnly(const Mesh& before, const Mesh& after)
{
  const std::size_t nt = before.NumberOfTriangles();
  if (nt != after.NumberOfTriangles() || before.NumberOfPoints() != after.NumberOfPoints())
    return "connectivity changed (counts)";
  std::vector<std::size_t> changed;
  for (std::size_t t = 0; t < nt; ++t)
    if (!std::equal(
          &before.Triangles[3 * t], &before.Triangles[3 * t] + 3, &after.Triangles[3 * t]))
      changed.push_back(t);
  if (changed.empty())
    return "";
  using Edge = std::pair<std::int64_t, std::int64_t>;
  auto edge = [](std::int64_t a, std::int64_t b) { return a < b ? Edge(a, b) : Edge(b, a); };
  std::map<Edge, std::vector<std::size_t>> cellsOfEdge;
  for (const std::size_t t : changed)
    for (int a = 0; a < 3; ++a)
      cellsOfEdge[edge(before.Triangles[3 * t + a], before.Triangles[3 * t + (a + 1) % 3])]
        .push_back(t);
  auto corners = [](const Mesh& m, std::size_t t)
  {
    std::set<std::int64_t> c(&m.Triangles[3 * t], &m.Triangles[3 * t] + 3);
    return c;
  };
  auto x = [&](std::int64_t v) { return &before.Points[3 * static_cast<std::size_t>(v)]; };
  auto dist2 = [&](std::int64_t a, std::int64_t b)
  {
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += (x(a)[k] - x(b)[k]) * (x(a)[k] - x(b)[k]);
    return d;
  };
  std::vector<std::uint8_t> done(nt, 0);
  for (const std::size_t t : changed)
  {
    if (done[t])
      continue;
    bool paired = false;
    for (int a = 0; a < 3 && !paired; ++a)
    {
      const Edge d1 = edge(before.Triangles[3 * t + a], before.Triangles[3 * t + (a + 1) % 3]);
      for (const std::size_t u : cellsOfEdge[d1])
      {
        if (u == t || done[u])
          continue;
        std::set<std::int64_t> quad = corners(before, t);
        const std::set<std::int64_t> cu = corners(before, u);
        quad.insert(cu.begin(), cu.end());
        if (quad.size() != 4)
          continue;
        const std::set<std::int64_t> o1 = corners(after, t), o2 = corners(after, u);
        bool inside = true;
        for (const std::int64_t v : o1)
          inside = inside && quad.count(v);
        for (const std::int64_t v : o2)
          inside = inside && quad.count(v);
        std::vector<std::int64_t> shared;
        for (const std::int64_t v : o1)
          if (o2.count(v))
            shared.push_back(v);
        if (!inside || o1.size() != 3 || o2.size() != 3 || shared.size() != 2 ||
          edge(shared[0], shared[1]) == d1)
          continue;
        // The start square: coplanar, equal diagonals.
        std::vector<std::int64_t> q(quad.begin(), quad.end());
        double e1[3], e2[3], e3[3];
        for (int k = 0; k < 3; ++k)
        {
          e1[k] = x(q[1])[k] - x(q[0])[k];
          e2[k] = x(q[2])[k] - x(q[0])[k];
          e3[k] = x(q[3])[k] - x(q[0])[k];
        }
        const double vol = e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) -
          e1[1] * (e2[0] * e3[2] - e2[2] * e3[0]) + e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]);
        const double l1 = dist2(d1.first, d1.second), l2 = dist2(shared[0], shared[1]);
        const double scale = std::max(l1, l2);
        if (!(std::fabs(vol) <= 1e-9 * scale * std::sqrt(scale)) ||
          !(std::fabs(l1 - l2) <= 1e-9 * scale))
          continue;
        // Orientation: the new pair turns the same way as the old (same edge directions on
        // the square's boundary).
        std::set<Edge> boundaryOld, boundaryNew;
        for (const Mesh* m : { &before, &after })
          for (const std::size_t c : { t, u })
            for (int k = 0; k < 3; ++k)
            {
              const std::int64_t p0 = m->Triangles[3 * c + k],
                                 p1 = m->Triangles[3 * c + (k + 1) % 3];
              if (edge(p0, p1) != (m == &before ? d1 : edge(shared[0], shared[1])))
                (m == &before ? boundaryOld : boundaryNew).insert(Edge(p0, p1));
            }
        if (boundaryOld != boundaryNew)
          continue;
        done[t] = done[u] = 1;
        paired = true;
        break;
      }
    }
    if (!paired)
      return "cell " + std::to_string(t) + " changed beyond a voxel face's diagonal flip";
  }
  return "";
}

/// The triangles of a vtkPolyData; false when it holds anything but triangles.
inline bool ExtractTriangles(vtkPolyData* pd, Mesh& m)
{
  m.Points.clear();
  m.Triangles.clear();
  if (!pd || pd->GetNumberOfVerts() || pd->GetNumberOfLines() || pd->GetNumberOfStrips())
    return false;
  const vtkIdType np = pd->GetNumberOfPoints();
  m.Points.resize(3 * static_cast<std::size_t>(np));
  for (vtkIdType p = 0; p < np; ++p)
    pd->GetPoint(p, &m.Points[3 * p]);
  vtkCellArray* polys = pd->GetPolys();
  vtkIdType npts;
  const vtkIdType* pts;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    if (npts != 3)
      return false;
    m.Triangles.insert(m.Triangles.end(), { pts[0], pts[1], pts[2] });
  }
  return true;
}

} // namespace mmtest

#endif
