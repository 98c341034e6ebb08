//! A flat-bottomed 2D silo of frictional disks: its discharge through a central orifice
//! (Beverloo's law) and the load on its closed floor (Janssen's saturation).
//!
//! Disks of diameters uniform in [0.9, 1.1] (mean d = 1, density 1, g = 1 along −y; times in
//! √(d/g)), Coulomb friction μ between disks and against the walls (μ_w = μ), no bounce
//! (e = 0), by contact dynamics (granular-contact: Moreau–Jean θ = 1, Gauss–Seidel to the
//! relative residual `tolerance`, overlaps projected out down to 10⁻³ d).
//!
//! - **Discharge.** A silo `width` wide, its floor two blocks with a gap D in the middle, is
//!   filled from a loose lattice (about `fill` d of settled disks) that falls and compacts
//!   while it starts to flow. The vertical axis is periodic: a disk that has left through
//!   the orifice falls 8 d and re-enters at the top of the silo, so the head stays constant
//!   (the standard way to hold a Beverloo measurement steady); it keeps the velocity it
//!   gained falling, or with `reenter_at_rest` starts from rest there. W is the number of disk
//!   centres that cross the floor level downwards per unit time over the steady window
//!   [`transient`, `transient + window`]; its error is the standard error of the mean of
//!   the rates of 8 blocks of the window, floored at the counting error √N / T. The rates
//!   of the orifices from `fit_from` up are fitted by W = C (D − k d)^b with C, k and b all
//!   free (the profile of χ² over k, the covariance at its minimum, and the change of b
//!   when the smallest or the largest orifice is left out as its systematic part), and, as
//!   a secondary line, with b = 3/2 fixed first and then refitted at that k. Orifices run
//!   as separate processes are fitted together with `rates` (their `rates.csv` files).
//!   At the orifice a strip 1 d high across it (centres within ½ d of the floor level) gives
//!   the number density n, the packing fraction φ and the mean downward velocity ⟨v⟩ of
//!   the disks in it over the window ([`orifice::Throat`]; W = n ⟨v⟩ D by continuity).
//! - **Janssen.** Columns `janssen_width` wide with a closed floor are released from a
//!   loose lattice at several fill heights onto a floor that recedes at 10⁻³ √(g d), so
//!   that the grains slide down the walls and the wall friction is fully mobilised
//!   (Janssen's assumption); after `t_settle` the floor's load (the engine's wall forces,
//!   averaged over 50 steps) gives the floor pressure p = load/width, fitted by
//!   p(H) = p_∞ (1 − e^{−H/λ}). In 2D (per unit depth) the two side walls each carry a
//!   friction μ_w K σ_v per unit height, so λ = width/(2 K μ_w): the fit gives K.
//!   docs/theory.md derives both laws.

mod discharge;
pub mod fit;
mod janssen;
pub mod orifice;
mod rates;

use std::fmt::Write as _;
use std::path::Path;

pub use discharge::{Discharge, RADII, discharge, silo};
pub use janssen::{Column, column, disks_for};
pub use rates::Rate;

