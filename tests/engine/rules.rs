//! The rules of semantics.md, one test (or more) per bullet. Each uses a tiny
//! instance whose answer is known in closed form, checks the exact evaluator,
//! and checks the simulator by Monte Carlo.

use super::common::{close, run1, within_ci};

/// A line graph 1-2-3-4-5 header.
const LINE5: &str = "graph: {nodes: [1, 2, 3, 4, 5], edges: [[1, 2], [2, 3], [3, 4], [4, 5]]}\n";

#[test]
fn capture_is_checked_at_t0() {
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 3}}\ntarget: {{motion: stationary, start: {{node: 3}}}}\nhorizon: 5\nalgorithm: {{fixed_paths: {{paths: [[3]]}}}}\nevaluation: {{runs: 200}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(0.0));
    assert_eq!(c.mean_capture_time, 0.0);
    assert_eq!(c.capture_rate, 1.0);
}

#[test]
fn uncaught_targets_and_an_all_failed_team_give_t_max() {
    // the robot never reaches the target
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{node: 5}}}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3, 4]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(3.0));
    assert_eq!(c.mean_capture_time, 3.0);
    assert_eq!(c.resiliency_score, 1.0);
    // a team that is out before deployment
    let c = run1(&format!(
        "{LINE5}robots: {{count: 2, start: 1}}\ntarget: {{motion: stationary, start: {{node: 2}}}}\nfailure: {{predeployment: 1.0}}\nhorizon: 6\nalgorithm: {{fixed_paths: {{paths: [[1, 2], [1, 2]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(6.0));
    assert_eq!(c.mean_capture_time, 6.0);
    assert_eq!(c.capture_rate, 0.0);
}

#[test]
fn predeployment_failures_are_independent_per_robot() {
    // robot 0 reaches the target at t = 1, robot 1 at t = 2; each out w.p. its rho
    let c = run1(&format!(
        "{LINE5}robots: {{count: 2, start: [2, 1]}}\ntarget: {{motion: stationary, start: {{node: 3}}}}\nfailure: {{predeployment: [0.3, 0.6]}}\nhorizon: 4\nalgorithm: {{fixed_paths: {{paths: [[2, 3], [1, 2, 3]]}}}}\nevaluation: {{runs: 40000}}\n"
    ));
    let (p0, p1) = (0.3, 0.6);
    let expect = (1.0 - p0) * 1.0 + p0 * (1.0 - p1) * 2.0 + p0 * p1 * 4.0;
    close(c.exact_mean_capture_time.unwrap(), expect, 1e-12);
    within_ci(c.mean_capture_time, c.ci95_half_width.unwrap(), expect, 4.0);
}

#[test]
fn in_execution_failure_strikes_before_the_move_and_is_permanent() {
    // the robot must survive steps 1 and 2 to reach node 3 at t = 2
    for rho in [0.1, 0.35] {
        let c = run1(&format!(
            "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{node: 3}}}}\nfailure: {{in_execution: {rho}}}\nhorizon: 5\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3]]}}}}\nevaluation: {{runs: 40000}}\n"
        ));
        let s = (1.0 - rho) * (1.0 - rho);
        close(c.exact_capture_probability.unwrap(), s, 1e-12);
        close(
            c.exact_mean_capture_time.unwrap(),
            2.0 * s + 5.0 * (1.0 - s),
            1e-12,
        );
        within_ci(
            c.capture_rate,
            1.96 * (s * (1.0 - s) / 40000.0).sqrt(),
            s,
            4.0,
        );
    }
}

#[test]
fn a_robot_can_fail_at_every_step_even_while_staying() {
    // the robot waits two steps, then moves: it must survive steps 1, 2 and 3
    let rho = 0.2;
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{node: 2}}}}\nfailure: {{in_execution: {rho}}}\nhorizon: 4\nalgorithm: {{fixed_paths: {{paths: [[1, 1, 1, 2]]}}}}\nevaluation: {{runs: 20000}}\n"
    ));
    close(c.exact_capture_probability.unwrap(), 0.8f64.powi(3), 1e-12);
}

