//! Rows E1-E7, I1-I6, G1 of one knot with their sparse Jacobian and Lagrangian Hessian
//! (MODEL.md §2.5-2.7, §2.10, Appendix B). Everything here runs inside solver callbacks:
//! no heap allocation, trigonometry evaluated once per call (once per iterate with a
//! [`KnotTrig`]).

use std::f64::consts::FRAC_1_SQRT_2;

use super::rows::{hessian_position, jac_full_position, JAC_FULL};
use super::*;
use crate::params::ModelParams;

/// Position of E6's f_n entry (value s_x) in the full pattern; dropped when s_x == 0.
const JAC_E6_FN: usize = jac_full_position(ROW_E6, F_N);

/// Writes Jacobian values by (row, var) name into a full-pattern array; each position is
/// resolved at compile time, so an entry the row does not declare is a build error.
macro_rules! put_jacobian {
    ($out:ident, $row:ident: $($var:ident => $value:expr),+ $(,)?) => {
        $($out[{ const K: usize = jac_full_position($row, $var); K }] = $value;)+
    };
}

/// Writes Hessian values by (i, j) name into [`HESSIAN_STRUCTURE`] order, positions resolved
/// at compile time.
macro_rules! put_hessian {
    ($out:ident, $(($i:ident, $j:ident) => $value:expr),+ $(,)?) => {
        $($out[{ const K: usize = hessian_position($i, $j); K }] = $value;)+
    };
}

/// Precomputed constants and the static sparsity of one knot. Build once per parameter set;
/// the evaluation methods take the knot's [`NV`] variables in the order of `TH_O`..`U_Y`.
#[derive(Clone, Debug)]
pub struct KnotModel {
    width_m: f64,
    height_m: f64,
    object_com_m: [f64; 2],
    object_weight_n: f64,
    tool_weight_n: f64,
    tool_grasp_m: [f64; 2],
    /// v = t − s: tool COM relative to the grasp centre, in Σ_T.
    grasp_to_com_m: [f64; 2],
    /// θ_S + γ_T, the constant of E7.
    grasp_offset_rad: f64,
    floor_mu: f64,
    tool_mu: f64,
    vertex_rho: f64,
    /// E6's f_n entry is kept unless s_x is exactly zero.
    keep_e6_fn: bool,
    jac_structure: Vec<(usize, usize)>,
}

/// Quantities shared by rows, Jacobian and Hessian at one state.
struct Eval {
    c_o: f64,
    s_o: f64,
    c_t: f64,
    s_t: f64,
    c_g: f64,
    s_g: f64,
    /// cos, sin of ε = δ − 3π/4 (vertex frame).
    c_e: f64,
    s_e: f64,
    /// Moment arms a(δ), b(δ) of f_t, f_n about A.
    arm_a: f64,
    arm_b: f64,
    /// Tool force at B in Σ_V.
    fv_x: f64,
    fv_y: f64,
    /// World tool force on the object F_B = R(θ_T)(f_t, f_n).
    fb_x: f64,
    fb_y: f64,
    /// World gripper force on the tool F_G = R(θ_G)(u_x, u_y).
    fg_x: f64,
    fg_y: f64,
    f_t: f64,
    f_n: f64,
}

/// sin and cos of one knot's angles θ_O, θ_T, θ_G, kept with the angles' bits: Ipopt
/// evaluates g, its Jacobian and the Hessian at the same iterate, and a chain that keeps one
/// per knot ([`KnotModel::chain_rows`]) computes the trigonometry once for the three. The
/// values are those of a fresh `sin_cos`, bit for bit.
#[derive(Clone, Copy, Debug, Default)]
pub struct KnotTrig {
    angles: Option<[u64; 3]>,
    sin_cos: [(f64, f64); 3],
}

impl KnotTrig {
    fn at(&mut self, z: &[f64]) -> [(f64, f64); 3] {
        let angles = [z[TH_O].to_bits(), z[TH_T].to_bits(), z[TH_G].to_bits()];
        if self.angles != Some(angles) {
            self.sin_cos = [z[TH_O].sin_cos(), z[TH_T].sin_cos(), z[TH_G].sin_cos()];
            self.angles = Some(angles);
        }
        self.sin_cos
    }
}

