//! The event-driven engine.
//!
//! Particles fly ballistically (free flight, or parabolas under uniform gravity) between
//! instantaneous binary collisions, processed one at a time in time order.
//!
//! **Two events per particle.** Each particle holds the two earliest events it knows of
//! (collisions with neighbours, wall impacts, re-checks requested by iterative wall
//! queries) and when it leaves its cell; every candidate it does not hold comes no earlier
//! than the second. The [`EventCalendar`] orders the particles by their earliest time.
//! After a particle's trajectory changes, its events are predicted again against every
//! particle in the adjacent cells, and each pair time earlier than the partner's *second*
//! event is recorded by the partner too. Hence every particle's first event is never later
//! than its true next event. An event whose partner collided since the prediction (its
//! collision counter moved) is stale: the particle falls back on its second event — every
//! other candidate is later — or, if that is only a bound (a re-check, or the horizon left
//! by an earlier fall-back), is predicted again.
//!
//! **Delayed states.** A particle's position and velocity are stored at its own time and
//! advanced only when it takes part in an event (and when `advance_to` returns, so the
//! scene is always current for the caller).
//!
//! **Cells.** A grid of cells at least one diameter wide holds the particles; leaving a cell
//! is an event, so neighbours are always in adjacent cells and an event costs O(1)
//! predictions; periodic boundaries wrap at the cell step.

#[cfg(feature = "serde")]
mod checkpoint;
mod laws;
mod predict;
mod process;
mod renumber;
mod shear;

use std::time::Instant;

use granular_collision::{Body, CollisionLaw};
use granular_core::Spin;
use granular_scene::wall::{Flight, Impact, Motion, WallKind};
use granular_scene::{BackwardsInTime, Engine, PairTable, ParryVector, Scene, SceneWall, Wall};

use crate::calendar::{EventCalendar, TournamentTree};
use crate::cells::{CellList, Near, Place};
use crate::collapse::{CollapseDetector, CollapsePolicy, Track};
use crate::error::EventsError;
use crate::stats::Stats;
use laws::Laws;
use shear::Shear;

pub(crate) use predict::{Images, Quadratic, State, bound_above, exit_time};

/// No parted partner (see `EventDriven::parted`).
const NOT_PARTED: (u32, u32) = (u32::MAX, 0);

/// Largest overlap of two particles accepted at the start, relative to their contact
/// distance a_i + a_j (and the largest penetration of a wall, relative to the radius).
///
/// During a run overlaps stay at the roundoff level: a pair found overlapping and
/// approaching collides at once, so an overlap never grows beyond a few ulp of the
/// coordinates (docs/theory.md; checked to 1e-9 σ by the dense-gas tests).
pub const START_TOLERANCE: f64 = 1e-9;

/// Default collisions per particle between two renumberings of the particles in cell
/// order ([`EngineBuilder::renumber_every`]).
pub const DEFAULT_RENUMBER_EVERY: f64 = 10.0;

/// What a particle's next event is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum Kind {
    None,
    Pair,
    Wall,
    Recheck,
}

#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Slot {
    time: f64,
    /// Partner particle or wall index.
    partner: u32,
    /// The partner's collision counter at prediction time.
    count: u32,
    kind: Kind,
}

/// When a particle leaves its cell, along which axis and which way. Kept apart from the
/// [`Slot`]: a crossing leaves the trajectory and so the other predictions valid, and only
/// the newly adjacent layer of cells needs a scan.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Crossing {
    time: f64,
    axis: u8,
    dir: i8,
}

/// A particle's pending predictions, its two earliest events ([`Best`]) and its
/// [`Crossing`], and its place in the cell list, packed into one record of a cache line:
/// an event reads all of it (separate arrays of the predictions cost ≈ 1.4 lines, the
/// place in an array of its own one more per event). The collision counter that dates
/// predictions is in the [`State`], which a neighbour scan reads anyway.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Agenda {
    time: f64,
    cross_time: f64,
    second_time: f64,
    partner: u32,
    count: u32,
    second_partner: u32,
    second_count: u32,
    kind: Kind,
    second_kind: Kind,
    axis: u8,
    dir: i8,
    /// Cell coordinates and the scene's index of the particle.
    place: Place,
}

// One cache line exactly: the place fills the 16 bytes the predictions leave.
const _: () = assert!(core::mem::size_of::<Agenda>() == 64);

impl Agenda {
    const NONE: Self = Self {
        time: f64::INFINITY,
        cross_time: f64::INFINITY,
        second_time: f64::INFINITY,
        partner: 0,
        count: 0,
        second_partner: 0,
        second_count: 0,
        kind: Kind::None,
        second_kind: Kind::None,
        axis: 0,
        dir: 0,
        place: Place {
            cell: [0; 3],
            label: 0,
        },
    };

    #[inline]
    fn slot(&self) -> Slot {
        Slot {
            time: self.time,
            partner: self.partner,
            count: self.count,
            kind: self.kind,
        }
    }

    #[inline]
    fn set_slot(&mut self, s: Slot) {
        (self.time, self.partner, self.count, self.kind) = (s.time, s.partner, s.count, s.kind);
    }

    #[inline]
    fn best(&self) -> Best {
        Best {
            first: self.slot(),
            second: Slot {
                time: self.second_time,
                partner: self.second_partner,
                count: self.second_count,
                kind: self.second_kind,
            },
        }
    }

    #[inline]
    fn set_best(&mut self, b: Best) {
        self.set_slot(b.first);
        let s = b.second;
        (
            self.second_time,
            self.second_partner,
            self.second_count,
            self.second_kind,
        ) = (s.time, s.partner, s.count, s.kind);
    }

    #[inline]
    fn crossing(&self) -> Crossing {
        Crossing {
            time: self.cross_time,
            axis: self.axis,
            dir: self.dir,
        }
    }

    #[inline]
    fn set_crossing(&mut self, c: Crossing) {
        (self.cross_time, self.axis, self.dir) = (c.time, c.axis, c.dir);
    }
}

impl Slot {
    const NONE: Self = Self {
        time: f64::INFINITY,
        partner: 0,
        count: 0,
        kind: Kind::None,
    };

    /// Nothing known beyond `time`.
    const fn horizon(time: f64) -> Self {
        Self {
            time,
            partner: 0,
            count: 0,
            kind: Kind::None,
        }
    }
}

/// A particle's two earliest predicted events. Every candidate event of the particle that
/// is not one of them comes no earlier than the second's time (a `None` second is only
/// that bound), so when the first turns out stale the second is the next event to wait
/// for, without a new scan.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Best {
    first: Slot,
    second: Slot,
}

impl Best {
    const NONE: Self = Self {
        first: Slot::NONE,
        second: Slot::NONE,
    };

    /// Records candidate `s` if it is among the two earliest. Beyond a re-check nothing is
    /// known, so it caps the second.
    #[inline]
    fn offer(&mut self, s: Slot) {
        // The same pair predicted from its other side (roundoff apart): one candidate, at
        // the earlier of the two times, whichever side came first.
        let same = |x: &Slot| x.kind == Kind::Pair && x.partner == s.partner && x.count == s.count;
        if s.kind == Kind::Pair && same(&self.first) {
            self.first.time = self.first.time.min(s.time);
            return;
        }
        if s.kind == Kind::Pair && same(&self.second) {
            if s.time < self.second.time {
                self.second.time = s.time;
                if s.time < self.first.time {
                    core::mem::swap(&mut self.first, &mut self.second);
                }
            }
            return;
        }
        if s.time < self.second.time {
            if s.time < self.first.time {
                self.second = if s.kind == Kind::Recheck {
                    Slot::horizon(s.time)
                } else {
                    self.first
                };
                self.first = s;
            } else {
                self.second = s;
            }
        }
    }
}

/// An event the engine processed (see [`EventDriven::step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Event {
    /// When.
    pub time: f64,
    /// What.
    pub kind: EventKind,
}

