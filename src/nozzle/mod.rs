//! The nozzle's velocity-density model (seed section 2): 1-D steady adiabatic flow with wall
//! friction in a cylindrical bore, from the inlet pressure and temperature to the jet.
//!
//! Conservative formulation (the consistent one): mass G = rho u = const (seed eq. 1), energy
//! h + u^2/2 = h0 (eq. 2), momentum dp + rho u du = -f_D (rho u^2 / 2) dx / d (eq. 3 with the
//! Darcy factor, f_D = 4 f_Fanning). With rho = rho(p, h) and h = h0 - u^2/2 this gives
//!
//!   dp/dx = -f_D rho u^2 / (2 d) * (1 - u^2 rho_h / rho) / (1 - M^2),
//!
//! rho_p = (drho/dp)_h, rho_h = (drho/dh)_p, 1/c^2 = rho_p + rho_h / rho: the Fanno line, which
//! chokes where M = 1. The seed's formulation (eqs. 5, 6, 10) keeps h constant and uses
//! dp/dx = -2 f rho u^2 / d with f from its eq. (4) in that Fanning form.
//!
//! Friction factor conventions: eq. (3) and eq. (6), written 2 f u^2 / d, are the Fanning form
//! (Darcy would read f u^2 / (2 d)); eq. (4) gives values within 10-15 % of Colebrook's Darcy
//! factor, four times the Fanning one (`tests::seed_eq4_is_a_darcy_factor`).
//! The conservative formulation therefore uses eq. (4) as f_D; the seed formulation uses it as
//! printed, which counts the wall friction four times over.
//!
//! The x-integration is an adaptive Dormand-Prince 5(4) scheme with error control on p; u follows
//! from G at each p by Newton's method, so mass holds to the Newton tolerance.
//!
//! Files: the fluid adapters (`fluid.rs`), the friction factors (`friction.rs`), the bore's ODE
//! (`bore.rs`) and the stagnation-inlet solve for the mass flow (`stagnation.rs`).

mod bore;
mod fluid;
mod friction;
mod stagnation;

pub use fluid::{FlowFluid, FlowState, PerfectGas};
pub use friction::{colebrook_friction_factor, seed_friction_factor};

use crate::eos::EosError;
use bore::{BoreFlow, Run};

/// Why a nozzle flow could not be computed, or where it ended.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NozzleError {
    /// An input is out of its allowed range.
    #[error("{name} = {value}: {reason}")]
    Input {
        /// Name of the input.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What the input must satisfy.
        reason: &'static str,
    },
    /// The equation of state refused a state.
    #[error("fluid state: {0}")]
    Eos(#[from] EosError),
    /// The expansion reaches the saturation line, outside the single-phase jet model.
    #[error(
        "the expansion reaches the two-phase region (saturation line) at p = {pressure_pa} Pa: outside the single-phase jet model"
    )]
    Saturation {
        /// Pressure of the two-phase state reached [Pa].
        pressure_pa: f64,
    },
    /// No bore inlet pressure (stagnation inlet) gives the outlet pressure.
    #[error("no bore inlet pressure gives the outlet pressure {p_out_pa} Pa")]
    NoSolution {
        /// The outlet pressure asked for [Pa].
        p_out_pa: f64,
    },
}

/// The wall friction model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Friction {
    /// The seed's eq. (4) from the local Reynolds number.
    Seed,
    /// A given Darcy factor (the Fanno check).
    ConstantDarcy(f64),
    /// Frictionless.
    None,
}

/// How the flow enters the bore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inlet {
    /// p and T are stagnation values at rest upstream; an isentropic entry accelerates the fluid,
    /// and the mass flow is the one that meets the outlet pressure, or chokes.
    Stagnation,
    /// The seed's eq. (9): p and T are the bore's inlet state, the entry speed M1 times its sound
    /// speed; the flow runs the bore's length whatever the exit pressure.
    Mach(f64),
}

