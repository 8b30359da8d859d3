//! The small linear algebra of the rigid body: 3-vectors, the attitude quaternion and the
//! inertia tensor. Plain arrays on the stack; nothing allocates.

/// A 3-vector, components in the frame its name says.
pub type Vec3 = [f64; 3];

/// A 3×3 matrix, row major.
pub type Mat3 = [[f64; 3]; 3];

/// a · b.
#[inline]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
#[inline]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// |a|.
#[inline]
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// s a.
#[inline]
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// a + b.
#[inline]
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a − b.
#[inline]
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// M v.
#[inline]
pub fn mat_vec(m: &Mat3, v: Vec3) -> Vec3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// Mᵀ v.
#[inline]
pub fn mat_t_vec(m: &Mat3, v: Vec3) -> Vec3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// A quaternion q = (w, x, y, z), Hamilton convention, scalar first: the product is
/// p ⊗ q = (p_w q_w − p·q, p_w q + q_w p + p × q) (Solà 2017, arXiv:1711.02508, §3).
///
/// As an attitude it is the rotation from body to inertial axes: a vector with body
/// components v_B has inertial components v_I = q ⊗ (0, v_B) ⊗ q* = R(q) v_B. q and −q are
/// the same rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// Scalar part.
    pub w: f64,
    /// Vector part, x.
    pub x: f64,
    /// Vector part, y.
    pub y: f64,
    /// Vector part, z.
    pub z: f64,
}

impl Quaternion {
    /// The identity rotation.
    pub const IDENTITY: Self = Self {
        w: 1.0,
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// From the four components, scalar first.
    pub const fn from_array(q: [f64; 4]) -> Self {
        Self {
            w: q[0],
            x: q[1],
            y: q[2],
            z: q[3],
        }
    }

    /// The four components, scalar first.
    pub const fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// The rotation by `angle_rad` about the unit vector `axis` (right hand).
    pub fn from_axis_angle(axis: Vec3, angle_rad: f64) -> Self {
        let (s, c) = (0.5 * angle_rad).sin_cos();
        Self {
            w: c,
            x: s * axis[0],
            y: s * axis[1],
            z: s * axis[2],
        }
    }

    /// The conjugate (w, −x, −y, −z): the inverse rotation of a unit quaternion.
    pub fn conjugate(self) -> Self {
        Self {
            w: self.w,
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }

    /// |q|.
    #[inline]
    pub fn norm(self) -> f64 {
        (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }

    /// q / |q| (the identity for q = 0 or a non-finite norm).
    #[inline]
    pub fn normalized(self) -> Self {
        let n = self.norm();
        if n > 0.0 && n.is_finite() {
            let k = 1.0 / n;
            Self {
                w: self.w * k,
                x: self.x * k,
                y: self.y * k,
                z: self.z * k,
            }
        } else {
            Self::IDENTITY
        }
    }

    /// The body-to-inertial rotation matrix R(q) of the unit quaternion q (Solà 2017, §3):
    /// its columns are the body axes in inertial components.
    #[inline]
    pub fn rotation_matrix(self) -> Mat3 {
        let Self { w, x, y, z } = self;
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    /// The unit quaternion of the rotation matrix `m` (columns: body axes in inertial
    /// components), by Shepperd's method (the largest of the four diagonal combinations
    /// is the one divided by), with a non-negative scalar part.
    pub fn from_rotation_matrix(m: &Mat3) -> Self {
        let tr = m[0][0] + m[1][1] + m[2][2];
        let q = if tr >= m[0][0].max(m[1][1]).max(m[2][2]) {
            let s = 2.0 * (1.0 + tr).sqrt();
            Self {
                w: 0.25 * s,
                x: (m[2][1] - m[1][2]) / s,
                y: (m[0][2] - m[2][0]) / s,
                z: (m[1][0] - m[0][1]) / s,
            }
        } else if m[0][0] >= m[1][1] && m[0][0] >= m[2][2] {
            let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
            Self {
                w: (m[2][1] - m[1][2]) / s,
                x: 0.25 * s,
                y: (m[0][1] + m[1][0]) / s,
                z: (m[0][2] + m[2][0]) / s,
            }
        } else if m[1][1] >= m[2][2] {
            let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
            Self {
                w: (m[0][2] - m[2][0]) / s,
                x: (m[0][1] + m[1][0]) / s,
                y: 0.25 * s,
                z: (m[1][2] + m[2][1]) / s,
            }
        } else {
            let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
            Self {
                w: (m[1][0] - m[0][1]) / s,
                x: (m[0][2] + m[2][0]) / s,
                y: (m[1][2] + m[2][1]) / s,
                z: 0.25 * s,
            }
        };
        let q = q.normalized();
        if q.w < 0.0 {
            Self {
                w: -q.w,
                x: -q.x,
                y: -q.y,
                z: -q.z,
            }
        } else {
            q
        }
    }

    /// dq/dt = ½ q ⊗ (0, ω_B) for the body rate `omega_body` (body components, relative to
    /// the inertial frame; Solà 2017, §4; Stevens & Lewis eq 1.3-36). Linear in q, so
    /// the exact flow keeps |q|.
    #[inline]
    pub fn derivative(self, omega_body: Vec3) -> Self {
        let [p, q, r] = omega_body;
        Self {
            w: -0.5 * (self.x * p + self.y * q + self.z * r),
            x: 0.5 * (self.w * p - self.z * q + self.y * r),
            y: 0.5 * (self.z * p + self.w * q - self.x * r),
            z: 0.5 * (-self.y * p + self.x * q + self.w * r),
        }
    }

    /// The angle of the rotation taking `self` to `other`, rad in [0, π]: 2 asin of the vector
    /// part of self* ⊗ other (so q and −q compare equal). Both unit.
    pub fn angle_to(self, other: Self) -> f64 {
        let d = self.conjugate() * other;
        let v = (d.x * d.x + d.y * d.y + d.z * d.z).sqrt();
        2.0 * v.atan2(d.w.abs())
    }
}

impl std::ops::Mul for Quaternion {
    type Output = Self;

    /// The Hamilton product self ⊗ o.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            w: self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            x: self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            y: self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            z: self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        }
    }
}

/// Why an inertia tensor is not one of a rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InertiaError {
    /// A moment or product is not finite.
    NotFinite,
    /// The tensor is not positive definite (a moment ≤ 0, or products too large).
    NotPositiveDefinite,
    /// The principal moments break the triangle inequality I1 + I2 ≥ I3 that every mass
    /// distribution satisfies.
    TriangleInequality,
}

impl InertiaError {
    /// What is wrong, as a sentence.
    pub fn message(self) -> &'static str {
        match self {
            InertiaError::NotFinite => "the moments and products of inertia must be finite",
            InertiaError::NotPositiveDefinite => {
                "the inertia tensor must be positive definite (positive moments, products \
                 smaller than the moments allow)"
            }
            InertiaError::TriangleInequality => {
                "no mass distribution has these moments of inertia: each principal moment \
                 must be at most the sum of the other two"
            }
        }
    }
}

impl std::fmt::Display for InertiaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for InertiaError {}

/// The inertia tensor about the CG in body axes (x the symmetry axis), kg m²:
///
/// I = | I_xx  −I_xy  −I_xz |
///     | −I_xy  I_yy  −I_yz |
///     | −I_xz  −I_yz  I_zz |
///
/// with the products I_xy = ∫ x y dm etc. entered with the minus sign of the tensor (Landau &
/// Lifshitz, *Mechanics*, §32). Its inverse is kept for Euler's equations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaTensor {
    matrix: Mat3,
    inverse: Mat3,
}

