//! Independent float kinematics of Gough–Stewart platforms, written from the README ("The
//! hexapod"), not from the library: inverse kinematics `q_i = |p + R b_i − A_i|` with
//! `R = Rz(φ) Ry(θ) Rz(σ − φ)`, direct kinematics by Newton's method on `(p, R)` with the
//! rotation updated by the exponential map (no angle parameterisation, so no trouble at
//! θ = 0), and the error measures of `R0ᵀR1` by their matrix definitions.
#![allow(dead_code)]

/// A 3-vector.
pub type V3 = [f64; 3];
/// A 3×3 matrix, row-major.
pub type M3 = [[f64; 3]; 3];

/// A Gough–Stewart geometry: base joints, platform joints in the tool frame.
#[derive(Clone, Debug)]
pub struct Hexa {
    pub a: [V3; 6],
    pub b: [V3; 6],
}

/// The reference hexapod of the README.
pub fn reference() -> Hexa {
    let a = [10.0f64, 110.0, 130.0, 230.0, 250.0, 350.0];
    let c = [50.0f64, 70.0, 170.0, 190.0, 290.0, 310.0];
    Hexa {
        a: a.map(|x| [0.5 * x.to_radians().cos(), 0.5 * x.to_radians().sin(), 0.0]),
        b: c.map(|x| [0.3 * x.to_radians().cos(), 0.3 * x.to_radians().sin(), 0.0]),
    }
}

