//! The planners' belief: `P(target at v | not caught so far)`, assuming every
//! robot functions and searches its node (FHPE and the MILP plan on it).

use crate::graph::NodeId;
use crate::model::Scenario;

/// Zeroes `occupied` and rescales to sum 1. If no mass is left (possible
/// only when a failed robot "searches" the target's node), the belief
/// restarts from `prior` zeroed on `occupied` (uniform over the free
/// nodes if that is empty too).
pub fn condition(b: &mut [f64], occupied: &[NodeId], prior: &[f64]) {
    if zero_and_normalise(b, occupied) {
        return;
    }
    b.copy_from_slice(prior);
    if zero_and_normalise(b, occupied) {
        return;
    }
    b.iter_mut().for_each(|x| *x = 1.0);
    zero_and_normalise(b, occupied);
}

/// Zeroes `occupied` and rescales to sum 1; false if nothing is left.
fn zero_and_normalise(b: &mut [f64], occupied: &[NodeId]) -> bool {
    for &v in occupied {
        b[v] = 0.0;
    }
    let sum: f64 = b.iter().sum();
    if sum > 0.0 {
        b.iter_mut().for_each(|x| *x /= sum);
    }
    sum > 0.0
}

/// One step of the target's motion model (a reactive target is
/// modelled as a random walk, since the planner cannot know its rule's
/// future inputs).
pub fn predict(s: &Scenario, b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; b.len()];
    let motion = s.target.motion.belief_motion();
    for (u, &m) in b.iter().enumerate() {
        if m > 0.0 {
            motion.for_each_successor(&s.graph, u, |v, p| out[v] += m * p);
        }
    }
    out
}

/// The belief after the history `history[0..]` (positions at `t = 0, 1, ...`).
pub fn from_history(s: &Scenario, history: &[Vec<NodeId>]) -> Vec<f64> {
    let mut b = s.target.start.clone();
    for (t, pos) in history.iter().enumerate() {
        if t > 0 {
            b = predict(s, &b);
        }
        condition(&mut b, pos, &s.target.start);
    }
    b
}
