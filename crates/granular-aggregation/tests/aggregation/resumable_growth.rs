//! Resumable growth: a growth paused at n particles, written to a checkpoint file, read
//! back and grown on to N ends with the cluster the uninterrupted growth to N ends with,
//! bit for bit: positions, parents and every count of walkers, moves and returns.

use glam::{DVec2, DVec3};
use granular_aggregation::{Cluster, Growth, LatticeDla, OffLattice, PausedGrowth, Space};
use granular_core::checkpoint;

/// Everything a cluster shows but the wall-clock seconds, as bits.
fn fingerprint<V: Space>(cluster: &Cluster<V>) -> Vec<u64> {
    let s = cluster.stats();
    let counts = [
        s.walkers,
        s.steps,
        s.returns,
        s.lost,
        s.rejected,
        s.memory_bytes as u64,
    ];
    let parents = cluster.parents().iter().map(|&p| u64::from(p));
    let positions = cluster
        .positions()
        .iter()
        .flat_map(|p| (0..V::DIM).map(|a| p.get(a).to_bits()).collect::<Vec<_>>());
    counts.into_iter().chain(parents).chain(positions).collect()
}

/// Pauses `model`'s growth of member 1 at `n`, checkpoints it to bytes, restores it and
/// grows on; asserts the result is the straight growth's.
fn paused_and_resumed<V: Space + serde::Serialize + serde::de::DeserializeOwned>(
    model: &OffLattice<V>,
    n: usize,
) {
    let straight = model.grow_member(1, &mut |_| {}).unwrap();
    let paused = model.grow_until(1, n, &mut |_| {}).unwrap();
    assert_eq!(paused.len(), n);
    let mut bytes = Vec::new();
    checkpoint::save(&mut bytes, "paused growth", &paused).unwrap();
    drop(paused);
    let restored: PausedGrowth<V> = checkpoint::load(bytes.as_slice(), "paused growth").unwrap();
    // Paused twice more on the way: each pause rebuilds the grids from the particles.
    let halfway = model
        .resume_until(&restored, (n + model.particles()) / 2, &mut |_| {})
        .unwrap();
    let resumed = model.resume(&halfway, &mut |_| {}).unwrap();
    assert_eq!(fingerprint(&resumed), fingerprint(&straight));
    assert_eq!(resumed.positions().len(), model.particles());
}

#[test]
fn a_paused_off_lattice_growth_in_2d_resumes_bit_for_bit() {
    let model = OffLattice::<DVec2>::new(600, 0.5).unwrap().seed(21);
    paused_and_resumed(&model, 150);
}

#[test]
fn a_paused_off_lattice_growth_in_3d_resumes_bit_for_bit() {
    let model = OffLattice::<DVec3>::new(400, 0.5).unwrap().seed(22);
    paused_and_resumed(&model, 100);
}

/// On a substrate, with a sticking probability below one (rejections and rebounds draw
/// from the stream too).
#[test]
fn a_paused_substrate_growth_with_rebounds_resumes_bit_for_bit() {
    let model = OffLattice::<DVec2>::new(500, 0.5)
        .unwrap()
        .seed(23)
        .substrate(40.0)
        .unwrap()
        .sticking(0.3)
        .unwrap();
    paused_and_resumed(&model, 120);
}

#[test]
fn a_pause_beyond_the_model_or_behind_the_growth_is_refused() {
    let model = OffLattice::<DVec2>::new(50, 0.5).unwrap();
    let error = model.grow_until(0, 51, &mut |_| {}).unwrap_err();
    assert!(error.to_string().contains("51"), "{error}");
    let paused = model.grow_until(0, 30, &mut |_| {}).unwrap();
    let error = model.resume_until(&paused, 20, &mut |_| {}).unwrap_err();
    assert!(error.to_string().contains("30"), "{error}");
}

/// Pauses `model`'s growth of member 2 at `n` sites, checkpoints, restores and grows on.
fn lattice_paused_and_resumed<V>(model: &LatticeDla<V>, n: usize)
where
    V: Space,
    V::Lattice: serde::Serialize + serde::de::DeserializeOwned,
{
    let straight = model.grow_member(2, &mut |_| {}).unwrap();
    let paused = model.grow_until(2, n, &mut |_| {}).unwrap();
    let mut bytes = Vec::new();
    checkpoint::save(&mut bytes, "paused lattice growth", &paused).unwrap();
    drop(paused);
    let restored: PausedGrowth<V::Lattice> =
        checkpoint::load(bytes.as_slice(), "paused lattice growth").unwrap();
    let resumed = model.resume(&restored, &mut |_| {}).unwrap();
    assert_eq!(fingerprint(&resumed), fingerprint(&straight));
}

#[test]
fn a_paused_lattice_growth_in_2d_resumes_bit_for_bit() {
    lattice_paused_and_resumed(&LatticeDla::<DVec2>::new(800).unwrap().seed(24), 300);
}

#[test]
fn a_paused_lattice_growth_in_3d_resumes_bit_for_bit() {
    lattice_paused_and_resumed(&LatticeDla::<DVec3>::new(600).unwrap().seed(25), 200);
}

/// With noise reduction (a site is taken at its fourth hit): the hit counts pause too.
#[test]
fn a_paused_noise_reduced_lattice_growth_resumes_bit_for_bit() {
    let model = LatticeDla::<DVec2>::new(500)
        .unwrap()
        .seed(26)
        .noise_reduction(4)
        .unwrap();
    lattice_paused_and_resumed(&model, 170);
}