use super::timing::cpu_seconds;
use crate::Report;
use crate::svg::{Plot, Series, Style};
use fit::{Beverloo, FreeBeverloo, Janssen};

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Silo width, in mean disk diameters d.
    #[arg(long, default_value_t = Options::default().width)]
    pub width: f64,
    /// Height of the settled fill, in d (sets the number of disks, ≈ 1.05 per d²).
    #[arg(long, default_value_t = Options::default().fill)]
    pub fill: f64,
    /// Orifice widths D, in d, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = Options::default().orifices)]
    pub orifices: Vec<f64>,
    /// Coulomb friction coefficient of every contact (disks and walls).
    #[arg(long = "friction", default_value_t = Options::default().mu)]
    pub mu: f64,
    /// Time step, in √(d/g).
    #[arg(long = "step", default_value_t = Options::default().h)]
    pub h: f64,
    /// Solver tolerance (relative residual, docs/theory.md).
    #[arg(long, default_value_t = Options::default().tolerance)]
    pub tolerance: f64,
    /// Most Gauss–Seidel sweeps per step (steps at the cap are counted and reported).
    #[arg(long, default_value_t = Options::default().max_sweeps)]
    pub max_sweeps: usize,
    /// Start of the steady window, in √(d/g) after the release.
    #[arg(long, default_value_t = Options::default().transient)]
    pub transient: f64,
    /// Length of the steady window, in √(d/g).
    #[arg(long, default_value_t = Options::default().window)]
    pub window: f64,
    /// Width of the closed Janssen columns, in d.
    #[arg(long, default_value_t = Options::default().janssen_width)]
    pub janssen_width: f64,
    /// Fill heights of the Janssen columns, in d, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = Options::default().janssen_heights)]
    pub janssen_heights: Vec<f64>,
    /// Settling time of a Janssen column before its loads are read, in √(d/g).
    #[arg(long, default_value_t = Options::default().t_settle)]
    pub t_settle: f64,
    /// Seed of the radii and the lattice jitter.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
    /// Smallest orifice width that enters the Beverloo fits, in d (the rates below it are
    /// still measured and listed).
    #[arg(long, default_value_t = Options::default().fit_from)]
    pub fit_from: f64,
    /// Fit the rates of these `rates.csv` files (comma-separated, from earlier runs, one
    /// orifice or more each) instead of running the discharges.
    #[arg(long, value_delimiter = ',')]
    pub rates: Vec<std::path::PathBuf>,
    /// Skip the Janssen columns.
    #[arg(long)]
    pub no_janssen: bool,
    /// Stop the disks that re-enter at the top (instead of keeping the velocity they gained
    /// falling below the orifice).
    #[arg(long)]
    pub reenter_at_rest: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            width: 24.0,
            fill: 24.0,
            orifices: vec![4.0, 5.0, 6.0, 7.5, 9.5],
            mu: 0.5,
            h: 0.01,
            tolerance: 1e-3,
            max_sweeps: 1000,
            transient: 8.0,
            window: 16.0,
            janssen_width: 8.0,
            janssen_heights: vec![8.0, 16.0, 32.0, 48.0, 72.0],
            t_settle: 20.0,
            seed: 1,
            fit_from: 0.0,
            rates: Vec::new(),
            no_janssen: false,
            reenter_at_rest: false,
        }
    }
}

impl Options {
    /// Checks the options the engine does not check itself (μ, the step and the tolerance
    /// are checked by the engine, whose errors name them).
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(format!("--{name} must be positive, not {x}"))
            }
        };
        positive("width", self.width)?;
        positive("fill", self.fill)?;
        positive("window", self.window)?;
        positive("janssen-width", self.janssen_width)?;
        positive("t-settle", self.t_settle)?;
        if !self.fit_from.is_finite() {
            return Err(format!("--fit-from must be finite, not {}", self.fit_from));
        }
        if !(self.transient.is_finite() && self.transient >= 0.0) {
            return Err(format!("--transient must be ≥ 0, not {}", self.transient));
        }
        for &d in &self.orifices {
            if !(d > 2.0 * RADII.1 && d < self.width - 2.0) {
                return Err(format!(
                    "--orifices: {d} must exceed the largest disk ({}) and leave a ledge of 1 d each side of a silo {} wide",
                    2.0 * RADII.1,
                    self.width
                ));
            }
        }
        for &h in &self.janssen_heights {
            positive("janssen-heights", h)?;
        }
        Ok(())
    }
}

