//! Shared helpers: experiments from inline YAML through the real loader.

use rmures::config::{self, Experiment, Override};
use rmures::runner::{self, CellResult, RunOptions};

/// Loads inline YAML as an experiment file would be.
pub fn load(yaml: &str) -> Experiment {
    config::load_text("test.yaml", yaml, ".".as_ref(), "test", &[])
        .unwrap_or_else(|e| panic!("{e}\n--- yaml:\n{yaml}"))
}

/// Loads with `--set` overrides.
pub fn load_with(yaml: &str, sets: &[&str]) -> Result<Experiment, config::ConfigError> {
    let sets: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    config::load_text("test.yaml", yaml, ".".as_ref(), "test", &sets)
}

/// Runs every cell.
pub fn run(yaml: &str) -> Vec<CellResult> {
    runner::run(&load(yaml), &RunOptions::default(), &())
        .expect("run")
        .cells
}

/// Runs and returns the only cell.
pub fn run1(yaml: &str) -> CellResult {
    let mut c = run(yaml);
    assert_eq!(c.len(), 1);
    c.remove(0)
}

/// `|a - b| <= eps`, with a message.
#[track_caller]
pub fn close(a: f64, b: f64, eps: f64) {
    assert!((a - b).abs() <= eps, "{a} vs {b} (eps {eps})");
}

/// A Monte Carlo figure agrees with an exact one within `z` half-widths (plus float slack).
#[track_caller]
pub fn within_ci(mc: f64, half_width_95: f64, exact: f64, z: f64) {
    let sigma = half_width_95 / 1.96;
    assert!(
        (mc - exact).abs() <= z * sigma + 1e-9,
        "MC {mc} ± {half_width_95} vs exact {exact}"
    );
}

use proptest::prelude::*;

/// A random small experiment, written as YAML so it goes through the real loader.
#[derive(Debug, Clone)]
pub struct Instance {
    pub n: usize,
    pub edges: Vec<(usize, usize)>,
    pub starts: Vec<usize>,
    pub paths: Vec<Vec<usize>>,
    pub motion: String,
    pub start: String,
    pub failure: String,
    pub capture: &'static str,
    pub t_max: u32,
    pub targets: usize,
}

