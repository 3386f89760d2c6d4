//! The mesh readers: STL (binary, ASCII), OBJ and COLLADA files written here
//! read back as the mesh written (vertices, area, frame, unit and scale), and
//! every bad file is a typed error naming it.

mod collision_mesh_common;

use std::path::{Path, PathBuf};

use collision_mesh_common::{
    box_mesh, scratch_dir, write_ascii_stl, write_binary_stl, write_dae, write_obj,
};
use nalgebra::Point3;
use smoothik::collision::mesh::{read_mesh, resolve_mesh_path, TriMesh, MAX_MESH_BYTES};
use smoothik::Error;

/// A function writing a mesh file.
type Writer = fn(&TriMesh, &Path);

fn read(path: &Path) -> TriMesh {
    read_mesh(path, [1.0; 3], &mut Vec::new()).expect("readable mesh")
}

fn mesh_reason(err: Error) -> (String, String) {
    match err {
        Error::Mesh { path, reason } => (path, reason),
        other => panic!("expected Error::Mesh, got {other:?}"),
    }
}

/// Every triangle of `a` appears in `b` with the same corners (to `tol`).
fn same_triangles(a: &TriMesh, b: &TriMesh, tol: f64) {
    assert_eq!(a.triangles().len(), b.triangles().len());
    for (ta, tb) in a.corners().zip(b.corners()) {
        for (p, q) in ta.iter().zip(&tb) {
            assert!((p - q).norm() <= tol, "{p} vs {q}");
        }
    }
}

#[test]
fn every_format_reads_back_the_box_written() {
    let dir = scratch_dir("mesh-read");
    let mesh = box_mesh([0.3, 0.2, 0.1]);
    let files: [(&str, Writer); 3] = [
        ("box.stl", write_binary_stl),
        ("box_ascii.STL", write_ascii_stl),
        ("box.obj", write_obj),
    ];
    for (name, write) in files {
        let path = dir.join(name);
        write(&mesh, &path);
        let back = read(&path);
        same_triangles(&mesh, &back, 1e-7);
        assert!((back.area() - mesh.area()).abs() < 1e-6, "{name}");
    }
}

/// `mesh` moved by `offset` and then scaled by `unit`.
fn moved_and_scaled(mesh: &TriMesh, unit: f64, offset: [f64; 3]) -> TriMesh {
    let vertices = mesh
        .vertices()
        .iter()
        .map(|v| {
            Point3::new(
                unit * (v.x + offset[0]),
                unit * (v.y + offset[1]),
                unit * (v.z + offset[2]),
            )
        })
        .collect();
    TriMesh::new("expected", vertices, mesh.triangles().to_vec()).unwrap()
}

#[test]
fn collada_unit_and_node_transform_are_applied() {
    let dir = scratch_dir("mesh-read-dae");
    let mesh = box_mesh([30.0, 20.0, 10.0]);
    // A unit without node transforms (centimetres), and a transform in metres.
    for (unit, offset) in [(0.01, [0.0; 3]), (1.0, [5.0, 0.0, -2.0])] {
        let path = dir.join("box.dae");
        write_dae(&mesh, &path, unit, offset);
        same_triangles(&moved_and_scaled(&mesh, unit, offset), &read(&path), 1e-5);
    }
}

#[test]
fn collada_scenes_the_reader_would_misplace_are_refused() {
    let dir = scratch_dir("mesh-read-dae-refused");
    let mesh = box_mesh([0.3, 0.2, 0.1]);
    let path = dir.join("both.dae");
    write_dae(&mesh, &path, 0.01, [5.0, 0.0, -2.0]);
    let (_, reason) = mesh_reason(read_mesh(&path, [1.0; 3], &mut Vec::new()).unwrap_err());
    assert!(
        reason.contains("unit") && reason.contains("convert"),
        "{reason}"
    );
    let nested = std::fs::read_to_string(&path)
        .unwrap()
        .replace("meter=\"0.01\"", "meter=\"1\"")
        .replace(
            "<instance_geometry url=\"#g\"/>",
            "<node id=\"m\"><rotate>0 0 1 90</rotate><instance_geometry url=\"#g\"/></node>",
        );
    std::fs::write(&path, nested).unwrap();
    let (_, reason) = mesh_reason(read_mesh(&path, [1.0; 3], &mut Vec::new()).unwrap_err());
    assert!(reason.contains("nested"), "{reason}");
}

#[test]
fn scale_multiplies_and_a_mirror_keeps_normals_outward() {
    let dir = scratch_dir("mesh-read-scale");
    let path = dir.join("box.stl");
    let mesh = box_mesh([0.3, 0.2, 0.1]);
    write_binary_stl(&mesh, &path);
    let scaled = read_mesh(&path, [2.0, 1.0, 0.5], &mut Vec::new()).unwrap();
    let (lo, hi) = scaled.bounds();
    assert!(((hi - lo) - nalgebra::Vector3::new(0.6, 0.2, 0.05)).norm() < 1e-6);
    let mirrored = read_mesh(&path, [-1.0, 1.0, 1.0], &mut Vec::new()).unwrap();
    // Outward winding: the signed volume stays positive.
    let volume: f64 = mirrored
        .corners()
        .map(|[a, b, c]| a.coords.dot(&b.coords.cross(&c.coords)) / 6.0)
        .sum();
    assert!((volume - 0.3 * 0.2 * 0.1).abs() < 1e-6, "volume {volume}");
    for bad in [[0.0, 1.0, 1.0], [1.0, f64::NAN, 1.0]] {
        let (_, reason) = mesh_reason(read_mesh(&path, bad, &mut Vec::new()).unwrap_err());
        assert!(reason.contains("scale"), "{reason}");
    }
}

