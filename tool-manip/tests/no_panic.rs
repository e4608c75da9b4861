//! No input reachable from the CLI or a public constructor panics: scenario overrides of every
//! key with hostile values, disturbance specs, trial settings, shard specs, journals and the
//! public constructors each give `Ok` or a typed error.

use proptest::prelude::*;
use proptest::test_runner::Config;

use tool_manip::experiments::{read_journal, run_controller, ControllerKind, Shard, TrialOutcome};
use tool_manip::mechanics::NV;
use tool_manip::planner::{Plan, TrajectoryNlp};
use tool_manip::scenario::{keys, Scenario, ScenarioError, MAX_KNOTS};
use tool_manip::simulation::{parse_disturbance, Reference, TrialConfig, TrialError};

/// Numbers that break naive code: non-finite, huge, tiny, negative, zero.
fn hostile_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(0.0),
        Just(-0.0),
        -1e3..1e3f64,
        proptest::num::f64::ANY,
    ]
}

/// A TOML rendering of `x` (TOML spells the non-finite values nan and inf).
fn toml_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

/// A value for any key: a number, a pair, a huge integer, a string or junk.
fn hostile_value() -> impl Strategy<Value = String> {
    prop_oneof![
        hostile_f64().prop_map(toml_number),
        (hostile_f64(), hostile_f64()).prop_map(|(a, b)| format!(
            "[{}, {}]",
            toml_number(a),
            toml_number(b)
        )),
        any::<u64>().prop_map(|n| n.to_string()),
        Just("18446744073709551615".to_owned()),
        Just("\"O3\"".to_owned()),
        "[a-z=\\[\\],.0-9]{0,12}",
    ]
}

fn key() -> impl Strategy<Value = &'static str> {
    let all: Vec<&'static str> = keys().map(|k| k.key()).collect();
    proptest::sample::select(all)
}

/// Disturbance-like specs built from the grammar's pieces, plus junk.
fn disturbance_spec() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        hostile_f64().prop_map(|x| format!("{x}")),
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("1e9".to_owned()),
        Just("-5".to_owned()),
        Just("x".to_owned()),
        Just(String::new()),
    ];
    let field = (
        prop_oneof![
            Just("t"),
            Just("F"),
            Just("T"),
            Just("dir"),
            Just("at"),
            Just("zz")
        ],
        number.clone(),
        proptest::option::of(number.clone()),
    )
        .prop_map(|(k, v, second)| match second {
            Some(w) => format!("{k}={v},{w}"),
            None => format!("{k}={v}"),
        });
    prop_oneof![
        (
            number.clone(),
            prop_oneof![Just("deg"), Just("rad"), Just("")],
            proptest::option::of("[a-z:]{0,6}")
        )
            .prop_map(|(n, unit, junk)| format!("slip:{n}{unit}{}", junk.unwrap_or_default())),
        (
            prop_oneof![Just("push:object"), Just("knock:tool"), Just("push:tool")],
            proptest::collection::vec(field, 0..5)
        )
            .prop_map(|(head, fields)| {
                std::iter::once(head.to_owned())
                    .chain(fields)
                    .collect::<Vec<_>>()
                    .join(":")
            }),
        ".{0,30}",
    ]
}

fn plan_with(knots: Vec<[f64; NV]>, knot_period_s: f64) -> Plan {
    Plan {
        knots,
        knot_period_s,
        objective: 0.0,
        tracking_cost: 0.0,
        force_cost: 0.0,
        status: ipopt::Status::SolveSucceeded,
        iterations: 0,
        solve_time_s: 0.0,
        max_equality_residual: 0.0,
        max_inequality_violation: 0.0,
        stats: Default::default(),
    }
}

