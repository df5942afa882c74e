//! Monte Carlo statistics of a sweep: the rows of a grid grouped over its
//! *sample axes* (by default `irregularity.seed`), one row of statistics
//! per group — what a study over random roughness reports instead of one
//! lucky realisation (`stats.csv` and `stats.jsonl` beside the results,
//! `docs/sweeps.md`).
//!
//! Per group (the points sharing the values of every other axis) and per
//! numeric results column: mean, sample standard deviation (n − 1), the 5,
//! 50 and 95 % quantiles, minimum and maximum over the cases with status
//! `ok` and a finite value. Quantiles interpolate linearly between order
//! statistics: Q(p) = x₍ⱼ₎ + (h − j)(x₍ⱼ₊₁₎ − x₍ⱼ₎), h = (n − 1) p, j = ⌊h⌋
//! (Hyndman & Fan 1996, definition 7; NumPy's and R's default). Boolean
//! columns (`lift_off`) give the fraction of `true`.

use super::results::{CASE_ID_COLUMN, ERROR_COLUMN, STATUS_COLUMN};
use serde_json::Value;
use std::collections::HashMap;

/// The statistics of each numeric column, as column-name suffixes.
pub const NUMERIC_STATISTICS: [&str; 7] = ["mean", "std", "p05", "p50", "p95", "min", "max"];
/// The statistic of a boolean column: the fraction of `true`.
pub const BOOLEAN_STATISTIC: &str = "fraction";
/// The count columns after the group's axes.
pub const COUNT_COLUMNS: [&str; 3] = ["n_cases", "n_ok", "n_failed"];

/// The statistics table: columns (the group axes, [`COUNT_COLUMNS`], then
/// `<column>_<statistic>` for each results column in results order) and
/// one row of JSON values per group, groups in the order of their first
/// case. Missing statistics (no finite sample; a standard deviation of one
/// sample) are `null`.
#[derive(Debug, Clone, PartialEq)]
pub struct StatsTable {
    /// Column names.
    pub columns: Vec<String>,
    /// One row per group, one value per column.
    pub rows: Vec<Vec<Value>>,
}

/// The linear-interpolation quantile `p` ∈ [0, 1] of sorted, non-empty
/// samples (Hyndman & Fan definition 7).
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let j = h.floor() as usize;
    match sorted.get(j + 1) {
        Some(&next) => sorted[j] + (h - j as f64) * (next - sorted[j]),
        None => sorted[j],
    }
}

/// What a results column holds across the sweep's `ok` rows.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Numeric,
    Boolean,
}

