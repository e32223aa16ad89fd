"""Rule write_chapter2_records: which thesis records each chapter 2.5 / appendix study found or missed."""
import pandas as pd
import xarray as xr

from dcfpb.dependency_study import availability_frame, records_from_dataset
from dcfpb.pipeline import script_logging
from dcfpb.provenance import write_table

with script_logging(snakemake) as log:
    frames = []
    for study in ("dependency", "appendix_a", "appendix_b"):
        with xr.open_dataset(snakemake.input[study]) as ds:
            frame = availability_frame(records_from_dataset(ds))
        frame.insert(0, "study", study)
        frames.append(frame)
    table = pd.concat(frames, ignore_index=True)
    write_table(table, snakemake.output[0], snakemake.rule, snakemake.params.cfg, list(snakemake.input),
                title="Chapter 2.5 / Appendices A-B: thesis records found in the catalogues or unavailable")
    log.info("%d rows, %d unavailable", len(table), int((table.status != "present").sum()))