impl KnotModel {
    /// Precomputes the constants of `p`. The sparsity drops E6's f_n entry iff s_x == 0 exactly.
    pub fn new(p: &ModelParams) -> Self {
        Self::build(p, p.tool_grasp_m[0] != 0.0)
    }

    /// As [`Self::new`], but E6's f_n entry is always in the pattern: for a problem whose
    /// s_x changes between solves (the MPC's contact offset along the tip face moves S
    /// relative to B), so the sparsity stays the same whatever the offset.
    pub fn with_full_pattern(p: &ModelParams) -> Self {
        Self::build(p, true)
    }

    fn build(p: &ModelParams, keep_e6_fn: bool) -> Self {
        let [s_x, s_y] = p.tool_grasp_m;
        let [t_x, t_y] = p.tool_com_m;
        let jac_structure = JAC_FULL
            .iter()
            .enumerate()
            .filter(|&(k, _)| keep_e6_fn || k != JAC_E6_FN)
            .map(|(_, &rv)| rv)
            .collect();
        Self {
            width_m: p.object_width_m,
            height_m: p.object_height_m,
            object_com_m: p.object_com_m,
            object_weight_n: p.object_mass_kg * p.gravity_mps2,
            tool_weight_n: p.tool_mass_kg * p.gravity_mps2,
            tool_grasp_m: [s_x, s_y],
            grasp_to_com_m: [t_x - s_x, t_y - s_y],
            grasp_offset_rad: p.theta_s_rad + p.tool_gamma_rad,
            floor_mu: p.floor_mu,
            tool_mu: p.tool_mu,
            vertex_rho: p.vertex_rho,
            keep_e6_fn,
            jac_structure,
        }
    }

    /// Structural Jacobian entries (row, var), sorted by row then var.
    pub fn jacobian_structure(&self) -> &[(usize, usize)] {
        &self.jac_structure
    }

    /// Lower-triangle Hessian entries (i, j), i >= j.
    pub fn hessian_structure(&self) -> &[(usize, usize)] {
        &HESSIAN_STRUCTURE
    }

    /// Position of Jacobian entry (row, var) in [`Self::jacobian_structure`].
    pub fn jacobian_index(&self, row: usize, var: usize) -> Option<usize> {
        self.jac_structure.binary_search(&(row, var)).ok()
    }

    /// Position of Hessian entry (i, j), in either order, in [`Self::hessian_structure`].
    pub fn hessian_index(&self, i: usize, j: usize) -> Option<usize> {
        let key = (i.max(j), i.min(j));
        HESSIAN_STRUCTURE.iter().position(|&e| e == key)
    }

    /// Row bounds from each row's declared [`RowBound`]: equalities [0, 0]; E6 [−m, m] with
    /// m = `moment_max_nm` (§2.13); I1-I6 [−∞, 0]; G1 [π/2 + κ, π − κ].
    pub fn row_bounds(&self, kappa_rad: f64, moment_max_nm: f64) -> ([f64; NR], [f64; NR]) {
        let mut lower = [0.0; NR];
        let mut upper = [0.0; NR];
        for (r, row) in ROWS.iter().enumerate() {
            (lower[r], upper[r]) = row.bound.interval(kappa_rad, moment_max_nm);
        }
        (lower, upper)
    }

    fn eval(&self, z: &[f64], trig: &mut KnotTrig) -> Eval {
        let [(s_o, c_o), (s_t, c_t), (s_g, c_g)] = trig.at(z);
        // δ = θ_T − θ_O and ε = δ − 3π/4 by angle-difference identities (no extra sin_cos).
        let c_d = c_t * c_o + s_t * s_o;
        let s_d = s_t * c_o - c_t * s_o;
        let c_e = (s_d - c_d) * FRAC_1_SQRT_2;
        let s_e = -(s_d + c_d) * FRAC_1_SQRT_2;
        let (w, h) = (self.width_m, self.height_m);
        let (f_t, f_n, u_x, u_y) = (z[F_T], z[F_N], z[U_X], z[U_Y]);
        Eval {
            c_o,
            s_o,
            c_t,
            s_t,
            c_g,
            s_g,
            c_e,
            s_e,
            arm_a: w * s_d - h * c_d,
            arm_b: w * c_d + h * s_d,
            fv_x: c_e * f_t - s_e * f_n,
            fv_y: s_e * f_t + c_e * f_n,
            fb_x: c_t * f_t - s_t * f_n,
            fb_y: s_t * f_t + c_t * f_n,
            fg_x: c_g * u_x - s_g * u_y,
            fg_y: s_g * u_x + c_g * u_y,
            f_t,
            f_n,
        }
    }

