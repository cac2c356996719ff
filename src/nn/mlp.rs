//! A tiny two-layer perceptron (`input -> hidden (ReLU) -> output`) with
//! hand-written backpropagation, used as each robot's own Q-network.
//!
//! The networks are tiny, so a hand-rolled implementation over one flat
//! `Vec<f64>` of parameters is simple and fast: optimisers, gradient clipping
//! and target-network copies all work on plain slices, and there is no
//! dependency beyond `rand_core` for the seeded initialisation.
//!
//! # Parameter layout
//!
//! All parameters live in one flat vector (see [`Mlp::params`]), in this order:
//!
//! | block | length            | storage                                                        |
//! |-------|-------------------|----------------------------------------------------------------|
//! | `W1`  | `input * hidden`  | column-major: column `j` is `params[j*hidden..(j+1)*hidden]`   |
//! | `b1`  | `hidden`          |                                                                |
//! | `W2`  | `output * hidden` | unit-major: hidden unit `u`'s weights to every output are `params[o + u*output..o + (u+1)*output]` |
//! | `b2`  | `output`          |                                                                |
//!
//! (`o = input*hidden + hidden` is where `W2` starts.)
//!
//! The forward pass is `pre = W1 x + b1`, `act = max(pre, 0)`,
//! `out = W2 act + b2`. The ReLU derivative at exactly `pre == 0` is taken as 0.
//!
//! # Incremental first layer
//!
//! The input of a robot's Q-network is `[s_t ; onehot(dest)]` of length `2n`,
//! where `s_t = onehot(p_t) + beta * s_{t-1}` is a discounted encoding of the
//! position history. Because the first layer is linear and `W1` is stored
//! column-major, the projection of the history part obeys the recursion
//!
//! ```text
//! z_t = W1_s s_t = beta * z_{t-1} + input_column(p_t)        (O(hidden) per step)
//! ```
//!
//! and for each candidate action the projection of the whole input is
//! `z_t + input_column(n + dest)`. [`Mlp::forward_from_projection`] finishes
//! the pass from such a projection ([`Mlp::forward_from_projection_plus`] adds
//! the destination column on the fly, without a temporary), so one Q value
//! costs `O(hidden)` per output instead of `O(n * hidden)`. The gradient of
//! such a pass is obtained with [`Mlp::backward_sparse`] from the nonzero
//! input entries (`s_t`'s visited nodes and `n + dest`).
//!
//! ```
//! use rand_chacha::ChaCha8Rng;
//! use rand_core::SeedableRng;
//! use rmures::nn::Mlp;
//!
//! let n = 4; // graph nodes
//! let beta = 0.5;
//! let mut rng = ChaCha8Rng::seed_from_u64(7);
//! let net = Mlp::new(2 * n, 8, 1, &mut rng);
//! let mut cache = net.new_cache();
//!
//! // Robot visited nodes 0, 2, 1 (in that order); the recursion keeps z = W1_s s.
//! let mut s = vec![0.0; n];
//! let mut z = vec![0.0; net.hidden()];
//! for &p in &[0usize, 2, 1] {
//!     for v in s.iter_mut() {
//!         *v *= beta;
//!     }
//!     s[p] += 1.0;
//!     for (zi, &w) in z.iter_mut().zip(net.input_column(p)) {
//!         *zi = beta * *zi + w;
//!     }
//! }
//!
//! // Q value of the action moving to node 3, both ways.
//! let dest = 3;
//! let mut za = z.clone();
//! for (zi, &w) in za.iter_mut().zip(net.input_column(n + dest)) {
//!     *zi += w;
//! }
//! let q_fast = net.forward_from_projection(&za, &mut cache)[0];
//!
//! let mut x = s.clone();
//! x.extend((0..n).map(|j| if j == dest { 1.0 } else { 0.0 }));
//! let q_dense = net.forward(&x, &mut cache)[0];
//! assert!((q_fast - q_dense).abs() <= 1e-12 * (1.0 + q_dense.abs()));
//! ```

use rand_core::Rng;

/// Hidden units processed at once by the backward pass (stack scratch size).
const CHUNK: usize = 64;

/// A two-layer perceptron `input -> hidden (ReLU) -> output` whose
/// parameters are stored in one flat vector (layout in the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    input: usize,
    hidden: usize,
    output: usize,
    params: Vec<f64>,
}

/// Intermediate values of one forward pass, needed by the backward pass.
///
/// Create one with [`Mlp::new_cache`] and reuse it across passes to avoid
/// allocation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MlpCache {
    pre: Vec<f64>,
    act: Vec<f64>,
    out: Vec<f64>,
}

impl MlpCache {
    /// A zeroed cache for a network with `hidden` hidden units and `output` outputs.
    pub fn new(hidden: usize, output: usize) -> Self {
        Self {
            pre: vec![0.0; hidden],
            act: vec![0.0; hidden],
            out: vec![0.0; output],
        }
    }

    /// Hidden pre-activations `W1 x + b1` of the last forward pass.
    pub fn pre_activation(&self) -> &[f64] {
        &self.pre
    }

    /// Hidden activations `max(pre, 0)` of the last forward pass.
    pub fn activation(&self) -> &[f64] {
        &self.act
    }

    /// Outputs of the last forward pass.
    pub fn out(&self) -> &[f64] {
        &self.out
    }

    /// Resize the buffers if they do not match the network's shape.
    fn fit(&mut self, hidden: usize, output: usize) {
        if self.pre.len() != hidden {
            self.pre.resize(hidden, 0.0);
            self.act.resize(hidden, 0.0);
        }
        if self.out.len() != output {
            self.out.resize(output, 0.0);
        }
    }
}

/// Uniform sample in `[-limit, limit)` from 53 random bits.
fn uniform_sym<R: Rng + ?Sized>(rng: &mut R, limit: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    (2.0 * u - 1.0) * limit
}

/// Glorot/Xavier uniform limit `sqrt(6 / (fan_in + fan_out))` (0 if both are 0).
fn glorot_limit(fan_in: usize, fan_out: usize) -> f64 {
    let fan = fan_in + fan_out;
    if fan == 0 {
        0.0
    } else {
        (6.0 / fan as f64).sqrt()
    }
}

impl Mlp {
    /// Seeded initialisation: `W1` uniform in `±sqrt(6/(input+hidden))`
    /// (Glorot), `W2` uniform in `±sqrt(6/(hidden+output))`, biases 0.
    ///
    /// Weights are drawn in storage order (`W1` then `W2`), one `next_u64`
    /// each, so the same RNG state always gives the same network.
    pub fn new<R: Rng + ?Sized>(input: usize, hidden: usize, output: usize, rng: &mut R) -> Self {
        let mut net = Self::zeros(input, hidden, output);
        let (w1_end, b1_end, w2_end) = net.offsets();
        let l1 = glorot_limit(input, hidden);
        for w in &mut net.params[..w1_end] {
            *w = uniform_sym(rng, l1);
        }
        let l2 = glorot_limit(hidden, output);
        for w in &mut net.params[b1_end..w2_end] {
            *w = uniform_sym(rng, l2);
        }
        net
    }

