//! Mass properties and geometry of the platform and the booster: plain data, SI units.

/// The recoverable platform (capsule).
#[derive(Clone, Debug, PartialEq)]
pub struct Platform {
    /// Mass m_p, kg.
    pub mass_kg: f64,
    /// Pitch (transverse) moment of inertia about the CG, J_p, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Base (maximum) radius R, m; the paper's R = 0.5 m.
    pub radius_m: f64,
    /// Overall length along the axis, m.
    pub length_m: f64,
    /// Aerodynamic reference length l (the paper's l = 1.75 m), m.
    pub reference_length_m: f64,
    /// Aerodynamic reference area S (π R² unless set), m².
    pub reference_area_m2: f64,
    /// Distance of the CG from the nose along the axis, x_c, m.
    pub cg_from_nose_m: f64,
    /// Nose radius for stagnation-point heating, m.
    pub nose_radius_m: f64,
    /// Largest distance from the CG to the experiment equipment, l_m (eq 12), m.
    pub experiment_distance_m: f64,
    /// Roll (axial) moment of inertia about the symmetry axis through the CG, I_xx, kg m²
    /// (the rigid body in three dimensions; the scenario's default is ½ m R², a uniform solid
    /// cylinder of the base radius).
    pub roll_inertia_kg_m2: f64,
    /// Products of inertia (I_xy, I_xz, I_yz) = (∫xy dm, ∫xz dm, ∫yz dm) in body axes, kg m²
    /// (the rigid body in three dimensions; default zero, an axisymmetric body).
    pub inertia_products_kg_m2: [f64; 3],
    /// The CG's lateral offset from the symmetry axis (y, z) in body axes, m (the rigid body
    /// in three dimensions: the aerodynamic force, which acts on the axis, then has a moment
    /// about the CG; default zero, the CG on the axis).
    pub cg_offset_m: [f64; 2],
}

/// The last booster stage, from which the platform separates.
#[derive(Clone, Debug, PartialEq)]
pub struct Booster {
    /// Mass m_b, kg.
    pub mass_kg: f64,
    /// Pitch moment of inertia about its CG, J_b, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Roll moment of inertia about its axis, kg m² (the separation in three dimensions;
    /// the scenario's default ½ m_b R² is a solid cylinder of the joint radius).
    pub roll_inertia_kg_m2: f64,
    /// Radius of the joint, m (the paper uses the platform's R).
    pub radius_m: f64,
    /// Length from the front face (the joint) to the aft end, m: the outline the contact
    /// with the platform uses (a cylinder of `radius_m`).
    pub length_m: f64,
    /// Distance from the CG forward to the front face, m: where the joint and the restrainer
    /// cord's booster end sit.
    pub cg_from_front_m: f64,
}

impl Platform {
    /// The SARA platform of the paper's section 3 (m_p = 215 kg, J_p = 225 kg m², R = 0.5 m,
    /// 1.75 m long with the CG half-way, nose radius 0.25 m, the experiment l_m = 0.4 m from
    /// the CG, the roll inertia ½ m R² = 26.875 kg m² of a solid cylinder, no products of
    /// inertia): the reference vehicle of the tests and of `scenarios/sara.toml`.
    pub fn sara() -> Self {
        Self {
            mass_kg: 215.0,
            pitch_inertia_kg_m2: 225.0,
            radius_m: 0.5,
            length_m: 1.75,
            reference_length_m: 1.75,
            reference_area_m2: std::f64::consts::PI * 0.25,
            cg_from_nose_m: 0.875,
            nose_radius_m: 0.25,
            experiment_distance_m: 0.4,
            roll_inertia_kg_m2: 0.5 * 215.0 * 0.25,
            inertia_products_kg_m2: [0.0; 3],
            cg_offset_m: [0.0; 2],
        }
    }
}

impl Booster {
    /// The SARA booster's last stage of the paper's section 3 (m_b = 178.5 kg, J_b = 51.75
    /// kg m², joint radius 0.5 m), 1.65 m long (the uniform solid cylinder of that mass and
    /// inertia) with the CG half-way, the roll inertia ½ m_b R² = 22.3125 kg m² of a solid
    /// cylinder.
    pub fn sara() -> Self {
        Self {
            mass_kg: 178.5,
            pitch_inertia_kg_m2: 51.75,
            roll_inertia_kg_m2: 0.5 * 178.5 * 0.25,
            radius_m: 0.5,
            length_m: 1.65,
            cg_from_front_m: 0.825,
        }
    }

    /// Length of a uniform solid cylinder of radius `radius_m`, mass `mass_kg` with pitch
    /// inertia `pitch_inertia_kg_m2` about its centre, J = m (R²/4 + L²/12), m; `None` when
    /// J/m ≤ R²/4 (no such cylinder).
    pub fn solid_cylinder_length_m(
        mass_kg: f64,
        pitch_inertia_kg_m2: f64,
        radius_m: f64,
    ) -> Option<f64> {
        let l2 = 12.0 * (pitch_inertia_kg_m2 / mass_kg - radius_m * radius_m / 4.0);
        (l2 > 0.0 && l2.is_finite()).then(|| l2.sqrt())
    }
}
