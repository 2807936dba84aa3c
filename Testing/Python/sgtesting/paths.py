"""Where the project's scripts and data are."""

import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCRIPTS = os.path.join(ROOT, "Python", "scripts")
SGRENDER = os.path.join(SCRIPTS, "sgrender.py")
PVSGRENDER = os.path.join(SCRIPTS, "pvsgrender.py")
PYTHON = "/usr/bin/python3"  # the interpreter the README runs sgrender.py with
# The child scripts of the ParaView tests, some of which the cross-cutting tests run too.
PARAVIEW_SCRIPTS = os.path.join(ROOT, "ParaViewPlugin", "Testing", "Python", "scripts")


def shared_data(name):
    """Path of a real volume in the project's shared data (../shared/data beside the checkout)."""
    root = os.environ.get("SPARSEGRID_SHARED_DATA") or os.path.join(ROOT, "..", "shared", "data")
    path = os.path.join(root, name)
    if not os.path.exists(path):
        raise FileNotFoundError(
            f"{path} is missing: the shared data sits beside the checkout (or set SPARSEGRID_SHARED_DATA)"
        )
    return path