#[test]
fn the_target_moves_before_the_robots() {
    // target 2 -> 3 -> 3 (certain), robot 1 -> 2 -> 3: caught at t = 2, not t = 1
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: {{matrix: {{1: {{1: 1}}, 2: {{3: 1}}, 3: {{3: 1}}, 4: {{4: 1}}, 5: {{5: 1}}}}}}, start: {{node: 2}}}}\nhorizon: 4\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(2.0));
    assert_eq!(c.mean_capture_time, 2.0);
}

#[test]
fn swap_capture_only_with_node_or_swap() {
    // robot 1 -> 2 while the target goes 2 -> 1: they swap along the edge
    let base = format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: {{matrix: {{1: {{1: 1}}, 2: {{1: 1}}, 3: {{3: 1}}, 4: {{4: 1}}, 5: {{5: 1}}}}}}, start: {{node: 2}}}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[1, 2]]}}}}\nevaluation: {{runs: 100}}\n"
    );
    let node = run1(&base);
    assert_eq!(node.exact_capture_probability, Some(0.0));
    assert_eq!(node.capture_rate, 0.0);
    let swap = run1(&format!("{base}capture: node_or_swap\n"));
    assert_eq!(swap.exact_mean_capture_time, Some(1.0));
    assert_eq!(swap.mean_capture_time, 1.0);
}

#[test]
fn a_withdrawn_robot_detects_nothing() {
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 2}}\ntarget: {{motion: stationary, start: {{node: 2}}}}\nfailure: {{predeployment: 1}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[2]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_capture_probability, Some(0.0));
    assert_eq!(c.mean_capture_time, 3.0);
}

#[test]
fn a_predeployment_sensor_detects_on_its_start_node_from_t0() {
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 2}}\ntarget: {{motion: stationary, start: {{node: 2}}}}\nfailure: {{predeployment: 1, failed_robots: stationary_sensor}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[2, 3]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(0.0));
    assert_eq!(c.mean_capture_time, 0.0);
}

#[test]
fn an_in_execution_sensor_holds_its_last_node_from_the_step_it_fails() {
    // the robot fails in step 1 of t = 1 at node 1; the target moves 2 -> 1 at t = 1
    let base = format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: {{matrix: {{1: {{1: 1}}, 2: {{1: 1}}, 3: {{3: 1}}, 4: {{4: 1}}, 5: {{5: 1}}}}}}, start: {{node: 2}}}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3, 4]]}}}}\nevaluation: {{runs: 100}}\n"
    );
    let sensor = run1(&format!(
        "{base}failure: {{in_execution: 1, failed_robots: stationary_sensor}}\n"
    ));
    assert_eq!(sensor.exact_mean_capture_time, Some(1.0));
    assert_eq!(sensor.mean_capture_time, 1.0);
    let gone = run1(&format!(
        "{base}failure: {{in_execution: 1, failed_robots: withdraw}}\n"
    ));
    assert_eq!(gone.exact_capture_probability, Some(0.0));
}

#[test]
fn sensors_keep_detecting_after_the_whole_team_has_failed() {
    // the sensor sits at 1 from t = 1; the target walks 4 -> 3 -> 2 -> 1, arriving at t = 3
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: {{matrix: {{1: {{1: 1}}, 2: {{1: 1}}, 3: {{2: 1}}, 4: {{3: 1}}, 5: {{5: 1}}}}}}, start: {{node: 4}}}}\nfailure: {{in_execution: 1, failed_robots: stationary_sensor}}\nhorizon: 6\nalgorithm: {{fixed_paths: {{paths: [[1]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(3.0));
    assert_eq!(c.mean_capture_time, 3.0);
}

#[test]
fn random_walk_target_is_uniform_over_neighbours_and_staying() {
    // from node 2 (degree 2) the target reaches node 1 w.p. 1/3 at t = 1
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: random_walk, start: {{node: 2}}}}\nhorizon: 1\nalgorithm: {{fixed_paths: {{paths: [[1]]}}}}\nevaluation: {{runs: 60000}}\n"
    ));
    close(c.exact_capture_probability.unwrap(), 1.0 / 3.0, 1e-12);
    within_ci(
        c.capture_rate,
        1.96 * (2.0 / 9.0 / 60000.0f64).sqrt(),
        1.0 / 3.0,
        4.0,
    );
}

