//! Branch and bound for the certified maximum of one measure over the input-error box.
//!
//! Every node is a sub-box `T'` of the joint-offset box together with an enclosure
//! `X' ⊇ δ(T')` contracted from the proved root enclosure. For each node:
//! - **lower bounds** come from a point `t_w` of the *exact* box: its pose is enclosed by
//!   Krawczyk contraction and the lower end of the merit enclosure is kept with `t_w` as
//!   witness;
//! - **upper bounds** are the smaller of the natural enclosure `s(X')` and the mean-value
//!   form `s(t_w) + ∇s(T')·(T' − t_w)`, where `∇s = ∂s/∂δ(X') · dδ/dt(X', T')` and the
//!   Jacobian `dδ/dt` is enclosed from the implicit-function theorem;
//! - **monotonicity**: if `∂s/∂t_k` has one sign over `T'`, the maximum over `T'` lies on
//!   the corresponding face, and `t_k` is fixed there;
//! - **coordinate convexity**: if `∂²s/∂t_k² ≥ 0` over `T'` (enclosed with Taylor jets),
//!   then for every point of `T'` one of the two faces `t_k = lo`, `t_k = hi` is at least as
//!   high, so `T'` is replaced by those two faces. When every coordinate is monotone or
//!   convex the node collapses to vertices: this is the corner method of the papers, proved;
//! - otherwise the node is bisected along the coordinate with the largest `|∂s/∂t_k|·w_k`.
//!
//! The node with the largest upper bound is processed first; the search stops when the
//! largest remaining upper bound and the best lower bound meet the tolerance (on the measure,
//! not the merit), or when a budget runs out (then the bound reached so far is reported).
//! Coordinates fixed at the outer end of the box are kept as the tiny interval
//! `[ε_inf, ε_sup]` of the ε enclosure, so that upper bounds cover the exact box and
//! witnesses lie inside it.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

use serde::Serialize;

use crate::arith::interval::Interval;
use crate::model::measure::{Measure, SiUnit};
use crate::model::Model;
use crate::solve::problem::{IBox, Problem};

/// Options of the branch and bound.
#[derive(Clone, Debug)]
pub struct Options {
    /// Relative tolerance: certified when `upper − lower ≤ rel_tol · upper` (default 1e-6).
    pub rel_tol: f64,
    /// Absolute tolerance in the measure's SI unit (default 0: off), for the measures of
    /// unit [`Options::abs_tol_unit`].
    pub abs_tol: f64,
    /// Which measures `abs_tol` applies to: those of this unit (a tolerance written as a
    /// length applies to position errors, one written as an angle to angular errors), or
    /// every measure when `None` (default; a bare number in SI units).
    pub abs_tol_unit: Option<SiUnit>,
    /// Maximum number of processed nodes per measure (default 200 000).
    pub max_boxes: usize,
    /// Maximum wall time per measure (default 30 s).
    pub max_time: Duration,
    /// Use the coordinate-convexity test (default true).
    pub convexity: bool,
    /// Compute the fast path's direction diagnostic (the certified variation of the direction
    /// of `∂X/∂q_k`, default true); it is reported, not used by any proof.
    pub direction_diagnostic: bool,
    /// Let the fast path use the line lemma (default true). Off, it proves the corners with the
    /// second-derivative tests alone: slower, used to test those on their own.
    pub line_lemma: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rel_tol: 1e-6,
            abs_tol: 0.0,
            abs_tol_unit: None,
            max_boxes: 200_000,
            max_time: Duration::from_secs(30),
            convexity: true,
            direction_diagnostic: true,
            line_lemma: true,
        }
    }
}

impl Options {
    /// The absolute tolerance that applies to measure `m` (SI units; 0 when
    /// [`Options::abs_tol_unit`] is the other unit).
    pub fn abs_tol_of(&self, m: &Measure) -> f64 {
        match self.abs_tol_unit {
            Some(u) if u != m.unit() => 0.0,
            _ => self.abs_tol,
        }
    }
}

/// How far a bound can be trusted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// `lower ≤ max ≤ upper` is proved and the gap meets the tolerance.
    Certified,
    /// The branch could not be proved: no bound is claimed.
    NotCertified,
    /// `lower ≤ max ≤ upper` is proved but the budget ran out before the tolerance was met.
    BudgetExhausted,
}

impl Status {
    /// The JSON spelling.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Certified => "certified",
            Status::NotCertified => "not_certified",
            Status::BudgetExhausted => "budget_exhausted",
        }
    }
}

/// Counters of one run.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Stats {
    /// Nodes processed (boxes and vertices).
    pub boxes: usize,
    /// Nodes reduced by a monotonicity test.
    pub monotone: usize,
    /// Nodes split into faces by the convexity test.
    pub convex: usize,
    /// Nodes bisected.
    pub bisected: usize,
    /// Wall time (JSON: `elapsed_s`, seconds).
    #[serde(rename = "elapsed_s", serialize_with = "ser_secs")]
    pub elapsed: Duration,
}

