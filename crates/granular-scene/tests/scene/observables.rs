//! Observables on hand-built configurations with known answers: energies, momenta, a rigid
//! rotation's angular momentum L = I ω, König's decomposition and the granular temperature,
//! packing fractions and coordination numbers of crystals (through periodic boundaries),
//! and the periodic minimum image against brute force over images.

use glam::{DMat3, DVec2, DVec3};
use granular_core::{InertiaFactor, Spinless, Spinning, Vector, assert_vec_close};
use granular_scene::{Boundaries, LeesEdwards, Mass, ParticleInit, Particles, observables};
use proptest::prelude::*;

fn push<V: Vector, S: granular_core::Spin>(p: &mut Particles<V, S>, init: ParticleInit<V>) {
    p.push(init, 1.0).unwrap();
}

#[test]
fn energies_and_momentum_of_known_states() {
    // Three disks of masses 1, 2, 4 with velocities (1, 0), (0, −3), (0.5, 0.5), and an
    // immovable one moving (which counts for nothing).
    let mut p = Particles::<DVec2, Spinning>::new();
    let states = [
        (1.0, DVec2::new(1.0, 0.0), 2.0),
        (2.0, DVec2::new(0.0, -3.0), -1.0),
        (4.0, DVec2::new(0.5, 0.5), 0.5),
    ];
    for (k, &(m, v, w)) in states.iter().enumerate() {
        push(
            &mut p,
            ParticleInit::new(DVec2::new(k as f64, 0.0), 0.5)
                .velocity(v)
                .omega(w)
                .mass(Mass::Given(m)),
        );
    }
    push(
        &mut p,
        ParticleInit::new(DVec2::new(9.0, 0.0), 0.5)
            .velocity(DVec2::ONE)
            .omega(3.0)
            .mass(Mass::Infinite),
    );
    // KE = ½(1·1 + 2·9 + 4·0.5) = 10.5; P = (1 + 2, −6 + 2) = (3, −4).
    assert!((observables::kinetic_energy(&p) - 10.5).abs() < 1e-14);
    assert_vec_close!(observables::momentum(&p), DVec2::new(3.0, -4.0), 1e-15);
    // Solid disks, I = ½ m a² with a = 0.5: E_rot = ½ Σ I ω² = ½·⅛(1·4 + 2·1 + 4·0.25) = 7/16.
    assert!((observables::rotational_energy(&p) - 7.0 / 16.0).abs() < 1e-15);
    // Spinless particles have no rotational energy, whatever omega the init carried.
    let mut q = Particles::<DVec2, Spinless>::new();
    push(&mut q, ParticleInit::new(DVec2::ZERO, 0.5).omega(5.0));
    assert!(observables::rotational_energy(&q).abs() < f64::MIN_POSITIVE);
    // Centre of mass of the movable ones: (0·1 + 1·2 + 2·4)/7.
    assert_vec_close!(
        observables::centre_of_mass(&p).unwrap(),
        DVec2::new(10.0 / 7.0, 0.0),
        1e-15
    );
    assert!(observables::centre_of_mass(&Particles::<DVec2>::new()).is_none());
}

