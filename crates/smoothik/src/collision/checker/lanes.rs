//! The checker's 4-wide rows: world boxes in blocks of nearby elements
//! and a link's spheres, [`LANES`] per row, laid out so that the compiler
//! turns the per-lane loops into 2-wide SSE2 operations (plain arrays, no
//! `unsafe`, no nightly SIMD), with one branch per row; and the lane-wise
//! `max`/`min` that compile to one instruction.

use nalgebra::{Point3, Vector3};

use crate::collision::shape::Proxy;

/// Elements per row of [`BoxBlocks`] and of the sphere rows.
pub(crate) const LANES: usize = 4;

/// [`LANES`] world elements' axis-aligned boxes: centres `c[axis][lane]`
/// and half extents `h[axis][lane]` (m).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoxLanes {
    pub c: [[f64; LANES]; 3],
    pub h: [[f64; LANES]; 3],
    /// The elements' indices (padding: `u32::MAX`).
    pub e: [u32; LANES],
}

/// A row of boxes that meets no finite box: centres at infinity, no extent.
const FAR_LANES: BoxLanes = BoxLanes {
    c: [[f64::INFINITY; LANES]; 3],
    h: [[0.0; LANES]; 3],
    e: [u32::MAX; LANES],
};

/// Most elements in a block of [`BoxBlocks`] (two rows).
const BLOCK: usize = 2 * LANES;

/// The world's boxes in blocks of at most [`BLOCK`] nearby elements
/// (median splits on the longest axis of the centres, as the hierarchy
/// of `bvh.rs`; elements with an infinite box in blocks of their own), each
/// block's rows in `rows` and a box (`lo`, `hi`, world, m) that holds its
/// elements' boxes.
#[derive(Debug, Clone, Default)]
pub(crate) struct BoxBlocks {
    pub rows: Vec<BoxLanes>,
    /// Per block: its box's corners and its rows' range.
    pub lo: Vec<[f64; 3]>,
    pub hi: Vec<[f64; 3]>,
    pub range: Vec<(u32, u32)>,
}

impl BoxBlocks {
    /// Appends to `near` the elements whose boxes meet the box `c ± h`
    /// (world, m; finite), in element order: a box meets it unless some
    /// axis separates them, `|c - c_e| - (h + h_e) > 0`. Blocks whose box
    /// `c ± h` misses are skipped whole; the rows of the others are tested
    /// 4 elements at a time (one branch per row; the compiler turns the
    /// lanes into 2-wide SSE2 operations).
    #[inline]
    pub(crate) fn meeting(&self, c: &Vector3<f64>, h: &Vector3<f64>, near: &mut Vec<u32>) {
        let (c, h) = ([c.x, c.y, c.z], [h.x, h.y, h.z]);
        let (lo, hi) = (
            [c[0] - h[0], c[1] - h[1], c[2] - h[2]],
            [c[0] + h[0], c[1] + h[1], c[2] + h[2]],
        );
        let b = self;
        for ((blo, bhi), &(r0, r1)) in b.lo.iter().zip(&b.hi).zip(&b.range) {
            // `|`, not `||`: no branch between the axes.
            let apart = (lo[0] > bhi[0])
                | (hi[0] < blo[0])
                | (lo[1] > bhi[1])
                | (hi[1] < blo[1])
                | (lo[2] > bhi[2])
                | (hi[2] < blo[2]);
            if apart {
                continue;
            }
            for row in &b.rows[r0 as usize..r1 as usize] {
                // Per lane, the largest separation over the axes (> 0: apart).
                let mut gap = [f64::NEG_INFINITY; LANES];
                for axis in 0..3 {
                    for (k, g) in gap.iter_mut().enumerate() {
                        let d = (c[axis] - row.c[axis][k]).abs() - (h[axis] + row.h[axis][k]);
                        *g = max_lane(*g, d);
                    }
                }
                // Lanes (0, 2) and (1, 3) first: the pairs the vector halves hold.
                if min_lane(min_lane(gap[0], gap[2]), min_lane(gap[1], gap[3])) > 0.0 {
                    continue;
                }
                for (k, &g) in gap.iter().enumerate() {
                    // No NaN here (finite robot box; infinite boxes and padding give +-inf).
                    if g <= 0.0 {
                        near.push(row.e[k]);
                    }
                }
            }
        }
        // Blocks are in space order: back to element order.
        near.sort_unstable();
    }

