"""Faults of pvsgrender.py (pvbatch) and pvserver: SIGINT/SIGTERM during a pvbatch render, bad
parameters in pvbatch, and a client killed during a progressive render (sgrender.py and the
mapper: Rendering/Testing/Python/test_render_faults.py).

Every fault is injected at a point the test has observed (a preview on disk, the server's CPU time
rising), never after a fixed sleep; every wait is bounded. Timings are printed (pytest -s shows
them)."""

# ctest labels: paraview mpi large
import os
import pathlib
import signal
import subprocess
import time

import pytest

from sgtesting.images import read_png
from sgtesting.long_render import ENDS_WITHIN, assert_a_signal_mid_render_leaves_no_partial_output, signal_cases
from sgtesting.paths import PVSGRENDER
from sgtesting.processes import MPI_ENV, alive, free_port, mpi_ranks, proc_stat, processes_with, wait_until

SCRIPTS = pathlib.Path(__file__).parent / "scripts"


@pytest.mark.parametrize(
    "program,ranks,target,signum",
    signal_cases(
        "pvsgrender",
        [
            (0, "process", signal.SIGINT),
            (0, "process", signal.SIGTERM),
            (2, "mpiexec", signal.SIGTERM),
        ],
    ),
)
def test_signal_mid_render_leaves_no_partial_output(tmp_path, jobs, program, ranks, target, signum):
    assert_a_signal_mid_render_leaves_no_partial_output(jobs, tmp_path, program, ranks, target, signum)


@pytest.mark.parametrize(
    "arguments,message",
    [
        (["--level", "31"], "--level must be within 1..30, got 31"),
        (["--step", "nan"], "--step must be a finite number"),
    ],
    ids=["level", "step"],
)
def test_bad_parameters_end_pvbatch_with_a_message(arguments, message, tmp_path):
    """sgrender.py's checks end pvsgrender.py in pvbatch, before any rendering, with status 2 and
    the parameter named; nothing is written."""
    result = subprocess.run(
        ["pvbatch", PVSGRENDER, *arguments, "--out", str(tmp_path / "x")],
        capture_output=True,
        text=True,
        timeout=300,
        env=MPI_ENV,
    )
    assert result.returncode == 2 and message in result.stderr, (result.stdout, result.stderr)
    assert os.listdir(tmp_path) == []


# ---------------------------------------------------------------------------------------------
# Fault: the client disconnects (SIGKILL) during a progressive render


def start_server(jobs, directory, port, name):
    server = jobs.start(["mpiexec", "-n", "2", "pvserver", f"--server-port={port}"], directory / f"{name}.log")
    wait_until(lambda: "Accepting connection" in server.output() or server.done(), 120, f"{name} to listen")
    server.check_started(name)
    return server


def test_client_killed_mid_render_leaves_a_clean_server(tmp_path, jobs):
    port = free_port()
    server = start_server(jobs, tmp_path, port, "server")
    client = jobs.start(["pvpython", str(SCRIPTS / "progressive_client.py"), str(port)], tmp_path / "client.log")
    wait_until(lambda: "PASS 0" in client.output() or client.done(), 180, "the client's first pass")
    if client.done():
        raise AssertionError(client.output()[-4000:] + "\nserver:\n" + server.output()[-4000:])
    ranks = wait_until(lambda: mpi_ranks(server.pid, "pvserver", 2), 30, "both server ranks")
    # Kill the client while the server casts the rays of a later pass: rank 0 burns CPU.
    busy_from = proc_stat(ranks[0])[2]
    wait_until(
        lambda: (proc_stat(ranks[0]) or (0, 0, busy_from + 1))[2] > busy_from + 0.3,
        60,
        "the server to render the next pass",
    )
    passes = client.output().count("PASS")
    start = time.monotonic()
    os.killpg(client.pid, signal.SIGKILL)
    client.wait(30, "the killed client")
    status = server.wait(ENDS_WITHIN, "pvserver after its client was killed")
    elapsed = time.monotonic() - start
    output = server.output()
    assert status == 0, output[-4000:]
    assert output.count("Exiting...") == 2  # both ranks left their event loop
    wait_until(lambda: not any(alive(pid) for pid in ranks.values()), 10, "the server ranks to end")
    wait_until(lambda: not processes_with(f"--server-port={port}"), 10, "no pvserver process left")
    print(
        f"\nclient SIGKILLed during pass {passes} of a progressive render: pvserver (2 ranks) "
        f"exited {status} after {elapsed:.2f} s"
    )

    # Nothing of it is left: a new server listens on the same port at once and renders right.
    again = start_server(jobs, tmp_path, port, "server-again")
    shot = tmp_path / "second.png"
    second = jobs.start(["pvpython", str(SCRIPTS / "second_client.py"), str(port), str(shot)], tmp_path / "second.log")
    second_status = second.wait(240, "the second client")
    assert second_status == 0, second.output()[-4000:] + "\nserver:\n" + again.output()[-4000:]
    assert again.wait(ENDS_WITHIN, "pvserver after a clean disconnect") == 0
    pixels = read_png(shot).astype(int)
    rank0 = (pixels[:, 0] > pixels[:, 2] + 60).sum()  # rank 0 is drawn red, rank 1 blue
    rank1 = (pixels[:, 2] > pixels[:, 0] + 60).sum()
    assert rank0 > 100 and rank1 > 100, (rank0, rank1)
