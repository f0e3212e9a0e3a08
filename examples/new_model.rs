//! Adding a model of your own and testing it: a Blinn–Phong BRDF written here, given the whole
//! property-test suite of `verify` in one line, and the full verdict of `brdfkit verify`.
//!
//! ```sh
//! cargo run --release --example new_model      # the verdicts, and a broken variant's failure
//! cargo test --release --example new_model     # the property tests
//! ```

use std::f64::consts::PI;

use brdf::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use brdf::{Brdf, BrdfSample, Rgb};
use glam::{DVec2, DVec3};

/// Blinn–Phong: f = ks (n+8)/(8π) (n·h)ⁿ, h the half vector (the (n+8)/(8π) normalization of
/// Akenine-Möller et al., Real-Time Rendering, 3rd ed., §7.6), sampled cosine-weighted.
/// `cos_in_f` reproduces a classic mistake: multiplying f by cos θi a second time.
struct BlinnPhong {
    ks: f64,
    n: f64,
    cos_in_f: bool,
}

impl Brdf for BlinnPhong {
    fn name(&self) -> String {
        format!(
            "BlinnPhong(ks = {}, n = {}{})",
            self.ks,
            self.n,
            if self.cos_in_f { ", cos θi in f" } else { "" }
        )
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let h = (wi + wo).normalize();
        let f = self.ks * (self.n + 8.0) / (8.0 * PI) * h.z.powf(self.n);
        Rgb::splat(if self.cos_in_f { f * wi.z } else { f })
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

fn main() {
    let config = verify::CheckConfig::default();
    for model in [
        BlinnPhong { ks: 0.8, n: 40.0, cos_in_f: false },
        BlinnPhong { ks: 0.8, n: 40.0, cos_in_f: true },
    ] {
        let report = verify::verify_model(&model, &verify::CheckName::ALL, &config);
        println!("{}: {}", report.model, if report.passed { "PASS" } else { "FAIL" });
        for c in &report.checks {
            println!(
                "  {:<20} {}  {}",
                c.name.as_str(),
                if c.passed { "pass" } else { "FAIL" },
                c.summary
            );
        }
    }
    let broken = BlinnPhong { ks: 0.8, n: 40.0, cos_in_f: true };
    if let Err(message) = verify::properties::reciprocity(&broken, &Default::default()) {
        println!("\nproperty test of the broken variant:\n{message}");
    }
}

// The whole property suite (positivity, reciprocity, finite values, sample/pdf/weight
// consistency, pdf support, energy at random wo, its declared symmetry) for the model, in one line.
verify::brdf_property_tests!(blinn_phong, BlinnPhong { ks: 0.8, n: 40.0, cos_in_f: false });

#[cfg(test)]
mod broken {
    use super::*;

    /// The broken variant fails reciprocity, with a shrunk failing pair in the message.
    #[test]
    fn cosine_in_f_is_caught_by_reciprocity() {
        let broken = BlinnPhong { ks: 0.8, n: 40.0, cos_in_f: true };
        let err = verify::properties::reciprocity(&broken, &Default::default()).unwrap_err();
        assert!(err.contains("minimal failing input"), "{err}");
    }
}
