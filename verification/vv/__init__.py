"""The V&V harness: recording what cases measure (record), baselines, the report and the
`scripts/vv` command line (cli)."""
