#!/usr/bin/env python3
"""Rendering across hosts: where a pass's time goes, the bytes a frame sends, and a model to many ranks.

The hosts are Linux network namespaces on a bridge (Testing/Python/sgtesting/testhosts.py, needs root): h1 and
h2 run the ranks over Open MPI's TCP transport, a third host runs the ParaView client.
1. Time per pass, 4 ranks at the mode's image size, on 1 host (4 on h1) and on 2 hosts (2 + 2):
   sgrender.py --stats splits it into ray casting (the slowest rank), gathering the pixels to rank 0
   (rank 0's gather seconds less its wait for the slowest rank), display (rank 0 drawing the frame)
   and the rest (pass_split). pvserver, with a pvpython client on the third host, renders the same
   scene in a fixed number of passes, each Render() timed on the client. The client cannot see the
   servers' casting: it is estimated from the sgrender run's casting seconds per ray of its slowest
   rank, and the rest of the client's wall time is compositing, transfer and display.
2. Bytes per frame on the links (each host's veth, and loopback within a host for ranks on one host),
   for sgrender on 2 hosts with 2 and 4 ranks at two image sizes, less a run of the same command at
   8x8 (start-up, MPI initialisation), against the 8 bytes per pixel that the gather sends to rank 0;
   and for pvserver the bytes of its timed passes.
3. A model of the compositing cost at 96, 256 and 1024 ranks at 1920x1080 (gather to rank 0,
   IceT-style binary swap, the geometry AllReduce at a restart) on 10 GbE and HDR InfiniBand and with
   the per-byte cost measured here.
Needs X (run under Testing/with_xvfb.sh). Without root it writes a results file saying it was skipped.
Writes results/multihost.json and results/multihost.png (medians of `repeat` runs; ratios within this run).
Usage: bench_multihost.py [--full | --tiny] [--out DIR]
"""

import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402
from sgtesting.testhosts import TestHosts, available  # noqa: E402

BENCHMARK = "rendering across hosts"  # its results' "benchmark"
RESULTS_FILE = "multihost.json"

SGRENDER = os.path.join(bu.ROOT, "Python", "scripts", "sgrender.py")
PYTHON = "/usr/bin/python3"  # the interpreter the build's modules are made for, on every host
GATHER_BYTES_PER_PIXEL = 8  # (pixel index, RGBA8) per rendered pixel, to rank 0
COMPOSITE_BYTES_PER_PIXEL = 8  # RGBA8 + 32-bit depth, what a depth compositor exchanges
DISPLAY_BYTES_PER_PIXEL = 4  # RGBA8 of the composited image, collected on the display rank
GEOMETRY_BYTES_PER_PIXEL = 8  # the packed depth and colour of the geometry AllReduce at a restart
BASELINE_SIZE = [8, 8]
NETWORKS = {
    "10 GbE": {"bytes_per_s": 1.25e9, "latency_s": 20e-6},
    "HDR InfiniBand": {"bytes_per_s": 25e9, "latency_s": 1e-6},
}
MODEL_RANKS = [96, 256, 1024]
MODEL_IMAGE = [1920, 1080]

MODES = {
    "full": {
        "level": 8,
        "image": [512, 512],
        "ranks": 4,
        "byte_sizes": [256, 512, 1024],
        "byte_ranks": [2, 4],
        "pvserver": True,
        "passes": 8,
        "repeat": 5,
    },
    "standard": {
        "level": 8,
        "image": [512, 512],
        "ranks": 4,
        "byte_sizes": [256, 512],
        "byte_ranks": [2, 4],
        "pvserver": True,
        "passes": 8,
        "repeat": 3,
    },
    "tiny": {
        "level": 5,
        "image": [64, 64],
        "ranks": 2,
        "byte_sizes": [32, 64],
        "byte_ranks": [2],
        "pvserver": False,
        "passes": 4,
        "repeat": 1,
    },
}

# pvpython on the client host: argv HOST:PORT LEVEL W H PASSES REPEATS FOLDER. After a first render (the
# pipeline), it writes FOLDER/ready and waits for FOLDER/go; then REPEATS frames, each after a small
# turn of the camera (a restart) in PASSES passes, each Render() timed; FOLDER/times.json, then it
# waits for FOLDER/finish so that the parent reads the link counters of the timed passes alone.
CLIENT = """
import json, math, os, sys, time
from paraview.simple import *
host, port = sys.argv[1].rsplit(":", 1)
level, width, height, passes, repeats = map(int, sys.argv[2:7])
folder = sys.argv[7]
Connect(host, int(port))
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
src = SparseGridSource(Scene="galaxy", Level=level)
view = CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
rep.SetRepresentationType("Sparse Grid Volume")
rep.LookupTable = GetColorTransferFunction("sparsegrid")
rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
rep.ScalarOpacityUnitDistance = 0.05
rep.SparseGridNumberOfThreads = 1  # as sgrender --threads 1
slots = math.ceil(width * height / ranks)
rep.SparseGridRaysLimit = slots
rep.SparseGridRaysPerPass = math.ceil(slots / passes)
Render(view)


def wait_for(name):
    while not os.path.exists(os.path.join(folder, name)):
        time.sleep(0.05)


open(os.path.join(folder, "ready"), "w").close()
wait_for("go")
frames = []
for _ in range(repeats):
    GetActiveCamera().Azimuth(0.5)
    times = []
    for _ in range(passes):
        start = time.perf_counter()
        Render(view)
        times.append(time.perf_counter() - start)
    frames.append(times)
with open(os.path.join(folder, "times.json"), "w") as f:
    json.dump({"ranks": ranks, "rays_per_rank_per_pass": rep.SparseGridRaysPerPass, "frames": frames}, f)
wait_for("finish")
"""


