//! Local problems in FCLIB's HDF5 layout (Acary, Brémond, Koziara, Pérignon 2014), the
//! exchange format of Siconos and LMGC90, as the FCLIB library writes and reads it:
//!
//! ```text
//! /fclib_local/spacedim            int[1]      2 or 3
//! /fclib_local/W/nzmax, m, n, nz   int[1]      nz = −1: compressed columns
//! /fclib_local/W/p                 int[n + 1]  column starts
//! /fclib_local/W/i                 int[nzmax]  rows
//! /fclib_local/W/x                 double[nzmax]
//! /fclib_local/vectors/q           double[m]
//! /fclib_local/vectors/mu          double[m / spacedim]
//! /fclib_local/info/title, description, math_info   strings (optional)
//! /solution/r, u                   double[m]   (optional)
//! /guesses/number_of_guesses       int[1], /guesses/1, 2, …/r, u   (optional)
//! ```
//!
//! Strings are written as FCLIB's `H5LTmake_dataset_string` does, scalar and of fixed length
//! with a terminating null. On reading, W may also be stored as triplets (nz ≥ 0, p the
//! columns) or compressed rows (nz = −2).

use std::path::Path;

use hdf5::types::{FixedAscii, FixedUnicode, TypeDescriptor, VarLenAscii, VarLenUnicode};
use hdf5::{File, Group};

use crate::error::ContactError;
use crate::problem::{LocalProblem, ProblemInfo, Reactions, SparseMatrix};

/// Longest info string written or read (bytes).
const MAX_TEXT: usize = 4096;

/// Writes `problem` to a new file at `path` (an existing file is replaced) in FCLIB's local
/// layout, with its info, solution and guesses when present.
///
/// # Errors
/// An invalid problem, sizes beyond FCLIB's 32-bit integers, a non-ASCII info string, or an
/// HDF5 error, naming the file and dataset.
pub fn export_fclib(path: impl AsRef<Path>, problem: &LocalProblem) -> Result<(), ContactError> {
    let path = path.as_ref();
    problem
        .validate()
        .map_err(|e| fail(path, "/fclib_local", e.to_string()))?;
    let file = File::create(path).map_err(|e| fail(path, "/", e.to_string()))?;
    let io = Io { path, file: &file };
    let local = io.group("/fclib_local")?;
    io.ints(&local, "spacedim", &[problem.dim])?;
    let w = io.group("/fclib_local/W")?;
    write_matrix(&io, &w, &problem.w)?;
    let vectors = io.group("/fclib_local/vectors")?;
    io.doubles(&vectors, "q", &problem.q)?;
    io.doubles(&vectors, "mu", &problem.mu)?;
    if let Some(info) = &problem.info {
        let g = io.group("/fclib_local/info")?;
        io.text(&g, "title", &info.title)?;
        io.text(&g, "description", &info.description)?;
        io.text(&g, "math_info", &info.math_info)?;
    }
    if let Some(solution) = &problem.solution {
        let g = io.group("/solution")?;
        write_reactions(&io, &g, solution)?;
    }
    if !problem.guesses.is_empty() {
        let g = io.group("/guesses")?;
        io.ints(&g, "number_of_guesses", &[problem.guesses.len()])?;
        for (k, guess) in problem.guesses.iter().enumerate() {
            let sub = io.group(&format!("/guesses/{}", k + 1))?;
            write_reactions(&io, &sub, guess)?;
        }
    }
    Ok(())
}

/// Reads the local problem of the FCLIB file at `path`, with its info, solution and guesses
/// when present.
///
/// # Errors
/// A missing or unreadable dataset, an unknown matrix storage, or an inconsistent problem,
/// naming the file and dataset.
pub fn import_fclib(path: impl AsRef<Path>) -> Result<LocalProblem, ContactError> {
    let path = path.as_ref();
    let file = File::open(path).map_err(|e| fail(path, "/", e.to_string()))?;
    let io = Io { path, file: &file };
    let local = io.open("/fclib_local")?;
    let dim = io.int(&local, "/fclib_local/spacedim")?;
    let w = read_matrix(&io, &io.open("/fclib_local/W")?)?;
    let vectors = io.open("/fclib_local/vectors")?;
    let q = io.read_doubles(&vectors, "/fclib_local/vectors/q")?;
    let mu = io.read_doubles(&vectors, "/fclib_local/vectors/mu")?;
    let info = if file.link_exists("/fclib_local/info") {
        let g = io.open("/fclib_local/info")?;
        Some(ProblemInfo {
            title: io.read_text(&g, "title")?,
            description: io.read_text(&g, "description")?,
            math_info: io.read_text(&g, "math_info")?,
        })
    } else {
        None
    };
    let solution = if file.link_exists("/solution") {
        Some(read_reactions(&io, "/solution")?)
    } else {
        None
    };
    let mut guesses = Vec::new();
    if file.link_exists("/guesses") {
        let count = io.int(&io.open("/guesses")?, "/guesses/number_of_guesses")?;
        for k in 1..=count {
            guesses.push(read_reactions(&io, &format!("/guesses/{k}"))?);
        }
    }
    let problem = LocalProblem {
        dim,
        w,
        q,
        mu,
        info,
        solution,
        guesses,
    };
    problem
        .validate()
        .map_err(|e| fail(path, "/fclib_local", e.to_string()))?;
    Ok(problem)
}

