//! Spatial algebra over the expression graph: 3-vectors, rotations, motion and force vectors,
//! rigid-body inertias and Plücker transforms whose entries are graph nodes.
//!
//! Everything is kept in 3-vector form (angular and linear parts apart, inertias as mass,
//! first moment and rotational inertia about the frame origin) so that the constructors of
//! [`Graph`] see the zeros and ones of sparse joint transforms and fold them away.

use crate::expr::{Graph, Id};

/// A 3-vector of expressions.
pub type Vec3 = [Id; 3];
/// A 3×3 matrix of expressions, row-major.
pub type Mat3 = [[Id; 3]; 3];

pub fn zero3(g: &Graph) -> Vec3 {
    [g.zero(); 3]
}

pub fn add3(g: &mut Graph, a: &Vec3, b: &Vec3) -> Vec3 {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

pub fn sub3(g: &mut Graph, a: &Vec3, b: &Vec3) -> Vec3 {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1]), g.sub(a[2], b[2])]
}

pub fn scale3(g: &mut Graph, s: Id, a: &Vec3) -> Vec3 {
    [g.mul(s, a[0]), g.mul(s, a[1]), g.mul(s, a[2])]
}

pub fn dot3(g: &mut Graph, a: &Vec3, b: &Vec3) -> Id {
    g.dot(a, b)
}

pub fn cross(g: &mut Graph, a: &Vec3, b: &Vec3) -> Vec3 {
    let component = |g: &mut Graph, i: usize, j: usize| {
        let x = g.mul(a[i], b[j]);
        let y = g.mul(a[j], b[i]);
        g.sub(x, y)
    };
    [component(g, 1, 2), component(g, 2, 0), component(g, 0, 1)]
}

pub fn mat_vec(g: &mut Graph, m: &Mat3, v: &Vec3) -> Vec3 {
    [g.dot(&m[0], v), g.dot(&m[1], v), g.dot(&m[2], v)]
}

/// `mᵀ v`.
pub fn mat_t_vec(g: &mut Graph, m: &Mat3, v: &Vec3) -> Vec3 {
    let column = |g: &mut Graph, j: usize| {
        let col = [m[0][j], m[1][j], m[2][j]];
        g.dot(&col, v)
    };
    [column(g, 0), column(g, 1), column(g, 2)]
}

pub fn mat_mul(g: &mut Graph, a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[g.zero(); 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let col = [b[0][j], b[1][j], b[2][j]];
            *entry = g.dot(&a[i], &col);
        }
    }
    out
}

/// A spatial motion vector (angular velocity, linear velocity of the frame origin).
#[derive(Clone, Copy)]
pub struct Motion {
    pub ang: Vec3,
    pub lin: Vec3,
}

/// A spatial force (moment about the frame origin, force).
#[derive(Clone, Copy)]
pub struct Force {
    pub ang: Vec3,
    pub lin: Vec3,
}

impl Motion {
    pub fn zero(g: &Graph) -> Motion {
        Motion {
            ang: zero3(g),
            lin: zero3(g),
        }
    }

    pub fn add(&self, g: &mut Graph, other: &Motion) -> Motion {
        Motion {
            ang: add3(g, &self.ang, &other.ang),
            lin: add3(g, &self.lin, &other.lin),
        }
    }

    pub fn scale(&self, g: &mut Graph, s: Id) -> Motion {
        Motion {
            ang: scale3(g, s, &self.ang),
            lin: scale3(g, s, &self.lin),
        }
    }

    /// The motion cross product `self × m` (Featherstone's crm).
    pub fn cross_motion(&self, g: &mut Graph, m: &Motion) -> Motion {
        let ang = cross(g, &self.ang, &m.ang);
        let a = cross(g, &self.ang, &m.lin);
        let b = cross(g, &self.lin, &m.ang);
        Motion {
            ang,
            lin: add3(g, &a, &b),
        }
    }

    /// The force cross product `self ×* f` (Featherstone's crf): (ω × n + u × f, ω × f).
    pub fn cross_force(&self, g: &mut Graph, f: &Force) -> Force {
        let wn = cross(g, &self.ang, &f.ang);
        let uf = cross(g, &self.lin, &f.lin);
        Force {
            ang: add3(g, &wn, &uf),
            lin: cross(g, &self.ang, &f.lin),
        }
    }

    /// The power `selfᵀ f`.
    pub fn dot_force(&self, g: &mut Graph, f: &Force) -> Id {
        let a = dot3(g, &self.ang, &f.ang);
        let b = dot3(g, &self.lin, &f.lin);
        g.add(a, b)
    }
}

impl Force {
    pub fn zero(g: &Graph) -> Force {
        Force {
            ang: zero3(g),
            lin: zero3(g),
        }
    }

