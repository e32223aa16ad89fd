# dcfpb study configuration: the thesis study (Li Jiaxi, chapters 2-4 and appendices A-B).
#
# One top-level section per pipeline stage (workflow/rules/<stage>.smk) plus `model`, the bearing
# defaults every stage starts from, and `friction`, read only by the rules that turn mu_n into mu0.
# A rule's `params:` carries the sections it reads, so changing a key reruns exactly the rules that
# depend on it.  Schema: workflow/schemas/config.schema.yaml.
# The CI/test configuration config/test.yaml is merged on top of this file
# (`snakemake --configfile config/test.yaml`): it only lists what it changes.

# Shared bearing defaults (Spec. M, chapters 2-3; docs/library_api.md, dcfpb.model.BearingModel).
model:
  phi_mm: 400.0          # slider diameter
  Rs_mm: 4500.0          # spherical radius of each plate (Tb = 2 pi sqrt(2 Rs / g), eq 4-2)
  mu0: 0.075             # reference friction coefficient (60 MPa, 400 mm/s, 20 degC)
  pressure_mpa: 60.0     # contact pressure
  T0_c: 20.0             # initial plate temperature
  dt_s: 0.0025           # analysis time step (eq 2-22 note)
  model: simplified      # simplified | precise | constant
  law: thesis            # spectra/design bearings: thesis | kumar2015 | a law file from `dcfpb fit`

# mu_n -> mu0 of every bearing labelled by mu_n (chapter 4 spectra, Tables 4-7/4-9/4-10, design, Appendix B;
# dcfpb.calibration.mu0_for_mu_n).  Only the rules that do this conversion read this section.
friction:
  mu0_source: thesis     # thesis: the thesis's published points (dcfpb/data/thesis_mu0.csv: Table 4-9, section 2.4.4)
                         # calibrated: our T05 calibration (section 2.4.4); the tables show both either way

# Ground-motion ingestion and classification (dcfpb.ground_motions; defaults in
# dcfpb.ground_motions.config.DEFAULT_CONFIG, which this section deep-updates).
ingest:
  sources: [fema_p695, nga_west2]                        # + "peer" to read the PEER downloads in data/raw/peer/
  nga_west2_dir: data/raw/nga_west2                      # the thesis's NGA-West2 records (AT2 + SOURCES.csv)
  fema_sets: [farfield, nearfield_pulse, nearfield_no_pulse]
  peer_dir: data/raw/peer
  thesis_tables_dir: data/raw
  filters: {M_min: 6.5, pgv_c1_min_mm_s: 200.0}          # section 3.7.1
  orbit_inner_fraction: 0.2                              # eqs 3-1..3-3: inner 20 % of D_max excluded

# Validation runs against the experiment tables, chapters 2-3 (dcfpb.validation).
validation:
  specimens: [phi200, phi300, phi400]        # Table 2-1 specimens run through Tables 2-2 / 2-3
  dependency_tests: all                      # Table 2-2 tests: "all" or a list such as [T02, T05]
  asce_tests: all                            # Table 2-3 tests, run in table order per specimen
  models: [precise, simplified, constant]
  T0_policy: table        # "table": listed T0 (phi200 in 2-2, phi300 in 2-3), reused for the other specimens; or degC
  spec_m: {mu0: 0.075, mu_n: 0.043, phi_mm: 400.0}   # sections 2.4.2 / 2.4.4 / 3.3; phi of Spec. M assumed
  spec_l: {mu0: 0.013, mu_n: 0.013, phi_mm: 400.0}   # section 3.3.2 (mu0 = mu_n); phi assumed as Spec. M
  grid_spacing_1d_mm: 5.0                    # precise model, section 2.4.2
  grid_spacing_2d_mm: 25.0                   # precise model, section 4.4
  dt_store_s: 0.01                           # stored history step (analysis at model.dt_s)
  orbit_specimens: [M, L]                    # Tables 3-1 / 3-2
  orbits: all                                # or a list such as [M1, M2, M5]
  orbit_inner_fraction: 0.2                  # eqs 3-1..3-3
  field_orbit: M2                            # Figs 3-7 / 3-8
  field_snapshots_s: [4.0, 6.0]              # two instants of the first full cycle of M2 (ramp ends at 2.43 s)
  response:                                  # section 3.5.2, Figs 3-23 / 3-24 (Table 3-4 records, Spec. M)
    records: [IVD, LPG, NCC, JKB, KNA, TC1, TSD, TIM]
    pgv_mm_s: [250, 500, 750, 1000]
    history_record: NCC
    history_pgv_mm_s: 750

# 1D -> 2D decomposition, chapter 3.5-3.7 (dcfpb.decomposition). Bearing from `model`.
decomposition:
  record_table: data/raw/thesis_table_3-4.csv       # abbreviations -> RSN (labels "RSN<n>" work too)
  records: [IVD, LPG, NCC, JKB, KNA, TC1, TSD, TIM]  # Table 3-4; missing ones are reported
  pgv_mm_s: [250, 500, 750, 1000]                   # C1 scaled to these PGVs, C2 by the same factor
  history_case: {record: NCC, pgv_mm_s: 750}        # Fig 3-29
  mu_n: 0.043                                       # eq 3-4 (Spec. M): eqs 3-24, 3-30 and Fig 3-33
  peak_window_Tb: 0.5                               # section 3.6 peaks: within this x Tb of d_max
  database:                                         # section 3.7: every record as recorded
    records: all                                    # or a list of RSNs
    pgv_bands_mm_s: [200, 500, 1000]                # Fig 3-39
    bis:                                            # Table 3-5, one parameter at a time around `model`
      mu0: [0.015, 0.075, 0.135]
      Rs_mm: [2000, 4500, 8000]                     # Tr 4 / 6 / 8 s (eq 4-2)
      phi_mm: [200, 400, 600]