/// Which momentum and energy equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// Mass G = rho u, energy h + u^2/2 = h0 and momentum with the Darcy factor: the Fanno line.
    Conservative,
    /// Seed eqs. (5), (6), (10): constant h, friction term 2 f rho u^2 / d.
    Seed,
}

/// The bore: a straight cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bore {
    /// Bore diameter [m].
    pub diameter_m: f64,
    /// Bore length [m].
    pub length_m: f64,
    /// Absolute wall roughness [m].
    pub roughness_m: f64,
}

impl Default for Bore {
    /// The seed's jet radius is 4 mm (diameter 8 mm); it gives no length or roughness: here
    /// L = 50 mm (L/d = 6.25, a common cylindrical jet nozzle) and 1.5 um (drawn steel tube).
    fn default() -> Self {
        Self {
            diameter_m: 8e-3,
            length_m: 50e-3,
            roughness_m: 1.5e-6,
        }
    }
}

/// A nozzle problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nozzle {
    /// Inlet pressure [Pa]: the stagnation or the bore's inlet pressure, as `inlet` says.
    pub inlet_pressure_pa: f64,
    /// Inlet temperature [K]: the stagnation or the bore's inlet temperature, as `inlet` says.
    pub inlet_temperature_k: f64,
    /// Pressure outside the nozzle [Pa].
    pub outlet_pressure_pa: f64,
    /// The bore's geometry.
    pub bore: Bore,
    /// The wall friction model.
    pub friction: Friction,
    /// How the flow enters the bore.
    pub inlet: Inlet,
    /// Which momentum and energy equations.
    pub formulation: Formulation,
}

/// One point along the bore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BorePoint {
    /// Distance from the bore entry [m].
    pub x_m: f64,
    /// The fluid state.
    pub state: FlowState,
    /// Flow velocity [m/s].
    pub u_m_s: f64,
    /// Mach number u / c [-].
    pub mach: f64,
    /// Darcy friction factor used here.
    pub friction_factor: f64,
    /// Reynolds number rho u d / mu [-].
    pub reynolds: f64,
}

impl BorePoint {
    /// A starting point for the solvers: a state and a speed, no friction yet.
    fn guess(state: FlowState, u_m_s: f64) -> Self {
        Self {
            x_m: 0.0,
            state,
            u_m_s,
            mach: u_m_s / state.sound_speed_m_s,
            friction_factor: 0.0,
            reynolds: 0.0,
        }
    }
}

/// The solved flow.
#[derive(Debug, Clone, PartialEq)]
pub struct NozzleFlow {
    /// The last point of `profile`: the bore exit, or where the flow choked.
    pub exit: BorePoint,
    /// Mass flow rate [kg/s].
    pub mass_flow_kg_s: f64,
    /// The exit is sonic and its pressure above the outlet pressure.
    pub choked: bool,
    /// The points along the bore, from the entry to `exit`.
    pub profile: Vec<BorePoint>,
}

/// Mach number at which the integration treats the flow as choked (the Fanno ODE is singular
/// at 1). It also stops, as choked, where its steps collapse below 1e-10 of the bore length on
/// the way there: the reported sonic exit then has M between 0.99 and 1.
pub const CHOKING_MACH: f64 = 0.9999;
const RELATIVE_TOLERANCE: f64 = 1e-10;

