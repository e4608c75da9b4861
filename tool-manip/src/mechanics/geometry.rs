//! Independent equilibrium check: rebuilds every point and force of a knot in the world frame
//! (MODEL.md §2.3, §2.5) with nalgebra rotations and sums forces and moments body by body.
//! Deliberately shares no code with the row formulas in `knot.rs`.

use nalgebra::{Rotation2, Vector2};

use super::{F_AX, F_AY, F_N, F_T, NV, TH_G, TH_O, TH_T, U_X, U_Y};
use crate::params::ModelParams;

/// Gripper pad length ℓ_C: C1, C2 sit at ∓ℓ_C/2 along the tool axis about S (MODEL.md §2.2).
pub const PAD_LENGTH_M: f64 = 0.02;

/// The two arbitrary reference points about which moments are summed.
pub const REFERENCE_POINTS_M: [[f64; 2]; 2] = [[0.0, 0.0], [0.3, -0.2]];

/// World-frame points of one knot (p_A at the origin).
#[derive(Clone, Debug, PartialEq)]
pub struct KnotPoints {
    pub pivot_m: [f64; 2],
    pub object_com_m: [f64; 2],
    pub vertex_m: [f64; 2],
    pub grasp_m: [f64; 2],
    pub tool_com_m: [f64; 2],
    pub pad_points_m: [[f64; 2]; 2],
}

/// Net force and moment residuals of both bodies (zero at an equilibrium with zero grasp moment).
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceResiduals {
    pub object_force_n: [f64; 2],
    /// Object moment about each of [`REFERENCE_POINTS_M`].
    pub object_moment_nm: [f64; 2],
    pub tool_force_n: [f64; 2],
    /// Tool moment about each of [`REFERENCE_POINTS_M`]; with a bounded grasp moment (§2.13)
    /// this is minus the moment the grasp must carry.
    pub tool_moment_nm: [f64; 2],
    /// θ_T − θ_G − θ_S − γ_T.
    pub grasp_coupling_rad: f64,
}

impl BalanceResiduals {
    /// Largest absolute residual (forces in N, moments in N·m, coupling in rad).
    pub fn max_abs(&self) -> f64 {
        self.object_force_n
            .iter()
            .chain(&self.object_moment_nm)
            .chain(&self.tool_force_n)
            .chain(&self.tool_moment_nm)
            .chain(std::iter::once(&self.grasp_coupling_rad))
            .fold(0.0, |acc, x| acc.max(x.abs()))
    }
}

