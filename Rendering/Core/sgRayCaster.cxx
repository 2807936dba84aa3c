#include "sgRayCaster.h"

#include "sgParallel.h"
#include "sgRayDistribution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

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

/// Ambient + diffuse colour plus specular highlight with a headlight (light along the view).
std::array<double, 3> Shade(const RenderSettings& s, const std::array<double, 3>& color,
  const Vec3& gradient, const Vec3& view)
{
  const double g = std::sqrt(Dot(gradient, gradient));
  if (!(g > 0.0))
  {
    return { color[0] * (s.Ambient + s.Diffuse), color[1] * (s.Ambient + s.Diffuse),
      color[2] * (s.Ambient + s.Diffuse) };
  }
  // Two-sided: the normal faces the viewer.
  const double cosine = std::abs(Dot(gradient, view)) / g;
  const double diffuse = s.Ambient + s.Diffuse * cosine;
  const double specular = s.Specular * std::pow(cosine, s.SpecularPower);
  return { color[0] * diffuse + specular, color[1] * diffuse + specular,
    color[2] * diffuse + specular };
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
  throw std::invalid_argument(
    "unknown evaluation '" + name + "'; choose auto, direct or incremental");
}

//------------------------------------------------------------------------------
RenderMode RenderModeFromName(const std::string& name)
{
  if (name == "dvr")
    return RenderMode::EmissionAbsorption;
  if (name == "xray")
    return RenderMode::XRay;
  if (name == "mip")
    return RenderMode::MaximumIntensity;
  if (name == "iso")
    return RenderMode::IsoSurfaces;
  if (name == "slice")
    return RenderMode::Slice;
  throw std::invalid_argument(
    "unknown render mode '" + name + "'; choose dvr, xray, mip, iso or slice");
}

