//! Node positions for drawing a search graph, the same on every run.
//!
//! MUSEUM and OFFICE (and graphs from files) have no coordinates, so they are
//! laid out by stress majorization (SMACOF, Gansner, Koren and North 2004)
//! on hop distances, started from classical MDS (power iteration from a
//! fixed vector), then turned so the widest spread is horizontal and the
//! depot is on the left. Only `+ - * /` and `sqrt` are used, in a fixed
//! order and with fixed iteration counts, so the positions (and the SVGs
//! drawn from them) are bit-identical on every run and machine. The
//! generators' grids and lines are drawn at their own coordinates.

use crate::graph::Graph;

/// Stress-majorization rounds.
const ROUNDS: usize = 400;
/// Power-iteration rounds for each MDS axis.
const POWER_ROUNDS: usize = 300;

/// Positions of `g`'s nodes (node index order), in arbitrary units with
/// about unit distance between neighbours.
pub fn layout(g: &Graph) -> Vec<(f64, f64)> {
    if let Some(p) = generator_positions(g) {
        return p;
    }
    let n = g.num_nodes();
    match n {
        0 => return Vec::new(),
        1 => return vec![(0.0, 0.0)],
        _ => {}
    }
    let d = |i: usize, j: usize| g.distance(i, j) as f64;
    let mut x = classical_mds(n, &d);
    stress_majorization(n, &d, &mut x);
    orient(g, &mut x);
    x
}

/// Grids `gridWxH` (label `y W + x + 1`) and lines `lineN` keep their shape.
fn generator_positions(g: &Graph) -> Option<Vec<(f64, f64)>> {
    let name = g.name();
    let n = g.num_nodes();
    let labels: Option<Vec<usize>> = g.labels().iter().map(|l| l.as_str().parse().ok()).collect();
    let labels = labels?;
    if let Some(dims) = name.strip_prefix("grid") {
        let (w, h) = dims.split_once('x')?;
        let (w, h): (usize, usize) = (w.parse().ok()?, h.parse().ok()?);
        if w * h != n || labels.iter().any(|&l| l == 0 || l > n) {
            return None;
        }
        return Some(
            labels
                .iter()
                .map(|&l| (((l - 1) % w) as f64, ((l - 1) / w) as f64))
                .collect(),
        );
    }
    if let Some(len) = name.strip_prefix("line") {
        let len: usize = len.parse().ok()?;
        if len != n {
            return None;
        }
        return Some(labels.iter().map(|&l| (l as f64 - 1.0, 0.0)).collect());
    }
    None
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(v: &mut [f64]) -> f64 {
    let len = dot(v, v).sqrt();
    if len > 0.0 {
        for x in v.iter_mut() {
            *x /= len;
        }
    }
    len
}

/// The top two axes of classical MDS: eigenvectors of the double-centred
/// squared distances, by power iteration from fixed, uneven start vectors.
fn classical_mds(n: usize, d: &dyn Fn(usize, usize) -> f64) -> Vec<(f64, f64)> {
    let mut b = vec![0.0; n * n];
    let sq = |i: usize, j: usize| d(i, j) * d(i, j);
    let row: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| sq(i, j)).sum::<f64>() / n as f64)
        .collect();
    let all = row.iter().sum::<f64>() / n as f64;
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] = -0.5 * (sq(i, j) - row[i] - row[j] + all);
        }
    }
    let mul = |v: &[f64]| -> Vec<f64> { (0..n).map(|i| dot(&b[i * n..(i + 1) * n], v)).collect() };
    let mut axes: Vec<(Vec<f64>, f64)> = Vec::new();
    for a in 0..2 {
        // a fixed, uneven start (a golden-ratio sequence), never all-equal
        let mut v: Vec<f64> = (0..n)
            .map(|i| {
                let t = (i as f64 + 1.0) * 0.618_033_988_749_895 + a as f64 * 0.31;
                t - t.floor() - 0.5
            })
            .collect();
        let mut lambda = 0.0;
        for _ in 0..POWER_ROUNDS {
            for (u, _) in &axes {
                let p = dot(&v, u);
                for (x, y) in v.iter_mut().zip(u) {
                    *x -= p * y;
                }
            }
            normalise(&mut v);
            let w = mul(&v);
            lambda = dot(&v, &w);
            v = w;
        }
        for (u, _) in &axes {
            let p = dot(&v, u);
            for (x, y) in v.iter_mut().zip(u) {
                *x -= p * y;
            }
        }
        normalise(&mut v);
        axes.push((v, lambda.max(0.0)));
    }
    let s0 = axes[0].1.sqrt();
    let s1 = axes[1].1.sqrt().max(1e-3 * s0.max(1.0));
    // a degenerate second axis (a path) still gets a little spread
    (0..n)
        .map(|i| (axes[0].0[i] * s0, axes[1].0[i] * s1))
        .collect()
}

/// Jacobi rounds of stress majorization with weights `d^-2`.
fn stress_majorization(n: usize, d: &dyn Fn(usize, usize) -> f64, x: &mut [(f64, f64)]) {
    for _ in 0..ROUNDS {
        let prev = x.to_vec();
        for i in 0..n {
            let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
            for j in 0..n {
                if i == j {
                    continue;
                }
                let dij = d(i, j);
                if dij <= 0.0 {
                    continue;
                }
                let w = 1.0 / (dij * dij);
                let (dx, dy) = (prev[i].0 - prev[j].0, prev[i].1 - prev[j].1);
                let len = (dx * dx + dy * dy).sqrt();
                // nodes at one spot (symmetric leaves start so) are pushed
                // apart along a fixed direction, opposite for the two
                let (ux, uy) = if len > 1e-12 {
                    (dx / len, dy / len)
                } else if i > j {
                    (0.8, 0.6)
                } else {
                    (-0.8, -0.6)
                };
                sx += w * (prev[j].0 + dij * ux);
                sy += w * (prev[j].1 + dij * uy);
                sw += w;
            }
            if sw > 0.0 {
                x[i] = (sx / sw, sy / sw);
            }
        }
    }
}

