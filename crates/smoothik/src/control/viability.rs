//! Position, velocity and acceleration bounds that hold together: the
//! braking distance of the controller's discrete time (a viability
//! constraint, Del Prete, "Joint position and velocity bounds in
//! discrete-time acceleration/torque control of robot manipulators", IEEE
//! RA-L 3(1), 2018, here for a velocity command).
//!
//! The controller's model of a tick: the command `q̇_k` is held for `dt_k`,
//! `q_{k+1} = q_k + q̇_k dt_k`, and it may change by at most `Δ_k = a dt_k`
//! from the previous one. The hardest stop from a command `v > 0` lowers it
//! by `Δ` every tick; with ticks of one length the joint then still travels
//!
//! `D(v) = dt Σ_{j >= 0, v - jΔ > 0} (v - jΔ)` ([`braking_distance`]),
//!
//! this tick included, so `q + D(q̇) <= u` is the exact condition for the
//! upper limit `u` to hold on every later tick (the largest viable set).
//! `D` is piecewise linear in `v`, equal to `v² / (2a) + v dt / 2` at the
//! multiples of `Δ` and above it in between.
//!
//! The controller keeps the slightly smaller reserve
//!
//! `C(v) = v dt + v² / (2a) <= u - q`,
//!
//! this tick's travel and then a continuous stop, because it holds for ticks
//! of any lengths: after the tick, at `q' = q + v dt`, the next tick of any
//! `dt'` may brake to `v' = v - a dt'` (or to 0), and
//! `v' dt' + v'² / (2a) = v² / (2a) - a dt'² / 2 <= u - q'`. It gives up
//! little of the exact set: its largest speed is less than `Δ / 2` below the
//! exact one, and every exactly viable command less one step fits it
//! (`C(w - Δ) <= D(w)`). A state outside the reserve but inside the exact set
//! (a previous command given at the very edge) gets the hardest braking
//! allowed, [`Interval::narrow`]'s nearest point, which is the exact stop:
//! with ticks of one length the three bounds then hold whenever they can
//! hold at all, and once inside the reserve, for ticks of any lengths.
//! Without an acceleration limit (`Δ = ∞`) the reserve is this tick's
//! travel alone: the one-tick bound `(u - q) / dt`.
//!
//! The largest command with `C(v) <= R`, `R = u - q`, is [`braking_speed`].
//! A state is viable when the intersection of the three intervals
//! (`|q̇| <= v`, `|q̇ - q̇_prev| <= Δ`, `-V(q - l) <= q̇ <= V(u - q)`) is not
//! empty: every state inside the range at rest, and every state a viable
//! command leads to. [`Interval::narrow`] resolves an empty intersection by
//! priority (the earlier interval wins; the command is its point nearest the
//! later one).
//!
//! The same speed bounds any other distance that must stay `>= 0` under a
//! bounded rate of change, e.g. a future linear row `G q̇ <= h` of a
//! collision limit: `h = V(d)` for its distance `d` and the largest change
//! `Δ` of its row's rate that the acceleration box allows.

/// A closed interval `[lo, hi]` of commands \[rad/s or m/s\], never empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end (`>= lo`).
    pub hi: f64,
}

impl Interval {
    /// `[lo, hi]` (`lo <= hi`).
    pub fn new(lo: f64, hi: f64) -> Interval {
        debug_assert!(lo <= hi, "empty interval [{lo}, {hi}]");
        Interval { lo, hi }
    }

    /// The intersection with `[lo, hi]` (`lo <= hi`); where they do not
    /// meet, `self` wins: the single point of `self` nearest `[lo, hi]`.
    /// Continuous in every end.
    pub fn narrow(self, lo: f64, hi: f64) -> Interval {
        if hi < self.lo {
            Interval::new(self.lo, self.lo)
        } else if lo > self.hi {
            Interval::new(self.hi, self.hi)
        } else {
            Interval::new(self.lo.max(lo), self.hi.min(hi))
        }
    }

    /// `x` clamped into the interval.
    pub fn clamp(self, x: f64) -> f64 {
        x.max(self.lo).min(self.hi)
    }
}