/// What kind of event. Particles are named by their index in the scene (the user's
/// numbering), whatever order the engine keeps them in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EventKind {
    /// Particles `i` and `j` collided.
    Collision {
        /// First particle.
        i: usize,
        /// Second particle.
        j: usize,
    },
    /// A particle hit a wall.
    WallCollision {
        /// The particle.
        particle: usize,
        /// The wall (index in the scene).
        wall: usize,
        /// The face of an [`AxisBox`](granular_scene::wall::AxisBox) it hit (index into
        /// its `faces()`, ordered −x, +x, −y, +y(, −z, +z)); `None` for other walls.
        face: Option<usize>,
    },
    /// Particles `i` and `j` touched without approaching (a grazing contact, or a pair left
    /// in contact by a perfectly inelastic collision): no impulse, not counted as a
    /// collision, not seen by the collapse detector.
    Graze {
        /// First particle.
        i: usize,
        /// Second particle.
        j: usize,
    },
    /// A particle moved to the next cell of the cell list.
    CellCrossing {
        /// The particle.
        particle: usize,
    },
    /// A predicted collision whose partner had collided since: predicted again.
    Stale {
        /// The particle.
        particle: usize,
    },
    /// An iterative wall query reached its look-ahead: predicted again.
    Recheck {
        /// The particle.
        particle: usize,
    },
}

