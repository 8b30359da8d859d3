//! `[dynamics]`: which equations of motion the phases fly (`model = "planar" | "six_dof"`).
//!
//! `six_dof` flies the coast, entry and stabilisation as the rigid body in three dimensions
//! (`dynamics::rigid_body`, with the platform's full inertia tensor: `[platform]`
//! `roll_inertia_kg_m2` and `inertia_products_kg_m2`), the separation's pin-stop model and the
//! restrainer's tether as two rigid bodies in three dimensions (`dynamics::two_body_3d`, with
//! the booster's `roll_inertia_kg_m2`), and the descent as the rigid body under the risers'
//! loads (flown by the full model to the ground: its quasi-steady settled model is planar);
//! the separation's and the restrainer's paper models have no 3-D model and fly planar, with
//! a warning of the loader at `dynamics.model`. Keys and defaults: `docs/scenario.md`.

use serde::Deserialize;

use super::Checks;
use crate::dynamics::DynamicsModel;
use crate::dynamics::rigid_body::platform_inertia;
use crate::vehicle::Platform;

/// The `[dynamics]` table. Every key is optional.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicsConfig {
    /// The equations of motion (default `planar`).
    pub model: DynamicsModel,
}

impl DynamicsConfig {
    /// Checks the choice against the platform (`six_dof` needs a valid inertia tensor) and
    /// the phases that will fly planar under `six_dof` (`planar_phases`: the configured
    /// phases without a 3-D model, named as their sections), and returns the model.
    pub fn to_params(
        &self,
        path: &str,
        platform: &Platform,
        planar_phases: &[&str],
        checks: &mut Checks,
    ) -> DynamicsModel {
        if self.model == DynamicsModel::SixDof {
            if checks.rejected_under("platform") {
                // the tensor comes from those values: their own errors say what is wrong
            } else if let Err(e) = platform_inertia(platform) {
                checks.push(
                    "platform.roll_inertia_kg_m2",
                    format!(
                        "the six_dof model needs a physical inertia tensor (roll {} kg m², \
                         pitch = yaw {} kg m², products {:?} kg m²): {e}",
                        platform.roll_inertia_kg_m2,
                        platform.pitch_inertia_kg_m2,
                        platform.inertia_products_kg_m2
                    ),
                );
            }
            if !planar_phases.is_empty() {
                checks.warn(
                    format!("{path}.model"),
                    format!(
                        "six_dof flies the separation (pin-stop), restrainer (tether), coast, \
                         entry, stabilization and descent in three dimensions; {} \
                         have no 3-D model yet and fly planar (a planar phase after a 3-D one \
                         starts from its pitch-plane projection)",
                        planar_phases.join(", ")
                    ),
                );
            }
        }
        self.model
    }
}
