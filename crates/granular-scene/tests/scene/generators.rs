//! Generators against independent answers: random sequential addition reaches the asked
//! packing fraction without overlaps (brute-force check), lattices have the analytic
//! nearest-neighbour distance, site set and limiting packing fraction, and Maxwell–Boltzmann
//! velocities have the asked temperature (within the estimator's statistical error), zero
//! momentum and Gaussian components.

use glam::{DVec2, DVec3};
use granular_core::{Spinning, Vector, rng};
use granular_scene::generate::{self, LatticeKind};
use granular_scene::{Mass, ParticleInit, Particles, ball_volume, observables};

fn positions<V: Vector>(inits: &[ParticleInit<V>]) -> Vec<V> {
    inits.iter().map(|p| p.position).collect()
}

/// Smallest centre distance over all pairs (brute force, O(N²)).
fn min_pair_distance<V: Vector>(p: &[V]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            best = best.min((p[i] - p[j]).length_squared());
        }
    }
    best.sqrt()
}

fn inside<V: Vector>(p: &[V], lo: V, hi: V, radius: f64) -> bool {
    p.iter().all(|&x| {
        (0..V::DIM).all(|a| {
            x.get(a) >= lo.get(a) + radius * (1.0 - 1e-12)
                && x.get(a) <= hi.get(a) - radius * (1.0 - 1e-12)
        })
    })
}

fn box_volume<V: Vector>(lo: V, hi: V) -> f64 {
    (0..V::DIM).map(|a| hi.get(a) - lo.get(a)).product()
}

fn check_random_packing<V: Vector>(lo: V, hi: V, radius: f64, phi: f64, seed: u64) {
    let mut r = rng::stream(seed, 0);
    let inits = generate::random_packing(lo, hi, radius, phi, &mut r).unwrap();
    let p = positions(&inits);
    let volume = box_volume(lo, hi);
    let v1 = ball_volume::<V>(radius);
    let reached = p.len() as f64 * v1 / volume;
    // Within one particle's volume of the target.
    let err = (reached - phi).abs();
    eprintln!(
        "random packing {}D: asked {phi}, reached {reached:.6} (N = {}), |error| {err:.2e} ≤ {:.2e}",
        V::DIM,
        p.len(),
        v1 / volume
    );
    assert!(err <= v1 / volume, "{reached} vs {phi}");
    let dmin = min_pair_distance(&p);
    eprintln!(
        "random packing {}D: closest pair {dmin:.6} ≥ diameter {}",
        V::DIM,
        2.0 * radius
    );
    assert!(dmin >= 2.0 * radius, "overlap: closest centres {dmin}");
    assert!(inside(&p, lo, hi, radius));
    assert!(inits.iter().all(|i| (i.radius - radius).abs() < 1e-15));
    // Seeded: the same stream gives the same packing.
    let again = generate::random_packing(lo, hi, radius, phi, &mut rng::stream(seed, 0)).unwrap();
    assert!(positions(&again).iter().zip(&p).all(|(a, b)| a == b));
}

#[test]
fn random_packing_reaches_the_asked_fraction_without_overlap() {
    check_random_packing(DVec2::ZERO, DVec2::new(40.0, 36.0), 0.5, 0.45, 11);
    check_random_packing(DVec3::splat(-6.0), DVec3::new(6.0, 6.0, 7.0), 0.5, 0.30, 12);
}

