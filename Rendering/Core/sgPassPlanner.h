/**
 * @file sgPassPlanner.h
 * @brief What each progressive pass casts, within its time budget, on every rank alike (VTK-free).
 *
 * A progressive sequence (from one restart to the next) casts the slots of the pixel order
 * (sgRayDistribution.h) in two layers:
 * - the proxy's rays (sgProxyGrid.h), cheap and approximate: interactive passes (a budget under
 *   InteractiveSeconds) cast its whole layer before any exact ray, so that a moving camera
 *   shows a picture close to the exact one rather than a few exact rays interpolated;
 * - the exact rays of the user's settings, after the proxy's layer or without it. The final image
 *   consists of exact rays only: the image of one pass with the user's settings.
 * Previews show the proxy's layer, interpolated, with the exact rays cast so far in place; without
 * a proxy layer, the exact rays interpolated. So a preview depends on the rays cast (and whether
 * interactive passes began the sequence), never on the number of ranks or threads.
 * A pass casts one layer. Its slots follow from the budget and the slowest rank's seconds per slot
 * of that layer (timed on a few probe slots when the sequence has none yet). Every decision uses
 * values the ranks agreed on (RankAgreement), so all ranks cast the same slots and call the
 * agreement equally often; a failed cast on one rank stops every rank at the next agreement.
 * See docs/METHOD.md (Interactive passes).
 */
#ifndef sgPassPlanner_h
#define sgPassPlanner_h

#include <array>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>

namespace sparsegrid
{

enum class RayLayer
{
  Proxy = 0, ///< previews only
  Exact = 1
};

/// The element-wise maximum of a few numbers over all ranks: every rank calls it at the same
/// point with the same count.
class RankAgreement
{
public:
  virtual ~RankAgreement() = default;
  virtual void Maximum(double* values, int count) = 0;
};

/// One process: the values are already everyone's.
class SingleRank : public RankAgreement
{
public:
  void Maximum(double*, int) override {}
};

/// What the caller asks of one pass (the same on every rank but the budget and seconds).
struct PassRequest
{
  double Budget = 0.0;           ///< seconds this render may take on this rank (0: no limit)
  std::int64_t SlotsPerPass = 0; ///< an exact number of slots per pass (0: by the budget)
  double Spent = 0.0;            ///< seconds this render spent before the planner's pass
  double Overhead = 0.0;         ///< this rank's seconds after its last pass (gather, display)
};

class PassPlanner
{
public:
  /// Casts this rank's rays of `layer` in slots [first, first + count).
  using CastFunction = std::function<void(RayLayer layer, std::int64_t first, std::int64_t count)>;
  /// Called between the steps of a long pass, from the calling thread.
  using ProgressFunction = std::function<void()>;
  /// Seconds from any fixed origin.
  using Clock = std::function<double()>;

  /// Passes with a budget under this many seconds are interactive: they cast the proxy's layer
  /// before the exact one. Passes up to it report no progress; longer ones, and passes without a
  /// limit, report it in steps of 1 % of the image (the ParaView client's still passes of exactly
  /// this long are neither: exact rays, no progress, which the client shows between passes).
  static constexpr double InteractiveSeconds = 1.0;
  /// Slots the first pass of a layer casts to time its rays before it fills its budget: the
  /// first slots of the order spread over the whole image, so their cost is representative.
  static constexpr std::int64_t ProbeSlots = 32;

  explicit PassPlanner(Clock clock = nullptr);

  /// A new sequence of `slots` slots per layer; `proxy`: whether interactive passes cast the
  /// proxy's layer before the exact one.
  void Restart(std::int64_t slots, bool proxy);
  /// The exact slots wanted in all (a rays limit), without restarting.
  void SetSlotsWanted(std::int64_t slots) { this->Wanted = slots; }
  /// Stops the sequence: later passes cast nothing until the next Restart.
  void Interrupt() { this->Interrupted = true; } // from any thread

  /// Plans and casts one pass; collective (RankAgreement) when it has a budget and work left.
  /// Rethrows what `cast` threw on this rank; throws std::runtime_error on the others.
  void Pass(const PassRequest& request, RankAgreement& ranks, const CastFunction& cast,
    const ProgressFunction& progress);

  std::int64_t GetSlots() const { return this->Slots; }
  std::int64_t GetSlotsDone(RayLayer layer) const { return this->Done[Index(layer)]; }
  /// The exact layer is neither complete (SetSlotsWanted) nor interrupted.
  bool IsRefining() const { return !this->Interrupted && this->Done[Exact] < this->Wanted; }
  /// The layer previews show between the exact rays: the proxy's once it has any.
  RayLayer GetPreviewLayer() const
  {
    return this->Done[Proxy] > 0 ? RayLayer::Proxy : RayLayer::Exact;
  }
  int GetPasses() const { return this->Passes; }
  double GetLastBudget() const { return this->LastBudget; }
  std::int64_t GetLastPassSlots() const { return this->LastSlots; }
  RayLayer GetLastPassLayer() const { return this->LastLayer; }

private:
  static constexpr int Proxy = 0, Exact = 1;
  /// Fills of one pass at most, each timed on what the last cast: the first one's speed may come
  /// from a few probe rays only.
  static constexpr int FillRounds = 3;
  static int Index(RayLayer layer) { return static_cast<int>(layer); }
  /// The layer a budgeted pass casts.
  int ChooseLayer(double budget) const;
  /// Slots of `layer` not cast yet (exact: up to the slots wanted).
  std::int64_t Remaining(int layer) const;
  /// This rank's mean seconds per slot of `layer` since the restart (0 before its first).
  double OwnSecondsPerSlot(int layer) const;
  /// Slots of `layer` that the time left allows (at least one in a pass that cast none).
  std::int64_t SlotsThatFit(int layer, double left, std::int64_t castThisPass) const;
  /// Casts slots in steps, reporting progress after each but the last when `reports`; times them.
  void CastSteps(int layer, std::int64_t count, bool reports, const CastFunction& cast,
    const ProgressFunction& progress);
  /// The ranks' maximum of values[0 .. count - 1); the last value carries whether a rank failed,
  /// and then every rank throws (Fail).
  void Agree(RankAgreement& ranks, double* values, int count);
  /// Rethrows this rank's error of the pass, or reports another rank's.
  [[noreturn]] void Fail();

  Clock Now;
  std::int64_t Slots = 0, Wanted = 0;
  bool UsesProxy = false;
  std::atomic<bool> Interrupted{ false };
  std::array<std::int64_t, 2> Done = { 0, 0 };
  std::array<double, 2> Seconds = { 0.0, 0.0 }; ///< this rank's, per layer since the restart
  std::array<double, 2> Speed = { 0.0, 0.0 };   ///< the slowest rank's seconds per slot, agreed
  bool Failed = false;                          ///< a cast threw on this rank in this pass
  std::exception_ptr Error;                     ///< what it threw
  int Passes = 0;
  double LastBudget = 0.0;
  std::int64_t LastSlots = 0;
  RayLayer LastLayer = RayLayer::Exact;
};

} // namespace sparsegrid

#endif
