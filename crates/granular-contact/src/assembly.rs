//! The local problem of a step assembled from its contacts: the Delassus operator
//! W = H M⁻¹ Hᵀ, the free velocity q and the friction coefficients, in each contact's frame
//! (n, t₁[, t₂]) (docs/theory.md, "The local problem in FCLIB's form").

use granular_core::{Spin, Vector};

use crate::contact::{Contact, Partner};
use crate::error::ContactError;
use crate::law::ContactLaw;
use crate::problem::{LocalProblem, ProblemInfo, Reactions, SparseMatrix};

/// The contact frame (n, t₁, t₂) of the unit normal `n`: in 2D t₁ = n rotated by +90°
/// (t₂ unused), in 3D the orthonormal basis of Duff et al. (2017), continuous except where
/// n_z changes sign and right-handed, t₁ × t₂ = n.
#[must_use]
pub(crate) fn frame<V: Vector>(n: V) -> [V; 3] {
    let [x, y, z] = n.to_array3();
    let make = |a: [f64; 3]| V::from_fn(|k| a[k]);
    if V::DIM == 2 {
        return [n, make([-y, x, 0.0]), V::ZERO];
    }
    let sign = 1f64.copysign(z);
    let a = -1.0 / (sign + z);
    let b = x * y * a;
    [
        n,
        make([1.0 + sign * x * x * a, sign * b, -sign * x]),
        make([b, sign + y * y * a, -y]),
    ]
}

/// One side of a contact as a body sees it: the contact, +1 for particle i and −1 for the
/// partner (the impulse acts on i, its opposite on the partner), and the lever arm.
#[derive(Debug, Clone, Copy)]
struct Side {
    contact: usize,
    sign: f64,
    arm: f64,
}

/// The step's local problem from its solved `contacts` and the bodies' inverse masses and
/// inertias; its solution is the contacts' impulses.
pub(crate) fn local_problem<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &[Contact<V>],
    inv_mass: &[f64],
    inv_inertia: &[S::InvInertia],
    time: f64,
) -> Result<LocalProblem, ContactError> {
    if L::ROLLING || L::COHESIVE {
        return Err(ContactError::Unsupported(
            "a local problem of rolling resistance or cohesion (FCLIB has neither)",
        ));
    }
    let d = V::DIM;
    let frames: Vec<[V; 3]> = contacts.iter().map(|c| frame(c.normal)).collect();
    let mut sides: Vec<Vec<Side>> = vec![Vec::new(); inv_mass.len()];
    for (a, c) in contacts.iter().enumerate() {
        sides[c.i].push(Side {
            contact: a,
            sign: 1.0,
            arm: c.arm_i,
        });
        if let Partner::Particle(j) = c.partner {
            sides[j].push(Side {
                contact: a,
                sign: -1.0,
                arm: c.arm_j,
            });
        }
    }
    let mut triplets = Vec::new();
    for (b, list) in sides.iter().enumerate() {
        let spin = if S::ROTATES && L::FRICTION {
            S::inv_inertia(inv_inertia[b])
        } else {
            0.0
        };
        couple(list, inv_mass[b], spin, contacts, &frames, &mut triplets);
    }
    // The diagonal blocks are the contacts' own Delassus blocks, exactly as the engine
    // solves them (the sum over the two bodies equals them up to roundoff).
    for (a, c) in contacts.iter().enumerate() {
        triplets.push((a * d, a * d, c.w.normal()));
        for k in 1..d {
            triplets.push((a * d + k, a * d + k, c.w.tangent()));
        }
    }
    let n = d * contacts.len();
    let in_frame = |a: usize, x: V| -> [f64; 3] {
        let f = &frames[a];
        [x.dot(f[0]), x.dot(f[1]), x.dot(f[2])]
    };
    let (mut q, mut r, mut mu) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::new());
    for (a, c) in contacts.iter().enumerate() {
        q.extend_from_slice(&in_frame(a, c.free.join(c.normal))[..d]);
        r.extend_from_slice(&in_frame(a, c.impulse.join(c.normal))[..d]);
        mu.push(c.cone.mu());
    }
    let mut problem = LocalProblem {
        dim: d,
        w: SparseMatrix::from_triplets(n, n, triplets),
        q,
        mu,
        info: Some(ProblemInfo {
            title: format!("granular-contact step ending at t = {time}"),
            description: format!(
                "Moreau-Jean step of rigid {} ({} contacts), local form u = W r + q",
                if d == 2 { "disks" } else { "spheres" },
                contacts.len()
            ),
            math_info: "W = H M^-1 H^T symmetric positive semi-definite, diagonal blocks \
                        diag(w_n, w_t, w_t); q includes the impact law's shift"
                .into(),
        }),
        solution: None,
        guesses: Vec::new(),
    };
    let u = problem.velocity(&r);
    problem.solution = Some(Reactions { r, u });
    Ok(problem)
}

/// Appends the off-diagonal blocks W_αβ that body b (inverse mass `inv_mass`, inverse
/// inertia `spin`, 0 without rotation) couples among the contact sides `list`: a unit
/// impulse e along component l of contact β changes b's velocity by s_β e/m and its spin by
/// a_β (e × n_β)/I, and contact α's velocity by s_α Δv − a_α Δω × n_α.
fn couple<V: Vector>(
    list: &[Side],
    inv_mass: f64,
    spin: f64,
    contacts: &[Contact<V>],
    frames: &[[V; 3]],
    triplets: &mut Vec<(usize, usize, f64)>,
) {
    if inv_mass == 0.0 && spin == 0.0 {
        return;
    }
    let d = V::DIM;
    for beta in list {
        let n_beta = contacts[beta.contact].normal;
        for (l, &e) in frames[beta.contact].iter().take(d).enumerate() {
            let dv = e * (beta.sign * inv_mass);
            let dw = e.cross(n_beta) * (beta.arm * spin);
            for alpha in list.iter().filter(|s| s.contact != beta.contact) {
                let n_alpha = contacts[alpha.contact].normal;
                let dg = dv * alpha.sign - V::spin_velocity(dw, n_alpha) * alpha.arm;
                for (k, f) in frames[alpha.contact].iter().take(d).enumerate() {
                    let value = f.dot(dg);
                    if value != 0.0 {
                        triplets.push((alpha.contact * d + k, beta.contact * d + l, value));
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::frame;
    use granular_core::glam::{DVec2, DVec3};

    #[test]
    fn frames_are_orthonormal_and_right_handed() {
        for n in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            DVec3::new(0.3, -0.4, 0.5).normalize(),
            DVec3::new(-0.1, 0.2, -0.9).normalize(),
        ] {
            let [n, t1, t2] = frame(n);
            for (a, b) in [(n, t1), (n, t2), (t1, t2)] {
                assert!(a.dot(b).abs() < 1e-15);
            }
            assert!((t1.length() - 1.0).abs() < 1e-15 && (t2.length() - 1.0).abs() < 1e-15);
            assert!((t1.cross(t2) - n).length() < 1e-15);
        }
        let [n, t, _] = frame(DVec2::new(0.6, 0.8));
        assert_eq!(t, DVec2::new(-0.8, 0.6));
        assert!(n.perp_dot(t) > 0.0);
    }
}
