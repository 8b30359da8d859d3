//! Aerodynamics benchmarks: the cost of one modified-Newtonian tabulation of a sphere-cone
//! (37 angles × 12 Mach numbers, what `model = "newtonian"` does once per run) and the cost of
//! a coefficient lookup (what the right-hand side does at every stage), linear law versus
//! table.
//!
//! Run briefly: `cargo bench -p sarasim --bench aero -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sarasim::aero::newtonian::{
    CpMax, Newtonian, NewtonianTable, Profile, SphereCone, uniform_alpha_deg,
};
use sarasim::aero::{Aerodynamics, MachPolicy, PitchDamping, StaticModel};

const MACH: [f64; 12] = [
    0.5, 0.8, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 25.0,
];

fn sara_newtonian() -> Newtonian {
    let g = SphereCone {
        nose_radius_m: 0.35,
        cone_half_angle_rad: 20f64.to_radians(),
        base_radius_m: 0.5,
        length_m: Some(1.8),
    };
    Newtonian {
        profile: Profile::sphere_cone(&g, 32).expect("valid geometry"),
        cp_max: CpMax::default(),
        reference_area_m2: PI * 0.25,
        reference_length_m: 1.75,
        cg_from_nose_m: 0.2,
        meridian_panels: 36,
    }
}

/// 1024 (α, M) pairs scattered over the circle and the Mach range (defeats branch prediction).
fn scattered() -> Vec<(f64, f64)> {
    (0..1024)
        .map(|k| {
            let a = -PI + 2.0 * PI * ((k as f64 * 0.618_034) % 1.0);
            let m = 0.3 + 24.0 * ((k as f64 * 0.414_214) % 1.0);
            (a, m)
        })
        .collect()
}

/// 1024 (α, M) pairs along an entry-like sweep: a decaying pitch oscillation while Mach falls
/// from 7 to 0.4, as consecutive right-hand-side calls see them.
fn sweep() -> Vec<(f64, f64)> {
    (0..1024)
        .map(|k| {
            let t = k as f64 / 1023.0;
            let a = 2.5 * (-3.0 * t).exp() * (40.0 * t).cos();
            (a, 7.0 - 6.6 * t)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let alpha = uniform_alpha_deg(5.0).expect("5 divides 180");
    let model = sara_newtonian();
    c.bench_function("newtonian_table_37x12_sphere_cone", |b| {
        b.iter(|| {
            NewtonianTable::new(black_box(model.clone()), &alpha, &MACH, MachPolicy::Clamp)
                .expect("tabulates")
        })
    });

    let linear = Aerodynamics::default();
    let table = Aerodynamics {
        model: StaticModel::Newtonian(
            NewtonianTable::new(model.clone(), &alpha, &MACH, MachPolicy::Clamp)
                .expect("tabulates"),
        ),
        damping: PitchDamping::Constant(-0.1),
        activation_altitude_m: 100e3,
    };
    for (group, xs) in [("lookup_sweep", sweep()), ("lookup_scattered", scattered())] {
        let mut g = c.benchmark_group(group);
        g.throughput(Throughput::Elements(xs.len() as u64));
        for (name, aero) in [("linear", &linear), ("newtonian_table", &table)] {
            g.bench_function(name, |b| {
                b.iter(|| {
                    let mut s = 0.0;
                    for (a, m) in &xs {
                        let c = aero.coefficients(black_box(*a), black_box(*m));
                        s += c.axial + c.normal + c.moment;
                    }
                    s
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
