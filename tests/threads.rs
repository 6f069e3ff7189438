//! 1 against 2 threads: a jet scene run 200+ steps on either pool ends bitwise alike in every
//! field. The checkpoint holds every field (positions, velocities, density, energy, h, pressure,
//! sound speed, deviatoric stress, the rates, viscosity alphas, the energy and mass accounts, and
//! each material's history: damage, plastic strain), so equal checkpoints mean equal fields.

mod common;

use rockjet::scene::{JetRun, Scene};

/// The tiny scene in `dimension` ("2", "3" or "\"axisymmetric\""), run on `threads` threads to
/// at least 200 steps; its checkpoint, step count and particle counts (start, end).
fn run_on<const D: usize>(dimension: &str, threads: usize) -> (Vec<u8>, u64, usize, usize) {
    let text = common::tiny_scene(40.0, 20.0)
        .replace("dimension = 2", &format!("dimension = {dimension}"));
    let scene = Scene::from_toml(&text).unwrap().resolve().unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut run = JetRun::<D>::new(&scene).unwrap();
        let start = run.sim.particles.len();
        let mut t = 0.0;
        while run.sim.steps() < 200 {
            t += 1e-6;
            run.advance_to(t, |_| {}).unwrap();
        }
        let stressed = run.sim.particles.deviator_pa.iter().any(|s| s.norm() > 0.0);
        assert!(stressed, "the rock was never loaded");
        (
            run.save_checkpoint(&[]),
            run.sim.steps(),
            start,
            run.sim.particles.len(),
        )
    })
}

fn same_on_one_and_two_threads<const D: usize>(dimension: &str) {
    let (one, two) = (run_on::<D>(dimension, 1), run_on::<D>(dimension, 2));
    assert!(one.1 >= 200);
    assert!(one.3 > one.2, "the jet added no particles");
    assert_eq!((one.1, one.2, one.3), (two.1, two.2, two.3));
    if let Some(at) = one.0.iter().zip(&two.0).position(|(a, b)| a != b) {
        panic!("{dimension}: the checkpoints differ first at byte {at}");
    }
    assert_eq!(one.0.len(), two.0.len());
}

#[test]
fn a_planar_jet_scene_is_bitwise_alike_on_one_and_two_threads() {
    same_on_one_and_two_threads::<2>("2");
}

#[test]
fn an_axisymmetric_jet_scene_is_bitwise_alike_on_one_and_two_threads() {
    same_on_one_and_two_threads::<2>("\"axisymmetric\"");
}

#[test]
fn a_3d_quarter_jet_scene_is_bitwise_alike_on_one_and_two_threads() {
    same_on_one_and_two_threads::<3>("3");
}
