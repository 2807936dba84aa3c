"""A render long enough to inject a fault into it after its first preview, and what it must leave
behind: sgrender.py or pvsgrender.py (pvbatch) on 0 (no mpiexec), 1 or more MPI ranks."""

import os
import time

import pytest

from sgtesting.images import png_is_complete
from sgtesting.paths import PVSGRENDER, PYTHON, SGRENDER
from sgtesting.processes import mpi_ranks, processes_with, wait_until

# About 13 s on 2 ranks of this 2-core machine, the 1 % preview after well under a second of rays:
# a fault injected after the preview lands mid-render.
LONG_RENDER = ["--scene", "galaxy", "--level", "11", "--size", "640", "480", "--threads", "1", "--previews", "1"]
PREVIEW = "g_preview_1.png"
ENDS_WITHIN = 60  # seconds a faulted job may take to end by itself


def render_command(program, ranks, out_dir):
    """sgrender.py or pvsgrender.py (pvbatch) on `ranks` MPI ranks (0: no mpiexec at all)."""
    head = [PYTHON, SGRENDER] if program == "sgrender" else ["pvbatch", PVSGRENDER]
    command = head + LONG_RENDER + ["--out", str(out_dir / "g"), "--stats", str(out_dir / "stats.json")]
    return (["mpiexec", "-n", str(ranks)] if ranks else []) + command


def start_long_render(jobs, directory, program, ranks):
    """Starts a long render and returns (job, output directory) once its first preview is on disk."""
    out_dir = directory / "out"
    out_dir.mkdir()
    job = jobs.start(render_command(program, ranks, out_dir), directory / "log")
    wait_until(lambda: (out_dir / PREVIEW).exists() or job.done(), 240, f"the first preview of {program}")
    job.check_started(program)
    return job, out_dir


def assert_only_the_complete_preview(out_dir, output):
    """After a fault: the preview written before it, whole; no final image, statistics or temporary."""
    assert sorted(os.listdir(out_dir)) == [PREVIEW], output[-4000:]
    assert png_is_complete(out_dir / PREVIEW)


def signal_cases(program, cases):
    """pytest parameters (program, ranks, target, signum) of `program` for each case (ranks (0: no
    mpiexec), who gets the signal: "process", "mpiexec" or "rank 0", the signal)."""
    return [
        pytest.param(program, ranks, target, signum, id=f"{program}-n{ranks}-{target.replace(' ', '')}-{signum.name}")
        for ranks, target, signum in cases
    ]


def assert_a_signal_mid_render_leaves_no_partial_output(jobs, directory, program, ranks, target, signum):
    """SIGINT or SIGTERM to a long render after its first preview: it ends with that preview only."""
    job, out_dir = start_long_render(jobs, directory, program, ranks)
    if target == "rank 0":
        pid = wait_until(lambda: mpi_ranks(job.pid, "sgrender.py", 2), 30, "both ranks in /proc")[0]
    else:
        pid = job.pid
    start = time.monotonic()
    os.kill(pid, signum)
    status = job.wait(ENDS_WITHIN, f"{program} after {signum.name}")
    elapsed = time.monotonic() - start
    output = job.output()
    if target == "mpiexec":
        # mpiexec turns the signal into SIGTERM to every rank, then SIGKILL a second later.
        assert status != 0, output[-4000:]
    else:
        # The rank's handler ran (between two short passes): 128 + signal, with a message;
        # mpiexec passes the first failing rank's status on.
        assert status == 128 + signum, output[-4000:]
        assert f"{program}: stopped by {signum.name}" in output
    # Stopped before the end of the render: its first preview only, no final image (no timing
    # threshold: how soon it stopped is printed, not asserted).
    assert_only_the_complete_preview(out_dir, output)
    wait_until(lambda: not processes_with(str(out_dir)), 10, "no process of the run left")
    print(
        f"\n{program} on {ranks or 'no'} mpiexec ranks, {signum.name} to {target}: exit {status} after {elapsed:.2f} s"
    )