/// The largest command \[rad/s or m/s\] toward a bound `distance` away
/// \[rad or m\] whose reserve `C(v) = v dt + v² dt / (2 step)` (see the module
/// documentation) fits the distance, for a tick of `dt` \[s\] and a largest
/// change `step = a dt` of the command per tick (`inf`: no acceleration
/// limit, then `distance / dt`). A negative distance (already beyond the
/// bound) gives `distance / dt`, the command that is back on the bound
/// after one tick; an infinite one gives `inf`. Continuous and increasing
/// in the distance.
pub fn braking_speed(distance: f64, dt: f64, step: f64) -> f64 {
    if distance <= 0.0 || step == f64::INFINITY {
        return distance / dt;
    }
    if distance == f64::INFINITY {
        return f64::INFINITY;
    }
    // v = a (sqrt(dt² + 2 R / a) - dt), without the cancellation; a = step / dt.
    let root = (dt * dt + 2.0 * distance * (dt / step)).sqrt();
    let v = 2.0 * distance / (dt + root);
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// `C(v)`: the reserve [`braking_speed`] keeps for a command `v` (this
/// tick's travel `v dt` and a stop at `a = step / dt`) \[rad or m\]; 0 for
/// `v <= 0`.
pub fn braking_reserve(v: f64, dt: f64, step: f64) -> f64 {
    if v <= 0.0 {
        return 0.0;
    }
    v * dt + v * v * dt / (2.0 * step)
}

/// `D(v)`: how far a joint commanded `v` \[rad/s or m/s\] for this tick of
/// `dt` \[s\] travels before it rests, braking by `step` per tick with ticks
/// of one length (`v <= 0`: 0): the exact discrete stop of the module
/// documentation, for tests and reports.
pub fn braking_distance(v: f64, dt: f64, step: f64) -> f64 {
    if v <= 0.0 {
        return 0.0;
    }
    if step == f64::INFINITY {
        return v * dt;
    }
    let k = (v / step).ceil() - 1.0;
    dt * ((k + 1.0) * v - step * k * (k + 1.0) / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RATES: [(f64, f64); 4] = [(0.01, 1.0), (0.001, 20.0), (0.1, 0.3), (0.004, 1e4)];

    /// The stop simulated tick by tick: the distance travelled from `v`.
    fn simulated_stop(v: f64, dt: f64, step: f64) -> f64 {
        let (mut x, mut w) = (0.0, v);
        while w > 0.0 {
            x += w * dt;
            w -= step;
        }
        x
    }

    /// The largest `v` with `D(v) <= r` (the exact discrete bound), by bisection.
    fn exact_speed(r: f64, dt: f64, step: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, r / dt + step);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if braking_distance(mid, dt, step) <= r {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    #[test]
    fn the_braking_distance_is_the_simulated_stop() {
        for &(dt, a) in &RATES {
            let step = a * dt;
            for i in 0..400 {
                let v = i as f64 * 0.0137 + 1e-9;
                let d = braking_distance(v, dt, step);
                let s = simulated_stop(v, dt, step);
                assert!(
                    (d - s).abs() <= 1e-12 * (1.0 + s),
                    "{dt} {a} {v}: {d} vs {s}"
                );
            }
        }
    }

    #[test]
    fn the_braking_speed_inverts_the_reserve() {
        for &(dt, a) in &RATES {
            let step = a * dt;
            for i in 0..2000 {
                let r = i as f64 * 1.7e-3;
                let v = braking_speed(r, dt, step);
                let c = braking_reserve(v, dt, step);
                assert!(
                    (c - r).abs() <= 1e-12 * (1.0 + r),
                    "{dt} {a} {r}: C(V) = {c}"
                );
            }
        }
    }

    /// Every exactly viable speed minus one step fits the reserve, and the
    /// two largest speeds differ by less than half a step.
    #[test]
    fn the_reserve_keeps_every_exactly_viable_state() {
        for &(dt, a) in &RATES {
            let step = a * dt;
            for i in 0..500 {
                let r = (i as f64 * 0.01).powi(2);
                let exact = exact_speed(r, dt, step);
                let ours = braking_speed(r, dt, step);
                assert!(
                    ours <= exact + 1e-12 * (1.0 + exact),
                    "{dt} {a} {r}: {ours} > {exact}"
                );
                assert!(
                    exact - ours < 0.5 * step + 1e-12,
                    "{dt} {a} {r}: {exact} - {ours}"
                );
                assert!(exact - step <= ours + 1e-12 * (1.0 + exact));
            }
        }
    }

    /// Braking as hard as allowed from the largest speed, with ticks of
    /// random lengths: the bound is never crossed.
    #[test]
    fn the_reserve_holds_for_ticks_of_any_length() {
        let a = 2.0;
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let dt0 = 0.001 + 0.03 * next();
            let (mut q, u) = (0.0, 0.5 + next());
            let mut v = braking_speed(u - q, dt0, a * dt0);
            q += v * dt0;
            while v > 0.0 {
                let dt = 0.001 + 0.03 * next();
                // The controller's bound at the new state, then the hardest braking.
                let bound = braking_speed(u - q, dt, a * dt);
                assert!(v - a * dt <= bound + 1e-12, "no room to brake: {v} {bound}");
                v = (v - a * dt).max(0.0).min(bound.max(0.0));
                q += v * dt;
                assert!(q <= u + 1e-12, "crossed: {q} > {u}");
            }
        }
    }

    #[test]
    fn the_edges() {
        let (dt, step) = (0.01, 0.01);
        assert_eq!(braking_speed(0.0, dt, step), 0.0);
        assert_eq!(braking_speed(-0.5, 0.01, step), -50.0);
        assert_eq!(braking_speed(0.5, 0.01, f64::INFINITY), 50.0);
        assert_eq!(braking_speed(f64::INFINITY, 0.01, step), f64::INFINITY);
        // Continuous at 0 from both sides.
        assert!(braking_speed(1e-15, dt, step) > 0.0);
        assert!((braking_speed(1e-15, dt, step) - 1e-13).abs() < 1e-16);
        // Absurd scales give a finite, non-negative speed.
        for &(dt, step) in &[
            (1e-300, 1e-300),
            (1e300, 1e-300),
            (1e-10, 5e-324),
            (1.0, 1e300),
        ] {
            let v = braking_speed(1.0, dt, step);
            assert!(v.is_finite() && v >= 0.0, "{dt} {step}: {v}");
        }
    }

    #[test]
    fn narrowing_keeps_the_first_interval_when_they_do_not_meet() {
        let i = Interval::new(-1.0, 1.0);
        assert_eq!(i.narrow(-0.5, 2.0), Interval::new(-0.5, 1.0));
        assert_eq!(i.narrow(3.0, 4.0), Interval::new(1.0, 1.0));
        assert_eq!(i.narrow(-4.0, -3.0), Interval::new(-1.0, -1.0));
        assert_eq!(i.clamp(7.0), 1.0);
    }
}
