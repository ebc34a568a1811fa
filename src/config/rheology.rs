//! The `[fluid.rheology]` table: which constitutive law, its parameters and its regularisation.
//! Every key a model does not use is rejected, so a case never carries a parameter that has no
//! effect; the physical rules themselves live with the laws in `crate::rheology`.

use super::raw::RawRheology;
use super::CaseError;
use crate::rheology::{Carreau, HerschelBulkley, PowerLaw, Regularisation, Rheology};

const MODELS: &str = "newtonian, power-law, bingham, herschel-bulkley, carreau";
const REGULARISATIONS: &str = "papanastasiou, bi-viscosity, bercovier-engelman";

/// The numeric keys of the table with their values, in schema order.
fn numeric_keys(raw: &RawRheology) -> [(&'static str, Option<f64>); 12] {
    [
        ("viscosity", raw.viscosity),
        ("yield_stress", raw.yield_stress),
        ("plastic_viscosity", raw.plastic_viscosity),
        ("consistency", raw.consistency),
        ("flow_index", raw.flow_index),
        ("minimum_shear_rate", raw.minimum_shear_rate),
        ("zero_shear_viscosity", raw.zero_shear_viscosity),
        ("infinite_shear_viscosity", raw.infinite_shear_viscosity),
        ("relaxation_time", raw.relaxation_time),
        ("exponent", raw.exponent),
        ("plateau_viscosity", raw.plateau_viscosity),
        ("epsilon", raw.epsilon),
    ]
}

/// Builds the law of a `[fluid.rheology]` table, with errors naming `fluid.rheology.KEY`.
pub fn rheology(raw: &RawRheology, file: &str) -> Result<Rheology, CaseError> {
    let key = |name: &str| format!("fluid.rheology.{name}");
    let invalid = |name: &str, rule: &str, value: String| CaseError::Invalid {
        file: file.into(),
        key: key(name),
        rule: rule.into(),
        value,
    };
    let model = raw.model.as_deref().ok_or_else(|| CaseError::Missing {
        file: file.into(),
        key: key("model"),
        hint: format!("one of {MODELS}"),
    })?;
    let (parameters, yield_stress_model): (&[&str], bool) = match model {
        "newtonian" => (&["viscosity"], false),
        "power-law" => (&["consistency", "flow_index", "minimum_shear_rate"], false),
        "carreau" => (
            &[
                "zero_shear_viscosity",
                "infinite_shear_viscosity",
                "relaxation_time",
                "flow_index",
            ],
            false,
        ),
        "bingham" => (&["yield_stress", "plastic_viscosity"], true),
        "herschel-bulkley" => (&["yield_stress", "consistency", "flow_index"], true),
        other => {
            return Err(invalid(
                "model",
                &format!("be one of {MODELS}"),
                format!("\"{other}\""),
            ))
        }
    };
    let regularisation_key = if yield_stress_model {
        let name = raw
            .regularisation
            .as_deref()
            .ok_or_else(|| CaseError::Missing {
                file: file.into(),
                key: key("regularisation"),
                hint: format!("a yield-stress model needs one of {REGULARISATIONS}"),
            })?;
        Some(match name {
            "papanastasiou" => "exponent",
            "bi-viscosity" => "plateau_viscosity",
            "bercovier-engelman" => "epsilon",
            other => {
                return Err(invalid(
                    "regularisation",
                    &format!("be one of {REGULARISATIONS}"),
                    format!("\"{other}\""),
                ))
            }
        })
    } else {
        if let Some(name) = &raw.regularisation {
            return Err(invalid(
                "regularisation",
                &format!("be left out for model = \"{model}\", which has no yield stress"),
                format!("\"{name}\""),
            ));
        }
        None
    };
    let allowed: Vec<&str> = parameters
        .iter()
        .copied()
        .chain(regularisation_key)
        .collect();
    for (name, value) in numeric_keys(raw) {
        if let Some(value) = value {
            if !allowed.contains(&name) {
                return Err(invalid(
                    name,
                    &format!(
                        "be left out: model = \"{model}\"{} uses only {}",
                        raw.regularisation
                            .as_deref()
                            .map(|r| format!(" with regularisation = \"{r}\""))
                            .unwrap_or_default(),
                        allowed.join(", ")
                    ),
                    value.to_string(),
                ));
            }
        }
    }
    let value = |name: &'static str| -> Result<f64, CaseError> {
        numeric_keys(raw)
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| *v)
            .ok_or_else(|| CaseError::Missing {
                file: file.into(),
                key: key(name),
                hint: format!("model = \"{model}\" needs {}", allowed.join(", ")),
            })
    };
    let law_error =
        |e: crate::rheology::RheologyError| invalid(e.key, &e.rule, e.value.to_string());
    let regularisation = || -> Result<Regularisation, CaseError> {
        Ok(match regularisation_key {
            Some("exponent") => Regularisation::Papanastasiou {
                exponent: value("exponent")?,
            },
            Some("plateau_viscosity") => Regularisation::BiViscosity {
                plateau_viscosity: value("plateau_viscosity")?,
            },
            _ => Regularisation::BercovierEngelman {
                epsilon: value("epsilon")?,
            },
        })
    };
    Ok(match model {
        "newtonian" => {
            let viscosity = value("viscosity")?;
            if !(viscosity.is_finite() && viscosity > 0.0) {
                return Err(invalid("viscosity", "be > 0", viscosity.to_string()));
            }
            Rheology::Newtonian { viscosity }
        }
        "power-law" => Rheology::PowerLaw(
            PowerLaw::new(
                value("consistency")?,
                value("flow_index")?,
                value("minimum_shear_rate")?,
            )
            .map_err(law_error)?,
        ),
        "carreau" => Rheology::Carreau(
            Carreau::new(
                value("zero_shear_viscosity")?,
                value("infinite_shear_viscosity")?,
                value("relaxation_time")?,
                value("flow_index")?,
            )
            .map_err(law_error)?,
        ),
        "bingham" => Rheology::HerschelBulkley(
            HerschelBulkley::new(
                value("yield_stress")?,
                value("plastic_viscosity")?,
                1.0,
                regularisation()?,
            )
            .map_err(|e| {
                let renamed = if e.key == "consistency" {
                    "plastic_viscosity"
                } else {
                    e.key
                };
                invalid(renamed, &e.rule, e.value.to_string())
            })?,
        ),
        _ => Rheology::HerschelBulkley(
            HerschelBulkley::new(
                value("yield_stress")?,
                value("consistency")?,
                value("flow_index")?,
                regularisation()?,
            )
            .map_err(law_error)?,
        ),
    })
}

