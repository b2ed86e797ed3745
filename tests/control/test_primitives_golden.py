"""Every number the obstacle primitives feed is bit-identical to the values recorded on main before
the primitives' registry (issue 19): tests/control/golden_primitives.py lists them."""
import numpy as np
import pytest

from .golden_primitives import GOLDEN, compute


@pytest.fixture(scope="module")
def now():
    return compute()


def test_the_golden_file_lists_what_is_computed(now):
    assert set(np.load(GOLDEN).files) == set(now)


@pytest.mark.parametrize("name", sorted(np.load(GOLDEN).files))
def test_bit_identical_to_the_recording(now, name):
    want = np.load(GOLDEN)[name]
    got = now[name]
    assert got.shape == want.shape, name
    assert np.array_equal(got, want, equal_nan=True), (
        f"{name}: {int(np.sum(got != want))} values differ, max |diff| {np.nanmax(np.abs(got - want)):.3g}")