//------------------------------------------------------------------------------
RayCaster::RayCaster(const SparseGrid& grid, const RenderSettings& settings, RayPreparation reuse)
  : Grid(grid)
  , Settings(settings)
  , Eval(grid, settings.Epsilon, 1)
{
  const Bounds& b = grid.GetBounds();
  const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  this->Step = settings.StepSize > 0.0 ? settings.StepSize : smallest / 256.0;
  if (!(settings.StepSize >= 0.0) || !std::isfinite(settings.StepSize))
    throw std::invalid_argument("the step size must be a finite value >= 0 (0: automatic)");
  if (this->Step < smallest * 1e-6)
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

  this->StepTransfer = StepCorrected(tf, this->Step / tf.UnitDistance);

  const double finestCell = std::ldexp(smallest, -grid.GetLayout().GetFinestLevel());
  // On a point set the walker crosses only the kinks of its hats, far fewer than its finest
  // cells, while each direct sample walks the hats at its point: the walker wins at any step.
  const bool incremental = settings.Mode != RenderMode::Slice &&
    (settings.Evaluation == EvaluationMethod::Incremental ||
      (settings.Evaluation == EvaluationMethod::Automatic &&
        (settings.Mode != RenderMode::EmissionAbsorption || !grid.IsRegular() ||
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
  if (this->Blocks)
    this->Blocks->Evaluate(xyz, count, values);
  else
    this->Eval.Evaluate(xyz, count, values);
}

//------------------------------------------------------------------------------
int RayCaster::EvaluateChunk(
  const double* xyz, int count, double maxValue, double* values, char* live) const
{
  std::fill_n(live, count, 1);
  const RenderSettings& s = this->Settings;
  const bool dvr = s.Mode == RenderMode::EmissionAbsorption;
  if (!this->Blocks || !s.SkipEmptySpace || !(dvr || s.Mode == RenderMode::MaximumIntensity))
  {
    this->EvaluatePoints(xyz, count, values);
    return count;
  }
  // Samples in blocks that cannot contribute: transparent ones; for mip those below the maximum.
  std::vector<int> kept;
  const BlockTable::Block* last = nullptr;
  bool skip = false;
  for (int k = 0; k < count; ++k)
  {
    const BlockTable::Block& block = this->Blocks->BlockAt(xyz + 3 * k);
    if (&block != last)
    {
      skip = dvr ? ZeroOpacity(s.Transfer, block.Min, block.Max) : block.Max <= maxValue;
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
void RayCaster::GradientPoints(const double* xyz, std::int64_t count, double* gradients) const
{
  if (this->Blocks)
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
      shares[static_cast<std::size_t>(t)] = split.PositionsOf(t);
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
struct RayCaster::Ray
{
  const RayCamera& Camera;
  Vec3 Near, D;  ///< p(t) = Near + t D, t in [0, 1] from the near to the far plane
  double Length; ///< |D|
  double T0, T1; ///< the part inside the box and before opaque geometry
  Vec3 View;     ///< unit vector towards the viewer

  Vec3 At(double t) const { return { Near[0] + t * D[0], Near[1] + t * D[1], Near[2] + t * D[2] }; }
  float WindowDepth(double t) const
  {
    const Vec3 p = this->At(t);
    const Vec3 clip = Transform(this->Camera.ViewProjection, p[0], p[1], p[2]);
    return static_cast<float>(std::min(1.0, std::max(0.0, 0.5 * (clip[2] + 1.0))));
  }
};

/// What a ray accumulates front to back (premultiplied colour, opacity, the window depth of the
/// first contribution), and the finishes of the modes that do not composite: one for the direct
/// and the incremental path. Positions are ray parameters t.
class RayCaster::Accumulator
{
public:
  Accumulator(const Ray& ray, float* rgba, float* depth)
    : R(ray)
    , Rgba(rgba)
    , Depth(depth)
  {
  }

  /// Adds colour `c` with opacity `a` at `t`, behind what is there.
  void Composite(const std::array<double, 3>& c, double a, double t)
  {
    const double weight = (1.0 - this->Alpha) * a;
    for (int k = 0; k < 3; ++k)
      this->Color[k] += weight * c[k];
    this->Alpha += weight;
    if (!this->DepthSet && a > 0.0)
    {
      *this->Depth = this->R.WindowDepth(t);
      this->DepthSet = true;
    }
  }
  double GetAlpha() const { return this->Alpha; }
  /// Stores the composited colour.
  void Finish() const { StoreColor(this->Color, this->Alpha, this->Rgba); }
  /// Maximum intensity: the transfer function's colour of the maximum `value`, found at `t`.
  void FinishMaximum(const TransferFunction& tf, double value, double t) const
  {
    const auto c = Lookup(tf, value);
    const double a = std::min(1.0, c[3]);
    const double premultiplied[3] = { a * c[0], a * c[1], a * c[2] };
    *this->Depth = this->R.WindowDepth(t);
    StoreColor(premultiplied, a, this->Rgba);
  }
  /// X-ray: grey 1 - exp(-scale * integral), at the depth where the ray enters the volume (`t`).
  void FinishXRay(double scale, double integral, double t) const
  {
    const float intensity = static_cast<float>(1.0 - std::exp(-scale * std::max(0.0, integral)));
    std::fill_n(this->Rgba, 4, intensity);
    *this->Depth = this->R.WindowDepth(t);
  }

private:
  /// Clamped float RGBA of a premultiplied colour.
  static void StoreColor(const double color[3], double alpha, float* rgba)
  {
    for (int k = 0; k < 3; ++k)
      rgba[k] = static_cast<float>(std::min(1.0, std::max(0.0, color[k])));
    rgba[3] = static_cast<float>(std::min(1.0, std::max(0.0, alpha)));
  }

  const Ray& R;
  float* Rgba;
  float* Depth;
  double Color[3] = { 0, 0, 0 };
  double Alpha = 0.0;
  bool DepthSet = false;
};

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
  const Ray ray{ camera, nearPoint, d, length, t0, t1, view };
  if (this->Settings.Mode == RenderMode::Slice)
    this->SliceRay(ray, rgba, depthOut, samples);
  else if (walker)
    this->WalkRay(ray, *walker, rgba, depthOut, samples);
  else
    this->Sample(ray, rgba, depthOut, samples);
}

//------------------------------------------------------------------------------
void RayCaster::SliceRay(const Ray& ray, float* rgba, float* depthOut, std::int64_t& samples) const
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
  Accumulator result(ray, rgba, depthOut);
  result.Composite({ c[0], c[1], c[2] }, 1.0, t);
  result.Finish();
}

//------------------------------------------------------------------------------
void RayCaster::Sample(const Ray& ray, float* rgba, float* depthOut, std::int64_t& samples) const
{
  const Vec3& nearPoint = ray.Near;
  const Vec3& d = ray.D;
  const Vec3& view = ray.View;
  const double length = ray.Length, t0 = ray.T0, t1 = ray.T1;
  const Bounds& b = this->Grid.GetBounds();
  const RenderSettings& s = this->Settings;
  const TransferFunction& tf = s.Transfer;
  // Samples on the box faces must not round to outside (where the grid is 0).
  auto at = [&](double t)
  {
    Vec3 p = ray.At(t);
    for (int a = 0; a < 3; ++a)
      p[a] = std::min(b[2 * a + 1], std::max(b[2 * a], p[a]));
    return p;
  };
  Accumulator result(ray, rgba, depthOut);
  if (s.Mode == RenderMode::XRay)
  {
    // Exact for the piecewise cubic along the ray: 2-point Gauss-Legendre between the crossings of
    // the planes x_k = m 2^-L, L the finest level the step resolves (the grid's level by default).
    const double smallest = std::min({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
    const int level = std::min(this->Grid.GetLayout().GetFinestLevel(),
      std::max(1, static_cast<int>(std::ceil(std::log2(smallest / this->Step)))));
    const double cells = std::ldexp(1.0, level);
    std::vector<double> cuts = { t0, t1 };
    for (int a = 0; a < 3; ++a)
    {
      if (d[a] == 0.0)
        continue;
      const double extent = b[2 * a + 1] - b[2 * a];
      const double u0 = (at(t0)[a] - b[2 * a]) / extent * cells;
      const double u1 = (at(t1)[a] - b[2 * a]) / extent * cells;
      for (double m = std::ceil(std::min(u0, u1)); m <= std::floor(std::max(u0, u1)); m += 1.0)
      {
        const double t = (b[2 * a] + m / cells * extent - nearPoint[a]) / d[a];
        if (t > t0 && t < t1)
          cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    const double r = 0.5 / std::sqrt(3.0);
    double integral = 0.0;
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
          const Vec3 p = at(t);
          xyz.insert(xyz.end(), p.begin(), p.end());
        }
      }
      values.resize(xyz.size() / 3);
      this->EvaluatePoints(xyz.data(), static_cast<std::int64_t>(values.size()), values.data());
      samples += static_cast<std::int64_t>(values.size());
      for (std::size_t j = k; j < end; ++j)
      {
        const std::size_t i = 2 * (j - k);
        integral += 0.5 * (cuts[j + 1] - cuts[j]) * (values[i] + values[i + 1]);
      }
    }
    result.FinishXRay(s.XRayScale, integral * length, t0);
    return;
  }

  const double dt = this->Step / length;
  const std::int64_t count = static_cast<std::int64_t>(std::ceil((t1 - t0) / dt));
  const TransferFunction& stepTransfer = this->StepTransfer;
  double maxValue = -INFINITY, maxT = t0;
  double previousValue = 0.0, previousT = t0;
  bool havePrevious = false;
  std::vector<double> xyz(3 * Chunk), values(Chunk), gradient(3);
  std::vector<char> live(Chunk);
  auto gradientAt = [&](double t)
  {
    const Vec3 p = at(t);
    this->GradientPoints(p.data(), 1, gradient.data());
    ++samples;
    return Vec3{ gradient[0], gradient[1], gradient[2] };
  };
  auto valueAt = [&](double t)
  {
    const Vec3 p = at(t);
    double v;
    this->EvaluatePoints(p.data(), 1, &v);
    ++samples;
    return v;
  };

  for (std::int64_t first = 0; first < count && result.GetAlpha() < s.TerminationOpacity;
       first += Chunk)
  {
    const int n = static_cast<int>(std::min<std::int64_t>(Chunk, count - first));
    for (int k = 0; k < n; ++k)
    {
      const Vec3 p = at(std::min(t1, t0 + (static_cast<double>(first + k) + 0.5) * dt));
      std::copy(p.begin(), p.end(), &xyz[3 * k]);
    }
    samples += this->EvaluateChunk(xyz.data(), n, maxValue, values.data(), live.data());
    for (int k = 0; k < n && result.GetAlpha() < s.TerminationOpacity; ++k)
    {
      const double t = std::min(t1, t0 + (static_cast<double>(first + k) + 0.5) * dt);
      if (!live[k])
        continue; // in a block that cannot contribute
      const double v = values[k];
      switch (s.Mode)
      {
        case RenderMode::EmissionAbsorption:
        {
          const auto c = Lookup(stepTransfer, v);
          if (c[3] <= 0.0)
            break;
          const double a = c[3];
          std::array<double, 3> rgb = { c[0], c[1], c[2] };
          if (s.Shade)
            rgb = Shade(s, rgb, gradientAt(t), view);
          result.Composite(rgb, a, t);
          break;
        }
        case RenderMode::MaximumIntensity:
          if (v > maxValue)
          {
            maxValue = v;
            maxT = t;
          }
          break;
        case RenderMode::IsoSurfaces:
        {
          if (havePrevious)
          {
            // Every crossing in (previousT, t], nearest first, refined by bisection.
            std::vector<std::pair<double, const IsoSurface*>> hits;
            for (const IsoSurface& iso : s.Surfaces)
            {
              const double a0 = previousValue - iso.Value, a1 = v - iso.Value;
              if ((a0 < 0.0) == (a1 < 0.0))
                continue;
              double lo = previousT, hi = t, flo = a0;
              for (int iteration = 0; iteration < 24; ++iteration)
              {
                const double mid = 0.5 * (lo + hi);
                const double fm = valueAt(mid) - iso.Value;
                if ((fm < 0.0) == (flo < 0.0))
                {
                  lo = mid;
                  flo = fm;
                }
                else
                  hi = mid;
              }
              hits.emplace_back(0.5 * (lo + hi), &iso);
            }
            std::sort(hits.begin(), hits.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
            for (const auto& hit : hits)
            {
              if (result.GetAlpha() >= s.TerminationOpacity)
                break;
              const auto rgb = Shade(s, hit.second->Color, gradientAt(hit.first), view);
              result.Composite(rgb, hit.second->Opacity, hit.first);
            }
          }
          previousValue = v;
          previousT = t;
          havePrevious = true;
          break;
        }
        case RenderMode::XRay:
        case RenderMode::Slice: // neither samples here
          break;
      }
    }
  }
  if (s.Mode != RenderMode::MaximumIntensity)
    result.Finish();
  else if (maxValue != -INFINITY)
    result.FinishMaximum(tf, maxValue, maxT);
}

//------------------------------------------------------------------------------
void RayCaster::WalkRay(
  const Ray& ray, RayWalker& walker, float* rgba, float* depthOut, std::int64_t& samples) const
{
  const RenderSettings& s = this->Settings;
  const TransferFunction& tf = s.Transfer;
  // World distance w along the unit direction; ray parameter t = w / Length.
  const double origin[3] = { ray.Near[0], ray.Near[1], ray.Near[2] };
  const double direction[3] = { ray.D[0] / ray.Length, ray.D[1] / ray.Length,
    ray.D[2] / ray.Length };
  const double w0 = ray.T0 * ray.Length, w1 = ray.T1 * ray.Length;
  auto gradientAt = [&](double w)
  {
    const double p[3] = { origin[0] + w * direction[0], origin[1] + w * direction[1],
      origin[2] + w * direction[2] };
    Vec3 g;
    this->Eval.Gradient(p, 1, g.data());
    return g;
  };
  const bool skipping = s.SkipEmptySpace;
  auto never = [](const BlockTable::Block&) { return false; };
  Accumulator result(ray, rgba, depthOut);

  switch (s.Mode)
  {
    case RenderMode::XRay:
    {
      double integral = 0.0;
      samples += walker.Walk(origin, direction, w0, w1, never,
        [&](double, double h, const Cubic& c)
        {
          integral += IntegrateCubic(c, h);
          return true;
        });
      result.FinishXRay(s.XRayScale, integral, w0 / ray.Length);
      return;
    }
    case RenderMode::MaximumIntensity:
    {
      double best = -INFINITY, bestW = w0;
      auto below = [&](const BlockTable::Block& block) { return skipping && block.Max <= best; };
      samples += walker.Walk(origin, direction, w0, w1, below,
        [&](double w, double h, const Cubic& c)
        {
          double where;
          const double m = CubicMaximum(c, h, where);
          if (m > best)
          {
            best = m;
            bestW = w + where;
          }
          return true;
        });
      if (best != -INFINITY)
        result.FinishMaximum(tf, best, bestW / ray.Length);
      return;
    }
    case RenderMode::IsoSurfaces:
    {
      auto missed = [&](const BlockTable::Block& block)
      {
        if (!skipping)
          return false;
        for (const IsoSurface& iso : s.Surfaces)
          if (!(iso.Value < block.Min || iso.Value > block.Max))
            return false;
        return true;
      };
      double end = -INFINITY, endValue = 0.0;
      std::vector<std::pair<double, const IsoSurface*>> hits;
      samples += walker.Walk(origin, direction, w0, w1, missed,
        [&](double w, double h, const Cubic& c)
        {
          // A piece after a gap (or the first) starts on the side it is on.
          const double before = w == end ? endValue : c[0];
          hits.clear();
          for (const IsoSurface& iso : s.Surfaces)
          {
            double roots[4];
            const int n = CubicRoots(c, iso.Value, h, before - iso.Value, roots);
            for (int k = 0; k < n; ++k)
              hits.emplace_back(w + roots[k], &iso);
          }
          std::sort(hits.begin(), hits.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
          for (const auto& hit : hits)
          {
            result.Composite(Shade(s, hit.second->Color, gradientAt(hit.first), ray.View),
              hit.second->Opacity, hit.first / ray.Length);
            if (result.GetAlpha() >= s.TerminationOpacity)
              return false;
          }
          end = w + h;
          endValue = EvaluateCubic(c, h);
          return true;
        });
      break;
    }
    case RenderMode::EmissionAbsorption:
    {
      // The same sample positions as the direct path: w0 + (k + 1/2) step, the last clamped to w1.
      const double step = this->Step;
      const std::int64_t count = static_cast<std::int64_t>(std::ceil((w1 - w0) / step));
      const TransferFunction& stepTransfer = this->StepTransfer;
      auto position = [&](std::int64_t k)
      { return std::min(w1, w0 + (static_cast<double>(k) + 0.5) * step); };
      std::int64_t k = 0;
      auto transparent = [&](const BlockTable::Block& block)
      { return skipping && ZeroOpacity(tf, block.Min, block.Max); };
      samples += walker.Walk(origin, direction, w0, w1, transparent,
        [&](double w, double h, const Cubic& c)
        {
          // Samples in skipped blocks before this piece contribute nothing.
          k = std::max(k, static_cast<std::int64_t>(std::floor((w - w0) / step - 0.5)) - 1);
          while (k < count && position(k) < w)
            ++k;
          const double end = w + h;
          const bool last = end >= w1;
          for (; k < count && (position(k) < end || last); ++k)
          {
            const double at = position(k);
            const auto rgbaAt = Lookup(stepTransfer, EvaluateCubic(c, at - w));
            if (rgbaAt[3] <= 0.0)
              continue;
            std::array<double, 3> rgb = { rgbaAt[0], rgbaAt[1], rgbaAt[2] };
            if (s.Shade)
              rgb = Shade(s, rgb, gradientAt(at), ray.View);
            result.Composite(rgb, rgbaAt[3], at / ray.Length);
            if (result.GetAlpha() >= s.TerminationOpacity)
              return false;
          }
          return true;
        });
      break;
    }
    case RenderMode::Slice: // never walks (SliceRay)
      break;
  }
  result.Finish();
}

//------------------------------------------------------------------------------
std::vector<unsigned char> RayEnds(
  const RayCamera& camera, const Bounds& box, const float* depthLimit, const Plane* slice)
{
  const std::int64_t pixels = static_cast<std::int64_t>(camera.Width) * camera.Height;
  std::vector<unsigned char> ends(static_cast<std::size_t>(pixels), RayMissesVolume);
  const std::array<double, 16> inverse = InvertMatrix(camera.ViewProjection);
  for (std::int64_t p = 0; p < pixels; ++p)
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
  return ends;
}

} // namespace sparsegrid