/// Sites of the lattice `kind` with spacing `s` whose spheres of `radius` fit in `[lo, hi]`,
/// enumerated independently of the generator: triangular rows (2D) and the points of the
/// cubic lattice of side a/2 with even index sum (fcc, a = √2 s).
fn reference_sites<V: Vector>(lo: V, hi: V, radius: f64, s: f64, kind: LatticeKind) -> Vec<V> {
    let base = lo + V::splat(radius);
    let top = hi - V::splat(radius * (1.0 - 1e-12));
    let fits = |p: V| (0..V::DIM).all(|a| p.get(a) <= top.get(a));
    let mut out = Vec::new();
    let n = 200i32;
    match (kind, V::DIM) {
        (LatticeKind::Cubic, _) => {
            for k in 0..(if V::DIM == 3 { n } else { 1 }) {
                for j in 0..n {
                    for i in 0..n {
                        let p = base + V::from_fn(|a| f64::from([i, j, k][a]) * s);
                        if fits(p) {
                            out.push(p);
                        }
                    }
                }
            }
        }
        (LatticeKind::Dense, 2) => {
            for j in 0..n {
                for i in 0..n {
                    let x = f64::from(i) * s + if j % 2 == 1 { 0.5 * s } else { 0.0 };
                    let y = f64::from(j) * s * 3f64.sqrt() / 2.0;
                    let p = base + V::from_fn(|a| [x, y][a]);
                    if fits(p) {
                        out.push(p);
                    }
                }
            }
        }
        (LatticeKind::Dense, _) => {
            let h = s * 2f64.sqrt() / 2.0;
            for k in 0..n {
                for j in 0..n {
                    for i in 0..n {
                        if (i + j + k) % 2 == 0 {
                            let p = base + V::from_fn(|a| f64::from([i, j, k][a]) * h);
                            if fits(p) {
                                out.push(p);
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

fn sorted<V: Vector>(mut p: Vec<V>) -> Vec<V> {
    p.sort_by(|a, b| {
        (0..V::DIM)
            .rev()
            .map(|k| a.get(k).total_cmp(&b.get(k)))
            .find(|o| o.is_ne())
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    p
}

fn check_lattice<V: Vector>(label: &str, lo: V, hi: V, radius: f64, s: f64, kind: LatticeKind) {
    let inits = generate::lattice_packing(lo, hi, radius, s, kind).unwrap();
    let got = sorted(positions(&inits));
    let want = sorted(reference_sites(lo, hi, radius, s, kind));
    // Fills the box: exactly the lattice sites that fit, no more, no fewer.
    assert_eq!(got.len(), want.len(), "{label}: site count");
    let worst = got
        .iter()
        .zip(&want)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12 * s, "{label}: sites differ by {worst}");
    // Nearest-neighbour distance is the spacing, so no overlap when s ≥ 2a.
    let dmin = min_pair_distance(&got);
    eprintln!(
        "{label}: {} sites, nearest neighbour {dmin:.15} vs spacing {s}, error {:.1e}",
        got.len(),
        (dmin - s).abs()
    );
    assert!((dmin - s).abs() < 1e-12 * s, "{label}: {dmin} vs {s}");
    assert!(dmin >= 2.0 * radius * (1.0 - 1e-15));
    assert!(inside(&got, lo, hi, radius));
}

#[test]
fn lattices_have_analytic_sites_and_spacing() {
    check_lattice(
        "hexagonal at contact",
        DVec2::ZERO,
        DVec2::new(12.3, 9.7),
        0.5,
        1.0,
        LatticeKind::Dense,
    );
    check_lattice(
        "hexagonal, spaced",
        DVec2::new(-3.0, 1.0),
        DVec2::new(8.0, 7.5),
        0.4,
        1.1,
        LatticeKind::Dense,
    );
    check_lattice(
        "square",
        DVec2::ZERO,
        DVec2::new(7.5, 4.2),
        0.5,
        1.25,
        LatticeKind::Cubic,
    );
    check_lattice(
        "fcc at contact",
        DVec3::ZERO,
        DVec3::new(5.1, 6.2, 4.3),
        0.5,
        1.0,
        LatticeKind::Dense,
    );
    check_lattice(
        "fcc, spaced",
        DVec3::splat(-2.0),
        DVec3::new(3.0, 2.5, 4.0),
        0.3,
        0.8,
        LatticeKind::Dense,
    );
    check_lattice(
        "simple cubic",
        DVec3::ZERO,
        DVec3::splat(4.4),
        0.5,
        1.0,
        LatticeKind::Cubic,
    );
}

/// Packing fraction of the generated lattice in a box of side `l` (in spacings, s = 2a = 1),
/// relative to the infinite crystal's `phi_inf`.
fn lattice_fraction_error<V: Vector>(l: f64, kind: LatticeKind, phi_inf: f64) -> f64 {
    let (lo, hi) = (V::ZERO, V::splat(l));
    let inits = generate::lattice_packing(lo, hi, 0.5, 1.0, kind).unwrap();
    let phi = inits.len() as f64 * ball_volume::<V>(0.5) / box_volume(lo, hi);
    (phi / phi_inf - 1.0).abs()
}

#[test]
fn lattice_packing_fraction_tends_to_the_crystal() {
    // Infinite crystals at contact: π/(2√3) (hexagonal) and π/(3√2) (fcc). In a finite box
    // the deficit lives in a boundary layer of at most one conventional cell per face, so
    // the relative error is bounded by Σ_faces c_a/L = 2 Σ_a c_a / L, which falls like 1/L
    // (not monotonically: it depends on how well whole cells fit the box).
    let hex = core::f64::consts::PI / (2.0 * 3f64.sqrt());
    let fcc = core::f64::consts::PI / (3.0 * 2f64.sqrt());
    let cells_2d = 1.0 + 3f64.sqrt();
    let cells_3d = 3.0 * 2f64.sqrt();
    for l in [25.0, 50.0, 100.0, 400.0] {
        let err = lattice_fraction_error::<DVec2>(l, LatticeKind::Dense, hex);
        eprintln!(
            "hexagonal packing fraction, box {l}: relative error {err:.2e} (bound {:.2e})",
            2.0 * cells_2d / l
        );
        assert!(err <= 2.0 * cells_2d / l, "{l}: {err}");
    }
    for l in [8.0, 16.0, 32.0, 64.0] {
        let err = lattice_fraction_error::<DVec3>(l, LatticeKind::Dense, fcc);
        eprintln!(
            "fcc packing fraction, box {l}: relative error {err:.2e} (bound {:.2e})",
            2.0 * cells_3d / l
        );
        assert!(err <= 2.0 * cells_3d / l, "{l}: {err}");
    }
}

fn equal_spheres(n: usize) -> Particles<DVec3> {
    let mut p = Particles::<DVec3>::new();
    for k in 0..n {
        p.push(ParticleInit::new(DVec3::new(k as f64, 0.0, 0.0), 0.5), 2.0)
            .unwrap();
    }
    p
}

#[test]
fn maxwell_boltzmann_temperature_momentum_and_gaussianity() {
    // N equal spheres in 3D at T = 2.5: T̂ = Σ m|v − V|²/(dN) is a χ² of d(N − 1) degrees
    // of freedom over dN, relative σ = √(2/(d(N − 1))) ≈ √(2/(dN)).
    let n = 20_000;
    let temperature = 2.5;
    let mut p = equal_spheres(n);
    generate::maxwell_boltzmann(&mut p, temperature, &mut rng::stream(5, 0)).unwrap();
    let t_hat = observables::granular_temperature(&p);
    let sigma = (2.0 / (3.0 * n as f64)).sqrt();
    let rel = (t_hat / temperature - 1.0).abs();
    eprintln!(
        "Maxwell–Boltzmann: T̂/T − 1 = {rel:.2e}, σ = {sigma:.2e} ({:.1}σ)",
        rel / sigma
    );
    assert!(rel < 4.0 * sigma, "{t_hat}");
    // Total momentum zero to roundoff.
    let m = p.mass(0);
    let scale: f64 = p.velocities().iter().map(|v| m * v.length()).sum();
    let residual = observables::momentum(&p).length() / scale;
    eprintln!("Maxwell–Boltzmann: |P| / Σ m|v| = {residual:.1e}");
    assert!(residual < 1e-14, "{residual}");
    // Velocity components Gaussian: skewness 0 (σ √(6/n)) and kurtosis 3 (σ √(24/n)) over
    // the n = dN components.
    let comps: Vec<f64> = p.velocities().iter().flat_map(|v| v.to_array()).collect();
    let k = comps.len() as f64;
    let m2 = comps.iter().map(|c| c * c).sum::<f64>() / k;
    let m3 = comps.iter().map(|c| c.powi(3)).sum::<f64>() / k;
    let m4 = comps.iter().map(|c| c.powi(4)).sum::<f64>() / k;
    let (skew, kurt) = (m3 / m2.powf(1.5), m4 / (m2 * m2));
    eprintln!(
        "Maxwell–Boltzmann: skewness {skew:.4} (σ {:.4}), kurtosis {kurt:.4} − 3 = {:.4} (σ {:.4})",
        (6.0 / k).sqrt(),
        kurt - 3.0,
        (24.0 / k).sqrt()
    );
    assert!(skew.abs() < 4.0 * (6.0 / k).sqrt());
    assert!((kurt - 3.0).abs() < 4.0 * (24.0 / k).sqrt());
    // Each axis carries T: m⟨v_a²⟩ = T within the single-axis σ √(2/N).
    for a in 0..3 {
        let ta = p
            .velocities()
            .iter()
            .map(|v| m * v.get(a) * v.get(a))
            .sum::<f64>()
            / n as f64;
        assert!(
            (ta / temperature - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(),
            "axis {a}: {ta}"
        );
    }
}

#[test]
fn maxwell_boltzmann_estimator_spread_matches_its_sigma() {
    // 64 independent streams of N = 300 disks at T = 1: the mean of T̂ is T(1 − 1/N) (the
    // drift removed takes d of the dN degrees of freedom) and its spread √(2/(d(N − 1))).
    let (n, runs) = (300, 64);
    let mut p = Particles::<DVec2>::new();
    for k in 0..n {
        p.push(ParticleInit::new(DVec2::new(k as f64, 0.0), 0.5), 1.0)
            .unwrap();
    }
    let samples: Vec<f64> = (0..runs)
        .map(|k| {
            generate::maxwell_boltzmann(&mut p, 1.0, &mut rng::stream(77, k)).unwrap();
            observables::granular_temperature(&p)
        })
        .collect();
    let mean = samples.iter().sum::<f64>() / runs as f64;
    let sd = (samples.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / (runs - 1) as f64).sqrt();
    let sigma = (2.0 / (2.0 * (n - 1) as f64)).sqrt();
    let expected_mean = 1.0 - 1.0 / n as f64;
    eprintln!(
        "Maxwell–Boltzmann ensemble: mean T̂ {mean:.5} vs {expected_mean:.5} (σ_mean {:.1e}), spread {sd:.4} vs σ {sigma:.4}",
        sigma / (runs as f64).sqrt()
    );
    assert!((mean - expected_mean).abs() < 4.0 * sigma / (runs as f64).sqrt());
    // The sample standard deviation of 64 draws is itself uncertain by 1/√(2·63) ≈ 9 %.
    assert!((sd / sigma - 1.0).abs() < 0.35, "{sd} vs {sigma}");
}

#[test]
fn maxwell_boltzmann_equipartition_over_masses() {
    // Light (m = 1) and heavy (m = 8) disks, with one immovable one: each species carries
    // the same temperature, m⟨v²⟩/d = T, and the immovable disk stays at rest; angular
    // velocities are left alone.
    let mut p = Particles::<DVec2, Spinning>::new();
    let n = 8000;
    for k in 0..n {
        let mass = if k % 2 == 0 { 1.0 } else { 8.0 };
        p.push(
            ParticleInit::new(DVec2::new(k as f64, 0.0), 0.5)
                .mass(Mass::Given(mass))
                .omega(0.25),
            1.0,
        )
        .unwrap();
    }
    p.push(
        ParticleInit::new(DVec2::new(-5.0, 0.0), 0.5).mass(Mass::Infinite),
        1.0,
    )
    .unwrap();
    let temperature = 0.7;
    generate::maxwell_boltzmann(&mut p, temperature, &mut rng::stream(9, 2)).unwrap();
    let sigma = (2.0 / (2.0 * (n / 2) as f64)).sqrt();
    for (label, parity) in [("light", 0), ("heavy", 1)] {
        let idx: Vec<usize> = (0..n).filter(|k| k % 2 == parity).collect();
        let t = idx
            .iter()
            .map(|&k| p.mass(k) * p.velocities()[k].length_squared())
            .sum::<f64>()
            / (2.0 * idx.len() as f64);
        let rel = (t / temperature - 1.0).abs();
        eprintln!("Maxwell–Boltzmann {label}: T/T₀ − 1 = {rel:.2e} (σ {sigma:.2e})");
        assert!(rel < 4.0 * sigma, "{label}: {t}");
    }
    assert_eq!(p.velocities()[n], DVec2::ZERO);
    assert!(p.omegas()[..n].iter().all(|w| (w - 0.25).abs() < 1e-15));
    let scale: f64 = (0..n).map(|k| p.mass(k) * p.velocities()[k].length()).sum();
    assert!(observables::momentum(&p).length() < 1e-14 * scale);
}

#[test]
fn maxwell_boltzmann_rejects_bad_temperature() {
    let mut p = granular_scene::Particles::<glam::DVec2>::new();
    p.push(
        granular_scene::ParticleInit::new(glam::DVec2::ZERO, 1.0),
        1.0,
    )
    .unwrap();
    for t in [-1.0, f64::NAN, f64::INFINITY] {
        let e = generate::maxwell_boltzmann(&mut p, t, &mut rng::stream(1, 0)).unwrap_err();
        assert!(e.to_string().contains("temperature"), "{e}");
    }
}
