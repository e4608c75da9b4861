//! Prints the ±10 % randomisation of Table II's trials (μ_A, μ_B, m_O, m_T, grip force
//! factor) for seeds FIRST..LAST: `cargo run --release -p tool-manip --example
//! trial_params -- 0 19`.

use tool_manip::plant::randomized;
use tool_manip::scenario::Scenario;

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("seed"))
        .collect();
    let (first, last) = (
        args.first().copied().unwrap_or(0),
        args.get(1).copied().unwrap_or(19),
    );
    let s = Scenario::p0();
    println!("seed mu_a mu_b m_o_kg m_t_kg grip_factor");
    for seed in first..=last {
        let r = randomized(&s, seed);
        println!(
            "{seed} {:.3} {:.3} {:.3} {:.4} {:.3}",
            r.scenario.floor.mu,
            r.scenario.tool.mu,
            r.scenario.object.mass_kg,
            r.scenario.tool.mass_kg,
            r.grip_force_factor
        );
    }
}
