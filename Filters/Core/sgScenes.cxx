#include "sgScenes.h"

#include "sgRefine.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace sparsegrid
{

namespace
{
constexpr double Pi = 3.14159265358979323846;

/// splitmix64: a tiny, fully specified generator, identical on every platform.
class SplitMix
{
public:
  explicit SplitMix(std::uint64_t seed)
    : State(seed)
  {
  }
  std::uint64_t Next()
  {
    std::uint64_t z = (this->State += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi)
  {
    return lo + (hi - lo) * static_cast<double>(this->Next() >> 11) * 0x1.0p-53;
  }

private:
  std::uint64_t State;
};

struct Blob
{
  std::array<double, 3> Centre;
  std::array<std::array<double, 3>, 3> Precision; ///< R^T diag(1/s^2) R
  double Weight;
};

std::vector<Blob> DrawGalaxy(unsigned seed, int blobs)
{
  SplitMix random(seed);
  std::vector<Blob> galaxy(static_cast<std::size_t>(blobs));
  for (Blob& blob : galaxy)
  {
    for (double& c : blob.Centre)
      c = random.Uniform(-0.7, 0.7);
    const double widths[3] = { random.Uniform(0.02, 0.25), random.Uniform(0.02, 0.12),
      random.Uniform(0.01, 0.06) };
    // A rotation from three Euler angles.
    const double a = random.Uniform(0, 2 * Pi), b = random.Uniform(0, Pi),
                 c = random.Uniform(0, 2 * Pi);
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    const double cc = std::cos(c), sc = std::sin(c);
    const double r[3][3] = { { ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb },
      { sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb }, { sb * sc, sb * cc, cb } };
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
      {
        double sum = 0.0;
        for (int k = 0; k < 3; ++k)
          sum += r[k][i] * r[k][j] / (widths[k] * widths[k]);
        blob.Precision[i][j] = sum;
      }
    blob.Weight = random.Uniform(0.2, 1.0);
  }
  return galaxy;
}

void Require(bool condition, const std::string& message)
{
  if (!condition)
    throw std::invalid_argument(message);
}
} // namespace

//------------------------------------------------------------------------------
const std::vector<std::string>& SceneNames()
{
  static const std::vector<std::string> names = { "marschner-lobb", "galaxy", "orbital",
    "step-sphere", "hdr", "point-source" };
  return names;
}

//------------------------------------------------------------------------------
Scene SceneFromName(const std::string& name)
{
  const auto& names = SceneNames();
  for (std::size_t k = 0; k < names.size(); ++k)
  {
    if (names[k] == name)
      return static_cast<Scene>(k);
  }
  std::string valid;
  for (const auto& n : names)
    valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scene '" + name + "'; choose one of " + valid);
}

//------------------------------------------------------------------------------
const std::string& SceneName(Scene scene)
{
  return SceneNames().at(static_cast<std::size_t>(scene));
}

//------------------------------------------------------------------------------
FieldFunction SceneFunction(Scene scene, const SceneParameters& p)
{
  switch (scene)
  {
    case Scene::MarschnerLobb:
      Require(std::isfinite(p.Frequency) && std::isfinite(p.Alpha) && p.Alpha >= 0,
        "marschner-lobb needs a finite frequency and alpha >= 0");
      return [fm = p.Frequency, alpha = p.Alpha](const double* xyz, std::int64_t n, double* out)
      {
        for (std::int64_t k = 0; k < n; ++k)
        {
          const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
          const double r = std::sqrt(x * x + y * y);
          const double rho = std::cos(2 * Pi * fm * std::cos(Pi * r / 2));
          out[k] = (1 - std::sin(Pi * z / 2) + alpha * (1 + rho)) / (2 * (1 + alpha));
        }
      };
    case Scene::Galaxy:
    {
      Require(p.Blobs >= 1 && p.Blobs <= 100000, "galaxy needs 1..100000 blobs");
      auto galaxy = DrawGalaxy(p.Seed, p.Blobs);
      return [galaxy](const double* xyz, std::int64_t n, double* out)
      {
        for (std::int64_t k = 0; k < n; ++k)
        {
          double sum = 0.0;
          for (const Blob& blob : galaxy)
          {
            double d[3];
            for (int i = 0; i < 3; ++i)
              d[i] = xyz[3 * k + i] - blob.Centre[i];
            double q = 0.0;
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j)
                q += d[i] * blob.Precision[i][j] * d[j];
            sum += blob.Weight * std::exp(-0.5 * q);
          }
          out[k] = sum;
        }
      };
    }
    case Scene::Orbital:
      Require(std::isfinite(p.Scale) && p.Scale > 0, "orbital needs a scale > 0");
      return [scale = p.Scale](const double* xyz, std::int64_t n, double* out)
      {
        // Maximum of r^4 e^(-2r/3) (3cos^2 - 1)^2 is at r = 6 on the axis: 6^4 e^-4 * 4.
        const double peak = 1296.0 * std::exp(-4.0) * 4.0;
        for (std::int64_t k = 0; k < n; ++k)
        {
          const double x = scale * xyz[3 * k], y = scale * xyz[3 * k + 1],
                       z = scale * xyz[3 * k + 2];
          const double r2 = x * x + y * y + z * z;
          const double angular = 3 * z * z - r2; // r^2 (3 cos^2 - 1)
          out[k] = angular * angular * std::exp(-2.0 * std::sqrt(r2) / 3.0) / peak;
        }
      };
    case Scene::StepSphere:
      Require(std::isfinite(p.Radius) && p.Radius > 0, "step-sphere needs a radius > 0");
      return [radius = p.Radius](const double* xyz, std::int64_t n, double* out)
      {
        for (std::int64_t k = 0; k < n; ++k)
        {
          const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
          out[k] = x * x + y * y + z * z < radius * radius ? 1.0 + 0.25 * z : 0.0;
        }
      };
    case Scene::HighDynamicRange:
      Require(
        std::isfinite(p.Decades) && p.Decades >= 0 && p.Decades <= 300, "hdr needs 0..300 decades");
      return [decades = p.Decades](const double* xyz, std::int64_t n, double* out)
      {
        for (std::int64_t k = 0; k < n; ++k)
        {
          const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
          const double shape = std::cos(Pi * x / 2) * std::cos(Pi * y / 2) * std::cos(Pi * z / 2);
          out[k] = std::pow(10.0, decades * (2 * shape - 1));
        }
      };
    case Scene::PointSource:
      Require(std::isfinite(p.Width) && p.Width > 0, "point-source needs a width > 0");
      return [width = p.Width](const double* xyz, std::int64_t n, double* out)
      {
        const double centre[3] = { 0.5, -0.5, 0.0 };
        for (std::int64_t k = 0; k < n; ++k)
        {
          double r2 = 0.0;
          for (int d = 0; d < 3; ++d)
            r2 += (xyz[3 * k + d] - centre[d]) * (xyz[3 * k + d] - centre[d]);
          out[k] = std::exp(-0.5 * r2 / (width * width));
        }
      };
  }
  throw std::invalid_argument("unknown scene");
}

//------------------------------------------------------------------------------
SparseGrid MakeScene(
  Scene scene, int level, const SceneParameters& parameters, bool boundary, int threads)
{
  return SparseGrid::FromFunction(
    level, SceneFunction(scene, parameters), SceneBounds, boundary, SceneName(scene), threads);
}

//------------------------------------------------------------------------------
SparseGrid MakeAdaptiveScene(Scene scene, int level, double threshold, std::int64_t maxPoints,
  const SceneParameters& parameters, bool boundary, int threads)
{
  const FieldFunction f = SceneFunction(scene, parameters);
  SparseGrid grid =
    SparseGrid::FromFunction(level, f, SceneBounds, boundary, SceneName(scene), threads);
  for (std::int64_t before = -1; grid.GetNumberOfPoints() != before;)
  {
    before = grid.GetNumberOfPoints();
    grid = Refine(grid, f, threshold, maxPoints, threads);
  }
  return grid;
}

} // namespace sparsegrid