/// Builds an [`EventDriven`] engine from a scene and a collision law.
///
/// ```
/// use granular_events::{EventDriven, CollapsePolicy, LazyHeap};
/// use granular_collision::PerfectSlip;
/// use granular_core::Restitution;
/// use granular_scene::{ParticleInit, Scene, SceneWall, wall::Plane};
/// use glam::DVec2;
///
/// let scene = Scene::<DVec2>::builder()
///     .gravity(DVec2::new(0.0, -1.0))
///     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
///     .particle(ParticleInit::new(DVec2::new(0.0, 1.1), 0.1))
///     .build()?;
/// let engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(0.8)?))
///     .on_collapse(CollapsePolicy::Rest)
///     .calendar::<LazyHeap>()
///     .build()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct EngineBuilder<V: ParryVector, S: Spin, L, Q = TournamentTree> {
    scene: Scene<V, S>,
    laws: PairTable<L>,
    wall_laws: PairTable<L>,
    detector: CollapseDetector,
    policy: CollapsePolicy,
    tc: Option<f64>,
    elastic_below: Option<f64>,
    lookahead: Option<f64>,
    spatial_order: bool,
    renumber_every: f64,
    _calendar: core::marker::PhantomData<Q>,
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>> EventDriven<V, S, L> {
    /// A builder for `scene` with `law` for every particle–particle and particle–wall
    /// collision, whatever the materials ([`PairTable::uniform`]); see
    /// [`EngineBuilder::laws`] for a law per material pair.
    #[must_use]
    pub fn builder(scene: Scene<V, S>, law: L) -> EngineBuilder<V, S, L> {
        let materials = scene.materials().len();
        EngineBuilder {
            scene,
            laws: PairTable::uniform(law, materials),
            wall_laws: PairTable::uniform(law, materials),
            detector: CollapseDetector::default(),
            policy: CollapsePolicy::Fail,
            tc: None,
            elastic_below: None,
            lookahead: None,
            spatial_order: true,
            renumber_every: DEFAULT_RENUMBER_EVERY,
            _calendar: core::marker::PhantomData,
        }
    }
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EngineBuilder<V, S, L, Q> {
    /// A different law for every particle–wall collision (the wall is an immovable body).
    #[must_use]
    pub fn wall_law(mut self, law: L) -> Self {
        self.wall_laws = PairTable::uniform(law, self.scene.materials().len());
        self
    }

    /// The particle–particle law per pair of the scene's materials: a collision of
    /// particles of materials a and b uses `laws.get(a, b)` (build the table with
    /// [`PairTable::particle_pairs`] from [`Scene::materials`]).
    ///
    /// ```
    /// use granular_events::EventDriven;
    /// use granular_collision::PerfectSlip;
    /// use granular_core::Restitution;
    /// use granular_scene::{Material, PairTable, ParticleInit, Scene};
    /// use glam::DVec2;
    ///
    /// // Two species, e = 0.9 and 0.5; unlike pairs get √(0.9·0.5).
    /// let scene = Scene::<DVec2>::builder()
    ///     .material(Material::new(1.0, 1.0, 0.25, 0.9)?)
    ///     .material(Material::new(1.0, 1.0, 0.25, 0.5)?)
    ///     .particle(ParticleInit::new(DVec2::new(0.0, 0.0), 0.5))
    ///     .particle(ParticleInit::new(DVec2::new(2.0, 0.0), 0.5).material(1))
    ///     .build()?;
    /// let laws = PairTable::particle_pairs(scene.materials(), |a, b| {
    ///     Restitution::new(a.pair(b).restitution).map(PerfectSlip::new)
    /// })?;
    /// let engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
    ///     .laws(laws)
    ///     .build()?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn laws(mut self, laws: PairTable<L>) -> Self {
        self.laws = laws;
        self
    }

    /// The particle–wall law per (particle material, wall material), from
    /// [`PairTable::wall_pairs`]: a particle of material p hitting a wall of material w
    /// uses `laws.get(p, w)`.
    #[must_use]
    pub fn wall_laws(mut self, laws: PairTable<L>) -> Self {
        self.wall_laws = laws;
        self
    }

    /// The collapse detector's thresholds.
    #[must_use]
    pub fn collapse(mut self, detector: CollapseDetector) -> Self {
        self.detector = detector;
        self
    }

    /// What to do when the detector fires (default: fail).
    #[must_use]
    pub fn on_collapse(mut self, policy: CollapsePolicy) -> Self {
        self.policy = policy;
        self
    }

    /// Runs the TC model from the start: a collision is elastic if either partner collided
    /// less than `t_c` ago.
    #[must_use]
    pub fn tc_model(mut self, t_c: f64) -> Self {
        self.tc = Some(t_c);
        self
    }

    /// Collisions approaching slower than `speed` are elastic, from the start.
    #[must_use]
    pub fn elastic_below(mut self, speed: f64) -> Self {
        self.elastic_below = Some(speed);
        self
    }

    /// Longest look-ahead of iterative wall queries (vibrating walls, parry shapes under
    /// gravity) before a re-check; default a quarter period of the fastest vibrating wall,
    /// else √(a_max/g).
    #[must_use]
    pub fn wall_lookahead(mut self, time: f64) -> Self {
        self.lookahead = Some(time);
        self
    }

    /// Whether the engine numbers its particles internally in cell order (default `true`):
    /// at the start and again every [`renumber_every`](Self::renumber_every) collisions per
    /// particle as they diffuse, so that neighbours in space stay neighbours in memory. The
    /// scene, [`EventDriven::collisions_of`], events and errors keep the user's numbering
    /// either way. Renumbering moves records only, never a state, so the trajectories are
    /// the same bit for bit except for the order of events at equal times.
    #[must_use]
    pub fn spatial_order(mut self, on: bool) -> Self {
        self.spatial_order = on;
        self
    }

    /// Collisions per particle between two renumberings in cell order (default
    /// [`DEFAULT_RENUMBER_EVERY`]; `f64::INFINITY`: only at the start). Each renumbering
    /// costs O(N) moves of records, about as much as a few hundredths of a collision per
    /// particle.
    #[must_use]
    pub fn renumber_every(mut self, collisions_per_particle: f64) -> Self {
        self.renumber_every = collisions_per_particle;
        self
    }

    /// Uses calendar `Q2` (e.g. [`LazyHeap`](crate::LazyHeap)) in place of the default
    /// [`TournamentTree`].
    #[must_use]
    pub fn calendar<Q2: EventCalendar>(self) -> EngineBuilder<V, S, L, Q2> {
        EngineBuilder {
            scene: self.scene,
            laws: self.laws,
            wall_laws: self.wall_laws,
            detector: self.detector,
            policy: self.policy,
            tc: self.tc,
            elastic_below: self.elastic_below,
            lookahead: self.lookahead,
            spatial_order: self.spatial_order,
            renumber_every: self.renumber_every,
            _calendar: core::marker::PhantomData,
        }
    }

    /// Validates the scene for rigid particles and predicts the first events.
    ///
    /// # Errors
    /// Overlapping particles (naming the pair), particles penetrating a wall, non-finite
    /// state, Lees–Edwards boundaries with gravity, walls or fewer than four cells along a
    /// periodic axis, a periodic box shorter than two diameters, a law table that does not
    /// cover the scene's materials, invalid remedy parameters, or a turning wall
    /// ([`EventsError::RotatingWall`]).
    pub fn build(self) -> Result<EventDriven<V, S, L, Q>, EventsError> {
        use granular_core::params::positive;
        let scene = self.scene;
        let policy = self.policy.validated()?;
        let tc = self
            .tc
            .map(|t| positive("TC duration t_c", t))
            .transpose()?;
        let elastic_below = self
            .elastic_below
            .map(|v| positive("threshold speed", v))
            .transpose()?;
        let renumber_every = if self.renumber_every.is_infinite() && self.renumber_every > 0.0 {
            f64::INFINITY
        } else {
            positive(
                "collisions per particle between renumberings",
                self.renumber_every,
            )?
        };
        // A turning drum's surface moves along itself; the collision rule and the resting
        // test see only translating walls.
        if let Some(wall) = scene.walls().iter().position(SceneWall::is_rotating) {
            return Err(EventsError::RotatingWall { wall });
        }
        let p = scene.particles();
        let n = p.len();
        if n >= u32::MAX as usize {
            return Err(EventsError::Unsupported(format!(
                "{n} particles (at most 2³² − 2)"
            )));
        }
        for i in 0..n {
            if !p.positions()[i].is_finite() {
                return Err(EventsError::NotFinite {
                    index: i,
                    what: "position",
                });
            }
            if !p.velocities()[i].is_finite() {
                return Err(EventsError::NotFinite {
                    index: i,
                    what: "velocity",
                });
            }
        }
        let d_max = 2.0 * p.radii().iter().copied().fold(0.0, f64::max);
        let bounds = scene.boundaries();
        let (lo, hi) = bounds.domain.unwrap_or_else(|| region(&scene, d_max));
        let mut periodic = [false; 3];
        periodic[..V::DIM].copy_from_slice(&bounds.periodic[..V::DIM]);
        let length = hi - lo;
        for (a, _) in periodic.iter().enumerate().filter(|(_, p)| **p) {
            if length.get(a) <= 2.0 * d_max {
                return Err(EventsError::Unsupported(format!(
                    "periodic length {} along axis {a} must exceed two diameters ({})",
                    length.get(a),
                    2.0 * d_max
                )));
            }
        }
        let mut cells = CellList::new(lo, hi, d_max.max(1e-300), periodic, 8 * n + 4096);
        let shear = bounds
            .lees_edwards
            .map(|le| sheared(le, &scene, &cells, lo, hi, periodic))
            .transpose()?;
        let places = cells.fill(p.positions());
        let images = Images::new(periodic, length);
        check_start(&scene, &cells, &places, &images)?;
        // Internally the particles are numbered cell by cell (unless told otherwise), so the
        // neighbours an event scans lie in a few runs of memory rather than all over it.
        let mut order: Vec<u32> = (0..n as u32).collect();
        if self.spatial_order {
            order.sort_by_key(|&i| cells.index(places[i as usize].cell));
        }
        let mut rank = vec![0u32; n];
        for (k, &i) in order.iter().enumerate() {
            rank[i as usize] = k as u32;
        }
        let permute = |column: &[f64]| {
            order
                .iter()
                .map(|&i| column[i as usize])
                .collect::<Vec<_>>()
        };
        let state: Vec<State<V>> = order
            .iter()
            .map(|&i| State::new(p.positions()[i as usize], p.velocities()[i as usize], 0.0))
            .collect();
        let positions: Vec<V> = state.iter().map(|s| s.pos).collect();
        cells = CellList::new(lo, hi, d_max.max(1e-300), periodic, 8 * n + 4096);
        let agenda = cells
            .fill(&positions)
            .into_iter()
            .zip(&order)
            .map(|(place, &user)| Agenda {
                place: Place {
                    label: user,
                    ..place
                },
                ..Agenda::NONE
            })
            .collect();
        let gravity = scene.gravity().unwrap_or(V::ZERO);
        let lookahead = self.lookahead.map_or_else(
            || default_lookahead(&scene, d_max),
            |t| positive("wall look-ahead", t).map_err(EventsError::from),
        )?;
        let inv_mass = permute(p.inv_masses());
        let radius = permute(p.radii());
        let kinetic = state
            .iter()
            .zip(&inv_mass)
            .filter(|(_, w)| **w > 0.0)
            .map(|(s, w)| 0.5 * s.vel.length_squared() / w)
            .sum();
        let same = |column: &[f64]| {
            column
                .first()
                .copied()
                .filter(|&a| column.iter().all(|&b| b.to_bits() == a.to_bits()))
        };
        let uniform_body = same(&inv_mass).zip(same(&radius));
        // Without dissipation there is no inelastic collapse: the detector's per-particle
        // history (a cache line read and written for both partners of every collision) is
        // not kept. The wall law only matters when there are walls.
        let laws = Laws::new(&scene, &order, self.laws, self.wall_laws)?;
        let conserves_energy = laws.conserve_energy::<V, S>(!scene.walls().is_empty());
        let (walls, wall_ids) = engine_walls(&scene);
        let has_gravity = gravity.length_squared() > 0.0;
        let pinned = if has_gravity && inv_mass.contains(&0.0) {
            inv_mass.iter().map(|&w| w == 0.0).collect()
        } else {
            Vec::new()
        };
        let all_images = (0..V::DIM).any(|a| periodic[a] && cells.dims[a] < 4);
        let mut engine = EventDriven {
            uniform_body,
            uniform_radius: same(&radius).map(|a| 2.0 * a),
            radius,
            inv_mass,
            inv_inertia: order
                .iter()
                .map(|&i| p.inv_inertias()[i as usize])
                .collect(),
            omega: order.iter().map(|&i| p.omegas()[i as usize]).collect(),
            rank,
            walls,
            wall_ids,
            pinned,
            all_images,
            scratch: Vec::new(),
            parted: Vec::new(),
            halted: None,
            drift_power: 0.0,
            drift_rate: 0.0,
            energy_at: 0.0,
            integral: 0.0,
            scene,
            laws,
            time: 0.0,
            state,
            collisions_high: vec![0; n],
            agenda,
            unwrap: if images.any {
                vec![V::ZERO; n]
            } else {
                Vec::new()
            },
            queue: Q::with_particles(n),
            cells,
            images,
            shear,
            gravity,
            has_gravity,
            lookahead,
            detector: self.detector,
            tracks: if conserves_energy {
                Vec::new()
            } else {
                vec![Track::new(); n]
            },
            last_collision: f64::NEG_INFINITY,
            policy,
            tc,
            elastic_below,
            resting: Vec::new(),
            near: Near::new(),
            kinetic,
            stalled: 0,
            totals: Stats::default(),
            run: Stats::default(),
            renumber_after: if self.spatial_order && renumber_every.is_finite() {
                // At least one collision between renumberings.
                ((renumber_every * n as f64).ceil() as u64).max(1)
            } else {
                u64::MAX
            },
            since_renumbered: 0,
        };
        engine.resync_energy();
        for i in 0..n {
            engine.predict(i);
        }
        Ok(engine)
    }
}

