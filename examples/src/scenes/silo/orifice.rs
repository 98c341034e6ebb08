//! The flow at the orifice: the number density, packing fraction and mean downward velocity
//! of the disks whose centres lie in a thin strip across the orifice at the floor level,
//! sampled every step of the steady window. Beverloo's law is W = n ⟨v⟩ D (Janda et al.
//! 2012, docs/references.md): b = 3/2 needs n constant and ⟨v⟩ ∝ √D, so these say which
//! factor carries a different power.

use granular::prelude::DVec2;

use super::discharge::BLOCKS;

/// Half height of the strip about the floor level y = 0, in d.
pub const HALF_HEIGHT: f64 = 0.5;

/// One step's sums over the disks whose centres lie in the strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSample {
    /// Time of the sample (the end of its step).
    pub time: f64,
    /// Disk centres in the strip.
    pub disks: usize,
    /// Their area Σ π a².
    pub area: f64,
    /// Their summed downward velocity Σ (−v_y).
    pub downward: f64,
}

/// The strip's time averages over a window, each with the standard error of the mean of its
/// `BLOCKS` equal blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throat {
    /// Number density n of disk centres in the strip, per d².
    pub density: (f64, f64),
    /// Packing fraction φ = Σ π a² / strip area.
    pub packing: (f64, f64),
    /// Mean downward velocity ⟨v⟩ = ⟨Σ (−v_y)⟩ / ⟨N⟩ of the disks in the strip, in √(g d).
    pub velocity: (f64, f64),
    /// The flux n ⟨v⟩ D they imply, disks per √(d/g): by continuity equal to the rate
    /// W of centres crossing the floor level, up to the window's ends.
    pub flux: f64,
}

impl Throat {
    /// The averages of the samples in [a, b) of a strip across an orifice `orifice` wide;
    /// `None` if some block has no disk in it.
    #[must_use]
    pub fn of(samples: &[StripSample], orifice: f64, (a, b): (f64, f64)) -> Option<Self> {
        let area = 2.0 * HALF_HEIGHT * orifice;
        let edge = |i: usize| a + (b - a) * i as f64 / BLOCKS as f64;
        let blocks: Vec<Sums> = (0..BLOCKS)
            .map(|i| Sums::over(samples, edge(i), edge(i + 1)))
            .collect();
        if blocks.iter().any(|s| s.disks == 0.0) {
            return None;
        }
        let all = Sums::over(samples, a, b);
        let error = |f: &dyn Fn(&Sums) -> f64| {
            let x: Vec<f64> = blocks.iter().map(f).collect();
            standard_error(&x)
        };
        let density = |s: &Sums| s.disks / (s.steps * area);
        let packing = |s: &Sums| s.area / (s.steps * area);
        let velocity = |s: &Sums| s.downward / s.disks;
        Some(Self {
            density: (density(&all), error(&density)),
            packing: (packing(&all), error(&packing)),
            velocity: (velocity(&all), error(&velocity)),
            flux: density(&all) * velocity(&all) * orifice,
        })
    }
}

/// The samples' sums over a stretch of time.
struct Sums {
    steps: f64,
    disks: f64,
    area: f64,
    downward: f64,
}

impl Sums {
    /// Over the samples in [a, b).
    fn over(samples: &[StripSample], a: f64, b: f64) -> Self {
        let inside = samples.iter().filter(|s| s.time >= a && s.time < b);
        inside.fold(
            Self {
                steps: 0.0,
                disks: 0.0,
                area: 0.0,
                downward: 0.0,
            },
            |s, x| Self {
                steps: s.steps + 1.0,
                disks: s.disks + x.disks as f64,
                area: s.area + x.area,
                downward: s.downward + x.downward,
            },
        )
    }
}

/// √(Σ (x − x̄)² / (n (n − 1))).
fn standard_error(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n * (n - 1.0))).sqrt()
}

/// The strip's sums for one configuration: the disks with centres in |y| ≤ `HALF_HEIGHT`
/// and `left` ≤ x ≤ `right`.
#[must_use]
pub fn sample(
    time: f64,
    positions: &[DVec2],
    velocities: &[DVec2],
    radii: &[f64],
    (left, right): (f64, f64),
) -> StripSample {
    let mut s = StripSample {
        time,
        disks: 0,
        area: 0.0,
        downward: 0.0,
    };
    for ((q, v), a) in positions.iter().zip(velocities).zip(radii) {
        if q.y.abs() <= HALF_HEIGHT && q.x >= left && q.x <= right {
            s.disks += 1;
            s.area += std::f64::consts::PI * a * a;
            s.downward -= v.y;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_stream_gives_its_density_velocity_and_flux() {
        // Two disks of radius 0.5 always in a strip 1 × 4 (D = 4), falling at 3: n = 0.5,
        // φ = 2 π/4 / 4 = π/8, ⟨v⟩ = 3, flux n v D = 6.
        let samples: Vec<StripSample> = (0..80)
            .map(|i| StripSample {
                time: f64::from(i) * 0.1,
                disks: 2,
                area: 2.0 * std::f64::consts::PI * 0.25,
                downward: 6.0,
            })
            .collect();
        let t = Throat::of(&samples, 4.0, (0.0, 8.0)).unwrap();
        assert!((t.density.0 - 0.5).abs() < 1e-12, "{t:?}");
        assert!(
            (t.packing.0 - std::f64::consts::PI / 8.0).abs() < 1e-12,
            "{t:?}"
        );
        assert!((t.velocity.0 - 3.0).abs() < 1e-12 && (t.flux - 6.0).abs() < 1e-12);
        assert!(t.density.1 < 1e-12 && t.velocity.1 < 1e-12, "{t:?}");
    }

    #[test]
    fn only_centres_inside_the_strip_count() {
        let q = [
            DVec2::new(1.0, 0.4),
            DVec2::new(1.0, 0.6),
            DVec2::new(-0.1, 0.0),
        ];
        let v = [DVec2::new(0.0, -2.0); 3];
        let s = sample(0.0, &q, &v, &[0.5; 3], (0.0, 4.0));
        assert_eq!(s.disks, 1);
        assert!((s.downward - 2.0).abs() < 1e-15);
    }
}
