import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "companion"))

from .serialrig import socat_missing  # noqa: E402


@pytest.fixture
def socat():
    why = socat_missing()
    if why:
        pytest.skip(why)
