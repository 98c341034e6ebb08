//! Seed determinism: the same seed and settings give the same cluster bit for bit, other
//! seeds and ensemble members differ, an ensemble member is the same cluster whether grown
//! alone or in a (possibly parallel) ensemble, and progress is reported in order.

use glam::{DVec2, DVec3};
use granular_aggregation::{
    Cluster, DielectricBreakdown, Growth, LatticeDla, OffLattice, Progress, ensemble,
};
use granular_core::Vector;

fn same<V: Vector>(a: &Cluster<V>, b: &Cluster<V>) -> bool {
    a.parents() == b.parents()
        && a.positions().len() == b.positions().len()
        && a.positions()
            .iter()
            .zip(b.positions())
            .all(|(x, y)| (0..V::DIM).all(|k| x.get(k).to_bits() == y.get(k).to_bits()))
}

#[test]
fn same_seed_same_cluster() {
    let m2 = OffLattice::<DVec2>::new(3_000, 1.0).unwrap().seed(7);
    assert!(same(&m2.grow().unwrap(), &m2.grow().unwrap()));
    assert!(!same(
        &m2.grow().unwrap(),
        &m2.clone().seed(8).grow().unwrap()
    ));
    let m3 = OffLattice::<DVec3>::new(1_000, 1.0)
        .unwrap()
        .sticking(0.5)
        .unwrap()
        .seed(7);
    assert!(same(&m3.grow().unwrap(), &m3.grow().unwrap()));
    let l = LatticeDla::<DVec3>::new(2_000).unwrap().seed(7);
    assert!(same(&l.grow().unwrap(), &l.grow().unwrap()));
    let d = DielectricBreakdown::new(150, 1.0).unwrap().seed(7);
    assert!(same(&d.grow().unwrap(), &d.grow().unwrap()));
}

#[test]
fn ensemble_members_are_the_clusters_grown_alone() {
    let model = OffLattice::<DVec2>::new(1_500, 1.0).unwrap().seed(11);
    let members = ensemble(&model, 5).unwrap();
    for (k, c) in members.iter().enumerate() {
        let alone = model.grow_member(k as u64, &mut |_| {}).unwrap();
        assert!(same(c, &alone), "member {k}");
    }
    assert!(!same(&members[0], &members[1]));
    // Member 0 is what `grow` returns.
    assert!(same(&members[0], &model.grow().unwrap()));
}

#[test]
fn progress_is_reported_in_order() {
    let mut seen: Vec<Progress> = Vec::new();
    let c = OffLattice::<DVec2>::new(2_000, 1.0)
        .unwrap()
        .progress_every(500)
        .grow_with_progress(|p| seen.push(*p))
        .unwrap();
    let counts: Vec<usize> = seen.iter().map(|p| p.particles).collect();
    assert_eq!(counts, vec![500, 1000, 1500, 2000]);
    assert!(
        seen.windows(2)
            .all(|w| w[1].radius >= w[0].radius && w[1].elapsed >= w[0].elapsed)
    );
    assert!(seen.iter().all(|p| p.target == 2_000 && p.rate > 0.0));
    // Reporting does not change the cluster.
    assert!(same(
        &c,
        &OffLattice::<DVec2>::new(2_000, 1.0)
            .unwrap()
            .grow()
            .unwrap()
    ));
}
