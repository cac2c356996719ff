//! A dense, incremental form of the exact evaluator for planners.
//!
//! The state is the same as [`crate::exact`]'s with `withdraw` (or with
//! `stationary_sensor` and pre-deployment failures only, where a sensor
//! stands on the start node of each robot that is out): for every alive set
//! `A` (a bit mask over robots) the sub-probability vector
//! `M_t(A, v) = P(target at v, not caught by t, alive set A)`, stored densely
//! (`2^N * n` numbers per step) and node-major (`m[v * 2^N + A]`): a node's
//! alive sets are contiguous, so the target's moves from it act on all of
//! them in one element-wise loop (compiled for AVX2 when the CPU has it).
//! Each entry receives the same additions in the same order as in a
//! set-major layout, and every total ([`Dense::total`], [`Dense::dot`]) adds
//! set by set, node by node, as over set-major rows, so the figures keep
//! the bits they had. One step is a linear map
//! `M_t = L_t M_{t-1}` that depends only on the robots' nodes at `t - 1` and
//! `t`, and `E[T] = sum_{t < t_max} |M_t|`. So the planner keeps the forward
//! vectors `M_t` and the backward covectors `W_t` (`W_t . M_t` is the
//! contribution of steps `t..t_max-1`; `W_t = 1 + L_{t+1}^T W_{t+1}`), and
//! scores a change of one robot's nodes at steps `a..=b` by stepping only
//! `M_{a-1}` through `a..=b+1` and taking the dot product with `W_{b+1}`.
//! The figures agree with [`crate::exact::evaluate`] to rounding (tested).

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use crate::graph::{Graph, NodeId};
use crate::model::{CaptureRule, ExecFailures, Scenario};

/// Most robots the dense evaluator takes (`2^N` states per node).
pub const MAX_DENSE_ROBOTS: usize = 8;

/// Why the dense evaluator cannot represent a scenario exactly.
pub fn dense_exact_reason(s: &Scenario) -> Option<String> {
    if s.num_robots() > MAX_DENSE_ROBOTS {
        return Some(format!(
            "{} robots: the planner's evaluator keeps 2^N states per node, N <= {MAX_DENSE_ROBOTS}",
            s.num_robots()
        ));
    }
    if s.failure.sensors() && s.failure.has_in_execution() {
        return Some(
            "stationary sensors with in-execution failures (sensor positions are extra state)"
                .into(),
        );
    }
    None
}

/// One step's fixed data and the scratch to apply it.
pub struct Dense<'a> {
    /// The scenario.
    pub s: &'a Scenario,
    g: &'a Graph,
    /// Nodes.
    pub n: usize,
    /// Robots.
    pub nr: usize,
    /// Alive-set states `2^N`.
    pub ns: usize,
    exec: Vec<f64>,
    sched: Vec<bool>,
    swap: bool,
    sensors_at_start: bool,
    reactive: bool,
    robots: Vec<NodeId>,
    /// One alive set's row, contiguous (the reactive and swap steps work set by set).
    row: Vec<f64>,
    choices: Vec<NodeId>,
    // successor table of a non-reactive motion (CSR)
    succ_start: Vec<usize>,
    succ_v: Vec<u32>,
    succ_p: Vec<f64>,
    /// If set, [`Dense::step`] copies its pre-capture vector here.
    pub alpha_out: Option<Vec<f64>>,
    /// `0..n`, for [`move_lanes`] over every node.
    nodes: Vec<NodeId>,
    /// Move the target in alive set 0 too (no robot left). Off, it stays
    /// where it is: exact for `E[T]`, which does not depend on where a
    /// target nobody can catch is, and cheaper. The re-route's model of the
    /// other robots needs it on: there set 0 is where the re-routed robot
    /// is the only one left.
    pub unwatched_moves: bool,
}

/// What [`Dense::delta_capture`] adds to `w . y` at one step, by move
/// ([`CaptureFilter::change`]): the entries it rewrites are the nodes of
/// the robots and sensors (zeroed), and robot `r`'s new and old nodes (its
/// pre-capture mass moved from one to the other). Rounded differently from
/// the dot product of the difference it writes, so only a filter: the
/// window search scores exactly the moves the estimate cannot rule out.
#[derive(Default)]
pub struct CaptureFilter {
    /// The alive sets searched that hold `r`.
    with_r: Vec<usize>,
    /// Where the other robots and the sensors stand.
    spots: Spots,
    /// Who stands on `old` (of the others).
    at_old: Spot,
    /// `(sum, sum of absolute values)` of the change common to every move.
    common: (f64, f64),
}

impl CaptureFilter {
    /// `(sum, sum of absolute values)` of `(out - y) w` when robot `r`
    /// moves to `x` instead of `old` (`alpha`: the plan's pre-capture
    /// vector at this step).
    pub fn change(
        &self,
        y: &SparseDelta,
        (x, old): (NodeId, NodeId),
        alpha: &[f64],
        w: &[f64],
    ) -> (f64, f64) {
        let (mut sum, mut abs) = self.common;
        let ns = y.ns;
        let at_x = self.spots.at(x);
        for &a in &self.with_r {
            if !at_x.zeroes(a) {
                // zeroed by `r`, and its pre-capture mass caught there
                let v = if x != old { -alpha[x * ns + a] } else { 0.0 };
                let change = (v - y.get(a, x)) * w[x * ns + a];
                sum += change;
                abs += change.abs();
            }
            if x != old && !self.at_old.zeroes(a) {
                // the mass `r` caught on `old` stays uncaught
                let change = alpha[old * ns + a] * w[old * ns + a];
                sum += change;
                abs += change.abs();
            }
        }
        (sum, abs)
    }
}

