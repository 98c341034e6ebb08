//! Uniform shear flow through Lees–Edwards boundaries: the linear velocity profile, the
//! steady temperature of inelastic particles (with the energy balance of shear heating
//! against collisional cooling), and the shear viscosity of the dilute elastic gas against
//! Chapman–Enskog.

use crate::common;

use core::f64::consts::PI;
use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::{Restitution, Vector};
use granular_events::{EventDriven, Stats};
use granular_scene::stress::{Region, kinetic_stress};
use granular_scene::{Engine, Mass, ParryVector, ParticleInit, Scene};

/// The lattice gas of `cells` cells per side at `packing`, temperature 1, sheared at
/// `rate` (flow x, gradient y) and started on the shear profile u_x = γ̇ (y − L_y/2).
fn sheared_gas<V: ParryVector>(cells: usize, packing: f64, rate: f64, seed: u64) -> Scene<V> {
    let gas = granular_events::gas::lattice_gas::<V>(cells, 0.5, packing, 1.0, seed).unwrap();
    let (lo, hi) = gas.boundaries().domain.unwrap();
    let mid = 0.5 * (lo.get(1) + hi.get(1));
    let p = gas.particles();
    let inits = p.positions().iter().zip(p.velocities()).map(|(&x, &v)| {
        let mut v = v;
        v.set(0, v.get(0) + rate * (x.get(1) - mid));
        ParticleInit::new(x, 0.5).velocity(v).mass(Mass::Given(1.0))
    });
    Scene::<V>::builder()
        .domain(lo, hi)
        .periodic([true; 3])
        .lees_edwards(rate, 0, 1)
        .particles(inits)
        .build()
        .unwrap()
}

/// The shear profile of a scene: u(r) = γ̇ (y − L_y/2) x̂.
fn profile<V: Vector>(rate: f64, mid: f64) -> impl Fn(V) -> V {
    move |x: V| {
        let mut u = V::ZERO;
        u.set(0, rate * (x.get(1) - mid));
        u
    }
}

/// Averages of a sheared run over `samples` intervals of `dt`: temperature (peculiar),
/// pressure tensor (kinetic sampled at the interval ends + collisional), the dissipation
/// rate per volume, and the mean flow velocity in `slabs` slabs along y.
struct Averages {
    temperature: Vec<f64>,
    shear_stress: Vec<f64>,
    heating_over_cooling: f64,
    slope: f64,
}

fn run<V: ParryVector, L: granular_collision::CollisionLaw<V, granular_core::Spinless>>(
    engine: &mut EventDriven<V, granular_core::Spinless, L>,
    rate: f64,
    samples: usize,
    dt: f64,
    slabs: usize,
) -> Averages {
    let (lo, hi) = engine.scene().boundaries().domain.unwrap();
    let ly = (hi - lo).get(1);
    let mid = lo.get(1) + 0.5 * ly;
    let volume = common::volume(engine.scene());
    let n = engine.scene().particles().len() as f64;
    let flow = profile::<V>(rate, mid);
    let mut slab_sum = vec![0.0; slabs];
    let mut slab_count = vec![0.0; slabs];
    let (mut temperature, mut shear_stress) = (Vec::new(), Vec::new());
    let mut total = Stats::default();
    let mut heating = 0.0;
    let mut t = engine.time();
    let region = Region::new(lo, hi).unwrap();
    let mut kin_before = kinetic_stress(engine.scene().particles(), &region, &flow).0;
    for _ in 0..samples {
        t += dt;
        let s = engine.advance_to(t).unwrap();
        total.absorb(&s);
        let p = engine.scene().particles();
        let kin = kinetic_stress(p, &region, &flow).0;
        let coll = s.collisional_pressure_tensor(volume).0;
        let p_xy = 0.5 * (kin[0][1] + kin_before[0][1]) + coll[0][1];
        // Shear heats at −P_xy γ̇ per volume.
        heating += -p_xy * rate * volume * dt;
        shear_stress.push(p_xy);
        let trace: f64 = (0..V::DIM).map(|a| kin[a][a]).sum();
        temperature.push(trace * volume / (V::DIM as f64 * n));
        kin_before = kin;
        for (x, v) in p.positions().iter().zip(p.velocities()) {
            let k = (((x.get(1) - lo.get(1)) / ly * slabs as f64) as usize).min(slabs - 1);
            slab_sum[k] += v.get(0);
            slab_count[k] += 1.0;
        }
    }
    // Least-squares slope of the slab means against the slab centres.
    let pts: Vec<(f64, f64)> = (0..slabs)
        .map(|k| {
            let y = lo.get(1) + (k as f64 + 0.5) * ly / slabs as f64;
            (y, slab_sum[k] / slab_count[k])
        })
        .collect();
    let m = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / m, b + p.1 / m));
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    Averages {
        temperature,
        shear_stress,
        heating_over_cooling: heating / total.dissipated.max(f64::MIN_POSITIVE),
        slope,
    }
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Standard error of the mean of a correlated series from the scatter of the means of 10
/// consecutive blocks (each much longer than the correlation time).
fn block_error(x: &[f64]) -> f64 {
    let blocks = 10;
    let len = x.len() / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| mean(&x[b * len..(b + 1) * len]))
        .collect();
    let m = mean(&means);
    (means.iter().map(|y| (y - m).powi(2)).sum::<f64>() / ((blocks - 1) * blocks) as f64).sqrt()
}

