//! `rockjet keyword export SCENE`: the scene's rock as an LS-DYNA *MAT_111 deck
//! (`rockjet::keyword`), in a chosen unit system, to stdout or `--output`.

use super::scene::load;
use crate::io::write_atomic;
use crate::UsageError;
use rockjet::keyword::{write_hjc, UnitSystem};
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

/// Writes the scene's rock as a deck.
pub fn export(args: ExportArgs) -> anyhow::Result<bool> {
    let units = UnitSystem::named(&args.units).ok_or_else(|| {
        UsageError(format!(
            "--units {}: expected kg-m-s, g-cm-us, ton-mm-s or kg-mm-ms",
            args.units
        ))
    })?;
    let scene = load(&args.scene)?;
    let deck = write_hjc(&scene.rock.hjc, units, 1);
    match &args.output {
        Some(path) => {
            write_atomic(path, deck.as_bytes()).map_err(|e| UsageError(format!("--output: {e}")))?
        }
        None => say!("{}", deck.trim_end())?,
    }
    Ok(true)
}
