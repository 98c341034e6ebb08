//! The observables of the library on the elastic hard-sphere gas: the radial distribution
//! function and its contact value, the pressure tensor, the mean squared displacement.

use crate::common;

use core::f64::consts::PI;
use glam::DVec3;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, Stats};
use granular_scene::observables::mean_squared_displacement;
use granular_scene::observables_rdf::RadialDistribution;
use granular_scene::stress::{Region, kinetic_stress};
use granular_scene::{Engine, observables};

/// Carnahan–Starling contact value g(σ) = (1 − η/2)/(1 − η)³.
fn carnahan_starling_contact(eta: f64) -> f64 {
    (1.0 - 0.5 * eta) / (1.0 - eta).powi(3)
}

/// At packing 0.30: g(σ) from the histogram (quadratic extrapolation to contact) and from
/// the collision rate, both against Carnahan–Starling within 2 %; the pressure tensor
/// (kinetic part sampled, collisional part from the impulses) isotropic at the
/// Carnahan–Starling pressure within 2 %.
///
/// Tolerances: Carnahan–Starling is within 0.5 % of simulated hard-sphere contact values
/// at η = 0.3; the statistical error of each route here is below 0.5 % (the fit reports
/// its standard error, asserted below 0.6 %); 2 % is the bar asked of the library.
#[test]
fn contact_value_and_pressure_tensor_against_carnahan_starling_at_packing_030() {
    let eta = 0.30;
    let scene = granular_events::gas::lattice_gas::<DVec3>(6, 0.5, eta, 1.0, 21).unwrap();
    let volume = common::volume(&scene);
    let n = scene.particles().len();
    let number_density = n as f64 / volume;
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    // Melt the lattice: 30 collisions per particle.
    let mut t = 0.0;
    while engine.totals().collisions < 15 * n as u64 {
        t += 0.5;
        engine.advance_to(t).unwrap();
    }
    let kt = 2.0 * observables::kinetic_energy(engine.scene().particles()) / (3 * n) as f64;
    let mut g = RadialDistribution::new(1.5, 150, volume).unwrap();
    let mut sum = Stats {
        start: t,
        end: t,
        ..Stats::default()
    };
    let mut kinetic = [[0.0; 3]; 3];
    let snapshots = 500;
    for _ in 0..snapshots {
        t += 0.2;
        sum.absorb(&engine.advance_to(t).unwrap());
        let p = engine.scene().particles();
        g.add(p, engine.scene().boundaries(), t);
        let (lo, hi) = engine.scene().boundaries().domain.unwrap();
        let k = kinetic_stress(p, &Region::new(lo, hi).unwrap(), |_| DVec3::ZERO).0;
        for a in 0..3 {
            for b in 0..3 {
                kinetic[a][b] += k[a][b] / f64::from(snapshots);
            }
        }
    }
    let g_cs = carnahan_starling_contact(eta);
    let (g_fit, se) = g.contact_value(1.0, 0.15).unwrap();
    let err_fit = (g_fit - g_cs).abs() / g_cs;
    // Enskog collision frequency per particle, ω = 4 n σ² g(σ) √(π kT/m).
    let omega = 2.0 * sum.collisions as f64 / (n as f64 * sum.duration());
    let g_rate = omega / (4.0 * number_density * (PI * kt).sqrt());
    let err_rate = (g_rate - g_cs).abs() / g_cs;
    eprintln!(
        "g(σ): fit {g_fit:.4} ± {se:.4} ({err_fit:.2e}), collision rate {g_rate:.4} \
         ({err_rate:.2e}), Carnahan–Starling {g_cs:.4}"
    );
    assert!(se < 0.006 * g_cs, "contact fit too noisy: {se}");
    assert!(err_fit < 0.02);
    assert!(err_rate < 0.02);

    let coll = sum.collisional_pressure_tensor(volume).0;
    let p_cs = number_density * kt * (1.0 + 4.0 * eta * g_cs);
    let trace: f64 = (0..3).map(|a| coll[a][a]).sum();
    // The tensor's trace is the scalar virial, summed in another order: roundoff only.
    let scalar = sum.virial / (volume * sum.duration());
    assert!((trace - scalar).abs() < 1e-10 * scalar);
    for a in 0..3 {
        let p_aa = kinetic[a][a] + coll[a][a];
        let err = (p_aa - p_cs).abs() / p_cs;
        eprintln!("P_{a}{a} = {p_aa:.5}, Carnahan–Starling {p_cs:.5}, relative error {err:.2e}");
        assert!(err < 0.02);
        for b in 0..a {
            let p_ab = kinetic[a][b] + coll[a][b];
            eprintln!("P_{a}{b} = {p_ab:.2e}");
            assert!(p_ab.abs() < 0.02 * p_cs);
        }
    }
}