/// Inelastic (e = 0.9) particles under shear: the mean flow is the imposed linear profile
/// (slope within 1 % of γ̇); the temperature settles to a steady value, the same from a hot
/// and a cold start (the halves of each run and the two runs agree within four standard
/// errors, from block averages); and in the steady state the shear heating −P_xy γ̇ V
/// balances the collisional dissipation (within 3 %, three times the noise measured).
fn inelastic_steady_state<V: ParryVector>(cells: usize, packing: f64, rate: f64) {
    let law = PerfectSlip::new(Restitution::new(0.9).unwrap());
    let mut steady = Vec::new();
    for (seed, start_temperature) in [(1u64, 1.0f64), (2, 0.01)] {
        let mut scene = sheared_gas::<V>(cells, packing, rate, seed);
        let (lo, hi) = scene.boundaries().domain.unwrap();
        let mid = 0.5 * (lo.get(1) + hi.get(1));
        // Scale the thermal part of the velocities to the start temperature.
        let flow = profile::<V>(rate, mid);
        let p = scene.particles_mut();
        let (pos, vel) = p.kinematics_mut();
        for (x, v) in pos.iter().zip(vel.iter_mut()) {
            *v = flow(*x) + (*v - flow(*x)) * start_temperature.sqrt();
        }
        let mut engine = EventDriven::builder(scene, law).build().unwrap();
        // Relax (the temperature approaches its steady value at ≈ (1 − e²) ω).
        run(&mut engine, rate, 100, 1.0 / rate, 4);
        let a = run(&mut engine, rate, 200, 0.5 / rate, 8);
        let t_steady = mean(&a.temperature);
        let half = a.temperature.len() / 2;
        let (first, second) = (&a.temperature[..half], &a.temperature[half..]);
        let drift = mean(second) - mean(first);
        let drift_error = block_error(first).hypot(block_error(second));
        eprintln!(
            "{}D e = 0.9, T0 = {start_temperature}: T = {t_steady:.4e} ± {:.1e} (halves differ \
             by {drift:.1e} ± {drift_error:.1e}), slope/γ̇ = {:.5}, heating/cooling = {:.4}",
            V::DIM,
            block_error(&a.temperature),
            a.slope / rate,
            a.heating_over_cooling
        );
        assert!((a.slope / rate - 1.0).abs() < 0.01);
        assert!(drift.abs() < 4.0 * drift_error);
        assert!((a.heating_over_cooling - 1.0).abs() < 0.03);
        steady.push((t_steady, block_error(&a.temperature)));
    }
    let spread = (steady[0].0 - steady[1].0).abs();
    assert!(spread < 4.0 * steady[0].1.hypot(steady[1].1), "{steady:?}");
}
#[test]
fn inelastic_disks_under_shear_reach_a_steady_state_with_the_imposed_profile() {
    inelastic_steady_state::<DVec2>(10, 0.25, 0.1);
}

#[test]
fn inelastic_spheres_under_shear_reach_a_steady_state_with_the_imposed_profile() {
    inelastic_steady_state::<DVec3>(5, 0.15, 0.1);
}

/// Enskog's shear viscosity of hard spheres (diameter 1, mass 1) at packing `eta` and
/// temperature `kt`: η_E = η_0 [1/g + 0.8 bρ + 0.7614 (bρ)² g], bρ = 4η, g the
/// Carnahan–Starling contact value, and η_0 = 1.016 · 5/(16σ²) √(m kT/π) the dilute
/// Chapman–Enskog value with its Sonine correction factor 1.016.
fn enskog_viscosity(eta: f64, kt: f64) -> f64 {
    let g = (1.0 - 0.5 * eta) / (1.0 - eta).powi(3);
    let b_rho = 4.0 * eta;
    let eta_0 = 1.016 * 5.0 / 16.0 * (kt / PI).sqrt();
    eta_0 * (1.0 / g + 0.8 * b_rho + 0.7614 * b_rho * b_rho * g)
}

/// The dilute elastic gas (packing 0.05, 1372 spheres) sheared at γ̇ τ ≈ 0.04: −P_xy/γ̇
/// over Enskog's η at the instantaneous temperature, within 5 %. The gas heats (the rate
/// of relative heating is ≈ (γ̇ τ)² of the collision rate, slow), so each interval of 0.5
/// (a third of a collision time: the kinetic stress is sampled densely, else its sampling
/// noise doubles the error) is compared at its own temperature. The statistical error
/// (block averages) is about 1.5 %; the shear-rate dependence of η is O((γ̇ τ)²) < 0.2 %.
#[test]
fn shear_viscosity_of_the_dilute_gas_against_chapman_enskog() {
    let (eta, rate) = (0.05, 0.03);
    let scene = sheared_gas::<DVec3>(7, eta, rate, 9);
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    // The stress relaxes within a few collision times.
    run(&mut engine, rate, 10, 1.0, 4);
    let a = run(&mut engine, rate, 4000, 0.5, 4);
    let ratios: Vec<f64> = a
        .shear_stress
        .iter()
        .zip(&a.temperature)
        .map(|(p_xy, &kt)| -p_xy / rate / enskog_viscosity(eta, kt))
        .collect();
    let r = mean(&ratios);
    let sd = block_error(&ratios);
    eprintln!(
        "η/η_Enskog = {r:.4} ± {sd:.4} after {} collisions in {:.1} s, T from {:.3} to {:.3}, \
         slope/γ̇ = {:.4}",
        engine.totals().collisions,
        engine.totals().wall_seconds,
        a.temperature[0],
        a.temperature[a.temperature.len() - 1],
        a.slope / rate
    );
    assert!((r - 1.0).abs() < 0.05);
}
