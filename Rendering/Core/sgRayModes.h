/**
 * @file sgRayModes.h
 * @brief What a ray computes in each render mode, as one integrator per mode that both evaluation
 * paths feed (internal to the ray caster; VTK-free).
 *
 * The direct path hands a mode its samples (`Sample(x, value)`, at the positions of `Steps`), the
 * incremental walker the exact cubic pieces of f along the ray (`Piece(x, h, cubic)`); `Skips`
 * says which blocks of the level-of-detail table cannot change the result. A mode meets positions
 * in the units of its path (the direct path's ray parameter t, the walker's world distance w); the
 * path's probe turns them into ray parameters and evaluates values and gradients there, each path
 * in its own arithmetic, so that a mode adds no rounding of its own to either path.
 */
#ifndef sgRayModes_h
#define sgRayModes_h

#include "sgBlockTable.h"
#include "sgCubic.h"
#include "sgMatrix.h"
#include "sgRayCaster.h"
#include "sgTransferFunction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace sparsegrid
{

/// A pixel's ray through the box: p(t) = Near + t D for t in [T0, T1] (inside the box and before
/// opaque geometry), t = 0 on the near plane and 1 on the far plane.
struct RaySegment
{
  const RayCamera& Camera;
  Vec3 Near, D;  ///< p(t) = Near + t D
  double Length; ///< |D|
  double T0, T1;
  Vec3 View; ///< unit vector towards the viewer

  Vec3 At(double t) const { return { Near[0] + t * D[0], Near[1] + t * D[1], Near[2] + t * D[2] }; }
  float WindowDepth(double t) const
  {
    const Vec3 p = this->At(t);
    const Vec3 clip = Transform(this->Camera.ViewProjection, p[0], p[1], p[2]);
    return static_cast<float>(std::min(1.0, std::max(0.0, 0.5 * (clip[2] + 1.0))));
  }
};

/// Ambient + diffuse colour plus specular highlight with a headlight (light along the view).
std::array<double, 3> Shade(const RenderSettings& s, const std::array<double, 3>& color,
  const Vec3& gradient, const Vec3& view);

/// What a ray accumulates front to back (premultiplied colour, opacity, the window depth of the
/// first contribution), and the finishes of the modes that do not composite. Positions are ray
/// parameters t.
class RayAccumulator
{
public:
  RayAccumulator(const RaySegment& ray, float* rgba, float* depth)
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
  void FinishMaximum(const TransferFunction& tf, double value, double t) const;
  /// X-ray: grey 1 - exp(-scale * integral), at the depth where the ray enters the volume (`t`).
  void FinishXRay(double scale, double integral, double t) const;

private:
  /// Clamped float RGBA of a premultiplied colour.
  static void StoreColor(const double color[3], double alpha, float* rgba);

  const RaySegment& R;
  float* Rgba;
  float* Depth;
  double Color[3] = { 0, 0, 0 };
  double Alpha = 0.0;
  bool DepthSet = false;
};

/// Sample positions x_k = min(End, Start + (k + 1/2) Step), k < Count: one per step, the last
/// clamped to the ray's end. Both paths place their samples so, each in its own units.
struct Steps
{
  double Start, End, Step;
  std::int64_t Count;

  Steps(double start, double end, double step)
    : Start(start)
    , End(end)
    , Step(step)
    , Count(static_cast<std::int64_t>(std::ceil((end - start) / step)))
  {
  }
  double At(std::int64_t k) const
  {
    return std::min(this->End, this->Start + (static_cast<double>(k) + 0.5) * this->Step);
  }
};

/// Emission-absorption: samples composited front to back until the opacity reaches
/// TerminationOpacity; the walker samples its pieces at the same steps.
template <class Probe>
class EmissionAbsorptionMode
{
public:
  static constexpr bool SkipsSamples = true;

  EmissionAbsorptionMode(const RenderSettings& s, const TransferFunction& stepTransfer,
    const Steps& steps, const Probe& probe, RayAccumulator& result)
    : S(s)
    , StepTransfer(stepTransfer)
    , Positions(steps)
    , P(probe)
    , Result(result)
  {
  }

  bool Skips(const BlockTable::Block& block) const
  {
    return this->S.SkipEmptySpace && ZeroOpacity(this->S.Transfer, block.Min, block.Max);
  }

  /// The sample at x (value v); false once the ray is opaque.
  bool Sample(double x, double v)
  {
    const auto c = Lookup(this->StepTransfer, v);
    if (c[3] <= 0.0)
      return true;
    std::array<double, 3> rgb = { c[0], c[1], c[2] };
    if (this->S.Shade)
      rgb = Shade(this->S, rgb, this->P.GradientAt(x), this->P.Ray.View);
    this->Result.Composite(rgb, c[3], this->P.RayParameter(x));
    return this->Result.GetAlpha() < this->S.TerminationOpacity;
  }

  /// The samples of the piece [x, x + h] (f = cubic(x' - x) there).
  bool Piece(double x, double h, const Cubic& cubic)
  {
    const Steps& q = this->Positions;
    // Samples in skipped blocks before this piece contribute nothing.
    this->Next =
      std::max(this->Next, static_cast<std::int64_t>(std::floor((x - q.Start) / q.Step - 0.5)) - 1);
    while (this->Next < q.Count && q.At(this->Next) < x)
      ++this->Next;
    const double end = x + h;
    const bool last = end >= q.End;
    for (; this->Next < q.Count && (q.At(this->Next) < end || last); ++this->Next)
    {
      const double at = q.At(this->Next);
      if (!this->Sample(at, EvaluateCubic(cubic, at - x)))
        return false;
    }
    return true;
  }

  void Finish() const { this->Result.Finish(); }

private:
  const RenderSettings& S;
  const TransferFunction& StepTransfer;
  Steps Positions;
  const Probe& P;
  RayAccumulator& Result;
  std::int64_t Next = 0; ///< the walker's next sample
};

/// Maximum intensity: the largest value along the ray (the walker's: of each exact cubic piece).
template <class Probe>
class MaximumIntensityMode
{
public:
  static constexpr bool SkipsSamples = true;

  MaximumIntensityMode(const RenderSettings& s, const Probe& probe, RayAccumulator& result)
    : S(s)
    , P(probe)
    , Result(result)
  {
  }

  bool Skips(const BlockTable::Block& block) const
  {
    return this->S.SkipEmptySpace && block.Max <= this->Best;
  }
  bool Sample(double x, double v)
  {
    if (v > this->Best)
    {
      this->Best = v;
      this->BestAt = x;
    }
    return true;
  }
  bool Piece(double x, double h, const Cubic& cubic)
  {
    double where;
    const double m = CubicMaximum(cubic, h, where);
    if (m > this->Best)
    {
      this->Best = m;
      this->BestAt = x + where;
    }
    return true;
  }
  void Finish() const
  {
    if (this->Best != -INFINITY)
      this->Result.FinishMaximum(this->S.Transfer, this->Best, this->P.RayParameter(this->BestAt));
  }

private:
  const RenderSettings& S;
  const Probe& P;
  RayAccumulator& Result;
  double Best = -INFINITY, BestAt = 0.0;
};

/// Iso-surfaces: every crossing of an iso value, nearest first, composited with its shading. The
/// direct path brackets crossings between consecutive samples and bisects them; the walker finds
/// the exact roots of each cubic piece.
template <class Probe>
class IsoSurfacesMode
{
public:
  static constexpr bool SkipsSamples = false; // a skipped stretch would lose its brackets

  IsoSurfacesMode(const RenderSettings& s, const Probe& probe, RayAccumulator& result)
    : S(s)
    , P(probe)
    , Result(result)
  {
  }

  bool Skips(const BlockTable::Block& block) const
  {
    if (!this->S.SkipEmptySpace)
      return false;
    for (const IsoSurface& iso : this->S.Surfaces)
      if (!(iso.Value < block.Min || iso.Value > block.Max))
        return false;
    return true;
  }

  /// Every crossing in (previous sample, x], refined by 24 bisections.
  bool Sample(double x, double v)
  {
    const bool first = !this->HavePrevious;
    const double previous = this->PreviousValue, previousAt = this->PreviousAt;
    this->PreviousValue = v;
    this->PreviousAt = x;
    this->HavePrevious = true;
    if (first)
      return true;
    this->Hits.clear();
    for (const IsoSurface& iso : this->S.Surfaces)
    {
      const double a0 = previous - iso.Value, a1 = v - iso.Value;
      if ((a0 < 0.0) == (a1 < 0.0))
        continue;
      double lo = previousAt, hi = x, flo = a0;
      for (int iteration = 0; iteration < 24; ++iteration)
      {
        const double mid = 0.5 * (lo + hi);
        const double fm = this->P.ValueAt(mid) - iso.Value;
        if ((fm < 0.0) == (flo < 0.0))
        {
          lo = mid;
          flo = fm;
        }
        else
          hi = mid;
      }
      this->Hits.emplace_back(0.5 * (lo + hi), &iso);
    }
    return this->CompositeHits();
  }

  bool Piece(double x, double h, const Cubic& cubic)
  {
    // A piece after a gap (or the first) starts on the side it is on.
    const double before = x == this->End ? this->EndValue : cubic[0];
    this->Hits.clear();
    for (const IsoSurface& iso : this->S.Surfaces)
    {
      double roots[4];
      const int n = CubicRoots(cubic, iso.Value, h, before - iso.Value, roots);
      for (int k = 0; k < n; ++k)
        this->Hits.emplace_back(x + roots[k], &iso);
    }
    if (!this->CompositeHits())
      return false;
    this->End = x + h;
    this->EndValue = EvaluateCubic(cubic, h);
    return true;
  }

  void Finish() const { this->Result.Finish(); }

private:
  bool CompositeHits()
  {
    std::sort(this->Hits.begin(), this->Hits.end(),
      [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [at, iso] : this->Hits)
    {
      this->Result.Composite(Shade(this->S, iso->Color, this->P.GradientAt(at), this->P.Ray.View),
        iso->Opacity, this->P.RayParameter(at));
      if (this->Result.GetAlpha() >= this->S.TerminationOpacity)
        return false;
    }
    return true;
  }

  const RenderSettings& S;
  const Probe& P;
  RayAccumulator& Result;
  std::vector<std::pair<double, const IsoSurface*>> Hits;
  bool HavePrevious = false;
  double PreviousValue = 0.0, PreviousAt = 0.0; ///< the direct path's last sample
  double End = -INFINITY, EndValue = 0.0;       ///< where the walker's last piece ended
};

/// X-ray: the integral of f along the ray, exact for the piecewise cubic: the walker integrates
/// each piece, the direct path applies 2-point Gauss-Legendre between plane crossings.
template <class Probe>
class XRayMode
{
public:
  static constexpr bool SkipsSamples = false;

  XRayMode(const RenderSettings& s, const Probe& probe, RayAccumulator& result)
    : S(s)
    , P(probe)
    , Result(result)
  {
  }

  bool Skips(const BlockTable::Block&) const { return false; }
  /// An interval of length h with f = v0 and v1 at its Gauss-Legendre points.
  void Interval(double h, double v0, double v1) { this->Integral += 0.5 * h * (v0 + v1); }
  bool Piece(double, double h, const Cubic& cubic)
  {
    this->Integral += IntegrateCubic(cubic, h);
    return true;
  }
  /// `toWorld` turns the integral into world units; the depth is where the ray enters the box.
  void Finish(double toWorld) const
  {
    this->Result.FinishXRay(
      this->S.XRayScale, this->Integral * toWorld, this->P.RayParameter(this->P.Start));
  }

private:
  const RenderSettings& S;
  const Probe& P;
  RayAccumulator& Result;
  double Integral = 0.0;
};

} // namespace sparsegrid

#endif