fn ser_secs<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// The certified bound on one measure.
#[derive(Clone, Debug)]
pub struct Bound<const N: usize> {
    /// The measure.
    pub measure: Measure,
    /// Guaranteed lower bound of the maximum (attained at `witness`), SI units.
    pub lower: f64,
    /// Guaranteed upper bound of the maximum, SI units (`+∞` when not certified).
    pub upper: f64,
    /// Status.
    pub status: Status,
    /// Why it is not certified / what budget ran out.
    pub reason: Option<String>,
    /// The joint offsets `t = q − q0` of the lower bound's point (inside the exact box).
    pub witness: Option<[f64; N]>,
    /// Counters.
    pub stats: Stats,
}

#[derive(Clone, Copy, Debug)]
struct Node<const N: usize> {
    t: IBox<N>,
    fixed: [bool; N],
    x: IBox<N>,
    ub: f64,
    evaluated: bool,
}

impl<const N: usize> PartialEq for Node<N> {
    fn eq(&self, o: &Self) -> bool {
        self.ub.total_cmp(&o.ub) == Ordering::Equal
    }
}
impl<const N: usize> Eq for Node<N> {}
impl<const N: usize> PartialOrd for Node<N> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl<const N: usize> Ord for Node<N> {
    fn cmp(&self, o: &Self) -> Ordering {
        self.ub.total_cmp(&o.ub)
    }
}

struct Search<'p, 'm, M: Model<N>, const N: usize> {
    p: &'p Problem<'m, M, N>,
    m: Measure,
    opts: &'p Options,
    heap: BinaryHeap<Node<N>>,
    best_l: f64,
    witness: Option<[f64; N]>,
    settled_ub: f64,
    stats: Stats,
}

/// Certifies the maximum of `measure` over the input-error box of a prepared problem.
pub fn maximise<M: Model<N>, const N: usize>(
    p: &Problem<'_, M, N>,
    measure: Measure,
    opts: &Options,
) -> Bound<N> {
    let start = Instant::now();
    match &p.root {
        Ok(_) => {}
        Err(why) => {
            return Bound {
                measure,
                lower: 0.0,
                upper: f64::INFINITY,
                status: Status::NotCertified,
                reason: Some(why.clone()),
                witness: None,
                stats: Stats::default(),
            }
        }
    };
    let mut s = Search {
        p,
        m: measure,
        opts,
        heap: BinaryHeap::new(),
        best_l: 0.0,
        witness: None,
        settled_ub: f64::NEG_INFINITY,
        stats: Stats::default(),
    };
    for pc in &p.pieces {
        // The natural enclosure over the piece's proved enclosure is a sound upper bound from
        // the start: every open node carries a finite one, so a budget that runs out still
        // leaves a proved `upper` (the maximum over the open nodes, the pieces' at worst).
        let ub = measure.merit(&pc.x).sup();
        s.heap.push(Node {
            t: pc.t,
            fixed: [false; N],
            x: pc.x,
            ub: if ub.is_nan() { f64::INFINITY } else { ub },
            evaluated: false,
        });
    }
    let mut status = Status::Certified;
    let mut reason = None;
    let upper_merit = loop {
        let top = s.heap.peek().map_or(f64::NEG_INFINITY, |n| n.ub);
        let ub_all = top.max(s.settled_ub).max(s.best_l);
        if s.gap_ok(ub_all) {
            break ub_all;
        }
        if s.heap.is_empty() {
            status = Status::BudgetExhausted;
            reason = Some(
                "the tolerance is finer than the precision of the point enclosures".to_string(),
            );
            break ub_all;
        }
        if s.stats.boxes >= opts.max_boxes {
            status = Status::BudgetExhausted;
            reason = Some(format!("box budget of {} exhausted", opts.max_boxes));
            break ub_all;
        }
        if start.elapsed() >= opts.max_time {
            status = Status::BudgetExhausted;
            reason = Some(format!("time budget of {:?} exhausted", opts.max_time));
            break ub_all;
        }
        let node = s.heap.pop().expect("non-empty");
        if node.ub <= s.best_l {
            continue;
        }
        s.stats.boxes += 1;
        if let Err(why) = s.process(node) {
            status = Status::NotCertified;
            reason = Some(why);
            break f64::INFINITY;
        }
    };
    s.stats.elapsed = start.elapsed();
    let lower = measure.value(Interval::point(s.best_l)).inf().max(0.0);
    let upper = if upper_merit.is_finite() {
        measure.value(Interval::point(upper_merit)).sup()
    } else {
        f64::INFINITY
    };
    Bound {
        measure,
        lower,
        upper,
        status,
        reason,
        witness: s.witness,
        stats: s.stats,
    }
}

