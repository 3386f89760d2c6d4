//! The common stacked level in closed form: Cartesian rows `C` (at most 6)
//! and the joint-space tasks' identity rows `s I`, first in priority
//! (`P = I`), with a smooth operator. The same eq. (33) as
//! [`super::stacked`], without decomposing the tall stack:
//!
//! for each term `Q` of the continuous inverse (eq. (31)), with
//! `C_Q = Σ_i σ_i u_i v_iᵀ` (a `≤ 6`-row SVD), the stack `A_Q = [C_Q; s I]`
//! has `Aᵀ A = C_Qᵀ C_Q + s² I`: singular values `σ_A,i = sqrt(σ_i² + s²)`
//! along `v_i`, left vectors `[σ_i u_i; s v_i] / σ_A,i`, and `s` along the
//! null space `N` of `C_Q` (left vectors `[0; v]`). So, with `g = 1/h` the
//! smooth filter's gain,
//!
//! - `K_c = Σ_i g(σ_A,i) (σ_i / σ_A,i) v_i u_iᵀ` (the Cartesian columns,
//!   whose triplets the selective damping uses directly),
//! - `K_j e_j = Σ_i g(σ_A,i) (s / σ_A,i) (v_i·e_j) v_i + g(s) N Nᵀ e_j`,
//! - `R = I_Q` (`A_Q` has full column rank), so `Σ_Q w_Q R_Q = D`.

use crate::linalg::{active_columns, smooth_filter, ActivationSubsets, MAX_DOF, MAX_TASK};
use crate::methods::base::{column_norms, decompose_operator};
use crate::methods::sdls::selectively_damped_sum;

use super::operator::InverseOperator;
use super::workspace::ControlWorkspace;

/// Whether [`structured_step`] applies: a smooth operator, `P = I`, at most
/// 6 Cartesian rows and joint rows of scale `s > 0`.
pub(super) fn applies(ws: &ControlWorkspace, op: &InverseOperator, mc: usize, s: f64) -> bool {
    let smooth = matches!(
        op,
        InverseOperator::Smooth { .. } | InverseOperator::SmoothFilter { .. }
    );
    smooth && ws.p_identity && mc <= MAX_TASK && s > 0.0
}

/// Eq. (33) for the stack in `ws.stack` (`mc` Cartesian rows, then `n`
/// identity rows of scale `s`): updates `Δq`, sets `P = I - D`.
pub(super) fn structured_step(
    ws: &mut ControlWorkspace,
    op: &InverseOperator,
    gamma: f64,
    (mc, s): (usize, f64),
    n: usize,
) {
    let (nu, sigma0, selective) = match *op {
        InverseOperator::Smooth { nu, sigma0 } => (nu, sigma0, true),
        InverseOperator::SmoothFilter { nu, sigma0 } => (nu, sigma0, false),
        _ => return,
    };
    let gain = |x: f64| 1.0 / smooth_filter(x, nu, sigma0);
    let mut free = [0.0; MAX_DOF];
    for (f, &h) in free[..n].iter_mut().zip(&ws.h[..n]) {
        *f = 1.0 - h;
    }
    let subsets = ActivationSubsets::new(&free[..n]);
    let whole = subsets.whole();
    ws.k.reset(n, mc);
    let mut joint = [0.0; MAX_DOF];
    let mut record = ws.info.sigma_min.is_nan();
    for (weight, active) in subsets {
        let sigma_min = add_term(ws, &active[..n], weight, (mc, s), &gain, &mut joint);
        if record {
            ws.info.sigma_min = sigma_min;
            record = false;
        }
    }
    let mut step = [0.0; MAX_DOF];
    let e_c = &ws.stack.err[..mc];
    if selective {
        let mut rho = [0.0; MAX_DOF];
        ws.projected.reset(mc, n);
        for j in 0..mc {
            ws.projected
                .row_mut(j)
                .copy_from_slice(&ws.stack.jac[j][..n]);
        }
        column_norms(&ws.projected, &mut rho);
        let mut kappa = [0.0; MAX_TASK];
        let svd = if whole {
            // One term over every joint: K_c's triplets are C's (in ws.svd2).
            for (i, k) in kappa[..mc].iter_mut().enumerate() {
                let x = ws.svd2.singular_values()[i];
                let a = (x * x + s * s).sqrt();
                *k = gain(a) * x / a;
            }
            &ws.svd2
        } else {
            decompose_operator(&ws.k, &mut ws.transposed, &mut ws.svd2);
            let tol = ws.svd2.rank_tolerance();
            for (k, &x) in kappa.iter_mut().zip(ws.svd2.singular_values()) {
                *k = if x > tol { x } else { 0.0 };
            }
            &ws.svd2
        };
        selectively_damped_sum(svd, &kappa[..mc], &rho[..n], e_c, gamma, &mut ws.step);
        step[..n].copy_from_slice(&ws.step.dq[..n]);
    } else {
        ws.k.mul_vec(e_c, &mut step[..n]);
    }
    // Δq += K e - R Δq with R = D; then P = I - D.
    for i in 0..n {
        ws.dq[i] += step[i] + joint[i] - free[i] * ws.dq[i];
    }
    ws.p.reset(n, n);
    for (i, f) in free[..n].iter().enumerate() {
        ws.p[(i, i)] = 1.0 - f;
    }
    ws.p_identity = false;
}

