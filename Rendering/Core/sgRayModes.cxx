#include "sgRayModes.h"

namespace sparsegrid
{

//------------------------------------------------------------------------------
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

//------------------------------------------------------------------------------
void RayAccumulator::FinishMaximum(const TransferFunction& tf, double value, double t) const
{
  const auto c = Lookup(tf, value);
  const double a = std::min(1.0, c[3]);
  const double premultiplied[3] = { a * c[0], a * c[1], a * c[2] };
  *this->Depth = this->R.WindowDepth(t);
  StoreColor(premultiplied, a, this->Rgba);
}

//------------------------------------------------------------------------------
void RayAccumulator::FinishXRay(double scale, double integral, double t) const
{
  const float intensity = static_cast<float>(1.0 - std::exp(-scale * std::max(0.0, integral)));
  std::fill_n(this->Rgba, 4, intensity);
  *this->Depth = this->R.WindowDepth(t);
}

//------------------------------------------------------------------------------
void RayAccumulator::StoreColor(const double color[3], double alpha, float* rgba)
{
  for (int k = 0; k < 3; ++k)
    rgba[k] = static_cast<float>(std::min(1.0, std::max(0.0, color[k])));
  rgba[3] = static_cast<float>(std::min(1.0, std::max(0.0, alpha)));
}

} // namespace sparsegrid
