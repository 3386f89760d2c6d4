//! Bindings of the mesh fitter: `fit_mesh(path, k, margin, ...)` and the
//! `MeshCover` it returns (spheres and capsules as numpy arrays).

use std::path::PathBuf;

use numpy::PyArray2;
use pyo3::prelude::*;
use smoothik::collision::mesh::{self, Core, FitOptions, MeshCover as CoreCover, PieceKind};

use crate::convert;
use crate::errors::IntoPyResult;

/// A fitted cover of one mesh, in the mesh file's frame [m]. `spheres` is
/// (S, 4): centre x, y, z and radius; `capsules` is (C, 7): the axis ends
/// a, b and the radius. Radii include `margin`: every point within `margin`
/// of the mesh surface lies in the union (proven per triangle).
#[pyclass(module = "smoothik._core", frozen)]
pub struct MeshCover {
    cover: CoreCover,
    warnings: Vec<String>,
}

#[pymethods]
impl MeshCover {
    /// The spheres, (S, 4): x, y, z [m] and radius [m].
    #[getter]
    fn spheres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 4]> = self
            .cover
            .pieces
            .iter()
            .filter_map(|p| match p.core {
                Core::Point(c) => Some([c.x, c.y, c.z, p.radius]),
                Core::Segment(..) => None,
            })
            .collect();
        convert::array2(py, rows.len(), 4, |r, c| rows[r][c])
    }

    /// The capsules, (C, 7): end a (x, y, z), end b (x, y, z) and radius [m].
    #[getter]
    fn capsules<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 7]> = self
            .cover
            .pieces
            .iter()
            .filter_map(|p| match p.core {
                Core::Segment(a, b) => Some([a.x, a.y, a.z, b.x, b.y, b.z, p.radius]),
                Core::Point(_) => None,
            })
            .collect();
        convert::array2(py, rows.len(), 7, |r, c| rows[r][c])
    }

    /// The margin every radius includes [m].
    #[getter]
    fn margin(&self) -> f64 {
        self.cover.margin
    }

    /// The sample spacing used [m].
    #[getter]
    fn spacing(&self) -> f64 {
        self.cover.spacing
    }

    /// The number of surface samples clustered.
    #[getter]
    fn samples(&self) -> usize {
        self.cover.samples
    }

    /// How many sub-triangles the certificate had to repair.
    #[getter]
    fn repairs(&self) -> usize {
        self.cover.certificate.repairs
    }

    /// What the reader accepted with a caveat, one sentence each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn __repr__(&self) -> String {
        let spheres = self
            .cover
            .pieces
            .iter()
            .filter(|p| matches!(p.core, Core::Point(_)))
            .count();
        format!(
            "MeshCover(spheres={spheres}, capsules={}, margin={})",
            self.cover.pieces.len() - spheres,
            self.cover.margin
        )
    }
}

/// Reads the mesh file `path` (STL, OBJ or DAE), multiplies it by `scale`
/// (the URDF `<mesh scale>`), and covers it with at most `k` spheres (or
/// capsules, `capsules=True`) whose union holds every point within `margin`
/// [m] of its surface. `spacing` [m] is the sample spacing (default: the
/// bounding box's diagonal / 64).
#[pyfunction]
#[pyo3(signature = (path, k = 8, margin = 0.0, *, spacing = None, capsules = false, scale = None))]
fn fit_mesh(
    py: Python<'_>,
    path: PathBuf,
    k: usize,
    margin: f64,
    spacing: Option<f64>,
    capsules: bool,
    scale: Option<[f64; 3]>,
) -> PyResult<MeshCover> {
    let options = FitOptions {
        count: k,
        margin,
        spacing,
        kind: if capsules {
            PieceKind::Capsules
        } else {
            PieceKind::Spheres
        },
        ..FitOptions::default()
    };
    let scale = scale.unwrap_or([1.0; 3]);
    let (cover, warnings) = py
        .detach(|| {
            let mut warnings = Vec::new();
            mesh::fit_mesh_file(&path, scale, &options, &mut warnings).map(|c| (c, warnings))
        })
        .py()?;
    Ok(MeshCover { cover, warnings })
}

/// Vertices (V, 3) and triangles (T, 3) as numpy arrays.
type MeshArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>);

/// The mesh file `path` (STL, OBJ or DAE) times `scale`, as vertices (V, 3)
/// [m] and triangles (T, 3) (indices into the vertices).
#[pyfunction]
#[pyo3(signature = (path, scale = None))]
fn read_mesh<'py>(
    py: Python<'py>,
    path: PathBuf,
    scale: Option<[f64; 3]>,
) -> PyResult<MeshArrays<'py>> {
    let scale = scale.unwrap_or([1.0; 3]);
    let m = py
        .detach(|| mesh::read_mesh(&path, scale, &mut Vec::new()))
        .py()?;
    let v = m.vertices();
    let vertices = convert::array2(py, v.len(), 3, |r, c| v[r][c]);
    let t = m.triangles();
    let triangles =
        numpy::ndarray::Array2::from_shape_fn((t.len(), 3), |(r, c)| i64::from(t[r][c]));
    Ok((vertices, numpy::IntoPyArray::into_pyarray(triangles, py)))
}

/// Adds the mesh functions and `MeshCover` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<MeshCover>()?;
    m.add_function(wrap_pyfunction!(fit_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(read_mesh, m)?)?;
    Ok(())
}