/// Who stands on one node at one step: robots (a bit mask; the target is
/// caught there in the alive sets holding one of them) and sensors (the
/// robots that left one there: caught in the sets missing one of them).
#[derive(Clone, Copy, Default)]
struct Spot {
    robots: u32,
    sensors: u32,
}

impl Spot {
    /// True if alive set `a` catches the target here.
    #[inline]
    fn zeroes(self, a: usize) -> bool {
        a as u32 & self.robots != 0 || !(a as u32) & self.sensors != 0
    }
}

/// The nodes where robots or sensors stand, each once, with who stands
/// there (on the stack: one per move of the window search).
struct Spots {
    list: [(NodeId, Spot); 2 * MAX_DENSE_ROBOTS],
    len: usize,
}

impl Default for Spots {
    fn default() -> Self {
        Spots {
            list: [(0, Spot::default()); 2 * MAX_DENSE_ROBOTS],
            len: 0,
        }
    }
}

impl Spots {
    fn iter(&self) -> impl Iterator<Item = &(NodeId, Spot)> {
        self.list[..self.len].iter()
    }
    /// Who stands on `v` (nobody if it is not listed).
    fn at(&self, v: NodeId) -> Spot {
        self.iter()
            .find(|&&(u, _)| u == v)
            .map_or(Spot::default(), |&(_, s)| s)
    }
    fn add(&mut self, v: NodeId, robot: u32, sensor: u32) {
        let list = &mut self.list[..self.len];
        if let Some((_, s)) = list.iter_mut().find(|(u, _)| *u == v) {
            s.robots |= robot;
            s.sensors |= sensor;
            return;
        }
        let spot = Spot {
            robots: robot,
            sensors: sensor,
        };
        self.list[self.len] = (v, spot);
        self.len += 1;
    }
}

/// A difference of two state vectors, with the nodes where it may be non-zero.
///
/// Stored node-major (`data[u * ns + a]`, as the tables' rows): the
/// target's moves from a node act on all of its alive sets at once, as one
/// element-wise loop over `ns` contiguous numbers, and each entry still
/// receives the same additions in the same order.
#[derive(Clone)]
pub struct SparseDelta {
    /// `n * ns` numbers, zero off `supp` (and off the alive sets searched).
    data: Vec<f64>,
    /// Alive sets (numbers per node).
    ns: usize,
    /// Support nodes (for every alive set).
    pub supp: Vec<NodeId>,
    mark: Vec<bool>,
}

impl SparseDelta {
    /// An all-zero difference.
    pub fn new(n: usize, ns: usize) -> Self {
        SparseDelta {
            data: vec![0.0; n * ns],
            ns,
            supp: Vec::new(),
            mark: vec![false; n],
        }
    }
    /// The entry of alive set `a` at node `u`.
    #[inline]
    pub fn get(&self, a: usize, u: NodeId) -> f64 {
        self.data[u * self.ns + a]
    }
    #[inline]
    fn at(&mut self, a: usize, u: NodeId) -> &mut f64 {
        &mut self.data[u * self.ns + a]
    }
    /// Node `u`'s entries, one per alive set.
    #[inline]
    fn node(&self, u: NodeId) -> &[f64] {
        &self.data[u * self.ns..(u + 1) * self.ns]
    }
    /// Back to zero (the support's nodes, every alive set).
    pub fn clear(&mut self) {
        let ns = self.ns;
        for &u in &self.supp {
            self.data[u * ns..(u + 1) * ns].fill(0.0);
            self.mark[u] = false;
        }
        self.supp.clear();
    }
    /// Adds `v` to the support.
    pub fn touch(&mut self, v: NodeId) {
        if !self.mark[v] {
            self.mark[v] = true;
            self.supp.push(v);
        }
    }
    /// A copy of `o`.
    pub fn copy_from(&mut self, o: &SparseDelta) {
        // clear only what `o` does not overwrite (the window search copies
        // the same `o` again and again into a `self` that differs from it
        // at a node or two); the support ends in `o`'s order, as after a
        // clear and a copy, so every later sum adds in the same order
        let ns = self.ns;
        for &u in &self.supp {
            self.mark[u] = false;
            if !o.mark[u] {
                self.data[u * ns..(u + 1) * ns].fill(0.0);
            }
        }
        self.supp.clear();
        for &u in &o.supp {
            self.data[u * ns..(u + 1) * ns].copy_from_slice(o.node(u));
            self.mark[u] = true;
        }
        self.supp.extend_from_slice(&o.supp);
    }
    /// Sum of every entry (alive set by alive set, each over the support in order).
    pub fn sum(&self, sets: &[usize]) -> f64 {
        let mut acc = 0.0;
        for &a in sets {
            for &u in &self.supp {
                acc += self.get(a, u);
            }
        }
        acc
    }
    /// `w . self` and the sum of the products' absolute values, in no
    /// particular order (four sums at a time, so not one chain of
    /// dependent additions): for bounds, not for scores.
    pub fn dot_and_abs(&self, w: &[f64]) -> (f64, f64) {
        // every alive set of a node at once: the entries outside the sets
        // searched are zero
        let mut out = (0.0, 0.0);
        dot_and_abs_lanes(&self.supp, &self.data, w, self.ns, &mut out);
        out
    }
    /// `w . self` (`w` a table row), in [`SparseDelta::sum`]'s order.
    pub fn dot(&self, w: &[f64], sets: &[usize]) -> f64 {
        let mut acc = 0.0;
        for &a in sets {
            for &u in &self.supp {
                acc += self.get(a, u) * w[u * self.ns + a];
            }
        }
        acc
    }
}

