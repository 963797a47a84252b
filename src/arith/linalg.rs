//! Small fixed-size linear algebra over [`Scalar`]s (`N ≤ 6`): enough for Krawczyk
//! operators and Jacobians without heap allocation.

use crate::arith::interval::Interval;
use crate::arith::scalar::Scalar;

/// A square matrix, row-major: `m[i][j]` is row `i`, column `j`.
pub type Mat<S, const N: usize> = [[S; N]; N];

/// `m · v`.
#[inline]
pub fn mat_vec<S: Scalar, const N: usize>(m: &Mat<S, N>, v: &[S; N]) -> [S; N] {
    std::array::from_fn(|i| {
        let mut acc = m[i][0] * v[0];
        for j in 1..N {
            acc = acc + m[i][j] * v[j];
        }
        acc
    })
}

/// `c · v` for a float matrix `c` applied to an interval vector (outward rounded).
#[inline]
pub fn fmat_ivec<const N: usize>(c: &Mat<f64, N>, v: &[Interval; N]) -> [Interval; N] {
    std::array::from_fn(|i| {
        let mut acc = Interval::point(c[i][0]) * v[0];
        for j in 1..N {
            acc = acc + Interval::point(c[i][j]) * v[j];
        }
        acc
    })
}

/// `I − c · a` for a float matrix `c` and an interval matrix `a` (outward rounded).
pub fn identity_minus<const N: usize>(c: &Mat<f64, N>, a: &Mat<Interval, N>) -> Mat<Interval, N> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut acc = Interval::point(c[i][0]) * a[0][j];
            for k in 1..N {
                acc = acc + Interval::point(c[i][k]) * a[k][j];
            }
            Interval::point(if i == j { 1.0 } else { 0.0 }) - acc
        })
    })
}

/// `c · a` for a float matrix `c` and an interval matrix `a`.
pub fn fmat_imat<const N: usize>(c: &Mat<f64, N>, a: &Mat<Interval, N>) -> Mat<Interval, N> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut acc = Interval::point(c[i][0]) * a[0][j];
            for k in 1..N {
                acc = acc + Interval::point(c[i][k]) * a[k][j];
            }
            acc
        })
    })
}

/// An upper bound of the infinity norm (max row sum of magnitudes) of an interval matrix;
/// `+∞` when an entry is empty, unbounded or NaN (such an entry bounds nothing, and dropping
/// its row would make every later test on the norm pass vacuously).
pub fn inf_norm_upper<const N: usize>(a: &Mat<Interval, N>) -> f64 {
    let mut best = 0.0f64;
    for row in a {
        let mut s = Interval::ZERO;
        for x in row {
            // `mag` is NaN for the empty set (then `point` is empty, and so is the sum) and
            // +∞ for an unbounded entry: both make the row's sum non-finite, below.
            s = s + Interval::point(x.mag());
        }
        let sup = s.sup();
        if !(s.is_bounded_nonempty() && sup.is_finite()) {
            return f64::INFINITY;
        }
        best = best.max(sup);
    }
    best
}

/// Enclosure of every solution `x` of `(I − E') x = b'` for all point matrices `E' ∈ e` and
/// vectors `b' ∈ b`, valid when `‖e‖∞ < 1`: `x ∈ b + e·[−β, β]ⁿ` with
/// `β = ‖b‖∞ / (1 − ‖e‖∞)`. Returns `None` when `‖e‖∞ ≥ 1`.
///
/// With `e = I − C·A` and `b = C·r` this encloses `A⁻¹ r` for every `A ∈ a`, `r ∈ r`.
pub fn solve_near_identity<const N: usize>(
    e: &Mat<Interval, N>,
    e_norm: f64,
    b: &[Interval; N],
) -> Option<[Interval; N]> {
    let x = near_identity_ball(e, e_norm, b)?;
    // One refinement step: x ∈ b + e·x (still an enclosure, usually much tighter).
    let r2 = mat_vec(e, &x);
    let y: [Interval; N] = std::array::from_fn(|i| (b[i] + r2[i]).intersect(x[i]));
    // The intersection of two enclosures of the same solutions is never empty in exact
    // arithmetic; an empty one means an operand was not an enclosure: refuse.
    y.iter().all(|v| v.is_bounded_nonempty()).then_some(y)
}

