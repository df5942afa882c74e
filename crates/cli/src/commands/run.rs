//! `monorail-vbi run CASE [--set key=value ...] [--out DIR] [--json]`: one
//! coupled train–bridge simulation; prints the headline responses and the
//! index table, writes `DIR/summary.json` and `DIR/run.mcap`.

use super::UsageError;
use Align::{Left as L, Right as R};
use monorail_vbi_core::{
    Align, Case, Column, Histories, LogLevel, RunLogOptions, Summary, TextTable, create_parent_dir,
    failing, parse_set, render_table, render_verdict, run_case_shared, write_summary,
};
use std::path::PathBuf;

/// What the MCAP log holds.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum McapArg {
    /// No MCAP file.
    None,
    /// Case and indices only.
    Summary,
    /// Every time history and the 3D scene.
    Full,
}

/// Arguments of `run`.
#[derive(clap::Args)]
pub struct Args {
    /// Case TOML file.
    pub file: PathBuf,
    /// Override a key by its dotted path, e.g. `--set train.speed_kmh=80`
    /// (the value is TOML: numbers, "strings" or bare words, [arrays]).
    // The doc comment is clap's help text: its brackets are literal.
    #[allow(rustdoc::broken_intra_doc_links)]
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Directory for summary.json and run.mcap (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print summary.json on stdout instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// MCAP log in --out (default full).
    #[arg(long, value_enum, default_value = "full")]
    pub mcap: McapArg,
    /// Rate of the MCAP time histories, Hz of simulation time.
    #[arg(long, default_value_t = 200.0)]
    pub mcap_rate_hz: f64,
    /// Exit with status 3 when an index exceeds its limit (after writing
    /// every output).
    #[arg(long)]
    pub fail_on_limit: bool,
    /// Print every index, not only the failures and the worst of each kind.
    #[arg(long)]
    pub all_indices: bool,
}

/// Parses `--set key=value` arguments ([`parse_set`]).
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, toml::Value)>, UsageError> {
    sets.iter()
        .map(|s| parse_set(s).map_err(UsageError))
        .collect()
}

/// Runs `run`.
pub fn run(args: Args) -> super::CliResult {
    let sets = parse_sets(&args.set)?;
    if !(args.mcap_rate_hz > 0.0 && args.mcap_rate_hz.is_finite()) {
        return Err(UsageError(format!(
            "--mcap-rate-hz {}: must be a positive rate",
            args.mcap_rate_hz
        ))
        .into());
    }
    let base = Case::from_file(&args.file)?;
    let case = base.with_overrides(sets.iter().map(|(k, v)| (k.as_str(), v.clone())))?;
    let mcap_path = args.out.as_ref().map(|d| d.join("run.mcap"));
    let level = match args.mcap {
        McapArg::None => None,
        McapArg::Summary => Some(LogLevel::Summary),
        McapArg::Full => Some(LogLevel::Full),
    };
    // --out is created only when the run starts writing (after the case is
    // read and prepared), so a bad input leaves no directory behind.
    if let Some(dir) = &args.out
        && dir.exists()
        && !dir.is_dir()
    {
        return Err(UsageError(format!(
            "--out {}: exists and is not a directory",
            dir.display()
        ))
        .into());
    }
    let log = match (&mcap_path, level) {
        (Some(p), Some(level)) => Some((
            p.as_path(),
            RunLogOptions {
                level,
                history_rate_hz: args.mcap_rate_hz,
                ..RunLogOptions::default()
            },
        )),
        _ => None,
    };
    // `run` writes the summary and the log (streamed from each frame): the
    // histories no index reads are not kept.
    let out = run_case_shared(&case, log, None, Histories::ForIndices)?;
    if let Some(dir) = &args.out {
        let path = dir.join("summary.json");
        create_parent_dir(&path)?;
        write_summary(&path, &out.summary)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out.summary).map_err(anyhow::Error::from)?
        );
    } else {
        print!("{}", headline(&out.summary));
        println!();
        if args.all_indices {
            print!("{}", render_table(&out.summary.indices));
        } else {
            print!("{}", render_verdict(&out.summary.indices));
        }
        if let Some(dir) = &args.out {
            println!("\nwrote {}", dir.join("summary.json").display());
            if let Some(l) = &out.log {
                println!(
                    "wrote {} ({} messages, {:.1} MB)",
                    l.path.display(),
                    l.message_count,
                    l.bytes as f64 / 1e6
                );
            }
        }
    }
    for w in &out.summary.warnings {
        eprintln!("warning: {w}");
    }
    let n_fail = failing(&out.summary.indices).count();
    if args.fail_on_limit && n_fail > 0 {
        return Err(super::CliError::LimitExceeded(format!(
            "{n_fail} of {} indices exceed their limits",
            out.summary.indices.len()
        )));
    }
    Ok(())
}

