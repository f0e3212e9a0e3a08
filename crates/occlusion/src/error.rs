//! [`OcclusionError`]: everything that can go wrong with user input to this crate — a scene file,
//! an estimator name, a study or render configuration. Every message names the file, the field
//! or the value at fault; nothing in this crate panics on user input.

use std::path::PathBuf;

/// An error in user input.
#[derive(Debug, thiserror::Error)]
pub enum OcclusionError {
    /// A scene file could not be parsed (RON syntax, unknown field, missing field, wrong type).
    #[error("{origin}: {message}")]
    Parse {
        /// The scene file, or `built-in scene NAME`.
        origin: String,
        /// The parser's message with its line and column.
        message: String,
    },
    /// A scene parses but one of its values is invalid (NaN radius, zero normal, ...).
    #[error("{origin}: {field}: {message}")]
    Invalid {
        /// The scene file.
        origin: String,
        /// Where in the scene: e.g. `objects[1] (Sphere).radius`.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// A mesh referenced by a scene could not be loaded.
    #[error("{origin}: {field}: mesh `{}`: {message}", path.display())]
    Mesh {
        /// The scene file.
        origin: String,
        /// Where in the scene: e.g. `objects[3] (Mesh).file`.
        field: String,
        /// The mesh file as resolved.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A light could not be built: an environment map file that cannot be decoded, a pixel
    /// that is negative or not finite, a light spec that does not parse.
    #[error("{origin}: {message}")]
    Light {
        /// The file, or the light argument.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An estimator name, an integrand/estimator combination, a sample count or another
    /// configuration value is invalid.
    #[error("{0}")]
    Config(String),
    /// An estimate came out NaN or infinite (a model returned a non-finite value).
    #[error("{0}")]
    NonFinite(String),
    /// Writing an output failed.
    #[error(transparent)]
    Write(#[from] brdf::BrdfError),
}

impl OcclusionError {
    pub(crate) fn invalid(
        origin: &str,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> OcclusionError {
        OcclusionError::Invalid {
            origin: origin.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }
}
