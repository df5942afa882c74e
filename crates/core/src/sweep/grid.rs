//! The grid file (TOML): a base case and axes that override its keys by
//! dotted path; `docs/sweeps.md` documents the format.
//!
//! ```toml
//! base_case = "../cases/chongqing.toml"     # relative to this file
//! zip = [["train.speed_kmh", "solver.dt_s"]] # optional: axes that vary together
//!
//! [axes]
//! train.speed_kmh = [20, 40, 60, 80]
//! train.passenger_load = ["empty", "standard", "overload"]
//! bridge."spans_m[0]" = { start = 20.0, stop = 30.0, step = 2.5 }
//! irregularity.seed = { start = 1, count = 50 }
//! ```
//!
//! Axes are taken in the order they are written. The grid is the full
//! product of the axis groups (each zip group, and every other axis on its
//! own) with the last group varying fastest, as nested loops would.

use super::error::{InvalidPoint, SweepError};
use crate::case::file_kind::FileKind;
mod tree;

pub use super::expand::MAX_CASES;
use super::expand::{Product, range_values};
use crate::case::overrides::{Segment, parse_path};
use crate::case::suggest::closest;
use crate::case::{Case, CaseError, Validator, deser, hash_table};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
pub use tree::{GridTable, GridTree};

/// What [`Grid::for_each_case`] makes of a point the case's semantic checks
/// reject: `(point index, its error)` → the value for `fold`.
pub(crate) type Rejected<'a, T> = dyn Fn(usize, &InvalidPoint) -> Result<T, SweepError> + Sync + 'a;

/// The current (and only) grid format version.
pub const GRID_SCHEMA_VERSION: u32 = 1;

/// The grid file as written.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct GridSpec {
    /// Format version; `1` (default `1`).
    #[serde(default = "default_schema_version")]
    schema_version: u32,
    /// Free-text title (default empty).
    #[serde(default)]
    title: String,
    /// Path of the base case, relative to the grid file (required unless
    /// the base case is given as an object: [`Grid::with_base_case`]).
    #[serde(default)]
    base_case: Option<String>,
    /// The axes: dotted key path → list of values or range table.
    #[schemars(schema_with = "axes_schema")]
    axes: toml::Table,
    /// Groups of axes that vary together (default none).
    #[serde(default)]
    zip: Vec<Vec<String>>,
    /// Sample axes of the Monte Carlo statistics (default
    /// `["irregularity.seed"]` when that axis has several values).
    #[serde(default)]
    statistics_over: Option<Vec<String>>,
}

fn default_schema_version() -> u32 {
    GRID_SCHEMA_VERSION
}

/// The schema of `[axes]` (`app::input_schema`): a tree of key paths
/// (dotted keys are nested tables) whose leaves are lists of values or
/// range tables. Looser than the grid's checks: the key paths and values
/// are not checked against the case.
fn axes_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
    let path = generator.settings().definitions_path.to_string();
    let r = |name: &str| serde_json::json!({ "$ref": format!("#{path}/{name}") });
    let defs = generator.definitions_mut();
    defs.insert(
        "AxisRange".into(),
        serde_json::json!({
            "description": "A range of values: { start, stop, step }, { start, stop, count }, { start, count } or { start, count, step } (docs/sweeps.md).",
            "type": "object",
            "properties": {
                "start": { "type": "number" },
                "stop": { "type": "number" },
                "step": { "type": "number" },
                "count": { "type": "integer", "minimum": 1 }
            },
            "required": ["start"],
            "additionalProperties": false
        }),
    );
    defs.insert(
        "AxisTree".into(),
        serde_json::json!({
            "description": "Key paths of the case (dotted keys; an index quoted: bridge.\"spans_m[0]\") to the values of an axis: a list (at least one value) or a range.",
            "type": "object",
            "minProperties": 1,
            "additionalProperties": {
                "anyOf": [
                    { "type": "array", "minItems": 1 },
                    r("AxisRange"),
                    r("AxisTree")
                ]
            }
        }),
    );
    let mut s = schemars::Schema::default();
    s.insert("$ref".into(), r("AxisTree")["$ref"].clone());
    s
}