fn check_input(nozzle: &Nozzle) -> Result<(), NozzleError> {
    let positive = [
        ("inlet_pressure_pa", nozzle.inlet_pressure_pa),
        ("inlet_temperature_k", nozzle.inlet_temperature_k),
        ("outlet_pressure_pa", nozzle.outlet_pressure_pa),
        ("diameter_m", nozzle.bore.diameter_m),
        ("length_m", nozzle.bore.length_m),
    ];
    for (name, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(NozzleError::Input {
                name,
                value,
                reason: "must be finite and positive",
            });
        }
    }
    if !(nozzle.bore.roughness_m.is_finite() && nozzle.bore.roughness_m >= 0.0) {
        return Err(NozzleError::Input {
            name: "roughness_m",
            value: nozzle.bore.roughness_m,
            reason: "must be finite and not negative",
        });
    }
    if nozzle.outlet_pressure_pa >= nozzle.inlet_pressure_pa {
        return Err(NozzleError::Input {
            name: "outlet_pressure_pa",
            value: nozzle.outlet_pressure_pa,
            reason: "must be below inlet_pressure_pa",
        });
    }
    if let Inlet::Mach(m) = nozzle.inlet {
        if !(m.is_finite() && m > 0.0 && m < 1.0) {
            return Err(NozzleError::Input {
                name: "inlet_mach",
                value: m,
                reason: "must be in (0, 1): the bore is entered subsonically",
            });
        }
    }
    if let Friction::ConstantDarcy(f) = nozzle.friction {
        if !(f.is_finite() && f >= 0.0) {
            return Err(NozzleError::Input {
                name: "friction_factor",
                value: f,
                reason: "must be finite and not negative",
            });
        }
    }
    Ok(())
}

impl Nozzle {
    /// Solves the flow through the bore.
    pub fn solve<F: FlowFluid>(&self, fluid: &F) -> Result<NozzleFlow, NozzleError> {
        check_input(self)?;
        let inlet = fluid.at_tp(self.inlet_temperature_k, self.inlet_pressure_pa)?;
        let area = 0.25 * std::f64::consts::PI * self.bore.diameter_m.powi(2);
        let finish = |profile: Vec<BorePoint>, choked: bool, g: f64| {
            let exit = *profile.last().expect("a profile starts at the entry");
            NozzleFlow {
                exit,
                mass_flow_kg_s: g * area,
                choked,
                profile,
            }
        };
        match self.inlet {
            Inlet::Mach(m1) => {
                let u1 = m1 * inlet.sound_speed_m_s;
                let g = inlet.density_kg_m3 * u1;
                let enthalpy = match self.formulation {
                    Formulation::Conservative => inlet.enthalpy_j_kg + 0.5 * u1 * u1,
                    Formulation::Seed => inlet.enthalpy_j_kg,
                };
                let flow = BoreFlow {
                    fluid,
                    nozzle: self,
                    mass_flux: g,
                    enthalpy,
                };
                let entry = flow.point(0.0, inlet.pressure_pa, &BorePoint::guess(inlet, u1))?;
                Ok(match flow.run(entry)? {
                    Run::Exit(profile) => finish(profile, false, g),
                    Run::Choked(profile) => finish(profile, true, g),
                })
            }
            Inlet::Stagnation => self.solve_stagnation(fluid, &inlet, finish),
        }
    }

