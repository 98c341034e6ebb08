//! The law pass in lanes: contacts gathered into columns, the law evaluated over the
//! columns in one branch-free loop that the compiler vectorises (two contacts per SSE2
//! register), the forces scattered back to the particles.
//!
//! The contact law is a long chain of arithmetic (√, a division, the tangential update and
//! its cap, the torque) between two short stretches of indexed memory traffic (reading the
//! partners, adding into them). Evaluated contact by contact, the chain runs in scalar
//! registers; here the scalar code only gathers a contact's inputs into columns (one
//! `f64` array per component) and scatters its results, and the chain between runs over
//! the columns with `pd` instructions. Nothing is written for the compiler's sake but the
//! column layout and the loop: the law is the same `ContactForce::force`, inlined, and a
//! law whose code does not vectorise (a branchy wrapper, say) still runs correctly, lane
//! by lane. LLVM vectorises without reassociating, so the forces are bitwise those of the
//! contact-by-contact loop.

use core::any::Any;

use granular_core::{Spin, Vector};

use crate::law::{ContactForce, PairProperties, TangentialHistory};
use crate::pairs::{Sums, Worst, kinematics};

/// Contacts per group of lanes. On the chute (≈ 110 k contacts per evaluation) groups of
/// 64 keep the columns (≈ 20 kB for 3D frictional contacts) in the first-level cache.
pub(crate) const LANES: usize = 64;

/// One column per axis of a vector quantity, `[axis][lane]` (2D leaves the third unused).
#[derive(Debug, Clone)]
struct VectorColumns([[f64; LANES]; 3]);

impl Default for VectorColumns {
    fn default() -> Self {
        Self([[0.0; LANES]; 3])
    }
}

impl VectorColumns {
    #[inline(always)]
    fn get<V: Vector>(&self, k: usize) -> V {
        V::from_fn(|a| self.0[a][k])
    }

    #[inline(always)]
    fn set<V: Vector>(&mut self, k: usize, value: V) {
        for a in 0..V::DIM {
            self.0[a][k] = value.get(a);
        }
    }
}

/// A group of contacts in columns: what the gather writes, the histories the law updates,
/// and what the law loop writes for the scatter.
///
/// LLVM widens a loop only if it can prove that no lane's stores reach another lane's
/// data, and it gives up on an array that it both writes and reads with elements of two
/// widths. So the parts the law loop writes are separate arrays, each of one element
/// type, handed to it as separate references; and a Cundall–Strack history, a vector and
/// a `bool`, is kept as a vector column and a flag column instead of an array of
/// [`TangentialHistory`] (any other history type stays an array of its own).
#[derive(Debug, Clone)]
pub(crate) struct Lanes<V: Vector, H> {
    /// Lanes in use.
    len: usize,
    inputs: Inputs<V>,
    history: [H; LANES],
    spring: VectorColumns,
    sliding: [bool; LANES],
    results: Results,
    // n × f_t and the rolling torque on i.
    moment: [V::Angular; LANES],
    rolling: [V::Angular; LANES],
}

/// The inputs of the law, per lane.
#[derive(Debug, Clone)]
struct Inputs<V: Vector> {
    // The contact: its list entry and its two particles.
    entry: [u32; LANES],
    i: [u32; LANES],
    j: [u32; LANES],
    d: VectorColumns,
    r2: [f64; LANES],
    radius_i: [f64; LANES],
    radius_j: [f64; LANES],
    inv_mass_sum: [f64; LANES],
    dv: VectorColumns,
    // Σ a ω (tangential laws) and ω_i − ω_j (rolling laws).
    lever: [V::Angular; LANES],
    relative_spin: [V::Angular; LANES],
}

/// The force on i and the overlap, per lane.
#[derive(Debug, Clone, Default)]
struct Results {
    force: VectorColumns,
    overlap: VectorColumns,
}

impl<V: Vector, H: Copy + Default> Default for Lanes<V, H> {
    fn default() -> Self {
        Self {
            len: 0,
            inputs: Inputs {
                entry: [0; LANES],
                i: [0; LANES],
                j: [0; LANES],
                d: VectorColumns::default(),
                r2: [0.0; LANES],
                radius_i: [0.0; LANES],
                radius_j: [0.0; LANES],
                inv_mass_sum: [0.0; LANES],
                dv: VectorColumns::default(),
                lever: [V::Angular::default(); LANES],
                relative_spin: [V::Angular::default(); LANES],
            },
            history: [H::default(); LANES],
            spring: VectorColumns::default(),
            sliding: [false; LANES],
            results: Results::default(),
            moment: [V::Angular::default(); LANES],
            rolling: [V::Angular::default(); LANES],
        }
    }
}

