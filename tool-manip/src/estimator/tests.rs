//! Scenario tests on synthetic P0 histories (400 samples at 2 Hz, θ_O 0 → 1 rad).

use super::testing::{history, run, Noise, Rng, Truth, SIZE_M, T1, T2};
use super::{Estimate, EstimatorConfig, EstimatorError, Measurement, TactileEstimator};

/// Independent noise draws for the statistical tests: coverage and error RMS of one run
/// are dominated by a few shared errors (the gauge sample's noise), so pool several.
const SEEDS: [u64; 8] = [7919, 15838, 23757, 31676, 39595, 47514, 55433, 63352];

/// MODEL.md §2.11 as written: one lumped 0.7 mm per axis, no lever-arm direction.
fn isotropic() -> EstimatorConfig {
    EstimatorConfig {
        measurement_std_m: 0.7e-3,
        tool_angle_std_rad: 0.0,
        ..EstimatorConfig::default()
    }
}

fn no_slide(_: usize) -> f64 {
    0.0
}

fn estimate_run(config: &EstimatorConfig, noise: Noise, seed: u64) -> (Vec<Estimate>, Vec<Truth>) {
    let truth = history(&T1, noise, &mut Rng::new(seed), no_slide);
    let mut estimator = TactileEstimator::new(config.clone()).unwrap();
    (run(&mut estimator, &truth, &T1), truth)
}

/// θ̂_O − θ_O after every sample.
fn angle_errors(estimates: &[Estimate], truth: &[Truth]) -> Vec<f64> {
    estimates
        .iter()
        .zip(truth)
        .map(|(e, t)| e.theta_o_rad - t.theta_o_rad)
        .collect()
}

fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// Fraction of samples after the first 20 whose ±1.96σ band holds the truth.
fn coverage(estimates: &[Estimate], truth: &[Truth]) -> (usize, usize) {
    let covered = estimates
        .iter()
        .zip(truth)
        .skip(20)
        .filter(|(e, t)| (e.theta_o_rad - t.theta_o_rad).abs() <= 1.96 * e.theta_o_std_rad)
        .count();
    (covered, estimates.len() - 20)
}

fn all_finite(e: &Estimate) -> bool {
    [
        e.time_s,
        e.theta_o_rad,
        e.theta_o_std_rad,
        e.size_m[0],
        e.size_m[1],
        e.size_std_m[0],
        e.size_std_m[1],
        e.pivot_m[0],
        e.pivot_m[1],
        e.pivot_x_std_m,
        e.rms_residual_m,
        e.residual_sigma,
    ]
    .iter()
    .all(|v| v.is_finite())
}

/// Test 1. Noise-free data, a prior 2 cm off in both sides (0.12 × 0.13 m) and weak
/// (σ = 1 m). The orientation of r_O is pinned by one sample only (the gauge sample 0), so a
/// prior competes with one measurement, not with m of them: its bias on every θ̂_O is
/// ≈ (σ_meas/σ_r)² × (the prior's diagonal-angle error, 0.16 rad) and does not decay with m.
/// With the default σ_r = 5 cm that is 3e-5 rad (negligible against the 2e-3 rad noise); a
/// noise-free 1e-6 check needs the weak prior.
#[test]
fn noise_free_history_is_recovered_to_1e6() {
    let config = EstimatorConfig {
        prior_size_m: [0.12, 0.13],
        prior_size_std_m: 1.0,
        prior_pivot_std_m: 1.0,
        ..EstimatorConfig::default()
    };
    for tool in [T1, T2] {
        let truth = history(&tool, Noise::NONE, &mut Rng::new(1), no_slide);
        let mut estimator = TactileEstimator::new(config.clone()).unwrap();
        let estimates = run(&mut estimator, &truth, &tool);
        let latest = angle_errors(&estimates, &truth);
        // The first samples span too short an arc to fit the circle exactly (1.5e-6 at k = 10).
        let max_latest = latest[20..].iter().fold(0.0_f64, |m, e| m.max(e.abs()));
        let max_history = estimator
            .angle_history()
            .zip(&truth)
            .map(|((_, theta), t)| (theta - t.theta_o_rad).abs())
            .fold(0.0_f64, f64::max);
        let last = estimates.last().unwrap();
        let size_error = (last.size_m[0] - SIZE_M[0])
            .abs()
            .max((last.size_m[1] - SIZE_M[1]).abs());
        println!(
            "noise-free {tool:?}: latest θ_O max err {max_latest:.2e} rad (k ≥ 20), every sample \
             {max_history:.2e} rad, size {size_error:.2e} m, pivot {:.2e} m",
            last.pivot_m[0].abs()
        );
        assert!(
            max_latest < 1e-6 && max_history < 1e-6,
            "{max_latest:e} {max_history:e}"
        );
        assert!(size_error < 1e-6 && last.pivot_m[0].abs() < 1e-6);
        assert_eq!(last.pivot_m[1], 0.0);
        assert!(!estimates.iter().any(|e| e.slip_detected));
    }
}

