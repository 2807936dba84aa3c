"""Output files that are complete or absent: atomic writes and SIGINT/SIGTERM handling for the
rendering scripts (sgrender.py, pvsgrender.py).

Every output is written to a temporary name beside its target and renamed over it (os.replace is
atomic within a directory), so a reader never sees a half-written file under the target's name.
A stopping signal during a write abandons that write and removes its temporary file; outside a
write it exits at once. Files completed before the signal stay: each is whole.
A SIGKILL cannot be handled: it can leave a ``*.part-<pid>*`` file, never a partial target.
"""

import os
import signal
import sys
from contextlib import contextmanager

_writes = 0  # atomic writes in progress (nested writes are allowed)
_program = None  # set by install_signal_handlers


class Stopped(BaseException):
    """Raised inside an atomic write when a stopping signal arrives; BaseException so that
    ordinary `except Exception` blocks do not swallow it."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def temporary_name(path, suffix=""):
    """The temporary name of `path` for this process: same directory (so the rename is atomic),
    the pid keeps concurrent writers apart. `suffix` keeps writers that go by extension happy."""
    return f"{path}.part-{os.getpid()}{suffix}"


@contextmanager
def atomic_output(path, suffix=""):
    """Yields a temporary path to write; on success renames it to `path`, on any error or signal
    removes it and leaves an existing `path` untouched."""
    global _writes
    # Named before anything exists, so cleanup never misses a file however early a signal lands.
    temp = temporary_name(path, suffix)
    _writes += 1
    try:
        yield temp
        if not os.path.isfile(temp):
            raise OSError(f"the writer produced no file for {path}")
        os.replace(temp, path)
    finally:
        _writes -= 1
        try:
            os.unlink(temp)
        except FileNotFoundError:
            pass


def write_text(path, text):
    """Writes a text file atomically."""
    with atomic_output(path) as temp:
        with open(temp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())


def exit_stopped(signum):
    """Reports the signal and ends the process with 128 + signum. os._exit: no MPI_Finalize (it
    would wait for ranks still rendering; mpiexec ends them when it sees this rank gone) and no
    ParaView teardown."""
    name = signal.Signals(signum).name
    print(
        f"{_program or 'sparsegrid'}: stopped by {name}; outputs not yet complete were not written",
        file=sys.stderr,
        flush=True,
    )
    sys.stdout.flush()
    os._exit(128 + signum)


def _handle(signum, _frame):
    if _writes:
        raise Stopped(signum)  # unwinds through atomic_output, which removes the temporary file
    exit_stopped(signum)


def install_signal_handlers(program):
    """SIGINT and SIGTERM end the process with 128 + signum and no partial output."""
    global _program
    _program = program
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, _handle)


def run_main(program, main):
    """Runs main() with the handlers installed; returns its status (a Stopped that escaped a
    write exits with 128 + signum)."""
    install_signal_handlers(program)
    try:
        return main()
    except Stopped as stopped:
        exit_stopped(stopped.signum)
