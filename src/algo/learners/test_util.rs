//! Test fixtures shared by the learners' gradient tests: random connected
//! graphs and scenarios with failures, and the dense network input of a
//! recorded transition (what the finite-difference losses are rebuilt from).

use super::episode::Trajectory;
use crate::graph::{Graph, NodeId};
use crate::label::Label;
use crate::model::{
    CaptureRule, ExecFailures, FailedRobots, FailureModel, Motion, Scenario, TargetModel,
};
use crate::rng::below;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// A random connected graph on `n` nodes: a random tree plus a few chords.
pub fn random_graph(n: usize, rng: &mut ChaCha8Rng) -> Graph {
    let labels: Vec<Label> = (0..n).map(|i| Label::int(i as i64 + 1)).collect();
    let mut edges = Vec::new();
    for v in 1..n {
        let u = below(rng, v);
        edges.push((labels[u].clone(), labels[v].clone()));
    }
    for _ in 0..n / 2 {
        let (a, b) = (below(rng, n), below(rng, n));
        let e = (labels[a.min(b)].clone(), labels[a.max(b)].clone());
        if a != b
            && !edges
                .iter()
                .any(|x| *x == e || (x.1.clone(), x.0.clone()) == e)
        {
            edges.push(e);
        }
    }
    Graph::new("random", labels, &edges, None).unwrap()
}

/// A scenario on [`random_graph`]: `robots` at node 0, a uniform random-walk
/// target, pre-deployment failures 0.2 and in-execution failures `exec`.
pub fn random_scenario(n: usize, robots: usize, exec: f64, rng: &mut ChaCha8Rng) -> Scenario {
    Scenario {
        graph: Arc::new(random_graph(n, rng)),
        starts: vec![0; robots],
        target: TargetModel::new(vec![1.0 / n as f64; n], Motion::RandomWalk, 1),
        failure: FailureModel {
            predeployment: vec![0.2; robots],
            in_execution: ExecFailures::PerStep(vec![exec; robots]),
            failed_robots: FailedRobots::Withdraw,
        },
        capture: CaptureRule::Node,
        t_max: 2 * n as u32,
    }
}

/// Dense input `[s_k ; onehot(dest)]` of robot `r` at time `k`.
pub fn dense_input(
    t: &Trajectory,
    r: usize,
    k: usize,
    dest: NodeId,
    n: usize,
    beta: f64,
) -> Vec<f64> {
    let mut x = vec![0.0; 2 * n];
    for &p in &t.pos[r][..=k] {
        x[..n].iter_mut().for_each(|v| *v *= beta);
        x[p] += 1.0;
    }
    x[n + dest] = 1.0;
    x
}