# Response spectra over mu_n x Tb per ground-motion class, chapter 4 (dcfpb.spectra).
spectra:
  mu_n: [0.015, 0.03, 0.045, 0.06, 0.075, 0.09, 0.105, 0.12]   # Table 4-7
  Tb_s: [3, 4, 5, 6, 7, 8, 9]                                  # Table 4-8
  phi_mm: 100.0                                                # section 4.3
  classes: [NF65, NF70, NF75, SD, LD]
  models: [simplified, precise]          # simplified for every class, precise for precise_classes (section 4.4)
  precise_classes: [NF65]                # Figs 4-4/4-5 compare the two models under NF65
  mu0_calibration: per_model             # each model's own T05 run gives its mu0 (or: simplified for all)
  grid_spacing_1d_mm: 10.0               # precise monitor points -1500:10:1500 (1D), section 4.4
  grid_spacing_2d_mm: 25.0               # and -1500:25:1500 in x and y (2D)
  grid_extent_mm: 1500.0
  vertical_limit_ratio: 0.15             # mu_n < Dd/(2Rs) < 0.15 (section 4.3)
  records_per_class: null                # null: every record of the class
  batch_size: 400                        # jobs per kernel call (progress is logged per batch)
  plot_Tb_s: [3, 6, 9]                   # lines of the "on mu_n" panels
  plot_mu_n: [0.015, 0.045, 0.075]       # lines of the "on Tb" panels
  table_4_9: {class: NF65, Tb_s: 6, thesis_table: data/raw/thesis_table_4-2.csv}
  histories:
    model: simplified
    fig_4_9: {rsn: [1063], Tb_s: 6, mu_n: [0.015, 0.045, 0.075, 0.105]}
    fig_4_10: {rsn: [180, 182], mu_n: 0.015, Tb_s: [3, 6, 9]}   # RSN 180 is not in FEMA P695
  fig_4_2_mu_n: 0.045

# Preliminary design and the Table 4-10 optimum selection (dcfpb.design).
design:
  table_Tb_s: [3, 6, 9]                  # rows of Table 4-10
  model: simplified                      # spectra model the selection reads
  example: {class: NF65, d_max_mm: 400, Ts_s: 0.5, aspect: 2}   # worked example of section 4.7.1

# Sim-to-real gap diagnosis (dcfpb.diagnosis, dcfpb.lab). Emulated data are labelled EMULATED.
diagnosis:
  lab:                                   # emulate_lab_tests: thesis protocols on the virtual rig
    table: "2-2"                         # 2-2 | 2-3 | 3-1 | 3-2 | bench
    specimen: phi400
    tests: [T02, T03, T04, T05, T09, T11]
    plant: {heat_partition: medium}      # catalogue effect: weak | medium | strong (dcfpb.lab.generate.PLANTS)
    seed: 1
    record_dt_s: 0.004
  baseline: {model: simplified, mu0: 0.075}   # diagnose_lab_tests (effects: library defaults)
  holdout: loo                           # loo | order
  bench:                                 # benchmark_diagnosis: every effect x strength + null cases
    effects: all
    strengths: [weak, medium, strong]
    n_null: 12
    seed: 2026
    unmodelled: all                      # + rig mechanisms outside the catalogue x strength (dcfpb.lab.unmodelled)
    variants: all                        # + catalogue mechanisms in another form x strength (dcfpb.lab.variants)
  thesis_case:                           # write_thesis_case: reports/diagnosis/thesis_case.md
    calibrate_on: mu_n_phi400            # single effects: one parameter fitted on this value
    pairs: true                          # pairs of effects: two parameters fitted on pair_targets
    pair_targets: [mu_n_phi400, ratio_eq_2_16]
    models: [simplified, precise]

# Chapter 2.5 and appendices A-B (dcfpb.dependency).
chapter2:
  record_table: data/raw/thesis_table_2-4.csv   # abbreviations -> RSN (labels "RSN<n>" work too)
  dependency:                                   # section 2.5: Figs 2-36..2-39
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

# dcfpb beside OpenSees FPBearingPTV on the same SDOF (dcfpb.opensees; optional: needs openseespy,
# `pip install -e .[opensees]`, else the stage is listed as skipped in reports/index.md).
opensees:
  records: [1063, 1503]                         # RSNs of the embedded FEMA P695 set
  dims: [1, 2]                                  # 1D: C1 along x; 2D: C1/C2 along x/y
  lengths_s: [20.0, 80.0, 180.0]                # each record cut or padded (free vibration) to these
  repeats: 3                                    # timed runs per program and case (median)
  time_noheat: true                             # also time FPBearingPTV with its heat sum skipped

# reports/index.md and the HTML report.
report:
  title: "Thesis figures and tables"
