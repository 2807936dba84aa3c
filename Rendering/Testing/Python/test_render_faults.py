"""Faults and limits of rendering: a rank killed mid-render, SIGINT/SIGTERM during sgrender.py, the
atomic outputs of the scripts, the parameters sgrender.py and the pixel order refuse, and a rank
that cannot allocate the mapper's buffers (pvsgrender.py and pvserver:
ParaViewPlugin/Testing/Python/test_paraview_faults.py).

Every fault is injected at a point the test has observed (a preview on disk, a temporary file
growing), never after a fixed sleep; every wait is bounded. Timings are printed (pytest -s shows
them)."""

# ctest labels: rendering mpi large
import json
import os
import pathlib
import signal
import subprocess
import time

import numpy as np
import pytest

import sparsegrid
from sparsegrid import cli
from sgtesting.images import png_is_complete, read_png
from sgtesting.long_render import (
    ENDS_WITHIN,
    assert_a_signal_mid_render_leaves_no_partial_output,
    assert_only_the_complete_preview,
    signal_cases,
    start_long_render,
)
from sgtesting.paths import PYTHON, SGRENDER
from sgtesting.processes import MPI_ENV, alive, mpi_ranks, wait_until
from sgtesting.rendering import scene_source
from sparsegrid.rendering import Scene, write_png

SCRIPTS = pathlib.Path(__file__).parent / "scripts"


# ---------------------------------------------------------------------------------------------
# The output helpers themselves


