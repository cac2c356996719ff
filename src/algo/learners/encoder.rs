//! The discounted-history encoding of a robot's own path, through the
//! [`Mlp`] API: the input of every learner's per-robot network.
//!
//! A robot at time `k` sees `s_k = onehot(p_k) + beta s_{k-1}` (its own
//! positions, discounted); an action is the node it moves to, one-hot in the
//! second half of the input `[s_k ; onehot(dest)]` (length `2n`). The first
//! layer is linear, so its history part follows `z_k = beta z_{k-1} +
//! W1[:, p_k]` and one network output costs `O(hidden)` per candidate move
//! ([`crate::nn::mlp`]'s module docs). The backward pass sends the gradient
//! `d_k` at step `k`'s projection to the history columns by the reverse
//! recursion `U_k = d_k + beta U_{k+1}`, `dW1[:, p_k] += U_k`.
//!
//! Ties between moves go to the first maximum in closed-neighbourhood
//! order (neighbours, then staying), everywhere.

use crate::graph::{Graph, NodeId};
use crate::nn::simd::avx2_dispatch;
use crate::nn::Mlp;

/// The encoding of one graph of `n` nodes with history discount `beta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryEncoder {
    /// Nodes of the graph (the input has `2n` entries).
    pub n: usize,
    /// History discount (paper 0.9).
    pub beta: f64,
}

impl HistoryEncoder {
    /// The input length of a network on this encoding.
    pub fn input_len(&self) -> usize {
        2 * self.n
    }
    /// Appends the projection of the history `[p0]` (robot at its start) to `z`.
    #[inline]
    pub fn start(&self, net: &Mlp, p0: NodeId, z: &mut Vec<f64>) {
        z.extend_from_slice(net.input_column(p0));
    }
    /// The robot moved to `p`: `z = beta z + W1[:, p]`.
    #[inline]
    pub fn advance(&self, net: &Mlp, p: NodeId, z: &mut [f64]) {
        let beta = self.beta;
        for (zu, &w) in z.iter_mut().zip(net.input_column(p)) {
            *zu = beta * *zu + w;
        }
    }
    /// The network's output for moving to `dest` from the history
    /// projection `z`, with the pre-activations appended to `pre_out` if given.
    #[inline]
    pub fn value(&self, net: &Mlp, z: &[f64], dest: NodeId, pre_out: Option<&mut Vec<f64>>) -> f64 {
        net.scalar_from_projection_plus(z, self.n + dest, pre_out)
    }
    /// The best move from `p` (first maximum in closed-neighbourhood order) and its value.
    #[inline]
    pub fn greedy(&self, net: &Mlp, g: &Graph, p: NodeId, z: &[f64]) -> (NodeId, f64) {
        let mut best = (p, f64::NEG_INFINITY);
        self.each_move_value(net, g, p, z, None, |c, q| {
            if q > best.1 {
                best = (c, q);
            }
        });
        best
    }
    /// `f(dest, value)` for every move from `p` in closed-neighbourhood
    /// order (the values of [`HistoryEncoder::value`], several at a time),
    /// pre-activations appended to `pre_out` if given.
    #[inline]
    fn each_move_value(
        &self,
        net: &Mlp,
        g: &Graph,
        p: NodeId,
        z: &[f64],
        mut pre_out: Option<&mut Vec<f64>>,
        mut f: impl FnMut(NodeId, f64),
    ) {
        let mut js = [0usize; 16];
        for chunk in g.closed_neighbourhood(p).chunks(16) {
            for (j, &c) in js.iter_mut().zip(chunk) {
                *j = self.n + c as usize;
            }
            let mut dests = chunk.iter();
            net.scalar_from_projection_plus_each(
                z,
                &js[..chunk.len()],
                pre_out.as_deref_mut(),
                |q| f(*dests.next().unwrap() as NodeId, q),
            );
        }
    }
    /// The history projection of `path[0..]`, recomputed from scratch into `z`.
    pub fn project_path(&self, net: &Mlp, path: &[NodeId], z: &mut Vec<f64>) {
        z.clear();
        self.start(net, path[0], z);
        advance_along(self.beta, net, &path[1..], z);
    }

    /// Adds into `grad` the gradient of `sum_k go[k] * out_k` for one robot's
    /// `l = go.len()` transitions: `pos[k]` is its node at `k` (`k = 0..=l`,
    /// `pos[k + 1]` the action of transition `k`), `pre[k * hidden..]` the
    /// pre-activations of transition `k`'s pass: [`HistoryEncoder::backward_moves`]
    /// with one move per transition. `dscratch` is scratch.
    pub fn backward(
        &self,
        net: &Mlp,
        pos: &[NodeId],
        pre: &[f64],
        go: &[f64],
        grad: &mut [f64],
        dscratch: &mut Vec<f64>,
    ) {
        let moves: Vec<(usize, usize)> = (0..go.len()).map(|k| (k, k + 1)).collect();
        self.backward_moves(net, pos, &moves, &pos[1..], pre, go, grad, dscratch);
    }

