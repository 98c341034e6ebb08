//! The full matrix of estimator × test fractal against the exact similarity dimensions of
//! REFERENCES §6, on sets of at least 10^5 points: ±0.03 on the fractals, ±0.02 on the
//! line, filled square and filled cube (which catch boundary counting and misaligned grids).
//!
//! Every cell uses the estimator's defaults except where a physically argued setting is
//! named (docs/validation.md gives both where they differ):
//! - box counting on the 3D Cantor dust: box sides commensurate with its similarity ratio
//!   1/3 and the log-periodic fit ([`log_periodic`]); with the defaults' divisor sizes the
//!   counts jump by up to 8× between neighbouring sizes and no scaling range exists;
//! - gyration needs a growth order. Most sets grow outward from a central seed
//!   (`grown_from_centre`); the dusts and the sponge do not (their mass around that seed
//!   jumps at the sizes of the gaps and tunnels next to it), but every test fractal in its
//!   construction order is a hierarchical (cluster–cluster) growth, read at completed
//!   generations ([`Gyration::generations`]);
//! - the sandbox and the correlation function on the Menger sponge: depth 6 and an upper
//!   cut-off of L/12, see [`menger_sponge_ball_methods`].

use glam::{DVec2, DVec3};
use granular_core::{PointSet, Vector};
use granular_fractal::test_fractals::{self as tf, TestFractal};
use granular_fractal::{
    BoxCounting, Correlation, Cutoff, Estimate, Estimator, FractalError, Gyration, Sandbox, Scales,
};

/// Issue 8's tolerance on the fractals.
const FRACTAL: f64 = 0.03;
/// Issue 8's tolerance on the line and the filled square (and here the filled cube).
const COMPACT: f64 = 0.02;

/// How the radius of gyration is read.
#[derive(Clone, Copy)]
enum Growth {
    /// Outward from the point nearest the centre, as an aggregate grows from a seed.
    FromCentre,
    /// The construction order read at completed generations of this many copies.
    Generations(usize),
}

/// Box counting at sides L/(q·b^j), b = 1/`ratio`, four phases per period, between the
/// defaults' cut-offs, fitted with one intercept per phase over whole periods.
fn log_periodic(ratio: f64) -> BoxCounting {
    BoxCounting::default().self_similar(ratio, 4).unwrap()
}

fn assert_within<V: Vector>(
    set: &TestFractal<V>,
    how: &str,
    result: Result<Estimate, FractalError>,
    tolerance: f64,
) {
    let exact = set.dimension();
    let e = result.unwrap_or_else(|err| panic!("{} by {how}: {err}", set.name()));
    let error = e.dimension() - exact;
    eprintln!(
        "{:20} depth {:2} {:28} exact {exact:.5} measured {e}  error {error:+.4}",
        set.name(),
        set.depth(),
        how
    );
    assert!(
        error.abs() <= tolerance,
        "{} by {how}: {e}, exact {exact}",
        set.name()
    );
}

/// Box counting, sandbox and correlation with their defaults, and gyration in `growth`.
fn defaults<V: Vector>(set: &TestFractal<V>, growth: Growth, tolerance: f64) {
    measure(
        set,
        ("box counting", BoxCounting::default()),
        growth,
        tolerance,
    );
}

/// `boxes`, the sandbox and correlation with their defaults, and gyration in `growth`.
fn measure<V: Vector>(
    set: &TestFractal<V>,
    (how, boxes): (&str, BoxCounting),
    growth: Growth,
    tolerance: f64,
) {
    assert!(
        set.len() >= 100_000,
        "{} has {} points",
        set.name(),
        set.len()
    );
    assert_within(set, how, boxes.estimate(set), tolerance);
    assert_within(set, "sandbox", Sandbox::default().estimate(set), tolerance);
    assert_within(
        set,
        "correlation",
        Correlation::default().estimate(set),
        tolerance,
    );
    gyration(set, growth, tolerance);
}

fn gyration<V: Vector>(set: &TestFractal<V>, growth: Growth, tolerance: f64) {
    match growth {
        Growth::FromCentre => assert_within(
            set,
            "gyration from the centre",
            Gyration::default().estimate(&set.grown_from_centre()),
            tolerance,
        ),
        Growth::Generations(copies) => assert_within(
            set,
            "gyration at generations",
            Gyration::default()
                .generations(copies)
                .and_then(|g| g.estimate(set)),
            tolerance,
        ),
    }
}

#[test]
fn sierpinski_triangle() {
    let triangle = tf::sierpinski_triangle(11).unwrap();
    defaults(&triangle, Growth::FromCentre, FRACTAL);
}

#[test]
fn sierpinski_carpet() {
    defaults(
        &tf::sierpinski_carpet(6).unwrap(),
        Growth::FromCentre,
        FRACTAL,
    );
}

#[test]
fn koch_curve() {
    defaults(&tf::koch_curve(9).unwrap(), Growth::FromCentre, FRACTAL);
}

#[test]
fn vicsek_2d_and_3d() {
    defaults(
        &tf::vicsek::<DVec2>(8).unwrap(),
        Growth::FromCentre,
        FRACTAL,
    );
    // In 3D the minimal box of the cross is oblique to its arms; a grid along the arms (the
    // coordinate frame) reads 1.74 at depth 6 and 1.69 at depth 7 (docs/validation.md).
    defaults(
        &tf::vicsek::<DVec3>(6).unwrap(),
        Growth::FromCentre,
        FRACTAL,
    );
}

