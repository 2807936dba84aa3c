"""Faults and limits (issue #9): a rank killed mid-render, SIGINT/SIGTERM during sgrender.py and
pvsgrender.py, a writer killed mid-write, a client killed during a progressive render, and the
parameters the scripts and the Python API refuse.

Every fault is injected at a point the test has observed (a preview on disk, a temporary file
growing, the server's CPU time rising), never after a fixed sleep; every wait is bounded. Timings
are printed (pytest -s shows them)."""
# ctest labels: rendering paraview mpi
import importlib.util
import os
import signal
import socket
import struct
import subprocess
import time
import zlib

import numpy as np
import pytest

import sparsegrid
from conftest import MPI_ENV, VTKErrors, show_galaxy_script

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SGRENDER = os.path.join(ROOT, "Python", "scripts", "sgrender.py")
PVSGRENDER = os.path.join(ROOT, "Python", "scripts", "pvsgrender.py")
PYTHON = "/usr/bin/python3"  # the interpreter the README runs sgrender.py with
# About 13 s on 2 ranks of this 2-core machine, the 1 % preview after well under a second of rays:
# a fault injected after the preview lands mid-render.
LONG_RENDER = ["--scene", "galaxy", "--level", "11", "--size", "640", "480", "--threads", "1",
               "--previews", "1"]
PREVIEW = "g_preview_1.png"
ENDS_WITHIN = 60  # seconds a faulted job may take to end by itself


# ---------------------------------------------------------------------------------------------
# Helpers: processes, /proc, polling, PNG validation

