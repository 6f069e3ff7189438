//! Boundaries: mirror planes (symmetry planes and rigid walls, by ghost particles) and the
//! non-reflecting boundary (an impedance-matched dashpot).
//!
//! Mirror ghosts: Libersky et al. (1993) J. Comput. Phys. 109:67, section 4; a ghost is the
//! reflection of a particle within one kernel support of the plane, with the normal velocity
//! reversed (free slip; a symmetry plane or a frictionless rigid wall) or the whole velocity
//! reversed (no-slip wall), and the stress reflected, sigma' = R sigma R.
//!
//! Non-reflecting: Lysmer & Kuhlemeyer (1969) J. Eng. Mech. Div. 95:859, as LS-DYNA's
//! *BOUNDARY_NON_REFLECTING: the face traction sigma_n = -rho c_L v_n, tau = -rho c_S v_t absorbs
//! a wave that arrives along the normal. In SPH the traction acts on the particles within
//! `layer_m` of the face, each with face area (m / rho)^((D-1)/D).
//!
//! Inflow buffer: the layer of an inflow next to its inlet where the fluid carries the prescribed
//! state (the nozzle's exit). Its particles keep the velocity, density and energy they entered
//! with (their rates are set to zero after each evaluation), so they push the fluid below them
//! as the nozzle would, whatever pressure comes back up; a particle leaves the buffer when it
//! moves below the layer's floor. The pair forces the held particles would have felt are work
//! done by the nozzle, booked in the energy budget (`Simulation::buffer_work_j`).

use nalgebra::SVector;

/// How a mirror treats the tangential velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MirrorKind {
    /// Normal velocity reversed: a symmetry plane or a frictionless rigid wall.
    FreeSlip,
    /// Whole velocity reversed: a rigid wall at rest with no slip.
    NoSlip,
}

/// A plane x[axis] = position_m with the material on the side given by `material_above`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MirrorPlane {
    /// Index of the coordinate normal to the plane.
    pub axis: usize,
    /// Position of the plane along `axis` [m].
    pub position_m: f64,
    /// True when the real particles lie at x[axis] > position_m.
    pub material_above: bool,
    /// How the ghosts' velocity is reflected.
    pub kind: MirrorKind,
}

impl MirrorPlane {
    /// Distance of x into the material (negative outside).
    pub fn depth<const D: usize>(&self, x: &SVector<f64, D>) -> f64 {
        let d = x[self.axis] - self.position_m;
        if self.material_above {
            d
        } else {
            -d
        }
    }

    /// The mirror image of position `x` across the plane [m].
    pub fn reflect_position<const D: usize>(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        let mut y = *x;
        y[self.axis] = 2.0 * self.position_m - x[self.axis];
        y
    }

    /// A ghost's velocity for real velocity `v` [m/s]: the normal component reversed (free slip)
    /// or the whole velocity (no slip).
    pub fn reflect_velocity<const D: usize>(&self, v: &SVector<f64, D>) -> SVector<f64, D> {
        match self.kind {
            MirrorKind::NoSlip => -v,
            MirrorKind::FreeSlip => {
                let mut w = *v;
                w[self.axis] = -v[self.axis];
                w
            }
        }
    }

    /// R T R with R the reflection of `axis`: the mixed components change sign.
    pub fn reflect_tensor<const D: usize>(
        &self,
        t: &nalgebra::SMatrix<f64, D, D>,
    ) -> nalgebra::SMatrix<f64, D, D> {
        let mut r = *t;
        for k in 0..D {
            if k != self.axis {
                r[(self.axis, k)] = -t[(self.axis, k)];
                r[(k, self.axis)] = -t[(k, self.axis)];
            }
        }
        r
    }
}

/// A non-reflecting face x[axis] = position_m whose outward normal points along +axis when
/// `outward_positive`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonReflecting {
    /// Index of the coordinate normal to the face.
    pub axis: usize,
    /// Position of the face along `axis` [m].
    pub position_m: f64,
    /// True when the outward normal points along +`axis`.
    pub outward_positive: bool,
    /// Particles closer than this to the face carry the dashpot [m].
    pub layer_m: f64,
}

impl NonReflecting {
    /// Outward unit normal.
    pub fn normal<const D: usize>(&self) -> SVector<f64, D> {
        let mut n = SVector::zeros();
        n[self.axis] = if self.outward_positive { 1.0 } else { -1.0 };
        n
    }

    /// Whether a particle at x carries the dashpot.
    pub fn acts_on<const D: usize>(&self, x: &SVector<f64, D>) -> bool {
        let inward =
            (self.position_m - x[self.axis]) * if self.outward_positive { 1.0 } else { -1.0 };
        (0.0..self.layer_m).contains(&inward)
    }

    /// Dashpot acceleration of a particle of mass m, density rho, velocity v, with
    /// longitudinal and shear wave speeds c_l, c_s.
    pub fn acceleration<const D: usize>(
        &self,
        mass_kg: f64,
        density_kg_m3: f64,
        velocity_m_s: &SVector<f64, D>,
        c_l_m_s: f64,
        c_s_m_s: f64,
    ) -> SVector<f64, D> {
        let n = self.normal::<D>();
        let area = (mass_kg / density_kg_m3).powf((D as f64 - 1.0) / D as f64);
        let v_n = velocity_m_s.dot(&n);
        let v_t = velocity_m_s - n * v_n;
        -(n * (c_l_m_s * v_n) + v_t * c_s_m_s) * (density_kg_m3 * area / mass_kg)
    }
}

/// An inflow's buffer layer: the particles of `material` at or above `floor_m` along `axis`
/// and within `radius_m` of that axis (the distance in the other coordinates) are held at the
/// state they entered with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InflowBuffer {
    /// The material the inflow brings.
    pub material: u16,
    /// The inflow's axis: the coordinate its velocity runs along.
    pub axis: usize,
    /// The layer's lower limit along `axis` [m].
    pub floor_m: f64,
    /// The layer's extent from the axis (the jet's radius and a margin) [m].
    pub radius_m: f64,
}

impl InflowBuffer {
    /// Whether a particle of `material` at `x` is held.
    pub fn holds<const D: usize>(&self, x: &SVector<f64, D>, material: u16) -> bool {
        let lateral: f64 = (0..D)
            .filter(|&a| a != self.axis)
            .map(|a| x[a] * x[a])
            .sum();
        material == self.material
            && x[self.axis] >= self.floor_m
            && lateral <= self.radius_m.powi(2)
    }
}
