"""Pass time in ParaView (SparseGridPassTime): by default a still render draws the whole image (as
pvbatch scripts and screenshots expect) and an interactive render gets ParaView's interactive share
of a second, after which the next still render continues the same sequence; with a pass time every
render is a pass of about that length. ParaView's interactive image reduction is held off while a
Sparse Grid Volume is shown (its passes are the reduction). The final picture is the same in every case and on 1 and 2
pvbatch ranks (IceT), so the ranks agreed on every pass's rays."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import numpy as np
import pytest

from sgtesting.images import read_png
from sgtesting.processes import MPI_ENV

SCRIPT = pathlib.Path(__file__).parent / "scripts" / "pass_time.py"
PASS_TIMES = ["0", "0.01"]  # the automatic pass time, and passes of 10 ms


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """renders(ranks): {pass time: (facts, final image)}, both pass times rendered by one job on `ranks`
    pvbatch ranks (each in a session of its own) the first time it is asked for."""
    done = {}

    def render(ranks):
        if ranks not in done:
            prefix = tmp_path_factory.mktemp(f"r{ranks}") / "pass_time"
            command = ["mpiexec", "-n", str(ranks), "pvbatch", str(SCRIPT), str(prefix), *PASS_TIMES]
            result = subprocess.run(command, capture_output=True, text=True, timeout=300 * len(PASS_TIMES), env=MPI_ENV)
            assert result.returncode == 0, result.stdout + result.stderr
            facts = dict(line.split(maxsplit=2)[1:] for line in result.stdout.splitlines() if line.startswith("FACTS "))
            assert sorted(facts) == sorted(PASS_TIMES), result.stdout
            done[ranks] = {t: (json.loads(facts[t]), read_png(f"{prefix}_{t}.png")) for t in PASS_TIMES}
        return done[ranks]

    return render


@pytest.mark.parametrize("ranks", [1, 2])
def test_interactive_renders_are_previews_and_still_renders_continue(renders, ranks):
    facts, automatic = renders(ranks)["0"]
    # Still: the time ParaView allots a still render (minutes), the whole image at once.
    assert facts["first"][0] > 10 and facts["first"][1] == 1.0 and facts["renders"] == 1
    # Interactive: a fraction of a second, a preview of the proxy's rays; the still render then
    # continues the sequence with the exact ones.
    budget, fraction, passes = facts["interactive"]
    assert 0 < budget < 1 and fraction == 0.0 and passes == 1  # the proxy's rays, no exact one yet
    budget, fraction, passes = facts["still"]
    assert budget > 10 and fraction == 1.0 and passes == 2
    # ParaView's own interactive image reduction is held off while the volume is shown: reduced
    # interactive renders changed the projection, so every still render started over.
    assert facts["reduction"] == [1, 2]

    facts, timed = renders(ranks)["0.01"]
    assert facts["first"][0] == 0.01 and facts["first"][1] < 1 and facts["renders"] > 2
    assert facts["interactive"][0] == 0.01 and facts["still"][0] == 0.01
    assert np.array_equal(automatic, timed)


def test_pass_time_does_not_depend_on_the_rank_count(renders):
    images = [renders(ranks)["0.01"][1] for ranks in (1, 2)]
    assert np.array_equal(images[0], images[1])
    assert images[0].max() > 50