    /// The network's output for every move from `p` (closed-neighbourhood
    /// order) into `out` (cleared first), with the pre-activations of each
    /// appended to `pre_out` if given: a policy's scores.
    pub fn scores(
        &self,
        net: &Mlp,
        g: &Graph,
        p: NodeId,
        z: &[f64],
        out: &mut Vec<f64>,
        pre_out: Option<&mut Vec<f64>>,
    ) {
        out.clear();
        self.each_move_value(net, g, p, z, pre_out, |_, q| out.push(q));
    }

    /// Adds into `grad` the gradient of `sum_k sum_m go[m] * out_m` where
    /// transition `k` scored several moves: the moves of transition `k` are
    /// entries `moves[k].0 .. moves[k].1` of `dests`, `go` and of `pre` (in
    /// blocks of `hidden`); `pos[k]` is the robot's node at `k` (its history).
    /// The gradient at the history projection of step `k` is the sum over
    /// its moves. `dscratch` is scratch.
    #[allow(clippy::too_many_arguments)]
    pub fn backward_moves(
        &self,
        net: &Mlp,
        pos: &[NodeId],
        moves: &[(usize, usize)],
        dests: &[NodeId],
        pre: &[f64],
        go: &[f64],
        grad: &mut [f64],
        dscratch: &mut Vec<f64>,
    ) {
        backward_moves(*self, net, pos, moves, dests, pre, go, grad, dscratch);
    }

    /// Adds into `grad` the history part of a gradient `d` (length
    /// `hidden`) at the projection of the last step of `path`:
    /// `dW1[:, path[j]] += beta^(k - j) d`, `k = path.len() - 1`. (The
    /// destination column is the caller's.)
    pub fn backward_history(&self, net: &Mlp, path: &[NodeId], d: &[f64], grad: &mut [f64]) {
        let mut u = d.to_vec();
        history_columns(self.beta, net, path, &mut u, grad);
    }

    /// Each robot's greedy path from its start node, `t = 0..=t_max` (the
    /// deterministic policy of per-robot networks on this encoding).
    pub fn greedy_paths(
        &self,
        nets: &[Mlp],
        g: &Graph,
        starts: &[NodeId],
        t_max: u32,
    ) -> Vec<Vec<NodeId>> {
        self.greedy_paths_by(nets, starts, t_max, |net, p, z| self.greedy(net, g, p, z).0)
    }

    /// Each robot's path from its start node, `t = 0..=t_max`, when from
    /// node `p` with history projection `z` it moves to `choose(net, p, z)`.
    pub fn greedy_paths_by(
        &self,
        nets: &[Mlp],
        starts: &[NodeId],
        t_max: u32,
        choose: impl Fn(&Mlp, NodeId, &[f64]) -> NodeId,
    ) -> Vec<Vec<NodeId>> {
        nets.iter()
            .zip(starts)
            .map(|(net, &start)| {
                let mut p = start;
                let mut path = vec![p];
                let mut z = Vec::with_capacity(net.hidden());
                self.start(net, p, &mut z);
                for _ in 0..t_max {
                    p = choose(net, p, &z);
                    path.push(p);
                    self.advance(net, p, &mut z);
                }
                path
            })
            .collect()
    }
}

avx2_dispatch!(
    /// [`HistoryEncoder::backward_moves`], on the encoder `enc`.
    #[allow(clippy::too_many_arguments)]
    fn backward_moves / backward_moves_body(
        enc: HistoryEncoder,
        net: &Mlp,
        pos: &[NodeId],
        moves: &[(usize, usize)],
        dests: &[NodeId],
        pre: &[f64],
        go: &[f64],
        grad: &mut [f64],
        dscratch: &mut Vec<f64>,
    ) {
        let h = net.hidden();
        let l = moves.len();
        if dscratch.len() < (l + 2) * h {
            dscratch.resize((l + 2) * h, 0.0);
        }
        let (d_all, rest) = dscratch.split_at_mut(l * h);
        let (acc, tmp) = rest.split_at_mut(h);
        let tmp = &mut tmp[..h];
        for (k, &(from, to)) in moves.iter().enumerate() {
            let d = &mut d_all[k * h..(k + 1) * h];
            if to == from + 1 {
                // one move: its gradient is the step's, written in place
                net.backward_scalar_from_pre(&pre[from * h..to * h], go[from], grad, d);
                net.add_to_input_column(grad, enc.n + dests[from], d);
                continue;
            }
            d.iter_mut().for_each(|x| *x = 0.0);
            for m in from..to {
                net.backward_scalar_from_pre(&pre[m * h..(m + 1) * h], go[m], grad, tmp);
                net.add_to_input_column(grad, enc.n + dests[m], tmp);
                for (x, &t) in d.iter_mut().zip(tmp.iter()) {
                    *x += t;
                }
            }
        }
        acc.iter_mut().for_each(|a| *a = 0.0);
        for k in (0..l).rev() {
            let d = &d_all[k * h..(k + 1) * h];
            for (a, &dk) in acc.iter_mut().zip(d) {
                *a = dk + enc.beta * *a;
            }
            net.add_to_input_column(grad, pos[k], acc);
        }
    }
);

