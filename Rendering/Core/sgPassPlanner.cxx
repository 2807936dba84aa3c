#include "sgPassPlanner.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>

namespace sparsegrid
{

namespace
{
/// A long pass reports its progress in steps of about this fraction of the image (1 %).
constexpr std::int64_t ProgressSteps = 100;

double SteadySeconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

//------------------------------------------------------------------------------
PassPlanner::PassPlanner(Clock clock)
  : Now(clock ? std::move(clock) : Clock(SteadySeconds))
{
}

//------------------------------------------------------------------------------
void PassPlanner::Restart(std::int64_t slots, bool proxy)
{
  this->Slots = this->Wanted = slots;
  this->UsesProxy = proxy;
  this->Interrupted = false;
  this->Done = { 0, 0 };
  this->Seconds = { 0.0, 0.0 };
  this->Speed = { 0.0, 0.0 };
  this->Passes = 0;
}

//------------------------------------------------------------------------------
int PassPlanner::ChooseLayer(double budget) const
{
  // Agreed values only (no timing), so that the previews depend on the rays alone.
  if (this->UsesProxy && budget < InteractiveSeconds && this->Done[Proxy] < this->Slots &&
    this->Done[Exact] == 0)
    return Proxy;
  return Exact;
}

//------------------------------------------------------------------------------
std::int64_t PassPlanner::Remaining(int layer) const
{
  return layer == Exact ? this->Wanted - this->Done[Exact] : this->Slots - this->Done[Proxy];
}

//------------------------------------------------------------------------------
double PassPlanner::OwnSecondsPerSlot(int layer) const
{
  const auto index = static_cast<std::size_t>(layer);
  return this->Done[index] > 0 ? this->Seconds[index] / static_cast<double>(this->Done[index])
                               : 0.0;
}

//------------------------------------------------------------------------------
std::int64_t PassPlanner::SlotsThatFit(int layer, double left, std::int64_t castThisPass) const
{
  const std::int64_t remaining = this->Remaining(layer);
  const double speed = this->Speed[static_cast<std::size_t>(layer)];
  if (!(speed > 0.0) || left >= static_cast<double>(remaining) * speed)
    return remaining;
  // Every pass adds at least one slot; the rest of a probed pass may add none.
  const auto fit = static_cast<std::int64_t>(std::max(0.0, left / speed));
  return castThisPass == 0 ? std::max<std::int64_t>(1, fit) : fit;
}

//------------------------------------------------------------------------------
void PassPlanner::CastSteps(int layer, std::int64_t count, bool reports, const CastFunction& cast,
  const ProgressFunction& progress)
{
  // Which rays a pass casts, and so the image, does not depend on the steps.
  const std::int64_t step =
    std::max<std::int64_t>(1, reports ? this->Slots / ProgressSteps : count);
  const auto index = static_cast<std::size_t>(layer);
  for (std::int64_t done = 0; done < count;)
  {
    const std::int64_t chunk = std::min(step, count - done);
    const double start = this->Now();
    try
    {
      if (!this->Failed)
        cast(static_cast<RayLayer>(layer), this->Done[index], chunk);
    }
    catch (...)
    {
      // The counts go on as if cast: every rank must take the same decisions until the next
      // agreement stops them all.
      this->Failed = true;
      this->Error = std::current_exception();
    }
    this->Seconds[index] += this->Now() - start;
    this->Done[index] += chunk;
    this->LastSlots += chunk;
    done += chunk;
    if (done < count && progress && !this->Failed)
      progress();
  }
}

//------------------------------------------------------------------------------
void PassPlanner::Agree(RankAgreement& ranks, double* values, int count)
{
  values[count - 1] = this->Failed ? 1.0 : 0.0;
  ranks.Maximum(values, count);
  if (values[count - 1] > 0.0)
    this->Fail();
}

//------------------------------------------------------------------------------
void PassPlanner::Fail()
{
  const std::exception_ptr error = this->Error;
  this->Failed = false;
  this->Error = nullptr;
  if (error)
    std::rethrow_exception(error);
  throw std::runtime_error("another rank could not cast its rays");
}

//------------------------------------------------------------------------------
void PassPlanner::Pass(const PassRequest& request, RankAgreement& ranks, const CastFunction& cast,
  const ProgressFunction& progress)
{
  const double start = this->Now();
  this->LastSlots = 0;
  this->LastBudget = 0.0;
  this->LastLayer = RayLayer::Exact;
  ++this->Passes;
  const std::int64_t exactLeft =
    this->Interrupted ? 0 : std::max<std::int64_t>(0, this->Wanted - this->Done[Exact]);
  if (request.SlotsPerPass > 0 || request.Budget <= 0.0 || exactLeft == 0)
  {
    // No time limit: exact slots, a fixed number or all that are left.
    const std::int64_t count =
      request.SlotsPerPass > 0 ? std::min(request.SlotsPerPass, exactLeft) : exactLeft;
    this->CastSteps(Exact, count, true, cast, progress);
    if (this->Failed)
      this->Fail();
    return;
  }
  // The smallest budget, and the slowest rank's speeds and overhead.
  double agreed[5] = { -request.Budget, this->OwnSecondsPerSlot(Proxy),
    this->OwnSecondsPerSlot(Exact), request.Overhead, 0.0 };
  this->Agree(ranks, agreed, 5);
  const double budget = -agreed[0], overhead = agreed[3];
  this->Speed = { agreed[1], agreed[2] };
  const int layer = this->ChooseLayer(budget);
  const auto index = static_cast<std::size_t>(layer);
  this->LastBudget = budget;
  this->LastLayer = static_cast<RayLayer>(layer);
  const bool reports = budget > InteractiveSeconds;
  // A timed pass casts for at least half its budget: where drawing the frame takes longer than
  // the budget, passes would otherwise add one slot each and never finish.
  double left = std::max(budget - overhead, 0.5 * budget);
  std::int64_t slotsCast = 0;
  if (this->Done[index] == 0)
  {
    // Time a few rays first.
    slotsCast = std::min(this->Remaining(layer), ProbeSlots);
    this->CastSteps(layer, slotsCast, reports, cast, progress);
  }
  for (int round = 0; round < FillRounds; ++round)
  {
    if (this->Remaining(layer) == 0)
      break;
    if (slotsCast > 0)
    {
      // The ranks agree on the speed so far and the time spent: the fill follows the budget
      // left, and a fill timed on a few probe rays is topped up with the speed it measured.
      double timing[3] = { this->OwnSecondsPerSlot(layer), request.Spent + this->Now() - start,
        0.0 };
      this->Agree(ranks, timing, 3);
      this->Speed[index] = timing[0];
      left = budget - timing[1] - overhead;
    }
    const std::int64_t count = this->SlotsThatFit(layer, left, slotsCast);
    if (count == 0)
      break;
    this->CastSteps(layer, count, reports, cast, progress);
    slotsCast += count;
  }
  if (this->Failed)
    this->Fail();
}

} // namespace sparsegrid