#[test]
fn reactive_target_flees_the_functioning_robots_only() {
    // robot 0 walks 1 -> 5; robot 1 at 5 fails in step 1 (functioning means after
    // this step's failures). Fleeing robot 0 alone: 3 -> 4 -> 5 -> 5 -> 5, caught at t = 4.
    let c = run1(&format!(
        "{LINE5}robots: {{count: 2, start: [1, 5]}}\ntarget: {{motion: reactive_adversarial, start: {{node: 3}}}}\nfailure: {{in_execution: [0, 1]}}\nhorizon: 8\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3, 4, 5], [5]]}}}}\nevaluation: {{runs: 500}}\n"
    ));
    assert_eq!(c.exact_mean_capture_time, Some(4.0));
    assert_eq!(c.mean_capture_time, 4.0);
}

#[test]
fn reactive_target_breaks_ties_uniformly_and_stays_without_robots() {
    // R - A, A - B, A - C: from A, B and C tie as farthest from R
    let g = "graph: {nodes: [R, A, B, C], edges: [[R, A], [A, B], [A, C]]}\n";
    let c = run1(&format!(
        "{g}robots: {{count: 1, start: R}}\ntarget: {{motion: reactive_adversarial, start: {{node: A}}}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[R, A, B]]}}}}\nevaluation: {{runs: 40000}}\n"
    ));
    close(c.exact_capture_probability.unwrap(), 0.5, 1e-12);
    within_ci(c.capture_rate, 1.96 * (0.25f64 / 40000.0).sqrt(), 0.5, 4.0);
    // nobody functions (a sensor does not repel): the target stays next to the sensor
    let c = run1(&format!(
        "{g}robots: {{count: 1, start: R}}\ntarget: {{motion: reactive_adversarial, start: {{node: A}}}}\nfailure: {{predeployment: 1, failed_robots: stationary_sensor}}\nhorizon: 5\nalgorithm: {{fixed_paths: {{paths: [[R]]}}}}\nevaluation: {{runs: 500}}\n"
    ));
    assert_eq!(c.exact_capture_probability, Some(0.0));
    assert_eq!(c.capture_rate, 0.0);
}

#[test]
fn the_papers_start_distribution_avoids_the_depot_and_its_neighbours() {
    // starts at 1: nodes 1 and 2 are excluded, 3, 4, 5 get 1/3 each; a robot parked
    // at 3 (reached at t = 2) catches the stationary target w.p. 1/3
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary}}\nhorizon: 4\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    close(c.exact_capture_probability.unwrap(), 1.0 / 3.0, 1e-12);
    close(
        c.exact_mean_capture_time.unwrap(),
        2.0 / 3.0 + 4.0 * 2.0 / 3.0,
        1e-12,
    );
}

#[test]
fn horizon_2n_is_twice_the_node_count() {
    let c = run1("graph: museum\nrobots: {count: 1}\nalgorithm: {fixed_paths: {paths: [[1]]}}\nevaluation: {runs: 10}\n");
    assert_eq!(c.t_max, 140);
    let c = run1("graph: office\nrobots: {count: 1}\nalgorithm: {fixed_paths: {paths: [[43]]}}\nevaluation: {runs: 10}\n");
    assert_eq!(c.t_max, 120);
}

