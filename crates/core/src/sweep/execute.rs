//! Running a sweep: every grid point validated first, then the output
//! directory, the cases of one shard on a pool of `jobs` threads, and the
//! results files written from the journal in case-id order.

use super::SweepError;
use super::file_names::{CASES_DIR, JOURNAL, MANIFEST};
use super::files::{self, remove_temporaries};
use super::grid::Grid;
use super::journal::{Entry, Journal, JournalReader, Outcome};
use super::manifest::{LazySeq, Manifest, ManifestCase, ShardInfo, utc_timestamp};
use super::results::{CASE_ID_COLUMN, Cell, ERROR_COLUMN, ResultsWriter, STATUS_COLUMN, toml_json};
use super::runner::{CaseRow, CaseRunner, McapLevel, McapRequest, RowValue};
use super::shard::Shard;
use std::collections::{HashMap, HashSet};
use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::str::FromStr;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant, SystemTime};

/// Which MCAP file each case gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum McapMode {
    /// No MCAP files.
    None,
    /// One [`McapLevel::Summary`] file per case (the default: a few kilobytes
    /// per case, so every case of a large sweep keeps its resolved case and
    /// indices in a file Foxglove opens; `full` time histories are megabytes
    /// per case and meant for the cases one looks at).
    #[default]
    Summary,
    /// One [`McapLevel::Full`] file per case.
    Full,
}

impl McapMode {
    /// The name on the command line and in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            McapMode::None => "none",
            McapMode::Summary => "summary",
            McapMode::Full => "full",
        }
    }

    /// The level asked of the runner, if any.
    pub fn level(self) -> Option<McapLevel> {
        match self {
            McapMode::None => None,
            McapMode::Summary => Some(McapLevel::Summary),
            McapMode::Full => Some(McapLevel::Full),
        }
    }
}

impl FromStr for McapMode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "none" => Ok(McapMode::None),
            "summary" => Ok(McapMode::Summary),
            "full" => Ok(McapMode::Full),
            other => Err(format!("`{other}`: expected none, summary or full")),
        }
    }
}

/// How a sweep runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads; 0 (the default) for all cores.
    pub jobs: usize,
    /// MCAP files per case (default [`McapMode::Summary`]).
    pub mcap: McapMode,
    /// Continue the sweep in `out_dir`, skipping the cases its journal holds
    /// with the same input hash, tool version and MCAP level (default off:
    /// an `out_dir` that holds a sweep is then an error).
    pub resume: bool,
    /// With `resume`, run failed cases again (default off: a failure is a
    /// result, and the solver is deterministic).
    pub retry_failed: bool,
    /// The part of the grid to run (default all).
    pub shard: Shard,
}

impl SweepOptions {
    /// Defaults, writing into `out_dir`.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        SweepOptions {
            out_dir: out_dir.into(),
            jobs: 0,
            mcap: McapMode::default(),
            resume: false,
            retry_failed: false,
            shard: Shard::ALL,
        }
    }
}

/// The default output directory of a grid file: beside it, named after it
/// (`studies/speed.toml` → `studies/speed`), with `.shard-i-of-n` appended
/// for a shard other than the whole grid (each shard needs a directory of
/// its own).
pub fn default_out_dir(grid_file: &std::path::Path, shard: Shard) -> PathBuf {
    let stem = grid_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".to_string());
    let same_as_file = grid_file.extension().is_none();
    let mut name = if same_as_file {
        format!("{stem}.out")
    } else {
        stem
    };
    if !shard.is_all() {
        name.push_str(&format!(".shard-{}-of-{}", shard.index(), shard.count()));
    }
    grid_file.with_file_name(name)
}

/// What a sweep is about to do, reported once before the first case runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanSummary {
    /// Points in the grid.
    pub grid_points: usize,
    /// Points in this shard.
    pub in_shard: usize,
    /// Cases to run now.
    pub to_run: usize,
    /// Cases taken from an earlier run (`resume`).
    pub resumed: usize,
    /// Worker threads.
    pub jobs: usize,
    /// Temporaries of a killed run that were removed.
    pub temporaries_removed: usize,
    /// Bytes of an unfinished journal line that were cut off.
    pub journal_cut_bytes: u64,
    /// Grid points whose values the case rejects (they are recorded as
    /// failed cases), and the first one's error.
    pub rejected: usize,
    /// The first rejected point's error.
    pub first_rejected: Option<String>,
}

/// A case that has just finished.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseDone<'a> {
    /// Grid point index (expansion order).
    pub index: usize,
    /// Case id.
    pub case_id: &'a str,
    /// Why it failed (`None`: it succeeded).
    pub error: Option<&'a str>,
    /// Wall time of the case.
    pub elapsed: Duration,
}

