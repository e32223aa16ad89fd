"""Rule simulate_histories: d(t) of NF65 pulse records for Figs 4-8/4-9 (mu_n varies) and 4-10 (Tb varies)."""
import xarray as xr

from dcfpb.ground_motions import load_record
from dcfpb.ground_motions.catalogue import catalogue_rows, open_catalogue
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.histories import displacement_histories, first_present

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg)
    mu0 = xr.load_dataset(snakemake.input.mu0)
    where = {}
    for path in snakemake.input.catalogues:
        for row in catalogue_rows(open_catalogue(path)):
            where.setdefault(row["rsn"], (path, row))
    h = opt["histories"]
    for key, out, vary in (("fig_4_9", snakemake.output.fig_4_9, "mu_n"), ("fig_4_10", snakemake.output.fig_4_10, "Tb_s")):
        spec = h[key]
        wanted = spec["rsn"]
        rsn = first_present(wanted, where)
        if rsn is None:
            # fall back to the first NF65 pulse record present (thesis Figs 4-9/4-10 use NF65 pulse records)
            pulses = sorted(r for r, (_, row) in where.items() if row["class"] == "NF65" and row["pulse"] == 1)
            if not pulses:
                raise ValueError(f"spectra.histories.{key}: none of RSN {wanted} and no NF65 pulse record present")
            rsn = pulses[0]
        log.info("%s: RSN %s (wanted %s)", key, rsn, wanted)
        if vary == "mu_n":
            cells = [(float(m), float(spec["Tb_s"])) for m in spec["mu_n"]]
        else:
            cells = [(float(spec["mu_n"]), float(t)) for t in spec["Tb_s"]]
        cells = [c for c in cells if c[0] in grid.mu_n and c[1] in grid.Tb_s] or \
            [(grid.mu_n[0], grid.Tb_s[len(grid.Tb_s) // 2])]
        ds = displacement_histories(load_record(rsn, where[rsn][0]), grid, mu0, cells, h["model"])
        ds.attrs["wanted_rsn"] = ",".join(str(w) for w in wanted)
        ds = stamp_dataset(ds, snakemake.rule, cfg, list(snakemake.input), action=f"{key} histories, RSN {rsn}",
                           output=out)
        write_netcdf(ds, out)
