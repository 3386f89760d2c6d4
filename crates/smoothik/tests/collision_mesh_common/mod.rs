//! Meshes of known geometry for the `collision_mesh*` tests (boxes,
//! cylinders, perturbed spheres), the files they are written as, and the
//! coverage property every fitted cover must have.
#![allow(dead_code)]

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use smoothik::collision::mesh::{MeshCover, TriMesh};

/// A folder of this test process under the system's temporary folder.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("smoothik-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    dir
}

/// The box `[-sx/2, sx/2] x [-sy/2, sy/2] x [-sz/2, sz/2]` [m], outward-wound.
pub fn box_mesh(size: [f64; 3]) -> TriMesh {
    let h = Vector3::from(size) * 0.5;
    let vertices: Vec<Point3<f64>> = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1], // z-
        [4, 5, 7, 6], // z+
        [0, 1, 5, 4], // y-
        [2, 6, 7, 3], // y+
        [0, 4, 6, 2], // x-
        [1, 3, 7, 5], // x+
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    TriMesh::new("box", vertices, triangles).expect("valid box")
}

/// A closed cylinder of radius `r` and length `l` along z, centred, with
/// `sections` sides (its vertices lie on the true cylinder) [m].
pub fn cylinder_mesh(r: f64, l: f64, sections: u32) -> TriMesh {
    let mut vertices = vec![
        Point3::new(0.0, 0.0, -l / 2.0),
        Point3::new(0.0, 0.0, l / 2.0),
    ];
    for i in 0..sections {
        let a = 2.0 * PI * f64::from(i) / f64::from(sections);
        vertices.push(Point3::new(r * a.cos(), r * a.sin(), -l / 2.0));
        vertices.push(Point3::new(r * a.cos(), r * a.sin(), l / 2.0));
    }
    let mut triangles = Vec::new();
    for i in 0..sections {
        let j = (i + 1) % sections;
        let (b0, t0, b1, t1) = (2 + 2 * i, 3 + 2 * i, 2 + 2 * j, 3 + 2 * j);
        triangles.push([0, b1, b0]);
        triangles.push([1, t0, t1]);
        triangles.push([b0, b1, t1]);
        triangles.push([b0, t1, t0]);
    }
    TriMesh::new("cylinder", vertices, triangles).expect("valid cylinder")
}

/// An icosphere of radius 1 subdivided `levels` times, each vertex's radius
/// then multiplied by `radius(direction)` (a star-shaped closed blob) [m].
pub fn blob_mesh(levels: u32, radius: impl Fn(&Vector3<f64>) -> f64) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|c| Vector3::from(*c).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        for tri in &f {
            let m: Vec<u32> = (0..3)
                .map(|e| {
                    let (a, b) = (tri[e], tri[(e + 1) % 3]);
                    *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                        v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
                        (v.len() - 1) as u32
                    })
                })
                .collect();
            next.push([tri[0], m[0], m[2]]);
            next.push([tri[1], m[1], m[0]]);
            next.push([tri[2], m[2], m[1]]);
            next.push([m[0], m[1], m[2]]);
        }
        f = next;
    }
    let vertices = v.iter().map(|d| Point3::from(d * radius(d))).collect();
    TriMesh::new("blob", vertices, f).expect("valid blob")
}

/// Whether `p` lies in some piece of `cover`.
pub fn covered(cover: &MeshCover, p: &Point3<f64>) -> bool {
    cover.pieces.iter().any(|s| s.contains(p))
}

