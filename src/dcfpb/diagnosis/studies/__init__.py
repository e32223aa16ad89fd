"""The diagnosis applied to the thesis's own numbers (the engine is the parent package).

* ``thesis_case``       the thesis's experiment-derived scalars as the measurements, and our model's
                        value of each;
* ``thesis_case_fit``   which catalogue effect (or pair) explains our model's gap to them;
* ``thesis_case_report`` reports/diagnosis/thesis_case.md and its table;
* ``reproduction_gap``  a calibration study: which implementation choice makes our T05 calibration
                        reproduce the thesis's published mu0 (reports/diagnosis/reproduction_gap.md);
* ``orbit_prefix``      the first steps of a protocol run, the same as in the whole run (both studies
                        read zero points only up to some step).
"""
