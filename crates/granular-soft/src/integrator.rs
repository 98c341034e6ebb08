//! Time integrators: velocity Verlet, symplectic Euler and Gear's fifth-order
//! predictor–corrector.
//!
//! Each step the engine calls [`Integrator::predict`], moves to the predicted state,
//! evaluates the contact forces there, and calls [`Integrator::correct`]. The integrator sees
//! the state as slices ([`State`]), so any integrator works with any force law.

use granular_core::{Spin, Vector};

use crate::reorder::permute;

/// The particle state an integrator advances, as slices (struct of arrays).
#[derive(Debug)]
pub struct State<'a, V: Vector, S: Spin> {
    /// Centres.
    pub positions: &'a mut [V],
    /// Velocities.
    pub velocities: &'a mut [V],
    /// Angular velocities (zero-sized without spin).
    pub omegas: &'a mut [S::Omega<V>],
    /// Inverse masses (0: immovable).
    pub inv_masses: &'a [f64],
    /// Inverse moments of inertia (zero-sized without spin).
    pub inv_inertias: &'a [S::InvInertia],
    /// Forces at the latest evaluation.
    pub forces: &'a [V],
    /// Torques at the latest evaluation.
    pub torques: &'a [S::Omega<V>],
    /// Forces at the evaluation before (for integrators that need them).
    pub previous_forces: &'a [V],
    /// Torques at the evaluation before.
    pub previous_torques: &'a [S::Omega<V>],
    /// Uniform gravity, if any (immovable particles do not feel it).
    pub gravity: Option<V>,
}

/// Applies `f(i, acceleration)` for every particle, with gravity folded in only when present.
#[inline(always)]
fn for_each_acceleration<V: Vector>(
    forces: &[V],
    inv_masses: &[f64],
    gravity: Option<V>,
    mut f: impl FnMut(usize, V),
) {
    match gravity {
        Some(g) => {
            for (i, (&force, &im)) in forces.iter().zip(inv_masses).enumerate() {
                let g = if im > 0.0 { g } else { V::ZERO };
                f(i, force * im + g);
            }
        }
        None => {
            for (i, (&force, &im)) in forces.iter().zip(inv_masses).enumerate() {
                f(i, force * im);
            }
        }
    }
}

/// Gravity on a particle of inverse mass `im`: immovable particles (1/m = 0) feel none; the
/// test folds away when the scene has no gravity.
#[inline(always)]
fn gravity_on<V: Vector>(gravity: Option<V>, im: f64) -> V {
    match gravity {
        Some(g) if im > 0.0 => g,
        _ => V::ZERO,
    }
}

#[inline(always)]
fn angular<V: Vector, S: Spin>(w: S::Omega<V>) -> V::Angular {
    S::omega::<V>(w)
}

#[inline(always)]
fn stored<V: Vector, S: Spin>(w: V::Angular) -> S::Omega<V> {
    S::store_omega::<V>(w)
}

/// A time integrator. Laws and integrators combine freely.
pub trait Integrator<V: Vector, S: Spin>: Clone + core::fmt::Debug + Send {
    /// A short name for reports.
    const NAME: &'static str;
    /// Global order of accuracy for smooth forces.
    const ORDER: u32;
    /// Where in the step [t, t + dt] the state the forces are evaluated at lies, as a
    /// fraction of dt: 1 when [`predict`](Self::predict) moves the state to the step's end
    /// (velocity Verlet, Gear), 0 when the forces are taken at the state at its start
    /// (symplectic Euler). The engine places walls and Lees–Edwards images at that time, so
    /// that the forces see one consistent instant.
    const EVALUATION_TIME: f64;

