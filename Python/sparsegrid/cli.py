"""The command line of the rendering scripts, sgrender.py and pvsgrender.py: one set of options and
checks, the pass time (the mapper sizes its passes in time, PassTime) and the summary report, so that
both entry points behave alike.

parse() exits with status 2 and a message naming the option for bad arguments (argparse's way).
"""

import argparse
import json
import math
import os

from . import MAX_LEVEL, MIN_LEVEL, RENDER_MODES, look, scene_names, selection_names, vtkSparseGridImage
from ._outputs import write_text

# The description both scripts' --help shows.
DESCRIPTION = "Render a sparse grid with the parallel progressive ray caster, on any number of MPI ranks."

MAX_SIZE = 16384  # pixels per side
MAX_THREADS = 1024  # the mapper's own bound (it would clamp silently)
MAX_PREVIEWS = 100  # each preview is one pass and one image
EVALUATIONS = ("auto", "direct", "incremental")
LEVELS_OF_DETAIL = ("blockwise", "global")
# Python handles signals only between passes (a pass is one C++ call): a pass of about a second
# lets SIGINT/SIGTERM act promptly while the work each pass does on the whole frame (gathering,
# the preview) stays a small share. Passes never change a pixel of a preview or the final image.
PASS_TIME = 1.0


def world_step(step, image):
    """--step in finest mesh widths -> world units (0 stays automatic)."""
    bounds = [0.0] * 6
    vtkSparseGridImage.GetBounds(image, bounds)
    smallest = min(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    return step * smallest / 2 ** vtkSparseGridImage.GetLevel(image)


def parse_iso(text):
    """'v:a,v:a' -> [(v, a)], or None for ''; ValueError naming the bad entry."""
    if not text.strip():
        return None
    surfaces = []
    for entry in text.split(","):
        value, _, opacity = entry.partition(":")
        try:
            surface = (float(value), float(opacity) if opacity else 1.0)
        except ValueError:
            raise ValueError(f"'{entry}' is not VALUE:OPACITY") from None
        if not (math.isfinite(surface[0]) and 0.0 <= surface[1] <= 1.0):
            raise ValueError(f"'{entry}' needs a finite value and an opacity within 0..1")
        surfaces.append(surface)
    return surfaces


def parse_plane(text):
    """'ox,oy,oz,nx,ny,nz' -> ((ox, oy, oz), (nx, ny, nz)), or None for ''; ValueError saying why."""
    if not text.strip():
        return None
    try:
        numbers = [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"'{text}' is not six comma-separated numbers") from None
    if len(numbers) != 6 or not all(math.isfinite(v) for v in numbers):
        raise ValueError(f"'{text}' is not six finite numbers (a point and a normal)")
    if not any(numbers[3:]):
        raise ValueError("the normal must not be zero")
    return tuple(numbers[:3]), tuple(numbers[3:])


def parse(argv):
    parser = argparse.ArgumentParser(description=DESCRIPTION)
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--scene", choices=scene_names(), default=None, help="built-in scene (default: marschner-lobb)")
    source.add_argument("--file", help="a .sgrid, SG++ (Grid.serialize()) or Tasmanian grid file")
    parser.add_argument(
        "--surplus-file",
        help="the surplus file of an SG++ --file (default: the grid file's name with the extension .alpha)",
    )
    parser.add_argument("--level", type=int, default=8, help="level of a built-in scene (finest mesh 2^-n)")
    parser.add_argument("--size", type=int, nargs=2, default=(400, 300), metavar=("W", "H"))
    parser.add_argument("--mode", choices=RENDER_MODES, default="dvr")
    parser.add_argument(
        "--colormap",
        choices=tuple(look.COLORMAPS),
        default="cool-to-warm",
        help="colour map (over the values above the median, where opacity starts)",
    )
    parser.add_argument(
        "--iso",
        default="",
        metavar="VALUE:OPACITY,...",
        help="iso-surfaces for --mode iso, e.g. 0.5:1,0.25:0.3 (default: at 30 %% and 60 %% of the value range)",
    )
    parser.add_argument(
        "--slice",
        default="",
        metavar="OX,OY,OZ,NX,NY,NZ",
        help="the plane of --mode slice: a point and the normal (default: the box's centre, normal to z)",
    )
    parser.add_argument("--azimuth", type=float, default=30.0, help="camera azimuth in degrees")
    parser.add_argument(
        "--elevation",
        type=float,
        default=20.0,
        help="camera elevation in degrees (from the default view down the z axis)",
    )
    parser.add_argument("--out", default="sgrender", help="output prefix")
    parser.add_argument("--previews", default="", help="comma-separated percentages, e.g. 0.625,3.125,6.25")
    parser.add_argument("--stats", help="write statistics JSON here (rank 0)")
    parser.add_argument(
        "--pass-time",
        type=float,
        default=PASS_TIME,
        help="seconds each pass may take (the ranks agree on its rays); signals are handled between passes",
    )
    parser.add_argument(
        "--step",
        type=float,
        default=0.0,
        help="sample distance in finest mesh widths 2^-n of the smallest box side (0: automatic, 1/256 of that side)",
    )
    parser.add_argument("--epsilon", type=float, default=0.0, help="level-of-detail tolerance (data units)")
    parser.add_argument(
        "--evaluation",
        choices=EVALUATIONS,
        default="auto",
        help="direct: every sample evaluates the grid; incremental: exact cubic pieces "
        "between the grid's planes; auto: incremental unless dvr steps over 2 cells",
    )
    parser.add_argument(
        "--lod",
        choices=LEVELS_OF_DETAIL,
        default="blockwise",
        help="how --epsilon drops subspaces on the incremental path",
    )
    parser.add_argument("--no-skip", action="store_true", help="do not skip empty blocks (incremental path)")
    parser.add_argument("--threads", type=int, default=0, help="threads per rank (0: cores / ranks)")
    parser.add_argument("--selection", default="default", choices=selection_names())
    parser.add_argument("--color-by-rank", action="store_true", help="colour pixels by the rank that rendered them")
    parser.add_argument(
        "--no-proxy",
        action="store_true",
        help="passes shorter than a second cast exact rays only (default: the coarse proxy's rays first, for previews)",
    )
    args = parser.parse_args(argv)
    if args.scene is None and args.file is None:
        args.scene = "marschner-lobb"
    if min(args.size) < 1 or max(args.size) > MAX_SIZE:
        parser.error(f"--size must be within 1..{MAX_SIZE}, got {args.size[0]} {args.size[1]}")
    if args.file is None and not MIN_LEVEL <= args.level <= MAX_LEVEL:
        parser.error(f"--level must be within {MIN_LEVEL}..{MAX_LEVEL}, got {args.level}")
    for option, parse_option in (("iso", parse_iso), ("slice", parse_plane)):  # each for its own mode
        try:
            setattr(args, option, parse_option(getattr(args, option)))
        except ValueError as error:
            parser.error(f"--{option}: {error}")
        if getattr(args, option) is not None and args.mode != option:
            parser.error(f"--{option} needs --mode {option}")
    try:
        args.previews = sorted({float(p) for p in args.previews.split(",") if p.strip()})
    except ValueError:
        parser.error("--previews must be comma-separated numbers")
    if any(not 0 < p < 100 for p in args.previews):
        parser.error("--previews must be percentages strictly between 0 and 100")
    if len(args.previews) > MAX_PREVIEWS:
        parser.error(f"--previews takes at most {MAX_PREVIEWS} percentages, got {len(args.previews)}")
    for name in ("azimuth", "elevation"):
        if not math.isfinite(getattr(args, name)):
            parser.error(f"--{name} must be a finite number of degrees")
    if not (math.isfinite(args.pass_time) and args.pass_time > 0):
        parser.error(f"--pass-time must be a finite number of seconds > 0, got {args.pass_time}")
    for name in ("step", "epsilon"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value >= 0):
            parser.error(f"--{name} must be a finite number >= 0, got {value}")
    if not 0 <= args.threads <= MAX_THREADS:
        parser.error(f"--threads must be within 0..{MAX_THREADS} (0: cores / ranks), got {args.threads}")
    # Checked before rendering: a missing directory would otherwise fail only at the first write.
    for option, path in (("--out", args.out), ("--stats", args.stats)):
        if path is not None and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
            parser.error(f"{option}: the directory of '{path}' does not exist")
    return args


def report(program, mapper, args, ranks, total_seconds, first_image_seconds, written, rank_facts=None):
    """Prints the summary line and writes --stats (atomically): the same for both entry points.
    `first_image_seconds`: from the first ray to the first image written (a preview, if any);
    `rank_facts`: more per rank (host, seconds spent gathering and displaying), when known."""
    stats = {
        "total_seconds": total_seconds,
        "first_image_seconds": first_image_seconds,
        "load_balance": mapper.GetLoadBalance(),
        "width": args.size[0],
        "height": args.size[1],
        "mode": args.mode,
        "ranks": [
            {"rays": mapper.GetRankRays(r), "samples": mapper.GetRankSamples(r), "seconds": mapper.GetRankSeconds(r)}
            for r in range(mapper.GetNumberOfRanks())
        ],
        "images": written,
        "passes": mapper.GetNumberOfPassesDone(),
    }
    for rank_stats, facts in zip(stats["ranks"], rank_facts or []):
        rank_stats.update(facts)
    if args.stats:
        write_text(args.stats, json.dumps(stats, indent=1))
    first = f"first preview after {first_image_seconds:.2f} s, " if len(written) > 1 else ""
    print(
        f"{program}: {args.size[0] * args.size[1]} rays on {ranks} rank(s) in {total_seconds:.2f} s "
        f"({first}load balance (fastest/slowest) {stats['load_balance']:.3f}); wrote {', '.join(written)}"
    )
