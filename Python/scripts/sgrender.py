#!/usr/bin/env python3
"""Render a sparse grid with the parallel progressive ray caster, on any number of MPI ranks.

    mpiexec -n K /usr/bin/python3 Python/scripts/sgrender.py --scene galaxy --level 10 \
        --size 400 300 --mode dvr --out out/galaxy --previews 0.625,3.125,6.25 --stats stats.json

Writes PREFIX_final.png and PREFIX_preview_<percent>.png (rank 0). Every rank renders only its own
rays; rank 0 assembles them. Exit status 2 with a message naming the option for bad arguments, 1 for
bad input. Every output is written atomically (complete or absent); SIGINT or SIGTERM ends the run
with status 128 + signal, keeping the images already complete and writing no others (the final
image and --stats only exist after a finished run).
"""

import math
import os
import socket
import sys
import time

from sparsegrid.cli import EVALUATIONS, LEVELS_OF_DETAIL, parse, report, world_step


def main(argv=None):
    from mpi4py import MPI  # initializes MPI before VTK's controller
    from vtkmodules.vtkParallelMPI import vtkMPIController

    import sparsegrid
    from sparsegrid.rendering import Scene, write_png

    args = parse(argv)
    controller = vtkMPIController()
    controller.Initialize()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()

    if args.file:
        try:
            source = sparsegrid.interop.reader_for(args.file, args.surplus_file)
        except (OSError, ValueError) as error:
            print(f"sgrender: cannot load the sparse grid ({args.file}): {error}", file=sys.stderr)
            return 1
    else:
        source = sparsegrid.vtkSparseGridSource()
        source.SetSceneName(args.scene)
        source.SetLevel(args.level)
    source.Update()
    image = source.GetOutput()
    if not sparsegrid.vtkSparseGridImage.IsSparseGridImage(image):
        print(f"sgrender: cannot load the sparse grid ({args.file or args.scene})", file=sys.stderr)
        return 1
    try:
        scene = Scene(
            source.GetOutputPort(),
            image,
            tuple(args.size),
            args.mode,
            controller=controller,
            colormap=args.colormap,
            iso=args.iso,
            view=(args.azimuth, args.elevation),
            slice=args.slice,
        )
    except RuntimeError as error:  # no display: every rank ends here alike
        print(f"sgrender: {error}", file=sys.stderr)
        return 1
    mapper = scene.mapper
    mapper.SetSampleDistance(world_step(args.step, image))
    mapper.SetEpsilon(args.epsilon)
    mapper.SetEvaluation(EVALUATIONS.index(args.evaluation))
    mapper.SetLevelOfDetail(LEVELS_OF_DETAIL.index(args.lod))
    mapper.SetSkipEmptySpace(not args.no_skip)
    mapper.SetSelection(args.selection)
    mapper.SetColorByRank(args.color_by_rank)
    mapper.SetInteractiveProxy(not args.no_proxy)
    mapper.SetNumberOfThreads(args.threads or max(1, (os.cpu_count() or 1) // ranks))

    total = args.size[0] * args.size[1]
    total_slots = math.ceil(total / ranks)
    # Passes of --pass-time seconds; the rays limit ends them exactly where the previews are due.
    stops = [(p, math.ceil(p / 100 * total / ranks)) for p in args.previews] + [(None, total_slots)]
    mapper.SetPassTime(args.pass_time)
    written, first_image = [], None
    start = time.perf_counter()
    for percent, slot in stops:
        mapper.SetRaysLimit(slot)
        scene.window.Render()
        while mapper.IsRefining():
            scene.window.Render()
        if rank == 0:
            name = f"{args.out}_final.png" if percent is None else f"{args.out}_preview_{percent:g}.png"
            write_png(scene.screenshot(), name)  # atomic
            written.append(name)
        first_image = first_image or time.perf_counter() - start
    total_seconds = time.perf_counter() - start
    rank_facts = MPI.COMM_WORLD.gather(
        {
            "host": socket.gethostname(),
            "gather_seconds": mapper.GetGatherSeconds(),
            "display_seconds": mapper.GetDisplaySeconds(),
        },
        root=0,
    )
    if rank == 0:
        report("sgrender", mapper, args, ranks, total_seconds, first_image, written, rank_facts)
    MPI.COMM_WORLD.Barrier()
    return 0


if __name__ == "__main__":
    from sparsegrid._outputs import run_main

    sys.exit(run_main("sgrender", main))
