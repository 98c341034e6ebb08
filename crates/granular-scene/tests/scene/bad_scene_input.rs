//! Every kind of bad scene input is rejected by the builder, the materials or the generators
//! with the right error variant, naming the particle(s), wall or value.

use glam::{DVec2, DVec3};
use granular_core::{ParameterError, Spinning, rng};
use granular_scene::generate::{self, LatticeKind};
use granular_scene::wall::{AxisBox, Motion, ParryWall, Plane, SceneWall};
use granular_scene::{Mass, Material, ParticleInit, Scene, SceneError};

/// Three well-separated disks of radius 0.1, then whatever the test appends.
fn good_2d() -> Vec<ParticleInit<DVec2>> {
    (0..3)
        .map(|k| ParticleInit::new(DVec2::new(f64::from(k), 1.0), 0.1))
        .collect()
}

fn build_2d(inits: Vec<ParticleInit<DVec2>>) -> Result<Scene<DVec2>, SceneError> {
    Scene::<DVec2>::builder().particles(inits).build()
}

#[test]
fn non_finite_state_names_particle_and_quantity() {
    let mut inits = good_2d();
    inits[1].position.y = f64::NAN;
    let e = build_2d(inits).unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::NotFinite {
                index: 1,
                what: "position",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("particle 1") && e.to_string().contains("NaN"),
        "{e}"
    );

    let mut inits = good_2d();
    inits[2].velocity.x = f64::INFINITY;
    let e = build_2d(inits).unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::NotFinite {
                index: 2,
                what: "velocity",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("inf"), "{e}");

    // A spinning scene checks the angular velocity; a spinless one carries none.
    let spun = |w: DVec3| {
        vec![
            ParticleInit::new(DVec3::ZERO, 0.5),
            ParticleInit::new(DVec3::X * 2.0, 0.5).omega(w),
        ]
    };
    let e = Scene::<DVec3, Spinning>::builder()
        .particles(spun(DVec3::new(0.0, f64::NAN, 0.0)))
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::NotFinite {
                index: 1,
                what: "angular velocity",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        Scene::<DVec3>::builder()
            .particles(spun(DVec3::NAN))
            .build()
            .is_ok()
    );
}

#[test]
fn radius_and_mass_must_be_positive() {
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let mut inits = good_2d();
        inits[0].radius = bad;
        let e = build_2d(inits).unwrap_err();
        assert!(
            matches!(
                e,
                SceneError::NotPositive {
                    index: 0,
                    what: "radius",
                    ..
                }
            ),
            "{bad}: {e:?}"
        );
        assert!(e.to_string().contains(&format!("{bad}")), "{e}");
    }
    for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
        let mut inits = good_2d();
        inits[2].mass = Mass::Given(bad);
        let e = build_2d(inits).unwrap_err();
        assert!(
            matches!(
                e,
                SceneError::NotPositive {
                    index: 2,
                    what: "mass",
                    ..
                }
            ),
            "{bad}: {e:?}"
        );
    }
    // Immovable particles are fine.
    let mut inits = good_2d();
    inits[2].mass = Mass::Infinite;
    assert!(build_2d(inits).is_ok());
}

#[test]
fn unknown_material_names_particle_and_table_size() {
    let mut inits = good_2d();
    inits[1].material = 1;
    // Without materials the scene has one, the unit material.
    let e = build_2d(inits.clone()).unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::UnknownMaterial {
                index: 1,
                material: 1,
                count: 1
            }
        ),
        "{e:?}"
    );
    // With two, material 1 exists.
    let m = Material::new(2.0, 1e6, 0.3, 0.8).unwrap();
    let scene = Scene::<DVec2>::builder()
        .material(m)
        .material(m)
        .particles(inits)
        .build()
        .unwrap();
    assert!((scene.material_of(1).density() - 2.0).abs() < 1e-15);
    // A wall of an unknown material.
    let e = Scene::<DVec2>::builder()
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()).material(3))
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::UnknownWallMaterial {
                wall: 0,
                material: 3,
                count: 1
            }
        ),
        "{e:?}"
    );
}

