//! Plain-text table of judged indices, failing rows marked (what `run`
//! prints).

use super::limits::IndexValue;
use crate::table::text::text_table;

/// Marker at the start of a failing row.
pub const FAIL_MARK: &str = "!!";

fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.4e}")
    }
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
        let kind = serde_json::to_value(r.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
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
}
