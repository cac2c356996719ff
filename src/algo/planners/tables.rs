//! The tables of one joint plan that `resilient_planner` searches with
//! ([`Tables`]: forward vectors `M_t`, pre-capture vectors, backward
//! covectors `W_t`, prefix sums of `E[T]`), brought up to date lazily, with
//! an undo journal.
//!
//! A change of one robot's nodes at steps `a..=b` leaves `M_t` stale for
//! `t >= a` (it depends on the nodes at steps `<= t`) and `W_t` stale for
//! `t <= b` (it depends on the nodes at steps `>= t`). Recomputing both
//! whole after every accepted window move cost the search a pass over the
//! horizon per move, most of a thorough search's time (issue 14). Here a
//! table is recomputed only when it is read, and only as far as it is read
//! ([`Tables::ready`], [`Tables::settle`]); every entry is computed by the
//! same operations from the same paths as the eager recomputation did, so
//! the entries are the same bits. Where mass cannot cross between the
//! alive sets that contain a changed robot and the others
//! ([`Dense::rows_for`]), a stale row is recomputed in those sets only:
//! the others do not depend on that robot's nodes, and keep their bits.
//! The journal ([`Tables::begin`],
//! [`Tables::rollback`], [`Tables::commit`]) saves each row before it is
//! first overwritten, so undoing a rejected kick costs what the kick
//! touched, not a copy of every table.

use super::dense::{at_t, in_rows, Dense};
use crate::graph::NodeId;

/// Every robot's bit (a row never computed).
const ALL: u32 = u32::MAX;

/// Forward vectors, backward covectors and prefix sums of one joint plan.
pub struct Tables {
    /// `paths[r][t]`, `t = 0..=t_max`. Read only: change them with
    /// [`Tables::apply`], which marks what goes stale.
    pub paths: Vec<Vec<NodeId>>,
    /// `M_t` flattened, `t = 0..=t_max`.
    fwd: Vec<Vec<f64>>,
    /// `W_t`, `t = 0..=t_max` (`W_{t_max} = 0`).
    back: Vec<Vec<f64>>,
    /// `prefix[t] = sum_{s <= t, s < t_max} |M_s|`.
    prefix: Vec<f64>,
    /// Pre-capture vectors `Y M_{t-1}` (kept for local scenarios).
    alpha: Vec<Vec<f64>>,
    /// `fwd`, `alpha` and `prefix` are up to date at `t < fwd_ok`.
    fwd_ok: usize,
    /// `back` is up to date at `t >= back_ok`.
    back_ok: usize,
    /// Per stale row (`t >= fwd_ok`, `t < back_ok`), the robots whose
    /// nodes changed since it was computed (a bit mask; all at first).
    fwd_changed: Vec<u32>,
    back_changed: Vec<u32>,
    journal: Option<Journal>,
    /// Rows may be recomputed in some alive sets only ([`Dense::rows_for`]):
    /// the journal then saves copies.
    partial_rows: bool,
    /// Spare rows (recycled by the journal).
    pool: Vec<Vec<f64>>,
    buf: Vec<f64>,
    buf2: Vec<f64>,
}

/// What [`Tables::rollback`] restores.
struct Journal {
    paths: Vec<Vec<NodeId>>,
    fwd_ok: usize,
    back_ok: usize,
    prefix: Vec<f64>,
    fwd_changed: Vec<u32>,
    back_changed: Vec<u32>,
    /// Rows already saved (a forward row with its pre-capture row).
    fwd_saved: Vec<bool>,
    back_saved: Vec<bool>,
    /// The saved rows, as they were.
    rows: Vec<(Row, usize, Vec<f64>)>,
}

#[derive(Clone, Copy)]
enum Row {
    Fwd,
    Alpha,
    Back,
}

/// Puts a spare row (from `pool`, or a new one) in `row`'s place and
/// returns what was there; with `copy`, the spare is a copy of it (a row
/// recomputed in some alive sets only keeps the others' entries).
fn spare_swap(row: &mut Vec<f64>, pool: &mut Vec<Vec<f64>>, copy: bool) -> Vec<f64> {
    let mut spare = pool.pop().unwrap_or_else(|| vec![0.0; row.len()]);
    if copy {
        spare.copy_from_slice(row);
    }
    std::mem::swap(row, &mut spare);
    spare
}

impl Tables {
    /// Builds every table for `paths` (padded to `t_max + 1`).
    pub fn new(d: &mut Dense, paths: Vec<Vec<NodeId>>) -> Self {
        Self::build(d, paths, true)
    }

