//! Reading and writing particle states: CSV, legacy VTK (ParaView), LAMMPS data files
//! (read, and written from particles in 2D and 3D), LAMMPS dump files (written, and read
//! back for a scene), extended XYZ (OVITO, ASE) and VTU with a `.pvd` time series
//! (ParaView). One file per format.

mod csv;
mod dump;
mod dump_read;
mod lammps;
mod lammps_write;
mod vtk;
mod vtu;
mod xyz;

pub use csv::{write_csv, write_csv_file};
pub use dump::{DumpAtom, DumpFrame, read_lammps_dump, read_lammps_dump_file, write_lammps_dump};
pub use lammps::{LammpsAtom, LammpsData, read_lammps_data, read_lammps_data_file};
pub use vtk::{write_vtk, write_vtk_file};
pub use vtu::{VtuSeries, write_pvd, write_vtu};
pub use xyz::{FrameBox, write_extxyz, write_extxyz_file};

use crate::error::SceneError;

fn io_error(path: &std::path::Path, source: std::io::Error) -> SceneError {
    SceneError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn create(path: &std::path::Path) -> Result<std::io::BufWriter<std::fs::File>, SceneError> {
    std::fs::File::create(path)
        .map(std::io::BufWriter::new)
        .map_err(|e| io_error(path, e))
}
