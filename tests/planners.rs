//! Planners: `optimal_paths` against brute force, `resilient_planner`'s gap to
//! the optimum on random small instances, the paper's Fig. 4 toy, FHPE sanity.
//!
//! Fast tests run with `cargo test --release --test planners`; the speed
//! figures with `cargo test --release --test planners -- --ignored --nocapture planner_speed`.

use proptest::prelude::*;
use rand_core::Rng;
use rmures::algo::planners::dense;
use rmures::algo::planners::fhpe::{FhpeParams, FhpePlanner};
use rmures::algo::planners::memo::Memoized;
use rmures::algo::planners::optimal_paths::{all_walks, optimum, plan_count};
use rmures::algo::planners::resilient::{plan, ConstructScore, ResilientPlannerParams};
use rmures::exact::{self, ExactLimits};
use rmures::graph::{Graph, NodeId};
use rmures::label::Label;
use rmures::model::{
    CaptureRule, ExecFailures, FailedRobots, FailureModel, Motion, Scenario, TargetModel,
};
use rmures::policy::ControllerFactory;
use rmures::rng::{stream, unit_f64, Purpose};
use std::sync::Arc;

fn load(yaml: &str) -> Scenario {
    let exp = rmures::config::load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[]).unwrap();
    exp.cells[0].scenario.clone()
}

fn fig4(rho: f64) -> Scenario {
    // t_max = 2: with t_max = 1 every plan has E[T] = 1 (an uncaught target
    // also counts T = t_max); with t_max = 2, E[T] = 2 - P(capture at step 1),
    // since a capture at step 2 leaves T = 2 either way.
    load(&format!(
        "graph: fig4_toy\nrobots: {{count: 2, start: D}}\n\
         target: {{motion: stationary, start: {{weights: {{A: 0.8, B: 0.2}}}}}}\n\
         failure: {{in_execution: {rho}}}\nhorizon: 2\nalgorithm: resilient_planner\n"
    ))
}

fn first_moves(s: &Scenario, paths: &[Vec<NodeId>]) -> Vec<String> {
    let mut v: Vec<String> = paths
        .iter()
        .map(|p| s.graph.label(p[1]).to_string())
        .collect();
    v.sort();
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn fig4_disperse_exactly_below_quarter(rho in prop_oneof![0.0f64..0.24, 0.26f64..0.95]) {
        let s = fig4(rho);
        let (opt, e_opt, _) = optimum(&s).unwrap();
        let (pl, _) = plan(&s, &ResilientPlannerParams::default());
        let e_pl = exact::evaluate(&s, &pl, &ExactLimits::default()).unwrap().mean_capture_time;
        let want: Vec<String> = if rho < 0.25 { vec!["A".into(), "B".into()] } else { vec!["A".into(), "A".into()] };
        prop_assert_eq!(first_moves(&s, &opt), want.clone());
        prop_assert_eq!(first_moves(&s, &pl), want);
        let p_capture = if rho < 0.25 { 1.0 - rho } else { 0.8 * (1.0 - rho * rho) };
        prop_assert!((e_opt - (2.0 - p_capture)).abs() < 1e-12);
        prop_assert!((e_pl - e_opt).abs() < 1e-12);
    }
}

/// A random connected graph on `n` nodes (a random tree plus extra edges).
fn random_graph(rng: &mut impl Rng, n: usize) -> Graph {
    let labels: Vec<Label> = (0..n).map(|i| Label::int(i as i64)).collect();
    let mut edges = Vec::new();
    for v in 1..n {
        let u = (rng.next_u64() % v as u64) as usize;
        edges.push((u, v));
    }
    let extra = (rng.next_u64() % 3) as usize;
    for _ in 0..extra {
        let u = (rng.next_u64() % n as u64) as usize;
        let v = (rng.next_u64() % n as u64) as usize;
        if u != v && !edges.contains(&(u, v)) && !edges.contains(&(v, u)) {
            edges.push((u, v));
        }
    }
    let e: Vec<(Label, Label)> = edges
        .iter()
        .map(|&(u, v)| (labels[u].clone(), labels[v].clone()))
        .collect();
    Graph::new("random", labels.clone(), &e, Some(labels[0].clone())).unwrap()
}

/// A random small instance; `k` picks the failure mode family.
fn random_instance(seed: u64) -> Scenario {
    let mut rng = stream(seed, 77, Purpose::Setup, 0);
    let n = 4 + (rng.next_u64() % 4) as usize;
    let g = Arc::new(random_graph(&mut rng, n));
    let nr = 2 + (rng.next_u64() % 2) as usize;
    let t_max = if nr == 2 {
        2 + (rng.next_u64() % 3) as u32
    } else {
        2 + (rng.next_u64() % 2) as u32
    };
    let shared_start = rng.next_u64() % 2 == 0;
    let starts: Vec<NodeId> = (0..nr)
        .map(|_| {
            if shared_start {
                0
            } else {
                (rng.next_u64() % n as u64) as usize
            }
        })
        .collect();
    let mut start: Vec<f64> = (0..n).map(|_| unit_f64(&mut rng)).collect();
    let tot: f64 = start.iter().sum();
    start.iter_mut().for_each(|x| *x /= tot);
    let motion = match rng.next_u64() % 4 {
        0 => Motion::Stationary,
        1 => Motion::ReactiveAdversarial,
        _ => Motion::RandomWalk,
    };
    let pre: Vec<f64> = (0..nr).map(|_| 0.4 * unit_f64(&mut rng)).collect();
    let mode = rng.next_u64() % 6;
    let in_execution = match mode {
        0 => ExecFailures::Schedule(vec![1 + (rng.next_u64() % t_max as u64) as u32]),
        1 => ExecFailures::PerStep(vec![0.0; nr]),
        _ => ExecFailures::PerStep((0..nr).map(|_| 0.3 * unit_f64(&mut rng)).collect()),
    };
    let failed_robots = if rng.next_u64() % 4 == 0 {
        FailedRobots::StationarySensor
    } else {
        FailedRobots::Withdraw
    };
    let capture = if rng.next_u64() % 3 == 0 {
        CaptureRule::NodeOrSwap
    } else {
        CaptureRule::Node
    };
    Scenario {
        graph: g,
        starts,
        target: TargetModel::new(start, motion, 1),
        failure: FailureModel {
            predeployment: pre,
            in_execution,
            failed_robots,
        },
        capture,
        t_max,
    }
}

fn padded(s: &Scenario, mut p: Vec<Vec<NodeId>>) -> Vec<Vec<NodeId>> {
    rmures::policy::pad_paths(&mut p, s.t_max);
    p
}

#[test]
fn dense_evaluator_matches_exact() {
    for seed in 0..60 {
        let s = random_instance(seed);
        if dense::dense_exact_reason(&s).is_some() {
            continue;
        }
        let walks: Vec<Vec<Vec<NodeId>>> = s.starts.iter().map(|&v| all_walks(&s, v)).collect();
        for k in 0..5usize {
            let paths: Vec<Vec<NodeId>> = walks
                .iter()
                .enumerate()
                .map(|(i, w)| w[(k * 7 + i * 3) % w.len()].clone())
                .collect();
            let a = exact::evaluate(&s, &paths, &ExactLimits::default())
                .unwrap()
                .mean_capture_time;
            let b = dense::mean_capture_time(&s, &padded(&s, paths));
            assert!((a - b).abs() < 1e-9, "seed {seed}: exact {a} dense {b}");
        }
    }
}

#[test]
fn optimal_paths_equals_brute_force() {
    let mut checked = 0;
    for seed in 100..140 {
        let s = random_instance(seed);
        let walks: Vec<Vec<Vec<NodeId>>> = s.starts.iter().map(|&v| all_walks(&s, v)).collect();
        let total: usize = walks.iter().map(|w| w.len()).product();
        if total > 20_000 {
            continue;
        }
        // brute force: every joint plan, no symmetry reduction
        let mut best = f64::INFINITY;
        let mut idx = vec![0usize; walks.len()];
        'outer: loop {
            let plan: Vec<Vec<NodeId>> = idx
                .iter()
                .enumerate()
                .map(|(r, &i)| walks[r][i].clone())
                .collect();
            best = best.min(
                exact::evaluate(&s, &plan, &ExactLimits::default())
                    .unwrap()
                    .mean_capture_time,
            );
            for r in 0..idx.len() {
                idx[r] += 1;
                if idx[r] < walks[r].len() {
                    continue 'outer;
                }
                idx[r] = 0;
            }
            break;
        }
        let (_, e, scored) = optimum(&s).unwrap();
        assert!(
            (e - best).abs() < 1e-10,
            "seed {seed}: optimal_paths {e}, brute force {best}"
        );
        assert!(scored as f64 <= plan_count(&s) + 0.5);
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} instances small enough");
}

