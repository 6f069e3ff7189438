//! `rockjet keyword export SCENE`: the scene's materials as LS-DYNA cards (`rockjet::keyword`):
//! the rock's *MAT_111 and, for a Mie-Grüneisen jet, its *MAT_NULL with *EOS_GRUNEISEN (the
//! fitted set from the scene's nozzle state), in a chosen unit system, to stdout or `--output`.

use super::scene::{load, refused};
use crate::io::write_atomic;
use crate::UsageError;
use rockjet::keyword::{write_gruneisen, write_hjc, UnitSystem};
use rockjet::scene::JetEos;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ExportArgs {
    scene: PathBuf,
    /// The deck's unit system: kg-m-s, g-cm-us, ton-mm-s or kg-mm-ms.
    #[arg(long, default_value = "kg-m-s")]
    units: String,
    /// File to write (atomically) instead of stdout.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Writes the scene's materials as a deck.
pub fn export(args: ExportArgs) -> anyhow::Result<bool> {
    let units = UnitSystem::named(&args.units).ok_or_else(|| {
        UsageError(format!(
            "--units {}: expected kg-m-s, g-cm-us, ton-mm-s or kg-mm-ms",
            args.units
        ))
    })?;
    let scene = load(&args.scene)?;
    let jet = match scene.jet.eos {
        JetEos::GruneisenFitted => {
            let resolved = scene.resolve().map_err(|e| refused(&args.scene, e))?;
            resolved.jet.fit.map(|fit| fit.parameters)
        }
        _ => scene.printed_jet_gruneisen(),
    };
    let mut deck = write_hjc(&scene.rock.hjc, units, 1);
    match jet {
        Some(fluid) => {
            let cards = write_gruneisen(&fluid, units, 2);
            deck = format!(
                "{}{}",
                deck.trim_end_matches("*END\n"),
                cards.trim_start_matches("*KEYWORD\n")
            );
        }
        None => {
            deck = deck.replace(
                "*END\n",
                "$ the jet's tabulated real-fluid EOS has no keyword card\n*END\n",
            )
        }
    }
    match &args.output {
        Some(path) => {
            write_atomic(path, deck.as_bytes()).map_err(|e| UsageError(format!("--output: {e}")))?
        }
        None => say!("{}", deck.trim_end())?,
    }
    Ok(true)
}
