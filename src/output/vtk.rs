//! VTK frames (readable by ParaView, VisIt and VTK's own readers), written with the `vtkio`
//! crate: legacy `.vtk` files ([`write()`], the default) or VTK XML `.vtu` / `.vtr` files
//! ([`write_xml`], `output.vtk_format = "xml"`), which hold the same values.
//!
//! - Particles: an unstructured grid of `VERTEX` cells, one per particle, with point data
//!   (e.g. `radius`, `velocity`, `force`, `dipole`, `reynolds`; a run's names and their
//!   App. C.2 identifiers are listed in `crate::run::case_run`).
//!   In ParaView, the *Point Gaussian* representation scaled by `radius` draws the spheres.
//! - Grid: a rectilinear grid with cell data (e.g. `voidage`, `pressure`,
//!   `fluid_velocity` at the cell centres). (A rectilinear rather than an image-data grid:
//!   vtkio 0.6 writes image data with a `CELL_DATA 0` header, which readers reject.)
//!
//! Values are written in double precision: big-endian binary in the legacy format (its byte
//! order); little-endian, zlib-compressed and base64-encoded inline in the XML format. The
//! compression gains little on doubles that vary: a 48 750-bead particle frame of the
//! thesis sample at 0.02 s is 10.53 MB legacy and 10.60 MB XML, a bed at rest compresses
//! tenfold.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, Coordinates, DataSet, Extent, Piece,
    RectilinearGridPiece, UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

use super::{OutputError, write_atomically};
use crate::Vec3;

/// The file format of a run's frames (`output.vtk_format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VtkFormat {
    /// Legacy VTK (`.vtk`), binary, uncompressed, big-endian: what every VTK reader opens.
    #[default]
    Legacy,
    /// VTK XML (`.vtu` for the beads, `.vtr` for the cells), binary, zlib-compressed.
    Xml,
}

impl VtkFormat {
    /// Whether this is the default, legacy format (not written out in a case).
    pub fn is_legacy(&self) -> bool {
        *self == VtkFormat::Legacy
    }
    /// The file extension of a particle frame and of a grid frame.
    pub fn extensions(self) -> (&'static str, &'static str) {
        match self {
            VtkFormat::Legacy => ("vtk", "vtk"),
            VtkFormat::Xml => ("vtu", "vtr"),
        }
    }
    /// Writes `vtk` to `path` in this format ([`write()`] or [`write_xml`]).
    pub fn write(self, vtk: Vtk, path: &Path) -> Result<(), OutputError> {
        match self {
            VtkFormat::Legacy => write(vtk, path),
            VtkFormat::Xml => write_xml(vtk, path),
        }
    }
}

/// One named field of a frame.
#[derive(Debug, Clone, Copy)]
pub enum Field<'a> {
    /// One number per point or cell.
    Scalar(&'a [f64]),
    /// One 3-vector per point or cell.
    Vector(&'a [Vec3]),
    /// One whole number per point or cell (a particle's id), written as `unsigned_int`.
    Index(&'a [u32]),
}

impl Field<'_> {
    fn len(&self) -> usize {
        match self {
            Field::Scalar(s) => s.len(),
            Field::Vector(v) => v.len(),
            Field::Index(i) => i.len(),
        }
    }

    fn attribute(&self, name: &str) -> Attribute {
        match self {
            Field::Scalar(s) => Attribute::scalars(name, 1).with_data(s.to_vec()),
            Field::Vector(v) => {
                let flat: Vec<f64> = v.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
                Attribute::vectors(name).with_data(flat)
            }
            Field::Index(i) => Attribute::scalars(name, 1).with_data(i.to_vec()),
        }
    }
}

fn attributes(
    what: &str,
    n: usize,
    fields: &[(&str, Field)],
) -> Result<Vec<Attribute>, OutputError> {
    fields
        .iter()
        .map(|(name, f)| {
            if f.len() == n {
                Ok(f.attribute(name))
            } else {
                Err(OutputError::Data {
                    what: what.to_string(),
                    reason: format!("field '{name}' has {} values for {n} items", f.len()),
                })
            }
        })
        .collect()
}

/// The particle frame as a VTK data model (see the module doc).
pub fn particles(
    title: &str,
    positions: &[Vec3],
    fields: &[(&str, Field)],
) -> Result<Vtk, OutputError> {
    let n = positions.len();
    let point = attributes("particle frame", n, fields)?;
    let points: Vec<f64> = positions.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let mut vertices = Vec::with_capacity(2 * n);
    for i in 0..n as u32 {
        vertices.push(1);
        vertices.push(i);
    }
    Ok(Vtk {
        version: Version::new_legacy(4, 2),
        title: title.to_string(),
        byte_order: ByteOrder::BigEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells: Cells {
                cell_verts: VertexNumbers::Legacy {
                    num_cells: n as u32,
                    vertices,
                },
                types: vec![CellType::Vertex; n],
            },
            data: Attributes {
                point,
                cell: Vec::new(),
            },
        }),
    })
}

