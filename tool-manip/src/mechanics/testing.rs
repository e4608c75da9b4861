//! Test support: deterministic RNG, the tool/object variants of MODEL.md §3.8, the P0 reference.

use super::NV;
use crate::params::ModelParams;

pub use crate::rng::Rng;

/// A random state, not necessarily in equilibrium: angles over wide ranges, forces ±3 N.
pub fn random_state(rng: &mut Rng) -> [f64; NV] {
    let theta_o = rng.uniform(-0.2, 1.8);
    let theta_t = theta_o + rng.uniform(1.2, 3.4);
    let mut z = [0.0; NV];
    z[0] = theta_o;
    z[1] = theta_t;
    z[2] = rng.uniform(-4.0, 4.0);
    for x in &mut z[3..] {
        *x = rng.uniform(-3.0, 3.0);
    }
    z
}

fn with_tool(
    mut p: ModelParams,
    s: [f64; 2],
    t: [f64; 2],
    m_t: f64,
    mu_b: f64,
    gamma: f64,
) -> ModelParams {
    p.tool_grasp_m = s;
    p.tool_com_m = t;
    p.tool_mass_kg = m_t;
    p.tool_mu = mu_b;
    p.tool_gamma_rad = gamma;
    p
}

/// Tools T1-T4 of MODEL.md §3.8 on the P0 object.
pub fn tools() -> Vec<(&'static str, ModelParams)> {
    let p0 = ModelParams::p0();
    let beta = 10f64.to_radians();
    let axis = [-beta.sin(), -beta.cos()];
    let t2_s = [0.20 * axis[0], 0.20 * axis[1]];
    let t2_t = [0.15 * axis[0], 0.15 * axis[1]];
    vec![
        ("T1", p0.clone()),
        ("T2", with_tool(p0.clone(), t2_s, t2_t, 0.05, 0.6, beta)),
        (
            "T3",
            with_tool(p0.clone(), [0.0, -0.10], [0.0, -0.10], 0.03, 0.4, 0.0),
        ),
        (
            "T4",
            with_tool(p0, [0.0, -0.15], [0.0, -0.10], 0.08, 0.8, 0.0),
        ),
    ]
}

/// Every tool with the centred COM, and again with the off-centre COM (0.035, 0.06) and θ_S ≠ 0.
pub fn all_scenarios() -> Vec<(String, ModelParams)> {
    let mut out = Vec::new();
    for (name, p) in tools() {
        let mut off = p.clone();
        off.object_com_m = [0.035, 0.06];
        off.theta_s_rad = 0.07;
        out.push((format!("{name}/centred"), p));
        out.push((format!("{name}/off-centre"), off));
    }
    out
}

/// The 161 knots of `tests/data/p0_solution.csv` (Ipopt, tol 1e-10, MODEL.md §2.8).
pub fn p0_reference() -> Vec<[f64; NV]> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/p0_solution.csv");
    let text = std::fs::read_to_string(path).expect("reference CSV readable");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    assert_eq!(
        header,
        "k,theta_o_rad,theta_t_rad,theta_g_rad,f_ax_n,f_ay_n,f_t_n,f_n_n,u_x_n,u_y_n"
    );
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cols: Vec<f64> = l
                .split(',')
                .skip(1)
                .map(|c| c.trim().parse().expect("number"))
                .collect();
            cols.try_into().expect("9 columns")
        })
        .collect()
}
