//! Properties of the graphs and of the exact one-contact solver, on random bounded inputs.
//!
//! Independent characterisations (Moreau; De Saxcé & Feng 1991; Alart & Curnier 1991): a pair
//! (u, r) obeys Signorini–Coulomb iff r ∈ K_μ, u_n ≥ 0, r_n u_n = 0 and r_t opposes a
//! non-zero slip with |r_t| = μ r_n; equivalently iff the De Saxcé and the Alart–Curnier
//! residuals vanish. Moreau's decomposition: x − Π_K(x) lies in the polar cone. And the
//! impulse of a frictional, plastic contact never creates kinetic energy:
//! uᵀW⁻¹u ≤ qᵀW⁻¹q.

use granular_contact::{CoulombCone, Delassus, Local, solve_local};
use granular_core::Friction;
use granular_core::Vector;
use granular_core::glam::{DVec2, DVec3};
use proptest::prelude::*;

fn cone(mu: f64) -> CoulombCone {
    CoulombCone::new(Friction::new(mu).unwrap())
}

fn check_solution<V: Vector>(w: Delassus, q: Local<V>, mu: f64) -> Result<(), TestCaseError> {
    let k = cone(mu);
    let r = solve_local(w, q, k);
    let u = w.apply(r) + q;
    let scale = q.length() + 1.0;
    let tol = 1e-12 * scale;
    prop_assert!(k.violation(r) <= tol, "impulse outside the cone: {r:?}");
    prop_assert!(u.normal >= -tol, "approaching after the impulse: {u:?}");
    prop_assert!(
        (r.normal * u.normal).abs() <= tol * scale,
        "not complementary"
    );
    let slip = u.tangent.length();
    if r.normal > 0.0 && slip > tol {
        // Sliding: on the mantle, against the slip.
        prop_assert!((r.tangent.length() - mu * r.normal).abs() <= tol);
        prop_assert!((r.tangent * slip + u.tangent * (mu * r.normal)).length() <= tol * scale);
    }
    for rho in [0.1, 1.0, 10.0] {
        prop_assert!(k.residual(u, r, rho) <= tol * (1.0 + rho));
        prop_assert!(k.alart_curnier_residual(u, r, rho) <= tol * (1.0 + rho));
    }
    // Energy: with W diagonal, uᵀW⁻¹u = u_n²/w_n + |u_t|²/w_t.
    let energy =
        |x: Local<V>| x.normal * x.normal / w.normal() + x.tangent.length_squared() / w.tangent();
    prop_assert!(energy(u) <= energy(q) * (1.0 + 1e-12) + 1e-15);
    Ok(())
}

fn block() -> impl Strategy<Value = Delassus> {
    // Two bodies of inverse masses in (0.1, 10), inverse inertia factors 1/q ∈ [1, 3].
    (
        0.1f64..10.0,
        0.0f64..10.0,
        1.0f64..3.0,
        1.0f64..3.0,
        0.1f64..2.0,
        0.1f64..2.0,
    )
        .prop_map(|(mi, mj, qi, qj, ai, aj)| {
            Delassus::between(mi, ai, mi * qi / (ai * ai), mj, aj, mj * qj / (aj * aj))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn local_solution_is_on_the_graph_2d(w in block(), qn in -5.0f64..5.0, qt in -5.0f64..5.0, mu in 0.0f64..2.0) {
        check_solution(w, Local { normal: qn, tangent: DVec2::new(0.0, qt) }, mu)?;
    }

    #[test]
    fn local_solution_is_on_the_graph_3d(w in block(), qn in -5.0f64..5.0, qx in -5.0f64..5.0, qy in -5.0f64..5.0, mu in 0.0f64..2.0) {
        check_solution(w, Local { normal: qn, tangent: DVec3::new(qx, qy, 0.0) }, mu)?;
    }

    #[test]
    fn moreau_decomposition(xn in -5.0f64..5.0, xx in -5.0f64..5.0, xy in -5.0f64..5.0, mu in 0.0f64..2.0, phi in 0.0f64..6.3) {
        let k = cone(mu);
        let x = Local { normal: xn, tangent: DVec3::new(xx, xy, 0.0) };
        let p = k.project(x);
        let d = x - p;
        // Orthogonal to the projection, and non-positive against every generator of K.
        prop_assert!((d.normal * p.normal + d.tangent.dot(p.tangent)).abs() < 1e-12 * (1.0 + x.length_squared()));
        let generator = Local { normal: 1.0, tangent: DVec3::new(phi.cos(), phi.sin(), 0.0) * mu };
        prop_assert!(d.normal * generator.normal + d.tangent.dot(generator.tangent) <= 1e-12 * (1.0 + x.length()));
        prop_assert!((k.project(p) - p).length() <= 1e-14 * (1.0 + x.length()));
    }

    #[test]
    fn residual_vanishes_only_on_the_graph(un in 0.01f64..5.0, rn in 0.01f64..5.0, mu in 0.0f64..2.0) {
        // Both strictly positive violates complementarity: the residual must see it.
        let k = cone(mu);
        let u = Local { normal: un, tangent: DVec2::ZERO };
        let r = Local { normal: rn, tangent: DVec2::ZERO };
        prop_assert!(k.residual(u, r, 1.0) >= un.min(rn) * 0.999);
    }
}