/// Runs the scene: `silo.png` (the discharge at the middle orifice width, mid-window),
/// `beverloo.svg`, `janssen.svg`, `rates.csv` and `columns.csv` into `out`.
///
/// # Errors
/// Invalid options (as the engine's errors), or a file that cannot be read or written.
pub fn run(o: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let started = cpu_seconds();
    let mut report = Report::new();
    let rates = if o.rates.is_empty() {
        let n = disks_for(o.fill, o.width);
        report
            .num("width", o.width, 4)
            .line("disks", n)
            .num("mu", o.mu, 3);
        discharge_all(o, n, out, &mut report)?
    } else {
        rates::read_all(&o.rates)?
    };
    beverloo(o, &rates, out, &mut report)?;
    let discharge_seconds = cpu_seconds() - started;
    if !o.no_janssen {
        janssen(o, out, &mut report)?;
    }
    report
        .num("discharge_cpu_seconds", discharge_seconds, 3)
        .num("cpu_seconds", cpu_seconds() - started, 3);
    Ok(report)
}

fn discharge_all(
    o: &Options,
    n: usize,
    out: &Path,
    report: &mut Report,
) -> Result<Vec<Rate>, Box<dyn std::error::Error>> {
    let middle = o.orifices.len() / 2;
    let mut rates = Vec::with_capacity(o.orifices.len());
    for (k, &d) in o.orifices.iter().enumerate() {
        let started = cpu_seconds();
        let mut run = discharge(o, d, n, k == middle)?;
        if let Some(image) = run.snapshot.take() {
            image.write(&out.join("silo.png"))?;
        }
        rates.push(Rate::of(&run, cpu_seconds() - started));
        report_throat(&run, report);
    }
    std::fs::write(out.join("rates.csv"), rates::csv(&rates)?)?;
    Ok(rates)
}

/// The flow at the orifice (`orifice::Throat`) and the re-entries of one discharge.
fn report_throat(run: &Discharge, report: &mut Report) {
    let key = format!("{}", run.orifice).replace('.', "_");
    report.line(&format!("reentries_d{key}"), run.reentries);
    let Some(t) = orifice::Throat::of(&run.strip, run.orifice, run.window) else {
        report.line(&format!("orifice_strip_d{key}"), "a block without disks");
        return;
    };
    report
        .num(&format!("orifice_density_d{key}"), t.density.0, 4)
        .num(&format!("orifice_density_d{key}_error"), t.density.1, 2)
        .num(&format!("orifice_packing_d{key}"), t.packing.0, 4)
        .num(&format!("orifice_packing_d{key}_error"), t.packing.1, 2)
        .num(&format!("orifice_velocity_d{key}"), t.velocity.0, 4)
        .num(&format!("orifice_velocity_d{key}_error"), t.velocity.1, 2)
        .num(&format!("orifice_flux_d{key}"), t.flux, 4);
}

