//! Plain-text tables of judged indices, failing rows marked (what `run`
//! prints): every index ([`render_table`]), or the verdict, the failures
//! and the worst index of each kind ([`render_verdict`]).

use super::limits::{IndexKind, IndexValue};
use crate::table::text::{significant, text_table};

/// Marker at the start of a failing row.
pub const FAIL_MARK: &str = "!!";

fn number(x: f64) -> String {
    significant(x)
}

/// The rows over their limit.
pub fn failing(rows: &[IndexValue]) -> impl Iterator<Item = &IndexValue> {
    rows.iter().filter(|r| r.pass == Some(false))
}

/// Per kind (in [`IndexKind::ALL`] order), the row nearest to or furthest
/// over its limit: the highest utilisation, or for a kind without a limit
/// the largest |value|.
pub fn worst_per_kind(rows: &[IndexValue]) -> Vec<&IndexValue> {
    let key = |r: &IndexValue| r.utilisation.unwrap_or(r.value.abs());
    IndexKind::ALL
        .iter()
        .filter_map(|k| {
            rows.iter()
                .filter(|r| r.kind == *k && r.value.is_finite())
                .max_by(|a, b| key(a).total_cmp(&key(b)))
        })
        .collect()
}

/// The compact view of `run`: a verdict line, every failing row, then the
/// worst row of each kind ([`worst_per_kind`]).
pub fn render_verdict(rows: &[IndexValue]) -> String {
    let fails: Vec<IndexValue> = failing(rows).cloned().collect();
    let mut t = if fails.is_empty() {
        format!(
            "all {} indices within their limits
",
            rows.len()
        )
    } else {
        format!(
            "{} of {} indices exceed their limits:
{}",
            fails.len(),
            rows.len(),
            render_table(&fails)
        )
    };
    let worst: Vec<IndexValue> = worst_per_kind(rows).into_iter().cloned().collect();
    t.push_str(&format!(
        "\nworst index of each kind (every index: --all-indices, or summary.json):\n{}",
        render_table(&worst)
    ));
    t
}

/// Renders `rows` as an aligned text table with columns index, at, value,
/// unit, limit, utilisation, status, grade and source. Failing rows start
/// with [`FAIL_MARK`] and read `FAIL`; rows without a limit read `-`.
pub fn render_table(rows: &[IndexValue]) -> String {
    let header = [
        "", "index", "at", "value", "unit", "limit", "util.", "status", "grade", "source",
    ];
    let mut cells: Vec<[String; 10]> = vec![header.map(str::to_string)];
    for r in rows {
        let kind = r.kind.name();
        let status = match r.pass {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "-",
        };
        cells.push([
            if r.pass == Some(false) { FAIL_MARK } else { "" }.to_string(),
            kind,
            r.name.clone(),
            number(r.value),
            r.unit.to_string(),
            r.limit.map_or("-".to_string(), number),
            r.utilisation
                .map_or("-".to_string(), |u| format!("{:.0}%", 100.0 * u)),
            status.to_string(),
            r.grade.unwrap_or("-").to_string(),
            r.source.clone(),
        ]);
    }
    let cells: Vec<Vec<String>> = cells.into_iter().map(Vec::from).collect();
    text_table(&cells, usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::indices::limits::{IndexKind, Limits};

    #[test]
    fn failing_rows_are_marked() {
        let l = Limits::defaults();
        let rows = [
            l.judge(
                IndexKind::BridgeVerticalAcceleration,
                "span1.midspan",
                4.722,
                None,
            ),
            l.judge(IndexKind::SperlingVertical, "car1.centre", 2.4, None),
            l.judge(IndexKind::ImpactCoefficient, "span1.midspan", 1.08, None),
        ];
        let t = render_table(&rows);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[1].starts_with(FAIL_MARK) && lines[1].contains("FAIL"));
        assert!(!lines[2].starts_with(FAIL_MARK) && lines[2].contains("pass"));
        assert!(lines[3].contains("no limit"));
    }

    #[test]
    fn values_and_limits_keep_four_significant_digits() {
        // 1.53 per mille against 1.5: printed apart (once "0.0015 | 0.0015").
        let l = Limits::defaults();
        let r = l.judge(IndexKind::BeamEndRotation, "beam0.span0.end", 0.00153, None);
        let t = render_table(&[r]);
        assert!(t.contains("0.001530") && t.contains("0.001500"), "{t}");
    }

    #[test]
    fn verdict_lists_failures_and_the_worst_of_each_kind() {
        let l = Limits::defaults();
        let rows = [
            l.judge(
                IndexKind::BeamEndRotation,
                "beam0.span0.start",
                0.0012,
                None,
            ),
            l.judge(IndexKind::BeamEndRotation, "beam0.span0.end", 0.00153, None),
            l.judge(IndexKind::BeamEndRotation, "beam0.span1.end", 0.00160, None),
            l.judge(IndexKind::SperlingVertical, "car0.centre", 1.8, None),
            l.judge(IndexKind::SperlingVertical, "car1.centre", 2.1, None),
            l.judge(
                IndexKind::ImpactCoefficient,
                "beam0.span0.midspan",
                1.02,
                None,
            ),
        ];
        assert_eq!(failing(&rows).count(), 2);
        let worst: Vec<&str> = worst_per_kind(&rows)
            .iter()
            .map(|r| r.name.as_str())
            .collect();
        assert_eq!(
            worst,
            ["beam0.span1.end", "beam0.span0.midspan", "car1.centre"]
        );
        let t = render_verdict(&rows);
        assert!(t.starts_with("2 of 6 indices exceed their limits:"), "{t}");
        // Verdict line, 2 failing rows with header, blank, heading, 3 worst with header.
        assert_eq!(t.lines().count(), 1 + 3 + 1 + 1 + 4, "{t}");
        let ok = render_verdict(&rows[3..]);
        assert!(ok.starts_with("all 3 indices within their limits"), "{ok}");
    }
}