/// The inputs of one contact, as the gather has read them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact<V: Vector, H> {
    pub(crate) entry: u32,
    pub(crate) i: u32,
    pub(crate) j: u32,
    /// Separation x_i − x_j (periodic image applied) and its square.
    pub(crate) d: V,
    pub(crate) r2: f64,
    pub(crate) radius_i: f64,
    pub(crate) radius_j: f64,
    /// Σ 1/m > 0.
    pub(crate) inv_mass_sum: f64,
    /// v_i − v_j (image velocity applied).
    pub(crate) dv: V,
    pub(crate) lever: V::Angular,
    pub(crate) relative_spin: V::Angular,
    /// The history the law starts from (the default for a new contact).
    pub(crate) history: H,
}

/// The history columns of one group of lanes.
struct HistoryLanes<'a, H> {
    history: &'a mut [H; LANES],
    spring: &'a mut VectorColumns,
    sliding: &'a mut [bool; LANES],
}

impl<H: Copy + 'static> HistoryLanes<'_, H> {
    /// The history of lane `k`. Whether `H` is a Cundall–Strack history is known at
    /// compile time: the type test folds away.
    #[inline(always)]
    fn get<V: Vector>(&self, k: usize) -> H {
        let mut h = self.history[k];
        if let Some(t) = (&mut h as &mut dyn Any).downcast_mut::<TangentialHistory<V>>() {
            *t = TangentialHistory {
                spring: self.spring.get::<V>(k),
                sliding: self.sliding[k],
            };
        }
        h
    }

    #[inline(always)]
    fn set<V: Vector>(&mut self, k: usize, h: H) {
        if let Some(t) = (&h as &dyn Any).downcast_ref::<TangentialHistory<V>>() {
            self.spring.set::<V>(k, t.spring);
            self.sliding[k] = t.sliding;
        } else {
            self.history[k] = h;
        }
    }
}

impl<V: Vector, H: Copy + Default + 'static> Lanes<V, H> {
    /// Whether every lane is taken.
    #[inline]
    pub(crate) fn is_full(&self) -> bool {
        self.len >= LANES
    }

    /// Whether no lane is taken.
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn histories(&mut self) -> HistoryLanes<'_, H> {
        HistoryLanes {
            history: &mut self.history,
            spring: &mut self.spring,
            sliding: &mut self.sliding,
        }
    }

    /// Writes a contact into the next lane (ignored when full: the caller evaluates a full
    /// group before pushing).
    #[inline(always)]
    pub(crate) fn push(&mut self, c: &Contact<V, H>) {
        let k = self.len;
        if k >= LANES {
            return;
        }
        let lane = &mut self.inputs;
        lane.entry[k] = c.entry;
        lane.i[k] = c.i;
        lane.j[k] = c.j;
        lane.d.set(k, c.d);
        lane.r2[k] = c.r2;
        lane.radius_i[k] = c.radius_i;
        lane.radius_j[k] = c.radius_j;
        lane.inv_mass_sum[k] = c.inv_mass_sum;
        lane.dv.set(k, c.dv);
        lane.lever[k] = c.lever;
        lane.relative_spin[k] = c.relative_spin;
        self.histories().set::<V>(k, c.history);
        self.len = k + 1;
    }
}

/// The law over the lanes in use, then each result added to its particles and each history
/// stored back; empties the lanes.
#[inline(never)]
pub(crate) fn evaluate<V: Vector, S: Spin, L: ContactForce<V, S>>(
    lanes: &mut Lanes<V, L::History>,
    law: &L,
    dt: f64,
    sums: &mut Sums<'_, V, S>,
    history: &mut [L::History],
    worst: &mut Worst,
    deepest: &mut f64,
) {
    let len = lanes.len.min(LANES);
    let Lanes {
        inputs,
        history: generic,
        spring,
        sliding,
        results,
        moment,
        rolling,
        ..
    } = lanes;
    law_loop::<V, S, L>(
        inputs,
        HistoryLanes {
            history: generic,
            spring,
            sliding,
        },
        results,
        moment,
        rolling,
        len,
        law,
        dt,
    );
    scatter::<V, S, L>(lanes, len, sums, history, worst, deepest);
    lanes.len = 0;
}

