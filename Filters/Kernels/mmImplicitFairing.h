// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmImplicitFairing.h
 * @brief One backward-Euler step of the bi-Laplacian (fourth-order) flow on a vertex graph.
 *
 * Unknown vertices x (rows), each with a list of neighbours (unknown or fixed). With the
 * operator (L x)_r = (1 / m_r) sum_{u in N(r)} w_ru (x_u - x_r) (the umbrella: w = 1, m_r = d_r
 * = |N(r)|; or cotangent weights and vertex areas) the step minimises
 *
 *   E(x) = sum_r m_r |x_r - y_r|^2 + tau sum_r m_r |(L x)_r|^2,
 *
 * y the current positions: the implicit (backward Euler) step of dx/dt = -L^2 x, Desbrun et
 * al.'s implicit fairing with the squared umbrella. Frequencies k are damped by 1 / (1 + tau k^4)
 * (k in 1 / edge lengths), so wavelengths of a few edges vanish in one step while shapes much
 * larger than tau^(1/4) edges keep their position: large steps are unconditionally stable.
 * The umbrella (not the cotangent) operator also spreads vertices evenly over the surface: the
 * tangential regularisation of the paper's flow.
 *
 * The normal equations (D + tau B^T D^-1 B) x = D y - tau B^T D^-1 b (B: the rows' operator on
 * the unknowns, b: the fixed neighbours' sums) are solved by conjugate gradients with a Jacobi
 * preconditioner, three coordinates at once. Every sum is taken in a fixed order (reductions by
 * fixed blocks of rows), so the result is the same to the bit for any thread count.
 */
#ifndef mmImplicitFairing_h
#define mmImplicitFairing_h

#include <cstddef> // For std::size_t
#include <cstdint> // For std::int32_t
#include <memory>  // For std::unique_ptr
#include <vector>  // For std::vector

namespace mm
{

/// The graph of one fairing solve: unknown rows and their neighbour lists (vertex ids).
struct FairingGraph
{
  std::vector<std::int32_t> Rows;       ///< Vertex id of each unknown.
  std::vector<std::int64_t> Offsets;    ///< Rows.size() + 1 offsets into Neighbours.
  std::vector<std::int32_t> Neighbours; ///< Vertex ids; those that are not rows stay fixed.
  /// Optional: a weight per neighbour entry (w_ru > 0) and a mass per row (m_r > 0), for
  /// (L x)_r = (1 / m_r) sum_u w_ru (x_u - x_r), e.g. cotangent weights and vertex areas.
  /// Empty: the umbrella, w = 1 and m_r = d_r.
  std::vector<double> Weights;
  std::vector<double> Mass;
};

struct FairingResult
{
  int Iterations = 0;          ///< Conjugate-gradient iterations (the most of the 3 coordinates).
  double RelativeResidual = 0; ///< Largest final ||r|| / ||r0|| of the 3 coordinates.
};

/**
 * The solver of one fairing graph, for many steps: the graph's connectivity (Rows, Offsets,
 * Neighbours) is analysed once (each vertex's row, B's pattern on the unknowns, its transpose,
 * whether the pattern is symmetric) and the work arrays of conjugate gradients are kept; each
 * Step only refills the values (weights, masses, the fixed neighbours' sums, the diagonal and the
 * right-hand side) at the current positions. A step gives the same bits as ImplicitFairingStep
 * on the same graph, for any thread count.
 */
class FairingSystem
{
public:
  FairingSystem();
  ~FairingSystem();
  FairingSystem(const FairingSystem&) = delete;
  FairingSystem& operator=(const FairingSystem&) = delete;

  /// Analyses the connectivity of `g` for vertex ids below `numberOfVertices`. Weights and
  /// Mass are not read here (they may change between steps, the connectivity may not).
  void SetGraph(const FairingGraph& g, std::size_t numberOfVertices);

  /// ImplicitFairingStep on `g`, which must have the connectivity given to SetGraph (a graph
  /// with other row or entry counts, or points for another vertex count, is analysed anew).
  /// `pinned` (one flag per vertex id, or null): rows flagged non-zero are held at y by a
  /// penalty (E gains PinWeight = 1000 times the row's Jacobi diagonal times |x_r - y_r|^2),
  /// so they move by about a thousandth of their free step while their bending terms still
  /// shape their neighbours.
  FairingResult Step(const FairingGraph& g, std::vector<double>& points, double tau,
    int maxIterations = 200, double tolerance = 1e-4,
    const std::uint8_t* pinned = nullptr);

  /// Frees the analysis and the work arrays (the next Step analyses its graph anew).
  void ReleaseMemory();

private:
  struct Internals;
  std::unique_ptr<Internals> I;
};

/**
 * One implicit step: replaces the rows' positions in `points` (3 doubles per vertex id, y) by
 * the minimiser of E. `tau` >= 0 (units: those of L^-2, e.g. length^4 for cotangent weights and
 * areas, edges^4 for the umbrella). Conjugate gradients start from y and stop when the residual
 * is `tolerance` times its start value, or after `maxIterations`. For repeated steps on one
 * graph, FairingSystem keeps the analysis of its connectivity.
 */
FairingResult ImplicitFairingStep(const FairingGraph& g, std::vector<double>& points, double tau,
  int maxIterations = 200, double tolerance = 1e-4);

} // namespace mm

#endif
