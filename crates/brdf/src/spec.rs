//! Models described as data: [`ModelSpec`], read from RON inline or from a file, and
//! [`load_model`], which turns a command-line MODEL argument into a model.
//!
//! ```
//! use brdf::spec::ModelSpec;
//! let spec = ModelSpec::parse("Phong(exponent: 100, normalization: Energy)").unwrap();
//! assert_eq!(spec.build().unwrap().name(), "Phong(n = 100, C = (n+2)/(2π))");
//! # use brdf::Brdf;
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{Brdf, BrdfError, Formula, Lambertian, ModifiedPhong, Phong, PhongNormalization, Rgb};

/// A model, as written in a spec: `Lambertian(albedo: 0.8)`,
/// `Phong(exponent: 100, normalization: Energy)`,
/// `ModifiedPhong(diffuse: 0.4, specular: 0.5, exponent: 50)`,
/// `Formula(f: "(n+2)/(2*pi)*max(cos_alpha,0)^n", params: {"n": 10})`.
///
/// Colours are one number or three; omitted fields take the defaults listed with each variant.
/// Unknown fields and unknown model names are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ModelSpec {
    /// [`Lambertian`]; `albedo` defaults to 1.
    Lambertian {
        /// The albedo.
        #[serde(default = "white")]
        albedo: Rgb,
    },
    /// [`Phong`]; `specular` defaults to 1, `normalization` to `Lobe` ((n+1)/(2π), the notes').
    Phong {
        /// The exponent n ≥ 0.
        exponent: f64,
        /// The specular colour ks.
        #[serde(default = "white")]
        specular: Rgb,
        /// `Lobe`, `Energy` or `Constant(c)`.
        #[serde(default)]
        normalization: PhongNormalization,
    },
    /// [`ModifiedPhong`]; `normalization` defaults to `Energy` (Lafortune & Willems).
    ModifiedPhong {
        /// The diffuse colour kd.
        diffuse: Rgb,
        /// The specular colour ks.
        specular: Rgb,
        /// The exponent n ≥ 0.
        exponent: f64,
        /// `Lobe`, `Energy` or `Constant(c)`.
        #[serde(default = "energy")]
        normalization: PhongNormalization,
    },
    /// [`Formula`]: f_r written as a formula over the direction variables, e.g.
    /// `Formula(f: "(n+2)/(2*pi)*max(cos_alpha,0)^n", params: {"n": 10})`; `params` defaults
    /// to none. The syntax is described in [`crate::models::formula`].
    Formula {
        /// The formula.
        f: String,
        /// The parameters the formula uses, by name.
        #[serde(default)]
        params: BTreeMap<String, f64>,
    },
}

fn white() -> Rgb {
    Rgb::ONE
}

fn energy() -> PhongNormalization {
    PhongNormalization::Energy
}

impl ModelSpec {
    /// Parses a spec written in RON.
    pub fn parse(text: &str) -> Result<ModelSpec, BrdfError> {
        parse_ron(text, "inline model spec")
    }

    /// Builds the model; relative paths inside the spec are taken relative to the current
    /// directory.
    pub fn build(&self) -> Result<Box<dyn Brdf>, BrdfError> {
        self.build_in(Path::new("."))
    }

    /// Builds the model; relative paths inside the spec are taken relative to `base_dir` (the
    /// directory of the spec file).
    pub fn build_in(&self, _base_dir: &Path) -> Result<Box<dyn Brdf>, BrdfError> {
        Ok(match self {
            ModelSpec::Lambertian { albedo } => Box::new(Lambertian::new(*albedo)?),
            ModelSpec::Phong { exponent, specular, normalization } => {
                Box::new(Phong::new(*exponent, *specular, *normalization)?)
            }
            ModelSpec::ModifiedPhong { diffuse, specular, exponent, normalization } => {
                Box::new(ModifiedPhong::new(*diffuse, *specular, *exponent, *normalization)?)
            }
            ModelSpec::Formula { f, params } => {
                let params: Vec<(&str, f64)> =
                    params.iter().map(|(name, v)| (name.as_str(), *v)).collect();
                Box::new(Formula::new(f, &params)?)
            }
        })
    }
}

/// Parses RON text into `T`, with errors that say where the text came from and the line and
/// column at fault.
pub(crate) fn parse_ron<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, BrdfError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .map_err(|e: ron::error::SpannedError| BrdfError::Spec {
            origin: origin.to_string(),
            message: format!("line {}, column {}: {}", e.span.start.line, e.span.start.col, e.code),
        })
}