fn fail(path: &Path, dataset: &str, reason: String) -> ContactError {
    ContactError::Fclib {
        file: path.display().to_string(),
        dataset: dataset.to_owned(),
        reason,
    }
}

fn write_matrix(io: &Io<'_>, g: &Group, w: &SparseMatrix) -> Result<(), ContactError> {
    let nnz = w.p[w.n];
    io.ints(g, "nzmax", &[nnz])?;
    io.ints(g, "m", &[w.m])?;
    io.ints(g, "n", &[w.n])?;
    io.signed(g, "nz", &[-1])?;
    io.ints(g, "p", &w.p)?;
    io.ints(g, "i", &w.i[..nnz])?;
    io.doubles(g, "x", &w.x[..nnz])
}

fn write_reactions(io: &Io<'_>, g: &Group, r: &Reactions) -> Result<(), ContactError> {
    io.doubles(g, "u", &r.u)?;
    io.doubles(g, "r", &r.r)
}

fn read_reactions(io: &Io<'_>, name: &str) -> Result<Reactions, ContactError> {
    let g = io.open(name)?;
    Ok(Reactions {
        u: io.read_doubles(&g, &format!("{name}/u"))?,
        r: io.read_doubles(&g, &format!("{name}/r"))?,
    })
}

/// W in compressed columns from any of FCLIB's three storages.
fn read_matrix(io: &Io<'_>, g: &Group) -> Result<SparseMatrix, ContactError> {
    let name = |s: &str| format!("/fclib_local/W/{s}");
    let m = io.int(g, &name("m"))?;
    let n = io.int(g, &name("n"))?;
    let nz = io.read_ints(g, &name("nz"))?.first().copied().unwrap_or(-1);
    let index = |v: i64, what: &str| {
        usize::try_from(v).map_err(|_| fail(io.path, &name(what), format!("negative index {v}")))
    };
    let p: Vec<usize> = io
        .read_ints(g, &name("p"))?
        .into_iter()
        .map(|v| index(v, "p"))
        .collect::<Result<_, _>>()?;
    let i: Vec<usize> = io
        .read_ints(g, &name("i"))?
        .into_iter()
        .map(|v| index(v, "i"))
        .collect::<Result<_, _>>()?;
    let x = io.read_doubles(g, &name("x"))?;
    let short = |what: &str| {
        fail(
            io.path,
            &name(what),
            "fewer entries than W's storage needs".into(),
        )
    };
    match nz {
        -1 => {
            let stored = p.last().copied().ok_or_else(|| short("p"))?;
            if i.len() < stored || x.len() < stored {
                return Err(short("x"));
            }
            Ok(SparseMatrix {
                m,
                n,
                i: i[..stored].to_vec(),
                x: x[..stored].to_vec(),
                p,
            })
        }
        -2 => {
            let stored = p.last().copied().ok_or_else(|| short("p"))?;
            if i.len() < stored || x.len() < stored || p.len() != m + 1 {
                return Err(short("x"));
            }
            let triplets = (0..m)
                .flat_map(|row| (p[row]..p[row + 1]).map(move |k| (row, k)))
                .map(|(row, k)| (row, i[k], x[k]))
                .collect();
            Ok(SparseMatrix::from_triplets(m, n, triplets))
        }
        count if count >= 0 => {
            let count = index(count, "nz")?;
            if i.len() < count || p.len() < count || x.len() < count {
                return Err(short("x"));
            }
            let triplets = (0..count).map(|k| (i[k], p[k], x[k])).collect();
            Ok(SparseMatrix::from_triplets(m, n, triplets))
        }
        other => Err(fail(
            io.path,
            &name("nz"),
            format!("unknown matrix storage nz = {other}"),
        )),
    }
}

/// One open file and the errors that name it.
struct Io<'a> {
    path: &'a Path,
    file: &'a File,
}

