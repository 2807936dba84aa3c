"""Runs several child scripts one after another in this interpreter, each as if it ran alone: one
pvpython or pvbatch start-up for independent checks instead of one each (a start-up costs seconds,
a small check a fraction of one).

    pvpython one_process.py SPEC OUT_DIR

SPEC is a JSON file {name: [script, arg, ...]}. Each script runs with its own sys.argv, globals and
sys.path[0] (its folder), in a new ParaView session when paraview.simple is loaded (nothing of an
earlier script's pipeline or views is left), its output (Python's and the C++ code's) in
OUT_DIR/name.out and name.err, its exit status (0, its sys.exit code, or 1 after an uncaught
exception, whose traceback goes to name.err) in name.status. sgtesting.processes.run_scripts runs
it and reads the results."""

import ctypes
import json
import os
import runpy
import sys
import traceback

LIBC = ctypes.CDLL(None)


def flush():
    """Python's streams (pvpython's pass through VTK), then C's (VTK's and ParaView's messages)."""
    sys.stdout.flush()
    sys.stderr.flush()
    LIBC.fflush(None)


def run(script, args, out, err):
    """Runs `script` with `args` as a script of its own, its output going to the files `out` and `err`;
    returns its exit status."""
    flush()
    saved = os.dup(1), os.dup(2)
    with open(out, "wb") as stdout, open(err, "wb") as stderr:
        os.dup2(stdout.fileno(), 1)
        os.dup2(stderr.fileno(), 2)
        path = list(sys.path)
        try:
            sys.argv = [script, *args]
            sys.path.insert(0, os.path.dirname(os.path.abspath(script)))  # as for a script run alone
            runpy.run_path(script, run_name="__main__")
            status = 0
        except SystemExit as end:
            status = end.code if isinstance(end.code, int) else int(end.code is not None)
            if end.code is not None and not isinstance(end.code, int):
                print(end.code, file=sys.stderr)
        except BaseException:
            traceback.print_exc()
            status = 1
        finally:
            sys.path[:] = path
            flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
    return status


def main(spec, out_dir):
    with open(spec) as f:
        scripts = json.load(f)
    for name, (script, *args) in scripts.items():
        if "paraview.simple" in sys.modules:
            sys.modules["paraview.simple"].ResetSession()
        status = run(script, args, os.path.join(out_dir, name + ".out"), os.path.join(out_dir, name + ".err"))
        with open(os.path.join(out_dir, name + ".status"), "w") as f:
            f.write(str(status))


if __name__ == "__main__":
    main(*sys.argv[1:])  # no sys.exit: pvbatch crashes at exit after a SystemExit (ParaView 5.11)
