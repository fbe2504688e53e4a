// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmInterfaceComplex.h
 * @brief The shared interface complex: the one home of the multi-material surface.
 *
 * The complex holds every interface triangle once, with the labels on its two sides, and every
 * vertex once. Each material's closed mesh is the set of triangles that have the material on one
 * side (flipped where the material is on the front side), so neighbouring materials share their
 * interface exactly: same vertices, same triangles, opposite orientation.
 *
 * Conventions:
 * - A triangle's normal (right-hand rule) points from its Inner label to its Outer label, and
 *   Inner < Outer (compact ids; the exterior pseudo-label -1 of a generic multiblock is smallest).
 * - LabelCount[v]: distinct labels meeting at v (2: inside a patch, 3: on a junction curve,
 *   4 or more: a junction point), the vertex classes of the paper's section 4.4.
 *
 * Built from voxels by BuildFromVoxels (the partition, paper section 4.3) and from an arbitrary
 * set of per-material triangle meshes by ComplexBuilder (the flow on a generic multiblock).
 */
#ifndef mmInterfaceComplex_h
#define mmInterfaceComplex_h

#include "mmGrid.h" // For Dims, LatticeToWorld, ProgressFunction

#include <cstdint> // For int32_t
#include <utility> // For std::pair
#include <vector>  // For std::vector

namespace mm
{

struct InterfaceComplex
{
  std::vector<double> Points;           ///< 3 per vertex.
  std::vector<std::int32_t> Triangles;  ///< 3 per triangle.
  std::vector<std::int32_t> Inner;      ///< Label behind each triangle (Inner < Outer).
  std::vector<std::int32_t> Outer;      ///< Label in front of each triangle.
  std::vector<std::uint8_t> LabelCount; ///< Distinct labels meeting at each vertex.
  int NumberOfLabels = 0;               ///< Labels are in [0, NumberOfLabels) (or -1: exterior).

  std::size_t NumberOfPoints() const { return Points.size() / 3; }
  std::size_t NumberOfTriangles() const { return Triangles.size() / 3; }
  void Clear();
};

/**
 * Paper section 4.3 in one pass over the voxel faces for all labels: every face between two
 * different labels (the outside being `background`) becomes two triangles with a fixed diagonal.
 * When the map mirrors (negative determinant) the windings are flipped so normals still point
 * from Inner to Outer in world space.
 */
void BuildFromVoxels(const std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels,
  const LatticeToWorld& map, InterfaceComplex& out, const ProgressFunction& progress = {});

/**
 * The interfaces BuildFromVoxels would mesh, without meshing them: every pair (Inner, Outer),
 * Inner < Outer, of different labels on the two sides of some voxel face (the outside being
 * `background`), in ascending order. One pass over the voxel faces, no lattice-sized buffers:
 * what the partition's output structure (its blocks and their names) needs when it leaves the
 * mesh to another piece.
 */
std::vector<std::pair<std::int32_t, std::int32_t>> InterfacePairs(
  const std::int32_t* ids, const Dims& d, std::int32_t background, int numLabels);

/// Per-material view: the triangles of every label, as indices into the complex.
struct MaterialTriangles
{
  /// Offsets[l]..Offsets[l+1] index into Triangles (label l+1 shifted: index 0 is label -1).
  std::vector<std::int64_t> Offsets;
  /// Triangle index * 2 + (1 when the label is the triangle's Outer side, i.e. flipped).
  std::vector<std::int64_t> Triangles;
  std::int64_t Begin(int label) const { return Offsets[label + 1]; }
  std::int64_t End(int label) const { return Offsets[label + 2]; }
};
void GroupByMaterial(const InterfaceComplex& c, MaterialTriangles& out);

/// Enclosed volume of every label (index label+1; index 0: the exterior pseudo-label).
std::vector<double> MaterialVolumes(const InterfaceComplex& c);

/// Vertex -> incident triangles (compressed rows).
struct VertexTriangles
{
  std::vector<std::int64_t> Offsets; // size NumberOfPoints + 1
  std::vector<std::int32_t> Triangles;
};
void BuildVertexTriangles(const InterfaceComplex& c, VertexTriangles& out);

/**
 * Recompute LabelCount from the triangles (labels of all triangles incident to each vertex).
 * For a complex built from voxels this equals the count of labels among the 8 voxels.
 */
void ComputeLabelCounts(InterfaceComplex& c, const VertexTriangles& vt);

/**
 * Build a complex from per-material triangle meshes: vertices are identified by `pointKeys`
 * (global ids, or indices of unique coordinates), triangles by their vertex set.
 * Each mesh m has label labels[m]; a triangle seen in one mesh only gets the exterior label -1
 * on its other side. Triangles of mesh m must be oriented outward from m.
 */
class ComplexBuilder
{
public:
  explicit ComplexBuilder(std::size_t numberOfPoints);
  /// Add one triangle (complex vertex ids in [0, numberOfPoints)) of material `label`,
  /// oriented outward.
  void AddTriangle(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t label);
  /// Make room for `count` more triangles and return the index of the first; fill each with
  /// SetTriangle (several threads may fill distinct indices at once).
  std::size_t AddTriangles(std::size_t count);
  /// Set triangle i (an index from AddTriangles), as AddTriangle would add it.
  void SetTriangle(
    std::size_t i, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t label);
  /// Finish: fills triangles, labels and label counts; `points` are the complex vertex coords.
  /// Returns false if a triangle appears more than twice or twice with the same orientation.
  bool Finish(const std::vector<double>& points, int numberOfLabels, InterfaceComplex& out);
  /// For each added triangle (in AddTriangle order): its complex triangle index.
  const std::vector<std::int32_t>& TriangleOfInput() const { return this->InputToComplex; }

private:
  struct Entry
  {
    std::int32_t V[3];
    std::int32_t Sorted[3];
    std::int32_t Label;
    std::int32_t Input;
  };
  std::size_t NumberOfPoints;
  std::vector<Entry> Entries;
  std::vector<std::int32_t> InputToComplex;
};

} // namespace mm

#endif
