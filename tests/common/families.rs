//! Independent plain-f64 kinematics of the planar design families, written from the formulas
//! of the README ("The robots and their conventions") ("Design files") and nothing else: absolute coordinates (no
//! increments), the constraints and inverse kinematics as printed there, direct kinematics
//! by Newton's method with a central-difference Jacobian, followed along a straight path in
//! joint space from the nominal pose so that it stays on the nominal pose's branch. It never
//! calls the library's models or solver: [`planar_of`] only reads a design's values.
#![allow(dead_code)]

use robacc_verify::design::{Design, Geometry};
use robacc_verify::Real;

/// A planar family's geometry, in plain floats.
#[derive(Clone, Debug)]
pub enum Planar {
    /// `3rpr`: base points, platform points.
    Rpr { a: [[f64; 2]; 3], b: [[f64; 2]; 3] },
    /// `3rpr-prismatic`: base points, platform points.
    RprPrismatic { a: [[f64; 2]; 3], b: [[f64; 2]; 3] },
    /// `3prr`: guide origins, guide directions (any length), link lengths, platform points,
    /// modes.
    Prr {
        g: [[f64; 2]; 3],
        t: [[f64; 2]; 3],
        l: [f64; 3],
        c: [[f64; 2]; 3],
        s: [f64; 3],
    },
    /// `3rrr`: base joints, proximal and distal lengths, platform joints, modes.
    Rrr {
        a: [[f64; 2]; 3],
        l1: [f64; 3],
        l2: [f64; 3],
        b: [[f64; 2]; 3],
        s: [f64; 3],
    },
}

/// The independent float geometry of a planar design (from the design's exact values'
/// float estimates).
pub fn planar_of(d: &Design) -> Planar {
    let f2 = |p: [Real; 2]| [p[0].f, p[1].f];
    match &d.geometry {
        Geometry::Rpr3(m) => Planar::Rpr {
            a: m.base.map(f2),
            b: m.platform.map(f2),
        },
        Geometry::Rpr3Prismatic(m) => Planar::RprPrismatic {
            a: m.base.map(f2),
            b: m.platform.map(f2),
        },
        Geometry::Prr3(m) => Planar::Prr {
            g: std::array::from_fn(|i| f2(m.legs[i].guide_origin)),
            t: std::array::from_fn(|i| f2(m.legs[i].guide_direction)),
            l: std::array::from_fn(|i| m.legs[i].length.f),
            c: std::array::from_fn(|i| f2(m.legs[i].platform)),
            s: std::array::from_fn(|i| f64::from(m.legs[i].mode)),
        },
        Geometry::Rrr3(m) => Planar::Rrr {
            a: std::array::from_fn(|i| f2(m.legs[i].base)),
            l1: std::array::from_fn(|i| m.legs[i].proximal.f),
            l2: std::array::from_fn(|i| m.legs[i].distal.f),
            b: std::array::from_fn(|i| f2(m.legs[i].platform)),
            s: std::array::from_fn(|i| f64::from(m.legs[i].mode)),
        },
        Geometry::Spherical3rrr(_) | Geometry::GoughStewart(_) => panic!("not planar"),
    }
}

fn plat(p: &[f64; 3], b: [f64; 2]) -> [f64; 2] {
    let (s, c) = p[2].sin_cos();
    [p[0] + c * b[0] - s * b[1], p[1] + s * b[0] + c * b[1]]
}

fn unit(t: [f64; 2]) -> [f64; 2] {
    let n = t[0].hypot(t[1]);
    [t[0] / n, t[1] / n]
}

impl Planar {
    /// Inverse kinematics (MODELS.md's formulas); `None` where the leg cannot reach.
    pub fn ik(&self, p: &[f64; 3]) -> Option<[f64; 3]> {
        let mut q = [0.0; 3];
        for i in 0..3 {
            q[i] = match self {
                Planar::Rpr { a, b } => {
                    let bb = plat(p, b[i]);
                    (bb[1] - a[i][1]).atan2(bb[0] - a[i][0])
                }
                Planar::RprPrismatic { a, b } => {
                    let bb = plat(p, b[i]);
                    (bb[0] - a[i][0]).hypot(bb[1] - a[i][1])
                }
                Planar::Prr { g, t, l, c, s } => {
                    let th = unit(t[i]);
                    let nh = [-th[1], th[0]];
                    let cc = plat(p, c[i]);
                    let d = [cc[0] - g[i][0], cc[1] - g[i][1]];
                    let nd = nh[0] * d[0] + nh[1] * d[1];
                    let disc = l[i] * l[i] - nd * nd;
                    if disc < 0.0 {
                        return None;
                    }
                    th[0] * d[0] + th[1] * d[1] + s[i] * disc.sqrt()
                }
                Planar::Rrr { a, l1, l2, b, s } => {
                    let bb = plat(p, b[i]);
                    let d = [bb[0] - a[i][0], bb[1] - a[i][1]];
                    let dn = d[0].hypot(d[1]);
                    let c = (dn * dn + l1[i] * l1[i] - l2[i] * l2[i]) / (2.0 * l1[i] * dn);
                    if c.abs() > 1.0 {
                        return None;
                    }
                    let mut q = d[1].atan2(d[0]) + s[i] * c.acos();
                    if q > std::f64::consts::PI {
                        q -= std::f64::consts::TAU;
                    } else if q <= -std::f64::consts::PI {
                        q += std::f64::consts::TAU;
                    }
                    q
                }
            };
        }
        Some(q)
    }