/// The branch-free part: geometry, the law, the force and the moment of each lane. One loop
/// over equal columns, each lane reading and writing only its own elements, so LLVM widens
/// it.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn law_loop<V: Vector, S: Spin, L: ContactForce<V, S>>(
    lanes: &Inputs<V>,
    mut histories: HistoryLanes<'_, L::History>,
    results: &mut Results,
    moment: &mut [V::Angular; LANES],
    rolling: &mut [V::Angular; LANES],
    len: usize,
    law: &L,
    dt: f64,
) {
    for k in 0..len.min(LANES) {
        let (ri, rj) = (lanes.radius_i[k], lanes.radius_j[k]);
        let reach = ri + rj;
        let sum = lanes.inv_mass_sum[k];
        let r = lanes.r2[k].sqrt();
        // One division gives both 1/r and m* = 1/Σ(1/m).
        let inv = 1.0 / (r * sum);
        let n = lanes.d.get::<V>(k) * (inv * sum);
        let overlap = reach - r;
        let pair = PairProperties {
            effective_mass: inv * r,
            // R* = r_i r_j/(r_i + r_j); laws that do not use it let it fold away.
            effective_radius: ri * rj / reach,
        };
        let mut kin = kinematics::<V>(
            L::TANGENTIAL,
            n,
            overlap,
            lanes.dv.get::<V>(k),
            lanes.lever[k],
            pair,
        );
        if L::ROLLING {
            kin.relative_spin = lanes.relative_spin[k];
        }
        let mut h = histories.get::<V>(k);
        let resp = law.force(&kin, &mut h, dt);
        histories.set::<V>(k, h);
        results.force.set(k, n * resp.normal + resp.tangential);
        if L::TANGENTIAL && S::ROTATES {
            moment[k] = n.cross(resp.tangential);
        }
        if L::ROLLING && S::ROTATES {
            rolling[k] = resp.rolling_torque;
        }
        results.overlap.0[0][k] = overlap;
    }
}

/// Adds each lane's force and torques into its two particles, stores its history and
/// records the deepest overlap.
#[inline(always)]
fn scatter<V: Vector, S: Spin, L: ContactForce<V, S>>(
    lanes: &mut Lanes<V, L::History>,
    len: usize,
    sums: &mut Sums<'_, V, S>,
    history: &mut [L::History],
    worst: &mut Worst,
    deepest: &mut f64,
) {
    let n = sums.force.len();
    let (force, torque) = (&mut *sums.force, &mut sums.torque[..n]);
    for k in 0..len.min(LANES) {
        let (i, j) = (lanes.inputs.i[k] as usize, lanes.inputs.j[k] as usize);
        if i >= n || j >= n {
            continue;
        }
        if let Some(h) = history.get_mut(lanes.inputs.entry[k] as usize) {
            *h = lanes.histories().get::<V>(k);
        }
        let f = lanes.results.force.get::<V>(k);
        force[i] += f;
        force[j] -= f;
        let (ri, rj) = (lanes.inputs.radius_i[k], lanes.inputs.radius_j[k]);
        if L::TANGENTIAL && S::ROTATES {
            // τ_i = (−a_i n) × f_t, τ_j = (a_j n) × (−f_t).
            let nf = lanes.moment[k];
            torque[i] = S::store_omega::<V>(S::omega::<V>(torque[i]) - nf * ri);
            torque[j] = S::store_omega::<V>(S::omega::<V>(torque[j]) - nf * rj);
        }
        if L::ROLLING && S::ROTATES {
            let t = lanes.rolling[k];
            torque[i] = S::store_omega::<V>(S::omega::<V>(torque[i]) + t);
            torque[j] = S::store_omega::<V>(S::omega::<V>(torque[j]) - t);
        }
        // Radii are finite and positive: a plain comparison, without f64::min's NaN care.
        let rmin = if ri < rj { ri } else { rj };
        let overlap = lanes.results.overlap.0[0][k];
        if overlap > *deepest * rmin {
            *deepest = overlap / rmin;
            worst.record(*deepest, overlap, rmin, i, j, None);
        }
    }
}