impl InertiaTensor {
    /// The tensor of moments (I_xx, I_yy, I_zz) and products (I_xy, I_xz, I_yz), kg m².
    pub fn new(moments_kg_m2: Vec3, products_kg_m2: Vec3) -> Result<Self, InertiaError> {
        let [ixx, iyy, izz] = moments_kg_m2;
        let [ixy, ixz, iyz] = products_kg_m2;
        if !moments_kg_m2
            .iter()
            .chain(&products_kg_m2)
            .all(|v| v.is_finite())
        {
            return Err(InertiaError::NotFinite);
        }
        let m = [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]];
        // Sylvester's criterion: the leading minors are positive.
        let minor2 = ixx * iyy - ixy * ixy;
        let det = ixx * (iyy * izz - iyz * iyz)
            - ixy * (ixy * izz + iyz * ixz)
            - ixz * (ixy * iyz + iyy * ixz);
        if !(ixx > 0.0 && minor2 > 0.0 && det > 0.0) {
            return Err(InertiaError::NotPositiveDefinite);
        }
        // Every diagonal element of a tensor of a mass distribution is ∫(r² − x²) dm, so
        // I_xx + I_yy − I_zz = 2∫z² dm ≥ 0 in any axes, the principal ones included; checked
        // in these axes on the principal moments' invariants: for the eigenvalues λ_i,
        // Π(λ_j + λ_k − λ_i) ≥ 0 and each factor ≥ 0 ⇔ the triangle inequality.
        let (t, p2) = (
            ixx + iyy + izz,
            minor2 + ixx * izz - ixz * ixz + iyy * izz - iyz * iyz,
        );
        // Π(t − 2λ_i) = t³ − 2t² t + 4 t p2 − 8 det = −t³ + 4 t p2 − 8 det.
        let product = -t * t * t + 4.0 * t * p2 - 8.0 * det;
        let slack = 1e-12 * t * t * t;
        if product < -slack || [ixx, iyy, izz].iter().any(|&d| 2.0 * d > t * (1.0 + 1e-12)) {
            return Err(InertiaError::TriangleInequality);
        }
        let inv_det = 1.0 / det;
        let cof = |a: usize, b: usize, c: usize, d: usize| m[a][c] * m[b][d] - m[a][d] * m[b][c];
        let inverse = [
            [cof(1, 2, 1, 2), -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
            [-cof(1, 2, 0, 2), cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
            [cof(1, 2, 0, 1), -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
        ]
        .map(|row| row.map(|v| v * inv_det));
        Ok(Self { matrix: m, inverse })
    }

    /// An axisymmetric body about x: I = diag(I_a, I_t, I_t), kg m².
    pub fn axisymmetric(axial_kg_m2: f64, transverse_kg_m2: f64) -> Result<Self, InertiaError> {
        Self::new([axial_kg_m2, transverse_kg_m2, transverse_kg_m2], [0.0; 3])
    }

    /// The tensor's matrix (products with their minus sign).
    pub fn matrix(&self) -> &Mat3 {
        &self.matrix
    }

    /// I ω.
    #[inline]
    pub fn apply(&self, omega: Vec3) -> Vec3 {
        mat_vec(&self.matrix, omega)
    }

    /// I⁻¹ m.
    #[inline]
    pub fn solve(&self, m: Vec3) -> Vec3 {
        mat_vec(&self.inverse, m)
    }

    /// Euler's equations for a rigid body of constant inertia, I ω̇ = M − ω × (I ω)
    /// (Landau & Lifshitz §36): ω̇ for the body rate `omega` and the moment `moment` about
    /// the CG, both in body axes.
    #[inline]
    pub fn angular_acceleration(&self, omega: Vec3, moment: Vec3) -> Vec3 {
        self.solve(sub(moment, cross(omega, self.apply(omega))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_matrix_equals_the_quaternion_sandwich_and_round_trips() {
        let q = Quaternion::from_array([0.3, -0.5, 0.7, 0.2]).normalized();
        let r = q.rotation_matrix();
        let v = [0.4, -1.3, 2.2];
        let p = Quaternion::from_array([0.0, v[0], v[1], v[2]]);
        let s = q * p * q.conjugate();
        let rv = mat_vec(&r, v);
        for (a, b) in rv.iter().zip([s.x, s.y, s.z]) {
            assert!((a - b).abs() < 1e-14);
        }
        assert!(s.w.abs() < 1e-15);
        // Shepperd's method through each of its four branches
        for q in [
            q,
            Quaternion::from_axis_angle([1.0, 0.0, 0.0], 3.0),
            Quaternion::from_axis_angle([0.0, 1.0, 0.0], 3.1),
            Quaternion::from_axis_angle([0.0, 0.0, 1.0], -3.0),
        ] {
            let back = Quaternion::from_rotation_matrix(&q.rotation_matrix());
            assert!(q.angle_to(back) < 1e-14, "{q:?} {back:?}");
        }
    }

    #[test]
    fn rotation_about_z_by_90_deg_takes_x_to_y() {
        let q = Quaternion::from_axis_angle([0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2);
        let v = mat_vec(&q.rotation_matrix(), [1.0, 0.0, 0.0]);
        assert!((v[0]).abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15 && v[2].abs() < 1e-15);
    }

    #[test]
    fn quaternion_rate_of_a_constant_body_rate_is_the_exponential_map() {
        // q(t) = q0 ⊗ exp(½ ω t) solves q̇ = ½ q ⊗ (0, ω) for constant ω: compare the
        // derivative with a central difference of that closed form.
        let q0 = Quaternion::from_array([0.9, 0.1, -0.3, 0.2]).normalized();
        let omega = [0.3, -0.2, 0.5];
        let w = norm(omega);
        let axis = scale(omega, 1.0 / w);
        let at = |t: f64| q0 * Quaternion::from_axis_angle(axis, w * t);
        let h = 1e-5;
        let (a, b) = (at(-h).to_array(), at(h).to_array());
        let d = q0.derivative(omega).to_array();
        for i in 0..4 {
            assert!(((b[i] - a[i]) / (2.0 * h) - d[i]).abs() < 1e-10);
        }
    }

    #[test]
    fn inertia_inverse_and_euler_equations_with_products() {
        let i = InertiaTensor::new([60.0, 225.0, 230.0], [2.0, -3.0, 5.0]).unwrap();
        let v = [0.3, -1.1, 0.7];
        let back = i.solve(i.apply(v));
        for k in 0..3 {
            assert!((back[k] - v[k]).abs() < 1e-14);
        }
        // torque-free: d/dt(½ ωᵀIω) = ωᵀ I ω̇ = −ωᵀ(ω × Iω) = 0
        let dw = i.angular_acceleration(v, [0.0; 3]);
        assert!(dot(i.apply(v), dw).abs() < 1e-13);
        assert_eq!(
            InertiaTensor::new([1.0, 1.0, 3.0], [0.0; 3]),
            Err(InertiaError::TriangleInequality)
        );
        assert_eq!(
            InertiaTensor::new([1.0, 1.0, 1.0], [1.0, 0.0, 0.0]),
            Err(InertiaError::NotPositiveDefinite)
        );
        assert_eq!(
            InertiaTensor::axisymmetric(f64::NAN, 1.0),
            Err(InertiaError::NotFinite)
        );
        assert!(InertiaTensor::axisymmetric(2.0, 1.0).is_ok()); // a thin disc: I_a = 2 I_t
    }
}