/// Test 2. MODEL.md §3.5 noise: θ_O error RMS < 1° per run; the ±1.96σ band holds the
/// truth at ≥ 90 % of the samples after the first 20, pooled over 8 noise seeds; and no
/// slip flag without slip. Both noise models are checked; the default one (lever arm) is
/// the more accurate (0.13-0.15° vs 0.21-0.33° RMS).
#[test]
fn noisy_history_error_band_and_no_false_slip() {
    for (name, config) in [
        ("lever-arm", EstimatorConfig::default()),
        ("isotropic", isotropic()),
    ] {
        let (mut covered, mut counted, mut worst_rms) = (0, 0, 0.0_f64);
        for seed in SEEDS {
            let (estimates, truth) = estimate_run(&config, Noise::model(), seed);
            let error_rms = rms(&angle_errors(&estimates, &truth));
            let (c, n) = coverage(&estimates, &truth);
            worst_rms = worst_rms.max(error_rms);
            covered += c;
            counted += n;
            assert!(
                error_rms < 1f64.to_radians(),
                "{name} seed {seed}: {error_rms}"
            );
            let flags = estimates.iter().filter(|e| e.slip_detected).count();
            assert_eq!(flags, 0, "{name} seed {seed}: false slip flags");
        }
        let share = covered as f64 / counted as f64;
        println!(
            "{name}: worst θ_O error RMS {:.3}°, 95 % band coverage {share:.3}",
            worst_rms.to_degrees()
        );
        assert!(share >= 0.90, "{name}: coverage {share}");
    }
}

/// Test 3. 20 % tactile dropouts (θ_S = NaN), some non-finite encoder readings, one NaN
/// p_S, one NaN time and a missing first sample: no estimate is ever non-finite, every bad
/// sample is counted in `skipped` and the accuracy holds.
#[test]
fn missing_and_non_finite_samples_are_skipped() {
    let mut truth = history(&T1, Noise::model(), &mut Rng::new(99), no_slide);
    let mut rng = Rng::new(5);
    let mut bad = 0;
    for (k, t) in truth.iter_mut().enumerate() {
        let m = &mut t.measurement;
        let spoiled = match k {
            0 => corrupt(m, |m| m.theta_s_rad = f64::NAN),
            150 => corrupt(m, |m| m.p_s_m[0] = f64::NAN),
            151 => corrupt(m, |m| m.time_s = f64::NAN),
            _ if k % 37 == 0 => corrupt(m, |m| m.theta_g_rad = f64::INFINITY),
            _ if rng.unit() < 0.2 => corrupt(m, |m| m.theta_s_rad = f64::NAN),
            _ => false,
        };
        bad += usize::from(spoiled);
    }
    let mut estimator = TactileEstimator::new(EstimatorConfig::default()).unwrap();
    assert_eq!(
        estimator.push(&truth[0].measurement, &T1).unwrap_err(),
        EstimatorError::NoEstimate
    );
    let mut errors = Vec::new();
    let mut estimated = false;
    for t in &truth[1..] {
        // Until a first good sample arrives there is nothing to report.
        let e = match estimator.push(&t.measurement, &T1) {
            Err(EstimatorError::NoEstimate) if !estimated => continue,
            e => e.unwrap(),
        };
        estimated = true;
        assert!(all_finite(e), "{e:?}");
        if e.time_s == t.measurement.time_s {
            errors.push(e.theta_o_rad - t.theta_o_rad);
        }
    }
    let last = estimator.estimate().unwrap();
    println!(
        "dropouts: {} skipped of {}, θ_O error RMS {:.3}°",
        last.skipped,
        truth.len(),
        rms(&errors).to_degrees()
    );
    assert_eq!(last.skipped, bad);
    assert_eq!(last.samples, truth.len() - bad);
    assert!(bad > 60 && rms(&errors) < 1f64.to_radians());
}

