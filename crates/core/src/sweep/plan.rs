//! The plan of a sweep, made before anything runs: every grid point built
//! and validated (its input hash), the runner's columns (the results
//! header), and the cells of a point's results row.

use super::error::{InvalidPoint, SweepError};
use super::grid::Grid;
use super::journal::Outcome;
use super::results::{CASE_ID_COLUMN, Cell, ERROR_COLUMN, STATUS_COLUMN};
use super::runner::{CaseRow, CaseRunner, RowValue};
use std::collections::{HashMap, HashSet};

/// The grid points' input hashes and the runner's columns, found by
/// building (and validating) every case.
pub(super) struct Plan {
    pub(super) hashes: Vec<String>,
    pub(super) runner_columns: Vec<String>,
    pub(super) headline: Vec<String>,
    /// Points the case's semantic checks reject (they run as failed cases):
    /// how many, and the first one's error.
    pub(super) rejected: usize,
    pub(super) first_rejected: Option<String>,
}

impl Plan {
    /// The warning about the points the case rejects, if any.
    pub(super) fn rejected_warning(&self, grid: &Grid) -> Option<String> {
        self.first_rejected.as_ref().map(|first| {
            format!(
                "{} of the {} grid points are rejected by the case's checks and recorded as failed cases; the first: {first}",
                self.rejected,
                grid.len()
            )
        })
    }

    /// The results header: `case_id`, the axes, the runner's columns,
    /// `status`, `error`.
    pub(super) fn header(&self, grid: &Grid) -> Vec<String> {
        let mut header = vec![CASE_ID_COLUMN.to_string()];
        header.extend(grid.axes().iter().map(|a| a.key.clone()));
        header.extend(self.runner_columns.iter().cloned());
        header.extend([STATUS_COLUMN.to_string(), ERROR_COLUMN.to_string()]);
        header
    }
}

/// The cells of the results row of point `k`: its case id, the axis
/// values, the runner's columns (missing where the row has none) and the
/// status and error; `done` is `None` for a case not run (`pending`).
pub(super) fn row_cells(
    grid: &Grid,
    k: usize,
    case_id: &str,
    runner_columns: &[String],
    done: Option<(Outcome, &CaseRow, Option<&str>)>,
    cells: &mut Vec<Cell>,
) {
    cells.clear();
    cells.push(Cell::text(case_id));
    cells.extend(grid.point(k).into_iter().map(Cell::axis));
    match done {
        Some((outcome, row, error)) => {
            let by_name: HashMap<&str, &RowValue> =
                row.columns.iter().map(|(n, v)| (n.as_str(), v)).collect();
            for c in runner_columns {
                cells.push(Cell::value(
                    by_name
                        .get(c.as_str())
                        .copied()
                        .unwrap_or(&RowValue::Missing),
                ));
            }
            cells.push(Cell::text(outcome.name()));
            cells.push(Cell::optional_text(error));
        }
        None => {
            for _ in runner_columns {
                cells.push(Cell::value(&RowValue::Missing));
            }
            cells.push(Cell::text("pending"));
            cells.push(Cell::optional_text(None));
        }
    }
}

/// Builds (and so validates) every grid point on `pool` and collects the
/// runner's columns; a column that clashes with the sweep's own is an error.
pub(super) fn plan(
    grid: &Grid,
    runner: &dyn CaseRunner,
    pool: &rayon::ThreadPool,
) -> Result<Plan, SweepError> {
    let mut hashes = Vec::with_capacity(grid.len());
    let mut runner_columns = Vec::new();
    let mut seen = HashSet::new();
    let mut headline_case: Option<Vec<String>> = None;
    let (mut rejected, mut first_rejected) = (0usize, None);
    // A point whose values the case rejects (out of range, a bad
    // combination) is a failed case, not the end of the sweep; bad key paths
    // and wrong types stop it before anything runs.
    let reject = |k: usize, p: &InvalidPoint| {
        grid.unchecked_input_hash(k)
            .map(|h| (h, None, Some(p.to_string())))
    };
    grid.for_each_case(
        Some(pool),
        |c| {
            (
                c.input_hash(),
                Some((runner.columns(c), runner.headline_columns(c))),
                None,
            )
        },
        Some(&reject),
        |(hash, columns, why)| {
            hashes.push(hash);
            if let Some((columns, headline)) = columns {
                headline_case.get_or_insert(headline);
                for c in columns {
                    if seen.insert(c.clone()) {
                        runner_columns.push(c);
                    }
                }
            }
            if let Some(why) = why {
                rejected += 1;
                first_rejected.get_or_insert(why);
            }
        },
    )?;
    let headline = headline_case
        .unwrap_or_default()
        .into_iter()
        .filter(|c| seen.contains(c))
        .collect();
    let own: Vec<(&str, String)> = [CASE_ID_COLUMN, STATUS_COLUMN, ERROR_COLUMN]
        .iter()
        .map(|c| (*c, format!("the sweep's own column `{c}`")))
        .chain(
            grid.axes()
                .iter()
                .map(|a| (a.key.as_str(), format!("axis `{}`", a.key))),
        )
        .collect();
    for c in &runner_columns {
        if let Some((_, with)) = own.iter().find(|(name, _)| name == c) {
            return Err(SweepError::ColumnClash {
                name: c.clone(),
                with: with.clone(),
            });
        }
    }
    Ok(Plan {
        hashes,
        runner_columns,
        headline,
        rejected,
        first_rejected,
    })
}
