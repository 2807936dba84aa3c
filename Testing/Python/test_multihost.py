"""sgrender.py and pvserver across hosts: test hosts made of network namespaces on one machine
(sgtesting.testhosts), Open MPI over TCP between them, a ParaView client on a host of its own."""

# ctest labels: mpi paraview multihost
import json
import os
import pathlib
import signal
import subprocess
import time

import numpy as np
import pytest

from sgtesting.images import read_png
from sgtesting.long_render import ENDS_WITHIN, LONG_RENDER, PREVIEW
from sgtesting.paths import PARAVIEW_SCRIPTS, PYTHON, SGRENDER
from sgtesting.processes import MPI_ENV, pvserver, wait_until
from sgtesting.testhosts import TestHosts, available

if available() is not None:
    pytest.skip(f"no test hosts: {available()}", allow_module_level=True)

# The client scripts: the four passes and the ranks' colours of test_paraview.py, and one that loses
# its servers.
PASSES_AND_RANKS = os.path.join(PARAVIEW_SCRIPTS, "passes_and_ranks.py")
LOSING_CLIENT = pathlib.Path(__file__).parent / "scripts" / "losing_client.py"


def run(command, env, timeout=180):
    result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=timeout)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return result


def pids_in(hosts, name):
    listed = subprocess.run(["ip", "netns", "pids", hosts.namespaces[name]], capture_output=True, text=True)
    return [int(pid) for pid in listed.stdout.split()]


def command_line(pid):
    try:
        with open(f"/proc/{pid}/cmdline") as f:
            return f.read().replace("\0", " ")
    except OSError:
        return ""


def sgrender(out, *extra):
    return [
        PYTHON,
        SGRENDER,
        "--scene",
        "galaxy",
        "--level",
        "6",
        "--size",
        "90",
        "61",
        "--threads",
        "1",
        "--out",
        str(out),
        "--stats",
        f"{out}.json",
        *extra,
    ]


def test_sgrender_across_hosts_equals_one_rank(tmp_path):
    run(sgrender(tmp_path / "one"), MPI_ENV)
    reference = read_png(tmp_path / "one_final.png")
    with TestHosts(["h1", "h2"]) as hosts:
        for slots in ({"h1": 1, "h2": 1}, {"h1": 2, "h2": 2}):
            out = tmp_path / f"hosts{sum(slots.values())}"
            run(hosts.mpiexec(slots, sgrender(out)), hosts.mpi_env(MPI_ENV))
            stats = json.loads((tmp_path / f"{out.name}.json").read_text())
            assert [r["host"] for r in stats["ranks"]] == [h for h, n in slots.items() for _ in range(n)]
            assert all(r["rays"] > 0 and r["gather_seconds"] > 0 for r in stats["ranks"])
            # Rank 0 alone draws the frame (the gather brings every pixel to it).
            assert stats["ranks"][0]["display_seconds"] > 0
            assert all(r["display_seconds"] == 0 for r in stats["ranks"][1:])
            assert np.array_equal(read_png(f"{out}_final.png"), reference), f"{slots}: differs from one rank"
    assert reference.std() > 5


def test_pvserver_across_hosts_with_a_client_on_a_third(tmp_path):
    """pvserver ranks on h1 and h2, rank 0 listening on h1's test address, the pvpython client on
    its own host: forward and reverse connections both give pvbatch's image bit for bit."""
    run(["pvbatch", PASSES_AND_RANKS, "builtin", str(tmp_path / "batch")], MPI_ENV)
    reference = read_png(tmp_path / "batch_pass3.png")
    with TestHosts(["h1", "h2", "client"]) as hosts:
        env = hosts.mpi_env(MPI_ENV)
        servers = {"h1": 1, "h2": 1}
        launch = lambda port: hosts.mpiexec(servers, ["pvserver", f"--server-port={port}"])  # noqa: E731
        with pvserver(2, env, launch) as (port, log):
            client = hosts.command(
                "client",
                ["pvpython", PASSES_AND_RANKS, f"{hosts.addresses['h1']}:{port}", str(tmp_path / "forward")],
            )
            result = run(client, env, timeout=240)
        assert "CLIENT-RAYS 0 RANKS 2" in result.stdout
        # Reverse: the client listens on its host, the servers connect to it.
        log = tmp_path / "reverse.log"
        with open(log, "w") as sink:
            client = subprocess.Popen(
                hosts.command("client", ["pvpython", PASSES_AND_RANKS, f"rc:{port}", str(tmp_path / "reverse")]),
                stdout=sink,
                stderr=subprocess.STDOUT,
                env=env,
            )
        try:
            wait_until(
                lambda: "Accepting connection" in log.read_text() or client.poll() is not None,
                120,
                "the client to listen",
            )
            server = run(
                hosts.mpiexec(
                    servers,
                    [
                        "pvserver",
                        "--reverse-connection",
                        f"--client-host={hosts.addresses['client']}",
                        f"--server-port={port}",
                    ],
                ),
                env,
                timeout=240,
            )
            status = client.wait(timeout=60)
        finally:
            client.kill()
        output = log.read_text()
        assert status == 0 and "CLIENT-RAYS 0 RANKS 2" in output, output[-3000:]
        assert "Client connected." in server.stdout
    for name in ("forward", "reverse"):
        image = read_png(tmp_path / f"{name}_pass3.png")
        differ = int((image != reference).any(axis=-1).sum())
        assert differ == 0, f"{name} connection: {differ} pixels differ from pvbatch"


