"""dcfpb next to its peer tool, OpenSees FPBearingPTV (Kumar et al. 2015): agreement and speed.

Modules, each with one job:

* ``loader``   import openseespy (preloads its bundled BLAS on Linux), ``opensees_status()``;
* ``opensees`` the dcfpb SDOF rebuilt with FPBearingPTV: ``run_fpbearingptv(ag_x_g, ag_y_g, ...)``;
* ``emulate``  FPBearingPTV's modelling choices switched on in dcfpb through its hooks;
* ``compare``  the comparison bearing, record windows, agreement metrics, one case end to end;
* ``study``    every case run: the main and explanation tables, the facts of the run;
* ``report``   the text of reports/opensees/opensees.md from those tables;
* ``outputs``  the files of reports/opensees/ written with provenance and read back;
* ``stage``    the opensees stage's rule work.

openseespy is optional (``pip install -e .[opensees]``); everything but ``opensees`` and
``study.run_study`` works without it.
"""

from .loader import opensees_status

__all__ = ["opensees_status"]
