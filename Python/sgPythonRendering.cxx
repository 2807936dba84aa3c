// Bindings of the VTK-free rendering core: pixel order, ray distribution, previews.
#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgRayCaster.h"
#include "sgRayDistribution.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

namespace py = pybind11;
using namespace sparsegrid;

namespace
{
py::array_t<std::int64_t> ToArray(std::vector<std::int64_t>&& values)
{
  auto* owned = new std::vector<std::int64_t>(std::move(values));
  py::capsule base(owned, [](void* p) { delete static_cast<std::vector<std::int64_t>*>(p); });
  return py::array_t<std::int64_t>(static_cast<py::ssize_t>(owned->size()), owned->data(), base);
}

/// A slice argument: none, or (origin, normal).
std::optional<Plane> PlaneArgument(const py::object& slice)
{
  if (slice.is_none())
    return std::nullopt;
  const auto given = slice.cast<std::pair<std::array<double, 3>, std::array<double, 3>>>();
  return Plane{ given.first, given.second };
}

/// A depth_limit argument: none (empty) or width * height window depths.
std::vector<float> DepthLimits(const py::object& depthLimit, int width, int height)
{
  if (depthLimit.is_none())
    return {};
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(depthLimit);
  if (!array || array.size() != static_cast<py::ssize_t>(width) * height)
    throw py::value_error("depth_limit must hold width * height window depths");
  return std::vector<float>(array.data(), array.data() + array.size());
}
} // namespace