/// Finite but absurd readings: a 1e200 m one is skipped, a 10 m one is taken as data; the
/// estimate stays finite and flags the inconsistency as slip.
#[test]
fn extreme_readings_never_give_non_finite_estimates() {
    let truth = history(&T1, Noise::model(), &mut Rng::new(2), no_slide);
    let mut estimator = TactileEstimator::new(EstimatorConfig::default()).unwrap();
    run(&mut estimator, &truth[..30], &T1);
    for p_s_x_m in [1e200, 10.0, 10.0] {
        let m = Measurement {
            p_s_m: [p_s_x_m, 0.2],
            ..truth[30].measurement
        };
        let e = estimator.push(&m, &T1).unwrap();
        assert!(all_finite(e), "{e:?}");
    }
    let e = estimator.estimate().unwrap();
    assert_eq!((e.skipped, e.samples), (1, 32));
    assert!(e.slip_detected);
}

fn corrupt(m: &mut Measurement, spoil: impl Fn(&mut Measurement)) -> bool {
    spoil(m);
    true
}

/// Test 4. A slides: p_A,x = (k − s) mm for k > s (1 mm per 0.5 s sample), default config,
/// 8 noise seeds. What is asserted, as samples after the slide starts (= mm slid):
/// * s = 40 (θ_O ≈ 0.1 rad): flagged within 7 samples, i.e. within 4 samples (2 s) of the
///   slide reaching 3 mm (observed 5-7);
/// * s = 300 (θ_O ≈ 0.75 rad): within 6 samples (observed 4-5);
/// * s = 200 (θ_O ≈ 0.5 rad): within 11 samples (observed 7-10). Here AB is 5° from
///   vertical (the balance angle is 0.588 rad), so a horizontal slide of A moves B almost
///   along its arc and the per-sample angle absorbs 99.6 % of it; only cos(θ_O + atan(h/w))
///   ≈ 9 % of the slide shows in the residual. No residual test can do much better there.
/// * never before the slide starts.
///
/// The isotropic model (3σ = 2.1 mm against a no-slip residual of 0.1-0.5 mm) needs 8-9,
/// 28-30 and 17 samples.
#[test]
fn sliding_pivot_is_flagged() {
    for (start, bound) in [(40, 7), (200, 11), (300, 6)] {
        let mut delays = Vec::new();
        for seed in SEEDS {
            let slide = |k: usize| k.saturating_sub(start) as f64 * 1e-3;
            let truth = history(&T1, Noise::model(), &mut Rng::new(seed), slide);
            let mut estimator = TactileEstimator::new(EstimatorConfig::default()).unwrap();
            let estimates = run(&mut estimator, &truth, &T1);
            let first = estimates.iter().position(|e| e.slip_detected);
            let delay = first.map_or(usize::MAX, |k| k.saturating_sub(start));
            assert!(
                first.is_some_and(|k| k > start),
                "slide after {start}, seed {seed}: {first:?}"
            );
            delays.push(delay);
        }
        println!("slide after sample {start}: flagged after {delays:?} samples");
        assert!(
            delays.iter().all(|&d| d <= bound),
            "slide after {start}: {delays:?}"
        );
    }
}

