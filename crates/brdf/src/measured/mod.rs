//! Measured BRDFs: readers (and, for MERL, a writer) of the common measurement formats, and
//! the conversions they need.
//!
//! - [`merl`]: the MERL database's `.binary` files, a [`Brdf`](crate::Brdf) of their own
//!   ([`Merl`]) on Rusinkiewicz's half/difference angles ([`rusinkiewicz`]).
//! - [`astm`] (Cornell, ASTM E1392 layout, `.astm`) and [`pbrt_text`] (pbrt-v2's irregular
//!   isotropic text, `.brdf`): scattered spectral measurements, read into a [`Measurement`]
//!   ([`scattered`]) whose spectra are turned into linear sRGB by [`spectral`].
//!
//! Every reader returns a [`BrdfError`](crate::BrdfError) naming the file and the line or byte
//! offset at fault, and never panics, whatever the bytes.

pub mod astm;
pub mod merl;
pub mod pbrt_text;
pub mod resample;
pub mod rusinkiewicz;
pub mod scattered;
pub mod spectral;

pub use merl::Merl;
pub use scattered::{MeasuredPoint, Measurement};

use std::path::Path;

use crate::BrdfError;

/// Reads a scattered measurement, `.astm` or `.brdf`, chosen by the extension of `path`.
pub fn load_scattered(path: &Path) -> Result<Measurement, BrdfError> {
    match extension(path).as_str() {
        "astm" => astm::load(path),
        "brdf" => pbrt_text::load(path),
        other => Err(BrdfError::format(
            path,
            format!("unknown measurement extension `.{other}` (expected .astm or .brdf)"),
        )),
    }
}

/// The lower-case extension of `path` ("" when it has none).
pub(crate) fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}
