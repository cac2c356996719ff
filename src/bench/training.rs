//! Learner training speed: one training per learner on MUSEUM, 5 robots,
//! pre-deployment 0.2 (`rmures bench --what training`), forward and backward
//! passes included, and the projected cost of the learners' half of Tables
//! II and III.

use super::museum_scenario;
use crate::algo::learners::ce_pg::{CePgParams, PgTrainer};
use crate::algo::learners::msac_searcher::{MsacParams, SacTrainer};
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
    let mut out = format!(
        "v2dn training, MUSEUM, 5 robots, pre-deployment 0.2, hidden {}, {epochs} epochs: {secs:.2} s, {steps} robot-steps, {:.3e} robot-steps/s (one core, forward + backward), final mean squared TD error {:.3}\n",
        params.hidden,
        steps as f64 / secs,
        log.tail_means().metric
    );
    let pg = CePgParams {
        epochs,
        ..CePgParams::default()
    };
    let t0 = std::time::Instant::now();
    let mut tr = PgTrainer::new(&s, &pg, &ctx);
    let log = tr.train();
    let secs = t0.elapsed().as_secs_f64();
    let steps = log.total_robot_steps();
    out += &format!(
        "ce_pg training, same cell, {epochs} epochs: {secs:.2} s, {steps} robot-steps, {:.3e} robot-steps/s, final mean policy entropy {:.3}\n",
        steps as f64 / secs,
        log.tail_means().metric
    );
    let sac = MsacParams {
        epochs,
        ..MsacParams::default()
    };
    let t0 = std::time::Instant::now();
    let mut tr = SacTrainer::new(&s, &sac, &ctx);
    let log = tr.train();
    let secs = t0.elapsed().as_secs_f64();
    let steps = log.total_robot_steps();
    out += &format!(
        "msac_searcher training, same cell, {epochs} epochs (batch {}): {secs:.2} s, {steps} robot-steps, {:.3e} robot-steps/s, final mean squared TD error {:.3}\n",
        sac.batch,
        steps as f64 / secs,
        log.tail_means().metric
    );
    Ok(out)
}