/// `resilient_planner`'s plan for `s` under `p` and its exact `E[T]`.
fn planned_e(s: &Scenario, p: &ResilientPlannerParams) -> (Vec<Vec<NodeId>>, f64) {
    let (pl, _) = plan(s, p);
    let e = exact::evaluate(s, &pl, &ExactLimits::default())
        .unwrap()
        .mean_capture_time;
    (pl, e)
}

/// Relative gaps to the optimum, each with its instance's seed.
#[derive(Default)]
struct Gaps(Vec<(f64, u64)>);

impl Gaps {
    fn mean(&self) -> f64 {
        self.0.iter().map(|g| g.0).sum::<f64>() / self.0.len() as f64
    }
    /// The largest gap and its seed (the first of equals).
    fn worst(&self) -> (f64, u64) {
        self.0
            .iter()
            .cloned()
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
    fn optimal(&self) -> usize {
        self.0.iter().filter(|g| g.0 < 1e-9).count()
    }
    fn print(&self, search: &str) {
        let worst = self.worst();
        println!(
            "{search} vs optimal_paths on {} random instances: mean relative gap {:.4}%, worst {:.4}% (seed {}), optimal in {}",
            self.0.len(),
            100.0 * self.mean(),
            100.0 * worst.0,
            worst.1,
            self.optimal()
        );
    }
}

#[test]
fn resilient_planner_gap_to_optimum() {
    let thorough = ResilientPlannerParams {
        kicks: 100,
        guided_kicks: 500,
        ..Default::default()
    };
    // the default search, then windows of two robots at once
    let pairs = ResilientPlannerParams {
        pair_window: 2,
        ..Default::default()
    };
    // the default search from the independent planner's construction
    let exact_tail = ResilientPlannerParams {
        construct_score: ConstructScore::ExactTail,
        construct_passes: 2,
        ..Default::default()
    };
    let (mut gaps, mut thorough_gaps, mut pair_gaps, mut tail_gaps) = (
        Gaps::default(),
        Gaps::default(),
        Gaps::default(),
        Gaps::default(),
    );
    let mut seed = 1000;
    while gaps.0.len() < 100 {
        seed += 1;
        let s = random_instance(seed);
        if plan_count(&s) > 30_000.0 {
            continue;
        }
        let (_, e_opt, _) = optimum(&s).unwrap();
        let (pl, e) = planned_e(&s, &ResilientPlannerParams::default());
        for (p, &st) in pl.iter().zip(&s.starts) {
            assert_eq!(p[0], st);
            assert!(p.windows(2).all(|w| s.graph.is_move(w[0], w[1])));
        }
        assert!(e >= e_opt - 1e-9, "seed {seed}: planner below the optimum?");
        gaps.0.push(((e - e_opt) / e_opt, seed));
        // the thorough search (docs/planners.md) and the pair windows start
        // from this plan: never below the optimum, never above the default
        for (p, more, name) in [
            (&thorough, &mut thorough_gaps, "thorough"),
            (&pairs, &mut pair_gaps, "pair windows"),
        ] {
            let (_, e_more) = planned_e(&s, p);
            assert!(
                e_opt - 1e-9 <= e_more && e_more <= e + 1e-9 * e,
                "seed {seed}: {name} {e_more}, default {e}, optimum {e_opt}"
            );
            more.0.push(((e_more - e_opt) / e_opt, seed));
        }
        // another start: never below the optimum, legal like the rest
        let (pl, e_tail) = planned_e(&s, &exact_tail);
        assert!(pl
            .iter()
            .all(|p| p.windows(2).all(|w| s.graph.is_move(w[0], w[1]))));
        assert!(
            e_tail >= e_opt - 1e-9,
            "seed {seed}: exact_tail below the optimum?"
        );
        tail_gaps.0.push(((e_tail - e_opt) / e_opt, seed));
    }
    tail_gaps.print("exact-tail construction ({construct_score: exact_tail, construct_passes: 2})");
    assert!(
        tail_gaps.mean() < 0.01,
        "exact_tail's mean gap {}",
        tail_gaps.mean()
    );
    pair_gaps.print("pair windows ({pair_window: 2})");
    // measured (the same 100 instances): mean 0.055 %, worst 1.9 % (seed
    // 1002), optimal in 89: the moves of two robots at once close most of
    // the default's gap, the worst case (seed 1036) included
    let (pair_mean, pair_worst) = (pair_gaps.mean(), pair_gaps.worst());
    assert!(
        pair_mean < 0.5 * gaps.mean(),
        "pair windows' mean gap {pair_mean}"
    );
    assert!(
        pair_worst.0 < 0.05,
        "pair windows' worst gap {pair_worst:?}"
    );
    thorough_gaps.print("thorough search ({kicks: 100, guided_kicks: 500})");
    gaps.print("resilient_planner");
    let (mean, worst, optimal) = (gaps.mean(), gaps.worst(), gaps.optimal());
    // measured (seed 1000.., 100 instances): mean 0.44 %, worst 13.2 % (seed
    // 1036: reactive target, both robots would have to change at once, which
    // one-robot-at-a-time descent cannot do), optimal in 67
    assert!(mean < 0.01, "mean gap {mean}");
    assert!(worst.0 < 0.20, "worst gap {:?}", worst);
    assert!(optimal >= 50, "optimal in only {optimal}");
}

/// The opt-in moves (rebuilds with their own look-ahead, random and guided
/// kicks, whole-path re-routes, windows of two robots at once, time
/// shifts) start from
/// the default search's plan and keep a change only on a strict exact
/// gain, so they never end worse than the default; on random instances
/// each must also find something.
#[test]
fn rebuilds_kicks_reroutes_and_pair_windows_never_worsen_the_default_plan() {
    let exact_e = |s: &Scenario, p: &ResilientPlannerParams| planned_e(s, p).1;
    // windows of one step, so that the tiny instances' plans are not
    // already optimal for every single robot (a window of 4 covers t_max)
    let base = ResilientPlannerParams {
        window: 1,
        ..Default::default()
    };
    let moves = [
        ResilientPlannerParams {
            rebuilds: 2,
            rebuild_horizon: Some(2),
            ..base.clone()
        },
        ResilientPlannerParams {
            kicks: 30,
            ..base.clone()
        },
        ResilientPlannerParams {
            guided_kicks: 30,
            ..base.clone()
        },
        ResilientPlannerParams {
            reroutes: 2,
            ..base.clone()
        },
        ResilientPlannerParams {
            pair_window: 1,
            ..base.clone()
        },
        ResilientPlannerParams {
            shifts: 2,
            ..base.clone()
        },
        ResilientPlannerParams {
            kicks: 30,
            kick_shifts: true,
            shift_span: 3,
            ..base.clone()
        },
    ];
    let (mut better, mut seed, mut checked) = ([0; 7], 2000, 0);
    let mut kick_shifts = 0;
    while checked < 40 {
        seed += 1;
        let s = random_instance(seed);
        let e0 = exact_e(&s, &base);
        for (i, p) in moves.iter().enumerate() {
            let e = exact_e(&s, p);
            if p.kick_shifts {
                kick_shifts += plan(&s, p).1.kick_shifts_kept;
            }
            assert!(
                e <= e0 + 1e-9 * e0,
                "seed {seed}, move {i}: {e} worse than the default's {e0}"
            );
            if e < e0 - 1e-9 * e0 {
                better[i] += 1;
            }
        }
        checked += 1;
    }
    // rebuilds, kicks, guided kicks, re-routes, pair windows, time shifts,
    // kicks with time shifts
    assert!(
        better.iter().all(|&b| b > 0),
        "improved instances per move (of {checked}): {better:?}"
    );
    // the kicks alone improve too: the shifts after them must also act
    assert!(kick_shifts > 0, "no kick kept a time shift");
}

/// With stationary sensors and in-execution failures the search runs on a
/// `withdraw` stand-in, where a move's gain is the stand-in's and can be a
/// loss on the scenario (before the guard: kicks ended worse on 38 and
/// exchanges on 58 of 833 such instances, by up to 16.7 %, e.g. seeds 13,
/// 3018, 3063). The plans before the opt-in moves are polished too and the
/// best exact one kept, so none ends worse than the default search.
#[test]
fn on_a_withdraw_stand_in_no_opt_in_move_ends_worse_than_the_default() {
    let base = ResilientPlannerParams {
        window: 1,
        ..Default::default()
    };
    let moves = [
        ResilientPlannerParams {
            kicks: 30,
            ..base.clone()
        },
        ResilientPlannerParams {
            exchanges: 3,
            ..base.clone()
        },
        ResilientPlannerParams {
            kicks: 20,
            guided_kicks: 20,
            pair_window: 1,
            ..base.clone()
        },
    ];
    let (mut better, mut seed, mut checked) = ([0; 3], 3000, 0);
    while checked < 100 {
        seed += 1;
        let s = random_instance(seed);
        if dense::dense_exact_reason(&s).is_none() {
            continue;
        }
        checked += 1;
        let e0 = planned_e(&s, &base).1;
        for (i, p) in moves.iter().enumerate() {
            let e = planned_e(&s, p).1;
            assert!(
                e <= e0 + 1e-9 * e0,
                "seed {seed}, move {i}: {e} worse than the default's {e0}"
            );
            if e < e0 - 1e-9 * e0 {
                better[i] += 1;
            }
        }
    }
    // the guard keeps the moves' real gains
    assert!(
        better.iter().all(|&b| b >= 3),
        "improved instances per move (of {checked}): {better:?}"
    );
}

fn line_scenario(target_at: usize, n: usize, t_max: u32) -> Scenario {
    let labels: Vec<Label> = (0..n).map(|i| Label::int(i as i64)).collect();
    let e: Vec<(Label, Label)> = (1..n)
        .map(|i| (labels[i - 1].clone(), labels[i].clone()))
        .collect();
    let g = Arc::new(Graph::new("line", labels.clone(), &e, Some(labels[0].clone())).unwrap());
    let mut start = vec![0.0; n];
    start[target_at] = 1.0;
    Scenario {
        graph: g,
        starts: vec![0, 0],
        target: TargetModel::new(start, Motion::Stationary, 1),
        failure: FailureModel::none(2),
        capture: CaptureRule::Node,
        t_max,
    }
}

fn rollout(s: &Scenario, f: &Memoized<FhpePlanner>) -> Vec<Vec<NodeId>> {
    let mut c = f.start(stream(0, 0, Purpose::Policy, 0));
    let mut pos = s.starts.clone();
    let mut next = pos.clone();
    let mut paths: Vec<Vec<NodeId>> = pos.iter().map(|&p| vec![p]).collect();
    for t in 1..=s.t_max {
        c.step(t, &pos, &mut next);
        for i in 0..pos.len() {
            assert!(s.graph.is_move(pos[i], next[i]), "illegal move");
            pos[i] = next[i];
            paths[i].push(pos[i]);
        }
    }
    paths
}

#[test]
fn fhpe_goes_to_a_known_stationary_target() {
    // 4 hops away, within the horizon h = 5: straight there
    let s = line_scenario(4, 10, 12);
    let f = Memoized::new(FhpePlanner::new(&s, &FhpeParams::default()));
    let paths = rollout(&s, &f);
    assert_eq!(&paths[0][..5], &[0, 1, 2, 3, 4], "{paths:?}");
    let e = exact::evaluate(&s, &paths, &ExactLimits::default()).unwrap();
    assert_eq!(e.mean_capture_time, 4.0);
    // 8 hops away, beyond the horizon: no walk sees any mass, every score
    // ties and the lexicographically smallest walk (stay at node 0) wins.
    // This is FHPE as specified (baselines.md section 7), a known weakness.
    let s = line_scenario(8, 10, 12);
    let f = Memoized::new(FhpePlanner::new(&s, &FhpeParams::default()));
    let paths = rollout(&s, &f);
    assert!(paths.iter().all(|p| p.iter().all(|&v| v == 0)), "{paths:?}");
}

#[test]
fn fhpe_is_deterministic_and_legal_on_museum() {
    let s = load("graph: museum\nrobots: {count: 3}\ntarget: {motion: random_walk}\nhorizon: 30\nalgorithm: fhpe\n");
    let f1 = Memoized::new(FhpePlanner::new(&s, &FhpeParams::default()));
    let f2 = Memoized::new(FhpePlanner::new(&s, &FhpeParams::default()));
    let a = rollout(&s, &f1);
    let b = rollout(&s, &f2);
    let c = rollout(&s, &f1); // from the cache
    assert_eq!(a, b);
    assert_eq!(a, c);
    // the robots spread out rather than moving as one
    assert!(a[0] != a[1] || a[1] != a[2]);
    assert!(f1.is_deterministic());
}

#[test]
fn fhpe_two_robots_split_two_rooms() {
    // fig4 toy without failures: target at A (0.8) or B (0.2); sequential
    // allocation sends robot 1 to A and robot 2 to B
    let s = fig4(0.0);
    let f = Memoized::new(FhpePlanner::new(
        &s,
        &FhpeParams {
            horizon: 2,
            discount: 0.98,
        },
    ));
    let paths = rollout(&s, &f);
    assert_eq!(s.graph.label(paths[0][1]).to_string(), "A");
    assert_eq!(s.graph.label(paths[1][1]).to_string(), "B");
}

#[test]
#[ignore]
fn planner_speed() {
    for n in [3, 5] {
        println!("{}", rmures::bench::planners::report(n).unwrap());
    }
}

/// `adaptive_planner` under pre-deployment failures (where it is evaluated
/// exactly): never worse than the fixed plan it starts from, strictly better
/// on some instances, and identical to it when no robot can fail.
#[test]
fn adaptive_planner_improves_on_its_fixed_plan() {
    use rmures::algo::planners::adaptive::AdaptivePlannerAlgorithm;
    use rmures::algo::{Algorithm, PrepareContext};
    use rmures::policy::Policy;
    let ctx = PrepareContext::default();
    let params = ResilientPlannerParams::default();
    let (mut checked, mut better, mut below_best_fixed) = (0, 0, 0);
    for seed in 2000..2080 {
        let mut s = random_instance(seed);
        s.failure.in_execution = ExecFailures::PerStep(vec![0.0; s.num_robots()]);
        s.failure.failed_robots = FailedRobots::Withdraw;
        let no_failure = seed % 8 == 0;
        if no_failure {
            s.failure.predeployment.iter_mut().for_each(|p| *p = 0.0);
        }
        s.t_max += 2; // room to re-plan after the first move
        let (fixed, _) = plan(&s, &params);
        let e_fixed = exact::evaluate(&s, &fixed, &ExactLimits::default())
            .unwrap()
            .mean_capture_time;
        let prepared = AdaptivePlannerAlgorithm(params.clone())
            .prepare(&s, &ctx)
            .unwrap();
        let Policy::Controller(f) = &prepared.policy else {
            panic!("adaptive_planner is a controller")
        };
        let e = exact::evaluate_controller(&s, f.as_ref(), &ExactLimits::default())
            .unwrap()
            .mean_capture_time;
        if no_failure {
            assert!((e - e_fixed).abs() < 1e-12, "seed {seed}: {e} vs {e_fixed}");
        }
        assert!(
            e <= e_fixed + 1e-9,
            "seed {seed}: adaptive {e} > fixed {e_fixed}"
        );
        better += usize::from(e < e_fixed - 1e-9);
        if plan_count(&s) <= 30_000.0 {
            let (_, e_opt, _) = optimum(&s).unwrap();
            below_best_fixed += usize::from(e < e_opt - 1e-9);
        }
        checked += 1;
    }
    println!("adaptive_planner: better than its fixed plan on {better} of {checked} instances, better than the best fixed plan on {below_best_fixed}");
    assert!(better >= 10, "only {better} improvements");
    assert!(
        below_best_fixed >= 5,
        "only {below_best_fixed} below the fixed optimum"
    );
}

/// A fixed plan replayed as a closed-loop controller.
struct Replay(Vec<Vec<NodeId>>);

impl ControllerFactory for Replay {
    fn start(&self, _rng: rand_chacha::ChaCha8Rng) -> Box<dyn rmures::policy::Controller + '_> {
        Box::new(ReplayEpisode(&self.0))
    }
    fn is_deterministic(&self) -> bool {
        true
    }
}