    /// The constraints `F(p, q) = 0` in absolute coordinates.
    pub fn constraints(&self, p: &[f64; 3], q: &[f64; 3]) -> [f64; 3] {
        self.constraints_c(p, q, &[[[0.0; 2]; 2]; 3])
    }

    /// The constraints with the centres of the passive joints displaced (base frame) by
    /// `clear[i] = [base-side joint, platform joint]` (the base-side one: `3rpr-prismatic`'s
    /// `A_i`, `3prr`'s slider joint, `3rrr`'s elbow; `3rpr` has only the platform one).
    pub fn constraints_c(
        &self,
        p: &[f64; 3],
        q: &[f64; 3],
        clear: &[[[f64; 2]; 2]; 3],
    ) -> [f64; 3] {
        let add = |u: [f64; 2], v: [f64; 2]| [u[0] + v[0], u[1] + v[1]];
        std::array::from_fn(|i| match self {
            Planar::Rpr { a, b } => {
                let bb = add(plat(p, b[i]), clear[i][1]);
                let (sq, cq) = q[i].sin_cos();
                (bb[0] - a[i][0]) * sq - (bb[1] - a[i][1]) * cq
            }
            Planar::RprPrismatic { a, b } => {
                let bb = add(plat(p, b[i]), clear[i][1]);
                let aa = add(a[i], clear[i][0]);
                let (dx, dy) = (bb[0] - aa[0], bb[1] - aa[1]);
                dx * dx + dy * dy - q[i] * q[i]
            }
            Planar::Prr { g, t, l, c, .. } => {
                let th = unit(t[i]);
                let cc = add(plat(p, c[i]), clear[i][1]);
                let (dx, dy) = (
                    cc[0] - g[i][0] - q[i] * th[0] - clear[i][0][0],
                    cc[1] - g[i][1] - q[i] * th[1] - clear[i][0][1],
                );
                dx * dx + dy * dy - l[i] * l[i]
            }
            Planar::Rrr { a, l1, l2, b, .. } => {
                let bb = add(plat(p, b[i]), clear[i][1]);
                let (sq, cq) = q[i].sin_cos();
                let (dx, dy) = (
                    bb[0] - a[i][0] - l1[i] * cq - clear[i][0][0],
                    bb[1] - a[i][1] - l1[i] * sq - clear[i][0][1],
                );
                dx * dx + dy * dy - l2[i] * l2[i]
            }
        })
    }

    /// Direct kinematics of the geometry with joint clearances `clear` at joints `q0 + t`,
    /// continued from `p0` (as [`Planar::dk`]).
    pub fn dk_c(
        &self,
        p0: &[f64; 3],
        q0: &[f64; 3],
        t: &[f64; 3],
        clear: &[[[f64; 2]; 2]; 3],
    ) -> Option<[f64; 3]> {
        let mut p = *p0;
        for step in 1..=8 {
            let s = step as f64 / 8.0;
            let q: [f64; 3] = std::array::from_fn(|k| q0[k] + s * t[k]);
            let c = clear.map(|l| l.map(|v| [s * v[0], s * v[1]]));
            p = self.newton_with(&q, p, &c)?;
        }
        Some(p)
    }

    /// Newton's method for `F(p, q) = 0` from `p`, with a central-difference Jacobian.
    pub fn newton(&self, q: &[f64; 3], p: [f64; 3]) -> Option<[f64; 3]> {
        self.newton_with(q, p, &[[[0.0; 2]; 2]; 3])
    }

    fn newton_with(
        &self,
        q: &[f64; 3],
        mut p: [f64; 3],
        clear: &[[[f64; 2]; 2]; 3],
    ) -> Option<[f64; 3]> {
        for _ in 0..30 {
            let f = self.constraints_c(&p, q, clear);
            let mut j = [[0.0; 3]; 3];
            for k in 0..3 {
                let h = 1e-7;
                let (mut pp, mut pm) = (p, p);
                pp[k] += h;
                pm[k] -= h;
                let (fp, fm) = (
                    self.constraints_c(&pp, q, clear),
                    self.constraints_c(&pm, q, clear),
                );
                for i in 0..3 {
                    j[i][k] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            let dp = solve3(j, f)?;
            for k in 0..3 {
                p[k] -= dp[k];
            }
            if dp.iter().all(|x| x.abs() < 1e-17) {
                break;
            }
        }
        let f = self.constraints_c(&p, q, clear);
        f.iter().all(|x| x.abs() < 1e-13).then_some(p)
    }

    /// Direct kinematics at joints `q0 + t` on the branch through the nominal pose `p0`:
    /// Newton continued along `q0 + s·t`, `s = 1/4, 1/2, 3/4, 1`.
    pub fn dk(&self, p0: &[f64; 3], q0: &[f64; 3], t: &[f64; 3]) -> Option<[f64; 3]> {
        let mut p = *p0;
        for step in 1..=4 {
            let s = step as f64 / 4.0;
            let q: [f64; 3] = std::array::from_fn(|k| q0[k] + s * t[k]);
            p = self.newton(&q, p)?;
        }
        Some(p)
    }

    /// `(position error, orientation error)` at offsets `t` (MODELS.md's measures).
    pub fn errors(&self, p0: &[f64; 3], q0: &[f64; 3], t: &[f64; 3]) -> Option<[f64; 2]> {
        let p = self.dk(p0, q0, t)?;
        Some([(p[0] - p0[0]).hypot(p[1] - p0[1]), (p[2] - p0[2]).abs()])
    }
}

/// Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let piv = (c..3).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            for k in c..3 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}
