//! Box counts against counts known by construction, the automatic range against its
//! cut-offs, and bad input against named errors.

use glam::{DVec2, DVec3};
use granular_core::{PointCloud, PointSet};
use granular_fractal::test_fractals as tf;
use granular_fractal::{
    BoxCounting, Correlation, Cutoff, Ensemble, Estimator, FitRange, FractalError, Gyration,
    Occupant, Sandbox, Scales,
};
use proptest::prelude::*;

#[test]
fn aligned_grids_count_exactly() {
    // A filled 2^6 × 2^6 lattice square of side 1: m² boxes of side 1/m for every m ≤ 64
    // (every box holds a lattice point); the grid is aligned with the body box [0, 1]².
    let square = tf::filled_square::<DVec2>(6).unwrap();
    let boxes = BoxCounting::default();
    for m in [1u32, 2, 3, 5, 7, 16, 30, 64] {
        let n = boxes.count(&square, 1.0 / f64::from(m)).unwrap();
        assert!((n - f64::from(m * m)).abs() < 0.5, "m = {m}: {n}");
    }
    // Sierpinski carpet of depth 5: 8^j boxes of side 3^-j (one per sub-square).
    let carpet = tf::sierpinski_carpet(5).unwrap();
    for j in 1..=5 {
        let n = boxes.count(&carpet, 3f64.powi(-j)).unwrap();
        assert!((n - 8f64.powi(j)).abs() < 0.5, "j = {j}: {n}");
    }
    // Menger sponge of depth 3: 20^j boxes of side 3^-j.
    let sponge = tf::menger_sponge(3).unwrap();
    for j in 1..=3 {
        let n = boxes.count(&sponge, 3f64.powi(-j)).unwrap();
        assert!((n - 20f64.powi(j)).abs() < 0.5, "j = {j}: {n}");
    }
}

#[test]
fn balls_occupy_the_boxes_they_overlap() {
    // Two discs of radius 1/4 at (1, 1) and (3, 1): the grid starts at the corner
    // (0.75, 0.75) of the box holding them.
    let two = PointCloud::new(vec![DVec2::new(1.0, 1.0), DVec2::new(3.0, 1.0)]);
    let b = BoxCounting::default()
        .offsets(1)
        .unwrap()
        .occupant(Occupant::Balls(0.25))
        .unwrap();
    // Boxes of side 1/2: each disc fills exactly one box and only touches the next one,
    // which does not count.
    assert!((b.count(&two, 0.5).unwrap() - 2.0).abs() < 1e-9);
    // Boxes of side 1/5: each disc spans 3 × 3 boxes, and reaches even the corner ones
    // (their nearest corner is 0.15·√2 = 0.21 < 0.25 from the centre): 18 boxes.
    assert!((b.count(&two, 0.2).unwrap() - 18.0).abs() < 1e-9);
    // As points they occupy one box each.
    let points = BoxCounting::default().offsets(1).unwrap();
    assert!((points.count(&two, 0.2).unwrap() - 2.0).abs() < 1e-9);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the cut-offs asked for, the automatic range (plain or log-periodic) stays
    /// between the lower cut-off and the set size, and the fitted points lie inside it.
    #[test]
    fn automatic_range_stays_within_the_cutoffs(
        lower in 1.0f64..8.0, upper in 0.05f64..1.0, count in 3usize..40, which in 0usize..3,
        per_period in 0usize..6,
    ) {
        let set = tf::sierpinski_triangle(7).unwrap();
        let size = 1.0;
        let mut scales = Scales::new(Cutoff::ParticleSizes(lower), Cutoff::SetFraction(upper), count).unwrap();
        let mut fit = FitRange::auto(0.3).unwrap();
        // Box counting and sandbox also at scales commensurate with the triangle's ratio 1/2,
        // 1 to 5 per period, with the log-periodic automatic range.
        if per_period > 0 && which < 2 {
            scales = scales.per_period(0.5, per_period).unwrap();
            fit = fit.log_periodic(0.5).unwrap();
        }
        let result = match which {
            0 => BoxCounting::default().scales(scales).fit(fit).estimate(&set),
            1 => Sandbox::default().scales(scales).fit(fit).estimate(&set),
            _ => Gyration::default().scales(scales).fit(fit).estimate(&set.grown_from_centre()),
        };
        let lower_cutoff = lower * set.spacing();
        // Cut-offs at least 16 spacings apart leave 3 or more scales over a factor 4 and the
        // triangle's local slopes stay within 0.3 of the fit: box counting and the sandbox
        // must then find a range. Otherwise the only admissible failures are the named
        // ones for too few scales, centres or periods, or no range.
        let wide = upper / lower_cutoff >= 16.0 && count >= 8 && per_period == 0 && which < 2;
        let e = match result {
            Ok(e) => e,
            Err(err) => {
                prop_assert!(!wide, "cut-offs {lower_cutoff} to {upper}: {err}");
                prop_assert!(
                    matches!(
                        err,
                        FractalError::TooFewScales { .. }
                            | FractalError::NoScalingRange { .. }
                            | FractalError::NoWholePeriods { .. }
                            | FractalError::TooFewCentres { .. }
                    ),
                    "unexpected error {err}"
                );
                return Ok(());
            }
        };
        // Box sizes are divisors of the set size, taken to 10⁻⁹ of the cut-offs so that
        // roundoff in the size does not decide whether a scale is measured.
        let (lo, hi) = e.range();
        let slack = 1e-9;
        prop_assert!(lo >= lower_cutoff * (1.0 - slack), "{lo} below {lower_cutoff}");
        prop_assert!(hi <= size * (1.0 + slack) && hi <= e.cutoffs().1 * (1.0 + slack));
        prop_assert!(e.points().iter().all(|p| p.scale >= lower_cutoff * (1.0 - slack)));
        prop_assert!(e.fitted_points().len() >= 3);
        // The stated error includes the spread over the family of fit ranges.
        prop_assert!(e.total_error() >= e.systematic_error() && e.systematic_error() >= 0.0);
    }
}

