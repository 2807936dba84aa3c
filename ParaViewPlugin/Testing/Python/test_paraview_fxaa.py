"""The Sparse Grid Volume turns the view's FXAA off while it is shown (FXAA would smooth the
composite on several ranks but not the volume on one, so images would depend on the rank count),
and only the last Sparse Grid Volume hidden in a view turns it back on."""

# ctest labels: paraview
import pathlib

import pytest

from sgtesting.processes import run_scripts

SCRIPT = pathlib.Path(__file__).parent / "scripts" / "fxaa.py"
ORDERS = ["ab", "ba"]


@pytest.fixture(scope="module")
def hidden_in_order(tmp_path_factory):
    """{order: the CompletedProcess of scripts/fxaa.py}, every order in one pvbatch (a session each)."""
    return run_scripts(["pvbatch"], {order: [SCRIPT, order] for order in ORDERS}, tmp_path_factory.mktemp("fxaa"), 240)


@pytest.mark.parametrize("order", ORDERS)
def test_fxaa_stays_off_until_the_last_sparse_grid_volume_is_hidden(order, hidden_in_order):
    result = hidden_in_order[order]
    assert result.returncode == 0, result.stdout + result.stderr
    lines = [line for line in result.stdout.splitlines() if line.split()[0] in ("BOTH", "HID", "SHOWN-AGAIN")]
    # After each Hide and after the render that follows it.
    assert lines == ["BOTH 0", f"HID {order[0]} 0 0", f"HID {order[1]} 1 1", "SHOWN-AGAIN 0"], result.stdout
