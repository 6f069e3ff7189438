//! SPH throughput on 3-D cubic lattices of an elastic solid (the HJC rock's moduli): the
//! neighbour-grid build and one full solid-mechanics step (material update, ghosts-free pair
//! loop, deviatoric rate, leapfrog), on 1 and 2 threads. Throughput is in particles per second,
//! so one step of N particles at T seconds reads N / T particle-steps/s.
//! `ROCKJET_BENCH_SIZES=10000,100000` limits the sizes (default 10k, 100k, 1M);
//! `ROCKJET_BENCH_SHUFFLE=1` numbers the particles in a fixed pseudo-random order instead of
//! the lattice's, as a jet run's become (rows join at the inlet, splash leaves).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nalgebra::{SVector, Vector3};
use rockjet::kernel::SUPPORT_OVER_H;
use rockjet::material::elastic::LinearElastic;
use rockjet::sph::model::SolidModel;
use rockjet::sph::neighbours::CellGrid;
use rockjet::sph::particles::Particles;
use rockjet::sph::solver::{Simulation, SphSettings};
use std::hint::black_box;

const SPACING_M: f64 = 1e-3;
const DENSITY_KG_M3: f64 = 2440.0;

fn sizes() -> Vec<usize> {
    std::env::var("ROCKJET_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 100_000, 1_000_000])
}

/// The lattice indices 0..n, in order or (`ROCKJET_BENCH_SHUFFLE` set) shuffled by a fixed
/// linear congruential sequence.
fn numbering(n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    if std::env::var_os("ROCKJET_BENCH_SHUFFLE").is_some() {
        let mut state = 12345u64;
        for i in (1..n).rev() {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            order.swap(i, (state >> 33) as usize % (i + 1));
        }
    }
    order
}

/// A cube of about `n` particles with a small deterministic velocity field.
fn lattice(n: usize) -> Particles<3> {
    let side = (n as f64).cbrt().round() as usize;
    let mut p = Particles::default();
    for k in numbering(side * side * side) {
        let (a, b, c) = (k % side, (k / side) % side, k / (side * side));
        let x = Vector3::new(a as f64, b as f64, c as f64) * SPACING_M;
        let v = Vector3::new(
            (0.37 * k as f64).sin(),
            (0.71 * k as f64).sin(),
            (0.13 * k as f64).sin(),
        ) * 0.1;
        p.push(
            x,
            v,
            DENSITY_KG_M3 * SPACING_M.powi(3),
            DENSITY_KG_M3,
            0.0,
            0,
        );
    }
    p
}

fn simulation(n: usize) -> Simulation<3> {
    let rock = LinearElastic::new(DENSITY_KG_M3, 16e9, 14.86e9).expect("valid moduli");
    Simulation::new(
        lattice(n),
        vec![Box::new(SolidModel::new(rock))],
        SphSettings::default(),
        vec![],
        vec![],
    )
    .expect("valid lattice")
}

fn bench_sph(c: &mut Criterion) {
    let mut group = c.benchmark_group("sph-3d-solid");
    group.sample_size(10);
    for n in sizes() {
        let positions: Vec<SVector<f64, 3>> = lattice(n).position_m;
        let radius = SUPPORT_OVER_H * SphSettings::default().smoothing_factor * SPACING_M;
        group.throughput(Throughput::Elements(positions.len() as u64));
        group.bench_with_input(BenchmarkId::new("neighbour-grid", n), &positions, |b, x| {
            b.iter(|| CellGrid::build(black_box(x), radius))
        });
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            let mut sim = pool.install(|| simulation(n));
            if threads == 1 {
                eprintln!(
                    "memory at {n} particles: {:.0} bytes per particle at the peak of a step",
                    sim.peak_bytes_per_particle()
                );
            }
            group.bench_function(
                BenchmarkId::new(format!("step-{threads}-threads"), n),
                |b| b.iter(|| pool.install(|| sim.step(f64::INFINITY).expect("stable step"))),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench_sph);
criterion_main!(benches);