/// Receives progress (from the worker threads: implementations are `Sync`).
pub trait SweepObserver: Sync {
    /// Called once, before the first case runs.
    fn planned(&self, _plan: &PlanSummary) {}
    /// Called after each case.
    fn case_done(&self, _done: &CaseDone<'_>) {}
}

/// No progress reporting.
impl SweepObserver for () {}

/// How a sweep ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepState {
    /// Every case of the shard has a result.
    Complete,
    /// Cancelled: the cases not started are `pending` (`resume` runs them).
    Stopped,
}

/// Case counts of a sweep (also in the manifest).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct CaseCounts {
    /// Points in the grid.
    pub grid_points: usize,
    /// Points in this shard (rows of the results files).
    pub in_shard: usize,
    /// Cases with status `ok`.
    pub ok: usize,
    /// Cases with status `failed`.
    pub failed: usize,
    /// Cases not run (stopped sweep).
    pub pending: usize,
    /// Cases taken from an earlier run by `resume`.
    pub resumed: usize,
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// How it ended.
    pub state: SweepState,
    /// The output directory.
    pub out_dir: PathBuf,
    /// How many cases ended how.
    pub counts: CaseCounts,
    /// The results header: `case_id`, the axes, the runner's columns,
    /// `status`, `error`.
    pub columns: Vec<String>,
    /// The runner's headline columns (for a summary table).
    pub headline_columns: Vec<String>,
    /// Soft problems (a runner column not announced by
    /// [`CaseRunner::columns`], an MCAP file not written, skipped journal
    /// lines).
    pub warnings: Vec<String>,
}

/// The grid points' input hashes and the runner's columns, found by
/// building (and validating) every case.
pub(super) struct Plan {
    pub(super) hashes: Vec<String>,
    pub(super) runner_columns: Vec<String>,
    headline: Vec<String>,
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

/// The worker threads (`jobs`, or all cores for 0) and a rayon pool of
/// that many threads, owned by one sweep call (never the global pool).
pub(super) fn build_pool(jobs: usize) -> Result<(usize, rayon::ThreadPool), SweepError> {
    let jobs = if jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        jobs
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|e| SweepError::Pool {
            jobs,
            message: e.to_string(),
        })?;
    Ok((jobs, pool))
}

/// Calls `body(i)` for `i` in `0..n` on `workers` threads of `pool`, each
/// taking the next `i` when it is free; no new `i` starts once `cancel` or
/// `stop` is set.
pub(super) fn drive(
    pool: &rayon::ThreadPool,
    workers: usize,
    n: usize,
    cancel: &AtomicBool,
    stop: &AtomicBool,
    body: impl Fn(usize) + Sync,
) {
    let next = AtomicUsize::new(0);
    let worker = || {
        while !(cancel.load(Ordering::SeqCst) || stop.load(Ordering::SeqCst)) {
            let i = next.fetch_add(1, Ordering::SeqCst);
            if i >= n {
                break;
            }
            body(i);
        }
    };
    pool.scope(|s| {
        for _ in 0..workers.min(n) {
            s.spawn(|_| worker());
        }
    });
}

/// Warns (once per column) about columns of `row` that the runner's
/// `columns()` did not announce: they are left out of the results.
pub(super) fn warn_unannounced(
    announced: &HashSet<&str>,
    row: &CaseRow,
    case_id: &str,
    warned: &mut HashSet<String>,
    warnings: &mut Vec<String>,
) {
    for (name, _) in &row.columns {
        if !announced.contains(name.as_str()) && warned.insert(name.clone()) {
            warnings.push(format!(
                "case {case_id}: the runner returned column `{name}`, which its columns() did not list; it is left out of the results"
            ));
        }
    }
}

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
    let reject = |k: usize, p: &super::InvalidPoint| {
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

/// Mutable state shared by the workers.
struct State {
    journal: Journal,
    /// Per shard position: journal offset of the case's entry.
    offsets: Vec<Option<u64>>,
    outcome: Vec<Option<Outcome>>,
    resumed: Vec<bool>,
    elapsed_s: Vec<Option<f64>>,
    errors: HashMap<usize, String>,
    warnings: Vec<String>,
    warned_columns: HashSet<String>,
    last_manifest: Instant,
    fatal: Option<SweepError>,
}

/// What does not change while the sweep runs.
struct Context<'a> {
    grid: &'a Grid,
    options: &'a SweepOptions,
    plan: &'a Plan,
    header: Vec<String>,
    grid_json: serde_json::Value,
    started_at: String,
    jobs: usize,
    in_shard: usize,
}