/// The statistics of `rows` (JSON values, one per `header` column: the
/// results rows) grouped over the axes `over`; `axes` are the grid's axis
/// keys (the header columns after `case_id`).
pub fn statistics(
    header: &[String],
    axes: &[String],
    over: &[String],
    rows: &[Vec<Value>],
) -> StatsTable {
    let col = |name: &str| header.iter().position(|h| h == name);
    let status = col(STATUS_COLUMN);
    let is_ok = |r: &[Value]| status.is_some_and(|s| r[s] == "ok");
    let group_cols: Vec<usize> = axes
        .iter()
        .filter(|a| !over.contains(a))
        .filter_map(|a| col(a))
        .collect();
    // Value columns: neither id, axes, status nor error; kind from the ok rows.
    let value_cols: Vec<(usize, Kind)> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| {
            ![CASE_ID_COLUMN, STATUS_COLUMN, ERROR_COLUMN].contains(&h.as_str())
                && !axes.contains(h)
        })
        .filter_map(|(i, _)| {
            let mut kind = None;
            for r in rows.iter().filter(|r| is_ok(r)) {
                match &r[i] {
                    Value::Number(_) => kind = Some(Kind::Numeric),
                    Value::Bool(_) if kind.is_none() => kind = Some(Kind::Boolean),
                    Value::Null | Value::Bool(_) => {}
                    _ => return None,
                }
            }
            kind.map(|k| (i, k))
        })
        .collect();

    let mut columns: Vec<String> = group_cols.iter().map(|&i| header[i].clone()).collect();
    columns.extend(COUNT_COLUMNS.iter().map(|c| c.to_string()));
    for &(i, kind) in &value_cols {
        match kind {
            Kind::Numeric => columns.extend(
                NUMERIC_STATISTICS
                    .iter()
                    .map(|s| format!("{}_{s}", header[i])),
            ),
            Kind::Boolean => columns.push(format!("{}_{BOOLEAN_STATISTIC}", header[i])),
        }
    }

    // Groups by the JSON text of their axis values, in order of appearance.
    let mut order: Vec<Vec<usize>> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    for (r, row) in rows.iter().enumerate() {
        let key = Value::Array(group_cols.iter().map(|&i| row[i].clone()).collect()).to_string();
        let g = *index.entry(key).or_insert_with(|| {
            order.push(Vec::new());
            order.len() - 1
        });
        order[g].push(r);
    }

    let number = |x: f64| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number);
    let rows_out = order
        .iter()
        .map(|members| {
            let first = &rows[members[0]];
            let mut out: Vec<Value> = group_cols.iter().map(|&i| first[i].clone()).collect();
            let ok: Vec<&Vec<Value>> = members
                .iter()
                .map(|&r| &rows[r])
                .filter(|r| is_ok(r))
                .collect();
            let failed = members
                .iter()
                .filter(|&&r| status.is_some_and(|s| rows[r][s] == "failed"))
                .count();
            out.extend([members.len(), ok.len(), failed].map(Value::from));
            for &(i, kind) in &value_cols {
                match kind {
                    Kind::Numeric => {
                        let mut x: Vec<f64> = ok
                            .iter()
                            .filter_map(|r| r[i].as_f64())
                            .filter(|v| v.is_finite())
                            .collect();
                        x.sort_by(f64::total_cmp);
                        out.extend(numeric_statistics(&x).map(|s| s.map_or(Value::Null, number)));
                    }
                    Kind::Boolean => {
                        let b: Vec<bool> = ok.iter().filter_map(|r| r[i].as_bool()).collect();
                        let f = (!b.is_empty())
                            .then(|| b.iter().filter(|&&t| t).count() as f64 / b.len() as f64);
                        out.push(f.map_or(Value::Null, number));
                    }
                }
            }
            out
        })
        .collect();
    StatsTable {
        columns,
        rows: rows_out,
    }
}

