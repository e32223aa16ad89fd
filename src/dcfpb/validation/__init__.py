"""Validation runs against the laboratory tables of chapters 2-3.

Modules: ``tables`` (CSV loaders of Tables 2-1/2-2/2-3/3-1/3-2 and the thesis
values), ``lab_protocols`` (1D sine protocols), ``orbits`` (2D input orbits),
``runs`` (test sequences and orbit runs with the three friction models),
``calibrate`` (mu_n <-> mu0), ``gaps`` (thesis-vs-model table), ``figures``.
"""
