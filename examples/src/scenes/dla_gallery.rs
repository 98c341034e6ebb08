//! The gallery of random-walk growth: off-lattice and square-lattice DLA, a low sticking
//! probability, deposition on a line, and the dielectric breakdown model with η = 0, 1, 2,
//! each drawn coloured by growth order and its fractal dimension measured against the
//! literature.
//!
//! Every radial aggregate is measured twice: by box counting (occupied boxes N(ℓ) ~ ℓ^−D,
//! grids laid in the aggregate's minimal bounding box, 8 offsets) and by its radius of
//! gyration over growth order (N ~ R_g^D). A deposit on a line has no centre and its R_g
//! grows with its height, not as N^{1/D}; there the second measure is the density profile
//! of the deposit, ρ(h) ∝ h^{D−2} below the active zone (Meakin 1983), besides box counting
//! at scales below the substrate's width. The physics, the references and the measured
//! values are in `docs/scenes/dla_gallery.md`.

use std::fmt::Write as _;
use std::path::Path;

use granular::aggregation::{
    Cluster, DielectricBreakdown, Geometry, Growth, LatticeDla, OffLattice,
};
use granular::fractal::{
    BoxCounting, Cutoff, Estimate, Estimator, FitRange, FractalError, Gyration, Scales,
};
use granular::prelude::*;

use crate::report::snake_key;
use crate::svg::viridis;
use crate::{Report, png::Image};

/// Options of the gallery: the size of each aggregate.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Particles of the off-lattice aggregates (DLA, low sticking, deposit).
    #[arg(long, default_value_t = Options::default().particles)]
    pub particles: usize,
    /// Sites of the square-lattice DLA cluster.
    #[arg(long, default_value_t = Options::default().lattice_sites)]
    pub lattice_sites: usize,
    /// Sticking probability of the low-sticking aggregate (rebound one radius).
    #[arg(long, default_value_t = Options::default().sticking)]
    pub sticking: f64,
    /// Sites of the η = 0 (Eden) aggregate.
    #[arg(long, default_value_t = Options::default().eden_sites)]
    pub eden_sites: usize,
    /// Sites of the η = 1 dielectric breakdown aggregate.
    #[arg(long, default_value_t = Options::default().dbm1_sites)]
    pub dbm1_sites: usize,
    /// Sites of the η = 2 dielectric breakdown aggregate.
    #[arg(long, default_value_t = Options::default().dbm2_sites)]
    pub dbm2_sites: usize,
    /// Random seed.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
}

impl Default for Options {
    /// 3·10⁵ off-lattice particles, 10⁵ lattice and Eden sites, p = 0.1, 2000 sites at
    /// η = 1 and 1000 at η = 2 (the Laplace solve after every site makes the DBM cost grow
    /// as about N²).
    fn default() -> Self {
        Self {
            particles: 300_000,
            lattice_sites: 100_000,
            sticking: 0.1,
            eden_sites: 100_000,
            dbm1_sites: 2_000,
            dbm2_sites: 1_000,
            seed: 1,
        }
    }
}

impl Options {
    /// A short version for the tour: 10⁴ particles and sites, 400 sites of each DBM.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            particles: 10_000,
            lattice_sites: 10_000,
            eden_sites: 10_000,
            dbm1_sites: 400,
            dbm2_sites: 400,
            ..Self::default()
        }
    }
}

/// One aggregate of the gallery.
#[derive(Debug, Clone, Copy)]
enum Model {
    OffLattice,
    Lattice,
    Sticking,
    Substrate,
    /// Dielectric breakdown with this (integer) η.
    Dbm(u8),
}

/// What the literature says of a model's dimension.
#[derive(Debug, Clone, Copy)]
struct Reference {
    value: f64,
    text: &'static str,
}

impl Model {
    const ALL: [Self; 7] = [
        Self::OffLattice,
        Self::Lattice,
        Self::Sticking,
        Self::Substrate,
        Self::Dbm(0),
        Self::Dbm(1),
        Self::Dbm(2),
    ];

    /// The file and report name.
    fn key(self) -> String {
        match self {
            Self::OffLattice => "off_lattice".into(),
            Self::Lattice => "lattice".into(),
            Self::Sticking => "sticking".into(),
            Self::Substrate => "substrate".into(),
            Self::Dbm(eta) => format!("dbm_eta{eta}"),
        }
    }

