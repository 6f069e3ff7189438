//! One module per `rockjet` command: its clap arguments and its `run`.

pub mod eos;
pub mod keyword;
pub mod material_point;
pub mod nozzle;
pub mod run;
pub mod scene;
pub mod verify;

use anyhow::Context;

/// Sizes the global worker pool (default: all cores).
fn set_threads(threads: Option<u16>) -> anyhow::Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.into())
            .build_global()
            .context("cannot start the worker threads")?;
    }
    Ok(())
}