def test_png_check_rejects_truncated_and_corrupted_files(tmp_path):
    """The PNG check (sgtesting.images) must be able to fail, or the fault tests prove nothing."""
    pixels = np.random.default_rng(3).integers(0, 255, (30, 40, 3), dtype=np.uint8)
    path = tmp_path / "a.png"
    write_png(pixels, str(path))
    assert png_is_complete(path)
    data = path.read_bytes()
    for damaged in (
        data[:-1],
        data[: len(data) // 2],
        data[:-12],
        data + b"x",
        data[:40] + bytes([data[40] ^ 1]) + data[41:],
    ):
        path.write_bytes(damaged)
        assert not png_is_complete(path)


def test_write_png_is_atomic_and_leaves_nothing_on_failure(tmp_path):
    pixels = np.zeros((8, 8, 3), dtype=np.uint8)
    target = tmp_path / "img.png"
    target.write_bytes(b"previous")
    write_png(pixels, str(target))
    assert png_is_complete(target) and sorted(os.listdir(tmp_path)) == ["img.png"]
    with pytest.raises(OSError, match="cannot write the PNG image"):
        write_png(pixels, str(tmp_path / "missing" / "img.png"))
    assert sorted(os.listdir(tmp_path)) == ["img.png"]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_an_atomic_write_keeps_the_previous_file(tmp_path, signum):
    target = tmp_path / "out.txt"
    target.write_bytes(b"previous complete file")
    writer = subprocess.Popen(
        [PYTHON, str(SCRIPTS / "slow_writer.py"), str(target)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=MPI_ENV,
    )
    try:
        assert writer.stdout.readline() == "WRITING\n"
        temp = f"{target}.part-{writer.pid}"
        assert os.path.getsize(temp) > 0  # the write is under way
        writer.send_signal(signum)
        _, stderr = writer.communicate(timeout=30)
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.wait()
    assert writer.returncode == 128 + signum, stderr
    assert f"slow-writer: stopped by {signal.Signals(signum).name}" in stderr
    assert target.read_bytes() == b"previous complete file"
    assert sorted(os.listdir(tmp_path)) == ["out.txt"]


# ---------------------------------------------------------------------------------------------
# Fault: a rank killed mid-render


@pytest.mark.parametrize("victim", [0, 1])
def test_rank_killed_mid_render_ends_the_job(tmp_path, jobs, victim):
    job, out_dir = start_long_render(jobs, tmp_path, "sgrender", 2)
    ranks = wait_until(lambda: mpi_ranks(job.pid, "sgrender.py", 2), 30, "both ranks in /proc")
    start = time.monotonic()
    os.kill(ranks[victim], signal.SIGKILL)
    status = job.wait(ENDS_WITHIN, "mpiexec after a rank was killed")
    elapsed = time.monotonic() - start
    output = job.output()
    assert status == 128 + signal.SIGKILL, output[-4000:]
    assert f"process rank {victim} with PID" in output and "exited on signal 9 (Killed)" in output
    survivor = ranks[1 - victim]
    wait_until(lambda: not alive(survivor), 10, f"the surviving rank {1 - victim} to end")
    assert_only_the_complete_preview(out_dir, output)
    print(f"\nrank {victim} SIGKILLed mid-render: mpiexec exited {status} after {elapsed:.2f} s")


# ---------------------------------------------------------------------------------------------
# Fault: SIGINT / SIGTERM during sgrender.py


@pytest.mark.parametrize(
    "program,ranks,target,signum",
    signal_cases(
        "sgrender",
        [
            (0, "process", signal.SIGINT),
            (0, "process", signal.SIGTERM),
            (2, "mpiexec", signal.SIGINT),
            (2, "mpiexec", signal.SIGTERM),
            (2, "rank 0", signal.SIGTERM),
        ],
    ),
)
def test_signal_mid_render_leaves_no_partial_output(tmp_path, jobs, program, ranks, target, signum):
    assert_a_signal_mid_render_leaves_no_partial_output(jobs, tmp_path, program, ranks, target, signum)


def test_short_passes_do_not_change_the_image(tmp_path):
    """sgrender.py renders in passes of --pass-time seconds (so signals are handled promptly); its
    final image must equal a single-pass render of the same scene, bit for bit."""
    size = (150, 100)
    command = [
        PYTHON,
        SGRENDER,
        "--scene",
        "galaxy",
        "--level",
        "6",
        "--size",
        *map(str, size),
        "--threads",
        "1",
        "--pass-time",
        "0.01",
        "--out",
        str(tmp_path / "g"),
        "--stats",
        str(tmp_path / "g.json"),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    assert json.loads((tmp_path / "g.json").read_text())["passes"] >= 2
    source = scene_source("galaxy", 6)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), size, "dvr")
    scene.mapper.SetNumberOfThreads(1)
    scene.mapper.SetPassTime(-1)  # everything in one pass
    scene.window.Render()
    single = scene.screenshot()
    chunked = read_png(tmp_path / "g_final.png").reshape(size[1], size[0], 3)[::-1]
    assert np.array_equal(single, chunked)


# ---------------------------------------------------------------------------------------------
# Limits: what sgrender.py, the pixel order and the mapper refuse, before allocating

BAD_ARGUMENTS = [
    (["--level", "0"], "--level must be within 1..30, got 0"),
    (["--level", "31"], "--level must be within 1..30, got 31"),
    (["--size", "0", "10"], "--size must be within 1..16384, got 0 10"),
    (["--size", "10", "16385"], "--size must be within 1..16384, got 10 16385"),
    (["--threads", "-1"], "--threads must be within 0..1024"),
    (["--threads", "1025"], "--threads must be within 0..1024 (0: cores / ranks), got 1025"),
    (["--step", "-0.5"], "--step must be a finite number >= 0, got -0.5"),
    (["--step", "nan"], "--step must be a finite number >= 0, got nan"),
    (["--epsilon", "inf"], "--epsilon must be a finite number >= 0, got inf"),
    (["--pass-time", "0"], "--pass-time must be a finite number of seconds > 0, got 0.0"),
    (["--pass-time", "inf"], "--pass-time must be a finite number of seconds > 0, got inf"),
    (["--previews", "0"], "--previews must be percentages strictly between 0 and 100"),
    (["--previews", "100"], "--previews must be percentages strictly between 0 and 100"),
    (["--previews", "1,x"], "--previews must be comma-separated numbers"),
    (["--previews", ",".join(f"{0.5 + 0.5 * k:g}" for k in range(101))], "--previews takes at most 100"),
    (["--out", "/nonexistent-sgvis-dir/x"], "--out: the directory of '/nonexistent-sgvis-dir/x' does not exist"),
    (["--stats", "/nonexistent-sgvis-dir/s.json"], "--stats: the directory of"),
    (["--mode", "phong"], "argument --mode: invalid choice: 'phong'"),
    (["--selection", "zigzag"], "argument --selection: invalid choice: 'zigzag'"),
    (["--scene", "teapot"], "argument --scene: invalid choice: 'teapot'"),
    (["--scene", "galaxy", "--file", "x.sgrid"], "argument --file: not allowed with argument --scene"),
    (["--mode", "iso", "--iso", "0.5:2"], "--iso: '0.5:2' needs a finite value and an opacity within 0..1"),
    (["--mode", "iso", "--iso", "0.5,x"], "--iso: 'x' is not VALUE:OPACITY"),
    (["--mode", "iso", "--iso", "nan:1"], "--iso: 'nan:1' needs a finite value"),
    (["--iso", "0.5:1"], "--iso needs --mode iso"),
    (["--colormap", "jet"], "argument --colormap: invalid choice: 'jet'"),
    (["--elevation", "inf"], "--elevation must be a finite number of degrees"),
]


@pytest.mark.parametrize("arguments,message", BAD_ARGUMENTS, ids=[" ".join(a)[:40] for a, _ in BAD_ARGUMENTS])
def test_sgrender_refuses_bad_parameters_naming_them(arguments, message, capsys):
    with pytest.raises(SystemExit) as refused:
        cli.parse(arguments)
    assert refused.value.code == 2
    assert message in capsys.readouterr().err


PREVIEWS_100 = [0.5 + 0.5 * k for k in range(100)]
EDGE_VALUES = [
    # (arguments, what parse() makes of them)
    (["--level", "1"], {"level": 1}),
    (["--level", "30"], {"level": 30}),
    (["--size", "1", "1"], {"size": [1, 1]}),
    (["--size", "16384", "16384"], {"size": [16384, 16384]}),
    (["--threads", "0"], {"threads": 0}),
    (["--threads", "1024"], {"threads": 1024}),
    (["--step", "0"], {"step": 0.0}),
    (["--epsilon", "0.5"], {"epsilon": 0.5}),
    (["--previews", ",".join(f"{p:g}" for p in PREVIEWS_100)], {"previews": PREVIEWS_100}),
    # --level is a scene's, not a file's
    (["--file", "any.sgrid", "--level", "99"], {"file": "any.sgrid", "scene": None, "level": 99}),
]


@pytest.mark.parametrize("arguments,parsed", EDGE_VALUES, ids=[" ".join(a)[:40] for a, _ in EDGE_VALUES])
def test_sgrender_accepts_the_edge_values(arguments, parsed, tmp_path):
    args = cli.parse(arguments + ["--out", str(tmp_path / "x")])
    assert {name: getattr(args, name) for name in parsed} == parsed


def test_bad_parameters_end_sgrender_under_mpiexec_with_a_message(tmp_path):
    """The same checks end sgrender.py under mpiexec, before any rendering, with the parameter
    named; nothing is written."""
    command = ["mpiexec", "-n", "2", PYTHON, SGRENDER, "--threads", "4096", "--out", str(tmp_path / "x")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode != 0 and "--threads must be within" in result.stderr, (result.stdout, result.stderr)
    assert os.listdir(tmp_path) == []


def test_sgrender_without_a_display_says_so(tmp_path):
    """VTK's X window aborts the process without a display; sgrender.py names the cause instead."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    command = [PYTHON, SGRENDER, "--level", "4", "--size", "8", "8", "--out", str(tmp_path / "x")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=env)
    assert result.returncode == 1 and "DISPLAY is not set" in result.stderr, (result.stdout, result.stderr)
    assert os.listdir(tmp_path) == []


def test_absurd_level_is_refused_before_allocating(tmp_path):
    """Level 30 is a valid level whose grid needs terabytes: refused with the bytes it needs,
    without the memory (the child's peak RSS stays small)."""
    start = time.monotonic()
    result = subprocess.run(
        [
            PYTHON,
            str(SCRIPTS / "max_rss.py"),
            PYTHON,
            SGRENDER,
            "--scene",
            "galaxy",
            "--level",
            "30",
            "--out",
            str(tmp_path / "x"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        env=MPI_ENV,
    )
    elapsed = time.monotonic() - start
    assert result.returncode == 1, result.stderr
    assert "a level 30 boundary sparse grid (667867414529 coefficients) needs" in result.stderr
    assert "(5342939316232 bytes) but only" in result.stderr
    assert "sgrender: cannot load the sparse grid (galaxy)" in result.stderr
    peak_kb = int(result.stderr.split("MAXRSS_KB")[1].split()[0])
    assert peak_kb < 1_000_000, peak_kb
    assert os.listdir(tmp_path) == []
    print(f"\n--level 30 refused in {elapsed:.2f} s, peak RSS {peak_kb / 1024:.0f} MB")


def test_pixel_order_limits():
    with pytest.raises(ValueError, match="outside 1..2\\^20 per side"):
        sparsegrid.pixel_order(2**21, 1)
    with pytest.raises(ValueError, match="outside 1..2\\^20 per side"):
        sparsegrid.pixel_order(0, 5)
    with pytest.raises(ValueError, match="number of ranks or threads must be in 1..1048576, got 0"):
        sparsegrid.rank_pixels(10, 10, 0, 0, "default")
    with pytest.raises(IndexError, match="part 5 outside 0..1"):
        sparsegrid.rank_pixels(10, 10, 2, 5, "default")


# ---------------------------------------------------------------------------------------------
# Limits in the mapper: a failure on one rank stops every rank (no hang in a collective)


def test_a_rank_refusing_the_image_buffers_stops_every_rank_without_a_hang(tmp_path):
    script = SCRIPTS / "mapper_on_ranks.py"
    # Rank 1 alone may allocate only 1 MB: its source fits, the 200x150 image buffers do not.
    command = [
        "mpiexec",
        "-n",
        "1",
        PYTHON,
        str(script),
        ":",
        "-n",
        "1",
        "-x",
        "SPARSEGRID_MEMORY_LIMIT=1000000",
        PYTHON,
        str(script),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = sorted(line for line in result.stdout.splitlines() if line.startswith("RANK"))
    assert len(lines) == 2, result.stdout
    assert lines[0].startswith("RANK 0 ERRORS 2: ") and "another rank could not" in lines[0]
    assert lines[1].startswith("RANK 1 ERRORS 2: ") and "the ray caster's buffers for a 200 x 150 image" in lines[1]
