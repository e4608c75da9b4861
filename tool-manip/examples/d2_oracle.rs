//! Diagnostic (not a controller): could *any* reaction after the Disturbance 2 knock
//! starts have kept the contact? The open loop is replayed, and from `t_react` on a fixed
//! correction is added to its command: the gripper pressed towards the tip along the tool
//! axis by `press` metres and/or rotated by `rotate` degrees. The grid covers corrections
//! far larger than any MPC step. A trial that no correction saves from `t_react` on is lost
//! to the knock itself.
//!
//! `cargo run --release -p tool-manip --example d2_oracle -- SEED [T_KNOCK F_KNOCK]`

use tool_manip::experiments::d2_knock_trial;
use tool_manip::mechanics::TH_T;
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::plant::GripperCommand;
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{run_trial, Controller, OpenLoopController, Reference, Sensed};

struct Corrected {
    inner: OpenLoopController,
    reference: Reference,
    t_react: f64,
    press_m: f64,
    rotate_rad: f64,
}

impl Controller for Corrected {
    fn command(&mut self, time_s: f64, _sensed: &Sensed<'_>) -> GripperCommand {
        let mut c = self.inner.command(time_s);
        if time_s + 1e-9 >= self.t_react {
            let theta_t = self.reference.at(time_s)[TH_T];
            // The tool points from the grasp to the tip along +y of Σ_T.
            let axis = [-theta_t.sin(), theta_t.cos()];
            c.pose[0] += self.press_m * axis[0];
            c.pose[1] += self.press_m * axis[1];
            c.pose[2] += self.rotate_rad;
        }
        c
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seed: u64 = args.first().map_or(4, |s| s.parse().expect("SEED"));
    let t_knock: f64 = args.get(1).map_or(150.0, |s| s.parse().expect("T_KNOCK"));
    let f_knock: f64 = args.get(2).map_or(-1.10, |s| s.parse().expect("F_KNOCK"));
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).expect("P0 plans");
    let mut c = d2_knock_trial(&s, seed, t_knock, f_knock).expect("trial");
    c.duration_s = Some(t_knock + 3.5);
    println!("seed {seed}, knock {f_knock} N at {t_knock} s; outcome per correction from t_react");
    for t_react in [t_knock, t_knock + 0.15, t_knock + 0.3, t_knock + 0.4] {
        let mut saved = Vec::new();
        let mut tried = 0;
        for press_mm in [0.0, 2.0, 5.0, 10.0, -2.0, -5.0] {
            for rotate_deg in [0.0f64, 1.0, 2.0, 4.0, -1.0, -2.0, -4.0] {
                tried += 1;
                let r = run_trial(&s, &p, &c, |s, reference, start| {
                    Ok(Box::new(Corrected {
                        inner: OpenLoopController::new(s, reference.clone(), start),
                        reference,
                        t_react,
                        press_m: press_mm * 1e-3,
                        rotate_rad: rotate_deg.to_radians(),
                    }))
                })
                .expect("trial runs");
                // Survival of the knock: no failure within 3 s after it.
                let failed_early = r.summary.failure_time_s.is_some_and(|t| t < t_knock + 3.0);
                if !failed_early {
                    saved.push(format!("press {press_mm} mm, rotate {rotate_deg}°"));
                }
            }
        }
        println!(
            "t_react = {t_react:.2} s: {} of {tried} corrections survive the knock{}{}",
            saved.len(),
            if saved.is_empty() { "" } else { ": " },
            saved.join("; ")
        );
    }
}
