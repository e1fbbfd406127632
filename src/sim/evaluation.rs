//! A campaign run one scenario at a time, so a caller that must report progress (the page's
//! evaluation worker) can stop between scenarios. The same scenarios in the same order as
//! [`campaign::run_with`], so its rows equal the CLI's `overtake campaign`.

use std::sync::Arc;

use super::campaign::{self, CampaignSpec, Outcome, Row};
use super::{Mode, Setup, WeightSelector};

/// Most scenarios per mode the page accepts (the CLI allows more; a browser tab does not have
/// the hours a large campaign takes).
pub const MAX_SCENARIOS: usize = 1000;

/// A campaign in progress: the next (mode, index) to run and the outcomes so far.
pub struct Evaluation {
    setup: Arc<Setup>,
    spec: CampaignSpec,
    selector: Option<Arc<dyn WeightSelector>>,
    /// Outcomes per mode, in `spec.modes` order.
    outcomes: Vec<Vec<Outcome>>,
    /// Scenarios run so far over all modes.
    done: usize,
}

impl Evaluation {
    /// A campaign of `spec` on `setup` (its `threads` is ignored: one scenario per call).
    /// Errors name the field: `scenarios` outside 1..=[`MAX_SCENARIOS`], no `modes`, or mode
    /// `rl` without a `selector`.
    pub fn new(
        setup: Arc<Setup>,
        spec: CampaignSpec,
        selector: Option<Arc<dyn WeightSelector>>,
    ) -> Result<Evaluation, String> {
        if !(1..=MAX_SCENARIOS).contains(&spec.scenarios) {
            return Err(format!("scenarios is {}, must be within 1..={MAX_SCENARIOS}", spec.scenarios));
        }
        if spec.modes.is_empty() {
            return Err("modes is empty, choose at least one of nr, ag, cd, rl".to_owned());
        }
        if spec.modes.contains(&Mode::Rl) && selector.is_none() {
            return Err("modes has rl but no policy is loaded to select the weights".to_owned());
        }
        let outcomes = spec.modes.iter().map(|_| Vec::with_capacity(spec.scenarios)).collect();
        Ok(Evaluation { setup, spec, selector, outcomes, done: 0 })
    }

    /// Scenarios in all (modes × scenarios per mode).
    pub fn total(&self) -> usize {
        self.spec.modes.len() * self.spec.scenarios
    }

    /// Scenarios run so far.
    pub fn done(&self) -> usize {
        self.done
    }

    /// True once every scenario has run.
    pub fn finished(&self) -> bool {
        self.done >= self.total()
    }

    /// The name of the selector mode rl runs with (e.g. `overtake-rl.safetensors + shield 4 s`),
    /// `None` without mode rl.
    pub fn selector_name(&self) -> Option<&str> {
        self.selector.as_deref().map(|s| s.name())
    }

    /// Runs the next scenario (mode-major, as the CLI); false when there was none left.
    pub fn run_next(&mut self) -> Result<bool, String> {
        if self.finished() {
            return Ok(false);
        }
        let (m, index) = (self.done / self.spec.scenarios, self.done % self.spec.scenarios);
        let sc = campaign::scenario(&self.setup, &self.spec, self.spec.modes[m], index);
        let outcome = campaign::run_scenario(&self.setup, &sc, self.selector.as_ref())?;
        self.outcomes[m].push(outcome);
        self.done += 1;
        Ok(true)
    }

    /// The Table I rows of the modes whose scenarios have all run, in `spec.modes` order.
    pub fn rows(&self) -> Vec<Row> {
        self.spec
            .modes
            .iter()
            .zip(&self.outcomes)
            .filter(|(_, o)| o.len() == self.spec.scenarios)
            .map(|(mode, o)| campaign::row(mode, o))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::PlannerConfig;
    use crate::sim::OpponentKind;
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn oval() -> Arc<Setup> {
        let track = shipped::shipped("oval").unwrap().unwrap();
        Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap())
    }

    fn spec(scenarios: usize, modes: Vec<Mode>) -> CampaignSpec {
        CampaignSpec { scenarios, seed: 1, opponent: OpponentKind::Raceline, modes, threads: 1 }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn one_scenario_at_a_time_gives_the_campaign_rows() {
        let setup = oval();
        let spec = spec(2, vec![Mode::Nr, Mode::Cd]);
        let mut evaluation = Evaluation::new(Arc::clone(&setup), spec.clone(), None).unwrap();
        assert_eq!(evaluation.total(), 4);
        while evaluation.run_next().unwrap() {
            assert!(evaluation.rows().len() <= 2);
        }
        assert_eq!((evaluation.done(), evaluation.finished()), (4, true));
        let outcomes = campaign::run(&setup, &spec).unwrap();
        let rows: Vec<Row> = spec.modes.iter().zip(&outcomes).map(|(m, o)| campaign::row(m, o)).collect();
        assert_eq!(evaluation.rows(), rows);
        assert!(!evaluation.run_next().unwrap());
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn bad_specs_are_errors_naming_the_field() {
        let setup = oval();
        for (spec, field) in [
            (spec(0, vec![Mode::Nr]), "scenarios is 0"),
            (spec(MAX_SCENARIOS + 1, vec![Mode::Nr]), "scenarios is 1001"),
            (spec(2, vec![]), "modes is empty"),
            (spec(2, vec![Mode::Rl]), "modes has rl"),
        ] {
            let err = Evaluation::new(Arc::clone(&setup), spec, None).err().unwrap();
            assert!(err.starts_with(field), "{err}");
        }
    }
}
