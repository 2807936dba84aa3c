"""The test venv is made the way `./sgvis setup` makes it (Testing/make_test_venv.py), in fresh
directories: Tasmanian and SG++ evaluate whether or not pip sees the `wheel` package, and a venv
that lost Tasmanian's library links is repaired by the next run. Every venv takes the Tasmanian wheel
kept in build/wheels (./sgvis setup's, or built by the first venv here), relocated to itself."""

# ctest labels: setup
import glob
import os
import subprocess
import sys
import venv

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_VENV = os.path.join(HERE, "..", "make_test_venv.py")

EVALUATES = os.path.join(HERE, "scripts", "venv_evaluates.py")
# The wheel folder of build/venv: Tasmanian is built from source at most once, not once per venv.
WHEELS = os.path.join(os.environ.get("SPARSEGRID_BUILD_DIR", os.path.join(HERE, "..", "..", "build")), "wheels")


def make(root):
    result = subprocess.run(
        [sys.executable, MAKE_VENV, root, "--wheels", WHEELS], capture_output=True, text=True, timeout=1500
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stderr


def python_of(root):
    return os.path.join(root, "bin", "python")


def evaluates(root):
    return subprocess.run([python_of(root), EVALUATES], capture_output=True, text=True)


def loads_its_own_libraries(root):
    """Tasmanian loads the libraries of this venv, not of the one its wheel was built in."""
    config = "import TasmanianConfig as c; print(c.__path_libsparsegrid__, c.__path_libdream__, c.__path_libcaddons__)"
    paths = subprocess.run([python_of(root), "-c", config], capture_output=True, text=True).stdout.split()
    return len(paths) == 3 and all(path.startswith(os.path.join(root, "lib", "")) for path in paths)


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
    assert loads_its_own_libraries(setup_venv)
    assert glob.glob(os.path.join(WHEELS, "tasmanian-8.3-*.whl"))  # kept for the next venv


def test_venv_without_wheel_evaluates(tmp_path):
    # A venv of its own site packages only: no `wheel` module, as on a machine without python3-wheel.
    root = str(tmp_path / "venv")
    venv.EnvBuilder(system_site_packages=False, with_pip=True).create(root)
    assert not sees_wheel(root)
    log = make(root)
    assert "installing Tasmanian from" in log  # the kept wheel, not a build
    result = evaluates(root)
    assert result.returncode == 0, result.stderr
    assert loads_its_own_libraries(root)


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