/// Centre, turn the widest spread horizontal, put the depot on the left
/// (and, for a fixed sign, node 0 in the upper half when the depot is centred).
fn orient(g: &Graph, x: &mut [(f64, f64)]) {
    let n = x.len() as f64;
    let (mx, my) = x
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    for p in x.iter_mut() {
        *p = (p.0 - mx, p.1 - my);
    }
    let (a, b, c) = x.iter().fold((0.0, 0.0, 0.0), |(a, b, c), p| {
        (a + p.0 * p.0, b + p.0 * p.1, c + p.1 * p.1)
    });
    // the principal axis of [[a, b], [b, c]]
    let lambda = (a + c) / 2.0 + (((a - c) / 2.0) * ((a - c) / 2.0) + b * b).sqrt();
    let (mut ux, mut uy) = if b.abs() > 1e-12 {
        (b, lambda - a)
    } else if a >= c {
        (1.0, 0.0)
    } else {
        (0.0, 1.0)
    };
    let len = (ux * ux + uy * uy).sqrt();
    ux /= len;
    uy /= len;
    for p in x.iter_mut() {
        *p = (p.0 * ux + p.1 * uy, -p.0 * uy + p.1 * ux);
    }
    let depot = g.depot().unwrap_or(0);
    if x[depot].0 > 1e-9 {
        for p in x.iter_mut() {
            p.0 = -p.0;
        }
    }
    if x[0].1 > 1e-9 {
        for p in x.iter_mut() {
            p.1 = -p.1;
        }
    }
}

/// One walk through `g` that runs along every edge (each at most twice,
/// there and back): the edges drawn as a single polyline. Nodes in edge
/// order from `start`; a disconnected graph gives one walk per component.
pub fn edge_walks(g: &Graph) -> Vec<Vec<usize>> {
    let n = g.num_nodes();
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for (e, &(u, v)) in g.edges().iter().enumerate() {
        adj[u].push((v, e));
        adj[v].push((u, e));
    }
    let mut used = vec![false; g.num_edges()];
    let mut seen = vec![false; n];
    let mut walks = Vec::new();
    for root in 0..n {
        if seen[root] || adj[root].is_empty() {
            continue;
        }
        let mut walk = vec![root];
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        seen[root] = true;
        while let Some(&mut (v, ref mut next)) = stack.last_mut() {
            if let Some(&(w, e)) = adj[v].get(*next) {
                *next += 1;
                if !used[e] {
                    used[e] = true;
                    seen[w] = true;
                    walk.push(w);
                    stack.push((w, 0));
                }
            } else {
                stack.pop();
                if let Some(&(p, _)) = stack.last() {
                    walk.push(p);
                }
            }
        }
        walks.push(walk);
    }
    walks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::graphs::load_named;

    fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
        ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
    }

    #[test]
    fn the_layout_is_the_same_every_time_and_keeps_nodes_apart() {
        for name in ["museum", "office", "fig4_toy", "fig3_corridor"] {
            let g = load_named(name).unwrap();
            let a = layout(&g);
            let b = layout(&g);
            assert_eq!(a, b, "{name}");
            assert_eq!(a.len(), g.num_nodes());
            let mut closest = f64::INFINITY;
            for i in 0..a.len() {
                for j in 0..i {
                    closest = closest.min(dist(a[i], a[j]));
                }
            }
            // neighbours sit about one unit apart; no two nodes collapse
            assert!(closest > 0.2, "{name}: two nodes {closest} apart");
            let edge_len: f64 = g
                .edges()
                .iter()
                .map(|&(u, v)| dist(a[u], a[v]))
                .sum::<f64>()
                / g.num_edges() as f64;
            assert!(
                (0.6..1.6).contains(&edge_len),
                "{name}: mean edge {edge_len}"
            );
        }
    }

    #[test]
    fn the_depot_is_on_the_left_and_paths_lie_flat() {
        let g = load_named("fig3_corridor").unwrap();
        let p = layout(&g);
        let depot = g.depot().unwrap();
        assert!(p.iter().all(|q| q.0 >= p[depot].0 - 1e-9));
        assert!(p.iter().all(|q| q.1.abs() < 1e-3), "{p:?}");
    }

    #[test]
    fn one_walk_runs_along_every_edge() {
        let g = load_named("office").unwrap();
        let walks = edge_walks(&g);
        assert_eq!(walks.len(), 1);
        let mut covered = std::collections::BTreeSet::new();
        for w in walks[0].windows(2) {
            assert!(
                g.is_move(w[0], w[1]) && w[0] != w[1],
                "{w:?} is not an edge"
            );
            covered.insert((w[0].min(w[1]), w[0].max(w[1])));
        }
        assert_eq!(covered.len(), g.num_edges());
        assert!(walks[0].len() <= 2 * g.num_edges() + 1);
    }

    #[test]
    fn grids_keep_their_coordinates() {
        let g = crate::graph::grid(4, 3).unwrap();
        let p = layout(&g);
        let at = |label: &str| p[g.node(&crate::label::Label::text(label)).unwrap()];
        assert_eq!(at("1"), (0.0, 0.0));
        assert_eq!(at("4"), (3.0, 0.0));
        assert_eq!(at("12"), (3.0, 2.0));
    }
}
