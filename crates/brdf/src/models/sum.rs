//! A sum of lobes, sampled by one-sample multiple importance sampling over the lobes.

use glam::{DVec2, DVec3};

use crate::geometry::direction_from_cos_theta;
use crate::warp::{discrete_pmf, sample_discrete};
use crate::{Brdf, BrdfError, BrdfSample, IncidentGrid, LobeHint, Rgb};

/// Nodes of the albedo tables in cos θo.
const TABLE_NODES: usize = 32;
/// Draws per node (and azimuth) of the albedo tables.
const TABLE_DRAWS: usize = 256;
/// The share of the total weight every lobe gets whatever its estimate, so that the mixture
/// density is positive wherever any lobe's is.
const WEIGHT_FLOOR: f64 = 1e-3;

/// `f_r = Σ_k f_k`: a sum of lobes (`Sum([Lambertian(albedo: 0.5), Microfacet(...)])` is the
/// everyday plastic).
///
/// **Sampling** is one-sample MIS with the balance heuristic (Veach 1997, §9.2.4): for each wo
/// lobe k is chosen with probability p_k(wo), then draws wi; the density is the mixture
/// `pdf(wi, wo) = Σ_k p_k(wo) pdf_k(wi, wo)` and the weight `f_r cos θi / pdf`. The
/// probabilities are deterministic functions of wo, so the pdf is exact whatever they are:
/// they only decide the variance.
///
/// **The probabilities** are proportional to each lobe's albedo at wo, estimated cheaply:
/// [`Brdf::albedo_estimate`] where the lobe has a closed form (a Lambertian's albedo), and
/// otherwise a table built once at construction — the mean sample weight (over the channels)
/// of 256 deterministic draws (a rank-1 lattice) at each of 32 values of cos θo (and 4
/// azimuths for an anisotropic lobe), linearly interpolated in cos θo. For a lobe sampled in
/// proportion to f cos θi (visible normals: weights ≤ 1), 256 draws give the albedo to a few
/// per cent. Every lobe keeps at least 0.1 % of the total weight (split evenly), so the
/// mixture density is positive wherever any lobe's is.
///
/// ```
/// use brdf::{Brdf, Lambertian, Rgb, spec::ModelSpec};
/// use glam::{DVec2, DVec3};
/// let plastic = ModelSpec::parse(
///     "Sum([Lambertian(albedo: 0.5), Microfacet(distribution: GGX, alpha: 0.2, fresnel: Dielectric(eta: 1.5))])",
/// )?.build()?;
/// let wo = DVec3::new(0.6, 0.0, 0.8);
/// let s = plastic.sample(wo, DVec2::new(0.3, 0.6)).unwrap();
/// assert!((s.pdf / plastic.pdf(s.wi, wo) - 1.0).abs() < 1e-12);
/// # Ok::<(), brdf::BrdfError>(())
/// ```
pub struct Sum {
    lobes: Vec<Box<dyn Brdf>>,
    /// Per lobe, its albedo table, or `None` when it has a closed-form estimate.
    tables: Vec<Option<Vec<f64>>>,
}

impl Sum {
    /// The sum of `lobes` (at least one).
    pub fn new(lobes: Vec<Box<dyn Brdf>>) -> Result<Sum, BrdfError> {
        if lobes.is_empty() {
            return Err(BrdfError::InvalidParameter {
                model: "Sum",
                field: "lobes".into(),
                value: "[]".into(),
                requirement: "must hold at least one lobe",
            });
        }
        let tables = lobes
            .iter()
            .map(|l| l.albedo_estimate(DVec3::Z).is_none().then(|| albedo_table(l.as_ref())))
            .collect();
        Ok(Sum { lobes, tables })
    }

    /// The lobes.
    pub fn lobes(&self) -> &[Box<dyn Brdf>] {
        &self.lobes
    }

    /// The albedo estimate of lobe `k` at wo (≥ 0; 0 for a non-finite estimate).
    fn estimate(&self, k: usize, wo: DVec3) -> f64 {
        let e = match &self.tables[k] {
            None => self.lobes[k].albedo_estimate(wo).unwrap_or(0.0),
            Some(t) => interpolate(t, wo.z),
        };
        if e.is_finite() { e.max(0.0) } else { 0.0 }
    }

    /// The probabilities (unnormalized weights) with which lobes are chosen at wo.
    fn weights(&self, wo: DVec3, out: &mut [f64]) {
        let mut total = 0.0;
        for (k, w) in out.iter_mut().enumerate() {
            *w = self.estimate(k, wo);
            total += *w;
        }
        let n = out.len() as f64;
        if total > 0.0 && total.is_finite() {
            let floor = WEIGHT_FLOOR * total / n;
            out.iter_mut().for_each(|w| *w += floor);
        } else {
            out.iter_mut().for_each(|w| *w = 1.0);
        }
    }

