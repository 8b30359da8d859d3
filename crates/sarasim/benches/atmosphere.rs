//! Atmosphere lookups per second: `Us1976::at` (all properties) and `Us1976::density_kg_m3`
//! (the hot path of every right-hand side), over altitudes from a fixed LCG sequence so that
//! branch prediction sees a realistic, unpredictable mix of layers and node intervals.
//!
//! Criterion reports time per batch of `N` lookups and, with `Throughput::Elements`, lookups
//! per second; ns/lookup = batch time / N.
//! Run briefly: `cargo bench -p sarasim --bench atmosphere -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sarasim::atmosphere::{Atmosphere, AtmosphereModel, Exponential, Us1976};
use std::hint::black_box;

/// Lookups per batch.
const N: usize = 1024;

/// Altitudes (m) uniformly spread over [lo_m, hi_m) by a 64-bit LCG (Knuth's MMIX constants).
fn altitudes(lo_m: f64, hi_m: f64) -> Vec<f64> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    (0..N)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            lo_m + u * (hi_m - lo_m)
        })
        .collect()
}

fn bench_atmosphere(c: &mut Criterion) {
    let us76 = AtmosphereModel::Us1976(Us1976::new());
    let expo = AtmosphereModel::Exponential(Exponential::paper_fit_20_80km());
    let mut group = c.benchmark_group("atmosphere");
    group.throughput(Throughput::Elements(N as u64));
    for (label, lo, hi) in [
        ("0-150km", 0.0, 150_000.0),
        ("0-86km", 0.0, 86_000.0),
        ("86-150km", 86_000.0, 150_000.0),
    ] {
        let z = altitudes(lo, hi);
        group.bench_with_input(BenchmarkId::new("us1976_at", label), &z, |b, z| {
            b.iter(|| {
                let mut acc = 0.0;
                for &h in z {
                    let s = us76.at(black_box(h));
                    acc += s.density_kg_m3 + s.sound_speed_m_s + s.viscosity_pa_s;
                }
                acc
            })
        });
        group.bench_with_input(BenchmarkId::new("us1976_density", label), &z, |b, z| {
            b.iter(|| {
                let mut acc = 0.0;
                for &h in z {
                    acc += us76.density_kg_m3(black_box(h));
                }
                acc
            })
        });
    }
    let z = altitudes(0.0, 150_000.0);
    group.bench_with_input(
        BenchmarkId::new("exponential_density", "0-150km"),
        &z,
        |b, z| {
            b.iter(|| {
                let mut acc = 0.0;
                for &h in z {
                    acc += expo.density_kg_m3(black_box(h));
                }
                acc
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench_atmosphere);
criterion_main!(benches);
