//! LAMMPS data files written from particles, in 2D and 3D (`atom_style sphere`).

use glam::DVec3;
use granular_core::{Angular, Spin, Vector};

use super::lammps::{LammpsAtom, LammpsData};
use super::xyz::{FrameBox, corners3};
use crate::error::SceneError;
use crate::particles::Particles;

impl LammpsData {
    /// The data file of `p` in `frame`: atom type = material id + 1, diameter 2r and
    /// LAMMPS's density, mass over volume π d³/6 in 3D and over area π r² in 2D (where
    /// LAMMPS's `atom_style sphere` is a disk; run it with `dimension 2`). 2D particles lie
    /// at z = 0 in a box from z = −½ to ½, spinning about z. Write it with
    /// [`LammpsData::write`].
    ///
    /// # Errors
    /// An immovable particle (infinite mass), which LAMMPS cannot hold.
    pub fn from_particles<V: Vector, S: Spin>(
        p: &Particles<V, S>,
        frame: &FrameBox<V>,
    ) -> Result<Self, SceneError> {
        let (lo, hi) = corners3(frame);
        let atoms = (0..p.len())
            .map(|i| {
                let (m, r) = (p.mass(i), p.radii()[i]);
                if !m.is_finite() {
                    return Err(SceneError::NotFinite {
                        index: i,
                        what: "mass (LAMMPS has no immovable atoms)",
                        value: format!("{m}"),
                    });
                }
                let measure = if V::DIM == 2 {
                    core::f64::consts::PI * r * r
                } else {
                    4.0 / 3.0 * core::f64::consts::PI * r.powi(3)
                };
                Ok(LammpsAtom {
                    id: i as u64 + 1,
                    kind: u32::from(p.materials()[i]) + 1,
                    diameter: 2.0 * r,
                    density: m / measure,
                    position: DVec3::from_array(p.positions()[i].to_array3()),
                    image: [0; 3],
                    velocity: DVec3::from_array(p.velocities()[i].to_array3()),
                    omega: DVec3::from_array(p.omega(i).components()),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            lo: DVec3::from_array(lo),
            hi: DVec3::from_array(hi),
            atoms,
        })
    }
}
