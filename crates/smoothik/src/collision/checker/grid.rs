//! A uniform grid over a scene's world elements, for the boolean check's
//! broad phase: each cell lists the elements whose axis-aligned boxes
//! overlap it (compressed rows: one offset per cell into one item list),
//! built once per scene. A link's bounding sphere then visits only the
//! cells its own box overlaps, so the cost of a link far from everything
//! does not grow with the number of elements (a point cloud of thousands
//! of spheres, or a cluttered table). Elements without a finite box
//! (half-spaces) and elements much larger than a cell (a floor slab, a
//! wall) are kept aside and always visited.

/// Most cells in a grid (the cell size grows until the grid fits).
const MAX_CELLS: usize = 1 << 15;

/// An element whose box is longer than this many cells along some axis is
/// always visited rather than listed in every cell it covers.
const HUGE_CELLS: f64 = 8.0;

/// The grid: its lower corner, cell size and shape, and the lists.
#[derive(Debug, Clone, Default)]
pub(crate) struct Grid {
    lo: [f64; 3],
    /// One over the cell's side (1/m).
    inv: f64,
    dims: [usize; 3],
    /// Per cell `k`: its elements are `items[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
    /// Elements visited by every query (unbounded or huge).
    always: Vec<u32>,
}

impl Grid {
    /// The grid over boxes `c ± h` (per coordinate arrays) with cells of
    /// side `cell` (m, > 0), or larger where the boxes' extent needs more
    /// than [`MAX_CELLS`] cells.
    pub(crate) fn new(c: [&[f64]; 3], h: [&[f64]; 3], cell: f64) -> Grid {
        let mut out = Grid::default();
        let n = c[0].len();
        let huge = |e: usize| (0..3).any(|a| !(2.0 * h[a][e] <= HUGE_CELLS * cell));
        let listed: Vec<usize> = (0..n).filter(|&e| !huge(e)).collect();
        out.always = (0..n).filter(|&e| huge(e)).map(|e| e as u32).collect();
        if listed.is_empty() {
            return out;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for &e in &listed {
            for a in 0..3 {
                lo[a] = lo[a].min(c[a][e] - h[a][e]);
                hi[a] = hi[a].max(c[a][e] + h[a][e]);
            }
        }
        let mut side = cell;
        let dims = loop {
            let dims = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / side).floor() as usize + 1).max(1));
            if dims.iter().product::<usize>() <= MAX_CELLS {
                break dims;
            }
            side *= 1.25;
        };
        out.lo = lo;
        out.inv = 1.0 / side;
        out.dims = dims;
        let n_cells = dims.iter().product::<usize>();
        let mut count = vec![0u32; n_cells + 1];
        for &e in &listed {
            out.for_cells(e, c, h, |k| count[k + 1] += 1);
        }
        for k in 0..n_cells {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        out.items = vec![0; count[n_cells] as usize];
        let mut cells = Vec::new();
        for &e in &listed {
            cells.clear();
            out.for_cells(e, c, h, |k| cells.push(k));
            for &k in &cells {
                out.items[fill[k] as usize] = e as u32;
                fill[k] += 1;
            }
        }
        out.start = count;
        out
    }

    /// The cell range `[first, last]` along axis `a` of the interval `[x0, x1]`
    /// (m), or `None` when it misses the grid.
    #[inline]
    fn span(&self, a: usize, x0: f64, x1: f64) -> Option<(usize, usize)> {
        // Clamped at 0 before the conversion, truncation is the floor (and
        // costs one instruction where `floor` is a library call).
        let top = (self.dims[a] - 1) as f64;
        let first = ((x0 - self.lo[a]) * self.inv).max(0.0);
        let last = ((x1 - self.lo[a]) * self.inv).min(top);
        if last < 0.0 || first > top {
            return None;
        }
        // In [0, top] (a u32 since the grid has at most MAX_CELLS cells).
        Some((first as u32 as usize, last as u32 as usize))
    }

    /// Calls `visit(k)` for every cell `k` overlapped by element `e`'s box.
    fn for_cells(&self, e: usize, c: [&[f64]; 3], h: [&[f64]; 3], mut visit: impl FnMut(usize)) {
        let span = |a: usize| self.span(a, c[a][e] - h[a][e], c[a][e] + h[a][e]);
        let (Some(x), Some(y), Some(z)) = (span(0), span(1), span(2)) else {
            return;
        };
        for iz in z.0..=z.1 {
            for iy in y.0..=y.1 {
                for ix in x.0..=x.1 {
                    visit((iz * self.dims[1] + iy) * self.dims[0] + ix);
                }
            }
        }
    }

    /// Calls `visit(e)` once for every element that may come within
    /// `radius` (m, clamped at 0) of point `p`: those listed in the cells
    /// that the box `p ± radius` overlaps, and the ones always visited,
    /// until `visit` returns `true` (then `query` does too). `seen` (one
    /// entry per element) and `stamp` (a value not in `seen`) keep an
    /// element listed in several cells from being visited twice.
    #[inline]
    pub(crate) fn query(
        &self,
        p: [f64; 3],
        radius: f64,
        seen: &mut [u32],
        stamp: u32,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        for &e in &self.always {
            if visit(e as usize) {
                return true;
            }
        }
        if self.items.is_empty() {
            return false;
        }
        let r = radius.max(0.0);
        let span = |a: usize| self.span(a, p[a] - r, p[a] + r);
        let (Some(x), Some(y), Some(z)) = (span(0), span(1), span(2)) else {
            return false;
        };
        for iz in z.0..=z.1 {
            for iy in y.0..=y.1 {
                let row = (iz * self.dims[1] + iy) * self.dims[0];
                let (first, last) = (self.start[row + x.0], self.start[row + x.1 + 1]);
                for &e in &self.items[first as usize..last as usize] {
                    let e = e as usize;
                    if seen[e] == stamp {
                        continue;
                    }
                    seen[e] = stamp;
                    if visit(e) {
                        return true;
                    }
                }
            }
        }
        false
    }
}
