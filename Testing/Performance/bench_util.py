"""Helpers shared by the rendering benchmarks: machine facts, timing, memory and image errors.

Each measured case runs in its own child process (run_case) so that its peak resident memory is its
own and not the maximum of everything run before it.
"""

import hashlib
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
RESULTS = os.path.join(HERE, "results")
CASE_MARK = "CASE-RESULT "


def commit():
    """The checked-out revision every results file and report names ("unknown" outside a git checkout)."""
    try:
        return (
            subprocess.run(
                ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=HERE
            ).stdout.strip()
            or "unknown"
        )
    except OSError:
        return "unknown"


def write_results(report, folder, name):
    """Writes `report` as folder/name atomically: a reader sees the old file or the whole new one."""
    path = os.path.join(folder, name)
    with open(path + ".part", "w") as f:
        json.dump(report, f, indent=1)
    os.replace(path + ".part", path)


def meminfo_bytes(field):
    """A /proc/meminfo field (MemTotal, MemAvailable) in bytes."""
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    raise KeyError(field)


# The vector extensions a results file lists, named as in /proc/cpuinfo's flags.
VECTOR_FLAGS = (
    "sse4_1",
    "sse4_2",
    "avx",
    "avx2",
    "fma",
    "bmi2",
    "f16c",
    "avx512f",
    "avx512cd",
    "avx512bw",
    "avx512dq",
    "avx512vl",
    "avx512_vnni",
    "avx512_bf16",
    "avx512_fp16",
)


def cpu_info():
    """The first CPU's fields of /proc/cpuinfo (name: value), {} where there is none."""
    fields = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if not line.strip():
                    break
                name, _, value = line.partition(":")
                fields[name.strip()] = value.strip()
    except OSError:
        pass
    return fields


def cpu_model():
    return cpu_info().get("model name") or platform.processor() or platform.machine()


def machine():
    """What a timing depends on: the CPU (model, vendor, family/model/stepping, vector extensions),
    the cores this process may use and the memory."""
    info = cpu_info()

    def number(name):
        return int(info[name]) if info.get(name, "").isdigit() else None

    flags = set(info.get("flags", "").split())
    return {
        "cpu": cpu_model(),
        "vendor": info.get("vendor_id"),
        "family": number("cpu family"),
        "model": number("model"),
        "stepping": number("stepping"),
        "vector_flags": [f for f in VECTOR_FLAGS if f in flags],
        "cores": os.cpu_count(),
        "usable_cores": len(os.sched_getaffinity(0)),
        "mem_total_bytes": meminfo_bytes("MemTotal"),
    }


def build():
    """The sparsegrid build being measured: compiler, build type, kernel flags (sparsegrid.build_info)."""
    import sparsegrid

    return sparsegrid.build_info()


def header(benchmark, mode):
    return {
        "benchmark": benchmark,
        "mode": mode,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "commit": commit(),
        "machine": machine(),
        "build": build(),
    }


def check_header(data, benchmark):
    """A results file's header (header() of `benchmark`) says what ran where: the CPU, its vector
    extensions and the build. The start of every benchmark's check_results."""
    assert data["benchmark"] == benchmark, f"benchmark {data['benchmark']!r}, not {benchmark!r}"
    assert data["mode"] in ("standard", "full", "tiny") and data["commit"], "mode, commit"
    m = data["machine"]
    assert m["cpu"] and "model name" not in m["cpu"], "machine.cpu"
    assert m["cores"] >= m["usable_cores"] >= 1, "machine.cores, usable_cores"
    for field in ("family", "model", "stepping"):
        assert isinstance(m[field], int) and m[field] >= 0, f"machine.{field}"
    assert m["vendor"] and isinstance(m["vector_flags"], list), "machine.vendor, vector_flags"
    assert set(m["vector_flags"]) <= set(VECTOR_FLAGS), "machine.vector_flags"
    b = data["build"]
    assert b["compiler"]["id"] and b["compiler"]["version"][0].isdigit() and b["build_type"], "build.compiler"
    assert b["arch"] in ("auto", "x86-64-v3", "native", "none"), "build.arch"
    assert set(b["arch_flags"]) <= set(b["kernel_flags"]) and isinstance(b["sanitize"], bool), "build.arch_flags"
    assert len(b["arch_flags"]) <= 1 and all(f.startswith("-march=") for f in b["arch_flags"]), "build.arch_flags"


