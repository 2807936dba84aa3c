// Single-thread speed of the ray caster's two paths on the galaxy scene, for one version of the
// cores, with transfer functions given on the command line.
//
//   BenchWalker LEVEL STEP_CELLS WIDTH HEIGHT M0 ... M15 TF...
//   TF: NAME MIN MAX UNIT_DISTANCE ENTRIES R G B A ... (ENTRIES rows of straight RGBA)
//
// Builds the level-LEVEL galaxy (MakeScene, boundary hats), and for each transfer function renders
// the WIDTH x HEIGHT emission-absorption frame seen through the row-major view-projection matrix
// M0..M15 at a step of STEP_CELLS finest cells, by direct evaluation and by the incremental walker
// (empty-space skipping on, the default), once each on one thread. Prints one JSON line: per
// transfer function the ray seconds of both, the samples (direct: evaluated points; incremental:
// cubic pieces) and checksums of the pixels (their sum and a 64-bit FNV-1a hash of the RGBA floats'
// bytes), and the seconds of each caster's construction (the incremental path's table and walker
// terms), outside the ray time.
//
// It uses only what the cores have had since d4df335 (MakeScene, RenderSettings, RayCaster,
// RayCamera, TransferFunction), so bench_walker.py compiles it against that commit's sources and
// this tree's with the same flags and compares the two builds in one run; given the same arguments
// both must produce the same pixels.
#include "sgRayCaster.h"
#include "sgScenes.h"
#include "sgSparseGrid.h"

#include <chrono>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace sparsegrid;

namespace
{
double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct NamedTransfer
{
  std::string Name;
  TransferFunction Transfer;
};

struct Frame
{
  double Seconds = 0.0;
  double PrepareSeconds = 0.0; ///< the caster's construction
  std::int64_t Samples = 0;
  double PixelSum = 0.0;
  std::uint64_t PixelHash = 0;
};

std::uint64_t Fnv1a(const void* data, std::size_t bytes)
{
  std::uint64_t hash = 1469598103934665603ull;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k)
  {
    hash ^= p[k];
    hash *= 1099511628211ull;
  }
  return hash;
}

int Usage()
{
  std::fprintf(stderr,
    "usage: BenchWalker LEVEL STEP_CELLS WIDTH HEIGHT M0 ... M15 "
    "[NAME MIN MAX UNIT_DISTANCE ENTRIES R G B A ...]...\n");
  return 2;
}

void PrintFrame(const char* name, const Frame& f)
{
  std::printf("\"%s\": {\"seconds\": %.9g, \"prepare_seconds\": %.9g, \"samples\": %lld, "
              "\"pixel_sum\": %.17g, \"pixel_hash\": \"%016" PRIx64 "\"}",
    name, f.Seconds, f.PrepareSeconds, static_cast<long long>(f.Samples), f.PixelSum, f.PixelHash);
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 21)
    return Usage();
  const int level = std::atoi(argv[1]);
  const double stepCells = std::atof(argv[2]);
  RayCamera camera;
  camera.Width = std::atoi(argv[3]);
  camera.Height = std::atoi(argv[4]);
  for (int k = 0; k < 16; ++k)
    camera.ViewProjection[k] = std::strtod(argv[5 + k], nullptr);
  std::vector<NamedTransfer> transfers;
  for (int a = 21; a < argc;)
  {
    if (argc - a < 5)
      return Usage();
    NamedTransfer t;
    t.Name = argv[a];
    t.Transfer.Min = std::strtod(argv[a + 1], nullptr);
    t.Transfer.Max = std::strtod(argv[a + 2], nullptr);
    t.Transfer.UnitDistance = std::strtod(argv[a + 3], nullptr);
    const int entries = std::atoi(argv[a + 4]);
    a += 5;
    if (entries < 2 || argc - a < 4 * entries)
      return Usage();
    t.Transfer.Table.assign(static_cast<std::size_t>(entries), { 0.0f, 0.0f, 0.0f, 0.0f });
    for (int e = 0; e < entries; ++e)
      for (int c = 0; c < 4; ++c)
        t.Transfer.Table[e][c] = std::strtof(argv[a++], nullptr);
    transfers.push_back(t);
  }
  if (transfers.empty())
    return Usage();

  auto start = std::chrono::steady_clock::now();
  const SparseGrid grid = MakeScene(Scene::Galaxy, level);
  const double buildSeconds = Seconds(start);
  const double step =
    stepCells * (SceneBounds[1] - SceneBounds[0]) / static_cast<double>(1 << level);

  const std::size_t rays = static_cast<std::size_t>(camera.Width) * camera.Height;
  std::vector<std::int64_t> pixels(rays);
  for (std::size_t k = 0; k < rays; ++k)
    pixels[k] = static_cast<std::int64_t>(k);
  std::vector<float> rgba(4 * rays), depth(rays);
  auto render = [&](const TransferFunction& transfer, EvaluationMethod evaluation)
  {
    RenderSettings settings;
    settings.Mode = RenderMode::EmissionAbsorption;
    settings.Transfer = transfer;
    settings.StepSize = step;
    settings.Evaluation = evaluation;
    Frame frame;
    const auto made = std::chrono::steady_clock::now();
    const RayCaster caster(grid, settings); // incremental: the walker's table and terms
    frame.PrepareSeconds = Seconds(made);
    RayStatistics stats;
    const auto begin = std::chrono::steady_clock::now();
    caster.Render(camera, pixels.data(), static_cast<std::int64_t>(rays), rgba.data(), depth.data(),
      nullptr, 1, stats);
    frame.Seconds = Seconds(begin);
    frame.Samples = stats.Samples;
    for (float c : rgba)
      frame.PixelSum += c;
    frame.PixelHash = Fnv1a(rgba.data(), rgba.size() * sizeof(float));
    return frame;
  };

  std::vector<Frame> frames;
  for (const NamedTransfer& t : transfers)
  {
    frames.push_back(render(t.Transfer, EvaluationMethod::Direct));
    frames.push_back(render(t.Transfer, EvaluationMethod::Incremental));
  }
  std::printf("{\"level\": %d, \"coefficients\": %lld, \"build_seconds\": %.9g, "
              "\"step\": %.17g, \"rays\": %zu, \"transfers\": {",
    level, static_cast<long long>(grid.GetNumberOfPoints()), buildSeconds, step, rays);
  for (std::size_t t = 0; t < transfers.size(); ++t)
  {
    std::printf("%s\"%s\": {", t ? ", " : "", transfers[t].Name.c_str());
    PrintFrame("direct", frames[2 * t]);
    std::printf(", ");
    PrintFrame("incremental", frames[2 * t + 1]);
    std::printf("}");
  }
  std::printf("}}\n");
  return 0;
}