    /// Gravity moment term γ(θ_O) = m_O g (c_x cθ_O − c_y sθ_O) of E3.
    fn object_gravity_moment(&self, e: &Eval) -> f64 {
        let [c_x, c_y] = self.object_com_m;
        self.object_weight_n * (c_x * e.c_o - c_y * e.s_o)
    }

    /// Row values g(z) of knot `z` (length ≥ [`NV`]) into `out` (length ≥ [`NR`]):
    /// equalities are 0 at a solution, I1-I6 ≤ 0, G1 = δ. Panics on shorter slices.
    pub fn rows(&self, z: &[f64], out: &mut [f64]) {
        self.rows_with(z, &mut KnotTrig::default(), out);
    }

    /// [`Self::rows`] with the knot's remembered trigonometry.
    pub fn rows_with(&self, z: &[f64], trig: &mut KnotTrig, out: &mut [f64]) {
        debug_assert!(z.len() >= NV && out.len() >= NR);
        let e = self.eval(z, trig);
        let (f_t, f_n, fb_x, fb_y) = (e.f_t, e.f_n, e.fb_x, e.fb_y);
        let [s_x, s_y] = self.tool_grasp_m;
        let [v_x, v_y] = self.grasp_to_com_m;
        let rho = self.vertex_rho;
        out[ROW_E1] = z[F_AX] + fb_x;
        out[ROW_E2] = z[F_AY] + fb_y - self.object_weight_n;
        out[ROW_E3] = f_t * e.arm_a + f_n * e.arm_b - self.object_gravity_moment(&e);
        out[ROW_E4] = e.fg_x - fb_x;
        out[ROW_E5] = e.fg_y - fb_y - self.tool_weight_n;
        out[ROW_E6] = s_x * f_n - s_y * f_t - self.tool_weight_n * (e.c_t * v_x - e.s_t * v_y);
        out[ROW_E7] = z[TH_T] - z[TH_G] - self.grasp_offset_rad;
        out[ROW_I1] = z[F_AX] - self.floor_mu * z[F_AY];
        out[ROW_I2] = -z[F_AX] - self.floor_mu * z[F_AY];
        out[ROW_I3] = f_t - self.tool_mu * f_n;
        out[ROW_I4] = -f_t - self.tool_mu * f_n;
        out[ROW_I5] = e.fv_x - rho * e.fv_y;
        out[ROW_I6] = -e.fv_x - rho * e.fv_y;
        out[ROW_G1] = z[TH_T] - z[TH_O];
    }

    /// Jacobian values in [`Self::jacobian_structure`] order; `out.len()` must equal its length.
    pub fn jacobian_values(&self, z: &[f64], out: &mut [f64]) {
        self.jacobian_values_with(z, &mut KnotTrig::default(), out);
    }

