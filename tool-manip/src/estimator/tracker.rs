//! The online estimator: keeps the sample history (or window), warm-starts each fit from
//! the previous one and packages the result.

use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

use nalgebra::Vector2;

use super::config::EstimatorConfig;
use super::error::EstimatorError;
use super::estimate::{Bookkeeping, Estimate};
use super::measurement::{Measurement, Sample, ToolKinematics};
use super::solver::{solve, Prior, Problem, Shared, Stopping, Workspace, OFFSET};

/// The tactile estimator (6)-(8) of MODEL.md §2.11, updated once per sample.
///
/// Sliding window and gauge: `samples[0]` is always the first accepted sample, whose angle
/// is the gauge θ_O,0 = 0; the window drops the oldest of the *other* samples. Keeping the
/// true sample 0 keeps the gauge exact and the long arc from it that pins the orientation
/// of r_O. The alternative, fixing the oldest window sample at its previous estimate, would
/// hand that sample's own noise (σ/|r_O|, up to 0.2° with the noise of MODEL.md §3.5) on
/// to every later angle: a random walk of the gauge with one step per sample.
#[derive(Clone, Debug)]
pub struct TactileEstimator {
    config: EstimatorConfig,
    prior: Prior,
    samples: Vec<Sample>,
    /// θ̂_O,k of `samples`; `angles_rad[0] == 0`.
    angles_rad: Vec<f64>,
    shared: Shared,
    workspace: Workspace,
    estimate: Option<Estimate>,
    accepted: usize,
    skipped: usize,
    /// θ_S of the latest accepted samples, oldest first (at most [`THETA_S_EVENT_SAMPLES`]).
    recent_theta_s_rad: VecDeque<f64>,
    contact_event_s: Option<f64>,
}

impl TactileEstimator {
    pub fn new(config: EstimatorConfig) -> Result<Self, EstimatorError> {
        config.validate()?;
        let prior = Prior {
            mean: Shared::new(
                config.prior_size_m[0],
                config.prior_size_m[1],
                config.prior_pivot_x_m,
                0.0,
            ),
            information: Shared::new(
                config.prior_size_std_m.powi(-2),
                config.prior_size_std_m.powi(-2),
                config.prior_pivot_std_m.powi(-2),
                // σ_d = 0: no sample ever carries d, so any weight keeps it at 0.
                if config.contact_offset_std_m > 0.0 {
                    config.contact_offset_std_m.powi(-2)
                } else {
                    1.0
                },
            ),
        };
        Ok(Self {
            shared: prior.mean,
            prior,
            config,
            samples: Vec::new(),
            angles_rad: Vec::new(),
            workspace: Workspace::default(),
            estimate: None,
            accepted: 0,
            skipped: 0,
            recent_theta_s_rad: VecDeque::with_capacity(THETA_S_EVENT_SAMPLES + 1),
            contact_event_s: None,
        })
    }

    pub fn config(&self) -> &EstimatorConfig {
        &self.config
    }

    /// Adds one sample and refits. A missing or non-finite sample (NaN θ_S, NaN p_S, …) is
    /// counted in `skipped` and the previous estimate is returned with only that count
    /// changed; before the first usable sample that is [`EstimatorError::NoEstimate`].
    pub fn push(
        &mut self,
        m: &Measurement,
        tool: &ToolKinematics,
    ) -> Result<&Estimate, EstimatorError> {
        tool.validate()?;
        let (std_m, angle_std_rad) = (
            self.config.measurement_std_m,
            self.config.tool_angle_std_rad,
        );
        let Some(mut sample) = Sample::new(m, tool, std_m, angle_std_rad) else {
            return self.skip();
        };
        sample.carries_offset = self.contact_event_s.is_some() && self.offset_is_estimated();
        self.make_room();
        let theta_rad = self.initial_angle(&sample);
        self.samples.push(sample);
        self.angles_rad.push(theta_rad);
        self.accepted += 1;
        let previous = self
            .estimate
            .as_ref()
            .map(|e| (e.theta_o_rad, e.theta_o_std_rad));
        let theta_s_step = self.theta_s_step(m.theta_s_rad);
        self.refit();
        // Where the geometry pins θ_O poorly its estimate moves more between samples: a
        // jump must also be large against the previous σ.
        let theta_o_event = match (previous, self.estimate.as_ref()) {
            (Some((theta, std)), Some(e)) => {
                let jump = (e.theta_o_rad - theta).abs();
                jump > self.config.contact_event_rad && jump > THETA_O_EVENT_SIGMAS * std
            }
            _ => false,
        };
        if self.contact_event_s.is_none() && (theta_s_step || theta_o_event) {
            // The step test sees an event up to two samples late: B may have left c in the
            // samples its latest median covers. Refit with d in them.
            self.contact_event_s = Some(m.time_s);
            if self.offset_is_estimated() {
                let from = self.samples.len().saturating_sub(EVENT_SAMPLES).max(1);
                for sample in &mut self.samples[from..] {
                    sample.carries_offset = true;
                }
            }
            return Ok(self.refit());
        }
        self.estimate.as_ref().ok_or(EstimatorError::NoEstimate)
    }

