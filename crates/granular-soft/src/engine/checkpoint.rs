//! Checkpoint and restart: the engine's complete state as bytes.
//!
//! Everything the engine holds is saved as it is: positions, velocities, spins, the forces
//! of the last evaluation (velocity Verlet's first half-kick reads them), the integrator's
//! own state, the Verlet and near lists with their tangential histories, reference
//! positions and build times (the skin criterion and so the rebuild schedule depend on
//! them), the wall lists and their histories, the servo pistons, time, its anchor and the
//! step counter. A restored engine therefore takes the same steps, rebuilds its lists at
//! the same steps and sums its forces in the same order as the one saved.

use std::io::{Read, Write};

use granular_core::Spin;
use granular_core::checkpoint::{self, CheckpointError};
use granular_scene::ParryVector;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::SoftEngine;
use crate::integrator::Integrator;
use crate::law::ContactForce;

impl<V, S, L, I> SoftEngine<V, S, L, I>
where
    V: ParryVector,
    S: Spin,
    L: ContactForce<V, S> + Serialize + DeserializeOwned,
    L::History: Serialize + DeserializeOwned,
    I: Integrator<V, S> + Serialize + DeserializeOwned,
{
    /// Writes the engine's complete state to `writer` (see
    /// [`granular_core::checkpoint`] for the file): [`SoftEngine::restore`] reads it back
    /// into an engine that continues bit for bit as this one would.
    ///
    /// The laws are saved with the engine: the library's laws serialise; a law of one's own
    /// must implement `Serialize` and `Deserialize`, and so must its `History`.
    ///
    /// # Errors
    /// The writer's error, or [`CheckpointError::Encoding`] for a wall of a user's own
    /// parry shape.
    pub fn checkpoint(&self, writer: impl Write) -> Result<(), CheckpointError> {
        checkpoint::save(writer, core::any::type_name::<Self>(), self)
    }

    /// An engine from a file written by [`SoftEngine::checkpoint`] of the same type.
    ///
    /// # Errors
    /// A [`CheckpointError`] saying why the file cannot be read: not a checkpoint, written
    /// by another library version or for another engine type, truncated or corrupted.
    pub fn restore(reader: impl Read) -> Result<Self, CheckpointError> {
        checkpoint::load(reader, core::any::type_name::<Self>())
    }
}
