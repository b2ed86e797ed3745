"""Every number the obstacle primitives feed is bit-identical to the values recorded on main before
the primitives' registry (issue 19): tests/control/golden_primitives.py lists them. The plain-numpy
reference statements (`*_ref`) within 1e-12: their BLAS kernels differ by CPU."""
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
    if name.endswith("_ref"):
        # the plain-numpy statements go through OpenBLAS, whose dot kernels are chosen per CPU: on
        # an AMD EPYC host 9 of gyro_ref's values came 1 ulp (2.2e-16) off the Intel recording,
        # on the landed code as on this one. Within 1e-12 of it; the compiled paths stay exact.
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12, equal_nan=True, err_msg=name)
        return
    assert np.array_equal(got, want, equal_nan=True), (
        f"{name}: {int(np.sum(got != want))} values differ, max |diff| {np.nanmax(np.abs(got - want)):.3g}")
