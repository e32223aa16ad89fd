# JSON-schema fragment for the `ingest:` key of config/config.yaml.
# Paste under properties: of the pipeline schema; the band tables share the YAML anchor &bands.
# Defaults: dcfpb.ground_motions.config.DEFAULT_CONFIG.
ingest:
  type: object
  additionalProperties: false
  properties:
    distance_classes: &bands
      description: "band table: name -> [lo, hi] (null = open); NF distance band is split by nf_magnitude_bands"
      type: object
      additionalProperties: false
      required: [closed, bands]
      properties:
        closed: {enum: [left, right], description: "left: lo <= x < hi; right: lo < x <= hi"}
        bands:
          type: object
          minProperties: 1
          additionalProperties:
            type: array
            items: {type: [number, "null"]}
            minItems: 2
            maxItems: 2
    sources:
      type: array
      items: {enum: [fema_p695, nga_west2, peer]}
      minItems: 1
      uniqueItems: true
    fema_sets:
      type: array
      items: {enum: [farfield, nearfield_pulse, nearfield_no_pulse]}
      uniqueItems: true
    nga_west2_dir: {type: string, description: "folder of the shipped NGA-West2 thesis records (AT2 files + SOURCES.csv)"}
    peer_dir: {type: string, description: "folder of PEER downloads (_SearchResults.csv + AT2, or the .zip), or of AT2 files + metadata CSV"}
    peer_metadata: {type: string, description: "metadata CSV, relative to peer_dir unless absolute; used when present"}
    peer_apply_scale_factor: {type: boolean, description: "multiply each PEER record by its download's Scale Factor (default: records as recorded)"}
    thesis_tables_dir: {type: string, description: "folder of thesis_table_*.csv"}
    filters:
      type: object
      additionalProperties: false
      properties:
        M_min: {type: number, description: "keep M >= M_min"}
        pgv_c1_min_mm_s: {type: number, minimum: 0, description: "keep PGV-C1 >= this, mm/s"}
    nf_magnitude_bands: *bands
    magnitude_bands: *bands
    nehrp_vs30_m_s: *bands
    mechanism_classes:
      type: object
      additionalProperties: {type: string}
      description: "fault mechanism (lower case, '-'/'_' as space) -> class SS/N/R"
    orbit_inner_fraction: {type: number, minimum: 0, exclusiveMaximum: 1}
    pgd_baseline: {enum: [none, linear_velocity]}
    thesis_class_tables:
      type: object
      additionalProperties: {type: string}
      description: "thesis CSV file name -> main class it lists"
