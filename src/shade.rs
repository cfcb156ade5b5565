//! Impasto lighting from the paint height field (under construction).

/// Impasto lighting settings (placeholder; the shading work fills this in).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShadeConfig {}
