//! Shifting a previous MPC solution forward in time, for the warm start and the fallback:
//! after `shift` steps, horizon knot k takes the values of old knot k + shift and the last
//! knot is repeated (no knot past the old horizon is known). Rows shift the same way.

use ipopt::WarmStart;

use crate::mechanics::{NR, NV};

use super::nlp::{
    MpcLayout, RATE_ROWS, SLACKS, SLACK_O_MINUS, SLACK_O_PLUS, SLACK_T_MINUS, SLACK_T_PLUS,
};

/// `dst[j] = src[min(j + shift, count − 1)]` for `count` blocks of `block` values.
fn shift_blocks(src: &[f64], dst: &mut [f64], block: usize, shift: usize) {
    let count = src.len() / block;
    for (j, out) in dst.chunks_exact_mut(block).enumerate() {
        let from = (j + shift).min(count - 1);
        out.copy_from_slice(&src[block * from..block * (from + 1)]);
    }
}

/// The knots of a primal point `src` shifted by `shift` knots into `dst`; slacks zeroed
/// (the elastic row they belong to is re-centred on the new measurement).
pub fn shift_primal(src: &[f64], shift: usize, layout: MpcLayout, dst: &mut [f64]) {
    let split = NV * layout.knots;
    shift_blocks(&src[..split], &mut dst[..split], NV, shift);
    dst[split..].fill(0.0);
}

/// A whole primal-dual point shifted by `shift` knots: x, λ (knot rows and rate rows) and
/// the knots' z_L, z_U. The slacks' z_L are rebuilt from the first rate rows' shifted
/// multipliers so that their stationarity holds: ρ_σ ± λ − z_L = 0 (Ipopt's
/// ∇f + Jᵀλ − z_L + z_U = 0; σ⁺ enters the row with +1, σ⁻ with −1).
pub fn shift_primal_dual(
    src: &WarmStart,
    shift: usize,
    layout: MpcLayout,
    slack_weight: f64,
    dst: &mut WarmStart,
) {
    shift_primal(&src.x, shift, layout, &mut dst.x);
    let (knot_rows, knot_vars) = (NR * layout.knots, NV * layout.knots);
    shift_blocks(
        &src.lambda[..knot_rows],
        &mut dst.lambda[..knot_rows],
        NR,
        shift,
    );
    shift_blocks(
        &src.lambda[knot_rows..],
        &mut dst.lambda[knot_rows..],
        RATE_ROWS,
        shift,
    );
    for (from, to) in [(&src.z_l, &mut dst.z_l), (&src.z_u, &mut dst.z_u)] {
        shift_blocks(&from[..knot_vars], &mut to[..knot_vars], NV, shift);
    }
    let (lambda_o, lambda_t) = (
        dst.lambda[layout.rate_row(0, 0)],
        dst.lambda[layout.rate_row(0, 1)],
    );
    let slack_z = &mut dst.z_l[knot_vars..knot_vars + SLACKS];
    slack_z[SLACK_O_PLUS] = (slack_weight + lambda_o).max(0.0);
    slack_z[SLACK_O_MINUS] = (slack_weight - lambda_o).max(0.0);
    slack_z[SLACK_T_PLUS] = (slack_weight + lambda_t).max(0.0);
    slack_z[SLACK_T_MINUS] = (slack_weight - lambda_t).max(0.0);
    dst.z_u[knot_vars..].fill(0.0);
}

/// An all-zero primal-dual point of the layout (the buffer the shifts write into).
pub fn empty_warm_start(layout: MpcLayout) -> WarmStart {
    let (n, m) = (layout.num_variables(), layout.num_rows());
    WarmStart {
        x: vec![0.0; n],
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbered(layout: MpcLayout) -> WarmStart {
        let mut w = empty_warm_start(layout);
        for v in [&mut w.x, &mut w.lambda, &mut w.z_l, &mut w.z_u] {
            for (i, x) in v.iter_mut().enumerate() {
                *x = i as f64;
            }
        }
        w
    }

    #[test]
    fn shift_moves_knots_and_rows_and_repeats_the_last() {
        let layout = MpcLayout::elastic(4);
        let src = numbered(layout);
        let mut dst = empty_warm_start(layout);
        shift_primal_dual(&src, 1, layout, 10.0, &mut dst);
        assert_eq!(dst.x[0], NV as f64);
        assert_eq!(dst.x[NV * 3], (NV * 3) as f64, "last knot repeated");
        assert_eq!(dst.x[NV * 4..], [0.0; SLACKS]);
        assert_eq!(dst.lambda[0], NR as f64);
        let rate0 = layout.rate_row(0, 0);
        assert_eq!(dst.lambda[rate0], src.lambda[layout.rate_row(1, 0)]);
        assert_eq!(dst.lambda[rate0 + 1], src.lambda[layout.rate_row(1, 1)]);
        let last_rate = layout.rate_row(3, 1);
        assert_eq!(dst.lambda[last_rate], src.lambda[last_rate]);
        let lambda_o = dst.lambda[rate0];
        let z_slack = &dst.z_l[NV * 4..];
        assert_eq!(z_slack[SLACK_O_PLUS], 10.0 + lambda_o);
        assert_eq!(z_slack[SLACK_O_MINUS], 0.0, "clamped at 0");
        assert!(dst.z_u[NV * 4..].iter().all(|&z| z == 0.0));
    }

    #[test]
    fn shift_beyond_the_horizon_repeats_the_last_knot_everywhere() {
        let layout = MpcLayout::elastic(3);
        let src = numbered(layout);
        let mut dst = vec![f64::NAN; layout.num_variables()];
        shift_primal(&src.x, 7, layout, &mut dst);
        for k in 0..3 {
            assert_eq!(dst[NV * k..NV * (k + 1)], src.x[NV * 2..NV * 3]);
        }
    }
}
