//! A bounding volume hierarchy over a scene's world elements: a binary tree
//! of axis-aligned boxes, built once per scene (median split on the
//! longest axis of the centres, up to [`LEAF`] elements per leaf), and a
//! query for the elements whose boxes come within a radius of a point.
//! Elements without a finite box (half-spaces) are kept aside and always
//! visited.

/// Most elements in a leaf.
const LEAF: usize = 4;

/// A node: its box, and either its children (`count == 0`: nodes `first`
/// and `first + 1`) or its elements (`items[first..first + count]`).
#[derive(Debug, Clone, Copy)]
struct Node {
    lo: [f64; 3],
    hi: [f64; 3],
    first: u32,
    count: u32,
}

/// The hierarchy over the elements' boxes (centre and half extents, one
/// array per coordinate as in the world layout).
#[derive(Debug, Clone, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
    /// Elements with an infinite box (half-spaces).
    unbounded: Vec<u32>,
}

impl Bvh {
    /// Builds the hierarchy over boxes `c ± h` (per coordinate arrays).
    pub(crate) fn new(c: [&[f64]; 3], h: [&[f64]; 3]) -> Bvh {
        let mut out = Bvh::default();
        let n = c[0].len();
        let finite = |e: usize| (0..3).all(|a| h[a][e].is_finite());
        out.items = (0..n as u32).filter(|&e| finite(e as usize)).collect();
        out.unbounded = (0..n as u32).filter(|&e| !finite(e as usize)).collect();
        if !out.items.is_empty() {
            out.nodes.push(Node {
                lo: [0.0; 3],
                hi: [0.0; 3],
                first: 0,
                count: 0,
            });
            out.build(0, 0, out.items.len(), c, h);
        }
        out
    }

    /// Fills node `at` over `items[start..end]` and its subtree.
    fn build(&mut self, at: usize, start: usize, end: usize, c: [&[f64]; 3], h: [&[f64]; 3]) {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let (mut clo, mut chi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for &e in &self.items[start..end] {
            for a in 0..3 {
                let (x, r) = (c[a][e as usize], h[a][e as usize]);
                lo[a] = lo[a].min(x - r);
                hi[a] = hi[a].max(x + r);
                clo[a] = clo[a].min(x);
                chi[a] = chi[a].max(x);
            }
        }
        self.nodes[at].lo = lo;
        self.nodes[at].hi = hi;
        if end - start <= LEAF {
            self.nodes[at].first = start as u32;
            self.nodes[at].count = (end - start) as u32;
            return;
        }
        let axis = (0..3)
            .max_by(|&a, &b| (chi[a] - clo[a]).total_cmp(&(chi[b] - clo[b])))
            .unwrap_or(0);
        let mid = start + (end - start) / 2;
        self.items[start..end].select_nth_unstable_by(mid - start, |&x, &y| {
            c[axis][x as usize].total_cmp(&c[axis][y as usize])
        });
        let left = self.nodes.len();
        let blank = self.nodes[at];
        self.nodes.push(blank);
        self.nodes.push(blank);
        self.nodes[at].first = left as u32;
        self.nodes[at].count = 0;
        self.build(left, start, mid, c, h);
        self.build(left + 1, mid, end, c, h);
    }

    /// Calls `visit(e, radius)` for every element whose box may come
    /// within `*radius` of `p` (every element whose box holds `p`, none
    /// when `*radius <= 0` otherwise), until `visit` returns `true` (then
    /// `query` does too). `visit` may shrink `*radius` as it goes.
    #[inline]
    pub(crate) fn query(
        &self,
        p: [f64; 3],
        radius: &mut f64,
        mut visit: impl FnMut(usize, &mut f64) -> bool,
    ) -> bool {
        for &e in &self.unbounded {
            if visit(e as usize, radius) {
                return true;
            }
        }
        if self.nodes.is_empty() {
            return false;
        }
        // Median splits keep the depth below log2(elements) + 1.
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            let mut d2 = 0.0;
            for ((&x, lo), hi) in p.iter().zip(node.lo).zip(node.hi) {
                let d = (lo - x).max(x - hi).max(0.0);
                d2 += d * d;
            }
            if d2 > 0.0 && (*radius <= 0.0 || d2 >= *radius * *radius) {
                continue;
            }
            if node.count == 0 {
                stack[top] = node.first + 1;
                stack[top + 1] = node.first;
                top += 2;
                continue;
            }
            let (first, count) = (node.first as usize, node.count as usize);
            for &e in &self.items[first..first + count] {
                if visit(e as usize, radius) {
                    return true;
                }
            }
        }
        false
    }
}
