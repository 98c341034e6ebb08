//! Off-lattice growth has no hidden lattice: the angular Fourier moments ⟨cos mφ⟩,
//! ⟨sin mφ⟩ of the bond directions (parent → child) and of the particle positions about
//! the seed vanish on an ensemble within 4 standard errors (from the scatter between
//! clusters), for m = 2, 3, 4, 6, 8; in 3D the cubic harmonic ⟨n_x⁴ + n_y⁴ + n_z⁴⟩ of the
//! bonds equals its isotropic value 3/5. The same statistics detect the square lattice at
//! once: lattice bonds give ⟨cos 4φ⟩ = 1 and noise-reduced lattice clusters a mass moment
//! ⟨cos 4θ⟩ far above zero.

use crate::common;

use common::mean_se;
use glam::{DVec2, DVec3};
use granular_aggregation::{Cluster, LatticeDla, OffLattice, ensemble};

fn bond_moments(c: &Cluster<DVec2>, m: f64) -> (f64, f64) {
    let p = c.positions();
    let (mut cs, mut sn) = (0.0, 0.0);
    for i in 1..p.len() {
        let d = p[i] - p[c.parent(i).unwrap()];
        let phi = d.y.atan2(d.x);
        cs += (m * phi).cos();
        sn += (m * phi).sin();
    }
    let n = (p.len() - 1) as f64;
    (cs / n, sn / n)
}

fn mass_moment(c: &Cluster<DVec2>, m: f64) -> f64 {
    let p = c.positions();
    p[1..]
        .iter()
        .map(|x| (m * x.y.atan2(x.x)).cos())
        .sum::<f64>()
        / (p.len() - 1) as f64
}

#[test]
fn disc_aggregates_are_isotropic() {
    let clusters = ensemble(&OffLattice::<DVec2>::new(5_000, 1.0).unwrap().seed(401), 40).unwrap();
    for m in [2.0, 3.0, 4.0, 6.0, 8.0] {
        let (c, s): (Vec<f64>, Vec<f64>) = clusters.iter().map(|c| bond_moments(c, m)).unzip();
        let mass: Vec<f64> = clusters.iter().map(|c| mass_moment(c, m)).collect();
        for (label, values) in [("bond cos", c), ("bond sin", s), ("mass cos", mass)] {
            let (mean, se) = mean_se(&values);
            eprintln!("m = {m}: {label} moment {mean:+.5} ± {se:.5}");
            assert!(
                mean.abs() < 4.0 * se,
                "m = {m}: {label} moment {mean} ± {se}"
            );
        }
    }
    // Control: the statistic sees a square lattice immediately.
    let lattice = ensemble(
        &LatticeDla::<DVec2>::new(5_000)
            .unwrap()
            .noise_reduction(4)
            .unwrap()
            .seed(402),
        4,
    )
    .unwrap();
    let (bond, _) = bond_moments(&lattice[0], 4.0);
    let (mass, se) = mean_se(
        &lattice
            .iter()
            .map(|c| mass_moment(c, 4.0))
            .collect::<Vec<_>>(),
    );
    eprintln!(
        "control, noise-reduced square lattice: bond cos 4φ = {bond}, mass cos 4θ = {mass:.3} ± {se:.3}"
    );
    assert!((bond - 1.0).abs() < 1e-12 && mass > 10.0 * se);
}

#[test]
fn sphere_aggregates_are_isotropic() {
    let clusters = ensemble(&OffLattice::<DVec3>::new(3_000, 1.0).unwrap().seed(403), 24).unwrap();
    let cubic: Vec<f64> = clusters
        .iter()
        .map(|c| {
            let p = c.positions();
            (1..p.len())
                .map(|i| {
                    let n = (p[i] - p[c.parent(i).unwrap()]).normalize();
                    n.x.powi(4) + n.y.powi(4) + n.z.powi(4)
                })
                .sum::<f64>()
                / (p.len() - 1) as f64
        })
        .collect();
    let (mean, se) = mean_se(&cubic);
    eprintln!("3D bonds: ⟨n_x⁴ + n_y⁴ + n_z⁴⟩ = {mean:.5} ± {se:.5} (isotropic 0.6)");
    assert!(
        (mean - 0.6).abs() < 4.0 * se,
        "cubic harmonic {mean} ± {se}"
    );
}
