//! The collision law of each contact, from the tables per material pair.
//!
//! A scene whose particles are all of one material (and whose walls are all of one
//! material) needs one particle law and one wall law: the engine then keeps those two and
//! no material column, so a collision reads the law it always read. Only a mixture keeps
//! the tables and each particle's material id (two small loads more per collision).

use granular_collision::{CollisionLaw, PerfectSlip};
use granular_core::{Restitution, Spin};
use granular_scene::{Material, MaterialId, PairTable, ParryVector, Scene};

use crate::error::EventsError;

/// The laws an engine applies.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Laws<L> {
    /// The particle law when one serves every pair, else the table's (0, 0) entry.
    pair: L,
    /// The particle–particle table when particles of different materials exist.
    pair_table: Option<PairTable<L>>,
    /// The wall law when one serves every particle–wall pair.
    wall: L,
    /// The particle–wall table when more than one (particle, wall) material pair exists.
    wall_table: Option<PairTable<L>>,
    /// Material of each particle in the engine's numbering; empty when neither table is
    /// kept.
    pub material: Vec<MaterialId>,
}

impl<L: Copy> Laws<L> {
    /// The laws of `scene` from the tables (particles in the engine's numbering `order`).
    ///
    /// # Errors
    /// [`EventsError::LawTable`] when a table covers fewer materials than the scene uses.
    pub fn new<V: ParryVector, S: Spin>(
        scene: &Scene<V, S>,
        order: &[u32],
        pairs: PairTable<L>,
        walls: PairTable<L>,
    ) -> Result<Self, EventsError> {
        let ids = scene.particles().materials();
        let wall_ids: Vec<MaterialId> = scene.walls().iter().map(|w| w.material).collect();
        let highest = |column: &[MaterialId]| column.iter().copied().max();
        let check = |table: &PairTable<L>, what: &'static str, used: Option<MaterialId>| match used
        {
            Some(m) if usize::from(m) >= table.materials() => Err(EventsError::LawTable {
                what,
                material: m,
                materials: table.materials(),
            }),
            _ => Ok(()),
        };
        check(&pairs, "particle–particle", highest(ids))?;
        let used_by_walls = highest(ids).max(highest(&wall_ids));
        if !wall_ids.is_empty() {
            check(&walls, "particle–wall", used_by_walls)?;
        }
        let one = |column: &[MaterialId]| {
            let first = column.first().copied().unwrap_or(0);
            column.iter().all(|&m| m == first).then_some(first)
        };
        let (particle_one, wall_one) = (one(ids), one(&wall_ids));
        let pair = *pairs.get(particle_one.unwrap_or(0), particle_one.unwrap_or(0));
        let wall = *walls.get(
            particle_one
                .unwrap_or(0)
                .min(walls.materials() as MaterialId - 1),
            wall_one
                .unwrap_or(0)
                .min(walls.materials() as MaterialId - 1),
        );
        let wall_uniform = wall_ids.is_empty() || (particle_one.is_some() && wall_one.is_some());
        let keep_column = particle_one.is_none() || !wall_uniform;
        Ok(Self {
            pair,
            pair_table: particle_one.is_none().then_some(pairs),
            wall,
            wall_table: (!wall_uniform).then_some(walls),
            material: if keep_column {
                order.iter().map(|&i| ids[i as usize]).collect()
            } else {
                Vec::new()
            },
        })
    }

    /// The law of a collision of particles `i` and `j` (engine numbering).
    #[inline]
    pub fn pair(&self, i: usize, j: usize) -> &L {
        match &self.pair_table {
            None => &self.pair,
            Some(t) => t.get(self.material[i], self.material[j]),
        }
    }

    /// The law of particle `i` (engine numbering) hitting a wall of material `wall`.
    #[inline]
    pub fn wall(&self, i: usize, wall: MaterialId) -> &L {
        match &self.wall_table {
            None => &self.wall,
            Some(t) => {
                let p = self.material.get(i).copied().unwrap_or(0);
                t.get(p, wall)
            }
        }
    }

    /// Whether every law the scene can use conserves energy (no collapse is possible).
    pub fn conserve_energy<V: ParryVector, S: Spin>(&self, walls: bool) -> bool
    where
        L: CollisionLaw<V, S>,
    {
        let all = |table: &Option<PairTable<L>>, one: &L| match table {
            None => one.conserves_energy(),
            Some(t) => t.iter().all(|l| l.conserves_energy()),
        };
        all(&self.pair_table, &self.pair) && (!walls || all(&self.wall_table, &self.wall))
    }
}

impl<V: ParryVector, S: Spin> super::EventDriven<V, S, PerfectSlip> {
    /// A builder for `scene` with frictionless collisions whose restitution comes from the
    /// scene's materials: √(e_a e_b) for particles of materials a and b and for a particle
    /// of material a hitting a wall of material b ([`Material::pair`]), so a mixture of
    /// species needs no table of the user's.
    ///
    /// ```
    /// use granular_events::EventDriven;
    /// use granular_scene::{Material, ParticleInit, Scene};
    /// use glam::DVec2;
    ///
    /// let scene = Scene::<DVec2>::builder()
    ///     .material(Material::new(1.0, 1.0, 0.25, 0.9)?)
    ///     .material(Material::new(1.0, 1.0, 0.25, 0.5)?)
    ///     .particle(ParticleInit::new(DVec2::new(0.0, 0.0), 0.5))
    ///     .particle(ParticleInit::new(DVec2::new(2.0, 0.0), 0.5).material(1))
    ///     .build()?;
    /// let engine = EventDriven::from_materials(scene)?.build()?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// None for a validated scene (its materials' restitutions are valid); the error is
    /// the one a restitution outside [0, 1] would give.
    pub fn from_materials(
        scene: Scene<V, S>,
    ) -> Result<super::EngineBuilder<V, S, PerfectSlip>, EventsError> {
        let rule = |a: &Material, b: &Material| {
            Restitution::new(a.pair(b).restitution).map(PerfectSlip::new)
        };
        let pairs = PairTable::particle_pairs(scene.materials(), rule)?;
        let walls = PairTable::wall_pairs(scene.materials(), rule)?;
        Ok(Self::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
            .laws(pairs)
            .wall_laws(walls))
    }
}
