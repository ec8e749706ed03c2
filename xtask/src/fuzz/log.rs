//! `fuzz/log.tsv`: one row per run appended, read back and totalled per target.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};

use super::TARGETS;

/// One line of `fuzz/log.tsv`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LogRow {
    /// Fuzz target.
    pub target: String,
    /// Wall-clock seconds of the run.
    pub seconds: u64,
    /// Inputs executed.
    pub executions: u64,
    /// Final edge coverage.
    pub cov: u64,
    /// Final feature coverage.
    pub ft: u64,
    /// Artifact names of the crashes and hangs it found.
    pub crashes: Vec<String>,
}

const LOG_HEADER: &str = "target\tseconds\texecutions\tcov\tft\tcrashes\n";

pub(super) fn append_log(path: &Path, row: &LogRow) -> Result<()> {
    use std::io::Write;
    let fresh = !path.exists();
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    if fresh {
        f.write_all(LOG_HEADER.as_bytes())?;
    }
    writeln!(
        f,
        "{}\t{}\t{}\t{}\t{}\t{}",
        row.target,
        row.seconds,
        row.executions,
        row.cov,
        row.ft,
        row.crashes.join(",")
    )?;
    Ok(())
}

pub(super) fn read_log(path: &Path) -> Result<Vec<LogRow>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read {} (no fuzz run logged yet?)", path.display()))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        let num = |k: usize| -> Result<u64> {
            f.get(k).and_then(|v| v.parse().ok()).with_context(|| {
                format!(
                    "{}:{}: column {} is no number",
                    path.display(),
                    i + 1,
                    k + 1
                )
            })
        };
        rows.push(LogRow {
            target: f[0].to_owned(),
            seconds: num(1)?,
            executions: num(2)?,
            cov: num(3)?,
            ft: num(4)?,
            crashes: f
                .get(5)
                .filter(|c| !c.is_empty())
                .map(|c| c.split(',').map(str::to_owned).collect())
                .unwrap_or_default(),
        });
    }
    Ok(rows)
}

/// Totals per target as a Markdown table: runs, seconds, executions, the last run's coverage
/// (the corpus carries over, so the last run's is the coverage reached), and findings.
pub(super) fn summary(rows: &[LogRow]) -> String {
    let mut by: BTreeMap<&str, (u64, u64, u64, u64, u64, usize)> = BTreeMap::new();
    for r in rows {
        let e = by.entry(&r.target).or_default();
        e.0 += 1;
        e.1 += r.seconds;
        e.2 += r.executions;
        e.3 = r.cov;
        e.4 = r.ft;
        e.5 += r.crashes.len();
    }
    let mut out = String::from(
        "| target | runs | seconds | executions | final cov | final ft | crashes/hangs found |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    for t in TARGETS {
        if let Some((runs, secs, execs, cov, ft, crashes)) = by.get(t) {
            out += &format!("| `{t}` | {runs} | {secs} | {execs} | {cov} | {ft} | {crashes} |\n");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_totals_per_target() {
        let row = |t: &str, s, e, cov, crashes: &[&str]| LogRow {
            target: t.into(),
            seconds: s,
            executions: e,
            cov,
            ft: cov * 3,
            crashes: crashes.iter().map(|c| c.to_string()).collect(),
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.tsv");
        for r in [
            row("scene", 60, 1000, 10, &["crash-ab"]),
            row("ies", 600, 50_000, 20, &[]),
            row("scene", 120, 3000, 12, &[]),
        ] {
            append_log(&path, &r).unwrap();
        }
        let rows = read_log(&path).unwrap();
        assert_eq!(rows[0], row("scene", 60, 1000, 10, &["crash-ab"]));
        let table = summary(&rows);
        // Targets in run order; the last run's coverage, summed time and executions.
        let lines: Vec<&str> = table.lines().skip(2).collect();
        assert_eq!(
            lines,
            [
                "| `ies` | 1 | 600 | 50000 | 20 | 60 | 0 |",
                "| `scene` | 2 | 180 | 4000 | 12 | 36 | 1 |"
            ]
        );
    }
}
