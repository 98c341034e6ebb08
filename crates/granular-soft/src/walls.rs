//! Walls as the soft engine sees them: planes (boxes are split into their faces, so a
//! particle in a corner feels both), drums and parry shapes, each with a list of the
//! particles near it.

use granular_core::Angular;
use granular_scene::wall::{
    Drum, ParryVector, ParryWall, Plane, SceneWall, Wall, WallContact, WallKind,
};

/// One contact surface.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub(crate) enum Surface<V: ParryVector> {
    Plane(Plane<V>),
    Shape(ParryWall<V>),
    Drum(Drum<V>),
}

impl<V: ParryVector> Surface<V> {
    #[inline(always)]
    pub(crate) fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        match self {
            Self::Plane(p) => p.contact(centre, radius, t),
            Self::Shape(s) => s.contact(centre, radius, t),
            Self::Drum(d) => d.contact(centre, radius, t),
        }
    }

    /// The angular velocity of the surface's material (a turning drum's Ω â; zero for the
    /// others), which rolling resistance measures the particle's spin against.
    #[inline(always)]
    pub(crate) fn angular_velocity(&self) -> V::Angular {
        match self {
            Self::Drum(d) => d.angular_velocity(),
            Self::Plane(_) | Self::Shape(_) => V::Angular::ZERO,
        }
    }

    /// Where the surface is at `t`, up to a constant: differences measure how far it moved
    /// (a plane re-anchored by a servo keeps its position here).
    pub(crate) fn offset(&self, t: f64) -> V {
        match self {
            Self::Plane(p) => p.point() + p.motion().offset(t),
            Self::Shape(s) => s.motion().offset(t),
            // A drum's turning leaves its geometry in place: only translation moves it.
            Self::Drum(d) => d.motion().offset(t),
        }
    }
}

/// The surfaces of the scene's walls (each box becomes its faces), with the index of the
/// scene wall each came from.
pub(crate) fn surfaces<V: ParryVector>(walls: &[SceneWall<V>]) -> Vec<(Surface<V>, usize)> {
    let mut out = Vec::new();
    for (w, wall) in walls.iter().enumerate() {
        match &wall.kind {
            WallKind::Plane(p) => out.push((Surface::Plane(*p), w)),
            WallKind::Box(b) => out.extend(b.faces().iter().map(|f| (Surface::Plane(*f), w))),
            WallKind::Shape(s) => out.push((Surface::Shape(s.clone()), w)),
            WallKind::Drum(d) => out.push((Surface::Drum(*d), w)),
        }
    }
    out
}

/// For each surface, the particles within the skin of it, with per-contact history.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct WallLists<V, H> {
    pub(crate) start: Vec<u32>,
    pub(crate) particle: Vec<u32>,
    pub(crate) history: Vec<H>,
    old_start: Vec<u32>,
    old_particle: Vec<u32>,
    old_history: Vec<H>,
    offsets: Vec<V>,
}

impl<V: ParryVector, H: Copy + Default> WallLists<V, H> {
    pub(crate) fn new() -> Self {
        Self {
            start: vec![0],
            particle: Vec::new(),
            history: Vec::new(),
            old_start: vec![0],
            old_particle: Vec::new(),
            old_history: Vec::new(),
            offsets: Vec::new(),
        }
    }

    /// Largest distance any surface has moved since the build.
    pub(crate) fn max_motion(&self, surfaces: &[(Surface<V>, usize)], t: f64) -> f64 {
        surfaces
            .iter()
            .zip(&self.offsets)
            .map(|((s, _), &o)| (s.offset(t) - o).length())
            .fold(0.0, f64::max)
    }

    /// Lists the particles within `skin` of each surface, carrying the history of those
    /// that stay; `renumbered` (new index → index at the previous build) says how the
    /// particles were reordered since. Refuses more entries than u32 offsets can count.
    pub(crate) fn build(
        &mut self,
        surfaces: &[(Surface<V>, usize)],
        positions: &[V],
        radii: &[f64],
        skin: f64,
        t: f64,
        renumbered: Option<&[u32]>,
    ) -> Result<(), crate::error::SoftError> {
        core::mem::swap(&mut self.start, &mut self.old_start);
        core::mem::swap(&mut self.particle, &mut self.old_particle);
        core::mem::swap(&mut self.history, &mut self.old_history);
        self.start.clear();
        self.start.push(0);
        self.particle.clear();
        self.history.clear();
        self.offsets.clear();
        for (k, (s, _)) in surfaces.iter().enumerate() {
            let row = self.particle.len();
            for (i, (&p, &r)) in positions.iter().zip(radii).enumerate() {
                if s.contact(p, r, t).gap < skin {
                    self.particle.push(i as u32);
                    self.history.push(H::default());
                }
            }
            // Carry the history of particles that stay near this surface (rows are sorted).
            if core::mem::size_of::<H>() > 0 && k + 1 < self.old_start.len() {
                let (a, ae) = (self.old_start[k] as usize, self.old_start[k + 1] as usize);
                if let Some(perm) = renumbered {
                    let old_row = &self.old_particle[a..ae];
                    for q in row..self.particle.len() {
                        let old = perm[self.particle[q] as usize];
                        if let Ok(m) = old_row.binary_search(&old) {
                            self.history[q] = self.old_history[a + m];
                        }
                    }
                } else {
                    crate::neighbour::carry_history(
                        &self.old_particle[a..ae],
                        &self.old_history[a..ae],
                        &self.particle[row..],
                        &mut self.history[row..],
                    );
                }
            }
            crate::error::fits_u32(self.particle.len(), "wall-list entries")?;
            self.start.push(self.particle.len() as u32);
            self.offsets.push(s.offset(t));
        }
        Ok(())
    }
}
