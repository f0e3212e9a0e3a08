//! A [`Light`] as a [`DirectionSampler`]: the distribution of its `sample`, over the whole
//! sphere of world directions, with the hints a sampler test uses — the sun or the cap as a
//! lobe, a map's pixel edges as a grid.

use std::f64::consts::{PI, TAU};

use brdf::batch::{DirectionDraws, Uniforms};
use brdf::sampler::DirectionSampler;
use brdf::{IncidentGrid, LobeHint};
use glam::{DVec2, DVec3};

use super::Light;

impl DirectionSampler for Light {
    fn name(&self) -> String {
        Light::name(self)
    }

    fn sample(&self, u: DVec2) -> Option<DVec3> {
        Light::sample(self, u).map(|s| s.dir)
    }

    fn pdf(&self, w: DVec3) -> f64 {
        Light::pdf(self, w)
    }

    /// [`Light::sample_many`] (a map's trigonometry four lanes at a time), its directions.
    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        let mut s = super::LightBatch::default();
        Light::sample_many(self, u, &mut s);
        out.w = s.dir;
        out.valid = s.valid;
    }

    /// The sun's disk (the sky), or the cone of a cap narrower than a hemisphere: axis and
    /// angular radius.
    fn lobe(&self) -> Option<LobeHint> {
        match self {
            Light::Sky(s) => Some(LobeHint::round(s.sun_direction(), s.sun_cos_radius().acos())),
            Light::Cap(c) if c.half_angle() < 90.0 => {
                Some(LobeHint::round(c.axis(), c.half_angle().to_radians()))
            }
            _ => None,
        }
    }

    /// A map's pixel edges: rows θ = πr/H and columns φ = 2πc/W, between which its density
    /// p(u, v)/(2π² sin θ) times the Jacobian sin θ is constant.
    fn grid(&self) -> Option<IncidentGrid> {
        match self {
            Light::Map(m) => {
                let (w, h) = (m.width(), m.height());
                Some(IncidentGrid {
                    theta: (1..h).map(|r| PI * r as f64 / h as f64).collect(),
                    phi: (1..w).map(|c| TAU * c as f64 / w as f64).collect(),
                })
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sampler_is_the_light_s_own_draw_and_density() {
        let sky = Light::sky();
        let u = DVec2::new(0.3, 0.8);
        let s = Light::sample(&sky, u).unwrap();
        let d: &dyn DirectionSampler = &sky;
        assert_eq!(d.sample(u), Some(s.dir));
        assert_eq!(d.pdf(s.dir), s.pdf);
        let hint = d.lobe().unwrap();
        let Light::Sky(inner) = &sky else { unreachable!() };
        assert_eq!(hint.axis, inner.sun_direction());
        assert!((hint.width.cos() - inner.sun_cos_radius()).abs() < 1e-15);
        assert!(d.grid().is_none());
    }

    #[test]
    fn the_batch_draws_are_the_scalar_draws() {
        let pixels = (0..32).map(|i| [1.0 + i as f32; 3]).collect();
        let map = Light::Map(super::super::LatLongMap::new(8, 4, pixels, "test").unwrap());
        let us: Uniforms = (0..23)
            .map(|i| DVec2::new((i as f64 + 0.5) / 23.0, (i * 7 % 23) as f64 / 23.0))
            .collect();
        for light in [Light::sky(), map] {
            let d: &dyn DirectionSampler = &light;
            let mut many = DirectionDraws::default();
            d.sample_many(&us, &mut many);
            assert_eq!(many.len(), 23);
            for i in 0..23 {
                assert_eq!(many.get(i), d.sample(us.get(i)), "{} draw {i}", d.name());
            }
        }
    }
}