#[test]
fn bad_files_are_errors_naming_the_file() {
    let dir = scratch_dir("mesh-read-bad");
    let cases: Vec<(PathBuf, &str)> = {
        let missing = dir.join("missing.stl");
        let folder = dir.join("folder.stl");
        std::fs::create_dir_all(&folder).unwrap();
        let unknown = dir.join("mesh.ply");
        std::fs::write(&unknown, b"ply\n").unwrap();
        let garbage = dir.join("garbage.dae");
        std::fs::write(&garbage, b"<COLLADA><unclosed").unwrap();
        let empty = dir.join("empty.obj");
        std::fs::write(&empty, b"# nothing\n").unwrap();
        let dtd = dir.join("dtd.dae");
        std::fs::write(&dtd, b"<!DOCTYPE x [<!ENTITY a \"b\">]><COLLADA/>").unwrap();
        let deep = dir.join("deep.dae");
        std::fs::write(&deep, "<a>".repeat(5000)).unwrap();
        let huge = dir.join("huge.stl");
        let file = std::fs::File::create(&huge).unwrap();
        file.set_len(MAX_MESH_BYTES + 1).unwrap(); // sparse: costs no disk
        vec![
            (missing, "not found"),
            (folder, "not a regular file"),
            (unknown, "unknown mesh format"),
            (garbage, "cannot parse"),
            (empty, "no triangle"),
            (dtd, "document type definition"),
            (deep, "deeper than"),
            (huge, "MAX_MESH_BYTES"),
        ]
    };
    for (path, expected) in cases {
        let (named, reason) = mesh_reason(read_mesh(&path, [1.0; 3], &mut Vec::new()).unwrap_err());
        assert_eq!(named, path.display().to_string());
        assert!(reason.contains(expected), "{}: {reason}", path.display());
    }
}

#[test]
fn non_finite_vertices_and_bad_indices_are_refused() {
    let p = Point3::new(0.0, 0.0, 0.0);
    let nan = Point3::new(f64::NAN, 0.0, 0.0);
    assert!(TriMesh::new("t", vec![p, p, nan], vec![[0, 1, 2]]).is_err());
    assert!(TriMesh::new("t", vec![p, p, p], vec![[0, 1, 3]]).is_err());
    assert!(TriMesh::new("t", vec![p, p, p], vec![]).is_err());
}

#[test]
fn collada_up_axis_other_than_z_is_a_warning() {
    let dir = scratch_dir("mesh-read-up");
    let path = dir.join("y_up.dae");
    write_dae(&box_mesh([1.0, 1.0, 1.0]), &path, 1.0, [0.0; 3]);
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("Z_UP", "Y_UP");
    std::fs::write(&path, text).unwrap();
    let mut warnings = Vec::new();
    read_mesh(&path, [1.0; 3], &mut warnings).unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("Y_UP"), "{}", warnings[0]);
}

#[test]
fn package_uris_resolve_as_the_viewer_resolves_them() {
    let root = scratch_dir("mesh-resolve");
    let pkg = root.join("share").join("my_robot");
    let urdf_dir = pkg.join("urdf");
    std::fs::create_dir_all(urdf_dir.clone()).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    let target = pkg.join("meshes").join("link.stl");
    write_binary_stl(&box_mesh([0.1; 3]), &target);
    let canon = |p: PathBuf| p.canonicalize().unwrap();
    // Walking up from the URDF's folder to the folder named like the package.
    let found = resolve_mesh_path("package://my_robot/meshes/link.stl", &urdf_dir, &[]).unwrap();
    assert_eq!(canon(found), canon(target.clone()));
    // A package folder given (D/PKG/REST).
    let found = resolve_mesh_path(
        "package://my_robot/meshes/link.stl",
        &root,
        &[root.join("share")],
    )
    .unwrap();
    assert_eq!(canon(found), canon(target.clone()));
    // Relative to the URDF's folder, and file:// absolute.
    let found = resolve_mesh_path("../meshes/link.stl", &urdf_dir, &[]).unwrap();
    assert_eq!(canon(found), canon(target.clone()));
    let uri = format!("file://{}", target.display());
    assert_eq!(
        canon(resolve_mesh_path(&uri, &root, &[]).unwrap()),
        canon(target)
    );
    // Missing: the message lists where it looked and names the filename.
    let (named, reason) =
        mesh_reason(resolve_mesh_path("package://other/m.stl", &urdf_dir, &[]).unwrap_err());
    assert_eq!(named, "package://other/m.stl");
    assert!(
        reason.contains("not found") && reason.contains("tried"),
        "{reason}"
    );
}
