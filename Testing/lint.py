#!/usr/bin/python3
"""The lint test: the C++ code must be formatted as .clang-format says (clang-format 14) and the
Python code as ruff.toml says (ruff format), and ruff's checks must find nothing.

    Testing/lint.py          check; exit 1 naming what is not formatted or what ruff found
    Testing/lint.py --fix    format everything in place (what ./sgvis format runs)

ruff is the one in the interpreter's venv (./sgvis makes it, Testing/make_test_venv.py).
"""

import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Build trees, results and the fuzzers' corpora are not the project's sources.
SKIPPED = ("build", ".git", "__pycache__", "results", "corpus")


def cxx_files():
    files = []
    for folder, subfolders, names in os.walk(ROOT):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith(SKIPPED))
        files += [os.path.join(folder, n) for n in sorted(names) if n.endswith((".cxx", ".h"))]
    return files


def tool(name, beside_python=False):
    path = os.path.join(os.path.dirname(sys.executable), name) if beside_python else shutil.which(name)
    if not path or not os.access(path, os.X_OK):
        raise SystemExit(f"lint: {name} is missing (./sgvis setup installs it)")
    return path


def main(argv):
    fix = argv == ["--fix"]
    if argv and not fix:
        raise SystemExit(__doc__.strip().splitlines()[3].strip())
    clang_format, ruff = tool("clang-format"), tool("ruff", beside_python=True)
    files = cxx_files()
    if fix:
        subprocess.run([clang_format, "-i", *files], check=True)
        subprocess.run([ruff, "format", "--quiet", ROOT], check=True)
        return subprocess.run([ruff, "check", "--quiet", "--fix", ROOT]).returncode
    failures = 0
    cxx = subprocess.run([clang_format, "--dry-run", "--Werror", *files], capture_output=True, text=True)
    if cxx.returncode:
        unformatted = sorted({line.split(":")[0] for line in cxx.stderr.splitlines() if ": error:" in line})
        print("C++ files not formatted as .clang-format says (./sgvis format fixes them):")
        print("\n".join("  " + os.path.relpath(f, ROOT) for f in unformatted) or cxx.stderr)
        failures += 1
    for command in ([ruff, "format", "--check", ROOT], [ruff, "check", ROOT]):
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
        if result.returncode:
            print(f"{' '.join(command[1:-1])}:\n{result.stdout}{result.stderr}")
            failures += 1
    print(
        f"lint: {len(files)} C++ files, Python under {ROOT}: "
        + ("not formatted or with findings (see above)" if failures else "clean")
    )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
