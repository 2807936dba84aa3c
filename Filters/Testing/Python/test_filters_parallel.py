"""Filters under MPI and at scale: the grid replicated on every rank (the extent on piece 0 only),
bounded memory at level 16."""

# ctest labels: filters mpi large
import os
import subprocess
import sys

import sparsegrid
from sgtesting.processes import MPI_ENV

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scripts")


def test_both_ranks_hold_the_complete_identical_grid(tmp_path):
    result = subprocess.run(
        [
            "mpiexec",
            "-n",
            "2",
            sys.executable,
            os.path.join(SCRIPTS, "mpi_replicated.py"),
            str(tmp_path / "galaxy.sgrid"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env=MPI_ENV,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    lines = [line.split(maxsplit=3) for line in result.stdout.strip().splitlines()]
    assert [int(line[0]) for line in lines] == [0, 0, 1, 1]
    expected = sparsegrid.point_count(8, True)
    assert all(int(line[1]) == expected for line in lines)
    assert len({line[2] for line in lines}) == 1, "ranks or source/reader disagree"
    # Only piece 0 keeps the image's extent, so that counts summed over pieces (ParaView's data
    # information and the defaults it derives) do not depend on the number of ranks.
    assert [line[3] for line in lines] == ["(0, 256, 0, 256, 0, 256)"] * 2 + ["(0, -1, 0, -1, 0, -1)"] * 2


def test_level_16_source_stays_within_its_memory_bound():
    result = subprocess.run(
        [sys.executable, os.path.join(SCRIPTS, "memory_level16.py")], capture_output=True, text=True, timeout=600
    )
    assert result.returncode == 0, result.stderr
    count, coefficient_bytes, peak = map(int, result.stdout.split())
    assert count == 7929855
    bound = 2 * coefficient_bytes + 300e6
    print(
        f"level 16: {coefficient_bytes / 1e6:.1f} MB of coefficients, peak RSS {peak / 1e6:.1f} MB, "
        f"bound {bound / 1e6:.1f} MB"
    )
    assert peak < bound
