//! The time-step check, run at every Verlet-list rebuild on the current state.
//!
//! Two kinds of limit, the smallest of which must not be below dt:
//! - the head-on contact time t_c of each particle against an equal partner and against a
//!   wall, at the fastest approach the current velocities allow (the two fastest particles'
//!   speeds added; a particle's and the fastest wall's), limit t_c/5: the collisions that
//!   can start before the next rebuild;
//! - every spring–dashpot (k, γ) of the law moving a mass m: the normal and tangential
//!   springs of each touching contact at its current overlap, and of each particle at zero
//!   overlap (springs that do not stiffen with overlap bind before any contact exists). Its
//!   limit is the smaller of t_c/5 for that linear spring–dashpot, t_c = π/√(ω₀² − β²)
//!   (ω₀² = k/m, β = γ/2m; none when overdamped), and half the stability limit of a damped
//!   oscillator under a kick–drift scheme, 2/Ω with Ω = β + √(ω₀² + β²) (docs/theory.md).
//!
//! The tangential spring moves the tangential effective mass, 1/m_t = Σ (1/m + a²/I) over the
//! two bodies (7/(2m) for two equal solid spheres). The rolling torque of type A has no spring.

use core::f64::consts::PI;

use granular_core::Spin;
use granular_scene::MaterialId;
use granular_scene::wall::ParryVector;

use super::SoftEngine;
use crate::error::SoftError;
use crate::integrator::Integrator;
use crate::law::{ContactForce, PairProperties, Stiffness};

/// The largest step a spring k with dashpot γ on mass m allows (∞ without either).
pub(crate) fn mode_limit(k: f64, gamma: f64, mass: f64) -> f64 {
    if mass.is_nan() || mass <= 0.0 || (k <= 0.0 && gamma <= 0.0) {
        return f64::INFINITY;
    }
    let beta = 0.5 * gamma / mass;
    let w0sq = k / mass;
    let stability = 1.0 / (beta + (w0sq + beta * beta).sqrt());
    let damped = w0sq - beta * beta;
    let oscillation = if damped > 0.0 {
        PI / damped.sqrt() / 5.0
    } else {
        f64::INFINITY
    };
    oscillation.min(stability)
}

/// What set a limit.
#[derive(Debug, Clone, Copy)]
enum Source {
    HeadOn {
        particle: usize,
        wall: bool,
        speed: f64,
        contact_time: f64,
    },
    Spring {
        tangential: bool,
        particle: usize,
        partner: Partner,
        overlap: f64,
        stiffness: f64,
        damping: f64,
        mass: f64,
    },
}

/// The other body of a spring.
#[derive(Debug, Clone, Copy)]
enum Partner {
    EqualParticle,
    AnyWall,
    Particle(usize),
    Wall(usize),
}

/// The smallest limit so far and what set it.
#[derive(Debug, Clone, Copy)]
struct Tightest {
    limit: f64,
    source: Option<Source>,
}

impl Tightest {
    fn offer(&mut self, limit: f64, source: impl FnOnce() -> Source) {
        if limit < self.limit {
            self.limit = limit;
            self.source = Some(source());
        }
    }

    /// Both springs of `s`, the normal one on `mass`, the tangential one on `tangential_mass`.
    fn springs(
        &mut self,
        s: &Stiffness,
        mass: f64,
        tangential_mass: f64,
        particle: usize,
        partner: Partner,
        overlap: f64,
    ) {
        let normal = mode_limit(s.normal, s.normal_damping, mass);
        self.offer(normal, || Source::Spring {
            tangential: false,
            particle,
            partner,
            overlap,
            stiffness: s.normal,
            damping: s.normal_damping,
            mass,
        });
        let tangential = mode_limit(s.tangential, s.tangential_damping, tangential_mass);
        self.offer(tangential, || Source::Spring {
            tangential: true,
            particle,
            partner,
            overlap,
            stiffness: s.tangential,
            damping: s.tangential_damping,
            mass: tangential_mass,
        });
    }
}

