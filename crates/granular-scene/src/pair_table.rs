//! A law per material pair: the one table every engine builds from a scene's materials.
//!
//! The scene holds the user's materials; an engine needs, for each contact, the law of the
//! two materials that touch. [`PairTable`] is that table: built once, read at every contact
//! with two small loads. A law that takes one constant for all pairs is the one-material case
//! ([`PairTable::uniform`]), not a second path.
//!
//! Particle–particle tables are symmetric: the rule is called once per unordered pair and the
//! entry (a, b) is the entry (b, a). Particle–wall tables are not: row = the particle's
//! material, column = the wall's.

use crate::material::Material;
use crate::particles::MaterialId;

/// A law for every ordered pair of material ids, `n × n`.
///
/// ```
/// use granular_scene::{Material, PairTable};
/// let steel = Material::new(7800.0, 200e9, 0.3, 0.9)?;
/// let rubber = Material::new(1100.0, 0.05e9, 0.49, 0.6)?;
/// // Restitution per pair, from the materials' mixing rule.
/// let table = PairTable::particle_pairs(&[steel, rubber], |a, b| {
///     Ok::<_, granular_core::ParameterError>(a.pair(b).restitution)
/// })?;
/// assert!((table.get(0, 1) - (0.9f64 * 0.6).sqrt()).abs() < 1e-15);
/// assert_eq!(table.get(0, 1), table.get(1, 0));
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PairTable<L> {
    n: usize,
    laws: Vec<L>,
}

impl<L: Clone> PairTable<L> {
    /// The same law for every pair of `materials` materials (at least one).
    #[must_use]
    pub fn uniform(law: L, materials: usize) -> Self {
        let n = materials.max(1);
        Self {
            n,
            laws: vec![law; n * n],
        }
    }

    /// The law of every unordered pair of `materials` from `rule(a, b)`, called once per pair
    /// with a ≤ b; (b, a) gets the same law.
    ///
    /// # Errors
    /// The first error `rule` returns.
    pub fn particle_pairs<E>(
        materials: &[Material],
        mut rule: impl FnMut(&Material, &Material) -> Result<L, E>,
    ) -> Result<Self, E> {
        let n = materials.len();
        let mut cells: Vec<Option<L>> = vec![None; n * n];
        for a in 0..n {
            for b in a..n {
                let law = rule(&materials[a], &materials[b])?;
                cells[b * n + a] = Some(law.clone());
                cells[a * n + b] = Some(law);
            }
        }
        Ok(Self {
            n,
            laws: cells.into_iter().flatten().collect(),
        })
    }

    /// The law of a particle of material `p` against a wall of material `w`, for every
    /// ordered (p, w), from `rule(particle, wall)`.
    ///
    /// # Errors
    /// The first error `rule` returns.
    pub fn wall_pairs<E>(
        materials: &[Material],
        mut rule: impl FnMut(&Material, &Material) -> Result<L, E>,
    ) -> Result<Self, E> {
        let n = materials.len();
        let mut laws = Vec::with_capacity(n * n);
        for p in materials {
            for w in materials {
                laws.push(rule(p, w)?);
            }
        }
        Ok(Self { n, laws })
    }

    /// Replaces the law of the pair (a, b) and, for a symmetric table, of (b, a): a measured
    /// pair value overrides the mixing rule.
    ///
    /// # Errors
    /// [`UnknownPair`] when either id is not below [`PairTable::materials`].
    pub fn set_pair(&mut self, a: MaterialId, b: MaterialId, law: L) -> Result<(), UnknownPair> {
        let (a, b) = self.check(a, b)?;
        self.laws[b * self.n + a] = law.clone();
        self.laws[a * self.n + b] = law;
        Ok(())
    }

    /// Replaces the law of the ordered pair (particle material `p`, wall material `w`) only.
    ///
    /// # Errors
    /// [`UnknownPair`] when either id is not below [`PairTable::materials`].
    pub fn set_ordered(&mut self, p: MaterialId, w: MaterialId, law: L) -> Result<(), UnknownPair> {
        let (p, w) = self.check(p, w)?;
        self.laws[p * self.n + w] = law;
        Ok(())
    }
}

