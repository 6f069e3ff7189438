//! rockjet: SPH simulation of supercritical-CO2 and water jets breaking rock.
//!
//! This crate is the physics library. It never prints, never panics on user input and knows
//! nothing of the command line, plotting or file formats; the `rockjet` binary's harness and
//! CLI (under `src/bin/rockjet/`, behind the default feature `cli`) build on it.

#![warn(missing_docs)]
// Units are written in brackets, `[Pa]`, `[kg/m^3]`, throughout the docs: they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod eos;
pub mod kernel;
pub mod keyword;
pub mod material;
pub mod morphology;
pub mod nozzle;
pub mod quadrature;
pub mod riemann;
pub mod scene;
pub mod sph;
#[cfg(test)]
mod testing;