    /// The probability with which lobe `k` is chosen at `wo`.
    pub fn lobe_probability(&self, k: usize, wo: DVec3) -> f64 {
        with_weights(self.lobes.len(), |w| {
            self.weights(wo, w);
            discrete_pmf(w, k)
        })
    }
}

/// Runs `f` on a scratch slice of `n` weights (on the stack for up to 8 lobes).
#[inline]
fn with_weights<T>(n: usize, f: impl FnOnce(&mut [f64]) -> T) -> T {
    if n <= 8 {
        let mut w = [0.0; 8];
        f(&mut w[..n])
    } else {
        f(&mut vec![0.0; n])
    }
}

/// The cos θo of table node `i`.
fn node(i: usize) -> f64 {
    (i as f64 + 0.5) / TABLE_NODES as f64
}

/// The albedo table of a lobe: the mean sample weight over deterministic draws at each node.
fn albedo_table(lobe: &dyn Brdf) -> Vec<f64> {
    let phis: &[f64] = if lobe.is_isotropic() { &[0.0] } else { &[0.0, 0.785, 1.571, 2.356] };
    let g = 0.618_033_988_749_894_8;
    (0..TABLE_NODES)
        .map(|i| {
            let mut sum = 0.0;
            for &phi in phis {
                let wo = direction_from_cos_theta(node(i), phi);
                for j in 0..TABLE_DRAWS {
                    let u =
                        DVec2::new((j as f64 + 0.5) / TABLE_DRAWS as f64, (j as f64 * g).fract());
                    if let Some(s) = lobe.sample(wo, u) {
                        let w = s.weight.mean();
                        if w.is_finite() {
                            sum += w;
                        }
                    }
                }
            }
            sum / (TABLE_DRAWS * phis.len()) as f64
        })
        .collect()
}

/// Linear interpolation of a table in cos θo, clamped at the end nodes.
#[inline]
fn interpolate(t: &[f64], cos_o: f64) -> f64 {
    let x = (cos_o * TABLE_NODES as f64 - 0.5).clamp(0.0, (TABLE_NODES - 1) as f64);
    let i = (x as usize).min(TABLE_NODES - 2);
    let f = x - i as f64;
    t[i] * (1.0 - f) + t[i + 1] * f
}

impl Brdf for Sum {
    fn name(&self) -> String {
        let parts: Vec<String> = self.lobes.iter().map(|l| l.name()).collect();
        format!("Sum({})", parts.join(" + "))
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        let mut f = Rgb::ZERO;
        for l in &self.lobes {
            f += l.eval(wi, wo);
        }
        f
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        with_weights(self.lobes.len(), |w| {
            self.weights(wo, w);
            let choice = sample_discrete(w, u.x)?;
            let s = self.lobes[choice.index].sample(wo, DVec2::new(choice.remapped, u.y))?;
            let total: f64 = w.iter().sum();
            let mut pdf = 0.0;
            let mut f = Rgb::ZERO;
            for (k, l) in self.lobes.iter().enumerate() {
                let p = if k == choice.index { s.pdf } else { l.pdf(s.wi, wo) };
                pdf += w[k] / total * p;
                f += l.eval(s.wi, wo);
            }
            BrdfSample::from_eval(s.wi, pdf, f * s.wi.z)
        })
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        with_weights(self.lobes.len(), |w| {
            self.weights(wo, w);
            let total: f64 = w.iter().sum();
            self.lobes.iter().zip(w.iter()).map(|(l, wk)| wk / total * l.pdf(wi, wo)).sum()
        })
    }

    /// The narrowest lobe's hint: integrators split their panels around the sharpest peak.
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.lobes.iter().filter_map(|l| l.lobe(wo)).min_by(|a, b| a.width.total_cmp(&b.width))
    }

    /// The union of the lobes' grids when every lobe has one.
    fn incident_grid(&self, wo: DVec3) -> Option<IncidentGrid> {
        union_of(self.lobes.iter().map(|l| l.incident_grid(wo)))
    }

    fn pdf_grid(&self, wo: DVec3) -> Option<IncidentGrid> {
        union_of(self.lobes.iter().map(|l| l.pdf_grid(wo)))
    }

    fn is_isotropic(&self) -> bool {
        self.lobes.iter().all(|l| l.is_isotropic())
    }

    fn is_mirror_symmetric(&self) -> bool {
        self.lobes.iter().all(|l| l.is_mirror_symmetric())
    }

    fn albedo_estimate(&self, wo: DVec3) -> Option<f64> {
        Some((0..self.lobes.len()).map(|k| self.estimate(k, wo)).sum())
    }
}