#[test]
fn cantor_set() {
    defaults(
        &tf::cantor_set::<DVec2>(17).unwrap(),
        Growth::FromCentre,
        FRACTAL,
    );
}

#[test]
fn cantor_dust_2d_and_random_dust() {
    // Grown from the centre the dusts read 1.15 and 1.09: the central seed sits at a corner
    // of the largest gap. Their construction is a growth by generations of 4 copies.
    defaults(
        &tf::cantor_dust::<DVec2>(9).unwrap(),
        Growth::Generations(4),
        FRACTAL,
    );
    defaults(
        &tf::random_cantor_dust::<DVec2>(9, 4, 1).unwrap(),
        Growth::Generations(4),
        FRACTAL,
    );
}

#[test]
fn cantor_dust_3d() {
    let dust = tf::cantor_dust::<DVec3>(6).unwrap();
    // The defaults' sizes L/m, m nearest a geometric series, find no scaling range: a copy of
    // side 3^−j straddles up to 2³ boxes of a non-commensurate grid, so N(ℓ) jumps between
    // neighbouring sizes (64 boxes at L/9, 512 at L/11, 216 at L/7). Sides L/(q·3^j) repeat
    // the set's own alignment in every copy, and one intercept per phase takes out the rest.
    assert!(BoxCounting::default().estimate(&dust).is_err());
    measure(
        &dust,
        ("box counting, log-periodic", log_periodic(1.0 / 3.0)),
        Growth::Generations(8),
        FRACTAL,
    );
}

/// Box counting with its defaults and gyration at generations on the sponge at depth 4; the
/// ball methods need more, see [`menger_sponge_ball_methods`].
#[test]
fn menger_sponge() {
    let sponge = tf::menger_sponge(4).unwrap();
    assert!(sponge.len() >= 100_000);
    assert_within(
        &sponge,
        "box counting",
        BoxCounting::default().estimate(&sponge),
        FRACTAL,
    );
    gyration(&sponge, Growth::Generations(20), FRACTAL);
}

/// The sandbox and the correlation function on the sponge read low: its copies touch along
/// whole carpet faces, so a ball near a face reaches into both copies, and this contact term
/// takes ln(1 − X/C)/ln 3 off the local slope with X/C ~ R^(D − D_c), D − D_c = 0.83
/// (docs/theory.md, "Ball methods: contact between copies"): it is small only well below the
/// set size. With the defaults (4 particle sizes to L/4) the two read −0.10 and −0.09 at
/// depth 4, −0.05 and −0.06 at depth 5 and −0.033 and −0.030 at depth 6; the setting asserted
/// here keeps the defaults' lower cut-off and 24 radii and stops at L/12, below the size of the
/// second-level copies, at depth 6 (6.4·10^7 points, 1.5 GB): −0.018 and −0.012 measured.
#[test]
fn menger_sponge_ball_methods() {
    let sponge = tf::menger_sponge(6).unwrap();
    let radii = Scales::new(
        Cutoff::ParticleSizes(4.0),
        Cutoff::SetFraction(1.0 / 12.0),
        24,
    )
    .unwrap();
    assert_within(
        &sponge,
        "sandbox to L/12",
        Sandbox::default().scales(radii).estimate(&sponge),
        FRACTAL,
    );
    assert_within(
        &sponge,
        "correlation to L/12",
        Correlation::default().scales(radii).estimate(&sponge),
        FRACTAL,
    );
}

#[test]
fn line_square_and_cube() {
    defaults(&tf::line::<DVec2>(17).unwrap(), Growth::FromCentre, COMPACT);
    defaults(&tf::line::<DVec3>(17).unwrap(), Growth::FromCentre, COMPACT);
    defaults(
        &tf::filled_square::<DVec2>(9).unwrap(),
        Growth::FromCentre,
        COMPACT,
    );
    defaults(&tf::filled_cube(6).unwrap(), Growth::FromCentre, COMPACT);
}

/// Box sides L/(q·b^j) lay every copy of level j on the grid the whole set sees at L/q, so
/// N(L/(q·b^j)) = maps^j·N(L/q) for every offset, down to the depth of the construction:
/// with one intercept per phase the fit reads the similarity dimension to the finite depth's
/// error, 10⁻³ here (docs/theory.md, "Log-periodic oscillations").
#[test]
fn commensurate_box_counting_is_exact_on_aligned_sets() {
    fn exact<V: Vector>(set: &TestFractal<V>, ratio: f64) {
        assert_within(
            set,
            "box counting, log-periodic",
            log_periodic(ratio).estimate(set),
            1e-3,
        );
    }
    exact(&tf::sierpinski_carpet(5).unwrap(), 1.0 / 3.0);
    exact(&tf::cantor_dust::<DVec2>(8).unwrap(), 1.0 / 3.0);
    exact(&tf::menger_sponge(4).unwrap(), 1.0 / 3.0);
    exact(&tf::cantor_set::<DVec2>(14).unwrap(), 1.0 / 3.0);
    exact(&tf::filled_square::<DVec2>(8).unwrap(), 0.5);
}