    /// The latest estimate, `None` before the first usable sample.
    pub fn estimate(&self) -> Option<&Estimate> {
        self.estimate.as_ref()
    }

    /// (time, θ̂_O,k) of every sample in the current fit, oldest first; the smoothed
    /// history, which later samples keep refining.
    pub fn angle_history(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.samples
            .iter()
            .zip(&self.angles_rad)
            .map(|(s, &theta)| (s.time_s, theta))
    }

    /// Forgets every sample and counter; the next sample becomes the new gauge sample 0.
    pub fn reset(&mut self) {
        self.samples.clear();
        self.angles_rad.clear();
        self.shared = self.prior.mean;
        self.estimate = None;
        self.accepted = 0;
        self.skipped = 0;
        self.recent_theta_s_rad.clear();
        self.contact_event_s = None;
    }

    /// Records θ_S; true when the median of the latest three readings lies more than the
    /// event threshold from the median of the five before them: a step of the grasp, not
    /// noise (σ_S = 0.2° puts the medians' difference at 0.18°, so 0.75° is 4 σ).
    fn theta_s_step(&mut self, theta_s_rad: f64) -> bool {
        let recent = &mut self.recent_theta_s_rad;
        recent.push_back(theta_s_rad);
        if recent.len() > THETA_S_EVENT_SAMPLES {
            recent.pop_front();
        }
        if recent.len() < THETA_S_EVENT_SAMPLES {
            return false;
        }
        let (before, latest) = recent
            .make_contiguous()
            .split_at(THETA_S_EVENT_SAMPLES - EVENT_SAMPLES);
        (median(latest) - median(before)).abs() > self.config.theta_s_event_rad
    }

    fn skip(&mut self) -> Result<&Estimate, EstimatorError> {
        self.skipped += 1;
        let skipped = self.skipped;
        match self.estimate.as_mut() {
            Some(e) => {
                e.skipped = skipped;
                Ok(e)
            }
            None => Err(EstimatorError::NoEstimate),
        }
    }

    /// With a window, drops the oldest sample after the gauge sample 0.
    fn make_room(&mut self) {
        if let Some(window) = self.config.window {
            while self.samples.len() >= window {
                self.samples.remove(1);
                self.angles_rad.remove(1);
            }
        }
    }

    /// Whether a contact event opens the offset d (configured, and σ_d > 0).
    fn offset_is_estimated(&self) -> bool {
        self.config.estimate_contact_offset && self.config.contact_offset_std_m > 0.0
    }

    /// The angle of p_B − p_A relative to r_O (p_B = p̄_B + d t with the current d),
    /// unwrapped next to the previous angle (0 for the gauge sample). Exact for noise-free
    /// data, so GN starts in its quadratic region.
    fn initial_angle(&self, sample: &Sample) -> f64 {
        let Some(&previous) = self.angles_rad.last() else {
            return 0.0;
        };
        let size = self.shared.fixed_rows::<2>(0).into_owned();
        let contact_m = sample.contact_m + sample.offset_direction() * self.shared[OFFSET];
        let arm = contact_m - Vector2::new(self.shared[2], self.config.floor_height_m);
        let closed_form = (size.x * arm.y - size.y * arm.x).atan2(size.dot(&arm));
        previous + wrap_to_pi(closed_form - previous)
    }

    fn refit(&mut self) -> &Estimate {
        let problem = Problem {
            samples: &self.samples,
            floor_height_m: self.config.floor_height_m,
            prior: &self.prior,
        };
        let stopping = Stopping {
            max_iterations: self.config.max_iterations,
            tolerance: self.config.tolerance,
        };
        let iterations = solve(
            &problem,
            &mut self.angles_rad,
            &mut self.shared,
            stopping,
            &mut self.workspace,
        );
        let book = Bookkeeping {
            samples: self.accepted,
            skipped: self.skipped,
            iterations,
            slip_threshold_sigma: self.config.slip_threshold_sigma,
            contact_event_s: self.contact_event_s,
            // Widen the band by hand only where d is not in the fit.
            contact_offset_doubt_m: if self.offset_is_estimated() {
                0.0
            } else {
                self.config.contact_offset_std_m
            },
        };
        let estimate = Estimate::from_fit(
            &problem,
            &self.angles_rad,
            &self.shared,
            &self.workspace.linearization,
            book,
        );
        self.estimate.insert(estimate)
    }
}

/// A θ̂_O jump is a contact event only if it also exceeds this many σ of the previous
/// estimate (noise-only histories jump up to 4.5 σ where σ is large).
const THETA_O_EVENT_SIGMAS: f64 = 6.0;

/// θ_S readings the step test looks at: five, then the latest [`EVENT_SAMPLES`].
const THETA_S_EVENT_SAMPLES: usize = 8;
/// The latest samples the θ_S step test compares with the ones before.
const EVENT_SAMPLES: usize = 3;

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Into [−π, π).
fn wrap_to_pi(angle_rad: f64) -> f64 {
    (angle_rad + PI).rem_euclid(TAU) - PI
}