    pub fn add(&self, g: &mut Graph, other: &Force) -> Force {
        Force {
            ang: add3(g, &self.ang, &other.ang),
            lin: add3(g, &self.lin, &other.lin),
        }
    }

    pub fn scale(&self, g: &mut Graph, s: Id) -> Force {
        Force {
            ang: scale3(g, s, &self.ang),
            lin: scale3(g, s, &self.lin),
        }
    }
}

/// A symmetric 3×3 matrix stored by its six distinct entries (xx, yy, zz, xy, xz, yz).
#[derive(Clone, Copy)]
pub struct Sym3 {
    pub xx: Id,
    pub yy: Id,
    pub zz: Id,
    pub xy: Id,
    pub xz: Id,
    pub yz: Id,
}

impl Sym3 {
    pub fn full(&self) -> Mat3 {
        [
            [self.xx, self.xy, self.xz],
            [self.xy, self.yy, self.yz],
            [self.xz, self.yz, self.zz],
        ]
    }

    pub fn from_full(m: &Mat3) -> Sym3 {
        Sym3 {
            xx: m[0][0],
            yy: m[1][1],
            zz: m[2][2],
            xy: m[0][1],
            xz: m[0][2],
            yz: m[1][2],
        }
    }

    /// ½ tr of the matrix (a constant for a body's own inertia).
    pub fn half_trace(&self, g: &mut Graph) -> Id {
        let t = g.sum(&[self.xx, self.yy, self.zz]);
        let half = g.constant(0.5);
        g.mul(half, t)
    }

    pub fn mul_vec(&self, g: &mut Graph, v: &Vec3) -> Vec3 {
        mat_vec(g, &self.full(), v)
    }

    pub fn add(&self, g: &mut Graph, o: &Sym3) -> Sym3 {
        Sym3 {
            xx: g.add(self.xx, o.xx),
            yy: g.add(self.yy, o.yy),
            zz: g.add(self.zz, o.zz),
            xy: g.add(self.xy, o.xy),
            xz: g.add(self.xz, o.xz),
            yz: g.add(self.yz, o.yz),
        }
    }
}

/// A rigid-body inertia by its ten parameters, about the frame origin: mass m, first moment
/// h = m·c and rotational inertia Ī about the origin. Linear in the parameters, so numeric
/// zeros of a URDF fold away.
#[derive(Clone, Copy)]
pub struct RigidInertia {
    pub mass: Id,
    pub moment: Vec3,
    pub rot: Sym3,
}

impl RigidInertia {
    /// `I v` = (Ī ω + h × u, m u − h × ω).
    pub fn apply(&self, g: &mut Graph, v: &Motion) -> Force {
        let iw = self.rot.mul_vec(g, &v.ang);
        let hu = cross(g, &self.moment, &v.lin);
        let mu = scale3(g, self.mass, &v.lin);
        let hw = cross(g, &self.moment, &v.ang);
        Force {
            ang: add3(g, &iw, &hu),
            lin: sub3(g, &mu, &hw),
        }
    }

    pub fn add(&self, g: &mut Graph, o: &RigidInertia) -> RigidInertia {
        RigidInertia {
            mass: g.add(self.mass, o.mass),
            moment: add3(g, &self.moment, &o.moment),
            rot: self.rot.add(g, &o.rot),
        }
    }
}

/// A general symmetric spatial inertia (an articulated-body inertia, Featherstone RBDA §7.2),
/// about the frame origin, in the block form `[[A, B], [Bᵀ, C]]` acting on (ω, u): the
/// symmetric angular block A, the general coupling block B and the symmetric linear block C.
/// A rigid body is the special case A = Ī, B = \[h\]×, C = m 1.
#[derive(Clone, Copy)]
pub struct ArticulatedInertia {
    pub ang: Sym3,
    pub coupling: Mat3,
    pub lin: Sym3,
}