#[test]
fn overlapping_pair_is_named() {
    // Disks 1 and 3 (radius 0.1) sit 0.15 apart: overlap 0.05.
    let mut inits = good_2d();
    inits.push(ParticleInit::new(DVec2::new(1.15, 1.0), 0.1));
    let e = Scene::<DVec2>::builder()
        .particles(inits.clone())
        .reject_overlaps(0.0)
        .build()
        .unwrap_err();
    match e {
        SceneError::Overlap {
            i,
            j,
            overlap,
            tolerance,
        } => {
            assert_eq!((i, j), (1, 3));
            assert!((overlap - 0.05).abs() < 1e-12, "{overlap}");
            assert!(tolerance.abs() < f64::MIN_POSITIVE);
        }
        other => panic!("{other:?}"),
    }
    // Allowed with a tolerance above the overlap, and when not asked at all.
    assert!(
        Scene::<DVec2>::builder()
            .particles(inits.clone())
            .reject_overlaps(0.06)
            .build()
            .is_ok()
    );
    assert!(build_2d(inits).is_ok());
    // Exactly touching is not an overlap.
    let touching = vec![
        ParticleInit::new(DVec2::ZERO, 0.5),
        ParticleInit::new(DVec2::X, 0.5),
    ];
    assert!(
        Scene::<DVec2>::builder()
            .particles(touching)
            .reject_overlaps(0.0)
            .build()
            .is_ok()
    );
    // A negative tolerance is a parameter error.
    let e = Scene::<DVec2>::builder()
        .particles(good_2d())
        .reject_overlaps(-1.0)
        .build()
        .unwrap_err();
    assert!(
        matches!(e, SceneError::Parameter(ParameterError::Negative { .. })),
        "{e:?}"
    );
}

#[test]
fn overlap_found_among_many_and_in_a_large_dilute_box() {
    // A 20 × 20 × 20 simple cubic lattice of spheres just apart, plus a small sphere
    // (radius 0.1, 0.5 from site 4321, ≥ 0.68 from every other site) overlapping only site
    // 4321: the pair must be (4321, 8000).
    let mut inits: Vec<ParticleInit<DVec3>> = Vec::new();
    for k in 0..8000usize {
        let (x, y, z) = (k % 20, (k / 20) % 20, k / 400);
        inits.push(ParticleInit::new(
            DVec3::new(x as f64, y as f64, z as f64) * 1.01,
            0.5,
        ));
    }
    let target = inits[4321].position;
    inits.push(ParticleInit::new(target + DVec3::new(0.3, 0.4, 0.0), 0.1));
    let e = Scene::<DVec3>::builder()
        .particles(inits)
        .reject_overlaps(0.0)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::Overlap {
                i: 4321,
                j: 8000,
                ..
            }
        ),
        "{e:?}"
    );
    // Two small spheres in a large 3D domain (1000 diameters a side): the check must work
    // without a grid of 10⁹ cells.
    let far = vec![
        ParticleInit::new(DVec3::splat(1.0), 0.1),
        ParticleInit::new(DVec3::splat(150.0), 0.1),
    ];
    let scene = Scene::<DVec3>::builder()
        .domain(DVec3::ZERO, DVec3::splat(200.0))
        .particles(far.clone())
        .reject_overlaps(0.0)
        .build();
    assert!(scene.is_ok(), "{scene:?}");
    let mut close = far;
    close.push(ParticleInit::new(DVec3::new(150.0, 150.0, 150.15), 0.1));
    let e = Scene::<DVec3>::builder()
        .domain(DVec3::ZERO, DVec3::splat(200.0))
        .particles(close)
        .reject_overlaps(0.0)
        .build()
        .unwrap_err();
    assert!(matches!(e, SceneError::Overlap { i: 1, j: 2, .. }), "{e:?}");
}