/// The checks of the guarantee, independent of the fitter's own sampling:
/// every vertex, a barycentric grid 3x finer than the fitter's, and each of
/// those points pushed `margin` along 14 directions, all lie in the cover.
/// Returns the points that do not (empty when the cover is sound).
pub fn coverage_failures(mesh: &TriMesh, cover: &MeshCover) -> Vec<Point3<f64>> {
    let h = cover.spacing / 3.0;
    let mut points: Vec<Point3<f64>> = mesh.vertices().to_vec();
    for t in mesh.corners() {
        let longest = (t[1] - t[0])
            .norm()
            .max((t[2] - t[1]).norm())
            .max((t[0] - t[2]).norm());
        let n = ((longest / h).ceil() as usize).clamp(1, 60);
        smoothik::collision::mesh::sample::triangle_grid(&t, n, &mut points);
    }
    let d = 1.0 / 3f64.sqrt();
    let mut dirs = vec![Vector3::zeros()];
    for s in [1.0, -1.0] {
        dirs.push(Vector3::x() * s);
        dirs.push(Vector3::y() * s);
        dirs.push(Vector3::z() * s);
        dirs.push(Vector3::new(d, d, d) * s);
        dirs.push(Vector3::new(d, -d, d) * s);
        dirs.push(Vector3::new(d, d, -d) * s);
        dirs.push(Vector3::new(-d, d, d) * s);
    }
    // Pushed by 0.999 margin: a point exactly `margin` away may sit on a sphere to the last bit.
    points
        .iter()
        .flat_map(|p| dirs.iter().map(move |u| p + u * (0.999 * cover.margin)))
        .filter(|p| !covered(cover, p))
        .collect()
}

/// Writes `mesh` as a binary STL file.
pub fn write_binary_stl(mesh: &TriMesh, path: &Path) {
    let mut bytes = vec![0u8; 80];
    bytes.extend((mesh.triangles().len() as u32).to_le_bytes());
    for t in mesh.corners() {
        bytes.extend([0u8; 12]);
        for v in t {
            for c in v.iter() {
                bytes.extend((*c as f32).to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    std::fs::write(path, bytes).expect("write STL");
}

/// Writes `mesh` as an ASCII STL file.
pub fn write_ascii_stl(mesh: &TriMesh, path: &Path) {
    let mut text = String::from("solid test\n");
    for t in mesh.corners() {
        text.push_str("  facet normal 0 0 0\n    outer loop\n");
        for v in t {
            text.push_str(&format!("      vertex {} {} {}\n", v.x, v.y, v.z));
        }
        text.push_str("    endloop\n  endfacet\n");
    }
    text.push_str("endsolid test\n");
    std::fs::write(path, text).expect("write STL");
}

/// Writes `mesh` as a Wavefront OBJ file (with an `mtllib` line that must not be read).
pub fn write_obj(mesh: &TriMesh, path: &Path) {
    let mut text = String::from("mtllib missing.mtl\no test\n");
    for v in mesh.vertices() {
        text.push_str(&format!("v {} {} {}\n", v.x, v.y, v.z));
    }
    for t in mesh.triangles() {
        text.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    std::fs::write(path, text).expect("write OBJ");
}

/// Writes `mesh` as a COLLADA file whose `<unit meter>` is `unit` and whose
/// node translates by `offset` (in file units), so that a reader that
/// applies both returns `unit * (v + offset)`.
pub fn write_dae(mesh: &TriMesh, path: &Path, unit: f64, offset: [f64; 3]) {
    let positions: Vec<String> = mesh
        .vertices()
        .iter()
        .map(|v| format!("{} {} {}", v.x, v.y, v.z))
        .collect();
    let indices: Vec<String> = mesh
        .triangles()
        .iter()
        .map(|t| format!("{} {} {}", t[0], t[1], t[2]))
        .collect();
    let nv = mesh.vertices().len();
    let nt = mesh.triangles().len();
    let text = format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="{unit}" name="unit"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos">
        <float_array id="g-pos-array" count="{c}">{pos}</float_array>
        <technique_common><accessor source="#g-pos-array" count="{nv}" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
      <triangles count="{nt}"><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>{idx}</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="s"><node id="n" name="n">
      <translate>{ox} {oy} {oz}</translate>
      <instance_geometry url="#g"/>
    </node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"##,
        c = 3 * nv,
        pos = positions.join(" "),
        idx = indices.join(" "),
        ox = offset[0],
        oy = offset[1],
        oz = offset[2],
    );
    std::fs::write(path, text).expect("write DAE");
}