#[test]
fn a_fixed_range_fits_only_its_scales() {
    let set = tf::sierpinski_triangle(9).unwrap();
    let e = BoxCounting::default()
        .fit(FitRange::between(0.01, 0.1).unwrap())
        .estimate(&set)
        .unwrap();
    assert!(
        e.fitted_points()
            .iter()
            .all(|p| (0.01..=0.1).contains(&p.scale))
    );
    assert!(e.fitted().len() < e.points().len());
}

#[test]
fn bad_input_is_named() {
    let boxes = BoxCounting::default();
    let empty: Vec<DVec2> = Vec::new();
    assert_eq!(boxes.estimate(&empty), Err(FractalError::EmptySet));
    assert!(matches!(
        boxes.estimate(&vec![DVec2::ONE]),
        Err(FractalError::TooFewPoints { got: 1, .. })
    ));
    let same = vec![DVec3::new(1.0, 2.0, 3.0); 10];
    let msg = Sandbox::default().estimate(&same).unwrap_err().to_string();
    assert!(msg.contains("coincide") && msg.contains("10"), "{msg}");
    let mut nan = tf::line::<DVec2>(6).unwrap().into_cloud().into_positions();
    nan[17].y = f64::NAN;
    assert!(matches!(
        Correlation::default().estimate(&nan),
        Err(FractalError::NonFinitePoint { index: 17, .. })
    ));
    // Four points: the lower cut-off (4 spacings) is above a quarter of the set size.
    let few = vec![
        DVec2::ZERO,
        DVec2::X,
        DVec2::new(2.0, 0.0),
        DVec2::new(3.0, 0.0),
    ];
    let err = boxes.estimate(&few).unwrap_err();
    assert!(matches!(err, FractalError::TooFewScales { .. }), "{err}");
    assert!(err.to_string().contains("scale"));
    assert!(matches!(
        FitRange::between(2.0, 1.0),
        Err(FractalError::EmptyRange { lower, upper, .. }) if lower > upper
    ));
    assert!(Scales::new(Cutoff::Length(5.0), Cutoff::Length(5.0), 10).is_err());
    assert!(Scales::new(Cutoff::ParticleSizes(2.0), Cutoff::SetFraction(0.5), 2).is_err());
    assert!(BoxCounting::default().offsets(0).is_err());
    assert!(
        BoxCounting::default()
            .occupant(Occupant::Balls(-1.0))
            .is_err()
    );
    assert!(Sandbox::default().centres(1).is_err());
    let bad_radii = PointCloud::new(vec![DVec2::ZERO, DVec2::X]).with_radius(f64::NAN);
    assert!(matches!(
        boxes.estimate(&bad_radii),
        Err(FractalError::BadRadius { .. })
    ));
    assert!(matches!(
        Ensemble::from_dimensions([1.5]),
        Err(FractalError::EnsembleTooSmall { got: 1 })
    ));
    assert!(PointSet::len(&few) == 4);
    // Log-periodic settings: a ratio outside (0, 1), no or too many scales per period, box
    // sides L/m for a ratio whose inverse is not an integer, too narrow a range for two
    // whole periods.
    for ratio in [0.0, 1.0, 1.5, f64::NAN] {
        assert!(FitRange::ALL.log_periodic(ratio).is_err(), "ratio {ratio}");
        assert!(boxes.self_similar(ratio, 4).is_err(), "ratio {ratio}");
    }
    assert!(boxes.self_similar(0.5, 0).is_err());
    assert!(boxes.self_similar(0.5, 65).is_err());
    let koch = tf::koch_curve(6).unwrap();
    let msg = boxes
        .self_similar(0.4, 4)
        .unwrap()
        .estimate(&koch)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("0.4") && msg.contains("2.5"), "{msg}");
    // Sides L/m for m in [10, 40]: 12, 15, 21, 27, 36, one period and a point.
    let narrow = Scales::new(Cutoff::ParticleSizes(6.0), Cutoff::SetFraction(0.1), 24)
        .and_then(|s| s.per_period(1.0 / 3.0, 4))
        .unwrap();
    let err = boxes
        .self_similar(1.0 / 3.0, 4)
        .unwrap()
        .scales(narrow)
        .estimate(&tf::sierpinski_carpet(5).unwrap())
        .unwrap_err();
    assert!(matches!(err, FractalError::NoWholePeriods { .. }), "{err}");
}

#[test]
fn ensemble_of_random_dusts_brackets_the_exact_dimension() {
    // Eight random Cantor dusts keeping 4 of 9 cells: D = ln 4/ln 3 exactly for each; the
    // ensemble mean must agree within 3 standard errors (plus the 0.01 bias of a single
    // set's fit, see docs/validation.md).
    let sets: Vec<_> = (0..8)
        .map(|s| tf::random_cantor_dust::<DVec2>(7, 4, 100 + s).unwrap())
        .collect();
    let e = Ensemble::measure(&Sandbox::default(), &sets).unwrap();
    let exact = 4f64.ln() / 3f64.ln();
    eprintln!(
        "random Cantor dust ensemble: {:.4} ± {:.4} (σ {:.4}), exact {exact:.5}",
        e.mean(),
        e.standard_error(),
        e.std_dev()
    );
    assert!((e.mean() - exact).abs() < 3.0 * e.standard_error() + 0.01);
    assert!(e.std_dev() > 0.0);
}