def cpu_snapshot():
    """(wall, machine-wide busy CPU seconds, CPU seconds of this process and its reaped children)."""
    with open("/proc/stat") as f:
        fields = [int(v) for v in f.readline().split()[1:]]
    idle = fields[3] + fields[4]  # idle + iowait
    busy = (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")
    t = os.times()
    return time.perf_counter(), busy, t.user + t.system + t.children_user + t.children_system


def other_cpu_share(start):
    """The share of the machine's CPU time that other processes used since `start` (a cpu_snapshot):
    near 0 on a quiet machine; on a shared one it says how pessimistic the run's times are."""
    wall0, busy0, own0 = start
    wall1, busy1, own1 = cpu_snapshot()
    others = max(0.0, (busy1 - busy0) - (own1 - own0))
    return others / max(1e-9, (wall1 - wall0) * (os.cpu_count() or 1))


def status_bytes(field):
    """A /proc/self/status memory field (VmRSS, VmHWM) in bytes."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    raise KeyError(field)


def reset_peak_rss():
    """Restarts the peak-RSS counter (VmHWM) from the current RSS, so the next phase's peak is its own."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def median_seconds(work, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times), times


def image_errors(image, reference):
    """Max abs and RMS difference of two (H, W, 3) uint8 images in 0..255, and PSNR in dB."""
    diff = image.astype(np.float64) - reference.astype(np.float64)
    rms = float(np.sqrt(np.mean(diff**2)))
    # A bit-identical pair has no finite PSNR: JSON gets a large finite stand-in, flagged.
    psnr = 20.0 * math.log10(255.0 / rms) if rms > 0 else 999.0
    return {"max_abs": float(np.abs(diff).max()), "rms": rms, "psnr_db": psnr, "identical": rms == 0}


CORE_FOLDERS = ("Filters/Core", "Rendering/Core")
BENCH_FLAGS = ["-O3", "-DNDEBUG", "-std=c++17", "-fopenmp-simd", "-march=native", "-pthread"]


def cores_of(commit, folder):
    """Filters/Core and Rendering/Core of `commit`, extracted into `folder` (made here)."""
    os.makedirs(folder)
    archive = subprocess.run(
        ["git", "-C", ROOT, "archive", commit, *CORE_FOLDERS], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", folder], input=archive, check=True)
    return folder


def compile_against_cores(sources, main, out, extra_includes=()):
    """The program `main` linked against the cores of the tree `sources` (every .cxx of
    CORE_FOLDERS), all with BENCH_FLAGS, as out/<main's name>. A core object is kept in
    SPARSEGRID_BUILD_DIR/bench_objects under a hash of the flags, its source and the cores' headers,
    so a tree compiled once (this one, or an old commit's) is not compiled again by the next
    benchmark or run. `extra_includes` (folders of `sources`) are for `main` only."""
    folders = [os.path.join(sources, f) for f in CORE_FOLDERS]
    includes = ["-I" + f for f in folders]
    headers = hashlib.sha256(" ".join(BENCH_FLAGS).encode())
    for folder in folders:
        for name in sorted(os.listdir(folder)):
            if name.endswith(".h"):
                with open(os.path.join(folder, name), "rb") as f:
                    headers.update(name.encode() + b"\0" + f.read())
    cache = os.path.join(os.environ.get("SPARSEGRID_BUILD_DIR") or out, "bench_objects")
    os.makedirs(cache, exist_ok=True)
    objects, jobs = [], []
    for folder in folders:
        for name in sorted(f for f in os.listdir(folder) if f.endswith(".cxx")):
            source = os.path.join(folder, name)
            key = headers.copy()
            with open(source, "rb") as f:
                key.update(f.read())
            obj = os.path.join(cache, f"{name[:-4]}-{key.hexdigest()[:20]}.o")
            objects.append(obj)
            if os.path.exists(obj):
                continue
            # Written under a name of its own, then renamed: a concurrent run sees all or nothing.
            part = f"{obj}.{os.getpid()}.part"
            jobs.append((subprocess.Popen(["g++", *BENCH_FLAGS, *includes, "-c", source, "-o", part]), part, obj))
            while len(jobs) >= max(1, len(os.sched_getaffinity(0))):
                finish_compile(*jobs.pop(0), sources)
    for job in jobs:
        finish_compile(*job, sources)
    binary = os.path.join(out, os.path.splitext(os.path.basename(main))[0])
    more = ["-I" + os.path.join(sources, p) for p in extra_includes]
    subprocess.run(["g++", *BENCH_FLAGS, *includes, *more, main, *objects, "-o", binary], check=True)
    return binary


def finish_compile(job, part, obj, sources):
    if job.wait() != 0:
        raise RuntimeError(f"compiling the cores of {sources} failed")
    os.replace(part, obj)


def run_case(script, case, timeout=1800, env=None):
    """Runs `script --case JSON` in a child process (environment `env`, default this one's) and
    returns the dict it prints after CASE_MARK."""
    command = [sys.executable, script, "--case", json.dumps(case)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)
    for line in result.stdout.splitlines():
        if line.startswith(CASE_MARK):
            return json.loads(line[len(CASE_MARK) :])
    raise RuntimeError(
        f"case {case} failed (exit {result.returncode}):\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    )


def emit_case(result):
    print(CASE_MARK + json.dumps(result), flush=True)


def finite(value):
    if isinstance(value, dict):
        return all(finite(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(finite(v) for v in value)
    if isinstance(value, float):
        return math.isfinite(value)
    return True


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def parse_mode(description, full_help, argv=None, child_cases=False, options=None):
    """The benchmarks' shared command line: the standard sizes by default, --full for the larger
    sizes (`full_help` says which), --tiny for tiny sizes that only check the machinery (the tests);
    --out DIR. `options(parser)` adds a benchmark's own options. With child_cases, a hidden
    --case JSON runs one measured case in a child process.
    Returns (args, mode) with mode one of "standard", "full", "tiny"."""
    import argparse

    parser = argparse.ArgumentParser(description=description)
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--full", action="store_true", help=full_help)
    group.add_argument("--tiny", action="store_true", help="tiny sizes, to check the machinery (not a measurement)")
    parser.add_argument("--out", default=RESULTS, help="results folder (default: %(default)s)")
    if child_cases:
        parser.add_argument("--case", help=argparse.SUPPRESS)
    if options:
        options(parser)
    args = parser.parse_args(argv)
    return args, "full" if args.full else "tiny" if args.tiny else "standard"