#[test]
fn overlap_through_a_periodic_boundary() {
    // Domain [0, 10) × [0, 4); disks of radius 0.5 at x = 0.3 and x = 9.8 are 0.5 apart
    // through x: overlap 0.5 — but only if x is periodic.
    let inits = vec![
        ParticleInit::new(DVec2::new(5.0, 2.0), 0.5),
        ParticleInit::new(DVec2::new(0.3, 1.0), 0.5),
        ParticleInit::new(DVec2::new(9.8, 1.0), 0.5),
    ];
    let base = || {
        Scene::<DVec2>::builder()
            .domain(DVec2::ZERO, DVec2::new(10.0, 4.0))
            .particles(inits.clone())
            .reject_overlaps(0.0)
    };
    assert!(base().build().is_ok());
    let e = base().periodic([true, false]).build().unwrap_err();
    match e {
        SceneError::Overlap { i, j, overlap, .. } => {
            assert_eq!((i, j), (1, 2));
            assert!((overlap - 0.5).abs() < 1e-12, "{overlap}");
        }
        other => panic!("{other:?}"),
    }
    // Touching exactly through the boundary (x = 0.5 and 9.5, distance 1) is allowed.
    let touching = vec![
        ParticleInit::new(DVec2::new(0.5, 1.0), 0.5),
        ParticleInit::new(DVec2::new(9.5, 1.0), 0.5),
    ];
    let ok = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::new(10.0, 4.0))
        .periodic([true, false])
        .particles(touching)
        .reject_overlaps(1e-12)
        .build();
    assert!(ok.is_ok(), "{ok:?}");
}

#[test]
fn particles_outside_walls_are_named() {
    // A floor at y = 0 as wall 1 (wall 0 a far-away ceiling): disk 2 of radius 0.1 at
    // y = 0.04 penetrates it by 0.06.
    let mut inits = good_2d();
    inits[2].position.y = 0.04;
    let walls = || {
        Scene::<DVec2>::builder()
            .wall(SceneWall::new(
                Plane::new(DVec2::new(0.0, 100.0), -DVec2::Y).unwrap(),
            ))
            .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
    };
    let e = walls().particles(inits.clone()).build().unwrap_err();
    match e {
        SceneError::OutsideWall { index, wall, depth } => {
            assert_eq!((index, wall), (2, 1));
            assert!((depth - 0.06).abs() < 1e-12, "{depth}");
        }
        other => panic!("{other:?}"),
    }
    // A wall tolerance above the depth lets it in; a negative one is a parameter error.
    assert!(
        walls()
            .particles(inits.clone())
            .wall_tolerance(0.07)
            .build()
            .is_ok()
    );
    let e = walls()
        .particles(inits)
        .wall_tolerance(-0.1)
        .build()
        .unwrap_err();
    assert!(
        matches!(e, SceneError::Parameter(ParameterError::Negative { .. })),
        "{e:?}"
    );

    // Outside an AxisBox [0, 2]³: the sphere at x = 2.3 (radius 0.5) is 0.8 past the face.
    let b = AxisBox::new(DVec3::ZERO, DVec3::splat(2.0)).unwrap();
    let e = Scene::<DVec3>::builder()
        .wall(SceneWall::new(b))
        .particle(ParticleInit::new(DVec3::ONE, 0.5))
        .particle(ParticleInit::new(DVec3::new(2.3, 1.0, 1.0), 0.5))
        .build()
        .unwrap_err();
    match e {
        SceneError::OutsideWall { index, wall, depth } => {
            assert_eq!((index, wall), (1, 0));
            assert!((depth - 0.8).abs() < 1e-12, "{depth}");
        }
        other => panic!("{other:?}"),
    }

    // Inside a parry cube of half side 1: the sphere at (0.7, 0, 0) is 0.3 inside the face
    // x = 1, so it penetrates by 0.3 + a.
    let block = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::ONE),
        parry3d_f64::math::Pose::IDENTITY,
    );
    let e = Scene::<DVec3>::builder()
        .wall(SceneWall::new(block))
        .particle(ParticleInit::new(DVec3::new(5.0, 0.0, 0.0), 0.2))
        .particle(ParticleInit::new(DVec3::new(0.7, 0.0, 0.0), 0.2))
        .build()
        .unwrap_err();
    match e {
        SceneError::OutsideWall { index, wall, depth } => {
            assert_eq!((index, wall), (1, 0));
            assert!((depth - 0.5).abs() < 1e-12, "{depth}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn periodic_and_shear_boundaries_need_a_valid_domain() {
    let e = Scene::<DVec2>::builder()
        .periodic([true, false])
        .build()
        .unwrap_err();
    assert!(matches!(e, SceneError::Boundary(_)), "{e:?}");
    let e = Scene::<DVec2>::builder()
        .lees_edwards(0.1, 0, 1)
        .build()
        .unwrap_err();
    assert!(matches!(e, SceneError::Boundary(_)), "{e:?}");
    // An empty or inverted domain.
    let e = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::new(1.0, 0.0))
        .build()
        .unwrap_err();
    assert!(matches!(e, SceneError::Boundary(_)), "{e:?}");
    let e = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::new(f64::NAN, 1.0))
        .build()
        .unwrap_err();
    assert!(matches!(e, SceneError::Boundary(_)), "{e:?}");
}

