//! Small fixed-size linear algebra over [`Scalar`]s (`N ≤ 6`): enough for Krawczyk
//! operators and Jacobians without heap allocation.

use crate::interval::Interval;
use crate::scalar::Scalar;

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

/// An upper bound of the infinity norm (max row sum of magnitudes) of an interval matrix.
pub fn inf_norm_upper<const N: usize>(a: &Mat<Interval, N>) -> f64 {
    let mut best = 0.0f64;
    for row in a {
        let mut s = Interval::ZERO;
        for x in row {
            s = s + Interval::point(x.mag());
        }
        best = best.max(s.sup());
    }
    if best.is_nan() {
        f64::INFINITY
    } else {
        best
    }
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
    Some(std::array::from_fn(|i| (b[i] + r2[i]).intersect(x[i])))
}

/// The first enclosure of [`solve_near_identity`], `b + e·[−β, β]ⁿ`, without the refinement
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
        bn = bn.max(x.mag());
    }
    let beta = (Interval::point(bn) / (Interval::ONE - Interval::point(e_norm))).sup();
    if !beta.is_finite() {
        return None;
    }
    let ball = Interval::new(-beta, beta)?;
    let r = mat_vec(e, &[ball; N]);
    Some(std::array::from_fn(|i| b[i] + r[i]))
}

/// Inverse of a float matrix by Gauss–Jordan elimination with partial pivoting;
/// `None` if a pivot is below `1e-300` or the result is not finite. (An estimate: used only
/// as a preconditioner, never as a bound.)
pub fn inverse<const N: usize>(m: &Mat<f64, N>) -> Option<Mat<f64, N>> {
    let mut a = *m;
    let mut inv: Mat<f64, N> =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if a[r][col].abs() > a[piv][col].abs() {
                piv = r;
            }
        }
        if !(a[piv][col].abs() > 1e-300) {
            return None;
        }
        a.swap(col, piv);
        inv.swap(col, piv);
        let p = a[col][col];
        for j in 0..N {
            a[col][j] /= p;
            inv[col][j] /= p;
        }
        for r in 0..N {
            if r != col {
                let f = a[r][col];
                if f != 0.0 {
                    for j in 0..N {
                        a[r][j] -= f * a[col][j];
                        inv[r][j] -= f * inv[col][j];
                    }
                }
            }
        }
    }
    if inv.iter().flatten().all(|x| x.is_finite()) {
        Some(inv)
    } else {
        None
    }
}

/// `a · b` for float matrices.
pub fn fmat_mul<const N: usize>(a: &Mat<f64, N>, b: &Mat<f64, N>) -> Mat<f64, N> {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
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
}
