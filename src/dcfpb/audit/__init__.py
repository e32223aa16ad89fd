"""The reproducibility machinery: provenance of every output and its verification, the config
schema and its strict reader, code versions, the numba cache, the stage table, report checks."""
