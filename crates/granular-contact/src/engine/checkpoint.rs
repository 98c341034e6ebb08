//! Checkpoint and restart: the engine's complete state as bytes.
//!
//! Everything the engine holds is saved as it is: the scene, the contacts of the last step
//! with their impulses (the warm start of the next solve), the warm-start table and the
//! step it was taken at, the shuffling generator, the last step's report, the totals and
//! the wall forces, and the scratch of a step, so that a restored engine solves the same
//! problems from the same starting impulses in the same order as the one saved.

use std::io::{Read, Write};

use granular_core::Spin;
use granular_core::checkpoint::{self, CheckpointError};
use granular_scene::ParryVector;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::ContactDynamics;
use crate::law::ContactLaw;

impl<V, S, L> ContactDynamics<V, S, L>
where
    V: ParryVector,
    S: Spin,
    L: ContactLaw<S> + Serialize + DeserializeOwned,
{
    /// Writes the engine's complete state to `writer` (see
    /// [`granular_core::checkpoint`] for the file): [`ContactDynamics::restore`] reads it
    /// back into an engine that continues bit for bit as this one would.
    ///
    /// The law is saved with the engine: the library's laws serialise; a law of one's own
    /// must implement `Serialize` and `Deserialize`.
    ///
    /// # Errors
    /// The writer's error, or [`CheckpointError::Encoding`] for a wall of a user's own
    /// parry shape.
    pub fn checkpoint(&self, writer: impl Write) -> Result<(), CheckpointError> {
        checkpoint::save(writer, core::any::type_name::<Self>(), self)
    }

    /// An engine from a file written by [`ContactDynamics::checkpoint`] of the same type.
    ///
    /// # Errors
    /// A [`CheckpointError`] saying why the file cannot be read: not a checkpoint, written
    /// by another library version or for another engine type, truncated or corrupted.
    pub fn restore(reader: impl Read) -> Result<Self, CheckpointError> {
        checkpoint::load(reader, core::any::type_name::<Self>())
    }
}
