//! A [`CollisionModel`] from a URDF document's `<collision>` elements.
//!
//! - `<sphere>` and `<capsule>` become proxies as they are (a spherized
//!   URDF, one `<sphere>` per `<collision>` as VAMP and MotionBenchMaker
//!   ship them, reads exactly);
//! - `<cylinder>` becomes the capsule of the same axis and radius, which
//!   holds it (its rounded ends reach `radius` beyond the caps);
//! - `<box>` becomes up to four capsules along its longest side, side by
//!   side across the middle one, which hold it;
//! - `<mesh>` goes to [`mesh_hook::mesh_proxies`] (fitted spheres that
//!   hold the mesh); when the file is missing, the link gets the stated
//!   fallback of [`MeshOptions::fallback_radius`] and a warning.
//!
//! Every conversion that is not exact is reported once per kind in the
//! warnings. The links' tree gives the adjacent pairs of the ACM.

use std::collections::BTreeSet;

use nalgebra::{Point3, Vector3};

use super::exact_import::ExactParts;
use super::link::CollisionLink;
use super::mesh_hook::{self, MeshOptions};
use super::model::CollisionModel;
use super::shape::{Proxy, Shape};
use crate::error::{list_names, Result};
use crate::model::urdf::{CollisionDecl, GeometryDecl, LinkPlacement, UrdfLinks};
use crate::model::Transform;

/// The collision model of an imported URDF; `None` when no link has a
/// `<collision>` element. Warnings are appended to `warnings`.
///
/// Errors: a proxy that fails its checks (a radius <= 0 in the file:
/// [`crate::Error::InvalidShape`] naming the link), or an error of the mesh hook.
pub fn collision_from_urdf(
    urdf: &UrdfLinks,
    meshes: &MeshOptions,
    warnings: &mut Vec<String>,
) -> Result<Option<CollisionModel>> {
    if urdf.collisions.is_empty() {
        return Ok(None);
    }
    let names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    let mut links: Vec<CollisionLink> = urdf
        .links
        .iter()
        .map(|p| CollisionLink {
            name: p.name.clone(),
            frame: p.frame,
            offset: p.offset,
            parent: p
                .parent
                .as_ref()
                .and_then(|n| names.iter().position(|m| m == n)),
            proxies: Vec::new(),
        })
        .collect();
    let mut noted = BTreeSet::new();
    let mut fallbacks = Vec::new();
    let mut exact = ExactParts::new(links.len());
    for decl in &urdf.collisions {
        let Some(i) = names.iter().position(|n| *n == decl.link) else {
            continue;
        };
        let mut out = Out {
            noted: &mut noted,
            fallbacks: &mut fallbacks,
            warnings,
        };
        let proxies = proxies_of(decl, urdf, i, meshes, &mut out)?;
        exact_of(decl, meshes, i, &mut exact)?;
        links[i].proxies.extend(proxies);
    }
    if !fallbacks.is_empty() {
        warnings.push(format!(
            "{} <mesh> collision element(s) not used ({}): each such link gets capsules of \
             radius {} m along its segment instead, a guess that may not cover the mesh (give \
             spheres with a sphere file, or primitives, for a safe model)",
            fallbacks.len(),
            list_names(fallbacks.iter()),
            meshes.fallback_radius
        ));
    }
    let model = &urdf.import.model;
    let built = CollisionModel::new(model.name(), model.n_joints() + 1, links)?;
    exact.apply(built).map(Some)
}

/// One `<collision>` as exact geometry of its link (`crate::collision::exact`):
/// a mesh that was read as its triangles, primitives as they are; a mesh
/// left to the fallback makes the link inexact.
fn exact_of(
    decl: &CollisionDecl,
    meshes: &MeshOptions,
    link: usize,
    exact: &mut ExactParts,
) -> Result<()> {
    let at = &decl.origin;
    let shape = match decl.geometry {
        GeometryDecl::Sphere { radius } => Shape::Sphere { radius },
        GeometryDecl::Capsule { radius, length } => Shape::Capsule { radius, length },
        GeometryDecl::Cylinder { radius, length } => Shape::Cylinder { radius, length },
        GeometryDecl::Box { size } => Shape::Box { size },
        GeometryDecl::Mesh {
            ref filename,
            scale,
        } => {
            return match mesh_hook::resolve_mesh_path(filename, meshes) {
                Ok(path) if path.is_file() => exact.mesh(link, at, &path, scale, &decl.link),
                _ => {
                    exact.inexact(link);
                    Ok(())
                }
            }
        }
        GeometryDecl::Other(_) => return Ok(()),
    };
    exact.shape(link, at, &shape);
    Ok(())
}

/// Where the conversions report: kinds already noted, mesh fallbacks, warnings.
struct Out<'a> {
    noted: &'a mut BTreeSet<&'static str>,
    fallbacks: &'a mut Vec<String>,
    warnings: &'a mut Vec<String>,
}

fn note(out: &mut Out<'_>, key: &'static str, text: &str) {
    if out.noted.insert(key) {
        out.warnings.push(text.to_string());
    }
}