/// The sliding boundary of a scene, if the engine can simulate it: no gravity and no walls
/// (uniform shear flow needs neither), and at least four cells along every periodic axis
/// (the images of a pair within the box are then the nearest ones).
fn sheared<V: ParryVector, S: Spin>(
    le: granular_scene::LeesEdwards,
    scene: &Scene<V, S>,
    cells: &CellList<V>,
    lo: V,
    hi: V,
    periodic: [bool; 3],
) -> Result<Shear, EventsError> {
    if scene.gravity().is_some() || !scene.walls().is_empty() {
        return Err(EventsError::Unsupported(
            "Lees–Edwards boundaries with gravity or walls (uniform shear flow has neither)".into(),
        ));
    }
    for a in (0..V::DIM).filter(|&a| periodic[a]) {
        if cells.dims[a] < 4 {
            return Err(EventsError::Unsupported(format!(
                "Lees–Edwards boundaries need at least four cells of a diameter along periodic \
                 axis {a} (the box holds {})",
                cells.dims[a]
            )));
        }
    }
    Ok(Shear::new(le, lo, hi, periodic))
}

/// The walls of `scene` as the engine handles them, each face of a box a plane of its own,
/// with the scene's wall index and face of each.
type EngineWalls<V> = (Vec<SceneWall<V>>, Vec<(usize, Option<usize>)>);

fn engine_walls<V: ParryVector, S: Spin>(scene: &Scene<V, S>) -> EngineWalls<V> {
    let mut walls = Vec::new();
    let mut ids = Vec::new();
    for (w, wall) in scene.walls().iter().enumerate() {
        if let WallKind::Box(b) = &wall.kind {
            for (f, face) in b.faces().iter().enumerate() {
                walls.push(SceneWall::new(*face).material(wall.material));
                ids.push((w, Some(f)));
            }
        } else {
            walls.push(wall.clone());
            ids.push((w, None));
        }
    }
    (walls, ids)
}

/// The grid region of a scene without a domain: the particles' bounding box and any box
/// container, padded by a diameter.
fn region<V: ParryVector, S: Spin>(scene: &Scene<V, S>, d_max: f64) -> (V, V) {
    let pos = scene.particles().positions();
    let first = pos.first().copied().unwrap_or(V::ZERO);
    let (mut lo, mut hi) = pos
        .iter()
        .fold((first, first), |(l, h), &p| (l.min(p), h.max(p)));
    for w in scene.walls() {
        if let WallKind::Box(b) = &w.kind
            && matches!(b.motion(), Motion::Fixed)
        {
            lo = lo.min(b.lo());
            hi = hi.max(b.hi());
        }
    }
    let pad = V::splat(d_max.max(1e-9 * (hi - lo).max_element()).max(1e-300));
    (lo - pad, hi + pad)
}

fn default_lookahead<V: ParryVector, S: Spin>(
    scene: &Scene<V, S>,
    d_max: f64,
) -> Result<f64, EventsError> {
    let mut t = f64::INFINITY;
    for w in scene.walls() {
        if let Motion::Sinusoidal {
            angular_frequency, ..
        } = w.motion()
        {
            t = t.min(0.25 * core::f64::consts::TAU / angular_frequency);
        }
    }
    if t.is_infinite()
        && let Some(g) = scene.gravity()
    {
        t = (0.5 * d_max / g.length()).sqrt();
    }
    Ok(if t.is_finite() && t > 0.0 {
        t
    } else {
        f64::INFINITY
    })
}

/// Rejects overlapping pairs (the lowest pair first) and particles penetrating walls.
fn check_start<V: ParryVector, S: Spin>(
    scene: &Scene<V, S>,
    cells: &CellList<V>,
    places: &[Place],
    images: &Images<V>,
) -> Result<(), EventsError> {
    let p = scene.particles();
    let (pos, radii) = (p.positions(), p.radii());
    let mut worst: Option<(usize, usize, f64, f64)> = None;
    for i in 0..p.len() {
        cells.for_each_neighbour(i, &places[i], |j| {
            if j > i {
                let sigma = radii[i] + radii[j];
                let d = images.nearest(pos[i] - pos[j]).length();
                let overlap = sigma - d;
                if overlap > START_TOLERANCE * sigma
                    && worst.is_none_or(|(a, b, _, _)| (i, j) < (a, b))
                {
                    worst = Some((i, j, overlap, START_TOLERANCE * sigma));
                }
            }
        });
    }
    if let Some((i, j, overlap, tolerance)) = worst {
        return Err(EventsError::Overlap {
            i,
            j,
            overlap,
            tolerance,
        });
    }
    for (w, wall) in scene.walls().iter().enumerate() {
        for (i, (&x, &a)) in pos.iter().zip(radii).enumerate() {
            let gap = wall.contact(x, a, 0.0).gap;
            if gap < -START_TOLERANCE * a {
                return Err(EventsError::OutsideWall {
                    index: i,
                    wall: w,
                    depth: -gap,
                });
            }
        }
    }
    Ok(())
}

/// The event-driven engine for rigid particles of a [`Scene`], with collision law `L` and
/// event calendar `Q`.
///
/// See the [module documentation](self) for the algorithm and
/// [`EventDriven::builder`] for construction.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "L: serde::Serialize, Q: serde::Serialize",
        deserialize = "L: serde::Deserialize<'de>, Q: serde::Deserialize<'de>"
    ))
)]
pub struct EventDriven<V: ParryVector, S: Spin, L, Q = TournamentTree> {
    scene: Scene<V, S>,
    /// The law of each particle–particle and particle–wall collision.
    laws: Laws<L>,
    time: f64,
    state: Vec<State<V>>,
    radius: Vec<f64>,
    /// The contact distance 2a when all radii are equal (saves a load per neighbour).
    uniform_radius: Option<f64>,
    /// Inverse mass and radius when all particles have the same.
    uniform_body: Option<(f64, f64)>,
    inv_mass: Vec<f64>,
    inv_inertia: Vec<S::InvInertia>,
    omega: Vec<S::Omega<V>>,
    /// The walls as the engine sees them: each face of a box a plane of its own, so that
    /// resting on a floor suppresses that face only.
    walls: Vec<SceneWall<V>>,
    /// The scene's wall and box face of each of [`Self::walls`].
    wall_ids: Vec<(usize, Option<usize>)>,
    /// Immovable particles under gravity (they do not fall); empty when there are none.
    pinned: Vec<bool>,
    /// Whether some periodic axis has fewer than four cells: pairs then try every image.
    all_images: bool,
    /// Scratch: the neighbours of a scan over every image.
    scratch: Vec<u32>,
    /// The partner of each particle's last collision and that partner's collision counter
    /// after it (`u32::MAX`: none). While neither collides again their relative motion is
    /// straight and not approaching, so through the image they touch by they only move
    /// apart: that contact is not predicted again (a pair left touching by e = 0 would
    /// otherwise collide again at once, by roundoff). Another periodic image may still
    /// come round and is predicted as usual. Empty until a collision leaves a pair
    /// touching with no resolved normal speed (e = 0, a graze): other runs read nothing.
    parted: Vec<(u32, u32)>,
    /// The error that stopped a run: every later call is refused with it.
    #[cfg_attr(feature = "serde", serde(skip))]
    halted: Option<EventsError>,
    /// Under gravity, g·Σ m v over the movable particles (the rate of change of E_kin
    /// between events) and Σ m g·a (its rate of change), for the exact ∫E_kin dt.
    drift_power: f64,
    drift_rate: f64,
    /// The time of the last event, which the carried E_kin, its rates and [`Self::integral`]
    /// refer to. A stop at a user time moves [`Self::time`] but not this: what feeds the
    /// run is then the same as had it not stopped.
    energy_at: f64,
    /// ∫E_kin dt from the start to [`Self::energy_at`], summed event by event only (the
    /// totals add the piece up to the current time when a call returns).
    integral: f64,
    /// Internal index of each scene particle (the scene index of an internal particle is
    /// the label of its place in the agenda).
    rank: Vec<u32>,
    /// How often each particle's collision counter [`State::own`] wrapped around: its
    /// collisions are `collisions_high << 32 | own`. Written once per 2³² collisions, so a
    /// collision touches no line for its count beyond the state it writes anyway.
    collisions_high: Vec<u32>,
    agenda: Vec<Agenda>,
    /// What each particle's position lost to periodic wraps (position + this is its
    /// continuous trajectory); empty without periodic axes.
    unwrap: Vec<V>,
    queue: Q,
    cells: CellList<V>,
    images: Images<V>,
    /// The sliding boundary, if any (the slow path of [`shear`]).
    shear: Option<Shear>,
    gravity: V,
    has_gravity: bool,
    lookahead: f64,
    detector: CollapseDetector,
    /// The detector's history of each particle; empty when the laws conserve energy (no
    /// dissipation, no inelastic collapse: only the stall guard runs, which needs none).
    tracks: Vec<Track>,
    /// Time of the last collision, for the stall guard of energy-conserving laws.
    last_collision: f64,
    policy: CollapsePolicy,
    tc: Option<f64>,
    elastic_below: Option<f64>,
    /// Floor normal of each resting particle (zero: flying); empty until one rests.
    resting: Vec<V>,
    /// Scratch: the members of the cells a prediction scans.
    #[cfg_attr(feature = "serde", serde(skip, default = "Near::new"))]
    near: Near,
    kinetic: f64,
    stalled: u64,
    totals: Stats,
    run: Stats,
    /// Particle–particle collisions between two renumberings in cell order (`u64::MAX`:
    /// never).
    renumber_after: u64,
    /// Particle–particle collisions since the last renumbering.
    since_renumbered: u64,
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EventDriven<V, S, L, Q> {
    /// Counts and sums since the engine was built.
    #[must_use]
    pub fn totals(&self) -> &Stats {
        &self.totals
    }

    /// Particle–particle and particle–wall collisions of particle `i` so far; `None` if
    /// there is no particle `i`.
    #[must_use]
    pub fn collisions_of(&self, i: usize) -> Option<u64> {
        let k = *self.rank.get(i)? as usize;
        Some(u64::from(self.collisions_high[k]) << 32 | u64::from(self.state[k].own))
    }

    /// Translational kinetic energy now (kept up to date at every collision).
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        if self.has_gravity {
            return (0..self.state.len())
                .filter(|&i| self.inv_mass[i] > 0.0)
                .map(|i| {
                    let (_, v) = self.state[i].at(self.time, self.accel(i), true);
                    0.5 * v.length_squared() / self.inv_mass[i]
                })
                .sum();
        }
        self.kinetic
    }

