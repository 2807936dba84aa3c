"""Processes of the tests: MPI's environment, jobs that cannot block on a pipe, several child scripts
in one process, /proc, bounded polling, and pvserver for the duration of a block."""

import contextlib
import json
import os
import random
import signal
import socket
import subprocess
import threading
import time

# Open MPI refuses to run as root without these (CI runs as root); oversubscribe: more ranks than cores.
MPI_ENV = dict(
    os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1"
)


class Job:
    """A process (group) whose output goes to a file, so that no pipe can fill and block it."""

    def __init__(self, command, log):
        self.log = log
        with open(log, "w") as sink:
            self.process = subprocess.Popen(
                command,
                stdout=sink,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                env=MPI_ENV,
                start_new_session=True,
            )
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
            raise AssertionError(f"{what} ended early (status {self.process.returncode}):\n{self.output()[-4000:]}")

    def stop(self):
        if not self.done():
            try:
                os.killpg(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait(timeout=30)


class Jobs:
    """Starts Jobs and stops those still running at the end: what the `jobs` fixture gives."""

    def __init__(self):
        self.started = []

    def start(self, command, log):
        job = Job(command, log)
        self.started.append(job)
        return job

    def stop_all(self):
        for job in self.started:
            job.stop()


ONE_PROCESS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "one_process.py")


def run_scripts(command, scripts, folder, timeout, env=MPI_ENV):
    """Runs the child scripts {name: [script, arg, ...]} one after another in one `command` process
    (["pvpython"], ["pvbatch"]; sgtesting/one_process.py), each as if alone (its own argv, output,
    exit status, ParaView session) in the folder; returns {name: CompletedProcess} as subprocess.run
    would for the script alone. Should the process itself fail, every script's result has its
    status, and its output after the script's own."""
    spec = os.path.join(folder, "scripts.json")
    with open(spec, "w") as f:
        json.dump({name: [str(part) for part in args] for name, args in scripts.items()}, f)
    process = subprocess.run(
        [*command, ONE_PROCESS, spec, str(folder)], capture_output=True, text=True, timeout=timeout, env=env
    )
    results = {}
    for name, args in scripts.items():
        paths = [os.path.join(folder, f"{name}.{kind}") for kind in ("out", "err", "status")]
        out, err, status = (open(p, errors="replace").read() if os.path.exists(p) else "" for p in paths)
        status = int(status) if status and process.returncode == 0 else (process.returncode or 1)
        if process.returncode != 0:
            out, err = out + process.stdout, err + process.stderr
        results[name] = subprocess.CompletedProcess([*command, *map(str, args)], status, out, err)
    return results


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


def free_port():
    """A port no socket uses now, below the kernel's ephemeral range: a port from that range
    (what binding port 0 gives) may become the source port of any new connection (Open MPI's
    ranks open many) as soon as it is released, so a server started on it later could fail to
    bind ("Address already in use")."""
    with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
        ephemeral = int(f.read().split()[0])
    while True:
        port = random.randint(min(20000, ephemeral // 2), ephemeral - 1)
        with socket.socket() as probe:
            try:
                probe.bind(("", port))
                return port
            except OSError:
                continue


@contextlib.contextmanager
def pvserver(ranks, env, launch=None):
    """`mpiexec -n ranks pvserver` on a random port for the duration of the block, yielded once it
    accepts connections (a fixed wait lost the race on a busy machine): yields the port and a
    ServerLog whose text is the server's output so far, all of it once the block has ended.
    `launch(port)`, when given, is the command that starts the servers instead."""
    port = free_port()
    command = launch(port) if launch else ["mpiexec", "-n", str(ranks), "pvserver", f"--server-port={port}"]
    server = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    log = ServerLog()
    reader = threading.Thread(target=log.read, args=(server.stdout,), daemon=True)
    reader.start()
    try:
        deadline = time.monotonic() + 120
        while "Accepting connection" not in log.text and server.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        assert "Accepting connection" in log.text, f"pvserver did not start listening:\n{log.text[-3000:]}"
        yield port, log
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        reader.join(timeout=30)


class ServerLog:
    """A server's output, collected line by line while it runs."""

    def __init__(self):
        self.text = ""

    def read(self, stream):
        for line in stream:
            self.text += line