    /// A network with every parameter equal to 0.
    pub fn zeros(input: usize, hidden: usize, output: usize) -> Self {
        let len = input * hidden + hidden + output * hidden + output;
        Self {
            input,
            hidden,
            output,
            params: vec![0.0; len],
        }
    }

    /// Input dimension.
    pub fn input(&self) -> usize {
        self.input
    }

    /// Number of hidden units.
    pub fn hidden(&self) -> usize {
        self.hidden
    }

    /// Output dimension.
    pub fn output(&self) -> usize {
        self.output
    }

    /// All parameters, flat (layout in the [module docs](self)).
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// All parameters, flat and mutable (layout in the [module docs](self)).
    pub fn params_mut(&mut self) -> &mut [f64] {
        &mut self.params
    }

    /// Total number of parameters (length of [`Mlp::params`] and of gradients).
    pub fn num_params(&self) -> usize {
        self.params.len()
    }

    /// A cache sized for this network.
    pub fn new_cache(&self) -> MlpCache {
        MlpCache::new(self.hidden, self.output)
    }

    /// Ends of the `W1`, `b1` and `W2` blocks in the flat parameter vector.
    fn offsets(&self) -> (usize, usize, usize) {
        let w1_end = self.input * self.hidden;
        let b1_end = w1_end + self.hidden;
        let w2_end = b1_end + self.output * self.hidden;
        (w1_end, b1_end, w2_end)
    }

    /// Column `j` of `W1` (length `hidden`): the first-layer contribution of
    /// a unit value in input `j`.
    ///
    /// # Panics
    ///
    /// If `j >= self.input()`.
    pub fn input_column(&self, j: usize) -> &[f64] {
        assert!(j < self.input, "input column {j} out of range");
        &self.params[j * self.hidden..(j + 1) * self.hidden]
    }

    /// Dense first-layer product `z = W1 x` (without `b1`) written into `z`
    /// (length `hidden`). Zero entries of `x` are skipped.
    pub fn project(&self, x: &[f64], z: &mut [f64]) {
        debug_assert_eq!(x.len(), self.input, "input length");
        debug_assert_eq!(z.len(), self.hidden, "projection length");
        z.iter_mut().for_each(|v| *v = 0.0);
        for (j, &v) in x.iter().enumerate().take(self.input) {
            if v != 0.0 {
                for (zi, &w) in z.iter_mut().zip(self.input_column(j)) {
                    *zi += v * w;
                }
            }
        }
    }

    /// Sparse first-layer product `z = W1 x` (without `b1`) written into `z`
    /// (length `hidden`), for the input whose nonzero entries are
    /// `x_nonzeros: &[(index, value)]`.
    pub fn project_sparse(&self, x_nonzeros: &[(usize, f64)], z: &mut [f64]) {
        debug_assert_eq!(z.len(), self.hidden, "projection length");
        z.iter_mut().for_each(|v| *v = 0.0);
        for &(j, v) in x_nonzeros {
            for (zi, &w) in z.iter_mut().zip(self.input_column(j)) {
                *zi += v * w;
            }
        }
    }