/// The face `t_k = hi` (or `lo`) of a node's coordinate `t` (inside `outer = [−ε_sup, ε_sup]`).
///
/// An inner face is the point `t.sup()` (`t.inf()`). The outer face is the tiny interval
/// `[ε_inf, ε_sup]` (`[−ε_sup, −ε_inf]`) of the ε enclosure, so that it covers the exact
/// face — clamped to `t` itself: a node inside that sub-ulp gap keeps its own extent, and a
/// child is never larger than its node.
fn fix_coordinate(t: Interval, outer: Interval, e: f64, hi: bool) -> Interval {
    if hi {
        if t.sup() >= outer.sup() {
            Interval::new(e.max(t.inf()), t.sup()).unwrap_or(Interval::point(t.sup()))
        } else {
            Interval::point(t.sup())
        }
    } else if t.inf() <= outer.inf() {
        Interval::new(t.inf(), (-e).min(t.sup())).unwrap_or(Interval::point(t.inf()))
    } else {
        Interval::point(t.inf())
    }
}

impl<M: Model<N>, const N: usize> Search<'_, '_, M, N> {
    fn gap_ok(&self, ub: f64) -> bool {
        if !ub.is_finite() {
            return false;
        }
        // Cheap float screen first (an estimate, never trusted alone): only when it says the
        // gap is nearly met is the rigorous interval check (the general interval functions) done.
        let (uf, lf) = (self.m.value_f64(ub), self.m.value_f64(self.best_l));
        let abs_tol = self.opts.abs_tol_of(&self.m);
        if uf - lf > 2.0 * (self.opts.rel_tol * uf).max(abs_tol) + 1e-300 {
            return false;
        }
        let u = self.m.value(Interval::point(ub)).sup();
        let l = self.m.value(Interval::point(self.best_l)).inf();
        // `l <= u` as well: an inverted pair (never expected) does not close the gap.
        l <= u && u - l <= (self.opts.rel_tol * u).max(abs_tol)
    }

    /// The point of the exact box nearest to the centre of `t` (a valid witness).
    fn inner_point(&self, t: &IBox<N>) -> [f64; N] {
        std::array::from_fn(|k| {
            let e = self.p.eps_inner[k];
            t[k].mid().clamp(-e, e).clamp(t[k].inf(), t[k].sup())
        })
    }

    fn offer_lower(&mut self, s: Interval, at: [f64; N]) {
        if s.certainly_above(self.best_l) {
            let inside = (0..N).all(|k| at[k].abs() <= self.p.eps_inner[k]);
            if inside {
                self.best_l = s.inf();
                self.witness = Some(at);
            }
        }
    }

    fn fix(&self, t: &IBox<N>, k: usize, hi: bool) -> Interval {
        fix_coordinate(t[k], self.p.t_outer[k], self.p.eps_inner[k], hi)
    }

    fn process(&mut self, node: Node<N>) -> Result<(), String> {
        let p = self.p;
        if node.evaluated {
            self.settled_ub = self.settled_ub.max(node.ub);
            return Ok(());
        }
        let tw = self.inner_point(&node.t);
        if node.fixed.iter().all(|&f| f) {
            // A vertex (or a point): one enclosure gives both bounds.
            let x = p
                .enclose_point(&node.t, &node.x)
                .ok_or("internal error: an enclosure of the branch became empty")?;
            let sm = self.m.merit(&x);
            self.offer_lower(sm, tw);
            let ub = sm.sup().min(node.ub);
            self.heap.push(Node {
                ub,
                evaluated: true,
                x,
                ..node
            });
            return Ok(());
        }
        let center = p.centre_f(&tw).unwrap_or_else(|| node.x.map(|v| v.mid()));
        let x = p
            .enclose(&node.t, &center, &node.x)
            .ok_or("internal error: an enclosure of the branch became empty")?;
        // Witness at the inner point.
        let tw_box: IBox<N> = tw.map(Interval::point);
        let xw = p
            .enclose(&tw_box, &center, &x)
            .ok_or("internal error: a point enclosure became empty")?;
        let sw = self.m.merit(&xw);
        self.offer_lower(sw, tw);
        let mut ub = self.m.merit(&x).sup().min(node.ub);
        let jac = p.jacobian(&x, &node.t);
        let grad = jac.as_ref().map(|j| p.merit_gradient(&self.m, &x, j));
        if let Some(g) = &grad {
            let mut mv = sw;
            for k in 0..N {
                mv = mv + g[k] * (node.t[k] - tw_box[k]);
            }
            // An empty or unbounded mean-value form bounds nothing: keep `ub`.
            if mv.certainly_below(ub) {
                ub = mv.sup();
            }
        }
        if ub <= self.best_l {
            return Ok(());
        }
        let Some(g) = grad else {
            self.bisect(node, x, ub, None);
            return Ok(());
        };
        // Monotonicity.
        let mut t = node.t;
        let mut fixed = node.fixed;
        let mut any = false;
        for k in 0..N {
            if fixed[k] {
                continue;
            }
            if g[k].certainly_nonnegative() {
                t[k] = self.fix(&node.t, k, true);
                fixed[k] = true;
                any = true;
            } else if g[k].certainly_nonpositive() {
                t[k] = self.fix(&node.t, k, false);
                fixed[k] = true;
                any = true;
            }
        }
        if any {
            self.stats.monotone += 1;
            self.heap.push(Node {
                t,
                fixed,
                x,
                ub,
                evaluated: false,
            });
            return Ok(());
        }
        // Coordinate convexity.
        if self.opts.convexity {
            let jac = jac.as_ref().expect("gradient implies jacobian");
            let convex: Vec<usize> = (0..N)
                .filter(|&k| !fixed[k])
                .filter(|&k| {
                    p.merit_second_derivative(&self.m, &x, &node.t, jac, k)
                        .is_some_and(|v| v.certainly_nonnegative())
                })
                .collect();
            if !convex.is_empty() {
                self.stats.convex += 1;
                for mask in 0..(1usize << convex.len()) {
                    let mut t = node.t;
                    let mut fixed = node.fixed;
                    for (b, &k) in convex.iter().enumerate() {
                        t[k] = self.fix(&node.t, k, mask & (1 << b) != 0);
                        fixed[k] = true;
                    }
                    self.heap.push(Node {
                        t,
                        fixed,
                        x,
                        ub,
                        evaluated: false,
                    });
                }
                return Ok(());
            }
        }
        self.bisect(node, x, ub, Some(&g));
        Ok(())
    }

