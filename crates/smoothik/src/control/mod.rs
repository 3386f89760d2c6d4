//! Online control: the thesis's smooth method as a differential-IK
//! controller (section 7's "position online control algorithm" with
//! "other optimization tasks ... through a task priority structure").
//!
//! A [`Controller`] over a [`crate::Model`] returns one joint velocity per
//! tick, `q̇ = step(q, dt)` \[rad/s or m/s\], from priority levels of
//! [`Task`]s (frame, position, posture, manipulability, joint centring,
//! damping; any mix in one level, weighted by least squares) under
//! [`Limit`]s (joint ranges, speeds, accelerations) that are guarantees:
//! `q + q̇ dt` never leaves the range, `|q̇_i| <= v_i` (given, or the
//! model's own speeds from its URDF: [`Limit::ModelVelocity`]) and
//! `|q̇_i - q̇_i^prev| <= a_i dt`, all three on every tick (the command leaves
//! room to brake: [`viability`]); [`batch`] steps many robots at once.
//! Priorities use the thesis's continuous task priority (activation
//! matrices, the continuous inverse of eq. (31), section 5.4.2), on the
//! smoothly filtered Jacobian with selective damping by default, so that
//! the command is continuous in `q` and in the targets, also at
//! singularities and when a joint enters or leaves its limit band.
//!
//! ```
//! use smoothik::control::{Controller, ControlOptions, Limit, Task};
//! use smoothik::model::robots;
//! let wam = robots::wam();
//! let q = vec![0.3; 7];
//! let target = smoothik::kinematics::fk(&wam, &[0.5; 7]).unwrap();
//! let tasks = vec![vec![Task::frame("tool", target)], vec![Task::posture(q.clone(), 1.0)]];
//! let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
//! let mut ctl = Controller::new(&wam, tasks, &limits, ControlOptions::default()).unwrap();
//! let dq = ctl.step(&q, 0.01).unwrap();
//! assert!(dq.iter().all(|v| v.abs() <= 2.0));
//! ```

pub mod batch;
mod cartesian;
pub mod collision_limit;
pub mod collision_rows;
pub mod continuous;
pub mod controller;
pub mod frames;
pub mod limit;
pub mod metric;
pub mod nearest_point;
pub mod operator;
pub mod priority;
pub mod stack_scratch;
pub mod stack_svd;
pub mod stacked;
mod structured;
pub mod task;
pub mod viability;
pub mod workspace;

pub use batch::StepBatch;
pub use collision_limit::CollisionLimit;
pub use collision_rows::ObjectVelocity;
pub use controller::{ControlOptions, Controller};
pub use limit::{velocity_limits_from_urdf, Limit, Limits};
pub use priority::InverseOperator;
pub use task::{FrameTask, PositionTask, Target, Task};
pub use workspace::{ControlWorkspace, StepInfo};
