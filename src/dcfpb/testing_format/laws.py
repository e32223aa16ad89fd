"""Friction laws with a strength per dependency factor (eq 2-7 with each factor scaled).

Strength s = 0 removes a factor, s = 1 keeps the law as given; in between
(and beyond) the factor is scaled in the way natural to its form:

* pressure   gamma_s = 1 + s (gamma - 1)     (power_plus_const: c0 -> s c0, c2 -> 1 - s + s c2)
* velocity   alpha_s = 1 - s (1 - alpha)     (one_minus_exp: c0 -> s c0)
* temperature beta_s = beta ** s             (exp: c0 -> c0 ** s, c1 -> s c1)

Used by the diagnosis (fitted strengths) and by the virtual rig (planted strengths).
"""

from __future__ import annotations

from ..bearing.friction import Factor, FrictionLaw, get_law


def _scale(factor: Factor, s: float, what: str) -> Factor:
    c = list(factor.coeffs) + [0.0] * (4 - len(factor.coeffs))
    if s == 1.0:
        return factor
    if factor.form == "unity" or s == 0.0:
        return Factor("unity", (), f"{what} removed (strength 0)")
    if factor.form == "power_plus_const":
        return Factor(factor.form, (s * c[0], c[1], 1.0 - s + s * c[2]), f"{factor.source}; strength {s:g}")
    if factor.form == "one_minus_exp":
        return Factor(factor.form, (s * c[0], c[1]), f"{factor.source}; strength {s:g}")
    if factor.form == "exp":
        return Factor(factor.form, (c[0] ** s, s * c[1]), f"{factor.source}; strength {s:g}")
    raise ValueError(
        f"cannot scale the {what} factor of form {factor.form!r}; strengths need the thesis law forms "
        "(power_plus_const, one_minus_exp, exp)"
    )


def scaled_law(
    law: str | FrictionLaw = "thesis", pressure: float = 1.0, velocity: float = 1.0, temperature: float = 1.0
) -> FrictionLaw:
    """The law with its pressure / velocity / temperature factors at the given strengths (eqs 2-4..2-6)."""
    base = get_law(law)
    if pressure == velocity == temperature == 1.0:
        return base
    return FrictionLaw(
        name=f"{base.name}[p={pressure:g},v={velocity:g},T={temperature:g}]",
        pressure=_scale(base.pressure, pressure, "pressure"),
        velocity=_scale(base.velocity, velocity, "velocity"),
        temperature=_scale(base.temperature, temperature, "temperature"),
        notes=f"{base.name} with scaled dependency strengths",
    )
