//! Checkpoint files: an engine's complete state as bytes, to continue a run bit for bit.
//!
//! A file is a short header and the state encoded by [`postcard`], which stores every
//! `f64` as its eight bytes, so that a restored state equals the saved one bit for bit (a
//! text format would round each number through decimal, and JSON has no ±∞, which event
//! calendars hold). The header names
//!
//! - the file format ([`FORMAT`]) and the version of the library that wrote it: the state
//!   is the engine's internal layout, which may change with any release;
//! - the kind of state (the engine's full type, dimension, spin and law included), so that
//!   a 2D file is not read into a 3D engine;
//! - the payload's length and a 64-bit FNV-1a checksum of it, so that a truncated or
//!   corrupted file is an error, never a wrong engine.
//!
//! Each engine crate calls [`save`] and [`load`] from its own `checkpoint` and `restore`.
//!
//! ```
//! # fn main() -> Result<(), granular_core::checkpoint::CheckpointError> {
//! use granular_core::checkpoint::{load, save, CheckpointError};
//! let state = vec![0.1_f64, f64::INFINITY, -0.0];
//! let mut bytes = Vec::new();
//! save(&mut bytes, "demo", &state)?;
//! let back: Vec<f64> = load(bytes.as_slice(), "demo")?;
//! assert!(back.iter().zip(&state).all(|(a, b)| a.to_bits() == b.to_bits()));
//! assert!(matches!(load::<Vec<f64>>(&bytes[..bytes.len() - 1], "demo"), Err(CheckpointError::Truncated { .. })));
//! # Ok(())
//! # }
//! ```

use std::io::{Read, Write};

use serde::Serialize;
use serde::de::DeserializeOwned;
use thiserror::Error;

/// The version of the file layout (header and encoding) this library writes and reads.
pub const FORMAT: u32 = 1;

/// The first bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"GRANCKPT";

/// The version of the library whose state layout a file holds.
const LIBRARY: &str = env!("CARGO_PKG_VERSION");

/// Why a checkpoint could not be written or read.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// The writer or reader failed.
    #[error("checkpoint I/O failed: {0}")]
    Io(#[from] std::io::Error),
    /// The file does not start with [`MAGIC`].
    #[error("not a granular checkpoint (the file does not start with {MAGIC:?})")]
    NotACheckpoint,
    /// The file was written in another file format or by another library version.
    #[error(
        "checkpoint written by format {found_format} of granular {found_library}; this is \
         format {FORMAT} of granular {LIBRARY}, which reads only its own"
    )]
    Version {
        /// The file's format.
        found_format: u32,
        /// The library version that wrote the file.
        found_library: String,
    },
    /// The file holds another kind of state (another engine, dimension, spin or law).
    #[error("checkpoint holds a {found}, not a {expected}")]
    Kind {
        /// What the file holds.
        found: String,
        /// What the caller asked for.
        expected: String,
    },
    /// The file ends before its header or payload does.
    #[error("checkpoint truncated: {have} bytes of state where the header announces {want}")]
    Truncated {
        /// Bytes present.
        have: u64,
        /// Bytes announced.
        want: u64,
    },
    /// The payload does not match its checksum.
    #[error("checkpoint corrupted: checksum {found:#018x}, header says {want:#018x}")]
    Corrupted {
        /// Checksum of the bytes read.
        found: u64,
        /// Checksum in the header.
        want: u64,
    },
    /// The engine stopped at an error; a checkpoint would let a restored copy run past it.
    #[error("no checkpoint of an engine that stopped at an error: {reason}")]
    Halted {
        /// The error that stopped the engine.
        reason: String,
    },
    /// The state could not be encoded or decoded.
    #[error("checkpoint state could not be {action}: {reason}")]
    Encoding {
        /// "encoded" or "decoded".
        action: &'static str,
        /// The encoder's message.
        reason: String,
    },
}

/// What precedes the payload.
#[derive(Debug, Serialize, serde::Deserialize)]
struct Header {
    format: u32,
    library: String,
    kind: String,
    length: u64,
    checksum: u64,
}

