//! Scenarios: TOML files, catalogue entries, overrides (being written).