class Job:
    """A process (group) whose output goes to a file, so that no pipe can fill and block it."""

    def __init__(self, command, log):
        self.log = log
        with open(log, "w") as sink:
            self.process = subprocess.Popen(command, stdout=sink, stderr=subprocess.STDOUT,
                                            stdin=subprocess.DEVNULL, env=MPI_ENV, start_new_session=True)
        self.pid = self.process.pid

    def output(self):
        with open(self.log, errors="replace") as f:
            return f.read()

    def done(self):
        return self.process.poll() is not None

    def wait(self, timeout, what):
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{what}: still running after {timeout} s (hang)\n{self.output()[-4000:]}")

    def check_started(self, what):
        """Fails when the job has already ended."""
        if self.done():
            raise AssertionError(f"{what} ended early (status {self.process.returncode}):\n"
                                 f"{self.output()[-4000:]}")

    def stop(self):
        if not self.done():
            try:
                os.killpg(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait(timeout=30)


@pytest.fixture
def jobs():
    """Starts Jobs and kills whatever of them is left at the end, pass or fail."""
    started = []

    class Jobs:
        @staticmethod
        def start(command, log):
            job = Job(command, log)
            started.append(job)
            return job

    yield Jobs
    for job in started:
        job.stop()


def wait_until(condition, timeout, what, interval=0.02):
    """Polls condition() until it returns something true; fails after `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


def proc_stat(pid):
    """(state, parent pid, CPU seconds) of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return fields[0], int(fields[1]), (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def alive(pid):
    stat = proc_stat(pid)
    return stat is not None and stat[0] not in ("Z", "X")


def processes_with(marker):
    """Pids of live processes whose command line contains `marker`."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                command = f.read().replace(b"\0", b" ").decode(errors="replace")
        except (FileNotFoundError, ProcessLookupError):
            continue
        if marker in command and alive(int(entry)):
            found.append(int(entry))
    return found


def mpi_ranks(launcher, marker, count):
    """{rank: pid} of the `count` processes mpiexec `launcher` started whose command line holds
    `marker` (Open MPI starts local ranks as its own children and sets OMPI_COMM_WORLD_RANK)."""
    ranks = {}
    for pid in processes_with(marker):
        stat = proc_stat(pid)
        if stat is None or stat[1] != launcher:
            continue
        try:
            with open(f"/proc/{pid}/environ", "rb") as f:
                environment = dict(item.split(b"=", 1) for item in f.read().split(b"\0") if b"=" in item)
        except (FileNotFoundError, ProcessLookupError):
            continue
        if b"OMPI_COMM_WORLD_RANK" in environment:
            ranks[int(environment[b"OMPI_COMM_WORLD_RANK"])] = pid
    return ranks if len(ranks) == count else None


def png_is_complete(path):
    """An independent check that a PNG is whole: signature, every chunk's CRC, IHDR first, IEND
    last with nothing after it, and image data that inflates to exactly the rows IHDR announces."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    position, header, compressed = 8, None, b""
    while position + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        crc = data[position + 8 + length:position + 12 + length]
        if len(body) != length or len(crc) != 4 or zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
            return False
        position += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            compressed += body
        elif kind == b"IEND":
            if header is None or position != len(data) or header[2] != 8 or header[6] != 0:
                return False
            width, height, _, color_type = header[:4]
            channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
            try:
                return len(zlib.decompress(compressed)) == height * (1 + width * channels)
            except zlib.error:
                return False
    return False


def free_port():
    with socket.socket() as probe:
        probe.bind(("localhost", 0))
        return probe.getsockname()[1]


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
    wait_until(lambda: (out_dir / PREVIEW).exists() or job.done(), 240,
               f"the first preview of {program}")
    job.check_started(program)
    return job, out_dir


def assert_only_the_complete_preview(out_dir, output):
    """After a fault: the preview written before it, whole; no final image, statistics or temporary."""
    assert sorted(os.listdir(out_dir)) == [PREVIEW], output[-4000:]
    assert png_is_complete(out_dir / PREVIEW)


# ---------------------------------------------------------------------------------------------
# The output helpers themselves

def test_png_check_rejects_truncated_and_corrupted_files(tmp_path):
    """The PNG check above must be able to fail, or the fault tests prove nothing."""
    from sparsegrid.rendering import write_png
    pixels = np.random.default_rng(3).integers(0, 255, (30, 40, 3), dtype=np.uint8)
    path = tmp_path / "a.png"
    write_png(pixels, str(path))
    assert png_is_complete(path)
    data = path.read_bytes()
    for damaged in (data[:-1], data[:len(data) // 2], data[:-12], data + b"x",
                    data[:40] + bytes([data[40] ^ 1]) + data[41:]):
        path.write_bytes(damaged)
        assert not png_is_complete(path)


def test_write_png_is_atomic_and_leaves_nothing_on_failure(tmp_path):
    from sparsegrid.rendering import write_png
    pixels = np.zeros((8, 8, 3), dtype=np.uint8)
    target = tmp_path / "img.png"
    target.write_bytes(b"previous")
    write_png(pixels, str(target))
    assert png_is_complete(target) and sorted(os.listdir(tmp_path)) == ["img.png"]
    with pytest.raises(OSError, match="cannot write the PNG image"):
        write_png(pixels, str(tmp_path / "missing" / "img.png"))
    assert sorted(os.listdir(tmp_path)) == ["img.png"]


SLOW_WRITER = """
import sys, time
from sparsegrid._outputs import atomic_output, run_main

def main():
    with atomic_output(sys.argv[1]) as temp:
        with open(temp, "wb") as f:
            f.write(b"new" * 1000)
            f.flush()
            print("WRITING", flush=True)
            # A writer much slower than any real one, so that the signal lands inside the write.
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                f.write(b"x" * 4096)
                f.flush()
                time.sleep(0.01)
    print("FINISHED", flush=True)
    return 0

sys.exit(run_main("slow-writer", main))
"""


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_an_atomic_write_keeps_the_previous_file(tmp_path, signum):
    target = tmp_path / "out.txt"
    target.write_bytes(b"previous complete file")
    writer = subprocess.Popen([PYTHON, "-c", SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=MPI_ENV)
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
# Fault: SIGINT / SIGTERM during sgrender.py and pvsgrender.py

SIGNAL_CASES = [
    # (program, ranks (0: no mpiexec), who gets the signal, signal)
    ("sgrender", 0, "process", signal.SIGINT),
    ("sgrender", 0, "process", signal.SIGTERM),
    ("sgrender", 2, "mpiexec", signal.SIGINT),
    ("sgrender", 2, "mpiexec", signal.SIGTERM),
    ("sgrender", 2, "rank 0", signal.SIGTERM),
    ("pvsgrender", 0, "process", signal.SIGINT),
    ("pvsgrender", 0, "process", signal.SIGTERM),
    ("pvsgrender", 2, "mpiexec", signal.SIGTERM),
]


@pytest.mark.parametrize("program,ranks,target,signum", SIGNAL_CASES,
                         ids=[f"{p}-n{n}-{t.replace(' ', '')}-{s.name}" for p, n, t, s in SIGNAL_CASES])
def test_signal_mid_render_leaves_no_partial_output(tmp_path, jobs, program, ranks, target, signum):
    job, out_dir = start_long_render(jobs, tmp_path, program, ranks)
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
        # Within a pass or two (about a second each), not at the end of the render.
        assert elapsed < 8, elapsed
    assert_only_the_complete_preview(out_dir, output)
    wait_until(lambda: not processes_with(str(out_dir)), 10, "no process of the run left")
    print(f"\n{program} on {ranks or 'no'} mpiexec ranks, {signum.name} to {target}: "
          f"exit {status} after {elapsed:.2f} s")


def test_pass_planner_aims_at_one_second_passes():
    planner = load_sgrender().PassPlanner()
    assert planner.next(10 ** 6) == 4096 and planner.next(100) == 100
    planner.measured(4096, 0.1)    # fast: at most doubles
    assert planner.chunk == 8192
    planner.measured(100, 0.001)   # a short last pass says nothing about the speed
    assert planner.chunk == 8192
    planner.measured(8192, 1.6)    # slow: shrinks towards one second
    assert planner.chunk == 5120
    for _ in range(10):
        planner.measured(planner.chunk, 100.0)
    assert planner.chunk == 1024   # never below


def test_short_passes_do_not_change_the_image(tmp_path):
    """sgrender.py renders in short passes (so signals are handled promptly); its final image must
    equal a single-pass render of the same scene, bit for bit."""
    import json

    from sparsegrid.rendering import Scene
    from test_rendering import read_png
    size = (150, 100)
    command = [PYTHON, SGRENDER, "--scene", "galaxy", "--level", "6", "--size", *map(str, size),
               "--threads", "1", "--out", str(tmp_path / "g"), "--stats", str(tmp_path / "g.json")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    assert json.loads((tmp_path / "g.json").read_text())["passes"] >= 2
    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName("galaxy")
    source.SetLevel(6)
    source.Update()
    scene = Scene(source.GetOutputPort(), source.GetOutput(), size, "dvr")
    scene.mapper.SetNumberOfThreads(1)
    scene.mapper.SetRaysPerPass(0)  # everything in one pass
    scene.window.Render()
    single = scene.screenshot()
    chunked = read_png(tmp_path / "g_final.png").reshape(size[1], size[0], 3)[::-1]
    assert np.array_equal(single, chunked)


# ---------------------------------------------------------------------------------------------
# Fault: a writer killed with SIGKILL mid-write

BIG_WRITER = """
import sys
import numpy as np
import sparsegrid
path, way = sys.argv[1], sys.argv[2]
level = 16  # 7 929 855 coefficients: a 63 MB file
grid = sparsegrid.SparseGrid.from_surpluses(level, np.random.default_rng(5).standard_normal(sparsegrid.point_count(level)))
if way == "vtk":
    writer = sparsegrid.vtkSparseGridWriter()
    writer.SetInputData(sparsegrid.to_image(grid))
    writer.SetFileName(path)
    write = writer.Write
else:
    write = lambda: grid.save(path)
print("READY", flush=True)
sys.stdin.readline()
write()
print("SAVED", flush=True)
"""


@pytest.mark.parametrize("way", ["python", "vtk"])
def test_writer_killed_mid_write_leaves_the_previous_file_intact(tmp_path, way):
    target = tmp_path / "field.sgrid"
    old_grid = sparsegrid.scene("galaxy", 6)
    old_grid.save(str(target))
    old_bytes = target.read_bytes()
    writer = subprocess.Popen([PYTHON, "-c", BIG_WRITER, str(target), way], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, env=MPI_ENV)
    try:
        assert writer.stdout.readline() == "READY\n"
        writer.stdin.write("go\n")
        writer.stdin.flush()

        def growing_temporary():
            # sgFormat.cxx writes to <target>.tmp.<pid>.XXXXXX and renames it when complete.
            for name in os.listdir(tmp_path):
                if name.startswith("field.sgrid.tmp.") and os.path.getsize(tmp_path / name) > 0:
                    return name
            assert writer.poll() is None, "the writer finished before it could be killed"
            return None

        temporary = wait_until(growing_temporary, 60, "the writer's temporary file", interval=0)
        writer.kill()
        writer.wait(timeout=30)
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.wait()
    assert writer.returncode == -signal.SIGKILL
    # Killed mid-write: the temporary holds less than the new coefficients.
    full_coefficient_bytes = 8 * sparsegrid.point_count(16)
    assert os.path.getsize(tmp_path / temporary) < full_coefficient_bytes
    # The previous file is intact, bit for bit, and loads.
    assert target.read_bytes() == old_bytes
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == old_grid.surpluses.tobytes()
    # The dead writer's temporary stays until the next write (nothing runs at SIGKILL); it names
    # its writer's process, so the next write removes it, and the reader never looks at it.
    assert temporary.startswith(f"field.sgrid.tmp.{writer.pid}.")
    assert sorted(os.listdir(tmp_path)) == sorted(["field.sgrid", temporary])
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == old_grid.surpluses.tobytes()
    new_grid = sparsegrid.scene("orbital", 5)
    new_grid.save(str(target))
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == new_grid.surpluses.tobytes()
    assert os.listdir(tmp_path) == ["field.sgrid"]


# ---------------------------------------------------------------------------------------------
# Fault: the client disconnects (SIGKILL) during a progressive render

PROGRESSIVE_CLIENT = """
import sys
from paraview.simple import *
Connect("localhost", int(sys.argv[1]))
""" + show_galaxy_script(11, (640, 480)) + """
rep.SparseGridSampleDistance = 0.004
rep.SparseGridRaysPerPass = 20000  # a pass of a few seconds on the server
for k in range(100):
    Render(view)
    print("PASS", k, flush=True)
"""

SECOND_CLIENT = """
import sys
from paraview.simple import *
Connect("localhost", int(sys.argv[1]))
""" + show_galaxy_script(6, (120, 90)) + """
rep.SparseGridColorByRank = 1
rep.SparseGridRaysPerPass = 2000
for _ in range(3):
    Render(view)
SaveScreenshot(sys.argv[2], view, ImageResolution=[120, 90])
print("SAVED", flush=True)
"""


def start_server(jobs, directory, port, name):
    server = jobs.start(["mpiexec", "-n", "2", "pvserver", f"--server-port={port}"], directory / f"{name}.log")
    wait_until(lambda: "Accepting connection" in server.output() or server.done(), 120,
               f"{name} to listen")
    server.check_started(name)
    return server


def test_client_killed_mid_render_leaves_a_clean_server(tmp_path, jobs):
    from test_rendering import read_png

    port = free_port()
    server = start_server(jobs, tmp_path, port, "server")
    (tmp_path / "client.py").write_text(PROGRESSIVE_CLIENT)
    client = jobs.start(["pvpython", str(tmp_path / "client.py"), str(port)], tmp_path / "client.log")
    wait_until(lambda: "PASS 0" in client.output() or client.done(), 180, "the client's first pass")
    if client.done():
        raise AssertionError(client.output()[-4000:] + "\nserver:\n" + server.output()[-4000:])
    ranks = wait_until(lambda: mpi_ranks(server.pid, "pvserver", 2), 30, "both server ranks")
    # Kill the client while the server casts the rays of a later pass: rank 0 burns CPU.
    busy_from = proc_stat(ranks[0])[2]
    wait_until(lambda: (proc_stat(ranks[0]) or (0, 0, busy_from + 1))[2] > busy_from + 0.3, 60,
               "the server to render the next pass")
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
    print(f"\nclient SIGKILLed during pass {passes} of a progressive render: pvserver (2 ranks) "
          f"exited {status} after {elapsed:.2f} s")

    # Nothing of it is left: a new server listens on the same port at once and renders right.
    again = start_server(jobs, tmp_path, port, "server-again")
    (tmp_path / "second.py").write_text(SECOND_CLIENT)
    shot = tmp_path / "second.png"
    second = jobs.start(["pvpython", str(tmp_path / "second.py"), str(port), str(shot)],
                        tmp_path / "second.log")
    second_status = second.wait(240, "the second client")
    assert second_status == 0, second.output()[-4000:] + "\nserver:\n" + again.output()[-4000:]
    assert again.wait(ENDS_WITHIN, "pvserver after a clean disconnect") == 0
    pixels = read_png(shot).astype(int)
    rank0 = (pixels[:, 0] > pixels[:, 2] + 60).sum()  # rank 0 is drawn red, rank 1 blue
    rank1 = (pixels[:, 2] > pixels[:, 0] + 60).sum()
    assert rank0 > 100 and rank1 > 100, (rank0, rank1)


# ---------------------------------------------------------------------------------------------
# Limits: what the scripts and the Python API refuse, before allocating

def load_sgrender():
    spec = importlib.util.spec_from_file_location("sgrender", SGRENDER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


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
    sgrender = load_sgrender()
    with pytest.raises(SystemExit) as refused:
        sgrender.parse(arguments)
    assert refused.value.code == 2
    assert message in capsys.readouterr().err


def test_sgrender_accepts_the_edge_values(tmp_path):
    sgrender = load_sgrender()
    out = str(tmp_path / "x")
    for arguments in (["--level", "1"], ["--level", "30"], ["--size", "1", "1"], ["--size", "16384", "16384"],
                      ["--threads", "0"], ["--threads", "1024"], ["--step", "0"], ["--epsilon", "0.5"],
                      ["--previews", ",".join(f"{0.5 + 0.5 * k:g}" for k in range(100))],
                      ["--file", "any.sgrid", "--level", "99"]):  # --level is a scene's, not a file's
        sgrender.parse(arguments + ["--out", out])


def test_bad_parameters_end_every_entry_point_with_a_message(tmp_path):
    """The same checks end sgrender.py under mpiexec and pvsgrender.py in pvbatch, before any
    rendering, with status 2 and the parameter named; nothing is written."""
    out = str(tmp_path / "x")
    runs = [
        (["mpiexec", "-n", "2", PYTHON, SGRENDER, "--threads", "4096", "--out", out], "--threads must be within"),
        (["pvbatch", PVSGRENDER, "--level", "31", "--out", out], "--level must be within 1..30, got 31"),
        (["pvbatch", PVSGRENDER, "--step", "nan", "--out", out], "--step must be a finite number"),
    ]
    for command, message in runs:
        result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
        assert result.returncode != 0 and message in result.stderr, (command, result.stdout, result.stderr)
        if command[0] == "pvbatch":
            assert result.returncode == 2
    assert os.listdir(tmp_path) == []


MAX_RSS = """
import resource, subprocess, sys
status = subprocess.run(sys.argv[1:]).returncode
print("MAXRSS_KB", resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr)
sys.exit(status)
"""


def test_absurd_level_is_refused_before_allocating(tmp_path):
    """Level 30 is a valid level whose grid needs terabytes: refused with the bytes it needs,
    quickly and without the memory (the child's peak RSS stays small)."""
    start = time.monotonic()
    result = subprocess.run([PYTHON, "-c", MAX_RSS, PYTHON, SGRENDER, "--scene", "galaxy", "--level", "30",
                             "--out", str(tmp_path / "x")], capture_output=True, text=True, timeout=120,
                            env=MPI_ENV)
    elapsed = time.monotonic() - start
    assert result.returncode == 1, result.stderr
    assert "a level 30 boundary sparse grid (667867414529 coefficients) needs" in result.stderr
    assert "(5342939316232 bytes) but only" in result.stderr
    assert "sgrender: cannot load the sparse grid (galaxy)" in result.stderr
    peak_kb = int(result.stderr.split("MAXRSS_KB")[1].split()[0])
    assert peak_kb < 1_000_000, peak_kb
    assert elapsed < 60
    assert os.listdir(tmp_path) == []
    print(f"\n--level 30 refused in {elapsed:.2f} s, peak RSS {peak_kb / 1024:.0f} MB")


def test_python_api_limits():
    with pytest.raises(MemoryError, match=r"needs .* bytes\) but only .* available"):
        sparsegrid.scene("galaxy", 30)
    for level in (0, 31):
        with pytest.raises(ValueError, match=f"level {level} is outside \\[1, 30\\]"):
            sparsegrid.SparseGrid.from_function(level, lambda p: p[:, 0])
        with pytest.raises(ValueError, match=f"level {level} is outside"):
            sparsegrid.point_count(level)
    grid = sparsegrid.scene("galaxy", 5)
    with pytest.raises(ValueError, match="eps must be >= 0"):
        grid.evaluate(np.zeros((2, 3)), eps=-1)
    with pytest.raises(ValueError, match=r"points must be an \(N, 3\) array"):
        grid.evaluate(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="outside 1..2\\^20 per side"):
        sparsegrid.pixel_order(2 ** 21, 1)
    with pytest.raises(ValueError, match="outside 1..2\\^20 per side"):
        sparsegrid.pixel_order(0, 5)
    with pytest.raises(ValueError, match="number of ranks or threads must be in 1..1048576, got 0"):
        sparsegrid.rank_pixels(10, 10, 0, 0, "default")
    with pytest.raises(IndexError, match="part 5 outside 0..1"):
        sparsegrid.rank_pixels(10, 10, 2, 5, "default")
    with pytest.raises(ValueError, match="a level 5 grid has"):
        sparsegrid.SparseGrid.from_surpluses(5, np.zeros(7))
    for threads in (-1, 10 ** 6):
        with pytest.raises(ValueError, match=f"thread count must be within 0 .*got {threads}"):
            grid.evaluate(np.zeros((2, 3)), threads=threads)


def test_probe_refuses_a_huge_request_before_allocating():
    from vtkmodules.vtkCommonDataModel import vtkImageData
    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName("galaxy")
    source.SetLevel(5)
    points = vtkImageData()
    points.SetDimensions(2000, 2000, 2000)  # 8e9 points, never allocated
    probe = sparsegrid.vtkSparseGridProbe()
    probe.SetInputData(points)
    probe.SetSourceConnection(source.GetOutputPort())
    errors = VTKErrors(probe)
    probe.Update()
    assert "Probing 8000000000 points needs 264000 MB, above the MemoryLimit of 4096 MB" in errors.text()
    assert probe.GetOutput().GetNumberOfPoints() == 0


# ---------------------------------------------------------------------------------------------
# Limits in the mapper: a failure on one rank stops every rank (no hang in a collective)
# ---------------------------------------------------------------------------------------------

MAPPER_ON_RANKS = r"""
from mpi4py import MPI
from vtkmodules.vtkParallelMPI import vtkMPIController
import sparsegrid
from sparsegrid.rendering import Scene
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
controller = vtkMPIController()
controller.Initialize()
source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("marschner-lobb")
source.SetLevel(5)
source.Update()
scene = Scene(source.GetOutputPort(), source.GetOutput(), (200, 150), "dvr", controller=controller)
messages = []
@calldata_type(VTK_STRING)
def collect(_obj, _event, message):
    messages.append(message)
scene.mapper.AddObserver("ErrorEvent", collect)
scene.window.Render()
scene.window.Render()
text = " | ".join(m.replace("\n", " ") for m in messages)
print(f"RANK {controller.GetLocalProcessId()} ERRORS {len(messages)}: {text}", flush=True)
"""


def test_a_rank_refusing_the_image_buffers_stops_every_rank_without_a_hang(tmp_path):
    script = tmp_path / "mapper_on_ranks.py"
    script.write_text(MAPPER_ON_RANKS)
    # Rank 1 alone may allocate only 1 MB: its source fits, the 200x150 image buffers do not.
    command = ["mpiexec", "-n", "1", PYTHON, str(script), ":",
               "-n", "1", "-x", "SPARSEGRID_MEMORY_LIMIT=1000000", PYTHON, str(script)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = sorted(line for line in result.stdout.splitlines() if line.startswith("RANK"))
    assert len(lines) == 2, result.stdout
    assert lines[0].startswith("RANK 0 ERRORS 2: ") and "another rank could not" in lines[0]
    assert lines[1].startswith("RANK 1 ERRORS 2: ") and "the ray caster's buffers for a 200 x 150 image" in lines[1]
