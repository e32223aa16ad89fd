# Tiny configuration that runs the whole DAG in CI in a few minutes:
#   snakemake --cores 2 --configfile config/test.yaml
# It is merged on top of config/config.yaml (nested sections are updated key by key, lists are
# replaced), so it only lists what it changes: a few short records, a 2x2 spectra grid.

ground_motions:
  fema_sets: [nearfield_pulse]

validation:
  dependency_tests: [T02, T05, T09, T11]
  asce_tests: [T01, T02, T03]
  orbits: [M1, M2, M4, M6, L1, L4]
  response: {records: [NCC, TSD], pgv_mm_s: [750]}

spectra:
  mu_n: [0.045, 0.09]
  Tb_s: [3, 6]
  classes: [NF65, NF75]
  records_per_class: 2
  record_chunks: 2   # six records: two chunks still gather, with half the jobs' start-up
  selection_mu_n: [0.045, 0.06, 0.09]
  histories:
    fig_4_9: {mu_n: [0.045, 0.09], Tb_s: 6}
    fig_4_10: {mu_n: 0.045, Tb_s: [3, 6]}
  fig_4_2_mu_n: 0.045

dependency:   # NCC is not in the test catalogue (nearfield_pulse only): it exercises the "unavailable" path
  study: {records: [NCC, RSN1063], pgv_mm_s: [250, 1000], hysteresis_records: [RSN1063]}
  appendix_a: {records: [NCC, RSN1063]}
  appendix_b: {records: [NCC, RSN1063], phi_mm: [100]}

decomposition:   # NCC is not in the test catalogue: it exercises the "unavailable" path
  records: [NCC, RSN723, RSN1063]
  pgv_mm_s: [500, 1000]
  history_case: {record: RSN723, pgv_mm_s: 750}
  database: {records: [723, 1063, 828, 182], record_chunks: 2,   # four records: two chunks still gather
             bis: {mu0: [0.135], Rs_mm: [8000], phi_mm: [200]}}

diagnosis:   # two short tests, two planted cases + one null + one out-of-catalogue case + one shape variant, one model for the thesis case
  lab: {tests: [T05, T09]}
  bench: {effects: [static_friction, rig_inertia_friction], strengths: [strong], n_null: 1, chunks: 2,
          unmodelled: [direction_asymmetry], variants: [wear_stepwise]}
  thesis_case: {models: [simplified], pairs: false}

design:   # the 2x2 grid's two NF65 records move 650-850 mm at mu_n 0.045: 1000 mm lets the example have an optimum
  example: {d_max_mm: 1000}

code_check:   # fewer pairs from the small test catalogue, no emulated lab
  suite: {pairs: 7, periods: 6, max_per_event: 4}
  lab_check: false

opensees:   # one short case (the stage runs only where openseespy is installed)
  records: [1063]
  dims: [1]
  lengths_s: [5.0]
  repeats: 1

report:
  title: "Thesis figures and tables (test configuration)"