    /// Dense forward pass on `x` (length `input`); returns the outputs
    /// (length `output`), which are also kept in `cache`.
    pub fn forward<'c>(&self, x: &[f64], cache: &'c mut MlpCache) -> &'c [f64] {
        cache.fit(self.hidden, self.output);
        self.project(x, &mut cache.pre);
        self.finish(cache)
    }

    /// Forward pass from a precomputed first-layer product `z = W1 x`
    /// (length `hidden`, WITHOUT `b1`): adds `b1`, applies ReLU and the second
    /// layer. Returns the outputs, which are also kept in `cache`.
    ///
    /// See the [module docs](self) for the incremental use this enables.
    pub fn forward_from_projection<'c>(&self, z: &[f64], cache: &'c mut MlpCache) -> &'c [f64] {
        debug_assert_eq!(z.len(), self.hidden, "projection length");
        cache.fit(self.hidden, self.output);
        for (p, &zi) in cache.pre.iter_mut().zip(z) {
            *p = zi;
        }
        self.finish(cache)
    }

    /// [`Mlp::forward_from_projection`] of `z + input_column(j)`, without
    /// building that sum: the Q value of the action whose one-hot input is
    /// `j` (e.g. `n + dest`) from the history projection `z`.
    ///
    /// # Panics
    ///
    /// If `j >= self.input()`.
    pub fn forward_from_projection_plus<'c>(
        &self,
        z: &[f64],
        j: usize,
        cache: &'c mut MlpCache,
    ) -> &'c [f64] {
        debug_assert_eq!(z.len(), self.hidden, "projection length");
        cache.fit(self.hidden, self.output);
        let col = self.input_column(j);
        for ((p, &zi), &w) in cache.pre.iter_mut().zip(z).zip(col) {
            *p = zi + w;
        }
        self.finish(cache)
    }

    /// The single output (`output == 1`) of the pass from the projection
    /// `z + input_column(j)`, without a cache: the hot path of a learner
    /// scoring candidate moves. With `pre_out`, the hidden pre-activations
    /// are appended to it (for [`Mlp::backward_scalar_from_pre`]).
    ///
    /// Same value as [`Mlp::forward_from_projection_plus`] to rounding; the
    /// sum runs `b2 + sum_u w2_u act_u` over the active units in order.
    #[inline(always)]
    pub fn scalar_from_projection_plus(
        &self,
        z: &[f64],
        j: usize,
        pre_out: Option<&mut Vec<f64>>,
    ) -> f64 {
        self.scalar_columns::<1>(z, &[j], pre_out)[0]
    }

    /// [`Mlp::scalar_from_projection_plus`] for every input column of `js`,
    /// handed to `f` in that order. Up to four columns are computed side by
    /// side, each with its own accumulator summed in the same order as the
    /// one-column pass, so every value is bit for bit that pass's; the
    /// independent sums just overlap in the CPU.
    #[inline]
    pub fn scalar_from_projection_plus_each(
        &self,
        z: &[f64],
        js: &[usize],
        mut pre_out: Option<&mut Vec<f64>>,
        mut f: impl FnMut(f64),
    ) {
        let mut out = [0.0; 16];
        for chunk in js.chunks(16) {
            let out = &mut out[..chunk.len()];
            scalar_columns_into(self, z, chunk, pre_out.as_deref_mut(), out);
            out.iter().for_each(|&v| f(v));
        }
    }

    /// `K` columns of [`Mlp::scalar_from_projection_plus_each`] side by side
    /// (`K = 1`: [`Mlp::scalar_from_projection_plus`]).
    #[inline(always)]
    fn scalar_columns<const K: usize>(
        &self,
        z: &[f64],
        js: &[usize],
        pre_out: Option<&mut Vec<f64>>,
    ) -> [f64; K] {
        debug_assert_eq!(self.output, 1, "a scalar network");
        let h = self.hidden;
        let (w1_end, b1_end, w2_end) = self.offsets();
        let cols: [&[f64]; K] = std::array::from_fn(|m| &self.input_column(js[m])[..h]);
        let b1 = &self.params[w1_end..b1_end][..h];
        let w2 = &self.params[b1_end..w2_end][..h];
        let z = &z[..h];
        let mut acc = [self.params[w2_end]; K];
        match pre_out {
            None => {
                for u in 0..h {
                    let (zu, bu, vu) = (z[u], b1[u], w2[u]);
                    for m in 0..K {
                        let a = zu + cols[m][u] + bu;
                        acc[m] += relu_term(a, vu);
                    }
                }
            }
            Some(pre) => {
                let base = pre.len();
                pre.resize(base + K * h, 0.0);
                let pre = &mut pre[base..];
                for u in 0..h {
                    let (zu, bu, vu) = (z[u], b1[u], w2[u]);
                    for m in 0..K {
                        let a = zu + cols[m][u] + bu;
                        pre[m * h + u] = a;
                        acc[m] += relu_term(a, vu);
                    }
                }
            }
        }
        acc
    }

    /// Backward pass of a scalar network (`output == 1`) from the stored
    /// pre-activations `pre` of one pass: adds `go * d out / d(b2, W2, b1)`
    /// into `grad` and writes `d out / d pre * go` into `dpre` (the gradient
    /// at the first-layer projection, 0 at inactive units), so the caller
    /// can send it to the input columns ([`Mlp::add_to_input_column`]).
    #[inline(always)]
    pub fn backward_scalar_from_pre(
        &self,
        pre: &[f64],
        go: f64,
        grad: &mut [f64],
        dpre: &mut [f64],
    ) {
        debug_assert_eq!(self.output, 1, "a scalar network");
        let h = self.hidden;
        let (w1_end, b1_end, w2_end) = self.offsets();
        let w2 = &self.params[b1_end..w2_end];
        grad[w2_end] += go;
        let (g_b1, g_w2) = grad[w1_end..w2_end].split_at_mut(h);
        scalar_backward(&pre[..h], go, w2, g_w2, g_b1, &mut dpre[..h]);
    }

    /// Every output of the pass from the projection `z + input_column(j)`
    /// into `out` (length `output`), without a cache: a categorical head's
    /// logits for one candidate move. The hidden pre-activations are written
    /// into `pre` (length `hidden`, for [`Mlp::backward_from_pre`]) and the
    /// activations into `act` (scratch, length `hidden`).
    ///
    /// Each output is `b2_k + sum_u w2_{u,k} act_u` over the active units in
    /// order ([`second_layer`]).
    pub fn outputs_from_projection_plus(
        &self,
        z: &[f64],
        j: usize,
        pre: &mut [f64],
        act: &mut [f64],
        out: &mut [f64],
    ) {
        self.hidden_from_projection_plus(z, j, pre, act);
        let (w2, b2) = self.second_layer_params();
        second_layer(w2, b2, &act[..self.hidden], &mut out[..self.output]);
    }

    /// The hidden layer of [`Mlp::outputs_from_projection_plus`]:
    /// pre-activations `z + W1[:, j] + b1` into `pre`, their ReLU into `act`.
    pub fn hidden_from_projection_plus(
        &self,
        z: &[f64],
        j: usize,
        pre: &mut [f64],
        act: &mut [f64],
    ) {
        let h = self.hidden;
        let (w1_end, b1_end, _) = self.offsets();
        let w1 = self.input_column(j);
        let b1 = &self.params[w1_end..b1_end];
        let (z, w1, b1, pre, act) = (&z[..h], &w1[..h], &b1[..h], &mut pre[..h], &mut act[..h]);
        for u in 0..h {
            let a = z[u] + w1[u] + b1[u];
            pre[u] = a;
            act[u] = a.max(0.0);
        }
    }

    /// The second layer's weights `W2` (unit-major: row `u` holds unit
    /// `u`'s `output` weights) and biases `b2`.
    pub fn second_layer_params(&self) -> (&[f64], &[f64]) {
        let (_, b1_end, w2_end) = self.offsets();
        (&self.params[b1_end..w2_end], &self.params[w2_end..])
    }

    /// Backward pass of any network from the stored pre-activations `pre` of
    /// one pass: adds `sum_k go[k] d out_k / d(b2, W2, b1)` into `grad` and
    /// writes the gradient at the first-layer projection into `dpre` (0 at
    /// inactive units), for the caller to send to the input columns
    /// ([`Mlp::add_to_input_column`]).
    pub fn backward_from_pre(&self, pre: &[f64], go: &[f64], grad: &mut [f64], dpre: &mut [f64]) {
        let h = self.hidden;
        let (w1_end, b1_end, w2_end) = self.offsets();
        let dpre = &mut dpre[..h];
        dpre.iter_mut().for_each(|d| *d = 0.0);
        let o = self.output;
        for (gb, &g) in grad[w2_end..w2_end + o].iter_mut().zip(go) {
            *gb += g;
        }
        second_layer_backward(
            &self.params[b1_end..w2_end],
            &pre[..h],
            &go[..o],
            &mut grad[b1_end..w2_end],
            dpre,
        );
        for (gb, &d) in grad[w1_end..b1_end].iter_mut().zip(dpre.iter()) {
            *gb += d;
        }
    }

    /// Adds `v` (length `hidden`) to the gradient of input column `j` of
    /// `W1` in `grad` (the column a unit input `j` multiplies).
    #[inline]
    pub fn add_to_input_column(&self, grad: &mut [f64], j: usize, v: &[f64]) {
        let h = self.hidden;
        for (g, &x) in grad[j * h..(j + 1) * h].iter_mut().zip(v) {
            *g += x;
        }
    }

    /// Second half of the forward pass: `cache.pre` holds `W1 x` on entry.
    fn finish<'c>(&self, cache: &'c mut MlpCache) -> &'c [f64] {
        let (w1_end, b1_end, w2_end) = self.offsets();
        let b1 = &self.params[w1_end..b1_end];
        for ((p, a), &b) in cache.pre.iter_mut().zip(cache.act.iter_mut()).zip(b1) {
            *p += b;
            *a = p.max(0.0);
        }
        let w2 = &self.params[b1_end..w2_end];
        let b2 = &self.params[w2_end..];
        if self.output == 1 {
            // a scalar network's sum, in the order its results were made with
            cache.out[0] = b2[0] + w2.iter().zip(&cache.act).map(|(w, a)| w * a).sum::<f64>();
        } else {
            second_layer(w2, b2, &cache.act, &mut cache.out);
        }
        &cache.out
    }

    /// Accumulate (`+=`) into `grad` (length `num_params`) the gradient of
    /// `sum_k grad_out[k] * out_k` with respect to all parameters, for the
    /// input whose nonzero entries are `x_nonzeros: &[(index, value)]`, using
    /// the `cache` of that input's forward pass.
    ///
    /// Only the `W1` columns of the listed inputs are touched, so the cost is
    /// `O((nonzeros + output) * hidden)`. Indices must be `< input` and may
    /// repeat (contributions add); zero values may be listed.
    pub fn backward_sparse(
        &self,
        x_nonzeros: &[(usize, f64)],
        cache: &MlpCache,
        grad_out: &[f64],
        grad: &mut [f64],
    ) {
        self.backward_impl(x_nonzeros.iter().copied(), cache, grad_out, grad);
    }

    /// Accumulate (`+=`) into `grad` (length `num_params`) the gradient of
    /// `sum_k grad_out[k] * out_k` with respect to all parameters, for the
    /// dense input `x`, using the `cache` of that input's forward pass.
    ///
    /// Zero entries of `x` are skipped, so this gives the same result as
    /// [`Mlp::backward_sparse`] on the nonzero entries.
    pub fn backward(&self, x: &[f64], cache: &MlpCache, grad_out: &[f64], grad: &mut [f64]) {
        debug_assert_eq!(x.len(), self.input, "input length");
        let nz = x
            .iter()
            .copied()
            .enumerate()
            .take(self.input)
            .filter(|&(_, v)| v != 0.0);
        self.backward_impl(nz, cache, grad_out, grad);
    }

    fn backward_impl<I>(&self, x_nonzeros: I, cache: &MlpCache, grad_out: &[f64], grad: &mut [f64])
    where
        I: Iterator<Item = (usize, f64)> + Clone,
    {
        debug_assert_eq!(grad.len(), self.num_params(), "gradient length");
        debug_assert_eq!(grad_out.len(), self.output, "grad_out length");
        debug_assert_eq!(cache.pre.len(), self.hidden, "cache hidden size");
        debug_assert_eq!(cache.out.len(), self.output, "cache output size");
        let h = self.hidden;
        let (w1_end, b1_end, w2_end) = self.offsets();
        let (g_w1, rest) = grad.split_at_mut(w1_end);
        let (g_b1, rest) = rest.split_at_mut(h);
        let (g_w2, g_b2) = rest.split_at_mut(w2_end - b1_end);
        let w2 = &self.params[b1_end..w2_end];

        // Output layer: d/dW2[u][k] = go_k * act_u, d/db2[k] = go_k.
        let o = self.output;
        for (gb, &go) in g_b2.iter_mut().zip(grad_out) {
            *gb += go;
        }
        for (u, &a) in cache.act.iter().enumerate() {
            if a != 0.0 {
                for (g, &go) in g_w2[u * o..(u + 1) * o].iter_mut().zip(grad_out) {
                    *g += go * a;
                }
            }
        }

        // Hidden layer, CHUNK units at a time so the W1 updates are contiguous
        // column pieces without heap scratch.
        let mut delta = [0.0f64; CHUNK];
        let mut h0 = 0;
        while h0 < h {
            let len = CHUNK.min(h - h0);
            let d = &mut delta[..len];
            for (i, di) in d.iter_mut().enumerate() {
                let u = h0 + i;
                *di = if cache.pre[u] > 0.0 {
                    grad_out
                        .iter()
                        .enumerate()
                        .map(|(k, &go)| go * w2[u * o + k])
                        .sum()
                } else {
                    0.0
                };
            }
            for (g, &di) in g_b1[h0..h0 + len].iter_mut().zip(d.iter()) {
                *g += di;
            }
            for (j, v) in x_nonzeros.clone() {
                let start = j * h + h0;
                for (g, &di) in g_w1[start..start + len].iter_mut().zip(d.iter()) {
                    *g += v * di;
                }
            }
            h0 += len;
        }
    }
}