impl Io<'_> {
    fn err(&self, dataset: &str) -> impl Fn(hdf5::Error) -> ContactError + '_ {
        let dataset = dataset.to_owned();
        move |e| fail(self.path, &dataset, e.to_string())
    }

    fn group(&self, name: &str) -> Result<Group, ContactError> {
        self.file.create_group(name).map_err(self.err(name))
    }

    fn open(&self, name: &str) -> Result<Group, ContactError> {
        self.file.group(name).map_err(self.err(name))
    }

    fn ints(&self, g: &Group, name: &str, values: &[usize]) -> Result<(), ContactError> {
        let values: Vec<i32> = values
            .iter()
            .map(|&v| i32::try_from(v))
            .collect::<Result<_, _>>()
            .map_err(|_| {
                fail(
                    self.path,
                    &format!("{}/{name}", g.name()),
                    "a size beyond FCLIB's 32-bit integers".into(),
                )
            })?;
        self.write(g, name, &values)
    }

    fn signed(&self, g: &Group, name: &str, values: &[i32]) -> Result<(), ContactError> {
        self.write(g, name, values)
    }

    fn doubles(&self, g: &Group, name: &str, values: &[f64]) -> Result<(), ContactError> {
        self.write(g, name, values)
    }

    fn write<T: hdf5::H5Type>(&self, g: &Group, name: &str, v: &[T]) -> Result<(), ContactError> {
        g.new_dataset_builder()
            .with_data(v)
            .create(name)
            .map(|_| ())
            .map_err(self.err(&format!("{}/{name}", g.name())))
    }

    /// A scalar fixed-length string of the text's length plus its null, as H5LT writes.
    fn text(&self, g: &Group, name: &str, text: &str) -> Result<(), ContactError> {
        let dataset = format!("{}/{name}", g.name());
        let value = FixedAscii::<MAX_TEXT>::from_ascii(text.as_bytes()).map_err(|e| {
            fail(
                self.path,
                &dataset,
                format!("not ASCII of at most {MAX_TEXT} bytes: {e}"),
            )
        })?;
        g.new_dataset_builder()
            .empty_as(TypeDescriptor::FixedAscii(text.len() + 1))
            .shape(())
            .create(name)
            .and_then(|d| d.write_scalar(&value))
            .map_err(self.err(&dataset))
    }

    fn read_ints(&self, g: &Group, path: &str) -> Result<Vec<i64>, ContactError> {
        let leaf = path.rsplit('/').next().unwrap_or(path);
        g.dataset(leaf)
            .and_then(|d| d.read_raw::<i64>())
            .map_err(self.err(path))
    }

    fn int(&self, g: &Group, path: &str) -> Result<usize, ContactError> {
        let v = self.read_ints(g, path)?;
        match v.first() {
            Some(&x) => {
                usize::try_from(x).map_err(|_| fail(self.path, path, format!("negative size {x}")))
            }
            None => Err(fail(self.path, path, "empty".into())),
        }
    }

    fn read_doubles(&self, g: &Group, path: &str) -> Result<Vec<f64>, ContactError> {
        let leaf = path.rsplit('/').next().unwrap_or(path);
        g.dataset(leaf)
            .and_then(|d| d.read_raw::<f64>())
            .map_err(self.err(path))
    }

    /// A string dataset, fixed or variable length, ASCII or UTF-8; empty if absent.
    fn read_text(&self, g: &Group, name: &str) -> Result<String, ContactError> {
        if !g.link_exists(name) {
            return Ok(String::new());
        }
        let dataset = format!("{}/{name}", g.name());
        let d = g.dataset(name).map_err(self.err(&dataset))?;
        let kind = d
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map_err(self.err(&dataset))?;
        let text = match kind {
            TypeDescriptor::FixedAscii(_) => d
                .read_scalar::<FixedAscii<MAX_TEXT>>()
                .map(|s| s.as_str().to_owned()),
            TypeDescriptor::FixedUnicode(_) => d
                .read_scalar::<FixedUnicode<MAX_TEXT>>()
                .map(|s| s.as_str().to_owned()),
            TypeDescriptor::VarLenAscii => d
                .read_scalar::<VarLenAscii>()
                .map(|s| s.as_str().to_owned()),
            TypeDescriptor::VarLenUnicode => d
                .read_scalar::<VarLenUnicode>()
                .map(|s| s.as_str().to_owned()),
            other => {
                return Err(fail(
                    self.path,
                    &dataset,
                    format!("a {other} where a string was expected"),
                ));
            }
        };
        text.map_err(self.err(&dataset))
    }
}