fn vec2(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

fn arr(v: Vector2<f64>) -> [f64; 2] {
    [v.x, v.y]
}

/// Tool-axis direction (tip → back) in Σ_T, a = s/|s|; (0, −1) if the grasp is at the tip,
/// where the pad offset cannot matter anyway because C1, C2 carry equal forces.
fn tool_axis(p: &ModelParams) -> Vector2<f64> {
    let s = vec2(p.tool_grasp_m);
    s.try_normalize(0.0)
        .unwrap_or_else(|| Vector2::new(0.0, -1.0))
}

struct World {
    pivot: Vector2<f64>,
    object_com: Vector2<f64>,
    vertex: Vector2<f64>,
    grasp: Vector2<f64>,
    tool_com: Vector2<f64>,
    pads: [Vector2<f64>; 2],
}

fn world(p: &ModelParams, z: &[f64; NV]) -> World {
    let rot_o = Rotation2::new(z[TH_O]);
    let rot_t = Rotation2::new(z[TH_T]);
    let pivot = Vector2::zeros();
    let vertex = pivot + rot_o * Vector2::new(p.object_width_m, p.object_height_m);
    let grasp = vertex + rot_t * vec2(p.tool_grasp_m);
    let half_pad = rot_t * tool_axis(p) * (PAD_LENGTH_M / 2.0);
    World {
        pivot,
        object_com: pivot + rot_o * vec2(p.object_com_m),
        vertex,
        grasp,
        tool_com: vertex + rot_t * vec2(p.tool_com_m),
        pads: [grasp - half_pad, grasp + half_pad],
    }
}

/// World-frame points of knot `z` (only the angles are used).
pub fn knot_points(p: &ModelParams, z: &[f64; NV]) -> KnotPoints {
    let w = world(p, z);
    KnotPoints {
        pivot_m: arr(w.pivot),
        object_com_m: arr(w.object_com),
        vertex_m: arr(w.vertex),
        grasp_m: arr(w.grasp),
        tool_com_m: arr(w.tool_com),
        pad_points_m: [arr(w.pads[0]), arr(w.pads[1])],
    }
}

/// Net force and moments about each reference point of a set of (point, force) pairs.
fn net_wrench(loads: &[(Vector2<f64>, Vector2<f64>)]) -> ([f64; 2], [f64; 2]) {
    let force: Vector2<f64> = loads.iter().map(|(_, f)| f).sum();
    let moment_about = |q: [f64; 2]| {
        loads
            .iter()
            .map(|(r, f)| (r - vec2(q)).perp(f))
            .sum::<f64>()
    };
    (arr(force), REFERENCE_POINTS_M.map(moment_about))
}

/// Balance of object and tool at knot `z`, with the gripper force split
/// equally between the pad points C1, C2 and no grasp moment (the paper's model).
pub fn balance_residuals(p: &ModelParams, z: &[f64; NV]) -> BalanceResiduals {
    let w = world(p, z);
    let g = p.gravity_mps2;
    let floor = Vector2::new(z[F_AX], z[F_AY]);
    let tool_on_object = Rotation2::new(z[TH_T]) * Vector2::new(z[F_T], z[F_N]);
    let gripper = Rotation2::new(z[TH_G]) * Vector2::new(z[U_X], z[U_Y]);
    let object_loads = [
        (w.pivot, floor),
        (w.vertex, tool_on_object),
        (w.object_com, Vector2::new(0.0, -p.object_mass_kg * g)),
    ];
    let tool_loads = [
        (w.vertex, -tool_on_object),
        (w.tool_com, Vector2::new(0.0, -p.tool_mass_kg * g)),
        (w.pads[0], gripper / 2.0),
        (w.pads[1], gripper / 2.0),
    ];
    let (object_force_n, object_moment_nm) = net_wrench(&object_loads);
    let (tool_force_n, tool_moment_nm) = net_wrench(&tool_loads);
    BalanceResiduals {
        object_force_n,
        object_moment_nm,
        tool_force_n,
        tool_moment_nm,
        grasp_coupling_rad: z[TH_T] - z[TH_G] - p.theta_s_rad - p.tool_gamma_rad,
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::super::testing::p0_reference;
    use super::super::{KnotModel, NR, ROW_G1, ROW_I1, ROW_NAMES};
    use super::*;

    #[test]
    fn p0_reference_balances_in_world_frame() {
        let p = ModelParams::p0();
        let knots = p0_reference();
        assert_eq!(knots.len(), 161);
        let mut worst = (0.0, 0);
        for (k, z) in knots.iter().enumerate() {
            let r = balance_residuals(&p, z).max_abs();
            if r > worst.0 {
                worst = (r, k);
            }
            assert!(r < 1e-9, "knot {k}: residual {r:e}");
        }
        eprintln!(
            "max world balance residual on P0 reference: {:.3e} at knot {}",
            worst.0, worst.1
        );
    }

    /// Ipopt's default bound_relax_factor = 1e-8 lets a solution overshoot a bound by up to
    /// 1e-8·max(1, |bound|); the reference does so on G1 (|bound| ≈ 1.75-2.97 rad).
    const IPOPT_BOUND_RELAX: f64 = 1e-8;

    #[test]
    fn p0_reference_satisfies_rows() {
        let p = ModelParams::p0();
        let m = KnotModel::new(&p);
        let (lo, hi) = m.row_bounds(10f64.to_radians(), 0.0);
        let mut worst_eq = [0.0f64; ROW_I1];
        let mut worst_ineq = (f64::NEG_INFINITY, 0, 0);
        let mut worst_g1 = (f64::NEG_INFINITY, 0);
        for (k, z) in p0_reference().iter().enumerate() {
            let mut g = [0.0; NR];
            m.rows(z, &mut g);
            for (worst, value) in worst_eq.iter_mut().zip(&g) {
                *worst = worst.max(value.abs());
            }
            for (r, &value) in g.iter().enumerate().take(ROW_G1).skip(ROW_I1) {
                if value > worst_ineq.0 {
                    worst_ineq = (value, k, r);
                }
            }
            let overshoot = (lo[ROW_G1] - g[ROW_G1]).max(g[ROW_G1] - hi[ROW_G1]);
            if overshoot > worst_g1.0 {
                worst_g1 = (overshoot, k);
            }
        }
        let per_row: Vec<String> = worst_eq.iter().map(|x| format!("{x:.2e}")).collect();
        eprintln!("P0 reference max |equality| per row E1..E7: {per_row:?}");
        eprintln!(
            "P0 reference max inequality value: {:.3e} ({} at knot {})",
            worst_ineq.0, ROW_NAMES[worst_ineq.2], worst_ineq.1
        );
        eprintln!(
            "P0 reference max G1 bound overshoot: {:.3e} rad at knot {}",
            worst_g1.0, worst_g1.1
        );
        assert!(worst_eq.iter().all(|&x| x < 1e-9), "{per_row:?}");
        assert!(worst_ineq.0 <= 1e-9);
        assert!(worst_g1.0 <= IPOPT_BOUND_RELAX * hi[ROW_G1], "{worst_g1:?}");
        assert_eq!(lo[ROW_G1], FRAC_PI_2 + 10f64.to_radians());
        assert_eq!(hi[ROW_G1], PI - 10f64.to_radians());
    }

    #[test]
    fn pads_carry_no_moment_about_grasp() {
        let p = ModelParams::p0();
        let z = [0.3, 2.2, 2.2, 0.0, 0.0, 0.0, 0.0, 1.5, -0.7];
        let pts = knot_points(&p, &z);
        let mid = [
            (pts.pad_points_m[0][0] + pts.pad_points_m[1][0]) / 2.0,
            (pts.pad_points_m[0][1] + pts.pad_points_m[1][1]) / 2.0,
        ];
        assert!((mid[0] - pts.grasp_m[0]).abs() < 1e-15 && (mid[1] - pts.grasp_m[1]).abs() < 1e-15);
        let gap = (pts.pad_points_m[0][0] - pts.pad_points_m[1][0])
            .hypot(pts.pad_points_m[0][1] - pts.pad_points_m[1][1]);
        assert!((gap - PAD_LENGTH_M).abs() < 1e-15);
    }
}
