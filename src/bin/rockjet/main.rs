//! The `rockjet` command line: clap parsing and dispatch to one module per command
//! (`commands/`), the verification harness (`harness/`) and the output writers (`io/`).
//!
//! Exit codes: 0 when the command succeeded (for `verify`, when every gated metric passes), 1
//! when it failed (a gate, a case or a run that cannot finish; for `eos`, a state that could not
//! be computed), 2 for bad usage (unknown case, unreadable or inconsistent input, unwritable
//! output, out-of-range flags).

/// `println!` that gives back the write's error (a closed pipe: `rockjet ... | head -1`)
/// instead of panicking; `main` ends quietly on a broken pipe.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)
    }};
}

mod commands;
mod harness;
mod io;
mod units;

use clap::{Parser, Subcommand};
use commands::{eos, keyword, material_point, nozzle, run, scene, verify};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "rockjet",
    version,
    about = "SPH simulation of Sc-CO2 and water jets breaking rock"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the verification cases, gate them on the tolerance table and write reports.
    Verify(verify::VerifyArgs),
    /// Drive one material point along a strain path and write its states as CSV
    /// (step,strain,mu,pressure_Pa,sigma_eq_Pa,damage,plastic_strain,plastic_vol_strain).
    MaterialPoint(material_point::MaterialPointArgs),
    /// Jet-on-rock scenes: `scene check SCENE` prints counts, memory and the time step.
    Scene {
        #[command(subcommand)]
        command: SceneCommand,
    },
    /// Run a scene: time series, VTU snapshots, checkpoints and a summary in --out.
    Run(run::RunArgs),
    /// The nozzle flow from inlet pressure and temperature to the jet (u, rho, T, p at the exit).
    Nozzle(nozzle::NozzleArgs),
    /// Fluid properties at (T, p): one state, or every row of a CSV with columns T_K,p_Pa.
    Eos(eos::EosArgs),
    /// LS-DYNA keyword decks: `keyword export SCENE` writes the scene's materials as cards.
    Keyword {
        #[command(subcommand)]
        command: KeywordCommand,
    },
}

#[derive(Subcommand)]
enum KeywordCommand {
    /// Write the scene's rock (*MAT_111) and Mie-Grüneisen jet (*MAT_NULL, *EOS_GRUNEISEN).
    Export(keyword::ExportArgs),
}

#[derive(Subcommand)]
enum SceneCommand {
    /// Check a scene: particle counts, memory, time step; exit 2 if it is inconsistent or too big.
    Check { scene: PathBuf },
}

/// A failure the user caused, reported with exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct UsageError(pub(crate) String);

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            let _ = error.print();
            return ExitCode::from(if error.use_stderr() { 2 } else { 0 });
        }
    };
    let outcome = match cli.command {
        Command::Verify(args) => verify::run(args),
        Command::MaterialPoint(args) => material_point::run(args),
        Command::Scene {
            command: SceneCommand::Check { scene },
        } => scene::check(&scene),
        Command::Run(args) => run::run(args),
        Command::Nozzle(args) => nozzle::run(args),
        Command::Eos(args) => eos::run(args),
        Command::Keyword {
            command: KeywordCommand::Export(args),
        } => keyword::export(args),
    };
    match outcome {
        Ok(all_passed) => ExitCode::from(if all_passed { 0 } else { 1 }),
        Err(error) if closed_pipe(&error) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("rockjet: {error:#}");
            let usage = error.chain().any(|cause| cause.is::<UsageError>());
            ExitCode::from(if usage { 2 } else { 1 })
        }
    }
}

/// The reader of stdout went away (`| head`): not the command's failure.
fn closed_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