    /// The particles' positions now along their continuous trajectories, in the scene's
    /// numbering: the scene's positions are folded back into the periodic box, these are
    /// not (each periodic wrap is counted), as the mean squared displacement needs
    /// ([`mean_squared_displacement`](granular_scene::observables::mean_squared_displacement)).
    #[must_use]
    pub fn unwrapped_positions(&self) -> Vec<V> {
        let mut out = vec![V::ZERO; self.state.len()];
        for k in 0..self.state.len() {
            let (p, _) = self.state[k].at(self.time, self.accel(k), self.has_gravity);
            out[self.user(k)] = p + self.unwrap.get(k).copied().unwrap_or(V::ZERO);
        }
        out
    }

    /// Whether particle `i` is in resting contact with a floor; `None` if there is no
    /// particle `i`.
    #[must_use]
    pub fn is_resting(&self, i: usize) -> Option<bool> {
        let k = *self.rank.get(i)? as usize;
        Some(
            self.resting
                .get(k)
                .is_some_and(|n| n.length_squared() > 0.0),
        )
    }

    /// Potential energy in the scene's gravity now, −Σ m g·r over the movable particles
    /// (zero at the origin, positions as the scene holds them); 0 without gravity.
    #[must_use]
    pub fn potential_energy(&self) -> f64 {
        if !self.has_gravity {
            return 0.0;
        }
        (0..self.state.len())
            .filter(|&i| self.inv_mass[i] > 0.0)
            .map(|i| {
                let (x, _) = self.state[i].at(self.time, self.accel(i), true);
                -self.gravity.dot(x) / self.inv_mass[i]
            })
            .sum()
    }

    /// Pressure from the collision virial over `stats`: (2⟨E_kin⟩/d + Σ J·r/(d Δt))/V.
    ///
    /// # Errors
    /// [`EventsError::Unsupported`] unless the scene is a box periodic along every axis
    /// without walls or gravity: the formula is the pressure of a homogeneous system, and
    /// forces from walls or gravity add virial terms it does not hold.
    pub fn pressure(&self, stats: &Stats) -> Result<f64, EventsError> {
        let b = self.scene.boundaries();
        let periodic = b.periodic[..V::DIM].iter().all(|&p| p);
        match b.domain {
            Some((lo, hi)) if periodic && self.walls.is_empty() && !self.has_gravity => {
                let volume: f64 = (0..V::DIM).map(|a| (hi - lo).get(a)).product();
                Ok(stats.pressure(volume, V::DIM))
            }
            _ => Err(EventsError::Unsupported(
                "the collision-virial pressure needs a box periodic along every axis, without \
                 walls or gravity (their forces add virial terms it does not hold)"
                    .into(),
            )),
        }
    }

    /// Advances to each time of `times` in turn (sampling events at user times) and calls
    /// `sample` with the engine, synchronised there, and the statistics of the interval.
    ///
    /// # Errors
    /// As [`Engine::advance_to`], or the first error `sample` returns.
    pub fn sample_at<E: From<EventsError>>(
        &mut self,
        times: impl IntoIterator<Item = f64>,
        mut sample: impl FnMut(&Self, &Stats) -> Result<(), E>,
    ) -> Result<(), E> {
        for t in times {
            let stats = self.advance_to(t)?;
            sample(self, &stats)?;
        }
        Ok(())
    }

    /// Acceleration of particle `i` (gravity, minus its normal part while resting; none
    /// for an immovable particle).
    #[inline]
    fn accel(&self, i: usize) -> V {
        acceleration(&self.pinned, &self.resting, self.gravity, i)
    }

    /// Brings particle `i` to the current time.
    #[inline]
    fn bring(&mut self, i: usize) {
        let g = self.accel(i);
        let s = &mut self.state[i];
        // Bit comparison: a particle already at the current time needs no update.
        if s.t.to_bits() != self.time.to_bits() {
            let (p, v) = s.at(self.time, g, self.has_gravity);
            (s.pos, s.vel, s.t) = (p, v, self.time);
        }
    }

    /// The scene's index of internal particle `i`.
    #[inline]
    fn user(&self, i: usize) -> usize {
        self.agenda[i].place.label as usize
    }

    /// Radius of particle `i` (no load when all radii are equal).
    #[inline]
    fn radius_of(&self, i: usize) -> f64 {
        self.uniform_radius
            .map_or_else(|| self.radius[i], |d| 0.5 * d)
    }

    fn body(&self, i: usize) -> Body<V, S> {
        // Equal particles (the common case): two loads fewer per partner of a collision.
        let (inv_mass, radius) = self
            .uniform_body
            .unwrap_or_else(|| (self.inv_mass[i], self.radius[i]));
        Body {
            inv_mass,
            radius,
            inv_inertia: self.inv_inertia[i],
            velocity: self.state[i].vel,
            omega: self.omega[i],
        }
    }

    /// Predicts particle `i`'s next events (it is at the current time) and offers its pair
    /// times to its neighbours.
    fn predict(&mut self, i: usize) {
        self.predict_crossing(i);
        self.predict_events(i, None);
    }

    /// When particle `i` (at the current time) leaves its cell.
    fn predict_crossing(&mut self, i: usize) {
        let me = self.state[i];
        let g_i = self.accel(i);
        let mut best = Crossing {
            time: f64::INFINITY,
            axis: 0,
            dir: 0,
        };
        for axis in 0..V::DIM {
            let (lo, hi) = self.cells.faces(&self.agenda[i].place, axis);
            let (s, dir) = exit_time(
                me.pos.get(axis),
                me.vel.get(axis),
                g_i.get(axis),
                lo,
                hi,
                self.has_gravity,
            );
            if self.time + s < best.time {
                best = Crossing {
                    time: self.time + s,
                    axis: axis as u8,
                    dir: dir as i8,
                };
            }
        }
        self.agenda[i].set_crossing(best);
    }