/// Loads a model from a command-line argument: the path of a file (a `.ron` spec), or else an
/// inline RON spec.
///
/// ```
/// let m = brdf::spec::load_model("Lambertian(albedo: (0.8, 0.5, 0.2))").unwrap();
/// assert!(m.name().starts_with("Lambertian"));
/// assert!(brdf::spec::load_model("Lambertan(albedo: 1)").is_err());
/// # use brdf::Brdf;
/// ```
pub fn load_model(arg: &str) -> Result<Box<dyn Brdf>, BrdfError> {
    let path = Path::new(arg);
    if path.is_file() {
        return load_model_file(path);
    }
    let looks_like_path = !arg.contains('(') && (arg.contains('/') || arg.contains('.'));
    if looks_like_path {
        return Err(BrdfError::io(
            path,
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        ));
    }
    ModelSpec::parse(arg)?.build()
}

/// Loads a model from a file, chosen by its extension.
pub fn load_model_file(path: &Path) -> Result<Box<dyn Brdf>, BrdfError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "ron" => {
            let text = std::fs::read_to_string(path).map_err(|e| BrdfError::io(path, e))?;
            let spec: ModelSpec = parse_ron(&text, &path.display().to_string())?;
            spec.build_in(&base_dir_of(path))
        }
        _ => Err(BrdfError::format(
            path,
            format!("unknown model file extension `.{ext}` (expected .ron)"),
        )),
    }
}

/// The directory against which paths in the spec file `path` are resolved.
pub(crate) fn base_dir_of(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_with_defaults() {
        let s = ModelSpec::parse("Phong(exponent: 100, normalization: Energy)").unwrap();
        assert_eq!(
            s,
            ModelSpec::Phong {
                exponent: 100.0,
                specular: Rgb::ONE,
                normalization: PhongNormalization::Energy
            }
        );
        let s = ModelSpec::parse("Phong(exponent: 3.5, normalization: Constant(0.25))").unwrap();
        assert!(matches!(
            s,
            ModelSpec::Phong { normalization: PhongNormalization::Constant(c), .. } if c == 0.25
        ));
        assert_eq!(
            ModelSpec::parse("Lambertian()").unwrap(),
            ModelSpec::Lambertian { albedo: Rgb::ONE }
        );
        assert_eq!(
            ModelSpec::parse("Lambertian(albedo: [0.1, 0.2, 0.3])").unwrap(),
            ModelSpec::Lambertian { albedo: Rgb::new(0.1, 0.2, 0.3) }
        );
        let s = ModelSpec::parse(
            "ModifiedPhong(diffuse: 0.4, specular: (0.5, 0.5, 0.4), exponent: 50)",
        )
        .unwrap();
        assert!(matches!(
            s,
            ModelSpec::ModifiedPhong { normalization: PhongNormalization::Energy, .. }
        ));
    }

    #[test]
    fn formula_specs_parse_and_build() {
        let s =
            ModelSpec::parse(r#"Formula(f: "(n+2)/(2*pi)*max(cos_alpha,0)^n", params: {"n": 10})"#)
                .unwrap();
        let ModelSpec::Formula { f, params } = &s else { panic!("{s:?}") };
        assert_eq!(f, "(n+2)/(2*pi)*max(cos_alpha,0)^n");
        assert_eq!(params.get("n"), Some(&10.0));
        assert_eq!(
            s.build().unwrap().name(),
            "Formula(f = \"(n+2)/(2*pi)*max(cos_alpha,0)^n\", n = 10)"
        );
        // `params` may be left out.
        let m = ModelSpec::parse(r#"Formula(f: "1/pi")"#).unwrap().build().unwrap();
        assert_eq!(m.name(), "Formula(f = \"1/pi\")");
        // Formula errors come through the spec with their position and names.
        let e = load_model(r#"Formula(f: "2*max(cos_alpha,,0)")"#).err().unwrap().to_string();
        assert!(e.contains("at character 17"), "{e}");
        let e = load_model(r#"Formula(f: "max(cos_alpha,0)^n")"#).err().unwrap().to_string();
        assert!(e.contains("unknown name `n`"), "{e}");
        let e = load_model(r#"Formula(f: "2", params: {"n": 1})"#).err().unwrap().to_string();
        assert!(e.contains("parameter `n` declared but not used"), "{e}");
        let e = load_model(r#"Formula(f: "n", params: {"n": NaN})"#).err().unwrap().to_string();
        assert!(e.contains("parameter `n` = NaN"), "{e}");
        let e = load_model(r#"Formula(formula: "n")"#).err().unwrap().to_string();
        assert!(e.contains("formula") && e.contains("line 1"), "{e}");
    }

    #[test]
    fn spec_errors_say_what_and_where() {
        let e = ModelSpec::parse("Phong(exponent: 10, normalisation: Energy)").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("normalisation") && msg.contains("line 1"), "{msg}");
        let e = ModelSpec::parse("Blinn(exponent: 10)").unwrap_err().to_string();
        assert!(e.contains("Blinn"), "{e}");
        let e = ModelSpec::parse("Phong(exponent: -1)").unwrap().build().err().unwrap();
        assert!(e.to_string().contains("exponent"), "{e}");
        let e = load_model("data/models/missing.ron").err().unwrap().to_string();
        assert!(e.contains("missing.ron"), "{e}");
    }
}