/// Test 5. A window of 40 samples (sample 0 plus the latest 39): θ_O errors within 25 % of
/// the full history's, at most 40 samples per fit and at most 10 iterations per update
/// once past the first 20 samples, so an update costs O(40) whatever m is. (The window
/// needs about one iteration more than the full history: its shorter arc pins φ less, so
/// the terms Gauss-Newton leaves out weigh more.) Measured on this machine (release): the
/// full history takes 10 µs per update at m = 50 and 70-80 µs at m = 400, the window
/// 9-10 µs throughout.
#[test]
fn sliding_window_matches_full_history_at_bounded_cost() {
    let window = EstimatorConfig {
        window: Some(40),
        ..EstimatorConfig::default()
    };
    let late_mean =
        |e: &[Estimate]| e[300..].iter().map(|e| e.iterations).sum::<usize>() as f64 / 100.0;
    let worst = |e: &[Estimate]| e[20..].iter().map(|e| e.iterations).max().unwrap_or(0);
    let (mut full_sq, mut window_sq) = (0.0, 0.0);
    for seed in SEEDS {
        let (full, truth) = estimate_run(&EstimatorConfig::default(), Noise::model(), seed);
        let (windowed, _) = estimate_run(&window, Noise::model(), seed);
        full_sq += rms(&angle_errors(&full, &truth)).powi(2);
        window_sq += rms(&angle_errors(&windowed, &truth)).powi(2);
        assert!(windowed.iter().all(|e| e.fit_samples <= 40));
        println!(
            "seed {seed}: iterations per update, k 300-400 mean (max after k = 20): full {:.1} \
             ({}), window {:.1} ({})",
            late_mean(&full),
            worst(&full),
            late_mean(&windowed),
            worst(&windowed)
        );
        assert!(worst(&full) <= 10 && worst(&windowed) <= 10);
    }
    let (full_rms, window_rms) = ((full_sq / 8.0).sqrt(), (window_sq / 8.0).sqrt());
    println!(
        "θ_O error RMS: full history {:.3}°, window 40 {:.3}°",
        full_rms.to_degrees(),
        window_rms.to_degrees()
    );
    assert!(window_rms < 1.25 * full_rms);
}

/// Test 6. Every bad setting is refused with its field name.
#[test]
fn invalid_config_names_the_field() {
    type Spoil = fn(&mut EstimatorConfig);
    let cases: [(&str, Spoil); 9] = [
        ("measurement_std_m", |c| c.measurement_std_m = f64::NAN),
        ("measurement_std_m", |c| c.measurement_std_m = 0.0),
        ("prior_size_std_m", |c| c.prior_size_std_m = -0.01),
        ("tool_angle_std_rad", |c| c.tool_angle_std_rad = -1e-3),
        ("prior_pivot_std_m", |c| c.prior_pivot_std_m = f64::INFINITY),
        ("window", |c| c.window = Some(0)),
        ("window", |c| c.window = Some(1)),
        ("floor_height_m", |c| c.floor_height_m = f64::NAN),
        ("max_iterations", |c| c.max_iterations = 0),
    ];
    for (field, spoil) in cases {
        let mut config = EstimatorConfig::default();
        spoil(&mut config);
        let err = TactileEstimator::new(config).unwrap_err();
        assert_eq!(err.field(), Some(field), "{err}");
        assert!(err.to_string().contains(field));
    }
    assert!(TactileEstimator::new(EstimatorConfig::default()).is_ok());
    let mut estimator = TactileEstimator::new(EstimatorConfig::default()).unwrap();
    let tool = super::ToolKinematics {
        grasp_m: [f64::NAN, -0.2],
        gamma_rad: 0.0,
    };
    let m = history(&T1, Noise::NONE, &mut Rng::new(1), no_slide)[0].measurement;
    assert_eq!(
        estimator.push(&m, &tool).unwrap_err().field(),
        Some("tool.grasp_m")
    );
}

/// An empty estimator has no estimate; reset forgets everything and restarts the gauge.
#[test]
fn reset_restarts_from_a_new_gauge_sample() {
    let truth = history(&T1, Noise::NONE, &mut Rng::new(1), no_slide);
    let mut estimator = TactileEstimator::new(EstimatorConfig::default()).unwrap();
    assert!(estimator.estimate().is_none());
    run(&mut estimator, &truth[..50], &T1);
    estimator.reset();
    assert!(estimator.estimate().is_none() && estimator.angle_history().count() == 0);
    let first = estimator.push(&truth[0].measurement, &T1).unwrap();
    assert_eq!(
        (first.theta_o_rad, first.theta_o_std_rad, first.samples),
        (0.0, 0.0, 1)
    );
}

/// The history of [`history`] with a contact event at sample `at`: the knock turns the
/// tool 1.5° in the grasp (θ_S, with θ_G such that θ_T is unchanged) and B lands `offset_m`
/// along the tip face (x_T), so the grasp sits that much further from B from then on.
fn knocked_history(seed: u64, at: usize, offset_m: f64) -> Vec<Truth> {
    let mut truth = history(&T1, Noise::model(), &mut Rng::new(seed), no_slide);
    for t in truth.iter_mut().skip(at) {
        let m = &mut t.measurement;
        let theta_t = m.theta_g_rad + m.theta_s_rad + T1.gamma_rad;
        let shift = crate::planar::rotate(theta_t, [offset_m, 0.0]);
        m.p_s_m = [m.p_s_m[0] + shift[0], m.p_s_m[1] + shift[1]];
        m.theta_s_rad += 1.5f64.to_radians();
        m.theta_g_rad -= 1.5f64.to_radians();
    }
    truth
}

