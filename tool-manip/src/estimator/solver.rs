//! Equations (7)-(8): the least-squares fit, solved by Gauss-Newton with Levenberg-Marquardt
//! damping on the arrowhead normal equations.
//!
//! Unknowns: one angle θ_k per sample and the shared φ = (r_x, r_y, p_A,x, d). d is where B
//! touches the tip face, along x_T from the contact point c of (6), in the samples after a
//! contact event ([`Sample::carries_offset`]); before one, B sits at c and d enters no
//! residual (its prior keeps it at 0). Sample k's residual pair
//! e_k = p_A + R(θ_k) r_O − p̄_B,k − d t_k (t_k = R(θ_T,k) e_x where the offset applies, else
//! 0) depends on θ_k and φ only, so JᵀWJ is an arrowhead: a diagonal angle block D, a dense
//! 4×4 shared block H and the couplings b_k. Eliminating the angles leaves the 4×4 Schur
//! system (H − Σ b_k b_kᵀ / d_k) Δφ = …, and the angles follow by back-substitution: O(m)
//! per iteration, no m×m matrix anywhere. Sample 0 carries the gauge θ_O,0 = 0 (MODEL.md
//! §2.11): its angle is never updated.
//!
//! d moves p̄_B along the tip face, which is nearly tangent to B's arc about A, so most of
//! it looks like a change of θ_O: the fit cannot tell them apart and its covariance says
//! so (θ̂_O's σ grows by about σ_d / |r_O|); what the geometry does pin, it estimates.

use nalgebra::{Matrix2x4, Matrix4, Vector2, Vector4};

use super::measurement::Sample;

/// φ = (r_x, r_y, p_A,x, d).
pub(crate) type Shared = Vector4<f64>;
/// Index of d, B's offset along the tip face, in [`Shared`].
pub(crate) const OFFSET: usize = 3;

/// Marquardt damping: the first try of every update is almost pure Gauss-Newton, since
/// the warm start is close.
const MU_INITIAL: f64 = 1e-6;
const MU_MIN: f64 = 1e-12;
/// Past this the step is pure gradient descent of negligible length: give up improving.
const MU_MAX: f64 = 1e8;
/// A step only says "converged" while damping shortens it by < 0.1 %: a heavily damped
/// step is short because of μ, not because the iterate is at the optimum.
const MU_CONVERGENCE_MAX: f64 = 1e-3;

/// Independent Gaussian priors on φ: ½ Σ_i information_i (φ_i − mean_i)².
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Prior {
    pub mean: Shared,
    pub information: Shared,
}

/// The data of one fit.
pub(crate) struct Problem<'a> {
    /// samples[0] is the gauge sample (θ = 0).
    pub samples: &'a [Sample],
    /// p_A,y.
    pub floor_height_m: f64,
    pub prior: &'a Prior,
}

/// When to stop iterating.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stopping {
    pub max_iterations: usize,
    /// On angles (rad) and on lengths relative to |r_O|.
    pub tolerance: f64,
}

/// e = p_A + R(θ) r − p̄_B − d t.
pub(crate) fn residual(
    sample: &Sample,
    theta_rad: f64,
    shared: &Shared,
    floor_m: f64,
) -> Vector2<f64> {
    let (sin, cos) = theta_rad.sin_cos();
    let (r_x, r_y) = (shared[0], shared[1]);
    Vector2::new(
        shared[2] + cos * r_x - sin * r_y,
        floor_m + sin * r_x + cos * r_y,
    ) - sample.contact_m
        - sample.offset_direction() * shared[OFFSET]
}

/// (∂e/∂θ, ∂e/∂φ): the tangent of the arc R'(θ) r, and [R(θ) | e_x | −t].
fn jacobian(sample: &Sample, theta_rad: f64, shared: &Shared) -> (Vector2<f64>, Matrix2x4<f64>) {
    let (sin, cos) = theta_rad.sin_cos();
    let (r_x, r_y) = (shared[0], shared[1]);
    let d_theta = Vector2::new(-sin * r_x - cos * r_y, cos * r_x - sin * r_y);
    let t = sample.offset_direction();
    let d_shared = Matrix2x4::new(cos, -sin, 1.0, -t.x, sin, cos, 0.0, -t.y);
    (d_theta, d_shared)
}

/// aᵀb summed in index order. nalgebra sums a 4-vector's products pairwise, so with d
/// out of the fit (its entries 0) a 4-vector dot would round differently from the 3-vector
/// one of the fit without d, and change every closed-loop trial in the last digits.
fn dot(a: &Shared, b: &Shared) -> f64 {
    a.iter().zip(b.iter()).fold(0.0, |sum, (x, y)| sum + x * y)
}