/// [`NUMERIC_STATISTICS`] of sorted finite samples (`None` where undefined).
fn numeric_statistics(x: &[f64]) -> [Option<f64>; 7] {
    let n = x.len();
    if n == 0 {
        return [None; 7];
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let std = (n > 1).then(|| {
        let ss: f64 = x.iter().map(|v| (v - mean) * (v - mean)).sum();
        (ss / (n - 1) as f64).sqrt()
    });
    let q = |p| Some(quantile_sorted(x, p));
    [
        Some(mean),
        std,
        q(0.05),
        q(0.5),
        q(0.95),
        Some(x[0]),
        Some(x[n - 1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn quantiles_match_numpy_linear() {
        // numpy.quantile(x, p) (default method "linear") for these samples.
        let x = [1.0, 2.0, 4.0, 8.0, 16.0];
        assert_eq!(quantile_sorted(&x, 0.0), 1.0);
        assert_eq!(quantile_sorted(&x, 1.0), 16.0);
        assert_eq!(quantile_sorted(&x, 0.5), 4.0);
        // h = 4 · 0.95 = 3.8: 8 + 0.8 · 8 = 14.4; h = 0.2: 1 + 0.2 · 1 = 1.2.
        assert!((quantile_sorted(&x, 0.95) - 14.4).abs() < 1e-12);
        assert!((quantile_sorted(&x, 0.05) - 1.2).abs() < 1e-12);
        assert_eq!(quantile_sorted(&[3.0], 0.95), 3.0);
        // 1, …, 101: Q(p) = 1 + 100 p exactly.
        let y: Vec<f64> = (1..=101).map(f64::from).collect();
        for p in [0.05, 0.5, 0.95] {
            assert!((quantile_sorted(&y, p) - (1.0 + 100.0 * p)).abs() < 1e-12);
        }
    }

    fn header() -> Vec<String> {
        [
            "case_id",
            "train.speed_kmh",
            "irregularity.seed",
            "acc",
            "lift_off",
            "note",
            "status",
            "error",
        ]
        .map(String::from)
        .to_vec()
    }

    #[test]
    fn groups_over_the_seed_axis_in_order_of_appearance() {
        let axes = vec![
            "train.speed_kmh".to_string(),
            "irregularity.seed".to_string(),
        ];
        let over = vec!["irregularity.seed".to_string()];
        let rows = vec![
            vec![
                json!("0"),
                json!(40),
                json!(1),
                json!(1.0),
                json!(false),
                json!("a"),
                json!("ok"),
                Value::Null,
            ],
            vec![
                json!("1"),
                json!(40),
                json!(2),
                json!(3.0),
                json!(true),
                json!("b"),
                json!("ok"),
                Value::Null,
            ],
            vec![
                json!("2"),
                json!(60),
                json!(1),
                json!(2.0),
                json!(false),
                json!("c"),
                json!("ok"),
                Value::Null,
            ],
            vec![
                json!("3"),
                json!(60),
                json!(2),
                Value::Null,
                Value::Null,
                Value::Null,
                json!("failed"),
                json!("diverged"),
            ],
            vec![
                json!("4"),
                json!(40),
                json!(3),
                json!(5.0),
                json!(true),
                json!("d"),
                json!("ok"),
                Value::Null,
            ],
        ];
        let t = statistics(&header(), &axes, &over, &rows);
        let mut expect = vec!["train.speed_kmh", "n_cases", "n_ok", "n_failed"];
        let acc: Vec<String> = NUMERIC_STATISTICS
            .iter()
            .map(|s| format!("acc_{s}"))
            .collect();
        expect.extend(acc.iter().map(String::as_str));
        expect.push("lift_off_fraction");
        assert_eq!(t.columns, expect);
        assert_eq!(t.rows.len(), 2);
        let g40 = &t.rows[0];
        assert_eq!(g40[..4], [json!(40), json!(3), json!(3), json!(0)]);
        // acc 1, 3, 5: mean 3, std 2, p05 1.2, p50 3, p95 4.8, min 1, max 5.
        let want = [3.0, 2.0, 1.2, 3.0, 4.8, 1.0, 5.0];
        for (v, w) in g40[4..11].iter().zip(want) {
            assert!((v.as_f64().unwrap() - w).abs() < 1e-12, "{v} vs {w}");
        }
        assert!((g40[11].as_f64().unwrap() - 2.0 / 3.0).abs() < 1e-15);
        // The failed case counts but gives no sample: one sample, no std.
        let g60 = &t.rows[1];
        assert_eq!(g60[..4], [json!(60), json!(2), json!(1), json!(1)]);
        assert_eq!(g60[4], json!(2.0));
        assert_eq!(g60[5], Value::Null);
        assert_eq!(g60[11], json!(0.0));
    }

    #[test]
    fn no_other_axis_gives_one_group() {
        let h: Vec<String> = ["case_id", "irregularity.seed", "acc", "status", "error"]
            .map(String::from)
            .to_vec();
        let axes = vec!["irregularity.seed".to_string()];
        let rows: Vec<Vec<Value>> = (0..4)
            .map(|k| {
                vec![
                    json!(k.to_string()),
                    json!(k),
                    json!(k as f64),
                    json!("ok"),
                    Value::Null,
                ]
            })
            .collect();
        let t = statistics(&h, &axes, &axes, &rows);
        assert_eq!(t.rows.len(), 1);
        assert_eq!(t.rows[0][..3], [json!(4), json!(4), json!(0)]);
        assert_eq!(t.rows[0][3], json!(1.5));
    }
}
