//! One-dimensional minimisation over the redundant parameter (thesis section
//! 4.3): sample, then refine the best sample by golden-section search.
//!
//! Costs may be `+inf` (a configuration outside the joint limits); the
//! search keeps the best finite point it has seen, so it converges to the
//! optimum inside the limits or to the edge of the feasible part.

/// Golden-section iterations: the bracket shrinks by `0.618^60 ≈ 3e-13`.
const GOLDEN_ITERATIONS: usize = 60;

/// Golden-section search of `f` on `[a, b]`, starting from the known point
/// `(x0, f0)` inside it, until the bracket is shorter than `tol`; returns
/// the best `(x, f(x))` evaluated.
pub(crate) fn golden(
    f: &mut dyn FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    (x0, f0): (f64, f64),
    tol: f64,
) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut best = (x0, f0);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_ITERATIONS {
        for (x, fx) in [(c, fc), (d, fd)] {
            if fx < best.1 {
                best = (x, fx);
            }
        }
        if b - a <= tol {
            break;
        }
        if fc.is_infinite() && fd.is_infinite() {
            // A feasible region narrower than the probes: zoom on the best point.
            a = 0.5 * (a + best.0);
            b = 0.5 * (b + best.0);
            c = b - ratio * (b - a);
            d = a + ratio * (b - a);
            (fc, fd) = (f(c), f(d));
        } else if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    best
}

/// Compass search from the known point `(x0, f0)`: tries `x ± step`, moves
/// to any improvement; when both are worse, jumps to the vertex of the
/// parabola through the three points if that improves and divides the step
/// by 8 (by 2 when a neighbour is infinite), until it is below `tol`.
/// Converges to a local minimum even where golden section cannot: a
/// feasible window narrower than the bracket beside a worse valley.
pub(crate) fn polish(
    f: &mut dyn FnMut(f64) -> f64,
    (x0, f0): (f64, f64),
    step: f64,
    tol: f64,
) -> (f64, f64) {
    let mut best = (x0, f0);
    let mut step = step;
    for _ in 0..400 {
        if step < tol {
            break;
        }
        let (x, fx) = best;
        let fl = f(x - step);
        if fl < fx {
            best = (x - step, fl);
            continue;
        }
        let fr = f(x + step);
        if fr < fx {
            best = (x + step, fr);
            continue;
        }
        let curvature = fl - 2.0 * fx + fr;
        if fl.is_finite() && fr.is_finite() && curvature > 0.0 {
            let v = x + 0.5 * step * (fl - fr) / curvature;
            let fv = f(v);
            if fv < fx {
                best = (v, fv);
            }
            step *= 0.125;
        } else {
            step *= 0.5;
        }
    }
    best
}

/// Minimises `f` over `[lo, hi]`: `n >= 2` samples including both ends, then
/// [`golden`] between the neighbours of the best sample and [`polish`]. Returns `None` when
/// every sample is `+inf`.
pub(crate) fn minimise_interval(
    f: &mut dyn FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, f64)> {
    let n = n.max(2);
    if hi <= lo {
        let v = f(lo);
        return v.is_finite().then_some((lo, v));
    }
    let h = (hi - lo) / (n - 1) as f64;
    let mut best: Option<(usize, f64)> = None;
    for i in 0..n {
        let v = f(lo + i as f64 * h);
        if v.is_finite() && best.map_or(true, |(_, b)| v < b) {
            best = Some((i, v));
        }
    }
    let (i, v) = best?;
    let x = lo + i as f64 * h;
    let tol = 1e-12 * (1.0 + hi.abs().max(lo.abs()));
    let found = golden(f, (x - h).max(lo), (x + h).min(hi), (x, v), tol);
    let mut bounded = |t: f64| {
        if t < lo || t > hi {
            f64::INFINITY
        } else {
            f(t)
        }
    };
    Some(polish(&mut bounded, found, 0.25 * h, tol))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_smooth_minimum_and_a_constrained_edge() {
        let mut f = |x: f64| (x - 0.3).powi(2);
        let (x, _) = minimise_interval(&mut f, -1.0, 1.0, 7).unwrap();
        assert!((x - 0.3).abs() < 1e-6);
        // Infeasible beyond 0.1: the optimum is the edge.
        let mut g = |x: f64| {
            if x > 0.1 {
                f64::INFINITY
            } else {
                (x - 0.3).powi(2)
            }
        };
        let (x, _) = minimise_interval(&mut g, -1.0, 1.0, 7).unwrap();
        assert!((x - 0.1).abs() < 1e-9 && x <= 0.1);
        let mut never = |_: f64| f64::INFINITY;
        assert!(minimise_interval(&mut never, 0.0, 1.0, 5).is_none());
    }
}
