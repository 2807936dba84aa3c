"""`cmake --install` gives a relocatable tree: the package and the plugin work from any prefix."""

# ctest labels: paraview install
import glob
import os
import subprocess
import sys

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scripts")


def test_installed_tree_works_from_another_prefix(tmp_path):
    build = os.environ["SPARSEGRID_BUILD_DIR"]
    prefix = tmp_path / "prefix"
    result = subprocess.run(
        ["cmake", "--install", build, "--prefix", str(prefix)], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stdout + result.stderr
    site = glob.glob(str(prefix / "lib" / "python*" / "site-packages"))[0]
    plugin = prefix / "lib" / "paraview-5.11" / "plugins" / "SparseGridVis"
    assert (plugin / "SparseGridVis.so").exists()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PV_PLUGIN_PATH")}
    env.update(PYTHONPATH=site, PV_PLUGIN_PATH=str(plugin))
    check = os.path.join(SCRIPTS, "installed_package.py")
    python = subprocess.run([sys.executable, check, site], capture_output=True, text=True, env=env, timeout=120)
    assert python.returncode == 0, python.stderr
    assert int(python.stdout.split()[-1]) == 1505
    pv = subprocess.run(
        ["pvpython", os.path.join(SCRIPTS, "installed_plugin.py")],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert "PLUGIN-OK" in pv.stdout, pv.stdout + pv.stderr
