//! Material models: fluid equations of state; solid strength, damage and pressure curves; the
//! interface the SPH solver calls, and the material-point driver that calibrates them.

pub mod elastic;
pub mod fluid;
pub mod gruneisen;
pub mod gruneisen_fit;
pub mod hjc;
pub mod ideal_gas;
pub mod plasticity;
pub mod point;
pub mod real_fluid;
pub mod solid;
