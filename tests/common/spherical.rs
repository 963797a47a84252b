//! An independent float implementation of the general spherical 3-RRR (`spherical-3rrr`),
//! written from MODELS.md separately from `robacc_verify::model::srrr3`: explicit rotation
//! matrices, the IK by its formula (`atan2` + `acos`), the DK by Newton on the rotation vector
//! (Rodrigues' formula, not Gibbs vectors) from the nominal pose, and the measures from the
//! matrix entries of `r = R_S0ᵀ R_S1` (MODELS.md's definitions, not the merits).
//!
//! Plain `f64`: good to about 1e-12 relative on the measures at well-conditioned poses (the
//! tests allow 1e-9).

#![allow(dead_code)]

/// A 3-vector.
pub type V3 = [f64; 3];
/// A 3×3 matrix, rows.
pub type M3 = [[f64; 3]; 3];

pub fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn unit(a: &V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

pub fn mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                c[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    c
}

pub fn mv(a: &M3, v: &V3) -> V3 {
    [dot(&a[0], v), dot(&a[1], v), dot(&a[2], v)]
}

pub fn tr(a: &M3) -> M3 {
    let mut t = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = a[j][i];
        }
    }
    t
}

pub fn rot_z(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

pub fn rot_y(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// Rotation by the angle `|w|` about `w` (Rodrigues).
pub fn rodrigues(w: &V3) -> M3 {
    let th = dot(w, w).sqrt();
    let k = if th > 0.0 {
        [w[0] / th, w[1] / th, w[2] / th]
    } else {
        [0.0; 3]
    };
    let (s, c) = th.sin_cos();
    let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let kx2 = mul(&kx, &kx);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = f64::from(u8::from(i == j)) + s * kx[i][j] + (1.0 - c) * kx2[i][j];
        }
    }
    r
}

/// `R_S = Rz(φ) Ry(θ) Rz(σ − φ)`.
pub fn tt(pose: &V3) -> M3 {
    mul(
        &mul(&rot_z(pose[0]), &rot_y(pose[1])),
        &rot_z(pose[2] - pose[0]),
    )
}

/// One leg, float data (not normalised).
#[derive(Clone, Debug)]
pub struct FLeg {
    pub u: V3,
    pub x: V3,
    pub a1: f64,
    pub a2: f64,
    pub v: V3,
    pub mode: f64,
}

/// A design in floats.
#[derive(Clone, Debug)]
pub struct FDesign {
    /// Axes x_S, y_S, z_S (base coordinates).
    pub frame: [V3; 3],
    pub legs: [FLeg; 3],
}

impl FDesign {
    /// `F = [x_S y_S z_S]` (columns), axes normalised.
    pub fn f(&self) -> M3 {
        let c = self.frame.map(|a| unit(&a));
        tr(&c)
    }

    /// The zero direction's normalised component orthogonal to `u`, and `u × x̂`.
    fn leg_frame(l: &FLeg) -> (V3, V3, V3) {
        let u = unit(&l.u);
        let k = dot(&l.x, &u);
        let x = unit(&[l.x[0] - k * u[0], l.x[1] - k * u[1], l.x[2] - k * u[2]]);
        (u, x, cross(&u, &x))
    }

    /// The intermediate axis `w_i(q)`.
    pub fn w(&self, i: usize, q: f64) -> V3 {
        let l = &self.legs[i];
        let (u, x, y) = Self::leg_frame(l);
        let (s1, c1) = l.a1.sin_cos();
        let (s, c) = q.sin_cos();
        std::array::from_fn(|j| c1 * u[j] + s1 * (c * x[j] + s * y[j]))
    }

    /// Platform axis `i` in the base frame for the tool orientation `R_S`.
    pub fn rv(&self, i: usize, rs: &M3) -> V3 {
        mv(&mul(&self.f(), rs), &unit(&self.legs[i].v))
    }