#[test]
fn the_fig4_toy_disperses_below_rho_quarter() {
    let toy = |rho: f64, paths: &str| {
        run1(&format!(
            "graph: fig4_toy\nrobots: {{count: 2}}\ntarget: {{motion: stationary, start: {{weights: {{A: 0.8, B: 0.2}}}}}}\nfailure: {{in_execution: {rho}}}\nhorizon: 1\nalgorithm: {{fixed_paths: {{paths: {paths}}}}}\nevaluation: {{runs: 1000}}\n"
        ))
        .exact_capture_probability
        .unwrap()
    };
    for rho in [0.1, 0.2, 0.3, 0.4] {
        let disperse = toy(rho, "[[D, A], [D, B]]");
        let conglomerate = toy(rho, "[[D, A], [D, A]]");
        close(disperse, 1.0 - rho, 1e-12);
        close(conglomerate, 0.8 * (1.0 - rho * rho), 1e-12);
        assert_eq!(disperse > conglomerate, rho < 0.25, "rho {rho}");
    }
}

#[test]
fn scheduled_failures_remove_one_uniform_robot_at_each_listed_step() {
    // fig4 toy, schedule [1]: exactly one of the two robots fails before moving
    let toy = |paths: &str| {
        run1(&format!(
            "graph: fig4_toy\nrobots: {{count: 2}}\ntarget: {{motion: stationary, start: {{weights: {{A: 0.8, B: 0.2}}}}}}\nfailure: {{in_execution: {{schedule: [1]}}}}\nhorizon: 1\nalgorithm: {{fixed_paths: {{paths: {paths}}}}}\nevaluation: {{runs: 40000}}\n"
        ))
    };
    let d = toy("[[D, A], [D, B]]");
    close(d.exact_capture_probability.unwrap(), 0.5, 1e-12);
    within_ci(d.capture_rate, 1.96 * (0.25f64 / 40000.0).sqrt(), 0.5, 4.0);
    let c = toy("[[D, A], [D, A]]");
    close(c.exact_capture_probability.unwrap(), 0.8, 1e-12);
    // a schedule longer than the team leaves nobody
    let none = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{node: 3}}}}\nfailure: {{in_execution: {{schedule: [1, 2]}}}}\nhorizon: 4\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3]]}}}}\nevaluation: {{runs: 100}}\n"
    ));
    assert_eq!(none.exact_capture_probability, Some(0.0));
    assert_eq!(none.capture_rate, 0.0);
}

#[test]
fn several_targets_are_caught_independently_and_together() {
    // three stationary targets on nodes 2 or 3; one robot sweeps both and catches all
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{uniform_over: [2, 3]}}, count: 3}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[1, 2, 3]]}}}}\nevaluation: {{runs: 4000}}\n"
    ));
    assert_eq!(c.mean_targets_captured, Some(3.0));
    assert_eq!(c.exact_mean_targets_captured, Some(Some(3.0)));
    // the episode ends with the last capture: at t = 1 if all sit on 2, else t = 2
    within_ci(
        c.mean_capture_time,
        c.ci95_half_width.unwrap(),
        1.0 / 8.0 + 2.0 * 7.0 / 8.0,
        4.0,
    );
    // one robot stopping at 2 catches each target w.p. 1/2: mean 1.5 of 3
    let c = run1(&format!(
        "{LINE5}robots: {{count: 1, start: 1}}\ntarget: {{motion: stationary, start: {{uniform_over: [2, 3]}}, count: 3}}\nhorizon: 3\nalgorithm: {{fixed_paths: {{paths: [[1, 2]]}}}}\nevaluation: {{runs: 20000}}\n"
    ));
    close(c.exact_mean_targets_captured.unwrap().unwrap(), 1.5, 1e-12);
    within_ci(
        c.mean_targets_captured.unwrap(),
        c.targets_captured_ci95_half_width.unwrap(),
        1.5,
        4.0,
    );
}
