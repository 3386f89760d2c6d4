//! The built-in robots' collision models: a proxy file per robot with a
//! real counterpart (`panda.yaml`, `ur5.yaml`, `iiwa14.yaml`, `wam.yaml`,
//! `puma560.yaml`, compiled in), capsules along the link segments for the
//! others, and for every one an ACM with the adjacent pairs and the pairs
//! in collision in every one of 1,000 seeded samples (*Always*).
//!
//! The files are estimates from published dimensions (provenance in
//! docs/collision.md, written by `scripts/collision_builtin_proxies.py`);
//! spheres fitted to the public collision meshes replace them by
//! replacing a file, with no change of code.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use super::acm_sample::{sample_acm, SampleOptions};
use super::io::spheres::read_proxies;
use super::model::CollisionModel;
use crate::error::Result;
use crate::model::Model;

/// The proxy file of each built-in robot that has one.
const FILES: &[(&str, &str)] = &[
    ("iiwa14", include_str!("iiwa14.yaml")),
    ("panda", include_str!("panda.yaml")),
    ("puma560", include_str!("puma560.yaml")),
    ("ur5", include_str!("ur5.yaml")),
    ("wam", include_str!("wam.yaml")),
    ("wam_barrett", include_str!("wam.yaml")),
];

/// Capsule radius (m) along the segments of the built-ins without a file.
const SEGMENT_RADII: &[(&str, f64)] = &[
    ("laparoscopic", 0.02),
    ("planar3r", 0.03),
    ("planar4r", 0.03),
];

/// Samples of the built-ins' ACM (its *Always* pairs).
pub const BUILTIN_ACM_SAMPLES: u32 = 1000;

/// The collision model of built-in robot `model` (by its name), or `None`
/// for a robot that is not built in. Cached per name after the first call.
///
/// Errors: a built-in file that does not read (a defect, caught by the tests).
pub fn builtin_collision(model: &Model) -> Result<Option<CollisionModel>> {
    static CACHE: OnceLock<Mutex<HashMap<String, CollisionModel>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let name = model.name();
    if let Some(found) = cache.lock().map_err(|_| poisoned())?.get(name) {
        if found.check_fits(model).is_ok() {
            return Ok(Some(found.clone()));
        }
    }
    let proxies = if let Some((_, text)) = FILES.iter().find(|(n, _)| *n == name) {
        read_proxies(&format!("built-in {name}.yaml"), text, model, None)?
    } else if let Some((_, radius)) = SEGMENT_RADII.iter().find(|(n, _)| *n == name) {
        CollisionModel::from_segments(model, *radius)?
    } else {
        return Ok(None);
    };
    proxies.check_fits(model)?;
    let options = SampleOptions {
        samples: BUILTIN_ACM_SAMPLES,
        default: false,
        ..SampleOptions::default()
    };
    // The file's own pairs (`self_collision_ignore`: pairs proven never to
    // meet) stay beside the sampled Always pairs.
    let mut acm = proxies.acm().clone();
    acm.merge(&sample_acm(model, &proxies, &options)?);
    let out = proxies.with_acm(&acm)?;
    cache
        .lock()
        .map_err(|_| poisoned())?
        .insert(name.to_string(), out.clone());
    Ok(Some(out))
}

/// The names of the built-ins that have a proxy file.
pub fn builtin_files() -> Vec<&'static str> {
    FILES.iter().map(|(n, _)| *n).collect()
}

fn poisoned() -> crate::Error {
    crate::Error::CollisionModelMismatch {
        robot: "built-in".into(),
        reason: "the cache of built-in collision models was poisoned by a panic".into(),
    }
}