/// A non-reactive target's moves by node (CSR): node `u`'s destinations
/// and probabilities at `start[u]..start[u + 1]`, in their given order.
#[derive(Clone, Copy)]
struct Moves<'a> {
    start: &'a [usize],
    to: &'a [u32],
    prob: &'a [f64],
}

impl<'a> Moves<'a> {
    /// Node `u`'s moves `(v, p)`, in order.
    #[inline(always)]
    fn leaving(self, u: NodeId) -> impl Iterator<Item = (NodeId, f64)> + 'a {
        let r = self.start[u]..self.start[u + 1];
        self.to[r.clone()]
            .iter()
            .map(|&v| v as NodeId)
            .zip(self.prob[r].iter().copied())
    }
}

crate::nn::simd::avx2_dispatch! {
    /// The target's moves from the support of `delta` into `out`, every
    /// alive set's lane at once (`lanes`: the range of alive sets moved):
    /// `out[v][a] += delta[u][a] * p` for each support node `u` in order
    /// and each of its moves `(v, p)` in order, so every entry receives
    /// the same additions in the same order as one set at a time. A zero
    /// entry adds `+-0`, which leaves the sums' bits (never `-0`).
    fn move_lanes / move_lanes_portable(
        supp: &[NodeId],
        succ: Moves<'_>,
        delta: &[f64],
        out: &mut [f64],
        ns: usize,
        lanes: (usize, usize),
    ) {
        let (lo, hi) = lanes;
        for &u in supp {
            let src = &delta[u * ns + lo..u * ns + hi];
            for (v, p) in succ.leaving(u) {
                let dst = &mut out[v * ns + lo..v * ns + hi];
                for (o, &x) in dst.iter_mut().zip(src) {
                    *o += x * p;
                }
            }
        }
    }
}

crate::nn::simd::avx2_dispatch! {
    /// `(x . w, sum of |x_i w_i|)` over the nodes `supp` of two node-major
    /// vectors, four sums at a time ([`SparseDelta::dot_and_abs`]).
    fn dot_and_abs_lanes / dot_and_abs_lanes_portable(
        supp: &[NodeId],
        x: &[f64],
        w: &[f64],
        ns: usize,
        out: &mut (f64, f64),
    ) {
        let (mut dot, mut abs) = ([0.0; 4], [0.0; 4]);
        for &u in supp {
            let (x, y) = (&x[u * ns..(u + 1) * ns], &w[u * ns..(u + 1) * ns]);
            let (mut xs, mut ys) = (x.chunks_exact(4), y.chunks_exact(4));
            for (x4, y4) in xs.by_ref().zip(ys.by_ref()) {
                for k in 0..4 {
                    let p = x4[k] * y4[k];
                    dot[k] += p;
                    abs[k] += p.abs();
                }
            }
            for (k, (&xk, &yk)) in xs.remainder().iter().zip(ys.remainder()).enumerate() {
                let p = xk * yk;
                dot[k] += p;
                abs[k] += p.abs();
            }
        }
        let total = |x: [f64; 4]| (x[0] + x[1]) + (x[2] + x[3]);
        *out = (total(dot), total(abs));
    }
}

crate::nn::simd::avx2_dispatch! {
    /// The backward step's target moves, every alive set's lane at once:
    /// `out[u][a] = sum over u's moves (v, p), in order, of w[v][a] * p`
    /// (from `-0`, as `iter().sum()`), for every node `u < n`.
    fn gather_lanes / gather_lanes_portable(
        n: usize,
        succ: Moves<'_>,
        w: &[f64],
        out: &mut [f64],
        ns: usize,
        lanes: (usize, usize),
    ) {
        let (lo, hi) = lanes;
        for u in 0..n {
            let dst = &mut out[u * ns + lo..u * ns + hi];
            dst.iter_mut().for_each(|x| *x = -0.0);
            for (v, p) in succ.leaving(u) {
                for (o, &x) in dst.iter_mut().zip(&w[v * ns + lo..v * ns + hi]) {
                    *o += x * p;
                }
            }
        }
    }
}

impl<'a> Dense<'a> {
    /// The evaluator of `s` (treating stationary sensors as `withdraw` when
    /// in-execution failures make them stateful: see [`dense_exact_reason`]).
    pub fn new(s: &'a Scenario) -> Self {
        let nr = s.num_robots();
        assert!(nr <= MAX_DENSE_ROBOTS);
        let (exec, sched) = match &s.failure.in_execution {
            ExecFailures::PerStep(p) => (p.clone(), vec![false; s.t_max as usize + 1]),
            ExecFailures::Schedule(v) => {
                let mut b = vec![false; s.t_max as usize + 1];
                for &t in v {
                    if (t as usize) < b.len() && t >= 1 {
                        b[t as usize] = true;
                    }
                }
                (vec![0.0; nr], b)
            }
        };
        let (mut succ_start, mut succ_v, mut succ_p) = (vec![0], Vec::new(), Vec::new());
        if !s.target.motion.is_reactive() {
            for u in 0..s.num_nodes() {
                s.target.motion.for_each_successor(&s.graph, u, |v, p| {
                    succ_v.push(v as u32);
                    succ_p.push(p);
                });
                succ_start.push(succ_v.len());
            }
        }
        Dense {
            alpha_out: None,
            unwatched_moves: false,
            nodes: (0..s.num_nodes()).collect(),
            succ_start,
            succ_v,
            succ_p,
            s,
            g: &s.graph,
            n: s.num_nodes(),
            nr,
            ns: 1 << nr,
            exec,
            sched,
            swap: s.capture == CaptureRule::NodeOrSwap,
            sensors_at_start: s.failure.sensors() && !s.failure.has_in_execution(),
            reactive: s.target.motion.is_reactive(),
            robots: Vec::with_capacity(nr),
            row: vec![0.0; s.num_nodes()],
            choices: Vec::new(),
        }
    }

