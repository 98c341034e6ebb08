//! The edge correction of the pair counts: the isotropised set covariance of the window.
//!
//! A statistically homogeneous set seen through a window W has, at separation v, only the
//! pairs whose both ends lie in W: the fraction γ_W(v)/|W| of them, γ_W(v) = |W ∩ (W + v)|.
//! For a box of sides L_a, γ_W(v) = Π_a (L_a − |v_a|), and averaged over directions (the
//! shells are isotropic)
//!
//! - 1D: 1 − r/L₁;
//! - 2D: 1 − (2r/π)(1/L₁ + 1/L₂) + r²/(π L₁L₂);
//! - 3D: 1 − (r/2)Σ 1/L_a + (2r²/3π)Σ_{a<b} 1/(L_aL_b) − r³/(4π L₁L₂L₃),
//!
//! from ⟨|u_a|⟩ = 2/π and ⟨|u₁u₂|⟩ = 1/π on the circle, ⟨|u_a|⟩ = 1/2, ⟨|u_au_b|⟩ = 2/(3π)
//! and ⟨|u₁u₂u₃|⟩ = 1/(4π) on the sphere, valid for r ≤ min L_a (docs/theory.md,
//! "Correlation function: edge correction"). Dividing the shell counts by it is the
//! translation (Ohser) correction in its isotropic form.

/// γ̄_W(r)/|W| for a box of sides `sides` (one to three of them).
pub(crate) fn covariance_fraction(sides: &[f64], r: f64) -> f64 {
    use core::f64::consts::PI;
    let inv: Vec<f64> = sides.iter().map(|l| 1.0 / l).collect();
    match inv[..] {
        [a] => 1.0 - r * a,
        [a, b] => 1.0 - 2.0 * r / PI * (a + b) + r * r / PI * a * b,
        [a, b, c] => {
            1.0 - 0.5 * r * (a + b + c) + 2.0 * r * r / (3.0 * PI) * (a * b + a * c + b * c)
                - r.powi(3) / (4.0 * PI) * a * b * c
        }
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// γ_W(v)/|W| = Π(1 − |v_a|/L_a) averaged over many directions by brute force: a
    /// midpoint rule in angle (2D) or in (cos θ, φ) (3D, uniform on the sphere).
    fn by_directions(sides: &[f64], r: f64) -> f64 {
        let k = 400;
        let frac = |u: &[f64]| {
            u.iter()
                .zip(sides)
                .map(|(c, l)| 1.0 - r * c.abs() / l)
                .product::<f64>()
        };
        if sides.len() == 2 {
            (0..k)
                .map(|i| {
                    let t = (f64::from(i) + 0.5) / f64::from(k) * 2.0 * core::f64::consts::PI;
                    frac(&[t.cos(), t.sin()])
                })
                .sum::<f64>()
                / f64::from(k)
        } else {
            let mut s = 0.0;
            for i in 0..k {
                let z = -1.0 + 2.0 * (f64::from(i) + 0.5) / f64::from(k);
                for j in 0..k {
                    let p = (f64::from(j) + 0.5) / f64::from(k) * 2.0 * core::f64::consts::PI;
                    let w = (1.0 - z * z).sqrt();
                    s += frac(&[w * p.cos(), w * p.sin(), z]);
                }
            }
            s / f64::from(k * k)
        }
    }

    #[test]
    fn closed_forms_match_the_direction_average() {
        // The midpoint rule's error on these smooth periodic integrands is far below 10⁻⁶.
        for (sides, r) in [
            (vec![1.0, 1.0], 0.25),
            (vec![2.0, 0.7], 0.6),
            (vec![1.0, 1.0, 1.0], 0.3),
            (vec![3.0, 1.0, 0.5], 0.45),
        ] {
            let (got, want) = (covariance_fraction(&sides, r), by_directions(&sides, r));
            assert!(
                (got - want).abs() < 1e-5,
                "{sides:?} r {r}: {got} vs {want}"
            );
        }
        assert!((covariance_fraction(&[2.0], 0.5) - 0.75).abs() < 1e-15);
    }
}
