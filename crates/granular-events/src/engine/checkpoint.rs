//! Checkpoint and restart: the engine's complete state as bytes.
//!
//! Everything the engine holds is saved as it is, the event calendar included, so that the
//! restored engine pops the same events in the same order (ties too) as the one saved: the
//! particle states and agendas, the cell list, the collapse detector and its tracks, the
//! TC clocks, the renumbering, the counters and the statistics. Only the scratch of a
//! neighbour scan, which every scan overwrites before reading, is rebuilt empty.

use std::io::{Read, Write};

use granular_core::Spin;
use granular_core::checkpoint::{self, CheckpointError};
use granular_scene::ParryVector;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::EventDriven;
use crate::calendar::EventCalendar;
use granular_collision::CollisionLaw;

impl<V, S, L, Q> EventDriven<V, S, L, Q>
where
    V: ParryVector,
    S: Spin,
    L: CollisionLaw<V, S> + Serialize + DeserializeOwned,
    Q: EventCalendar + Serialize + DeserializeOwned,
{
    /// Writes the engine's complete state to `writer` (see
    /// [`granular_core::checkpoint`] for the file): [`EventDriven::restore`] reads it back
    /// into an engine that continues bit for bit as this one would.
    ///
    /// The law is saved with the engine: the library's laws serialise; a law of one's own
    /// must implement `Serialize` and `Deserialize`.
    ///
    /// # Errors
    /// [`CheckpointError::Halted`] if the engine stopped at an error, or the writer's error.
    pub fn checkpoint(&self, writer: impl Write) -> Result<(), CheckpointError> {
        if let Some(error) = &self.halted {
            return Err(CheckpointError::Halted {
                reason: error.to_string(),
            });
        }
        checkpoint::save(writer, core::any::type_name::<Self>(), self)
    }

    /// An engine from a file written by [`EventDriven::checkpoint`] of the same type.
    ///
    /// # Errors
    /// A [`CheckpointError`] saying why the file cannot be read: not a checkpoint, written
    /// by another library version or for another engine type, truncated or corrupted.
    pub fn restore(reader: impl Read) -> Result<Self, CheckpointError> {
        checkpoint::load(reader, core::any::type_name::<Self>())
    }
}