    /// [`Self::jacobian_values`] with the knot's remembered trigonometry.
    pub fn jacobian_values_with(&self, z: &[f64], trig: &mut KnotTrig, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.jac_structure.len());
        let full = self.jacobian_full(z, trig);
        let kept = full
            .iter()
            .enumerate()
            .filter(|&(k, _)| self.keep_e6_fn || k != JAC_E6_FN);
        for (slot, (_, &value)) in out.iter_mut().zip(kept) {
            *slot = value;
        }
    }

    /// All partials in [`JAC_FULL`] order (Appendix B).
    fn jacobian_full(&self, z: &[f64], trig: &mut KnotTrig) -> [f64; NNZ_JAC_MAX] {
        let e = self.eval(z, trig);
        let (c_t, s_t, c_g, s_g, c_e, s_e) = (e.c_t, e.s_t, e.c_g, e.s_g, e.c_e, e.s_e);
        let (f_t, f_n) = (e.f_t, e.f_n);
        let [c_x, c_y] = self.object_com_m;
        let [s_x, s_y] = self.tool_grasp_m;
        let [v_x, v_y] = self.grasp_to_com_m;
        let (mu_a, mu_b, rho) = (self.floor_mu, self.tool_mu, self.vertex_rho);
        // ∂F_B/∂θ_T = (−F_B,y, F_B,x); ∂F_G/∂θ_G = (−F_G,y, F_G,x).
        let (fb_x, fb_y, fg_x, fg_y) = (e.fb_x, e.fb_y, e.fg_x, e.fg_y);
        let e3_t = f_t * e.arm_b - f_n * e.arm_a;
        let e3_o = -e3_t + self.object_weight_n * (c_x * e.s_o + c_y * e.c_o);
        let i5_t = -e.fv_y - rho * e.fv_x;
        let i6_t = e.fv_y - rho * e.fv_x;
        // Every declared entry is written below; one left out would stay 0 and fail the
        // pattern test ("extra J").
        let mut j = [0.0; NNZ_JAC_MAX];
        put_jacobian!(j, ROW_E1: TH_T => -fb_y, F_AX => 1.0, F_T => c_t, F_N => -s_t);
        put_jacobian!(j, ROW_E2: TH_T => fb_x, F_AY => 1.0, F_T => s_t, F_N => c_t);
        put_jacobian!(j, ROW_E3: TH_O => e3_o, TH_T => e3_t, F_T => e.arm_a, F_N => e.arm_b);
        put_jacobian!(j, ROW_E4:
            TH_T => fb_y, TH_G => -fg_y, F_T => -c_t, F_N => s_t, U_X => c_g, U_Y => -s_g);
        put_jacobian!(j, ROW_E5:
            TH_T => -fb_x, TH_G => fg_x, F_T => -s_t, F_N => -c_t, U_X => s_g, U_Y => c_g);
        put_jacobian!(j, ROW_E6:
            TH_T => self.tool_weight_n * (s_t * v_x + c_t * v_y), F_T => -s_y, F_N => s_x);
        put_jacobian!(j, ROW_E7: TH_T => 1.0, TH_G => -1.0);
        put_jacobian!(j, ROW_I1: F_AX => 1.0, F_AY => -mu_a);
        put_jacobian!(j, ROW_I2: F_AX => -1.0, F_AY => -mu_a);
        put_jacobian!(j, ROW_I3: F_T => 1.0, F_N => -mu_b);
        put_jacobian!(j, ROW_I4: F_T => -1.0, F_N => -mu_b);
        put_jacobian!(j, ROW_I5:
            TH_O => -i5_t, TH_T => i5_t, F_T => c_e - rho * s_e, F_N => -s_e - rho * c_e);
        put_jacobian!(j, ROW_I6:
            TH_O => -i6_t, TH_T => i6_t, F_T => -c_e - rho * s_e, F_N => s_e - rho * c_e);
        put_jacobian!(j, ROW_G1: TH_O => -1.0, TH_T => 1.0);
        j
    }

    /// Σ_i λ_i ∇² row_i in [`HESSIAN_STRUCTURE`] order; overwrites `out` (u diagonal gets 0).
    /// `lambda` has one multiplier per row ([`NR`]); `out` has [`NNZ_HESS`] slots.
    pub fn hessian_values(&self, z: &[f64], lambda: &[f64], out: &mut [f64]) {
        self.hessian_values_with(z, &mut KnotTrig::default(), lambda, out);
    }

    /// [`Self::hessian_values`] with the knot's remembered trigonometry.
    pub fn hessian_values_with(
        &self,
        z: &[f64],
        trig: &mut KnotTrig,
        lambda: &[f64],
        out: &mut [f64],
    ) {
        debug_assert!(z.len() >= NV && lambda.len() >= NR && out.len() >= NNZ_HESS);
        let e = self.eval(z, trig);
        let (c_t, s_t, c_g, s_g, c_e, s_e) = (e.c_t, e.s_t, e.c_g, e.s_g, e.c_e, e.s_e);
        let (f_t, f_n) = (e.f_t, e.f_n);
        let [v_x, v_y] = self.grasp_to_com_m;
        let rho = self.vertex_rho;
        let l = |row: usize| lambda[row];
        let (fb_x, fb_y, fg_x, fg_y) = (e.fb_x, e.fb_y, e.fg_x, e.fg_y);
        let i5 = e.fv_x - rho * e.fv_y;
        let i6 = -e.fv_x - rho * e.fv_y;
        // E3's force-moment term and the vertex-cone terms depend on δ only, so their
        // (θ_O,θ_O), (θ_T,θ_O), (θ_T,θ_T) blocks share one value up to sign.
        let moment_dd = -(f_t * e.arm_a + f_n * e.arm_b);
        let delta_dd = l(ROW_E3) * moment_dd - l(ROW_I5) * i5 - l(ROW_I6) * i6;
        // E1/E4 and E2/E5 see F_B with opposite signs.
        let l_bx = l(ROW_E1) - l(ROW_E4);
        let l_by = l(ROW_E2) - l(ROW_E5);
        let e6_tt = self.tool_weight_n * (c_t * v_x - s_t * v_y);
        // ∂²/∂θ_T∂f of the δ-dependent rows (E3, I5, I6); the θ_O partner is its negative.
        let ft_delta =
            l(ROW_E3) * e.arm_b + l(ROW_I5) * (-s_e - rho * c_e) + l(ROW_I6) * (s_e - rho * c_e);
        let fn_delta =
            -l(ROW_E3) * e.arm_a + l(ROW_I5) * (-c_e + rho * s_e) + l(ROW_I6) * (c_e + rho * s_e);
        // The cost-only entries ((u_x, u_x), (u_y, u_y)) stay 0.
        let out = &mut out[..NNZ_HESS];
        out.fill(0.0);
        put_hessian!(out,
            (TH_O, TH_O) => delta_dd + l(ROW_E3) * self.object_gravity_moment(&e),
            (TH_T, TH_O) => -delta_dd,
            (TH_T, TH_T) => delta_dd - l_bx * fb_x - l_by * fb_y + l(ROW_E6) * e6_tt,
            (TH_G, TH_G) => -l(ROW_E4) * fg_x - l(ROW_E5) * fg_y,
            (F_T, TH_O) => -ft_delta,
            (F_T, TH_T) => ft_delta - l_bx * s_t + l_by * c_t,
            (F_N, TH_O) => -fn_delta,
            (F_N, TH_T) => fn_delta - l_bx * c_t - l_by * s_t,
            (U_X, TH_G) => -l(ROW_E4) * s_g + l(ROW_E5) * c_g,
            (U_Y, TH_G) => -l(ROW_E4) * c_g - l(ROW_E5) * s_g,
        );
    }
}