    fn reference(self, o: &Options) -> Reference {
        match self {
            Self::OffLattice => Reference {
                value: 1.71,
                text: "1.71 (Tolman & Meakin 1989: 1.715 ± 0.004; 1.66–1.67 effective below 10⁶)",
            },
            Self::Lattice => Reference {
                value: 1.71,
                text: "1.71 while the arms do not yet follow the axes (below ~10⁵ sites)",
            },
            Self::Sticking => Reference {
                value: 1.71,
                text: if o.sticking < 1.0 {
                    "above 1.71 while R_g is not ≫ a(1 − p)/p, → 1.71 (Meakin 1983)"
                } else {
                    "1.71 (p = 1 is DLA)"
                },
            },
            Self::Substrate => Reference {
                value: 1.71,
                text: "1.71 below the width (Meakin 1983); ρ(h) ∝ h^(D − 2)",
            },
            Self::Dbm(0) => Reference {
                value: 2.0,
                text: "2 (η = 0 is Eden growth: compact)",
            },
            Self::Dbm(1) => Reference {
                value: 1.71,
                text: "≈ 1.7 (Niemeyer, Pietronero & Wiesmann 1984; η = 1 is DLA's growth law)",
            },
            Self::Dbm(_) => Reference {
                value: 1.45,
                text: "1.4–1.5 at η = 2 (D falls from 2 at η = 0 towards 1 beyond η ≈ 4)",
            },
        }
    }

    fn grow(self, o: &Options) -> Result<Cluster<DVec2>, Box<dyn std::error::Error>> {
        let radius = 1.0;
        let seed = o.seed;
        Ok(match self {
            Self::OffLattice => OffLattice::<DVec2>::new(o.particles, radius)?
                .seed(seed)
                .grow()?,
            Self::Lattice => LatticeDla::<DVec2>::new(o.lattice_sites)?
                .seed(seed)
                .grow()?,
            // A rejected walker restarts one radius out: the absorbing boundary becomes a
            // partially absorbing one with length a(1 − p)/p.
            Self::Sticking => OffLattice::<DVec2>::new(o.particles, radius)?
                .sticking(o.sticking)?
                .rebound(radius)?
                .seed(seed)
                .grow()?,
            // A period of 10√N radii leaves a deposit about as tall as it is wide.
            Self::Substrate => OffLattice::<DVec2>::new(o.particles, radius)?
                .substrate((10.0 * (o.particles as f64).sqrt()).round().max(32.0))?
                .seed(seed)
                .grow()?,
            Self::Dbm(eta) => {
                let sites = match eta {
                    0 => o.eden_sites,
                    1 => o.dbm1_sites,
                    _ => o.dbm2_sites,
                };
                DielectricBreakdown::new(sites, f64::from(eta))?
                    .seed(seed)
                    .grow()?
            }
        })
    }

    fn title(self) -> String {
        match self {
            Self::OffLattice => "off-lattice DLA".into(),
            Self::Lattice => "square-lattice DLA".into(),
            Self::Sticking => "off-lattice DLA, low sticking".into(),
            Self::Substrate => "off-lattice deposition on a line".into(),
            Self::Dbm(eta) => format!("dielectric breakdown, eta = {eta}"),
        }
    }
}

/// A measured dimension: the method, the estimate and its fitted range.
#[derive(Debug, Clone)]
struct Measured {
    method: String,
    dimension: f64,
    error: f64,
    range: (f64, f64),
}

impl Measured {
    fn from_estimate(method: String, e: &Estimate) -> Self {
        Self {
            method,
            dimension: e.dimension(),
            error: e.total_error(),
            range: e.range(),
        }
    }

    fn text(&self) -> String {
        format!(
            "{:.3} ± {:.3} over [{:.3}, {:.4}]",
            self.dimension, self.error, self.range.0, self.range.1
        )
    }
}

