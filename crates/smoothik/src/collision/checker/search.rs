//! The nearest checked pair by bound and prune: a lower bound for every
//! candidate (link bounding spheres against each other; each link's
//! bounding sphere against the scene's hierarchy of boxes, then against
//! the element's box and the element in its own frame), the self pair of
//! least bound solved first, then only the candidates whose bound is below
//! the least distance found so far. Links of spheres only compare distances
//! of spheres; the witness points and normal are computed once, for the
//! winning pair, by the general closed forms.

use super::{Checker, CollisionWorkspace, PairContact, PairEnd};
use crate::collision::distance::{proxy_proxy, proxy_shape};

/// The best pair so far and what its contact needs.
#[derive(Debug, Clone, Copy)]
enum Winner {
    /// Solved by the general closed forms.
    Contact(PairContact),
    /// Spheres `a` and `b` (proxy indices) of active links `i` and `j`.
    Spheres {
        i: usize,
        j: usize,
        a: usize,
        b: usize,
    },
    /// Sphere `a` of active link `l` against world element `e`.
    Sphere { l: usize, a: usize, e: usize },
}

/// The least distance found so far (m) and its pair.
struct Best {
    distance: f64,
    winner: Option<Winner>,
}

impl Best {
    fn offer(&mut self, distance: f64, winner: Winner) {
        if distance < self.distance {
            self.distance = distance;
            self.winner = Some(winner);
        }
    }
}

impl Checker {
    /// The nearest checked pair at the configuration last placed, `None`
    /// when nothing is checked: the self pair of least bound first, then
    /// each link against the scene's hierarchy with the radius shrinking
    /// to the least distance so far, then the other self pairs.
    pub(super) fn nearest_pair(&self, ws: &mut CollisionWorkspace) -> Option<PairContact> {
        let (r, w) = (&self.robot, &self.world);
        ws.bounds.clear();
        for &(i, j) in &w.self_pairs {
            let (i, j) = (i as usize, j as usize);
            ws.bounds
                .push((ws.centers[i] - ws.centers[j]).norm() - r.radius[i] - r.radius[j]);
        }
        let mut best = Best {
            distance: f64::INFINITY,
            winner: None,
        };
        let first = (0..ws.bounds.len()).min_by(|&a, &b| ws.bounds[a].total_cmp(&ws.bounds[b]));
        if let Some(k) = first {
            let (i, j) = w.self_pairs[k];
            self.solve_self_pair(ws, i as usize, j as usize, &mut best);
        }
        if !w.elements.is_empty() {
            for l in 0..r.len() {
                let mut reach = r.radius[l] + best.distance;
                let p = ws.centers[l].coords.into();
                w.bvh.query(p, &mut reach, |e, reach| {
                    self.solve_link_element(ws, l, e, &mut best);
                    *reach = r.radius[l] + best.distance;
                    false
                });
            }
        }
        for k in 0..w.self_pairs.len() {
            if Some(k) != first && ws.bounds[k] < best.distance {
                let (i, j) = w.self_pairs[k];
                self.solve_self_pair(ws, i as usize, j as usize, &mut best);
            }
        }
        best.winner.map(|winner| self.contact_of(ws, winner))
    }

    /// Active links `i` and `j`: their nearest proxies, if nearer than `best`.
    fn solve_self_pair(&self, ws: &mut CollisionWorkspace, i: usize, j: usize, best: &mut Best) {
        let r = &self.robot;
        if r.spheres_only[i] && r.spheres_only[j] {
            if let Some((d, a, b)) = self.spheres_nearest(ws, i, j, best.distance) {
                best.offer(d, Winner::Spheres { i, j, a, b });
            }
            return;
        }
        self.link_proxies(ws, i);
        self.link_proxies(ws, j);
        let ((si, ei), (sj, ej)) = (r.range[i], r.range[j]);
        for a in &ws.proxies[si..ei] {
            for b in &ws.proxies[sj..ej] {
                let contact = proxy_proxy(a, b);
                let pair = PairContact {
                    link: r.link[i],
                    other: PairEnd::Link(r.link[j]),
                    contact,
                };
                best.offer(contact.distance, Winner::Contact(pair));
            }
        }
    }

    /// Active link `l` and world element `e`: the link's bounding sphere
    /// against the element first, then its nearest proxy, if nearer than `best`.
    fn solve_link_element(&self, ws: &mut CollisionWorkspace, l: usize, e: usize, best: &mut Best) {
        let (r, w) = (&self.robot, &self.world);
        let element = &w.elements[e];
        if w.skipped(l, element.object) {
            return;
        }
        let c = ws.centers[l];
        let dx = ((c.x - w.cx[e]).abs() - w.hx[e]).max(0.0);
        let dy = ((c.y - w.cy[e]).abs() - w.hy[e]).max(0.0);
        let dz = ((c.z - w.cz[e]).abs() - w.hz[e]).max(0.0);
        let outside = dx * dx + dy * dy + dz * dz;
        if outside > 0.0 && outside.sqrt() - r.radius[l] >= best.distance {
            return;
        }
        // The signed distance is 1-Lipschitz: no point of the link's
        // sphere is nearer than the centre's distance less the radius.
        if let Some(bound) = w.local[e].sphere_distance(&c.coords, r.radius[l]) {
            if bound >= best.distance {
                return;
            }
        }
        if r.spheres_only[l] {
            if let Some((d, a)) = self.spheres_element_nearest(ws, l, e, best.distance) {
                best.offer(d, Winner::Sphere { l, a, e });
            }
            return;
        }
        for p in self.link_proxies(ws, l) {
            let contact = proxy_shape(p, &element.pose, &element.shape);
            let pair = PairContact {
                link: r.link[l],
                other: PairEnd::Object(element.object),
                contact,
            };
            best.offer(contact.distance, Winner::Contact(pair));
        }
    }

    /// The winner's contact by the general closed forms.
    fn contact_of(&self, ws: &CollisionWorkspace, winner: Winner) -> PairContact {
        let r = &self.robot;
        let world =
            |l: usize, a: usize| r.proxies[a].transformed(&ws.kinematics.frames[r.frame[l]]);
        match winner {
            Winner::Contact(pair) => pair,
            Winner::Spheres { i, j, a, b } => PairContact {
                link: r.link[i],
                other: PairEnd::Link(r.link[j]),
                contact: proxy_proxy(&world(i, a), &world(j, b)),
            },
            Winner::Sphere { l, a, e } => {
                let element = &self.world.elements[e];
                PairContact {
                    link: r.link[l],
                    other: PairEnd::Object(element.object),
                    contact: proxy_shape(&world(l, a), &element.pose, &element.shape),
                }
            }
        }
    }
}
