//! A fixed-capacity, stack-allocated matrix for the small systems of IK.
//!
//! Task Jacobians are `m x n` with `m <= MAX_TASK` (6) and `n <= MAX_DOF`
//! (16); their inverse operators are `n x m`. [`Mat`] keeps its entries in a
//! fixed array sized for the largest case and tracks the active `rows x cols`,
//! so solver loops never allocate.

use std::ops::{Index, IndexMut};

/// Largest task dimension (rows of a task Jacobian): the 6-D pose.
pub const MAX_TASK: usize = 6;
/// Largest number of solver variables the iterative methods accept.
pub const MAX_DOF: usize = 16;

/// A row-major matrix with capacity `R x C` and active size `rows x cols`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mat<const R: usize, const C: usize> {
    rows: usize,
    cols: usize,
    data: [[f64; C]; R],
}

/// An `m x n` task-space matrix (a task Jacobian), capacity `6 x 16`.
pub type TaskMatrix = Mat<MAX_TASK, MAX_DOF>;
/// An `n x m` inverse operator (joint space from task space), capacity `16 x 6`.
pub type InverseMatrix = Mat<MAX_DOF, MAX_TASK>;

impl<const R: usize, const C: usize> Default for Mat<R, C> {
    fn default() -> Self {
        Mat {
            rows: 0,
            cols: 0,
            data: [[0.0; C]; R],
        }
    }
}

impl<const R: usize, const C: usize> Mat<R, C> {
    /// A `rows x cols` zero matrix. Panics if the size exceeds the capacity
    /// (a programming error: callers check sizes against [`MAX_TASK`] and [`MAX_DOF`]).
    pub fn zeros(rows: usize, cols: usize) -> Self {
        let mut m = Mat::default();
        m.reset(rows, cols);
        m
    }

    /// Builds a matrix from row slices (each of the same length).
    pub fn from_rows(rows: &[&[f64]]) -> Self {
        let cols = rows.first().map_or(0, |r| r.len());
        let mut m = Mat::zeros(rows.len(), cols);
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), cols, "ragged rows");
            m.data[i][..cols].copy_from_slice(row);
        }
        m
    }

    /// Resizes to `rows x cols` and zeroes the active entries.
    pub fn reset(&mut self, rows: usize, cols: usize) {
        assert!(
            rows <= R && cols <= C,
            "{rows}x{cols} exceeds capacity {R}x{C}"
        );
        self.rows = rows;
        self.cols = cols;
        for row in &mut self.data[..rows] {
            row[..cols].fill(0.0);
        }
    }

    /// Number of active rows.
    #[inline]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of active columns.
    #[inline]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Active part of row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i][..self.cols]
    }

    /// Active part of row `i`, mutable.
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let cols = self.cols;
        &mut self.data[i][..cols]
    }

    /// `out = self * x` (`x` has `cols` entries, `out` has `rows`).
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        for (o, row) in out[..self.rows].iter_mut().zip(&self.data) {
            *o = dot(&row[..self.cols], &x[..self.cols]);
        }
    }

    /// `out = self^T * x` (`x` has `rows` entries, `out` has `cols`).
    pub fn tr_mul_vec(&self, x: &[f64], out: &mut [f64]) {
        out[..self.cols].fill(0.0);
        for (row, &xi) in self.data[..self.rows].iter().zip(x) {
            axpy(xi, &row[..self.cols], &mut out[..self.cols]);
        }
    }

    /// `out = self * rhs`, sizes `rows x cols` times `cols x rhs.cols`.
    pub fn mul_into<const R2: usize, const C2: usize, const R3: usize, const C3: usize>(
        &self,
        rhs: &Mat<R2, C2>,
        out: &mut Mat<R3, C3>,
    ) {
        debug_assert_eq!(self.cols, rhs.rows);
        out.reset(self.rows, rhs.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.data[i][k];
                if a != 0.0 {
                    axpy(a, rhs.row(k), &mut out.data[i][..rhs.cols]);
                }
            }
        }
    }

    /// Writes the transpose into `out` (`cols x rows`).
    pub fn transpose_into<const R2: usize, const C2: usize>(&self, out: &mut Mat<R2, C2>) {
        out.reset(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                out.data[j][i] = self.data[i][j];
            }
        }
    }

    /// Copies the active part of `other` (same capacity) into `self`.
    pub fn copy_from(&mut self, other: &Self) {
        self.reset(other.rows, other.cols);
        for (dst, src) in self.data.iter_mut().zip(&other.data).take(other.rows) {
            dst[..other.cols].copy_from_slice(&src[..other.cols]);
        }
    }

    /// Adds `scale * other` to `self` (same active size).
    pub fn add_scaled(&mut self, scale: f64, other: &Self) {
        debug_assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        let cols = self.cols;
        for (dst, src) in self.data.iter_mut().zip(&other.data).take(self.rows) {
            axpy(scale, &src[..cols], &mut dst[..cols]);
        }
    }

    /// Multiplies column `j` by `s`.
    pub fn scale_column(&mut self, j: usize, s: f64) {
        for row in &mut self.data[..self.rows] {
            row[j] *= s;
        }
    }

    /// Euclidean norm of column `j`.
    pub fn column_norm(&self, j: usize) -> f64 {
        self.data[..self.rows]
            .iter()
            .map(|r| r[j] * r[j])
            .sum::<f64>()
            .sqrt()
    }

    /// Frobenius norm of the active part.
    pub fn norm(&self) -> f64 {
        self.data[..self.rows]
            .iter()
            .map(|r| dot(&r[..self.cols], &r[..self.cols]))
            .sum::<f64>()
            .sqrt()
    }

    /// Whether every active entry is finite.
    pub fn is_finite(&self) -> bool {
        self.data[..self.rows]
            .iter()
            .all(|r| r[..self.cols].iter().all(|v| v.is_finite()))
    }
}

impl<const R: usize, const C: usize> Index<(usize, usize)> for Mat<R, C> {
    type Output = f64;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.data[i][j]
    }
}

impl<const R: usize, const C: usize> IndexMut<(usize, usize)> for Mat<R, C> {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.data[i][j]
    }
}

/// Dot product of two equal-length slices.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `y += a * x`.
#[inline]
pub fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Euclidean norm.
#[inline]
pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Largest absolute entry (0 for an empty slice; NaN if any entry is NaN).
#[inline]
pub fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, v| {
        if v.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(v.abs())
        }
    })
}
