//! The measured discharge rates: one row per orifice, written to and read back from
//! `rates.csv`, so that orifices run as separate processes can be fitted together.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::Discharge;

/// The columns of `rates.csv`, in order.
const HEADER: &str = "orifice,window_start,window_end,exits,rate,rate_error,block_error,longest_pause,steps,mean_sweeps,unconverged_steps,cpu_seconds";

/// One orifice's steady discharge rate and its account.
#[derive(Debug, Clone, PartialEq)]
pub struct Rate {
    /// Orifice width D, in d.
    pub orifice: f64,
    /// The steady window.
    pub window: (f64, f64),
    /// Exits in the window.
    pub exits: usize,
    /// Disks per unit time over the window.
    pub rate: f64,
    /// The error the fits use: the block error floored at the counting error.
    pub error: f64,
    /// The standard error of the mean of the block rates.
    pub block_error: f64,
    /// The longest interval without an exit in the window.
    pub longest_pause: f64,
    /// Steps taken.
    pub steps: usize,
    /// Mean Gauss–Seidel sweeps per step.
    pub mean_sweeps: f64,
    /// Steps that stopped at the sweep cap.
    pub unconverged: usize,
    /// CPU seconds of the run.
    pub cpu_seconds: f64,
}

impl Rate {
    /// The rate of a finished discharge that took `cpu_seconds`.
    #[must_use]
    pub fn of(run: &Discharge, cpu_seconds: f64) -> Self {
        let (rate, error) = run.rate();
        let (a, b) = run.window;
        Self {
            orifice: run.orifice,
            window: run.window,
            exits: run.exits.iter().filter(|&&t| t >= a && t < b).count(),
            rate,
            error,
            block_error: run.block_error(),
            longest_pause: run.longest_pause(),
            steps: run.steps,
            mean_sweeps: run.sweeps as f64 / run.steps.max(1) as f64,
            unconverged: run.unconverged,
            cpu_seconds,
        }
    }
}

/// The rows as `rates.csv`.
///
/// # Errors
/// Never in practice (formatting into a string).
pub fn csv(rates: &[Rate]) -> Result<String, std::fmt::Error> {
    let mut s = format!("{HEADER}\n");
    for r in rates {
        writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.orifice,
            r.window.0,
            r.window.1,
            r.exits,
            r.rate,
            r.error,
            r.block_error,
            r.longest_pause,
            r.steps,
            r.mean_sweeps,
            r.unconverged,
            r.cpu_seconds
        )?;
    }
    Ok(s)
}

/// The rows of every file, in the order given.
///
/// # Errors
/// A file that cannot be read, whose header is not `rates.csv`'s, or with a field that does
/// not parse (named with its file and line).
pub fn read_all(paths: &[PathBuf]) -> Result<Vec<Rate>, Box<dyn std::error::Error>> {
    let mut rates = Vec::new();
    for path in paths {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("--rates: cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines();
        if lines.next() != Some(HEADER) {
            return Err(
                format!("--rates: {} does not start with `{HEADER}`", path.display()).into(),
            );
        }
        for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let row = parse(line)
                .map_err(|e| format!("--rates: {} line {}: {e}", path.display(), i + 2))?;
            rates.push(row);
        }
    }
    Ok(rates)
}

fn parse(line: &str) -> Result<Rate, String> {
    let f: Vec<&str> = line.split(',').collect();
    if f.len() != HEADER.split(',').count() {
        return Err(format!(
            "expected {} fields, not {}",
            HEADER.split(',').count(),
            f.len()
        ));
    }
    let x = |i: usize| {
        f[i].parse::<f64>()
            .map_err(|e| format!("field {} `{}`: {e}", i + 1, f[i]))
    };
    let n = |i: usize| {
        f[i].parse::<usize>()
            .map_err(|e| format!("field {} `{}`: {e}", i + 1, f[i]))
    };
    Ok(Rate {
        orifice: x(0)?,
        window: (x(1)?, x(2)?),
        exits: n(3)?,
        rate: x(4)?,
        error: x(5)?,
        block_error: x(6)?,
        longest_pause: x(7)?,
        steps: n(8)?,
        mean_sweeps: x(9)?,
        unconverged: n(10)?,
        cpu_seconds: x(11)?,
    })
}
