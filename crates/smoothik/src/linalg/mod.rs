//! Linear-algebra helpers: SVD and the inverse operators of thesis section 5
//! (pseudoinverse, damped, filtered, smooth filter, continuous inverse).
//!
//! Everything works on fixed-capacity matrices ([`Mat`]: task dimension up to
//! [`MAX_TASK`] = 6, up to [`MAX_DOF`] = 16 variables) so that the solver
//! loop runs without heap allocation. Conventions: a task matrix `J` is
//! `m x n` (task rows, joint columns); an inverse operator is `n x m`; the SVD
//! is `J = Σ_i σ_i u_i v_i^T` with `u_i` in task space and `v_i` in joint
//! space (eq. (16)).

pub mod continuous;
pub mod damped;
pub mod filtered;
pub mod mat;
pub mod pinv;
pub mod smooth_filter;
pub mod spectral;
pub mod svd;

pub use continuous::{active_columns, ActivationSubsets, ContinuousInverse};
pub use damped::{damped_gains, damped_pseudoinverse};
pub use filtered::{
    filter_damping, filtered_gains, filtered_gains_as_printed, filtered_pseudoinverse,
};
pub use mat::{InverseMatrix, Mat, TaskMatrix, MAX_DOF, MAX_TASK};
pub use pinv::{pseudoinverse, pseudoinverse_gains, pseudoinverse_of, PseudoInverse};
pub use smooth_filter::{smooth_filter, smooth_filter_gains, smooth_filtered_matrix};
pub use spectral::Gains;
pub use svd::Svd;