    /// Blocks over `boxes` (centre, half extents per element).
    pub(crate) fn new(boxes: &[[f64; 6]]) -> BoxBlocks {
        let finite = |e: &u32| boxes[*e as usize][3..].iter().all(|h| h.is_finite());
        let (mut bounded, unbounded): (Vec<u32>, Vec<u32>) =
            (0..boxes.len() as u32).partition(finite);
        let mut out = BoxBlocks::default();
        out.rows.reserve(2 * boxes.len().div_ceil(LANES));
        out.split(boxes, &mut bounded);
        let mut unbounded = unbounded;
        for chunk in unbounded.chunks_mut(BLOCK) {
            out.push_block(boxes, chunk);
        }
        out
    }

    /// Splits `items` at the median of the longest axis of their centres
    /// (the left part a whole number of rows) until a part fits a block.
    fn split(&mut self, boxes: &[[f64; 6]], items: &mut [u32]) {
        if items.len() <= BLOCK {
            if !items.is_empty() {
                self.push_block(boxes, items);
            }
            return;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for &e in items.iter() {
            for a in 0..3 {
                lo[a] = lo[a].min(boxes[e as usize][a]);
                hi[a] = hi[a].max(boxes[e as usize][a]);
            }
        }
        let axis = (0..3)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .unwrap_or(0);
        let mid = (items.len() / 2).div_ceil(LANES) * LANES;
        items.select_nth_unstable_by(mid, |&x, &y| {
            boxes[x as usize][axis].total_cmp(&boxes[y as usize][axis])
        });
        let (left, right) = items.split_at_mut(mid);
        self.split(boxes, left);
        self.split(boxes, right);
    }

    /// One block over `items` (at most [`BLOCK`]), its elements in order.
    fn push_block(&mut self, boxes: &[[f64; 6]], items: &mut [u32]) {
        items.sort_unstable();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let first = self.rows.len() as u32;
        for (n, &e) in items.iter().enumerate() {
            let b = &boxes[e as usize];
            if n % LANES == 0 {
                self.rows.push(FAR_LANES);
            }
            let row = self.rows.last_mut().expect("pushed above");
            for a in 0..3 {
                (row.c[a][n % LANES], row.h[a][n % LANES]) = (b[a], b[a + 3]);
                lo[a] = lo[a].min(b[a] - b[a + 3]);
                hi[a] = hi[a].max(b[a] + b[a + 3]);
            }
            row.e[n % LANES] = e;
        }
        self.lo.push(lo);
        self.hi.push(hi);
        self.range.push((first, self.rows.len() as u32));
    }
}

/// [`LANES`] spheres of one link: centres (kinematic frame, m), radii (m)
/// and their indices among the layout's proxies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SphereLanes {
    pub x: [f64; LANES],
    pub y: [f64; LANES],
    pub z: [f64; LANES],
    pub r: [f64; LANES],
    pub k: [u32; LANES],
}

/// A padding lane: a sphere at infinity, of no radius, that no finite
/// ball reaches.
const FAR_SPHERE: SphereLanes = SphereLanes {
    x: [f64::INFINITY; LANES],
    y: [f64::INFINITY; LANES],
    z: [f64::INFINITY; LANES],
    r: [0.0; LANES],
    k: [u32::MAX; LANES],
};

/// Appends the spheres `proxies[start..]` to `rows`, [`LANES`] per row
/// (the last padded), and returns their rows' range.
pub(crate) fn push_rows(
    rows: &mut Vec<SphereLanes>,
    proxies: &[Proxy],
    start: usize,
) -> (usize, usize) {
    let first = rows.len();
    for (n, k) in (start..proxies.len()).enumerate() {
        let (row, lane) = (first + n / LANES, n % LANES);
        if lane == 0 {
            rows.push(FAR_SPHERE);
        }
        let (c, _) = proxies[k].ends();
        let slot = &mut rows[row];
        (slot.x[lane], slot.y[lane], slot.z[lane]) = (c.x, c.y, c.z);
        slot.r[lane] = proxies[k].radius();
        slot.k[lane] = k as u32;
    }
    (first, rows.len())
}

/// The axis-aligned box (centre, half extents; world, m) of the spheres of
/// centres `centers` and radii `radius + grow + margin`.
#[inline(never)]
pub(crate) fn spheres_box(
    centers: &[Point3<f64>],
    radius: &[f64],
    grow: &[f64],
    margin: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for ((c, &r), &g) in centers.iter().zip(radius).zip(grow) {
        let reach = r + margin + g;
        for axis in 0..3 {
            lo[axis] = min_lane(lo[axis], c[axis] - reach);
            hi[axis] = max_lane(hi[axis], c[axis] + reach);
        }
    }
    let (lo, hi) = (Vector3::from(lo), Vector3::from(hi));
    ((lo + hi) * 0.5, (hi - lo) * 0.5)
}

/// `a > b ? a : b`, the form that compiles to one `maxpd` (no NaN here).
#[inline(always)]
fn max_lane(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `a < b ? a : b` (one `minpd`).
#[inline(always)]
fn min_lane(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}