    /// Sets up per-particle storage, given the forces at the initial state.
    fn init(&mut self, state: &mut State<'_, V, S>, dt: f64);

    /// Moves the state to where the forces of the step are evaluated.
    fn predict(&mut self, state: &mut State<'_, V, S>, dt: f64);

    /// Completes the step from the forces at the predicted state.
    fn correct(&mut self, state: &mut State<'_, V, S>, dt: f64);

    /// Completes the step of length `done` (as [`correct`](Self::correct)) and moves to the
    /// evaluation point of the next one, of length `next` (as [`predict`](Self::predict)).
    /// The engine calls this between consecutive steps; the default runs the two passes one
    /// after the other, and an integrator may fuse them into one pass over the particles
    /// with the same arithmetic.
    fn correct_then_predict(&mut self, state: &mut State<'_, V, S>, done: f64, next: f64) {
        self.correct(state, done);
        self.predict(state, next);
    }

    /// The step changes from `old` to `new` (the last step of `advance_to` may be shorter).
    fn rescale(&mut self, _old: f64, _new: f64) {}

    /// Particle `index` crossed a sliding (Lees–Edwards) boundary between predict and
    /// correct, and its velocity jumped by `jump`: integrators that keep a velocity of their
    /// own must shift it too.
    fn velocity_jump(&mut self, _index: usize, _jump: V) {}

    /// The engine renumbers its particles (`order[new] = old`) to keep neighbours in space
    /// close in memory: an integrator with per-particle state must reorder it the same way
    /// and return `true`. The default returns `false`, and the engine then keeps the
    /// particles in the user's order for the whole run.
    fn permute(&mut self, _order: &[u32]) -> bool {
        false
    }
    /// The engine appended particles from index `first` on (their state is in `state`, with
    /// no force yet): an integrator with per-particle state must extend it and return
    /// `true`. The default returns `false`, and the engine refuses the insertion.
    fn insert(&mut self, _state: &State<'_, V, S>, _first: usize) -> bool {
        false
    }
}

/// Velocity Verlet (kick–drift–kick): v½ = v + a dt/2, x ← x + v½ dt, forces at x, then
/// v ← v½ + a′ dt/2.
///
/// For forces of position only this is the standard symplectic, time-reversible scheme. The
/// dashpots need a velocity at the end of the step, where the forces are evaluated; instead
/// of the half-step velocity many codes use (an O(dt) lag), they see
/// v½ + (2a − a_prev) dt/2, the new acceleration extrapolated from the last two, which keeps
/// the damping second-order accurate. Angular velocities follow the same scheme.
#[derive(Debug, Clone, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct VelocityVerlet<V: Vector, S: Spin> {
    half: Vec<V>,
    half_w: Vec<S::Omega<V>>,
}

impl<V: Vector, S: Spin> VelocityVerlet<V, S> {
    /// A fresh integrator (storage is sized when the engine starts).
    #[must_use]
    pub fn new() -> Self {
        Self {
            half: Vec::new(),
            half_w: Vec::new(),
        }
    }
}

impl<V: Vector, S: Spin> VelocityVerlet<V, S> {
    /// The predict pass: half kick, drift, and the extrapolated end-of-step velocity
    /// a′ ≈ 2a − a_prev for the dashpots, over `next`. With `CORRECT` it starts from the
    /// previous step (of length `done`) corrected by the current forces, as `correct` would
    /// leave it (same operations in the same order), so that one pass over the columns
    /// does both; without, from the stored velocities.
    #[inline(always)]
    fn kick_drift<const CORRECT: bool>(&mut self, s: &mut State<'_, V, S>, done: f64, next: f64) {
        let (hd, hn) = (0.5 * done, 0.5 * next);
        // Zipped columns: no per-element bounds checks.
        let columns = s
            .positions
            .iter_mut()
            .zip(s.velocities.iter_mut())
            .zip(self.half.iter_mut())
            .zip(s.forces.iter().zip(s.previous_forces))
            .zip(s.inv_masses);
        for ((((x, v), half), (&f, &f0)), &im) in columns {
            let a = f * im + gravity_on(s.gravity, im);
            let start = if CORRECT { *half + a * hd } else { *v };
            let vh = start + a * hn;
            *half = vh;
            *x += vh * next;
            // Gravity is common to a and a_prev and enters once.
            *v = vh + (a + (f - f0) * im) * hn;
        }
        if S::ROTATES {
            let columns = s
                .omegas
                .iter_mut()
                .zip(self.half_w.iter_mut())
                .zip(s.torques.iter().zip(s.previous_torques))
                .zip(s.inv_inertias);
            for (((w, half), (&t, &t0)), &ii) in columns {
                let ii = S::inv_inertia(ii);
                let t = angular::<V, S>(t);
                let t0 = angular::<V, S>(t0);
                let start = if CORRECT {
                    angular::<V, S>(*half) + t * (ii * hd)
                } else {
                    angular::<V, S>(*w)
                };
                let wh = start + t * (ii * hn);
                *half = stored::<V, S>(wh);
                *w = stored::<V, S>(wh + (t * 2.0 - t0) * (ii * hn));
            }
        }
    }
}

impl<V: Vector, S: Spin> Integrator<V, S> for VelocityVerlet<V, S> {
    const NAME: &'static str = "velocity Verlet";
    const ORDER: u32 = 2;
    const EVALUATION_TIME: f64 = 1.0;

    fn init(&mut self, s: &mut State<'_, V, S>, _dt: f64) {
        self.half = s.velocities.to_vec();
        self.half_w = s.omegas.to_vec();
    }

    fn predict(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        self.kick_drift::<false>(s, 0.0, dt);
    }

    fn correct_then_predict(&mut self, s: &mut State<'_, V, S>, done: f64, next: f64) {
        self.kick_drift::<true>(s, done, next);
    }

    fn velocity_jump(&mut self, index: usize, jump: V) {
        if let Some(h) = self.half.get_mut(index) {
            *h += jump;
        }
    }

    fn permute(&mut self, order: &[u32]) -> bool {
        permute(&mut self.half, order);
        permute(&mut self.half_w, order);
        true
    }

    fn insert(&mut self, s: &State<'_, V, S>, first: usize) -> bool {
        // Between calls the half-step columns are rebuilt by the next prediction: any value
        // of the right length will do; the velocity keeps them meaningful.
        self.half.extend_from_slice(&s.velocities[first..]);
        self.half_w.extend_from_slice(&s.omegas[first..]);
        true
    }

    fn correct(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        let hdt = 0.5 * dt;
        let columns = s
            .velocities
            .iter_mut()
            .zip(&self.half)
            .zip(s.forces.iter().zip(s.inv_masses));
        for ((v, &half), (&f, &im)) in columns {
            *v = half + (f * im + gravity_on(s.gravity, im)) * hdt;
        }
        if S::ROTATES {
            let columns = s
                .omegas
                .iter_mut()
                .zip(&self.half_w)
                .zip(s.torques.iter().zip(s.inv_inertias));
            for ((w, &half), (&t, &ii)) in columns {
                let ii = S::inv_inertia(ii);
                *w = stored::<V, S>(angular::<V, S>(half) + angular::<V, S>(t) * (ii * hdt));
            }
        }
    }
}

/// Symplectic (semi-implicit) Euler: forces at (x_n, v_n), with walls and Lees–Edwards images
/// at t_n, then v ← v + a dt, x ← x + v dt. First order, but symplectic: for comparison.
#[derive(Debug, Clone, Copy, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SymplecticEuler;

impl<V: Vector, S: Spin> Integrator<V, S> for SymplecticEuler {
    const NAME: &'static str = "symplectic Euler";
    const ORDER: u32 = 1;
    // The forces of the step are those of (x_n, v_n) at t_n.
    const EVALUATION_TIME: f64 = 0.0;

    fn init(&mut self, _state: &mut State<'_, V, S>, _dt: f64) {}

    fn predict(&mut self, _state: &mut State<'_, V, S>, _dt: f64) {}

    fn permute(&mut self, _order: &[u32]) -> bool {
        true
    }

    fn insert(&mut self, _state: &State<'_, V, S>, _first: usize) -> bool {
        true
    }

    fn correct(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        let (x, v) = (&mut *s.positions, &mut *s.velocities);
        for_each_acceleration(s.forces, s.inv_masses, s.gravity, |i, a| {
            v[i] += a * dt;
            x[i] += v[i] * dt;
        });
        if S::ROTATES {
            for ((w, &t), &ii) in s.omegas.iter_mut().zip(s.torques).zip(s.inv_inertias) {
                *w = stored::<V, S>(
                    angular::<V, S>(*w) + angular::<V, S>(t) * (S::inv_inertia(ii) * dt),
                );
            }
        }
    }
}

/// Gear's predictor–corrector: six values (x and its scaled derivatives to the fifth) for the
/// translation, five for the angular velocity.
///
/// Scaled derivatives r_k = dt^k/k! x^{(k)} are predicted by the Taylor (Pascal) matrix, the
/// force evaluated at the predicted x and v, and the misfit Δ = a dt²/2 − r₂ corrects every
/// r_k by c_k Δ with c = (3/16, 251/360, 1, 11/18, 1/6, 1/60), Gear's values for forces that
/// depend on velocity (Allen & Tildesley, App. E). The angular velocity, a first-order
/// equation, uses c = (251/720, 1, 11/12, 1/3, 1/24).
#[derive(Debug, Clone, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Gear5<V: Vector, S: Spin> {
    r2: Vec<V>,
    r3: Vec<V>,
    r4: Vec<V>,
    r5: Vec<V>,
    w1: Vec<S::Omega<V>>,
    w2: Vec<S::Omega<V>>,
    w3: Vec<S::Omega<V>>,
    w4: Vec<S::Omega<V>>,
}

impl<V: Vector, S: Spin> Gear5<V, S> {
    /// A fresh integrator (storage is sized when the engine starts).
    #[must_use]
    pub fn new() -> Self {
        Self {
            r2: Vec::new(),
            r3: Vec::new(),
            r4: Vec::new(),
            r5: Vec::new(),
            w1: Vec::new(),
            w2: Vec::new(),
            w3: Vec::new(),
            w4: Vec::new(),
        }
    }
}

const GEAR2: [f64; 6] = [
    3.0 / 16.0,
    251.0 / 360.0,
    1.0,
    11.0 / 18.0,
    1.0 / 6.0,
    1.0 / 60.0,
];
const GEAR1: [f64; 5] = [251.0 / 720.0, 1.0, 11.0 / 12.0, 1.0 / 3.0, 1.0 / 24.0];

impl<V: Vector, S: Spin> Integrator<V, S> for Gear5<V, S> {
    const NAME: &'static str = "Gear 5th order";
    const ORDER: u32 = 5;
    const EVALUATION_TIME: f64 = 1.0;

    fn init(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        let n = s.positions.len();
        self.r2 = vec![V::ZERO; n];
        self.r3 = vec![V::ZERO; n];
        self.r4 = vec![V::ZERO; n];
        self.r5 = vec![V::ZERO; n];
        let r2 = &mut self.r2;
        for_each_acceleration(s.forces, s.inv_masses, s.gravity, |i, a| {
            r2[i] = a * (0.5 * dt * dt)
        });
        if S::ROTATES {
            self.w1 = s
                .torques
                .iter()
                .zip(s.inv_inertias)
                .map(|(&t, &ii)| stored::<V, S>(angular::<V, S>(t) * (S::inv_inertia(ii) * dt)))
                .collect();
            let zero = stored::<V, S>(V::Angular::default());
            self.w2 = vec![zero; n];
            self.w3 = vec![zero; n];
            self.w4 = vec![zero; n];
        }
    }

    fn predict(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        for i in 0..s.positions.len() {
            let r1 = s.velocities[i] * dt;
            let (r2, r3, r4, r5) = (self.r2[i], self.r3[i], self.r4[i], self.r5[i]);
            s.positions[i] += r1 + r2 + r3 + r4 + r5;
            s.velocities[i] = (r1 + r2 * 2.0 + r3 * 3.0 + r4 * 4.0 + r5 * 5.0) / dt;
            self.r2[i] = r2 + r3 * 3.0 + r4 * 6.0 + r5 * 10.0;
            self.r3[i] = r3 + r4 * 4.0 + r5 * 10.0;
            self.r4[i] = r4 + r5 * 5.0;
        }
        if S::ROTATES {
            for i in 0..s.omegas.len() {
                let w0 = angular::<V, S>(s.omegas[i]);
                let (w1, w2, w3, w4) = (
                    angular::<V, S>(self.w1[i]),
                    angular::<V, S>(self.w2[i]),
                    angular::<V, S>(self.w3[i]),
                    angular::<V, S>(self.w4[i]),
                );
                s.omegas[i] = stored::<V, S>(w0 + w1 + w2 + w3 + w4);
                self.w1[i] = stored::<V, S>(w1 + w2 * 2.0 + w3 * 3.0 + w4 * 4.0);
                self.w2[i] = stored::<V, S>(w2 + w3 * 3.0 + w4 * 6.0);
                self.w3[i] = stored::<V, S>(w3 + w4 * 4.0);
            }
        }
    }

    fn correct(&mut self, s: &mut State<'_, V, S>, dt: f64) {
        let c = GEAR2;
        let h2 = 0.5 * dt * dt;
        let (x, v) = (&mut *s.positions, &mut *s.velocities);
        let (r2, r3, r4, r5) = (&mut self.r2, &mut self.r3, &mut self.r4, &mut self.r5);
        for_each_acceleration(s.forces, s.inv_masses, s.gravity, |i, a| {
            let delta = a * h2 - r2[i];
            x[i] += delta * c[0];
            v[i] += delta * (c[1] / dt);
            r2[i] += delta;
            r3[i] += delta * c[3];
            r4[i] += delta * c[4];
            r5[i] += delta * c[5];
        });
        if S::ROTATES {
            let c = GEAR1;
            for i in 0..s.omegas.len() {
                let alpha =
                    angular::<V, S>(s.torques[i]) * (S::inv_inertia(s.inv_inertias[i]) * dt);
                let delta = alpha - angular::<V, S>(self.w1[i]);
                s.omegas[i] = stored::<V, S>(angular::<V, S>(s.omegas[i]) + delta * c[0]);
                self.w1[i] = stored::<V, S>(angular::<V, S>(self.w1[i]) + delta);
                self.w2[i] = stored::<V, S>(angular::<V, S>(self.w2[i]) + delta * c[2]);
                self.w3[i] = stored::<V, S>(angular::<V, S>(self.w3[i]) + delta * c[3]);
                self.w4[i] = stored::<V, S>(angular::<V, S>(self.w4[i]) + delta * c[4]);
            }
        }
    }

    fn permute(&mut self, order: &[u32]) -> bool {
        for col in [&mut self.r2, &mut self.r3, &mut self.r4, &mut self.r5] {
            permute(col, order);
        }
        for col in [&mut self.w1, &mut self.w2, &mut self.w3, &mut self.w4] {
            permute(col, order);
        }
        true
    }

    fn rescale(&mut self, old: f64, new: f64) {
        let q = new / old;
        let scale = |col: &mut Vec<V>, f: f64| col.iter_mut().for_each(|r| *r *= f);
        scale(&mut self.r2, q * q);
        scale(&mut self.r3, q.powi(3));
        scale(&mut self.r4, q.powi(4));
        scale(&mut self.r5, q.powi(5));
        if S::ROTATES {
            for (col, f) in [
                (&mut self.w1, q),
                (&mut self.w2, q * q),
                (&mut self.w3, q.powi(3)),
                (&mut self.w4, q.powi(4)),
            ] {
                for w in col.iter_mut() {
                    *w = stored::<V, S>(angular::<V, S>(*w) * f);
                }
            }
        }
    }
}
