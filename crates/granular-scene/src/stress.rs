//! The stress tensor of a granular assembly in a region, whatever method computed it: the
//! contact (virial) part (1/V) Σ_c b ⊗ f and the kinetic part (1/V) Σ_i m (v − u) ⊗ (v − u).
//!
//! Signs: compression is positive. For a contact, `force` is the force on the body whose
//! centre the `branch` vector points to (from the other body's centre, or from the contact
//! point on a wall), so a repulsive contact adds positively along its branch; the pressure is
//! p = tr σ / D.
//!
//! Over a whole confined packing at rest, with the wall contacts included (branch from the
//! contact point to the centre), the contact stress is exactly the mean boundary traction:
//! Σ_c b ⊗ f = −Σ_walls x_c ⊗ f_c by each particle's balance of forces, so σ_xx is the force
//! on a wall normal to x over its area.

use granular_core::{Spin, Vector};

use crate::particles::Particles;

/// A D×D tensor, held as 3×3 (in 2D the upper-left 2×2 block; the rest stays zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tensor(pub [[f64; 3]; 3]);

impl Tensor {
    /// The outer product a ⊗ b: component (α, β) = a_α b_β.
    #[must_use]
    pub fn outer<V: Vector>(a: V, b: V) -> Self {
        let mut t = [[0.0; 3]; 3];
        for (r, row) in t.iter_mut().enumerate().take(V::DIM) {
            for (c, value) in row.iter_mut().enumerate().take(V::DIM) {
                *value = a.get(r) * b.get(c);
            }
        }
        Self(t)
    }

    /// Component (α, β).
    #[must_use]
    pub fn get(&self, row: usize, column: usize) -> f64 {
        self.0[row][column]
    }

    /// The trace.
    #[must_use]
    pub fn trace(&self) -> f64 {
        self.0[0][0] + self.0[1][1] + self.0[2][2]
    }

    /// `self + other × scale`.
    #[must_use]
    pub fn add_scaled(mut self, other: &Self, scale: f64) -> Self {
        for (row, other) in self.0.iter_mut().zip(&other.0) {
            for (value, o) in row.iter_mut().zip(other) {
                *value += o * scale;
            }
        }
        self
    }
}

/// An axis-aligned box region [lo, hi] (volume: area in 2D).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Region<V> {
    lo: V,
    hi: V,
}

impl<V: Vector> Region<V> {
    /// The box with corners `lo` < `hi` (componentwise).
    ///
    /// # Errors
    /// A corner not finite, or an empty box.
    pub fn new(lo: V, hi: V) -> Result<Self, granular_core::ParameterError> {
        if !(lo.is_finite() && hi.is_finite()) || (hi - lo).min_element() <= 0.0 {
            return Err(granular_core::ParameterError::Inconsistent {
                what: format!("region corners {lo:?} .. {hi:?} do not span a box"),
            });
        }
        Ok(Self { lo, hi })
    }

    /// Its volume (area in 2D).
    #[must_use]
    pub fn volume(&self) -> f64 {
        (0..V::DIM)
            .map(|k| self.hi.get(k) - self.lo.get(k))
            .product()
    }

    /// Whether `x` lies inside (the low faces included, the high ones not, so that regions
    /// tiling space count every point once).
    #[must_use]
    pub fn contains(&self, x: V) -> bool {
        (0..V::DIM).all(|k| x.get(k) >= self.lo.get(k) && x.get(k) < self.hi.get(k))
    }
}

/// One contact as the stress sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactTerm<V> {
    /// Where the contact lies (it counts in the region that holds this point).
    pub point: V,
    /// From the other body's centre (or a wall's contact point) to this body's centre.
    pub branch: V,
    /// The force on this body.
    pub force: V,
}

/// The two parts of the stress in a region.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stress {
    /// (1/V) Σ b ⊗ f over the contacts whose point lies in the region.
    pub contact: Tensor,
    /// (1/V) Σ m (v − u) ⊗ (v − u) over the particles whose centre lies in the region.
    pub kinetic: Tensor,
}

impl Stress {
    /// contact + kinetic.
    #[must_use]
    pub fn total(&self) -> Tensor {
        self.contact.add_scaled(&self.kinetic, 1.0)
    }
}

/// The contact stress (1/V) Σ b ⊗ f of the `contacts` whose point lies in `region`.
#[must_use]
pub fn contact_stress<V: Vector>(
    contacts: impl IntoIterator<Item = ContactTerm<V>>,
    region: &Region<V>,
) -> Tensor {
    let inv_volume = 1.0 / region.volume();
    contacts
        .into_iter()
        .filter(|c| region.contains(c.point))
        .fold(Tensor::default(), |sum, c| {
            sum.add_scaled(&Tensor::outer(c.branch, c.force), inv_volume)
        })
}

