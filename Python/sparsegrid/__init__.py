"""SparseGridVis: 3D sparse grids, regular and spatially adaptive, rendered directly.

Level convention: a level-n grid holds the subspaces with l1 + l2 + l3 <= n + 2, so its finest mesh
width is 2**-n (SG++ ``regular(n)``, Tasmanian depth ``n - 1``). ``boundary=True`` adds the boundary
hats (level 0, counted as level 1), as SG++'s linear boundary grids. An adaptive grid is any set of
hierarchical hats (``SparseGrid.from_points``, ``refine``, ``adaptive_scene``, SG++'s and
Tasmanian's refined grids).

The numeric core is ``sparsegrid.SparseGrid``; the VTK classes come from the SparseGrid::Filters
(``vtkSparseGridSource`` ...), SparseGrid::IO (``vtkSparseGridReader`` ...) and
SparseGrid::Rendering modules, built against ParaView's VTK; ``to_image``/``from_image`` convert
between the two without copying coefficients. ``read_sgpp``/``read_tasmanian`` (and
``write_*``, ``from_*``, ``to_*``) bring grids of SG++ and Tasmanian in and out
(``sparsegrid.interop``).
"""

from ._core import (  # noqa: F401
    DEFAULT_SELECTION,
    MAX_LEVEL,
    MIN_LEVEL,
    RENDER_MODE_LABELS,
    RENDER_MODES,
    FormatError,
    RayDistribution,
    SparseGrid,
    adaptive_scene,
    pixel_order,
    pixel_owners,
    point_count,
    preview_sources,
    reconstruct,
    rank_pixels,
    ray_ends,
    render,
    scene,
    scene_names,
    selection_names,
)
from .SparseGridFilters import (  # noqa: F401
    vtkImageDataToSparseGrid,
    vtkSparseGridImage,
    vtkSparseGridProbe,
    vtkSparseGridSlice,
    vtkSparseGridSource,
)
from .SparseGridIO import (  # noqa: F401
    vtkSGppReader,
    vtkSGppWriter,
    vtkSparseGridReader,
    vtkSparseGridWriter,
    vtkTasmanianReader,
    vtkTasmanianWriter,
)
from .SparseGridRendering import vtkSparseGridRayCastMapper  # noqa: F401
from ._build import build_info  # noqa: F401
from ._pixels import preview  # noqa: F401
from ._vtk import from_image, to_image  # noqa: F401
from .interop import (  # noqa: F401
    from_sgpp,
    from_tasmanian,
    read_sgpp,
    read_tasmanian,
    to_sgpp,
    to_tasmanian,
    write_sgpp,
    write_tasmanian,
)

__all__ = [
    "SparseGrid",
    "FormatError",
    "point_count",
    "scene",
    "adaptive_scene",
    "scene_names",
    "MIN_LEVEL",
    "MAX_LEVEL",
    "vtkImageDataToSparseGrid",
    "vtkSparseGridImage",
    "vtkSparseGridProbe",
    "vtkSparseGridReader",
    "vtkSparseGridSlice",
    "vtkSparseGridSource",
    "vtkSparseGridWriter",
    "vtkSparseGridRayCastMapper",
    "to_image",
    "from_image",
    "render",
    "RENDER_MODES",
    "RENDER_MODE_LABELS",
    "RayDistribution",
    "pixel_order",
    "rank_pixels",
    "pixel_owners",
    "preview_sources",
    "reconstruct",
    "ray_ends",
    "preview",
    "selection_names",
    "DEFAULT_SELECTION",
    "build_info",
    "vtkSGppReader",
    "vtkSGppWriter",
    "vtkTasmanianReader",
    "vtkTasmanianWriter",
    "read_sgpp",
    "write_sgpp",
    "read_tasmanian",
    "write_tasmanian",
    "from_sgpp",
    "to_sgpp",
    "from_tasmanian",
    "to_tasmanian",
]
