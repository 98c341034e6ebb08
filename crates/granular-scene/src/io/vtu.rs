//! VTK XML unstructured grids (`.vtu`, one vertex per particle, binary appended data) and
//! the ParaView collection (`.pvd`) that makes a time series of them.

use std::io::Write;
use std::path::{Path, PathBuf};

use granular_core::{Angular, Spin, Vector};

use crate::error::SceneError;
use crate::particles::Particles;

/// VTK's cell type of a single point.
const VTK_VERTEX: u8 = 1;

/// The binary blocks of the appended section, each a UInt64 byte count then the data.
#[derive(Default)]
struct Appended {
    bytes: Vec<u8>,
}

impl Appended {
    /// Appends a block and returns its offset (from the byte after `_`).
    fn block(&mut self, data: &[u8]) -> usize {
        let offset = self.bytes.len();
        self.bytes
            .extend_from_slice(&(data.len() as u64).to_le_bytes());
        self.bytes.extend_from_slice(data);
        offset
    }
}

fn f64_bytes(values: impl Iterator<Item = f64>) -> Vec<u8> {
    values.flat_map(f64::to_le_bytes).collect()
}

/// Writes the particles as a VTU file: points at the centres (2D: z = 0), one vertex cell
/// each, and the point arrays `radius`, `velocity`, `omega` (spinning particles; 2D along
/// z) and `material`, all as little-endian binary in one appended block. In ParaView a
/// Glyph filter (sphere, scaled by `radius`) draws the grains.
///
/// # Errors
/// Any write error.
pub fn write_vtu<V: Vector, S: Spin>(
    p: &Particles<V, S>,
    time: f64,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let n = p.len();
    let mut data = Appended::default();
    let points = data.block(&f64_bytes(p.positions().iter().flat_map(|x| x.to_array3())));
    let ids = int64_bytes(0..n as i64);
    let connectivity = data.block(&ids);
    let offsets = data.block(&int64_bytes(1..=n as i64));
    let types = data.block(&vec![VTK_VERTEX; n]);
    let radius = data.block(&f64_bytes(p.radii().iter().copied()));
    let velocity = data.block(&f64_bytes(
        p.velocities().iter().flat_map(|v| v.to_array3()),
    ));
    let omega =
        S::ROTATES.then(|| data.block(&f64_bytes((0..n).flat_map(|i| p.omega(i).components()))));
    let material = data.block(
        &p.materials()
            .iter()
            .flat_map(|m| m.to_le_bytes())
            .collect::<Vec<_>>(),
    );
    let array = |kind: &str, name: &str, components: usize, offset: usize| {
        format!(
            "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" \
             format=\"appended\" offset=\"{offset}\"/>"
        )
    };
    writeln!(out, "<?xml version=\"1.0\"?>")?;
    writeln!(
        out,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">"
    )?;
    writeln!(out, "<UnstructuredGrid>")?;
    writeln!(
        out,
        "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time:?}</DataArray></FieldData>"
    )?;
    writeln!(out, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">")?;
    writeln!(
        out,
        "<Points>{}</Points>",
        array("Float64", "position", 3, points)
    )?;
    writeln!(
        out,
        "<Cells>{}{}{}</Cells>",
        array("Int64", "connectivity", 1, connectivity),
        array("Int64", "offsets", 1, offsets),
        array("UInt8", "types", 1, types)
    )?;
    writeln!(out, "<PointData Scalars=\"radius\" Vectors=\"velocity\">")?;
    writeln!(out, "{}", array("Float64", "radius", 1, radius))?;
    writeln!(out, "{}", array("Float64", "velocity", 3, velocity))?;
    if let Some(omega) = omega {
        writeln!(out, "{}", array("Float64", "omega", 3, omega))?;
    }
    writeln!(out, "{}", array("UInt16", "material", 1, material))?;
    writeln!(out, "</PointData>\n</Piece>\n</UnstructuredGrid>")?;
    write!(out, "<AppendedData encoding=\"raw\">\n_")?;
    out.write_all(&data.bytes)?;
    writeln!(out, "\n</AppendedData>\n</VTKFile>")
}

/// Little-endian Int64 values.
fn int64_bytes(values: impl Iterator<Item = i64>) -> Vec<u8> {
    values.flat_map(i64::to_le_bytes).collect()
}

/// A time series of VTU files in one folder with the `.pvd` collection that lists them:
/// ParaView opens the `.pvd` and plays the frames at their simulated times.
#[derive(Debug, Clone)]
pub struct VtuSeries {
    dir: PathBuf,
    stem: String,
    frames: Vec<(f64, String)>,
}

impl VtuSeries {
    /// A series writing `STEM_NNNN.vtu` and `STEM.pvd` into `dir`.
    #[must_use]
    pub fn new(dir: &Path, stem: &str) -> Self {
        Self {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            frames: Vec::new(),
        }
    }

    /// Writes the next frame and rewrites the collection, so that an interrupted run still
    /// leaves a complete series; returns the frame's path.
    ///
    /// # Errors
    /// A file cannot be created or written.
    pub fn write<V: Vector, S: Spin>(
        &mut self,
        p: &Particles<V, S>,
        time: f64,
    ) -> Result<PathBuf, SceneError> {
        let name = format!("{}_{:04}.vtu", self.stem, self.frames.len());
        let path = self.dir.join(&name);
        let mut w = super::create(&path)?;
        write_vtu(p, time, &mut w)
            .and_then(|()| w.flush())
            .map_err(|e| super::io_error(&path, e))?;
        self.frames.push((time, name));
        let pvd = self.dir.join(format!("{}.pvd", self.stem));
        let mut w = super::create(&pvd)?;
        write_pvd(&self.frames, &mut w)
            .and_then(|()| w.flush())
            .map_err(|e| super::io_error(&pvd, e))?;
        Ok(path)
    }
}

/// Writes a ParaView collection of `(time, file)` frames (file names relative to the
/// collection's folder).
///
/// # Errors
/// Any write error.
pub fn write_pvd(frames: &[(f64, String)], out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "<?xml version=\"1.0\"?>")?;
    writeln!(
        out,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(out, "<Collection>")?;
    for (time, file) in frames {
        writeln!(
            out,
            "<DataSet timestep=\"{time:?}\" part=\"0\" file=\"{file}\"/>"
        )?;
    }
    writeln!(out, "</Collection>\n</VTKFile>")
}
