"""The first steps of an orbit run with the whole protocol's heat kernel are those of the whole run."""

import numpy as np
import pytest

from dcfpb.bearing import kernels as K
from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.protocols import sine_protocol
from dcfpb.bearing.simulate import orbit_history
from dcfpb.diagnosis.studies.orbit_prefix import orbit_prefix


@pytest.mark.parametrize("kind", ["simplified", "precise"])
def test_prefix_equals_the_whole_run_bit_for_bit(kind):
    _, u = sine_protocol(200.0, 3.14, 2, 0.0025)
    model = BearingModel(phi_mm=200.0, mu0=0.075, model=kind, grid_extent_mm=250.0)
    mf = np.linspace(1.0, 0.8, u.size)
    whole, _, _ = orbit_history(u, None, 0.0025, model, None, mf)
    n = u.size // 2 + 7
    part = orbit_prefix(u, n, 0.0025, model, mf)
    assert part.shape == (n, whole.shape[1])
    assert np.array_equal(part[:, [K.H_MU, K.H_T]], whole[:n, [K.H_MU, K.H_T]], equal_nan=True)


def test_a_heat_kernel_of_the_prefix_length_would_differ():
    # the table of the whole protocol is what keeps the prefix exact: a run on u[:n] alone is not the same
    _, u = sine_protocol(200.0, 3.14, 2, 0.0025)
    model = BearingModel(phi_mm=200.0, mu0=0.075, model="simplified")
    n = u.size // 2
    short, _, _ = orbit_history(u[:n], None, 0.0025, model)
    assert not np.array_equal(short[:, K.H_T], orbit_prefix(u, n, 0.0025, model)[:, K.H_T])


def test_prefix_length_is_checked():
    with pytest.raises(ValueError, match="n_steps"):
        orbit_prefix(np.zeros(10), 11, 0.0025, BearingModel())