/// The grid frame as a VTK data model: `cells[0] × cells[1] × cells[2]` boxes of size
/// `spacing` from `origin`, with cell data in the order i fastest, then j, then k.
pub fn grid(
    title: &str,
    origin: Vec3,
    spacing: Vec3,
    cells: [usize; 3],
    fields: &[(&str, Field)],
) -> Result<Vtk, OutputError> {
    let n = cells[0] * cells[1] * cells[2];
    let cell = attributes("grid frame", n, fields)?;
    let dims = [
        cells[0] as u32 + 1,
        cells[1] as u32 + 1,
        cells[2] as u32 + 1,
    ];
    let axis = |k: usize| -> Vec<f64> {
        (0..=cells[k])
            .map(|i| origin[k] + i as f64 * spacing[k])
            .collect()
    };
    Ok(Vtk {
        version: Version::new_legacy(4, 2),
        title: title.to_string(),
        byte_order: ByteOrder::BigEndian,
        file_path: None,
        data: DataSet::RectilinearGrid {
            extent: Extent::Dims(dims),
            meta: None,
            pieces: vec![Piece::Inline(Box::new(RectilinearGridPiece {
                extent: Extent::Dims(dims),
                coords: Coordinates {
                    x: axis(0).into(),
                    y: axis(1).into(),
                    z: axis(2).into(),
                },
                data: Attributes {
                    point: Vec::new(),
                    cell,
                },
            }))],
        },
    })
}

/// Writes a VTK data model to `path` as a VTK XML file (`.vtu` for particles, `.vtr` for the
/// grid, by the data set), atomically: binary data, zlib-compressed (level 6), little-endian,
/// base64 inline as VTK's XML readers (ParaView's) read them.
pub fn write_xml(mut vtk: Vtk, path: &Path) -> Result<(), OutputError> {
    let err = |e: vtkio::Error| OutputError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    vtk.byte_order = ByteOrder::LittleEndian;
    vtk.version = Version::new_xml(1, 0);
    // XML extents are inclusive point index ranges (0..=cells); the legacy dimensions are
    // point counts, which vtkio 0.7 would carry over as 0..=points, one too many.
    if let DataSet::RectilinearGrid { extent, pieces, .. } = &mut vtk.data {
        let ranges = |e: &Extent| match e {
            Extent::Dims([x, y, z]) => Extent::Ranges([
                0..=(*x as i32 - 1),
                0..=(*y as i32 - 1),
                0..=(*z as i32 - 1),
            ]),
            other => other.clone(),
        };
        *extent = ranges(extent);
        for piece in pieces.iter_mut() {
            if let Piece::Inline(p) = piece {
                p.extent = ranges(&p.extent);
            }
        }
    }
    let file = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, 6)
        .map_err(|e| err(e.into()))?;
    let mut bytes = Vec::new();
    file.write(&mut bytes).map_err(|e| err(e.into()))?;
    write_atomically(path, &bytes)
}

/// Writes a VTK data model to `path` (binary legacy format), atomically.
pub fn write(vtk: Vtk, path: &Path) -> Result<(), OutputError> {
    let mut bytes = Vec::new();
    vtk.write_legacy(&mut bytes).map_err(|e| OutputError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    write_atomically(path, &bytes)
}
