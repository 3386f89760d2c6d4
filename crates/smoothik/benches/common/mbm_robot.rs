//! MotionBenchMaker's robots with their collision meshes, for the
//! instruction-count drivers (`examples/collision_ik_profile.rs` with
//! `MBM=DIR`): the mesh URDF of `DIR/<robot>/` (the data that
//! `benchmarks/mbm/setup.sh` extracts, by default into
//! `~/.cache/smoothik/mbm`), imported as `benchmarks/mbm/robots.py` does
//! (fitted covers, 8 spheres per mesh, the meshes kept as the exact narrow
//! phase), with the SRDF's disabled pairs and, for the UR5, the pairs a
//! sampled ACM (10,000 samples, seed 0, "always" only) finds in collision
//! (kept in `/tmp/smoothik_mbm_<robot>_acm.yaml` after the first run, so
//! that a run under callgrind does not sample it again).

use std::path::Path;

use smoothik::collision::acm_sample::{sample_acm, SampleOptions};
use smoothik::collision::io::acm_file::{read_acm, read_srdf, write_acm};
use smoothik::collision::mesh_hook::MeshOptions;
use smoothik::collision::urdf::collision_from_urdf;
use smoothik::collision::CollisionModel;
use smoothik::model::urdf::{import_urdf_links, LinkOptions, UrdfOptions};
use smoothik::Model;

/// The chain (base and tip link) of MBM robot `name` (`panda` or `ur5`).
fn chain(name: &str) -> (&'static str, &'static str) {
    match name {
        "panda" => ("panda_link0", "panda_hand"),
        "ur5" => ("offset_link", "tool0"),
        other => panic!("no MBM robot {other:?} (panda or ur5)"),
    }
}

/// MBM robot `name` from the data folder `dir`: its model and its collision
/// model with the exact meshes.
pub fn mbm_robot(dir: &Path, name: &str) -> (Model, CollisionModel) {
    let (base, tip) = chain(name);
    let folder = dir.join(name);
    let urdf = std::fs::read_to_string(folder.join(format!("{name}.urdf"))).unwrap();
    let options = UrdfOptions::links(Some(base), Some(tip));
    let links = import_urdf_links(&urdf, &options, &LinkOptions::default()).unwrap();
    let meshes = MeshOptions {
        base_dir: Some(folder.clone()),
        ..MeshOptions::default()
    };
    let mut warnings = Vec::new();
    let collision = collision_from_urdf(&links, &meshes, &mut warnings)
        .unwrap()
        .unwrap();
    let model = links.import.model.clone();
    let srdf_file = folder.join(format!("{name}.srdf"));
    let srdf = std::fs::read_to_string(&srdf_file).unwrap();
    let names = collision.link_names();
    let acm = read_srdf(&srdf_file.to_string_lossy(), &srdf, &names).unwrap();
    let mut collision = collision.with_acm(&acm).unwrap();
    if name == "ur5" {
        let kept = std::env::temp_dir().join(format!("smoothik_mbm_{name}_acm.yaml"));
        let names = collision.link_names();
        let sampled = match std::fs::read_to_string(&kept) {
            Ok(text) => read_acm(&kept.to_string_lossy(), &text, &names).unwrap(),
            Err(_) => {
                let options = SampleOptions {
                    default: false,
                    ..SampleOptions::default()
                };
                let acm = sample_acm(&model, &collision, &options).unwrap();
                std::fs::write(&kept, write_acm(&acm, name)).unwrap();
                acm
            }
        };
        collision = collision.with_acm(&sampled).unwrap();
    }
    (model, collision)
}