#[test]
fn rigid_rotation_angular_momentum_is_inertia_times_omega() {
    // Spheres rotating rigidly about the origin with ω: v = ω × r and each spins at ω, so
    // L = I_tot ω with I_tot = Σ m (r² 1 − r rᵀ) + Σ q m a² 1.
    let omega = DVec3::new(0.3, -1.2, 0.7);
    let sites = [
        (DVec3::new(1.0, 2.0, -0.5), 0.3, 2.0),
        (DVec3::new(-2.0, 0.5, 1.5), 0.5, 1.0),
        (DVec3::new(0.0, -1.0, 3.0), 0.2, 5.0),
        (DVec3::new(2.5, 2.5, 2.5), 0.4, 0.5),
    ];
    let mut p = Particles::<DVec3, Spinning>::new();
    let mut inertia = DMat3::ZERO;
    for &(r, a, m) in &sites {
        let init = ParticleInit::new(r, a)
            .velocity(omega.cross(r))
            .omega(omega)
            .mass(Mass::Given(m))
            .inertia(InertiaFactor::SPHERICAL_SHELL);
        push(&mut p, init);
        let outer = DMat3::from_cols(r * r.x, r * r.y, r * r.z);
        inertia += (DMat3::IDENTITY * r.length_squared() - outer) * m
            + DMat3::IDENTITY * (2.0 / 3.0 * m * a * a);
    }
    let l = observables::angular_momentum(&p, DVec3::ZERO);
    let want = inertia * omega;
    eprintln!(
        "rigid rotation: |L − Iω| / |Iω| = {:.1e}",
        (l - want).length() / want.length()
    );
    assert_vec_close!(l, want, 1e-14);
    // Rotational + translational energy of a rigid rotation is ½ ωᵀ I ω.
    let e = observables::kinetic_energy(&p) + observables::rotational_energy(&p);
    assert!((e - 0.5 * omega.dot(inertia * omega)).abs() < 1e-13 * e);
    // Moving the origin by o changes L by −o × P.
    let o = DVec3::new(1.0, -2.0, 0.5);
    let shifted = observables::angular_momentum(&p, o);
    assert_vec_close!(shifted, l - o.cross(observables::momentum(&p)), 1e-13);

    // 2D: disks on a ring of radius R spinning rigidly at ω: L = (Σ m R² + Σ ½ m a²) ω.
    let (w, big_r, n) = (1.7, 3.0, 12);
    let mut d = Particles::<DVec2, Spinning>::new();
    for k in 0..n {
        let phi = core::f64::consts::TAU * f64::from(k) / f64::from(n);
        let r = DVec2::new(phi.cos(), phi.sin()) * big_r;
        push(
            &mut d,
            ParticleInit::new(r, 0.4)
                .velocity(DVec2::new(-r.y, r.x) * w)
                .omega(w)
                .mass(Mass::Given(2.0)),
        );
    }
    let want = f64::from(n) * 2.0 * (big_r * big_r + 0.5 * 0.16) * w;
    let l2 = observables::angular_momentum(&d, DVec2::ZERO);
    assert!((l2 - want).abs() < 1e-13 * want, "{l2} vs {want}");
    // Its total momentum vanishes by symmetry.
    assert!(observables::momentum(&d).length() < 1e-13);
}

#[test]
fn koenig_decomposition_and_granular_temperature() {
    // Four equal disks with velocities V + (±u, 0), V + (0, ±u): about the centre of mass
    // each has |v − V|² = u², so T = m u² / d, and KE = ½ M V² + ½ d N T.
    let (m, u) = (3.0, 0.8);
    let drift = DVec2::new(2.0, -1.0);
    let mut p = Particles::<DVec2>::new();
    for (k, dv) in [DVec2::X, -DVec2::X, DVec2::Y, -DVec2::Y]
        .into_iter()
        .enumerate()
    {
        push(
            &mut p,
            ParticleInit::new(DVec2::new(k as f64, 0.0), 0.5)
                .velocity(drift + dv * u)
                .mass(Mass::Given(m)),
        );
    }
    let t = observables::granular_temperature(&p);
    assert!((t - m * u * u / 2.0).abs() < 1e-14, "{t}");
    let ke = observables::kinetic_energy(&p);
    let koenig = 0.5 * 4.0 * m * drift.length_squared() + 0.5 * 2.0 * 4.0 * t;
    assert!((ke - koenig).abs() < 1e-13 * ke);
    // Immovable particles are left out of T; no movable particles means T = 0.
    push(
        &mut p,
        ParticleInit::new(DVec2::new(9.0, 0.0), 0.5)
            .velocity(DVec2::ONE * 100.0)
            .mass(Mass::Infinite),
    );
    assert!((observables::granular_temperature(&p) - t).abs() < 1e-14);
    let mut still = Particles::<DVec2>::new();
    push(
        &mut still,
        ParticleInit::new(DVec2::ZERO, 0.5).mass(Mass::Infinite),
    );
    assert!(observables::granular_temperature(&still).abs() < f64::MIN_POSITIVE);
}

/// A periodic crystal of `cells` conventional cells per axis (side `cell`), with `basis`
/// sites per cell, particles of radius `a`. Returns particles and boundaries.
fn periodic_crystal<V: Vector>(
    cells: usize,
    cell: f64,
    basis: &[V],
    a: f64,
) -> (Particles<V>, Boundaries<V>) {
    let mut p = Particles::<V>::new();
    let total = cells.pow(V::DIM as u32);
    for flat in 0..total {
        let corner = V::from_fn(|axis| ((flat / cells.pow(axis as u32)) % cells) as f64 * cell);
        for &b in basis {
            push(&mut p, ParticleInit::new(corner + b * cell, a));
        }
    }
    let mut periodic = [false; 3];
    periodic[..V::DIM].fill(true);
    let b = Boundaries {
        domain: Some((V::ZERO, V::splat(cells as f64 * cell))),
        periodic,
        lees_edwards: None,
    };
    (p, b)
}

