//! Chung & Ooi (2011) benchmark tests at particle-impact level (docs/references.md §3).
//!
//! Tests 1–2: Hertz elastic normal impacts against the tabulated F_max, ξ_max, t_c (1 %).
//! Test 3: e_out against e_in with the Kuwabara–Kono law fitted at the impact speed (2 %).
//! Tests 4–8: oblique and spinning impacts in gross sliding against the rigid-body limits
//! (5 %).

use core::f64::consts::PI;

use glam::DVec3;
use granular_core::Spinning;
use granular_scene::Material;
use granular_soft::impact::{ImpactBody, sphere_impact, wall_impact};
use granular_soft::law::{
    CundallStrack, Frictional, Hertz, HertzKuwabaraKono, PairProperties, TangentialStiffness,
};
use granular_soft::timestep::simulate_collision;
use granular_soft::{Gear5, VelocityVerlet};

fn close(what: &str, got: f64, want: f64, tol: f64) {
    let err = (got - want).abs() / want.abs();
    eprintln!("{what}: {got:.5e} vs {want:.5e} (error {err:.2e})");
    assert!(err < tol, "{what}: {got} vs {want}");
}

#[test]
fn test1_two_spheres_elastic() {
    // Glass: 10.70 kN, 274 µm, 40.3 µs; limestone: 7.11 kN, 368 µm, 54.2 µs (±10 m/s).
    for (name, e, nu, rho, f, xi, tc) in [
        ("glass", 48e9, 0.20, 2800.0, 10.70e3, 274e-6, 40.3e-6),
        ("limestone", 20e9, 0.25, 2500.0, 7.11e3, 368e-6, 54.2e-6),
    ] {
        let m = Material::new(rho, e, nu, 1.0).unwrap();
        let law = Hertz::between(&m, &m).unwrap();
        let mass = rho * 4.0 / 3.0 * PI * 0.01f64.powi(3);
        let got = simulate_collision::<DVec3, _, Spinning, _>(
            law,
            VelocityVerlet::new(),
            mass,
            0.01,
            20.0,
            tc / 200.0,
        )
        .unwrap();
        close(&format!("test 1 {name} F_max"), got.peak_force, f, 1e-2);
        close(&format!("test 1 {name} ξ_max"), got.peak_overlap, xi, 1e-2);
        close(&format!("test 1 {name} t_c"), got.contact_time, tc, 1e-2);
        assert!(
            (got.restitution - 1.0).abs() < 1e-3,
            "elastic: e = {}",
            got.restitution
        );
    }
}

#[test]
fn test2_sphere_on_rigid_plane() {
    // Al alloy: 11.37 kN, 49.7 µm, 732 µs; Mg alloy: 7.23 kN, 52.1 µm, 767 µs (R = 0.1 m, 0.2 m/s).
    for (name, e, nu, rho, f, xi, tc) in [
        ("Al alloy", 70e9, 0.30, 2699.0, 11.37e3, 49.7e-6, 732e-6),
        ("Mg alloy", 40e9, 0.35, 1800.0, 7.23e3, 52.1e-6, 767e-6),
    ] {
        let m = Material::new(rho, e, nu, 1.0).unwrap();
        let law = Hertz::against_rigid(&m).unwrap();
        let a = ImpactBody::sphere(0.1, rho).velocity(DVec3::new(0.0, 0.0, -0.2));
        let got = wall_impact(law, VelocityVerlet::new(), a, 400.0).unwrap();
        close(&format!("test 2 {name} F_max"), got.peak_force, f, 1e-2);
        close(&format!("test 2 {name} ξ_max"), got.peak_overlap, xi, 1e-2);
        close(&format!("test 2 {name} t_c"), got.contact_time, tc, 1e-2);
        close(
            &format!("test 2 {name} e"),
            got.velocity[0].z / 0.2,
            1.0,
            1e-3,
        );
    }
}

#[test]
fn test3_restitution_in_equals_out() {
    // Al oxide and cast iron spheres (R = 2.5 mm) on a rigid plane at 3.9 m/s, e = 0.2 … 1.0.
    for (name, e_mod, nu, rho) in [
        ("Al oxide", 380e9, 0.23, 4000.0),
        ("cast iron", 100e9, 0.25, 7000.0),
    ] {
        let m = Material::new(rho, e_mod, nu, 1.0).unwrap();
        let e_star = Hertz::against_rigid(&m).unwrap().effective_young();
        let a = ImpactBody::sphere(2.5e-3, rho).velocity(DVec3::new(0.0, 0.0, -3.9));
        let pair = PairProperties::wall(a.mass, a.radius);
        for e_in in [0.2, 0.4, 0.6, 0.8, 1.0] {
            let law = HertzKuwabaraKono::fitted(e_star, &pair, e_in, 3.9).unwrap();
            let got = wall_impact(law, Gear5::new(), a, 200.0).unwrap();
            close(
                &format!("test 3 {name} e_in = {e_in}"),
                got.velocity[0].z / 3.9,
                e_in,
                2e-2,
            );
        }
    }
}

