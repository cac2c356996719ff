//! `resilient_planner`'s scalable mode: fixed paths scored on a fixed
//! sample of failure histories (sample average approximation).
//!
//! The exact objective carries `2^N` alive sets per node ([`super::dense`]),
//! which is out of reach beyond about 8 robots (15 robots on a 10x10 grid:
//! 32,768 alive sets x 100 nodes x 101 steps x 3 tables = 7.9 GB). Here the
//! failures are drawn instead: `K` histories (`failure_samples`), each one
//! the step at which every robot stops functioning (0 for "out before
//! deployment", never if it survives), drawn once from the planner's own
//! stream (`rng::Purpose::Setup`), so the plan is a function of the seed.
//! Given a history the target's randomness is still handled exactly: the
//! objective is the mean over histories of `sum_{t < t_max} |M_t|`, each
//! `M_t` one vector of `n` numbers stepped by the scenario's own rules
//! (every motion, the reactive rule, `node_or_swap`, stationary sensors).
//! Memory: `K * n` numbers per step held, `O(K n)` otherwise, so 64 robots on
//! a 20x20 grid take a few MB.
//!
//! Construction is robot by robot and step by step as in the exact mode, but
//! the `h`-step look-ahead scores a walk by the mass it would catch from the
//! team's state without robot `i`'s future (caught mass weighted by the
//! steps left, a node visited twice counted once), plus the mass near the
//! walk's end (`0.5^hops`). Then `rebuilds` rounds of ruin and recreate:
//! each robot's whole path is re-built against the others and kept only if
//! the sampled objective strictly improves. Deterministic: no clocks, fixed
//! sample, fixed order, ties keep the first candidate.

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use crate::graph::{Graph, NodeId};
use crate::model::{CaptureRule, ExecFailures, Scenario};
use crate::rng::{below, stream, unit_f64, Purpose};
use rayon::prelude::*;

/// Sub-purpose index of the planner's failure sample in `Purpose::Setup`.
const SAMPLE_STREAM: u64 = 0x5A4D_504C;

/// A fixed sample of failure histories and the rules to step one target
/// vector under each.
pub struct Sampled<'a> {
    s: &'a Scenario,
    g: &'a Graph,
    /// `until[k][i]`: robot `i` functions (moves and catches) at steps `t < until` in history `k`.
    until: Vec<Vec<u32>>,
    sensors: bool,
    swap: bool,
}

/// Scratch for one history's step.
#[derive(Default, Clone)]
struct Scratch {
    robots: Vec<NodeId>,
    choices: Vec<NodeId>,
    swaps: Vec<(NodeId, NodeId)>,
}

impl<'a> Sampled<'a> {
    /// `k` failure histories of `s`, drawn from `(seed, cell_key)`'s setup stream.
    pub fn new(s: &'a Scenario, k: usize, seed: u64, cell_key: u64) -> Self {
        let mut rng = stream(seed, cell_key, Purpose::Setup, SAMPLE_STREAM);
        let nr = s.num_robots();
        let never = s.t_max + 1;
        let mut until = Vec::with_capacity(k);
        for _ in 0..k {
            let mut u = vec![never; nr];
            for i in 0..nr {
                if unit_f64(&mut rng) < s.failure.predeployment[i] {
                    u[i] = 0;
                }
            }
            match &s.failure.in_execution {
                ExecFailures::PerStep(p) => {
                    for t in 1..=s.t_max {
                        for i in 0..nr {
                            if u[i] > t && p[i] > 0.0 && unit_f64(&mut rng) < p[i] {
                                u[i] = t;
                            }
                        }
                    }
                }
                ExecFailures::Schedule(steps) => {
                    let mut steps: Vec<u32> = steps.clone();
                    steps.sort_unstable();
                    steps.dedup();
                    for t in steps.into_iter().filter(|&t| t >= 1 && t <= s.t_max) {
                        let up: Vec<usize> = (0..nr).filter(|&i| u[i] > t).collect();
                        if !up.is_empty() {
                            u[up[below(&mut rng, up.len())]] = t;
                        }
                    }
                }
            }
            until.push(u);
        }
        Sampled {
            s,
            g: &s.graph,
            until,
            sensors: s.failure.sensors(),
            swap: s.capture == CaptureRule::NodeOrSwap,
        }
    }

    /// Failure histories in the sample.
    pub fn samples(&self) -> usize {
        self.until.len()
    }

    /// Bytes the planner's tables take for `s` with `k` histories (the
    /// per-history vectors of the construction's look-ahead, `h + 2` of them).
    pub fn table_bytes(s: &Scenario, k: usize, h: usize) -> u64 {
        (k * s.num_nodes() * 8 * (h + 3)) as u64 + (k * s.num_robots() * 4) as u64
    }

    /// Whether robot `i` functions at step `t` in history `k`.
    #[inline]
    fn up(&self, k: usize, i: usize, t: u32) -> bool {
        t < self.until[k][i]
    }

