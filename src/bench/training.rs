//! Learner training speed: one paper-scale training per learner on MUSEUM,
//! 5 robots, pre-deployment 0.2 (`rmures bench --what training`), forward
//! and backward passes included, its peak memory, and the projected cost of
//! the learners' half of Tables II and III.

use super::museum_scenario;
use crate::algo::learners::categorical::{CategoricalTrainer, Kind};
use crate::algo::learners::ce_pg::{CePgParams, PgTrainer};
use crate::algo::learners::drl_searcher::{DrlSearcherKind, DrlSearcherParams};
use crate::algo::learners::msac_searcher::{MsacParams, SacTrainer};
use crate::algo::learners::pd_fac::{PdFacKind, PdFacParams};
use crate::algo::learners::training::TrainingLog;
use crate::algo::learners::vdn::{LearnerParams, Trainer};
use crate::algo::PrepareContext;
use crate::model::{ExecFailures, FailedRobots, FailureModel, Scenario};
use crate::nn::TeamMixer;
use crate::sysinfo::{peak_rss_mib, thread_cpu_seconds};
use std::time::Instant;

/// One learner's measured training.
struct Measured {
    name: &'static str,
    note: String,
    seconds: f64,
    /// This thread's CPU seconds, where the system reports them.
    cpu_seconds: Option<f64>,
    log: TrainingLog,
    /// Trainings the learners' half of Tables II + III needs (3 seeds).
    trainings: u64,
}

/// Tables II + III: 2 graphs x 3 team sizes x (3 pre-deployment + 3
/// per-step + 3 schedule cells) x 3 seeds.
const CELLS_X_SEEDS: u64 = 2 * 3 * 9 * 3;
/// A learner trained without failures trains once per graph, team and seed.
const SHARED_TRAININGS: u64 = 2 * 3 * 3;

fn time(
    name: &'static str,
    note: String,
    trainings: u64,
    train: impl FnOnce() -> TrainingLog,
) -> Measured {
    let t0 = Instant::now();
    let c0 = thread_cpu_seconds();
    let log = train();
    Measured {
        name,
        note,
        seconds: t0.elapsed().as_secs_f64(),
        cpu_seconds: c0.zip(thread_cpu_seconds()).map(|(a, b)| b - a),
        log,
        trainings,
    }
}

fn categorical<K: Kind>(
    s: &Scenario,
    p: &crate::algo::learners::categorical::CategoricalParams<K>,
    ctx: &PrepareContext,
) -> TrainingLog {
    CategoricalTrainer::new(s, p, ctx, 0).train().log
}

/// Training throughput on MUSEUM (5 robots at depot 1, pre-deployment
/// `rho = 0.2`, paper target protocol): trains every learner for `epochs`
/// epochs at its defaults and reports the CPU and wall time, robot-steps per second
/// (including backward) and final training metric of each, then the
/// projected time of the learners' Tables II + III.
pub fn report(epochs: u64) -> anyhow::Result<String> {
    let failure = FailureModel {
        predeployment: vec![0.2; 5],
        in_execution: ExecFailures::PerStep(vec![0.0; 5]),
        failed_robots: FailedRobots::Withdraw,
    };
    let s = museum_scenario(5, failure)?;
    let ctx = PrepareContext {
        seed: 1,
        ..Default::default()
    };
    let v = LearnerParams {
        epochs,
        ..LearnerParams::default()
    };
    let pg = CePgParams {
        epochs,
        ..CePgParams::default()
    };
    let sac = MsacParams {
        epochs,
        ..MsacParams::default()
    };
    let pd = PdFacParams {
        epochs,
        ..PdFacParams::default()
    };
    let drl = DrlSearcherParams {
        epochs,
        ..DrlSearcherParams::default()
    };
    let mixer = |lse| {
        if lse {
            TeamMixer::LogSumExp { temperature: 1.0 }
        } else {
            TeamMixer::Sum
        }
    };
    let runs = vec![
        time(
            "v2dn",
            format!("hidden {}", v.hidden),
            CELLS_X_SEEDS,
            || Trainer::new(&s, &v, mixer(true), true, &ctx).train(),
        ),
        time("vdn", "trained per cell".into(), CELLS_X_SEEDS, || {
            Trainer::new(&s, &v, mixer(false), false, &ctx).train()
        }),
        time("ce_pg", String::new(), SHARED_TRAININGS, || {
            PgTrainer::new(&s, &pg, &ctx).train()
        }),
        time(
            "msac_searcher",
            format!("batch {}", sac.batch),
            SHARED_TRAININGS,
            || SacTrainer::new(&s, &sac, &ctx).train(),
        ),
        time(
            PdFacKind::NAME,
            format!("{} atoms, batch {}", pd.atoms, pd.batch),
            SHARED_TRAININGS,
            || categorical(&s, &pd, &ctx),
        ),
        time(
            DrlSearcherKind::NAME,
            format!("{} atoms, batch {}", drl.atoms, drl.batch),
            SHARED_TRAININGS,
            || categorical(&s, &drl, &ctx),
        ),
    ];
    let mut out = format!(
        "learner training, MUSEUM, 5 robots, pre-deployment 0.2, {epochs} epochs, one core (forward + backward)\n\
         {:<14} {:>8} {:>8} {:>12} {:>14} {:>12}  {}\n",
        "learner", "CPU s", "wall s", "robot-steps", "robot-steps/s", "final metric", "notes"
    );
    let mut projected = 0.0;
    for m in &runs {
        let steps = m.log.total_robot_steps();
        let secs = m.cpu_seconds.unwrap_or(m.seconds).max(1e-9);
        out += &format!(
            "{:<14} {:>8} {:>8.2} {:>12} {:>14.3e} {:>12.3}  {}{}{}\n",
            m.name,
            m.cpu_seconds.map_or("-".into(), |c| format!("{c:.2}")),
            m.seconds,
            steps,
            steps as f64 / secs,
            m.log.tail_means().metric,
            m.log.metric_name,
            if m.note.is_empty() { "" } else { "; " },
            m.note
        );
        projected += secs * m.trainings as f64;
    }
    let scale = 30_000.0 / epochs.max(1) as f64;
    out += &format!(
        "projected learners' half of Tables II + III at paper scale (30000 epochs{}; both readings, 3 seeds; \
         v2dn and vdn train per cell: {CELLS_X_SEEDS} trainings each, the others once per graph, team and seed: \
         {SHARED_TRAININGS}), every training at this N = 5 cell's cost: {:.0} CPU-min, {:.0} min on 2 cores (two cells at once)\n",
        if epochs == 30_000 {
            String::new()
        } else {
            format!(", scaled linearly from {epochs}")
        },
        projected * scale / 60.0,
        projected * scale / 120.0
    );
    if let Some(mib) = peak_rss_mib() {
        out += &format!("peak resident memory of these trainings: {mib:.0} MiB\n");
    }
    Ok(out)
}
