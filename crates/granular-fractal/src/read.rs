//! Point sets read from files: CSV (header detected, `radius` and `parent` columns used)
//! and XYZ (plain, or extended XYZ with a `Properties` key), for the estimators.
//!
//! ```
//! use granular_fractal::read::read_csv;
//! use granular_core::glam::DVec2;
//!
//! let table = read_csv("x,y,radius,parent\n0,0,1,-1\n2,0,1,0\n", 2)?;
//! assert_eq!(table.len(), 2);
//! assert!(table.growth_order());
//! let cloud = table.cloud::<DVec2>()?;
//! # Ok::<(), granular_fractal::read::ReadError>(())
//! ```

use std::path::Path;

use granular_core::{PointCloud, Vector};

/// Why a point set could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A line that does not parse.
    #[error("line {line}: {what}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// A dimension other than 2 or 3.
    #[error("a point set has dimension 2 or 3, not {0}")]
    Dimension(usize),
    /// Radii the point cloud refuses (not positive or not finite).
    #[error("radii: {0}")]
    Radii(String),
}

/// Points read from a file, with their radii when the file has them.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointTable {
    points: Vec<[f64; 3]>,
    radii: Option<Vec<f64>>,
    growth_order: bool,
}

impl PointTable {
    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True without points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points (z = 0 for a 2D set).
    #[must_use]
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// The radii, when the file had a radius column.
    #[must_use]
    pub fn radii(&self) -> Option<&[f64]> {
        self.radii.as_deref()
    }

    /// True when a `parent` column puts every point after its parent: the set is in
    /// growth order (as a DLA cluster is), so its radius of gyration grows with the count.
    #[must_use]
    pub fn growth_order(&self) -> bool {
        self.growth_order
    }

    /// The points as a point cloud of dimension `V::DIM`, with the radii if any.
    ///
    /// # Errors
    /// Radii that are not positive and finite.
    pub fn cloud<V: Vector>(&self) -> Result<PointCloud<V>, ReadError> {
        let cloud = PointCloud::new(self.points.iter().map(|r| V::from_fn(|a| r[a])).collect());
        let Some(radii) = &self.radii else {
            return Ok(cloud);
        };
        if let Some((i, r)) = radii
            .iter()
            .enumerate()
            .find(|(_, r)| !(r.is_finite() && **r > 0.0))
        {
            return Err(ReadError::Radii(format!(
                "point {i}: radius {r} is not positive and finite"
            )));
        }
        // One radius per point by construction of the table.
        cloud
            .with_radii(radii.clone())
            .ok_or_else(|| ReadError::Radii("one radius per point expected".into()))
    }
}

fn parse_error(line: usize, what: impl Into<String>) -> ReadError {
    ReadError::Parse {
        line,
        what: what.into(),
    }
}

fn check_dim(dim: usize) -> Result<(), ReadError> {
    if dim == 2 || dim == 3 {
        Ok(())
    } else {
        Err(ReadError::Dimension(dim))
    }
}

/// Reads a CSV point set: columns x, y[, z] first (or the columns named `x`, `y`, `z` in
/// a header), further columns ignored except `radius` and `parent`. A first line whose
/// first cell is not a number is the header. Blank lines are skipped.
///
/// # Errors
/// A cell that does not parse or a missing column (with the line number), or a dimension
/// other than 2 and 3.
pub fn read_csv(text: &str, dim: usize) -> Result<PointTable, ReadError> {
    check_dim(dim)?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .peekable();
    let mut header: Vec<String> = Vec::new();
    if let Some((_, first)) = lines.peek()
        && first
            .split(',')
            .next()
            .is_some_and(|c| c.trim().parse::<f64>().is_err())
    {
        header = first.split(',').map(|c| c.trim().to_lowercase()).collect();
        lines.next();
    }
    let column = |name: &str| header.iter().position(|h| h == name);
    let axes: Vec<usize> = ["x", "y", "z"][..dim]
        .iter()
        .enumerate()
        .map(|(a, n)| column(n).unwrap_or(a))
        .collect();
    let (radius_col, parent_col) = (column("radius"), column("parent"));
    let mut table = PointTable {
        points: Vec::new(),
        radii: radius_col.map(|_| Vec::new()),
        growth_order: parent_col.is_some(),
    };
    for (row, (k, line)) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |i: usize| -> Result<f64, ReadError> {
            let cell = cells
                .get(i)
                .ok_or_else(|| parse_error(k + 1, format!("missing column {}", i + 1)))?;
            cell.parse()
                .map_err(|e| parse_error(k + 1, format!("column {} {cell:?}: {e}", i + 1)))
        };
        let mut point = [0.0; 3];
        for (a, &c) in axes.iter().enumerate() {
            point[a] = num(c)?;
        }
        table.points.push(point);
        if let (Some(c), Some(radii)) = (radius_col, table.radii.as_mut()) {
            radii.push(num(c)?);
        }
        if let Some(c) = parent_col {
            // The seed's parent may be empty or negative; every other must come earlier.
            let parent = cells
                .get(c)
                .and_then(|p| p.parse::<f64>().ok())
                .unwrap_or(-1.0);
            table.growth_order &= parent < row as f64;
        }
    }
    Ok(table)
}