@pytest.mark.parametrize("fault", ["link of h2 down", "rank on h1 killed"])
def test_faults_across_hosts_end_every_process(fault, tmp_path):
    """Mid-render, the link to one host goes down or a rank on the other host is killed: mpiexec
    ends with Open MPI's message within ENDS_WITHIN seconds and no process is left on any host."""
    with TestHosts(["h1", "h2"]) as hosts:
        log = tmp_path / "job.log"
        with open(log, "w") as sink:
            job = subprocess.Popen(
                hosts.mpiexec({"h1": 1, "h2": 1}, [PYTHON, SGRENDER, *LONG_RENDER, "--out", str(tmp_path / "g")]),
                stdout=sink,
                stderr=subprocess.STDOUT,
                env=hosts.mpi_env(MPI_ENV),
                start_new_session=True,
            )
        try:
            wait_until(lambda: (tmp_path / PREVIEW).exists() or job.poll() is not None, 120, "the first preview")
            assert job.poll() is None, log.read_text()[-3000:]
            start = time.monotonic()
            if fault == "link of h2 down":
                hosts.link_down("h2")
                expected = "ORTE has lost communication with a remote daemon"
            else:
                rank = [p for p in pids_in(hosts, "h1") if "sgrender.py" in command_line(p)]
                assert len(rank) == 1, [command_line(p) for p in pids_in(hosts, "h1")]
                os.kill(rank[0], signal.SIGKILL)
                expected = "exited on signal 9 (Killed)"
            status = job.wait(timeout=ENDS_WITHIN)
            elapsed = time.monotonic() - start
            wait_until(lambda: not pids_in(hosts, "h1") and not pids_in(hosts, "h2"), 30, "every process to end")
        finally:
            if job.poll() is None:
                os.killpg(job.pid, signal.SIGKILL)
        output = log.read_text()
        assert status != 0 and expected in output, output[-3000:]
        assert not (tmp_path / "g_final.png").exists()
        print(f"\n{fault}: mpiexec exited {status} after {elapsed:.1f} s")


def test_client_reports_lost_servers_and_stays_usable(tmp_path):
    """The link to h2 goes down between two passes of the client's progressive render: both
    server ranks end, the client's next request reports the failure and it goes on with a builtin
    session. (A server lost during a Render() call aborts ParaView 5.11's client in
    vtkSynchronizedRenderers, which no plugin can intercept: see docs/PARAVIEW.md, On a cluster.)"""
    go, log = tmp_path / "go", tmp_path / "client.log"
    with TestHosts(["h1", "h2", "client"]) as hosts:
        env = hosts.mpi_env(MPI_ENV)
        servers = {"h1": 1, "h2": 1}
        launch = lambda port: hosts.mpiexec(servers, ["pvserver", f"--server-port={port}"])  # noqa: E731
        with pvserver(2, env, launch) as (port, _):
            with open(log, "w") as sink:
                client = subprocess.Popen(
                    hosts.command(
                        "client",
                        [
                            "pvpython",
                            str(LOSING_CLIENT),
                            f"{hosts.addresses['h1']}:{port}",
                            str(go),
                            str(tmp_path / "usable.png"),
                        ],
                    ),
                    stdout=sink,
                    stderr=subprocess.STDOUT,
                    env=env,
                )
            try:
                wait_until(lambda: "PAUSED" in log.read_text() or client.poll() is not None, 120, "three passes")
                assert client.poll() is None, log.read_text()[-3000:]
                hosts.link_down("h2")
                wait_until(
                    lambda: not pids_in(hosts, "h1") and not pids_in(hosts, "h2"),
                    ENDS_WITHIN,
                    "every server process to end",
                )
                go.touch()
                status = client.wait(timeout=ENDS_WITHIN)
            finally:
                client.kill()
    output = log.read_text()
    assert status == 0 and "USABLE" in output, output[-3000:]
    assert "Server failed to gather information" in output  # the client's report of the loss
    assert read_png(tmp_path / "usable.png").std() > 5