void BindRendering(py::module_& m)
{
  // The docstring names the modes from sgRayCaster.h's table.
  const std::string modes = "mode: " + RenderModeChoices() + " (RENDER_MODES); ";
  static const std::string renderDoc =
    "Ray-cast `grid` for a camera given by its row-major world->clip matrix. Returns (rgba, depth, "
    "stats): premultiplied RGBA (H, W, 4) and window depth (H, W), row 0 at the bottom. " +
    modes +
    "step: the sample distance in world units (0: the smallest box side / 256; sgrender.py's "
    "--step counts finest mesh widths instead); slice: the plane of mode slice as (origin, "
    "normal) (default: through the box's centre, normal to z). evaluation: auto, direct, "
    "incremental or proxy (previews: trilinear on the level-8 full grid of the interpolant's "
    "values); lod: how eps drops subspaces on the incremental path (blockwise or global); "
    "skip_empty: jump over blocks that cannot contribute.";
  m.def(
    "render",
    [](const SparseGrid& grid,
      py::array_t<double, py::array::c_style | py::array::forcecast> matrix, int width, int height,
      const std::string& mode, double step, double eps, std::pair<double, double> tfRange,
      py::array_t<double, py::array::c_style | py::array::forcecast> tfTable, double unitDistance,
      double xrayScale, std::vector<std::tuple<double, std::array<double, 3>, double>> iso,
      bool shade, int threads, py::object pixels, py::object depthLimit,
      const std::string& evaluation, const std::string& lod, bool skipEmpty, int blockLevel,
      py::object slice)
    {
      if (matrix.size() != 16)
        throw py::value_error("view_projection must be a 4x4 matrix");
      if (tfTable.ndim() != 2 || tfTable.shape(1) != 4)
        throw py::value_error("tf_table must be an (N, 4) array of r, g, b, opacity");
      RenderSettings settings;
      settings.Mode = RenderModeFromName(mode);
      settings.StepSize = step;
      settings.Epsilon = eps;
      settings.Transfer.Min = tfRange.first;
      settings.Transfer.Max = tfRange.second;
      settings.Transfer.UnitDistance = unitDistance;
      settings.Transfer.Table.clear();
      for (py::ssize_t k = 0; k < tfTable.shape(0); ++k)
        settings.Transfer.Table.push_back(
          { static_cast<float>(tfTable.at(k, 0)), static_cast<float>(tfTable.at(k, 1)),
            static_cast<float>(tfTable.at(k, 2)), static_cast<float>(tfTable.at(k, 3)) });
      settings.XRayScale = xrayScale;
      for (const auto& [value, color, opacity] : iso)
        settings.Surfaces.push_back({ value, color, opacity });
      settings.Shade = shade;
      settings.Evaluation = EvaluationMethodFromName(evaluation);
      if (lod != "blockwise" && lod != "global")
        throw py::value_error("lod must be 'blockwise' or 'global', got '" + lod + "'");
      settings.LevelOfDetail = lod == "global" ? Truncation::Global : Truncation::Blockwise;
      settings.SkipEmptySpace = skipEmpty;
      settings.BlockLevel = blockLevel;
      const Bounds& b = grid.GetBounds();
      const Plane centre{ { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) } };
      settings.Slice = PlaneArgument(slice).value_or(centre);
      RayCamera camera;
      std::copy(matrix.data(), matrix.data() + 16, camera.ViewProjection.begin());
      camera.Width = width;
      camera.Height = height;
      std::vector<std::int64_t> list;
      if (pixels.is_none())
      {
        list = PixelOrder::Get(width, height)->GetOrder();
      }
      else
      {
        list = pixels.cast<std::vector<std::int64_t>>();
        for (std::int64_t p : list)
          if (p < 0 || p >= static_cast<std::int64_t>(width) * height)
            throw py::value_error("pixel index " + std::to_string(p) + " is outside the image");
      }
      const std::vector<float> limit = DepthLimits(depthLimit, width, height);
      const RayCaster caster(grid, settings);
      py::array_t<float> rgba(
        { static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t(4) });
      py::array_t<float> depth(
        { static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width) });
      std::fill(rgba.mutable_data(), rgba.mutable_data() + rgba.size(), 0.0f);
      std::fill(depth.mutable_data(), depth.mutable_data() + depth.size(), 1.0f);
      std::vector<float> listRgba(4 * list.size()), listDepth(list.size());
      RayStatistics stats;
      {
        py::gil_scoped_release release;
        caster.Render(camera, list.data(), static_cast<std::int64_t>(list.size()), listRgba.data(),
          listDepth.data(), limit.empty() ? nullptr : limit.data(), threads, stats);
      }
      float* out = rgba.mutable_data();
      float* z = depth.mutable_data();
      for (std::size_t k = 0; k < list.size(); ++k)
      {
        std::copy(&listRgba[4 * k], &listRgba[4 * k] + 4, out + 4 * list[k]);
        z[list[k]] = listDepth[k];
      }
      py::dict statistics;
      statistics["rays"] = stats.Rays;
      statistics["samples"] = stats.Samples;
      statistics["seconds"] = stats.Seconds;
      statistics["step"] = caster.GetStepSize();
      statistics["evaluation"] = caster.UsesProxy() ? "proxy"
        : caster.IsIncremental()                    ? "incremental"
                                                    : "direct";
      if (caster.UsesProxy())
        statistics["prepare_seconds"] = caster.GetPreparationSeconds();
      if (const BlockTable* blocks = caster.GetBlockTable())
      {
        statistics["block_level"] = blocks->GetBlockLevel();
        statistics["mean_kept_subspaces"] = blocks->GetMeanKeptSubspaces();
        statistics["dropped_bound"] = blocks->GetDroppedBound();
        statistics["prepare_seconds"] = caster.GetPreparationSeconds();
      }
      return py::make_tuple(rgba, depth, statistics);
    },
    py::arg("grid"), py::arg("view_projection"), py::arg("width"), py::arg("height"),
    py::arg("mode") = "dvr", py::arg("step") = 0.0, py::arg("eps") = 0.0,
    py::arg("tf_range") = std::make_pair(0.0, 1.0),
    py::arg("tf_table") = py::array_t<double>(
      std::vector<py::ssize_t>{ 2, 4 }, std::vector<double>{ 0, 0, 0, 0, 1, 1, 1, 1 }.data()),
    py::arg("unit_distance") = 1.0, py::arg("xray_scale") = 1.0,
    py::arg("iso") = std::vector<std::tuple<double, std::array<double, 3>, double>>{},
    py::arg("shade") = false, py::arg("threads") = 0, py::arg("pixels") = py::none(),
    py::arg("depth_limit") = py::none(), py::arg("evaluation") = "auto",
    py::arg("lod") = "blockwise", py::arg("skip_empty") = true, py::arg("block_level") = -1,
    py::arg("slice") = py::none(), renderDoc.c_str());

  m.def(
    "pixel_order",
    [](int width, int height)
    {
      auto order = PixelOrder::Get(width, height);
      return ToArray(std::vector<std::int64_t>(order->GetOrder()));
    },
    py::arg("width"), py::arg("height"),
    "Flat pixel indices y * width + x in render order: the recursive 2x2 (Bayer) pattern with "
    "the coarsest digit fastest, cropped from the enclosing power-of-two square.");
  m.def(
    "rank_pixels",
    [](int width, int height, int nranks, int rank, const std::string& selection,
      std::int64_t firstSlot, std::int64_t lastSlot)
    {
      const Selection s = SelectionFromName(selection);
      std::vector<std::int64_t> pixels;
      {
        py::gil_scoped_release release;
        pixels = RankPixels(width, height, nranks, rank, s, firstSlot, lastSlot);
      }
      return ToArray(std::move(pixels));
    },
    py::arg("width"), py::arg("height"), py::arg("nranks"), py::arg("rank"),
    py::arg("selection") = "default", py::arg("first_slot") = 0, py::arg("last_slot") = -1,
    "The pixels rank `rank` of `nranks` renders, in its render order (one per slot of nranks "
    "rays), "
    "optionally only those of slots [first_slot, last_slot).");
  py::class_<RayDistribution>(m, "RayDistribution",
    "The implicit assignment of an image's pixel order to ranks; shifts are computed on demand "
    "and kept, as the mapper keeps them across camera changes.")
    .def(py::init(
           [](int width, int height, int nranks, const std::string& selection)
           {
             return std::make_unique<RayDistribution>(
               PixelOrder::Get(width, height), nranks, SelectionFromName(selection));
           }),
      py::arg("width"), py::arg("height"), py::arg("nranks"), py::arg("selection") = "default")
    .def(
      "pixels",
      [](const RayDistribution& d, int rank, std::int64_t firstSlot, std::int64_t lastSlot)
      {
        std::vector<std::int64_t> pixels;
        {
          py::gil_scoped_release release;
          pixels = d.PixelsOf(rank, firstSlot, lastSlot);
        }
        return ToArray(std::move(pixels));
      },
      py::arg("rank"), py::arg("first_slot") = 0, py::arg("last_slot") = -1,
      "Flat pixels `rank` renders in slots [first_slot, last_slot), in its render order.")
    .def_property_readonly("slots", &RayDistribution::GetNumberOfSlots);
  m.def(
    "pixel_owners",
    [](int width, int height, int nranks, const std::string& selection)
    {
      const Selection s = SelectionFromName(selection);
      std::vector<std::int64_t> owners;
      {
        py::gil_scoped_release release;
        auto order = PixelOrder::Get(width, height);
        const RayDistribution distribution(order, nranks, s);
        owners.resize(static_cast<std::size_t>(order->GetNumberOfPixels()));
        for (std::size_t x = 0; x < owners.size(); ++x)
          owners[static_cast<std::size_t>(order->GetOrder()[x])] =
            distribution.OwnerOf(static_cast<std::int64_t>(x));
      }
      return ToArray(std::move(owners));
    },
    py::arg("width"), py::arg("height"), py::arg("nranks"), py::arg("selection") = "default",
    "The rank that renders each flat pixel.");
  m.def(
    "ray_ends",
    [](py::array_t<double, py::array::c_style | py::array::forcecast> matrix, int width, int height,
      const Bounds& bounds, py::object depthLimit, py::object slice)
    {
      if (matrix.size() != 16)
        throw py::value_error("view_projection must be a 4x4 matrix");
      if (width < 1 || height < 1)
        throw py::value_error("width and height must be positive");
      RayCamera camera;
      std::copy(matrix.data(), matrix.data() + 16, camera.ViewProjection.begin());
      camera.Width = width;
      camera.Height = height;
      const std::vector<float> limit = DepthLimits(depthLimit, width, height);
      const std::optional<Plane> plane = PlaneArgument(slice);
      std::vector<unsigned char> ends;
      {
        py::gil_scoped_release release;
        ends = RayEnds(
          camera, bounds, limit.empty() ? nullptr : limit.data(), plane ? &*plane : nullptr);
      }
      py::array_t<std::uint8_t> out(static_cast<py::ssize_t>(ends.size()));
      std::copy(ends.begin(), ends.end(), out.mutable_data());
      return out;
    },
    py::arg("view_projection"), py::arg("width"), py::arg("height"), py::arg("bounds"),
    py::arg("depth_limit") = py::none(), py::arg("slice") = py::none(),
    "How each flat pixel's ray ends for a volume filling `bounds` (xmin, xmax, ymin, ymax, zmin, "
    "zmax): 0 crosses it, 1 is stopped by the geometry at `depth_limit` inside it, 2 misses it. "
    "With `slice` (origin, normal), only that plane is shown: 0 meets it inside the box before "
    "the geometry, 2 misses it.");
  m.def(
    "preview_sources",
    [](int width, int height, std::int64_t rendered, py::object rayEnds)
    {
      auto order = PixelOrder::Get(width, height);
      std::vector<unsigned char> ends;
      if (!rayEnds.is_none())
      {
        auto array =
          py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(rayEnds);
        if (!array)
          throw py::value_error("ray_ends must be an array of ray ends (0, 1, 2)");
        ends.assign(array.data(), array.data() + array.size());
      }
      std::vector<std::int64_t> sources;
      {
        py::gil_scoped_release release;
        sources = rayEnds.is_none() ? PreviewSources(*order, rendered)
                                    : PreviewSources(*order, rendered, ends);
      }
      return ToArray(std::move(sources));
    },
    py::arg("width"), py::arg("height"), py::arg("rendered"), py::arg("ray_ends") = py::none(),
    "For each flat pixel, the flat pixel whose value it shows after the first `rendered` rays "
    "(-1 while none is rendered). With `ray_ends` (ray_ends()), a pixel only shows a ray that "
    "ended as its own (-1 where none is rendered yet).");
  m.def(
    "reconstruct",
    [](py::array_t<float, py::array::c_style | py::array::forcecast> image, py::object rendered,
      py::object classes)
    {
      if (image.ndim() != 2 && image.ndim() != 3)
        throw py::value_error(
          "image must be (H, W) or (H, W, C), got " + std::to_string(image.ndim()) + " dimensions");
      const int height = static_cast<int>(image.shape(0)), width = static_cast<int>(image.shape(1));
      const int channels = image.ndim() == 3 ? static_cast<int>(image.shape(2)) : 1;
      auto mask = [&](py::object given, const char* name)
      {
        auto array =
          py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(given);
        if (!array || array.ndim() != 2 || array.shape(0) != height || array.shape(1) != width)
          throw py::value_error(std::string(name) + " must be (" + std::to_string(height) + ", " +
            std::to_string(width) + "), like the image's first two dimensions");
        return array;
      };
      auto known = mask(rendered, "rendered");
      py::array_t<std::uint8_t> classArray;
      if (!classes.is_none())
        classArray = mask(classes, "classes");
      py::array_t<float> filled(image.request().shape);
      std::fill(filled.mutable_data(), filled.mutable_data() + filled.size(), 0.0f);
      std::vector<unsigned char> valid;
      {
        py::gil_scoped_release release;
        valid = Reconstruct(width, height, channels, image.data(), known.data(),
          classes.is_none() ? nullptr : classArray.data(), filled.mutable_data());
      }
      py::array_t<bool> validArray({ height, width });
      std::copy(valid.begin(), valid.end(), validArray.mutable_data());
      return py::make_tuple(filled, validArray);
    },
    py::arg("image"), py::arg("rendered"), py::arg("classes") = py::none(),
    "Fills the pixels of `image` (H, W) or (H, W, C) where `rendered` (H, W) is false from those "
    "where it is true, by the previews' pull-push reconstruction; with `classes` (H, W) a pixel is "
    "filled from rendered pixels of its own class only. Returns (filled, valid): valid is false "
    "where the pixel's class has no rendered pixel.");
  m.def("selection_names",
    []
    {
      return std::vector<std::string>{ "default", "constant", "linear", "tiles", "golden",
        "random" };
    });
  m.attr("DEFAULT_SELECTION") = SelectionName(DefaultSelection);
  // sgRayCaster.h's table of render modes, entry i the mapper's SetRenderMode(i): the names
  // (render's mode, SetRenderModeByName, --mode) and the labels of ParaView's Render Mode menu.
  py::tuple names(RenderModeTable.size()), labels(RenderModeTable.size());
  for (std::size_t i = 0; i < RenderModeTable.size(); ++i)
  {
    names[i] = RenderModeTable[i].Name;
    labels[i] = RenderModeTable[i].Label;
  }
  m.attr("RENDER_MODES") = names;
  m.attr("RENDER_MODE_LABELS") = labels;
}
