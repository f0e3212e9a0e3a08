//! The chi-square test of `verify::chi2` on every chart: correct samplers pass, broken ones
//! (pdf × 1.02, a ±2 % tilt, a too-narrow lobe) fail; the power figures are what the test
//! actually rejects; too few samples is a failure, never a pass; the tables' and MERL's
//! samplers (tests moved here from `brdf`, which cannot depend on `verify`).

mod broken_models;

use std::f64::consts::PI;

use brdf::geometry::{reflect_about_normal, spherical_direction};
use brdf::models::table::Layout;
use brdf::sampler::{BrdfAt, DirectionSampler};
use brdf::{Brdf, BrdfSample, IncidentGrid, LobeHint, Phong, PhongNormalization, Rgb, Table};
use broken_models::{TiltedPdf, WidthOff};
use glam::{DVec2, DVec3};
use verify::chi2::{ChartKind, Chi2Config, Chi2Outcome, Chi2Test, chi2_test};

/// Tests in this file sharing α = 0.01 (Šidák).
const TESTS: usize = 24;

fn config(chart: ChartKind) -> Chi2Config {
    Chi2Config { tests: TESTS, chart: Some(chart), ..Chi2Config::default() }
}

fn run(sampler: &dyn DirectionSampler, c: &Chi2Config) -> Chi2Outcome {
    let r = chi2_test(sampler, c).unwrap();
    let p = r.power;
    eprintln!(
        "{} [{}]: {} p = {:.2e}, χ² = {:.1}, dof = {}, TV* = {:.2e}, width* = {:?}{}",
        r.sampler,
        r.chart.as_str(),
        if r.passed { "pass" } else { "FAIL" },
        r.p_value,
        r.statistic,
        r.dof,
        p.map_or(f64::NAN, |p| p.total_variation),
        p.and_then(|p| p.width_relative_error),
        r.reason.as_deref().map(|m| format!(" ({m})")).unwrap_or_default()
    );
    r
}

/// A sampler whose draws are pulled towards (`factor` < 1) or pushed away from a lobe axis:
/// the angle α from the axis becomes factor·α, the azimuth about it unchanged, while `pdf`
/// still claims the inner sampler's density — a lobe drawn too narrow by 1 − factor.
struct Stretched<S> {
    inner: S,
    axis: DVec3,
    factor: f64,
}

impl<S: DirectionSampler> DirectionSampler for Stretched<S> {
    fn name(&self) -> String {
        format!("{} drawn {:+.1} % wide", self.inner.name(), 100.0 * (self.factor - 1.0))
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        let w = self.inner.sample(u)?;
        let c = w.dot(self.axis).clamp(-1.0, 1.0);
        let perp = w - c * self.axis;
        let len = perp.length();
        if len < 1e-15 {
            return Some(w);
        }
        let (s, c) = (self.factor * c.acos()).sin_cos();
        Some(c * self.axis + s * perp / len)
    }
    fn pdf(&self, w: DVec3) -> f64 {
        self.inner.pdf(w)
    }
    fn lobe(&self) -> Option<LobeHint> {
        self.inner.lobe()
    }
    fn grid(&self) -> Option<IncidentGrid> {
        self.inner.grid()
    }
}

fn phong(n: f64) -> Phong {
    Phong::new(n, Rgb::ONE, PhongNormalization::Lobe).unwrap()
}

fn example_table() -> Box<dyn Brdf> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/models/phong10-table.ron");
    brdf::spec::load_model(path).unwrap()
}

/// A sampler whose `pdf` claims `scale` times its density.
struct Scaled<S> {
    inner: S,
    scale: f64,
}

impl<S: DirectionSampler> DirectionSampler for Scaled<S> {
    fn name(&self) -> String {
        format!("{} with pdf × {}", self.inner.name(), self.scale)
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.inner.sample(u)
    }
    fn pdf(&self, w: DVec3) -> f64 {
        self.scale * self.inner.pdf(w)
    }
    fn lobe(&self) -> Option<LobeHint> {
        self.inner.lobe()
    }
    fn grid(&self) -> Option<IncidentGrid> {
        self.inner.grid()
    }
}

