//! Turns `--scenario` and `--set` into a validated scenario.

use tool_manip::scenario::Scenario;

use crate::cli::ScenarioArgs;
use crate::error::CliError;

/// The file (or P0), every `--set` in order, then validation. Errors name the file and line,
/// the override, or the key.
pub fn load_scenario(args: &ScenarioArgs) -> Result<Scenario, CliError> {
    let mut scenario = match &args.scenario {
        Some(path) => Scenario::from_file(path)?,
        None => Scenario::p0(),
    };
    apply_overrides(&mut scenario, &args.overrides.set)?;
    scenario.validate()?;
    Ok(scenario)
}

/// Applies `key=value` overrides in order; the first bad one stops with its error.
pub fn apply_overrides(scenario: &mut Scenario, overrides: &[String]) -> Result<(), CliError> {
    for spec in overrides {
        scenario.apply_override(spec)?;
    }
    Ok(())
}
