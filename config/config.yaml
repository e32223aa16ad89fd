# dcfpb study configuration: the thesis study (Li Jiaxi, chapters 2-4 and appendices A-B).
#
# Every key with a default is defined, with its unit and thesis source, in the schema
# src/dcfpb/data/config.schema.yaml, whose defaults are the thesis study; config/README.md lists
# them (generated: python -m dcfpb.audit.config_docs > config/README.md).  This file sets only what
# the schema cannot default: the thesis's specimens, records and PGV levels of chapters 2-3.
# config/test.yaml is merged on top (`snakemake --configfile config/test.yaml`): it only lists
# what it changes.  A rule's `params:` carries the sections it reads, so changing a key reruns
# exactly the rules that depend on it.

# Shared bearing (Spec. M, chapters 2-3; dcfpb.bearing.model.BearingModel).
model:
  phi_mm: 400.0          # slider diameter, assumed as Spec. M (section 2.4.2)
  Rs_mm: 4500.0          # spherical radius of each plate (Tb = 2 pi sqrt(2 Rs / g), eq 4-2)
  mu0: 0.075             # reference friction coefficient at 60 MPa, 400 mm/s, 20 degC (section 2.4.4)
  pressure_mpa: 60.0     # contact pressure
  T0_c: 20.0             # initial plate temperature
  dt_s: 0.0025           # analysis time step (eq 2-22 note)
  model: simplified      # simplified | precise | constant

# Validation runs against the experiment tables, chapters 2-3 (dcfpb.validation).
validation:
  spec_m: {mu0: 0.075, mu_n: 0.043, phi_mm: 400.0}   # sections 2.4.2 / 2.4.4 / 3.3; phi of Spec. M assumed
  spec_l: {mu0: 0.013, mu_n: 0.013, phi_mm: 400.0}   # section 3.3.2 (mu0 = mu_n); phi assumed as Spec. M
  response:                                          # section 3.5.2, Figs 3-23 / 3-24 (Table 3-4 records, Spec. M)
    records: [IVD, LPG, NCC, JKB, KNA, TC1, TSD, TIM]
    pgv_mm_s: [250, 500, 750, 1000]

# 1D -> 2D decomposition, sections 3.5-3.7 (dcfpb.decomposition). Bearing from `model`.
decomposition:
  records: [IVD, LPG, NCC, JKB, KNA, TC1, TSD, TIM]  # Table 3-4; missing ones are reported
  pgv_mm_s: [250, 500, 750, 1000]                   # C1 scaled to these PGVs, C2 by the same factor
  history_case: {record: NCC, pgv_mm_s: 750}        # Fig 3-29
  mu_n: 0.043                                       # eq 3-4 (Spec. M): eqs 3-24, 3-30 and Fig 3-33
  database:                                         # section 3.7: every record as recorded
    bis:                                            # Table 3-5, one parameter at a time around `model`
      mu0: [0.015, 0.075, 0.135]
      Rs_mm: [2000, 4500, 8000]                     # Tr 4 / 6 / 8 s (eq 4-2)
      phi_mm: [200, 400, 600]

# Sim-to-real gap diagnosis (dcfpb.diagnosis, dcfpb.lab). Emulated data are labelled EMULATED.
# Code-format design check of the design example (stage code_check, reports/design/code_check.md): its
# schema defaults, an illustrative high-seismicity ASCE 7 site (S_MS 1.5 g, S_M1 0.9 g), not the thesis's.

diagnosis:
  lab:                                   # emulate_lab_tests: thesis protocols on the virtual rig
    tests: [T02, T03, T04, T05, T09, T11]
    plant: {heat_partition: medium}      # catalogue effect: weak | medium | strong (dcfpb.lab.generate.PLANTS)
    seed: 1
  baseline: {mu0: 0.075}                       # diagnose_lab_tests (model, effects: defaults)

# Chapter 2.5 and appendices A-B (dcfpb.dependency).
dependency:
  study:                                   # section 2.5: Figs 2-36..2-39
    records: [JKB, KNA, TC1, NCC, LPG, IVD, TSD, TIM]   # Table 2-4
    pgv_mm_s: [250, 500, 750, 1000]             # C1 scaled to these PGVs
    models: [precise, simplified]               # the thesis used the precise model (5 mm line)
    hysteresis_records: [JKB, KNA]              # Figs 2-38/2-39: the first present one
    hysteresis_model: precise
  appendix_a:                                   # Table A-1, Fig A-1
    records: [NCC, JKB, LPG, KNA, TC1, IVD, TSD, TIM]
    pgv_mm_s: 750
    models: [simplified, precise]               # the first one is drawn and sets the shaded windows
    history_step_s: 0.01                        # stored history step
    strong: {smooth_s: 1.0, rate_fraction: 0.25, merge_gap_s: 2.0}   # strong excitation rule
  appendix_b:                                   # Table B-1, Figs B-1..B-4 layout
    records: [TSD, NCC, KNA, RSN180]            # unscaled
    phi_mm: [100, 400]
    mu_n: 0.045                                 # mu0 per slider from friction.mu0_source
    Tb_s: 6.0
    models: [precise, simplified]
    table_model: precise                        # model of Table B-1 and its figure
    grid_spacing_mm: 10.0                       # precise monitor grid, same in 1D and 2D
    grid_extent_mm: 1000.0                      # plate coordinates covered by the grid
    contact_shape: square                       # cumulated contact area: square (heat model) | circle
    history_step_s: 0.01
