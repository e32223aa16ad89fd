# The study for your own site and bearing: records as PEER delivers them, the friction law fitted
# to your bearing's tests, response spectra over mu_n x Tb, the Table 4-10-style selection and the
# preliminary design of section 4.7.1.  Merged on top of config/config.yaml:
#
#   snakemake --cores 2 --configfile config/examples/project.yaml
#
# Every step and its command: config/examples/README.md.  Run it in a copy of the checkout: the
# reports/ it writes then describe your project, not the thesis.

model:
  # The law file written by `dcfpb fit my_tests/ --out config/examples/my_bearing.yaml`.  The one
  # shipped here was fitted to EMULATED tests (dcfpb lab, Table 2-2 protocols, phi300 slider,
  # half the thesis velocity dependency, 80 % of the heat into the plates): replace it with yours.
  law: config/examples/emulated_bearing.yaml

friction:
  mu0_source: calibrated     # the thesis's published mu0 points belong to the thesis law only

ground_motions:
  # Add "peer" once your PEER NGA-West2 download (AT2 files + _SearchResults.csv, as a folder or
  # the .zip) is in data/raw/peer/: `dcfpb gm wanted --class LD` lists the RSNs the thesis used.
  sources: [fema_p695]

spectra:
  phi_mm: 300.0              # the slider of the tested bearing (the thesis: 100 mm, section 4.3)
  classes: [NF65, NF70, NF75, SD, LD]
  models: [simplified]       # the law was fitted with the simplified model
  precise_classes: []

design:
  table_Tb_s: [3, 6, 9]
  model: simplified
  example: {class: NF65, d_max_mm: 400, Ts_s: 0.5, aspect: 2}   # your limits: d-max (mm), Ts (s), H/B
