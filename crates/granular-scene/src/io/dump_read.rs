//! The frame parser of [`super::read_lammps_dump`]: `ITEM:` blocks in LAMMPS's order.

use glam::DVec3;

use super::dump::{DumpAtom, DumpFrame};
use crate::error::SceneError;

type Lines<'a> = std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>;

/// The parse error at 1-based line `line`.
fn error(path: &str, line: usize, what: impl Into<String>) -> SceneError {
    SceneError::Parse {
        path: path.to_string(),
        line,
        what: what.into(),
    }
}

/// The next line, with its 1-based number; an error naming `wanted` at the end of the text.
fn next<'a>(
    lines: &mut Lines<'a>,
    path: &str,
    wanted: &str,
) -> Result<(usize, &'a str), SceneError> {
    lines
        .next()
        .map(|(k, l)| (k + 1, l.trim()))
        .ok_or_else(|| error(path, 0, format!("the file ends before {wanted}")))
}

/// A number on line `line`, or an error naming it.
fn number<T: std::str::FromStr>(
    text: &str,
    path: &str,
    line: usize,
    what: &str,
) -> Result<T, SceneError>
where
    T::Err: std::fmt::Display,
{
    text.parse()
        .map_err(|e| error(path, line, format!("{what} {text:?}: {e}")))
}

/// Reads one frame starting at its `ITEM: TIMESTEP` line.
pub(super) fn frame(lines: &mut Lines<'_>, path: &str) -> Result<DumpFrame, SceneError> {
    let (k, head) = next(lines, path, "ITEM: TIMESTEP")?;
    if head != "ITEM: TIMESTEP" {
        return Err(error(
            path,
            k,
            format!("expected ITEM: TIMESTEP, found {head:?}"),
        ));
    }
    let (k, step) = next(lines, path, "the time step")?;
    let step = number(step, path, k, "time step")?;
    let mut time = f64::NAN;
    let (mut k, mut item) = next(lines, path, "ITEM: NUMBER OF ATOMS")?;
    if item == "ITEM: TIME" {
        let (kt, t) = next(lines, path, "the time")?;
        time = number(t, path, kt, "time")?;
        (k, item) = next(lines, path, "ITEM: NUMBER OF ATOMS")?;
    }
    if item != "ITEM: NUMBER OF ATOMS" {
        return Err(error(
            path,
            k,
            format!("expected ITEM: NUMBER OF ATOMS, found {item:?}"),
        ));
    }
    let (k, count) = next(lines, path, "the number of atoms")?;
    let count: usize = number(count, path, k, "number of atoms")?;
    let (lo, hi, periodic) = bounds(lines, path)?;
    let (k, header) = next(lines, path, "ITEM: ATOMS")?;
    let Some(names) = header.strip_prefix("ITEM: ATOMS") else {
        return Err(error(
            path,
            k,
            format!("expected ITEM: ATOMS, found {header:?}"),
        ));
    };
    let columns = Columns::new(names, path, k)?;
    let atoms = (0..count)
        .map(|_| {
            let (k, line) = next(lines, path, "the last atom")?;
            columns.atom(line, path, k)
        })
        .collect::<Result<_, _>>()?;
    Ok(DumpFrame {
        step,
        time,
        lo,
        hi,
        periodic,
        atoms,
    })
}

/// `ITEM: BOX BOUNDS` and its three lines (orthogonal boxes only).
fn bounds(lines: &mut Lines<'_>, path: &str) -> Result<(DVec3, DVec3, [bool; 3]), SceneError> {
    let (k, item) = next(lines, path, "ITEM: BOX BOUNDS")?;
    let Some(flags) = item.strip_prefix("ITEM: BOX BOUNDS") else {
        return Err(error(
            path,
            k,
            format!("expected ITEM: BOX BOUNDS, found {item:?}"),
        ));
    };
    let flags: Vec<&str> = flags.split_whitespace().collect();
    if flags.len() != 3 {
        return Err(error(path, k, "an orthogonal box has three boundary flags"));
    }
    let mut periodic = [false; 3];
    let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
    for a in 0..3 {
        periodic[a] = flags[a] == "pp";
        let (k, line) = next(lines, path, "the box bounds")?;
        let v: Vec<&str> = line.split_whitespace().collect();
        if v.len() != 2 {
            return Err(error(
                path,
                k,
                "an orthogonal box line has two numbers (lo hi)",
            ));
        }
        lo[a] = number(v[0], path, k, "box bound")?;
        hi[a] = number(v[1], path, k, "box bound")?;
    }
    Ok((DVec3::from_array(lo), DVec3::from_array(hi), periodic))
}

/// Where each quantity sits in an atom line.
struct Columns {
    count: usize,
    id: usize,
    kind: Option<usize>,
    radius: usize,
    mass: Option<usize>,
    position: [usize; 3],
    velocity: Option<[usize; 3]>,
    omega: Option<[usize; 3]>,
}

impl Columns {
    fn new(names: &str, path: &str, line: usize) -> Result<Self, SceneError> {
        let names: Vec<&str> = names.split_whitespace().collect();
        let find = |n: &str| names.iter().position(|&m| m == n);
        let need = |n: &str| find(n).ok_or_else(|| error(path, line, format!("no {n} column")));
        let three = |a: &str, b: &str, c: &str| Some([find(a)?, find(b)?, find(c)?]);
        Ok(Self {
            count: names.len(),
            id: need("id")?,
            kind: find("type"),
            radius: need("radius")?,
            mass: find("mass"),
            position: [need("x")?, need("y")?, need("z")?],
            velocity: three("vx", "vy", "vz"),
            omega: three("omegax", "omegay", "omegaz"),
        })
    }

    fn atom(&self, text: &str, path: &str, line: usize) -> Result<DumpAtom, SceneError> {
        let f: Vec<&str> = text.split_whitespace().collect();
        if f.len() != self.count {
            return Err(error(
                path,
                line,
                format!("{} columns, expected {}", f.len(), self.count),
            ));
        }
        let num = |i: usize| number::<f64>(f[i], path, line, "value");
        let vec3 = |c: [usize; 3]| -> Result<DVec3, SceneError> {
            Ok(DVec3::new(num(c[0])?, num(c[1])?, num(c[2])?))
        };
        Ok(DumpAtom {
            id: number(f[self.id], path, line, "atom id")?,
            kind: self
                .kind
                .map_or(Ok(1), |i| number(f[i], path, line, "atom type"))?,
            radius: num(self.radius)?,
            mass: self.mass.map_or(Ok(f64::NAN), num)?,
            position: vec3(self.position)?,
            velocity: self.velocity.map_or(Ok(DVec3::ZERO), vec3)?,
            omega: self.omega.map_or(Ok(DVec3::ZERO), vec3)?,
        })
    }
}