proptest! {
    #![proptest_config(Config { cases: 256, ..Config::default() })]

    #[test]
    fn overrides_of_every_key_are_ok_or_a_typed_error(
        sets in proptest::collection::vec((key(), hostile_value()), 1..4)
    ) {
        let mut s = Scenario::p0();
        let mut applied = true;
        for (k, v) in &sets {
            applied &= s.apply_override(&format!("{k}={v}")).is_ok();
        }
        // Whatever was applied, validation answers, and a valid scenario builds its NLP.
        if applied && s.validate().is_ok() {
            prop_assert!(TrajectoryNlp::new(&s).is_ok());
        }
    }

    #[test]
    fn disturbance_specs_are_ok_or_a_typed_error(spec in disturbance_spec()) {
        let s = Scenario::p0();
        if let Ok(d) = parse_disturbance(&spec, &s) {
            let mut c = TrialConfig::new(&s);
            c.disturbances.push(d);
            // Accepted specs are checked against the run's length before it starts.
            let _ = c.check(200.0);
        }
    }

    #[test]
    fn trial_settings_are_checked_not_trusted(
        duration in proptest::option::of(hostile_f64()),
        estimator in hostile_f64(),
        post in hostile_f64(),
        plan_duration in hostile_f64(),
    ) {
        let mut c = TrialConfig::new(&Scenario::p0());
        c.duration_s = duration;
        c.estimator_period_s = estimator;
        c.post_failure_s = post;
        if let Ok(d) = c.check(plan_duration) {
            prop_assert!(d.is_finite() && d > 0.0 && d <= tool_manip::simulation::MAX_TRIAL_S);
        }
    }

    #[test]
    fn references_of_any_plan_answer(
        knots in proptest::collection::vec(proptest::array::uniform9(hostile_f64()), 0..4),
        period in hostile_f64(),
        t in hostile_f64(),
    ) {
        let reference = Reference::new(&plan_with(knots, period));
        let _ = reference.at(t);
        let _ = reference.duration_s();
    }

    #[test]
    fn horizons_of_any_length_are_ok_or_an_error(knots in any::<usize>()) {
        let mut s = Scenario::p0();
        s.task.knots = knots;
        match TrajectoryNlp::new(&s) {
            Ok(nlp) => prop_assert_eq!(nlp.knots(), knots + 1),
            Err(e) => {
                let invalid = matches!(e, ScenarioError::Invalid { .. });
                prop_assert!(invalid, "{}", e);
            }
        }
        prop_assert!(knots <= MAX_KNOTS || TrajectoryNlp::new(&s).is_err());
    }

    #[test]
    fn shard_specs_are_ok_or_a_typed_error(spec in ".{0,12}", i in 0usize..20, n in 0usize..20) {
        let _ = spec.parse::<Shard>();
        let parsed = format!("{i}/{n}").parse::<Shard>();
        prop_assert_eq!(parsed.is_ok(), n > 0 && i < n);
    }

    #[test]
    fn journals_of_any_bytes_are_ok_or_a_typed_error(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let path = std::env::temp_dir().join(format!("tm-journal-prop-{}", std::process::id()));
        std::fs::write(&path, &bytes).unwrap();
        let _ = read_journal::<TrialOutcome>(&path);
        let _ = std::fs::remove_file(&path);
    }
}

#[test]
fn a_wrong_initial_point_length_is_an_error() {
    let mut nlp = TrajectoryNlp::new(&Scenario::p0()).unwrap();
    let n = nlp.initial_point_ref().len();
    let e = nlp.set_initial_point(vec![0.0; 3]).unwrap_err();
    assert_eq!((e.expected, e.got), (n, 3));
    assert!(nlp.set_initial_point(vec![0.0; n]).is_ok());
}

#[test]
fn run_controller_refuses_empty_plans_and_endless_runs() {
    let s = Scenario::p0();
    let c = TrialConfig::new(&s);
    let empty = plan_with(Vec::new(), 1.25);
    let e = run_controller(&s, &empty, &c, ControllerKind::OpenLoop).unwrap_err();
    assert!(
        matches!(&e, TrialError::Invalid { what: "plan", .. }),
        "{e}"
    );
    let two = plan_with(vec![[0.0; NV]; 2], 1.25);
    let mut endless = c.clone();
    endless.duration_s = Some(f64::INFINITY);
    let e = run_controller(&s, &two, &endless, ControllerKind::OpenLoop).unwrap_err();
    assert!(
        matches!(
            &e,
            TrialError::Invalid {
                what: "duration_s",
                ..
            }
        ),
        "{e}"
    );
    assert!(Reference::new(&empty).at(1.0)[0].is_nan());
}