struct ReplayEpisode<'a>(&'a [Vec<NodeId>]);

impl rmures::policy::Controller for ReplayEpisode<'_> {
    fn step(&mut self, t: u32, _positions: &[NodeId], next: &mut [NodeId]) {
        for (n, p) in next.iter_mut().zip(self.0) {
            *n = p[(t as usize).min(p.len() - 1)];
        }
    }
}

/// The closed-loop evaluator (one rollout per alive set and schedule
/// history) agrees with the fixed-path recursion on replayed plans, for
/// pre-deployment failures and schedules of every length.
#[test]
fn controller_histories_match_the_fixed_path_recursion() {
    let mut checked = 0;
    for seed in 3000..3060 {
        let mut s = random_instance(seed);
        if let ExecFailures::PerStep(p) = &s.failure.in_execution {
            s.failure.in_execution = if seed % 3 == 0 {
                ExecFailures::PerStep(vec![0.0; p.len()])
            } else {
                // one to three failures, possibly more than there are robots
                let k = 1 + (seed % 3) as usize;
                ExecFailures::Schedule((1..=k as u32).map(|j| j.min(s.t_max)).collect())
            };
        }
        let (pl, _) = plan(&s, &ResilientPlannerParams::default());
        let want = exact::evaluate(&s, &pl, &ExactLimits::default()).unwrap();
        let got = exact::evaluate_controller(&s, &Replay(pl), &ExactLimits::default()).unwrap();
        assert!(
            (want.mean_capture_time - got.mean_capture_time).abs() < 1e-9
                && (want.capture_probability - got.capture_probability).abs() < 1e-9,
            "seed {seed}: recursion {} vs histories {}",
            want.mean_capture_time,
            got.mean_capture_time
        );
        checked += 1;
    }
    assert_eq!(checked, 60);
}

