//! `monorail-vbi`: the command-line shell over `monorail-vbi-core`.
//!
//! Argument parsing, printing and progress live here; all logic is callable
//! from the core. Exit status: 0 on success, 2 for bad input (case, vehicle,
//! grid, CSV or arguments), 1 when a computation fails, 130 for a sweep
//! stopped by Ctrl-C, 3 for an index over its limit with `--fail-on-limit`
//! (decided by `commands::CliError::exit_status`, from `core::ExitStatus`).

mod commands;

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "monorail-vbi",
    version,
    about = "Straddle-monorail vehicle-bridge interaction engine"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a case or a vehicle file and print a model summary.
    Check(commands::check::Args),
    /// Ride-comfort indices (Sperling, ISO 2631-1) of measured accelerations in a CSV file.
    Comfort(commands::comfort::Args),
    /// Write the irregularity profiles of a case to CSV (x_m, then one column
    /// per tyre path, metres).
    Profile(commands::profile::Args),
    /// Design envelope: for every variant of a grid, the intervals of one
    /// searched key (e.g. the speed) in which every code limit holds, and
    /// the index governing each boundary (envelope.csv, docs/sweeps.md).
    Envelope(commands::envelope::Args),
    /// Write the time histories of an MCAP log as CSV files, one per topic
    /// (t_s, then every field with its unit).
    Export(commands::export::Args),
    /// Write a new case: a shipped bridge with a shipped vehicle, commented,
    /// and the JSON Schemas an editor checks it with (never overwrites).
    Init(commands::init::Args),
    /// Print the JSON Schema of a case, vehicle or grid file (schema/).
    Schema(commands::schema::Args),
    /// Compute the bridge's natural modes (table, or JSON with --json).
    Modes(commands::modes::Args),
    /// Run one coupled train-bridge simulation (summary.json, MCAP log).
    Run(commands::run::Args),
    /// Run a parameter sweep over a grid file (docs/sweeps.md): results.csv,
    /// results.jsonl, manifest.json and one MCAP file per case.
    Sweep(commands::sweep::Args),
    /// Print a shell completion script, e.g. `monorail-vbi completions bash >
    /// ~/.local/share/bash-completion/completions/monorail-vbi`.
    Completions {
        /// The shell: bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version on stdout (exit 0) and usage errors
            // on stderr (exit 2).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let result = match cli.command {
        Command::Check(a) => commands::check::run(a),
        Command::Comfort(a) => commands::comfort::run(a),
        Command::Envelope(a) => commands::envelope::run(a),
        Command::Export(a) => commands::export::run(a),
        Command::Profile(a) => commands::profile::run(a),
        Command::Init(a) => commands::init::run(a),
        Command::Schema(a) => commands::schema::run(a),
        Command::Modes(a) => commands::modes::run(a),
        Command::Run(a) => commands::run::run(a),
        Command::Sweep(a) => commands::sweep::run(a),
        Command::Completions { shell } => {
            clap_complete::generate(
                shell,
                &mut Cli::command(),
                "monorail-vbi",
                &mut std::io::stdout(),
            );
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let status = e.exit_status();
            // The message and its causes, joined by ": " (anyhow's `{:#}`).
            eprintln!("error: {:#}", anyhow::Error::from(e));
            ExitCode::from(status.code())
        }
    }
}