/// One chart of `rows × cols` cells, one model at one wo: the correct sampler passes; ×1.02
/// (∫ pdf = 1.02), a ±2 % tilt between the halves y ≥ 0 and y < 0 (∫ pdf unchanged; total
/// variation 1 %) and a lobe drawn `narrow` too narrow fail. The tilt's total variation and
/// the narrowing are larger than what the correct test says it rejects with probability 0.99
/// (so that a failure is what the figures predict).
fn chart_case(
    chart: ChartKind,
    (rows, cols): (usize, usize),
    model: Box<dyn Brdf>,
    wo: DVec3,
    narrow: f64,
) {
    let c = Chi2Config { rows, cols, ..config(chart) };
    let at = BrdfAt::new(model.as_ref(), wo);
    let ok = run(&at, &c);
    assert!(ok.passed && ok.chart == chart, "{ok:?}");
    let power = ok.power.unwrap();
    assert!(power.total_variation < 0.01, "{power:?}");
    let r = run(&Scaled { inner: &at, scale: 1.02 }, &c);
    assert!(!r.passed && r.reason.as_deref().unwrap().contains("integrates to"), "{r:?}");
    let axis = reflect_about_normal(wo);
    if let Some(w) = power.width_relative_error {
        assert!(narrow > w, "{narrow} is below what the test can see ({w})");
    }
    let r = run(&Stretched { inner: &at, axis, factor: 1.0 - narrow }, &c);
    assert!(!r.passed && r.reason.is_none(), "{r:?}");
    let tilted = TiltedPdf { inner: model, tilt: 0.02 };
    let r = run(&BrdfAt::new(&tilted, wo), &c);
    assert!(!r.passed && r.reason.is_none(), "{r:?}");
}

#[test]
fn the_equal_area_chart_passes_a_correct_sampler_and_fails_broken_ones() {
    chart_case(
        ChartKind::EqualArea,
        (50, 100),
        Box::new(phong(20.0)),
        spherical_direction(0.7, 0.0),
        0.06,
    );
}

#[test]
fn the_lobe_chart_passes_a_correct_sampler_and_fails_broken_ones() {
    chart_case(
        ChartKind::Lobe,
        (50, 40),
        Box::new(phong(20.0)),
        spherical_direction(0.7, 0.0),
        0.03,
    );
}

#[test]
fn the_equal_count_chart_passes_a_correct_sampler_and_fails_broken_ones() {
    chart_case(
        ChartKind::EqualCount,
        (32, 32),
        Box::new(phong(20.0)),
        spherical_direction(0.7, 0.0),
        0.04,
    );
}

#[test]
fn the_grid_chart_passes_a_correct_sampler_and_fails_broken_ones() {
    chart_case(ChartKind::Grid, (50, 100), example_table(), spherical_direction(0.5, 0.0), 0.04);
}

/// The hints choose the chart: a grid → grid, a sharp lobe → lobe, otherwise equal area; a
/// chart asked for is used; the grid chart of a sampler without a grid is an error.
#[test]
fn the_chart_follows_the_hints_and_can_be_overridden() {
    let c = Chi2Config { samples: 1000, ..Chi2Config::default() };
    let kind = |m: &dyn Brdf, c: &Chi2Config| {
        Chi2Test::new(&BrdfAt::new(m, DVec3::Z), c).map(|t| t.chart().kind())
    };
    assert_eq!(kind(&phong(100.0), &c), Ok(ChartKind::Lobe));
    assert_eq!(kind(&phong(2.0), &c), Ok(ChartKind::EqualArea));
    assert_eq!(kind(example_table().as_ref(), &c), Ok(ChartKind::Grid));
    let lambert = brdf::Lambertian::new(Rgb::ONE).unwrap();
    assert_eq!(kind(&lambert, &c), Ok(ChartKind::EqualArea));
    let forced = Chi2Config { chart: Some(ChartKind::EqualCount), ..c };
    assert_eq!(kind(&phong(100.0), &forced), Ok(ChartKind::EqualCount));
    let grid = Chi2Config { chart: Some(ChartKind::Grid), ..c };
    assert!(kind(&lambert, &grid).unwrap_err().to_string().contains("grid"));
}

