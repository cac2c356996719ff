//! Learner training speed: one v2dn training on MUSEUM, 5 robots
//! (`rmures bench --what training`), forward and backward passes included.

use super::museum_scenario;
use crate::algo::learners::vdn::{LearnerParams, Trainer};
use crate::algo::PrepareContext;
use crate::model::{ExecFailures, FailedRobots, FailureModel};
use crate::nn::TeamMixer;

/// Training throughput on MUSEUM (5 robots at depot 1, pre-deployment
/// `rho = 0.2`, paper target protocol): trains v2dn for `epochs` epochs and
/// reports the wall time and robot-steps per second (including backward).
pub fn report(epochs: u64) -> anyhow::Result<String> {
    let failure = FailureModel {
        predeployment: vec![0.2; 5],
        in_execution: ExecFailures::PerStep(vec![0.0; 5]),
        failed_robots: FailedRobots::Withdraw,
    };
    let s = museum_scenario(5, failure)?;
    let params = LearnerParams {
        epochs,
        ..LearnerParams::default()
    };
    let ctx = PrepareContext {
        seed: 1,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let mut tr = Trainer::new(
        &s,
        &params,
        TeamMixer::LogSumExp { temperature: 1.0 },
        true,
        &ctx,
    );
    let log = tr.train();
    let secs = t0.elapsed().as_secs_f64();
    let steps = log.total_robot_steps();
    Ok(format!(
        "v2dn training, MUSEUM, 5 robots, pre-deployment 0.2, hidden {}, {epochs} epochs: {secs:.2} s, {steps} robot-steps, {:.3e} robot-steps/s (one core, forward + backward), final mean squared TD error {:.3}\n",
        params.hidden,
        steps as f64 / secs,
        log.tail_means().mean_squared_td_error
    ))
}
