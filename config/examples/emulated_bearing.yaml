# dcfpb law file: emulated_phi300, fitted by `dcfpb fit` to 11 tests (EMULATED); held-out NRMSE 0.0031 (base law with mu0 alone: 0.0909).
# mu = mu0 gamma(sigma MPa) alpha(v mm/s) beta(T degC), eq 2-7; forms in dcfpb.bearing.friction.
dcfpb_law_file: 1
name: emulated_phi300
mu0: 0.0749164724828725
pressure:
  form: power_plus_const
  coeffs:
  - 2.03
  - -0.18992549835963646
  - 0.068
velocity:
  form: one_minus_exp
  coeffs:
  - 0.27458026568402916
  - 0.01896728862475836
temperature:
  form: exp
  coeffs:
  - 1.13
  - 0.006992855881388364
heat_partition: 0.8022108013590558
model: simplified
fit:
  base_law: thesis
  free:
  - mu0
  - pressure.c1
  - velocity.c0
  - velocity.c1
  - temperature.c1
  - heat_partition
  heldout_nrmse: 0.0030696622601792465
  heldout_nrmse_base_law: 0.09093781829805998
  fit_nrmse: 0.003056168237741339
  uncertainty:
    mu0:
      value: 0.0749164724828725
      se: 8.123612022052657e-05
    pressure.c1:
      value: -0.18992549835963646
      se: 0.0002690760341846674
    velocity.c0:
      value: 0.27458026568402916
      se: 0.00048360886500601886
    velocity.c1:
      value: 0.01896728862475836
      se: 0.00010524168576101802
    temperature.c1:
      value: 0.006992855881388364
      se: 3.3142710071316337e-06
    heat_partition:
      value: 0.8022108013590558
      se: 0.00017334519895349735
  warnings:
  - 'mu0 and pressure.c1 are strongly correlated (correlation -0.954): their errors
    trade off, quote them together (each is still determined to +-0.1 %)'
  emulated: true
  tests:
  - file: lab/phi300_2-2_T01.nc
    sha256: 4f775f96a24022c7601276b845dcf4e32a4b81746d369b87f3fcc67e958d2d02
  - file: lab/phi300_2-2_T02.nc
    sha256: c7e61a1770cc4d3463820c96a51e439a65330dbcaa2befa428822b27c6ed3922
  - file: lab/phi300_2-2_T03.nc
    sha256: d94fd70c50197137b22875544512f704b4a1ca5ff9106c5fe1f2cd4406755ea7
  - file: lab/phi300_2-2_T04.nc
    sha256: 8946b1ff8c2959ffbec2efc6f9e830eb48e58bdf1f131e32c69e61de60770d19
  - file: lab/phi300_2-2_T05.nc
    sha256: f42ff94f129d9b8c5d4008d599951ab85a68f28e8e78af3223e722df1757527a
  - file: lab/phi300_2-2_T06.nc
    sha256: 26211930b662010c5b742792b9d9b17861ddabc577be01dc3b09cadfb96422bb
  - file: lab/phi300_2-2_T07.nc
    sha256: 097e07ebf78474c44ca23483e6a0fd75a7dbde41bf6265206846232a0b49a021
  - file: lab/phi300_2-2_T08.nc
    sha256: 65b7e063eeba563d8b32477baf8f54b919e63b85257756844533362e18f79d79
  - file: lab/phi300_2-2_T09.nc
    sha256: 8aa804c243ea4398f7b9d7a49fd0f378a4d2de1f33fa0bdcd56ca8505ed2fbf6
  - file: lab/phi300_2-2_T10.nc
    sha256: 3aae8e99a7d50a14a5496905eafa32938f6e02699c95f3908d48fdbbb7f86c2f
  - file: lab/phi300_2-2_T11.nc
    sha256: 23817b0c8efb663107bb61a83fcaae719448b4c92859c191307b379281ff2a0e
  code_version: 27c72597d86468d6
