#!/usr/bin/env python3
"""Render a sparse grid in ParaView with the Sparse Grid Volume representation (pvbatch).

    mpiexec -n K pvbatch Python/scripts/pvsgrender.py --scene galaxy --level 10 --size 400 300 \
        --mode dvr --out out/galaxy --previews 0.625,3.125,6.25 --stats stats.json

Same options, exit statuses and output guarantees as sgrender.py (atomic outputs; SIGINT or SIGTERM
ends the run with 128 + signal and no partial file). The SparseGridVis plugin must be on
PV_PLUGIN_PATH (source build/env.sh). Every pvbatch rank renders its own rays; IceT composites them.
"""

import math
import os
import sys
import time

from sparsegrid import RENDER_MODE_LABELS, RENDER_MODES
from sparsegrid.cli import EVALUATIONS, LEVELS_OF_DETAIL, parse, report, world_step

# paraview.simple's name of the reader proxy for each reader class (from the proxies' labels).
READERS = {
    "vtkSparseGridReader": "SparseGridReader",
    "vtkSGppReader": "SGppGridReader",
    "vtkTasmanianReader": "TasmanianGridReader",
}
# The Render Mode menu's label of each --mode (the core's table, as the plugin's XML).
MODE_LABELS = dict(zip(RENDER_MODES, RENDER_MODE_LABELS))


def main(argv=None):
    import paraview.simple as pv
    import sparsegrid.SparseGridRepresentation  # noqa: F401  (typed access to the statistics)
    import sparsegrid.interop
    from paraview import servermanager
    from sparsegrid import look
    from sparsegrid._outputs import atomic_output
    from sparsegrid.rendering import image_levels, slice_plane

    args = parse(argv)
    if args.file:
        try:
            reader = sparsegrid.interop.reader_for(args.file, args.surplus_file)
        except (OSError, ValueError) as error:
            print(f"pvsgrender: cannot load the sparse grid ({args.file}): {error}", file=sys.stderr)
            return 1
        source = getattr(pv, READERS[reader.GetClassName()])(FileName=args.file)
        if args.surplus_file:
            source.SurplusFileName = args.surplus_file
    else:
        source = pv.SparseGridSource(Scene=args.scene, Level=args.level)
    source.UpdatePipeline()
    if source.GetDataInformation().GetNumberOfPoints() == 0:
        print(f"pvsgrender: cannot load the sparse grid ({args.file or args.scene})", file=sys.stderr)
        return 1
    image = source.GetClientSideObject().GetOutputDataObject(0)  # pvbatch: rank 0 holds the whole grid
    lo, hi, start = image_levels(image)
    bounds = image.GetBounds()
    box = min(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])

    view = pv.CreateView("RenderView")
    view.ViewSize = list(args.size)
    view.UseColorPaletteForBackground = 0  # else the palette's colour replaces ours
    view.Background = [0.08, 0.08, 0.1]
    view.OrientationAxesVisibility = 0
    outline = pv.Show(source, view)
    outline.SetRepresentationType("Outline")
    pv.ColorBy(outline, None)  # Show() coloured the volume by the value; the box is plain
    outline.AmbientColor = outline.DiffuseColor = [0.9, 0.9, 0.9]
    volume = pv.Show(pv.PassArrays(Input=source), view)
    volume.SetRepresentationType("Sparse Grid Volume")
    # The look of sgrender.py (sparsegrid.look): the same control points.
    lut = pv.GetColorTransferFunction("sparsegrid")
    colors_from = lo if args.mode == "slice" else start  # a slice shows the whole range
    lut.RGBPoints = [v for point in look.color_points(colors_from, hi, args.colormap) for v in point]
    opacity = pv.GetOpacityTransferFunction("sparsegrid")
    opacity.Points = [v for value, alpha in look.opacity_points(lo, hi, start) for v in (value, alpha, 0.5, 0.0)]
    volume.LookupTable = lut
    volume.ScalarOpacityFunction = opacity
    volume.ScalarOpacityUnitDistance = box / 40.0
    volume.SparseGridRenderMode = MODE_LABELS[args.mode]
    volume.SparseGridSampleDistance = world_step(args.step, image)
    volume.SparseGridEpsilon = args.epsilon
    volume.SparseGridEvaluation = EVALUATIONS.index(args.evaluation)
    volume.SparseGridLevelOfDetail = LEVELS_OF_DETAIL.index(args.lod)
    volume.SparseGridSkipEmptySpace = int(not args.no_skip)
    volume.SparseGridColorByRank = int(args.color_by_rank)
    volume.SparseGridInteractiveProxy = int(not args.no_proxy)
    if args.mode == "iso":
        volume.SparseGridIsoSurfaces = [
            v for surface in look.iso_surfaces(lo, hi, start, args.colormap, args.iso) for v in surface
        ]
    if args.mode == "xray":
        volume.SparseGridXRayScale = 2.0 / (max(abs(lo), abs(hi)) * box)
    if args.mode == "slice":
        plane = slice_plane(bounds, args.slice)
        volume.SparseGridSliceFunction.Origin = plane.GetOrigin()
        volume.SparseGridSliceFunction.Normal = plane.GetNormal()
    view.ResetCamera(bounds)
    camera = view.GetActiveCamera()
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    camera.OrthogonalizeViewUp()
    view.ResetCamera(bounds)

    controller = servermanager.vtkProcessModule.GetProcessModule().GetGlobalController()
    ranks = controller.GetNumberOfProcesses() if controller else 1
    # As sgrender.py: 0 shares this machine's cores among the ranks.
    volume.SparseGridNumberOfThreads = args.threads or max(1, (os.cpu_count() or 1) // ranks)
    total = args.size[0] * args.size[1]
    total_slots = math.ceil(total / ranks)
    stops = [(p, math.ceil(p / 100 * total / ranks)) for p in args.previews] + [(None, total_slots)]
    written, first_image = [], None
    volume.SparseGridPassTime = args.pass_time
    mapper = None
    begun = time.perf_counter()
    for percent, slot in stops:
        # Passes of --pass-time seconds (signals are handled between them); the limit ends them
        # where the preview is due and keeps the screenshot's own render from adding rays.
        volume.SparseGridRaysLimit = slot
        pv.Render(view)
        mapper = mapper or volume.GetClientSideObject().GetActiveRepresentation().GetMapper()
        while mapper.IsRefining():
            pv.Render(view)
        name = f"{args.out}_final.png" if percent is None else f"{args.out}_preview_{percent:g}.png"
        # SaveScreenshot picks the format by extension: the temporary name ends in .png.
        with atomic_output(name, suffix=".png") as temp:
            if not pv.SaveScreenshot(temp, view, ImageResolution=list(args.size)):
                raise OSError(f"cannot save the screenshot {name}")
        written.append(name)
        first_image = first_image or time.perf_counter() - begun
    total_seconds = time.perf_counter() - begun
    report("pvsgrender", mapper, args, ranks, total_seconds, first_image, written)
    return 0


if __name__ == "__main__":
    # pvbatch tears down its render windows badly on SystemExit: exit explicitly only on failure.
    from sparsegrid._outputs import run_main

    status = run_main("pvsgrender", main)
    if status:
        sys.exit(status)
