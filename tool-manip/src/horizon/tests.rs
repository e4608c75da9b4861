//! The horizon's patterns both ways (every entry the values write is declared, none extra)
//! and its derivatives against finite differences, for both starts.

use ipopt::fd::{check_gradient, check_hessian, check_jacobian, FdOptions};
use ipopt::Nlp;

use super::*;
use crate::mechanics::{KnotModel, NV, TH_O};
use crate::rng::Rng;
use crate::scenario::Scenario;

fn horizon(layout: HorizonLayout) -> HorizonNlp {
    let s = Scenario::p0();
    HorizonNlp::new(HorizonSpec {
        layout,
        model: KnotModel::new(&s.model_params()),
        cost: StageCost {
            q_theta_o: 100.0,
            r: 0.01,
            slack_weight: 1e3,
            tracked_from: 1,
            targets_rad: (0..layout.knots).map(|k| 0.01 * k as f64).collect(),
        },
        knot_bounds: knot_variable_bounds(&s),
        kappa_rad: s.bounds.kappa_rad,
        moment_max_nm: 0.0,
        rate_rad: [0.01, 0.02],
    })
    .expect("a valid horizon")
}

fn random_point(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect()
}

#[test]
fn derivatives_match_finite_differences_for_both_starts() {
    let mut rng = Rng::new(5);
    for layout in [HorizonLayout::fixed(4), HorizonLayout::elastic(4)] {
        let mut nlp = horizon(layout);
        for _ in 0..3 {
            let x = random_point(&mut rng, nlp.num_variables());
            let lambda = random_point(&mut rng, nlp.num_constraints());
            let o = FdOptions::default();
            let reports = [
                check_gradient(&mut nlp, &x, &o).unwrap(),
                check_jacobian(&mut nlp, &x, &o).unwrap(),
                check_hessian(&mut nlp, &x, 0.7, &lambda, &o).unwrap(),
            ];
            for r in reports {
                assert!(r.passed() && r.entries_checked > 0, "{layout:?}: {r:?}");
            }
        }
    }
}

#[test]
fn rate_rows_are_differences_and_the_elastic_row_has_its_slacks() {
    let layout = HorizonLayout::elastic(3);
    let mut nlp = horizon(layout);
    let mut x = vec![0.0; nlp.num_variables()];
    x[layout.knot_var(0, TH_O)] = 0.5;
    x[layout.knot_var(1, TH_O)] = 0.8;
    x[layout.slack_var(SLACK_O_PLUS)] = 0.1;
    x[layout.slack_var(SLACK_O_MINUS)] = 0.04;
    let mut g = vec![0.0; nlp.num_constraints()];
    nlp.constraints(&x, true, &mut g).unwrap();
    assert!((g[layout.rate_row(0, 0)] - (0.5 + 0.1 - 0.04)).abs() < 1e-15);
    assert!((g[layout.rate_row(1, 0)] - 0.3).abs() < 1e-15);
    let j = nlp.jacobian_sparsity();
    let per_knot = nlp.model().jacobian_structure().len();
    assert_eq!(j.nnz(), 3 * per_knot + 2 * 3 + 2 * 2 * 2);
    // Fixed start: one interval fewer, no slack entries.
    let fixed = horizon(HorizonLayout::fixed(3));
    assert_eq!(fixed.jacobian_sparsity().nnz(), 3 * per_knot + 2 * 2 * 2);
}

#[test]
fn a_model_with_another_pattern_is_refused() {
    let mut nlp = horizon(HorizonLayout::elastic(3));
    let mut p = Scenario::p0().model_params();
    p.tool_grasp_m[0] = 0.01; // P0 has s_x = 0: this adds E6's f_n entry
    assert!(!nlp.set_model(KnotModel::new(&p), [0.0; 2], 1.0));
    let same = KnotModel::new(&Scenario::p0().model_params());
    assert!(nlp.set_model(same, [0.2, 1.0], 0.5));
    let (lo, up) = nlp.row_bounds();
    let row = nlp.layout().rate_row(0, 1);
    assert!((lo[row] - (1.0 - 0.01)).abs() < 1e-15 && (up[row] - 1.01).abs() < 1e-15);
    let _ = NV;
}