/// FHPE under a failure schedule: the exact figure (one rollout per failure
/// history) agrees with Monte Carlo.
#[test]
fn fhpe_under_a_schedule_is_exact() {
    let y = "graph: {grid: {width: 4, height: 4}}\nrobots: {count: 3, start: [1, 1, 1]}\ntarget: {motion: random_walk}\nfailure: {in_execution: {schedule: [2, 5]}}\nhorizon: 12\nalgorithm: {fhpe: {horizon: 3}}\nevaluation: {runs: 20000, exact: true}\n";
    let exp = rmures::config::load_text("t.yaml", y, ".".as_ref(), "t", &[]).unwrap();
    let c = rmures::runner::run(&exp, &rmures::runner::RunOptions::default(), &())
        .unwrap()
        .cells
        .remove(0);
    let exact = c.exact_mean_capture_time.expect("exact under a schedule");
    let se = c.ci95_half_width.unwrap() / 1.96;
    assert!(
        (c.mean_capture_time - exact).abs() < 4.0 * se,
        "Monte Carlo {} vs exact {exact} (se {se})",
        c.mean_capture_time
    );
}

// ---- issue 14: memory budget and the scalable mode ----

mod issue14 {
    use super::*;
    use rmures::algo::planners::sampled::Sampled;
    use rmures::runner::{self, RunOptions};

