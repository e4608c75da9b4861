//! `catalog.csv` and `catalog.md` of a catalogue sweep.

use std::fmt::Write;
use std::path::PathBuf;

use super::catalog_outcome::{count_by, CatalogRow, Outcome, OutcomeCounts};
use super::output_dir::{OutputDir, OutputError};

/// Header of `catalog.csv`.
pub const CATALOG_CSV_HEADER: &str =
    "object,tool,floor,goal_deg,outcome,objective,iterations,time_ms,reason";

/// Where [`write_catalog_files`] put the two files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CatalogFiles {
    pub csv: PathBuf,
    pub markdown: PathBuf,
}

/// One CSV line per row; empty fields where a value does not apply, reasons quoted (they
/// contain commas and semicolons).
pub fn catalog_csv(rows: &[CatalogRow]) -> String {
    let mut out = String::from(CATALOG_CSV_HEADER);
    out.push('\n');
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{:.3},{},{},{},{:.3},{}",
            csv_field(&r.object),
            csv_field(&r.tool),
            csv_field(&r.floor),
            r.goal_theta_o_rad.to_degrees(),
            r.outcome,
            r.objective.map_or(String::new(), |j| format!("{j:.12e}")),
            r.iterations.map_or(String::new(), |n| n.to_string()),
            r.time_ms,
            csv_field(&r.reason)
        );
    }
    out
}

/// RFC 4180 quoting when the field needs it.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// The counts line, counts per floor, tool and object, then the table of all rows.
pub fn catalog_markdown(rows: &[CatalogRow]) -> String {
    let mut out = String::from("# Catalogue sweep\n\n");
    let counts = OutcomeCounts::of(rows);
    let _ = writeln!(out, "**{} combinations: {counts}**\n", counts.total());
    push_group_table(&mut out, "floor", &count_by(rows, |r| &r.floor));
    push_group_table(&mut out, "tool", &count_by(rows, |r| &r.tool));
    push_group_table(&mut out, "object", &count_by(rows, |r| &r.object));
    out.push_str("## All combinations\n\n");
    out.push_str(
        "| object | tool | floor | goal [°] | outcome | J | iterations | time [ms] | reason |\n",
    );
    out.push_str("|---|---|---|---:|---|---:|---:|---:|---|\n");
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.1} | {} | {} | {} | {:.1} | {} |",
            md_cell(&r.object),
            md_cell(&r.tool),
            md_cell(&r.floor),
            r.goal_theta_o_rad.to_degrees(),
            r.outcome,
            r.objective.map_or(String::new(), |j| format!("{j:.6}")),
            r.iterations.map_or(String::new(), |n| n.to_string()),
            r.time_ms,
            md_cell(&r.reason)
        );
    }
    out
}

fn push_group_table(out: &mut String, kind: &str, groups: &[(&str, OutcomeCounts)]) {
    let _ = writeln!(out, "## Per {kind}\n");
    let _ = write!(out, "| {kind} |");
    for outcome in Outcome::ALL {
        let _ = write!(out, " {outcome} |");
    }
    out.push_str("\n|---|---:|---:|---:|---:|\n");
    for (id, counts) in groups {
        let _ = write!(out, "| {} |", md_cell(id));
        for outcome in Outcome::ALL {
            let _ = write!(out, " {} |", counts.get(outcome));
        }
        out.push('\n');
    }
    out.push('\n');
}

/// A table cell: pipes escaped, line breaks flattened.
fn md_cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// Stages `catalog.csv` and `catalog.md` in `out` (the caller commits). Errors name the file.
pub fn write_catalog_files(
    rows: &[CatalogRow],
    out: &mut OutputDir,
) -> Result<CatalogFiles, OutputError> {
    Ok(CatalogFiles {
        csv: out.write("catalog.csv", catalog_csv(rows).as_bytes())?,
        markdown: out.write("catalog.md", catalog_markdown(rows).as_bytes())?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<CatalogRow> {
        let planned = CatalogRow {
            object: "O1".into(),
            tool: "T1".into(),
            floor: "S3".into(),
            goal_theta_o_rad: 60f64.to_radians(),
            outcome: Outcome::Planned,
            objective: Some(5050.5),
            iterations: Some(22),
            time_ms: 108.0,
            reason: String::new(),
        };
        let refused = CatalogRow {
            floor: "S1".into(),
            outcome: Outcome::Refused,
            objective: None,
            iterations: None,
            reason: "infeasible start: friction at A: needs mu_A >= 0.367 | \"x\"".into(),
            ..planned.clone()
        };
        vec![planned, refused]
    }

    #[test]
    fn csv_quotes_reasons_and_leaves_missing_values_empty() {
        let csv = catalog_csv(&rows());
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], CATALOG_CSV_HEADER);
        assert!(
            lines[1].starts_with("O1,T1,S3,60.000,planned,5.0505"),
            "{}",
            lines[1]
        );
        assert!(lines[2].contains(",refused,,,108.000,\"infeasible start: friction"));
        assert!(lines[2].ends_with("\"\"x\"\"\""), "{}", lines[2]);
    }

    #[test]
    fn markdown_has_counts_groups_and_rows() {
        let md = catalog_markdown(&rows());
        assert!(md.contains("**2 combinations: 1 planned / 1 refused / 0 infeasible / 0 failed**"));
        assert!(md.contains("## Per floor") && md.contains("| S1 | 0 | 1 | 0 | 0 |"));
        assert!(md.contains("## Per tool") && md.contains("| T1 | 1 | 1 | 0 | 0 |"));
        assert!(md.contains("mu_A >= 0.367 \\| \"x\""));
    }
}
