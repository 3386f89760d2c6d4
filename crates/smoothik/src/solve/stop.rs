//! Stop rules of the loop besides convergence and the iteration limit:
//! no progress over a window of iterations.

/// Relative improvement of the best error that counts as progress.
const PROGRESS: f64 = 1e-9;

/// Detects a stall: the error norm has not improved on its best value by a
/// relative 1e-9 for `window` iterations (never, if `window` is 0).
#[derive(Debug, Clone, Copy)]
pub struct StallDetector {
    window: usize,
    best: f64,
    best_at: usize,
}

impl StallDetector {
    /// A detector over `window` iterations.
    pub fn new(window: usize) -> StallDetector {
        StallDetector {
            window,
            best: f64::INFINITY,
            best_at: 0,
        }
    }

    /// Records the error at iteration `k`; returns whether the solve stalled.
    pub fn stalled(&mut self, k: usize, error: f64) -> bool {
        if error < self.best * (1.0 - PROGRESS) {
            self.best = error;
            self.best_at = k;
        }
        self.window > 0 && k - self.best_at >= self.window
    }
}