/// The manifest is rewritten at most this often while cases finish.
const MANIFEST_INTERVAL: Duration = Duration::from_millis(500);

impl Context<'_> {
    fn index(&self, position: usize) -> usize {
        let s = self.options.shard;
        (s.index() - 1) as usize + position * s.count() as usize
    }

    fn case_id(&self, position: usize) -> String {
        let k = self.index(position);
        self.grid.case_id(k, &self.plan.hashes[k])
    }

    fn mcap_path(&self, case_id: &str) -> PathBuf {
        self.options
            .out_dir
            .join(CASES_DIR)
            .join(format!("{case_id}.mcap"))
    }

    fn counts(&self, st: &State) -> CaseCounts {
        let mut c = CaseCounts {
            grid_points: self.grid.len(),
            in_shard: self.in_shard,
            ..CaseCounts::default()
        };
        for (o, r) in st.outcome.iter().zip(&st.resumed) {
            match o {
                Some(Outcome::Ok) => c.ok += 1,
                Some(Outcome::Failed) => c.failed += 1,
                None => c.pending += 1,
            }
            c.resumed += usize::from(*r);
        }
        c
    }

    fn write_manifest(
        &self,
        st: &State,
        state: &'static str,
        finished_at: Option<&str>,
    ) -> Result<(), SweepError> {
        let case = |p: usize| {
            let k = self.index(p);
            let case_id = self.case_id(p);
            let ok = st.outcome[p] == Some(Outcome::Ok);
            let mcap = (ok && self.options.mcap.level().is_some())
                .then(|| format!("{CASES_DIR}/{case_id}.mcap"));
            ManifestCase {
                case_id,
                index: k,
                input_hash: &self.plan.hashes[k],
                status: st.outcome[p].map_or("pending", Outcome::name),
                resumed: st.resumed[p],
                elapsed_s: st.elapsed_s[p],
                mcap,
                error: st.errors.get(&p).map(String::as_str),
            }
        };
        let m = Manifest {
            tool: "monorail-vbi",
            tool_version: crate::VERSION,
            state,
            started_at: &self.started_at,
            finished_at,
            grid: &self.grid_json,
            grid_hash: self.grid.hash(),
            shard: ShardInfo {
                index: self.options.shard.index(),
                count: self.options.shard.count(),
            },
            mcap: self.options.mcap.name(),
            jobs: self.jobs,
            counts: self.counts(st),
            columns: &self.header,
            warnings: &st.warnings,
            cases: LazySeq {
                len: self.in_shard,
                item: &case,
            },
        };
        let path = self.options.out_dir.join(MANIFEST);
        let mut f = files::create(&path)?;
        serde_json::to_writer_pretty(&mut f, &m).map_err(|e| SweepError::io(&path, e))?;
        f.write_all(b"\n").map_err(|e| SweepError::io(&path, e))?;
        files::commit(f)
    }

    /// Writes `results.csv` and `results.jsonl` from the journal, in case
    /// order; cases without an entry are `pending`.
    fn write_results(&self, st: &State) -> Result<(), SweepError> {
        let out = &self.options.out_dir;
        let mut w = ResultsWriter::create(out, self.header.clone())?;
        let mut reader = JournalReader::open(&out.join(JOURNAL))?;
        let mut cells = Vec::with_capacity(self.header.len());
        for p in 0..self.in_shard {
            let k = self.index(p);
            let entry = st.offsets[p].map(|o| reader.read_at(o)).transpose()?;
            row_cells(
                self.grid,
                k,
                &self.case_id(p),
                &self.plan.runner_columns,
                entry
                    .as_ref()
                    .map(|e| (e.outcome, &e.row, e.error.as_deref())),
                &mut cells,
            );
            w.row(&cells)?;
        }
        w.commit()
    }
}

/// Text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string())
}

/// Runs point `k`; any error or panic becomes the failure text (one line).
pub(super) fn run_one(
    grid: &Grid,
    runner: &dyn CaseRunner,
    k: usize,
    mcap: Option<&McapRequest>,
) -> Result<CaseRow, String> {
    let case = grid.case(k).map_err(|e| e.to_string())?;
    match catch_unwind(AssertUnwindSafe(|| runner.run(&case, mcap))) {
        Ok(Ok(row)) => Ok(row),
        Ok(Err(e)) => Err(e.to_string()),
        Err(payload) => Err(format!(
            "the runner panicked: {}",
            panic_message(payload.as_ref())
        )),
    }
    .map_err(|e| {
        e.split('\n')
            .map(str::trim_end)
            .collect::<Vec<_>>()
            .join("; ")
    })
}

