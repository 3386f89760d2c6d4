//! The best state a search has seen ([`Best`]), and how states rank.

use crate::linalg::MAX_DOF;

/// The best state seen: a valid one (with its distance to `q0`) beats any
/// invalid one; with collision checks, one that meets the goal within
/// limits but collides (`colliding`, ranked by its distance: the largest
/// first) beats one that does not meet it; those are ranked by squared
/// weighted error.
#[derive(Clone, Copy)]
pub(super) struct Best {
    pub q: [f64; MAX_DOF],
    pub valid: bool,
    pub colliding: bool,
    pub score: f64,
}

impl Best {
    pub fn offer(&mut self, q: &[f64], valid: bool, score: f64) {
        self.offer_ranked(q, if valid { 2 } else { 0 }, score);
    }

    /// Offers `q`, which meets the goal within limits at signed distance
    /// `distance` (padded, < 0: in collision).
    pub fn offer_colliding(&mut self, q: &[f64], distance: f64) {
        self.offer_ranked(q, 1, -distance);
    }

    pub fn rank(&self) -> u8 {
        match (self.valid, self.colliding) {
            (true, _) => 2,
            (false, true) => 1,
            (false, false) => 0,
        }
    }

    pub fn offer_ranked(&mut self, q: &[f64], rank: u8, score: f64) {
        let mine = self.rank();
        if rank > mine || (rank == mine && score < self.score) {
            self.q[..q.len()].copy_from_slice(q);
            self.valid = rank == 2;
            self.colliding = rank == 1;
            self.score = score;
        }
    }
}