/// Grows every aggregate, writes one PNG each and `dimensions.csv` into `out`, returns the
/// table of dimensions.
///
/// # Errors
/// An invalid size or sticking probability (named by the growth model) or a file that
/// cannot be written. An aggregate too small to fit is reported as not measured.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let mut report = Report::new();
    let mut csv =
        String::from("model,particles,method,dimension,error,range_lower,range_upper,reference\n");
    report.line(
        "gallery",
        "2D random-walk growth, lengths in particle radii (lattice: sites)",
    );
    for model in Model::ALL {
        let cluster = model.grow(options)?;
        let key = model.key();
        picture(&cluster).write(&out.join(format!("{key}.png")))?;
        let reference = model.reference(options);
        report
            .line(&key, model.title())
            .line(&format!("{key}_particles"), cluster.len())
            .num(&format!("{key}_seconds"), cluster.stats().seconds, 3);
        // An aggregate too small for any fit is reported as such; the others still are.
        let measured = measure(&cluster).unwrap_or_else(|e| {
            report.line(&format!("{key}_d"), format!("not measured: {e}"));
            Vec::new()
        });
        for m in &measured {
            report
                .line(&format!("{key}_d_{}", snake_key(&m.method)), m.text())
                .num(
                    &format!("{key}_d_{}_minus_reference", snake_key(&m.method)),
                    m.dimension - reference.value,
                    2,
                );
            let _ = writeln!(
                csv,
                "{key},{},{},{},{},{},{},{}",
                cluster.len(),
                m.method,
                m.dimension,
                m.error,
                m.range.0,
                m.range.1,
                reference.value
            );
        }
        report.line(&format!("{key}_literature"), reference.text);
    }
    std::fs::write(out.join("dimensions.csv"), csv)?;
    report.line("output", out.display());
    Ok(report)
}

/// Box counting and, about a seed, the radius of gyration over growth order; on a substrate
/// box counting below the width and the density profile.
fn measure(c: &Cluster<DVec2>) -> Result<Vec<Measured>, Box<dyn std::error::Error>> {
    // The particle size is the nearest-neighbour distance: 2 radii off the lattice, one site
    // on it. DLA's local slopes still creep up over the first decade of scales (see the
    // fractal crate's DLA test), so large aggregates start at 8 particle sizes; the small
    // DBM aggregates, a hundred sites across, at 2.
    let size = extent_over_spacing(c);
    let lower = if size > 500.0 { 8.0 } else { 2.0 };
    match c.geometry() {
        Geometry::Radial => {
            let scales = Scales::new(Cutoff::ParticleSizes(lower), Cutoff::SetFraction(0.3), 20)?;
            Ok(vec![
                fitted("box counting", |f| {
                    BoxCounting::default().scales(scales).fit(f).estimate(c)
                })?,
                fitted("radius of gyration", |f| {
                    Gyration::default().fit(f).estimate(c)
                })?,
            ])
        }
        Geometry::Substrate { width } => {
            let height = c.extent();
            let upper = 0.25 * width.min(height);
            let scales = Scales::new(Cutoff::ParticleSizes(lower), Cutoff::Length(upper), 20)?;
            Ok(vec![
                fitted("box counting", |f| {
                    BoxCounting::default().scales(scales).fit(f).estimate(c)
                })?,
                density_profile(
                    c.positions(),
                    c.origin().y,
                    c.particle_radius(),
                    width,
                    height,
                )?,
            ])
        }
    }
}

/// The estimate over the automatic range (local slopes within ±0.15 over at least three
/// scales); a small aggregate whose slopes never settle that well is fitted over all its
/// measured scales, and the method's name says so.
fn fitted(
    method: &str,
    estimate: impl Fn(FitRange) -> Result<Estimate, FractalError>,
) -> Result<Measured, FractalError> {
    match estimate(FitRange::auto(0.15)?) {
        Ok(e) => Ok(Measured::from_estimate(method.to_string(), &e)),
        Err(_) => estimate(FitRange::between(f64::MIN_POSITIVE, f64::MAX)?)
            .map(|e| Measured::from_estimate(format!("{method} (all scales)"), &e)),
    }
}

/// The aggregate's span in nearest-neighbour spacings (2 radii).
fn extent_over_spacing(c: &Cluster<DVec2>) -> f64 {
    c.extent() / (2.0 * c.particle_radius())
}