fn fcc_basis() -> Vec<DVec3> {
    vec![
        DVec3::ZERO,
        DVec3::new(0.5, 0.5, 0.0),
        DVec3::new(0.5, 0.0, 0.5),
        DVec3::new(0.0, 0.5, 0.5),
    ]
}

#[test]
fn crystal_coordination_numbers_through_periodic_boundaries() {
    // Contacts are gaps ≤ 1e-10 a; every site of a periodic crystal has the full count.
    let a = 0.5;
    let tol = 1e-10 * a;
    let cases: Vec<(&str, f64, f64)> = {
        let (sq, bs) = periodic_crystal(7, 2.0 * a, &[DVec2::ZERO], a);
        let square = observables::coordination_number(&sq, &bs, tol, 0.0);
        let hex_cell = [DVec2::ZERO, DVec2::new(0.5, 0.5)];
        // Triangular lattice in a rectangular cell (s, √3 s): build it by scaling y.
        let mut tri = Particles::<DVec2>::new();
        let (nx, ny) = (6usize, 4usize);
        let s = 2.0 * a;
        for j in 0..ny {
            for i in 0..nx {
                for b in hex_cell {
                    let p = DVec2::new((i as f64 + b.x) * s, (j as f64 + b.y) * s * 3f64.sqrt());
                    push(&mut tri, ParticleInit::new(p, a));
                }
            }
        }
        let bt = Boundaries {
            domain: Some((
                DVec2::ZERO,
                DVec2::new(nx as f64 * s, ny as f64 * s * 3f64.sqrt()),
            )),
            periodic: [true, true, false],
            lees_edwards: None,
        };
        let hexagonal = observables::coordination_number(&tri, &bt, tol, 0.0);
        let (sc, bc) = periodic_crystal(5, 2.0 * a, &[DVec3::ZERO], a);
        let cubic = observables::coordination_number(&sc, &bc, tol, 0.0);
        // fcc: nearest neighbours at cell/√2 = 2a, so cell = 2√2 a.
        let (fcc, bf) = periodic_crystal(4, 2.0 * 2f64.sqrt() * a, &fcc_basis(), a);
        let face_centred = observables::coordination_number(&fcc, &bf, tol, 0.0);
        // The smallest periodic fcc box (2 cells) still counts each contact once.
        let (fcc2, bf2) = periodic_crystal(2, 2.0 * 2f64.sqrt() * a, &fcc_basis(), a);
        let small = observables::coordination_number(&fcc2, &bf2, tol, 0.0);
        vec![
            ("square", square, 4.0),
            ("hexagonal", hexagonal, 6.0),
            ("simple cubic", cubic, 6.0),
            ("fcc", face_centred, 12.0),
            ("fcc, 2 cells", small, 12.0),
        ]
    };
    for (label, got, want) in cases {
        eprintln!("coordination {label}: {got} (exact {want})");
        assert!((got - want).abs() < 1e-12, "{label}: {got} vs {want}");
    }
}

#[test]
fn coordination_without_periodicity_and_with_gaps() {
    // An open n × n square lattice at contact has 2n(n − 1) bonds: Z = 4(n − 1)/n.
    let a = 0.5;
    let n = 9usize;
    let (p, mut b) = periodic_crystal(n, 2.0 * a, &[DVec2::ZERO], a);
    b.periodic = [false; 3];
    let z = observables::coordination_number(&p, &b, 1e-10, 0.0);
    assert!((z - 4.0 * (n - 1) as f64 / n as f64).abs() < 1e-12, "{z}");
    // Without any domain the answer is the same.
    let free = observables::coordination_number(&p, &Boundaries::default(), 1e-10, 0.0);
    assert!((free - z).abs() < 1e-12, "{free}");
    // Spread to a gap of 1e-3: no contacts at zero tolerance, all of them at 2e-3.
    let (q, bq) = periodic_crystal(n, 2.0 * a + 1e-3, &[DVec2::ZERO], a);
    assert!(observables::coordination_number(&q, &bq, 0.0, 0.0).abs() < 1e-15);
    assert!((observables::coordination_number(&q, &bq, 2e-3, 0.0) - 4.0).abs() < 1e-12);
    // A sheared periodic square lattice at t = 0 (no offset yet) has Z = 4 as well, by the
    // brute-force path.
    let (s, mut bs) = periodic_crystal(6, 2.0 * a, &[DVec2::ZERO], a);
    bs.lees_edwards = Some(LeesEdwards {
        shear_rate: 0.3,
        flow_axis: 0,
        gradient_axis: 1,
    });
    assert!((observables::coordination_number(&s, &bs, 1e-10, 0.0) - 4.0).abs() < 1e-12);
}