    /// Predicts particle `i`'s collisions and wall events: against all neighbours, or —
    /// after a step along `layer = (axis, dir)` — only against the newly adjacent layer,
    /// keeping the still valid earlier predictions.
    fn predict_events(&mut self, i: usize, layer: Option<(usize, i32)>) {
        if self.in_sliding_row(i) {
            // Next to the sliding boundary (no walls, no gravity in sheared scenes): the
            // sheared scan. Elsewhere the stencil never crosses it, and the plain one holds.
            let start = layer.map_or(Best::NONE, |_| self.agenda[i].best());
            let best = self.scan_sheared(i, start);
            self.set_best(i, best);
            return;
        }
        let layer = layer.filter(|&(axis, _)| self.cells.layers_distinct(axis));
        let mut best = match layer {
            Some(_) => self.agenda[i].best(),
            None => Best::NONE,
        };
        let odd_any = !self.resting.is_empty() || !self.pinned.is_empty();
        let only = match layer {
            Some((axis, dir)) => self
                .cells
                .new_layer(&self.agenda[i].place, axis, dir)
                .map(|l| Some((axis, l))),
            None => Some(None),
        };
        // None: stepped to the edge of a non-periodic axis, no new cells.
        if let Some(only) = only {
            let wraps = self
                .cells
                .gather(self.agenda[i].place.cell, only, &mut self.near);
            let uniform = self.uniform_radius.is_some();
            best = match (self.has_gravity, wraps, uniform) {
                _ if self.all_images => self.scan_all_images(i, best),
                (false, false, true) => self.scan_pairs::<false, false, true>(i, false, best),
                (false, true, true) => self.scan_pairs::<false, true, true>(i, false, best),
                (true, false, true) => self.scan_pairs::<true, false, true>(i, false, best),
                (true, true, true) => self.scan_pairs::<true, true, true>(i, false, best),
                (false, false, false) => self.scan_pairs::<false, false, false>(i, false, best),
                (false, true, false) => self.scan_pairs::<false, true, false>(i, false, best),
                (true, false, false) => self.scan_pairs::<true, false, false>(i, false, best),
                (true, true, false) => self.scan_pairs::<true, true, false>(i, false, best),
            };
            if !self.all_images && !self.near.parts().1.is_empty() {
                best = self.scan_pairs::<true, true, false>(i, true, best);
            }
        }
        if odd_any {
            best = self.predict_accelerated_pairs(i, best);
        }
        if layer.is_some() && best.first.kind != Kind::Recheck {
            // Walls do not change when a particle changes cell.
            self.set_best(i, best);
            return;
        }
        if self.walls.is_empty() {
            self.set_best(i, best);
            return;
        }
        // Read only now: the pair scans change other particles' states, never i's.
        let (now, me, g_i) = (self.time, self.state[i], self.accel(i));
        let a_i = self.radius_of(i);
        let flight = Flight {
            t0: now,
            position: me.pos,
            velocity: me.vel,
            gravity: g_i,
            radius: a_i,
        };
        let floor = self.resting.get(i).copied().unwrap_or(V::ZERO);
        for (w, wall) in self.walls.iter().enumerate() {
            if floor.length_squared() > 0.0 && resting_on(wall, floor, me.pos, a_i, now) {
                continue;
            }
            let horizon = best.second.time.min(now + self.lookahead);
            match wall.time_of_impact(&flight, horizon) {
                Impact::At(t) => best.offer(Slot {
                    time: t.max(now),
                    partner: w as u32,
                    count: 0,
                    kind: Kind::Wall,
                }),
                Impact::NoneBefore(t) => best.offer(Slot {
                    time: t.max(now),
                    partner: 0,
                    count: 0,
                    kind: Kind::Recheck,
                }),
            }
        }
        self.set_best(i, best);
    }

    /// Pair predictions of particle `i` (at the current time) against the gathered
    /// neighbours (the in-place members, or with `spilled` those of crowded cells),
    /// starting from its best events so far; offers each pair time to the partner when it
    /// is earlier than the partner's second event. `GRAVITY`: states are parabolas; `WRAP`:
    /// the stencil crossed a periodic edge, separations need the minimum image; `UNIFORM`:
    /// all radii are equal, one contact distance. (Spilled members come with the general
    /// case, which is correct, only slower.)
    ///
    /// Two passes: the contact quadratic of every neighbour without a branch, keeping the
    /// pairs that touch (so the loads of all neighbours' states overlap instead of waiting
    /// behind mispredicted branches); then roots and bookkeeping for those few.
    #[inline(always)]
    fn scan_pairs<const GRAVITY: bool, const WRAP: bool, const UNIFORM: bool>(
        &mut self,
        i: usize,
        spilled: bool,
        mut best: Best,
    ) -> Best {
        let now = self.time;
        let me = self.state[i];
        let odd_any = !self.resting.is_empty() || !self.pinned.is_empty();
        let count_i = me.own;
        let parted = self.parted.get(i).copied().unwrap_or(NOT_PARTED);
        // Equal radii (the common case): one contact distance, no load of radii at all.
        let (a_i, sigma) = match self.uniform_radius {
            Some(sigma) if UNIFORM => (0.0, sigma),
            _ => (self.radius[i], 0.0),
        };
        let Self {
            state,
            agenda,
            queue,
            images,
            radius,
            resting,
            pinned,
            gravity,
            near,
            ..
        } = self;
        let (g, images) = (*gravity, *images);
        let (inline, spill, touching) = near.parts();
        let near = if spilled { spill } else { inline };
        if touching.len() <= near.len() {
            touching.resize(near.len() + 1, (0, Quadratic::default()));
        }
        // Slices in locals: the stores into `touching` cannot move them, so they stay in
        // registers instead of being reloaded from `self` at every neighbour.
        let (states, out): (&[State<V>], &mut [(u32, Quadratic)]) = (state, touching);
        // Touch every neighbour's state first: a short loop of independent loads puts all
        // their cache misses in flight at once, where the long loop below would have only
        // the few of its iterations that fit in the reorder window. Measured side by side:
        // 1.03–1.06× at N = 32 000 and 1.28× at N = 97 556, for +325 instructions per
        // collision.
        let mut touched = 0.0;
        for &j in near {
            touched += states[j as usize].t;
        }
        core::hint::black_box(touched);
        let mut k = 0;
        for &j in near {
            let (pj, vj) = states[j as usize].at(now, g, GRAVITY);
            let sigma = if UNIFORM {
                sigma
            } else {
                a_i + radius[j as usize]
            };
            let dr = if WRAP {
                images.wrap(me.pos - pj)
            } else {
                me.pos - pj
            };
            let q = Quadratic::of(dr, me.vel - vj, sigma);
            // Written always, kept by advancing: no branch. Without gravity, i's own entry
            // has dv = v_i − v_i = 0 exactly, so b = 0 and it never touches; under gravity
            // that needs i's state to be at `now` exactly, so the test stays.
            out[k] = (j, q);
            k += usize::from(q.touches() & (!GRAVITY || j as usize != i));
        }
        let odd = |k: usize| {
            resting.get(k).is_some_and(|n| n.length_squared() > 0.0)
                || pinned.get(k).is_some_and(|&p| p)
        };
        for &(j, q) in &touching[..k] {
            let j = j as usize;
            let sigma = if UNIFORM { sigma } else { a_i + radius[j] };
            if parted == (j as u32, state[j].own) && q.at_contact(sigma) {
                // Parted by their last collision through this image, neither collided since.
                continue;
            }
            if odd_any && (odd(i) || odd(j)) {
                // A resting or immovable partner has a different acceleration: no longer
                // free flight (see `predict_accelerated_pairs`).
                continue;
            }
            let t = now + q.root();
            best.offer(Slot {
                time: t,
                partner: j as u32,
                count: state[j].own,
                kind: Kind::Pair,
            });
            // `event` bounds the partner's second time: below it the pair time may be news.
            if t < f64::from(state[j].event) {
                let mut theirs = agenda[j].best();
                let first = theirs.first.time;
                theirs.offer(Slot {
                    time: t,
                    partner: i as u32,
                    count: count_i,
                    kind: Kind::Pair,
                });
                agenda[j].set_best(theirs);
                state[j].event = bound_above(theirs.second.time);
                if t < first {
                    queue.set(j, t.min(agenda[j].cross_time));
                }
            }
        }
        best
    }

