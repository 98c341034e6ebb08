//! Contacts that are not impacts: pairs left touching by e = 0 do not collide again at the
//! same instant, and contacts found without approach are not counted as collisions.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::EventDriven;
use granular_scene::{Engine, Mass, ParticleInit, Scene};

/// A fixed pseudo-random stream in [0, 1) (a 64-bit LCG; the scenes need only be varied).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn pair(
    xb: DVec2,
    va: DVec2,
    vb: DVec2,
    e: f64,
) -> EventDriven<DVec2, granular_core::Spinless, PerfectSlip> {
    let inits = [(DVec2::ZERO, va), (xb, vb)]
        .map(|(x, v)| ParticleInit::new(x, 0.5).velocity(v).mass(Mass::Given(1.0)));
    let scene = Scene::<DVec2>::builder().particles(inits).build().unwrap();
    EventDriven::builder(scene, PerfectSlip::new(Restitution::new(e).unwrap()))
        .build()
        .unwrap()
}

/// Oblique e = 0 impacts of equal disks: one collision, after which the normal relative
/// velocity is zero and the pair slides apart: v_a' = v_a − ½ (g·n) n, v_b' = v_b + ½ (g·n) n
/// with n the contact normal (from b to a) and g = v_a − v_b.
#[test]
fn perfectly_inelastic_pairs_collide_once() {
    let mut u = stream(17);
    for case in 0..64 {
        let angle = 2.0 * core::f64::consts::PI * u();
        let offset = DVec2::from_angle(angle);
        let xb = offset * (1.5 + u());
        let va = offset * (0.5 + u()) + offset.perp() * (u() - 0.5);
        let vb = -offset * (0.5 + u()) + offset.perp() * (u() - 0.5);
        let mut engine = pair(xb, va, vb, 0.0);
        engine.advance_to(20.0).unwrap();
        // Contact when |g s − x_b| = 1 (g = v_a − v_b): the smaller root of
        // g² s² − 2 (x_b·g) s + x_b² − 1 = 0, if real.
        let g = va - vb;
        let (b, c) = (xb.dot(g), xb.length_squared() - 1.0);
        let disc = b * b - g.length_squared() * c;
        if disc <= 0.0 {
            assert_eq!(engine.totals().collisions, 0, "case {case}");
            continue;
        }
        assert_eq!(engine.totals().collisions, 1, "case {case}");
        let s = (b - disc.sqrt()) / g.length_squared();
        // With |g| ≤ 3 the contact normal is known to roundoff (1e-15) and the velocities
        // to 1e-12.
        let n = (g * s - xb).normalize();
        let g_n = (va - vb).dot(n);
        let v = engine.scene().particles().velocities();
        assert!(
            (v[0] - (va - n * (0.5 * g_n))).length() < 1e-12,
            "case {case}"
        );
        assert!(
            (v[1] - (vb + n * (0.5 * g_n))).length() < 1e-12,
            "case {case}"
        );
    }
}

/// Trajectories within roundoff of grazing: a collision is counted only when the pair
/// approached at contact, i.e. exactly when the velocities changed.
#[test]
fn grazing_contacts_are_not_collisions() {
    let mut u = stream(5);
    for case in 0..256 {
        let angle = 2.0 * core::f64::consts::PI * u();
        let along = DVec2::from_angle(angle);
        // Impact parameter 1 − δ, δ from 1e-17 to 1e-13.
        let delta = 10f64.powf(-17.0 + 4.0 * u());
        let xb = along * 3.0 + along.perp() * (1.0 - delta);
        let va = along * (0.5 + u());
        let mut engine = pair(xb, va, DVec2::ZERO, 0.5);
        engine.advance_to(20.0).unwrap();
        let v = engine.scene().particles().velocities();
        let changed = v[0] != va || v[1] != DVec2::ZERO;
        assert_eq!(
            engine.totals().collisions,
            u64::from(changed),
            "case {case}: δ = {delta:e}"
        );
    }
}