    fn run_yaml(yaml: &str) -> Vec<rmures::runner::CellResult> {
        let exp = rmures::config::load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[])
            .unwrap_or_else(|e| panic!("{e}"));
        runner::run(&exp, &RunOptions::default(), &())
            .expect("run")
            .cells
    }

    fn load_err(yaml: &str) -> String {
        match rmures::config::load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[]) {
            Ok(_) => panic!("loaded:\n{yaml}"),
            Err(e) => format!("{e}"),
        }
    }

    fn json(c: &rmures::runner::CellResult) -> serde_json::Value {
        serde_json::to_value(c).unwrap()
    }

    /// 12 robots, each out before deployment w.p. 0.1: 4,096 alive sets of
    /// MUSEUM's 70 nodes (2.6 MB), more than a 1 MiB budget holds. Without
    /// the guard the recursion would run and give an exact figure.
    #[test]
    fn issue14_a_tiny_budget_skips_exact_and_keeps_monte_carlo() {
        let yaml = |budget: &str| {
            format!(
                "graph: museum\nrobots: {{count: 12}}\nfailure: {{predeployment: 0.1}}\n\
                 horizon: 20\nalgorithm: random_walk\n\
                 evaluation: {{runs: 50, exact: true{budget}}}\n"
            )
        };
        // random_walk is stochastic: exact: true on it is an error, so use
        // fixed paths (every robot stays) for the fixed-path recursion
        let fixed = |budget: &str| {
            yaml(budget).replace("algorithm: random_walk", "algorithm: {fixed_paths: {paths: [[1], [1], [1], [1], [1], [1], [1], [1], [1], [1], [1], [1]]}}")
        };
        let small = run_yaml(&fixed(", memory_budget_mib: 1"));
        let j = json(&small[0]);
        assert!(j["exact_resiliency_score"].is_null(), "{j}");
        let why = j["exact_skipped"].as_str().expect("a reason");
        assert!(why.contains("memory_budget_mib: 1"), "{why}");
        assert!(why.contains("4.096e3"), "{why}");
        assert!(j["resiliency_score"].as_f64().is_some(), "{j}");
        // the default budget evaluates it, and Monte Carlo is the same
        let big = run_yaml(&fixed(""));
        let k = json(&big[0]);
        assert!(k["exact_resiliency_score"].as_f64().is_some(), "{k}");
        assert_eq!(j["resiliency_score"], k["resiliency_score"]);
    }

    /// The new user's case: 64 fixed paths on a 20x20 grid, `exact: true`,
    /// in-execution failures (2^64 alive sets). Before the guard this grew to
    /// 24 GiB and was killed; now it is refused before allocating and the
    /// Monte Carlo figures stand.
    #[test]
    fn issue14_64_robots_on_a_20x20_grid_skip_exact_instead_of_running_out_of_memory() {
        let paths: Vec<String> = (0..64)
            .map(|i| format!("[1, 2, {}]", if i % 2 == 0 { 3 } else { 22 }))
            .collect();
        let yaml = format!(
            "graph: {{grid: {{width: 20, height: 20}}}}\nrobots: {{count: 64}}\n\
             failure: {{predeployment: 0.1, in_execution: 0.01}}\nhorizon: n\n\
             algorithm: {{fixed_paths: {{paths: [{}]}}}}\n\
             evaluation: {{runs: 20, exact: true}}\n",
            paths.join(", ")
        );
        let c = run_yaml(&yaml);
        let j = json(&c[0]);
        assert!(j["exact_resiliency_score"].is_null(), "{j}");
        let why = j["exact_skipped"].as_str().expect("a reason");
        assert!(why.contains("1.845e19"), "{why}");
        let rs = j["resiliency_score"].as_f64().expect("Monte Carlo RS");
        assert!(rs > 0.0 && rs <= 1.0, "{rs}");
    }

    #[test]
    fn issue14_the_budget_key_is_range_checked() {
        let base = "graph: museum\nrobots: {count: 3}\nalgorithm: random_walk\n";
        let e = load_err(&format!("{base}evaluation: {{memory_budget_mib: 0}}\n"));
        assert!(
            e.contains("evaluation.memory_budget_mib must be in 1..=1048576, got 0"),
            "{e}"
        );
        let e = load_err(&format!(
            "{base}evaluation: {{memory_budget_mib: 2000000}}\n"
        ));
        assert!(e.contains("got 2000000"), "{e}");
        let e = load_err(
            "graph: museum\nrobots: {count: 3}\nalgorithm: {resilient_planner: {rebuilds: 1, rebuild_horizon: 0}}\n",
        );
        assert!(
            e.contains("algorithm.resilient_planner.rebuild_horizon: must be at least 1, got 0"),
            "{e}"
        );
        let e = load_err(
            "graph: museum\nrobots: {count: 3}\nalgorithm: {resilient_planner: {construct_passes: 0}}\n",
        );
        assert!(
            e.contains("algorithm.resilient_planner.construct_passes: must be at least 1, got 0"),
            "{e}"
        );
        let e = load_err(
            "graph: museum\nrobots: {count: 3}\nalgorithm: {resilient_planner: {construct_score: exact}}\n",
        );
        assert!(
            e.contains("construct_score") && e.contains("exact_tail"),
            "{e}"
        );
        let e = load_err(
            "graph: museum\nrobots: {count: 3}\nalgorithm: {resilient_planner: {kick_shifts: true}}\n",
        );
        assert!(
            e.contains("algorithm.resilient_planner.kick_shifts") && e.contains("guided_kicks"),
            "{e}"
        );
    }

    /// The estimate counts what the recursion carries (it is an upper
    /// bound, and exact for independent failures).
    #[test]
    fn issue14_state_estimate_bounds_the_recursion() {
        for seed in 0..60 {
            let s = random_instance(seed);
            let paths = padded(&s, s.starts.iter().map(|&v| vec![v]).collect());
            let e = exact::evaluate(&s, &paths, &ExactLimits::default()).unwrap();
            let est = exact::estimated_states(&s);
            if !s.failure.sensors() || !s.failure.has_in_execution() {
                assert!(
                    e.peak_states as f64 <= est,
                    "seed {seed}: {} states, estimate {est}",
                    e.peak_states
                );
            }
            // a budget one state short of the count refuses, never allocates more
            let tight = ExactLimits {
                max_states: e.peak_states - 1,
                ..ExactLimits::default()
            };
            if e.peak_states > 1 {
                let err = exact::evaluate(&s, &paths, &tight).unwrap_err();
                assert!(err.is_out_of_reach(), "seed {seed}: {err}");
            }
        }
    }

    /// A bounded memo gives the same decisions as an unbounded one: it
    /// only stops storing them.
    #[test]
    fn issue14_a_bounded_memo_changes_nothing_but_its_size() {
        let s = load(
            "graph: {grid: {width: 4, height: 4}}\nrobots: {count: 2}\n\
             failure: {in_execution: 0.05}\nhorizon: 16\nalgorithm: fhpe\n",
        );
        let p = FhpeParams::default();
        let free = Memoized::new(FhpePlanner::new(&s, &p));
        let tight = Memoized::bounded(FhpePlanner::new(&s, &p), 5);
        let policy = |m: Memoized<FhpePlanner>| rmures::policy::Policy::Controller(Box::new(m));
        let (pf, pt) = (policy(free), policy(tight));
        let a = rmures::montecarlo::evaluate(&s, &pf, 3, 9, 200, &|_| {}).unwrap();
        let b = rmures::montecarlo::evaluate(&s, &pt, 3, 9, 200, &|_| {}).unwrap();
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        let stats = |p: &rmures::policy::Policy| match p {
            rmures::policy::Policy::Controller(f) => f.stats().unwrap(),
            _ => unreachable!(),
        };
        let (sf, st) = (stats(&pf), stats(&pt));
        // the tight memo re-plans what it could not keep
        assert!(
            st["decisions_planned"].as_u64() > sf["decisions_planned"].as_u64(),
            "{sf} vs {st}"
        );
    }

    /// The scalable mode's objective is the exact `E[T]` averaged over
    /// sampled failure histories: on random instances (every failure model,
    /// motion, capture rule, sensors) it agrees with the exact recursion
    /// within 5 standard errors.
    #[test]
    fn issue14_sampled_objective_agrees_with_exact() {
        for seed in 0..60 {
            let s = random_instance(seed);
            let mut rng = stream(seed, 5, Purpose::Setup, 1);
            let paths: Vec<Vec<NodeId>> = s
                .starts
                .iter()
                .map(|&v| {
                    let mut p = vec![v];
                    for _ in 0..s.t_max {
                        let nb = s.graph.closed_neighbourhood(*p.last().unwrap());
                        p.push(nb[(rng.next_u64() % nb.len() as u64) as usize] as NodeId);
                    }
                    p
                })
                .collect();
            let e = exact::evaluate(&s, &paths, &ExactLimits::default())
                .unwrap()
                .mean_capture_time;
            let sm = Sampled::new(&s, 4000, seed, 1);
            let v = sm.history_values(&paths);
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
            let se = (var / v.len() as f64).sqrt();
            assert!(
                (mean - e).abs() <= 5.0 * se + 1e-9,
                "seed {seed}: sampled {mean} ± {se}, exact {e}"
            );
        }
    }

    /// With more than 8 robots, or tables over the budget, `mode: auto`
    /// switches to sampled histories (and says so); `mode: exact` refuses.
    #[test]
    fn issue14_resilient_planner_switches_over_and_says_so() {
        let yaml = |extra: &str, algo: &str| {
            format!(
                "graph: museum\nrobots: {{count: 4}}\nfailure: {{predeployment: 0.2}}\n\
                 horizon: 60\nalgorithm: {algo}\nevaluation: {{runs: 50{extra}}}\n"
            )
        };
        let exact_mode = run_yaml(&yaml("", "resilient_planner"));
        let j = json(&exact_mode[0]);
        assert_eq!(j["planner_objective"], "exact", "{j}");
        // MUSEUM, N = 4, t_max 60: 16 x 70 x 8 x (3 x 61 + 7) bytes = 1.7 MB > 1 MiB
        let tiny = run_yaml(&yaml(", memory_budget_mib: 1", "resilient_planner"));
        let k = json(&tiny[0]);
        let obj = k["planner_objective"].as_str().unwrap();
        assert!(obj.starts_with("sampled"), "{k}");
        // its plan is still evaluated exactly (16 states fit 1 MiB)
        let rs_sampled = k["exact_resiliency_score"].as_f64().unwrap();
        let rs_exact = j["exact_resiliency_score"].as_f64().unwrap();
        assert!(rs_exact <= rs_sampled + 1e-12, "{rs_exact} vs {rs_sampled}");
        assert!(rs_sampled < 0.9, "{rs_sampled}");
        let exp = rmures::config::load_text(
            "inline.yaml",
            &yaml(
                ", memory_budget_mib: 1",
                "{resilient_planner: {mode: exact}}",
            ),
            ".".as_ref(),
            "inline",
            &[],
        )
        .unwrap();
        let err = runner::run(&exp, &RunOptions::default(), &()).unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.contains("memory_budget_mib: 1"), "{msg}");
        let e = load_err(
            &yaml("", "{resilient_planner: {mode: exact}}").replace("count: 4", "count: 9"),
        );
        assert!(e.contains("mode") && e.contains("at most 8"), "{e}");
    }

    /// The scalable mode is deterministic and plans past 8 robots; its
    /// plan beats the robots staying at the depot by far.
    #[test]
    fn issue14_sampled_mode_plans_twelve_robots_deterministically() {
        let s = load(
            "graph: {grid: {width: 6, height: 6}}\nrobots: {count: 12}\n\
             failure: {predeployment: 0.2, in_execution: 0.01}\nhorizon: 36\nalgorithm: resilient_planner\n",
        );
        let (a, sa) = rmures::algo::planners::sampled::plan(&s, 16, 3, 1, 1, 2);
        let (b, _) = rmures::algo::planners::sampled::plan(&s, 16, 3, 1, 1, 2);
        assert_eq!(a, b);
        let stay = padded(&s, s.starts.iter().map(|&v| vec![v]).collect());
        let sm = Sampled::new(&s, 16, 1, 2);
        assert!((sm.mean_capture_time(&a) - sa.planned).abs() < 1e-9);
        assert!(
            sa.planned < 0.5 * sm.mean_capture_time(&stay),
            "{} vs staying {}",
            sa.planned,
            sm.mean_capture_time(&stay)
        );
        assert!(sa.planned <= sa.constructed);
    }
}

/// The guided kicks' and re-routes' dynamic programme finds the walk of
/// largest linearised gain: on random instances where the linearisation
/// applies, brute force over every walk of the stretch that re-joins the
/// path agrees with `Others::route` (and the route is a legal walk).
#[test]
fn reroute_finds_the_walk_of_largest_linearised_gain() {
    use rmures::algo::planners::reroute::{self, Others};
    let (mut seed, mut checked) = (5000, 0);
    while checked < 40 {
        seed += 1;
        let s = random_instance(seed);
        if !reroute::applies(&s) || s.t_max < 1 {
            continue;
        }
        let mut rng = stream(seed, 78, Purpose::Setup, 0);
        let (paths, _) = plan(&s, &ResilientPlannerParams::default());
        let tm = s.t_max as usize;
        let r = (rng.next_u64() % s.num_robots() as u64) as usize;
        let a = 1 + (rng.next_u64() % tm as u64) as usize;
        let b = a + (rng.next_u64() % (tm + 1 - a) as u64) as usize;
        let others = Others::new(&s, &paths, r).expect("applies");
        let route = others.route(&s, &paths[r], a, b);
        assert_eq!(route.len(), b + 1 - a);
        let mut full = paths[r].clone();
        full[a..=b].copy_from_slice(&route);
        assert!(
            full.windows(2).all(|w| s.graph.is_move(w[0], w[1])),
            "seed {seed}: {full:?} is not a walk"
        );
        let best = all_walks(&s, s.starts[r])
            .into_iter()
            .filter(|w| w[..a] == paths[r][..a] && w[b + 1..] == paths[r][b + 1..])
            .map(|w| others.gain(&s, &paths[r], a, &w[a..=b]))
            .fold(f64::NEG_INFINITY, f64::max);
        let got = others.gain(&s, &paths[r], a, &route);
        assert!(
            (got - best).abs() <= 1e-12 * best.abs().max(1.0),
            "seed {seed}, robot {r}, steps {a}..={b}: route {got}, brute force {best}"
        );
        checked += 1;
    }
}