    /// Pair predictions of particle `i` against the gathered neighbours (in place and
    /// spilled) through every periodic image that can touch, for grids with fewer than four
    /// cells along a periodic axis. There the nearest image when the pair is predicted need
    /// not be the one that collides before either particle leaves its cell. Positions stay
    /// within the box, so separations along a periodic axis lie in (−L, L) and, with
    /// σ < L/2, only the offsets −L, 0, +L can reach contact; other periodic axes take the
    /// minimum image as usual.
    fn scan_all_images(&mut self, i: usize, mut best: Best) -> Best {
        let now = self.time;
        let me = self.state[i];
        let g = self.gravity;
        let mut members = core::mem::take(&mut self.scratch);
        members.clear();
        {
            let (inline, spill, _) = self.near.parts();
            members.extend_from_slice(inline);
            members.extend_from_slice(spill);
        }
        let few: [bool; 3] = core::array::from_fn(|a| {
            a < V::DIM && self.images.any && !self.cells.layers_distinct(a)
        });
        let length = self.images.length;
        for &j in &members {
            let j = j as usize;
            if j == i || self.is_odd(i) || self.is_odd(j) {
                continue;
            }
            let parted = self.parted.get(i) == Some(&(j as u32, self.state[j].own));
            let (pj, vj) = self.state[j].at(now, g, self.has_gravity);
            let sigma = self.radius[i] + self.radius[j];
            let raw = me.pos - pj;
            // Minimum image along the axes of many cells, none yet along the others.
            let mut base = self.images.nearest(raw);
            for a in (0..V::DIM).filter(|&a| few[a]) {
                base.set(a, raw.get(a));
            }
            let dv = me.vel - vj;
            let mut soonest = f64::INFINITY;
            for offset in image_offsets(few) {
                let dr = base + V::from_fn(|a| offset[a] * length.get(a));
                let q = Quadratic::of(dr, dv, sigma);
                // A parted pair skips only the image it collided through.
                if q.touches() && !(parted && q.at_contact(sigma)) {
                    soonest = soonest.min(q.root());
                }
            }
            if soonest.is_finite() {
                best = self.offer_pair(i, j, now + soonest, best);
            }
        }
        self.scratch = members;
        best
    }

    /// Offers the pair time `t` of `i` and `j` to both (to `j` only where it is news).
    fn offer_pair(&mut self, i: usize, j: usize, t: f64, mut best: Best) -> Best {
        best.offer(Slot {
            time: t,
            partner: j as u32,
            count: self.state[j].own,
            kind: Kind::Pair,
        });
        if t < f64::from(self.state[j].event) {
            let mut theirs = self.agenda[j].best();
            let first = theirs.first.time;
            theirs.offer(Slot {
                time: t,
                partner: i as u32,
                count: self.state[i].own,
                kind: Kind::Pair,
            });
            self.agenda[j].set_best(theirs);
            self.state[j].event = bound_above(theirs.second.time);
            if t < first {
                self.queue.set(j, t.min(self.agenda[j].cross_time));
            }
        }
        best
    }

    /// Whether particle `i` accelerates differently from the scene's gravity (resting on
    /// a floor, or immovable under gravity).
    #[inline]
    fn is_odd(&self, i: usize) -> bool {
        self.resting
            .get(i)
            .is_some_and(|n| n.length_squared() > 0.0)
            || self.pinned.get(i).is_some_and(|&p| p)
    }

    /// Makes `best` particle `i`'s predicted events and files the first in the calendar.
    #[inline]
    fn set_best(&mut self, i: usize, best: Best) {
        self.agenda[i].set_best(best);
        self.state[i].event = bound_above(best.second.time);
        self.queue
            .set(i, best.first.time.min(self.agenda[i].cross_time));
    }

    /// Copies every particle, as it is at the current time, into the scene. The delayed
    /// states are read, not advanced: a stop leaves the run as it would have been without
    /// it, bit for bit (advancing a state to the stop rounds differently from flying past).
    fn synchronise(&mut self) {
        let t = self.time;
        let bounds = *self.scene.boundaries();
        let (pinned, resting, gravity) = (&self.pinned, &self.resting, self.gravity);
        let p = self.scene.particles_mut();
        let (pos, vel) = p.kinematics_mut();
        for (k, (s, a)) in self.state.iter().zip(&self.agenda).enumerate() {
            let i = a.place.label as usize;
            // Bit comparison: a particle at the current time is copied as it is.
            (pos[i], vel[i]) = if s.t.to_bits() == t.to_bits() {
                (s.pos, s.vel)
            } else {
                let g = acceleration(pinned, resting, gravity, k);
                s.at(t, g, self.has_gravity)
            };
            // Through a sliding boundary the velocity changes with the position.
            bounds.wrap(&mut pos[i], &mut vel[i], t);
        }
        if S::ROTATES {
            let omegas = p.omegas_mut();
            for (w, a) in self.omega.iter().zip(&self.agenda) {
                omegas[a.place.label as usize] = *w;
            }
        }
    }

    fn process(&mut self, i: usize) -> Result<EventKind, EventsError> {
        if let Some(next) = self.queue.likely_next() {
            // Start loading the records of the next event now: their misses then overlap
            // with this event's work instead of opening the next one. Measured side by side:
            // 1.035× at N = 32 000, 1.043× at N = 97 556.
            core::hint::black_box(self.agenda[next].time + self.state[next].t);
        }
        let slot = self.agenda[i].slot();
        self.run.events += 1;
        let crossing = self.agenda[i].crossing();
        if crossing.time <= slot.time {
            self.run.crossings += 1;
            self.bring(i);
            let (axis, dir) = (usize::from(crossing.axis), i32::from(crossing.dir));
            let shift = self.cells.step(i, &mut self.agenda[i].place, axis, dir);
            if shift != 0.0 {
                let s = &mut self.state[i];
                s.pos.set(axis, s.pos.get(axis) + shift);
                let u = &mut self.unwrap[i];
                u.set(axis, u.get(axis) - shift);
            }
            if shift != 0.0 && self.shear.is_some_and(|sh| sh.gradient == axis) {
                self.slide(i, shift);
                self.predict(i);
                return Ok(EventKind::CellCrossing { particle: i });
            }
            self.predict_crossing(i);
            self.predict_events(i, Some((axis, dir)));
            return Ok(EventKind::CellCrossing { particle: i });
        }
        Ok(match slot.kind {
            Kind::None if slot.time == f64::INFINITY => {
                self.set_best(i, Best::NONE);
                EventKind::Recheck { particle: i }
            }
            Kind::None => {
                // The horizon of what was known: predict again.
                self.bring(i);
                self.predict_events(i, None);
                EventKind::Recheck { particle: i }
            }
            Kind::Pair => {
                let j = slot.partner as usize;
                if self.state[j].own == slot.count {
                    if self.pair_collision(i, j)? {
                        EventKind::Collision { i, j }
                    } else {
                        EventKind::Graze { i, j }
                    }
                } else {
                    self.run.stale += 1;
                    let second = self.agenda[i].best().second;
                    if matches!(second.kind, Kind::Pair | Kind::Wall) {
                        // Every other candidate comes later than the second: it is next.
                        self.set_best(
                            i,
                            Best {
                                first: second,
                                second: Slot::horizon(second.time),
                            },
                        );
                    } else {
                        self.bring(i);
                        self.predict_events(i, None);
                    }
                    EventKind::Stale { particle: i }
                }
            }
            Kind::Wall => {
                self.wall_collision(i, slot.partner as usize)?;
                EventKind::WallCollision {
                    particle: i,
                    wall: slot.partner as usize,
                    face: None,
                }
            }
            Kind::Recheck => {
                self.bring(i);
                self.predict_events(i, None);
                EventKind::Recheck { particle: i }
            }
        })
    }