/// The lobe chart of a sharp lobe keeps ~1000 and more unpooled cells at 10⁶ samples, and the
/// power of the default (10⁶ samples, 50 × 100 cells) on Phong n = 1000 at θo = 30° is a
/// total variation of 0.94 % over the bins and a width error of 0.95 %. The figure is right:
/// a lobe drawn 2 % too narrow is rejected, with a statistic whose excess over its dof is the
/// noncentrality N·Σ d²/p the width figure predicts for 2 % (λ* · (2 %/ε*)²), within 4
/// standard deviations √(2(dof + 2λ)). (At 10⁸ samples the same test rejects a 0.2 % error:
/// `cargo run --release -p verify --example chi2_power`.)
#[test]
fn the_power_of_the_default_is_stated_and_is_what_the_test_rejects() {
    let wo = spherical_direction(30f64.to_radians(), 0.0);
    let c = Chi2Config { tests: TESTS, ..Chi2Config::default() };
    let ok = run(&BrdfAt::new(&phong(1000.0), wo), &c);
    assert!(ok.passed && ok.chart == ChartKind::Lobe && ok.bins > 1000, "{ok:?}");
    let p = ok.power.unwrap();
    let width = p.width_relative_error.unwrap();
    eprintln!("power of the default: {p:?}");
    assert!((0.007..0.012).contains(&p.total_variation), "{p:?}");
    assert!((0.008..0.011).contains(&width), "{p:?}");
    let narrow = run(&BrdfAt::new(&WidthOff::new(1000.0, -0.02), wo), &c);
    assert!(!narrow.passed && narrow.reason.is_none(), "{narrow:?}");
    let lambda = p.noncentrality * (0.02 / width).powi(2);
    let excess = narrow.statistic - narrow.dof as f64;
    let sd = (2.0 * (narrow.dof as f64 + 2.0 * lambda)).sqrt();
    assert!((excess - lambda).abs() < 4.0 * sd, "excess {excess} vs λ = {lambda} ± {sd}");
}

/// A sampler as a user writes it: another one's draws and pdf, without its hints.
struct Unhinted<'a>(&'a dyn DirectionSampler);

impl DirectionSampler for Unhinted<'_> {
    fn name(&self) -> String {
        format!("{} (no hint)", self.0.name())
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.0.sample(u)
    }
    fn pdf(&self, w: DVec3) -> f64 {
        self.0.pdf(w)
    }
}

/// Without a hint, a sharp lobe is found in the pdf and tested on the lobe chart about it,
/// as with the hint: ~1000 and more unpooled cells, the power within a fifth of the hinted
/// test's, and a lobe drawn 2 % too narrow rejected (on the equal-area cells the default
/// chose before, the same test kept 37 bins and stated no width power). A broad lobe keeps
/// the equal-area chart.
#[test]
fn a_sharp_lobe_without_a_hint_is_tested_on_the_cells_of_the_lobe_found() {
    let wo = spherical_direction(30f64.to_radians(), 0.0);
    let c = Chi2Config { tests: TESTS, ..Chi2Config::default() };
    let model = phong(1000.0);
    let hinted = BrdfAt::new(&model, wo);
    let with_hint = run(&hinted, &c);
    let without = run(&Unhinted(&hinted), &c);
    eprintln!("hinted {with_hint:?}\nunhinted {without:?}");
    assert!(
        without.passed && without.chart == ChartKind::Lobe && without.bins > 1000,
        "{without:?}"
    );
    let (p, q) = (with_hint.power.unwrap(), without.power.unwrap());
    assert!((q.total_variation / p.total_variation - 1.0).abs() < 0.2, "{p:?} vs {q:?}");
    let narrow = WidthOff::new(1000.0, -0.02);
    let broken = run(&Unhinted(&BrdfAt::new(&narrow, wo)), &c);
    assert!(!broken.passed && broken.reason.is_none(), "{broken:?}");
    let lambert = brdf::Lambertian::new(Rgb::ONE).unwrap();
    let broad = BrdfAt::new(&lambert, wo);
    let broad = Unhinted(&broad);
    let t = Chi2Test::new(&broad, &Chi2Config { samples: 1000, ..c }).unwrap();
    assert_eq!(t.chart().kind(), ChartKind::EqualArea);
}

/// The rejection probability the power figure states, measured: 40 independent histograms
/// (seeds) of a lobe drawn ε* too narrow are rejected at least 36 times (0.99 is stated;
/// P(≤ 35 of 40) < 10⁻⁴ at 0.99, so the figure is not optimistic), and a lobe drawn ε*/3
/// too narrow is rejected far less often (the figure is not a loose upper bound either).
/// The expected counts are computed once and shared: the phases are separate.
#[test]
fn the_width_power_is_the_measured_rejection_rate() {
    let model = phong(100.0);
    let wo = spherical_direction(0.5, 0.0);
    let at = BrdfAt::new(&model, wo);
    let c = Chi2Config { samples: 100_000, rows: 20, cols: 20, ..Chi2Config::default() };
    let test = Chi2Test::new(&at, &c).unwrap();
    let h = test.histogram();
    let expected = test.expected_counts(None);
    let ok = test.statistic(&h, &expected);
    let eps = ok.power.unwrap().width_relative_error.unwrap();
    let axis = reflect_about_normal(wo);
    let rate = |narrow: f64| {
        let s = Stretched { inner: &at, axis, factor: 1.0 - narrow };
        (0..40u64)
            .filter(|&seed| {
                let cs = Chi2Config { seed: 1000 + seed, ..c };
                let t = Chi2Test::with_chart(&s, &cs, test.chart().clone()).unwrap();
                !t.statistic(&t.histogram(), &expected).passed
            })
            .count()
    };
    let (full, third) = (rate(eps), rate(eps / 3.0));
    eprintln!("ε* = {eps:.4}: rejected {full}/40 at ε*, {third}/40 at ε*/3");
    assert!(full >= 36, "{full}/40 at ε* = {eps}");
    assert!(third <= 20, "{third}/40 at ε*/3");
}

