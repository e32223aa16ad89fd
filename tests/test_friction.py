"""Friction law (eqs 2-4..2-7): thesis check values and the Kumar law set."""

import numpy as np
import pytest

from dcfpb.bearing import friction as fr


def test_thesis_check_values_eqs_2_14_2_15():
    # eq 2-14 / 2-15 print alpha(50 mm/s) = 0.79, beta(44 C) = 0.83, beta(103 C) = 0.55
    assert round(fr.alpha(50.0), 2) == 0.79
    assert round(fr.beta(44.0), 2) == 0.83
    assert round(fr.beta(103.0), 2) == 0.55


def test_eq_2_16_ratio_from_the_laws():
    # the apparent velocity factor of eq 2-16 follows from the laws: 0.79*0.83/0.55 = 1.19
    ratio = fr.alpha(50.0) * fr.beta(44.0) / (fr.alpha(400.0) * fr.beta(103.0))
    assert ratio == pytest.approx(1.19, abs=0.01)


def test_reference_state_close_to_one():
    assert fr.gamma(60.0) == pytest.approx(1.0, abs=1e-3)
    assert fr.alpha(400.0) == pytest.approx(1.0, abs=1e-3)


def test_switches_are_independent():
    full = fr.mu(0.075, 40.0, 50.0, 80.0)
    assert fr.mu(0.075, 40.0, 50.0, 80.0, pressure=False) == pytest.approx(full / fr.gamma(40.0))
    assert fr.mu(0.075, 40.0, 50.0, 80.0, velocity=False) == pytest.approx(full / fr.alpha(50.0))
    assert fr.mu(0.075, 40.0, 50.0, 80.0, temperature=False) == pytest.approx(full / fr.beta(80.0))


def test_kumar_law_set():
    law = fr.kumar2015(p_ref_mpa=60.0, rate_s_per_m=100.0)
    assert fr.gamma(60.0, law) == pytest.approx(1.0)
    assert fr.gamma(110.0, law) == pytest.approx(0.7 ** (0.02 * 50.0))
    assert fr.alpha(0.0, law) == pytest.approx(0.5)
    assert fr.alpha(10.0, law) == pytest.approx(1 - 0.5 * np.exp(-100.0 * 0.01))
    assert fr.beta(20.0, law) == pytest.approx(0.79 * (0.7**0.4 + 0.40))


def test_monotonic_trends():
    v = np.linspace(0, 800, 50)
    t = np.linspace(0, 250, 50)
    assert np.all(np.diff(fr.alpha(v)) > 0)
    assert np.all(np.diff(fr.beta(t)) < 0)


def test_unknown_law_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown friction law"):
        fr.get_law("coulomb")
