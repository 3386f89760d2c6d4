//! The sphere tree of a link covered by many spheres: its spheres in a few
//! groups, each with a ball that holds all of its spheres (Hubbard's
//! sphere trees, two levels). The sphere fast paths (`spheres.rs`) test a
//! group's ball first and look at its spheres only when the ball is near
//! the other side; since the ball holds its spheres, a group skipped holds
//! no sphere that the flat loop would have kept, so every answer is the
//! one of the flat spheres, only found with fewer tests. A fine cover of
//! 30-60 spheres then costs, when apart, about what a coarse one of 10 does.

use nalgebra::{Point3, Vector3};

use crate::collision::shape::Proxy;

/// Links with at most this many spheres get no groups (the flat loop: the
/// link's bounding sphere already filters them).
pub(crate) const FLAT_MAX: usize = 12;

/// Lloyd rounds of the grouping (it only has to be tight, not optimal).
const ROUNDS: usize = 12;

/// One group of consecutive spheres of a link, `start..end` among the
/// layout's proxies, and the ball (centre in the kinematic frame, radius
/// in m) that holds every one of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SphereGroup {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub r: f64,
    pub start: usize,
    pub end: usize,
}

/// Groups the spheres `proxies` (one link's, all spheres, starting at
/// index `offset` among the layout's proxies): reorders them so that each
/// group is consecutive and returns the groups. About `√n` groups for `n`
/// spheres, by farthest-point seeds and Lloyd rounds on the centres
/// (deterministic); none up to [`FLAT_MAX`] spheres.
pub(crate) fn group_spheres(proxies: &mut [Proxy], offset: usize) -> Vec<SphereGroup> {
    let n = proxies.len();
    if n <= FLAT_MAX {
        return Vec::new();
    }
    let centers: Vec<Point3<f64>> = proxies.iter().map(|p| p.ends().0).collect();
    let label = cluster(&centers, (n as f64).sqrt().round() as usize);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&k| (label[k], k));
    let sorted: Vec<Proxy> = order.iter().map(|&k| proxies[k]).collect();
    proxies.copy_from_slice(&sorted);
    let mut groups = Vec::new();
    let mut start = 0;
    while start < n {
        let end = (start..n)
            .find(|&k| label[order[k]] != label[order[start]])
            .unwrap_or(n);
        groups.push(enclosing(&proxies[start..end], offset + start));
        start = end;
    }
    groups
}

/// A label in `0..g` per point: farthest-point seeds, then Lloyd rounds
/// (each point to its nearest centre, each centre to its points' mean).
fn cluster(points: &[Point3<f64>], g: usize) -> Vec<usize> {
    let mut seeds = vec![points[0]];
    while seeds.len() < g {
        let far = points
            .iter()
            .max_by(|a, b| nearest_dist(a, &seeds).total_cmp(&nearest_dist(b, &seeds)))
            .copied()
            .unwrap_or(points[0]);
        seeds.push(far);
    }
    let mut label = vec![0; points.len()];
    for _ in 0..ROUNDS {
        for (l, p) in label.iter_mut().zip(points) {
            *l = (0..seeds.len())
                .min_by(|&a, &b| (p - seeds[a]).norm().total_cmp(&(p - seeds[b]).norm()))
                .unwrap_or(0);
        }
        for (s, seed) in seeds.iter_mut().enumerate() {
            let (sum, count) = points
                .iter()
                .zip(&label)
                .filter(|(_, &l)| l == s)
                .fold((Vector3::zeros(), 0.0), |(v, c), (p, _)| {
                    (v + p.coords, c + 1.0)
                });
            if count > 0.0 {
                *seed = Point3::from(sum / count);
            }
        }
    }
    label
}

fn nearest_dist(p: &Point3<f64>, seeds: &[Point3<f64>]) -> f64 {
    seeds
        .iter()
        .map(|s| (p - s).norm())
        .fold(f64::INFINITY, f64::min)
}

/// The ball centred at the middle of the spheres' box that holds them
/// all, grown by a rounding slack.
fn enclosing(spheres: &[Proxy], start: usize) -> SphereGroup {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in spheres {
        let (c, r) = (p.ends().0.coords, p.radius());
        lo = lo.inf(&c.add_scalar(-r));
        hi = hi.sup(&c.add_scalar(r));
    }
    let c = (lo + hi) * 0.5;
    let r = spheres
        .iter()
        .map(|p| (p.ends().0.coords - c).norm() + p.radius())
        .fold(0.0, f64::max);
    SphereGroup {
        x: c.x,
        y: c.y,
        z: c.z,
        r: r * (1.0 + 1e-12) + 1e-12,
        start,
        end: start + spheres.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: f64, y: f64, z: f64, r: f64) -> Proxy {
        Proxy::Sphere {
            center: Point3::new(x, y, z),
            radius: r,
        }
    }

    #[test]
    fn groups_partition_the_spheres_and_their_balls_hold_them() {
        let mut spheres: Vec<Proxy> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.37;
                sphere(
                    t.sin() * 0.3,
                    t.cos() * 0.1,
                    k as f64 * 0.01,
                    0.02 + 0.001 * k as f64,
                )
            })
            .collect();
        let before = spheres.clone();
        let groups = group_spheres(&mut spheres, 5);
        assert!(groups.len() > 1 && groups.len() <= 8, "{}", groups.len());
        assert_eq!(groups[0].start, 5);
        assert_eq!(groups.last().unwrap().end, 45);
        for w in groups.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        for g in &groups {
            for p in &spheres[g.start - 5..g.end - 5] {
                let d = (p.ends().0 - Point3::new(g.x, g.y, g.z)).norm() + p.radius();
                assert!(d <= g.r, "{d} > {}", g.r);
            }
        }
        // A permutation of the spheres given.
        for p in &before {
            assert!(spheres.contains(p));
        }
    }

    #[test]
    fn few_spheres_get_no_groups() {
        let mut spheres = vec![sphere(0.0, 0.0, 0.0, 0.1); FLAT_MAX];
        assert!(group_spheres(&mut spheres, 0).is_empty());
    }
}