    fn moves(&self) -> Moves<'_> {
        Moves {
            start: &self.succ_start,
            to: &self.succ_v,
            prob: &self.succ_p,
        }
    }

    /// Size of one state vector.
    pub fn len(&self) -> usize {
        self.ns * self.n
    }

    /// True if there is no state (never).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `M_0` (pre-deployment failures and capture at the start nodes).
    pub fn initial(&self, out: &mut [f64]) {
        let ns = self.ns;
        out.iter_mut().for_each(|x| *x = 0.0);
        let all = ns - 1;
        for (u, &p) in self.s.target.start.iter().enumerate() {
            out[u * ns + all] = p;
        }
        for (r, &p) in self.s.failure.predeployment.iter().enumerate() {
            if p > 0.0 {
                split(out, ns, r, p);
            }
        }
        let starts = self.s.starts.clone();
        self.zero(out, &starts, None);
    }

    /// The entries of a state vector summed alive set by alive set, each
    /// over the nodes in order (as `iter().sum()` over set-major rows: the
    /// order every committed figure was computed in).
    pub fn total(&self, m: &[f64]) -> f64 {
        (0..self.ns).fold(-0.0, |acc, a| self.fold_set(m, a, acc))
    }

    /// Alive set `a`'s entries of `m`, summed over the nodes in order.
    pub fn set_total(&self, m: &[f64], a: usize) -> f64 {
        self.fold_set(m, a, -0.0)
    }

    #[inline]
    fn fold_set(&self, m: &[f64], a: usize, acc: f64) -> f64 {
        let (ns, mut acc) = (self.ns, acc);
        for node in m.chunks_exact(ns) {
            acc += node[a];
        }
        acc
    }

    /// `m . w` in [`Dense::total`]'s order.
    pub fn dot(&self, m: &[f64], w: &[f64]) -> f64 {
        let ns = self.ns;
        let mut acc = -0.0;
        for a in 0..ns {
            for u in 0..self.n {
                acc += m[u * ns + a] * w[u * ns + a];
            }
        }
        acc
    }

    fn zero(&self, m: &mut [f64], pos: &[NodeId], rows: Option<u32>) {
        let ns = self.ns;
        for a in (0..ns).filter(|&a| in_rows(rows, a)) {
            if a == 0 && !self.sensors_at_start {
                continue;
            }
            for r in 0..self.nr {
                if a >> r & 1 == 1 {
                    m[pos[r] * ns + a] = 0.0;
                } else if self.sensors_at_start {
                    m[self.s.starts[r] * ns + a] = 0.0;
                }
            }
        }
    }

    /// `dst = L_t src`: failures at `t`, target move, robots at `pos`, capture.
    pub fn step(
        &mut self,
        t: u32,
        prev: &[NodeId],
        pos: &[NodeId],
        src: &mut [f64],
        dst: &mut [f64],
    ) {
        self.step_in(t, prev, pos, src, dst, None);
    }

    /// [`Dense::step`], with `rows: Some(m)` computing at least the rows of
    /// the alive sets that contain a robot of the mask `m`; the others'
    /// entries of `dst` (and of the pre-capture copy) are either left as
    /// they are or recomputed from `src`. Exact for those sets when their
    /// mass depends on nothing outside them ([`Dense::rows_for`]). Without
    /// a reactive target or the swap rule, every set is computed at once
    /// (one element-wise loop over a node's alive sets), so `rows` only
    /// saves work for the others.
    pub fn step_in(
        &mut self,
        t: u32,
        prev: &[NodeId],
        pos: &[NodeId],
        src: &mut [f64],
        dst: &mut [f64],
        rows: Option<u32>,
    ) {
        // failures (in place on src, which the caller gives as scratch)
        self.fail(t, src, dst);
        self.step_moves(prev, pos, src, dst, rows);
    }

    /// The failures at `t`, in place on `m` (`tmp`: scratch).
    fn fail(&self, t: u32, m: &mut [f64], tmp: &mut [f64]) {
        for r in 0..self.nr {
            let p = self.exec[r];
            if p > 0.0 {
                split(m, self.ns, r, p);
            }
        }
        if self.sched[t as usize] {
            schedule_forward(m, tmp, self.ns);
            m.copy_from_slice(tmp);
        }
    }

    /// True if failures at `t` change the mass.
    fn fails_at(&self, t: u32) -> bool {
        self.exec.iter().any(|&p| p > 0.0) || self.sched[t as usize]
    }

    /// [`Dense::step_in`] from a `src` it must not change: copied into
    /// `scratch` first only if failures at `t` would change it.
    pub fn step_from(
        &mut self,
        t: u32,
        (prev, pos): (&[NodeId], &[NodeId]),
        src: &[f64],
        scratch: &mut [f64],
        dst: &mut [f64],
        rows: Option<u32>,
    ) {
        if self.fails_at(t) {
            scratch.copy_from_slice(src);
            self.step_in(t, prev, pos, scratch, dst, rows);
        } else {
            self.step_moves(prev, pos, src, dst, rows);
        }
    }

    /// True if a step's target moves, before its capture, depend on where
    /// the robots move to (the swap rule), not only on where they were.
    pub fn moves_see_new_nodes(&self) -> bool {
        self.swap
    }

    /// [`Dense::step_from`] without the capture: the target's mass after
    /// the step's failures and moves, from the robots' nodes `prev` before
    /// it (`rows` as there; the value returned is what
    /// [`Dense::capture_into`] needs). `capture_into` then gives the step
    /// for any nodes the robots move to, with the same bits; so a search
    /// trying several moves from one state steps once. Not for the swap
    /// rule, whose moves depend on those nodes too
    /// ([`Dense::moves_see_new_nodes`]).
    pub fn step_from_uncaught(
        &mut self,
        t: u32,
        prev: &[NodeId],
        (src, scratch): (&[f64], &mut [f64]),
        dst: &mut [f64],
        rows: Option<u32>,
    ) -> Option<u32> {
        // a wrong caller would get wrong bits silently: checked always
        assert!(
            !self.swap && self.alpha_out.is_none(),
            "step_from_uncaught: the swap rule's moves see the new nodes"
        );
        // without the swap rule the moves never read the new nodes
        if self.fails_at(t) {
            scratch.copy_from_slice(src);
            self.fail(t, scratch, dst);
            self.move_target(prev, prev, scratch, dst, rows)
        } else {
            self.move_target(prev, prev, src, dst, rows)
        }
    }

    /// `dst` = `moved` ([`Dense::step_from_uncaught`], which returned
    /// `rows`) after the capture by the robots at `pos`, in the rows of
    /// `rows` (all: `None`); the other rows of `dst` are left as they are.
    pub fn capture_into(&self, moved: &[f64], pos: &[NodeId], dst: &mut [f64], rows: Option<u32>) {
        self.copy_rows(moved, dst, rows);
        self.zero(dst, pos, rows);
    }

    /// `dst = src` in the alive sets of `rows` (all: `None`).
    fn copy_rows(&self, src: &[f64], dst: &mut [f64], rows: Option<u32>) {
        if rows.is_none() {
            dst.copy_from_slice(src);
            return;
        }
        let ns = self.ns;
        for a in (0..ns).filter(|&a| in_rows(rows, a)) {
            for u in 0..self.n {
                dst[u * ns + a] = src[u * ns + a];
            }
        }
    }

    /// The target's moves and the capture of a step (after its failures).
    fn step_moves(
        &mut self,
        prev: &[NodeId],
        pos: &[NodeId],
        src: &[f64],
        dst: &mut [f64],
        rows: Option<u32>,
    ) {
        let rows = self.move_target(prev, pos, src, dst, rows);
        if let Some(mut alpha) = self.alpha_out.take() {
            self.copy_rows(dst, &mut alpha, rows);
            self.alpha_out = Some(alpha);
        }
        self.zero(dst, pos, rows);
    }

    /// The target's moves of a step (after its failures), before the
    /// capture, into `dst` (the rows of `rows`, or every row: what it
    /// returns).
    fn move_target(
        &mut self,
        prev: &[NodeId],
        pos: &[NodeId],
        src: &[f64],
        dst: &mut [f64],
        rows: Option<u32>,
    ) -> Option<u32> {
        let (n, ns) = (self.n, self.ns);
        // alive set 0 (no robot left) keeps its target where it is, unless
        // sensors watch it or the caller asks
        let still = !self.sensors_at_start && !self.unwatched_moves;
        if self.local() {
            dst.iter_mut().for_each(|x| *x = 0.0);
            let succ = self.moves();
            move_lanes(&self.nodes, succ, src, dst, ns, (usize::from(still), ns));
            if still {
                for u in 0..n {
                    dst[u * ns] = src[u * ns];
                }
            }
            None
        } else {
            let mut row = std::mem::take(&mut self.row);
            for a in (0..ns).filter(|&a| in_rows(rows, a)) {
                if a == 0 && still {
                    for u in 0..n {
                        dst[u * ns] = src[u * ns];
                    }
                    continue;
                }
                // set by set into a contiguous row (the same additions in
                // the same order), then into its lane
                row.iter_mut().for_each(|x| *x = 0.0);
                self.load_robots(a, prev);
                for u in 0..n {
                    let mu = src[u * ns + a];
                    if mu != 0.0 {
                        self.for_each_uncaught_move(a, u, prev, pos, |v, p| row[v] += mu * p);
                    }
                }
                for (u, &x) in row.iter().enumerate() {
                    dst[u * ns + a] = x;
                }
            }
            self.row = row;
            rows
        }
    }

    /// True if robot `r` never fails in execution and no failure is
    /// scheduled: then mass never leaves, nor enters, the alive sets
    /// containing `r`, and the other sets do not depend on `r`'s nodes.
    fn closed(&self, r: usize) -> bool {
        self.exec[r] == 0.0 && !self.sched.iter().any(|&x| x)
    }

    /// The `rows` argument of [`Dense::step_in`] and [`Dense::step_back_in`]
    /// that brings a table row up to date after changes of the nodes of the
    /// robots in the mask `changed`: their alive sets, when every one of
    /// them is [closed](Dense::delta_sets); every set otherwise, and for a
    /// mask with bits beyond the team's (a row never computed).
    pub fn rows_for(&self, changed: u32) -> Option<u32> {
        let team = (1u32 << self.nr) - 1;
        // without a reactive target or the swap rule every set is computed at once
        (!self.local()
            && changed & !team == 0
            && (0..self.nr)
                .filter(|&r| changed >> r & 1 == 1)
                .all(|r| self.closed(r)))
        .then_some(changed)
    }

    /// The alive sets where a change of robot `r`'s nodes can make a
    /// difference: with no scheduled failures and `r` never failing in
    /// execution, mass never leaves the sets containing `r`, so only those
    /// (in increasing order); otherwise every set. [`SparseDelta`]'s entries
    /// outside them stay zero, so skipping them changes no bit.
    pub fn delta_sets(&self, r: usize) -> Vec<usize> {
        let closed = self.closed(r);
        (0..self.ns)
            .filter(|&a| !closed || a >> r & 1 == 1)
            .collect()
    }

    /// True if `L_t` depends on the robots' nodes at `t` only (no reactive
    /// target, no swap rule): then [`SparseDelta`] applies.
    pub fn local(&self) -> bool {
        !self.reactive && !self.swap
    }

    /// `out = Y delta` on the support of `delta` (failures, schedule, motion;
    /// no capture), for [`Dense::local`] scenarios.
    pub fn y_sparse(&self, t: u32, sets: &[usize], delta: &mut SparseDelta, out: &mut SparseDelta) {
        let ns = self.ns;
        for r in 0..self.nr {
            let p = self.exec[r];
            if p > 0.0 {
                for &a in sets {
                    if a >> r & 1 == 1 {
                        let b = a & !(1 << r);
                        for j in 0..delta.supp.len() {
                            let u = delta.supp[j];
                            let x = delta.get(a, u);
                            *delta.at(b, u) += x * p;
                            *delta.at(a, u) = x * (1.0 - p);
                        }
                    }
                }
            }
        }
        out.clear();
        if self.sched[t as usize] {
            // the redistribution's sums go to `out`'s (zero) numbers first,
            // set by set over the support, then back
            let len = delta.supp.len();
            let tmp = &mut out.data[..ns * len];
            for a in 0..ns {
                let k = (a as u64).count_ones();
                for (j, &u) in delta.supp.iter().enumerate() {
                    let x = delta.get(a, u);
                    if k == 0 {
                        tmp[j] += x;
                        continue;
                    }
                    let w = 1.0 / k as f64;
                    let mut m = a;
                    while m != 0 {
                        let r = m.trailing_zeros() as usize;
                        m &= m - 1;
                        tmp[(a & !(1 << r)) * len + j] += x * w;
                    }
                }
            }
            for a in 0..ns {
                for j in 0..len {
                    let u = delta.supp[j];
                    *delta.at(a, u) = tmp[a * len + j];
                }
            }
            tmp.fill(0.0);
        }
        // alive set 0 (no robot left) keeps its target where it is, unless
        // sensors watch it; the other sets' entries outside `sets` are zero
        let still = !self.sensors_at_start && sets.first() == Some(&0);
        let succ = self.moves();
        for &u in &delta.supp {
            for (v, _) in succ.leaving(u) {
                out.touch(v);
            }
            // a target kept still lands on `u` even where the motion never
            // stays (a matrix row without `u`): in the support too
            if still {
                out.touch(u);
            }
        }
        move_lanes(
            &delta.supp,
            succ,
            &delta.data,
            &mut out.data,
            ns,
            (usize::from(still), ns),
        );
        if still {
            for &u in &delta.supp {
                *out.at(0, u) += delta.get(0, u);
            }
        }
    }

    /// `delta_t` from `y = Y delta_{t-1}` when robot `r` stands at `x`
    /// instead of `old` at `t` (`pos` holds the new team nodes at `t`,
    /// `alpha` the old plan's pre-capture vector at `t`).
    pub fn delta_capture(
        &self,
        y: &SparseDelta,
        r: usize,
        x: NodeId,
        old: NodeId,
        pos: &[NodeId],
        alpha: &[f64],
        sets: &[usize],
        out: &mut SparseDelta,
    ) {
        let ns = self.ns;
        out.copy_from(y);
        out.touch(x);
        out.touch(old);
        // zero every robot's and sensor's node in the sets that catch the
        // target there (zeroing twice is zeroing once), then move `r`'s
        // pre-capture mass from `old` to `x` where nobody else catches it:
        // the same operations on every entry as one alive set at a time
        let mut spots = Spots::default();
        self.spots(pos, None, &mut spots);
        for &(v, spot) in spots.iter() {
            for &a in sets {
                if (a != 0 || self.sensors_at_start) && spot.zeroes(a) {
                    *out.at(a, v) = 0.0;
                }
            }
        }
        if x != old {
            let (mut at_x, at_old) = (spots.at(x), spots.at(old));
            at_x.robots &= !(1 << r);
            for &a in sets.iter().filter(|&&a| a >> r & 1 == 1) {
                if !at_x.zeroes(a) {
                    *out.at(a, x) -= alpha[x * ns + a];
                }
                if !at_old.zeroes(a) {
                    *out.at(a, old) += alpha[old * ns + a];
                }
            }
        }
    }

    /// Where the robots at `pos` (but `skip`) and the sensors (all) stand, into `out`.
    fn spots(&self, pos: &[NodeId], skip: Option<usize>, out: &mut Spots) {
        out.len = 0;
        for q in 0..self.nr {
            if Some(q) != skip {
                out.add(pos[q], 1 << q, 0);
            }
            if self.sensors_at_start {
                out.add(self.s.starts[q], 0, 1 << q);
            }
        }
    }

    /// [`Dense::delta_capture`]'s change of `w . y` for robot `r`'s moves at
    /// one step, from what does not depend on the move (`pos`: the team's
    /// nodes, `r`'s ignored; `old`: its node in the plan), written into `f`
    /// (its buffers reused). See [`CaptureFilter`].
    pub fn capture_filter(
        &self,
        y: &SparseDelta,
        r: usize,
        old: NodeId,
        pos: &[NodeId],
        w: &[f64],
        sets: &[usize],
        f: &mut CaptureFilter,
    ) {
        let ns = self.ns;
        f.with_r.clear();
        f.with_r.extend(sets.iter().filter(|&&a| a >> r & 1 == 1));
        self.spots(pos, Some(r), &mut f.spots);
        f.at_old = f.spots.at(old);
        f.common = (0.0, 0.0);
        for &(v, spot) in f.spots.iter() {
            for &a in sets {
                if (a != 0 || self.sensors_at_start) && spot.zeroes(a) {
                    let change = -y.get(a, v) * w[v * ns + a];
                    f.common.0 += change;
                    f.common.1 += change.abs();
                }
            }
        }
    }

    /// Puts alive set `a`'s robots, at their nodes `prev`, in `self.robots`
    /// (what the reactive rule flees).
    fn load_robots(&mut self, a: usize, prev: &[NodeId]) {
        self.robots.clear();
        for r in 0..self.nr {
            if a >> r & 1 == 1 {
                self.robots.push(prev[r]);
            }
        }
    }

    /// Calls `f(v, p)` for every target move `u -> v` (probability `p`) that
    /// alive set `a`'s robots, moving `prev -> pos`, do not catch by a swap;
    /// `self.robots` must hold that set ([`Self::load_robots`]). The forward
    /// step and its adjoint both walk the transitions through here.
    fn for_each_uncaught_move(
        &mut self,
        a: usize,
        u: NodeId,
        prev: &[NodeId],
        pos: &[NodeId],
        mut f: impl FnMut(NodeId, f64),
    ) {
        let (swap, nr) = (self.swap, self.nr);
        self.s
            .target
            .motion
            .for_each_move(self.g, u, &self.robots, &mut self.choices, |v, p| {
                if !(swap && swapped(a, nr, prev, pos, u, v)) {
                    f(v, p);
                }
            });
    }

    /// `out = L_t^T w` (the backward step without the `+1`); `w` is scratch.
    pub fn step_back(
        &mut self,
        t: u32,
        prev: &[NodeId],
        pos: &[NodeId],
        w: &mut [f64],
        out: &mut [f64],
    ) {
        self.step_back_in(t, prev, pos, w, out, None);
    }

    /// [`Dense::step_back`], with `rows: Some(m)` computing only the rows
    /// of the alive sets that contain a robot of `m` (the other rows of
    /// `out` are left unspecified): exact for those sets under the
    /// condition of [`Dense::rows_for`].
    pub fn step_back_in(
        &mut self,
        t: u32,
        prev: &[NodeId],
        pos: &[NodeId],
        w: &mut [f64],
        out: &mut [f64],
        rows: Option<u32>,
    ) {
        let (n, ns) = (self.n, self.ns);
        let still = !self.sensors_at_start && !self.unwatched_moves;
        let rows = if self.local() { None } else { rows };
        self.zero(w, pos, rows);
        if self.local() {
            let succ = self.moves();
            gather_lanes(n, succ, w, out, ns, (usize::from(still), ns));
            if still {
                for u in 0..n {
                    out[u * ns] = w[u * ns];
                }
            }
        } else {
            let mut row = std::mem::take(&mut self.row);
            for a in (0..ns).filter(|&a| in_rows(rows, a)) {
                if a == 0 && still {
                    for u in 0..n {
                        out[u * ns] = w[u * ns];
                    }
                    continue;
                }
                // the set's lane as a contiguous row first
                for (v, x) in row.iter_mut().enumerate() {
                    *x = w[v * ns + a];
                }
                self.load_robots(a, prev);
                for u in 0..n {
                    let mut acc = 0.0;
                    self.for_each_uncaught_move(a, u, prev, pos, |v, p| acc += row[v] * p);
                    out[u * ns + a] = acc;
                }
            }
            self.row = row;
        }
        if self.sched[t as usize] {
            w.copy_from_slice(out);
            schedule_back(w, out, ns);
        }
        for r in (0..self.nr).rev() {
            let p = self.exec[r];
            if p > 0.0 {
                split_back(out, ns, r, p);
            }
        }
    }
}

