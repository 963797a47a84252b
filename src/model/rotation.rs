//! Rotations and 3-vectors shared by the spatial models: the Tilt-and-Torsion rotation
//! ([`tt_rotation`], [`tt_angles`]), the Gibbs (Cayley) increments of the pose unknown
//! (`gibbs_increment_matrix`, `gibbs_increment`), and the small vector and matrix
//! products, generic over the number types of the models.

use crate::arith::scalar::{Base, Real, Scalar};

#[inline]
pub(crate) fn dot<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub(crate) fn cross<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> [S; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub(crate) fn lift3<S: Scalar>(v: &[S::Base; 3]) -> [S; 3] {
    [S::lift(v[0]), S::lift(v[1]), S::lift(v[2])]
}

pub(crate) fn mat_mul<B: Base>(a: &[[B; 3]; 3], b: &[[B; 3]; 3]) -> [[B; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

pub(crate) fn rz<B: Base>(s: B, c: B) -> [[B; 3]; 3] {
    let (o, l) = (B::cst(0.0), B::cst(1.0));
    [[c, -s, o], [s, c, o], [o, o, l]]
}

/// `R_S = Rz(φ) Ry(θ) Rz(σ − φ)` from Tilt-and-Torsion angles, computed as `A·Rz(σ)` with
/// `A = Rz(φ) Ry(θ) Rz(−φ)`, the rotation by `θ` about the horizontal axis
/// `k = (−sin φ, cos φ, 0)`: `A = I + sin θ [k]× + vers θ (k kᵀ − I)`, `vers θ = 2 sin²(θ/2)`.
/// Every φ-dependent entry of `A` carries a factor `sin θ` or `vers θ`, so over an interval of
/// φ at small tilt the enclosure stays narrow (the product `Rz(φ)·…·Rz(σ − φ)` would enclose
/// each factor over the whole φ range and lose the cancellation).
pub fn tt_rotation<B: Base>(pose: &[Real; 3]) -> [[B; 3]; 3] {
    tt_rotation_at(pose, 0)
}

/// [`tt_rotation`] for angles that are the pose coordinates `first..first + 3` (their index
/// for [`Base::pose_coordinate`]: derivatives with respect to the pose).
pub(crate) fn tt_rotation_at<B: Base>(pose: &[Real; 3], first: usize) -> [[B; 3]; 3] {
    let (s, c) = B::pose_coordinate(pose[0], first).sin_cos();
    let theta = B::pose_coordinate(pose[1], first + 1);
    let st = theta.sin_cos().0;
    // θ/2 exactly (halving a double or an interval's bounds is exact).
    let half = theta * B::cst(0.5);
    let v = B::cst(2.0) * half.sin_cos().0.sqr();
    let one = B::cst(1.0);
    let a = [
        [one - v * c.sqr(), -(v * s * c), st * c],
        [-(v * s * c), one - v * s.sqr(), st * s],
        [-(st * c), -(st * s), one - v],
    ];
    let (ss, cs) = B::pose_coordinate(pose[2], first + 2).sin_cos();
    mat_mul(&a, &rz(ss, cs))
}

/// Tilt-and-Torsion angles `(φ, θ, σ)` of a rotation `R_S` (φ = 0 when θ = 0).
pub fn tt_angles(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let st = r[0][2].hypot(r[1][2]);
    let theta = st.atan2(r[2][2]);
    if st < 1e-15 {
        // θ = 0: R = Rz(σ); θ = π: only σ − 2φ is defined, take φ = 0.
        return [0.0, theta, r[1][0].atan2(r[0][0])];
    }
    let phi = r[1][2].atan2(r[0][2]);
    let psi = r[2][1].atan2(-r[2][0]);
    [phi, theta, phi + psi]
}

/// The Tilt-and-Torsion angles of `R_S0 r`, `r` the rotation of Gibbs vector `g`: the actual
/// orientation for a pose increment `g` (estimate, for reports).
pub(crate) fn tt_actual_pose(rs0: &[[f64; 3]; 3], g: &[f64; 3]) -> [f64; 3] {
    let mut r = [[0.0; 3]; 3];
    for j in 0..3 {
        let mut e = [0.0; 3];
        e[j] = 1.0;
        let de = gibbs_increment(g, &e);
        for i in 0..3 {
            r[i][j] = e[i] + de[i];
        }
    }
    let rs1 = mat_mul(rs0, &r);
    tt_angles(&rs1)
}

/// `r − I` for the rotation `r` of Gibbs vector `g`: `2/(1 + |g|²)·([g]× + [g]×²)`, computed
/// once per evaluation and applied to every leg's axis.
#[inline]
pub(crate) fn gibbs_increment_matrix<S: Scalar>(g: &[S; 3]) -> [[S; 3]; 3] {
    let (g1, g2, g3) = (g[0], g[1], g[2]);
    let (s1, s2, s3) = (g1.sqr(), g2.sqr(), g3.sqr());
    let k = S::cst(2.0) / (S::cst(1.0) + s1 + s2 + s3);
    let (p12, p13, p23) = (g1 * g2, g1 * g3, g2 * g3);
    // [g]× + [g]×², with [g]×² = g gᵀ − |g|² I.
    let m = [
        [-(s2 + s3), p12 - g3, p13 + g2],
        [p12 + g3, -(s1 + s3), p23 - g1],
        [p13 - g2, p23 + g1, -(s1 + s2)],
    ];
    m.map(|row| row.map(|x| k * x))
}

/// `(r − I)v = 2(g×v + g×(g×v))/(1 + |g|²)` directly (the cheaper form in floating point).
#[inline]
pub(crate) fn gibbs_increment<S: Scalar>(g: &[S; 3], v: &[S; 3]) -> [S; 3] {
    let gv = cross(g, v);
    let ggv = cross(g, &gv);
    let k = S::cst(2.0) / (S::cst(1.0) + g[0].sqr() + g[1].sqr() + g[2].sqr());
    std::array::from_fn(|i| k * (gv[i] + ggv[i]))
}

/// `tan(x/2) = sin x / (2 + (cos x − 1))`, with no cancellation for small `x`
/// ([`Scalar::sin_vers_small`]).
#[inline]
fn half_tan<S: Scalar>(x: S) -> S {
    let (sn, vers) = x.sin_vers_small();
    sn / (S::cst(2.0) + vers)
}

/// The Gibbs vector of `rot(a)·rot(b)` (`rot` as in [`gibbs_increment_matrix`]): the
/// quaternions `(1, a)`, `(1, b)` multiply to `(1 − a·b, a + b + a×b)`, so it is
/// `(a + b + a×b)/(1 − a·b)`.
#[inline]
pub(crate) fn gibbs_compose<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> [S; 3] {
    let c = cross(a, b);
    let den = S::cst(1.0) - dot(a, b);
    std::array::from_fn(|i| (a[i] + b[i] + c[i]) / den)
}

/// The Gibbs vector of `rot(u)ᵀ·rot(u + d)` (the increment relative to `rot(u)` of
/// `rot(u + d)`): [`gibbs_compose`] of `−u` and `u + d`, `(d − u×d)/(1 + u·(u + d))`, with `d`
/// explicit (its derivatives in `u` carry the factor `d`).
#[inline]
pub(crate) fn gibbs_relative_increment<S: Scalar>(u: &[S; 3], d: &[S; 3]) -> [S; 3] {
    let c = cross(u, d);
    let ud: [S; 3] = std::array::from_fn(|i| u[i] + d[i]);
    let den = S::cst(1.0) + dot(u, &ud);
    std::array::from_fn(|i| (d[i] - c[i]) / den)
}

/// The Gibbs vector `u` of `R_S(p0)ᵀ R_S(p0 + s)` for Tilt-and-Torsion angles
/// `p0 = (φ0, θ0, σ0)` and an offset `s`, from `(sin(θ0/2), cos(θ0/2))` and
/// `(sin ψ0, cos ψ0)`, `ψ0 = σ0 − φ0`. Exact (no estimate): over an interval `s` it encloses
/// every increment.
///
/// With `R_S = Rz(φ) Ry(θ) Rz(σ − φ)`:
/// `R_S(p0)ᵀ R_S(p0 + s) = Rz(−ψ0) · [Ry(−θ0) · Rz(s1) Ry(θ0 + s2) Rz(−s1)] · Rz(ψ0) · Rz(s3)`.
/// The bracket is the composition of the tilts `Ry(−θ0)` (Gibbs `−τ e_y`, `τ = tan(θ0/2)`) and
/// `Rz(s1) Ry(θ0 + s2) Rz(−s1)` (Gibbs `τ'(−sin s1, cos s1, 0)`, `τ' = tan((θ0 + s2)/2)`):
/// `g = (−τ' sin s1, (τ' − τ) + τ'(cos s1 − 1), −τ τ' sin s1)/(1 + τ τ' cos s1)`, with
/// `τ' − τ = sin(s2/2)/(cos(θ0/2) cos((θ0 + s2)/2))`: every part of the numerator small
/// explicitly (of the size of `s`; of the size of `θ0·s1` in `φ`, so a wide azimuth range at a
/// small tilt stays narrow). The conjugation by `Rz(−ψ0)` rotates `g`, and
/// `u =` [`gibbs_compose`]`(Rz(−ψ0) g, tan(s3/2) e_z)`.
pub(crate) fn tt_pose_offset<S: Scalar>(
    half_tilt: [S::Base; 2],
    psi: [S::Base; 2],
    s: &[S; 3],
) -> [S; 3] {
    let one = S::cst(1.0);
    let (sh0, ch0) = (S::lift(half_tilt[0]), S::lift(half_tilt[1]));
    let (sp, cp) = (S::lift(psi[0]), S::lift(psi[1]));
    // (θ0 + s2)/2 from θ0/2 and s2/2 (halving is exact).
    let (sh, vh) = (s[1] * S::cst(0.5)).sin_vers_small();
    let ch = one + vh;
    let cb = ch0 * ch - sh0 * sh;
    let sb = sh0 * ch + ch0 * sh;
    let tau = sh0 / ch0;
    let tau1 = sb / cb;
    let dtau = sh / (ch0 * cb);
    let (s1, v1) = s[0].sin_vers_small();
    let den = one + tau * tau1 * (one + v1);
    let g = [
        -(tau1 * s1) / den,
        (dtau + tau1 * v1) / den,
        -(tau * tau1 * s1) / den,
    ];
    let h = [cp * g[0] + sp * g[1], cp * g[1] - sp * g[0], g[2]];
    let t3 = half_tan(s[2]);
    let zero = S::cst(0.0);
    gibbs_compose(&h, &[zero, zero, t3])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `Rz(φ) Ry(θ) Rz(σ − φ)` as the plain product of elementary rotations (floats).
    pub(crate) fn tt_product(p: &[f64; 3]) -> [[f64; 3]; 3] {
        let rz = |a: f64| {
            [
                [a.cos(), -a.sin(), 0.0],
                [a.sin(), a.cos(), 0.0],
                [0.0, 0.0, 1.0],
            ]
        };
        let ry = |a: f64| {
            [
                [a.cos(), 0.0, a.sin()],
                [0.0, 1.0, 0.0],
                [-a.sin(), 0.0, a.cos()],
            ]
        };
        let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())
            })
        };
        mul(mul(rz(p[0]), ry(p[1])), rz(p[2] - p[0]))
    }

    use crate::arith::interval::Interval;

    #[test]
    fn tt_rotation_encloses_the_product_and_keeps_the_phi_cancellation() {
        let product = |p: [f64; 3]| tt_product(&p);
        let boxes: [([f64; 3], [f64; 3]); 4] = [
            ([0.3, 0.2, 1.0], [0.3, 0.2, 1.0]),
            ([-2.0, 1.0, -0.5], [-1.9, 1.05, -0.45]),
            ([0.0, 0.0, 0.0], [std::f64::consts::TAU, 1e-3, 0.1]),
            ([1.0, 3.0, 2.0], [1.2, 3.1, 2.2]),
        ];
        for (lo, hi) in boxes {
            let pose: [Real; 3] =
                std::array::from_fn(|k| Real::from_interval(Interval::new(lo[k], hi[k]).unwrap()));
            let r = tt_rotation::<Interval>(&pose);
            let rf = tt_rotation::<f64>(&pose.map(|p| Real::from_f64(p.f)));
            for i in 0..=8 {
                let t = i as f64 / 8.0;
                let p: [f64; 3] = std::array::from_fn(|k| lo[k] + t * (hi[k] - lo[k]));
                let q = [p[0], lo[1] + (1.0 - t) * (hi[1] - lo[1]), p[2]];
                for pp in [p, q] {
                    let m = product(pp);
                    for a in 0..3 {
                        for b in 0..3 {
                            let e = r[a][b];
                            let tol = 1e-15;
                            assert!(
                                e.inf() - tol <= m[a][b] && m[a][b] <= e.sup() + tol,
                                "{pp:?} [{a}][{b}]: {} not in {e}",
                                m[a][b]
                            );
                        }
                    }
                }
            }
            if lo == hi {
                let m = product(lo);
                for a in 0..3 {
                    for b in 0..3 {
                        assert!(r[a][b].wid() < 1e-15 && (rf[a][b] - m[a][b]).abs() < 1e-15);
                    }
                }
            }
        }
        // Narrow over the whole circle of φ at θ ≤ 1e-3 (σ ∈ [0, 0.1]).
        let pose = [
            Real::from_interval(Interval::new(0.0, std::f64::consts::TAU).unwrap()),
            Real::from_interval(Interval::new(0.0, 1e-3).unwrap()),
            Real::from_interval(Interval::new(0.0, 0.1).unwrap()),
        ];
        let r = tt_rotation::<Interval>(&pose);
        let widest = r.iter().flatten().map(|e| e.wid()).fold(0.0, f64::max);
        assert!(widest < 0.11, "{widest}");
    }
}
