"""Response spectra of DCFP bearings over mu_n x Tb per ground-motion class (thesis chapter 4).

    from dcfpb.spectra import SpectraGrid, class_records, compute_spectra
    cr = class_records(["results/ground_motions/catalogue.nc"], ["NF65", "SD"])
    ds = compute_spectra(cr, SpectraGrid(models=("simplified", "precise")), precise_classes=["NF65"], threads=2)

Modules: ``grid`` (grid, eq 4-2 radii, section 4.3 limits), ``friction_table``
(mu0 from mu_n, Table 4-7), ``records`` (class members from the ingest
catalogues), ``batch`` (parallel batch kernel + serial twin), ``cube`` (the
xarray cube), ``stats`` (class means and ratios), ``selection`` (the Table 4-10
optimum rule), ``tables`` / ``plots`` / ``histories`` (report items).
"""

# what each public name is, imported on first use: a job that only gathers or draws (xarray) does not pay for
# the batch kernel's numba start-up by importing the package
_PUBLIC = {
    "RUN_1D": "batch",
    "RUN_2D": "batch",
    "RUN_ALL": "batch",
    "RUN_TXY": "batch",
    "batch_reference": "batch",
    "pack_records": "batch",
    "run_batch": "batch",
    "compute_spectra": "cube",
    "mu0_table": "friction_table",
    "SpectraGrid": "grid",
    "displacement_limits_mm": "grid",
    "radius_from_period_thesis": "grid",
    "within_limits": "grid",
    "ClassRecords": "records",
    "class_records": "records",
}


def __getattr__(name: str):
    if name in _PUBLIC:
        import importlib

        return getattr(importlib.import_module(f"{__name__}.{_PUBLIC[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "RUN_1D",
    "RUN_2D",
    "RUN_ALL",
    "RUN_TXY",
    "ClassRecords",
    "SpectraGrid",
    "batch_reference",
    "class_records",
    "compute_spectra",
    "displacement_limits_mm",
    "mu0_table",
    "pack_records",
    "radius_from_period_thesis",
    "run_batch",
    "within_limits",
]