/// The table that [`rheology`] reads back into `law` (`None` for a Newtonian fluid, which is
/// written as `fluid.viscosity`).
pub fn raw_rheology(law: &Rheology) -> Option<RawRheology> {
    let mut raw = RawRheology {
        model: Some(law.name().into()),
        ..RawRheology::default()
    };
    match *law {
        Rheology::Newtonian { .. } => return None,
        Rheology::PowerLaw(p) => {
            raw.consistency = Some(p.consistency);
            raw.flow_index = Some(p.flow_index);
            raw.minimum_shear_rate = Some(p.minimum_shear_rate);
        }
        Rheology::Carreau(c) => {
            raw.zero_shear_viscosity = Some(c.zero_shear_viscosity);
            raw.infinite_shear_viscosity = Some(c.infinite_shear_viscosity);
            raw.relaxation_time = Some(c.relaxation_time);
            raw.flow_index = Some(c.flow_index);
        }
        Rheology::HerschelBulkley(hb) => {
            raw.yield_stress = Some(hb.yield_stress);
            if hb.is_bingham() {
                raw.plastic_viscosity = Some(hb.consistency);
            } else {
                raw.consistency = Some(hb.consistency);
                raw.flow_index = Some(hb.flow_index);
            }
            raw.regularisation = Some(hb.regularisation.name().into());
            match hb.regularisation {
                Regularisation::Papanastasiou { exponent } => raw.exponent = Some(exponent),
                Regularisation::BiViscosity { plateau_viscosity } => {
                    raw.plateau_viscosity = Some(plateau_viscosity)
                }
                Regularisation::BercovierEngelman { epsilon } => raw.epsilon = Some(epsilon),
            }
        }
    }
    Some(raw)
}

#[cfg(test)]
mod tests {
    use crate::config::Case;

    const BASE: &str = r#"
[domain]
size = [1.0, 1.0, 0.25]
cells = [4, 4, 1]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "wall"
y_max = "wall"
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1000.0
body_force = [1.0, 0.0, 0.0]
[time]
steps = 1
dt = 0.01
"#;

    #[test]
    fn every_model_survives_the_resolved_case_round_trip() {
        let tables = [
            "model = \"newtonian\"\nviscosity = 0.01",
            "model = \"power-law\"\nconsistency = 0.3\nflow_index = 0.6\nminimum_shear_rate = 1e-4",
            "model = \"carreau\"\nzero_shear_viscosity = 1.0\ninfinite_shear_viscosity = 0.001\nrelaxation_time = 2.0\nflow_index = 0.4",
            "model = \"bingham\"\nyield_stress = 5.0\nplastic_viscosity = 0.02\nregularisation = \"bi-viscosity\"\nplateau_viscosity = 20.0",
            "model = \"herschel-bulkley\"\nyield_stress = 5.0\nconsistency = 0.3\nflow_index = 0.5\nregularisation = \"bercovier-engelman\"\nepsilon = 1e-3",
            "model = \"herschel-bulkley\"\nyield_stress = 5.0\nconsistency = 0.3\nflow_index = 1.4\nregularisation = \"papanastasiou\"\nexponent = 1e3",
        ];
        for table in tables {
            let text = format!("{BASE}[fluid.rheology]\n{table}\n");
            let case = Case::from_toml(&text, "case.toml").unwrap();
            let again = Case::from_toml(&case.to_toml(), "resolved.toml").unwrap();
            assert_eq!(case, again, "{table}");
        }
    }
}
