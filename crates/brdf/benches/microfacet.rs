//! eval, sample and pdf of the microfacet models (targets: GGX eval ≤ 30 ns, VNDF sample
//! ≤ 60 ns, pdf ≤ 30 ns; Beckmann's VNDF sample ≤ 200 ns), with Lambertian and Phong n = 100 measured in the same run as the
//! baseline (and `baseline/exp`, one `f64::exp`), so that figures read as ratios on a noisy
//! machine. Each call cycles through 1024 precomputed inputs so nothing is constant-folded.
//! Static dispatch on the concrete types, as a renderer would call them.
//!
//! `cargo bench -p brdf --bench microfacet -- --warm-up-time 1 --measurement-time 3`

mod common;

use brdf::microfacet::{Alpha, Distribution, Masking};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling, Sum};
use brdf::{Lambertian, Phong, PhongNormalization, Rgb};
use common::{Calls, baseline_exp, bench_model, inputs};
use criterion::{Criterion, criterion_group, criterion_main};

fn microfacet(d: Distribution, alpha: Alpha, sampling: MicrofacetSampling) -> Microfacet {
    Microfacet::new(d, alpha, Masking::HeightCorrelated, Fresnel::One, sampling).unwrap()
}

fn benches(c: &mut Criterion) {
    let inp = inputs();
    baseline_exp(c, &inp);
    let lambert = Lambertian::new(Rgb::splat(0.8)).unwrap();
    let phong = Phong::new(100.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    bench_model(c, "baseline_lambertian", &lambert, &inp, Calls::All);
    bench_model(c, "baseline_phong", &phong, &inp, Calls::All);
    let iso = Alpha::Isotropic(0.3);
    bench_model(
        c,
        "ggx_vndf",
        &microfacet(Distribution::Ggx, iso, MicrofacetSampling::Vndf),
        &inp,
        Calls::All,
    );
    let caps = microfacet(Distribution::Ggx, iso, MicrofacetSampling::VndfSphericalCap);
    bench_model(c, "ggx_vndf_caps", &caps, &inp, Calls::Sample);
    let aniso =
        microfacet(Distribution::Ggx, Alpha::Anisotropic(0.2, 0.5), MicrofacetSampling::Vndf);
    bench_model(c, "ggx_aniso_vndf", &aniso, &inp, Calls::Sample);
    bench_model(
        c,
        "ggx_ndf",
        &microfacet(Distribution::Ggx, iso, MicrofacetSampling::Ndf),
        &inp,
        Calls::Sample,
    );
    let beckmann = microfacet(Distribution::Beckmann, iso, MicrofacetSampling::Vndf);
    bench_model(c, "beckmann_vndf", &beckmann, &inp, Calls::All);
    let conductor = Microfacet::new(
        Distribution::Ggx,
        iso,
        Masking::HeightCorrelated,
        Fresnel::Conductor { eta: Rgb::new(0.2, 0.9, 1.1), k: Rgb::new(3.9, 2.4, 2.2) },
        MicrofacetSampling::Vndf,
    )
    .unwrap();
    bench_model(c, "ggx_conductor", &conductor, &inp, Calls::All);
    let plastic = Sum::new(vec![
        Box::new(Lambertian::new(Rgb::splat(0.5)).unwrap()),
        Box::new(
            Microfacet::new(
                Distribution::Ggx,
                iso,
                Masking::HeightCorrelated,
                Fresnel::Dielectric { eta: 1.5 },
                MicrofacetSampling::Vndf,
            )
            .unwrap(),
        ),
    ])
    .unwrap();
    bench_model(c, "plastic_sum", &plastic, &inp, Calls::All);
}

criterion_group! {
    name = microfacet_models;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = benches
}
criterion_main!(microfacet_models);