/// Too few samples for the cells is a failure that says so, never a pass.
#[test]
fn too_few_samples_fail_as_insufficient() {
    for samples in [1, 100, 5000] {
        let c = Chi2Config { samples, ..Chi2Config::default() };
        let r = run(&BrdfAt::new(&phong(50.0), spherical_direction(0.5, 0.0)), &c);
        assert!(!r.passed, "{samples}: {r:?}");
        assert!(r.reason.as_deref().unwrap().starts_with("insufficient"), "{r:?}");
    }
    let zero = Chi2Config { samples: 0, ..Chi2Config::default() };
    assert!(chi2_test(&BrdfAt::new(&phong(50.0), DVec3::Z), &zero).is_err());
}

/// A sampler with a NaN pdf in a small cone, and one drawing a non-finite direction now and
/// then: both fail with the reason.
#[test]
fn non_finite_pdfs_and_directions_fail_with_a_reason() {
    struct Bad(Phong, bool);
    impl DirectionSampler for Bad {
        fn name(&self) -> String {
            "bad".into()
        }
        fn sample(&self, u: DVec2) -> Option<DVec3> {
            if self.1 && u.x < 1e-4 {
                return Some(DVec3::new(f64::NAN, 0.0, 1.0));
            }
            self.0.sample(DVec3::Z, u).map(|s| s.wi)
        }
        fn pdf(&self, w: DVec3) -> f64 {
            if !self.1 && w.z > 0.999 { f64::NAN } else { self.0.pdf(w, DVec3::Z) }
        }
    }
    let c = Chi2Config { samples: 100_000, ..Chi2Config::default() };
    let r = run(&Bad(phong(10.0), false), &c);
    assert!(!r.passed && r.reason.as_deref().unwrap().contains("not finite"), "{r:?}");
    let r = run(&Bad(phong(10.0), true), &c);
    assert!(!r.passed && r.reason.as_deref().unwrap().contains("non-finite direction"), "{r:?}");
}

/// An anisotropic lobe that turns with φo and vanishes over half of the φi circle (from the
/// table tests of `brdf`): f = (1 + ½ cos φi) · max(cos(φi − φo), 0)⁴ · (1 + sin θo) / π.
struct TurningLobe;

impl Brdf for TurningLobe {
    fn name(&self) -> String {
        "turning lobe".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let (_, phi_i) = brdf::geometry::spherical_angles(wi);
        let (theta_o, phi_o) = brdf::geometry::spherical_angles(wo);
        let v = (1.0 + 0.5 * phi_i.cos())
            * (phi_i - phi_o).cos().max(0.0).powi(4)
            * (1.0 + theta_o.sin())
            / PI;
        Rgb::new(v, 0.5 * v, 0.25 * v)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let wi = brdf::warp::sample_uniform_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { 0.5 / PI } else { 0.0 }
    }
}

/// A table's sampler with u.y → u.y^1.05 (mass shifted between θ rows by a few percent).
struct Distorted<'a>(&'a Table, DVec3);

impl DirectionSampler for Distorted<'_> {
    fn name(&self) -> String {
        format!("{} with u.y^1.05", self.0.name())
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.0.sample(self.1, DVec2::new(u.x, u.y.powf(1.05))).map(|s| s.wi)
    }
    fn pdf(&self, w: DVec3) -> f64 {
        self.0.pdf(w, self.1)
    }
    fn grid(&self) -> Option<IncidentGrid> {
        self.0.pdf_grid(self.1)
    }
}

