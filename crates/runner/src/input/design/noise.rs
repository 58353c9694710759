//! A design's `noise` (docs/taguchi.md, "Noise in a design"): drawn noise
//! conditions with the sweep's noise factors (`{"seed", "replicates",
//! "factors"}`, [`Noise`]), or Taguchi's outer array — noise factors at
//! fixed levels on the columns of an orthogonal array, one condition per
//! row (`{"array": "L4", "factors": [{"parameter", "levels"}]}`,
//! [`OuterArray`]).

use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};

use crate::input::noise::{Noise, Parameter};

/// The noise conditions of a design.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum DesignNoise {
    /// Conditions drawn from distributions (the sweep's noise).
    Drawn(Noise),
    /// The rows of an outer orthogonal array.
    Outer(OuterArray),
}

/// Taguchi's outer array: noise factor k on column k of `array`, each at
/// its `levels`; noise condition r is row r.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OuterArray {
    /// The orthogonal array by name (`L4`, `L8`, `L9`, …).
    pub array: String,
    /// The noise factors, on the array's columns 1, 2, … in order.
    pub factors: Vec<OuterFactor>,
}

/// A noise factor of an outer array.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OuterFactor {
    /// What it changes: a condition value is offset by the level, a scale
    /// multiplied by it.
    pub parameter: Parameter,
    /// For `kappa_scale` and `mu_scale`: the clutches (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clutches: Vec<String>,
    /// For `inertia_scale`: the bodies (default: all).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<String>,
    /// The value of each level (as many as its column has levels).
    pub levels: Vec<f64>,
}

impl DesignNoise {
    /// Every noise factor: what it changes and on which clutches or bodies.
    pub fn selectors(&self) -> Vec<(Parameter, &[String], &[String])> {
        match self {
            DesignNoise::Drawn(n) => n
                .factors
                .iter()
                .map(|f| (f.parameter, &f.clutches[..], &f.bodies[..]))
                .collect(),
            DesignNoise::Outer(o) => o
                .factors
                .iter()
                .map(|f| (f.parameter, &f.clutches[..], &f.bodies[..]))
                .collect(),
        }
    }
}

impl<'de> Deserialize<'de> for DesignNoise {
    /// An object with `array` is an outer array, otherwise drawn noise;
    /// errors keep the place inside the block (`factors[1].levels`).
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = serde_json::Value::deserialize(d)?;
        let outer = v.as_object().is_some_and(|m| m.contains_key("array"));
        let place = |e: serde_path_to_error::Error<serde_json::Error>| {
            let path = e.path().to_string();
            let msg = crate::input::json::in_words(&e.into_inner().to_string());
            if path == "." || path.is_empty() {
                D::Error::custom(msg)
            } else {
                D::Error::custom(format!("{path}: {msg}"))
            }
        };
        if outer {
            serde_path_to_error::deserialize(v)
                .map(DesignNoise::Outer)
                .map_err(place)
        } else {
            serde_path_to_error::deserialize(v)
                .map(DesignNoise::Drawn)
                .map_err(place)
        }
    }
}