    /// IK by the formula, `None` when a leg cannot reach (|C| ≥ ρ).
    pub fn ik(&self, rs: &M3) -> Option<V3> {
        let mut q = [0.0; 3];
        for i in 0..3 {
            let l = &self.legs[i];
            let (u, x, y) = Self::leg_frame(l);
            let rv = self.rv(i, rs);
            let a = l.a1.sin() * dot(&x, &rv);
            let b = l.a1.sin() * dot(&y, &rv);
            let c = l.a2.cos() - l.a1.cos() * dot(&u, &rv);
            let rho = a.hypot(b);
            if !(c.abs() < rho) {
                return None;
            }
            q[i] = b.atan2(a) + l.mode * (c / rho).acos();
        }
        Some(q)
    }

    /// Constraint residuals `w_i(q_i)·(R v_i) − cos α2_i`.
    pub fn residual(&self, q: &V3, rs: &M3) -> V3 {
        std::array::from_fn(|i| dot(&self.w(i, q[i]), &self.rv(i, rs)) - self.legs[i].a2.cos())
    }

    /// DK by Newton from `R_S0` on the rotation vector of `r = R_S0ᵀ R_S`: returns `r`, or
    /// `None` when Newton does not converge (singular Jacobian, no solution nearby).
    pub fn dk_relative(&self, q: &V3, rs0: &M3) -> Option<M3> {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let f = self.f();
        // Newton until the step is at rounding level, then two polishing steps.
        let mut polish = 0;
        for _ in 0..60 {
            let rs = mul(rs0, &r);
            let g = self.residual(q, &rs);
            // d/dω of w·(F R_S0 r exp(ω) v) at ω = 0: (ω × v)·((F R_S0 r)ᵀ w) = ω·(v × (·)).
            let m = mul(&f, &rs);
            let jac: M3 = std::array::from_fn(|i| {
                let v = unit(&self.legs[i].v);
                cross(&v, &mv(&tr(&m), &self.w(i, q[i])))
            });
            let step = solve(&jac, &g.map(|x| -x))?;
            let n = dot(&step, &step).sqrt();
            if !n.is_finite() || n > 1.0 {
                return None;
            }
            r = mul(&r, &rodrigues(&step));
            if n < 1e-12 {
                polish += 1;
                if polish == 3 {
                    return Some(r);
                }
            }
        }
        None
    }

    /// Tilt and torsion (MODELS.md) of the DK solution at joints `q0 + t`, relative to `R_S0`.
    pub fn measures(&self, q0: &V3, rs0: &M3, t: &V3) -> Option<[f64; 2]> {
        let q = [q0[0] + t[0], q0[1] + t[1], q0[2] + t[2]];
        let r = self.dk_relative(&q, rs0)?;
        Some(tilt_torsion(&r))
    }
}

/// `α = asin(√(r13² + r23²))` (α < 90°, else `acos r33`), `β = |atan2(r21 − r12, r11 + r22)|`.
pub fn tilt_torsion(r: &M3) -> [f64; 2] {
    let s = r[0][2].hypot(r[1][2]);
    let alpha = if r[2][2] > 0.0 {
        s.min(1.0).asin()
    } else {
        r[2][2].max(-1.0).acos()
    };
    let beta = (r[1][0] - r[0][1]).atan2(r[0][0] + r[1][1]).abs();
    [alpha, beta]
}

/// Cramer's rule; `None` when nearly singular.
pub fn solve(m: &M3, b: &V3) -> Option<V3> {
    let det = dot(&m[0], &cross(&m[1], &m[2]));
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    if !(det.abs() > 1e-14 * scale.powi(3)) {
        return None;
    }
    let c0 = [m[0][0], m[1][0], m[2][0]];
    let c1 = [m[0][1], m[1][1], m[2][1]];
    let c2 = [m[0][2], m[1][2], m[2][2]];
    let d = |a: &V3, b: &V3, c: &V3| dot(a, &cross(b, c));
    Some([
        d(b, &c1, &c2) / det,
        d(&c0, b, &c2) / det,
        d(&c0, &c1, b) / det,
    ])
}
