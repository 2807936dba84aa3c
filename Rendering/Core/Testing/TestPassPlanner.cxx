// The pass planner on a simulated clock: casts advance it by a known cost per slot, so budgets,
// layers, progress and the ranks' agreement are checked exactly, in milliseconds, without VTK,
// MPI or real time.
#include "sgPassPlanner.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace sparsegrid;

namespace
{
/// One rank's simulated machine: seconds per slot of each layer, the clock and what was cast.
struct Machine
{
  double Now = 0.0;
  double Cost[2] = { 1e-4, 1e-3 }; // proxy, exact
  std::vector<std::int64_t> Next = { 0, 0 };
  std::int64_t Cast[2] = { 0, 0 };
  int Progress = 0;
  std::int64_t FailAt = -1;   ///< the exact slot whose cast throws
  double FirstCastExtra = 0.; ///< seconds the first cast costs on top (start-up, cold caches)

  PassPlanner::Clock Clock()
  {
    return [this] { return this->Now; };
  }
  PassPlanner::CastFunction Caster()
  {
    return [this](RayLayer layer, std::int64_t first, std::int64_t count)
    {
      const int l = static_cast<int>(layer);
      // Slots come in order, each once.
      EXPECT_EQ(first, this->Next[static_cast<std::size_t>(l)]);
      if (layer == RayLayer::Exact && this->FailAt >= first && this->FailAt < first + count)
        throw std::runtime_error("cannot cast slot " + std::to_string(this->FailAt));
      this->Next[static_cast<std::size_t>(l)] += count;
      this->Now += static_cast<double>(count) * this->Cost[l] +
        (this->Cast[0] + this->Cast[1] == 0 ? this->FirstCastExtra : 0.0);
      this->Cast[l] += count;
    };
  }
  PassPlanner::ProgressFunction Reporter()
  {
    return [this] { ++this->Progress; };
  }
};

/// One pass on one rank; returns its simulated seconds.
double Pass(PassPlanner& planner, Machine& machine, const PassRequest& request)
{
  SingleRank one;
  const double start = machine.Now;
  planner.Pass(request, one, machine.Caster(), machine.Reporter());
  return machine.Now - start;
}

/// A pass of `budget` seconds.
double Pass(PassPlanner& planner, Machine& machine, double budget, double overhead = 0.0)
{
  PassRequest request;
  request.Budget = budget;
  request.Overhead = overhead;
  return Pass(planner, machine, request);
}

/// Ranks in threads: Maximum waits for all of them and gives each the element-wise maximum.
class ThreadRanks
{
public:
  explicit ThreadRanks(int ranks)
    : Ranks(ranks)
  {
  }
  class Rank : public RankAgreement
  {
  public:
    Rank(ThreadRanks& all)
      : All(all)
    {
    }
    void Maximum(double* values, int count) override { this->All.Maximum(values, count); }
    ThreadRanks& All;
  };
  void Maximum(double* values, int count)
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    const int round = this->Round;
    if (this->Arrived == 0)
      this->Values.assign(values, values + count);
    ASSERT_EQ(this->Values.size(), static_cast<std::size_t>(count)) << "agreements differ";
    for (int k = 0; k < count; ++k)
      this->Values[static_cast<std::size_t>(k)] =
        std::max(this->Values[static_cast<std::size_t>(k)], values[k]);
    if (++this->Arrived == this->Ranks)
    {
      this->Arrived = 0;
      this->Result = this->Values;
      ++this->Round;
      this->Changed.notify_all();
    }
    else
    {
      // A rank that never arrives fails the test by timing out rather than hanging it.
      ASSERT_TRUE(this->Changed.wait_for(
        lock, std::chrono::seconds(20), [&] { return this->Round != round; }))
        << "a rank skipped an agreement";
    }
    std::copy(this->Result.begin(), this->Result.end(), values);
    ++this->Calls;
  }
  int Calls = 0;

private:
  int Ranks, Arrived = 0, Round = 0;
  std::vector<double> Values, Result;
  std::mutex Mutex;
  std::condition_variable Changed;
};
} // namespace