impl<V: ParryVector, S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>> SoftEngine<V, S, L, I> {
    /// Refuses the step if any contact of the state at `t` (or any that can start before the
    /// next rebuild) needs a shorter one.
    pub(super) fn check_step(&self, t: f64) -> Result<(), SoftError> {
        let mut tightest = Tightest {
            limit: f64::INFINITY,
            source: None,
        };
        self.head_on_limits(&mut tightest);
        self.pair_spring_limits(&mut tightest);
        if !self.surfaces.is_empty() {
            self.wall_spring_limits(&mut tightest, t);
        }
        match tightest.source {
            Some(source) if self.dt > tightest.limit => Err(SoftError::TimeStepTooLarge {
                dt: self.dt,
                limit: tightest.limit,
                what: self.describe(source),
            }),
            _ => Ok(()),
        }
    }

    /// The laws a particle of `material` meets with other particles.
    fn partner_laws(&self, material: MaterialId) -> Vec<&L> {
        match &self.mixed {
            Some(table) => self
                .present
                .iter()
                .map(|&b| table.get(material, b))
                .collect(),
            None => vec![&self.law],
        }
    }

    /// The rotational part a²/I of the tangential mobility of particle `i` (0 without spin).
    fn rolling_mobility(&self, i: usize) -> f64 {
        if S::ROTATES {
            self.radius[i] * self.radius[i] * S::inv_inertia(self.inv_inertia[i])
        } else {
            0.0
        }
    }

    /// Head-on contact times at the current approach speeds, and the springs at zero overlap,
    /// of each particle against an equal partner and a wall (runs of alike particles once).
    fn head_on_limits(&self, tightest: &mut Tightest) {
        let (mut v1, mut v2) = (0.0f64, 0.0f64);
        for (v, &im) in self.v.iter().zip(&self.inv_mass) {
            let s = if im > 0.0 { v.length() } else { 0.0 };
            if s > v1 {
                (v1, v2) = (s, v1);
            } else if s > v2 {
                v2 = s;
            }
        }
        let pair_speed = (v1 + v2).max(self.impact_floor);
        let wall_speed = (v1 + self.wall_speed).max(self.impact_floor);
        let walls = !self.surfaces.is_empty();
        // A lone particle has no partner to meet.
        let pairs = self.x.len() > 1;
        let mut last = None;
        for i in 0..self.x.len() {
            let (im, r) = (self.inv_mass[i], self.radius[i]);
            let mobility = self.rolling_mobility(i);
            let material = self.material_of(i);
            let key = (im.to_bits(), r.to_bits(), mobility.to_bits(), material);
            if im <= 0.0 || last == Some(key) {
                continue;
            }
            last = Some(key);
            let m = 1.0 / im;
            // Every law the particle's material meets: one, or a row of a mixture's table
            // (materials no particle has are skipped).
            for law in pairs
                .then(|| self.partner_laws(material))
                .into_iter()
                .flatten()
            {
                let equal = PairProperties::new(m, r, m, r);
                if let Some(tc) = law.contact_time(&equal, pair_speed) {
                    tightest.offer(tc / 5.0, || Source::HeadOn {
                        particle: i,
                        wall: false,
                        speed: pair_speed,
                        contact_time: tc,
                    });
                }
                let s = law.stiffness(0.0, &equal);
                let tangential_mass = 1.0 / (2.0 * (im + mobility));
                tightest.springs(&s, 0.5 * m, tangential_mass, i, Partner::EqualParticle, 0.0);
            }
            let scene_walls = if walls { self.wall_loads.len() } else { 0 };
            for w in 0..scene_walls {
                let law = self.wall_laws.get(w, material);
                let wall = PairProperties::wall(m, r);
                if let Some(tc) = law.contact_time(&wall, wall_speed) {
                    tightest.offer(tc / 5.0, || Source::HeadOn {
                        particle: i,
                        wall: true,
                        speed: wall_speed,
                        contact_time: tc,
                    });
                }
                let s = law.stiffness(0.0, &wall);
                tightest.springs(&s, m, 1.0 / (im + mobility), i, Partner::AnyWall, 0.0);
            }
        }
    }