impl<L> PairTable<L> {
    /// How many materials the table covers.
    #[must_use]
    pub fn materials(&self) -> usize {
        self.n
    }

    /// The law of (a, b). Ids come from a validated scene, so they are in range; an id out
    /// of range is a bug in the caller and panics.
    #[inline]
    #[must_use]
    pub fn get(&self, a: MaterialId, b: MaterialId) -> &L {
        &self.laws[usize::from(a) * self.n + usize::from(b)]
    }

    /// Every law in the table (each unordered pair of a symmetric table twice).
    pub fn iter(&self) -> impl Iterator<Item = &L> {
        self.laws.iter()
    }

    fn check(&self, a: MaterialId, b: MaterialId) -> Result<(usize, usize), UnknownPair> {
        let (ua, ub) = (usize::from(a), usize::from(b));
        if ua < self.n && ub < self.n {
            Ok((ua, ub))
        } else {
            Err(UnknownPair {
                a,
                b,
                materials: self.n,
            })
        }
    }
}

/// A material pair outside a [`PairTable`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("material pair ({a}, {b}) is outside a table of {materials} materials")]
pub struct UnknownPair {
    /// First id.
    pub a: MaterialId,
    /// Second id.
    pub b: MaterialId,
    /// Materials in the table.
    pub materials: usize,
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the table stores and returns values; they must come back bit for bit
mod tests {
    use super::*;

    fn materials() -> Vec<Material> {
        vec![
            Material::new(1.0, 1.0, 0.25, 0.9).unwrap(),
            Material::new(2.0, 3.0, 0.3, 0.4).unwrap(),
            Material::new(3.0, 5.0, 0.2, 0.1).unwrap(),
        ]
    }

    #[test]
    fn particle_pairs_are_symmetric_and_call_the_rule_once_per_pair() {
        let mut calls = 0;
        let t = PairTable::particle_pairs(&materials(), |a, b| {
            calls += 1;
            Ok::<_, ()>(a.restitution() * 10.0 + b.restitution())
        })
        .unwrap();
        assert_eq!(calls, 6);
        for a in 0..3 {
            for b in 0..3 {
                assert_eq!(t.get(a, b), t.get(b, a));
            }
        }
        // The rule sees (lower id, higher id): 0.9·10 + 0.4.
        assert!((t.get(1, 0) - 9.4).abs() < 1e-12);
    }

    #[test]
    fn wall_pairs_keep_the_order_and_overrides_reach_one_cell() {
        let m = materials();
        let mut t =
            PairTable::wall_pairs(&m, |p, w| Ok::<_, ()>((p.density(), w.density()))).unwrap();
        assert_eq!(*t.get(0, 2), (1.0, 3.0));
        assert_eq!(*t.get(2, 0), (3.0, 1.0));
        t.set_ordered(0, 2, (7.0, 7.0)).unwrap();
        assert_eq!(*t.get(0, 2), (7.0, 7.0));
        assert_eq!(*t.get(2, 0), (3.0, 1.0));
        let e = t.set_pair(0, 3, (0.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("(0, 3)"), "{e}");
    }

    #[test]
    fn uniform_tables_take_overrides() {
        let mut t = PairTable::uniform(0.5, 3);
        assert_eq!(t.materials(), 3);
        t.set_pair(1, 2, 0.7).unwrap();
        assert_eq!(*t.get(2, 1), 0.7);
        assert_eq!(*t.get(0, 1), 0.5);
    }

    #[test]
    fn the_rules_error_comes_back() {
        let e = PairTable::<f64>::particle_pairs(&materials(), |a, _| {
            if a.density() > 1.5 {
                Err("too dense")
            } else {
                Ok(1.0)
            }
        })
        .unwrap_err();
        assert_eq!(e, "too dense");
    }
}
