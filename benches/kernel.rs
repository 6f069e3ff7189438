//! Kernel evaluation throughput in 3-D: W and grad W per second for each kernel.
//! Inputs (a fixed set of separations filling the support) are built outside the timed closures.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nalgebra::Vector3;
use rockjet::kernel::{Kernel, KernelKind};
use std::hint::black_box;

const H: f64 = 1.0;
const SAMPLES: usize = 4096;

/// Separations on a deterministic low-discrepancy sequence inside the cube [-2h, 2h]^3.
fn separations() -> Vec<Vector3<f64>> {
    let golden = [
        0.819_172_513_396_164_4,
        0.671_043_606_703_789_2,
        0.549_700_477_901_970_1,
    ];
    (0..SAMPLES)
        .map(|i| {
            let u = |a: f64| ((0.5 + a * i as f64).fract() * 4.0 - 2.0) * H;
            Vector3::new(u(golden[0]), u(golden[1]), u(golden[2]))
        })
        .collect()
}

fn bench_kernels(c: &mut Criterion) {
    let rs = separations();
    let mut group = c.benchmark_group("kernel-3d");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    for kernel in KernelKind::ALL {
        group.bench_with_input(BenchmarkId::new("w", kernel.name()), &rs, |b, rs| {
            b.iter(|| rs.iter().map(|r| kernel.w(black_box(r), H)).sum::<f64>())
        });
        group.bench_with_input(BenchmarkId::new("grad_w", kernel.name()), &rs, |b, rs| {
            b.iter(|| {
                rs.iter().fold(Vector3::zeros(), |acc, r| {
                    acc + kernel.grad_w(black_box(r), H)
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_kernels);
criterion_main!(benches);