fn opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map(|x| format!("{:.*}", digits, x * scale))
        .unwrap_or_else(|| "-".into())
}

/// A table of fixed-width columns one space apart.
fn fixed(columns: &[(Align, usize)]) -> TextTable {
    TextTable::new(
        columns
            .iter()
            .map(|&(align, width)| Column {
                align,
                width: Some(width),
                gap: 1,
            })
            .collect(),
    )
}

/// The headline responses: mid-span points and cars.
pub fn headline(s: &Summary) -> String {
    let mut t = String::new();
    if !s.title.is_empty() {
        t.push_str(&format!("{}\n", s.title));
    }
    t.push_str(&format!(
        "{} cars at {} km/h, {} model, {} modes, dt = {} s, {} steps ({:.2} s)\n\n",
        s.cars_count, s.speed_kmh, s.fidelity, s.n_modes, s.dt_s, s.n_steps, s.duration_s
    ));
    if s.track == "rigid" {
        t.push_str("rigid track: no bridge, no bridge responses\n");
    } else {
        t.push_str(&format!(
            "deck accelerations a_z, a_y low-pass filtered at {:.1} Hz (raw peaks in summary.json)\n",
            s.bridge_acceleration_cutoff_hz
        ));
        let mut points = vec![
            [
                "beam",
                "point",
                "x [m]",
                "w_dyn [mm]",
                "w_stat [mm]",
                "v_dyn [mm]",
                "a_z [m/s²]",
                "a_y [m/s²]",
                "impact",
            ]
            .map(str::to_string)
            .to_vec(),
        ];
        // The deck accelerations judged against the limits: low-pass filtered
        // (raw peaks are in summary.json).
        for p in s.points.iter().filter(|p| p.point.ends_with("-mid")) {
            points.push(vec![
                p.beam.to_string(),
                p.point.clone(),
                format!("{:.2}", p.x_m),
                format!("{:.3}", p.disp_vertical_max_abs_m * 1e3),
                format!("{:.3}", p.static_disp_vertical_max_abs_m * 1e3),
                format!("{:.3}", p.disp_lateral_max_abs_m * 1e3),
                format!(
                    "{:.3}",
                    p.acc_vertical_filtered_max_abs_mps2
                        .unwrap_or(p.acc_vertical_max_abs_mps2)
                ),
                format!(
                    "{:.3}",
                    p.acc_lateral_filtered_max_abs_mps2
                        .unwrap_or(p.acc_lateral_max_abs_mps2)
                ),
                opt(p.impact_coefficient, 1.0, 3),
            ]);
        }
        t.push_str(
            &fixed(&[
                (L, 5),
                (L, 8),
                (R, 8),
                (R, 11),
                (R, 11),
                (R, 11),
                (R, 12),
                (R, 12),
                (R, 7),
            ])
            .render(&points),
        );
    }
    t.push('\n');
    t.push_str(&match (s.car_window.x_start_m, s.car_window.x_end_m) {
        (Some(x0), Some(x1)) => format!(
            "car indices over each car's time on the {} (output.car_window = \"bridge\"): from its first tyre at x = {x0:.2} m to its last tyre off at x = {x1:.2} m\n",
            if s.track == "rigid" { "judged rigid track" } else { "bridge" }
        ),
        _ => "car indices over the whole record (output.car_window = \"record\")\n".to_string(),
    });
    let mut cars = vec![
        [
            "car",
            "window [s]",
            "a_z [m/s²]",
            "a_y [m/s²]",
            "W_z vert",
            "W_z lat",
            "a_w,z [m/s²]",
            "ΔP/P",
        ]
        .map(str::to_string)
        .to_vec(),
    ];
    for c in &s.cars {
        let window = match (c.window.t_start_s, c.window.t_end_s) {
            (Some(a), Some(b)) => format!("{a:.3}–{b:.3}"),
            _ => "(empty)".to_string(),
        };
        cars.push(vec![
            c.car.clone(),
            window,
            opt(c.body_acc_vertical_max_abs_mps2, 1.0, 3),
            opt(c.body_acc_lateral_max_abs_mps2, 1.0, 3),
            opt(c.sperling_vertical, 1.0, 3),
            opt(c.sperling_lateral, 1.0, 3),
            opt(c.iso2631_vertical_weighted_rms_mps2, 1.0, 3),
            opt(c.wheel_load_reduction_max, 1.0, 3),
        ]);
    }
    t.push_str(
        &fixed(&[
            (L, 6),
            (R, 13),
            (R, 12),
            (R, 12),
            (R, 10),
            (R, 10),
            (R, 12),
            (R, 8),
        ])
        .render(&cars),
    );
    t
}
