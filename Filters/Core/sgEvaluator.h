/**
 * @file sgEvaluator.h
 * @brief Batched, multithreaded evaluation of a sparse grid interpolant and its gradient.
 *
 * Conventions:
 * - Points are world coordinates, three doubles per point. A point inside the closed bounds gets
 * the interpolant; a finite point outside gets 0 (and a zero gradient); a point with a NaN or
 * infinite coordinate gets NaN (NaN gradient).
 * - The interpolant is piecewise trilinear, so its gradient jumps across the planes x_k = m 2^-n.
 *   On such a plane the gradient is one-sided from above: each partial derivative is that of the
 *   piece on [x_k, x_k + h) for small h > 0, except on the upper bound, where it is the piece
 * below. Gradients are in world units (per unit of world coordinate).
 * - Truncation: an Evaluator built with eps > 0 drops the subspaces of smallest max |alpha| while
 *   their sum stays <= eps; since at most one hat per subspace (a pair summing to 1 on boundary
 *   levels) is non-zero at any point, |f - f_eps| <= GetDroppedBound() <= eps everywhere.
 * - Results do not depend on the thread count or batch size: each point sums the same terms in the
 *   same order.
 * An Evaluator of a regular grid shares the grid's coefficients (the grid may go away) and sees
 * later changes to them; one of a point set reads them into its hat tree's order when it is built
 * (sgHatTree.h), and sees changes only when built again. See docs/METHOD.md (Sparse grids:
 * evaluation, truncation).
 */
#ifndef sgEvaluator_h
#define sgEvaluator_h

#include "sgSparseGrid.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace sparsegrid
{

/// The truncation rule: drops the subspaces of smallest max |alpha| (stable order) while the sum of
/// the dropped maxima stays <= eps. Returns kept[s]; `dropped` receives that sum.
std::vector<bool> TruncateSubspaces(const std::vector<double>& maxAbs, double eps, double& dropped);

class Evaluator
{
public:
  /// @throws std::invalid_argument for a negative or NaN eps.
  explicit Evaluator(const SparseGrid& grid, double eps = 0.0, int threads = 0);

  /// Evaluates only the subspaces with kept[s] (Layout order), e.g. those a block of a level-of-
  /// detail table keeps; `droppedBound` is what GetDroppedBound reports.
  /// @throws std::invalid_argument when `kept` does not have one entry per subspace.
  Evaluator(
    const SparseGrid& grid, const std::vector<bool>& kept, double droppedBound, int threads = 0);

  /// The same grid as `other`, and the same coefficients (no second copy for a point set), with
  /// only the subspaces with kept[s].
  /// @throws std::invalid_argument when `kept` does not have one entry per subspace.
  Evaluator(const Evaluator& other, const std::vector<bool>& kept, double droppedBound);

  /// values[k] = f_eps(xyz[3k..3k+2]) for k < count.
  void Evaluate(const double* xyz, std::int64_t count, double* values) const;

  /// gradients[3k..3k+2] = grad f_eps(xyz[3k..3k+2]), one-sided as documented above.
  void Gradient(const double* xyz, std::int64_t count, double* gradients) const;

  double Evaluate(double x, double y, double z) const;

  void SetThreads(int threads) { this->Threads = threads; }
  int GetThreads() const { return this->Threads; }

  double GetEpsilon() const { return this->Epsilon; }
  /// Sum of max |alpha| over the dropped subspaces: the guaranteed bound on |f - f_eps|.
  double GetDroppedBound() const { return this->DroppedBound; }
  int GetNumberOfKeptSubspaces() const { return this->KeptSubspaces; }

  /// Number of points evaluated together (the vector width of the inner loop).
  static constexpr int Batch = 8;

private:
  void Keep(const Layout& layout, const std::vector<bool>& kept);
  /// Fills KeptSlots for a point set that drops some subspaces.
  void KeepSlots(const Layout& layout, const std::vector<bool>& kept);
  template <bool WithGradient>
  void EvaluateBatch(const double* xyz, int count, double* out) const;

  /// Sum over the hats of a point set that hold one point, by descending its hat tree: `j`, `p`,
  /// `dp` are the point's hat numbers, values and slopes per axis and slot (as in EvaluateBatch).
  template <bool WithGradient>
  void Descend(
    const std::int64_t* j[3], const double* p[3], const double* dp[3], double sum[4]) const;

  /// Kept subspaces of a regular grid, grouped by their (x, y) slots so the inner loop runs over
  /// z. A slot is a 1D level with each boundary hat split off: slot 0 and 1 are the level-0 hats
  /// 1-x and x, slot l + 1 is level l >= 1.
  struct Term
  {
    int SlotZ;
    std::int64_t Offset;
  };
  struct Group
  {
    int SlotX, SlotY;
    std::int64_t ExtentX, ExtentXY;
    int TermBegin, TermEnd;
  };

  std::shared_ptr<const double> Coefficients;
  std::shared_ptr<const Layout> GridLayout; ///< keeps the hat sets alive
  Bounds WorldBounds;
  std::array<int, 3> Levels; ///< largest level along each dimension
  int Threads;
  double Epsilon;
  double DroppedBound = 0.0;
  int KeptSubspaces = 0;
  std::vector<Group> Groups;
  std::vector<Term> Terms;
  /// A point set is evaluated by descending its hat tree (sgHatTree.h), regular grids by the
  /// groups and terms above.
  bool Descending = false;
  /// A point set's coefficients in the order of its tree's nodes (0 for a path node).
  std::shared_ptr<const std::vector<double>> TreeCoefficients;
  /// For the descent, per slot triple (x fastest, Levels[d] + 2 slots along d): bit 0 when its
  /// subspace is kept, bit 1 when it or a subspace a path may reach from it is; empty when every
  /// subspace is kept.
  std::vector<unsigned char> KeptSlots;
};

} // namespace sparsegrid

#endif