impl ArticulatedInertia {
    pub fn from_rigid(g: &mut Graph, inertia: &RigidInertia) -> ArticulatedInertia {
        let zero = g.zero();
        let [hx, hy, hz] = inertia.moment;
        let (nx, ny, nz) = (g.neg(hx), g.neg(hy), g.neg(hz));
        let m = inertia.mass;
        ArticulatedInertia {
            ang: inertia.rot,
            coupling: [[zero, nz, hy], [hz, zero, nx], [ny, hx, zero]],
            lin: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                xy: zero,
                xz: zero,
                yz: zero,
            },
        }
    }

    /// `I v` = (A ω + B u, Bᵀ ω + C u).
    pub fn apply(&self, g: &mut Graph, v: &Motion) -> Force {
        let aw = self.ang.mul_vec(g, &v.ang);
        let bu = mat_vec(g, &self.coupling, &v.lin);
        let btw = mat_t_vec(g, &self.coupling, &v.ang);
        let cu = self.lin.mul_vec(g, &v.lin);
        Force {
            ang: add3(g, &aw, &bu),
            lin: add3(g, &btw, &cu),
        }
    }

    pub fn add(&self, g: &mut Graph, o: &ArticulatedInertia) -> ArticulatedInertia {
        let mut coupling = self.coupling;
        for (row, other) in coupling.iter_mut().zip(&o.coupling) {
            *row = add3(g, row, other);
        }
        ArticulatedInertia {
            ang: self.ang.add(g, &o.ang),
            coupling,
            lin: self.lin.add(g, &o.lin),
        }
    }

    /// `self − w uᵀ` for a force `w` that is a multiple of `u` (so the result is symmetric and
    /// only the upper triangles of A and C are formed): the articulated-body update
    /// I^A − U D⁻¹ Uᵀ with w = U D⁻¹.
    pub fn sub_outer(&self, g: &mut Graph, w: &Force, u: &Force) -> ArticulatedInertia {
        let sub = |g: &mut Graph, m: &Sym3, a: &Vec3, b: &Vec3| {
            let mut full = m.full();
            for i in 0..3 {
                for j in i..3 {
                    let p = g.mul(a[i], b[j]);
                    full[i][j] = g.sub(full[i][j], p);
                }
            }
            Sym3::from_full(&full)
        };
        let mut coupling = self.coupling;
        for (i, row) in coupling.iter_mut().enumerate() {
            let p = scale3(g, w.ang[i], &u.lin);
            *row = sub3(g, row, &p);
        }
        ArticulatedInertia {
            ang: sub(g, &self.ang, &w.ang, &u.ang),
            coupling,
            lin: sub(g, &self.lin, &w.lin, &u.lin),
        }
    }
}

impl ArticulatedInertia {
    /// The same inertia with row and column `k` of the 6×6 matrix (0–2 angular, 3–5 linear)
    /// set to exactly zero: for a joint whose motion subspace is the coordinate direction k,
    /// I^a S = U − U D⁻¹ D = 0, which the graph cannot see by itself.
    pub fn without_coordinate(&self, g: &Graph, k: usize) -> ArticulatedInertia {
        let zero = g.zero();
        let clear = |m: &Sym3, l: usize| {
            let mut full = m.full();
            full[l] = [zero; 3];
            for row in &mut full {
                row[l] = zero;
            }
            Sym3::from_full(&full)
        };
        let mut out = *self;
        if k < 3 {
            out.ang = clear(&self.ang, k);
            out.coupling[k] = [zero; 3];
        } else {
            out.lin = clear(&self.lin, k - 3);
            for row in &mut out.coupling {
                row[k - 3] = zero;
            }
        }
        out
    }
}

/// `[r]× m`, column by column.
fn cross_columns(g: &mut Graph, r: &Vec3, m: &Mat3) -> Mat3 {
    let columns: [Vec3; 3] = std::array::from_fn(|j| {
        let col = [m[0][j], m[1][j], m[2][j]];
        cross(g, r, &col)
    });
    transpose(&columns)
}

/// `Eᵀ m E`.
fn rotate_back(g: &mut Graph, e: &Mat3, m: &Mat3) -> Mat3 {
    let me = mat_mul(g, m, e);
    mat_mul(g, &transpose(e), &me)
}

/// A frame change from a parent frame λ to a child frame i: `x_λ = Eᵀ x_i + r`
/// (E rotates parent coordinates into child coordinates; r is the child origin in λ).
#[derive(Clone, Copy)]
pub struct Transform {
    pub e: Mat3,
    pub r: Vec3,
}

impl Transform {
    /// Motion vector from parent to child coordinates: (E ω, E (u − r × ω)).
    pub fn apply_motion(&self, g: &mut Graph, m: &Motion) -> Motion {
        let rw = cross(g, &self.r, &m.ang);
        let u = sub3(g, &m.lin, &rw);
        Motion {
            ang: mat_vec(g, &self.e, &m.ang),
            lin: mat_vec(g, &self.e, &u),
        }
    }

    /// Force from child to parent coordinates: (Eᵀ n + r × Eᵀ f, Eᵀ f).
    pub fn apply_force_back(&self, g: &mut Graph, f: &Force) -> Force {
        let lin = mat_t_vec(g, &self.e, &f.lin);
        let n = mat_t_vec(g, &self.e, &f.ang);
        let rf = cross(g, &self.r, &lin);
        Force {
            ang: add3(g, &n, &rf),
            lin,
        }
    }