/// Reads an XYZ point set: the count, a comment line, then `species x y z` per point. An
/// extended-XYZ comment with `Properties=` places the columns (`pos` and, if present,
/// `radius`); otherwise the three numbers after the species are the position.
///
/// # Errors
/// A count that does not match the lines, a number that does not parse (with the line), or
/// a dimension other than 2 and 3.
pub fn read_xyz(text: &str, dim: usize) -> Result<PointTable, ReadError> {
    check_dim(dim)?;
    let mut lines = text.lines();
    let count: usize = lines
        .next()
        .ok_or_else(|| parse_error(1, "empty file"))?
        .trim()
        .parse()
        .map_err(|e| parse_error(1, format!("the point count: {e}")))?;
    let comment = lines.next().unwrap_or("");
    let (pos, radius) = properties(comment).map_err(|what| parse_error(2, what))?;
    let mut table = PointTable {
        points: Vec::with_capacity(count),
        radii: radius.map(|_| Vec::with_capacity(count)),
        growth_order: false,
    };
    for k in 0..count {
        let line_no = k + 3;
        let line = lines
            .next()
            .ok_or_else(|| parse_error(line_no, format!("{count} points declared, {k} found")))?;
        let cells: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| -> Result<f64, ReadError> {
            let cell = cells
                .get(i)
                .ok_or_else(|| parse_error(line_no, format!("missing column {}", i + 1)))?;
            cell.parse()
                .map_err(|e| parse_error(line_no, format!("column {} {cell:?}: {e}", i + 1)))
        };
        let mut point = [0.0; 3];
        for (a, slot) in point.iter_mut().enumerate().take(dim) {
            *slot = num(pos + a)?;
        }
        table.points.push(point);
        if let (Some(c), Some(radii)) = (radius, table.radii.as_mut()) {
            radii.push(num(c)?);
        }
    }
    Ok(table)
}

/// The columns of `pos` and `radius` from an extended-XYZ `Properties=name:type:count:…`
/// key; (1, None) without one (species, then x y z).
fn properties(comment: &str) -> Result<(usize, Option<usize>), String> {
    let Some(spec) = comment
        .split_whitespace()
        .find_map(|w| w.strip_prefix("Properties="))
    else {
        return Ok((1, None));
    };
    let fields: Vec<&str> = spec.split(':').collect();
    if !fields.len().is_multiple_of(3) {
        return Err(format!(
            "Properties={spec}: expected name:type:count triples"
        ));
    }
    let (mut column, mut pos, mut radius) = (0, None, None);
    for triple in fields.chunks(3) {
        let count: usize = triple[2]
            .parse()
            .map_err(|e| format!("Properties: count {:?}: {e}", triple[2]))?;
        match triple[0] {
            "pos" => pos = Some(column),
            "radius" => radius = Some(column),
            _ => {}
        }
        column += count;
    }
    Ok((pos.ok_or("Properties has no pos")?, radius))
}

/// Reads a point set from a file: XYZ for a `.xyz` or `.extxyz` name, CSV otherwise.
///
/// # Errors
/// The file cannot be read, or [`read_csv`] / [`read_xyz`] refuse its content.
pub fn read_points_file(path: &Path, dim: usize) -> Result<PointTable, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReadError::Io {
        path: path.display().to_string(),
        source,
    })?;
    match path.extension().and_then(|e| e.to_str()) {
        Some("xyz" | "extxyz") => read_xyz(&text, dim),
        _ => read_csv(&text, dim),
    }
}