/// `a * w` for an active unit (`a > 0`), else 0: a select the compiler
/// turns into a mask, not a branch (ReLU patterns defeat branch
/// prediction). Adding this 0 to a sum leaves its bits unchanged (the sums
/// here start at +0 or a bias and so are never -0), so the sums equal those
/// that skip inactive units.
#[inline(always)]
fn relu_term(a: f64, w: f64) -> f64 {
    if a > 0.0 {
        a * w
    } else {
        0.0
    }
}

super::simd::avx2_dispatch!(
    /// The element-wise loops of [`Mlp::backward_scalar_from_pre`] over the
    /// hidden units: `dW2_u += relu(pre_u) go`, `dpre_u = go w2_u` at
    /// active units (0 elsewhere) and `db1_u += dpre_u`, one addition per
    /// entry, as branch-free selects that the AVX2 copy runs four units
    /// at a time (the same bits: nothing is summed across units).
    fn scalar_backward / scalar_backward_body(
        pre: &[f64],
        go: f64,
        w2: &[f64],
        g_w2: &mut [f64],
        g_b1: &mut [f64],
        dpre: &mut [f64],
    ) {
        let units = pre.iter().zip(w2).zip(g_w2.iter_mut()).zip(g_b1.iter_mut());
        for ((((&a, &w), gw), gb), d) in units.zip(dpre.iter_mut()) {
            *gw += relu_term(a, go);
            let x = if a > 0.0 { go * w } else { 0.0 };
            *d = x;
            *gb += x;
        }
    }
);

super::simd::avx2_dispatch!(
    /// The body of [`Mlp::scalar_from_projection_plus_each`]: the values of
    /// the columns `js` into `out`, up to four side by side. Compiled for
    /// AVX2 the four accumulators share one register; each lane performs
    /// the one-column pass's operations in its order, so the bits are the
    /// same.
    fn scalar_columns_into / scalar_columns_into_portable(
        net: &Mlp,
        z: &[f64],
        js: &[usize],
        pre_out: Option<&mut Vec<f64>>,
        out: &mut [f64],
    ) {
        let mut pre_out = pre_out;
        let mut done = 0;
        while done < js.len() {
            let k = (js.len() - done).min(4);
            let rest = &js[done..];
            let pre = pre_out.as_deref_mut();
            let o = &mut out[done..done + k];
            match k {
                4 => o.copy_from_slice(&net.scalar_columns::<4>(z, &rest[..4], pre)),
                3 => o.copy_from_slice(&net.scalar_columns::<3>(z, &rest[..3], pre)),
                2 => o.copy_from_slice(&net.scalar_columns::<2>(z, &rest[..2], pre)),
                _ => o.copy_from_slice(&net.scalar_columns::<1>(z, &rest[..1], pre)),
            }
            done += k;
        }
    }
);

/// The indices of the active units (`act_u > 0`) of `chunk` (at most
/// [`UNIT_BLOCK`] units), in order, written into `idx` without a branch per
/// unit: ReLU patterns defeat branch prediction, and the loops over the
/// active units then run branch-free.
#[inline(always)]
pub(crate) fn active_units<'i>(chunk: &[f64], idx: &'i mut [u16; UNIT_BLOCK]) -> &'i [u16] {
    debug_assert!(chunk.len() <= UNIT_BLOCK);
    let mut m = 0;
    for (u, &a) in chunk.iter().enumerate() {
        idx[m] = u as u16;
        m += usize::from(a > 0.0);
    }
    &idx[..m]
}

