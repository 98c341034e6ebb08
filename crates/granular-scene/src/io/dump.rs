//! LAMMPS dump files (the native text format of `dump custom` and `read_dump`): written
//! frame by frame from particles, read back as particle descriptions for a scene.

use std::io::Write;
use std::path::Path;

use glam::DVec3;
use granular_core::{Angular, Spin, Vector};

use super::xyz::{FrameBox, corners3};
use crate::error::SceneError;
use crate::particles::{Mass, MaterialId, ParticleInit, Particles};

/// The columns every frame carries, in order (LAMMPS `dump custom` names).
const COLUMNS: &str = "id type radius mass x y z vx vy vz omegax omegay omegaz";

/// Writes one frame: `ITEM: TIMESTEP`, `ITEM: TIME`, the atom count, the box (`pp` on a
/// periodic axis, `fm` otherwise; 2D: z from −½ to ½) and one atom per particle with
/// [`COLUMNS`]. The atom type is the material id plus one (LAMMPS types start at 1);
/// an immovable particle's mass is written `inf`. Frames appended to one file make a
/// trajectory that OVITO, VMD and `read_dump` read.
///
/// # Errors
/// Any write error.
pub fn write_lammps_dump<V: Vector, S: Spin>(
    p: &Particles<V, S>,
    step: u64,
    time: f64,
    frame: &FrameBox<V>,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let (lo, hi) = corners3(frame);
    writeln!(out, "ITEM: TIMESTEP\n{step}")?;
    writeln!(out, "ITEM: TIME\n{time:?}")?;
    writeln!(out, "ITEM: NUMBER OF ATOMS\n{}", p.len())?;
    let flag = |b: bool| if b { "pp" } else { "fm" };
    writeln!(
        out,
        "ITEM: BOX BOUNDS {} {} {}",
        flag(frame.periodic[0]),
        flag(frame.periodic[1]),
        flag(frame.periodic[2])
    )?;
    for a in 0..3 {
        writeln!(out, "{:?} {:?}", lo[a], hi[a])?;
    }
    writeln!(out, "ITEM: ATOMS {COLUMNS}")?;
    for i in 0..p.len() {
        let [x, y, z] = p.positions()[i].to_array3();
        let [vx, vy, vz] = p.velocities()[i].to_array3();
        let [wx, wy, wz] = p.omega(i).components();
        writeln!(
            out,
            "{} {} {:?} {:?} {x:?} {y:?} {z:?} {vx:?} {vy:?} {vz:?} {wx:?} {wy:?} {wz:?}",
            i + 1,
            u32::from(p.materials()[i]) + 1,
            p.radii()[i],
            p.mass(i),
        )?;
    }
    Ok(())
}

/// One atom of a dump frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DumpAtom {
    /// Atom id.
    pub id: u64,
    /// Atom type (material id + 1).
    pub kind: u32,
    /// Radius.
    pub radius: f64,
    /// Mass (`inf` for an immovable particle).
    pub mass: f64,
    /// Position.
    pub position: DVec3,
    /// Velocity.
    pub velocity: DVec3,
    /// Angular velocity.
    pub omega: DVec3,
}

/// One frame of a LAMMPS dump file.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpFrame {
    /// Time step number.
    pub step: u64,
    /// Simulated time (`ITEM: TIME`; NaN when the frame has none).
    pub time: f64,
    /// Lower box corner.
    pub lo: DVec3,
    /// Upper box corner.
    pub hi: DVec3,
    /// Periodic axes (`pp`).
    pub periodic: [bool; 3],
    /// Atoms, in the order of the file.
    pub atoms: Vec<DumpAtom>,
}

impl DumpFrame {
    /// Particle descriptions for a scene: 2D vectors take x and y (and ω along z), 3D all
    /// three; the material id is the atom type − 1; the mass is the dumped one.
    ///
    /// # Errors
    /// An atom type that is not a material id + 1.
    pub fn particle_inits<V: Vector>(&self) -> Result<Vec<ParticleInit<V>>, SceneError> {
        self.atoms
            .iter()
            .map(|a| {
                let material = a
                    .kind
                    .checked_sub(1)
                    .and_then(|m| MaterialId::try_from(m).ok())
                    .ok_or_else(|| SceneError::Parse {
                        path: String::new(),
                        line: 0,
                        what: format!("atom {}: type {} is not a material id + 1", a.id, a.kind),
                    })?;
                let mass = if a.mass.is_infinite() {
                    Mass::Infinite
                } else {
                    Mass::Given(a.mass)
                };
                Ok(ParticleInit::new(vector::<V>(a.position), a.radius)
                    .velocity(vector::<V>(a.velocity))
                    .omega(angular::<V>(a.omega))
                    .mass(mass)
                    .material(material))
            })
            .collect()
    }
}

/// The first `V::DIM` components of `x`.
pub(crate) fn vector<V: Vector>(x: DVec3) -> V {
    let x = x.to_array();
    V::from_fn(|a| x[a])
}

/// An angular velocity from its three components: in 2D only ω_z, in 3D the vector,
/// built from the unit vectors' cross products (e_x × e_y = e_z and cyclic).
pub(crate) fn angular<V: Vector>(w: DVec3) -> V::Angular {
    let e = V::unit;
    if V::DIM == 2 {
        e(0).cross(e(1)) * w.z
    } else {
        e(1).cross(e(2)) * w.x + e(2).cross(e(0)) * w.y + e(0).cross(e(1)) * w.z
    }
}

/// Reads every frame of a LAMMPS dump file whose `ITEM: ATOMS` line names at least `id`,
/// `x y z` and `radius` (the other columns of [`COLUMNS`] default to zero, type to 1 and
/// mass to NaN; further columns are ignored).
///
/// # Errors
/// A malformed line, with its number.
pub fn read_lammps_dump(text: &str, path: &str) -> Result<Vec<DumpFrame>, SceneError> {
    let mut lines = text.lines().enumerate().peekable();
    let mut frames = Vec::new();
    while lines.peek().is_some() {
        frames.push(super::dump_read::frame(&mut lines, path)?);
        while lines.peek().is_some_and(|(_, l)| l.trim().is_empty()) {
            lines.next();
        }
    }
    Ok(frames)
}

/// [`read_lammps_dump`] from a file.
///
/// # Errors
/// The file cannot be read, or its content is malformed.
pub fn read_lammps_dump_file(path: &Path) -> Result<Vec<DumpFrame>, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| super::io_error(path, e))?;
    read_lammps_dump(&text, &path.display().to_string())
}
