//! libFuzzer's output read back: the executions, coverage and features of one run.

/// The numbers of one libFuzzer run, read from its output.
#[derive(Debug, Default, PartialEq)]
pub(super) struct Stats {
    /// Inputs executed (`stat::number_of_executed_units`, else the last `#N`).
    pub executions: u64,
    /// Code edges covered at the end (`cov:`).
    pub cov: u64,
    /// Features covered at the end (`ft:`).
    pub ft: u64,
    /// Peak resident memory in MB (`stat::peak_rss_mb`), if printed.
    pub peak_rss_mb: Option<u64>,
    /// Whether the run ended normally (`DONE`) rather than on a crash or hang.
    pub done: bool,
}

/// Reads libFuzzer's status lines (`#N  DONE  cov: X ft: Y …`, or the last `#N … cov:` line of a
/// run that stopped on a crash) and the `-print_final_stats=1` lines.
pub(super) fn parse_stats(output: &str) -> Stats {
    let mut stats = Stats::default();
    for line in output.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix('#') {
            let mut words = rest.split_whitespace();
            let Some(n) = words.next().and_then(|n| n.parse().ok()) else {
                continue;
            };
            let words: Vec<&str> = words.collect();
            let after = |key: &str| {
                let at = words.iter().position(|w| *w == key)?;
                words.get(at + 1)?.parse().ok()
            };
            if let (Some(cov), Some(ft)) = (after("cov:"), after("ft:")) {
                stats.executions = n;
                stats.cov = cov;
                stats.ft = ft;
                stats.done = words.first() == Some(&"DONE");
            }
        } else if let Some(v) = line.strip_prefix("stat::number_of_executed_units:") {
            if let Ok(v) = v.trim().parse() {
                stats.executions = v;
            }
        } else if let Some(v) = line.strip_prefix("stat::peak_rss_mb:") {
            stats.peak_rss_mb = v.trim().parse().ok();
        }
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn libfuzzer_statistics() {
        // The end of a real 60 s run of `ies`, shortened.
        let done = "\
#40048\tREDUCE cov: 2674 ft: 7855 corp: 1124/1560Kb lim: 24337 exec/s: 667 rss: 435Mb L: 69/24337 MS: 4 EraseBytes-
#40100\tDONE   cov: 2674 ft: 7858 corp: 1125/1565Kb lim: 24337 exec/s: 657 rss: 435Mb
Done 40100 runs in 61 second(s)
stat::number_of_executed_units: 40100
stat::average_exec_per_sec:     657
stat::new_units_added:          1673
stat::slowest_unit_time_sec:    0
stat::peak_rss_mb:              435
";
        assert_eq!(
            parse_stats(done),
            Stats {
                executions: 40100,
                cov: 2674,
                ft: 7858,
                peak_rss_mb: Some(435),
                done: true
            }
        );
        // A crash: no DONE line; the executed units are printed after the report.
        let crash = "\
#103\tINITED cov: 2255 ft: 4513 corp: 85/132Kb exec/s: 103 rss: 84Mb
#512\tpulse  cov: 2260 ft: 4600 corp: 90/140Kb lim: 4096 exec/s: 256 rss: 90Mb
==1234== ERROR: libFuzzer: deadly signal
stat::number_of_executed_units: 530
";
        let s = parse_stats(crash);
        assert_eq!(
            (s.executions, s.cov, s.ft, s.done),
            (530, 2260, 4600, false)
        );
    }
}