fn beverloo(
    o: &Options,
    rates: &[Rate],
    out: &Path,
    report: &mut Report,
) -> Result<(), Box<dyn std::error::Error>> {
    for r in rates {
        let key = format!("{}", r.orifice).replace('.', "_");
        report
            .num(&format!("rate_d{key}"), r.rate, 4)
            .num(&format!("rate_d{key}_error"), r.error, 2)
            .num(&format!("rate_d{key}_block_error"), r.block_error, 2)
            .num(&format!("rate_d{key}_window"), r.window.1 - r.window.0, 3)
            .num(&format!("longest_pause_d{key}"), r.longest_pause, 3)
            .line(&format!("unconverged_steps_d{key}"), r.unconverged);
    }
    let fitted: Vec<&Rate> = rates.iter().filter(|r| r.orifice >= o.fit_from).collect();
    let d: Vec<f64> = fitted.iter().map(|r| r.orifice).collect();
    let w: Vec<f64> = fitted.iter().map(|r| r.rate).collect();
    let e: Vec<f64> = fitted.iter().map(|r| r.error).collect();
    report.line("beverloo_fitted_orifices", format!("{d:?}"));
    let mut plot = Plot::new(
        "Silo discharge: Beverloo's law",
        "orifice width D / d",
        "flow rate W (disks per √(d/g))",
    );
    plot.add(Series::new(
        "measured",
        rates.iter().map(|r| (r.orifice, r.rate)).collect(),
        Style::Points,
    ));
    let hi = d.iter().copied().fold(0.0, f64::max) * 1.05;
    let curve = |lo: f64, f: &dyn Fn(f64) -> f64| {
        (0..=100)
            .map(|i| lo + (hi - lo) * f64::from(i) / 100.0)
            .map(|x| (x, f(x)))
            .collect()
    };
    if let Some(free) = FreeBeverloo::fit(&d, &w, &e) {
        report
            .num("beverloo_free_c", free.c, 4)
            .num("beverloo_free_c_error", free.c_error, 2)
            .num("beverloo_free_k", free.k, 3)
            .num("beverloo_free_k_error", free.k_error, 2)
            .num("beverloo_free_exponent", free.exponent, 3)
            .num("beverloo_free_exponent_error", free.exponent_error(), 2)
            .num("beverloo_free_exponent_stat", free.exponent_stat, 2)
            .num("beverloo_free_exponent_sys", free.exponent_sys, 2)
            .num("beverloo_free_chi2", free.chi2, 3)
            .line("beverloo_free_dof", free.dof)
            .line(
                "beverloo_free_exponent_within_0_15",
                (free.exponent - 1.5).abs() <= 0.15,
            );
        plot.add(Series::new(
            &format!(
                "C (D − k d)^b free: C = {:.3}, k = {:.2}, b = {:.2}",
                free.c, free.k, free.exponent
            ),
            curve(free.k.max(0.0), &|x| free.rate(x)),
            Style::Dashed,
        ));
    } else {
        report.line(
            "beverloo_free_fit",
            "failed (a rate of zero or fewer than 4 widths)",
        );
    }
    if let Some(fit) = Beverloo::fit(&d, &w, &e) {
        report
            .num("beverloo_c", fit.c, 4)
            .num("beverloo_k", fit.k, 3)
            .num("beverloo_k_error", fit.k_error, 2)
            .num("beverloo_exponent", fit.exponent, 3)
            .num("beverloo_exponent_error", fit.exponent_error(), 2)
            .num("beverloo_exponent_stat", fit.exponent_stat, 2)
            .num("beverloo_exponent_sys", fit.exponent_sys, 2);
        plot.add(Series::new(
            &format!("C (D − k d)^1.5: C = {:.3}, k = {:.2}", fit.c, fit.k),
            curve(fit.k.max(0.0), &|x| fit.rate(x)),
            Style::Line,
        ));
    }
    plot.write(&out.join("beverloo.svg"))?;
    Ok(())
}

