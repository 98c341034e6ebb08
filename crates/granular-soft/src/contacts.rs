//! The particle–particle contacts of the current state, for observables: contact forces,
//! force chains, coordination numbers and the contact part of the stress tensor,
//! σ_c = (1/V) Σ branch ⊗ force.
//!
//! They are computed on request, from the Verlet list, rather than recorded by the force
//! pass: a scene that never asks pays nothing per step.

use granular_core::{Spin, Vector};

use crate::law::{ContactForce, PairProperties};
use crate::neighbour::VerletList;
use crate::pairs::{Columns, coinciding_kinematics, kinematics};

/// One particle–particle contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact<V: Vector> {
    /// The first body (the scene's index).
    pub i: usize,
    /// The second body (the scene's index).
    pub j: usize,
    /// Centre-to-centre vector x_i − x_j, through the periodic (or sliding) image the two
    /// meet through; zero for coinciding centres.
    pub branch: V,
    /// Unit normal from the second body towards the first (x̂ for coinciding centres, the
    /// direction the engine pushes them apart along).
    pub normal: V,
    /// Overlap ξ = a_i + a_j − |branch| ≥ 0.
    pub overlap: f64,
    /// Normal force, positive when repulsive.
    pub normal_force: f64,
    /// Force on the first body, normal and tangential parts; the second feels the opposite.
    pub force: V,
}

/// The contacts of the list at the current state: every pair that touches (exactly touching
/// counts), except pairs of two immovable bodies, with the force `law(i, j)` (the law of the
/// pair) gives at the current
/// positions and velocities and the pair's stored history, advancing nothing (dt = 0).
/// `user` maps the engine's indices to the scene's.
pub(crate) fn contacts<'l, V, S, L>(
    c: &Columns<'_, V, S>,
    list: &VerletList<V, L::History>,
    law: impl Fn(usize, usize) -> &'l L,
    sheared: bool,
    user: impl Fn(usize) -> usize,
) -> Vec<PairContact<V>>
where
    V: Vector,
    S: Spin,
    L: ContactForce<V, S> + 'l,
{
    let mut found = Vec::new();
    let n = c.x.len();
    let entries = list.row.iter().zip(&list.partner).zip(&list.image);
    for (p, ((&i, &j), &img)) in entries.enumerate() {
        let (i, j) = (i as usize, j as usize);
        if i >= n || j >= n {
            continue;
        }
        let branch = c.x[i] - c.x[j] - list.shift[img as usize];
        let (ri, rj) = (c.radius[i], c.radius[j]);
        let reach = ri + rj;
        let r2 = branch.length_squared();
        let sum = c.inv_mass[i] + c.inv_mass[j];
        if r2 > reach * reach || sum <= 0.0 {
            continue;
        }
        let pair = PairProperties {
            effective_mass: 1.0 / sum,
            effective_radius: ri * rj / reach,
        };
        let mut history = list.history(p);
        let law = law(i, j);
        let (normal, overlap, response) = if r2 > 0.0 {
            let r = r2.sqrt();
            let normal = branch / r;
            let mut dv = c.v[i] - c.v[j];
            if sheared {
                dv -= list.velocity_shift[img as usize];
            }
            let wi = S::omega::<V>(c.w[i]);
            let wj = S::omega::<V>(c.w[j]);
            let lever = if L::TANGENTIAL { wi * ri + wj * rj } else { wi };
            let mut kin = kinematics::<V>(L::TANGENTIAL, normal, reach - r, dv, lever, pair);
            if L::ROLLING {
                kin.relative_spin = wi - wj;
            }
            (normal, reach - r, law.force(&kin, &mut history, 0.0))
        } else {
            // As the force pass: full overlap along x̂.
            let kin = coinciding_kinematics(reach, pair);
            (V::unit(0), reach, law.force(&kin, &mut history, 0.0))
        };
        found.push(PairContact {
            i: user(i),
            j: user(j),
            branch,
            normal,
            overlap,
            normal_force: response.normal,
            force: normal * response.normal + response.tangential,
        });
    }
    found
}
