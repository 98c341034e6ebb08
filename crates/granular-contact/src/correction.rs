//! Post-stabilisation of the positions (Cline & Pai 2003): the overlaps an inexact velocity
//! solve leaves at the end of a step are removed by a frictionless projection of the
//! positions, leaving the velocities alone.
//!
//! With gaps g_α and normals n_α at the end of the step, the displacements Δx = M⁻¹Jᵀλ that
//! reopen them solve the linear complementarity problem 0 ≤ λ ⊥ g + Wλ ≥ 0 with W = J M⁻¹Jᵀ
//! the normal Delassus operator of the velocity solve. Gauss–Seidel over the contacts solves
//! it; the error to remove is of the solver's tolerance, so few sweeps are needed. A pair
//! correction moves its bodies by m_i Δx_i = −m_j Δx_j, so it leaves the centre of mass (and with it the potential energy in uniform gravity) unchanged; only wall
//! corrections lift it, by the wall penetration. The linearised gap
//! g + n·(Δx_i − Δx_j) is a lower bound of the true one between spheres
//! (|d + δ| ≥ n·(d + δ)), and exact against planes.

use granular_core::Spin;
use granular_scene::Scene;
use granular_scene::wall::{ParryVector, Wall, WallKind};

use crate::contact::{Contact, Partner};

/// One row of the projection: a contact at the end of the step.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Row<V> {
    i: usize,
    j: Option<usize>,
    normal: V,
    gap: f64,
    inv_w: f64,
    lambda: f64,
}

/// Reusable buffers of the projection.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct PositionProjection<V> {
    rows: Vec<Row<V>>,
    shift: Vec<V>,
}

impl<V: ParryVector> PositionProjection<V> {
    pub(crate) fn new() -> Self {
        Self {
            rows: Vec::new(),
            shift: Vec::new(),
        }
    }

    /// Moves the particles of `scene`, at `position` (their end-of-step positions, with
    /// `velocity` for the periodic wrap), so that no candidate contact overlaps by more than
    /// `depth` (linearised), in at most `max_sweeps` Gauss–Seidel sweeps; returns the sweeps
    /// done (0 when no contact overlaps by more than `depth`). `contacts` carry the gaps at
    /// the end of the step, time `t`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn apply<S: Spin>(
        &mut self,
        contacts: &[Contact<V>],
        scene: &Scene<V, S>,
        position: &mut [V],
        velocity: &mut [V],
        inv_mass: &[f64],
        t: f64,
        depth: f64,
        max_sweeps: usize,
    ) -> usize {
        if contacts.iter().all(|c| -c.gap <= depth) {
            return 0;
        }
        self.rows.clear();
        let boundaries = *scene.boundaries();
        let radii = scene.particles().radii();
        let pos = &*position;
        for c in contacts {
            let (j, normal) = match c.partner {
                Partner::Particle(j) => {
                    let d = boundaries.separation(pos[c.i], pos[j], t);
                    let length = d.length();
                    (Some(j), if length > 0.0 { d / length } else { c.normal })
                }
                Partner::Wall { wall, face } => {
                    let w = &scene.walls()[wall];
                    let normal = match &w.kind {
                        WallKind::Plane(plane) => plane.normal(),
                        WallKind::Box(b) => b.faces()[face].normal(),
                        WallKind::Shape(_) | WallKind::Drum(_) => {
                            w.contact(pos[c.i], radii[c.i], t).normal
                        }
                    };
                    (None, normal)
                }
            };
            let w = inv_mass[c.i] + j.map_or(0.0, |j| inv_mass[j]);
            self.rows.push(Row {
                i: c.i,
                j,
                normal,
                gap: c.gap,
                inv_w: 1.0 / w,
                lambda: 0.0,
            });
        }
        self.shift.clear();
        self.shift.resize(pos.len(), V::ZERO);
        let shift = &mut self.shift;
        let gap = |r: &Row<V>, shift: &[V]| {
            let relative = shift[r.i] - r.j.map_or(V::ZERO, |j| shift[j]);
            r.gap + r.normal.dot(relative)
        };
        let mut sweeps = 0;
        while sweeps < max_sweeps {
            for r in &mut self.rows {
                let lambda = (r.lambda - gap(r, shift) * r.inv_w).max(0.0);
                let d = r.normal * (lambda - r.lambda);
                r.lambda = lambda;
                shift[r.i] += d * inv_mass[r.i];
                if let Some(j) = r.j {
                    shift[j] -= d * inv_mass[j];
                }
            }
            sweeps += 1;
            if self.rows.iter().all(|r| -gap(r, shift) <= depth) {
                break;
            }
        }
        for ((q, v), &s) in position
            .iter_mut()
            .zip(velocity.iter_mut())
            .zip(shift.iter())
        {
            *q += s;
            if boundaries.any_periodic() {
                boundaries.wrap(q, v, t);
            }
        }
        sweeps
    }
}