TEST(PassPlanner, WithoutABudgetOnePassCastsEveryExactSlotReportingProgress)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(1000, true);
  Pass(planner, machine, 0.0);
  EXPECT_EQ(machine.Cast[1], 1000);
  EXPECT_EQ(machine.Cast[0], 0);   // no proxy without a budget
  EXPECT_EQ(machine.Progress, 99); // steps of 1 %, none after the last
  EXPECT_FALSE(planner.IsRefining());
  EXPECT_EQ(planner.GetLastBudget(), 0.0);
  EXPECT_EQ(planner.GetPreviewLayer(), RayLayer::Exact);
}

TEST(PassPlanner, AFixedSlotCountCastsExactlyThat)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(1000, true);
  PassRequest request;
  request.SlotsPerPass = 300;
  for (std::int64_t want : { 300, 600, 900, 1000, 1000 })
  {
    Pass(planner, machine, request);
    EXPECT_EQ(planner.GetSlotsDone(RayLayer::Exact), want);
  }
  EXPECT_FALSE(planner.IsRefining());
}

TEST(PassPlanner, InteractivePassesFollowTheBudgetProxyFirst)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(10000, true);
  const double budget = 0.1, overhead = 0.01;
  int passes = 0;
  while (planner.GetSlotsDone(RayLayer::Proxy) < 10000)
  {
    const double seconds = Pass(planner, machine, budget, overhead);
    ++passes;
    // Every pass casts what fits beside the overhead, and the proxy's layer before any exact ray.
    EXPECT_LE(seconds + overhead, budget * (1 + 1e-9));
    if (planner.GetSlotsDone(RayLayer::Proxy) < 10000) // the last one casts what is left
    {
      EXPECT_GE(seconds + overhead, budget - machine.Cost[0] * 2);
    }
    EXPECT_EQ(machine.Cast[1], 0);
    EXPECT_EQ(planner.GetLastPassLayer(), RayLayer::Proxy);
    EXPECT_EQ(planner.GetPreviewLayer(), RayLayer::Proxy);
    ASSERT_LT(passes, 20);
  }
  EXPECT_EQ(passes, 12);          // 10000 slots, 900 a pass (0.09 s at 1e-4 s a slot)
  EXPECT_EQ(machine.Progress, 0); // interactive passes report nothing
  while (planner.IsRefining())
  {
    const double seconds = Pass(planner, machine, budget, overhead);
    EXPECT_EQ(planner.GetLastPassLayer(), RayLayer::Exact);
    EXPECT_LE(seconds + overhead, budget * (1 + 1e-9));
    ASSERT_LT(++passes, 2000);
  }
  EXPECT_EQ(machine.Cast[0], 10000);
  EXPECT_EQ(machine.Cast[1], 10000);
  EXPECT_EQ(planner.GetPreviewLayer(), RayLayer::Proxy);
}

TEST(PassPlanner, LongBudgetsCastExactRaysOnly)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(1000, true);
  Pass(planner, machine, 10000.0); // a still render
  EXPECT_EQ(machine.Cast[0], 0);
  EXPECT_EQ(machine.Cast[1], 1000);
  EXPECT_GT(machine.Progress, 0);
  // Without a proxy, interactive passes cast exact rays, and as many as the budget allows.
  planner.Restart(1000, false);
  machine = Machine();
  const double seconds = Pass(planner, machine, 0.1);
  EXPECT_EQ(machine.Cast[0], 0);
  EXPECT_EQ(machine.Cast[1], 100);
  EXPECT_DOUBLE_EQ(seconds, 0.1);
}

TEST(PassPlanner, AFirstPassTimedOnSlowProbesIsToppedUp)
{
  // The first cast, the probe, costs extra (thread start-up, cold caches): its 32 slots take
  // 0.061 s instead of 0.032 s, so the first fill falls short and the next rounds, timed on what
  // was cast, fill the budget.
  Machine machine;
  machine.FirstCastExtra = 0.0288;
  PassPlanner planner(machine.Clock());
  planner.Restart(100000, false);
  Pass(planner, machine, 0.1);
  EXPECT_GT(machine.Now, 0.095);
  EXPECT_LE(machine.Now, 0.1 + 1e-9);
}