    /// The springs of every touching pair of the near list at its current overlap.
    fn pair_spring_limits(&self, tightest: &mut Tightest) {
        let shift = &self.list.shift;
        for p in &self.list.near.pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let d = self.x[i] - self.x[j] - shift[p.image as usize];
            let (ri, rj) = (self.radius[i], self.radius[j]);
            let overlap = ri + rj - d.length();
            let sum = self.inv_mass[i] + self.inv_mass[j];
            if overlap.is_nan() || overlap <= 0.0 || sum <= 0.0 {
                continue;
            }
            let pair = PairProperties {
                effective_mass: 1.0 / sum,
                effective_radius: ri * rj / (ri + rj),
            };
            let s = self.pair_law(i, j).stiffness(overlap, &pair);
            let tangential_mass = 1.0 / (sum + self.rolling_mobility(i) + self.rolling_mobility(j));
            let partner = Partner::Particle(j);
            tightest.springs(&s, 1.0 / sum, tangential_mass, i, partner, overlap);
        }
    }

    /// The springs of every touching particle–wall contact at its current overlap.
    fn wall_spring_limits(&self, tightest: &mut Tightest, t: f64) {
        for (k, (surface, wall)) in self.surfaces.iter().enumerate() {
            let lists = &self.wall_lists;
            for q in lists.start[k] as usize..lists.start[k + 1] as usize {
                let i = lists.particle[q] as usize;
                let (im, r) = (self.inv_mass[i], self.radius[i]);
                let overlap = -surface.contact(self.x[i], r, t).gap;
                if overlap.is_nan() || overlap <= 0.0 || im <= 0.0 {
                    continue;
                }
                let pair = PairProperties::wall(1.0 / im, r);
                let s = self
                    .wall_laws
                    .get(*wall, self.material_of(i))
                    .stiffness(overlap, &pair);
                let tangential_mass = 1.0 / (im + self.rolling_mobility(i));
                let partner = Partner::Wall(*wall);
                tightest.springs(&s, 1.0 / im, tangential_mass, i, partner, overlap);
            }
        }
    }

    /// What set the limit, in the scene's numbering.
    fn describe(&self, source: Source) -> String {
        match source {
            Source::HeadOn {
                particle,
                wall,
                speed,
                contact_time,
            } => format!(
                "the head-on contact of particle {} with {} at approach speed {speed} \
                 (contact time t_c = {contact_time}; the limit is t_c/5)",
                self.user_index(particle),
                if wall { "a wall" } else { "an equal particle" },
            ),
            Source::Spring {
                tangential,
                particle,
                partner,
                overlap,
                stiffness,
                damping,
                mass,
            } => {
                let i = self.user_index(particle);
                let between = match partner {
                    Partner::EqualParticle => format!("of particle {i} against an equal particle"),
                    Partner::AnyWall => format!("of particle {i} against a wall"),
                    Partner::Particle(j) => {
                        let j = self.user_index(j);
                        format!("of particles {} and {}", i.min(j), i.max(j))
                    }
                    Partner::Wall(w) => format!("of particle {i} and wall {w}"),
                };
                format!(
                    "the {} spring {between} at overlap {overlap} (k = {stiffness}, γ = \
                     {damping}, moving mass {mass}; the limit is the smaller of t_c/5 and \
                     half the stability limit)",
                    if tangential { "tangential" } else { "normal" },
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_and_overdamped_limits() {
        // Undamped: t_c/5 = π/(5 ω₀) binds (below 1/ω₀).
        assert!((mode_limit(4.0, 0.0, 1.0) - PI / 10.0).abs() < 1e-15);
        // Critically damped (β = ω₀ = 2): only the stability half 1/Ω, Ω = 2 + √8.
        let l = mode_limit(4.0, 4.0, 1.0);
        assert!((l - 1.0 / (2.0 + 8f64.sqrt())).abs() < 1e-15, "{l}");
        // A pure dashpot: Ω = 2β = γ/m.
        assert!((mode_limit(0.0, 3.0, 1.5) - 0.5).abs() < 1e-15);
        assert!(mode_limit(0.0, 0.0, 1.0).is_infinite());
    }
}
