//! `Vector` methods against glam directly, and the random-vector distributions.
// The methods are one-line forwards to glam, so the results must be bit-identical.
#![allow(clippy::float_cmp)]

use glam::{DVec2, DVec3};
use granular_core::{Vector, rng};
use proptest::prelude::*;

fn v2() -> impl Strategy<Value = DVec2> {
    (-1e3f64..1e3, -1e3f64..1e3).prop_map(|(x, y)| DVec2::new(x, y))
}
fn v3() -> impl Strategy<Value = DVec3> {
    (-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn methods_2d(a in v2(), b in v2(), w in -1e3f64..1e3) {
        prop_assert_eq!(Vector::dot(a, b), a.x * b.x + a.y * b.y);
        prop_assert_eq!(Vector::length_squared(a), a.length_squared());
        prop_assert_eq!(Vector::cross(a, b), a.x * b.y - a.y * b.x);
        // ω × r in 2D is the 3D cross product of (0, 0, ω) with (r, 0).
        let three = DVec3::new(0.0, 0.0, w).cross(a.extend(0.0));
        prop_assert_eq!(<DVec2 as Vector>::spin_velocity(w, a), three.truncate());
        prop_assert_eq!(Vector::min(a, b), a.min(b));
        prop_assert_eq!(Vector::max_element(a), a.max_element());
        prop_assert_eq!(<DVec2 as Vector>::from_fn(|k| a[k]), a);
        prop_assert_eq!(<DVec2 as Vector>::from_lattice(a.floor_to_lattice()), a.floor());
    }

    #[test]
    fn methods_3d(a in v3(), b in v3(), w in v3()) {
        prop_assert_eq!(Vector::dot(a, b), a.dot(b));
        prop_assert_eq!(Vector::cross(a, b), a.cross(b));
        prop_assert_eq!(<DVec3 as Vector>::spin_velocity(w, a), w.cross(a));
        prop_assert_eq!(Vector::try_normalize(a), a.try_normalize());
        prop_assert_eq!(Vector::abs(a), a.abs());
        prop_assert_eq!(Vector::to_array3(a), a.to_array());
        prop_assert_eq!(<DVec3 as Vector>::from_lattice(a.floor_to_lattice()), a.floor());
    }
}

/// Uniform directions: every component of a uniform unit vector has mean 0 and mean square
/// 1/d. 3D: the z component is uniform on [−1, 1] (Archimedes), so P(z > 1/2) = 1/4.
#[test]
fn random_unit_vectors_are_isotropic() {
    let n = 100_000;
    let mut r = rng::stream(3, 0);
    let mut sum3 = DVec3::ZERO;
    let mut sq3 = DVec3::ZERO;
    let mut upper = 0usize;
    for _ in 0..n {
        let u = DVec3::random_unit(&mut r);
        assert!((u.length() - 1.0).abs() < 1e-12);
        sum3 += u;
        sq3 += u * u;
        upper += usize::from(u.z > 0.5);
    }
    let nf = n as f64;
    // σ of a mean of components with variance 1/3 is √(1/(3n)) ≈ 0.0018; 5σ tolerance.
    assert!((sum3 / nf).abs().max_element() < 0.01);
    assert!(((sq3 / nf) - DVec3::splat(1.0 / 3.0)).abs().max_element() < 0.01);
    assert!((upper as f64 / nf - 0.25).abs() < 5.0 * (0.25 * 0.75 / nf).sqrt());

    let mut sum2 = DVec2::ZERO;
    let mut sq2 = DVec2::ZERO;
    for _ in 0..n {
        let u = DVec2::random_unit(&mut r);
        sum2 += u;
        sq2 += u * u;
    }
    assert!((sum2 / nf).abs().max_element() < 0.012);
    assert!(((sq2 / nf) - DVec2::splat(0.5)).abs().max_element() < 0.012);
}

/// Uniform in the ball: P(|x| < 1/2) = 2^−d.
#[test]
fn random_points_fill_the_ball_uniformly() {
    let n = 100_000;
    let mut r = rng::stream(5, 1);
    for (dim, inner) in [(2, 0.25), (3, 0.125)] {
        let mut count = 0usize;
        for _ in 0..n {
            let len = if dim == 2 {
                DVec2::random_in_ball(&mut r).length()
            } else {
                DVec3::random_in_ball(&mut r).length()
            };
            assert!(len <= 1.0);
            count += usize::from(len < 0.5);
        }
        let p = count as f64 / n as f64;
        assert!(
            (p - inner).abs() < 5.0 * (inner * (1.0 - inner) / n as f64).sqrt(),
            "{dim}D: {p}"
        );
    }
}

/// A Gaussian vector has independent unit-variance components.
#[test]
fn gaussian_vectors_have_unit_covariance() {
    let n = 100_000;
    let mut r = rng::stream(9, 0);
    let (mut xx, mut yy, mut zz, mut xy) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..n {
        let g = DVec3::gaussian(&mut r);
        xx += g.x * g.x;
        yy += g.y * g.y;
        zz += g.z * g.z;
        xy += g.x * g.y;
    }
    let nf = n as f64;
    // σ of a variance estimate is √(2/n) ≈ 0.0045, of a covariance 1/√n ≈ 0.0032.
    for v in [xx, yy, zz] {
        assert!((v / nf - 1.0).abs() < 0.025);
    }
    assert!((xy / nf).abs() < 0.016);
}
