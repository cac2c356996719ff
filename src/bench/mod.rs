//! `rmures bench`: speed figures, printed, and the fixtures they time.
//!
//! Speed goals live here, not in timed unit tests. This module holds the
//! benchmark fixtures (MUSEUM with the paper's protocol, sweeping paths,
//! the failure cases); [`engine`] times Monte Carlo and exact evaluation,
//! [`planners`] the planners, [`training`] learner training. The algorithms
//! never import this module; it imports them.

pub mod engine;
pub mod planners;
pub mod training;

use crate::config::graphs::load_named;
use crate::graph::{Graph, NodeId};
use crate::model::{
    CaptureRule, ExecFailures, FailedRobots, FailureModel, Motion, Scenario, TargetModel,
};
use crate::rng::{below, stream, Purpose};
use std::sync::Arc;

/// Sweeping paths for a benchmark: robot `i` walks greedily towards the
/// nodes it has visited least, with seeded tie-breaks (legal, deterministic,
/// and spread over the graph like a real plan).
pub fn spread_paths(
    g: &Graph,
    start: NodeId,
    robots: usize,
    t_max: u32,
    seed: u64,
) -> Vec<Vec<NodeId>> {
    let mut visits = vec![0u32; g.num_nodes()];
    let mut paths = Vec::new();
    for i in 0..robots {
        let mut rng = stream(seed, i as u64, Purpose::Setup, 0);
        let mut p = vec![start];
        let mut v = start;
        for _ in 0..t_max {
            let nb = g.neighbours(v);
            let least = nb.iter().map(|&u| visits[u as usize]).min().unwrap_or(0);
            let cands: Vec<u32> = nb
                .iter()
                .copied()
                .filter(|&u| visits[u as usize] == least)
                .collect();
            v = cands[below(&mut rng, cands.len())] as NodeId;
            visits[v] += 1;
            p.push(v);
        }
        paths.push(p);
    }
    paths
}

/// The benchmark scenario: MUSEUM, 5 robots at depot 1, the paper's target protocol.
pub fn museum_scenario(robots: usize, failure: FailureModel) -> anyhow::Result<Scenario> {
    let g = Arc::new(load_named("museum")?);
    let depot = g.depot().expect("museum has a depot");
    let starts = vec![depot; robots];
    let start = crate::model::start_distribution(&g, &starts).expect("museum has far nodes");
    let t_max = 2 * g.num_nodes() as u32;
    Ok(Scenario {
        graph: g,
        starts,
        target: TargetModel::new(start, Motion::RandomWalk, 1),
        failure,
        capture: CaptureRule::Node,
        t_max,
    })
}

/// The failure models the benchmarks time: pre-deployment ρ = 0.2,
/// in-execution ρ = 0.04, and in-execution 0.04 with stationary sensors.
pub fn failure_cases(n: usize) -> Vec<(&'static str, FailureModel)> {
    vec![
        (
            "pre-deployment rho = 0.2",
            FailureModel {
                predeployment: vec![0.2; n],
                ..FailureModel::none(n)
            },
        ),
        (
            "in-execution rho = 0.04",
            FailureModel {
                in_execution: ExecFailures::PerStep(vec![0.04; n]),
                ..FailureModel::none(n)
            },
        ),
        (
            "in-execution 0.04, stationary sensors",
            FailureModel {
                in_execution: ExecFailures::PerStep(vec![0.04; n]),
                failed_robots: FailedRobots::StationarySensor,
                ..FailureModel::none(n)
            },
        ),
    ]
}
