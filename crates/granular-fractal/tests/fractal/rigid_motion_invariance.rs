//! A dimension is a property of the set, not of where it sits: random rotations and
//! translations (up to 10^3 set sizes from the origin) must move the box-counting answer by
//! less than 0.02 (the required invariance). Box counting lays its grids in the frame of the set's minimal
//! bounding box, which moves with the set; along the coordinate axes a rotated straight edge
//! would add boundary boxes (docs/theory.md).

use glam::{DVec2, DVec3};
use granular_core::{Vector, rng};
use granular_fractal::test_fractals::{self as tf, RigidMotion, TestFractal};
use granular_fractal::{BoxCounting, Correlation, Estimator, GridFrame, Gyration, Sandbox};

/// Issue 8's bound on the shift of the answer under a rigid motion.
const SHIFT: f64 = 0.02;
/// In 2D the minimal rectangle is exact (rotating calipers), so a moved set is counted in
/// the moved frame and the answer moves only by roundoff.
const ROUNDOFF: f64 = 1e-9;

/// The box-counting (and sandbox) dimension of `set` and of `motions` random rigid motions
/// of it, box counting moving by less than `bound`; returns the moved box-counting answers.
fn invariant<V: Vector>(
    set: &TestFractal<V>,
    seed: u64,
    motions: u64,
    bound: f64,
    sandbox: bool,
) -> Vec<f64> {
    let boxes = BoxCounting::default();
    let base = boxes.estimate(set).unwrap().dimension();
    let base_sandbox = sandbox.then(|| Sandbox::default().estimate(set).unwrap());
    let mut moved_answers = Vec::new();
    for k in 0..motions {
        let motion = RigidMotion::random(&mut rng::stream(seed, k), 1000.0);
        let moved = set.moved(&motion);
        let d = boxes.estimate(&moved).unwrap().dimension();
        eprintln!(
            "{:20} motion {k}: box counting {base:.5} -> {d:.5} ({:+.1e})",
            set.name(),
            d - base
        );
        assert!(
            (d - base).abs() < bound.min(SHIFT),
            "{}: {base} moved to {d}",
            set.name()
        );
        if let Some(base) = &base_sandbox {
            let base_sandbox = base.dimension();
            let s = Sandbox::default().estimate(&moved).unwrap().dimension();
            eprintln!(
                "{:20} motion {k}: sandbox {base_sandbox:.5} -> {s:.5} ({:+.1e})",
                set.name(),
                s - base_sandbox
            );
            // The sandbox draws its centres by index, but which points lie in the core is
            // decided on the axis-aligned extent, so a moved set draws other centres and
            // reaches: the 0.02 bound applies to it as to box counting.
            assert!(
                (s - base_sandbox).abs() < SHIFT,
                "{}: sandbox {base_sandbox} moved to {s}",
                set.name()
            );
        }
        moved_answers.push(d);
    }
    moved_answers
}

#[test]
fn sierpinski_triangle_under_rigid_motions() {
    invariant(&tf::sierpinski_triangle(10).unwrap(), 11, 3, ROUNDOFF, true);
}

#[test]
fn koch_curve_under_rigid_motions() {
    invariant(&tf::koch_curve(8).unwrap(), 12, 3, ROUNDOFF, true);
}

#[test]
fn sierpinski_carpet_under_rigid_motions() {
    invariant(&tf::sierpinski_carpet(5).unwrap(), 13, 3, ROUNDOFF, true);
}

#[test]
fn vicsek_under_rigid_motions() {
    invariant(&tf::vicsek::<DVec2>(7).unwrap(), 14, 3, ROUNDOFF, true);
}

#[test]
fn a_turned_filled_square_still_fills_the_plane() {
    // D = 2 exactly; along the coordinate axes a turned square reads 1.89–1.92.
    let square = tf::filled_square::<DVec2>(8).unwrap();
    for d in invariant(&square, 15, 4, ROUNDOFF, false) {
        assert!((d - 2.0).abs() < 0.02, "turned square reads {d}");
    }
}

#[test]
fn menger_sponge_and_filled_cube_under_rigid_motions() {
    // The covariance of both is isotropic, so their principal axes say nothing about their
    // orientation: the minimal box must be found from the many starts. The local search
    // stops within 10⁻¹⁰ rad of a minimum, so the 0.02 bound is the one asserted.
    let sponge = tf::menger_sponge(4).unwrap();
    for d in invariant(&sponge, 16, 2, SHIFT, false) {
        assert!(
            (d - sponge.dimension()).abs() < 0.03,
            "turned sponge reads {d}"
        );
    }
    for d in invariant(&tf::filled_cube(5).unwrap(), 17, 2, SHIFT, false) {
        assert!((d - 3.0).abs() < 0.02, "turned cube reads {d}");
    }
}

