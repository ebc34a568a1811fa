//! The contacts of a dimensionless case whose spheres touch (a suspension, or a sphere landing
//! in a box): one material of dry restitution $e$ and Coulomb friction $\mu_f$ whose stiffness
//! gives two of the case's smallest spheres the Hertz contact time $t_c$ = `collision_time`
//! $d/u_g$ at the impact speed $u_g$ (Poisson ratio 0.3). A head-on Hertz impact at $v$
//! overlaps at most $\delta = v\,t_c/2.94$, so the default $t_c = 0.01\,d/u_g$ keeps an impact
//! at $u_g$ to 0.34 % of $d$, and the contact sub-steps stay a few hundred per fluid step.

use super::{invalid, positive_or, table};
use crate::config::CaseError;
use serde::Deserialize;
use toml::Value;

/// Default dry restitution and friction (glass or quartz sand on itself).
pub const DEFAULT_RESTITUTION: f64 = 0.9;
pub const DEFAULT_FRICTION: f64 = 0.3;
/// Default Hertz contact time at the impact speed $u_g$ [d/u_g].
pub const DEFAULT_COLLISION_TIME: f64 = 0.01;
/// Poisson's ratio of the material (the contact time sets the stiffness).
const POISSON_RATIO: f64 = 0.3;

/// The contact inputs of a dimensionless table.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct ContactInputs {
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
    pub collision_time: Option<f64>,
}

impl ContactInputs {
    /// The `[contacts]` and `[[materials]]` tables for spheres of reference diameter `d` [m]
    /// and velocity scale `u_g` [m/s]; `table_name` prefixes the keys in messages.
    pub fn tables(
        &self,
        d: f64,
        u_g: f64,
        table_name: &str,
        file: &str,
    ) -> Result<[(&'static str, Value); 2], CaseError> {
        let key = |name: &str| format!("{table_name}.{name}");
        let restitution = self.restitution.unwrap_or(DEFAULT_RESTITUTION);
        if !(restitution > 0.0 && restitution <= 1.0) {
            return Err(invalid(
                &key("restitution"),
                "be in (0, 1]",
                restitution,
                file,
            ));
        }
        let friction = self.friction.unwrap_or(DEFAULT_FRICTION);
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(invalid(&key("friction"), "be ≥ 0", friction, file));
        }
        let collision_time = positive_or(
            table_name,
            "collision_time",
            self.collision_time,
            DEFAULT_COLLISION_TIME,
            file,
        )?;
        let material = table([
            ("name", Value::String("particle".into())),
            ("collision_time", Value::Float(collision_time * d / u_g)),
            ("poisson_ratio", Value::Float(POISSON_RATIO)),
            ("restitution", Value::Float(restitution)),
            ("friction", Value::Float(friction)),
        ]);
        Ok([
            (
                "contacts",
                Value::Table(table([("impact_velocity", Value::Float(u_g))])),
            ),
            ("materials", Value::Array(vec![Value::Table(material)])),
        ])
    }
}