    /// The tables without the pre-capture vectors (a third of the memory),
    /// for reading `M_t` and `W_t` only: no window search on them
    /// ([`Tables::alpha`] panics).
    pub fn without_alpha(d: &mut Dense, paths: Vec<Vec<NodeId>>) -> Self {
        Self::build(d, paths, false)
    }

    fn build(d: &mut Dense, paths: Vec<Vec<NodeId>>, alpha: bool) -> Self {
        let tm = d.s.t_max as usize;
        let len = d.len();
        let mut t = Tables {
            paths,
            fwd: vec![vec![0.0; len]; tm + 1],
            back: vec![vec![0.0; len]; tm + 1],
            prefix: vec![0.0; tm + 1],
            alpha: if alpha && d.local() {
                vec![vec![0.0; len]; tm + 1]
            } else {
                Vec::new()
            },
            fwd_ok: 1,
            back_ok: tm + 1,
            fwd_changed: vec![ALL; tm + 1],
            back_changed: vec![ALL; tm + 1],
            journal: None,
            partial_rows: !d.local(),
            pool: Vec::new(),
            buf: vec![0.0; len],
            buf2: vec![0.0; len],
        };
        d.initial(&mut t.fwd[0]);
        t.prefix[0] = if tm > 0 { d.total(&t.fwd[0]) } else { 0.0 };
        t.ready(d, tm, 0);
        t
    }

    /// `E[T]` of the current plan; [`Tables::settle`] must have run since
    /// the last [`Tables::apply`].
    pub fn mean_capture_time(&self) -> f64 {
        assert!(self.fwd_ok == self.prefix.len(), "Tables::settle first");
        self.prefix[self.prefix.len() - 1]
    }

    /// Brings the forward tables (and so [`Tables::mean_capture_time`]) up to date.
    pub fn settle(&mut self, d: &mut Dense) {
        self.ensure_forward(d, self.prefix.len() - 1);
    }

    /// Brings `M_t`, the pre-capture vector and the prefix sum up to date
    /// for `t <= fwd_upto`, and `W_t` for `t >= back_from`.
    pub fn ready(&mut self, d: &mut Dense, fwd_upto: usize, back_from: usize) {
        self.ensure_forward(d, fwd_upto);
        self.ensure_backward(d, back_from);
    }

    fn ensure_forward(&mut self, d: &mut Dense, upto: usize) {
        let tm = self.prefix.len() - 1;
        let upto = upto.min(tm);
        let (mut prev, mut pos) = (Vec::new(), Vec::new());
        while self.fwd_ok <= upto {
            let t = self.fwd_ok;
            self.save_forward(t);
            at_t(&self.paths, t - 1, &mut prev);
            at_t(&self.paths, t, &mut pos);
            let (lo, hi) = self.fwd.split_at_mut(t);
            if !self.alpha.is_empty() {
                d.alpha_out = Some(std::mem::take(&mut self.alpha[t]));
            }
            let rows = d.rows_for(std::mem::take(&mut self.fwd_changed[t]));
            let moves = (&prev[..], &pos[..]);
            d.step_from(t as u32, moves, &lo[t - 1], &mut self.buf, &mut hi[0], rows);
            if let Some(a) = d.alpha_out.take() {
                self.alpha[t] = a;
            }
            let here = if t < tm { d.total(&self.fwd[t]) } else { 0.0 };
            self.prefix[t] = self.prefix[t - 1] + here;
            self.fwd_ok = t + 1;
        }
    }

    fn ensure_backward(&mut self, d: &mut Dense, from: usize) {
        let tm = self.prefix.len() - 1;
        if self.back_ok > tm {
            self.save_backward(tm);
            self.back[tm].iter_mut().for_each(|x| *x = 0.0);
            self.back_ok = tm;
        }
        let (mut prev, mut pos) = (Vec::new(), Vec::new());
        while self.back_ok > from {
            let t = self.back_ok - 1;
            self.save_backward(t);
            at_t(&self.paths, t, &mut prev);
            at_t(&self.paths, t + 1, &mut pos);
            self.buf.copy_from_slice(&self.back[t + 1]);
            let rows = d.rows_for(std::mem::take(&mut self.back_changed[t]));
            d.step_back_in(
                (t + 1) as u32,
                &prev,
                &pos,
                &mut self.buf,
                &mut self.buf2,
                rows,
            );
            let ns = d.ns;
            let (dst, src) = (&mut self.back[t], &self.buf2);
            for (x, y) in dst.chunks_exact_mut(ns).zip(src.chunks_exact(ns)) {
                for a in (0..ns).filter(|&a| in_rows(rows, a)) {
                    x[a] = y[a] + 1.0;
                }
            }
            self.back_ok = t;
        }
    }