/// Units per block of [`active_units`] (a stack buffer; larger layers run
/// block after block).
pub(crate) const UNIT_BLOCK: usize = 256;
// the indices are `u16`
const _: () = assert!(UNIT_BLOCK <= 1 << 16);

/// The paper's atom count (`pd_fac`, `drl_searcher`), whose second layer
/// has its own loop ([`second_layer_fixed`]).
const PAPER_ATOMS: usize = 51;

/// [`second_layer`] for `O` outputs known at compile time: the `O` sums
/// are a local array, which the AVX2 copy keeps in registers across the
/// units (51 sums in 13 of its 16) instead of loading and storing them for
/// every unit.
#[inline(always)]
fn second_layer_fixed<const O: usize>(w2: &[f64], b2: &[f64], act: &[f64], out: &mut [f64]) {
    let mut acc: [f64; O] = b2[..O].try_into().expect("O biases");
    let mut idx = [0; UNIT_BLOCK];
    for (at, chunk) in (0..).step_by(UNIT_BLOCK).zip(act.chunks(UNIT_BLOCK)) {
        for &u in active_units(chunk, &mut idx) {
            let u = at + usize::from(u);
            let a = act[u];
            let row: &[f64; O] = w2[u * O..(u + 1) * O].try_into().expect("a row of O");
            for (x, &w) in acc.iter_mut().zip(row) {
                *x += a * w;
            }
        }
    }
    out[..O].copy_from_slice(&acc);
}

super::simd::avx2_dispatch!(
    /// `out = b2 + W2 act` for the unit-major `W2` (one row of `out.len()`
    /// weights per hidden unit), adding the rows of the active units
    /// (`act_u > 0`) in unit order: contiguous, vectorisable, and the same
    /// sum on every machine. The active units are listed first
    /// ([`active_units`]), so the adding runs without a branch per unit;
    /// each sum receives the same additions in the same order as a loop
    /// over the units that skips the inactive ones.
    pub(crate) fn second_layer / second_layer_body(
        w2: &[f64],
        b2: &[f64],
        act: &[f64],
        out: &mut [f64],
    ) {
        let o = out.len();
        if o == PAPER_ATOMS {
            return second_layer_fixed::<PAPER_ATOMS>(w2, b2, act, out);
        }
        out.copy_from_slice(&b2[..o]);
        let mut idx = [0; UNIT_BLOCK];
        for (at, chunk) in (0..).step_by(UNIT_BLOCK).zip(act.chunks(UNIT_BLOCK)) {
            for &u in active_units(chunk, &mut idx) {
                let u = at + usize::from(u);
                let a = act[u];
                for (x, &w) in out.iter_mut().zip(&w2[u * o..(u + 1) * o]) {
                    *x += a * w;
                }
            }
        }
    }
);