/// The union of the lines of every grid; `None` when one of them is `None`.
fn union_of(grids: impl Iterator<Item = Option<IncidentGrid>>) -> Option<IncidentGrid> {
    let mut out = IncidentGrid { theta: Vec::new(), phi: Vec::new() };
    for g in grids {
        let g = g?;
        out.theta.extend(g.theta);
        out.phi.extend(g.phi);
    }
    for v in [&mut out.theta, &mut out.phi] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spherical_direction;
    use crate::{Lambertian, ModifiedPhong, Phong, PhongNormalization};

    fn plastic() -> Sum {
        let spec = crate::spec::ModelSpec::parse(
            "Sum([Lambertian(albedo: (0.5, 0.3, 0.2)), Microfacet(distribution: GGX, \
             alpha: (0.1, 0.3), fresnel: Dielectric(eta: 1.5))])",
        )
        .unwrap();
        let crate::spec::ModelSpec::Sum(lobes) = spec else { panic!() };
        Sum::new(lobes.iter().map(|s| s.build().unwrap()).collect()).unwrap()
    }

    #[test]
    fn empty_sum_is_an_error() {
        let e = Sum::new(Vec::new()).err().unwrap().to_string();
        assert_eq!(e, "Sum: `lobes` = []: must hold at least one lobe");
    }

    /// The modified Phong model is a sum of a Lambertian and a Phong lobe: same f_r.
    #[test]
    fn modified_phong_is_a_sum_of_its_lobes() {
        let (kd, ks) = (Rgb::splat(0.4), Rgb::new(0.5, 0.5, 0.3));
        let mp = ModifiedPhong::new(kd, ks, 30.0, PhongNormalization::Energy).unwrap();
        let sum = Sum::new(vec![
            Box::new(Lambertian::new(kd).unwrap()),
            Box::new(Phong::new(30.0, ks, PhongNormalization::Energy).unwrap()),
        ])
        .unwrap();
        for (a, b) in [((0.3, 0.1), (0.35, 3.3)), ((1.0, 2.0), (0.2, 0.5))] {
            let (wi, wo) = (spherical_direction(a.0, a.1), spherical_direction(b.0, b.1));
            assert!((sum.eval(wi, wo) - mp.eval(wi, wo)).max_channel().abs() < 1e-15);
        }
    }

    #[test]
    fn sample_weight_and_pdf_are_the_mixture() {
        let m = plastic();
        for (t, p) in [(0.0, 0.0), (0.7, 1.0), (1.4, 2.0)] {
            let wo = spherical_direction(t, p);
            let pd = m.lobe_probability(0, wo);
            let ps = m.lobe_probability(1, wo);
            assert!((pd + ps - 1.0).abs() < 1e-15 && pd > 1e-3 && ps > 1e-3, "{pd} {ps}");
            for i in 0..300 {
                let u = DVec2::new((i as f64 + 0.5) / 300.0, (i as f64 * 0.618_034).fract());
                let Some(s) = m.sample(wo, u) else { continue };
                let pdf = m.pdf(s.wi, wo);
                let mix = pd * m.lobes[0].pdf(s.wi, wo) + ps * m.lobes[1].pdf(s.wi, wo);
                assert!((s.pdf / pdf - 1.0).abs() < 1e-12 && (pdf / mix - 1.0).abs() < 1e-12);
                let w = m.eval(s.wi, wo) * s.wi.z / s.pdf;
                assert!((w - s.weight).max_channel().abs() < 1e-12 * w.max_channel().max(1e-300));
            }
        }
    }

    /// The table of a lobe whose albedo is known: a Lambertian seen without its closed form
    /// (a wrapper that hides `albedo_estimate`) tabulates to its albedo (its weights are exact;
    /// one of the 256 draws lands on the rim of the disk, at the horizon, and fails).
    #[test]
    fn albedo_tables_estimate_the_albedo() {
        struct Hidden(Lambertian);
        impl Brdf for Hidden {
            fn name(&self) -> String {
                self.0.name()
            }
            fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
                self.0.eval(wi, wo)
            }
            fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
                self.0.sample(wo, u)
            }
            fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
                self.0.pdf(wi, wo)
            }
        }
        let t = albedo_table(&Hidden(Lambertian::new(Rgb::new(0.2, 0.5, 0.8)).unwrap()));
        assert!(t.iter().all(|v| (v - 0.5 * 255.0 / 256.0).abs() < 1e-15), "{t:?}");
        assert_eq!(interpolate(&t, 0.0), t[0]);
        let ramp: Vec<f64> = (0..TABLE_NODES).map(node).collect();
        assert!((interpolate(&ramp, 0.37) - 0.37).abs() < 1e-15);
    }
}