    fn bisect(&mut self, node: Node<N>, x: IBox<N>, ub: f64, g: Option<&IBox<N>>) {
        self.stats.bisected += 1;
        let mut best = usize::MAX;
        let mut score = -1.0;
        for k in 0..N {
            if node.fixed[k] {
                continue;
            }
            let w = node.t[k].wid() / self.p.t_outer[k].wid();
            let sc = g.map_or(w, |g| w * g[k].mag().max(1e-300));
            if sc > score {
                score = sc;
                best = k;
            }
        }
        let k = best;
        let m = node.t[k].mid();
        for half in [
            Interval::new(node.t[k].inf(), m),
            Interval::new(m, node.t[k].sup()),
        ]
        .into_iter()
        .flatten()
        {
            let mut t = node.t;
            t[k] = half;
            self.heap.push(Node {
                t,
                fixed: node.fixed,
                x,
                ub,
                evaluated: false,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ε = 2e-4` is not a double: its enclosure `[e_inf, e_sup]` is two adjacent doubles, and
    /// a node may sit inside that sub-ulp gap (`t_k = [e_sup, e_sup]`). Its faces must stay
    /// inside it (before the fix, the upper face was `[e_inf, e_sup]`, larger than the node).
    #[test]
    fn faces_stay_inside_the_node() {
        let eps = Interval::from_decimal("2e-4").unwrap();
        let (e, es) = (eps.inf(), eps.sup());
        assert!(e < es, "2e-4 is not a double: {eps}");
        let outer = Interval::new(-es, es).unwrap();
        let nodes = [
            Interval::point(es),
            Interval::point(-es),
            Interval::new(e, es).unwrap(),
            Interval::new(0.0, es).unwrap(),
            Interval::new(-es, 0.0).unwrap(),
            Interval::new(-1e-4, 1e-4).unwrap(),
            outer,
        ];
        for t in nodes {
            for hi in [false, true] {
                let f = fix_coordinate(t, outer, e, hi);
                assert!(f.subset(t), "{t} {hi}: face {f} is not inside the node");
                // The face covers the exact box's face inside the node: the end of `t` when
                // that is inner, else every point of `[e_inf, e_sup]` in `t`.
                let end = if hi { t.sup() } else { t.inf() };
                assert!(f.contains(end), "{t} {hi}: {f}");
                if end.abs() >= es {
                    let exact_side = Interval::new(e, es).unwrap();
                    let exact_side = if hi { exact_side } else { -exact_side };
                    let inside = exact_side.intersect(t);
                    assert!(inside.subset(f), "{t} {hi}: {f} misses {inside}");
                } else {
                    assert_eq!(f, Interval::point(end));
                }
            }
        }
        // The outer face of a whole coordinate is the ε enclosure's sliver.
        assert_eq!(
            fix_coordinate(outer, outer, e, true),
            Interval::new(e, es).unwrap()
        );
        assert_eq!(
            fix_coordinate(outer, outer, e, false),
            Interval::new(-es, -e).unwrap()
        );
    }
}