    /// History `k` at `t = 0`: the start distribution, minus what the
    /// functioning robots (and sensors out before deployment) stand on.
    fn initial(&self, k: usize, paths: &[Vec<NodeId>], skip: Option<usize>, out: &mut [f64]) {
        out.copy_from_slice(&self.s.target.start);
        for (i, p) in paths.iter().enumerate() {
            if Some(i) != skip && (self.up(k, i, 0) || self.sensors) {
                out[p[0]] = 0.0;
            }
        }
    }

    /// History `k`, step `t`: `src = M_{t-1}` to `dst = M_t`; robot `skip`
    /// (if any) neither catches nor repels. Returns `|M_t|`.
    fn step(
        &self,
        k: usize,
        t: u32,
        paths: &[Vec<NodeId>],
        skip: Option<usize>,
        src: &[f64],
        dst: &mut [f64],
        sc: &mut Scratch,
    ) -> f64 {
        let tu = t as usize;
        sc.robots.clear();
        sc.swaps.clear();
        for (i, p) in paths.iter().enumerate() {
            if Some(i) != skip && self.up(k, i, t) {
                sc.robots.push(p[tu - 1]);
                if self.swap && p[tu - 1] != p[tu] {
                    sc.swaps.push((p[tu], p[tu - 1]));
                }
            }
        }
        dst.iter_mut().for_each(|x| *x = 0.0);
        let motion = &self.s.target.motion;
        for u in 0..src.len() {
            let mu = src[u];
            if mu == 0.0 {
                continue;
            }
            let swaps = &sc.swaps;
            motion.for_each_move(self.g, u, &sc.robots, &mut sc.choices, |v, p| {
                if !(swaps.contains(&(u, v))) {
                    dst[v] += mu * p;
                }
            });
        }
        for (i, p) in paths.iter().enumerate() {
            if Some(i) == skip {
                continue;
            }
            let f = self.until[k][i];
            if t < f {
                dst[p[tu]] = 0.0;
            } else if self.sensors {
                // a sensor on the node where it failed (its start if out before deployment)
                dst[p[(f as usize).max(1) - 1]] = 0.0;
            }
        }
        dst.iter().sum()
    }

    /// The sampled `E[T]` of history `k`: `sum_{t < t_max} |M_t|`.
    fn history_mean(
        &self,
        k: usize,
        paths: &[Vec<NodeId>],
        a: &mut Vec<f64>,
        b: &mut Vec<f64>,
    ) -> f64 {
        let tm = self.s.t_max;
        let mut sc = Scratch::default();
        self.initial(k, paths, None, a);
        let mut total: f64 = a.iter().sum();
        for t in 1..tm {
            total += self.step(k, t, paths, None, a, b, &mut sc);
            std::mem::swap(a, b);
        }
        total
    }

    /// `E[T | history k]` of `paths` (each `t_max + 1` long) for every
    /// history, in order.
    pub fn history_values(&self, paths: &[Vec<NodeId>]) -> Vec<f64> {
        let n = self.s.num_nodes();
        (0..self.samples())
            .into_par_iter()
            .map_init(
                || (vec![0.0; n], vec![0.0; n]),
                |(a, b), k| self.history_mean(k, paths, a, b),
            )
            .collect()
    }

    /// The sampled `E[T]` of `paths` (each `t_max + 1` long): the mean over
    /// the histories, summed in their fixed order.
    pub fn mean_capture_time(&self, paths: &[Vec<NodeId>]) -> f64 {
        self.history_values(paths).iter().sum::<f64>() / self.samples().max(1) as f64
    }

    /// Re-builds robot `i`'s whole path (`paths[i]`, `t_max + 1` long) by the
    /// look-ahead construction, the other robots on their paths.
    pub fn construct_robot(&self, paths: &mut [Vec<NodeId>], i: usize, h: usize) {
        let s = self.s;
        let g = self.g;
        let n = s.num_nodes();
        let tm = s.t_max as usize;
        let kk = self.samples();
        let start = paths[i][0];
        paths[i].iter_mut().for_each(|q| *q = start);
        // cur[k] = M_{t-1} of history k with robot i on its path so far
        let mut cur: Vec<Vec<f64>> = vec![vec![0.0; n]; kk];
        for (k, c) in cur.iter_mut().enumerate() {
            self.initial(k, paths, None, c);
        }
        let mut agg = vec![vec![0.0; n]; h + 1];
        let mut pot_memo: Vec<f64> = vec![f64::NAN; n];
        let mut walk = vec![0; h];
        for t in 1..=tm {
            let depth = h.min(tm + 1 - t);
            // look-ahead: the team's state without robot i from step t on;
            // agg[j][v] = mass at v at step t + j that robot i could catch
            // (summed over the histories where it functions then)
            for a in agg.iter_mut() {
                a.iter_mut().for_each(|x| *x = 0.0);
            }
            let paths_ro: &[Vec<NodeId>] = paths;
            let parts: Vec<Vec<Vec<f64>>> = (0..kk)
                .into_par_iter()
                .map_init(
                    || (vec![0.0; n], vec![0.0; n], Scratch::default()),
                    |(x, y, sc), k| {
                        let mut rows = vec![vec![0.0; n]; depth + 1];
                        x.copy_from_slice(&cur[k]);
                        for j in 0..=depth {
                            let tt = (t + j).min(tm) as u32;
                            if j < depth {
                                self.step(k, tt, paths_ro, Some(i), x, y, sc);
                                if self.up(k, i, tt) {
                                    rows[j].copy_from_slice(y);
                                }
                                std::mem::swap(x, y);
                            } else {
                                rows[j].copy_from_slice(x);
                            }
                        }
                        rows
                    },
                )
                .collect();
            for rows in &parts {
                for (a, r) in agg.iter_mut().zip(rows) {
                    for (x, y) in a.iter_mut().zip(r) {
                        *x += y;
                    }
                }
            }
            pot_memo.iter_mut().for_each(|x| *x = f64::NAN);
            let mut best = (f64::NEG_INFINITY, paths[i][t - 1]);
            let ctx = Look {
                g,
                agg: &agg,
                t,
                tm,
                depth,
            };
            look_dfs(
                &ctx,
                paths[i][t - 1],
                0,
                0.0,
                &mut walk,
                &mut pot_memo,
                &mut best,
            );
            let x = best.1;
            paths[i][t..].iter_mut().for_each(|q| *q = x);
            // advance every history one step with robot i at x
            let paths_ro: &[Vec<NodeId>] = paths;
            cur.par_iter_mut().enumerate().for_each_init(
                || (vec![0.0; n], Scratch::default()),
                |(y, sc), (k, c)| {
                    self.step(k, t as u32, paths_ro, None, c, y, sc);
                    c.copy_from_slice(y);
                },
            );
        }
    }
}

