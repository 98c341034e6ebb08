//! The exact 2D near step (first exit from the lune between a capture disc, or the
//! substrate line, and the safe circle, by a conformal map) against an independent
//! walk-on-spheres simulation of Brownian motion in the same domain.
//!
//! Walk on spheres jumps to a uniform point on the largest circle inside the domain and
//! stops within ε = 10⁻⁷ of its boundary, which biases exit points by O(ε). The capture
//! probabilities must agree within 4 combined standard errors; the capture and escape
//! angles by a two-sample Kolmogorov–Smirnov test at significance 0.001
//! (D < 1.95 √((n + m)/(n m))).

use glam::DVec2;
use granular_aggregation::Space;
use granular_aggregation::lune::Lune;
use granular_aggregation::near::{Near, NearOutcome, NearRule, Obstacle};
use granular_core::rng::stream;

/// Exit of one Brownian path from B(x, rho) minus the obstacle; returns (captured, point).
fn walk_on_spheres(
    x: DVec2,
    rho: f64,
    inside_gap: &impl Fn(DVec2) -> f64,
    rng: &mut impl rand::Rng,
) -> (bool, DVec2) {
    let eps = 1e-7;
    let mut y = x;
    loop {
        let to_obstacle = inside_gap(y);
        let to_outer = rho - (y - x).length();
        let d = to_obstacle.min(to_outer);
        if d < eps {
            return (to_obstacle <= to_outer, y);
        }
        y += DVec2::direction(rng) * d;
    }
}

fn ks(mut a: Vec<f64>, mut b: Vec<f64>) -> (f64, f64) {
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (n, m) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j, mut d) = (0, 0, 0.0f64);
    while i < a.len() && j < b.len() {
        if a[i] <= b[j] {
            i += 1;
        } else {
            j += 1;
        }
        d = d.max((i as f64 / n - j as f64 / m).abs());
    }
    (d, 1.95 * ((n + m) / (n * m)).sqrt())
}

/// Lune samples and walk-on-spheres samples for one geometry; compares them.
fn compare(
    label: &str,
    x: DVec2,
    near: &Near<'_, DVec2>,
    rho: f64,
    inside_gap: impl Fn(DVec2) -> f64,
    angle: impl Fn(DVec2) -> f64,
) {
    let mut rng = stream(201, 0);
    let n = 100_000;
    let (mut lune_cap, mut lune_esc) = (Vec::new(), Vec::new());
    for _ in 0..n {
        match Lune.step(x, near, &mut rng) {
            NearOutcome::Contact { point, .. } => lune_cap.push(angle(point)),
            NearOutcome::Moved(y) => {
                assert!(
                    ((y - x).length() / rho - 1.0).abs() < 1e-9,
                    "{label}: off the arc"
                );
                lune_esc.push(angle(y));
            }
        }
    }
    let m = 40_000;
    let (mut wos_cap, mut wos_esc) = (Vec::new(), Vec::new());
    for _ in 0..m {
        let (captured, y) = walk_on_spheres(x, rho, &inside_gap, &mut rng);
        if captured {
            wos_cap.push(angle(y));
        } else {
            wos_esc.push(angle(y));
        }
    }
    let (pl, pw) = (
        lune_cap.len() as f64 / n as f64,
        wos_cap.len() as f64 / m as f64,
    );
    let se = (pl * (1.0 - pl) / n as f64 + pw * (1.0 - pw) / m as f64).sqrt();
    let (dc, crit_c) = ks(lune_cap, wos_cap);
    let (de, crit_e) = ks(lune_esc, wos_esc);
    eprintln!(
        "{label}: P(capture) lune {pl:.4}, walk on spheres {pw:.4} ({:.1}σ); KS capture \
         {dc:.4} (critical {crit_c:.4}), escape {de:.4} (critical {crit_e:.4})",
        (pl - pw) / se
    );
    assert!((pl - pw).abs() < 4.0 * se, "{label}: capture probability");
    assert!(dc < crit_c, "{label}: capture angles");
    assert!(de < crit_e, "{label}: escape angles");
}

#[test]
fn lune_exit_matches_brownian_motion_near_a_disc() {
    let c = 2.0;
    let centre = DVec2::new(-3.0, 1.0);
    for (d, clearance) in [(2.2, 1.0), (3.0, 2.5), (2.02, 0.4), (4.0, 3.9)] {
        let dir = DVec2::from_angle(1.1);
        let x = centre + dir * d;
        let near = Near {
            gap: d - c,
            obstacle: Obstacle::Particle { centre, index: 0 },
            clearance,
            contact: c,
            candidates: &[],
            substrate: None,
        };
        // The lune caps its safe radius at the centre distance.
        let rho = clearance.min(d);
        compare(
            &format!("disc, centre distance {d}, safe radius {rho}"),
            x,
            &near,
            rho,
            |y| (y - centre).length() - c,
            |y| dir.angle_to(y - centre),
        );
    }
}

#[test]
fn lune_exit_matches_brownian_motion_above_the_substrate() {
    let level = 1.0;
    for (h, clearance) in [(0.3, 1.0), (1.0, 1.2), (0.05, 3.0)] {
        let x = DVec2::new(7.0, level + h);
        let near = Near {
            gap: h,
            obstacle: Obstacle::Substrate { level },
            clearance,
            contact: 2.0,
            candidates: &[],
            substrate: Some((level, h)),
        };
        compare(
            &format!("line, height {h}, safe radius {clearance}"),
            x,
            &near,
            clearance,
            |y| y.y - level,
            |y| (y - x).to_angle(),
        );
    }
}