    /// Processes the earliest event if it happens no later than `limit` (`f64::INFINITY`:
    /// whenever it comes) and returns it; `None` (and nothing done) otherwise, also when no
    /// event lies ahead at all. For event logs: unlike [`advance_to`](Engine::advance_to)
    /// it leaves the other particles' states delayed, so [`scene`](Engine::scene) is
    /// current only after the next `advance_to`.
    ///
    /// # Errors
    /// A NaN or −∞ `limit` ([`EventsError::BackwardsInTime`], nothing done), else as
    /// [`advance_to`](Engine::advance_to).
    pub fn step(&mut self, limit: f64) -> Result<Option<Event>, EventsError> {
        if let Some(cause) = &self.halted {
            return Err(EventsError::Halted(Box::new(cause.clone())));
        }
        if limit.is_nan() || limit == f64::NEG_INFINITY {
            return Err(BackwardsInTime {
                now: self.time,
                target: limit,
            }
            .into());
        }
        self.renumber_if_due();
        let Some((i, t)) = self.queue.earliest() else {
            return Ok(None);
        };
        if t > limit || t == f64::INFINITY {
            return Ok(None);
        }
        self.open_run(t);
        self.kinetic_step(t);
        self.time = t;
        let kind = self.process(i);
        self.close_run();
        if let Err(e) = &kind {
            self.halt(e);
        }
        Ok(Some(Event {
            time: t,
            kind: self.in_user_numbering(kind?),
        }))
    }

    /// Stops the engine after error `e` of a run: the scene shows the state at the error,
    /// and every later call is refused with the error (a retry would run on predictions the
    /// failed event left stale).
    #[cold]
    fn halt(&mut self, e: &EventsError) {
        self.synchronise();
        self.halted = Some(e.clone());
    }

    /// E_kin and its rate of change under gravity computed afresh from the states, at the
    /// start (they are then carried from event to event, stops or not).
    fn resync_energy(&mut self) {
        let (mut kinetic, mut power, mut rate) = (0.0, 0.0, 0.0);
        for i in (0..self.state.len()).filter(|&i| self.inv_mass[i] > 0.0) {
            let a = self.accel(i);
            let (_, v) = self.state[i].at(self.energy_at, a, self.has_gravity);
            let m = 1.0 / self.inv_mass[i];
            kinetic += 0.5 * m * v.length_squared();
            power += m * self.gravity.dot(v);
            rate += m * self.gravity.dot(a);
        }
        self.kinetic = kinetic;
        (self.drift_power, self.drift_rate) = if self.has_gravity {
            (power, rate)
        } else {
            (0.0, 0.0)
        };
    }
}

/// Acceleration of particle `i`: `gravity`, minus its normal part while the particle
/// rests on a floor of normal `resting[i]`; none for an immovable particle.
#[inline]
fn acceleration<V: ParryVector>(pinned: &[bool], resting: &[V], gravity: V, i: usize) -> V {
    if pinned.get(i).is_some_and(|&p| p) {
        return V::ZERO;
    }
    match resting.get(i) {
        Some(&n) if n.length_squared() > 0.0 => gravity - n * gravity.dot(n),
        _ => gravity,
    }
}

/// The image offsets (in box lengths) to try: −1, 0, +1 along the `few` axes, 0 elsewhere.
fn image_offsets(few: [bool; 3]) -> impl Iterator<Item = [f64; 3]> {
    let span = move |a: usize| if few[a] { -1..=1 } else { 0..=0 };
    span(0).flat_map(move |x| {
        span(1).flat_map(move |y| span(2).map(move |z| [f64::from(x), f64::from(y), f64::from(z)]))
    })
}

/// True if `wall` is the floor of normal `floor` on which the particle rests.
fn resting_on<V: ParryVector>(wall: &SceneWall<V>, floor: V, pos: V, radius: f64, t: f64) -> bool {
    let c = wall.contact(pos, radius, t);
    c.gap <= 1e-9 * radius && (c.normal - floor).length_squared() < 1e-18
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> Engine<V, S>
    for EventDriven<V, S, L, Q>
{
    type Stats = Stats;
    type Error = EventsError;

    fn scene(&self) -> &Scene<V, S> {
        &self.scene
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn advance_to(&mut self, t: f64) -> Result<Stats, EventsError> {
        if let Some(cause) = &self.halted {
            return Err(EventsError::Halted(Box::new(cause.clone())));
        }
        BackwardsInTime::check(self.time, t)?;
        let clock = Instant::now();
        self.open_run(self.time);
        // Collisions add their virial tensor to the totals; the interval's is the change.
        let tensor_before = self.totals.virial_tensor;
        let result = self.run_until(t);
        if result.is_ok() {
            self.time = t;
        }
        self.synchronise();
        self.run.wall_seconds = clock.elapsed().as_secs_f64();
        self.close_run();
        let rows = self.totals.virial_tensor.0.iter().zip(&tensor_before.0);
        for (out, (now, before)) in self.run.virial_tensor.0.iter_mut().zip(rows) {
            for (x, (a, b)) in out.iter_mut().zip(now.iter().zip(before)) {
                *x = a - b;
            }
        }
        if let Err(e) = &result {
            self.halted = Some(e.clone());
        }
        result.map(|()| self.run)
    }
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EventDriven<V, S, L, Q> {
    fn run_until(&mut self, t_end: f64) -> Result<(), EventsError> {
        loop {
            self.renumber_if_due();
            let Some((i, t)) = self.queue.earliest() else {
                break;
            };
            if t > t_end {
                break;
            }
            self.kinetic_step(t);
            self.time = t;
            self.process(i)?;
        }
        Ok(())
    }

    /// Accumulates ∫E_kin dt up to the event at `t` and carries E_kin there. Under gravity
    /// E_kin changes between events too: dE_kin/dt = g·Σ m v = P and dP/dt = Σ m g·a = R
    /// are carried along, so that E_kin(t₀ + s) = E_kin + P s + R s²/2 is integrated
    /// exactly.
    #[inline]
    fn kinetic_step(&mut self, t: f64) {
        let s = t - self.energy_at;
        let piece = self.kinetic_integral_over(s);
        self.run.kinetic_integral += piece;
        self.integral += piece;
        if self.has_gravity {
            let (p, r) = (self.drift_power, self.drift_rate);
            self.kinetic += s * (p + 0.5 * s * r);
            self.drift_power += s * r;
        }
        self.energy_at = t;
    }

    /// ∫E_kin dt over the time `s` after the last event (no event in between).
    #[inline]
    fn kinetic_integral_over(&self, s: f64) -> f64 {
        if self.has_gravity {
            let (p, r) = (self.drift_power, self.drift_rate);
            s * (self.kinetic + s * (0.5 * p + s * r / 6.0))
        } else {
            self.kinetic * s
        }
    }

    /// Starts the statistics of a call that may run to `end`. Its ∫E_kin dt starts at the
    /// current time, which may lie after the last event (a stop): the part from that event
    /// to now, counted by the previous call, is taken off in advance, so that the events
    /// add their pieces as they would without the stop.
    fn open_run(&mut self, end: f64) {
        self.run = Stats {
            start: self.time,
            end,
            kinetic_integral: -self.kinetic_integral_over(self.time - self.energy_at),
            ..Stats::default()
        };
    }

    /// Ends the statistics of a call at the current time: the piece of ∫E_kin dt since the
    /// last event is added to the interval and to the totals, without entering the sums the
    /// events carry on.
    fn close_run(&mut self) {
        let tail = self.kinetic_integral_over(self.time - self.energy_at);
        self.run.kinetic_integral += tail;
        self.run.end = self.time;
        self.totals.absorb_counts(&self.run);
        self.totals.kinetic_integral = self.integral + tail;
    }
}