    /// The isentropic expansion of the exit state to the outlet pressure outside the nozzle
    /// (the free jet's), or why it leaves the single-phase EOS (CO2 to 0.1 MPa crosses the
    /// triple point).
    pub fn free_expansion<F: FlowFluid>(
        &self,
        fluid: &F,
        flow: &NozzleFlow,
    ) -> Result<FlowState, NozzleError> {
        fluid.at_ps(self.outlet_pressure_pa, flow.exit.state.entropy_j_kgk)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::FluidKind;
    use approx::assert_relative_eq;

    fn nozzle(temperature_k: f64, p_out: f64, friction: Friction) -> Nozzle {
        Nozzle {
            inlet_pressure_pa: 60e6,
            inlet_temperature_k: temperature_k,
            outlet_pressure_pa: p_out,
            bore: Bore::default(),
            friction,
            inlet: Inlet::Stagnation,
            formulation: Formulation::Conservative,
        }
    }

    #[test]
    fn the_fluids_answer_the_eos_contract_as_their_flow_states() {
        let gas = PerfectGas {
            gamma: 1.4,
            gas_constant_j_kgk: 287.0,
            viscosity_pa_s: 1.8e-5,
        };
        let co2 = FluidKind::Co2;
        let fluids: [(&dyn FlowFluid, f64, f64); 2] = [(&gas, 300.0, 1e5), (&co2, 340.0, 60e6)];
        for (fluid, temperature_k, pressure_pa) in fluids {
            let s = fluid.at_tp(temperature_k, pressure_pa).unwrap();
            let state = fluid
                .state(
                    s.density_kg_m3,
                    s.enthalpy_j_kg - s.pressure_pa / s.density_kg_m3,
                )
                .unwrap();
            assert_relative_eq!(state.pressure_pa, pressure_pa, max_relative = 1e-9);
            assert_relative_eq!(
                state.sound_speed_m_s,
                s.sound_speed_m_s,
                max_relative = 1e-9
            );
            assert_relative_eq!(
                state.temperature_k.unwrap(),
                temperature_k,
                max_relative = 1e-9
            );
        }
    }

    #[test]
    fn seed_eq4_is_a_darcy_factor() {
        for (re, eps) in [(1e5, 0.0), (1e6, 1e-4), (1e7, 1e-3)] {
            let ratio = seed_friction_factor(re, eps) / colebrook_friction_factor(re, eps);
            // Within 20 % of Colebrook's Darcy factor; the Fanning factor is a quarter of it.
            assert!(
                (0.8..1.2).contains(&ratio),
                "Re {re}, eps/d {eps}: ratio {ratio}"
            );
        }
    }

    #[test]
    fn colebrook_satisfies_its_equation() {
        let (re, eps) = (3e5, 2e-4);
        let f = colebrook_friction_factor(re, eps);
        let rhs = -2.0 * (eps / 3.7 + 2.51 / (re * f.sqrt())).log10();
        assert_relative_eq!(1.0 / f.sqrt(), rhs, max_relative = 1e-14);
    }

    #[test]
    fn frictionless_co2_reaches_the_reference_isentropic_speed() {
        // docs/references.md: isentropic expansion from 60 MPa to 10 MPa gives 335.1 m/s at 340 K.
        let flow = nozzle(340.0, 10e6, Friction::None)
            .solve(&FluidKind::Co2)
            .unwrap();
        assert!((flow.exit.u_m_s - 335.1).abs() < 0.1, "{}", flow.exit.u_m_s);
        assert!(!flow.choked);
    }

    #[test]
    fn a_low_outlet_pressure_chokes_the_frictionless_co2_nozzle_near_5_9_mpa() {
        // docs/references.md: a converging nozzle from 60 MPa, 340 K chokes at about 5.9 MPa.
        let flow = nozzle(340.0, 3e6, Friction::None)
            .solve(&FluidKind::Co2)
            .unwrap();
        assert!(flow.choked);
        assert!(
            (flow.exit.state.pressure_pa - 5.9e6).abs() < 0.1e6,
            "{}",
            flow.exit.state.pressure_pa
        );
    }

    #[test]
    fn friction_slows_the_jet_and_conserves_mass() {
        let flow = nozzle(340.0, 10e6, Friction::Seed)
            .solve(&FluidKind::Co2)
            .unwrap();
        let free = nozzle(340.0, 10e6, Friction::None)
            .solve(&FluidKind::Co2)
            .unwrap();
        assert!(flow.exit.u_m_s < free.exit.u_m_s);
        let g = flow.profile[0].state.density_kg_m3 * flow.profile[0].u_m_s;
        for pt in &flow.profile {
            assert!((pt.state.density_kg_m3 * pt.u_m_s / g - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn co2_to_0_1_mpa_chokes_and_its_free_expansion_leaves_the_single_phase_model() {
        let n = nozzle(340.0, 0.1e6, Friction::Seed);
        let flow = n.solve(&FluidKind::Co2).unwrap();
        assert!(flow.choked && flow.exit.state.pressure_pa > 5e6);
        // Isentropic from the exit to 0.1 MPa crosses the dome and the triple point.
        assert!(matches!(
            n.free_expansion(&FluidKind::Co2, &flow),
            Err(NozzleError::Saturation { .. } | NozzleError::Eos(_))
        ));
    }

    #[test]
    fn an_inlet_next_to_the_critical_temperature_solves() {
        // 304.5 K, 0.37 K above Tc: at 60 MPa a dense fluid; near pc on the way out it would
        // not be, so the exit pressure is kept well above it.
        let flow = nozzle(304.5, 10e6, Friction::Seed)
            .solve(&FluidKind::Co2)
            .unwrap();
        assert!(flow.exit.u_m_s > 250.0 && flow.exit.u_m_s < 350.0 && !flow.choked);
    }

    #[test]
    fn very_rough_walls_slow_the_jet_more() {
        let mut rough = nozzle(340.0, 10e6, Friction::Seed);
        rough.bore.roughness_m = 0.05 * rough.bore.diameter_m;
        let smooth = nozzle(340.0, 10e6, Friction::Seed)
            .solve(&FluidKind::Co2)
            .unwrap();
        let rough = rough.solve(&FluidKind::Co2).unwrap();
        assert!(rough.exit.u_m_s < smooth.exit.u_m_s);
        assert!(rough.profile[1].friction_factor > 2.0 * smooth.profile[1].friction_factor);
    }

    #[test]
    fn a_long_bore_chokes_at_its_exit() {
        // 2 m of bore (f L/d about 3) from 60 MPa, 340 K to 6 MPa: the Fanno line chokes at
        // 7.0 MPa. The integration stops where its steps collapse, at M = 0.99 here.
        let mut long = nozzle(340.0, 6e6, Friction::Seed);
        long.bore.length_m = 2.0;
        let flow = long.solve(&FluidKind::Co2).unwrap();
        assert!(flow.choked);
        assert!(flow.exit.mach > 0.99 && flow.exit.state.pressure_pa > 6.5e6);
    }

    #[test]
    fn water_expanded_to_1_mpa_stays_liquid_and_subsonic() {
        let flow = nozzle(340.0, 1e6, Friction::Seed)
            .solve(&FluidKind::Water)
            .unwrap();
        assert!(!flow.choked && flow.exit.mach < 0.3);
        assert!((flow.exit.state.pressure_pa / 1e6 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_seed_formulation_differs_from_the_conservative_one() {
        let mut seed = nozzle(340.0, 10e6, Friction::Seed);
        seed.formulation = Formulation::Seed;
        let seed = seed.solve(&FluidKind::Co2).unwrap();
        let conservative = nozzle(340.0, 10e6, Friction::Seed)
            .solve(&FluidKind::Co2)
            .unwrap();
        // Eq. (4) read as Fanning in eq. (6) quadruples the friction, but constant h leaves the
        // kinetic energy out of the energy balance, so the seed's jet comes out lighter
        // (768 against 798 kg/m^3 at 60 -> 10 MPa, 340 K) and no slower.
        assert!(seed.exit.state.density_kg_m3 < 0.98 * conservative.exit.state.density_kg_m3);
    }

    #[test]
    fn bad_input_is_a_typed_error_naming_the_field() {
        let mut bad = nozzle(340.0, 70e6, Friction::Seed);
        assert!(matches!(
            bad.solve(&FluidKind::Co2),
            Err(NozzleError::Input {
                name: "outlet_pressure_pa",
                ..
            })
        ));
        bad.outlet_pressure_pa = f64::NAN;
        assert!(matches!(
            bad.solve(&FluidKind::Co2),
            Err(NozzleError::Input {
                name: "outlet_pressure_pa",
                ..
            })
        ));
        bad.outlet_pressure_pa = 10e6;
        bad.inlet_temperature_k = 5000.0;
        assert!(matches!(
            bad.solve(&FluidKind::Co2),
            Err(NozzleError::Eos(_))
        ));
    }
}