/// ½ Σ eᵀ W e + prior.
pub(crate) fn cost(problem: &Problem, angles_rad: &[f64], shared: &Shared) -> f64 {
    let data: f64 = problem
        .samples
        .iter()
        .zip(angles_rad)
        .map(|(s, &theta)| {
            let e = residual(s, theta, shared, problem.floor_height_m);
            e.dot(&(s.information * e))
        })
        .sum();
    let offset = shared - problem.prior.mean;
    0.5 * (data + dot(&offset, &problem.prior.information.component_mul(&offset)))
}

/// JᵀWJ and JᵀWe in arrowhead form. Entries at index 0 (the gauge sample) are unused.
#[derive(Clone, Debug, Default)]
pub(crate) struct Linearization {
    /// d_k = g_kᵀ W g_k.
    angle_curvature: Vec<f64>,
    /// b_k = F_kᵀ W g_k.
    coupling: Vec<Shared>,
    /// g_kᵀ W e_k.
    angle_gradient: Vec<f64>,
    /// Σ F_kᵀ W F_k + prior.
    shared_curvature: Matrix4<f64>,
    /// Σ F_kᵀ W e_k + prior.
    shared_gradient: Shared,
}

impl Linearization {
    pub fn build(&mut self, problem: &Problem, angles_rad: &[f64], shared: &Shared) {
        let prior = problem.prior;
        self.angle_curvature.clear();
        self.coupling.clear();
        self.angle_gradient.clear();
        self.shared_curvature = Matrix4::from_diagonal(&prior.information);
        self.shared_gradient = prior.information.component_mul(&(shared - prior.mean));
        for (sample, &theta) in problem.samples.iter().zip(angles_rad) {
            let e = residual(sample, theta, shared, problem.floor_height_m);
            let (g, f) = jacobian(sample, theta, shared);
            let w_g = sample.information * g;
            let f_t_w = f.transpose() * sample.information;
            self.angle_curvature.push(g.dot(&w_g));
            self.coupling.push(f.transpose() * w_g);
            self.angle_gradient.push(w_g.dot(&e));
            self.shared_curvature += f_t_w * f;
            self.shared_gradient += f_t_w * e;
        }
    }

    /// The Marquardt-damped step (D, H scaled by 1 + μ on their diagonals): writes the
    /// angle steps into `angle_step` (0 for the gauge sample) and returns Δφ. `None` if
    /// the damped system is not positive definite (only possible for r_O ≈ 0).
    pub fn step(&self, mu: f64, angle_step: &mut Vec<f64>) -> Option<Shared> {
        let mut schur = self.shared_curvature;
        for i in 0..schur.nrows() {
            schur[(i, i)] *= 1.0 + mu;
        }
        let mut rhs = -self.shared_gradient;
        for k in 1..self.angle_curvature.len() {
            let d = self.angle_curvature[k] * (1.0 + mu);
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            let b = &self.coupling[k];
            schur -= b * b.transpose() / d;
            rhs += b * (self.angle_gradient[k] / d);
        }
        let d_shared = schur.cholesky()?.solve(&rhs);
        angle_step.clear();
        angle_step.push(0.0);
        for k in 1..self.angle_curvature.len() {
            let d = self.angle_curvature[k] * (1.0 + mu);
            angle_step.push(-(self.angle_gradient[k] + dot(&self.coupling[k], &d_shared)) / d);
        }
        d_shared.iter().all(|v| v.is_finite()).then_some(d_shared)
    }

    /// Covariance (JᵀWJ)⁻¹ of φ: the inverse of the undamped Schur complement. W = Σ⁻¹
    /// already carries σ², so no residual-based rescaling.
    pub fn shared_covariance(&self) -> Option<Matrix4<f64>> {
        let mut schur = self.shared_curvature;
        for k in 1..self.angle_curvature.len() {
            let d = self.angle_curvature[k];
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            schur -= self.coupling[k] * self.coupling[k].transpose() / d;
        }
        schur.cholesky().map(|c| c.inverse())
    }

    /// Var θ_k from the arrowhead inverse: 1/d_k + v_kᵀ Cov(φ) v_k with v_k = b_k / d_k.
    /// 0 for the gauge sample.
    pub fn angle_variance(&self, k: usize, shared_covariance: &Matrix4<f64>) -> f64 {
        if k == 0 {
            return 0.0;
        }
        let d = self.angle_curvature[k];
        let v = self.coupling[k] / d;
        1.0 / d + dot(&v, &(shared_covariance * v))
    }
}

/// Reusable buffers, so an update allocates nothing once the window is full.
#[derive(Clone, Debug, Default)]
pub(crate) struct Workspace {
    pub linearization: Linearization,
    angle_step: Vec<f64>,
    trial_angles: Vec<f64>,
}

