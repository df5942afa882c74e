//! Axis values from numeric ranges, and the product of axis groups.

use crate::case::suggest::closest;
use crate::case::{CaseError, Validator};

/// Largest number of grid points (a bigger grid is taken for a typo, e.g.
/// a step a thousand times too fine), and of values of one range.
pub const MAX_CASES: usize = 1_000_000;

/// Keys of a range table.
pub(crate) const RANGE_KEYS: [&str; 4] = ["start", "stop", "step", "count"];

/// A number as written: integers stay integers so that integer keys
/// (`irregularity.seed`, `train.cars`) can be swept by ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    fn f(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(x) => x,
        }
    }
}

/// Rounds to 15 significant digits, so that `start + i·step` with decimal
/// steps gives the decimals a user wrote (0.1 + 2·0.1 → 0.3, not
/// 0.30000000000000004); f64 carries 15.95 digits, so nothing meaningful
/// is lost.
fn tidy(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// Expands the range table `t` found at dotted path `at` of the grid:
/// `{ start, stop, step }` (from start towards stop, stop included when it is
/// on the step within 1e-9 of a step), `{ start, stop, count }` (count
/// evenly spaced values, both ends included) or `{ start, count, step }`
/// (step default 1). Integers in, integers out, where the values are
/// integral.
pub(crate) fn range_values(
    t: &toml::Table,
    v: &Validator<'_>,
    at: &str,
) -> Result<Vec<toml::Value>, CaseError> {
    let key = |k: &str| format!("{at}.{k}");
    for k in t.keys() {
        if !RANGE_KEYS.contains(&k.as_str()) {
            return Err(CaseError::UnknownKey {
                file: v.file.to_string(),
                path: key(k),
                suggestion: closest(k, RANGE_KEYS).map(str::to_string),
                allowed: RANGE_KEYS.iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    let num = |k: &str| -> Result<Option<Num>, CaseError> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::Integer(i)) => Ok(Some(Num::Int(*i))),
            Some(toml::Value::Float(x)) => {
                v.finite(&key(k), *x)?;
                Ok(Some(Num::Float(*x)))
            }
            Some(other) => Err(CaseError::Type {
                file: v.file.to_string(),
                path: key(k),
                message: format!("invalid type: {}, expected a number", other.type_str()),
            }),
        }
    };
    let start = num("start")?.ok_or_else(|| CaseError::Type {
        file: v.file.to_string(),
        path: key("start"),
        message: "this required key is missing".into(),
    })?;
    let (stop, step) = (num("stop")?, num("step")?);
    let count = match num("count")? {
        None => None,
        Some(Num::Int(n)) if n >= 1 => Some(n as u64),
        Some(_) => {
            return Err(v.error(
                &key("count"),
                t.get("count")
                    .map(toml::Value::to_string)
                    .unwrap_or_default(),
                "must be a whole number of values, at least 1",
            ));
        }
    };
    let too_many = |n: f64| {
        v.error(
            at,
            format!("a range of {n:.0} values"),
            format!("a range gives at most {MAX_CASES} values (is the step a typo?)"),
        )
    };
    if let Some(c) = count
        && c as f64 > MAX_CASES as f64
    {
        return Err(too_many(c as f64));
    }
    let values = match (stop, step, count) {
        (Some(stop), Some(step), None) => {
            let span = stop.f() - start.f();
            v.check(
                step.f() != 0.0 && span * step.f() >= 0.0,
                &key("step"),
                toml::Value::from(step.f()),
                "must be non-zero and go from start towards stop",
            )?;
            let q = span / step.f();
            if q >= MAX_CASES as f64 {
                return Err(too_many(q + 1.0));
            }
            match (start, stop, step) {
                (Num::Int(a), Num::Int(b), Num::Int(s)) => {
                    let n = (b - a) / s + 1;
                    ints(a, s, n as u64)
                }
                _ => {
                    let n = (q + 1e-9).floor() as u64 + 1;
                    floats(start.f(), step.f(), n)
                }
            }
        }
        (Some(stop), None, Some(n)) => {
            let span = stop.f() - start.f();
            if n == 1 {
                v.check(
                    span == 0.0,
                    &key("count"),
                    1,
                    "count = 1 needs stop = start (or give more than one value)",
                )?;
                vec![num_value(start)]
            } else {
                match (start, stop) {
                    (Num::Int(a), Num::Int(b)) if (b - a) % (n as i64 - 1) == 0 => {
                        ints(a, (b - a) / (n as i64 - 1), n)
                    }
                    _ => (0..n)
                        .map(|i| {
                            let x = if i + 1 == n {
                                stop.f()
                            } else {
                                start.f() + span * (i as f64) / ((n - 1) as f64)
                            };
                            toml::Value::Float(tidy(x))
                        })
                        .collect(),
                }
            }
        }
        (None, step, Some(n)) => {
            let step = step.unwrap_or(Num::Int(1));
            v.check(
                step.f() != 0.0,
                &key("step"),
                toml::Value::from(step.f()),
                "must be non-zero",
            )?;
            match (start, step) {
                (Num::Int(a), Num::Int(s)) => {
                    let last = (n as i64 - 1).checked_mul(s).and_then(|d| a.checked_add(d));
                    v.check(
                        last.is_some(),
                        at,
                        format!("start {a}, step {s}, count {n}"),
                        "the last value overflows a 64-bit integer",
                    )?;
                    ints(a, s, n)
                }
                _ => floats(start.f(), step.f(), n),
            }
        }
        (Some(_), Some(_), Some(_)) => {
            return Err(v.error(
                at,
                "a table with stop, step and count",
                "give either step or count with stop, not both",
            ));
        }
        (Some(_), None, None) => {
            return Err(v.error(
                at,
                "a table with start and stop",
                "a range needs step or count as well",
            ));
        }
        (None, _, None) => {
            return Err(v.error(
                at,
                "a table without stop or count",
                "a range needs stop (with step or count) or count (with an optional step)",
            ));
        }
    };
    Ok(values)
}

fn num_value(n: Num) -> toml::Value {
    match n {
        Num::Int(i) => toml::Value::Integer(i),
        Num::Float(x) => toml::Value::Float(x),
    }
}

fn ints(start: i64, step: i64, n: u64) -> Vec<toml::Value> {
    (0..n as i64)
        .map(|i| toml::Value::Integer(start + i * step))
        .collect()
}

fn floats(start: f64, step: f64, n: u64) -> Vec<toml::Value> {
    (0..n)
        .map(|i| toml::Value::Float(tidy(start + i as f64 * step)))
        .collect()
}

/// The full product of axis groups with the last group varying fastest (as
/// nested loops in the order the axes are written).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Product {
    sizes: Vec<usize>,
}

impl Product {
    /// Groups of `sizes` values each; `None` if the product overflows.
    pub(crate) fn new(sizes: Vec<usize>) -> Option<(Product, usize)> {
        let len = sizes
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n))?;
        Some((Product { sizes }, len))
    }

    /// The value index of each group at point `k`.
    pub(crate) fn digits(&self, mut k: usize) -> Vec<usize> {
        let mut d = vec![0; self.sizes.len()];
        for g in (0..self.sizes.len()).rev() {
            let n = self.sizes[g].max(1);
            d[g] = k % n;
            k /= n;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expand(src: &str) -> Result<Vec<toml::Value>, CaseError> {
        let t: toml::Table = src.parse().unwrap();
        range_values(&t, &Validator::new("g.toml"), "axes.x")
    }

    fn as_f64(v: &[toml::Value]) -> Vec<f64> {
        v.iter()
            .map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)).unwrap())
            .collect()
    }

    #[test]
    fn step_ranges_include_stop_and_keep_decimals() {
        let v = expand("start = 20\nstop = 80\nstep = 20").unwrap();
        assert_eq!(v, [20, 40, 60, 80].map(toml::Value::Integer));
        let v = expand("start = 0.1\nstop = 0.5\nstep = 0.1").unwrap();
        assert_eq!(as_f64(&v), [0.1, 0.2, 0.3, 0.4, 0.5]);
        // Stop not on the step: excluded.
        let v = expand("start = 1.0\nstop = 2.0\nstep = 0.3").unwrap();
        assert_eq!(as_f64(&v), [1.0, 1.3, 1.6, 1.9]);
        // Downwards.
        let v = expand("start = 1e8\nstop = 5e7\nstep = -2.5e7").unwrap();
        assert_eq!(as_f64(&v), [1e8, 7.5e7, 5e7]);
        let v = expand("start = 5\nstop = 5\nstep = 1").unwrap();
        assert_eq!(v, [toml::Value::Integer(5)]);
    }

    #[test]
    fn count_ranges() {
        let v = expand("start = 0\nstop = 1\ncount = 5").unwrap();
        assert_eq!(as_f64(&v), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert!(v.iter().all(toml::Value::is_float));
        let v = expand("start = 100\nstop = 1000\ncount = 10").unwrap();
        assert_eq!(
            v,
            (1..=10)
                .map(|i| toml::Value::Integer(100 * i))
                .collect::<Vec<_>>()
        );
        // Monte Carlo seeds: start and count, step 1.
        let v = expand("start = 1\ncount = 4").unwrap();
        assert_eq!(v, [1, 2, 3, 4].map(toml::Value::Integer));
        let v = expand("start = 0.5\ncount = 3\nstep = 0.25").unwrap();
        assert_eq!(as_f64(&v), [0.5, 0.75, 1.0]);
        let v = expand("start = 2.0\nstop = 2.0\ncount = 1").unwrap();
        assert_eq!(as_f64(&v), [2.0]);
    }

    #[test]
    fn bad_ranges_name_the_key() {
        let cases = [
            ("start = 1\nstop = 2\nstep = -1", "axes.x.step"),
            ("start = 1\nstop = 2\nstep = 0", "axes.x.step"),
            ("start = 1\nstop = 2", "axes.x"),
            ("start = 1\nstop = 2\nstep = 1\ncount = 2", "axes.x"),
            ("start = 1\ncount = 0", "axes.x.count"),
            ("start = 1\ncount = 2.5", "axes.x.count"),
            ("start = 1\nstop = 3\ncount = 1", "axes.x.count"),
            ("start = \"a\"\ncount = 2", "axes.x.start"),
            ("start = 1\nsetp = 2\ncount = 2", "axes.x.setp"),
            ("stop = 2\ncount = 3", "axes.x.start"),
            ("start = 0.0\nstop = 1.0\nstep = 1e-9", "axes.x"),
            ("start = 1\ncount = 9223372036854775807", "axes.x"),
            ("start = 9223372036854775800\ncount = 100", "axes.x"),
        ];
        for (src, path) in cases {
            let e = expand(src).unwrap_err();
            assert_eq!(e.path(), Some(path), "{src}: {e}");
            assert_eq!(e.file(), "g.toml");
        }
        let e = expand("start = 1\nsetp = 2\ncount = 2").unwrap_err();
        assert!(e.to_string().contains("did you mean `step`"), "{e}");
    }

    #[test]
    fn product_digits_run_like_nested_loops() {
        let (p, len) = Product::new(vec![2, 3]).unwrap();
        assert_eq!(len, 6);
        let all: Vec<Vec<usize>> = (0..len).map(|k| p.digits(k)).collect();
        assert_eq!(
            all,
            [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]].map(|a| a.to_vec())
        );
        assert!(Product::new(vec![usize::MAX, 2]).is_none());
    }
}