# --- link counters --------------------------------------------------------------------------------
def loopback_bytes(namespace):
    """Bytes sent over loopback in `namespace`: TCP between ranks on one host."""
    listing = subprocess.run(
        ["ip", "netns", "exec", namespace, "cat", "/proc/net/dev"], capture_output=True, text=True, check=True
    ).stdout
    for line in listing.splitlines():
        name, _, fields = line.partition(":")
        if name.strip() == "lo":
            return int(fields.split()[8])
    raise RuntimeError(f"no loopback in {namespace}")


def link_statistic(link, name):
    with open(f"/sys/class/net/{link}/statistics/{name}") as f:
        return int(f.read())


def counters(hosts):
    """{host: {sent, received, loopback}} bytes so far. The root-side veth receives what the host sends."""
    return {
        name: {
            "sent": link_statistic(hosts.links[name], "rx_bytes"),
            "received": link_statistic(hosts.links[name], "tx_bytes"),
            "loopback": loopback_bytes(hosts.namespaces[name]),
        }
        for name in hosts.names
    }


def difference(after, before):
    return {name: {k: after[name][k] - before[name][k] for k in after[name]} for name in after}


def traffic(delta):
    """Bytes between the rank hosts, within them (loopback), to and from the client host."""
    client = delta.get("client", {"sent": 0, "received": 0, "loopback": 0})
    ranks = [h for h in delta if h != "client"]
    return {
        "inter_host": sum(delta[h]["sent"] for h in ranks) - client["received"],
        "intra_host": sum(delta[h]["loopback"] for h in ranks),
        "to_client": client["received"],
        "from_client": client["sent"],
        "per_host": delta,
    }


