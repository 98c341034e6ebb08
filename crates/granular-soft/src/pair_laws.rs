//! The laws of the engine's contacts per material pair, on [`PairTable`]: particle–particle
//! from the two materials' [`PairMaterial`], particle–wall from the particle's material and
//! the wall's (rigid, named, or — stated by the user — the particle's own).
//!
//! A scene whose particles are all of one material runs on one law (the engine's fast path,
//! no look-up per contact); only a mixture reads the table in the force pass.

use granular_core::ParameterError;
use granular_scene::wall::{ParryVector, SceneWall};
use granular_scene::{Material, MaterialId, PairMaterial, PairTable};

/// Where the law of a particle's contact with one scene wall comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) enum WallSource {
    /// A rigid wall: the particle's material against E → ∞.
    Rigid,
    /// A wall of this scene material.
    Named(MaterialId),
    /// The particle's own pair law (a, a), the wall a body of infinite mass and radius.
    OwnMaterial,
}

/// The laws of particle–wall contacts.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) enum WallLaws<L> {
    /// One law at every wall contact.
    Single(L),
    /// Per scene wall and particle material.
    Materials {
        /// (particle material, 0): against a rigid wall.
        rigid: PairTable<L>,
        /// (particle material, wall material).
        named: PairTable<L>,
        /// The particle–particle table, for walls of the particles' own material.
        own: PairTable<L>,
        /// Per scene wall.
        source: Vec<WallSource>,
    },
}

impl<L> WallLaws<L> {
    /// The law of a particle of material `p` against scene wall `wall`.
    #[inline]
    pub(crate) fn get(&self, wall: usize, p: MaterialId) -> &L {
        match self {
            Self::Single(law) => law,
            Self::Materials {
                rigid,
                named,
                own,
                source,
            } => match source[wall] {
                WallSource::Rigid => rigid.get(p, 0),
                WallSource::Named(w) => named.get(p, w),
                WallSource::OwnMaterial => own.get(p, p),
            },
        }
    }
}

/// The tables a rule gives for a scene's materials: particle pairs, particles against rigid
/// walls, particles against walls of each material.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct MaterialLaws<L> {
    pub(crate) particles: PairTable<L>,
    pub(crate) rigid: PairTable<L>,
    pub(crate) named: PairTable<L>,
}

impl<L: Clone> MaterialLaws<L> {
    /// The tables of `rule` for `materials`.
    pub(crate) fn new(
        materials: &[Material],
        mut rule: impl FnMut(&PairMaterial) -> Result<L, ParameterError>,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            particles: PairTable::particle_pairs(materials, |a, b| rule(&a.pair(b)))?,
            rigid: PairTable::wall_pairs(materials, |p, _| rule(&p.against_rigid()))?,
            named: PairTable::wall_pairs(materials, |p, w| rule(&p.pair(w)))?,
        })
    }

    /// The wall laws for `walls`: each from its own material, or all of the particles' own
    /// material if `own`.
    pub(crate) fn wall_laws<V: ParryVector>(
        &self,
        walls: &[SceneWall<V>],
        own: bool,
    ) -> WallLaws<L> {
        let source = walls
            .iter()
            .map(|w| match (own, w.rigid) {
                (true, _) => WallSource::OwnMaterial,
                (false, true) => WallSource::Rigid,
                (false, false) => WallSource::Named(w.material),
            })
            .collect();
        WallLaws::Materials {
            rigid: self.rigid.clone(),
            named: self.named.clone(),
            own: self.particles.clone(),
            source,
        }
    }
}

/// The one material all `materials` (particle ids) share, if they do.
pub(crate) fn common_material(materials: &[MaterialId]) -> Option<MaterialId> {
    let first = *materials.first()?;
    materials.iter().all(|&m| m == first).then_some(first)
}