/// The proxies of one `<collision>`, in its link's frame.
fn proxies_of(
    decl: &CollisionDecl,
    links: &UrdfLinks,
    link: usize,
    meshes: &MeshOptions,
    out: &mut Out<'_>,
) -> Result<Vec<Proxy>> {
    let at = &decl.origin;
    let what = format!("link {:?} <collision> (line {})", decl.link, decl.line);
    let out = match &decl.geometry {
        GeometryDecl::Sphere { radius } => vec![Proxy::Sphere {
            center: at * Point3::origin(),
            radius: *radius,
        }],
        GeometryDecl::Capsule { radius, length } => vec![Proxy::capsule_at(at, *radius, *length)],
        GeometryDecl::Cylinder { radius, length } => {
            note(out, "cylinder", "URDF collision cylinders are covered by capsules of the same axis and radius (conservative: the rounded ends reach one radius beyond the caps)");
            vec![Proxy::capsule_at(at, *radius, *length)]
        }
        GeometryDecl::Box { size } => {
            note(out, "box", "URDF collision boxes are covered by up to four capsules along their longest side (conservative)");
            box_capsules(at, *size)
        }
        GeometryDecl::Mesh { filename, scale } => mesh_or_fallback(
            decl,
            filename,
            *scale,
            links,
            link,
            meshes,
            out.fallbacks,
            out.warnings,
        )?,
        GeometryDecl::Other(tag) => {
            out.warnings.push(format!("{what}: <{tag}> is not a collision geometry smoothik reads; the element is skipped"));
            Vec::new()
        }
    };
    out.into_iter()
        .enumerate()
        .map(|(k, p)| p.checked(&format!("{what} proxy {k}")))
        .collect()
}

/// Capsules along the longest side of a box of `size` at `pose`, side by
/// side across the middle side (`m = min(4, ceil(middle / shortest))`),
/// each holding its slab of the box.
fn box_capsules(pose: &Transform, size: [f64; 3]) -> Vec<Proxy> {
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|&a, &b| size[b].total_cmp(&size[a]));
    let [long, mid, short] = axes;
    let m = ((size[mid] / size[short].max(1e-9)).ceil() as usize).clamp(1, 4);
    let strip = size[mid] / m as f64;
    let radius = 0.5 * strip.hypot(size[short]);
    let half = 0.5 * size[long];
    (0..m)
        .map(|k| {
            let mut c = Vector3::zeros();
            c[mid] = -0.5 * size[mid] + (k as f64 + 0.5) * strip;
            let mut a = c;
            let mut b = c;
            a[long] = -half;
            b[long] = half;
            Proxy::Capsule {
                a: pose * Point3::from(a),
                b: pose * Point3::from(b),
                radius,
            }
        })
        .collect()
}

/// The mesh hook's proxies, or the fallback, with why in `fallbacks`; the
/// mesh reader's caveats go to `warnings`.
#[allow(clippy::too_many_arguments)]
fn mesh_or_fallback(
    decl: &CollisionDecl,
    filename: &str,
    scale: [f64; 3],
    links: &UrdfLinks,
    link: usize,
    meshes: &MeshOptions,
    fallbacks: &mut Vec<String>,
    warnings: &mut Vec<String>,
) -> Result<Vec<Proxy>> {
    let why = match mesh_hook::resolve_mesh_path(filename, meshes) {
        Err(e) => e.to_string(),
        Ok(path) if !path.is_file() => format!("the mesh file {} is missing", path.display()),
        Ok(path) => match mesh_hook::mesh_proxies(&path, scale, &decl.link, meshes, warnings)? {
            Some(proxies) => {
                return Ok(proxies
                    .iter()
                    .map(|p| p.transformed(&decl.origin))
                    .collect())
            }
            None => "this build reads no collision meshes yet".to_string(),
        },
    };
    let fallback = segment_fallback(
        &links.links,
        &links.import.model,
        link,
        meshes.fallback_radius,
    );
    fallbacks.push(format!(
        "link {:?} (line {}) {filename}: {why}",
        decl.link, decl.line
    ));
    Ok(fallback)
}

/// Capsules from a link's origin to each child link's origin (on the same
/// kinematic frame, or on the next one through its joint at its zero
/// value), or a sphere when it has none, in the link's frame.
fn segment_fallback(
    links: &[LinkPlacement],
    model: &crate::model::Model,
    link: usize,
    radius: f64,
) -> Vec<Proxy> {
    let me = &links[link];
    let mut out = Vec::new();
    for child in links
        .iter()
        .filter(|l| l.parent.as_deref() == Some(me.name.as_str()))
    {
        let in_frame = if child.frame == me.frame {
            child.offset
        } else if child.frame == me.frame + 1 {
            let joint = &model.joints()[me.frame];
            joint.child_pose(&Transform::identity(), joint.offset) * child.offset
        } else {
            continue;
        };
        let end = me.offset.inverse() * in_frame * Point3::origin();
        if end.coords.norm() > 1e-3 {
            out.push(Proxy::Capsule {
                a: Point3::origin(),
                b: end,
                radius,
            });
        }
    }
    if out.is_empty() {
        out.push(Proxy::Sphere {
            center: Point3::origin(),
            radius,
        });
    }
    out
}