/// For one robot, `t_max = 2` and a moving target, the linearised gain of
/// the robot's node at `t = 1` is exactly what it saves: the target's mass
/// there after one move, minus what the robot caught on its start node at
/// `t = 0`. So the gain's differences between the first moves are the exact
/// differences of `E[T]`. This fails if the model of "no other robot" left
/// the target where it started.
#[test]
fn reroute_gain_is_exact_for_one_robot_and_one_step() {
    use rmures::algo::planners::reroute::Others;
    for seed in 6000..6040 {
        let mut s = random_instance(seed);
        s.starts.truncate(1);
        s.failure = FailureModel::none(1);
        s.capture = CaptureRule::Node;
        s.t_max = 2;
        s.target = TargetModel::new(s.target.start.clone(), Motion::RandomWalk, 1);
        let q = s.starts[0];
        let others = Others::new(&s, &[vec![q; 3]], 0).expect("applies");
        let exact_e = |x: NodeId| dense::mean_capture_time(&s, &[vec![q, x, x]]);
        let gain = |x: NodeId| others.gain(&s, &[q, x, x], 1, &[x, x]);
        for &x in s.graph.closed_neighbourhood(q) {
            let x = x as NodeId;
            let (saved, want) = (gain(x) - gain(q), exact_e(q) - exact_e(x));
            assert!(
                (saved - want).abs() < 1e-12,
                "seed {seed}, first move to {x}: gain {saved}, exact {want}"
            );
        }
    }
}

/// The target of `s` moving to a uniformly drawn neighbour and never
/// staying (a matrix whose rows leave out their own node).
fn never_staying(s: &Scenario) -> Scenario {
    let g = &s.graph;
    let rows = (0..g.num_nodes())
        .map(|u| {
            let nb: Vec<NodeId> = g
                .closed_neighbourhood(u)
                .iter()
                .map(|&v| v as NodeId)
                .filter(|&v| v != u)
                .collect();
            let p = 1.0 / nb.len() as f64;
            nb.into_iter().map(|v| (v, p)).collect()
        })
        .collect();
    let mut s = s.clone();
    s.target = TargetModel::new(s.target.start.clone(), Motion::Matrix(rows), 1);
    s
}

/// The window search's sparse scoring (`y_sparse`, `delta_capture`, `sum`,
/// `dot`) gives the exact change of `E[T]` for a re-routed stretch, also
/// for a target that never stays where it is (the sets with no robot left
/// keep it still all the same), and restricting it to the alive sets the
/// robot's change can reach (`Dense::delta_sets`) changes no bit of the
/// score.
#[test]
fn sparse_window_scores_are_exact_and_the_alive_set_restriction_changes_no_bit() {
    use rmures::algo::planners::dense::{Dense, SparseDelta};
    use rmures::algo::planners::tables::Tables;
    let (mut seed, mut checked, mut restricted, mut never_stays) = (7000, 0, 0, 0);
    while checked < 800 {
        seed += 1;
        let Some(WindowCase {
            s,
            paths,
            r,
            a,
            b,
            new,
        }) = random_window_case(seed, 79)
        else {
            continue;
        };
        // each case as drawn, and again with a target that never stays
        let mut cases = vec![s.clone()];
        if s.graph.num_nodes() > 1 {
            cases.push(never_staying(&s));
            never_stays += 1;
        }
        for s in cases {
            let mut d = Dense::new(&s);
            let tm = s.t_max as usize;
            let tb = Tables::new(&mut d, paths.clone());
            let mut changed = paths.clone();
            changed[r][a..=b].copy_from_slice(&new);
            let want = Tables::new(&mut d, changed).mean_capture_time() - tb.mean_capture_time();
            let (n, ns) = (d.n, d.ns);
            let score = |sets: &[usize]| -> f64 {
                let mut delta = SparseDelta::new(n, ns);
                let (mut y, mut next) = (SparseDelta::new(n, ns), SparseDelta::new(n, ns));
                let mut acc = 0.0;
                for t in a..=b {
                    d.y_sparse(t as u32, sets, &mut delta, &mut y);
                    let mut pos: Vec<NodeId> = paths.iter().map(|p| p[t]).collect();
                    pos[r] = new[t - a];
                    let old = paths[r][t];
                    d.delta_capture(&y, r, pos[r], old, &pos, tb.alpha(t), sets, &mut next);
                    if t == b {
                        return acc + next.dot(tb.backward(t), sets);
                    }
                    if t < tm {
                        acc += next.sum(sets);
                    }
                    std::mem::swap(&mut delta, &mut next);
                }
                unreachable!()
            };
            let every: Vec<usize> = (0..ns).collect();
            let sets = d.delta_sets(r);
            let (all, only) = (score(&every), score(&sets));
            assert_eq!(
                all.to_bits(),
                only.to_bits(),
                "seed {seed}: {all} vs {only}"
            );
            assert!(
                (all - want).abs() < 1e-9 * want.abs().max(1.0),
                "seed {seed}: sparse score {all}, exact change {want}"
            );
            restricted += usize::from(sets.len() < ns);
            checked += 1;
        }
    }
    assert!(
        restricted > 10 && never_stays > 50,
        "the restriction applied to only {restricted} cases, a never-staying target to {never_stays}"
    );
}

/// A walk of `len` random moves from `from` (which comes first), each move
/// drawn by `pick(number of choices)`.
fn random_walk_from(
    g: &Graph,
    from: NodeId,
    len: usize,
    pick: &mut dyn FnMut(usize) -> usize,
) -> Vec<NodeId> {
    let mut w = vec![from];
    for _ in 0..len {
        let nb = g.closed_neighbourhood(*w.last().unwrap());
        w.push(nb[pick(nb.len())] as NodeId);
    }
    w
}

/// Random walks from every robot's start over the whole horizon, and the
/// generator that drew them (for further draws), from `(seed, salt)`.
fn random_plan(
    s: &Scenario,
    seed: u64,
    salt: u64,
) -> (Vec<Vec<NodeId>>, impl FnMut(usize) -> usize) {
    let mut rng = stream(seed, salt, Purpose::Setup, 0);
    let mut pick = move |m: usize| (rng.next_u64() % m as u64) as usize;
    let tm = s.t_max as usize;
    let paths = s
        .starts
        .iter()
        .map(|&q| random_walk_from(&s.graph, q, tm, &mut pick))
        .collect();
    (paths, pick)
}

/// A random plan on a random scenario the sparse window scoring handles
/// (non-reactive target, `node` capture, exact dense evaluation), and a
/// window of robot `r` at steps `a..=b` with a random walk `new` for it
/// (from the plan's node at `a - 1`).
struct WindowCase {
    s: Scenario,
    paths: Vec<Vec<NodeId>>,
    r: usize,
    a: usize,
    b: usize,
    new: Vec<NodeId>,
}

/// [`WindowCase`] from `seed` (the draws from stream `salt`), or `None`
/// when the scenario is not one the sparse scoring handles.
fn random_window_case(seed: u64, salt: u64) -> Option<WindowCase> {
    let s = random_instance(seed);
    if !dense::Dense::new(&s).local() || dense::dense_exact_reason(&s).is_some() {
        return None;
    }
    let (paths, mut pick) = random_plan(&s, seed, salt);
    let tm = s.t_max as usize;
    let r = pick(s.num_robots());
    let a = 1 + pick(tm);
    let b = a + pick(tm + 1 - a);
    let new = random_walk_from(&s.graph, paths[r][a - 1], b + 1 - a, &mut pick)[1..].to_vec();
    Some(WindowCase {
        s,
        paths,
        r,
        a,
        b,
        new,
    })
}

/// Every entry of `tb` (brought up to date first), as bits.
fn table_bits(d: &mut dense::Dense, tb: &mut rmures::algo::planners::tables::Tables) -> Vec<u64> {
    let tm = d.s.t_max as usize;
    tb.settle(d);
    tb.ready(d, tm, 0);
    let mut bits = vec![tb.mean_capture_time().to_bits()];
    for t in 0..=tm {
        bits.extend(tb.forward(t).iter().map(|x| x.to_bits()));
        bits.extend(tb.backward(t).iter().map(|x| x.to_bits()));
        bits.push(tb.prefix(t).to_bits());
        if d.local() && t > 0 {
            bits.extend(tb.alpha(t).iter().map(|x| x.to_bits()));
        }
    }
    bits
}

