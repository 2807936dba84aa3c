"""The test venv is made the way `./sgvis setup` makes it (Testing/make_test_venv.py), in fresh
directories: Tasmanian and SG++ evaluate whether or not pip sees the `wheel` package, and a venv
that lost Tasmanian's library links is repaired by the next run."""

# ctest labels: setup
import glob
import os
import subprocess
import sys
import venv

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_VENV = os.path.join(HERE, "..", "make_test_venv.py")

EVALUATES = """
import numpy as np, Tasmanian, pysgpp
grid = Tasmanian.makeLocalPolynomialGrid(3, 1, 4, 1, "localp")
x = grid.getNeededPoints()
grid.loadNeededPoints((x[:, :1] ** 2 + x[:, 1:2]).copy())
value = grid.evaluate(np.array([0.5, 0.25, 0.0]))[0]
assert abs(value - 0.5) < 1e-12, value  # additive, and each 1D interpolant is exact here
sg = pysgpp.Grid.createLinearGrid(3)
sg.getGenerator().regular(3)
assert sg.getSize() == 31, sg.getSize()
"""


def make(root):
    result = subprocess.run([sys.executable, MAKE_VENV, root], capture_output=True, text=True, timeout=1500)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stderr


def python_of(root):
    return os.path.join(root, "bin", "python")


def evaluates(root):
    return subprocess.run([python_of(root), "-c", EVALUATES], capture_output=True, text=True)


def sees_wheel(root):
    return subprocess.run([python_of(root), "-c", "import wheel"], capture_output=True).returncode == 0


def system_has_wheel():
    status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", "python3-wheel"], capture_output=True, text=True)
    return status.stdout == "install ok installed"


@pytest.fixture(scope="module")
def setup_venv(tmp_path_factory):
    """A venv made from nothing, exactly as ./sgvis setup makes build/venv."""
    root = str(tmp_path_factory.mktemp("setup") / "venv")
    make(root)
    return root


def test_setup_venv_evaluates(setup_venv):
    # Over the system packages pip sees python3-wheel wherever Debian has it installed (it builds
    # a wheel then: the case that lost the library links).
    assert sees_wheel(setup_venv) == system_has_wheel()
    result = evaluates(setup_venv)
    assert result.returncode == 0, result.stderr


def test_venv_without_wheel_evaluates(tmp_path):
    # A venv of its own site packages only: no `wheel` module, as on a machine without python3-wheel.
    root = str(tmp_path / "venv")
    venv.EnvBuilder(system_site_packages=False, with_pip=True).create(root)
    assert not sees_wheel(root)
    make(root)
    result = evaluates(root)
    assert result.returncode == 0, result.stderr


def test_lost_library_links_are_repaired(setup_venv):
    links = glob.glob(os.path.join(setup_venv, "lib", "libtasmanian*.so"))
    assert len(links) == 3, links  # sparsegrid, dream, caddons
    for link in links:
        os.unlink(link)
    assert evaluates(setup_venv).returncode != 0
    log = make(setup_venv)
    assert log.count("linked ") == 3, log
    result = evaluates(setup_venv)
    assert result.returncode == 0, result.stderr
    assert "installing" in log  # the check failed, so the install ran again (and found it satisfied)