/// One axis: a key of the case and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted key path in canonical spelling (`bridge.spans_m[0]`); also the
    /// column name in the results.
    pub key: String,
    /// The values, in order (lists as written, ranges expanded).
    pub values: Vec<toml::Value>,
}

/// An expanded, validated grid: its base case, axes and groups. Points are
/// computed on demand from their index, never stored.
#[derive(Debug, Clone)]
pub struct Grid {
    label: String,
    /// The grid text as given, and the directory `base_case` is read from.
    text: String,
    base_dir: PathBuf,
    title: String,
    base_case_path: PathBuf,
    base: Case,
    axes: Vec<Axis>,
    /// Axis indices of each group, groups in expansion order (slowest first).
    groups: Vec<Vec<usize>>,
    product: Product,
    len: usize,
    hash: String,
    /// Sample axes of the statistics (`sweep::stats`), canonical keys.
    statistics_over: Vec<String>,
}

impl Grid {
    /// Reads a grid file; its base case is read relative to it.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Grid, SweepError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let text = crate::table::input::read_input_text(path, crate::table::input::MAX_TOML_BYTES)
            .map_err(|e| CaseError::io(&label, e))?;
        // An empty parent (a bare file name) joins to the bare base case name.
        let dir = path.parent().unwrap_or(Path::new(""));
        Self::from_toml_str(&text, &label, dir)
    }

    /// Parses a grid given as TOML text; `base_case` is taken relative to
    /// `base_dir`. Every axis is checked here; the grid points themselves
    /// are checked against the base case by [`Grid::validate`] (and by
    /// [`super::run`], before anything runs).
    pub fn from_toml_str(
        text: &str,
        label: &str,
        base_dir: impl AsRef<Path>,
    ) -> Result<Grid, SweepError> {
        Self::with_base_case(text, label, base_dir, None)
    }

    /// [`Grid::from_toml_str`] with the base case given instead of read:
    /// `base` (when `Some`) is the base case, and the grid's `base_case`
    /// key, optional then, only names it (in the manifest and the grid
    /// hash; the base case's label otherwise). This is how a grid travels
    /// to another process or machine: its text and its resolved base case
    /// (`Case::to_toml`), which read nothing there.
    pub fn with_base_case(
        text: &str,
        label: &str,
        base_dir: impl AsRef<Path>,
        base: Option<Case>,
    ) -> Result<Grid, SweepError> {
        let tree: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| CaseError::syntax(label, e))?;
        FileKind::expect(&tree, FileKind::Grid, label)?;
        let spec: GridSpec = deser::from_value(toml::Value::Table(tree), label, "")?;
        let v = Validator::new(label);
        v.check(
            spec.schema_version == GRID_SCHEMA_VERSION,
            "schema_version",
            spec.schema_version,
            format!(
                "this version of monorail-vbi reads grid schema_version = {GRID_SCHEMA_VERSION}"
            ),
        )?;

        // Axes, in the order they are written.
        let positions = axis_positions(text);
        let mut leaves = Vec::new();
        collect_leaves(&spec.axes, "", &v, &mut leaves)?;
        let mut axes = Vec::with_capacity(leaves.len());
        let mut segments = Vec::with_capacity(leaves.len());
        for (written, value) in leaves {
            let at = format!("axes.{written}");
            let segs = parse_path(&written).map_err(|message| CaseError::Type {
                file: label.to_string(),
                path: at.clone(),
                message: format!("not a key path of the case: {message}"),
            })?;
            let values = match value {
                Leaf::List(list) => {
                    v.check(
                        !list.is_empty(),
                        &at,
                        "[]",
                        "an axis needs at least one value",
                    )?;
                    list.to_vec()
                }
                Leaf::Range(t) => range_values(t, &v, &at)?,
            };
            let pos = positions.get(&written).copied().unwrap_or(usize::MAX);
            axes.push((
                pos,
                Axis {
                    key: canonical(&segs),
                    values,
                },
                segs,
            ));
        }
        axes.sort_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.key.cmp(&b.1.key)));
        let axes: Vec<Axis> = axes
            .into_iter()
            .map(|(_, axis, segs)| {
                segments.push(segs);
                axis
            })
            .collect();
        v.check(
            !axes.is_empty(),
            "axes",
            "{}",
            "a grid needs at least one axis, e.g. train.speed_kmh = [40, 60]",
        )?;
        check_overlaps(&axes, &segments, &v)?;

        let groups = zip_groups(&spec.zip, &axes, &v)?;
        let statistics_over = sample_axes(spec.statistics_over.as_deref(), &axes, &v)?;
        let sizes = groups.iter().map(|g| axes[g[0]].values.len()).collect();
        let (product, len) = Product::new(sizes)
            .filter(|(_, n)| *n <= MAX_CASES)
            .ok_or_else(|| {
                let sizes: Vec<String> = groups
                    .iter()
                    .map(|g| axes[g[0]].values.len().to_string())
                    .collect();
                v.error(
                    "axes",
                    format!("{} grid points", sizes.join(" x ")),
                    format!("a grid has at most {MAX_CASES} points"),
                )
            })?;

        let (base_case_path, base) = match (spec.base_case, base) {
            (Some(name), Some(base)) => (base_dir.as_ref().join(name), base),
            (None, Some(base)) => (PathBuf::from(base.label()), base),
            (None, None) => {
                return Err(v
                    .error(
                        "base_case",
                        "(missing)",
                        "the path of the base case, relative to the grid file, e.g. base_case = \"../cases/chongqing-pc-22m.toml\"",
                    )
                    .into());
            }
            (Some(name), None) => {
                let path = base_dir.as_ref().join(&name);
                let base = Case::from_file(&path).map_err(|e| match e {
                    CaseError::Io { source, .. } => v.error(
                        "base_case",
                        format!("\"{name}\""),
                        format!(
                            "cannot read the base case {}: {source} (the path is relative to the grid file)",
                            path.display()
                        ),
                    ),
                    other => other,
                })?;
                // Labelled by its canonical path: the MCAP's `case_label`
                // must not depend on how the grid's path was spelled.
                let base = match std::fs::canonicalize(&path) {
                    Ok(p) => base.with_label(&p.display().to_string()),
                    Err(_) => base,
                };
                (path, base)
            }
        };

        let mut grid = Grid {
            label: label.to_string(),
            text: text.to_string(),
            base_dir: base_dir.as_ref().to_path_buf(),
            title: spec.title,
            base_case_path,
            base,
            axes,
            groups,
            product,
            len,
            hash: String::new(),
            statistics_over,
        };
        // The hash leaves out the paths as spelled (`grid.toml` against
        // `/abs/grid.toml`): the base case is in it by its input hash.
        let mut hashed = grid.resolved_table();
        hashed.remove("file");
        hashed.remove("base_case");
        grid.hash = hash_table(&hashed);
        Ok(grid)
    }

    /// A grid given as a tree of keys in their order (a Python dict shaped
    /// like the grid file): the grid of its text ([`GridTree::grid_text`],
    /// which [`Grid::text`] then holds), as [`Grid::with_base_case`] reads it.
    pub fn from_tree(
        entries: &[(String, GridTree)],
        label: &str,
        base_dir: impl AsRef<Path>,
        base: Option<Case>,
    ) -> Result<Grid, SweepError> {
        Self::with_base_case(&GridTree::grid_text(entries), label, base_dir, base)
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the grid has no points (never true for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The axes in the order they are written (also the order of their
    /// columns in the results).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The groups of axes that vary together, as axis indices, slowest
    /// first; an axis outside any zip group is a group of its own.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }

    /// The grid file label (the path as given).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The grid text as given (with [`Grid::base`], what rebuilds this grid
    /// elsewhere through [`Grid::with_base_case`]).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The directory the base case path is taken from.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// The grid's title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The base case.
    pub fn base(&self) -> &Case {
        &self.base
    }

    /// Path of the base case file.
    pub fn base_case_path(&self) -> &Path {
        &self.base_case_path
    }

    /// SHA-256 (hex) of the resolved grid: the base case's input hash, the
    /// axes with their expanded values and the groups.
    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// The value each axis takes at point `k` (zero-based, expansion
    /// order), in axis order.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    pub fn point(&self, k: usize) -> Vec<&toml::Value> {
        assert!(k < self.len, "grid point {k} of {}", self.len);
        let digits = self.product.digits(k);
        let mut out: Vec<&toml::Value> = Vec::with_capacity(self.axes.len());
        let mut slot = vec![0usize; self.axes.len()];
        for (g, members) in self.groups.iter().enumerate() {
            for &a in members {
                slot[a] = digits[g];
            }
        }
        for (a, axis) in self.axes.iter().enumerate() {
            out.push(&axis.values[slot[a]]);
        }
        out
    }

    /// The case at point `k`: the base case with the point's overrides,
    /// validated. Errors name the axis.
    pub fn case(&self, k: usize) -> Result<Case, SweepError> {
        let point = self.point(k);
        self.base
            .with_overrides(
                self.axes
                    .iter()
                    .zip(&point)
                    .map(|(a, v)| (a.key.as_str(), (*v).clone())),
            )
            .map_err(|source| self.point_error(k, &point, source, 1))
    }

    /// The input hash of point `k` without the typed and semantic checks
    /// (for a point the case rejects).
    pub(crate) fn unchecked_input_hash(&self, k: usize) -> Result<String, SweepError> {
        let point = self.point(k);
        self.base
            .input_hash_with_overrides(
                self.axes
                    .iter()
                    .zip(&point)
                    .map(|(a, v)| (a.key.as_str(), (*v).clone())),
            )
            .map_err(|source| self.point_error(k, &point, source, 1))
    }

    /// The case id of point `k` with input hash `input_hash`:
    /// zero-padded index in expansion order, `-`, the first 8 hex digits of
    /// the hash (`0007-3fa2b1c9`). Stable for a given grid and base case,
    /// whatever the jobs, shard or resume.
    pub fn case_id(&self, k: usize, input_hash: &str) -> String {
        let width = digits(self.len.saturating_sub(1)).max(4);
        let short = input_hash.get(..8).unwrap_or(input_hash);
        format!("{k:0width$}-{short}")
    }

    fn point_error(
        &self,
        k: usize,
        point: &[&toml::Value],
        source: CaseError,
        invalid_points: usize,
    ) -> SweepError {
        let blamed = source.path().and_then(|p| {
            // The error is at the axis's key, below it, or at a named part
            // the axis's key goes through (`vehicle.tyres.gude` for the axis
            // `vehicle.tyres.gude.stiffness_n_per_m`).
            let below = |long: &str, short: &str| {
                long.strip_prefix(short)
                    .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
            };
            let part = p.matches('.').count() >= 2;
            self.axes
                .iter()
                .position(|a| p == a.key || below(p, &a.key) || (part && below(&a.key, p)))
        });
        let pairs = |skip: Option<usize>| {
            self.axes
                .iter()
                .zip(point)
                .enumerate()
                .filter(|(i, _)| Some(*i) != skip)
                .map(|(_, (a, v))| format!("{} = {v}", a.key))
                .collect::<Vec<_>>()
                .join(", ")
        };
        SweepError::Point(Box::new(InvalidPoint {
            grid: self.label.clone(),
            axis: blamed.map(|i| self.axes[i].key.clone()),
            value: blamed.map(|i| point[i].to_string()),
            others: pairs(blamed),
            index: k,
            count: self.len,
            invalid_points,
            error: source,
        }))
    }

    /// Builds (and so validates) the case of every grid point, `batch`
    /// points at a time in parallel on `pool` (sequentially without one),
    /// and passes `map` of each case to `fold` in expansion order. The error
    /// is that of the first invalid point, with the number of invalid points.
    ///
    /// With `rejected`, a point whose values the case's semantic checks
    /// reject ([`CaseError::Invalid`]: out of range, a bad combination) is
    /// passed to it instead of being an error: `rejected(k, error)`.
    pub(crate) fn for_each_case<T: Send>(
        &self,
        pool: Option<&rayon::ThreadPool>,
        map: impl Fn(&Case) -> T + Sync,
        rejected: Option<&Rejected<'_, T>>,
        mut fold: impl FnMut(T),
    ) -> Result<(), SweepError> {
        use rayon::prelude::*;
        const BATCH: usize = 256;
        let (mut first_error, mut invalid) = (None, 0usize);
        for start in (0..self.len).step_by(BATCH) {
            let end = (start + BATCH).min(self.len);
            let one = |k: usize| match self.case(k) {
                Ok(c) => Ok(map(&c)),
                Err(SweepError::Point(p)) if matches!(p.error, CaseError::Invalid { .. }) => {
                    match rejected {
                        Some(f) => f(k, &p),
                        None => Err(SweepError::Point(p)),
                    }
                }
                Err(e) => Err(e),
            };
            let batch: Vec<Result<T, SweepError>> = match pool {
                Some(pool) => pool.install(|| (start..end).into_par_iter().map(one).collect()),
                None => (start..end).map(one).collect(),
            };
            for r in batch {
                match r {
                    Ok(t) => fold(t),
                    Err(e) => {
                        invalid += 1;
                        first_error.get_or_insert(e);
                    }
                }
            }
        }
        match first_error {
            None => Ok(()),
            Some(SweepError::Point(mut p)) => {
                p.invalid_points = invalid;
                Err(SweepError::Point(p))
            }
            Some(other) => Err(other),
        }
    }

    /// Checks every grid point against the base case, the semantic checks
    /// included: the first invalid point's error names its axis and counts
    /// the invalid points. ([`super::run`] refuses a grid with a bad key
    /// path or a value of the wrong type before anything runs, and records
    /// the points that only the semantic checks reject as failed cases.)
    pub fn validate(&self) -> Result<(), SweepError> {
        self.for_each_case(None, |_| (), None, |_| ())
    }

    /// The check a sweep makes before anything runs: a bad key path or a
    /// value of the wrong type at any grid point is an error naming its
    /// axis; points that only the semantic checks reject pass (a sweep
    /// records them as failed cases). Returns how many points those are.
    pub fn check_points(&self) -> Result<usize, SweepError> {
        let mut rejected = 0usize;
        self.for_each_case(
            None,
            |_| false,
            Some(&|_, _| Ok(true)),
            |r| rejected += usize::from(r),
        )?;
        Ok(rejected)
    }

    /// The sample axes of the Monte Carlo statistics (`statistics_over`, by
    /// default `irregularity.seed` when it has several values): the grid
    /// points sharing every other axis value form one group of
    /// `stats.csv` (`sweep::stats`). Empty: no statistics. They change no
    /// case, so they are not part of the grid's hash.
    pub fn statistics_over(&self) -> &[String] {
        &self.statistics_over
    }

    /// The resolved grid as a table (for the manifest and the hash).
    pub fn resolved_table(&self) -> toml::Table {
        let mut t = toml::Table::new();
        t.insert(
            "schema_version".into(),
            i64::from(GRID_SCHEMA_VERSION).into(),
        );
        t.insert("file".into(), self.label.clone().into());
        t.insert("title".into(), self.title.clone().into());
        t.insert(
            "base_case".into(),
            self.base_case_path.display().to_string().into(),
        );
        t.insert("base_input_hash".into(), self.base.input_hash().into());
        let axes: Vec<toml::Value> = self
            .axes
            .iter()
            .map(|a| {
                let mut at = toml::Table::new();
                at.insert("key".into(), a.key.clone().into());
                at.insert("values".into(), toml::Value::Array(a.values.clone()));
                toml::Value::Table(at)
            })
            .collect();
        t.insert("axes".into(), toml::Value::Array(axes));
        let groups: Vec<toml::Value> = self
            .groups
            .iter()
            .map(|g| {
                toml::Value::Array(
                    g.iter()
                        .map(|&i| toml::Value::String(self.axes[i].key.clone()))
                        .collect(),
                )
            })
            .collect();
        t.insert("groups".into(), toml::Value::Array(groups));
        t.insert("points".into(), (self.len as i64).into());
        t
    }
}

/// Number of decimal digits of `n`.
fn digits(n: usize) -> usize {
    n.checked_ilog10().map_or(1, |d| d as usize + 1)
}

/// The canonical spelling of a key path.
fn canonical(segs: &[Segment]) -> String {
    let mut s = String::new();
    for seg in segs {
        match seg {
            Segment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A table under `[axes]` is a range (an axis), rather than a level of
/// key path, when one of its keys is `start`.
fn is_range<'a>(mut keys: impl Iterator<Item = &'a str>) -> bool {
    keys.any(|k| k == "start")
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// An axis as written: a list of values or a range table.
enum Leaf<'a> {
    List(&'a [toml::Value]),
    Range(&'a toml::Table),
}

/// The axes under `[axes]`, by written path.
fn collect_leaves<'a>(
    t: &'a toml::Table,
    prefix: &str,
    v: &Validator<'_>,
    out: &mut Vec<(String, Leaf<'a>)>,
) -> Result<(), CaseError> {
    for (k, value) in t {
        let path = join(prefix, k);
        match value {
            toml::Value::Array(list) => out.push((path, Leaf::List(list))),
            toml::Value::Table(inner) if is_range(inner.keys().map(String::as_str)) => {
                out.push((path, Leaf::Range(inner)))
            }
            toml::Value::Table(inner) => collect_leaves(inner, &path, v, out)?,
            other => {
                return Err(v.error(
                    &format!("axes.{path}"),
                    other,
                    "an axis is a list of values ([20, 40]) or a range ({ start = 20, stop = 80, step = 20 }, { start, stop, count } or { start, count })",
                ));
            }
        }
    }
    Ok(())
}

/// Byte offset of each axis key in the text, so that axes keep the order
/// they are written in (`toml::Table` sorts its keys).
fn axis_positions(text: &str) -> HashMap<String, usize> {
    use toml::de::{DeTable, DeValue};
    fn walk(t: &DeTable<'_>, prefix: &str, out: &mut HashMap<String, usize>) {
        for (k, v) in t.iter() {
            let path = join(prefix, k.get_ref());
            match v.get_ref() {
                DeValue::Table(inner)
                    if !is_range(inner.iter().map(|(k, _)| k.get_ref().as_ref())) =>
                {
                    walk(inner, &path, out)
                }
                _ => {
                    out.insert(path, k.span().start);
                }
            }
        }
    }
    let mut out = HashMap::new();
    if let Ok(doc) = DeTable::parse(text) {
        for (k, v) in doc.get_ref().iter() {
            if k.get_ref() == "axes"
                && let DeValue::Table(t) = v.get_ref()
            {
                walk(t, "", &mut out);
            }
        }
    }
    out
}

/// Rejects an axis given twice or inside another (`bridge.spans_m` and
/// `bridge.spans_m[0]`), whose result would depend on the order applied.
fn check_overlaps(
    axes: &[Axis],
    segs: &[Vec<Segment>],
    v: &Validator<'_>,
) -> Result<(), CaseError> {
    for i in 0..axes.len() {
        for j in 0..axes.len() {
            let (a, b) = (&segs[i], &segs[j]);
            if i != j && a.len() <= b.len() && b[..a.len()] == a[..] && (a.len() < b.len() || i < j)
            {
                let what = if a.len() == b.len() {
                    "is given twice".to_string()
                } else {
                    format!("overlaps axis `{}`", axes[i].key)
                };
                return Err(v.error(
                    &format!("axes.{}", axes[j].key),
                    "(axis)",
                    format!("{what}: each key may be varied by one axis only"),
                ));
            }
        }
    }
    Ok(())
}

/// Groups of axis indices in expansion order: each zip group, every other
/// axis alone, ordered by their first axis.
/// The sample axes: `given` (each an axis of the grid, once) or the
/// default, `irregularity.seed` when it is an axis with several values.
fn sample_axes(
    given: Option<&[String]>,
    axes: &[Axis],
    v: &Validator<'_>,
) -> Result<Vec<String>, CaseError> {
    const DEFAULT: &str = "irregularity.seed";
    let Some(given) = given else {
        return Ok(axes
            .iter()
            .filter(|a| a.key == DEFAULT && a.values.len() > 1)
            .map(|a| a.key.clone())
            .collect());
    };
    let keys: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut out: Vec<String> = Vec::with_capacity(given.len());
    for (j, name) in given.iter().enumerate() {
        let path = format!("statistics_over[{j}]");
        let key = keys[axis_named(name, &keys, &path, v)?].to_string();
        if out.contains(&key) {
            return Err(v.error(&path, format!("\"{name}\""), "is listed twice"));
        }
        out.push(key);
    }
    Ok(out)
}

/// The index of the axis `name` (any spelling of its key path) among
/// `keys`, or an error at `path` with a "did you mean".
fn axis_named(
    name: &str,
    keys: &[&str],
    path: &str,
    v: &Validator<'_>,
) -> Result<usize, CaseError> {
    let key = parse_path(name)
        .map(|s| canonical(&s))
        .unwrap_or_else(|_| name.to_string());
    keys.iter().position(|k| *k == key).ok_or_else(|| {
        let hint = closest(name, keys.iter().copied())
            .map(|s| format!(" (did you mean \"{s}\"?)"))
            .unwrap_or_default();
        v.error(
            path,
            format!("\"{name}\""),
            format!(
                "is not an axis of this grid{hint}; axes: {}",
                keys.join(", ")
            ),
        )
    })
}

fn zip_groups(
    zip: &[Vec<String>],
    axes: &[Axis],
    v: &Validator<'_>,
) -> Result<Vec<Vec<usize>>, CaseError> {
    let keys: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut owner: Vec<Option<usize>> = vec![None; axes.len()];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (g, names) in zip.iter().enumerate() {
        let at = format!("zip[{g}]");
        v.check(
            !names.is_empty(),
            &at,
            "[]",
            "a zip group lists the axes that vary together, e.g. [\"train.speed_kmh\", \"solver.dt_s\"]",
        )?;
        let mut members = Vec::with_capacity(names.len());
        for (j, name) in names.iter().enumerate() {
            let path = format!("{at}[{j}]");
            let a = axis_named(name, &keys, &path, v)?;
            let key = keys[a];
            if let Some(other) = owner[a] {
                return Err(v.error(
                    &path,
                    format!("\"{name}\""),
                    format!("axis `{key}` is already in zip[{other}]: an axis belongs to one zip group at most"),
                ));
            }
            owner[a] = Some(g);
            members.push(a);
        }
        let n0 = axes[members[0]].values.len();
        if members.iter().any(|&a| axes[a].values.len() != n0) {
            let lens: Vec<String> = members
                .iter()
                .map(|&a| format!("{} has {}", axes[a].key, axes[a].values.len()))
                .collect();
            return Err(v.error(
                &at,
                format!("[{}]", lens.join(", ")),
                "the axes of a zip group vary together and need the same number of values",
            ));
        }
        members.sort_unstable();
        groups.push(members);
    }
    for (a, o) in owner.iter().enumerate() {
        if o.is_none() {
            groups.push(vec![a]);
        }
    }
    groups.sort_by_key(|g| g[0]);
    Ok(groups)
}

#[cfg(test)]
mod tests;
