//! `monorail-vbi modes CASE [--json]`: the bridge's natural modes, their
//! kinds and effective masses.

use monorail_vbi_core::case::{Case, build};
use monorail_vbi_core::modal::{self, ModalBasis, ModelSummary};
use std::path::PathBuf;

/// Arguments of `modes`.
#[derive(clap::Args)]
pub struct Args {
    /// Case TOML file.
    pub file: PathBuf,
    /// Print the JSON contract (docs/outputs.md) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `modes`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let case = Case::from_file(&args.file)?;
    let v = case.validator();
    let bridge = build::bridge_model(case.spec(), &v)?;
    let basis = build::modal_basis(&bridge, case.spec(), &v)?;
    if args.json {
        println!("{}", modal::modes_json(&bridge, &basis));
        return Ok(());
    }
    if !case.spec().title.is_empty() {
        println!("{}", case.spec().title);
    }
    print!("{}", super::check::summary_text(&ModelSummary::of(&bridge)));
    print!("{}", table(&basis));
    for w in &basis.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// The modes as a fixed-width table.
fn table(b: &ModalBasis) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "\n{:>4} {:>9} {:>7}  {:<16} {:<12} {:<24} {:>17}   {:>17}\n",
        "mode",
        "freq [Hz]",
        "damping",
        "kind",
        "component",
        "motion",
        "eff. mass x/y/z %",
        "cumulative x/y/z %"
    ));
    for m in &b.modes {
        let c = &m.class;
        let motion = match c.beam_phase {
            Some(p) => format!("{} {}", c.direction.name(), p.name()),
            None => c.direction.name().to_string(),
        };
        let pct = |v: [f64; 3]| {
            format!(
                "{:5.1} {:5.1} {:5.1}",
                100.0 * v[0],
                100.0 * v[1],
                100.0 * v[2]
            )
        };
        s.push_str(&format!(
            "{:>4} {:>9.3} {:>6.2}%  {:<16} {:<12} {:<24} {:>17}   {:>17}\n",
            m.index,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            c.kind.name(),
            c.component.name(),
            motion,
            pct(m.effective_mass_fraction),
            pct(m.cumulative_mass_fraction)
        ));
    }
    s
}
