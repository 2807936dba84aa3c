#!/usr/bin/env python3
"""Pixel-order benchmark: figures of the order, spatial spread, load balance and preview quality.

Writes results/pixel_order.json and results/pixel_*.png; report.py writes docs/PIXEL_ORDER.md from
them (document below) beside docs/PERFORMANCE.md. --tiny uses smaller images and fewer rank counts
(for the test that keeps this script working).
Usage: bench_pixel_order.py [--full | --tiny] [--out DIR]
"""

import math
import os
import sys
import time

import numpy as np

# sparsegrid is imported where it measures: report.py and the tests import this module without it.

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402
from proxy_render import render  # noqa: E402

BENCHMARK = "pixel order"  # its results' "benchmark"
RESULTS_FILE = "pixel_order.json"

SLOT_SELECTIONS = ["constant", "linear", "tiles", "golden", "random"]
HERE = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------------------------------------
# Figures of the order: the first rays, the rays of one rank
def figure_first_rays(out):
    import sparsegrid

    p = bu.pyplot()
    fig, axes = p.subplots(1, 3, figsize=(9, 3.2))
    order = sparsegrid.pixel_order(64, 64)
    for ax, count in zip(axes, (64, 128, 256)):
        image = np.ones(64 * 64)
        image[order[:count]] = 0
        ax.imshow(image.reshape(64, 64), cmap="gray", interpolation="nearest")
        ax.set_title(f"first {count} rays")
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pixel_first_rays.png"), dpi=90)
    p.close(fig)


def figure_distributions(out):
    import sparsegrid

    p = bu.pyplot()
    panels = [(64, 64, n, s) for n in (4, 5) for s in ("constant", "linear", "tiles")]
    panels.append((55, 55, 5, "tiles"))
    fig, axes = p.subplots(2, 4, figsize=(12, 6.4))
    axes = axes.ravel()
    for ax, (w, h, n, selection) in zip(axes, panels):
        # Rank 0's rays in black: clusters show as gaps and lines.
        mine = np.ones(w * h)
        mine[sparsegrid.rank_pixels(w, h, n, 0, selection)] = 0
        ax.imshow(mine.reshape(h, w), cmap="gray", interpolation="nearest")
        ax.set_title(f"{w}x{h}, {n} ranks, {selection}\n(rays of rank 0)", fontsize=9)
        ax.axis("off")
    axes[-1].axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pixel_distributions.png"), dpi=90)
    p.close(fig)


