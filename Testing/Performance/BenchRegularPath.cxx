// Single-thread speed of the regular path (evaluation and rays) of one version of the cores.
//
//   BenchRegularPath LEVEL POINTS WIDTH HEIGHT REPEAT
//
// Builds the level-LEVEL interpolant of the tests' smooth bump (unit cube, no boundary), evaluates
// it at POINTS uniformly random points and ray-casts a WIDTH x HEIGHT emission-absorption image of
// it with direct and with incremental evaluation, on one thread, REPEAT times each, and prints one
// JSON line with every time and checksums of the values and pixels. It uses only what every
// version of the cores has had since before adaptive grids, so bench_adaptive.py compiles it
// against an older commit's sources and this one's and compares them in one run.
#include "ReferenceEvaluator.h"
#include "sgEvaluator.h"
#include "sgRayCaster.h"
#include "sgSparseGrid.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace sparsegrid;

namespace
{
double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A row-major world -> clip matrix looking at the unit cube from an oblique direction
/// (parallel projection): rotations about x and y, then a scale that fits the cube.
std::array<double, 16> ObliqueView()
{
  const double a = 0.5, b = 0.35; // radians about x, then y
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  const double rotation[3][3] = { { cb, sa * sb, ca * sb }, { 0.0, ca, -sa },
    { -sb, sa * cb, ca * cb } };
  const double scale = 1.0 / 0.9; // the cube's half diagonal is 0.87
  std::array<double, 16> m{};
  for (int r = 0; r < 3; ++r)
  {
    double shift = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      m[4 * r + c] = scale * rotation[r][c];
      shift -= scale * rotation[r][c] * 0.5; // centre the cube
    }
    m[4 * r + 3] = shift;
  }
  m[15] = 1.0;
  return m;
}

void PrintList(const char* name, const std::vector<double>& values)
{
  std::printf("\"%s\": [", name);
  for (std::size_t k = 0; k < values.size(); ++k)
    std::printf("%s%.9g", k ? ", " : "", values[k]);
  std::printf("]");
}
} // namespace

int main(int argc, char** argv)
{
  if (argc != 6)
  {
    std::fprintf(stderr, "usage: BenchRegularPath LEVEL POINTS WIDTH HEIGHT REPEAT\n");
    return 2;
  }
  const int level = std::atoi(argv[1]);
  const std::int64_t count = std::atoll(argv[2]);
  const int width = std::atoi(argv[3]), height = std::atoi(argv[4]), repeat = std::atoi(argv[5]);
  const SparseGrid grid = SparseGrid::FromFunction(level, reference::SmoothBump);
  const std::vector<double> xyz = reference::RandomPoints(count, 11);
  std::vector<double> values(static_cast<std::size_t>(count));
  const Evaluator evaluator(grid, 0.0, 1);

  RenderSettings settings;
  settings.Transfer.Min = 0.0;
  settings.Transfer.Max = 1.0;
  settings.Transfer.UnitDistance = 0.1;
  settings.Transfer.Table = { { 0.1f, 0.2f, 0.9f, 0.0f }, { 0.9f, 0.8f, 0.2f, 0.6f },
    { 1.0f, 0.3f, 0.1f, 0.9f } };
  settings.StepSize = 1.0 / 300.0;
  settings.Evaluation = EvaluationMethod::Direct;
  const RayCaster direct(grid, settings);
  settings.Evaluation = EvaluationMethod::Incremental;
  const RayCaster incremental(grid, settings);
  RayCamera camera;
  camera.ViewProjection = ObliqueView();
  camera.Width = width;
  camera.Height = height;
  std::vector<std::int64_t> pixels(static_cast<std::size_t>(width) * height);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    pixels[k] = static_cast<std::int64_t>(k);
  std::vector<float> rgba(4 * pixels.size()), depth(pixels.size());
  double pixelSum[2] = { 0.0, 0.0 };
  auto render = [&](const RayCaster& caster, double& sum)
  {
    RayStatistics stats;
    const auto start = std::chrono::steady_clock::now();
    caster.Render(camera, pixels.data(), static_cast<std::int64_t>(pixels.size()), rgba.data(),
      depth.data(), nullptr, 1, stats);
    const double seconds = Seconds(start);
    sum = 0.0;
    for (float c : rgba)
      sum += c;
    return seconds;
  };

  std::vector<double> evaluate, renderDirect, renderIncremental;
  for (int r = 0; r < repeat; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    evaluator.Evaluate(xyz.data(), count, values.data());
    evaluate.push_back(Seconds(start));
    renderDirect.push_back(render(direct, pixelSum[0]));
    renderIncremental.push_back(render(incremental, pixelSum[1]));
  }
  double valueSum = 0.0;
  for (double v : values)
    valueSum += v;
  std::printf("{\"level\": %d, \"coefficients\": %lld, \"points\": %lld, \"rays\": %zu, ", level,
    static_cast<long long>(grid.GetNumberOfPoints()), static_cast<long long>(count), pixels.size());
  PrintList("evaluate_s", evaluate);
  std::printf(", ");
  PrintList("render_direct_s", renderDirect);
  std::printf(", ");
  PrintList("render_incremental_s", renderIncremental);
  std::printf(", \"value_sum\": %.17g, \"direct_pixel_sum\": %.17g, "
              "\"incremental_pixel_sum\": %.17g}\n",
    valueSum, pixelSum[0], pixelSum[1]);
  return 0;
}
