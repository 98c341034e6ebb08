//! What a run of the event-driven engine reports.

use granular_scene::stress::Tensor;

/// Counts and sums over one call of `advance_to` (or, from
/// [`EventDriven::totals`](crate::EventDriven::totals), since the engine started).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Simulated start time.
    pub start: f64,
    /// Simulated end time.
    pub end: f64,
    /// Events processed (collisions, cell crossings, stale predictions, re-checks).
    pub events: u64,
    /// Particle–particle collisions.
    pub collisions: u64,
    /// Particle–wall collisions.
    pub wall_collisions: u64,
    /// Cell crossings.
    pub crossings: u64,
    /// Predictions found stale (a partner collided since) when they came up.
    pub stale: u64,
    /// Pair contacts without approach ([`EventKind::Graze`](crate::EventKind::Graze)): no
    /// impulse, not collisions.
    pub grazes: u64,
    /// Collision virial Σ J·r_ij over particle–particle collisions (J the impulse on i,
    /// r_ij = r_i − r_j at contact).
    pub virial: f64,
    /// Collision virial tensor Σ r_ij,a J_b over particle–particle collisions (its trace is
    /// [`virial`](Self::virial)); only the first d rows and columns are used.
    pub virial_tensor: Tensor,
    /// Kinetic energy dissipated by collisions, and by floors stopping the normal motion of
    /// particles resting on them.
    pub dissipated: f64,
    /// ∫ E_kin dt of the translational kinetic energy, exact also under gravity (between
    /// events E_kin is then a quadratic in time).
    pub kinetic_integral: f64,
    /// Wall-clock seconds spent.
    pub wall_seconds: f64,
}

impl Stats {
    /// Simulated time covered.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Collisions (particle–particle and particle–wall).
    #[must_use]
    pub fn all_collisions(&self) -> u64 {
        self.collisions + self.wall_collisions
    }

    /// Collisions per wall-clock second.
    #[must_use]
    pub fn collisions_per_second(&self) -> f64 {
        self.all_collisions() as f64 / self.wall_seconds.max(f64::MIN_POSITIVE)
    }

    /// Events per wall-clock second.
    #[must_use]
    pub fn events_per_second(&self) -> f64 {
        self.events as f64 / self.wall_seconds.max(f64::MIN_POSITIVE)
    }

    /// Mean free time of `particles` particles: N Δt / (2 × pair collisions), each pair
    /// collision counting for both partners (∞ without collisions).
    #[must_use]
    pub fn mean_free_time(&self, particles: usize) -> f64 {
        if self.collisions == 0 {
            return f64::INFINITY;
        }
        particles as f64 * self.duration() / (2.0 * self.collisions as f64)
    }

    /// Time average of the translational kinetic energy.
    #[must_use]
    pub fn mean_kinetic_energy(&self) -> f64 {
        self.kinetic_integral / self.duration()
    }

    /// Pressure of a `dim`-dimensional system of volume `volume` from the collision virial:
    /// P = (2 ⟨E_kin⟩/d + Σ J·r_ij / (d Δt)) / V, i.e. ρkT + Σ δp·r_ij/(d V Δt).
    #[must_use]
    pub fn pressure(&self, volume: f64, dim: usize) -> f64 {
        let d = dim as f64;
        (2.0 * self.mean_kinetic_energy() / d + self.virial / (d * self.duration())) / volume
    }

    /// The collisional part of the pressure tensor over the interval, Σ r_ij,a J_b /(V Δt)
    /// for a system of volume `volume`: the momentum the collisions carry across a plane,
    /// per area and time. Add the kinetic part
    /// ([`kinetic_stress`](granular_scene::stress::kinetic_stress),
    /// averaged over the interval) for the pressure tensor.
    #[must_use]
    pub fn collisional_pressure_tensor(&self, volume: f64) -> Tensor {
        let scale = 1.0 / (volume * self.duration());
        Tensor(self.virial_tensor.0.map(|row| row.map(|x| x * scale)))
    }

    /// Adds the counts and sums of `other` (a later interval) to these.
    pub fn absorb(&mut self, other: &Self) {
        self.absorb_counts(other);
        self.virial += other.virial;
        self.dissipated += other.dissipated;
        self.kinetic_integral += other.kinetic_integral;
        for (row, other_row) in self.virial_tensor.0.iter_mut().zip(&other.virial_tensor.0) {
            for (x, y) in row.iter_mut().zip(other_row) {
                *x += y;
            }
        }
    }

    /// [`absorb`](Self::absorb) of the counts only. The engine adds the sums to its totals
    /// event by event, so that the totals do not depend on where calls stopped (a sum split
    /// in two and added is not bitwise the unsplit sum).
    #[inline]
    pub(crate) fn absorb_counts(&mut self, other: &Self) {
        self.end = other.end;
        self.events += other.events;
        self.collisions += other.collisions;
        self.wall_collisions += other.wall_collisions;
        self.crossings += other.crossings;
        self.stale += other.stale;
        self.grazes += other.grazes;
        self.wall_seconds += other.wall_seconds;
    }
}
