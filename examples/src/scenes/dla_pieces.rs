//! A walker growth in pieces, for the `dla` example: a checkpoint every N particles, and a
//! growth resumed from one.
//!
//! With a checkpoint interval the growth pauses at every multiple of it and writes the
//! paused state ([`PausedGrowth`]) to `dla.ckpt` in the output folder (through a temporary
//! file, so an interrupted write leaves the previous checkpoint in place). A growth resumed
//! from such a file with the same options ends with the cluster of the uninterrupted
//! growth, bit for bit: the paused state is the aggregate, the random stream and the
//! counts, and everything else is rebuilt from the aggregate exactly.

use std::path::{Path, PathBuf};

use granular::aggregation::{Cluster, PausedGrowth, Progress, Resumable};
use granular::core::Vector;
use granular::core::checkpoint;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Name of the checkpoint file in the output folder.
pub const CHECKPOINT: &str = "dla.ckpt";

/// Where a growth pauses and where it starts.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Pieces {
    /// Pause and write a checkpoint at every multiple of this many particles.
    pub every: Option<usize>,
    /// Start from this checkpoint instead of the seed.
    pub resume: Option<PathBuf>,
    /// Stop (after writing the checkpoint) once this many particles have grown.
    pub stop_at: Option<usize>,
}

/// Grows `model`'s member 0 in pieces into `out`: the cluster, or `None` if the growth
/// stopped at [`Pieces::stop_at`] before the end.
///
/// # Errors
/// The growth's error, or a checkpoint that cannot be read (another model's, or not one)
/// or written.
pub fn grow<V, G>(
    model: &G,
    pieces: &Pieces,
    out: &Path,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Option<Cluster<V>>, Box<dyn std::error::Error>>
where
    V: Vector,
    G: Resumable<V>,
    G::Site: Serialize + DeserializeOwned,
{
    let kind = core::any::type_name::<G>();
    let end = model.target().min(pieces.stop_at.unwrap_or(usize::MAX));
    let next = |grown: usize| match pieces.every {
        Some(every) => ((grown / every + 1) * every).min(end),
        None => end,
    };
    let mut paused: PausedGrowth<G::Site> = match &pieces.resume {
        Some(path) => {
            let file = std::fs::File::open(path)
                .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
            checkpoint::load(std::io::BufReader::new(file), kind)?
        }
        None => model.grow_until(0, next(0), progress)?,
    };
    while paused.len() < end {
        if pieces.every.is_some() {
            save(&paused, kind, out)?;
        }
        paused = model.resume_until(&paused, next(paused.len()), progress)?;
    }
    if pieces.every.is_some() || pieces.stop_at.is_some() {
        save(&paused, kind, out)?;
    }
    if paused.len() < model.target() {
        return Ok(None);
    }
    Ok(Some(model.resume(&paused, progress)?))
}

/// Writes the checkpoint through a temporary file.
fn save<S: Serialize>(
    paused: &PausedGrowth<S>,
    kind: &str,
    out: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let partial = out.join(format!("{CHECKPOINT}.partial"));
    let mut file = std::io::BufWriter::new(std::fs::File::create(&partial)?);
    checkpoint::save(&mut file, kind, paused)?;
    drop(file);
    std::fs::rename(&partial, out.join(CHECKPOINT))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular::aggregation::{LatticeDla, OffLattice};
    use granular::prelude::{DVec2, DVec3};

    /// Positions (bits), parents and every count but the wall-clock seconds.
    fn fingerprint<V: Vector>(c: &Cluster<V>) -> Vec<u64> {
        let s = c.stats();
        let counts = [s.walkers, s.steps, s.returns, s.lost, s.rejected];
        let positions = c
            .positions()
            .iter()
            .flat_map(|p| p.to_array3().map(f64::to_bits));
        let parents = c.parents().iter().map(|&p| u64::from(p));
        counts.into_iter().chain(positions).chain(parents).collect()
    }

    /// Stops at `stop` with checkpoints every `every`, resumes from the file, and compares
    /// with the straight growth.
    fn interrupted_and_resumed<V: Vector, G>(model: &G, every: usize, stop: usize, name: &str)
    where
        G: Resumable<V>,
        G::Site: Serialize + DeserializeOwned,
    {
        let dir = std::env::temp_dir().join(format!("dla-resume-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let straight = model.grow_member(0, &mut |_| {}).unwrap();
        let first = Pieces {
            every: Some(every),
            stop_at: Some(stop),
            resume: None,
        };
        assert!(grow(model, &first, &dir, &mut |_| {}).unwrap().is_none());
        let rest = Pieces {
            every: Some(every),
            stop_at: None,
            resume: Some(dir.join(CHECKPOINT)),
        };
        let resumed = grow(model, &rest, &dir, &mut |_| {}).unwrap().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(fingerprint(&resumed), fingerprint(&straight));
    }

    #[test]
    fn a_resumed_dla_ends_with_the_cluster_of_a_straight_growth() {
        let model = OffLattice::<DVec2>::new(400, 1.0).unwrap().seed(3);
        interrupted_and_resumed(&model, 100, 250, "off2");
        let model = LatticeDla::<DVec3>::new(300).unwrap().seed(4);
        interrupted_and_resumed(&model, 70, 150, "lattice3");
    }

    #[test]
    fn a_checkpoint_of_another_walker_is_refused() {
        let dir = std::env::temp_dir().join(format!("dla-kind-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let off = OffLattice::<DVec2>::new(100, 1.0).unwrap();
        let pieces = Pieces {
            every: Some(50),
            stop_at: Some(50),
            resume: None,
        };
        grow(&off, &pieces, &dir, &mut |_| {}).unwrap();
        let lattice = LatticeDla::<DVec2>::new(100).unwrap();
        let pieces = Pieces {
            resume: Some(dir.join(CHECKPOINT)),
            ..Pieces::default()
        };
        let error = grow(&lattice, &pieces, &dir, &mut |_| {}).unwrap_err();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(error.to_string().contains("LatticeDla"), "{error}");
    }
}