/// The first enclosure of [`solve_near_identity`], `b + e·[−β, β]ⁿ` (`e_norm` an upper bound
/// of `‖e‖∞` from [`inf_norm_upper`], finite only when every entry of `e` is bounded and
/// non-empty), without the refinement
/// step: as tight when `b` is tiny (a correction of an accurate estimate), where the
/// refinement only costs time.
pub fn near_identity_ball<const N: usize>(
    e: &Mat<Interval, N>,
    e_norm: f64,
    b: &[Interval; N],
) -> Option<[Interval; N]> {
    if !(e_norm < 1.0) {
        return None;
    }
    let mut bn = 0.0f64;
    for x in b {
        if !x.is_bounded_nonempty() {
            return None;
        }
        bn = bn.max(x.mag());
    }
    let beta = (Interval::point(bn) / (Interval::ONE - Interval::point(e_norm))).sup();
    if !beta.is_finite() {
        return None;
    }
    let ball = Interval::new(-beta, beta)?;
    let r = mat_vec(e, &[ball; N]);
    // Never empty: `b` is bounded and non-empty (checked above), and so is every entry of `e`
    // (the caller's `e_norm` is finite only then, see `inf_norm_upper`).
    Some(std::array::from_fn(|i| b[i] + r[i]))
}

/// Inverse of a float matrix, with nalgebra's fixed-size (stack-allocated) matrices: closed
/// forms up to 3×3, LU with partial pivoting above; `None` if the matrix is singular to
/// working precision or the result is not finite. An estimate: used only as a
/// preconditioner, never as a bound.
pub fn inverse<const N: usize>(m: &Mat<f64, N>) -> Option<Mat<f64, N>> {
    let inv = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| m[i][j]).try_inverse()?;
    inv.iter()
        .all(|x| x.is_finite())
        .then(|| std::array::from_fn(|i| std::array::from_fn(|j| inv[(i, j)])))
}

/// `a · b` for float matrices.
pub fn fmat_mul<const N: usize>(a: &Mat<f64, N>, b: &Mat<f64, N>) -> Mat<f64, N> {
    let a = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| a[i][j]);
    let b = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| b[i][j]);
    let p = a * b;
    std::array::from_fn(|i| std::array::from_fn(|j| p[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_enclosed_solve() {
        let m = [[2.0, 1.0, 0.0], [0.5, 3.0, 1.0], [0.0, -1.0, 4.0]];
        let inv = inverse(&m).unwrap();
        let p = fmat_mul(&m, &inv);
        for (i, row) in p.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert!((x - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        // A slightly uncertain matrix: the enclosure contains the exact solution for a point.
        let a: Mat<Interval, 3> = std::array::from_fn(|i| {
            std::array::from_fn(|j| Interval::point(m[i][j]).inflate(1e-9))
        });
        let r = [Interval::ONE, Interval::point(-2.0), Interval::point(0.5)];
        let e = identity_minus(&inv, &a);
        let x = solve_near_identity(&e, inf_norm_upper(&e), &fmat_ivec(&inv, &r)).unwrap();
        let exact = mat_vec(&inv, &[1.0, -2.0, 0.5]);
        for i in 0..3 {
            assert!(x[i].contains(exact[i]) && x[i].wid() < 1e-7, "{}", x[i]);
        }
        assert!(inverse(&[[1.0, 2.0], [2.0, 4.0]]).is_none());
    }

    #[test]
    fn six_by_six_inverse() {
        // A well-conditioned 6×6 (diagonally dominant, non-symmetric): m · m⁻¹ = I.
        let m: Mat<f64, 6> = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if i == j {
                    7.0 + i as f64
                } else {
                    ((i * 6 + j) as f64 * 0.37).sin()
                }
            })
        });
        let inv = inverse(&m).unwrap();
        let p = fmat_mul(&m, &inv);
        for (i, row) in p.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert!(
                    (x - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14,
                    "{i},{j}: {x}"
                );
            }
        }
        let mut sing = m;
        sing[5] = sing[4];
        assert!(inverse(&sing).is_none(), "two equal rows: singular");
    }

    /// An empty or unbounded entry never makes a norm small: regression test for a row that
    /// used to be dropped (its sum was empty, `sup()` −∞), after which every one-sided test on
    /// the solution passed vacuously.
    #[test]
    fn empty_or_unbounded_entries_bound_nothing() {
        let mut e: Mat<Interval, 3> = [[Interval::point(0.01); 3]; 3];
        assert!(inf_norm_upper(&e) < 0.04);
        e[1][2] = Interval::EMPTY;
        assert_eq!(inf_norm_upper(&e), f64::INFINITY);
        e[1][2] = Interval::ENTIRE;
        assert_eq!(inf_norm_upper(&e), f64::INFINITY);
        // Even with a norm claimed small, an empty right-hand side gives no enclosure.
        let e: Mat<Interval, 3> = [[Interval::point(0.01); 3]; 3];
        let b = [Interval::ONE, Interval::EMPTY, Interval::ONE];
        assert!(near_identity_ball(&e, 0.03, &b).is_none());
        assert!(solve_near_identity(&e, 0.03, &b).is_none());
        let mut bad = e;
        bad[0][0] = Interval::EMPTY;
        let b = [Interval::ONE; 3];
        // The norm of such a matrix is never small, so the solves refuse it.
        assert!(near_identity_ball(&bad, inf_norm_upper(&bad), &b).is_none());
    }
}