/// Writes `state` as a checkpoint of `kind` to `writer`.
///
/// # Errors
/// [`CheckpointError::Encoding`] if `state` cannot be encoded, [`CheckpointError::Io`] if
/// the writer fails.
pub fn save<T: Serialize + ?Sized>(
    mut writer: impl Write,
    kind: &str,
    state: &T,
) -> Result<(), CheckpointError> {
    let payload = postcard::to_stdvec(state).map_err(|e| encoding("encoded", &e))?;
    let header = Header {
        format: FORMAT,
        library: LIBRARY.to_string(),
        kind: kind.to_string(),
        length: payload.len() as u64,
        checksum: fnv1a(&payload),
    };
    let header = postcard::to_stdvec(&header).map_err(|e| encoding("encoded", &e))?;
    writer.write_all(MAGIC)?;
    writer.write_all(&header)?;
    writer.write_all(&payload)?;
    writer.flush()?;
    Ok(())
}

/// Reads a checkpoint of `kind` from `reader` (to its end).
///
/// # Errors
/// A [`CheckpointError`] naming what is wrong: not a checkpoint, another format or library
/// version, another kind, truncated, corrupted, undecodable, or the reader failed.
pub fn load<T: DeserializeOwned>(mut reader: impl Read, kind: &str) -> Result<T, CheckpointError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    let rest = bytes
        .strip_prefix(MAGIC.as_slice())
        .ok_or(CheckpointError::NotACheckpoint)?;
    let (header, payload): (Header, &[u8]) =
        postcard::take_from_bytes(rest).map_err(|e| match e {
            postcard::Error::DeserializeUnexpectedEnd => CheckpointError::Truncated {
                have: rest.len() as u64,
                want: rest.len() as u64 + 1,
            },
            other => encoding("decoded", &other),
        })?;
    if header.format != FORMAT || header.library != LIBRARY {
        return Err(CheckpointError::Version {
            found_format: header.format,
            found_library: header.library,
        });
    }
    if header.kind != kind {
        return Err(CheckpointError::Kind {
            found: header.kind,
            expected: kind.to_string(),
        });
    }
    let have = payload.len() as u64;
    if have < header.length {
        return Err(CheckpointError::Truncated {
            have,
            want: header.length,
        });
    }
    let found = fnv1a(payload);
    if have != header.length || found != header.checksum {
        return Err(CheckpointError::Corrupted {
            found,
            want: header.checksum,
        });
    }
    postcard::from_bytes(payload).map_err(|e| encoding("decoded", &e))
}

fn encoding(action: &'static str, error: &postcard::Error) -> CheckpointError {
    CheckpointError::Encoding {
        action,
        reason: error.to_string(),
    }
}

/// The 64-bit FNV-1a hash: any single flipped bit or byte changes it.
fn fnv1a(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn saved(state: &[f64]) -> Vec<u8> {
        let mut bytes = Vec::new();
        save(&mut bytes, "test", state).unwrap();
        bytes
    }

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // From the FNV reference test suite: "" and "a" under 64-bit FNV-1a.
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn every_f64_returns_bit_for_bit() {
        let state = [
            0.1,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            f64::from_bits(0x7ff8_0000_0000_0001),
        ];
        let back: Vec<f64> = load(saved(&state).as_slice(), "test").unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&state));
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_an_error() {
        let bytes = saved(&[1.0, 2.0, 3.0]);
        for end in 0..bytes.len() {
            assert!(
                load::<Vec<f64>>(&bytes[..end], "test").is_err(),
                "cut at {end}"
            );
        }
        for at in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[at] ^= 0x10;
            assert!(
                load::<Vec<f64>>(bad.as_slice(), "test").is_err(),
                "flip at {at}"
            );
        }
    }

    #[test]
    fn another_kind_is_refused_by_name() {
        let bytes = saved(&[1.0]);
        let error = load::<Vec<f64>>(bytes.as_slice(), "other").unwrap_err();
        assert!(matches!(error, CheckpointError::Kind { ref found, .. } if found == "test"));
    }
}