/// D/D_E of one gas of 2000 spheres at packing `eta`: D from the slope of the mean squared
/// displacement (unwrapped positions) between lags 10 and 40 (τ ≈ 0.6), six origins 5
/// apart; D_E = 3/(8 n σ²) √(kT/(π m)) / g(σ) with Carnahan–Starling's g(σ).
fn diffusion_over_enskog(eta: f64, seed: u64) -> f64 {
    let scene = common::periodic_gas::<DVec3>(2000, eta, seed);
    let volume = common::volume(&scene);
    let n = scene.particles().len();
    let number_density = n as f64 / volume;
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    engine.advance_to(10.0).unwrap();
    let kt = 2.0 * observables::kinetic_energy(engine.scene().particles()) / (3 * n) as f64;
    let d_enskog = 3.0 / (8.0 * number_density) * (kt / PI).sqrt() / carnahan_starling_contact(eta);
    let (origins, lags) = (6usize, 40usize);
    let mut track = Vec::new();
    for k in 0..=(5 * (origins - 1) + lags) {
        engine.advance_to(10.0 + k as f64).unwrap();
        track.push(engine.unwrapped_positions());
    }
    let msd: Vec<f64> = (0..=lags)
        .map(|lag| {
            (0..origins)
                .map(|o| mean_squared_displacement(&track[5 * o], &track[5 * o + lag]))
                .sum::<f64>()
                / origins as f64
        })
        .collect();
    // The unwrapped positions are continuous: far more travel than the box allows.
    let (lo, hi) = engine.scene().boundaries().domain.unwrap();
    assert!(msd[lags].sqrt() > 0.5 * (hi - lo).x);
    let points: Vec<(f64, f64)> = (10..=lags).map(|l| (l as f64, msd[l])).collect();
    let m = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / m, sy / m);
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    slope / 6.0 / d_enskog
}

/// At packing 0.10 the self-diffusion coefficient from the mean squared displacement
/// against Enskog's D_E = D_0/g(σ): the mean of four gases within the band
/// 1.0 ≤ D/D_E ≤ 1.2 that molecular dynamics finds at η ≈ 0.1–0.3 (Alder, Gass &
/// Wainwright 1970).
///
/// D lies above D_E: the second Sonine approximation adds 1.9 %, correlated (ring)
/// collisions several per cent more, and the periodic box of L = 22 σ removes
/// ξ kT/(6π η_s L) ≈ 4 % (ξ = 2.837, η_s the Enskog viscosity). One gas scatters by about
/// 3 % about the mean of many (twelve gases: 1.101 ± 0.008), so the mean of four lies
/// within ±0.05 of it at three standard errors, well inside the band.
#[test]
fn self_diffusion_against_enskog_at_packing_010() {
    let ratios: Vec<f64> = [31, 32, 33, 34]
        .iter()
        .map(|&seed| diffusion_over_enskog(0.10, seed))
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    eprintln!("D/D_E = {ratios:.4?}, mean {mean:.4}");
    assert!((1.0..=1.2).contains(&mean), "D/D_E = {mean}");
}