/// One term over the joints marked `active`, weight `w`: adds to `K_c`
/// (`ws.k`) and to the joint rows' step `joint`; returns the term's
/// smallest singular value of `A_Q` (NaN for an empty `Q`).
fn add_term(
    ws: &mut ControlWorkspace,
    active: &[bool],
    w: f64,
    (mc, s): (usize, f64),
    gain: &dyn Fn(f64) -> f64,
    joint: &mut [f64; MAX_DOF],
) -> f64 {
    let (cols, q) = active_columns(active);
    if q == 0 {
        return f64::NAN;
    }
    ws.filtered.reset(mc, q);
    for j in 0..mc {
        for (a, &c) in cols[..q].iter().enumerate() {
            ws.filtered[(j, a)] = ws.stack.jac[j][c];
        }
    }
    ws.svd2.compute(&ws.filtered);
    // e_j on Q, and its part along the null space of C_Q.
    let mut ej = [0.0; MAX_DOF];
    for (a, &c) in cols[..q].iter().enumerate() {
        ej[a] = ws.stack.err[mc + c];
    }
    let mut null = ej;
    let mut smallest = s;
    let mut spanned = 0;
    let mut add = [0.0; MAX_DOF];
    for i in 0..mc {
        let v = ws.svd2.v(i);
        if v.iter().all(|&x| x == 0.0) {
            continue;
        }
        spanned += 1;
        let x = ws.svd2.singular_values()[i];
        let a = (x * x + s * s).sqrt();
        smallest = smallest.min(a);
        let g = gain(a);
        let u = ws.svd2.u(i);
        let kc = w * g * x / a;
        for (b, &c) in cols[..q].iter().enumerate() {
            for (j, &uj) in u.iter().enumerate() {
                ws.k[(c, j)] += kc * v[b] * uj;
            }
        }
        let vj: f64 = v.iter().zip(&ej[..q]).map(|(p, r)| p * r).sum();
        for b in 0..q {
            add[b] += w * g * (s / a) * vj * v[b];
            null[b] -= vj * v[b];
        }
    }
    if spanned == q {
        // C_Q spans every direction: no null space (σ_A > s throughout).
        null[..q].fill(0.0);
    } else {
        smallest = smallest.min(s);
    }
    let gs = w * gain(s);
    for (b, &c) in cols[..q].iter().enumerate() {
        joint[c] += add[b] + gs * null[b];
    }
    smallest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::stacked::{stacked_step, StackState};
    use crate::model::robots;

    /// The closed form agrees with the general stack (an SVD of the tall
    /// `[C; s I]`), with joints in transition and blocked, for both smooth operators.
    #[test]
    fn agrees_with_the_general_stack() {
        let model = robots::wam();
        let n = model.dof();
        for (mc, hs) in [
            (6, [0.0; 7]),
            (6, [0.0, 0.3, 0.0, 1.0, 0.0, 0.7, 0.0]),
            (3, [0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]),
        ] {
            for op in [
                InverseOperator::default(),
                InverseOperator::SmoothFilter {
                    nu: 10.0,
                    sigma0: 0.005,
                },
            ] {
                let mut ws = ControlWorkspace::new(&model);
                ws.stack.ensure(mc + n);
                let s = 0.3;
                for j in 0..mc {
                    for c in 0..n {
                        ws.stack.jac[j][c] = ((j * 7 + c * 3) as f64 * 0.37).sin();
                    }
                    ws.stack.err[j] = 0.01 * (j as f64 - 2.0);
                }
                for i in 0..n {
                    let mut row = [0.0; MAX_DOF];
                    row[i] = s;
                    ws.stack.jac[mc + i] = row;
                    ws.stack.err[mc + i] = s * 0.002 * (i as f64 - 3.0);
                    ws.dq[i] = 0.001 * i as f64;
                    ws.h[i] = hs[i];
                }
                ws.p_identity = true;
                let mut general = ws.clone();
                structured_step(&mut ws, &op, 0.05, (mc, s), n);
                let free: Vec<f64> = general.h[..n].iter().map(|h| 1.0 - h).collect();
                let state = StackState {
                    dq: &mut general.dq,
                    p: &mut general.p,
                    p_identity: &mut general.p_identity,
                    free: &free,
                };
                stacked_step(&mut general.stack, state, &op, 0.05, (mc + n, mc));
                for i in 0..n {
                    assert!(
                        (ws.dq[i] - general.dq[i]).abs() < 1e-12,
                        "{mc} {hs:?} dq[{i}]"
                    );
                    for c in 0..n {
                        assert!(
                            (ws.p[(i, c)] - general.p[(i, c)]).abs() < 1e-9,
                            "P({i},{c})"
                        );
                    }
                }
            }
        }
    }
}