struct Look<'l> {
    g: &'l Graph,
    agg: &'l [Vec<f64>],
    t: usize,
    tm: usize,
    depth: usize,
}

/// The look-ahead's walks from `from` (step `t + j - 1`): the best walk's
/// first node by caught mass (weighted by the steps left), then the mass near
/// its end.
fn look_dfs(
    c: &Look,
    from: NodeId,
    j: usize,
    acc: f64,
    walk: &mut Vec<NodeId>,
    pot_memo: &mut [f64],
    best: &mut (f64, NodeId),
) {
    for &x in c.g.closed_neighbourhood(from) {
        let x = x as NodeId;
        walk[j] = x;
        let seen = walk[..j].contains(&x);
        let here = if seen {
            0.0
        } else {
            c.agg[j][x] * (c.tm + 1 - (c.t + j).min(c.tm)) as f64
        };
        let acc2 = acc + here;
        if j + 1 == c.depth {
            if pot_memo[x].is_nan() {
                let row = c.g.distances_from(x);
                let last = &c.agg[c.depth];
                let mut pot = 0.0;
                for (v, &m) in last.iter().enumerate() {
                    if m > 0.0 {
                        pot += m * 0.5f64.powi(row[v].min(63) as i32);
                    }
                }
                pot_memo[x] = pot * (c.tm + 1 - (c.t + c.depth).min(c.tm)) as f64;
            }
            let score = acc2 + 0.5 * pot_memo[x];
            if best.0 == f64::NEG_INFINITY || score > best.0 + 1e-12 * best.0.abs() {
                *best = (score, walk[0]);
            }
        } else {
            look_dfs(c, x, j + 1, acc2, walk, pot_memo, best);
        }
    }
}

/// What the scalable mode did.
#[derive(Debug, Clone, Default)]
pub struct SampledStats {
    /// Sampled `E[T]` after construction.
    pub constructed: f64,
    /// Sampled `E[T]` of the plan.
    pub planned: f64,
    /// Rebuilds kept.
    pub rebuilds_kept: usize,
}

/// Plans fixed paths (each `t_max + 1` long) for `s` on `k` sampled failure
/// histories: construction with look-ahead `h`, then `rebuilds` rounds of
/// ruin and recreate.
pub fn plan(
    s: &Scenario,
    k: usize,
    h: usize,
    rebuilds: usize,
    seed: u64,
    cell_key: u64,
) -> (Vec<Vec<NodeId>>, SampledStats) {
    let sm = Sampled::new(s, k, seed, cell_key);
    let tm = s.t_max as usize;
    let mut paths: Vec<Vec<NodeId>> = s.starts.iter().map(|&v| vec![v; tm + 1]).collect();
    for i in 0..s.num_robots() {
        sm.construct_robot(&mut paths, i, h);
    }
    let mut stats = SampledStats {
        constructed: sm.mean_capture_time(&paths),
        ..Default::default()
    };
    let mut cur = stats.constructed;
    for _ in 0..rebuilds {
        let mut better = false;
        for r in 0..s.num_robots() {
            let mut cand = paths.clone();
            sm.construct_robot(&mut cand, r, h);
            let e = sm.mean_capture_time(&cand);
            if e < cur - 1e-10 * cur.max(1.0) {
                paths = cand;
                cur = e;
                stats.rebuilds_kept += 1;
                better = true;
            }
        }
        if !better {
            break;
        }
    }
    stats.planned = cur;
    (paths, stats)
}