#[test]
fn particle_outside_the_periodic_domain() {
    // Domain [0, 4) × [0, 4), periodic in y only. x = 7 is fine (x is not periodic); y = 4
    // is outside the half-open box, as is y = −0.1.
    let build = |p: DVec2| {
        Scene::<DVec2>::builder()
            .domain(DVec2::ZERO, DVec2::splat(4.0))
            .periodic([false, true])
            .particle(ParticleInit::new(DVec2::ONE, 0.1))
            .particle(ParticleInit::new(p, 0.1))
            .build()
    };
    assert!(build(DVec2::new(7.0, 1.0)).is_ok());
    for y in [4.0, -0.1] {
        let e = build(DVec2::new(1.0, y)).unwrap_err();
        match e {
            SceneError::OutsideDomain { index, axis, value } => {
                assert_eq!((index, axis), (1, 1));
                assert!((value - y).abs() < 1e-15);
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn lees_edwards_axes_must_be_distinct_and_exist() {
    let build = |rate: f64, flow: usize, gradient: usize| {
        Scene::<DVec2>::builder()
            .domain(DVec2::ZERO, DVec2::splat(4.0))
            .lees_edwards(rate, flow, gradient)
            .build()
    };
    assert!(build(0.5, 0, 1).is_ok());
    for (rate, flow, gradient) in [
        (0.5, 0, 0),
        (0.5, 0, 2),
        (0.5, 5, 1),
        (f64::NAN, 0, 1),
        (f64::INFINITY, 1, 0),
    ] {
        let e = build(rate, flow, gradient).unwrap_err();
        assert!(
            matches!(e, SceneError::Boundary(_)),
            "{rate} {flow} {gradient}: {e:?}"
        );
    }
    // In 3D the z axis exists.
    let ok = Scene::<DVec3>::builder()
        .domain(DVec3::ZERO, DVec3::splat(4.0))
        .lees_edwards(0.5, 2, 0)
        .build();
    assert!(ok.is_ok(), "{ok:?}");
}

#[test]
fn bad_materials_name_the_value() {
    // Poisson ratio must lie in (−1, 0.5].
    for nu in [0.6, -1.0, f64::NAN] {
        let e = Material::new(1.0, 1.0, nu, 0.5).unwrap_err();
        assert!(
            matches!(
                e,
                ParameterError::OutOfRange {
                    name: "Poisson ratio",
                    ..
                } | ParameterError::NotFinite { .. }
            ),
            "{nu}: {e:?}"
        );
    }
    assert!(Material::new(1.0, 1.0, 0.5, 0.5).is_ok());
    let e = Material::new(-3.0, 1.0, 0.3, 0.5).unwrap_err();
    assert!(
        matches!(
            e,
            ParameterError::NotPositive {
                name: "density",
                ..
            }
        ),
        "{e:?}"
    );
    let e = Material::new(1.0, 0.0, 0.3, 0.5).unwrap_err();
    assert!(
        matches!(
            e,
            ParameterError::NotPositive {
                name: "Young's modulus",
                ..
            }
        ),
        "{e:?}"
    );
    let e = Material::new(1.0, 1.0, 0.3, 1.2).unwrap_err();
    assert!(
        matches!(
            e,
            ParameterError::OutOfRange {
                name: "restitution",
                ..
            }
        ),
        "{e:?}"
    );
    // Friction: μ_d ≤ μ_s, both ≥ 0.
    let m = Material::new(1.0, 1.0, 0.3, 0.5).unwrap();
    let e = m.with_friction(0.3, 0.4).unwrap_err();
    assert!(matches!(e, ParameterError::Inconsistent { .. }), "{e:?}");
    assert!(
        e.to_string().contains("0.4") && e.to_string().contains("0.3"),
        "{e}"
    );
    let e = m.with_friction(-0.1, -0.2).unwrap_err();
    assert!(
        matches!(
            e,
            ParameterError::Negative {
                name: "static friction",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(m.with_friction(0.5, 0.5).is_ok());
    // Through the scene error type.
    let e: SceneError = m.with_friction(0.1, 0.2).unwrap_err().into();
    assert!(matches!(e, SceneError::Parameter(_)));
}

#[test]
fn bad_gravity_and_wall_parameters() {
    let e = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, f64::NAN))
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::Parameter(ParameterError::NotFinite {
                name: "gravity",
                ..
            })
        ),
        "{e:?}"
    );
    assert!(Plane::new(DVec2::ZERO, DVec2::ZERO).is_err());
    assert!(Plane::new(DVec2::new(f64::NAN, 0.0), DVec2::Y).is_err());
    assert!(AxisBox::new(DVec2::ONE, DVec2::new(2.0, 1.0)).is_err());
    assert!(Motion::sinusoidal(DVec2::Y, 0.0, 0.0).is_err());
    assert!(Motion::sinusoidal(DVec2::Y, 1.0, f64::NAN).is_err());
    assert!(Motion::linear(DVec2::new(f64::INFINITY, 0.0)).is_err());
}

#[test]
fn bad_generator_arguments() {
    let mut r = rng::stream(3, 0);
    let (lo, hi) = (DVec2::ZERO, DVec2::splat(10.0));
    for phi in [0.0, 1.0, -0.2, 1.5, f64::NAN] {
        let e = generate::random_packing(lo, hi, 0.5, phi, &mut r).unwrap_err();
        assert!(matches!(e, SceneError::Parameter(_)), "{phi}: {e:?}");
    }
    for radius in [0.0, -1.0, f64::NAN] {
        let e = generate::random_packing(lo, hi, radius, 0.3, &mut r).unwrap_err();
        assert!(matches!(e, SceneError::Parameter(_)), "{radius}: {e:?}");
        let e = generate::lattice_packing(lo, hi, radius, 1.0, LatticeKind::Dense).unwrap_err();
        assert!(matches!(e, SceneError::Parameter(_)), "{radius}: {e:?}");
    }
    // A box narrower than a particle.
    let e = generate::random_packing(lo, DVec2::new(0.8, 10.0), 0.5, 0.3, &mut r).unwrap_err();
    assert!(matches!(e, SceneError::Generator(_)), "{e:?}");
    let e = generate::lattice_packing(lo, DVec2::new(0.8, 10.0), 0.5, 1.0, LatticeKind::Cubic)
        .unwrap_err();
    assert!(matches!(e, SceneError::Generator(_)), "{e:?}");
    // Lattice spacing below the diameter would overlap.
    let e = generate::lattice_packing(lo, hi, 0.5, 0.9, LatticeKind::Dense).unwrap_err();
    assert!(
        matches!(e, SceneError::Generator(ref s) if s.contains("0.9")),
        "{e:?}"
    );
    // Random sequential addition jams at φ ≈ 0.547 in 2D: 0.7 cannot be reached.
    let e = generate::random_packing(lo, hi, 0.5, 0.7, &mut r).unwrap_err();
    assert!(
        matches!(e, SceneError::Generator(ref s) if s.contains("stalled")),
        "{e:?}"
    );
}
