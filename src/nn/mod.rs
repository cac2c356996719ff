//! Tiny neural networks with hand-written backpropagation for
//! value-decomposition multi-agent reinforcement learning (VDN and V2DN).
//!
//! Each robot owns a small [`Mlp`] `Q_i(s, a)` whose input is
//! `[s_t ; onehot(dest)]` (length `2n` for a graph of `n` nodes), where
//! `s_t = onehot(p_t) + beta * s_{t-1}` discounts the robot's position history
//! and `dest` is the node the action moves to. A [`Mixer`] combines the values
//! of the functioning robots into `Q_tot` and reports `dQ_tot/dQ_i`; the
//! learner chains those weights through [`Mlp::backward_sparse`] and updates
//! each network with an [`Optimizer`] (optionally after [`clip_grad_norm`]).
//!
//! * [`mlp`]: the network, its flat parameter layout and the incremental
//!   first-layer projection that makes one Q value cost `O(hidden)`.
//! * [`mixer`]: sum (VDN) and log-sum-exp mixing with their derivatives.
//! * [`optim`]: SGD, Adam and gradient-norm clipping.
//! * [`simd`]: hot loops compiled for AVX2 when the CPU has it (same bits).
//! * [`fast_mean`]: a bounded estimate of a softmax's mean, for decisions
//!   that are then confirmed exactly.
//! * [`head_estimate`]: a categorical head's second layer in `f32`, with a
//!   bound on its logits' error, for the same decisions.
//!
//! Everything is `f64` and deterministic given the seeded RNG.

pub mod fast_mean;
pub mod head_estimate;
pub mod mixer;
pub mod mlp;
pub mod optim;
pub mod simd;

pub use mixer::{softmax, Mixer, TeamMixer};
pub use mlp::{Mlp, MlpCache};
pub use optim::{clip_grad_norm, Optimizer, OptimizerKind};