#[test]
fn lazy_tables_equal_eager_ones_and_a_rollback_restores_every_bit() {
    use rmures::algo::planners::dense::Dense;
    use rmures::algo::planners::tables::Tables;
    let (mut seed, mut checked, mut rolled_back, mut non_local) = (9000, 0, 0, 0);
    while checked < 120 {
        seed += 1;
        let mut s = random_instance(seed);
        if dense::dense_exact_reason(&s).is_some() {
            continue;
        }
        // longer horizons than the exact evaluator's tests can afford, so
        // that stale rows lie between fresh ones
        s.t_max = 6 + (seed % 7) as u32;
        if let ExecFailures::Schedule(at) = &mut s.failure.in_execution {
            at.iter_mut().for_each(|t| *t += (seed % 3) as u32);
        }
        let mut d = Dense::new(&s);
        let tm = s.t_max as usize;
        let mut rng = stream(seed, 81, Purpose::Setup, 0);
        let mut pick = |m: usize| (rng.next_u64() % m as u64) as usize;
        let walk = |from: NodeId, len: usize, pick: &mut dyn FnMut(usize) -> usize| {
            random_walk_from(&s.graph, from, len, pick)
        };
        let paths: Vec<Vec<NodeId>> = s.starts.iter().map(|&q| walk(q, tm, &mut pick)).collect();
        let mut tb = Tables::new(&mut d, paths);
        // a random history of changes and partial reads, a journal opened
        // somewhere in it
        let (steps, open_at) = (2 + pick(6), pick(4));
        let mut before: Option<(Vec<Vec<NodeId>>, Vec<u64>)> = None;
        for k in 0..steps {
            if k == open_at {
                let snapshot = {
                    let mut fresh = Tables::new(&mut d, tb.paths.clone());
                    table_bits(&mut d, &mut fresh)
                };
                before = Some((tb.paths.clone(), snapshot));
                tb.begin();
            }
            let r = pick(s.num_robots());
            let a = 1 + pick(tm);
            let b = a + pick((tm + 1 - a).min(5));
            let w = walk(tb.paths[r][a - 1], b + 1 - a, &mut pick);
            tb.apply(r, a, &w[1..]);
            match pick(3) {
                0 => tb.settle(&mut d),
                1 => {
                    let (f, back) = (pick(tm + 1), pick(tm + 1));
                    tb.ready(&mut d, f, back);
                }
                _ => {}
            }
        }
        if let Some((paths, snapshot)) = before.filter(|_| pick(2) == 0) {
            tb.rollback();
            assert_eq!(tb.paths, paths, "seed {seed}: paths after the rollback");
            assert!(
                table_bits(&mut d, &mut tb) == snapshot,
                "seed {seed}: tables after the rollback"
            );
            rolled_back += 1;
        } else {
            tb.commit();
        }
        let mut fresh = Tables::new(&mut d, tb.paths.clone());
        assert!(
            table_bits(&mut d, &mut tb) == table_bits(&mut d, &mut fresh),
            "seed {seed}: lazy tables differ from eager ones"
        );
        non_local += usize::from(!d.local());
        checked += 1;
    }
    assert!(rolled_back > 20, "only {rolled_back} rollbacks checked");
    assert!(
        non_local > 20,
        "only {non_local} non-local scenarios checked"
    );
}

#[test]
fn a_step_restricted_to_one_robots_alive_sets_gives_their_rows_bit_for_bit() {
    use rmures::algo::planners::dense::Dense;
    let (mut seed, mut checked, mut non_local) = (9500, 0, 0);
    while checked < 100 {
        seed += 1;
        let s = random_instance(seed);
        if dense::dense_exact_reason(&s).is_some() {
            continue;
        }
        let mut d = Dense::new(&s);
        let (n, ns) = (d.n, d.ns);
        let mut rng = stream(seed, 83, Purpose::Setup, 0);
        let mut pick = |m: usize| (rng.next_u64() % m as u64) as usize;
        for r in 0..s.num_robots() {
            if d.delta_sets(r).len() == ns {
                continue;
            }
            let mut src: Vec<f64> = vec![0.0; n * ns];
            d.initial(&mut src);
            let prev: Vec<NodeId> = s.starts.clone();
            let pos: Vec<NodeId> = prev
                .iter()
                .map(|&v| {
                    let nb = s.graph.closed_neighbourhood(v);
                    nb[pick(nb.len())] as NodeId
                })
                .collect();
            let t = 1 + pick(s.t_max as usize) as u32;
            let (mut full, mut only) = (vec![0.0; n * ns], vec![f64::NAN; n * ns]);
            d.step(t, &prev, &pos, &mut src.clone(), &mut full);
            // the tables ask for the restriction only where the step
            // computes one set at a time (a reactive target, the swap rule)
            let rows = d.rows_for(1 << r);
            assert_eq!(rows.is_some(), !d.local(), "seed {seed}, robot {r}");
            d.step_in(t, &prev, &pos, &mut src, &mut only, Some(1 << r));
            for a in 0..ns {
                for v in 0..n {
                    // robot r's sets as the full step has them; the others
                    // left as they were, or (a step of every set at once)
                    // the full step's
                    let (got, want) = (only[v * ns + a], full[v * ns + a]);
                    let ok = got.to_bits() == want.to_bits() || (a >> r & 1 == 0 && got.is_nan());
                    assert!(
                        ok,
                        "seed {seed}, robot {r}, set {a}, node {v}: {got} vs {want}"
                    );
                }
            }
            checked += 1;
            non_local += usize::from(!d.local());
        }
    }
    assert!(non_local > 10, "only {non_local} non-local steps checked");
}

/// The dense window search steps the target once per state and captures
/// it for each move ([`Dense::step_from_uncaught`], [`Dense::capture_into`]):
/// for every robot nodes after the step, that is the step itself, bit for
/// bit, over every alive set and over one robot's sets alone.
#[test]
fn a_step_before_its_capture_then_each_moves_capture_is_the_step_bit_for_bit() {
    use rmures::algo::planners::dense::Dense;
    let (mut seed, mut checked, mut reactive, mut restricted) = (9600, 0, 0, 0);
    while checked < 300 {
        seed += 1;
        let s = random_instance(seed);
        if dense::dense_exact_reason(&s).is_some() {
            continue;
        }
        let mut d = Dense::new(&s);
        if d.moves_see_new_nodes() {
            continue;
        }
        let (n, ns, nr) = (d.n, d.ns, s.num_robots());
        let mut rng = stream(seed, 84, Purpose::Setup, 0);
        let mut pick = |m: usize| (rng.next_u64() % m as u64) as usize;
        let step_to = |v: NodeId, pick: &mut dyn FnMut(usize) -> usize| {
            let nb = s.graph.closed_neighbourhood(v);
            nb[pick(nb.len())] as NodeId
        };
        // a state one random step from the start
        let mut src = vec![0.0; n * ns];
        d.initial(&mut src);
        let prev: Vec<NodeId> = s.starts.iter().map(|&v| step_to(v, &mut pick)).collect();
        let mut state = vec![0.0; n * ns];
        d.step(1, &s.starts, &prev, &mut src, &mut state);
        let t = 2.min(s.t_max) + pick(s.t_max.saturating_sub(1) as usize) as u32;
        let t = t.min(s.t_max);
        let r = pick(nr);
        for rows in [None, d.rows_for(1 << r)] {
            let mut scratch = vec![0.0; n * ns];
            let mut moved = vec![0.0; n * ns];
            let got_rows = d.step_from_uncaught(t, &prev, (&state, &mut scratch), &mut moved, rows);
            for _ in 0..4 {
                let pos: Vec<NodeId> = prev.iter().map(|&v| step_to(v, &mut pick)).collect();
                let mut want = vec![0.0; n * ns];
                d.step_from(t, (&prev, &pos), &state, &mut scratch, &mut want, None);
                let mut got = vec![f64::NAN; n * ns];
                d.capture_into(&moved, &pos, &mut got, got_rows);
                for a in 0..ns {
                    let computed = got_rows.is_none_or(|m| a as u32 & m != 0);
                    for v in 0..n {
                        let (x, y) = (got[v * ns + a], want[v * ns + a]);
                        let ok = if computed {
                            x.to_bits() == y.to_bits()
                        } else {
                            x.is_nan()
                        };
                        assert!(ok, "seed {seed}, t {t}, set {a}, node {v}: {x} vs {y}");
                    }
                }
            }
            restricted += usize::from(got_rows.is_some());
        }
        reactive += usize::from(!d.local());
        checked += 1;
    }
    assert!(reactive > 30, "only {reactive} reactive scenarios checked");
    assert!(
        restricted > 10,
        "only {restricted} restricted steps checked"
    );
}

