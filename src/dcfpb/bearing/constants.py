"""Physical constants and thesis defaults (units in the names).

The study bearing's published values (phi, Rs, mu0, reference pressure and temperature) live in
``dcfpb.thesis.SPECIMEN``; the defaults here that are thesis values are bound to it.
"""

from ..thesis import SPECIMEN

G_MM_S2 = 9806.65
"""Standard gravity, mm/s^2."""

STEEL_CONDUCTIVITY_W_MM_C = 0.016
"""Thermal conductivity k of the stainless steel plate, W/(mm*degC) (section 2.4.1)."""

STEEL_DIFFUSIVITY_MM2_S = 4.07
"""Thermal diffusivity D of the stainless steel plate, mm^2/s (section 2.4.1)."""

ELASTIC_STIFFNESS_N_MM = 1.9e6
"""Elastic stiffness kf of the whole bearing, 1900 kN/mm (section 2.5.1)."""

DT_S = 0.0025
"""Analysis time step, s (eq 2-22 note)."""

NEWMARK_BETA = 0.25
"""Newmark beta_c of eqs 2-22 / 3-11..3-16."""

PRESSURE_MPA = SPECIMEN.pressure_mpa
"""Default contact pressure, MPa (the reference pressure of eq 2-7)."""

T0_C = SPECIMEN.T0_c
"""Default initial (ambient) plate temperature, degC (the reference temperature of eq 2-7)."""

ABSOLUTE_ZERO_C = -273.15
"""Absolute zero, degC: every temperature must lie above it."""