impl Instance {
    /// The experiment file.
    pub fn yaml(&self, runs: u64) -> String {
        let nodes: Vec<String> = (1..=self.n).map(|v| v.to_string()).collect();
        let edges: Vec<String> = self
            .edges
            .iter()
            .map(|(a, b)| format!("[{}, {}]", a + 1, b + 1))
            .collect();
        let starts: Vec<String> = self.starts.iter().map(|s| (s + 1).to_string()).collect();
        let paths: Vec<String> = self
            .paths
            .iter()
            .map(|p| {
                format!(
                    "[{}]",
                    p.iter()
                        .map(|v| (v + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect();
        format!(
            "seed: 11\ngraph: {{nodes: [{}], edges: [{}]}}\nrobots: {{count: {}, start: [{}]}}\ntarget: {{motion: {}, start: {}, count: {}}}\nfailure: {}\ncapture: {}\nhorizon: {}\nalgorithm: {{fixed_paths: {{paths: [{}]}}}}\nevaluation: {{runs: {runs}, exact: true}}\n",
            nodes.join(", "),
            edges.join(", "),
            self.starts.len(),
            starts.join(", "),
            self.motion,
            self.start,
            self.targets,
            self.failure,
            self.capture,
            self.t_max,
            paths.join(", ")
        )
    }
}

fn adjacency(n: usize, edges: &[(usize, usize)]) -> Vec<Vec<usize>> {
    let mut adj = vec![Vec::new(); n];
    for &(a, b) in edges {
        adj[a].push(b);
        adj[b].push(a);
    }
    adj
}

/// Random small instances: connected graphs of 3-6 nodes, 1-3 robots,
/// horizons 1-5, every target motion, start rule, failure model and mode.
pub fn instances(max_robots: usize, max_t: u32) -> impl Strategy<Value = Instance> {
    (
        3usize..=6,
        1usize..=max_robots,
        1u32..=max_t,
        any::<u64>(),
        1usize..=2,
    )
        .prop_map(move |(n, robots, t_max, bits, targets)| {
            let mut r = rmures::rng::stream(bits, 0, rmures::rng::Purpose::Setup, 0);
            let below = |r: &mut rand_chacha::ChaCha8Rng, k: usize| rmures::rng::below(r, k);
            let unit = |r: &mut rand_chacha::ChaCha8Rng| rmures::rng::unit_f64(r);
            let mut edges: Vec<(usize, usize)> = (1..n).map(|i| (below(&mut r, i), i)).collect();
            for _ in 0..below(&mut r, n) {
                let (a, b) = (below(&mut r, n), below(&mut r, n));
                if a != b
                    && !edges
                        .iter()
                        .any(|&(x, y)| (x, y) == (a, b) || (y, x) == (a, b))
                {
                    edges.push((a, b));
                }
            }
            let adj = adjacency(n, &edges);
            let starts: Vec<usize> = (0..robots).map(|_| below(&mut r, n)).collect();
            let paths = starts
                .iter()
                .map(|&s| {
                    let len = 1 + below(&mut r, t_max as usize + 1);
                    let mut p = vec![s];
                    while p.len() < len {
                        let v = *p.last().unwrap();
                        let k = below(&mut r, adj[v].len() + 1);
                        p.push(if k == adj[v].len() { v } else { adj[v][k] });
                    }
                    p
                })
                .collect();
            let motion = match below(&mut r, 4) {
                0 => "random_walk".to_string(),
                1 => "stationary".to_string(),
                2 => "reactive_adversarial".to_string(),
                _ => {
                    let rows: Vec<String> = (0..n)
                        .map(|v| {
                            let mut opts = adj[v].clone();
                            opts.push(v);
                            let w: Vec<f64> =
                                opts.iter().map(|_| (below(&mut r, 4)) as f64).collect();
                            let total: f64 = w.iter().sum();
                            let entries: Vec<String> = if total == 0.0 {
                                vec![format!("{}: 1", v + 1)]
                            } else {
                                opts.iter()
                                    .zip(&w)
                                    .filter(|(_, &x)| x > 0.0)
                                    .map(|(u, x)| format!("{}: {}", u + 1, x / total))
                                    .collect()
                            };
                            format!("{}: {{{}}}", v + 1, entries.join(", "))
                        })
                        .collect();
                    format!("{{matrix: {{{}}}}}", rows.join(", "))
                }
            };
            let start = match below(&mut r, 3) {
                0 => "uniform".to_string(),
                1 => format!(
                    "{{uniform_over: [{}, {}]}}",
                    1 + below(&mut r, n / 2),
                    n / 2 + 1 + below(&mut r, n - n / 2)
                ),
                _ => {
                    let w: Vec<f64> = (0..n).map(|_| 1.0 + below(&mut r, 3) as f64).collect();
                    let total: f64 = w.iter().sum();
                    format!(
                        "{{weights: {{{}}}}}",
                        w.iter()
                            .enumerate()
                            .map(|(v, x)| format!("{}: {}", v + 1, x / total))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            };
            let probs = |r: &mut rand_chacha::ChaCha8Rng, scale: f64| -> String {
                let v: Vec<String> = (0..robots)
                    .map(|_| format!("{:.3}", unit(r) * scale))
                    .collect();
                format!("[{}]", v.join(", "))
            };
            let mode = if below(&mut r, 2) == 0 {
                "withdraw"
            } else {
                "stationary_sensor"
            };
            let failure = match below(&mut r, 3) {
                0 => format!(
                    "{{predeployment: {}, failed_robots: {mode}}}",
                    probs(&mut r, 0.6)
                ),
                1 => format!(
                    "{{predeployment: {}, in_execution: {}, failed_robots: {mode}}}",
                    probs(&mut r, 0.4),
                    probs(&mut r, 0.4)
                ),
                _ => {
                    let steps: Vec<String> = (1..=t_max)
                        .filter(|_| below(&mut r, 3) == 0)
                        .map(|t| t.to_string())
                        .collect();
                    format!(
                        "{{in_execution: {{schedule: [{}]}}, failed_robots: {mode}}}",
                        steps.join(", ")
                    )
                }
            };
            let capture = if below(&mut r, 2) == 0 {
                "node"
            } else {
                "node_or_swap"
            };
            Instance {
                n,
                edges,
                starts,
                paths,
                motion,
                start,
                failure,
                capture,
                t_max,
                targets,
            }
        })
}