/// D from the density against height of a deposit on the line y = `base` (particles of
/// radius `a`, period `width`, `height` tall), ρ(h) ∝ h^{D−2}: particles counted in 16
/// logarithmic height bins from 16 radii to a third of the deposit's height (below the
/// active zone, where growth has stopped screening), least squares of ln ρ against ln h.
fn density_profile(
    positions: &[DVec2],
    base: f64,
    a: f64,
    width: f64,
    height: f64,
) -> Result<Measured, Box<dyn std::error::Error>> {
    let (lo, hi) = (16.0 * a, height / 3.0);
    if hi <= 2.0 * lo {
        return Err(format!("deposit of height {height} too low for a density profile").into());
    }
    let bins = 16;
    let edge = |k: usize| lo * (hi / lo).powf(k as f64 / bins as f64);
    let mut counts = vec![0.0; bins];
    for p in positions {
        let h = p.y - base;
        if (lo..hi).contains(&h) {
            let k = ((h / lo).ln() / (hi / lo).ln() * bins as f64) as usize;
            counts[k.min(bins - 1)] += 1.0;
        }
    }
    let points: Vec<(f64, f64)> = (0..bins)
        .filter(|&k| counts[k] > 0.0)
        .map(|k| {
            let (h0, h1) = (edge(k), edge(k + 1));
            (
                (h0 * h1).sqrt().ln(),
                (counts[k] / (width * (h1 - h0))).ln(),
            )
        })
        .collect();
    let m = points.len() as f64;
    if m < 4.0 {
        return Err("too few occupied height bins for a density profile".into());
    }
    let (xm, ym) = (
        points.iter().map(|p| p.0).sum::<f64>() / m,
        points.iter().map(|p| p.1).sum::<f64>() / m,
    );
    let sxx: f64 = points.iter().map(|p| (p.0 - xm).powi(2)).sum();
    let slope = points.iter().map(|p| (p.0 - xm) * (p.1 - ym)).sum::<f64>() / sxx;
    let residual: f64 = points
        .iter()
        .map(|p| (p.1 - ym - slope * (p.0 - xm)).powi(2))
        .sum();
    Ok(Measured {
        method: "density profile".into(),
        dimension: 2.0 + slope,
        error: (residual / (m - 2.0) / sxx).sqrt(),
        range: (lo, hi),
    })
}

/// The aggregate drawn coloured by growth order (viridis in 32 bands, the seed dark), at most
/// 600 pixels along its longer side. Banding the colour costs nothing visible and lets
/// neighbouring particles share a colour, which keeps the PNG small.
fn picture(c: &Cluster<DVec2>) -> Image {
    let p = c.positions();
    let (lo, hi) = p.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(l, h), &x| (l.min(x), h.max(x)),
    );
    let a = c.particle_radius();
    let span = (hi - lo) + DVec2::splat(2.0 * a);
    let scale = 580.0 / span.max_element();
    let (w, h) = (
        (span.x * scale).ceil() as usize + 20,
        (span.y * scale).ceil() as usize + 20,
    );
    let mut image = Image::new(w, h, [255, 255, 255]);
    let last = p.len().max(2) as f64 - 1.0;
    for (i, x) in p.iter().enumerate() {
        let (r, g, b) = viridis((i as f64 / last * 31.0).round() / 31.0);
        let px = 10.0 + (x.x - lo.x + a) * scale;
        let py = h as f64 - 10.0 - (x.y - lo.y + a) * scale;
        image.disk(px, py, a * scale, [r, g, b]);
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_deposit_has_dimension_two_by_its_density_profile() {
        // A compact deposit: every site of a 400 × 2000 strip filled (spacing 2a, a = 1):
        // ρ(h) is constant, so D = 2 + d ln ρ/d ln h = 2.
        let positions: Vec<DVec2> = (0..2000)
            .flat_map(|j| (0..400).map(move |i| DVec2::new(2.0 * i as f64, 1.0 + 2.0 * j as f64)))
            .collect();
        let m = density_profile(&positions, 0.0, 1.0, 800.0, 4000.0).unwrap();
        assert!((m.dimension - 2.0).abs() < 0.01, "{m:?}");
    }

    #[test]
    fn gallery_measures_read_dla_and_eden_dimensions() {
        // 2·10⁴ off-lattice particles: D = 1.71 (Tolman & Meakin 1989), effective values a
        // few hundredths lower at this size: both measures within 0.1, which tells a fractal
        // from a compact set and from a line.
        let o = Options {
            particles: 20_000,
            eden_sites: 20_000,
            ..Options::tour()
        };
        let dla = measure(&Model::OffLattice.grow(&o).unwrap()).unwrap();
        for m in &dla {
            eprintln!("off-lattice DLA: {m:?}");
            assert!((m.dimension - 1.71).abs() < 0.1, "{m:?}");
        }
        // Eden growth (DBM η = 0) is compact, D = 2: the radius of gyration reads it within
        // 0.1; box counting reads low on any compact set of finite size, its rough perimeter
        // adding ∝ R/ℓ boxes to the π(R/ℓ)², but must still be far above DLA's value.
        let eden = measure(&Model::Dbm(0).grow(&o).unwrap()).unwrap();
        eprintln!("Eden: {eden:?}");
        assert!(eden[0].dimension > 1.85, "{:?}", eden[0]);
        assert!((eden[1].dimension - 2.0).abs() < 0.1, "{:?}", eden[1]);
    }
}