#[cfg(test)]
// Dense (row, var) loops read like the math they check.
#[allow(clippy::needless_range_loop)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::super::testing::{all_scenarios, random_state, Rng};
    use super::*;

    const STEP: f64 = 1e-6;
    const STATES_PER_SCENARIO: usize = 200;

    fn rows_vec(m: &KnotModel, z: &[f64]) -> [f64; NR] {
        let mut g = [0.0; NR];
        m.rows(z, &mut g);
        g
    }

    fn dense_jacobian(m: &KnotModel, z: &[f64]) -> [[f64; NV]; NR] {
        let mut vals = vec![0.0; m.jacobian_structure().len()];
        m.jacobian_values(z, &mut vals);
        let mut jac = [[0.0; NV]; NR];
        for (&(r, v), &x) in m.jacobian_structure().iter().zip(&vals) {
            jac[r][v] = x;
        }
        jac
    }

    fn fd_jacobian(m: &KnotModel, z: &[f64]) -> [[f64; NV]; NR] {
        let mut jac = [[0.0; NV]; NR];
        for v in 0..NV {
            let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
            zp[v] += STEP;
            zm[v] -= STEP;
            let (gp, gm) = (rows_vec(m, &zp), rows_vec(m, &zm));
            for r in 0..NR {
                jac[r][v] = (gp[r] - gm[r]) / (2.0 * STEP);
            }
        }
        jac
    }

    fn dense_hessian_of_row(m: &KnotModel, z: &[f64], row: usize) -> [[f64; NV]; NV] {
        let mut lambda = [0.0; NR];
        lambda[row] = 1.0;
        let mut vals = [f64::NAN; NNZ_HESS];
        m.hessian_values(z, &lambda, &mut vals);
        let mut hess = [[0.0; NV]; NV];
        for (&(i, j), &x) in HESSIAN_STRUCTURE.iter().zip(&vals) {
            hess[i][j] = x;
            hess[j][i] = x;
        }
        hess
    }

    /// Central differences of the analytic Jacobian: column v of ∇² row.
    fn fd_hessian_of_row(m: &KnotModel, z: &[f64], row: usize) -> [[f64; NV]; NV] {
        let mut hess = [[0.0; NV]; NV];
        for v in 0..NV {
            let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
            zp[v] += STEP;
            zm[v] -= STEP;
            let (jp, jm) = (dense_jacobian(m, &zp), dense_jacobian(m, &zm));
            for i in 0..NV {
                hess[i][v] = (jp[row][i] - jm[row][i]) / (2.0 * STEP);
            }
        }
        hess
    }

    fn scaled_err(a: f64, b: f64) -> f64 {
        (a - b).abs() / (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn structure_counts_and_order() {
        for (name, p) in all_scenarios() {
            let m = KnotModel::new(&p);
            let expected = if p.tool_grasp_m[0] == 0.0 { 46 } else { 47 };
            assert_eq!(m.jacobian_structure().len(), expected, "{name}");
            assert!(
                m.jacobian_structure().windows(2).all(|w| w[0] < w[1]),
                "{name}"
            );
            assert_eq!(m.hessian_structure().len(), NNZ_HESS);
            assert!(m.hessian_structure().iter().all(|&(i, j)| i >= j));
            for (k, &(i, j)) in m.hessian_structure().iter().enumerate() {
                assert_eq!(m.hessian_index(i, j), Some(k));
                assert_eq!(m.hessian_index(j, i), Some(k));
            }
            assert_eq!(m.hessian_index(F_N, F_T), None);
            assert_eq!(m.hessian_index(TH_G, TH_T), None);
        }
    }

    /// One KnotTrig reused across states (each angle changing alone, then none) gives the
    /// bits of a fresh evaluation: a stale sine would show as a mismatch here.
    #[test]
    fn remembered_trigonometry_gives_the_fresh_bits() {
        let mut rng = Rng::new(0x7419);
        let m = KnotModel::new(&ModelParams::p0());
        let mut trig = KnotTrig::default();
        let mut z = random_state(&mut rng);
        let lambda: Vec<f64> = (0..NR).map(|r| 0.3 * r as f64 - 1.1).collect();
        let nnz = m.jacobian_structure().len();
        for step in 0..12 {
            match step % 4 {
                0 => z[TH_O] += 0.013,
                1 => z[TH_T] -= 0.007,
                2 => z[TH_G] += 0.021,
                _ => z[F_T] += 0.5,
            }
            let (mut rows, mut rows_fresh) = ([0.0; NR], [0.0; NR]);
            m.rows_with(&z, &mut trig, &mut rows);
            m.rows(&z, &mut rows_fresh);
            let (mut jac, mut jac_fresh) = (vec![0.0; nnz], vec![0.0; nnz]);
            m.jacobian_values_with(&z, &mut trig, &mut jac);
            m.jacobian_values(&z, &mut jac_fresh);
            let (mut hess, mut hess_fresh) = ([0.0; NNZ_HESS], [0.0; NNZ_HESS]);
            m.hessian_values_with(&z, &mut trig, &lambda, &mut hess);
            m.hessian_values(&z, &lambda, &mut hess_fresh);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&rows), bits(&rows_fresh), "rows, step {step}");
            assert_eq!(bits(&jac), bits(&jac_fresh), "jacobian, step {step}");
            assert_eq!(bits(&hess), bits(&hess_fresh), "hessian, step {step}");
        }
    }

    #[test]
    fn row_bounds_layout() {
        let m = KnotModel::new(&ModelParams::p0());
        let kappa = 10f64.to_radians();
        let (lo, hi) = m.row_bounds(kappa, 0.045);
        for r in [ROW_E1, ROW_E2, ROW_E3, ROW_E4, ROW_E5, ROW_E7] {
            assert_eq!((lo[r], hi[r]), (0.0, 0.0), "{}", ROW_NAMES[r]);
        }
        assert_eq!((lo[ROW_E6], hi[ROW_E6]), (-0.045, 0.045));
        for r in ROW_I1..=ROW_I6 {
            assert_eq!((lo[r], hi[r]), (f64::NEG_INFINITY, 0.0), "{}", ROW_NAMES[r]);
        }
        assert_eq!((lo[ROW_G1], hi[ROW_G1]), (FRAC_PI_2 + kappa, PI - kappa));
        let (lo0, hi0) = m.row_bounds(kappa, 0.0);
        assert_eq!((lo0[ROW_E6], hi0[ROW_E6]), (0.0, 0.0));
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let mut rng = Rng::new(0x5eed_1234);
        let mut max_err: f64 = 0.0;
        for (name, p) in all_scenarios() {
            let m = KnotModel::new(&p);
            for _ in 0..STATES_PER_SCENARIO {
                let z = random_state(&mut rng);
                let (an, fd) = (dense_jacobian(&m, &z), fd_jacobian(&m, &z));
                for r in 0..NR {
                    for v in 0..NV {
                        let err = scaled_err(an[r][v], fd[r][v]);
                        max_err = max_err.max(err);
                        assert!(
                            err < 1e-7,
                            "{name} {} d/d{}: {} vs {}",
                            ROW_NAMES[r],
                            VAR_NAMES[v],
                            an[r][v],
                            fd[r][v]
                        );
                    }
                }
            }
        }
        eprintln!("max scaled Jacobian FD error: {max_err:.3e}");
    }

    #[test]
    fn hessian_matches_central_differences_per_row() {
        let mut rng = Rng::new(0xabcd_ef01);
        let mut max_err: f64 = 0.0;
        for (name, p) in all_scenarios() {
            let m = KnotModel::new(&p);
            for _ in 0..STATES_PER_SCENARIO {
                let z = random_state(&mut rng);
                for row in 0..NR {
                    let (an, fd) = (
                        dense_hessian_of_row(&m, &z, row),
                        fd_hessian_of_row(&m, &z, row),
                    );
                    for i in 0..NV {
                        for j in 0..NV {
                            let err = scaled_err(an[i][j], fd[i][j]);
                            max_err = max_err.max(err);
                            assert!(
                                err < 1e-7,
                                "{name} {} ({},{}): {} vs {}",
                                ROW_NAMES[row],
                                VAR_NAMES[i],
                                VAR_NAMES[j],
                                an[i][j],
                                fd[i][j]
                            );
                        }
                    }
                }
            }
        }
        eprintln!("max scaled Hessian FD error: {max_err:.3e}");
    }

    #[test]
    fn hessian_is_linear_in_lambda_and_overwrites() {
        let mut rng = Rng::new(77);
        let p = ModelParams::p0();
        let m = KnotModel::new(&p);
        let z = random_state(&mut rng);
        let lambda: Vec<f64> = (0..NR).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let mut combined = [123.0; NNZ_HESS];
        m.hessian_values(&z, &lambda, &mut combined);
        let mut sum = [0.0; NNZ_HESS];
        for (row, &l) in lambda.iter().enumerate() {
            let mut unit = [0.0; NR];
            unit[row] = 1.0;
            let mut h = [0.0; NNZ_HESS];
            m.hessian_values(&z, &unit, &mut h);
            for (s, x) in sum.iter_mut().zip(h) {
                *s += l * x;
            }
        }
        for (a, b) in combined.iter().zip(sum) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let u_diagonal = [hessian_position(U_X, U_X), hessian_position(U_Y, U_Y)];
        assert_eq!(u_diagonal.map(|k| combined[k]), [0.0, 0.0]);
    }

    /// FD never finds a nonzero outside the declared pattern, and every declared entry is
    /// nonzero somewhere (except entries that the parameters make identically zero).
    #[test]
    fn sparsity_pattern_is_exact() {
        let mut rng = Rng::new(0x0123_4567);
        for (name, p) in all_scenarios() {
            let m = KnotModel::new(&p);
            let mut jac_seen = [[0.0f64; NV]; NR];
            let mut hess_seen = [[0.0f64; NV]; NV];
            let mut row_hess_seen = [[[0.0f64; NV]; NV]; NR];
            for _ in 0..STATES_PER_SCENARIO {
                let z = random_state(&mut rng);
                let fd = fd_jacobian(&m, &z);
                for r in 0..NR {
                    for v in 0..NV {
                        let declared = m.jacobian_index(r, v).is_some();
                        assert!(
                            declared || fd[r][v] == 0.0,
                            "{name}: missing J({}, {})",
                            ROW_NAMES[r],
                            VAR_NAMES[v]
                        );
                        jac_seen[r][v] = jac_seen[r][v].max(fd[r][v].abs());
                    }
                }
                for row in 0..NR {
                    let fd_h = fd_hessian_of_row(&m, &z, row);
                    for i in 0..NV {
                        for j in 0..=i {
                            // Declared for this very row, not only somewhere in the union.
                            let declared = ROWS[row].hessian.contains(&(i, j));
                            assert!(
                                declared || fd_h[i][j] == 0.0,
                                "{name}: missing H({}, {}) in {}",
                                VAR_NAMES[i],
                                VAR_NAMES[j],
                                ROW_NAMES[row]
                            );
                            assert!(!declared || m.hessian_index(i, j).is_some());
                            row_hess_seen[row][i][j] =
                                row_hess_seen[row][i][j].max(fd_h[i][j].abs());
                            hess_seen[i][j] = hess_seen[i][j].max(fd_h[i][j].abs());
                        }
                    }
                }
            }
            // E6's θ_T entry is m_T g (sT v_x + cT v_y): identically zero when t == s (tool T3).
            let e6_theta_t_vanishes = p.tool_com_m == p.tool_grasp_m;
            for &(r, v) in m.jacobian_structure() {
                if e6_theta_t_vanishes && (r, v) == (ROW_E6, TH_T) {
                    assert_eq!(jac_seen[r][v], 0.0);
                    continue;
                }
                assert!(
                    jac_seen[r][v] > 1e-6,
                    "{name}: extra J({}, {})",
                    ROW_NAMES[r],
                    VAR_NAMES[v]
                );
            }
            for (row, decl) in ROWS.iter().enumerate() {
                for &(i, j) in decl.hessian {
                    // E6's (θ_T, θ_T) is m_T g (cT v_x − sT v_y): zero when t == s, as above.
                    if e6_theta_t_vanishes && row == ROW_E6 {
                        assert_eq!(row_hess_seen[row][i][j], 0.0);
                        continue;
                    }
                    assert!(
                        row_hess_seen[row][i][j] > 1e-6,
                        "{name}: extra H({}, {}) in {}",
                        VAR_NAMES[i],
                        VAR_NAMES[j],
                        decl.name
                    );
                }
            }
            for &(i, j) in m.hessian_structure() {
                if (i == U_X || i == U_Y) && i == j {
                    assert_eq!(hess_seen[i][j], 0.0);
                    continue;
                }
                assert!(
                    hess_seen[i][j] > 1e-6,
                    "{name}: extra H({}, {})",
                    VAR_NAMES[i],
                    VAR_NAMES[j]
                );
            }
        }
    }

    /// Row values against the independent world-frame balance (geometry.rs), away from
    /// equilibrium: net forces are E1/E2 and E4/E5, the object moment about A is E3 and
    /// the tool moment about S is E6.
    #[test]
    fn rows_match_independent_balance_off_equilibrium() {
        use super::super::geometry::{balance_residuals, knot_points, REFERENCE_POINTS_M};
        let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
        let mut rng = Rng::new(99);
        for (name, p) in all_scenarios() {
            let m = KnotModel::new(&p);
            for _ in 0..50 {
                let z = random_state(&mut rng);
                let g = rows_vec(&m, &z);
                let bal = balance_residuals(&p, &z);
                let pts = knot_points(&p, &z);
                let close = |a: f64, b: f64, what: &str| {
                    assert!((a - b).abs() < 1e-12, "{name} {what}: {a} vs {b}")
                };
                close(g[ROW_E1], bal.object_force_n[0], "E1");
                close(g[ROW_E2], bal.object_force_n[1], "E2");
                close(g[ROW_E4], bal.tool_force_n[0], "E4");
                close(g[ROW_E5], bal.tool_force_n[1], "E5");
                close(g[ROW_E7], bal.grasp_coupling_rad, "E7");
                for (k, q) in REFERENCE_POINTS_M.iter().enumerate() {
                    // M_q = M_A + (A − q) × F_net with A at the origin.
                    let about_a = bal.object_moment_nm[k] + cross(*q, bal.object_force_n);
                    close(g[ROW_E3], about_a, "E3");
                    let rel = [pts.grasp_m[0] - q[0], pts.grasp_m[1] - q[1]];
                    let about_s = bal.tool_moment_nm[k] - cross(rel, bal.tool_force_n);
                    close(g[ROW_E6], about_s, "E6");
                }
                assert!((g[ROW_G1] - (z[TH_T] - z[TH_O])).abs() == 0.0);
            }
        }
    }
}