/// True if alive set `a` is among `rows` ([`Dense::step_in`]).
#[inline]
pub(super) fn in_rows(rows: Option<u32>, a: usize) -> bool {
    rows.is_none_or(|m| a as u32 & m != 0)
}

#[inline]
fn swapped(a: usize, nr: usize, prev: &[NodeId], pos: &[NodeId], u: NodeId, v: NodeId) -> bool {
    // the target moves u -> v while a functioning robot moves v -> u
    (0..nr).any(|r| a >> r & 1 == 1 && prev[r] == v && pos[r] == u && u != v)
}

// Node-major state vectors (`m[u * ns + a]`): each of these acts on every
// node's alive sets, entry by entry, with the additions each entry
// received in the set-major layout, in the same order.

// Robot `r`'s failure pairs each alive set `b` without it with
// `a = b + 2^r`. Bit `r` of an index into a node-major vector is bit `r` of
// its alive set (`ns`, a power of two, is a multiple of `2^(r + 1)`), so in
// every block of `2^(r + 1)` numbers the first half are sets `b` and the
// second half their `a`, whatever the node: one element-wise loop over the
// blocks does every pair.

crate::nn::simd::avx2_dispatch! {
    /// Robot `r`'s failure at one step (probability `p`), forward: each
    /// pair's `m[b] += m[a] p; m[a] = m[a] (1 - p)`.
    fn split / split_portable(m: &mut [f64], ns: usize, r: usize, p: f64) {
        debug_assert!(2 << r <= ns && m.len() % ns == 0);
        pairs(m, r, |b, a| {
            let x = *a;
            *b += x * p;
            *a = x * (1.0 - p);
        });
    }
}