fn mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn mv(a: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(v: &V3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn rz(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn ry(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// `Rz(φ) Ry(θ) Rz(σ − φ)`.
pub fn tt(phi: f64, theta: f64, sigma: f64) -> M3 {
    mul(&mul(&rz(phi), &ry(theta)), &rz(sigma - phi))
}

/// Rodrigues: the rotation `exp([w]×)`.
fn expm(w: &V3) -> M3 {
    let th = norm(w);
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let k2 = mul(&k, &k);
    let (a, b) = if th < 1e-8 {
        (1.0 - th * th / 6.0, 0.5 - th * th / 24.0)
    } else {
        (th.sin() / th, (1.0 - th.cos()) / (th * th))
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| f64::from(u8::from(i == j)) + a * k[i][j] + b * k2[i][j])
    })
}

/// A pose as position and rotation.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    pub p: V3,
    pub r: M3,
}

/// The pose of `(x, y, z, φ, θ, σ)`.
pub fn pose(x: [f64; 6]) -> Pose {
    Pose {
        p: [x[0], x[1], x[2]],
        r: tt(x[3], x[4], x[5]),
    }
}

impl Hexa {
    /// Leg vectors `p + R b_i − A_i`.
    fn legs(&self, x: &Pose) -> [V3; 6] {
        std::array::from_fn(|i| {
            let rb = mv(&x.r, &self.b[i]);
            std::array::from_fn(|k| x.p[k] + rb[k] - self.a[i][k])
        })
    }

    /// Inverse kinematics: the leg lengths.
    pub fn ik(&self, x: &Pose) -> [f64; 6] {
        self.legs(x).map(|l| norm(&l))
    }

    /// Direct kinematics by Newton from `start`: the pose with leg lengths `q`, or `None` if
    /// Newton does not converge (to 1e-15 m in the leg lengths).
    pub fn dk(&self, q: &[f64; 6], start: &Pose) -> Option<Pose> {
        let mut x = *start;
        for _ in 0..60 {
            let legs = self.legs(&x);
            let mut jac = [[0.0; 6]; 6];
            let mut res = [0.0; 6];
            for i in 0..6 {
                let len = norm(&legs[i]);
                let u = legs[i].map(|v| v / len);
                let rb = mv(&x.r, &self.b[i]);
                let m = cross(&rb, &u);
                jac[i] = [u[0], u[1], u[2], m[0], m[1], m[2]];
                res[i] = len - q[i];
            }
            let step = solve6(jac, res)?;
            x.p = std::array::from_fn(|k| x.p[k] - step[k]);
            x.r = mul(&expm(&[-step[3], -step[4], -step[5]]), &x.r);
            let sn = step.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if sn < 1e-16 {
                let r = self.ik(&x);
                let ok = (0..6).all(|i| (r[i] - q[i]).abs() < 1e-15);
                return ok.then_some(x);
            }
        }
        let r = self.ik(&x);
        (0..6).all(|i| (r[i] - q[i]).abs() < 2e-15).then_some(x)
    }

    /// Determinant of the pose Jacobian `∂q/∂(p, ω)` at a pose (zero on Type 2 singularities).
    pub fn det(&self, x: &Pose) -> f64 {
        let legs = self.legs(x);
        let mut jac = [[0.0; 6]; 6];
        for i in 0..6 {
            let len = norm(&legs[i]);
            let u = legs[i].map(|v| v / len);
            let m = cross(&mv(&x.r, &self.b[i]), &u);
            jac[i] = [u[0], u[1], u[2], m[0], m[1], m[2]];
        }
        det6(jac)
    }
}

/// Gaussian elimination with partial pivoting.
fn solve6(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> Option<[f64; 6]> {
    for c in 0..6 {
        let p = (c..6).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..6 {
            let f = a[r][c] / a[c][c];
            for k in c..6 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 6];
    for c in (0..6).rev() {
        let s: f64 = (c + 1..6).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

fn det6(mut a: [[f64; 6]; 6]) -> f64 {
    let mut det = 1.0;
    for c in 0..6 {
        let p = (c..6)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        if a[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            a.swap(c, p);
            det = -det;
        }
        det *= a[c][c];
        for r in c + 1..6 {
            let f = a[r][c] / a[c][c];
            for k in c..6 {
                a[r][k] -= f * a[c][k];
            }
        }
    }
    det
}

/// Position error, tilt and torsion of `x1` relative to `x0` (matrix definitions of the
/// README: `r = R0ᵀR1`, `α = atan2(√(r13² + r23²), r33)`, `β = |atan2(r21 − r12, r11 + r22)|`).
pub fn errors(x0: &Pose, x1: &Pose) -> [f64; 3] {
    let dp: V3 = std::array::from_fn(|k| x1.p[k] - x0.p[k]);
    let r = mul(&transpose(&x0.r), &x1.r);
    let alpha = r[0][2].hypot(r[1][2]).atan2(r[2][2]);
    let beta = (r[1][0] - r[0][1]).atan2(r[0][0] + r[1][1]).abs();
    [norm(&dp), alpha, beta]
}

/// A small deterministic generator (xorshift), for reproducible samples.
pub struct Rng(pub u64);

impl Rng {
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Joint offsets to sample in the box `|t_k| ≤ eps`: the 64 corners, `per_edge` interior
/// points on each of the 192 edges, and `inside` random interior points.
pub fn box_points(eps: f64, per_edge: usize, inside: usize, rng: &mut Rng) -> Vec<[f64; 6]> {
    let mut out = Vec::new();
    for mask in 0..64usize {
        out.push(std::array::from_fn(|k| {
            if mask >> k & 1 == 1 {
                eps
            } else {
                -eps
            }
        }));
    }
    for free in 0..6 {
        for mask in 0..64usize {
            if mask >> free & 1 == 1 {
                continue;
            }
            for j in 1..=per_edge {
                let h = -eps + 2.0 * eps * j as f64 / (per_edge + 1) as f64;
                out.push(std::array::from_fn(|k| {
                    if k == free {
                        h
                    } else if mask >> k & 1 == 1 {
                        eps
                    } else {
                        -eps
                    }
                }));
            }
        }
    }
    for _ in 0..inside {
        out.push(std::array::from_fn(|_| rng.range(-eps, eps)));
    }
    out
}

/// The sampled maximum of each measure (position, tilt, torsion) over offsets `pts` around the
/// nominal pose `x0` (`None` if a direct kinematics fails).
pub fn sampled_max(h: &Hexa, x0: &Pose, pts: &[[f64; 6]]) -> Option<[f64; 3]> {
    let q0 = h.ik(x0);
    let mut best = [0.0f64; 3];
    for t in pts {
        let q: [f64; 6] = std::array::from_fn(|i| q0[i] + t[i]);
        let x1 = h.dk(&q, x0)?;
        let e = errors(x0, &x1);
        for k in 0..3 {
            best[k] = best[k].max(e[k]);
        }
    }
    Some(best)
}
