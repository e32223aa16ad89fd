"""Validation runs against the laboratory tables of chapters 2-3.

The laboratory tables (Tables 2-1/2-2/2-3/3-1/3-2, the thesis values) are read by
``dcfpb.thesis.lab_tests``, their displacement protocols and orbits made by ``dcfpb.bearing.protocols`` and
``dcfpb.bearing.orbits``, so the emulated laboratory uses them without this stage.  Modules:
``runs`` (test sequences and orbit runs with the three friction models),
``calibrate`` (mu_n <-> mu0), ``gaps`` (thesis-vs-model table), ``figures``.
"""