super::simd::avx2_dispatch!(
    /// The backward pass of [`second_layer`] from the pre-activations `pre`
    /// and the output gradient `go`: `dW2 += go act^T` into `gw2` and
    /// `dpre_u = sum_k go_k W2[u, k]` (in output order) for every active
    /// unit (`dpre` is zero elsewhere on entry). The active units are
    /// listed first and their sums run four units side by side: each is
    /// still one chain in output order (the same bits), but the CPU
    /// overlaps four chains instead of waiting on one.
    fn second_layer_backward / second_layer_backward_body(
        w2: &[f64],
        pre: &[f64],
        go: &[f64],
        gw2: &mut [f64],
        dpre: &mut [f64],
    ) {
        let o = go.len();
        let mut idx = [0; UNIT_BLOCK];
        for (at, chunk) in (0..).step_by(UNIT_BLOCK).zip(pre.chunks(UNIT_BLOCK)) {
            let units = active_units(chunk, &mut idx);
            for &u in units {
                let u = at + usize::from(u);
                let a = pre[u];
                for (gw, &g) in gw2[u * o..(u + 1) * o].iter_mut().zip(go) {
                    *gw += g * a;
                }
            }
            let mut quads = units.chunks_exact(4);
            for q in quads.by_ref() {
                let u: [usize; 4] = std::array::from_fn(|i| at + usize::from(q[i]));
                let rows: [&[f64]; 4] = u.map(|u| &w2[u * o..(u + 1) * o]);
                let mut d = [0.0; 4];
                for (k, &g) in go.iter().enumerate() {
                    for i in 0..4 {
                        d[i] += g * rows[i][k];
                    }
                }
                for i in 0..4 {
                    dpre[u[i]] = d[i];
                }
            }
            for &u in quads.remainder() {
                let u = at + usize::from(u);
                let mut d = 0.0;
                for (&w, &g) in w2[u * o..(u + 1) * o].iter().zip(go) {
                    d += g * w;
                }
                dpre[u] = d;
            }
        }
    }
);

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    /// Discounted encoding `s_t = onehot(p_t) + beta s_{t-1}` of `path`,
    /// followed by `onehot(dest)`.
    fn encode(n: usize, path: &[usize], beta: f64, dest: usize) -> Vec<f64> {
        let mut x = vec![0.0; 2 * n];
        for &p in path {
            x[..n].iter_mut().for_each(|v| *v *= beta);
            x[p] += 1.0;
        }
        x[n + dest] = 1.0;
        x
    }

    fn nonzeros(x: &[f64]) -> Vec<(usize, f64)> {
        x.iter()
            .copied()
            .enumerate()
            .filter(|&(_, v)| v != 0.0)
            .collect()
    }

    /// Network with every parameter uniform in [-1, 1].
    fn random_net(input: usize, hidden: usize, output: usize, seed: u64) -> Mlp {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut net = Mlp::zeros(input, hidden, output);
        for p in net.params_mut() {
            *p = uniform_sym(&mut rng, 1.0);
        }
        net
    }

    /// The scalar pass as first written: inactive units skipped by a branch.
    #[allow(clippy::needless_range_loop)]
    fn scalar_skipping(net: &Mlp, z: &[f64], j: usize) -> (f64, Vec<f64>) {
        let h = net.hidden;
        let (w1_end, b1_end, w2_end) = net.offsets();
        let mut acc = net.params[w2_end];
        let mut pre = Vec::new();
        for u in 0..h {
            let a = z[u] + net.input_column(j)[u] + net.params[w1_end + u];
            pre.push(a);
            if a > 0.0 {
                acc += a * net.params[b1_end + u];
            }
        }
        (acc, pre)
    }

    proptest! {
        /// The scalar pass over several columns side by side gives, bit for
        /// bit, the one-column pass's values and pre-activations, and both
        /// the sums that skip inactive units (also with a zero bias, as
        /// fresh networks have).
        #[test]
        fn many_columns_pass_is_bit_identical_to_one_column_passes(
            n in 1usize..12,
            hidden in 1usize..70,
            picks in proptest::collection::vec(0usize..1000, 1..12),
            zero_bias in any::<bool>(),
            seed in any::<u64>(),
        ) {
            let mut net = random_net(2 * n, hidden, 1, seed);
            if zero_bias {
                let (_, _, w2_end) = net.offsets();
                net.params_mut()[w2_end] = 0.0;
            }
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 1);
            let z: Vec<f64> = (0..hidden).map(|_| uniform_sym(&mut rng, 1.0)).collect();
            let js: Vec<usize> = picks.iter().map(|&p| n + p % n).collect();
            let (mut many, mut many_pre) = (Vec::new(), Vec::new());
            net.scalar_from_projection_plus_each(&z, &js, Some(&mut many_pre), |v| many.push(v));
            let mut plain = Vec::new();
            net.scalar_from_projection_plus_each(&z, &js, None, |v| plain.push(v));
            // the portable copy of the (AVX2-dispatched) loop
            let (mut portable, mut portable_pre) = (vec![0.0; js.len()], Vec::new());
            scalar_columns_into_portable(&net, &z, &js, Some(&mut portable_pre), &mut portable);
            let (mut one, mut one_pre, mut skip, mut skip_pre) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for &j in &js {
                one.push(net.scalar_from_projection_plus(&z, j, Some(&mut one_pre)));
                let (v, p) = scalar_skipping(&net, &z, j);
                skip.push(v);
                skip_pre.extend(p);
            }
            prop_assert_eq!(bits(&many), bits(&one));
            prop_assert_eq!(bits(&plain), bits(&one));
            prop_assert_eq!(bits(&many), bits(&skip));
            prop_assert_eq!(bits(&many_pre), bits(&one_pre));
            prop_assert_eq!(bits(&many_pre), bits(&skip_pre));
            prop_assert_eq!(bits(&portable), bits(&many));
            prop_assert_eq!(bits(&portable_pre), bits(&many_pre));
        }
    }

    /// The bit patterns of `x`, to compare floating-point results exactly.
    pub(crate) fn bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// `len` numbers uniform in `[-1, 1)`.
    fn symmetric(rng: &mut ChaCha8Rng, len: usize) -> Vec<f64> {
        (0..len)
            .map(|_| crate::rng::unit_f64(rng) * 2.0 - 1.0)
            .collect()
    }

    /// The second layer as a plain loop over the units that skips the
    /// inactive ones: the sums [`second_layer`] must reproduce bit for bit.
    fn second_layer_reference(w2: &[f64], b2: &[f64], act: &[f64], out: &mut [f64]) {
        let o = out.len();
        out.copy_from_slice(&b2[..o]);
        for (u, &a) in act.iter().enumerate() {
            if a > 0.0 {
                for (x, &w) in out.iter_mut().zip(&w2[u * o..(u + 1) * o]) {
                    *x += a * w;
                }
            }
        }
    }

    /// [`second_layer_backward`] as a plain loop, unit after unit.
    fn second_layer_backward_reference(
        w2: &[f64],
        pre: &[f64],
        go: &[f64],
        gw2: &mut [f64],
        dpre: &mut [f64],
    ) {
        let o = go.len();
        for (u, &a) in pre.iter().enumerate() {
            if a > 0.0 {
                let at = u * o;
                let mut d = 0.0;
                for ((gw, &w), &g) in gw2[at..at + o].iter_mut().zip(&w2[at..at + o]).zip(go) {
                    *gw += g * a;
                    d += g * w;
                }
                dpre[u] = d;
            }
        }
    }

    proptest! {
        /// A scalar network's backward pass from its pre-activations (its
        /// AVX2 loops) gives the bits of the plain loops over the units.
        #[test]
        fn scalar_backward_is_bit_identical_to_the_plain_loops(
            hidden in 1usize..70,
            seed in any::<u64>(),
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let net = Mlp::new(6, hidden, 1, &mut rng);
            let mut v = |len: usize| symmetric(&mut rng, len);
            let (pre, go, g0, d0) = (v(hidden), v(1)[0], v(net.num_params()), v(hidden));
            let (w1_end, b1_end, w2_end) = net.offsets();
            let w2 = &net.params()[b1_end..w2_end];
            let (mut gw, mut dw) = (g0.clone(), d0.clone());
            gw[w2_end] += go;
            for u in 0..hidden {
                gw[b1_end + u] += if pre[u] > 0.0 { pre[u] * go } else { 0.0 };
                dw[u] = if pre[u] > 0.0 { go * w2[u] } else { 0.0 };
            }
            for (g, &d) in gw[w1_end..b1_end].iter_mut().zip(dw.iter()) {
                *g += d;
            }
            let (mut g, mut d) = (g0, d0);
            net.backward_scalar_from_pre(&pre, go, &mut g, &mut d);
            prop_assert_eq!(bits(&g), bits(&gw));
            prop_assert_eq!(bits(&d), bits(&dw));
        }
    }

    proptest! {
        /// The second layer's loops (the AVX2 copy, the portable one, and
        /// the register-held sums of the paper's 51 atoms) give the bits of
        /// a plain loop over the active units, for hidden sizes beyond one
        /// block of units too.
        #[test]
        fn second_layer_loops_are_bit_identical_to_the_plain_loop(
            hidden in prop_oneof![1usize..70, 250usize..600, Just(256), Just(257), Just(512)],
            output in prop_oneof![1usize..60, Just(PAPER_ATOMS)],
            seed in any::<u64>(),
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut v = |len: usize| symmetric(&mut rng, len);
            let (w2, b2, act, go) = (v(hidden * output), v(output), v(hidden), v(output));
            let mut want = vec![0.0; output];
            second_layer_reference(&w2, &b2, &act, &mut want);
            for f in [second_layer, second_layer_body] {
                let mut got = vec![0.0; output];
                f(&w2, &b2, &act, &mut got);
                prop_assert_eq!(bits(&got), bits(&want));
            }
            // `dpre` starts non-zero, so writing its inactive units fails too
            let (g0, d0) = (v(hidden * output), v(hidden));
            let (mut gw, mut dw) = (g0.clone(), d0.clone());
            second_layer_backward_reference(&w2, &act, &go, &mut gw, &mut dw);
            for f in [second_layer_backward, second_layer_backward_body] {
                let (mut g, mut d) = (g0.clone(), d0.clone());
                f(&w2, &act, &go, &mut g, &mut d);
                prop_assert_eq!(bits(&g), bits(&gw));
                prop_assert_eq!(bits(&d), bits(&dw));
            }
        }
    }

    proptest! {
        /// The cache-free multi-output pass equals the dense pass (to
        /// rounding), and its backward from the stored pre-activations,
        /// with the projection gradient sent to the input columns, equals
        /// the dense backward pass.
        #[test]
        fn multi_output_pass_from_projection_matches_the_dense_pass(
            n in 1usize..6,
            hidden in 1usize..11,
            output in 1usize..9,
            path in proptest::collection::vec(0usize..6, 1..6),
            dest in 0usize..6,
            seed in any::<u64>(),
        ) {
            let path: Vec<usize> = path.iter().map(|&p| p % n).collect();
            let dest = dest % n;
            let net = random_net(2 * n, hidden, output, seed);
            let beta = 0.7;
            let x = encode(n, &path, beta, dest);
            let mut z = vec![0.0; hidden];
            for &p in &path {
                for (zi, &w) in z.iter_mut().zip(net.input_column(p)) {
                    *zi = beta * *zi + w;
                }
            }
            let (mut pre, mut act, mut out) = (vec![0.0; hidden], vec![0.0; hidden], vec![0.0; output]);
            net.outputs_from_projection_plus(&z, n + dest, &mut pre, &mut act, &mut out);
            let mut cache = net.new_cache();
            let dense = net.forward(&x, &mut cache).to_vec();
            for k in 0..output {
                prop_assert!((out[k] - dense[k]).abs() <= 1e-12 * (1.0 + dense[k].abs()));
            }
            let go: Vec<f64> = (0..output).map(|k| (k as f64 * 0.37).sin()).collect();
            let mut want = vec![0.0; net.num_params()];
            net.backward(&x, &cache, &go, &mut want);
            let mut got = vec![0.0; net.num_params()];
            let mut dpre = vec![0.0; hidden];
            net.backward_from_pre(&pre, &go, &mut got, &mut dpre);
            for (j, &v) in x.iter().enumerate() {
                if v != 0.0 {
                    let scaled: Vec<f64> = dpre.iter().map(|d| d * v).collect();
                    net.add_to_input_column(&mut got, j, &scaled);
                }
            }
            for i in 0..got.len() {
                prop_assert!((got[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()), "param {i}: {} vs {}", got[i], want[i]);
            }
        }
    }

    /// Distance from the ReLU kink that every pre-activation of the
    /// finite-difference tests is moved to (by nudging `b1`).
    pub(crate) const KINK_MARGIN: f64 = 1e-2;

    /// Finite-difference base step. A central difference at `h = 1e-6` is
    /// limited by roundoff, about `1e-16 * |f| / h = 1e-10 * |f|` absolute,
    /// which is far above `1e-5` relative for the tiny (but legitimate)
    /// gradients that discounted encodings produce (`x_j = beta^k`). The
    /// functions tested are piecewise polynomial in each single parameter
    /// (linear for the network output, quadratic for a TD loss with the sum
    /// mixer) and smooth for log-sum-exp, so a larger step with a fourth-order
    /// stencil is exact or has `O(h^4)` error, as long as no kink is crossed.
    const FD_STEP: f64 = 1e-3;

    /// Shift `b1` until no pre-activation of any of `inputs` is within
    /// [`KINK_MARGIN`] of 0. Returns `false` if that failed (caller rejects the case).
    pub(crate) fn clear_kinks(net: &mut Mlp, inputs: &[&[f64]]) -> bool {
        let b1 = net.input() * net.hidden();
        let mut cache = net.new_cache();
        for u in 0..net.hidden() {
            let mut clear = false;
            for _ in 0..500 {
                clear = inputs.iter().all(|x| {
                    net.forward(x, &mut cache);
                    cache.pre_activation()[u].abs() >= KINK_MARGIN
                });
                if clear {
                    break;
                }
                net.params_mut()[b1 + u] += 0.37 * KINK_MARGIN;
            }
            if !clear {
                return false;
            }
        }
        true
    }

    /// Relative error with a `1e-6` floor on the denominator.
    pub(crate) fn rel_err(a: f64, b: f64) -> f64 {
        (a - b).abs() / a.abs().max(b.abs()).max(1e-6)
    }

    /// Does the `analytic` derivative agree with the finite difference `fd`
    /// (step `h`) of a function whose value is about `value`? Within a
    /// relative 1e-5, or, for a tiny derivative, within the stencil's own
    /// rounding error (about `eps |value| / h`, with a factor 100 to spare).
    pub(crate) fn fd_agrees(analytic: f64, fd: f64, value: f64, h: f64) -> bool {
        rel_err(analytic, fd) < 1e-5
            || (analytic - fd).abs() <= 100.0 * f64::EPSILON * value.abs() / h
    }

    /// Step for parameter `i` of `net` over `inputs`: [`FD_STEP`], divided by
    /// `max(1, max |x_j|)` for a `W1` entry of input column `j`, so that the
    /// stencil (which reaches `2h`) moves no pre-activation by more than
    /// `2e-3`, well inside [`KINK_MARGIN`].
    pub(crate) fn fd_step(net: &Mlp, i: usize, inputs: &[&[f64]]) -> f64 {
        let (w1_end, _, _) = net.offsets();
        if i >= w1_end {
            return FD_STEP;
        }
        let j = i / net.hidden();
        let xmax = inputs.iter().fold(0.0f64, |m, x| m.max(x[j].abs()));
        FD_STEP / xmax.max(1.0)
    }

    /// Fourth-order central difference of `f` at `p` with step `h`.
    pub(crate) fn derivative(p: f64, h: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let d1 = f(p + h) - f(p - h);
        let d2 = f(p + 2.0 * h) - f(p - 2.0 * h);
        (8.0 * d1 - d2) / (12.0 * h)
    }

    fn objective(net: &Mlp, x: &[f64], go: &[f64]) -> f64 {
        let mut cache = net.new_cache();
        net.forward(x, &mut cache)
            .iter()
            .zip(go)
            .map(|(o, g)| o * g)
            .sum()
    }

    /// Dense and sparse backward against finite differences for one case.
    fn check_backward(
        n: usize,
        hidden: usize,
        go: &[f64],
        seed: u64,
        beta: f64,
        path: &[usize],
        dest: usize,
    ) -> Result<(), TestCaseError> {
        let path: Vec<usize> = path.iter().map(|p| p % n).collect();
        let x = encode(n, &path, beta, dest % n);
        let mut net = random_net(2 * n, hidden, go.len(), seed);
        prop_assume!(clear_kinks(&mut net, &[x.as_slice()]));

        let mut cache = net.new_cache();
        net.forward(&x, &mut cache);
        let mut g_dense = vec![0.0; net.num_params()];
        net.backward(&x, &cache, go, &mut g_dense);
        let mut g_sparse = vec![0.0; net.num_params()];
        net.backward_sparse(&nonzeros(&x), &cache, go, &mut g_sparse);

        let mut probe = net.clone();
        let value = objective(&net, &x, go);
        for (i, (&dense, &sparse)) in g_dense.iter().zip(&g_sparse).enumerate() {
            let p = net.params()[i];
            let h = fd_step(&net, i, &[x.as_slice()]);
            let fd = derivative(p, h, |v| {
                probe.params_mut()[i] = v;
                objective(&probe, &x, go)
            });
            probe.params_mut()[i] = p;
            prop_assert!(
                fd_agrees(dense, fd, value, h),
                "dense param {i}: {dense} vs fd {fd}"
            );
            prop_assert!(
                fd_agrees(sparse, fd, value, h),
                "sparse param {i}: {sparse} vs fd {fd}"
            );
        }
        Ok(())
    }

    /// The `z_t = beta z_{t-1} + column(p_t)` recursion plus the destination
    /// column, through `forward_from_projection`, against the dense forward.
    fn check_incremental(
        n: usize,
        hidden: usize,
        seed: u64,
        beta: f64,
        path: &[usize],
    ) -> Result<(), TestCaseError> {
        let net = Mlp::new(2 * n, hidden, 2, &mut ChaCha8Rng::seed_from_u64(seed));
        let mut cache = net.new_cache();
        let mut z = vec![0.0; hidden];
        let mut s = vec![0.0; n];
        for &p in path {
            let p = p % n;
            s.iter_mut().for_each(|v| *v *= beta);
            s[p] += 1.0;
            for (zi, &w) in z.iter_mut().zip(net.input_column(p)) {
                *zi = beta * *zi + w;
            }
            for dest in 0..n {
                let mut za = z.clone();
                for (zi, &w) in za.iter_mut().zip(net.input_column(n + dest)) {
                    *zi += w;
                }
                let fast = net.forward_from_projection(&za, &mut cache).to_vec();
                let plus = net.forward_from_projection_plus(&z, n + dest, &mut cache);
                prop_assert_eq!(plus, fast.as_slice());
                let mut x = s.clone();
                x.extend((0..n).map(|j| if j == dest { 1.0 } else { 0.0 }));
                let dense = net.forward(&x, &mut cache).to_vec();
                for (a, b) in fast.iter().zip(&dense) {
                    prop_assert!((a - b).abs() <= 1e-10 * (1.0 + b.abs()), "{a} vs {b}");
                }
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn backward_matches_finite_differences(
            n in 2usize..8,
            hidden in 1usize..10,
            output in 1usize..4,
            seed in any::<u64>(),
            beta in 0.0f64..0.95,
            path in prop::collection::vec(0usize..64, 1..8),
            dest in 0usize..64,
            go in prop::collection::vec(-1.0f64..1.0, 3),
        ) {
            check_backward(n, hidden, &go[..output], seed, beta, &path, dest)?;
        }

        #[test]
        fn incremental_projection_matches_dense(
            n in 2usize..10,
            hidden in 1usize..40,
            seed in any::<u64>(),
            beta in 0.0f64..1.0,
            path in prop::collection::vec(0usize..64, 1..20),
        ) {
            check_incremental(n, hidden, seed, beta, &path)?;
        }
    }

    /// The backward pass works in chunks of `CHUNK` hidden units; cover a
    /// network with several chunks and a partial last one.
    #[test]
    fn backward_matches_finite_differences_across_chunks() {
        let hidden = 2 * CHUNK + 7;
        check_backward(3, hidden, &[0.4, -0.9], 9, 0.6, &[0, 2, 1, 2], 1).unwrap();
    }

    #[test]
    fn forward_from_projection_agrees_with_forward() {
        let net = random_net(6, 5, 3, 11);
        let x = encode(3, &[0, 1, 1, 2], 0.7, 1);
        let mut cache = net.new_cache();
        let dense = net.forward(&x, &mut cache).to_vec();
        let mut z = vec![0.0; 5];
        net.project(&x, &mut z);
        let fast = net.forward_from_projection(&z, &mut cache).to_vec();
        assert_eq!(dense, fast);
        net.project_sparse(&nonzeros(&x), &mut z);
        let sparse = net.forward_from_projection(&z, &mut cache).to_vec();
        assert_eq!(dense, sparse);
    }

    #[test]
    fn dense_and_sparse_backward_identical_and_accumulate() {
        let net = random_net(8, 40, 2, 5);
        let x = encode(4, &[3, 0, 2], 0.9, 0);
        let mut cache = net.new_cache();
        net.forward(&x, &mut cache);
        let go = [0.3, -1.2];
        let mut a = vec![0.0; net.num_params()];
        let mut b = vec![0.0; net.num_params()];
        net.backward(&x, &cache, &go, &mut a);
        net.backward_sparse(&nonzeros(&x), &cache, &go, &mut b);
        assert_eq!(a, b);
        let once = a.clone();
        net.backward(&x, &cache, &go, &mut a);
        for (t, o) in a.iter().zip(&once) {
            assert_eq!(*t, 2.0 * o);
        }
    }

    #[test]
    fn seeded_init_is_deterministic_and_in_range() {
        let a = Mlp::new(10, 64, 1, &mut ChaCha8Rng::seed_from_u64(42));
        let b = Mlp::new(10, 64, 1, &mut ChaCha8Rng::seed_from_u64(42));
        let c = Mlp::new(10, 64, 1, &mut ChaCha8Rng::seed_from_u64(43));
        assert_eq!(a, b);
        assert_ne!(a.params(), c.params());
        assert_eq!(a.num_params(), 10 * 64 + 64 + 64 + 1);
        let (w1_end, b1_end, w2_end) = a.offsets();
        let l1 = (6.0f64 / 74.0).sqrt();
        let l2 = (6.0f64 / 65.0).sqrt();
        assert!(a.params()[..w1_end].iter().all(|w| w.abs() <= l1));
        assert!(a.params()[w1_end..b1_end].iter().all(|&b| b == 0.0));
        assert!(a.params()[b1_end..w2_end].iter().all(|w| w.abs() <= l2));
        assert!(a.params()[w2_end..].iter().all(|&b| b == 0.0));
        // Not degenerate: weights spread over the range.
        let max = a.params()[..w1_end]
            .iter()
            .fold(0.0f64, |m, w| m.max(w.abs()));
        assert!(max > 0.9 * l1);
    }

    #[test]
    fn shapes_and_zero_network() {
        let net = Mlp::zeros(4, 3, 51);
        assert_eq!((net.input(), net.hidden(), net.output()), (4, 3, 51));
        assert_eq!(net.num_params(), 4 * 3 + 3 + 51 * 3 + 51);
        let mut cache = MlpCache::default();
        let out = net.forward(&[1.0, 0.0, 0.5, 0.0], &mut cache);
        assert_eq!(out, &[0.0; 51][..]);
        assert_eq!(net.input_column(2).len(), 3);
        // Degenerate shapes do not panic.
        let empty = Mlp::new(0, 0, 1, &mut ChaCha8Rng::seed_from_u64(0));
        let mut c = empty.new_cache();
        assert_eq!(empty.forward(&[], &mut c), &[0.0]);
        let mut g = vec![0.0; empty.num_params()];
        empty.backward(&[], &c, &[1.0], &mut g);
        assert_eq!(g, vec![1.0]);
    }
}