/// A case that ran (or failed), with its wall time.
pub(super) struct Ran {
    pub(super) outcome: Outcome,
    pub(super) error: Option<String>,
    pub(super) row: CaseRow,
    pub(super) elapsed: Duration,
}

/// [`run_one`] timed, its failure turned into an empty row.
pub(super) fn run_timed(
    grid: &Grid,
    runner: &dyn CaseRunner,
    k: usize,
    mcap: Option<&McapRequest>,
) -> Ran {
    let t0 = Instant::now();
    let result = run_one(grid, runner, k, mcap);
    let elapsed = t0.elapsed();
    match result {
        Ok(row) => Ran {
            outcome: Outcome::Ok,
            error: None,
            row,
            elapsed,
        },
        Err(msg) => Ran {
            outcome: Outcome::Failed,
            error: Some(msg),
            row: CaseRow::new(),
            elapsed,
        },
    }
}

/// Prepares the output directory: refuses one that holds a sweep unless
/// resuming; removes temporaries of a killed run; opens the journal.
fn prepare_out_dir(
    options: &SweepOptions,
) -> Result<(usize, Journal, Option<super::journal::Recovered>), SweepError> {
    let out = &options.out_dir;
    let out_err = |reason: String| SweepError::OutDir {
        path: out.display().to_string(),
        reason,
    };
    if out.exists() && !out.is_dir() {
        return Err(out_err("exists and is not a directory".into()));
    }
    let holds_sweep = out.join(MANIFEST).exists() || out.join(JOURNAL).exists();
    if holds_sweep && !options.resume {
        return Err(out_err(format!(
            "already holds a sweep ({MANIFEST}); pass --resume to continue it, or choose another --out"
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| SweepError::io(out, e))?;
    let cases = out.join(CASES_DIR);
    if options.mcap.level().is_some() {
        std::fs::create_dir_all(&cases).map_err(|e| SweepError::io(&cases, e))?;
    }
    let removed = remove_temporaries(out)? + remove_temporaries(&cases)?;
    let journal_path = out.join(JOURNAL);
    if options.resume {
        let (j, r) = Journal::recover(&journal_path)?;
        Ok((removed, j, Some(r)))
    } else {
        Ok((removed, Journal::create(&journal_path)?, None))
    }
}

/// Runs the cases of `options.shard` of `grid` through `runner` and writes
/// the results into `options.out_dir`.
///
/// Every grid point is built and validated first (in parallel): an invalid
/// point is a [`SweepError::Point`] naming its axis, and nothing is written.
/// Cases then run on a pool of `options.jobs` threads of its own; a case
/// that fails (error or panic) is a row with status `failed` and the sweep
/// goes on. Setting `cancel` stops the sweep cleanly: cases already running
/// finish, the rest stay `pending`, the results files and the manifest are
/// written, and [`SweepReport::state`] is [`SweepState::Stopped`].
pub fn run(
    grid: &Grid,
    runner: &dyn CaseRunner,
    options: &SweepOptions,
    observer: &dyn SweepObserver,
    cancel: &AtomicBool,
) -> Result<SweepReport, SweepError> {
    let (jobs, pool) = build_pool(options.jobs)?;
    let started_at = utc_timestamp(SystemTime::now());
    let plan = plan(grid, runner, &pool)?;

    let (temporaries_removed, journal, recovered) = prepare_out_dir(options)?;
    let in_shard = options.shard.points(grid.len()).count();
    let ctx = Context {
        grid,
        options,
        plan: &plan,
        header: plan.header(grid),
        grid_json: toml_json(&toml::Value::Table(grid.resolved_table())),
        started_at,
        jobs,
        in_shard,
    };
    let mut st = State {
        journal,
        offsets: vec![None; in_shard],
        outcome: vec![None; in_shard],
        resumed: vec![false; in_shard],
        elapsed_s: vec![None; in_shard],
        errors: HashMap::new(),
        warnings: plan.rejected_warning(grid).into_iter().collect(),
        warned_columns: HashSet::new(),
        last_manifest: Instant::now(),
        fatal: None,
    };

    // What an earlier run finished: the last matching entry of each case.
    let mut journal_cut_bytes = 0;
    if let Some(r) = recovered {
        journal_cut_bytes = r.cut_bytes;
        if r.bad_lines > 0 {
            st.warnings.push(format!(
                "{JOURNAL}: {} unreadable lines skipped",
                r.bad_lines
            ));
        }
        let s = options.shard;
        for (offset, e) in r.entries {
            let k = e.index;
            if k >= grid.len() || !s.contains(k) {
                continue;
            }
            let p = (k - (s.index() - 1) as usize) / s.count() as usize;
            let matches = e.input_hash == plan.hashes[k]
                && e.case_id == ctx.case_id(p)
                && e.tool_version == crate::VERSION
                && !(options.retry_failed && e.outcome == Outcome::Failed)
                && match options.mcap {
                    McapMode::None => true,
                    mode => {
                        e.mcap == mode.name()
                            && (e.outcome == Outcome::Failed || ctx.mcap_path(&e.case_id).is_file())
                    }
                };
            if matches {
                st.offsets[p] = Some(offset);
                st.outcome[p] = Some(e.outcome);
                st.resumed[p] = true;
                st.elapsed_s[p] = Some(e.elapsed_s);
                match e.error {
                    Some(msg) => st.errors.insert(p, msg),
                    None => st.errors.remove(&p),
                };
            }
        }
    }
    let to_run: Vec<usize> = (0..in_shard).filter(|&p| st.outcome[p].is_none()).collect();
    let resumed = in_shard - to_run.len();
    ctx.write_manifest(&st, "running", None)?;
    observer.planned(&PlanSummary {
        grid_points: grid.len(),
        in_shard,
        to_run: to_run.len(),
        resumed,
        jobs,
        temporaries_removed,
        journal_cut_bytes,
        rejected: plan.rejected,
        first_rejected: plan.first_rejected.clone(),
    });

    let state = Mutex::new(st);
    let stop = AtomicBool::new(false);
    let announced: HashSet<&str> = plan.runner_columns.iter().map(String::as_str).collect();
    drive(&pool, jobs, to_run.len(), cancel, &stop, |i| {
        let p = to_run[i];
        let k = ctx.index(p);
        let case_id = ctx.case_id(p);
        let request = options.mcap.level().map(|level| McapRequest {
            path: ctx.mcap_path(&case_id),
            level,
        });
        let done = run_timed(grid, runner, k, request.as_ref());
        let entry = Entry {
            index: k,
            case_id: case_id.clone(),
            input_hash: plan.hashes[k].clone(),
            tool_version: crate::VERSION.to_string(),
            mcap: options.mcap.name().to_string(),
            outcome: done.outcome,
            error: done.error,
            elapsed_s: done.elapsed.as_secs_f64(),
            row: done.row,
        };
        let mut guard = state.lock().unwrap_or_else(|e| e.into_inner());
        let st = &mut *guard;
        match st.journal.append(&entry) {
            Ok(offset) => st.offsets[p] = Some(offset),
            Err(e) => {
                st.fatal.get_or_insert(e);
                stop.store(true, Ordering::SeqCst);
                return;
            }
        }
        st.outcome[p] = Some(entry.outcome);
        st.elapsed_s[p] = Some(entry.elapsed_s);
        if let Some(msg) = &entry.error {
            st.errors.insert(p, msg.clone());
        }
        warn_unannounced(
            &announced,
            &entry.row,
            &case_id,
            &mut st.warned_columns,
            &mut st.warnings,
        );
        if let Some(req) = &request
            && entry.outcome == Outcome::Ok
            && !req.path.is_file()
        {
            st.warnings.push(format!(
                "case {case_id}: the runner did not write {}",
                req.path.display()
            ));
        }
        if st.last_manifest.elapsed() >= MANIFEST_INTERVAL {
            st.last_manifest = Instant::now();
            if let Err(e) = ctx.write_manifest(st, "running", None) {
                st.fatal.get_or_insert(e);
                stop.store(true, Ordering::SeqCst);
            }
        }
        drop(guard);
        observer.case_done(&CaseDone {
            index: k,
            case_id: &case_id,
            error: entry.error.as_deref(),
            elapsed: done.elapsed,
        });
    });

    let mut st = state.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = st.fatal.take() {
        return Err(e);
    }
    st.journal.sync()?;
    ctx.write_results(&st)?;
    let counts = ctx.counts(&st);
    let finished = utc_timestamp(SystemTime::now());
    let sweep_state = if counts.pending > 0 {
        SweepState::Stopped
    } else {
        SweepState::Complete
    };
    let name = match sweep_state {
        SweepState::Complete => "complete",
        SweepState::Stopped => "stopped",
    };
    ctx.write_manifest(&st, name, Some(&finished))?;
    Ok(SweepReport {
        state: sweep_state,
        out_dir: options.out_dir.clone(),
        counts,
        columns: ctx.header.clone(),
        headline_columns: plan.headline.clone(),
        warnings: st.warnings,
    })
}

#[cfg(test)]
mod tests;