    /// Saves forward row `t` (with its pre-capture row) before it is first
    /// overwritten while a journal is open.
    fn save_forward(&mut self, t: usize) {
        let Some(j) = self.journal.as_mut() else {
            return;
        };
        if std::mem::replace(&mut j.fwd_saved[t], true) {
            return;
        }
        let old = spare_swap(&mut self.fwd[t], &mut self.pool, self.partial_rows);
        j.rows.push((Row::Fwd, t, old));
        if !self.alpha.is_empty() {
            let old = spare_swap(&mut self.alpha[t], &mut self.pool, self.partial_rows);
            j.rows.push((Row::Alpha, t, old));
        }
    }

    /// Saves backward row `t` before it is first overwritten while a
    /// journal is open.
    fn save_backward(&mut self, t: usize) {
        let Some(j) = self.journal.as_mut() else {
            return;
        };
        if std::mem::replace(&mut j.back_saved[t], true) {
            return;
        }
        let old = spare_swap(&mut self.back[t], &mut self.pool, self.partial_rows);
        j.rows.push((Row::Back, t, old));
    }

    /// Opens the journal: [`Tables::rollback`] returns to this plan and its tables.
    pub fn begin(&mut self) {
        assert!(self.journal.is_none(), "one journal at a time");
        let tm = self.prefix.len() - 1;
        self.journal = Some(Journal {
            paths: self.paths.clone(),
            fwd_ok: self.fwd_ok,
            back_ok: self.back_ok,
            prefix: self.prefix.clone(),
            fwd_changed: self.fwd_changed.clone(),
            back_changed: self.back_changed.clone(),
            fwd_saved: vec![false; tm + 1],
            back_saved: vec![false; tm + 1],
            rows: Vec::new(),
        });
    }

    /// Keeps every change since [`Tables::begin`] and closes the journal.
    pub fn commit(&mut self) {
        if let Some(j) = self.journal.take() {
            self.pool.extend(j.rows.into_iter().map(|(_, _, row)| row));
        }
    }

    /// Undoes every change since [`Tables::begin`] and closes the journal.
    pub fn rollback(&mut self) {
        let Some(j) = self.journal.take() else {
            return;
        };
        for (kind, t, mut row) in j.rows {
            let slot = match kind {
                Row::Fwd => &mut self.fwd[t],
                Row::Alpha => &mut self.alpha[t],
                Row::Back => &mut self.back[t],
            };
            std::mem::swap(slot, &mut row);
            self.pool.push(row);
        }
        self.paths = j.paths;
        self.fwd_ok = j.fwd_ok;
        self.back_ok = j.back_ok;
        self.prefix = j.prefix;
        self.fwd_changed = j.fwd_changed;
        self.back_changed = j.back_changed;
    }

    /// Sets robot `r`'s nodes at steps `a..=b` (`a >= 1`); the tables they
    /// make stale are recomputed when next read.
    pub fn apply(&mut self, r: usize, a: usize, nodes: &[NodeId]) {
        let tm = self.prefix.len() - 1;
        let b = a + nodes.len() - 1;
        self.paths[r][a..=b].copy_from_slice(nodes);
        self.fwd_ok = self.fwd_ok.min(a);
        self.back_ok = self.back_ok.max((b + 1).min(tm));
        for m in &mut self.fwd_changed[a..] {
            *m |= 1 << r;
        }
        for m in &mut self.back_changed[..(b + 1).min(tm)] {
            *m |= 1 << r;
        }
    }

    /// `M_t` (up to date: [`Tables::ready`]).
    pub fn forward(&self, t: usize) -> &[f64] {
        assert!(t < self.fwd_ok, "Tables::ready first");
        &self.fwd[t]
    }
    /// The pre-capture vector at `t` (local scenarios only; up to date).
    pub fn alpha(&self, t: usize) -> &[f64] {
        assert!(t < self.fwd_ok, "Tables::ready first");
        &self.alpha[t]
    }
    /// `W_t` (up to date: [`Tables::ready`]).
    pub fn backward(&self, t: usize) -> &[f64] {
        assert!(t >= self.back_ok, "Tables::ready first");
        &self.back[t]
    }
    /// `sum_{s <= t, s < t_max} |M_s|` (up to date).
    pub fn prefix(&self, t: usize) -> f64 {
        assert!(t < self.fwd_ok, "Tables::ready first");
        self.prefix[t]
    }
}
