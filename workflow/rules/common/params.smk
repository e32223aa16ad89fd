# What a rule's params hold: the config keys it reads (config_subset) and the code versions of the
# modules it calls (code_version), so a change reruns exactly the rules that depend on it.

from snakemake.exceptions import WorkflowError

from dcfpb.audit.code_hash import code_version as _dcfpb_code_version

# --------------------------------------------------------------------------- params helpers
# Keys that only say how a figure is drawn: the rules that compute leave them out of their params
# (config_subset(..., drop=PRESENTATION)), so editing a plot line reruns only the rules that draw.
PRESENTATION = ("spectra.plot_Tb_s", "spectra.plot_mu_n", "spectra.fig_4_2_mu_n")
# Keys that only say how the work is split into jobs: a whole section given to config_subset leaves them out,
# so that only the rules that name them ("section.key") rerun when they change.
SCHEDULING = ("spectra.record_chunks", "decomposition.database.record_chunks", "ground_motions.peer_chunks")


def config_subset(*sections, drop=()):
    """{section: config[section]} for the given top-level sections: pass as `params: cfg=...`.

    A rule reads only the sections it declares here, so editing another section never reruns it;
    "section.key" (or "section.key.subkey") takes just that key (several keys of one section merge);
    ``drop``: "section.key" entries the rule does not read (e.g. PRESENTATION), left out of its
    params so that editing them does not rerun it either; a whole section leaves out its SCHEDULING keys.
    """
    out = {}
    for entry in sections:
        path = entry.split(".")
        node = config
        for part in path:
            if not isinstance(node, dict) or part not in node:
                raise WorkflowError(f"config_subset: no config section or key {entry!r}")
            node = node[part]
        target = out
        for part in path[:-1]:
            target = target.setdefault(part, {})
        target[path[-1]] = node
        if len(path) == 1:
            drop = (*drop, *(k for k in SCHEDULING if k.partition(".")[0] == path[0]))
    for entry in drop:
        out = _without(out, entry.split("."))
    return out


def _without(tree, path):
    """``tree`` (nested dicts) without the key at ``path``, copying only the dicts on the way."""
    if not isinstance(tree, dict) or path[0] not in tree:
        return tree
    if len(path) == 1:
        return {k: v for k, v in tree.items() if k != path[0]}
    return {**tree, path[0]: _without(tree[path[0]], path[1:])}


def period_label(tb_s):
    """The `{tb}` wildcard of a spectra period job: the isolation period in s as the config writes it (6, 4.5)."""
    return f"{float(tb_s):g}"


def code_version(*modules, extra=()):
    """Short hash of the source of the given dcfpb modules and everything they import in dcfpb.

    Pass as `params: code=code_version("dcfpb.bearing.simulate")`: editing the model library then
    reruns exactly the rules whose modules import the edited file.  A package stands for all its
    modules; the writers (dcfpb.audit.provenance, dcfpb.audit.pipeline) are always included, since they format
    every table.  Modules that do not exist yet hash as "missing", so a rule reruns when its module
    lands.  tests/test_code_versions.py checks that every rule's code covers what its script imports.
    """
    return _dcfpb_code_version(*modules, "dcfpb.audit.provenance", "dcfpb.audit.pipeline", extra=extra)