/// The kinetic stress (1/V) Σ m (v − u) ⊗ (v − u) of the movable particles whose centre lies
/// in `region`, about the streaming velocity field `flow` (u(r): a constant such as
/// [`mean_velocity`], or the profile of a shear flow). Its trace over D is n k T; with the
/// collisional or contact part it makes the pressure tensor.
#[must_use]
pub fn kinetic_stress<V: Vector, S: Spin>(
    particles: &Particles<V, S>,
    region: &Region<V>,
    flow: impl Fn(V) -> V,
) -> Tensor {
    let inv_volume = 1.0 / region.volume();
    let p = particles;
    p.positions()
        .iter()
        .zip(p.velocities())
        .zip(p.inv_masses())
        .filter(|((x, _), w)| **w > 0.0 && region.contains(**x))
        .fold(Tensor::default(), |sum, ((x, v), w)| {
            let c = *v - flow(*x);
            sum.add_scaled(&Tensor::outer(c, c), inv_volume / w)
        })
}

/// The mass-weighted mean velocity of the movable particles whose centre lies in `region`
/// (zero if none).
#[must_use]
pub fn mean_velocity<V: Vector, S: Spin>(particles: &Particles<V, S>, region: &Region<V>) -> V {
    let p = particles;
    let (mass, momentum) = p
        .positions()
        .iter()
        .zip(p.velocities())
        .zip(p.inv_masses())
        .filter(|((x, _), w)| **w > 0.0 && region.contains(**x))
        .fold((0.0, V::ZERO), |(m, q), ((_, v), w)| {
            (m + 1.0 / w, q + *v / *w)
        });
    if mass > 0.0 { momentum / mass } else { V::ZERO }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Mass, ParticleInit, Scene};
    use glam::{DVec2, DVec3};

    #[test]
    fn one_compressed_pair_by_hand() {
        // Two disks touching along x at (0.5, 0.5) ± (0.4, 0), repulsion 3 and a tangential
        // force 1 on the right one; region the unit square (area 1). Each body's term is
        // b ⊗ f with b from the other centre: (0.8, 0) ⊗ (3, 1) = [[2.4, 0.8], [0, 0]]; the
        // contact counts once.
        let region = Region::new(DVec2::ZERO, DVec2::ONE).unwrap();
        let c = ContactTerm {
            point: DVec2::new(0.5, 0.5),
            branch: DVec2::new(0.8, 0.0),
            force: DVec2::new(3.0, 1.0),
        };
        let s = contact_stress([c], &region);
        assert!((s.get(0, 0) - 2.4).abs() < 1e-15 && (s.get(0, 1) - 0.8).abs() < 1e-15);
        assert!(s.get(1, 0).abs() < 1e-15 && s.get(1, 1).abs() < 1e-15);
        // Outside the region it does not count.
        let far = ContactTerm {
            point: DVec2::new(1.5, 0.5),
            ..c
        };
        assert_eq!(contact_stress([far], &region), Tensor::default());
    }

    #[test]
    fn kinetic_part_by_hand() {
        // Masses 2 and 1 at v = (1, 0, 0) and (−2, 1, 0): mean velocity (0, 1/3, 0);
        // Σ m c ⊗ c over a box of volume 8: xx = (2·1 + 1·4)/8 = 0.75,
        // yy = (2/9 + 4/9)/8 = 1/12, xy = (2·1·(−1/3) + 1·(−2)(2/3))/8 = −0.25.
        let scene = Scene::<DVec3>::builder()
            .particle(
                ParticleInit::new(DVec3::ZERO, 0.1)
                    .velocity(DVec3::X)
                    .mass(Mass::Given(2.0)),
            )
            .particle(
                ParticleInit::new(DVec3::ONE, 0.1)
                    .velocity(DVec3::new(-2.0, 1.0, 0.0))
                    .mass(Mass::Given(1.0)),
            )
            .build()
            .unwrap();
        let region = Region::new(DVec3::splat(-0.5), DVec3::splat(1.5)).unwrap();
        let u = mean_velocity(scene.particles(), &region);
        assert!((u - DVec3::new(0.0, 1.0 / 3.0, 0.0)).length() < 1e-15);
        let k = kinetic_stress(scene.particles(), &region, |_| u);
        assert!((k.get(0, 0) - 0.75).abs() < 1e-15);
        assert!((k.get(1, 1) - 1.0 / 12.0).abs() < 1e-15);
        assert!((k.get(0, 1) + 0.25).abs() < 1e-15 && (k.get(1, 0) + 0.25).abs() < 1e-15);
        assert!(Region::new(DVec3::ONE, DVec3::ZERO).is_err());
    }
}
