//! The MILP baseline (built with `--features milp`): its formulation against a
//! brute-force optimum of the same objective, its behaviour, determinism, and
//! the clear refusal of a build without the solver.

use rmures::config;

#[cfg(feature = "milp")]
use rmures::{
    algo::planners::milp::{MilpParams, MilpPlanner},
    graph::NodeId,
    model::Scenario,
};

#[cfg(feature = "milp")]
fn scenario(yaml: &str) -> Scenario {
    config::load_text("t.yaml", yaml, ".".as_ref(), "t", &[])
        .unwrap_or_else(|e| panic!("{e}"))
        .cells
        .remove(0)
        .scenario
}

#[cfg(not(feature = "milp"))]
#[test]
fn without_the_feature_milp_is_refused_with_a_hint() {
    let e = config::load_text(
        "t.yaml",
        "graph: museum\nrobots: {count: 2}\nalgorithm: milp\n",
        ".".as_ref(),
        "t",
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("--features milp"), "{e}");
}

#[cfg(feature = "milp")]
mod with_solver {
    use super::*;
    use rmures::algo::planners::belief;
    use rmures::algo::planners::milp::Formulation;

    use rmures::runner::{self, RunOptions};

    /// The MILP's objective for fixed joint walks: discounted uncaught mass.
    fn objective(s: &Scenario, b: &[f64], walks: &[Vec<NodeId>], gamma: f64) -> f64 {
        let mut beta = b.to_vec();
        let mut total = 0.0;
        let mut g = 1.0;
        for tau in 1..walks[0].len() {
            g *= gamma;
            beta = belief::predict(s, &beta);
            for w in walks {
                beta[w[tau]] = 0.0;
            }
            total += g * beta.iter().sum::<f64>();
        }
        total
    }