crate::nn::simd::avx2_dispatch! {
    /// [`split`]'s adjoint: each pair's `w[a] = (1 - p) w[a] + p w[b]`.
    fn split_back / split_back_portable(w: &mut [f64], ns: usize, r: usize, p: f64) {
        debug_assert!(2 << r <= ns && w.len() % ns == 0);
        pairs(w, r, |b, a| *a = (1.0 - p) * *a + p * *b);
    }
}

/// `f(b, a)` for robot `r`'s every pair of entries `b` (set without `r`)
/// and `a = b + 2^r`, in blocks of `2^(r + 1)`; the runs of robots 0-2 are
/// constants here, so their short loops unroll.
#[inline(always)]
fn pairs(m: &mut [f64], r: usize, f: impl Fn(&mut f64, &mut f64)) {
    match 1 << r {
        1 => runs(m, 1, f),
        2 => runs(m, 2, f),
        4 => runs(m, 4, f),
        l => runs(m, l, f),
    }
}

/// `f(b, a)` for the two halves of every block of `2 l` numbers.
#[inline(always)]
fn runs(m: &mut [f64], l: usize, f: impl Fn(&mut f64, &mut f64)) {
    for block in m.chunks_exact_mut(2 * l) {
        let (bs, as_) = block.split_at_mut(l);
        for (b, a) in bs.iter_mut().zip(as_) {
            f(b, a);
        }
    }
}

