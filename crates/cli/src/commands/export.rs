//! `monorail-vbi export RUN.mcap --csv DIR`: the time histories of an MCAP
//! log as CSV files, one per topic (`docs/outputs.md`, *export*).

use super::UsageError;
use monorail_vbi_core::{ExportError, error_chain, export_csv};
use std::path::PathBuf;

/// Arguments of `export`.
#[derive(clap::Args)]
pub struct Args {
    /// The MCAP log (`run --out DIR` writes DIR/run.mcap; a sweep's
    /// `cases/<id>.mcap` with `--mcap full`).
    pub mcap: PathBuf,
    /// Output directory (must not exist, or be empty): one CSV file per
    /// time-history topic, `DIR/<topic>.csv`.
    #[arg(long, value_name = "DIR")]
    pub csv: PathBuf,
}

/// Runs `export`.
pub fn run(args: Args) -> super::CliResult {
    let summary = match export_csv(&args.mcap, &args.csv) {
        Ok(s) => s,
        Err(e @ ExportError::Input { .. }) => return Err(UsageError(error_chain(&e)).into()),
        Err(ExportError::Output(e)) => return Err(e.into()),
        Err(e) => return Err(anyhow::Error::from(e).into()),
    };
    let rows: u64 = summary.topics.iter().map(|t| t.rows).sum();
    println!(
        "{} topics, {rows} rows, written to {}",
        summary.topics.len(),
        summary.out_dir.display()
    );
    for t in &summary.topics {
        println!(
            "  {} -> {} ({} rows, {} columns)",
            t.topic,
            t.file.display(),
            t.rows,
            t.columns.len()
        );
    }
    if !summary.skipped.is_empty() {
        println!(
            "not tables, left out: {} (the summary is in summary.json)",
            summary.skipped.join(", ")
        );
    }
    Ok(())
}