#[test]
fn crystal_packing_fractions() {
    // Periodic crystals fill space exactly: φ = π/4 (square), π/6 (simple cubic),
    // π/(3√2) (fcc) at contact.
    let a = 0.5;
    let (sq, bs) = periodic_crystal(10, 2.0 * a, &[DVec2::ZERO], a);
    let phi_sq = observables::packing_fraction(&sq, bs.lengths().x * bs.lengths().y);
    let (fcc, bf) = periodic_crystal(3, 2.0 * 2f64.sqrt() * a, &fcc_basis(), a);
    let l = bf.lengths();
    let phi_fcc = observables::packing_fraction(&fcc, l.x * l.y * l.z);
    let (sc, bc) = periodic_crystal(4, 2.0 * a, &[DVec3::ZERO], a);
    let phi_sc = observables::packing_fraction(&sc, bc.lengths().x.powi(3));
    for (label, got, want) in [
        ("square", phi_sq, core::f64::consts::FRAC_PI_4),
        ("fcc", phi_fcc, core::f64::consts::PI / (3.0 * 2f64.sqrt())),
        ("simple cubic", phi_sc, core::f64::consts::PI / 6.0),
    ] {
        eprintln!(
            "packing fraction {label}: {got:.15} vs {want:.15}, relative error {:.1e}",
            (got / want - 1.0).abs()
        );
        assert!((got / want - 1.0).abs() < 1e-14, "{label}");
    }
}

/// Minimum over every image shift k L, |k| ≤ `kmax`, on each periodic axis.
fn brute_force_image<V: Vector>(a: V, b: V, lengths: V, periodic: [bool; 3], kmax: i32) -> V {
    let d = a - b;
    let width = (2 * kmax + 1) as usize;
    let mut best = d;
    for flat in 0..width.pow(V::DIM as u32) {
        let shift = V::from_fn(|axis| {
            let k = ((flat / width.pow(axis as u32)) % width) as i32 - kmax;
            if periodic[axis] {
                f64::from(k) * lengths.get(axis)
            } else {
                0.0
            }
        });
        let c = d + shift;
        if c.length_squared() < best.length_squared() {
            best = c;
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn periodic_separation_is_the_nearest_image_3d(
        a in prop::array::uniform3(-3.0f64..7.0), b in prop::array::uniform3(-3.0f64..7.0),
        lo in prop::array::uniform3(-2.0f64..2.0), l in prop::array::uniform3(1.0f64..6.0),
        periodic in prop::array::uniform3(any::<bool>()),
    ) {
        let (lo, l) = (DVec3::from_array(lo), DVec3::from_array(l));
        let bounds = Boundaries { domain: Some((lo, lo + l)), periodic, lees_edwards: None };
        let (a, b) = (DVec3::from_array(a), DVec3::from_array(b));
        let got = bounds.separation(a, b, 0.0);
        // |a_k − b_k| ≤ 10 and L ≥ 1: shifts up to 11 boxes per axis suffice.
        let want = brute_force_image(a, b, l, periodic, 11);
        prop_assert!((got.length() - want.length()).abs() < 1e-12, "{:?} vs {:?}", got, want);
        // It is an image: differs from a − b by whole box lengths on periodic axes only.
        for axis in 0..3 {
            let k = (got[axis] - (a - b)[axis]) / l[axis];
            prop_assert!((k - k.round()).abs() < 1e-9);
            if !periodic[axis] {
                prop_assert!(k.round().abs() < 0.5);
            }
        }
    }

    #[test]
    fn periodic_separation_is_the_nearest_image_2d(
        a in prop::array::uniform2(-3.0f64..5.0), b in prop::array::uniform2(-3.0f64..5.0),
        l in prop::array::uniform2(0.5f64..4.0), px in any::<bool>(), py in any::<bool>(),
    ) {
        let l = DVec2::from_array(l);
        let bounds = Boundaries { domain: Some((DVec2::ZERO, l)), periodic: [px, py, false], lees_edwards: None };
        let (a, b) = (DVec2::from_array(a), DVec2::from_array(b));
        let got = bounds.separation(a, b, 0.0);
        // |a_k − b_k| ≤ 8 and L ≥ 0.5: shifts up to 17 boxes per axis suffice.
        let want = brute_force_image(a, b, l, [px, py, false], 17);
        prop_assert!((got.length() - want.length()).abs() < 1e-12, "{:?} vs {:?}", got, want);
    }
}