/// Tables (an isotropic Phong n = 10 and a full-layout turning lobe): 10⁶ draws pass on their
/// grid with ∫ pdf = 1 to 1e-12, and the distorted sampler fails.
#[test]
fn table_samplers_pass_on_their_grid_and_a_distorted_one_fails() {
    let iso = Layout::Isotropic { theta_i: 16, theta_o: 16, delta_phi: 32 };
    let phong = Table::tabulate(&phong(10.0), iso).unwrap();
    let full = Layout::Full { theta_i: 10, phi_i: 16, theta_o: 8, phi_o: 12 };
    let turning = Table::tabulate(&TurningLobe, full).unwrap();
    let c = Chi2Config { tests: TESTS, ..Chi2Config::default() };
    for (table, wo) in
        [(&phong, spherical_direction(0.6, 0.4)), (&turning, spherical_direction(0.8, 2.5))]
    {
        let r = run(&BrdfAt::new(table, wo), &c);
        assert!(r.passed && r.chart == ChartKind::Grid, "{r:?}");
        assert!((r.pdf_integral - 1.0).abs() < 1e-12 && !r.conditional, "{r:?}");
        let r = run(&Distorted(table, wo), &c);
        assert!(!r.passed && r.reason.is_none(), "{r:?}");
    }
}

/// A MERL file's sampler (a tabulated modified Phong, nearest bin, mixed with cosine
/// sampling) passes on the cells of its sampling grid, with ∫ pdf known well enough that the
/// test is not conditional; its draws are rejected against the sampling table's density alone
/// (the mixture's cosine part left out), and the `sampling` check fails with its pdf tilted by
/// ±2 %.
#[test]
fn a_merl_sampler_passes_on_its_grid_and_fails_tilted_or_against_the_table_alone() {
    let model = brdf::ModifiedPhong::new(
        Rgb::new(0.2, 0.15, 0.1),
        Rgb::splat(0.5),
        60.0,
        PhongNormalization::Energy,
    )
    .unwrap();
    let merl = brdf::measured::Merl::tabulate(&model).unwrap();
    struct AgainstTable<'a>(&'a brdf::measured::Merl, DVec3);
    impl DirectionSampler for AgainstTable<'_> {
        fn name(&self) -> String {
            "MERL draws against the table's density".into()
        }
        fn sample(&self, u: DVec2) -> Option<DVec3> {
            self.0.sample(self.1, u).map(|s| s.wi)
        }
        fn pdf(&self, w: DVec3) -> f64 {
            self.0.sampling_table().unwrap().pdf(w, self.1)
        }
        fn grid(&self) -> Option<IncidentGrid> {
            self.0.pdf_grid(self.1)
        }
    }
    let c = Chi2Config { tests: TESTS, ..Chi2Config::default() };
    for theta in [35f64, 75.0] {
        let wo = spherical_direction(theta.to_radians(), 0.7);
        let r = run(&BrdfAt::new(&merl, wo), &c);
        assert!(r.passed && !r.conditional && r.chart == ChartKind::Grid, "{r:?}");
        let r = run(&AgainstTable(&merl, wo), &c);
        assert!(!r.passed, "θo = {theta}: the wrong density was accepted: {r:?}");
    }
    let tilted = TiltedPdf { inner: Box::new(merl), tilt: 0.02 };
    let r =
        verify::run_check(&tilted, verify::CheckName::Sampling, &verify::CheckConfig::default());
    assert!(!r.passed, "{}", r.summary);
}

/// The equal-count chart's cells expect equal counts under the claimed pdf (to the resolution
/// of its preliminary pass), for a sharp lobe about its hint and for a lobe found by a scan
/// (a sampler without hints).
#[test]
fn equal_count_cells_expect_equal_counts() {
    struct NoHints<'a>(BrdfAt<'a, Phong>);
    impl DirectionSampler for NoHints<'_> {
        fn name(&self) -> String {
            self.0.name()
        }
        fn sample(&self, u: DVec2) -> Option<DVec3> {
            self.0.sample(u)
        }
        fn pdf(&self, w: DVec3) -> f64 {
            self.0.pdf(w)
        }
    }
    let model = phong(300.0);
    let at = BrdfAt::new(&model, spherical_direction(0.6, 1.0));
    let c = Chi2Config {
        rows: 16,
        cols: 16,
        samples: 100_000,
        chart: Some(ChartKind::EqualCount),
        ..Chi2Config::default()
    };
    for sampler in [&at as &dyn DirectionSampler, &NoHints(at)] {
        let t = Chi2Test::new(sampler, &c).unwrap();
        let e = t.expected_counts(None);
        let mean = e.cells.iter().sum::<f64>() / e.cells.len() as f64;
        let (lo, hi) = e.cells.iter().fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        eprintln!("{}: expected counts {lo:.1} … {hi:.1} around {mean:.1}", sampler.name());
        assert!(lo > 0.8 * mean && hi < 1.2 * mean, "{lo} … {hi} around {mean}");
    }
}