fn janssen(o: &Options, out: &Path, report: &mut Report) -> Result<(), Box<dyn std::error::Error>> {
    let w = o.janssen_width;
    let mut columns = Vec::with_capacity(o.janssen_heights.len());
    let mut csv = String::from("disks,weight,height,floor_load,side_load,settled_at,at_rest\n");
    for &h in &o.janssen_heights {
        let c = column(o, disks_for(h, w))?;
        writeln!(
            csv,
            "{},{},{},{},{},{},{}",
            c.disks, c.weight, c.height, c.floor, c.sides, c.settled_at, c.at_rest
        )?;
        columns.push(c);
    }
    std::fs::write(out.join("columns.csv"), csv)?;
    let h: Vec<f64> = columns.iter().map(|c| c.height).collect();
    let p: Vec<f64> = columns.iter().map(|c| c.pressure(w)).collect();
    // Bulk weight density ρ_b g: the columns' weight per area, W_col = ρ_b g w H, fitted
    // through the origin.
    let rho = columns.iter().map(|c| c.weight * c.height).sum::<f64>()
        / (w * h.iter().map(|h| h * h).sum::<f64>());
    let balance = columns
        .iter()
        .map(|c| ((c.floor + c.sides) / c.weight - 1.0).abs())
        .fold(0.0, f64::max);
    report
        .num("janssen_width", w, 4)
        .line(
            "janssen_columns_at_rest",
            columns.iter().filter(|c| c.at_rest).count(),
        )
        .num("janssen_bulk_density", rho, 4)
        .num("janssen_worst_force_balance", balance, 2);
    let mut plot = Plot::new(
        "Closed silo: Janssen's saturation of the floor pressure",
        "fill height H / d",
        "floor pressure p (ρ g d)",
    );
    plot.add(Series::new(
        "measured",
        h.iter().copied().zip(p.iter().copied()).collect(),
        Style::Points,
    ));
    let h_max = h.iter().copied().fold(0.0, f64::max);
    plot.add(Series::new(
        "hydrostatic ρ_b g H",
        vec![(0.0, 0.0), (h_max, rho * h_max)],
        Style::Line,
    ));
    if let Some(fit) = Janssen::fit(&h, &p) {
        let k = w / (2.0 * o.mu * fit.lambda);
        report
            .num("janssen_lambda", fit.lambda, 4)
            .num("janssen_lambda_error", fit.lambda_error, 2)
            .num("janssen_p_sat", fit.p_sat, 4)
            .num("janssen_p_sat_error", fit.p_sat_error, 2)
            .num("janssen_rho_g_lambda", rho * fit.lambda, 4)
            .num("janssen_k", k, 3)
            .num("janssen_k_error", k * fit.lambda_error / fit.lambda, 2);
        let curve = (0..=100)
            .map(|i| h_max * f64::from(i) / 100.0)
            .map(|x| (x, fit.pressure(x)))
            .collect();
        plot.add(Series::new(
            &format!("p∞ (1 − exp(−H/λ)), λ = {:.1} d, K = {k:.2}", fit.lambda),
            curve,
            Style::Dashed,
        ));
    } else {
        report.line("janssen_fit", "failed (fewer than 3 columns)");
    }
    plot.write(&out.join("janssen.svg"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A silo 16 d wide with 16 d of fill, short windows: seconds.
    fn small() -> Options {
        Options {
            width: 16.0,
            fill: 16.0,
            transient: 5.0,
            window: 10.0,
            janssen_width: 8.0,
            t_settle: 15.0,
            ..Options::default()
        }
    }

    #[test]
    fn a_wider_orifice_discharges_faster() {
        let o = small();
        let n = disks_for(o.fill, o.width);
        let narrow = discharge(&o, 4.0, n, false).unwrap();
        let wide = discharge(&o, 8.0, n, false).unwrap();
        let ((w4, e4), (w8, e8)) = (narrow.rate(), wide.rate());
        // Beverloo with k ≈ 1.5: (6.5/2.5)^{3/2} ≈ 4.2; ordered by more than both errors.
        assert!(
            w8 - w4 > 2.0 * (e4 + e8) && w8 > 1.5 * w4,
            "{w4} ± {e4}, {w8} ± {e8}"
        );
    }

    #[test]
    fn a_settled_column_rests_on_floor_and_walls_and_the_walls_carry_part() {
        // H = 2 w: Janssen with K μ_w ≈ 0.2 gives p/(ρ_b g H) = (1 − e^{−x})/x ≈ 0.75 at
        // x = H/λ = 0.8; a floor carrying the whole weight (no wall friction transmitted)
        // would fail the bound of 0.95.
        let o = small();
        let c = column(&o, disks_for(16.0, o.janssen_width)).unwrap();
        // Statics (the column creeps on its receding floor, its inertia negligible): floor
        // + side walls = weight, to the solver's tolerance (10⁻³ relative residual of the
        // impulses; 10⁻² leaves room for the creep's accelerations).
        assert!(((c.floor + c.sides) / c.weight - 1.0).abs() < 1e-2, "{c:?}");
        assert!(
            c.floor < 0.95 * c.weight && c.sides > 0.05 * c.weight,
            "{c:?}"
        );
    }
}
