//! `rockjet nozzle`: the nozzle flow from inlet pressure and temperature to the jet, for one
//! inlet temperature or a sweep, as text or CSV, with the profile along the bore on request.
//! Bad input exits 2 with a message naming the flag (the caller maps [`UsageError`]); a flow that
//! cannot be computed (the expansion reaching the saturation line, say) exits 1 with the reason.

use super::eos::FluidArg;
use crate::io::write_atomic;
use crate::UsageError;
use rockjet::eos::FluidKind;
use rockjet::nozzle::{Bore, Formulation, Friction, Inlet, Nozzle, NozzleError, NozzleFlow};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The CSV columns of one state, exactly.
pub const HEADER: &str =
    "T_inlet_K,u_exit_m_s,rho_exit_kg_m3,T_exit_K,p_exit_Pa,mach_exit,mass_flow_kg_s,choked";

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrictionArg {
    /// The seed's eq. (4) (a Darcy factor), from the local Reynolds number.
    Seed,
    None,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InletArg {
    /// The given p and T are at rest upstream; the mass flow meets the outlet pressure or chokes.
    Stagnation,
    /// The seed's eq. (9): p and T at the bore's entry, entered at --inlet-mach.
    Mach,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormulationArg {
    /// Mass, energy h + u^2/2 and momentum with friction (the Fanno line).
    Conservative,
    /// The seed's eqs. (5), (6), (10): constant h, friction 2 f rho u^2 / d.
    Seed,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    Text,
    Csv,
}

/// The flags of `rockjet nozzle`.
#[derive(Debug, clap::Args)]
// A negative number (`--strain-max -0.05`, `--temperature -5`) is a value, not a flag.
#[command(allow_negative_numbers = true)]
pub struct NozzleArgs {
    #[arg(long, value_enum)]
    fluid: FluidArg,
    /// Inlet pressure [Pa] (or with a unit: 60MPa).
    #[arg(long, value_name = "PA", value_parser = crate::units::pressure_pa)]
    inlet_pressure: f64,
    /// Inlet temperature [K] (or with a unit: 330K; ignored with --sweep-temperature).
    #[arg(
        long,
        value_name = "K",
        value_parser = crate::units::temperature_k,
        required_unless_present = "sweep_temperature"
    )]
    inlet_temperature: Option<f64>,
    /// Outlet (ambient) pressure [Pa] (or with a unit: 0.1MPa), below the inlet pressure.
    #[arg(long, value_name = "PA", value_parser = crate::units::pressure_pa)]
    outlet_pressure: f64,
    /// Bore diameter [m] (or with a unit: 8mm; default 8 mm: the seed's 4 mm jet radius).
    #[arg(long, value_name = "M", value_parser = crate::units::length_m, default_value_t = Bore::default().diameter_m)]
    diameter: f64,
    /// Bore length [m] (or with a unit: 50mm; the seed gives none; default 50 mm, L/d = 6.25).
    #[arg(long, value_name = "M", value_parser = crate::units::length_m, default_value_t = Bore::default().length_m)]
    length: f64,
    /// Wall roughness [m] (or with a unit: 1.5um; the seed gives none; default 1.5 um, drawn
    /// steel tube).
    #[arg(long, value_name = "M", value_parser = crate::units::length_m, default_value_t = Bore::default().roughness_m)]
    roughness: f64,
    #[arg(long, value_enum, default_value = "seed")]
    friction: FrictionArg,
    #[arg(long, value_enum, default_value = "stagnation")]
    inlet: InletArg,
    /// Entry Mach number for --inlet mach.
    #[arg(long, value_name = "M")]
    inlet_mach: Option<f64>,
    #[arg(long, value_enum, default_value = "conservative")]
    formulation: FormulationArg,
    #[arg(long, value_enum, default_value = "text")]
    format: FormatArg,
    /// CSV of x, p, T, rho, u, Mach, f and Re along the bore (of the first state of a sweep).
    #[arg(long, value_name = "FILE")]
    profile: Option<PathBuf>,
    /// Inlet temperatures T0:T1:DT [K], inclusive (T0 and T1 may carry a unit: 300K:60C:10).
    #[arg(long, value_name = "T0:T1:DT")]
    sweep_temperature: Option<String>,
}

/// The library's input names and the flags they come from.
const FLAGS: [(&str, &str); 7] = [
    ("inlet_pressure_pa", "--inlet-pressure"),
    ("inlet_temperature_k", "--inlet-temperature"),
    ("outlet_pressure_pa", "--outlet-pressure"),
    ("diameter_m", "--diameter"),
    ("length_m", "--length"),
    ("roughness_m", "--roughness"),
    ("inlet_mach", "--inlet-mach"),
];

/// The flag a library input name belongs to.
fn flag_of(name: &str) -> &'static str {
    FLAGS
        .iter()
        .find(|(input, _)| *input == name)
        .map_or("an input", |(_, flag)| flag)
}

/// A library message with its input names written as the flags (a reason can name a second
/// input: "must be below inlet_pressure_pa").
fn in_flags(message: &str) -> String {
    FLAGS
        .iter()
        .fold(message.to_string(), |text, (input, flag)| {
            text.replace(input, flag)
        })
}