fn schedule_forward(src: &[f64], dst: &mut [f64], ns: usize) {
    dst.iter_mut().for_each(|x| *x = 0.0);
    for (s, d) in src.chunks_exact(ns).zip(dst.chunks_exact_mut(ns)) {
        for a in 0..ns {
            let k = (a as u64).count_ones();
            if k == 0 {
                d[0] += s[a];
                continue;
            }
            let w = 1.0 / k as f64;
            let mut m = a;
            while m != 0 {
                let r = m.trailing_zeros() as usize;
                m &= m - 1;
                d[a & !(1 << r)] += s[a] * w;
            }
        }
    }
}

fn schedule_back(w: &[f64], out: &mut [f64], ns: usize) {
    for (x, o) in w.chunks_exact(ns).zip(out.chunks_exact_mut(ns)) {
        for a in 0..ns {
            let k = (a as u64).count_ones();
            if k == 0 {
                o[a] = x[0];
                continue;
            }
            o[a] = 0.0;
            let f = 1.0 / k as f64;
            let mut m = a;
            while m != 0 {
                let r = m.trailing_zeros() as usize;
                m &= m - 1;
                o[a] += x[a & !(1 << r)] * f;
            }
        }
    }
}

/// The team's nodes at step `t`.
pub(super) fn at_t(paths: &[Vec<NodeId>], t: usize, out: &mut Vec<NodeId>) {
    out.clear();
    out.extend(paths.iter().map(|p| p[t]));
}

/// The team's nodes at step `t`, robot `r` at `x` instead.
pub(super) fn team_at(paths: &[Vec<NodeId>], t: usize, r: usize, x: NodeId, out: &mut Vec<NodeId>) {
    at_t(paths, t, out);
    out[r] = x;
}

/// `E[T]` of padded `paths` by the dense recursion (no tables kept).
pub fn mean_capture_time(s: &Scenario, paths: &[Vec<NodeId>]) -> f64 {
    let mut d = Dense::new(s);
    let tm = s.t_max as usize;
    let mut cur = vec![0.0; d.len()];
    let mut nxt = vec![0.0; d.len()];
    d.initial(&mut cur);
    let mut total = d.total(&cur);
    let (mut prev, mut pos) = (Vec::new(), Vec::new());
    for t in 1..tm {
        at_t(paths, t - 1, &mut prev);
        at_t(paths, t, &mut pos);
        d.step(t as u32, &prev, &pos, &mut cur, &mut nxt);
        std::mem::swap(&mut cur, &mut nxt);
        total += d.total(&cur);
    }
    if tm == 0 {
        return 0.0;
    }
    total
}
