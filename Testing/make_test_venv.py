#!/usr/bin/python3
"""Makes (or repairs) the test venv: Tasmanian 8.3 and SG++ 3.3.1, the independent references of the
tests and benchmarks, and ruff, the Python formatter and linter of the lint test, over the system's
Python packages (ParaView, numpy, matplotlib, mpi4py).

    /usr/bin/python3 Testing/make_test_venv.py VENV

Does nothing when VENV's Tasmanian and SG++ already evaluate a small grid; otherwise installs what
is missing and repairs what pip leaves broken, then checks again (exit 1 with the reason if they
still do not evaluate).

Tasmanian ships as a source distribution whose Python module loads its libraries by the
unversioned names (libtasmaniansparsegrid.so) that its CMake install makes as symlinks. Whether pip
keeps them depends on the machine: with the `wheel` package present (Debian's python3-wheel) pip
builds a wheel, and a wheel cannot hold symlinks, so only libtasmaniansparsegrid.so.8.3.0 arrives.
So the build always goes through a wheel (--use-pep517, the same on every machine and the only
way newer pips know) and the missing names are linked to the versioned files afterwards.
"""

import glob
import os
import re
import subprocess
import sys
import venv

PACKAGES = ["numpy<2", "tasmanian==8.3", "pysgpp==3.3.1", "ruff==0.17.5"]

# Both libraries must really compute, not only import: a broken library path only fails on use.
CHECK = """
import numpy as np, Tasmanian, pysgpp
grid = Tasmanian.makeLocalPolynomialGrid(3, 1, 2, 1, "localp")
grid.loadNeededPoints(np.ones((grid.getNumNeeded(), 1)))
assert abs(grid.evaluate(np.array([0.3, -0.2, 0.5]))[0] - 1.0) < 1e-12
sg = pysgpp.Grid.createLinearGrid(3)
sg.getGenerator().regular(2)
alpha = pysgpp.DataVector(sg.getSize(), 1.0)
assert sg.getSize() == 7 and pysgpp.createOperationEval(sg).eval(alpha, pysgpp.DataVector([0.5] * 3)) == 1.0
import os, subprocess, sys
subprocess.run([os.path.join(os.path.dirname(sys.executable), "ruff"), "--version"], check=True, capture_output=True)
"""


def log(message):
    print(f"[make_test_venv] {message}", file=sys.stderr, flush=True)


def check(python):
    """'' when Tasmanian and SG++ evaluate in this interpreter, else the reason they do not."""
    result = subprocess.run([python, "-c", CHECK], capture_output=True, text=True)
    if result.returncode == 0:
        return ""
    return (result.stderr.strip().splitlines() or [f"exit status {result.returncode}"])[-1]


def tasmanian_libraries(python):
    """The library paths TasmanianConfig.py names, or [] where Tasmanian is not installed."""
    out = subprocess.run(
        [python, "-c", "import TasmanianConfig; print(TasmanianConfig.__file__)"], capture_output=True, text=True
    )
    if out.returncode != 0:
        return []
    with open(out.stdout.strip()) as f:
        return re.findall(r'^__path_lib\w+__\s*=\s*"([^"]+)"', f.read(), flags=re.M)


def repair_tasmanian(python):
    """Links every unversioned library name TasmanianConfig.py loads to its versioned file."""
    for path in tasmanian_libraries(python):
        if os.path.exists(path):
            continue
        versioned = sorted(glob.glob(glob.escape(path) + ".*"), key=len)
        if not versioned:
            raise SystemExit(f"make_test_venv: Tasmanian names {path}, and no {path}.* exists to link it to")
        if os.path.islink(path):  # a dangling link from an earlier install
            os.unlink(path)
        os.symlink(os.path.basename(versioned[-1]), path)
        log(f"linked {path} -> {os.path.basename(versioned[-1])}")


def main(argv):
    if len(argv) != 1:
        raise SystemExit(__doc__.strip().splitlines()[2].strip())
    root = os.path.abspath(argv[0])
    python = os.path.join(root, "bin", "python")
    if os.access(python, os.X_OK) and not check(python):
        return 0
    if not os.access(python, os.X_OK):
        log(f"making the test venv {root}")
        venv.EnvBuilder(system_site_packages=True, with_pip=True).create(root)
    log("installing " + ", ".join(PACKAGES) + " (Tasmanian builds from source, about 2 minutes)")
    # numpy<2 keeps ParaView's compiled Python modules importable inside the venv. No wheel cache:
    # a Tasmanian wheel names the library path of the venv it was built for.
    subprocess.run([python, "-m", "pip", "install", "-q", "--no-cache-dir", "--use-pep517", *PACKAGES], check=True)
    repair_tasmanian(python)
    reason = check(python)
    if reason:
        raise SystemExit(f"make_test_venv: Tasmanian, SG++ or ruff does not work in {root}: {reason}")
    log("Tasmanian and SG++ evaluate, ruff runs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