avx2_dispatch!(
    /// `z = beta z + W1[:, p]` for every `p` of `path` in order (the body
    /// of [`HistoryEncoder::project_path`]).
    fn advance_along / advance_along_body(
        beta: f64,
        net: &Mlp,
        path: &[NodeId],
        z: &mut [f64],
    ) {
        for &p in path {
            for (zu, &w) in z.iter_mut().zip(net.input_column(p)) {
                *zu = beta * *zu + w;
            }
        }
    }
);

avx2_dispatch!(
    /// `dW1[:, p] += u`, then `u *= beta`, for every `p` of `path` from its
    /// end (the body of [`HistoryEncoder::backward_history`]).
    fn history_columns / history_columns_body(
        beta: f64,
        net: &Mlp,
        path: &[NodeId],
        u: &mut [f64],
        grad: &mut [f64],
    ) {
        let h = net.hidden();
        for &p in path.iter().rev() {
            for (g, &x) in grad[p * h..(p + 1) * h].iter_mut().zip(u.iter()) {
                *g += x;
            }
            u.iter_mut().for_each(|x| *x *= beta);
        }
    }
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::mlp::tests::bits;
    use proptest::prelude::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    proptest! {
        /// The AVX2 copies of the history loops give the same bits as the
        /// portable ones (on a CPU without AVX2 both are portable).
        #[test]
        fn avx2_history_loops_are_bit_identical_to_the_portable_ones(
            n in 1usize..12,
            hidden in 1usize..70,
            path in proptest::collection::vec(0usize..12, 1..40),
            beta in 0.0f64..1.0,
            seed in any::<u64>(),
        ) {
            let path: Vec<NodeId> = path.into_iter().map(|p| p % n).collect();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let net = Mlp::new(2 * n, hidden, 3, &mut rng);
            let z0: Vec<f64> = net.input_column(path[0]).to_vec();
            let (mut a, mut b) = (z0.clone(), z0);
            advance_along(beta, &net, &path, &mut a);
            advance_along_body(beta, &net, &path, &mut b);
            prop_assert_eq!(bits(&a), bits(&b));
            let (mut ga, mut gb) = (vec![0.5; net.num_params()], vec![0.5; net.num_params()]);
            let (mut ua, mut ub) = (a.clone(), a);
            history_columns(beta, &net, &path, &mut ua, &mut ga);
            history_columns_body(beta, &net, &path, &mut ub, &mut gb);
            prop_assert_eq!(bits(&ga), bits(&gb));
            prop_assert_eq!(bits(&ua), bits(&ub));
            // one transition per step, two moves scored at even steps
            let scalar = Mlp::new(2 * n, hidden, 1, &mut rng);
            let enc = HistoryEncoder { n, beta };
            let mut moves = Vec::new();
            let mut dests = Vec::new();
            for k in 0..path.len() - 1 {
                let from = dests.len();
                dests.push(path[k + 1]);
                if k % 2 == 0 {
                    dests.push(path[k]);
                }
                moves.push((from, dests.len()));
            }
            let noise = |i: usize| ((i as f64 * 0.618_034 + beta).fract() - 0.4) * 3.0;
            let pre: Vec<f64> = (0..dests.len() * hidden).map(noise).collect();
            let go: Vec<f64> = (0..dests.len()).map(|i| noise(i + 7)).collect();
            let (mut ga, mut gb) = (vec![0.25; scalar.num_params()], vec![0.25; scalar.num_params()]);
            let (mut sa, mut sb) = (Vec::new(), Vec::new());
            backward_moves(enc, &scalar, &path, &moves, &dests, &pre, &go, &mut ga, &mut sa);
            backward_moves_body(enc, &scalar, &path, &moves, &dests, &pre, &go, &mut gb, &mut sb);
            prop_assert_eq!(bits(&ga), bits(&gb));
        }
    }
}