#[test]
fn the_coordinate_frame_equals_the_minimal_box_on_aligned_sets() {
    // Sets built along the coordinate axes: their minimal box is their axis-aligned box, so
    // both frames lay the same grids and give the same counts, bit for bit.
    fn same<V: Vector>(set: &TestFractal<V>) {
        let minimal = BoxCounting::default().estimate(set).unwrap();
        let axes = BoxCounting::default()
            .frame(GridFrame::Axes)
            .estimate(set)
            .unwrap();
        assert_eq!(
            minimal.dimension().to_bits(),
            axes.dimension().to_bits(),
            "{}",
            set.name()
        );
        assert_eq!(minimal.points(), axes.points(), "{}", set.name());
    }
    same(&tf::sierpinski_triangle(9).unwrap());
    same(&tf::sierpinski_carpet(5).unwrap());
    same(&tf::koch_curve(7).unwrap());
    same(&tf::filled_square::<DVec2>(7).unwrap());
    same(&tf::menger_sponge(4).unwrap());
}

#[test]
fn the_coordinate_frame_sees_the_boundary_of_a_turned_square() {
    // The bias the minimal-box frame removes: along the coordinate axes a square turned by
    // 30° reads well below 2, because its four straight edges cross an oblique grid through
    // ~4L/ℓ extra boxes.
    let square = tf::filled_square::<DVec2>(8).unwrap();
    let turned = square.moved(&RigidMotion::new(
        tf::Rotation::about_z(core::f64::consts::FRAC_PI_6),
        DVec2::new(3.0, -2.0),
    ));
    let axes = BoxCounting::default()
        .frame(GridFrame::Axes)
        .estimate(&turned)
        .unwrap()
        .dimension();
    let minimal = BoxCounting::default()
        .estimate(&turned)
        .unwrap()
        .dimension();
    eprintln!("square turned by 30°: coordinate frame {axes:.4}, minimal box {minimal:.4}");
    assert!(2.0 - axes > 0.04, "coordinate frame {axes}");
    assert!((minimal - 2.0).abs() < 0.02, "minimal box {minimal}");
}

/// Every estimator on a set translated 10^6 and 10^9 set sizes from the origin, and on a
/// turned copy there, against the set at the origin: the bound of 0.02. At 10^9 the
/// coordinates keep 2·10^−7 of the set size, 1/250 of the triangle's spacing at depth 10;
/// the estimators work relative to the set's own corner, seed and centres.
#[test]
fn far_from_the_origin_every_estimator_reads_the_same() {
    fn far<V: Vector>(
        set: &TestFractal<V>,
        (boxes, pairs): (BoxCounting, Correlation),
        gyration: Gyration,
        grow: bool,
    ) {
        let order = |s: &TestFractal<V>| {
            if grow {
                s.grown_from_centre()
            } else {
                s.clone()
            }
        };
        let read = |s: &TestFractal<V>| {
            [
                boxes.estimate(s).unwrap().dimension(),
                Sandbox::default().estimate(s).unwrap().dimension(),
                pairs.estimate(s).unwrap().dimension(),
                gyration.estimate(&order(s)).unwrap().dimension(),
            ]
        };
        let base = read(set);
        let names = ["box counting", "sandbox", "correlation", "gyration"];
        for offset in [1e6, 1e9] {
            let shift = V::from_fn(|a| offset * [1.0, 0.6, 0.3][a]);
            let moved = set.moved(&RigidMotion::new(tf::Rotation::identity(), shift));
            for ((name, b), d) in names.iter().zip(base).zip(read(&moved)) {
                eprintln!(
                    "{:20} {name:12} at {offset:.0e}: {b:.5} -> {d:.5} ({:+.1e})",
                    set.name(),
                    d - b
                );
                assert!(
                    (d - b).abs() < SHIFT,
                    "{} by {name} at {offset:e}: {b} -> {d}",
                    set.name()
                );
            }
            // Turned as well: box counting's frame turns with the set.
            let turned = set.moved(&RigidMotion::new(
                tf::Rotation::random(&mut rng::stream(18, 0)),
                shift,
            ));
            let d = boxes.estimate(&turned).unwrap().dimension();
            eprintln!(
                "{:20} box counting turned at {offset:.0e}: {:.5} -> {d:.5}",
                set.name(),
                base[0]
            );
            assert!(
                (d - base[0]).abs() < SHIFT,
                "{}: turned at {offset:e}: {d}",
                set.name()
            );
        }
    }
    far(
        &tf::sierpinski_triangle(10).unwrap(),
        (BoxCounting::default(), Correlation::default()),
        Gyration::default(),
        true,
    );
    // The 3D dust with its commensurate box sides and radii and growth by generations of 8
    // copies.
    far(
        &tf::cantor_dust::<DVec3>(5).unwrap(),
        (
            BoxCounting::default().self_similar(1.0 / 3.0, 4).unwrap(),
            Correlation::default().self_similar(1.0 / 3.0, 4).unwrap(),
        ),
        Gyration::default().generations(8).unwrap(),
        false,
    );
}
