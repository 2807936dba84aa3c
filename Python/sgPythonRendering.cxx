// Bindings of the VTK-free rendering core: pixel order, ray distribution, preview sources.
#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgRayDistribution.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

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
} // namespace

void BindRendering(py::module_& m)
{
  m.def(
    "pixel_order",
    [](int width, int height) {
      auto order = PixelOrder::Get(width, height);
      return ToArray(std::vector<std::int64_t>(order->GetOrder()));
    },
    py::arg("width"), py::arg("height"),
    "Flat pixel indices y * width + x in render order: the recursive 2x2 (Bayer) pattern with "
    "the coarsest digit fastest, cropped from the enclosing power-of-two square.");
  m.def(
    "rank_pixels",
    [](int width, int height, int nranks, int rank, const std::string& selection) {
      const Selection s = SelectionFromName(selection);
      std::vector<std::int64_t> pixels;
      {
        py::gil_scoped_release release;
        pixels = RankPixels(width, height, nranks, rank, s);
      }
      return ToArray(std::move(pixels));
    },
    py::arg("width"), py::arg("height"), py::arg("nranks"), py::arg("rank"),
    py::arg("selection") = "default",
    "The pixels rank `rank` of `nranks` renders, in its render order (one per slot of nranks rays).");
  m.def(
    "pixel_owners",
    [](int width, int height, int nranks, const std::string& selection) {
      const Selection s = SelectionFromName(selection);
      std::vector<std::int64_t> owners;
      {
        py::gil_scoped_release release;
        auto order = PixelOrder::Get(width, height);
        const RayDistribution distribution(order->GetOrder(), width, height, nranks, s);
        owners.resize(static_cast<std::size_t>(order->GetNumberOfPixels()));
        for (std::size_t x = 0; x < owners.size(); ++x)
          owners[static_cast<std::size_t>(order->GetOrder()[x])] = distribution.OwnerOf(static_cast<std::int64_t>(x));
      }
      return ToArray(std::move(owners));
    },
    py::arg("width"), py::arg("height"), py::arg("nranks"), py::arg("selection") = "default",
    "The rank that renders each flat pixel.");
  m.def(
    "preview_sources",
    [](int width, int height, std::int64_t rendered) {
      auto order = PixelOrder::Get(width, height);
      std::vector<std::int64_t> sources;
      {
        py::gil_scoped_release release;
        sources = PreviewSources(*order, rendered);
      }
      return ToArray(std::move(sources));
    },
    py::arg("width"), py::arg("height"), py::arg("rendered"),
    "For each flat pixel, the flat pixel whose value it shows after the first `rendered` rays "
    "(-1 while none is rendered).");
  m.def("selection_names", [] {
    return std::vector<std::string>{ "default", "constant", "linear", "tiles", "golden", "random" };
  });
  m.attr("DEFAULT_SELECTION") = SelectionName(DefaultSelection);
}