    /// A child-frame inertia in parent coordinates: with R = Eᵀ and y = R h,
    /// h_λ = y + m r and Ī_λ = R Ī Rᵀ − (\[y\]×\[r\]× + \[r\]×\[y\]× + m \[r\]×²).
    pub fn inertia_back(&self, g: &mut Graph, inertia: &RigidInertia) -> RigidInertia {
        let y = mat_t_vec(g, &self.e, &inertia.moment);
        let mr = scale3(g, inertia.mass, &self.r);
        let moment = add3(g, &y, &mr);
        let rot_full = inertia.rot.full();
        // R Ī Rᵀ = Eᵀ Ī E
        let ie = mat_mul(g, &rot_full, &self.e);
        let e_t = transpose(&self.e);
        let rotated = mat_mul(g, &e_t, &ie);
        let shift = parallel_axis_shift(g, &y, &self.r, inertia.mass);
        let out: Mat3 = std::array::from_fn(|i| std::array::from_fn(|j| (i, j)))
            .map(|row| row.map(|(i, j)| g.sub(rotated[i][j], shift[i][j])));
        RigidInertia {
            mass: inertia.mass,
            moment,
            rot: Sym3::from_full(&out),
        }
    }

    /// A child-frame articulated inertia in parent coordinates, Xᵀ I X with X the motion
    /// transform: with A', B', C' the blocks rotated by Eᵀ (·) E, T = \[r\]× C' and
    /// P = \[r\]× B'ᵀ, the blocks become A' + P + Pᵀ − T \[r\]×, B' + T and C'.
    pub fn articulated_back(
        &self,
        g: &mut Graph,
        inertia: &ArticulatedInertia,
    ) -> ArticulatedInertia {
        let a = rotate_back(g, &self.e, &inertia.ang.full());
        let b = rotate_back(g, &self.e, &inertia.coupling);
        let c = rotate_back(g, &self.e, &inertia.lin.full());
        let t = cross_columns(g, &self.r, &c);
        let p = cross_columns(g, &self.r, &transpose(&b));
        // Row i of T [r]× is (row i of T) × r.
        let t_r: [Vec3; 3] = std::array::from_fn(|i| cross(g, &t[i], &self.r));
        let mut ang = a;
        for i in 0..3 {
            for j in i..3 {
                let pp = g.add(p[i][j], p[j][i]);
                let shift = g.sub(pp, t_r[i][j]);
                ang[i][j] = g.add(a[i][j], shift);
            }
        }
        let mut coupling = b;
        for (row, t_row) in coupling.iter_mut().zip(&t) {
            *row = add3(g, row, t_row);
        }
        ArticulatedInertia {
            ang: Sym3::from_full(&ang),
            coupling,
            lin: Sym3::from_full(&c),
        }
    }
}

pub fn transpose(m: &Mat3) -> Mat3 {
    [
        [m[0][0], m[1][0], m[2][0]],
        [m[0][1], m[1][1], m[2][1]],
        [m[0][2], m[1][2], m[2][2]],
    ]
}

/// `[y]×[r]× + [r]×[y]× + m [r]×²` (both triangles), using `[a]×[b]× = b aᵀ − (a·b) I`:
/// off the diagonal r_i y_j + y_i r_j + m r_i r_j, on it −Σ_{k≠i} (2 y_k r_k + m r_k²).
/// The diagonal leaves out the k = i terms, which cancel exactly: a prismatic joint's travel
/// along an axis then never enters the inertia about that axis.
fn parallel_axis_shift(g: &mut Graph, y: &Vec3, r: &Vec3, m: Id) -> Mat3 {
    let two = g.constant(2.0);
    let per_axis: Vec<Id> = (0..3)
        .map(|k| {
            let yr = g.mul(y[k], r[k]);
            let two_yr = g.mul(two, yr);
            let rr = g.mul(r[k], r[k]);
            let m_rr = g.mul(m, rr);
            g.add(two_yr, m_rr)
        })
        .collect();
    let mut out = [[g.zero(); 3]; 3];
    for i in 0..3 {
        let others: Vec<Id> = (0..3).filter(|&k| k != i).map(|k| per_axis[k]).collect();
        let diag = g.sum(&others);
        out[i][i] = g.neg(diag);
        for j in i + 1..3 {
            let a = g.mul(r[i], y[j]);
            let b = g.mul(y[i], r[j]);
            let rirj = g.mul(r[i], r[j]);
            let m_rr = g.mul(m, rirj);
            let ab = g.add(a, b);
            out[i][j] = g.add(ab, m_rr);
            out[j][i] = out[i][j];
        }
    }
    out
}
