#!/usr/bin/python3
"""Makes (or repairs) the test venv: Tasmanian 8.3 and SG++ 3.3.1, the independent references of the
tests and benchmarks, and ruff, the Python formatter and linter of the lint test, over the system's
Python packages (ParaView, numpy, matplotlib, mpi4py).

    /usr/bin/python3 Testing/make_test_venv.py VENV [--wheels DIR]

Does nothing when VENV's Tasmanian and SG++ already evaluate a small grid; otherwise installs what
is missing and repairs what pip leaves broken, then checks again (exit 1 with the reason if they
still do not evaluate).

Tasmanian is built from source once per wheel folder DIR (default: `wheels` beside VENV, so
build/wheels for build/venv), and every venv made with that folder installs the wheel kept there:
test_venv.py's fresh venvs take ./sgvis setup's instead of building Tasmanian again (minutes each).

Tasmanian ships as a source distribution whose Python module loads its libraries by the
unversioned names (libtasmaniansparsegrid.so) that its CMake install makes as symlinks. Whether pip
keeps them depends on the machine: with the `wheel` package present (Debian's python3-wheel) pip
builds a wheel, and a wheel cannot hold symlinks, so only libtasmaniansparsegrid.so.8.3.0 arrives.
So the build always goes through a wheel (--use-pep517, the same on every machine and the only
way newer pips know) and the missing names are linked to the versioned files afterwards.

The wheel also names the venv it was built in (setup.py installs for sys.prefix): TasmanianConfig.py
holds the absolute paths of the libraries that Tasmanian loads, and the libraries' RUNPATH is that
venv's lib/. Installed into another venv, both are pointed at the new one (relocate_tasmanian).
"""

import glob
import os
import re
import subprocess
import sys
import tempfile
import venv

TASMANIAN = "tasmanian==8.3"
PACKAGES = ["numpy<2", "pysgpp==3.3.1", "ruff==0.17.5"]  # and Tasmanian's wheel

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


def tasmanian_wheel(python, wheels):
    """The Tasmanian wheel kept in `wheels` for this interpreter's Python version, built from source
    there first if there is none (the only build of Tasmanian a wheel folder sees)."""
    tag = subprocess.run(
        [python, "-c", "import sys; print(f'cp{sys.version_info[0]}{sys.version_info[1]}')"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    pattern = os.path.join(wheels, f"tasmanian-{TASMANIAN.split('==')[1]}-{tag}-*.whl")
    kept = sorted(glob.glob(pattern))
    if kept:
        log(f"installing Tasmanian from {kept[-1]}")
        return kept[-1]
    os.makedirs(wheels, exist_ok=True)
    log(f"building the Tasmanian wheel into {wheels} (from source, about 2 minutes)")
    with tempfile.TemporaryDirectory(dir=wheels) as folder:
        command = [python, "-m", "pip", "wheel", "-q", "--no-cache-dir", "--use-pep517", "--no-deps", "-w", folder]
        subprocess.run(command + [TASMANIAN], check=True)
        (built,) = glob.glob(os.path.join(folder, "*.whl"))
        os.replace(built, os.path.join(wheels, os.path.basename(built)))  # whole, or not there
    return tasmanian_wheel(python, wheels)


def relocate_tasmanian(python, root):
    """Points what a wheel built in another venv names of that venv at `root`: the library paths in
    TasmanianConfig.py (both copies the wheel installs) and the RUNPATH of the libraries, which
    becomes $ORIGIN (beside themselves; written over the old path in place, NUL-padded)."""
    libraries = tasmanian_libraries(python)
    if not libraries:
        return
    built_in = os.path.dirname(os.path.dirname(libraries[0]))  # the prefix of PREFIX/lib/libx.so
    if built_in == root:
        return
    configs = [
        subprocess.run(
            [python, "-c", "import TasmanianConfig; print(TasmanianConfig.__file__)"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip(),
        os.path.join(root, "share", "Tasmanian", "python", "TasmanianConfig.py"),
    ]
    for config in configs:
        if os.path.exists(config):
            with open(config) as f:
                text = f.read()
            with open(config, "w") as f:
                f.write(text.replace(built_in + "/", root + "/"))
    old = os.path.join(built_in, "lib").encode() + b"\0"
    new = b"$ORIGIN".ljust(len(old), b"\0")
    for library in glob.glob(os.path.join(root, "lib", "libtasmanian*.so.*")):
        with open(library, "rb") as f:
            data = f.read()
        # Only a whole string of the dynamic string table: NUL before it, once in the file.
        if data.count(old) == 1 and data[data.index(old) - 1] == 0:
            with open(library, "wb") as f:
                f.write(data.replace(old, new))
    log(f"relocated Tasmanian from {built_in} to {root}")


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
    if len(argv) not in (1, 3) or (len(argv) == 3 and argv[1] != "--wheels"):
        raise SystemExit(__doc__.strip().splitlines()[2].strip())
    root = os.path.abspath(argv[0])
    wheels = os.path.abspath(argv[2] if len(argv) == 3 else os.path.join(os.path.dirname(root), "wheels"))
    python = os.path.join(root, "bin", "python")
    if os.access(python, os.X_OK) and not check(python):
        return 0
    if not os.access(python, os.X_OK):
        log(f"making the test venv {root}")
        venv.EnvBuilder(system_site_packages=True, with_pip=True).create(root)
    wheel = tasmanian_wheel(python, wheels)
    log("installing " + ", ".join(PACKAGES) + " and Tasmanian")
    # numpy<2 keeps ParaView's compiled Python modules importable inside the venv. No pip cache: a
    # Tasmanian wheel pip built itself would name the venv it was built for, and nothing would
    # relocate it.
    subprocess.run(
        [python, "-m", "pip", "install", "-q", "--no-cache-dir", "--use-pep517", *PACKAGES, wheel], check=True
    )
    relocate_tasmanian(python, root)
    repair_tasmanian(python)
    reason = check(python)
    if reason:
        raise SystemExit(f"make_test_venv: Tasmanian, SG++ or ruff does not work in {root}: {reason}")
    log("Tasmanian and SG++ evaluate, ruff runs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