/// Hertz–Mindlin with Kuwabara–Kono damping fitted to e at the normal speed.
fn frictional(
    m: &Material,
    wall: &Material,
    e: f64,
    mu: f64,
    pair: &PairProperties,
    vn: f64,
) -> Frictional<HertzKuwabaraKono> {
    let p = m.pair(wall);
    let normal = HertzKuwabaraKono::fitted(p.effective_young, pair, e, vn).unwrap();
    let tangential =
        CundallStrack::new(TangentialStiffness::Mindlin(p.effective_shear), mu, mu).unwrap();
    Frictional::new(normal, tangential)
}

#[test]
fn test4_oblique_impact_gross_sliding() {
    // Al oxide sphere on an Al alloy plane, μ = 0.092, e = 0.98, |v| = 3.9 m/s. Gross sliding
    // for tan θ ≥ 3.5 μ (1 + e), θ ≥ 32.5°: then V_t' = V_t − μ(1+e)V_n and
    // ω' = (5/2) μ (1+e) V_n / a (docs/references.md §3, rigid limit).
    let sphere = Material::new(4000.0, 380e9, 0.23, 0.98).unwrap();
    let plane = Material::new(2699.0, 70e9, 0.33, 0.98).unwrap();
    let (mu, e, speed) = (0.092, 0.98, 3.9);
    for deg in [40.0f64, 60.0, 80.0] {
        let th = deg.to_radians();
        let (vt, vn) = (speed * th.sin(), speed * th.cos());
        let a = ImpactBody::sphere(2.5e-3, 4000.0).velocity(DVec3::new(vt, 0.0, -vn));
        let pair = PairProperties::wall(a.mass, a.radius);
        let got = wall_impact(
            frictional(&sphere, &plane, e, mu, &pair, vn),
            VelocityVerlet::new(),
            a,
            200.0,
        )
        .unwrap();
        let vt_rigid = vt - mu * (1.0 + e) * vn;
        let w_rigid = 2.5 * mu * (1.0 + e) * vn / a.radius;
        close(
            &format!("test 4 θ = {deg}° V_t'"),
            got.velocity[0].x,
            vt_rigid,
            5e-2,
        );
        // Friction −x at the contact point (−a ẑ) gives a torque along +y: the sphere
        // starts to roll forwards.
        close(
            &format!("test 4 θ = {deg}° ω'"),
            got.omega[0].y,
            w_rigid,
            5e-2,
        );
        close(
            &format!("test 4 θ = {deg}° e_n"),
            got.velocity[0].z / vn,
            e,
            2e-2,
        );
    }
}

#[test]
fn test6_spinning_sphere_on_plane() {
    // Al alloy and nylon spheres, R = 0.1 m, V_n = 0.2 m/s, μ = 0.4, e = 0.5, dropped with
    // back-spin large enough to slide throughout: the contact-point speed a ω must exceed
    // 3.5 μ (1+e) V_n. Rigid limit: V_t' = μ(1+e)V_n along the slip-opposing direction and
    // ω' = ω − (5/2) μ (1+e) V_n / a.
    for (name, e_mod, nu, rho) in [
        ("Al alloy", 70e9, 0.33, 2700.0),
        ("nylon", 2.5e9, 0.4, 1000.0),
    ] {
        let m = Material::new(rho, e_mod, nu, 0.5).unwrap();
        let rigid = Material::new(rho, 1e15, 0.3, 0.5).unwrap();
        let (mu, e, vn, a) = (0.4, 0.5, 0.2, 0.1);
        let w0 = 3.0 * 3.5 * mu * (1.0 + e) * vn / a; // contact point at 3× the threshold
        let body = ImpactBody::sphere(a, rho)
            .velocity(DVec3::new(0.0, 0.0, -vn))
            .omega(DVec3::new(0.0, w0, 0.0));
        let pair = PairProperties::wall(body.mass, a);
        let got = wall_impact(
            frictional(&m, &rigid, e, mu, &pair, vn),
            VelocityVerlet::new(),
            body,
            200.0,
        )
        .unwrap();
        // (0, ω, 0) × (0, 0, −a) = (−a ω, 0, 0): the contact point slips along −x, so
        // friction pushes the sphere along +x and slows the spin.
        close(
            &format!("test 6 {name} V_t'"),
            got.velocity[0].x,
            mu * (1.0 + e) * vn,
            5e-2,
        );
        close(
            &format!("test 6 {name} ω'"),
            got.omega[0].y,
            w0 - 2.5 * mu * (1.0 + e) * vn / a,
            5e-2,
        );
    }
}

