#include "sgRayCaster.h"

#include "sgParallel.h"
#include "sgRayDistribution.h"
#include "sgRayModes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace sparsegrid
{

namespace
{
constexpr int Chunk = 64; // samples evaluated together along a ray

/// A pixel's ray: near + t d for t in [0, End], from the near plane to the far plane or to the
/// opaque geometry at its depth limit.
struct PixelRay
{
  Vec3 Near, D;
  double Length, End;
};

/// False for a degenerate camera (no finite ray through the pixel centre).
bool MakePixelRay(const RayCamera& camera, const std::array<double, 16>& inverse,
  std::int64_t pixel, const float* depthLimit, PixelRay& r)
{
  const int px = static_cast<int>(pixel % camera.Width);
  const int py = static_cast<int>(pixel / camera.Width);
  const double nx = 2.0 * (px + 0.5) / camera.Width - 1.0;
  const double ny = 2.0 * (py + 0.5) / camera.Height - 1.0;
  r.Near = Transform(inverse, nx, ny, -1.0);
  const Vec3 farPoint = Transform(inverse, nx, ny, 1.0);
  r.D = { farPoint[0] - r.Near[0], farPoint[1] - r.Near[1], farPoint[2] - r.Near[2] };
  r.Length = std::sqrt(Dot(r.D, r.D));
  if (!(r.Length > 0.0) || !std::isfinite(r.Length))
    return false;
  r.End = 1.0;
  if (depthLimit && depthLimit[pixel] < 1.0)
  {
    const Vec3 p = Transform(inverse, nx, ny, 2.0 * depthLimit[pixel] - 1.0);
    const Vec3 q = { p[0] - r.Near[0], p[1] - r.Near[1], p[2] - r.Near[2] };
    r.End = std::min(1.0, Dot(q, r.D) / (r.Length * r.Length));
  }
  return true;
}

/// Clips [t0, t1] of the ray to the box (slabs); false when nothing is left.
bool ClipToBox(const Bounds& b, const PixelRay& r, double& t0, double& t1)
{
  for (int a = 0; a < 3; ++a)
  {
    if (r.D[a] == 0.0)
    {
      if (r.Near[a] < b[2 * a] || r.Near[a] > b[2 * a + 1])
        return false;
      continue;
    }
    double ta = (b[2 * a] - r.Near[a]) / r.D[a];
    double tb = (b[2 * a + 1] - r.Near[a]) / r.D[a];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

/// The ray parameter t in [t0, t1] where the ray meets the plane; false when it does not (a ray
/// in the plane's direction never does: the plane has no thickness).
bool MeetPlane(const Plane& plane, const PixelRay& r, double t0, double t1, double& t)
{
  const double along = Dot(plane.Normal, r.D);
  if (along == 0.0)
    return false;
  const Vec3 toOrigin = { plane.Origin[0] - r.Near[0], plane.Origin[1] - r.Near[1],
    plane.Origin[2] - r.Near[2] };
  t = Dot(plane.Normal, toOrigin) / along;
  return t >= t0 && t <= t1;
}

/// The ray parameter where the ray leaves the box (which holds the ray's point at some t).
double ExitOf(const Bounds& box, const RaySegment& ray)
{
  double exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (ray.D[a] != 0.0)
      exit =
        std::min(exit, ((ray.D[a] > 0.0 ? box[2 * a + 1] : box[2 * a]) - ray.Near[a]) / ray.D[a]);
  return exit;
}

/// Bits of x spread to the even positions (x < 2^32): half of a Morton code.
std::uint64_t SpreadBits(std::uint64_t x)
{
  x = (x | (x << 16)) & 0x0000ffff0000ffffull;
  x = (x | (x << 8)) & 0x00ff00ff00ff00ffull;
  x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  return (x | (x << 1)) & 0x5555555555555555ull;
}

/// Positions into `pixels` sorted by the Morton code of their pixel: consecutive rays are then
/// neighbours, which read the same coefficients while they are still in the cache. Each pixel is
/// computed on its own, so the order changes no value.
void InSpatialOrder(std::vector<std::int64_t>& positions, const std::int64_t* pixels, int width)
{
  std::vector<std::pair<std::uint64_t, std::int64_t>> keyed(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k)
  {
    const auto pixel = static_cast<std::uint64_t>(pixels[positions[k]]);
    const auto w = static_cast<std::uint64_t>(width);
    keyed[k] = { SpreadBits(pixel % w) | SpreadBits(pixel / w) << 1, positions[k] };
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t k = 0; k < positions.size(); ++k)
    positions[k] = keyed[k].second;
}

} // namespace

//------------------------------------------------------------------------------
EvaluationMethod EvaluationMethodFromName(const std::string& name)
{
  if (name == "auto")
    return EvaluationMethod::Automatic;
  if (name == "direct")
    return EvaluationMethod::Direct;
  if (name == "incremental")
    return EvaluationMethod::Incremental;
  if (name == "proxy")
    return EvaluationMethod::Proxy;
  throw std::invalid_argument(
    "unknown evaluation '" + name + "'; choose auto, direct, incremental or proxy");
}

//------------------------------------------------------------------------------
std::string RenderModeChoices()
{
  std::string names;
  for (std::size_t i = 0; i < RenderModeTable.size(); ++i)
  {
    names += i == 0 ? "" : i + 1 == RenderModeTable.size() ? " or " : ", ";
    names += RenderModeTable[i].Name;
  }
  return names;
}

//------------------------------------------------------------------------------
RenderMode RenderModeFromName(const std::string& name)
{
  for (const RenderModeEntry& entry : RenderModeTable)
    if (name == entry.Name)
      return entry.Mode;
  throw std::invalid_argument("unknown render mode '" + name + "'; choose " + RenderModeChoices());
}

//------------------------------------------------------------------------------
const char* RenderModeName(RenderMode mode)
{
  const auto index = static_cast<std::size_t>(mode);
  if (index >= RenderModeTable.size())
    throw std::invalid_argument("no render mode " + std::to_string(index));
  return RenderModeTable[index].Name;
}

//------------------------------------------------------------------------------
double RayCaster::StepFor(const SparseGrid& grid, const RenderSettings& settings)
{
  const Bounds& b = grid.GetBounds();
  const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  return settings.StepSize > 0.0 ? settings.StepSize : smallest / 256.0;
}

//------------------------------------------------------------------------------
void RayCaster::CheckSettings(const SparseGrid& grid, const RenderSettings& settings)
{
  const Bounds& b = grid.GetBounds();
  const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  if (!(settings.StepSize >= 0.0) || !std::isfinite(settings.StepSize))
    throw std::invalid_argument("the step size must be a finite value >= 0 (0: automatic)");
  if (StepFor(grid, settings) < smallest * 1e-6)
    throw std::invalid_argument(
      "the step size is below a millionth of the volume: too many samples");
  const TransferFunction& tf = settings.Transfer;
  if (tf.Table.size() < 2 || !(tf.Max > tf.Min) || !std::isfinite(tf.Min) ||
    !std::isfinite(tf.Max) || !(tf.UnitDistance > 0.0))
    throw std::invalid_argument(
      "the transfer function needs 2+ entries, a range with max > min and "
      "a positive unit distance");
  if (settings.Mode == RenderMode::IsoSurfaces && settings.Surfaces.empty())
    throw std::invalid_argument("iso-surface mode needs at least one iso value");
  for (const IsoSurface& s : settings.Surfaces)
    if (!std::isfinite(s.Value) || !(s.Opacity >= 0.0 && s.Opacity <= 1.0))
      throw std::invalid_argument("iso values must be finite with opacity in [0, 1]");
  if (!(settings.XRayScale > 0.0) || !std::isfinite(settings.XRayScale))
    throw std::invalid_argument("the X-ray scale must be positive");
  if (!(settings.Epsilon >= 0.0) || !std::isfinite(settings.Epsilon))
    throw std::invalid_argument("the level-of-detail tolerance must be finite and >= 0");
  const Plane& slice = settings.Slice;
  const double normal = Dot(slice.Normal, slice.Normal);
  if (settings.Mode == RenderMode::Slice &&
    (!(normal > 0.0) || !std::isfinite(normal) || !std::isfinite(Dot(slice.Origin, slice.Origin))))
    throw std::invalid_argument("the slice plane needs a finite origin and a non-zero normal");
}

//------------------------------------------------------------------------------
RayCaster::RayCaster(const SparseGrid& grid, const RenderSettings& settings, RayPreparation reuse)
  : Grid(grid)
  , Settings(settings)
  , Eval(grid, settings.Epsilon, 1)
{
  CheckSettings(grid, settings);
  const Bounds& b = grid.GetBounds();
  const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  this->Step = StepFor(grid, settings);
  const TransferFunction& tf = settings.Transfer;
  this->StepTransfer = StepCorrected(tf, this->Step / tf.UnitDistance);

  const double finestCell = std::ldexp(smallest, -grid.GetLayout().GetFinestLevel());
  // Emission-absorption samples at the step: beyond a few finest cells direct evaluation at the
  // samples costs less than walking every crossing (on point sets too: docs/METHOD.md).
  const bool incremental = settings.Mode != RenderMode::Slice &&
    settings.Evaluation != EvaluationMethod::Proxy &&
    (settings.Evaluation == EvaluationMethod::Incremental ||
      (settings.Evaluation == EvaluationMethod::Automatic &&
        (settings.Mode != RenderMode::EmissionAbsorption ||
          this->Step <= IncrementalStepLimit * finestCell)));
  this->Prepare(grid, incremental, reuse);
}

//------------------------------------------------------------------------------
void RayCaster::Prepare(const SparseGrid& grid, bool incremental, const RayPreparation& reuse)
{
  const RenderSettings& s = this->Settings;
  const int blockLevel = s.BlockLevel < 0
    ? BlockTable::DefaultBlockLevel(grid.GetLayout().GetFinestLevel())
    : s.BlockLevel;
  auto matches = [&](const BlockTable& table)
  {
    return table.GetEpsilon() == s.Epsilon && table.GetTruncation() == s.LevelOfDetail &&
      table.GetBlockLevel() == blockLevel;
  };
  // What the last caster prepared for these settings, sharing one table.
  RayPreparation& kept = this->Prepared;
  if (reuse.Walk && matches(reuse.Walk->GetTable()))
    kept.Walk = reuse.Walk;
  if (reuse.Blocks && matches(reuse.Blocks->GetTable()))
    kept.Blocks = reuse.Blocks;
  kept.Proxy = reuse.Proxy;
  if (s.Evaluation == EvaluationMethod::Proxy && s.Mode != RenderMode::Slice)
  {
    // Previews sample the proxy: no table; its bricks bound the values for skipping.
    if (!kept.Proxy)
    {
      const auto start = std::chrono::steady_clock::now();
      kept.Proxy = std::make_shared<const ProxyGrid>(grid);
      this->PreparationSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    this->Proxy = kept.Proxy;
    return;
  }
  std::shared_ptr<const BlockTable> table = kept.Walk ? kept.Walk->GetSharedTable()
    : kept.Blocks                                     ? kept.Blocks->GetSharedTable()
                                                      : nullptr;
  // The direct path needs blocks to skip (dvr, mip) or to truncate block by block.
  const bool skips = s.SkipEmptySpace &&
    (s.Mode == RenderMode::EmissionAbsorption || s.Mode == RenderMode::MaximumIntensity);
  const bool blocks = !incremental && s.Mode != RenderMode::Slice &&
    (skips || (s.Epsilon > 0.0 && s.LevelOfDetail == Truncation::Blockwise));
  if ((incremental && !kept.Walk) || (blocks && !kept.Blocks))
  {
    const auto start = std::chrono::steady_clock::now();
    if (!table)
      table = std::make_shared<const BlockTable>(grid, s.Epsilon, s.LevelOfDetail, blockLevel);
    if (incremental)
      kept.Walk = std::make_shared<const WalkTerms>(grid, table);
    else
      kept.Blocks = std::make_shared<const BlockEvaluator>(grid, table);
    this->PreparationSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (incremental)
    this->Walk = kept.Walk;
  else if (blocks)
    this->Blocks = kept.Blocks;
}

//------------------------------------------------------------------------------
void RayCaster::EvaluatePoints(const double* xyz, std::int64_t count, double* values) const
{
  if (this->Proxy)
    this->Proxy->Evaluate(xyz, count, values);
  else if (this->Blocks)
    this->Blocks->Evaluate(xyz, count, values);
  else
    this->Eval.Evaluate(xyz, count, values);
}

//------------------------------------------------------------------------------
void RayCaster::GradientPoints(const double* xyz, std::int64_t count, double* gradients) const
{
  if (this->Proxy)
    this->Proxy->Gradient(xyz, count, gradients);
  else if (this->Blocks)
    this->Blocks->Gradient(xyz, count, gradients);
  else
    this->Eval.Gradient(xyz, count, gradients);
}

//------------------------------------------------------------------------------
void RayCaster::Render(const RayCamera& camera, const std::int64_t* pixels, std::int64_t count,
  float* rgba, float* depth, const float* depthLimit, int threads, RayStatistics& statistics) const
{
  if (camera.Width < 1 || camera.Height < 1)
    throw std::invalid_argument("the image must be at least 1 x 1");
  const std::array<double, 16> inverse = InvertMatrix(camera.ViewProjection);
  const auto start = std::chrono::steady_clock::now();
  const int used = static_cast<int>(
    std::min<std::int64_t>(ResolveThreads(threads), std::max<std::int64_t>(count, 1)));
  std::vector<std::int64_t> samples(static_cast<std::size_t>(used), 0);
  if (count > 0)
  {
    // Threads share the list with the same implicit slot scheme as ranks.
    const RayDistribution split(
      count, [pixels](std::int64_t k) { return pixels[k]; }, camera.Width, camera.Height, used);
    std::vector<std::vector<std::int64_t>> shares(static_cast<std::size_t>(used));
    for (int t = 0; t < used; ++t)
    {
      shares[static_cast<std::size_t>(t)] = split.PositionsOf(t);
      InSpatialOrder(shares[static_cast<std::size_t>(t)], pixels, camera.Width);
    }
    ParallelFor(used, used, 1,
      [&](std::int64_t first, std::int64_t last)
      {
        for (std::int64_t t = first; t < last; ++t)
        {
          std::unique_ptr<RayWalker> walker;
          if (this->Walk)
            walker = std::make_unique<RayWalker>(this->Grid, *this->Walk);
          for (std::int64_t k : shares[static_cast<std::size_t>(t)])
          {
            this->CastRay(camera, inverse, pixels[k], depthLimit, walker.get(), rgba + 4 * k,
              depth + k, samples[static_cast<std::size_t>(t)]);
          }
        }
      });
  }
  statistics.Rays += count;
  for (std::int64_t s : samples)
    statistics.Samples += s;
  statistics.Seconds +=
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

//------------------------------------------------------------------------------
void RayCaster::CastRay(const RayCamera& camera, const std::array<double, 16>& inverse,
  std::int64_t pixel, const float* depthLimit, RayWalker* walker, float* rgba, float* depthOut,
  std::int64_t& samples) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
  *depthOut = 1.0f;
  PixelRay r;
  if (!MakePixelRay(camera, inverse, pixel, depthLimit, r))
    return;
  double t0 = 0.0, t1 = r.End;
  if (!ClipToBox(this->Grid.GetBounds(), r, t0, t1))
    return;
  const Vec3& nearPoint = r.Near;
  const Vec3& d = r.D;
  const double length = r.Length;
  const Vec3 view = { -d[0] / length, -d[1] / length, -d[2] / length };
  const RaySegment ray{ camera, nearPoint, d, length, t0, t1, view };
  if (this->Settings.Mode == RenderMode::Slice)
    this->SliceRay(ray, rgba, depthOut, samples);
  else if (walker)
    this->WalkRay(ray, *walker, rgba, depthOut, samples);
  else
    this->Sample(ray, rgba, depthOut, samples);
}

//------------------------------------------------------------------------------
void RayCaster::SliceRay(
  const RaySegment& ray, float* rgba, float* depthOut, std::int64_t& samples) const
{
  double t;
  if (!MeetPlane(
        this->Settings.Slice, PixelRay{ ray.Near, ray.D, ray.Length, ray.T1 }, ray.T0, ray.T1, t))
    return;
  const Bounds& b = this->Grid.GetBounds();
  Vec3 p = ray.At(t);
  for (int a = 0; a < 3; ++a)
    p[a] = std::min(b[2 * a + 1], std::max(b[2 * a], p[a])); // rounding must not leave the box
  const double value = this->Eval.Evaluate(p[0], p[1], p[2]);
  ++samples;
  const auto c = Lookup(this->Settings.Transfer, value);
  RayAccumulator result(ray, rgba, depthOut);
  result.Composite({ c[0], c[1], c[2] }, 1.0, t);
  result.Finish();
}

//------------------------------------------------------------------------------
/// The direct path's positions are ray parameters t; its samples are clamped to the box (on the
/// faces they must not round to outside, where the grid is 0).
class RayCaster::DirectProbe
{
public:
  DirectProbe(const RayCaster& caster, const RaySegment& ray, std::int64_t& samples)
    : Ray(ray)
    , Start(ray.T0)
    , Caster(caster)
    , Samples(samples)
  {
  }
  double RayParameter(double t) const { return t; }
  Vec3 At(double t) const
  {
    const Bounds& b = this->Caster.Grid.GetBounds();
    Vec3 p = this->Ray.At(t);
    for (int a = 0; a < 3; ++a)
      p[a] = std::min(b[2 * a + 1], std::max(b[2 * a], p[a]));
    return p;
  }
  Vec3 GradientAt(double t) const
  {
    const Vec3 p = this->At(t);
    Vec3 g;
    this->Caster.GradientPoints(p.data(), 1, g.data());
    ++this->Samples;
    return g;
  }
  double ValueAt(double t) const
  {
    const Vec3 p = this->At(t);
    double v;
    this->Caster.EvaluatePoints(p.data(), 1, &v);
    ++this->Samples;
    return v;
  }

  const RaySegment& Ray;
  const double Start;

private:
  const RayCaster& Caster;
  std::int64_t& Samples;
};

/// The walker's positions are world distances w along the unit direction (t = w / |D|).
class RayCaster::WalkProbe
{
public:
  WalkProbe(const RayCaster& caster, const RaySegment& ray)
    : Ray(ray)
    , Origin{ ray.Near[0], ray.Near[1], ray.Near[2] }
    , Direction{ ray.D[0] / ray.Length, ray.D[1] / ray.Length, ray.D[2] / ray.Length }
    , Start(ray.T0 * ray.Length)
    , End(ray.T1 * ray.Length)
    , Caster(caster)
  {
  }
  double RayParameter(double w) const { return w / this->Ray.Length; }
  Vec3 GradientAt(double w) const
  {
    const double p[3] = { this->Origin[0] + w * this->Direction[0],
      this->Origin[1] + w * this->Direction[1], this->Origin[2] + w * this->Direction[2] };
    Vec3 g;
    this->Caster.Eval.Gradient(p, 1, g.data());
    return g;
  }

  const RaySegment& Ray;
  const double Origin[3], Direction[3];
  const double Start, End;

private:
  const RayCaster& Caster;
};

//------------------------------------------------------------------------------
template <class Mode>
int RayCaster::EvaluateChunk(
  const double* xyz, int count, const Mode& mode, double* values, char* live) const
{
  std::fill_n(live, count, 1);
  if (!this->Blocks || !Mode::SkipsSamples)
  {
    this->EvaluatePoints(xyz, count, values);
    return count;
  }
  // Only the samples in blocks that can contribute.
  std::vector<int> kept;
  const BlockTable::Block* last = nullptr;
  bool skip = false;
  for (int k = 0; k < count; ++k)
  {
    const BlockTable::Block& block = this->Blocks->BlockAt(xyz + 3 * k);
    if (&block != last)
    {
      skip = mode.Skips(block);
      last = &block;
    }
    live[k] = !skip;
    if (!skip)
      kept.push_back(k);
  }
  if (static_cast<int>(kept.size()) == count)
  {
    this->EvaluatePoints(xyz, count, values);
    return count;
  }
  std::vector<double> points(3 * kept.size()), found(kept.size());
  for (std::size_t j = 0; j < kept.size(); ++j)
    std::copy_n(xyz + 3 * kept[j], 3, &points[3 * j]);
  this->EvaluatePoints(points.data(), static_cast<std::int64_t>(kept.size()), found.data());
  for (std::size_t j = 0; j < kept.size(); ++j)
    values[kept[j]] = found[j];
  return static_cast<int>(kept.size());
}

//------------------------------------------------------------------------------
template <class Mode>
void RayCaster::SampleSteps(
  const DirectProbe& probe, const Steps& steps, Mode& mode, std::int64_t& samples) const
{
  std::array<double, 3 * Chunk> xyz;
  std::array<double, Chunk> values, at;
  std::array<char, Chunk> live;
  // The proxy's rays jump over the bricks the mode skips. The exact path only leaves out the
  // evaluations there: rounding may put a sample on a block's face into the next block, whose
  // own choice of subspaces must then give its value.
  const bool jumps = this->Proxy && Mode::SkipsSamples;
  for (std::int64_t next = 0; next < steps.Count;)
  {
    int n = 0;
    for (; n < Chunk && next < steps.Count; ++next)
    {
      const double t = steps.At(next);
      const Vec3 p = probe.At(t);
      if (jumps && mode.Skips(this->Proxy->BrickAt(p.data())))
      {
        // On to the first step at or after the ray leaves the brick. Rounding can only misplace
        // a step on the brick's face, whose values the brick bounds too.
        const double exit = ExitOf(this->Proxy->BrickBox(p.data()), probe.Ray);
        const auto beyond =
          static_cast<std::int64_t>(std::ceil((exit - steps.Start) / steps.Step - 0.5));
        next = std::max(next, beyond - 1);
        continue;
      }
      std::copy(p.begin(), p.end(), &xyz[3 * n]);
      at[static_cast<std::size_t>(n++)] = t;
    }
    samples += this->EvaluateChunk(xyz.data(), n, mode, values.data(), live.data());
    for (int k = 0; k < n; ++k)
      if (live[k] && !mode.Sample(at[static_cast<std::size_t>(k)], values[k]))
        return;
  }
}

//------------------------------------------------------------------------------
void RayCaster::IntegrateCells(
  const DirectProbe& probe, XRayMode<DirectProbe>& mode, std::int64_t& samples) const
{
  // Exact for the piecewise cubic along the ray: 2-point Gauss-Legendre between the crossings of
  // the planes x_k = m 2^-L, L the finest level the step resolves (at most the grid's finest).
  const RaySegment& ray = probe.Ray;
  const Bounds& b = this->Grid.GetBounds();
  const double t0 = ray.T0, t1 = ray.T1;
  const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  const int level = std::min(this->Grid.GetLayout().GetFinestLevel(),
    std::max(1, static_cast<int>(std::ceil(std::log2(smallest / this->Step)))));
  const double cells = std::ldexp(1.0, level);
  std::vector<double> cuts = { t0, t1 };
  for (int a = 0; a < 3; ++a)
  {
    if (ray.D[a] == 0.0)
      continue;
    const double extent = b[2 * a + 1] - b[2 * a];
    const double u0 = (probe.At(t0)[a] - b[2 * a]) / extent * cells;
    const double u1 = (probe.At(t1)[a] - b[2 * a]) / extent * cells;
    for (double m = std::ceil(std::min(u0, u1)); m <= std::floor(std::max(u0, u1)); m += 1.0)
    {
      const double t = (b[2 * a] + m / cells * extent - ray.Near[a]) / ray.D[a];
      if (t > t0 && t < t1)
        cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  const double r = 0.5 / std::sqrt(3.0);
  std::vector<double> xyz, values;
  for (std::size_t k = 0; k + 1 < cuts.size(); k += Chunk / 2)
  {
    const std::size_t end = std::min(cuts.size() - 1, k + Chunk / 2);
    xyz.clear();
    for (std::size_t j = k; j < end; ++j)
    {
      const double mid = 0.5 * (cuts[j] + cuts[j + 1]), half = cuts[j + 1] - cuts[j];
      for (double t : { mid - r * half, mid + r * half })
      {
        const Vec3 p = probe.At(t);
        xyz.insert(xyz.end(), p.begin(), p.end());
      }
    }
    values.resize(xyz.size() / 3);
    this->EvaluatePoints(xyz.data(), static_cast<std::int64_t>(values.size()), values.data());
    samples += static_cast<std::int64_t>(values.size());
    for (std::size_t j = k; j < end; ++j)
    {
      const std::size_t i = 2 * (j - k);
      mode.Interval(cuts[j + 1] - cuts[j], values[i], values[i + 1]);
    }
  }
}

//------------------------------------------------------------------------------
void RayCaster::Sample(
  const RaySegment& ray, float* rgba, float* depthOut, std::int64_t& samples) const
{
  const RenderSettings& s = this->Settings;
  const DirectProbe probe(*this, ray, samples);
  RayAccumulator result(ray, rgba, depthOut);
  const Steps steps(ray.T0, ray.T1, this->Step / ray.Length);
  switch (s.Mode)
  {
    case RenderMode::EmissionAbsorption:
    {
      EmissionAbsorptionMode<DirectProbe> mode(s, this->StepTransfer, steps, probe, result);
      this->SampleSteps(probe, steps, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::MaximumIntensity:
    {
      MaximumIntensityMode<DirectProbe> mode(s, probe, result);
      this->SampleSteps(probe, steps, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::IsoSurfaces:
    {
      IsoSurfacesMode<DirectProbe> mode(s, probe, result);
      this->SampleSteps(probe, steps, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::XRay:
    {
      XRayMode<DirectProbe> mode(s, probe, result);
      this->IntegrateCells(probe, mode, samples);
      mode.Finish(ray.Length);
      break;
    }
    case RenderMode::Slice: // SliceRay
      break;
  }
}

//------------------------------------------------------------------------------
template <class Mode>
void RayCaster::WalkWith(
  const WalkProbe& probe, RayWalker& walker, Mode& mode, std::int64_t& samples) const
{
  samples += walker.Walk(
    probe.Origin, probe.Direction, probe.Start, probe.End,
    [&](const BlockTable::Block& block) { return mode.Skips(block); },
    [&](double w, double h, const Cubic& c) { return mode.Piece(w, h, c); });
}

//------------------------------------------------------------------------------
void RayCaster::WalkRay(const RaySegment& ray, RayWalker& walker, float* rgba, float* depthOut,
  std::int64_t& samples) const
{
  const RenderSettings& s = this->Settings;
  const WalkProbe probe(*this, ray);
  RayAccumulator result(ray, rgba, depthOut);
  switch (s.Mode)
  {
    case RenderMode::EmissionAbsorption:
    {
      // The same sample positions as the direct path, in world distances.
      const Steps steps(probe.Start, probe.End, this->Step);
      EmissionAbsorptionMode<WalkProbe> mode(s, this->StepTransfer, steps, probe, result);
      this->WalkWith(probe, walker, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::MaximumIntensity:
    {
      MaximumIntensityMode<WalkProbe> mode(s, probe, result);
      this->WalkWith(probe, walker, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::IsoSurfaces:
    {
      IsoSurfacesMode<WalkProbe> mode(s, probe, result);
      this->WalkWith(probe, walker, mode, samples);
      mode.Finish();
      break;
    }
    case RenderMode::XRay:
    {
      XRayMode<WalkProbe> mode(s, probe, result);
      this->WalkWith(probe, walker, mode, samples);
      mode.Finish(1.0);
      break;
    }
    case RenderMode::Slice: // never walks (SliceRay)
      break;
  }
}

//------------------------------------------------------------------------------
std::vector<unsigned char> RayEnds(const RayCamera& camera, const Bounds& box,
  const float* depthLimit, const Plane* slice, int threads)
{
  const std::int64_t pixels = static_cast<std::int64_t>(camera.Width) * camera.Height;
  std::vector<unsigned char> ends(static_cast<std::size_t>(pixels), RayMissesVolume);
  const std::array<double, 16> inverse = InvertMatrix(camera.ViewProjection);
  // Every restart of an interactive drag needs them: on all threads (each pixel on its own).
  ParallelFor(pixels, threads, 1024,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t p = first; p < last; ++p)
      {
        PixelRay r;
        double t0 = 0.0, t1 = 1.0;
        if (!MakePixelRay(camera, inverse, p, depthLimit, r) || !ClipToBox(box, r, t0, t1) ||
          !(r.End > t0))
          continue;
        double t;
        if (slice)
          ends[static_cast<std::size_t>(p)] =
            MeetPlane(*slice, r, t0, std::min(t1, r.End), t) ? RayCrossesVolume : RayMissesVolume;
        else
          ends[static_cast<std::size_t>(p)] = r.End < t1 ? RayStoppedInVolume : RayCrossesVolume;
      }
    });
  return ends;
}

} // namespace sparsegrid
