//! The growth-probability (harmonic) measure of a grown cluster: probe walkers launched and
//! moved by the growth loop itself, each recorded where it would stick and then removed.

use granular_core::{ParameterError, rng};

use super::OffLattice;
use super::engine::Engine;
use crate::StepRule;
use crate::cluster::{Cluster, Geometry as ClusterGeometry};
use crate::error::AggregationError;
use crate::grid::Domain;
use crate::launch::Radial;
use crate::near::{ExactRule, MinimumStep, NearRule};
use crate::space::Space;

impl<V: Space> OffLattice<V> {
    /// The growth-probability measure of `cluster`: `probes` walkers launched, moved and
    /// stuck by exactly the rules of this model's growth loop (its step rule, launch,
    /// sticking probability and grids), each counted on the particle it would stick to and
    /// not added. Returns the hits per particle, in the cluster's growth order; hits / probes
    /// estimates the probability that the next particle attaches there, the harmonic
    /// measure of the aggregate's capture surface (for sticking on first contact). Probe k
    /// of a seed is the same walk however the cluster was grown.
    ///
    /// ```
    /// use granular_aggregation::{Growth, OffLattice};
    /// use glam::DVec2;
    ///
    /// let model = OffLattice::<DVec2>::new(2_000, 1.0)?.seed(5);
    /// let cluster = model.grow()?;
    /// let hits = model.harmonic_measure(&cluster, 20_000, 1)?;
    /// assert_eq!(hits.iter().sum::<u64>(), 20_000);
    /// // The tips screen the interior: the first tenth of the particles, the core, gets
    /// // less than a hundredth of the growth (a uniform measure would give it a tenth).
    /// let core: u64 = hits[..200].iter().sum();
    /// assert!(core < 200, "{core}");
    /// # Ok::<(), granular_aggregation::AggregationError>(())
    /// ```
    ///
    /// # Errors
    /// No probes; a cluster grown on a substrate, or with another particle radius; the
    /// errors of the growth's grids.
    pub fn harmonic_measure(
        &self,
        cluster: &Cluster<V>,
        probes: u64,
        seed: u64,
    ) -> Result<Vec<u64>, AggregationError> {
        if probes == 0 {
            return Err(ParameterError::TooFew {
                name: "probe walkers",
                value: 0,
                min: 1,
            }
            .into());
        }
        if cluster.geometry() != ClusterGeometry::Radial {
            return Err(AggregationError::Unsupported {
                what: "the harmonic measure of a deposit",
                why: "probes are launched about a seed; a deposit's walkers come from a plane"
                    .to_string(),
            });
        }
        // The radius is copied, not computed: any difference beyond roundoff is another one.
        if (cluster.particle_radius() - self.radius).abs() > 1e-12 * self.radius {
            return Err(AggregationError::Unsupported {
                what: "probing a cluster of another particle radius",
                why: format!(
                    "the cluster's particles have radius {}, the model's {}",
                    cluster.particle_radius(),
                    self.radius
                ),
            });
        }
        match self.step {
            StepRule::Exact => self.probe(V::Exact::exact()?, cluster, probes, seed),
            StepRule::Minimum(length) => self.probe(MinimumStep { length }, cluster, probes, seed),
        }
    }

    fn probe<N: NearRule<V>>(
        &self,
        rule: N,
        cluster: &Cluster<V>,
        probes: u64,
        seed: u64,
    ) -> Result<Vec<u64>, AggregationError> {
        let settings = self.settings();
        let mut engine = Engine::new(
            settings,
            rule,
            Radial::new(settings.contact, self.kill()),
            Domain::centred(self.fine_cell()),
            cluster.len(),
            false,
        );
        // The aggregate rebuilt in growth order, in the frame it grew in.
        let origin = cluster.origin();
        for (&p, &parent) in cluster.positions().iter().zip(cluster.parents()) {
            engine.attach(p - origin, parent)?;
        }
        let mut rng = rng::stream(seed, 0);
        let mut hits = vec![0u64; cluster.len()];
        for _ in 0..probes {
            let (_, parent) = engine.walk(&mut rng);
            hits[parent as usize] += 1;
        }
        Ok(hits)
    }
}