/// Levenberg-Marquardt from the given point; updates it in place and returns the number
/// of accepted steps. Only steps that lower the cost (or are below tolerance) are taken,
/// so the point stays finite whatever the data. Leaves `ws.linearization` at the result.
pub(crate) fn solve(
    problem: &Problem,
    angles_rad: &mut [f64],
    shared: &mut Shared,
    stopping: Stopping,
    ws: &mut Workspace,
) -> usize {
    let mut mu = MU_INITIAL;
    let mut current = cost(problem, angles_rad, shared);
    let mut iterations = 0;
    while iterations < stopping.max_iterations {
        ws.linearization.build(problem, angles_rad, shared);
        let trial = damped_trial(problem, angles_rad, shared, current, stopping, &mut mu, ws);
        let Some((trial_cost, d_shared, converged)) = trial else {
            break;
        };
        angles_rad.copy_from_slice(&ws.trial_angles);
        *shared += d_shared;
        current = trial_cost;
        iterations += 1;
        if converged {
            break;
        }
        mu = (mu / 10.0).max(MU_MIN);
    }
    ws.linearization.build(problem, angles_rad, shared);
    iterations
}

/// Raises μ until a step lowers the cost; leaves the trial angles in `ws.trial_angles`.
/// Returns (its cost, Δφ, whether it is below tolerance), or `None` if no μ ≤ MU_MAX works.
fn damped_trial(
    problem: &Problem,
    angles_rad: &[f64],
    shared: &Shared,
    current: f64,
    stopping: Stopping,
    mu: &mut f64,
    ws: &mut Workspace,
) -> Option<(f64, Shared, bool)> {
    while *mu <= MU_MAX {
        if let Some(d_shared) = ws.linearization.step(*mu, &mut ws.angle_step) {
            let converged = *mu <= MU_CONVERGENCE_MAX
                && is_small(&ws.angle_step, &d_shared, shared, stopping.tolerance);
            ws.trial_angles.clear();
            ws.trial_angles
                .extend(angles_rad.iter().zip(&ws.angle_step).map(|(a, d)| a + d));
            let trial = cost(problem, &ws.trial_angles, &(shared + d_shared));
            // A step below tolerance is taken even if rounding makes the cost tick up.
            if converged || (trial.is_finite() && trial <= current) {
                return Some((trial, d_shared, converged));
            }
        }
        *mu *= 10.0;
    }
    None
}