# ---------------------------------------------------------------------------------------------
def tile_count_spread(width, height, n, owners):
    """Coefficient of variation of rays per (tile, rank), tiles of side 2 sqrt(n) (about 4 rays
    of every rank per tile when spread perfectly); partial border tiles are left out. 0 is a
    perfect spread, a uniformly random assignment gives about 0.5."""
    side = max(2, int(np.ceil(2 * np.sqrt(n))))
    tx, ty = width // side, height // side
    if tx == 0 or ty == 0:
        return None
    ys, xs = np.divmod(np.arange(width * height), width)
    inside = (xs < tx * side) & (ys < ty * side)
    tile = (ys[inside] // side) * tx + xs[inside] // side
    counts = np.bincount(tile * n + owners[inside], minlength=tx * ty * n).astype(float)
    return float(counts.std() / counts.mean())


def spread_table(sizes, rank_counts):
    import sparsegrid

    rows = []
    for w, h in sizes:
        for n in rank_counts:
            if n > w * h // 4:
                continue
            row = {"width": w, "height": h, "ranks": n}
            for selection in SLOT_SELECTIONS:
                owners = sparsegrid.pixel_owners(w, h, n, selection)
                row[selection] = tile_count_spread(w, h, n, owners)
            rows.append(row)
    return rows


# ---------------------------------------------------------------------------------------------
def block_owners(width, height, n, kind):
    ys, xs = np.divmod(np.arange(width * height), width)
    if kind == "row strips":
        return np.minimum(ys * n // height, n - 1)
    if kind == "square tiles":
        a = int(np.floor(np.sqrt(n)))
        while n % a:
            a -= 1
        b = n // a  # a x b tiles (b >= a), as square as the factors of n allow
        return (ys * a // height) * b + xs * b // width
    if kind == "scanline round-robin":
        return np.arange(width * height) % n
    if kind == "random pixels":
        return np.random.default_rng(n).integers(0, n, width * height)
    raise ValueError(kind)


def load_balance(cost, rank_counts):
    import sparsegrid

    height, width = cost.shape
    flat = cost.ravel()
    schemes = ["row strips", "square tiles", "scanline round-robin", "random pixels"] + [
        f"slots: {s}" for s in SLOT_SELECTIONS
    ]
    result = {s: [] for s in schemes}
    for n in rank_counts:
        for scheme in schemes:
            if scheme.startswith("slots: "):
                owners = sparsegrid.pixel_owners(width, height, n, scheme[7:])
            else:
                owners = block_owners(width, height, n, scheme)
            load = np.bincount(owners, weights=flat, minlength=n)
            result[scheme].append(
                {
                    "ranks": n,
                    "fastest_over_slowest": float(load.min() / load.max()),
                    "max_over_mean": float(load.max() / load.mean()),
                }
            )
    return result


# ---------------------------------------------------------------------------------------------
ADAM7 = np.array(
    [
        [1, 6, 4, 6, 2, 6, 4, 6],
        [7] * 8,
        [5, 6, 5, 6, 5, 6, 5, 6],
        [7] * 8,
        [3, 6, 4, 6, 3, 6, 4, 6],
        [7] * 8,
        [5, 6, 5, 6, 5, 6, 5, 6],
        [7] * 8,
    ]
)


def adam7_order(width, height):
    ys, xs = np.divmod(np.arange(width * height), width)
    passes = ADAM7[ys % 8, xs % 8]
    return np.lexsort((np.arange(width * height), passes))


def nearest_fill(image, done):
    """Every pixel takes the value of its nearest rendered pixel (the kindest fill for orders
    that have no block structure of their own)."""
    from scipy.ndimage import distance_transform_edt

    _, (iy, ix) = distance_transform_edt(~done, return_indices=True)
    return image[iy, ix]


OURS = "sparsegrid order"
RECONSTRUCTIONS = ("interpolated", "nearest fill")


def interpolated(image, done):
    """The previews' pull-push reconstruction (sparsegrid.reconstruct) on any set of pixels."""
    import sparsegrid

    filled, _ = sparsegrid.reconstruct(image, done)
    return filled


def quality(fraction, image, final):
    from image_quality import psnr, ssim  # SciPy

    return {"fraction": fraction, "psnr": psnr(image, final), "ssim": ssim(image, final)}


def preview_quality(final, fractions):
    """PSNR and SSIM after each fraction of the rays: every order under both reconstructions, and
    our order with the block fill the renderer used before; `goal` says for each reconstruction
    whether our order is at least as good as every other at every fraction (PSNR and SSIM)."""
    import sparsegrid

    height, width = final.shape[:2]
    total = width * height
    orders = {
        OURS: sparsegrid.pixel_order(width, height),
        "adam7": adam7_order(width, height),
        "random": np.random.default_rng(1).permutation(total),
        "scanline": np.arange(total),
    }
    fills = {"interpolated": interpolated, "nearest fill": nearest_fill}
    result = {f"{OURS}, block fill": []}
    result.update({f"{o}, {r}": [] for r in RECONSTRUCTIONS for o in orders})
    for fraction in fractions:
        k = max(1, int(round(fraction * total)))
        block = sparsegrid.preview(final, k, method="block")
        result[f"{OURS}, block fill"].append(quality(fraction, block, final))
        for name, order in orders.items():
            done = np.zeros(total, bool)
            done[order[:k]] = True
            for reconstruction, fill in fills.items():
                image = fill(final, done.reshape(height, width))
                result[f"{name}, {reconstruction}"].append(quality(fraction, image, final))
    goal = {}
    for reconstruction in RECONSTRUCTIONS:
        ours = result[f"{OURS}, {reconstruction}"]
        others = [result[f"{o}, {reconstruction}"] for o in orders if o != OURS]
        pairs = [(mine, theirs) for other in others for mine, theirs in zip(ours, other)]
        goal[reconstruction] = all(mine[m] >= theirs[m] - 1e-9 for mine, theirs in pairs for m in ("psnr", "ssim"))
    return {"series": result, "goal": goal}


# ---------------------------------------------------------------------------------------------
def scenes(size, tiny):
    """(name, final image, cost map) of the proxy renderer on two scenes."""
    import sparsegrid

    level = 6 if tiny else 8
    galaxy = sparsegrid.scene("galaxy", level)
    image, cost = render(galaxy, size, size, samples=48 if tiny else 128, lo=0.05, hi=0.8)
    yield "galaxy", image, cost
    orbital = sparsegrid.scene("orbital", level)
    image, cost = render(orbital, size, size, samples=48 if tiny else 128, lo=0.05, hi=0.5, opacity_scale=0.15)
    yield "orbital", image, cost
    # The real CT head (../shared/data), as a level-n sparse grid, seen from the front.
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader

    reader = vtkXMLImageDataReader()
    reader.SetFileName(os.path.join(HERE, "..", "..", "..", "shared", "data", "ct_head_64x64x93.vti"))
    convert = sparsegrid.vtkImageDataToSparseGrid()
    convert.SetInputConnection(reader.GetOutputPort())
    convert.SetLevel(level)
    convert.Update()
    head = sparsegrid.from_image(convert.GetOutput())
    image, cost = render(head, size, size, samples=64 if tiny else 160, lo=600.0, hi=2500.0, opacity_scale=0.2)
    yield "ct-head", image, cost


def plot_lines(path, title, xlabel, ylabel, series, logx=False):
    p = bu.pyplot()
    fig, ax = p.subplots(figsize=(6.5, 4.2))
    for label, (xs, ys) in series.items():
        ax.plot(xs, ys, "o-", ms=3, label=label)
    if logx:
        ax.set_xscale("log", base=2)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    p.close(fig)


def distribution_cost(width, height, ranks, level):
    """Time for one rank to find its rays (every rank does the same work, no messages), for the
    first 6.25 % preview and for the whole image, against the time that rank needs to render its
    rays of that preview (level-n Marschner-Lobb, default step, emission-absorption)."""
    import sparsegrid
    from vtkmodules.vtkRenderingCore import vtkCamera

    preview_slots = math.ceil(0.0625 * width * height / ranks)
    rank = ranks // 2
    result = {"width": width, "height": height, "ranks": ranks, "preview_slots": preview_slots, "seconds": {}}
    for selection in SLOT_SELECTIONS:
        times = {}
        for name, last in (("first_preview", preview_slots), ("whole_image", -1)):
            start = time.perf_counter()
            sparsegrid.rank_pixels(width, height, ranks, rank, selection, 0, last)
            times[name] = time.perf_counter() - start
        # After a camera change the mapper keeps its distribution: only the lookup remains.
        kept = sparsegrid.RayDistribution(width, height, ranks, selection)
        kept.pixels(rank, 0, preview_slots)
        start = time.perf_counter()
        kept.pixels(rank, 0, preview_slots)
        times["first_preview_after_restart"] = time.perf_counter() - start
        result["seconds"][selection] = times
    grid = sparsegrid.scene("marschner-lobb", level)
    camera = vtkCamera()
    camera.SetPosition(2.5, -3.5, 2.0)
    camera.SetViewUp(0, 0, 1)
    camera.SetClippingRange(1.0, 10.0)
    m = camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1)
    matrix = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    mine = sparsegrid.rank_pixels(width, height, ranks, rank, "default", 0, preview_slots)
    table = np.array([[0.2, 0.3, 0.8, 0.0], [0.9, 0.9, 0.9, 0.3], [0.8, 0.1, 0.1, 0.9]])
    start = time.perf_counter()
    sparsegrid.render(grid, matrix, width, height, tf_table=table, unit_distance=0.05, threads=1, pixels=mine)
    result["render_first_preview_s"] = time.perf_counter() - start
    result["render_level"] = level
    return result


# ---------------------------------------------------------------------------------------------
# The reports: its section of docs/PERFORMANCE.md and the load balance in bench_parallel.py's, the
# whole of docs/PIXEL_ORDER.md, and the check of its results
def section(r, data):
    """The previews' quality by order and reconstruction."""
    r.heading("Preview quality")
    if data is None:
        r.add(ru.NOT_MEASURED, "")
        return
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        "PSNR (dB) / SSIM of the preview after a fraction of the rays against the final image: four "
        "orders, each *interpolated* (the renderer's pull-push previews, `sparsegrid.reconstruct`, applied "
        "to every order alike) and with *nearest fill*, and the sparse grid order with the block fill "
        "previews used before. Goal: the sparse grid order at least as good as every other order at "
        "every fraction under each reconstruction.",
        "",
    )
    for name, scene in data["preview"].items():
        orders = scene["series"]
        fractions = [e["fraction"] for e in next(iter(orders.values()))]
        rows = [[order] + [f"{e['psnr']:.1f} / {e['ssim']:.3f}" for e in entries] for order, entries in orders.items()]
        met = ", ".join(f"{how}: {'met' if ok else 'NOT met'}" for how, ok in scene["goal"].items())
        r.add(f"**{name}** (goal {met})", "")
        r.add(*ru.table(["order, reconstruction"] + [f"{100 * f:g} %" for f in fractions], rows))
        r.image(f"pixel_preview_{name}.png", f"preview {name}")


def load_balance_section(r, data):
    """The second half of bench_parallel.py's section, after its measured runs: fastest / slowest rank
    load of every scheme at the fewest, a middle and the most ranks simulated."""
    r.add("### Load balance simulated to many ranks", "")
    if data is None:
        r.add(ru.NOT_MEASURED, "")
        return
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        "Per-pixel costs are the samples per ray of a proxy render; each scheme assigns the pixels to "
        "ranks and the table gives fastest / slowest rank load (1 is perfect).",
        "",
    )
    for name, scene in data["load_balance"].items():
        schemes = scene["schemes"]
        counts = [row["ranks"] for row in next(iter(schemes.values()))]
        shown = sorted({counts[0], counts[len(counts) // 2], counts[-1]})
        rows = []
        for scheme, entries in schemes.items():
            by_count = {e["ranks"]: e for e in entries}
            rows.append([scheme] + [f"{by_count[n]['fastest_over_slowest']:.3f}" for n in shown])
        r.add(f"**{name}** ({scene['image'][0]}x{scene['image'][1]})", "")
        r.add(*ru.table(["scheme"] + [f"{n} ranks" for n in shown], rows))
        r.image(f"pixel_balance_{name}.png", f"load balance {name}")


def document(r, data):
    """docs/PIXEL_ORDER.md, every number from `data`; r.link_base leads to the figures."""
    m = data["machine"]
    r.add(
        "# The progressive pixel order: measurements",
        "",
        f"Generated by `./sgvis bench` (Testing/Performance/bench_pixel_order.py) on {data['date']}, "
        f"commit {data['commit']}, {m['cpu']} ({m['cores']} cores). Do not edit by hand.",
        "",
        "## The order and the slots",
        "",
        "How the order, the slots and the selection functions work: [METHOD.md](METHOD.md).",
        "",
        f"![first rays]({r.link_base}/pixel_first_rays.png)",
        "",
        "The first 64, 128 and 256 rays of a 64x64 image: after 4^k rays the coarse 2^k grid is complete.",
        "",
        f"![distributions]({r.link_base}/pixel_distributions.png)",
        "",
        "Rays of rank 0 for 4 and 5 ranks on 64x64 with pi = const, pi = t and the tile-counting "
        "heuristic, and the heuristic on 5 ranks at 55x55. pi = const and pi = t put a rank's rays on "
        "lines or clusters when n divides the order's structure; the heuristic spreads them.",
        "",
    )
    document_spread(r, data["spread"])
    document_cost(r, data["distribution_seconds"])
    document_load_balance(r, data["load_balance"])
    document_preview(r, data["preview"])


def document_spread(r, spread):
    r.add(
        "## Spatial spread",
        "",
        "Metric: the coefficient of variation of the number of rays each rank has in each square tile of "
        "side 2 sqrt(n) (about 4 rays of every rank per tile if spread perfectly; border tiles left out). "
        "0 is a perfect spread; an independent uniformly random assignment gives about 0.5. It measures "
        "property (a) directly: a rank that misses a region cannot share that region's cost.",
        "",
    )
    rows = [
        [f"{row['width']}x{row['height']}", row["ranks"]]
        + [("-" if row[s] is None else f"{row[s]:.3f}") for s in SLOT_SELECTIONS]
        for row in spread
    ]
    r.add(*ru.table(["image", "ranks"] + SLOT_SELECTIONS, rows))


def document_cost(r, d):
    r.add(
        f"### Cost of the assignment ({d['width']}x{d['height']}, {d['ranks']} ranks)",
        "",
        "Every rank computes its own rays, slot by slot, on demand (no messages). Time for one rank to "
        f"find its rays of the first 6.25 % preview ({d['preview_slots']} slots) and of the whole image, "
        f"against the {d['render_first_preview_s'] * 1000:.0f} ms that rank needs to render its rays of "
        f"that preview (level-{d['render_level']} Marschner-Lobb, one thread):",
        "",
    )
    rows = [
        [
            s,
            f"{t['first_preview'] * 1000:.2f}",
            f"{t['whole_image'] * 1000:.1f}",
            f"{t['first_preview_after_restart'] * 1000:.3f}",
        ]
        for s, t in d["seconds"].items()
    ]
    header = [
        "selection",
        "first preview, new size (ms)",
        "whole image, new size (ms)",
        "first preview after a camera change (ms)",
    ]
    r.add(*ru.table(header, rows))


def document_load_balance(r, load_balance):
    r.add(
        "## Load balance",
        "",
        "Per-pixel ray costs come from a proxy ray caster (Testing/Performance/proxy_render.py: 1 per "
        "ray, 1 per shaded sample before early termination, 0.05 per empty sample). Each scheme assigns "
        "the pixels to P ranks; a rank's load is the sum of its rays' costs. Reported: slowest/mean "
        "(max/mean) and fastest/slowest, the measure Hopf and Ertl report (docs/METHOD.md).",
        "",
    )
    for scene, data in load_balance.items():
        schemes = data["schemes"]
        counts = [e["ranks"] for e in next(iter(schemes.values()))]
        r.add(
            f"### {scene} ({data['image'][0]}x{data['image'][1]})",
            "",
            f"![balance]({r.link_base}/pixel_balance_{scene}.png) ![cost]({r.link_base}/pixel_cost_{scene}.png)",
            "",
            "max/mean (fastest/slowest):",
            "",
        )
        rows = [
            [scheme] + [f"{e['max_over_mean']:.3f} ({e['fastest_over_slowest']:.2f})" for e in entries]
            for scheme, entries in schemes.items()
        ]
        r.add(*ru.table(["scheme"] + [f"P={n}" for n in counts], rows))


def document_preview(r, preview):
    r.add(
        "## Preview quality",
        "",
        "PSNR (dB) / SSIM of the preview against the final proxy render after a fraction of the rays, for "
        "four orders under two reconstructions: *interpolated* (the renderer's pull-push previews, "
        "`sparsegrid.reconstruct`, applied to every order alike) and *nearest fill* (every pixel takes its "
        "nearest rendered pixel); and the sparse grid order with the block fill the renderer used before "
        "(each rendered pixel fills the block to its lower right). Goal: the sparse grid order at least as "
        "good as every other order at every fraction, under each reconstruction.",
        "",
    )
    for scene, data in preview.items():
        series = data["series"]
        fractions = [e["fraction"] for e in next(iter(series.values()))]
        met = ", ".join(f"{how}: {'met' if ok else 'NOT met'}" for how, ok in data["goal"].items())
        r.add(f"### {scene}", "", f"Goal ({met}).", "", f"![preview]({r.link_base}/pixel_preview_{scene}.png)", "")
        rows = [[order] + [f"{e['psnr']:.1f} / {e['ssim']:.3f}" for e in entries] for order, entries in series.items()]
        r.add(*ru.table(["order, reconstruction"] + [f"{100 * f:g} %" for f in fractions], rows))


def check_results(data):
    """What pixel_order.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert set(data["load_balance"]) == {"galaxy", "orbital", "ct-head"}, "load_balance"
    for name, scene in data["load_balance"].items():
        for scheme, rows in scene["schemes"].items():
            # 0 where a rank gets no pixel (row strips on more ranks than rows).
            assert all(1.0 <= r["max_over_mean"] and 0 <= r["fastest_over_slowest"] <= 1 for r in rows), (name, scheme)
    for name, scene in data["preview"].items():
        assert len(scene["series"]) == 9 and all(len(rows) == 6 for rows in scene["series"].values()), (name, "series")
        assert set(scene["goal"]) == set(RECONSTRUCTIONS), (name, "goal")
        # Interpolated, our order beats its own old block fill at every fraction.
        ours, block = scene["series"][f"{OURS}, interpolated"], scene["series"][f"{OURS}, block fill"]
        assert all(a["psnr"] > b["psnr"] for a, b in zip(ours, block)), (name, "interpolated against block fill")
    assert data["spread"], "spread"
    assert set(data["distribution_seconds"]["seconds"]) >= {"tiles", "golden"}, "distribution_seconds.seconds"
    assert data["distribution_seconds"]["render_first_preview_s"] > 0, "distribution_seconds.render_first_preview_s"
    assert bu.finite({k: v for k, v in data.items() if k != "spread"}), "a number is not finite"


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "the standard sizes: this benchmark has no larger ones", argv)
    tiny = mode == "tiny"
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)

    figure_first_rays(args.out)
    figure_distributions(args.out)

    sizes = [(64, 64), (100, 75)] if tiny else [(64, 64), (100, 75), (512, 512), (1920, 1080)]
    counts = [2, 3, 4, 5, 8, 16] if tiny else [2, 3, 4, 5, 8, 16, 64, 96, 256, 1024]
    report["spread"] = spread_table(sizes, counts)

    report["distribution_seconds"] = distribution_cost(
        *((256, 144, 64) if tiny else (1920, 1080, 1024)), level=6 if tiny else 12
    )

    size = 128 if tiny else 512
    balance_counts = [2, 4, 8, 16] if tiny else [2, 3, 4, 5, 8, 16, 32, 64, 96, 128, 256, 512, 1024]
    fractions = [0.00625, 0.015625, 0.03125, 0.0625, 0.125, 0.25]
    report["load_balance"], report["preview"] = {}, {}
    for name, image, cost in scenes(size, tiny):
        start = time.perf_counter()
        report["load_balance"][name] = {
            "image": [size, size],
            "total_cost": float(cost.sum()),
            "schemes": load_balance(cost, balance_counts),
        }
        report["preview"][name] = preview_quality(image, fractions)
        plot_lines(
            os.path.join(args.out, f"pixel_balance_{name}.png"),
            f"Load balance, {name} {size}x{size} (cost: samples per ray)",
            "ranks",
            "slowest / mean rank load",
            {
                s: ([e["ranks"] for e in v], [e["max_over_mean"] for e in v])
                for s, v in report["load_balance"][name]["schemes"].items()
            },
            logx=True,
        )
        plot_lines(
            os.path.join(args.out, f"pixel_preview_{name}.png"),
            f"Preview quality, {name} {size}x{size}",
            "fraction of rays",
            "PSNR (dB)",
            {
                s: ([e["fraction"] for e in v], [e["psnr"] for e in v])
                for s, v in report["preview"][name]["series"].items()
            },
            logx=True,
        )
        p = bu.pyplot()
        fig, axes = p.subplots(1, 2, figsize=(8, 4))
        axes[0].imshow(np.clip(image, 0, 1), origin="lower")
        axes[0].set_title(f"{name}: proxy render")
        im = axes[1].imshow(cost, origin="lower", cmap="viridis")
        axes[1].set_title("ray cost (samples)")
        fig.colorbar(im, ax=axes[1], fraction=0.046)
        for ax in axes:
            ax.axis("off")
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, f"pixel_cost_{name}.png"), dpi=80)
        p.close(fig)
        print(f"{name}: {time.perf_counter() - start:.1f} s", file=sys.stderr)

    bu.write_results(report, args.out, RESULTS_FILE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