#[test]
fn test7_and_8_two_spheres_sliding() {
    // Two equal spheres whose spins move their surfaces oppositely at the contact (7), and
    // spheres of different sizes with a tangential approach (8), in gross sliding: the tangential impulse is μ (1+e) m* V_n, opposite to
    // the slip, on each body.
    let m = Material::new(2700.0, 70e9, 0.33, 0.5).unwrap();
    let (mu, e, vn) = (0.4, 0.5, 0.2);
    let cases = [
        // (name, a radius, b radius, a velocity x, a spin y, b spin y)
        ("test 7 opposite surface spins", 0.1, 0.1, 0.0, 20.0, 20.0),
        ("test 8 sizes 1:2", 0.05, 0.1, 1.0, 0.0, 0.0),
    ];
    for (name, ra, rb, vx, wa, wb) in cases {
        let a = ImpactBody::sphere(ra, 2700.0)
            .velocity(DVec3::new(vx, 0.0, -0.5 * vn))
            .omega(DVec3::new(0.0, wa, 0.0));
        let b = ImpactBody::sphere(rb, 2700.0)
            .velocity(DVec3::new(0.0, 0.0, 0.5 * vn))
            .omega(DVec3::new(0.0, wb, 0.0));
        let pair = PairProperties::new(a.mass, ra, b.mass, rb);
        let law = frictional(&m, &m, e, mu, &pair, vn);
        let got = sphere_impact(law, VelocityVerlet::new(), a, b, 200.0).unwrap();
        // Slip of a's contact point relative to b's: v_a − v_b + ω_a × (−a ẑ) − ω_b × (b ẑ);
        // for spins about y, (0, ω, 0) × (0, 0, −r) = (−r ω, 0, 0).
        let slip = vx - ra * wa - rb * wb;
        let jt = mu * (1.0 + e) * pair.effective_mass * vn * -slip.signum();
        let (ia, ib) = (0.4 * a.mass * ra * ra, 0.4 * b.mass * rb * rb);
        close(
            &format!("{name} v_a'"),
            got.velocity[0].x - vx,
            jt / a.mass,
            5e-2,
        );
        close(
            &format!("{name} v_b'"),
            got.velocity[1].x,
            -jt / b.mass,
            5e-2,
        );
        // Torque on a: (−a ẑ) × (J_t x̂) = −a J_t ŷ; on b: (b ẑ) × (−J_t x̂) = −b J_t ŷ.
        close(
            &format!("{name} ω_a'"),
            got.omega[0].y - wa,
            -ra * jt / ia,
            5e-2,
        );
        close(
            &format!("{name} ω_b'"),
            got.omega[1].y - wb,
            -rb * jt / ib,
            5e-2,
        );
        // The line of centres turns a little as the spheres slide past: e along it.
        close(
            &format!("{name} e_n"),
            (got.velocity[0] - got.velocity[1]).dot(got.normal) / vn,
            e,
            2e-2,
        );
    }
}

#[test]
fn test5_constant_normal_speed_on_a_plane() {
    // Steel and polyethylene spheres, R = 10 µm, on a rigid plane with V_n = 5 m/s and
    // V_t = 20, 70 m/s, μ = 0.3, e = 1 (elastic Hertz with Mindlin friction). Gross sliding
    // needs V_t/V_n ≥ 3.5 μ (1 + e) = 2.1: then V_t' = V_t − μ(1+e)V_n and
    // ω' = (5/2) μ (1+e) V_n / a.
    for (name, e_mod, nu, rho) in [
        ("steel", 208e9, 0.30, 7850.0),
        ("polyethylene", 1e9, 0.4, 1400.0),
    ] {
        let m = Material::new(rho, e_mod, nu, 1.0).unwrap();
        let e_star = Hertz::against_rigid(&m).unwrap().effective_young();
        let g_star = m.shear_modulus() / (2.0 - nu);
        let (mu, vn, r) = (0.3, 5.0, 1e-5);
        for vt in [20.0, 70.0] {
            let a = ImpactBody::sphere(r, rho).velocity(DVec3::new(vt, 0.0, -vn));
            let law = Frictional::new(
                Hertz::new(e_star).unwrap(),
                CundallStrack::new(TangentialStiffness::Mindlin(g_star), mu, mu).unwrap(),
            );
            let got = wall_impact(law, VelocityVerlet::new(), a, 400.0).unwrap();
            close(
                &format!("test 5 {name} V_t = {vt}: V_t'"),
                got.velocity[0].x,
                vt - 2.0 * mu * vn,
                5e-2,
            );
            close(
                &format!("test 5 {name} V_t = {vt}: ω'"),
                got.omega[0].y,
                2.5 * 2.0 * mu * vn / r,
                5e-2,
            );
            close(
                &format!("test 5 {name} V_t = {vt}: e_n"),
                got.velocity[0].z / vn,
                1.0,
                2e-2,
            );
        }
    }
}