/// A contact event (a knock that moves B 2 mm along the tip face, as Table II's D2 does)
/// biases θ̂_O by ≈ 2 mm / |r_O| = 0.6°: the fit's own band (residual inflation included)
/// holds the truth in only 61-74 % of the later samples. The event is declared within two
/// samples of the knock, and from then on the fit estimates B's place on the face with the
/// rest, its doubt included in σ: ≥ 90 % covered. Without the knock no event is declared on 8 noise seeds.
#[test]
fn a_contact_event_widens_the_band_to_cover_the_offset_it_causes() {
    const AT: usize = 200;
    let run_with = |config: &EstimatorConfig, truth: &[Truth]| {
        let mut estimator = TactileEstimator::new(config.clone()).unwrap();
        run(&mut estimator, truth, &T1)
    };
    let covered_after = |estimates: &[Estimate], truth: &[Truth]| {
        let (inside, n) =
            estimates
                .iter()
                .zip(truth)
                .skip(AT)
                .fold((0, 0), |(inside, n), (e, t)| {
                    let ok = (e.theta_o_rad - t.theta_o_rad).abs() <= 1.96 * e.theta_o_std_rad;
                    (inside + ok as usize, n + 1)
                });
        inside as f64 / n as f64
    };
    let config = EstimatorConfig::default();
    let no_doubt = EstimatorConfig {
        contact_offset_std_m: 0.0,
        ..config.clone()
    };
    for seed in SEEDS {
        let quiet = history(&T1, Noise::model(), &mut Rng::new(seed), no_slide);
        let estimates = run_with(&config, &quiet);
        assert_eq!(
            estimates.last().unwrap().contact_event_s,
            None,
            "seed {seed}"
        );
        let knocked = knocked_history(seed, AT, 2e-3);
        let estimates = run_with(&config, &knocked);
        let event = estimates.last().unwrap().contact_event_s;
        // θ_S's step is confirmed by a later sample (noise can hide it in one).
        let knock_s = knocked[AT].measurement.time_s;
        let event = event.unwrap_or_else(|| panic!("seed {seed}: no event"));
        assert!(
            (knock_s..=knock_s + 2.0).contains(&event),
            "seed {seed}: {event}"
        );
        let with_doubt = covered_after(&estimates, &knocked);
        let without = covered_after(&run_with(&no_doubt, &knocked), &knocked);
        assert!(with_doubt >= 0.9, "seed {seed}: {with_doubt}");
        assert!(without < 0.8, "seed {seed}: {without}");
    }
}

/// After the event the fit estimates d, B's place on the tip face: the face turns against
/// B's arc as the tool swings (δ from 133° to 165° after the knock), so the geometry pins
/// d, and θ̂_O loses the bias d / |r_O| that a fixed contact point would give it. 30 s after
/// the knock d̂ is within 3σ of the truth; at the end σ_d is a fraction of its prior.
#[test]
fn a_contact_event_estimates_where_b_sits_on_the_tip_face() {
    const AT: usize = 200;
    let config = EstimatorConfig {
        estimate_contact_offset: true,
        ..EstimatorConfig::default()
    };
    for seed in SEEDS {
        for offset_m in [2e-3, -3e-3, 5e-3] {
            let knocked = knocked_history(seed, AT, offset_m);
            let mut estimator = TactileEstimator::new(config.clone()).unwrap();
            let estimates = run(&mut estimator, &knocked, &T1);
            // knocked_history moves the grasp by +offset along x_T: B sits at d = −offset.
            let within = |e: &Estimate| {
                (e.contact_offset_m + offset_m).abs() <= 3.0 * e.contact_offset_std_m
            };
            let (soon, last) = (&estimates[AT + 60], estimates.last().unwrap());
            assert!(
                within(soon) && within(last),
                "seed {seed}, {offset_m}: {soon:?} {last:?}"
            );
            assert!(last.contact_offset_std_m < 0.1 * config.contact_offset_std_m);
            let error = (last.theta_o_rad - knocked.last().unwrap().theta_o_rad).abs();
            assert!(error < 3.0 * last.theta_o_std_rad, "seed {seed}: {error}");
        }
    }
}
