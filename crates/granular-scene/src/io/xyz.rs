//! Extended XYZ (the format of OVITO and ASE): one frame per call, with the box, the
//! periodic axes and every particle's radius, velocity, angular velocity and material.

use std::io::Write;
use std::path::Path;

use granular_core::{Angular, Spin, Vector};

use crate::error::SceneError;
use crate::particles::Particles;

/// The box of a frame: lower and upper corners and which axes are periodic. 2D boxes get
/// a unit extent along z (centred on z = 0), as OVITO and ASE need a full cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameBox<V: Vector> {
    /// Lower corner.
    pub lo: V,
    /// Upper corner.
    pub hi: V,
    /// Periodic axes.
    pub periodic: [bool; 3],
}

/// The box's corners as 3D arrays (2D: z from −½ to ½).
pub(crate) fn corners3<V: Vector>(b: &FrameBox<V>) -> ([f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = (b.lo.to_array3(), b.hi.to_array3());
    if V::DIM == 2 {
        (lo[2], hi[2]) = (-0.5, 0.5);
    }
    (lo, hi)
}

/// Writes one extended-XYZ frame: the particle count, a comment line with `Lattice`,
/// `Origin`, `pbc`, `Time` and `Properties`, then one line per particle with the columns
/// `species pos(3) velo(3) radius omega(3) material` (species `X`; 2D data get z = 0 and
/// their angular velocity along z).
///
/// # Errors
/// Any write error.
pub fn write_extxyz<V: Vector, S: Spin>(
    p: &Particles<V, S>,
    time: f64,
    frame: &FrameBox<V>,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let (lo, hi) = corners3(frame);
    let flag = |b: bool| if b { "T" } else { "F" };
    writeln!(out, "{}", p.len())?;
    writeln!(
        out,
        "Lattice=\"{:?} 0 0 0 {:?} 0 0 0 {:?}\" Origin=\"{:?} {:?} {:?}\" pbc=\"{} {} {}\" \
         Time={time:?} Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:omega:R:3:material:I:1",
        hi[0] - lo[0],
        hi[1] - lo[1],
        hi[2] - lo[2],
        lo[0],
        lo[1],
        lo[2],
        flag(frame.periodic[0]),
        flag(frame.periodic[1]),
        flag(frame.periodic[2]),
    )?;
    for i in 0..p.len() {
        let [x, y, z] = p.positions()[i].to_array3();
        let [vx, vy, vz] = p.velocities()[i].to_array3();
        let [wx, wy, wz] = p.omega(i).components();
        writeln!(
            out,
            "X {x:?} {y:?} {z:?} {vx:?} {vy:?} {vz:?} {:?} {wx:?} {wy:?} {wz:?} {}",
            p.radii()[i],
            p.materials()[i]
        )?;
    }
    Ok(())
}

/// [`write_extxyz`] to a file (one frame).
///
/// # Errors
/// The file cannot be created or written.
pub fn write_extxyz_file<V: Vector, S: Spin>(
    p: &Particles<V, S>,
    time: f64,
    frame: &FrameBox<V>,
    path: &Path,
) -> Result<(), SceneError> {
    let mut w = super::create(path)?;
    write_extxyz(p, time, frame, &mut w)
        .and_then(|()| w.flush())
        .map_err(|e| super::io_error(path, e))
}