/// The window search's filter at a window's last step: for every move, the
/// estimate from `Y Delta` and the capture's few rewritten entries agrees
/// with the exact sparse score within the error bound the search allows
/// for it (so a move the filter rules out is one the exact score rejects).
#[test]
fn the_last_steps_capture_filter_is_within_its_rounding_bound_of_the_exact_score() {
    use rmures::algo::planners::dense::{Dense, SparseDelta};
    use rmures::algo::planners::tables::Tables;
    let (mut seed, mut moves, mut sensors) = (9700, 0, 0);
    while moves < 2000 {
        seed += 1;
        // `new` covers steps a..=b; the last one is the step filtered
        let Some(WindowCase {
            s,
            paths,
            r,
            a,
            b,
            new,
        }) = random_window_case(seed, 85)
        else {
            continue;
        };
        let mut d = Dense::new(&s);
        let tm = s.t_max as usize;
        let tb = Tables::new(&mut d, paths.clone());
        let (n, ns) = (d.n, d.ns);
        let sets = d.delta_sets(r);
        // Y Delta_{b-1} for the walk `new` at steps a..b-1
        let (mut delta, mut y) = (SparseDelta::new(n, ns), SparseDelta::new(n, ns));
        let mut next = SparseDelta::new(n, ns);
        let mut acc = 0.0;
        for t in a..=b {
            d.y_sparse(t as u32, &sets, &mut delta, &mut y);
            if t == b {
                break;
            }
            let mut pos: Vec<NodeId> = paths.iter().map(|p| p[t]).collect();
            pos[r] = new[t - a];
            d.delta_capture(
                &y,
                r,
                pos[r],
                paths[r][t],
                &pos,
                tb.alpha(t),
                &sets,
                &mut next,
            );
            if t < tm {
                acc += next.sum(&sets);
            }
            std::mem::swap(&mut delta, &mut next);
        }
        let old = paths[r][b];
        let mut pos: Vec<NodeId> = paths.iter().map(|p| p[b]).collect();
        let wb = tb.backward(b);
        let mut filter = rmures::algo::planners::dense::CaptureFilter::default();
        d.capture_filter(&y, r, old, &pos, wb, &sets, &mut filter);
        let (dot, abs) = y.dot_and_abs(wb);
        let terms = (sets.len() * (y.supp.len() + 2)) as f64;
        let from = if b == a {
            paths[r][a - 1]
        } else {
            new[b - a - 1]
        };
        for &x in s.graph.closed_neighbourhood(from) {
            let x = x as NodeId;
            pos[r] = x;
            d.delta_capture(&y, r, x, old, &pos, tb.alpha(b), &sets, &mut next);
            let exact = acc + next.dot(wb, &sets);
            let (change, change_abs) = filter.change(&y, (x, old), tb.alpha(b), wb);
            let estimate = acc + dot + change;
            let bound = (2.0 * terms + 8.0) * f64::EPSILON * (acc.abs() + abs + change_abs)
                + f64::MIN_POSITIVE;
            assert!(
                (estimate - exact).abs() <= bound,
                "seed {seed}, move to {x}: estimate {estimate}, exact {exact}, bound {bound}"
            );
            moves += 1;
        }
        sensors += usize::from(s.failure.sensors());
    }
    assert!(
        sensors > 10,
        "only {sensors} scenarios with stationary sensors"
    );
}

/// Every time shift of robot `r` in `p` by at most `span` steps (a delay:
/// wait at `t`, drop the step at `s`; an advance: drop the step at `t`,
/// wait at `s`), as whole paths: the definition of docs/planners.md, apart
/// from the dense pass that scores them.
fn all_shifts(g: &Graph, p: &[NodeId], span: usize) -> Vec<Vec<NodeId>> {
    all_shifts_from(g, p, span)
        .into_iter()
        .map(|(_, q)| q)
        .collect()
}

/// [`all_shifts`], each with its first changed step (`t + 1` for a delay,
/// `t` for an advance).
fn all_shifts_from(g: &Graph, p: &[NodeId], span: usize) -> Vec<(usize, Vec<NodeId>)> {
    let tm = p.len() - 1;
    let mut out = Vec::new();
    for t in 0..tm {
        for s in t + 1..=(t + span).min(tm) {
            if s == tm || g.is_move(p[s - 1], p[s + 1]) {
                let mut q = p.to_vec();
                q[t + 1..=s].copy_from_slice(&p[t..s]);
                out.push((t + 1, q));
            }
            if t >= 1 && g.is_move(p[t - 1], p[t + 1]) {
                let mut q = p.to_vec();
                q[t..s].copy_from_slice(&p[t + 1..=s]);
                out.push((t, q));
            }
        }
    }
    out
}

/// The best time shift's score is its plan's exact `E[T]` (by
/// `exact::evaluate`, not the dense recursion that scored it), and no
/// shift within the span is better, on random instances of every model the
/// dense recursion holds exactly (reactive targets, the swap rule,
/// schedules, per-step failures, sensors under pre-deployment failures).
#[test]
fn the_best_time_shift_is_exact_and_the_brute_force_best() {
    use rmures::algo::planners::{shift, tables::Tables};
    let (mut checked, mut improved) = (0, 0);
    let mut seed = 5000;
    while checked < 60 {
        seed += 1;
        let mut s = random_instance(seed);
        s.t_max = 7;
        if dense::dense_exact_reason(&s).is_some() {
            continue;
        }
        let (paths, mut pick) = random_plan(&s, seed, 91);
        let tm = s.t_max as usize;
        let r = pick(s.num_robots());
        let span = 1 + pick(5);
        let mut d = dense::Dense::new(&s);
        let mut tb = Tables::new(&mut d, paths.clone());
        let e = |p: &[Vec<NodeId>]| {
            exact::evaluate(&s, p, &ExactLimits::default())
                .unwrap()
                .mean_capture_time
        };
        let mut best = f64::INFINITY;
        for q in all_shifts(&s.graph, &paths[r], span) {
            let mut p2 = paths.clone();
            p2[r] = q;
            best = best.min(e(&p2));
        }
        checked += 1;
        // with a window of first changed steps and the plan's own E[T] as
        // the bound: the best strict gain there, or none
        let (lo, hi) = (1 + pick(tm), 1 + pick(tm));
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        let cur = e(&paths);
        let mut best_near = f64::INFINITY;
        for (a, q) in all_shifts_from(&s.graph, &paths[r], span) {
            if (lo..=hi).contains(&a) {
                let mut p2 = paths.clone();
                p2[r] = q;
                best_near = best_near.min(e(&p2));
            }
        }
        let tol = 1e-9 * cur.max(1.0);
        match shift::best_shift(&mut d, &mut tb, r, span, Some((lo, hi)), cur) {
            Some(sh) => {
                assert!(
                    (lo..=hi).contains(&sh.a),
                    "seed {seed}: shift at {} outside {lo}..={hi}",
                    sh.a
                );
                assert!(
                    (sh.total - best_near).abs() <= tol && sh.total < cur,
                    "seed {seed}: near {} against {best_near}",
                    sh.total
                );
                improved += 1;
            }
            None => assert!(
                best_near >= cur - tol,
                "seed {seed}: missed {best_near} < {cur}"
            ),
        }
        let got = shift::best_shift(&mut d, &mut tb, r, span, None, f64::INFINITY);
        let Some(sh) = got else {
            assert!(
                best.is_infinite(),
                "seed {seed}: no shift found, brute force {best}"
            );
            continue;
        };
        let mut p2 = paths.clone();
        p2[r][sh.a..sh.a + sh.nodes.len()].copy_from_slice(&sh.nodes);
        assert!(
            p2[r].windows(2).all(|w| s.graph.is_move(w[0], w[1])),
            "seed {seed}: illegal"
        );
        let tol = 1e-9 * best.max(1.0);
        assert!(
            (e(&p2) - sh.total).abs() <= tol,
            "seed {seed}: scored {} but is {}",
            sh.total,
            e(&p2)
        );
        assert!(
            (sh.total - best).abs() <= tol,
            "seed {seed}: best {} against brute force {best}",
            sh.total
        );
    }
    assert!(
        improved >= 10,
        "a shift near the window improved only {improved} of {checked} plans"
    );
}