TEST(PassPlanner, ARaysLimitStopsTheExactLayer)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(5000, true);
  planner.SetSlotsWanted(700);
  while (planner.IsRefining())
    Pass(planner, machine, 0.05);
  EXPECT_EQ(machine.Cast[0], 5000); // the proxy's layer is whole
  EXPECT_EQ(machine.Cast[1], 700);
  const std::int64_t before = machine.Cast[1];
  Pass(planner, machine, 0.05); // at the limit: nothing
  EXPECT_EQ(machine.Cast[1], before);
  EXPECT_EQ(planner.GetLastPassSlots(), 0);
  planner.SetSlotsWanted(5000);
  EXPECT_TRUE(planner.IsRefining());
}

TEST(PassPlanner, InterruptStopsUntilTheNextRestart)
{
  Machine machine;
  PassPlanner planner(machine.Clock());
  planner.Restart(5000, false);
  Pass(planner, machine, 0.05);
  planner.Interrupt();
  const std::int64_t cast = machine.Cast[1];
  Pass(planner, machine, 0.05);
  EXPECT_EQ(machine.Cast[1], cast);
  EXPECT_FALSE(planner.IsRefining());
  planner.Restart(5000, false);
  EXPECT_TRUE(planner.IsRefining());
  EXPECT_EQ(planner.GetPasses(), 0);
}

TEST(PassPlanner, RanksCastTheSameSlotsAtTheSlowestRanksSpeed)
{
  // Two ranks, one twice as slow: both cast the same slots every pass, sized by the slower.
  ThreadRanks ranks(2);
  Machine machines[2];
  machines[1].Cost[0] *= 2;
  machines[1].Cost[1] *= 2;
  std::vector<std::int64_t> slots[2];
  auto run = [&](int r)
  {
    ThreadRanks::Rank agreement(ranks);
    PassPlanner planner(machines[r].Clock());
    planner.Restart(20000, true);
    PassRequest request;
    request.Budget = 0.1;
    while (planner.IsRefining())
    {
      planner.Pass(request, agreement, machines[r].Caster(), nullptr);
      slots[r].push_back(planner.GetLastPassSlots());
    }
  };
  std::thread other(run, 1);
  run(0);
  other.join();
  EXPECT_EQ(slots[0], slots[1]);
  EXPECT_EQ(machines[0].Cast[1], 20000);
  EXPECT_EQ(slots[0][1], 500); // proxy: 0.1 s at the slower 2e-4 s per slot
}

TEST(PassPlanner, AFailedCastStopsEveryRank)
{
  for (bool probe : { true, false })
  {
    ThreadRanks ranks(2);
    Machine machines[2];
    machines[1].FailAt = probe ? 3 : 50; // in the probe, or in a fill
    std::string errors[2];
    auto run = [&](int r)
    {
      ThreadRanks::Rank agreement(ranks);
      PassPlanner planner(machines[r].Clock());
      planner.Restart(1000, false);
      PassRequest request;
      request.Budget = 0.01;
      // As the mapper does: each pass in a try, then an agreement on whether every rank succeeded.
      for (bool more = true; more;)
      {
        double failed = 0.0;
        try
        {
          planner.Pass(request, agreement, machines[r].Caster(), nullptr);
        }
        catch (const std::exception& e)
        {
          errors[r] = e.what();
          failed = 1.0;
        }
        agreement.Maximum(&failed, 1);
        more = failed == 0.0 && planner.IsRefining();
      }
    };
    std::thread other(run, 1);
    run(0);
    other.join();
    EXPECT_EQ(errors[1], probe ? "cannot cast slot 3" : "cannot cast slot 50");
    // Rank 0 learns it at the planner's next agreement; where the failed fill ended the pass,
    // the caller's agreement stops it instead.
    if (probe)
    {
      EXPECT_EQ(errors[0], "another rank could not cast its rays");
    }
  }
}