class HostedCpu:
    """CPU seconds of the processes in the test hosts, sampled every `interval` seconds by a thread:
    Open MPI's daemons there are not this process's reaped children, so os.times misses them (a
    process's last interval before it ends is missed here too). This process's own children there
    (the client, the counter readers) are left out: os.times counts them once reaped."""

    def __init__(self, hosts, interval=0.25):
        self.namespaces = {os.stat(f"/run/netns/{ns}").st_ino for ns in hosts.namespaces.values()}
        self.interval, self.seen = interval, {}
        self.stopped = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stopped.set()
        self.thread.join()

    def run(self):
        while not self.stopped.wait(self.interval):
            self.sample()

    def sample(self):
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                if os.stat(f"/proc/{pid}/ns/net").st_ino not in self.namespaces:
                    continue
                with open(f"/proc/{pid}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:  # ended meanwhile
                continue
            # ppid, utime, stime and the start time (fields 4, 14, 15 and 22 of proc(5)) after the name
            if int(fields[1]) != os.getpid():
                self.seen[(pid, fields[19])] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def seconds(self):
        return sum(self.seen.values())


def other_cpu_share(start, hosted_seconds):
    """bench_util.other_cpu_share, with the test hosts' processes counted as this benchmark's own."""
    wall0, busy0, own0 = start
    wall1, busy1, own1 = bu.cpu_snapshot()
    others = max(0.0, (busy1 - busy0) - (own1 - own0) - hosted_seconds)
    return others / max(1e-9, (wall1 - wall0) * (os.cpu_count() or 1))


# --- sgrender --------------------------------------------------------------------------------------
def sgrender(hosts, slots, config, size, workdir):
    """One sgrender run over `slots` ({host: ranks}): its --stats and the bytes its hosts sent."""
    stats_path = os.path.join(workdir, "stats.json")
    command = hosts.mpiexec(
        slots,
        [
            PYTHON,
            SGRENDER,
            "--scene",
            "galaxy",
            "--level",
            str(config["level"]),
            "--size",
            *map(str, size),
            "--threads",
            "1",
            "--out",
            os.path.join(workdir, "image"),
            "--stats",
            stats_path,
        ],
    )
    before = counters(hosts)
    result = subprocess.run(command, capture_output=True, text=True, env=hosts.mpi_env(os.environ), timeout=900)
    delta = difference(counters(hosts), before)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed:\n{result.stdout[-2000:]}\n{result.stderr[-2000:]}")
    with open(stats_path) as f:
        return json.load(f), traffic(delta)


def pass_split(stats):
    """Seconds per pass: casting (the slowest rank's, as far as rank 0 waited for it), gathering (rank
    0's gather seconds less that wait), display (rank 0) and the rest of rank 0's total. All of them
    are intervals on rank 0's clock, so they add up to its total."""
    ranks, passes = stats["ranks"], stats["passes"]
    root = ranks[0]
    cast_and_gather = root["seconds"] + root["gather_seconds"]
    cast = min(max(r["seconds"] for r in ranks), cast_and_gather)
    split = {"cast": cast, "gather": cast_and_gather - cast, "display": root["display_seconds"]}
    split["other"] = stats["total_seconds"] - sum(split.values())
    return {name: seconds / passes for name, seconds in split.items()}


def describe(slots):
    return " + ".join(f"{n} on {h}" for h, n in slots.items())


def sgrender_timing(hosts, slots, config, workdir):
    """The run of median total time among `repeat` runs: its split per pass, casting cost per ray."""
    runs = [sgrender(hosts, slots, config, config["image"], workdir) for _ in range(config["repeat"])]
    totals = [stats["total_seconds"] for stats, _ in runs]
    stats, bytes_sent = sorted(runs, key=lambda run: run[0]["total_seconds"])[len(runs) // 2]
    slowest = max(stats["ranks"], key=lambda r: r["seconds"])
    entry = {
        "program": "sgrender",
        "slots": slots,
        "hosts": len(slots),
        "ranks": sum(slots.values()),
        "image": config["image"],
        "passes": stats["passes"],
        "total_s": stats["total_seconds"],
        "total_times_s": totals,
        "per_pass_s": pass_split(stats),
        "cast_s_per_ray_slowest_rank": slowest["seconds"] / slowest["rays"],
        "rank_stats": stats["ranks"],
        "traffic": bytes_sent,
    }
    print(
        f"bench_multihost: sgrender {describe(slots)}: {stats['passes']} passes in {stats['total_seconds']:.2f} s, "
        f"per pass {', '.join(f'{k} {v:.3f} s' for k, v in entry['per_pass_s'].items())}",
        file=sys.stderr,
        flush=True,
    )
    return entry


# --- pvserver --------------------------------------------------------------------------------------
def wait_for(path, client, timeout=300):
    deadline = time.monotonic() + timeout
    while not os.path.exists(path):
        if client.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError(
                f"the client ended or stalled before {os.path.basename(path)}:\n{client.communicate()[0][-3000:]}"
            )
        time.sleep(0.05)


def pvserver_session(hosts, slots, config, workdir):
    """Client wall seconds of each timed Render() and the link bytes of those passes."""
    from sgtesting.processes import pvserver

    folder = tempfile.mkdtemp(dir=workdir)
    script = os.path.join(folder, "client.py")
    with open(script, "w") as f:
        f.write(CLIENT)
    env = hosts.mpi_env(os.environ)
    launch = lambda port: hosts.mpiexec(slots, ["pvserver", f"--server-port={port}"])  # noqa: E731
    with pvserver(sum(slots.values()), env, launch) as (port, _):
        argv = [
            "pvpython",
            script,
            f"{hosts.addresses['h1']}:{port}",
            str(config["level"]),
            *map(str, config["image"]),
            str(config["passes"]),
            str(config["repeat"]),
            folder,
        ]
        client = subprocess.Popen(
            hosts.command("client", argv), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env
        )
        try:
            wait_for(os.path.join(folder, "ready"), client)
            before = counters(hosts)
            open(os.path.join(folder, "go"), "w").close()
            wait_for(os.path.join(folder, "times.json"), client)
            delta = difference(counters(hosts), before)
            open(os.path.join(folder, "finish"), "w").close()
            client.wait(timeout=60)
        finally:
            client.kill()
    with open(os.path.join(folder, "times.json")) as f:
        return json.load(f), traffic(delta)


def per_pass_per_pixel(bytes_sent, config):
    passes = config["passes"] * config["repeat"]
    pixels = config["image"][0] * config["image"][1]
    return {k: bytes_sent[k] / passes / pixels for k in ("inter_host", "intra_host", "to_client", "from_client")}


def pvserver_timing(hosts, slots, config, workdir, cast_s_per_ray):
    """Per pass: the client's wall time, the casting estimate and the rest (compositing, transfer,
    display). The first pass of each frame (a restart) is reported apart."""
    times, bytes_sent = pvserver_session(hosts, slots, config, workdir)
    steady = [t for frame in times["frames"] for t in frame[1:]]
    restart = [frame[0] for frame in times["frames"]]
    wall = statistics.median(steady)
    cast = cast_s_per_ray * times["rays_per_rank_per_pass"]
    entry = {
        "program": "pvserver",
        "slots": slots,
        "hosts": len(slots),
        "ranks": times["ranks"],
        "image": config["image"],
        "passes_per_frame": config["passes"],
        "frames": config["repeat"],
        "rays_per_rank_per_pass": times["rays_per_rank_per_pass"],
        "client_pass_times_s": times["frames"],
        "restart_pass_s": statistics.median(restart),
        "per_pass_s": {"client_wall": wall, "cast_estimate": cast, "composite_transfer_display": wall - cast},
        "cast_s_per_ray_from_sgrender": cast_s_per_ray,
        "traffic": bytes_sent,
        "per_pass_bytes_per_pixel": per_pass_per_pixel(bytes_sent, config),
    }
    print(
        f"bench_multihost: pvserver {describe(slots)}: client {wall:.3f} s per pass "
        f"(casting estimate {cast:.3f} s), restart pass {entry['restart_pass_s']:.3f} s",
        file=sys.stderr,
        flush=True,
    )
    return entry


# --- bytes per frame -------------------------------------------------------------------------------
def spread(ranks):
    """`ranks` over h1 and h2, h1 first: 2 -> 1 + 1, 4 -> 2 + 2."""
    return {"h1": ranks - ranks // 2, "h2": ranks // 2}


def expected_gather(slots, pixels):
    """The gather's payload: every rank but rank 0 (on h1) sends 8 bytes per pixel it rendered."""
    ranks = sum(slots.values())
    return {
        "inter_host": GATHER_BYTES_PER_PIXEL * pixels * slots["h2"] / ranks,
        "intra_host": GATHER_BYTES_PER_PIXEL * pixels * (slots["h1"] - 1) / ranks,
    }


def byte_entry(slots, size, measured, baseline):
    """Bytes per frame: the run's less the baseline run's beyond the baseline's own gather payload."""
    pixels = size[0] * size[1]
    expected = expected_gather(slots, pixels)
    baseline_payload = expected_gather(slots, BASELINE_SIZE[0] * BASELINE_SIZE[1])
    per_frame = {k: measured[k] - (baseline[k] - baseline_payload[k]) for k in expected}
    return {
        "program": "sgrender",
        "slots": slots,
        "ranks": sum(slots.values()),
        "image": size,
        "pixels": pixels,
        "measured": measured,
        "baseline": baseline,
        "per_frame": per_frame,
        "per_pixel": {k: v / pixels for k, v in per_frame.items()},
        "expected_payload": expected,
        "expected_per_pixel": {k: v / pixels for k, v in expected.items()},
        "measured_over_expected": {k: per_frame[k] / expected[k] for k in expected if expected[k] > 0},
    }


def bytes_per_frame(hosts, config, workdir, measured_runs):
    """sgrender on 2 hosts at each rank count and size, less its 8x8 baseline; `measured_runs` holds
    runs already made ({(ranks, size): traffic}) so that none is repeated."""
    entries = []
    for ranks in config["byte_ranks"]:
        slots = spread(ranks)
        baseline = sgrender(hosts, slots, config, BASELINE_SIZE, workdir)[1]
        for side in config["byte_sizes"]:
            size = [side, side]
            measured = measured_runs.get((ranks, tuple(size))) or sgrender(hosts, slots, config, size, workdir)[1]
            entries.append(byte_entry(slots, size, measured, baseline))
            e = entries[-1]
            print(
                f"bench_multihost: bytes {describe(slots)} at {side}x{side}: "
                f"{e['per_pixel']['inter_host']:.2f} B/pixel between hosts (payload "
                f"{e['expected_per_pixel']['inter_host']:.2f}), {e['per_pixel']['intra_host']:.2f} within "
                f"(payload {e['expected_per_pixel']['intra_host']:.2f})",
                file=sys.stderr,
                flush=True,
            )
    return entries


# --- the model -------------------------------------------------------------------------------------
def gather_seconds(pixels, ranks, network):
    """Rank 0's incast: every other rank's share of 8 bytes per pixel, p - 1 messages one after another."""
    payload = GATHER_BYTES_PER_PIXEL * pixels * (ranks - 1) / ranks
    return payload / network["bytes_per_s"] + (ranks - 1) * network["latency_s"]


def binary_swap_seconds(pixels, ranks, network):
    """Binary swap of RGBA8 + depth (log2 p rounds, each rank sends 8 N (1 - 1/p) bytes in all),
    then the composited RGBA8 collected on the display rank."""
    swap = COMPOSITE_BYTES_PER_PIXEL * pixels * (1 - 1 / ranks)
    collect = DISPLAY_BYTES_PER_PIXEL * pixels * (ranks - 1) / ranks
    return (swap + collect) / network["bytes_per_s"] + (math.ceil(math.log2(ranks)) + ranks - 1) * network["latency_s"]


def allreduce_seconds(pixels, ranks, network):
    """The geometry AllReduce (MIN, 8 bytes per pixel) at a restart, as reduce-scatter + allgather."""
    payload = 2 * GEOMETRY_BYTES_PER_PIXEL * pixels * (ranks - 1) / ranks
    return payload / network["bytes_per_s"] + 2 * math.ceil(math.log2(ranks)) * network["latency_s"]


SCHEMES = {
    "gather to rank 0 (sgrender, per frame)": gather_seconds,
    "binary swap + collect (IceT-style, per pass)": binary_swap_seconds,
    "geometry AllReduce (per restart)": allreduce_seconds,
}


def calibration(timing, traffic_entry):
    """The per-byte cost measured here: rank 0's gather seconds per frame over the bytes it received
    per frame (from h2 over the link, from h1's other ranks over loopback), start-up excluded."""
    gather = timing["per_pass_s"]["gather"] * timing["passes"]
    received = traffic_entry["per_frame"]["inter_host"] + traffic_entry["per_frame"]["intra_host"]
    return {
        "gather_s_per_frame": gather,
        "bytes_received_per_frame": received,
        "bytes_per_s": received / gather,
        "latency_s": 0.0,
        "includes": "latency, the per-pass synchronisation and the ranks' sharing of this machine's cores: "
        "an upper bound on the links' own cost",
        "from": f"sgrender {describe(timing['slots'])}, {timing['image'][0]}x{timing['image'][1]}",
    }


def model(calibrated, pvserver_entry=None):
    """Each scheme's seconds at MODEL_RANKS and MODEL_IMAGE on each network (one pass a frame), and
    the calibrated binary swap against pvserver's measured compositing where it ran."""
    networks = dict(NETWORKS, **{"calibrated here": calibrated})
    pixels = MODEL_IMAGE[0] * MODEL_IMAGE[1]
    predictions = {
        scheme: {name: {str(p): seconds(pixels, p, network) for p in MODEL_RANKS} for name, network in networks.items()}
        for scheme, seconds in SCHEMES.items()
    }
    result = {
        "image": MODEL_IMAGE,
        "ranks": MODEL_RANKS,
        "networks": networks,
        "seconds": predictions,
        "bytes_per_pixel": {
            "gather": GATHER_BYTES_PER_PIXEL,
            "composite": COMPOSITE_BYTES_PER_PIXEL,
            "display": DISPLAY_BYTES_PER_PIXEL,
            "geometry": GEOMETRY_BYTES_PER_PIXEL,
        },
        "leaves_out": [
            "the ray casting itself and its load imbalance (waits at the collectives)",
            "contention: every link is assumed to run at the nominal rate, the switch never "
            "congests (the gather's incast at rank 0 is serialised by its own link only)",
            "IceT's choice of strategy, its skipping of empty pixels and image compression",
            "the transfer of the image to the client and its display",
            "the small per-pass collectives (statistics, ray counts, the 'geometry changed' flag)",
            "overlap of communication with casting",
            "progressive passes: each adds the gather's p - 1 message latencies (its bytes are "
            "per frame) and, in ParaView, a whole compositing",
        ],
    }
    if pvserver_entry:
        w, h = pvserver_entry["image"]
        result["check_against_pvserver"] = {
            "setting": f"pvserver {describe(pvserver_entry['slots'])}, {w}x{h}",
            "binary_swap_calibrated_s": binary_swap_seconds(w * h, pvserver_entry["ranks"], calibrated),
            "measured_composite_transfer_display_s": pvserver_entry["per_pass_s"]["composite_transfer_display"],
        }
    return result


# --- the plot --------------------------------------------------------------------------------------
PHASE_COLOURS = {
    "cast": "#4c72b0",
    "cast_estimate": "#4c72b0",
    "gather": "#dd8452",
    "composite_transfer_display": "#dd8452",
    "display": "#55a868",
    "other": "#8c8c8c",
}
PHASE_LABELS = {
    "cast": "ray casting (slowest rank)",
    "cast_estimate": "ray casting (estimate, pvserver)",
    "gather": "gather to rank 0",
    "composite_transfer_display": "compositing + transfer + display (pvserver)",
    "display": "display (rank 0)",
    "other": "other",
}


def plot_phases(ax, timings):
    labels = [f"{t['program']}\n{describe(t['slots'])}" for t in timings]
    seen = set()
    for k, t in enumerate(timings):
        bottom = 0.0
        for phase, seconds in t["per_pass_s"].items():
            if phase == "client_wall":
                continue
            label = None if phase in seen else PHASE_LABELS[phase]
            seen.add(phase)
            hatch = "//" if phase in ("cast_estimate", "composite_transfer_display") else None
            ax.bar(k, seconds, bottom=bottom, color=PHASE_COLOURS[phase], hatch=hatch, label=label, edgecolor="white")
            bottom += seconds
    ax.set_xticks(range(len(timings)))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("seconds per pass (median run)")
    w, h = timings[0]["image"]
    ax.set_title(f"Where a pass goes: galaxy, {w}x{h}, {timings[0]['ranks']} ranks", fontsize=10)
    ax.set_ylim(top=ax.get_ylim()[1] * 1.45)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, axis="y", alpha=0.3)


def pvserver_bytes_text(timing):
    """What pvserver's passes sent, per frame, for the bytes panel (its bars would dwarf sgrender's)."""
    lines = []
    for t in timing:
        if t["program"] == "pvserver":
            b, passes = t["per_pass_bytes_per_pixel"], t["passes_per_frame"]
            lines.append(
                f"pvserver {describe(t['slots'])}, a frame of {passes} passes: "
                f"{b['inter_host'] * passes:.1f} between hosts, {b['intra_host'] * passes:.1f} within"
            )
    return "\n".join(["bytes per pixel (IceT composites every pass):"] + lines) if lines else ""


def plot_bytes(ax, entries, timing):
    at = range(len(entries))
    width = 0.38
    for offset, kind, colour in ((-width / 2, "inter_host", "#4c72b0"), (width / 2, "intra_host", "#dd8452")):
        where = [k + offset for k in at]
        ax.bar(
            where,
            [e["per_pixel"][kind] for e in entries],
            width,
            color=colour,
            label=f"measured {kind.replace('_', '-')} (less the 8x8 run)",
        )
        ax.scatter(
            where,
            [e["expected_per_pixel"][kind] for e in entries],
            marker="_",
            s=300,
            color="black",
            zorder=3,
            label=None
            if offset < 0
            else "gather payload: 8 B per pixel rendered on h2 (inter-host)\nor on h1's other ranks (intra-host)",
        )
    ax.set_xticks(list(at))
    ax.set_xticklabels(
        [f"{e['image'][0]}x{e['image'][1]}\n{e['slots']['h1']} + {e['slots']['h2']} ranks" for e in entries], fontsize=8
    )
    ax.set_xlabel("image, ranks on h1 + h2")
    ax.set_ylabel("bytes per image pixel per frame")
    ax.set_title("sgrender: bytes sent per frame on the links", fontsize=10)
    ax.set_ylim(top=ax.get_ylim()[1] * 1.6)
    ax.legend(fontsize=7, loc="upper left")
    ax.text(0.99, 0.7, pvserver_bytes_text(timing), transform=ax.transAxes, ha="right", va="top", fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)


def plot_model(ax, result):
    from matplotlib.ticker import NullLocator

    styles = {"10 GbE": "-", "HDR InfiniBand": "--", "calibrated here": ":"}
    colours = dict(zip(SCHEMES, ("#4c72b0", "#dd8452", "#55a868")))
    for scheme, by_network in result["seconds"].items():
        for network, seconds in by_network.items():
            ax.plot(
                result["ranks"],
                [seconds[str(p)] for p in result["ranks"]],
                styles[network],
                marker="o",
                color=colours[scheme],
                label=f"{scheme.split(' (')[0]}, {network}",
            )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticks(result["ranks"])
    ax.set_xticklabels([str(p) for p in result["ranks"]])
    ax.set_xlabel("ranks")
    ax.set_ylabel("modelled seconds")
    w, h = result["image"]
    ax.set_title(f"Compositing cost modelled at {w}x{h}", fontsize=10)
    ax.legend(fontsize=6, ncol=1, loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax.grid(True, which="both", alpha=0.3)


def plot(report, path):
    plt = bu.pyplot()
    fig, (phase_ax, bytes_ax, model_ax) = plt.subplots(
        1, 3, figsize=(17, 5.2), gridspec_kw={"width_ratios": [1.1, 1, 1]}
    )
    plot_phases(phase_ax, report["timing"])
    plot_bytes(bytes_ax, report["bytes"], report["timing"])
    plot_model(model_ax, report["model"])
    m = report["machine"]
    fig.suptitle(
        f"Rendering across hosts (network namespaces over veth, one machine; {report['mode']} mode) on "
        f"{m['cpu']}, {m['usable_cores']} cores",
        fontsize=11,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# --- main ------------------------------------------------------------------------------------------
def measure(config, workdir):
    """Steps 1 to 3 on test hosts h1, h2 and client."""
    ranks = config["ranks"]
    one_host, two_hosts = {"h1": ranks}, spread(ranks)
    with TestHosts(["h1", "h2", "client"]) as hosts, HostedCpu(hosts) as hosted:
        timing = [sgrender_timing(hosts, slots, config, workdir) for slots in (one_host, two_hosts)]
        if config["pvserver"]:
            timing += [
                pvserver_timing(hosts, slots, config, workdir, t["cast_s_per_ray_slowest_rank"])
                for slots, t in zip((one_host, two_hosts), timing)
            ]
        measured = {(ranks, tuple(config["image"])): timing[1]["traffic"]}
        entries = bytes_per_frame(hosts, config, workdir, measured)
    at_timing = next(e for e in entries if e["slots"] == two_hosts and e["image"] == config["image"])
    pvserver_two_hosts = timing[3] if config["pvserver"] else None
    return {
        "timing": timing,
        "bytes": entries,
        "baseline_size": BASELINE_SIZE,
        "model": model(calibration(timing[1], at_timing), pvserver_two_hosts),
        "test_hosts_cpu_s": hosted.seconds(),
    }


# ---------------------------------------------------------------------------------------------
# The report: its section of docs/PERFORMANCE.md, and the check of its results
def section(r, data):
    """Where a pass goes on one and two hosts, the bytes a frame sends, the model to many ranks."""
    r.heading("Across hosts")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/multihost.json`, from `bench_multihost.py`; needs root)", "")
        return
    r.add(ru.source_line(data, RESULTS_FILE), "")
    if "skipped" in data:
        r.add(f"Skipped, no test hosts (network namespaces) here: {data['skipped']}.", "")
        return
    c = data["config"]
    r.add(
        f"Test hosts on one machine: {data['network_here']}. Galaxy level {c['level']}, one thread per rank; "
        f"the machine has {data['machine']['cores']} cores, which {c['ranks']} ranks (and the client) share, so "
        "waits at the collectives are long. A link here is a memory copy between namespaces, not a wire: "
        "1 against 2 hosts shows the cost of the path through the TCP stack and the bridge, not of a "
        "network; the model below puts the bytes on real ones.",
        "",
    )
    phases_section(r, data)
    bytes_section(r, data)
    model_section(r, data["model"])
    r.image("multihost.png", "rendering across hosts")


def phases_section(r, data):
    c = data["config"]
    r.add(
        "### Where a pass goes",
        "",
        f"sgrender: the run of median total time of {c['repeat']}, its `--stats` divided by its passes: "
        "casting is the slowest rank's, gather is rank 0's gather seconds less its wait for the slowest rank "
        "(that wait is casting), display is rank 0 drawing the frame, other is the rest of the total "
        "(the render window, Python between passes). pvserver: the median of the client's timed Render() "
        f"calls, {c['passes']} passes a frame (the first of each frame, a restart, apart); the client cannot "
        "see the servers' casting, so it is estimated from the sgrender run's casting seconds per ray of "
        "its slowest rank times the rays per rank per pass, and the rest of the wall time is IceT "
        "compositing, the transfer to the client and display.",
        "",
    )
    r.add(
        *ru.table(
            ["program", "ranks", "passes", "casting", "gather / compositing", "display", "other", "per pass"],
            [phase_row(t) for t in data["timing"]],
        )
    )
    restarts = [
        f"{slots_text(t['slots'])} {ru.sec(t['restart_pass_s'])}" for t in data["timing"] if t["program"] == "pvserver"
    ]
    if restarts:
        r.add(f"pvserver's restart passes (the geometry AllReduce, a new ray caster): {', '.join(restarts)}.", "")


def slots_text(slots):
    return " + ".join(f"{n} on {host}" for host, n in slots.items())


def phase_row(t):
    p = t["per_pass_s"]
    if t["program"] == "sgrender":
        return [
            "sgrender",
            slots_text(t["slots"]),
            t["passes"],
            ru.sec(p["cast"]),
            ru.sec(p["gather"]),
            ru.sec(p["display"]),
            ru.sec(p["other"]),
            ru.sec(t["total_s"] / t["passes"]),
        ]
    return [
        "pvserver (client wall)",
        slots_text(t["slots"]),
        f"{t['frames']} x {t['passes_per_frame']}",
        ru.sec(p["cast_estimate"]) + " (estimate)",
        ru.sec(p["composite_transfer_display"]) + " (with display)",
        "",
        "",
        ru.sec(p["client_wall"]),
    ]


def bytes_section(r, data):
    r.add(
        "### Bytes per frame",
        "",
        "sgrender on 2 hosts, the bytes on the links (each host's veth) and on each host's loopback "
        f"(ranks on one host), less those of the same command at {'x'.join(map(str, data['baseline_size']))} "
        "beyond its own payload (start-up, MPI initialisation). The payload is the gather's: every rank but "
        "rank 0 sends 8 bytes per pixel it rendered (between hosts: the pixels of h2's ranks).",
        "",
    )
    rows = [
        [
            f"{e['image'][0]}x{e['image'][1]}",
            slots_text(e["slots"]),
            ru.size(e["per_frame"]["inter_host"]),
            f"{e['per_pixel']['inter_host']:.2f} ({e['expected_per_pixel']['inter_host']:.2f})",
            ru.size(e["per_frame"]["intra_host"]),
            f"{e['per_pixel']['intra_host']:.2f} ({e['expected_per_pixel']['intra_host']:.2f})",
        ]
        for e in data["bytes"]
    ]
    r.add(
        *ru.table(
            [
                "image",
                "ranks",
                "between hosts per frame",
                "bytes per pixel (payload)",
                "within hosts per frame",
                "bytes per pixel (payload)",
            ],
            rows,
        )
    )
    for t in data["timing"]:
        if t["program"] == "pvserver":
            b = t["per_pass_bytes_per_pixel"]
            r.add(
                f"- pvserver {slots_text(t['slots'])}, per pass and image pixel: {b['inter_host']:.2f} bytes between "
                f"the server hosts, {b['intra_host']:.2f} within them, {b['to_client']:.2f} to the client; "
                f"{(b['inter_host'] + b['intra_host']) * t['passes_per_frame']:.1f} between ranks per frame of "
                f"{t['passes_per_frame']} passes (IceT composites the whole image every pass)."
            )
    r.add("")


def model_section(r, m):
    w, h = m["image"]
    cal = m["networks"]["calibrated here"]
    networks = ", ".join(
        f"{name}: {n['bytes_per_s'] / 1e9:.3g} GB/s, {n['latency_s'] * 1e6:.3g} us latency"
        for name, n in m["networks"].items()
        if name != "calibrated here"
    )
    b = m["bytes_per_pixel"]
    r.add(
        f"### Compositing modelled to {', '.join(map(str, m['ranks']))} ranks at {w}x{h}",
        "",
        f"Networks: {networks}; calibrated here: {cal['bytes_per_s'] / 1e6:.3g} MB/s, rank 0's gather seconds "
        f"per frame over the bytes it received per frame ({cal['from']}); it includes {cal['includes']}. "
        f"Gather: rank 0 "
        f"receives {b['gather']} bytes per pixel from every other rank's share, p - 1 messages in a row. "
        f"Binary swap: log2 p rounds exchanging RGBA8 + depth ({b['composite']} bytes per pixel, "
        f"8 N (1 - 1/p) bytes a rank), then the {b['display']}-byte colour collected on one rank. Geometry "
        f"AllReduce (MIN, {b['geometry']} bytes per pixel) at each restart: reduce-scatter + allgather.",
        "",
    )
    rows = [
        [scheme, network] + [ru.sec(s[str(p)]) for p in m["ranks"]]
        for scheme, by_network in m["seconds"].items()
        for network, s in by_network.items()
    ]
    r.add(*ru.table(["scheme", "network"] + [f"{p} ranks" for p in m["ranks"]], rows))
    check = m.get("check_against_pvserver")
    if check:
        r.add(
            f"Check: the calibrated binary swap at {check['setting']} predicts "
            f"{ru.sec(check['binary_swap_calibrated_s'])}; pvserver's measured compositing + transfer + display was "
            f"{ru.sec(check['measured_composite_transfer_display_s'])}.",
            "",
        )
    r.add("The model leaves out: " + "; ".join(m["leaves_out"]) + ".", "")


def check_results(data):
    """What multihost.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    if "skipped" in data:  # no test hosts (not root)
        return
    for t in data["timing"]:
        if t["program"] == "sgrender":
            phases = t["per_pass_s"]  # intervals on rank 0's clock: together its total
            assert t["passes"] >= 1, (slots_text(t["slots"]), "passes")
            assert math.isclose(sum(phases.values()), t["total_s"] / t["passes"], rel_tol=1e-9), phases
    for e in data["bytes"]:
        where = (e["image"], slots_text(e["slots"]))
        # The counters include start-up and headers: at least the gather's payload crossed each way.
        assert e["slots"]["h2"] >= 1, (where, "slots")
        assert e["measured"]["inter_host"] >= e["expected_payload"]["inter_host"] > 0, (where, "inter_host")
        assert e["measured"]["intra_host"] >= e["expected_payload"]["intra_host"] >= 0, (where, "intra_host")
        assert e["expected_per_pixel"]["inter_host"] == 8 * e["slots"]["h2"] / e["ranks"], (where, "per pixel")
    for scheme in data["model"]["seconds"].values():
        for seconds in scheme.values():
            modelled = [seconds[str(p)] for p in data["model"]["ranks"]]
            assert all(0 < a < b for a, b in zip(modelled, modelled[1:])), modelled


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "5 repeats, bytes also at 1024x1024", argv)
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report["config"] = config
    reason = available()
    if reason is not None:
        report["skipped"] = reason
        bu.write_results(report, args.out, RESULTS_FILE)
        print(f"bench_multihost: skipped: {reason}", file=sys.stderr)
        return 0
    report["network_here"] = (
        "veth pairs on a Linux bridge between network namespaces of one machine, "
        "Open MPI btl tcp; ranks on one host talk TCP over its loopback"
    )
    start, cpu_start = time.perf_counter(), bu.cpu_snapshot()
    with tempfile.TemporaryDirectory(prefix="bench_multihost_") as workdir:
        report.update(measure(config, workdir))
    report["other_processes_cpu_share"] = other_cpu_share(cpu_start, report["test_hosts_cpu_s"])
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "multihost.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