/// Angles in rad, lengths (r_O, p_A,x, d) relative to |r_O|.
fn is_small(angle_step: &[f64], d_shared: &Shared, shared: &Shared, tolerance: f64) -> bool {
    let size_m = shared.fixed_rows::<2>(0).norm().max(f64::MIN_POSITIVE);
    angle_step.iter().all(|d| d.abs() <= tolerance) && d_shared.amax() <= tolerance * size_m
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector, Matrix2};

    use super::super::testing::Rng;
    use super::*;

    const SHARED: usize = 4;

    /// A small random problem: 6 samples near a P0 arc, anisotropic weights; the last three
    /// carry the tip-face offset d.
    fn problem_data(rng: &mut Rng) -> (Vec<Sample>, Vec<f64>, Shared, Prior) {
        let samples = (0..6)
            .map(|k| {
                let a = rng.unit();
                let root = Matrix2::new(1.0 + a, 0.3, 0.0, 2.0 - a) * 1e3;
                let face_rad = 2.0 + 0.05 * k as f64;
                Sample {
                    time_s: k as f64,
                    contact_m: Vector2::new(0.1 - 0.03 * k as f64, 0.15 + 0.01 * rng.unit()),
                    information: root.transpose() * root,
                    tip_face_m: Vector2::new(face_rad.cos(), face_rad.sin()),
                    carries_offset: k >= 3,
                }
            })
            .collect();
        let angles = (0..6)
            .map(|k| {
                if k == 0 {
                    0.0
                } else {
                    0.1 * k as f64 + 0.01 * rng.unit()
                }
            })
            .collect();
        let prior = Prior {
            mean: Shared::new(0.1, 0.15, 0.0, 0.0),
            information: Shared::new(400.0, 400.0, 2500.0, 1.2e5),
        };
        (
            samples,
            angles,
            Shared::new(0.11, 0.14, 0.005, 0.002),
            prior,
        )
    }

    /// Dense JᵀWJ and JᵀWe in the unknown order (θ_1..θ_{m−1}, φ).
    fn dense_normal_equations(
        p: &Problem,
        angles: &[f64],
        shared: &Shared,
    ) -> (DMatrix<f64>, DVector<f64>) {
        let m = p.samples.len();
        let n = m - 1 + SHARED;
        let (mut h, mut g) = (DMatrix::zeros(n, n), DVector::zeros(n));
        for (k, s) in p.samples.iter().enumerate() {
            let (d_theta, d_shared) = jacobian(s, angles[k], shared);
            let mut j = DMatrix::zeros(2, n);
            if k > 0 {
                j.view_mut((0, k - 1), (2, 1)).copy_from(&d_theta);
            }
            j.view_mut((0, m - 1), (2, SHARED)).copy_from(&d_shared);
            let w = DMatrix::from_iterator(2, 2, s.information.iter().copied());
            let e = residual(s, angles[k], shared, p.floor_height_m);
            h += j.transpose() * &w * &j;
            g += j.transpose() * &w * DVector::from_column_slice(e.as_slice());
        }
        for i in 0..SHARED {
            h[(m - 1 + i, m - 1 + i)] += p.prior.information[i];
            g[m - 1 + i] += p.prior.information[i] * (shared[i] - p.prior.mean[i]);
        }
        (h, g)
    }

    #[test]
    fn schur_step_and_covariance_match_the_dense_normal_equations() {
        let mut rng = Rng::new(3);
        let (samples, angles, shared, prior) = problem_data(&mut rng);
        let p = Problem {
            samples: &samples,
            floor_height_m: 0.0,
            prior: &prior,
        };
        let (h, g) = dense_normal_equations(&p, &angles, &shared);
        let mut lin = Linearization::default();
        lin.build(&p, &angles, &shared);
        let mut angle_step = Vec::new();
        let d_shared = lin.step(0.0, &mut angle_step).unwrap();
        let dense_step = h.clone().cholesky().unwrap().solve(&(-&g));
        let inverse = h.cholesky().unwrap().inverse();
        let m = samples.len();
        assert_eq!(angle_step[0], 0.0);
        for k in 1..m {
            assert!((angle_step[k] - dense_step[k - 1]).abs() < 1e-9 * dense_step.amax());
        }
        let cov = lin.shared_covariance().unwrap();
        for i in 0..SHARED {
            assert!((d_shared[i] - dense_step[m - 1 + i]).abs() < 1e-9 * dense_step.amax());
            for j in 0..SHARED {
                let dense = inverse[(m - 1 + i, m - 1 + j)];
                assert!((cov[(i, j)] - dense).abs() < 1e-9 * inverse.amax());
            }
        }
        for k in 1..m {
            let dense = inverse[(k - 1, k - 1)];
            assert!((lin.angle_variance(k, &cov) - dense).abs() < 1e-9 * dense);
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let (theta, shared) = (0.7, Shared::new(0.1, 0.15, 0.02, -0.003));
        for carries_offset in [false, true] {
            let sample = Sample {
                time_s: 0.0,
                contact_m: Vector2::new(0.0, 0.1),
                information: Matrix2::identity(),
                tip_face_m: Vector2::new(2.1f64.cos(), 2.1f64.sin()),
                carries_offset,
            };
            let (d_theta, d_shared) = jacobian(&sample, theta, &shared);
            let h = 1e-7;
            let fd_theta = (residual(&sample, theta + h, &shared, 0.0)
                - residual(&sample, theta - h, &shared, 0.0))
                / (2.0 * h);
            assert!((fd_theta - d_theta).amax() < 1e-8);
            for i in 0..SHARED {
                let mut step = Shared::zeros();
                step[i] = h;
                let fd = (residual(&sample, theta, &(shared + step), 0.0)
                    - residual(&sample, theta, &(shared - step), 0.0))
                    / (2.0 * h);
                assert!((fd - d_shared.column(i)).amax() < 1e-8, "column {i}");
            }
            let offset_column = d_shared.column(OFFSET).amax();
            assert_eq!(offset_column > 0.5, carries_offset);
        }
    }

    #[test]
    fn solve_lowers_the_cost_and_keeps_the_gauge() {
        let mut rng = Rng::new(4);
        let (samples, mut angles, mut shared, prior) = problem_data(&mut rng);
        let p = Problem {
            samples: &samples,
            floor_height_m: 0.0,
            prior: &prior,
        };
        let before = cost(&p, &angles, &shared);
        let stopping = Stopping {
            max_iterations: 50,
            tolerance: 1e-12,
        };
        let iterations = solve(
            &p,
            &mut angles,
            &mut shared,
            stopping,
            &mut Workspace::default(),
        );
        assert!(iterations > 0 && cost(&p, &angles, &shared) < before);
        assert_eq!(angles[0], 0.0);
        // At the optimum the gradient vanishes.
        let (_, g) = dense_normal_equations(&p, &angles, &shared);
        assert!(g.amax() < 1e-6 * before.sqrt(), "{g}");
    }
}
