"""The suite's pytest fixtures, a plugin that the repository's conftest.py loads for every test
directory."""

import numpy as np
import pytest

from sgtesting.baselines import Baselines
from sgtesting.processes import Jobs


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture
def jobs():
    """Starts Jobs (sgtesting.processes) and kills whatever of them is left at the end, pass or fail."""
    started = Jobs()
    yield started
    started.stop_all()


@pytest.fixture
def baselines(request, tmp_path):
    """The baselines of the requesting test file (sgtesting.baselines)."""
    return Baselines(request.path, tmp_path)
