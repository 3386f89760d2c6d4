//! Forward kinematics, the geometric Jacobian, task spaces and errors, and the
//! redundancy criteria (thesis sections 2.1, 3.1, 3.2 and 3.3).
//!
//! Free functions over `(model, workspace, q)`, as Pinocchio's algorithms:
//! the checked entry points ([`fk()`], [`fk_frames`], [`jacobian()`]) validate
//! their input and allocate their result; the `update_*`/`compute_*`
//! functions fill a [`Workspace`] without allocating, for solver loops.

pub mod criteria;
pub mod fk;
pub mod jacobian;
pub mod task;
pub mod workspace;

pub use fk::{fk, fk_frames, update_frames};
pub use jacobian::{compute_jacobian, jacobian, jacobian_derivative};
pub use task::{Goal, TaskSpace, TaskWeights};
pub use workspace::Workspace;
