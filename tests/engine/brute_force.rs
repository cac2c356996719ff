//! The exact evaluator against a brute-force enumeration of every random
//! event (target start, every failure outcome at every step, every target
//! move), written directly from semantics.md and sharing no code with it.

use super::common::{instances, load};
use proptest::prelude::*;
use rmures::exact::{self, ExactLimits};
use rmures::graph::NodeId;
use rmures::model::{CaptureRule, ExecFailures, FailedRobots, Motion, Scenario};

struct Brute<'a> {
    s: &'a Scenario,
    paths: &'a [Vec<NodeId>],
    e_t: f64,
    p_cap: f64,
}

impl Brute<'_> {
    fn pos(&self, i: usize, t: u32) -> NodeId {
        let p = &self.paths[i];
        p[(t as usize).min(p.len() - 1)]
    }

    fn finish(&mut self, prob: f64, t: Option<u32>) {
        match t {
            Some(t) => {
                self.e_t += prob * t as f64;
                self.p_cap += prob;
            }
            None => self.e_t += prob * self.s.t_max as f64,
        }
    }

    /// Every subset `f` of `alive` failing, with its probability.
    fn failure_outcomes(&self, alive: &[bool], t: u32) -> Vec<(Vec<bool>, f64)> {
        let n = alive.len();
        let mut out = Vec::new();
        match &self.s.failure.in_execution {
            ExecFailures::PerStep(p) => {
                for mask in 0u32..(1 << n) {
                    let mut prob = 1.0;
                    let mut next = alive.to_vec();
                    for i in 0..n {
                        let fails = mask >> i & 1 == 1;
                        if !alive[i] {
                            if fails {
                                prob = 0.0;
                            }
                            continue;
                        }
                        prob *= if fails { p[i] } else { 1.0 - p[i] };
                        if fails {
                            next[i] = false;
                        }
                    }
                    if prob > 0.0 {
                        out.push((next, prob));
                    }
                }
            }
            ExecFailures::Schedule(steps) => {
                let k = alive.iter().filter(|&&a| a).count();
                if steps.contains(&t) && k > 0 {
                    for i in (0..n).filter(|&i| alive[i]) {
                        let mut next = alive.to_vec();
                        next[i] = false;
                        out.push((next, 1.0 / k as f64));
                    }
                } else {
                    out.push((alive.to_vec(), 1.0));
                }
            }
        }
        out
    }

    fn target_moves(&self, e: NodeId, alive: &[bool], t: u32) -> Vec<(NodeId, f64)> {
        let g = &self.s.graph;
        let closed: Vec<NodeId> = g
            .closed_neighbourhood(e)
            .iter()
            .map(|&v| v as NodeId)
            .collect();
        match &self.s.target.motion {
            Motion::RandomWalk => closed
                .iter()
                .map(|&v| (v, 1.0 / closed.len() as f64))
                .collect(),
            Motion::Stationary => vec![(e, 1.0)],
            Motion::Matrix(rows) => rows[e].clone(),
            Motion::ReactiveAdversarial => {
                let robots: Vec<NodeId> = (0..alive.len())
                    .filter(|&i| alive[i])
                    .map(|i| self.pos(i, t - 1))
                    .collect();
                if robots.is_empty() {
                    return vec![(e, 1.0)];
                }
                let d = |c: NodeId| robots.iter().map(|&r| g.distance(c, r)).min().unwrap();
                let best = closed.iter().map(|&c| d(c)).max().unwrap();
                let arg: Vec<NodeId> = closed.into_iter().filter(|&c| d(c) == best).collect();
                arg.iter().map(|&c| (c, 1.0 / arg.len() as f64)).collect()
            }
        }
    }

    fn step(&mut self, t: u32, e: NodeId, alive: Vec<bool>, sensors: Vec<NodeId>, prob: f64) {
        if t > self.s.t_max {
            return self.finish(prob, None);
        }
        let sensor_mode = self.s.failure.failed_robots == FailedRobots::StationarySensor;
        for (now, pf) in self.failure_outcomes(&alive, t) {
            let mut sens = sensors.clone();
            if sensor_mode {
                for i in 0..alive.len() {
                    if alive[i] && !now[i] {
                        sens.push(self.pos(i, t - 1));
                    }
                }
            }
            for (v, pm) in self.target_moves(e, &now, t) {
                let p = prob * pf * pm;
                let caught = sens.contains(&v)
                    || (0..now.len()).any(|i| {
                        now[i]
                            && (self.pos(i, t) == v
                                || (self.s.capture == CaptureRule::NodeOrSwap
                                    && self.pos(i, t - 1) == v
                                    && self.pos(i, t) == e))
                    });
                if caught {
                    self.finish(p, Some(t));
                } else {
                    self.step(t + 1, v, now.clone(), sens.clone(), p);
                }
            }
        }
    }

    fn run(&mut self) {
        let n = self.s.num_robots();
        let sensor_mode = self.s.failure.failed_robots == FailedRobots::StationarySensor;
        for (e0, &p0) in self.s.target.start.clone().iter().enumerate() {
            if p0 == 0.0 {
                continue;
            }
            for mask in 0u32..(1 << n) {
                let mut prob = p0;
                let alive: Vec<bool> = (0..n).map(|i| mask >> i & 1 == 1).collect();
                for (i, &a) in alive.iter().enumerate() {
                    let q = self.s.failure.predeployment[i];
                    prob *= if a { 1.0 - q } else { q };
                }
                if prob == 0.0 {
                    continue;
                }
                let sensors: Vec<NodeId> = if sensor_mode {
                    (0..n)
                        .filter(|&i| !alive[i])
                        .map(|i| self.s.starts[i])
                        .collect()
                } else {
                    Vec::new()
                };
                let caught =
                    sensors.contains(&e0) || (0..n).any(|i| alive[i] && self.pos(i, 0) == e0);
                if caught {
                    self.finish(prob, Some(0));
                } else {
                    self.step(1, e0, alive, sensors, prob);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn exact_equals_brute_force_enumeration(inst in instances(2, 4)) {
        let exp = load(&inst.yaml(10));
        let s = &exp.cells[0].scenario;
        let mut b = Brute { s, paths: &inst.paths, e_t: 0.0, p_cap: 0.0 };
        b.run();
        let ex = exact::evaluate(s, &inst.paths, &ExactLimits::default()).unwrap();
        prop_assert!((ex.mean_capture_time - b.e_t).abs() < 1e-9, "E[T] exact {} brute {}\n{}", ex.mean_capture_time, b.e_t, inst.yaml(10));
        prop_assert!((ex.capture_probability - b.p_cap).abs() < 1e-9, "P exact {} brute {}\n{}", ex.capture_probability, b.p_cap, inst.yaml(10));
    }
}