fn temperatures(args: &NozzleArgs) -> Result<Vec<f64>, UsageError> {
    let Some(sweep) = &args.sweep_temperature else {
        return Ok(vec![args
            .inlet_temperature
            .expect("clap requires one of the two")]);
    };
    let bad = || {
        UsageError(format!(
            "--sweep-temperature {sweep}: expected T0:T1:DT with DT > 0 and T0 <= T1"
        ))
    };
    let parts: Vec<&str> = sweep.split(':').collect();
    let [t0, t1, dt] = parts[..] else {
        return Err(bad());
    };
    // DT is a difference: kelvin, with or without its K.
    let dt = dt.trim().trim_end_matches('K').parse::<f64>();
    let (Ok(t0), Ok(t1), Ok(dt)) = (
        crate::units::temperature_k(t0),
        crate::units::temperature_k(t1),
        dt,
    ) else {
        return Err(bad());
    };
    if !(t0.is_finite() && t1.is_finite() && dt.is_finite() && dt > 0.0 && t0 <= t1) {
        return Err(bad());
    }
    let n = ((t1 - t0) / dt + 1e-9).floor() as usize;
    if n > 10_000 {
        return Err(UsageError(format!(
            "--sweep-temperature {sweep}: more than 10000 states"
        )));
    }
    Ok((0..=n).map(|k| t0 + k as f64 * dt).collect())
}

fn nozzle(args: &NozzleArgs, temperature_k: f64) -> Result<Nozzle, UsageError> {
    let inlet = match (args.inlet, args.inlet_mach) {
        (InletArg::Stagnation, None) => Inlet::Stagnation,
        (InletArg::Mach, Some(m)) => Inlet::Mach(m),
        (InletArg::Mach, None) => return Err(UsageError("--inlet mach needs --inlet-mach".into())),
        (InletArg::Stagnation, Some(_)) => {
            return Err(UsageError(
                "--inlet-mach applies only to --inlet mach".into(),
            ))
        }
    };
    let fluid = args.fluid.kind().fluid();
    if !(temperature_k >= fluid.t_min_k && temperature_k <= fluid.t_max_k) {
        return Err(UsageError(format!(
            "--inlet-temperature {temperature_k} K is outside the equation's range [{}, {}] K",
            fluid.t_min_k, fluid.t_max_k
        )));
    }
    Ok(Nozzle {
        inlet_pressure_pa: args.inlet_pressure,
        inlet_temperature_k: temperature_k,
        outlet_pressure_pa: args.outlet_pressure,
        bore: Bore {
            diameter_m: args.diameter,
            length_m: args.length,
            roughness_m: args.roughness,
        },
        friction: match args.friction {
            FrictionArg::Seed => Friction::Seed,
            FrictionArg::None => Friction::None,
        },
        inlet,
        formulation: match args.formulation {
            FormulationArg::Conservative => Formulation::Conservative,
            FormulationArg::Seed => Formulation::Seed,
        },
    })
}

fn csv_line(temperature_k: f64, flow: &NozzleFlow) -> String {
    let e = &flow.exit;
    format!(
        "{temperature_k},{},{},{},{},{},{},{}",
        e.u_m_s,
        e.state.density_kg_m3,
        e.state.temperature_k,
        e.state.pressure_pa,
        e.mach,
        flow.mass_flow_kg_s,
        flow.choked
    )
}

fn profile_csv(flow: &NozzleFlow) -> String {
    let mut out =
        String::from("x_m,p_Pa,T_K,rho_kg_m3,u_m_s,mach,friction_factor_darcy,reynolds\n");
    for pt in &flow.profile {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            pt.x_m,
            pt.state.pressure_pa,
            pt.state.temperature_k,
            pt.state.density_kg_m3,
            pt.u_m_s,
            pt.mach,
            pt.friction_factor,
            pt.reynolds
        );
    }
    out
}

pub fn run(args: NozzleArgs) -> anyhow::Result<bool> {
    let temperatures = temperatures(&args)?;
    let kind: FluidKind = args.fluid.kind();
    let mut all_ok = true;
    if args.format == FormatArg::Csv {
        say!("{HEADER}")?;
    }
    for (k, &t) in temperatures.iter().enumerate() {
        let problem = nozzle(&args, t)?;
        match problem.solve(&kind) {
            Ok(flow) => {
                if k == 0 {
                    if let Some(path) = &args.profile {
                        write_atomic(path, profile_csv(&flow).as_bytes())
                            .map_err(|e| UsageError(format!("--profile: {e}")))?;
                    }
                }
                match args.format {
                    FormatArg::Csv => say!("{}", csv_line(t, &flow))?,
                    FormatArg::Text => {
                        let e = &flow.exit;
                        say!(
                            "{} from {:.3} MPa, {t:.2} K to {:.3} MPa: u = {:.2} m/s, rho = {:.2} kg/m^3, T = {:.2} K, p_exit = {:.4} MPa, Mach {:.4}, mass flow {:.4} kg/s{}",
                            kind.name(),
                            args.inlet_pressure / 1e6,
                            args.outlet_pressure / 1e6,
                            e.u_m_s,
                            e.state.density_kg_m3,
                            e.state.temperature_k,
                            e.state.pressure_pa / 1e6,
                            e.mach,
                            flow.mass_flow_kg_s,
                            if flow.choked { ", choked" } else { "" }
                        )?;
                        if flow.choked {
                            match problem.free_expansion(&kind, &flow) {
                                Ok(s) => say!(
                                    "  beyond the exit, isentropic to {:.3} MPa: T = {:.2} K, rho = {:.2} kg/m^3",
                                    args.outlet_pressure / 1e6, s.temperature_k, s.density_kg_m3
                                )?,
                                Err(e) => say!("  beyond the exit, the isentropic expansion to the outlet pressure leaves the model: {e}")?,
                            }
                        }
                    }
                }
            }
            Err(NozzleError::Input {
                name,
                value,
                reason,
            }) => {
                return Err(UsageError(format!(
                    "{} = {value}: {}",
                    flag_of(name),
                    in_flags(reason)
                ))
                .into());
            }
            Err(error) => {
                all_ok = false;
                eprintln!("rockjet nozzle: T = {t} K: {error}");
            }
        }
    }
    Ok(all_ok)
}