    fn all_walks(s: &Scenario, from: NodeId, h: usize) -> Vec<Vec<NodeId>> {
        let mut out = vec![vec![from]];
        for _ in 0..h {
            out = out
                .into_iter()
                .flat_map(|w| {
                    let last = *w.last().unwrap();
                    s.graph
                        .closed_neighbourhood(last)
                        .iter()
                        .map(move |&v| {
                            let mut w2 = w.clone();
                            w2.push(v as NodeId);
                            w2
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
        }
        out
    }

    /// MUSEUM with 5 robots at the depot (far too big to solve in a moment),
    /// the belief there, and the objective of the MILP's warm start (FHPE's
    /// plan) under it.
    fn museum5_at_the_depot() -> (Scenario, Vec<f64>, f64) {
        use rmures::algo::planners::fhpe::{FhpeParams, FhpePlanner};
        let s = scenario("graph: museum\nrobots: {count: 5}\nalgorithm: random_walk\n");
        let b = belief::from_history(&s, std::slice::from_ref(&s.starts));
        let p = FhpeParams {
            horizon: 5,
            discount: 0.98,
        };
        let fhpe = FhpePlanner::new(&s, &p).walks(&b, &s.starts);
        let warm = objective(&s, &b, &fhpe, 0.98);
        (s, b, warm)
    }

    #[test]
    fn a_solve_stopped_at_once_keeps_the_warm_start() {
        // far too little time to solve MUSEUM with 5 robots: the plan is then
        // the warm start (FHPE's) or better, never worse and never missing
        let (s, b, warm) = museum5_at_the_depot();
        for formulation in [Formulation::Robots, Formulation::TeamFlow] {
            let p = MilpParams {
                time_limit: 1e-3,
                lp_iteration_limit: None,
                formulation,
                ..MilpParams::default()
            };
            let d = MilpPlanner::new(&s, &p).solve(&s.starts, &b).unwrap();
            assert!(d.hit_time_limit, "{formulation:?} solved in 1 ms?");
            assert!(
                d.objective <= warm + 1e-9,
                "{formulation:?}: {} vs the warm start's {warm}",
                d.objective
            );
            assert!(
                d.gap > 0.0,
                "{formulation:?}: a 1 ms solve cannot be proven optimal"
            );
        }
    }

    #[test]
    fn a_solve_stopped_by_its_lp_budget_keeps_the_warm_start() {
        // a budget of 1 simplex iteration fires at HiGHS's first limit check:
        // the stop is the budget's (not the clock's) and the plan is the warm
        // start or better
        let (s, b, warm) = museum5_at_the_depot();
        let solve = |limit, formulation| {
            let p = MilpParams {
                lp_iteration_limit: Some(limit),
                formulation,
                ..MilpParams::default()
            };
            MilpPlanner::new(&s, &p).solve(&s.starts, &b).unwrap()
        };
        let mut first = None;
        for formulation in [Formulation::Robots, Formulation::TeamFlow] {
            let d = solve(1, formulation);
            assert!(
                d.hit_lp_iteration_limit,
                "{formulation:?}: the budget did not fire"
            );
            assert!(!d.hit_time_limit, "{formulation:?}");
            assert!(d.lp_iterations >= 1, "{formulation:?}: {}", d.lp_iterations);
            assert!(
                d.objective <= warm + 1e-9,
                "{formulation:?}: {} vs the warm start's {warm}",
                d.objective
            );
            first = Some(d);
        }
        // a budget beyond the first check's count buys more work, and it is counted
        let first = first.expect("the team-flow solve");
        let more = solve(first.lp_iterations + 2000, Formulation::TeamFlow);
        assert!(
            more.lp_iterations > first.lp_iterations,
            "{} vs {}",
            more.lp_iterations,
            first.lp_iterations
        );
        assert!(
            more.gap <= first.gap + 1e-12,
            "{} vs {}",
            more.gap,
            first.gap
        );
    }

    #[test]
    fn a_budget_limited_run_is_identical_across_thread_counts() {
        // every solve stops at its LP budget, none at the clock: results.json is
        // byte-identical whatever the thread count (the time limit could not
        // promise this; the budget can)
        let y = "name: t\nseed: 3\ngraph: museum\nrobots: {count: 3}\nhorizon: 12\nfailure: {predeployment: 0.2, in_execution: 0.05}\nalgorithm: {milp: {lp_iteration_limit: 150, replan_every: 2}}\nevaluation: {runs: 40}\n";
        let exp = config::load_text("t.yaml", y, ".".as_ref(), "t", &[]).unwrap();
        let run = |threads| {
            let opts = RunOptions {
                threads: Some(threads),
                ..RunOptions::default()
            };
            let r = runner::run(&exp, &opts, &()).unwrap();
            let stats = r.timings[0].planner.clone().expect("milp stats");
            (rmures::report::results_json(&exp, &r), stats)
        };
        let (one, stats) = run(1);
        let (two, stats2) = run(2);
        assert_eq!(one, two, "1 vs 2 threads differ");
        assert_eq!(stats, stats2, "the solver's counts differ");
        let solves = stats["milp_solves"].as_u64().unwrap();
        assert!(solves > 0, "{stats}");
        assert_eq!(
            stats["milp_lp_iteration_limit_hits"].as_u64(),
            Some(solves),
            "every solve must stop at its budget: {stats}"
        );
        assert_eq!(stats["milp_time_limit_hits"].as_u64(), Some(0), "{stats}");
    }

    #[test]
    fn the_formulation_reaches_the_brute_force_optimum() {
        let yamls = [
            "graph: {nodes: [1, 2, 3, 4, 5, 6], edges: [[1, 2], [2, 3], [3, 4], [2, 5], [5, 6], [6, 4]]}\nrobots: {count: 2, start: [1, 3]}\ntarget: {motion: random_walk, start: uniform}\nalgorithm: random_walk\n",
            "graph: {grid: {width: 3, height: 3}}\nrobots: {count: 2, start: [1, 1]}\ntarget: {motion: random_walk}\nalgorithm: random_walk\n",
            "graph: {line: {length: 6}}\nrobots: {count: 1, start: 3}\ntarget: {motion: {matrix: {1: {1: 1}, 2: {1: 0.5, 3: 0.5}, 3: {3: 1}, 4: {5: 1}, 5: {6: 1}, 6: {6: 1}}}, start: uniform}\nalgorithm: random_walk\n",
        ];
        for y in yamls {
            let s = scenario(y);
            let mut b = s.target.start.clone();
            belief::condition(&mut b, &s.starts, &s.target.start);
            let settings = (1..=3).flat_map(|h| {
                [false, true].into_iter().flat_map(move |warm_start| {
                    [Formulation::Robots, Formulation::TeamFlow]
                        .map(|formulation| (h, warm_start, formulation))
                })
            });
            for (h, warm_start, formulation) in settings {
                // solved to the gap: no LP budget (the formulation is under test)
                let p = MilpParams {
                    horizon: h,
                    gap: 1e-4,
                    warm_start,
                    formulation,
                    lp_iteration_limit: None,
                    ..MilpParams::default()
                };
                let d = MilpPlanner::new(&s, &p).solve(&s.starts, &b).unwrap();
                let walks: Vec<Vec<Vec<NodeId>>> =
                    s.starts.iter().map(|&q| all_walks(&s, q, h)).collect();
                let mut best = f64::INFINITY;
                let combos: usize = walks.iter().map(Vec::len).product();
                for k in 0..combos {
                    let mut r = k;
                    let pick: Vec<Vec<NodeId>> = walks
                        .iter()
                        .map(|ws| {
                            let w = ws[r % ws.len()].clone();
                            r /= ws.len();
                            w
                        })
                        .collect();
                    best = best.min(objective(&s, &b, &pick, p.discount));
                }
                // never better than the true optimum (the model is not a relaxation),
                // and within HiGHS's default relative gap (1e-4) of it
                assert!(
                    d.objective >= best - 1e-9 && d.objective <= best + 1e-4 * best.max(1.0),
                    "h {h} warm {warm_start} {formulation:?}: milp {} vs brute {best}\n{y}",
                    d.objective
                );
                assert!(d.gap <= 1e-4 + 1e-12, "gap {}", d.gap); // HiGHS's default mip_rel_gap
                for (i, &v) in d.next.iter().enumerate() {
                    assert!(s.graph.is_move(s.starts[i], v));
                }
                // the decoded walks (for the flow, its split into one walk per
                // robot) are walks from the robots' nodes that realise the objective
                for (w, &q) in d.walks.iter().zip(&s.starts) {
                    assert_eq!(w.len(), h + 1);
                    assert_eq!(w[0], q);
                    assert!(w.windows(2).all(|m| s.graph.is_move(m[0], m[1])), "{w:?}");
                }
                let realised = objective(&s, &b, &d.walks, p.discount);
                // the captured mass HiGHS maximised: all the mass the belief
                // carries, discounted, less what the walks leave uncaught
                let (mut mass, mut alpha, mut g) = (0.0, b.clone(), 1.0);
                for _ in 0..h {
                    g *= p.discount;
                    alpha = belief::predict(&s, &alpha);
                    mass += g * alpha.iter().sum::<f64>();
                }
                assert!(
                    (d.captured - (mass - realised)).abs() <= 1e-6,
                    "{formulation:?}: captured {} vs {}",
                    d.captured,
                    mass - realised
                );
                assert!(
                    (realised - d.objective).abs() <= 1e-6,
                    "{formulation:?}: walks give {realised}, the solver says {}",
                    d.objective
                );
            }
        }
    }

    #[test]
    fn it_heads_for_a_known_stationary_target_and_runs_end_to_end() {
        let y = "graph: {line: {length: 7}}\nrobots: {count: 1, start: 1}\ntarget: {motion: stationary, start: {node: 6}}\nhorizon: 10\nalgorithm: {milp: {horizon: 5}}\nfailure: {predeployment: 0.25}\nevaluation: {runs: 4000}\n";
        // (the target is 5 hops away, so within the horizon: with a shorter one
        // every plan catches nothing and the MILP has no reason to move)
        let exp = config::load_text("t.yaml", y, ".".as_ref(), "t", &[]).unwrap();
        let c = runner::run(&exp, &RunOptions::default(), &())
            .unwrap()
            .cells
            .remove(0);
        // walks straight there: T = 5 when the robot is deployed, t_max otherwise
        let expect = 0.75 * 5.0 + 0.25 * 10.0;
        assert!(
            (c.exact_mean_capture_time.unwrap() - expect).abs() < 1e-9,
            "{:?}",
            c.exact_mean_capture_time
        );
        assert!(
            (c.mean_capture_time - expect).abs() < 4.0 * c.ci95_half_width.unwrap() / 1.96 + 1e-9
        );
    }

    #[test]
    fn replanning_every_horizon_executes_the_plan() {
        // the target sits 5 hops away, within the horizon h = 5: with theta = 5
        // the robot executes one plan, with theta = 3 it re-plans once on the
        // way, and either way arrives at t = 5 as with theta = 1 (when deployed)
        for theta in [1, 3, 5] {
            let y = format!("graph: {{line: {{length: 7}}}}\nrobots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{node: 6}}}}\nhorizon: 10\nalgorithm: {{milp: {{horizon: 5, replan_every: {theta}}}}}\nfailure: {{predeployment: 0.25}}\nevaluation: {{runs: 200}}\n");
            let exp = config::load_text("t.yaml", &y, ".".as_ref(), "t", &[]).unwrap();
            let c = runner::run(&exp, &RunOptions::default(), &())
                .unwrap()
                .cells
                .remove(0);
            assert!(
                (c.exact_mean_capture_time.unwrap() - (0.75 * 5.0 + 0.25 * 10.0)).abs() < 1e-9,
                "theta {theta}: {:?}",
                c.exact_mean_capture_time
            );
        }
        let bad =
            "graph: museum\nrobots: {count: 2}\nalgorithm: {milp: {horizon: 3, replan_every: 4}}\n";
        let e = config::load_text("t.yaml", bad, ".".as_ref(), "t", &[]).unwrap_err();
        assert!(
            e.to_string()
                .contains("algorithm.milp.replan_every: must be in 1..=horizon"),
            "{e}"
        );
    }

    #[test]
    fn a_zero_lp_budget_is_refused_and_null_removes_it() {
        let y = |b: &str| {
            format!("graph: museum\nrobots: {{count: 2}}\nalgorithm: {{milp: {{lp_iteration_limit: {b}}}}}\n")
        };
        let e = config::load_text("t.yaml", &y("0"), ".".as_ref(), "t", &[]).unwrap_err();
        assert!(
            e.to_string()
                .contains("algorithm.milp.lp_iteration_limit: must be positive"),
            "{e}"
        );
        let exp = config::load_text("t.yaml", &y("null"), ".".as_ref(), "t", &[]).unwrap();
        let resolved = serde_yaml::to_string(&exp.cells[0].raw.algorithm).unwrap();
        assert!(resolved.contains("lp_iteration_limit: null"), "{resolved}");
    }

    #[test]
    fn decisions_are_deterministic() {
        let s = scenario("graph: office\nrobots: {count: 3}\nalgorithm: random_walk\n");
        let mut b = s.target.start.clone();
        belief::condition(&mut b, &s.starts, &s.target.start);
        let p = MilpParams::default();
        let a = MilpPlanner::new(&s, &p).solve(&s.starts, &b).unwrap();
        let c = MilpPlanner::new(&s, &p).solve(&s.starts, &b).unwrap();
        assert_eq!(a, c);
    }
}

/// Speed figures (run with `scripts/test --test milp -- --ignored --nocapture`):
/// time per decision and objective for a few solver settings.
#[cfg(feature = "milp")]
#[test]
#[ignore]
fn milp_decision_time() {
    use rmures::algo::planners::belief;
    use rmures::algo::planners::milp::Formulation;
    let settings: Vec<(bool, u32)> = std::env::var("MILP_SETTINGS")
        .ok()
        .map(|v| {
            v.split(',')
                .map(|x| {
                    let (w, n) = x.split_once(':').expect("warm:nodes");
                    (w == "warm", n.parse().expect("node limit"))
                })
                .collect()
        })
        .unwrap_or_else(|| vec![(false, 500), (true, 500), (true, 50), (true, 1)]);
    for (graph, n) in [("museum", 3), ("museum", 5), ("office", 5)] {
        let s = scenario(&format!(
            "graph: {graph}\nrobots: {{count: {n}}}\nalgorithm: random_walk\n"
        ));
        // a mid-episode state: the belief after 20 steps with the team parked at the depot
        let mut history = vec![s.starts.clone()];
        for _ in 0..20 {
            history.push(s.starts.clone());
        }
        for (what, b) in [
            ("t = 0", belief::from_history(&s, &history[..1])),
            ("t = 20", belief::from_history(&s, &history)),
        ] {
            for (&(warm_start, node_limit), formulation) in settings
                .iter()
                .flat_map(|x| [(x, Formulation::Robots), (x, Formulation::TeamFlow)])
                .filter(|(_, f)| {
                    std::env::var("MILP_FORMULATION").map_or(true, |v| v == format!("{f:?}"))
                })
            {
                // the docs' table: how far each encoding closes in 5 s,
                // with no LP budget
                let p = MilpParams {
                    warm_start,
                    node_limit,
                    formulation,
                    lp_iteration_limit: None,
                    time_limit: 5.0,
                    ..MilpParams::default()
                };
                let planner = MilpPlanner::new(&s, &p);
                let t = std::time::Instant::now();
                let d = planner.solve(&s.starts, &b).unwrap();
                println!(
                    "{graph} N = {n} {what} {formulation:?} warm {warm_start:5} nodes {node_limit:4}: {:.3} s per decision, objective {:.6} (gap {:.4})",
                    t.elapsed().as_secs_f64(),
                    d.objective,
                    d.gap
                );
            }
        }
    }
}
