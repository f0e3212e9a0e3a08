//! Tests of [`Rgl`] on synthetic files whose value is known in closed form: the factorization
//! written out independently, the inverse VNDF warp, the parameter interpolation, the
//! policies, spectral files, the sampler against its density, symmetric anisotropic files and
//! the errors. The real files are tested in `crates/brdf/tests/rgl.rs`.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};

use super::tensor_file::TensorFile;
use super::tensor_file::{DType, TensorFileWriter};
use super::*;
use crate::geometry::{radians, spherical_direction};

type F2 = Box<dyn Fn(f64, f64) -> f64>;
/// `(iφ, iθ, x, y)` → value.
type F4 = Box<dyn Fn(usize, usize, f64, f64) -> f64>;
/// `(iφ, iθ, channel, x, y)` → value.
type F5 = Box<dyn Fn(usize, usize, usize, f64, f64) -> f64>;

/// A synthetic material file: every table given as a function of its node's position in the
/// unit square (x the contiguous axis) and of its (φi, θi) node.
struct Synth {
    phi_i: Vec<f64>,
    theta_i: Vec<f64>,
    /// `(nx, ny)` of ndf and sigma.
    plane: (usize, usize),
    ndf: F2,
    sigma: F2,
    /// `(nx, ny)` of vndf.
    vndf_size: (usize, usize),
    vndf: F4,
    /// The side of luminance and rgb.
    n: usize,
    luminance: F4,
    rgb: F5,
    jacobian: u8,
    /// Spectral instead of RGB: the wavelengths, and `rgb`'s channel 0 as the value at every
    /// wavelength.
    spectral: Option<Vec<f64>>,
}

impl Default for Synth {
    fn default() -> Self {
        Synth {
            phi_i: vec![0.0],
            theta_i: vec![0.0, 0.5, 1.0, FRAC_PI_2],
            plane: (9, 2),
            ndf: Box::new(|x, _| 1.0 + 0.5 * x),
            sigma: Box::new(|x, _| 1.0 - 0.25 * x),
            vndf_size: (9, 17),
            vndf: Box::new(|_, _, _, _| 1.0),
            n: 5,
            luminance: Box::new(|_, _, _, _| 1.0),
            rgb: Box::new(|_, _, c, x, y| 0.1 + 0.05 * c as f64 + 0.2 * x + 0.3 * y),
            jacobian: 1,
            spectral: None,
        }
    }
}

/// The values of a table of `nx × ny` nodes (x contiguous) per slice.
fn nodes(nx: usize, ny: usize, f: &dyn Fn(f64, f64) -> f64) -> Vec<f32> {
    let mut v = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            v.push(f(i as f64 / (nx - 1) as f64, j as f64 / (ny - 1) as f64) as f32);
        }
    }
    v
}

impl Synth {
    /// The fields as (name, type, shape, bytes), in the order of the database's files.
    fn fields(&self) -> Vec<(String, DType, Vec<usize>, Vec<u8>)> {
        let w = self.writer();
        let bytes = w.to_bytes();
        let file = TensorFile::parse(&bytes, Path::new("x")).unwrap();
        file.fields()
            .iter()
            .map(|f| (f.name.clone(), f.dtype, f.shape.clone(), f.bytes.to_vec()))
            .collect()
    }

    fn writer(&self) -> TensorFileWriter {
        let (np, nt) = (self.phi_i.len(), self.theta_i.len());
        let per_incident = |f: &dyn Fn(usize, usize, f64, f64) -> f64, nx, ny| {
            let mut v = Vec::new();
            for p in 0..np {
                for t in 0..nt {
                    v.extend(nodes(nx, ny, &|x, y| f(p, t, x, y)));
                }
            }
            v
        };
        let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let (px, py) = self.plane;
        let (vx, vy) = self.vndf_size;
        let n = self.n;
        let w = TensorFileWriter::new()
            .u8("description", &[9], b"synthetic")
            .f32("phi_i", &[np], &f32s(&self.phi_i))
            .f32("theta_i", &[nt], &f32s(&self.theta_i))
            .f32("sigma", &[py, px], &nodes(px, py, &self.sigma))
            .f32("ndf", &[py, px], &nodes(px, py, &self.ndf))
            .f32("vndf", &[np, nt, vy, vx], &per_incident(&self.vndf, vx, vy))
            .f32("luminance", &[np, nt, n, n], &per_incident(&self.luminance, n, n));
        let w = match &self.spectral {
            None => {
                let mut v = Vec::new();
                for p in 0..np {
                    for t in 0..nt {
                        for c in 0..3 {
                            v.extend(nodes(n, n, &|x, y| (self.rgb)(p, t, c, x, y)));
                        }
                    }
                }
                w.f32("rgb", &[np, nt, 3, n, n], &v)
            }
            Some(wl) => {
                let mut v = Vec::new();
                for p in 0..np {
                    for t in 0..nt {
                        for _ in wl {
                            v.extend(nodes(n, n, &|x, y| (self.rgb)(p, t, 0, x, y)));
                        }
                    }
                }
                w.f32("wavelengths", &[wl.len()], &f32s(wl)).f32(
                    "spectra",
                    &[np, nt, wl.len(), n, n],
                    &v,
                )
            }
        };
        w.u8("jacobian", &[1], &[self.jacobian]).u8("valid", &[2], &[1, 1])
    }

    fn bytes(&self) -> Vec<u8> {
        self.writer().to_bytes()
    }

    fn build(&self) -> Rgl {
        Rgl::from_bytes(&self.bytes(), Path::new("synthetic.bsdf")).unwrap()
    }
}

fn dir(theta_deg: f64, phi_deg: f64) -> DVec3 {
    spherical_direction(radians(theta_deg), radians(phi_deg))
}

/// Pairs over the upper hemisphere, away from the horizon, in and out of the plane.
fn pairs() -> Vec<(DVec3, DVec3)> {
    let mut v = Vec::new();
    for (ti, pi) in [(0.0, 0.0), (10.0, 200.0), (35.0, 90.0), (60.0, -30.0), (85.0, 170.0)] {
        for (to, po) in [(0.0, 0.0), (20.0, 10.0), (45.0, 180.0), (70.0, 300.0), (89.0, 45.0)] {
            v.push((dir(ti, pi), dir(to, po)));
        }
    }
    v
}

/// The factorization of the module documentation, written out from the paper's definitions
/// with the default synthetic tables (constant VNDF and luminance, so that the inverse warp
/// is the identity): f · cos θi = R(u_m) D(u_m) / (4 σ(u_o)).
fn expected_f_cos(s: &Synth, wi: DVec3, wo: DVec3, channel: usize) -> f64 {
    let m = (wi + wo).normalize();
    let theta = |w: DVec3| (w.x * w.x + w.y * w.y).sqrt().atan2(w.z);
    let phi = |w: DVec3| w.y.atan2(w.x);
    let um =
        DVec2::new((theta(m) * 2.0 / PI).sqrt(), ((phi(m) - phi(wo) + PI) / TAU).rem_euclid(1.0));
    let uo = DVec2::new((theta(wo) * 2.0 / PI).sqrt(), (phi(wo) + PI) / TAU);
    (s.rgb)(0, 0, channel, um.x, um.y) * (s.ndf)(um.x, um.y) / (4.0 * (s.sigma)(uo.x, uo.y))
}

#[test]
fn eval_is_the_factorization_written_out() {
    let s = Synth::default();
    let m = s.build();
    for (wi, wo) in pairs() {
        let f = m.eval(wi, wo);
        let f_cos = m.eval_cos(wi, wo);
        for c in 0..3 {
            let expected = expected_f_cos(&s, wi, wo, c);
            // The tables are stored in f32: a few 1e-7 relative.
            assert!((f_cos.0[c] / expected - 1.0).abs() < 1e-6, "{wi} {wo} {c}: {f_cos:?}");
            assert!((f.0[c] * wi.z / f_cos.0[c] - 1.0).abs() < 1e-14);
        }
    }
    // Below the horizon: 0.
    assert_eq!(m.eval(dir(95.0, 0.0), dir(10.0, 0.0)), Rgb::ZERO);
    assert_eq!(m.eval(dir(10.0, 0.0), dir(90.5, 0.0)), Rgb::ZERO);
    assert_eq!(m.pdf(dir(10.0, 0.0), dir(95.0, 0.0)), 0.0);
    assert!(m.sample(dir(91.0, 0.0), DVec2::splat(0.5)).is_none());
    assert!(m.is_isotropic());
    assert_eq!(m.name(), "Rgl(synthetic.bsdf: \"synthetic\", RGB, isotropic)");
}

/// With the directions swapped the value changes: the test above tells wi from wo.
#[test]
fn the_first_direction_is_wo() {
    let s = Synth::default();
    let m = s.build();
    let (wi, wo) = (dir(70.0, 180.0), dir(10.0, 0.0));
    let there = m.eval_cos(wi, wo).0[0];
    let swapped = m.eval_cos(wo, wi).0[0];
    assert!((there / expected_f_cos(&s, wi, wo, 0) - 1.0).abs() < 1e-6);
    assert!((swapped / there - 1.0).abs() > 0.05, "{there} {swapped}");
}

/// A VNDF linear in u_θ moves the point where the reflectance is read to its CDF:
/// p(x) ∝ 1 + x, F(x) = (x + x²/2)/1.5.
#[test]
fn eval_reads_the_reflectance_through_the_inverse_vndf_warp() {
    let s = Synth {
        vndf: Box::new(|_, _, x, _| 1.0 + x),
        rgb: Box::new(|_, _, _, x, _| x),
        ndf: Box::new(|_, _| 1.0),
        sigma: Box::new(|_, _| 0.25),
        ..Synth::default()
    };
    let m = s.build();
    for (wi, wo) in pairs() {
        let h = (wi + wo).normalize();
        let x = (h.x.hypot(h.y).atan2(h.z) * 2.0 / PI).sqrt();
        let expected = (x + 0.5 * x * x) / 1.5;
        let got = m.eval_cos(wi, wo).0[0];
        assert!((got - expected).abs() < 1e-6, "{wi} {wo}: {got} {expected}");
    }
}

/// Between θi nodes the tensors are blended linearly: a reflectance equal to k + 1 on slice k
/// reads as the linear interpolation in θo (and is clamped beyond the last node).
#[test]
fn incident_slices_are_interpolated_linearly_in_theta() {
    let theta_i = vec![0.0, 0.5, 1.0, 1.5];
    let s = Synth {
        theta_i: theta_i.clone(),
        rgb: Box::new(|_, t, _, _, _| t as f64 + 1.0),
        ndf: Box::new(|_, _| 1.0),
        sigma: Box::new(|_, _| 0.25),
        ..Synth::default()
    };
    let m = s.build();
    for theta_o in [0.0, 0.2, 0.5, 0.77, 1.2, 1.5, 1.55] {
        let wo = spherical_direction(theta_o, 0.4);
        let expected = 1.0 + (theta_o.min(1.5) / 0.5);
        let got = m.eval_cos(dir(30.0, 100.0), wo).0[1];
        assert!((got - expected).abs() < 1e-12, "θo {theta_o}: {got} {expected}");
    }
}

#[test]
fn without_the_jacobian_flag_the_reflectance_is_returned_alone() {
    let s = Synth { jacobian: 0, ..Synth::default() };
    let with = Synth::default().build();
    let without = s.build();
    let (wi, wo) = (dir(40.0, 10.0), dir(25.0, 200.0));
    let ratio = with.eval_cos(wi, wo).0[2] / without.eval_cos(wi, wo).0[2];
    let h = (wi + wo).normalize();
    let x = (h.x.hypot(h.y).atan2(h.z) * 2.0 / PI).sqrt();
    let xo = (radians(25.0) * 2.0 / PI).sqrt();
    let expected = (1.0 + 0.5 * x) / (4.0 * (1.0 - 0.25 * xo));
    assert!((ratio / expected - 1.0).abs() < 1e-6, "{ratio} {expected}");
}

#[test]
fn negative_channels_are_clipped_like_the_reference_or_kept() {
    // Red negative on the half x < 0.5 of the reflectance's square.
    let s = Synth {
        rgb: Box::new(|_, _, c, x, _| if c == 0 { x - 0.5 } else { 0.2 }),
        ..Synth::default()
    };
    let clip = s.build();
    let keep = s.build().with_negative_rgb(NegativeRgb::Keep);
    assert_eq!(clip.negative_rgb(), NegativeRgb::Clip);
    // 2 of the 5 columns are negative, in every row and slice: 2 · 5 · 4 slices.
    assert_eq!(clip.negative_entries(), [40, 0, 0]);
    assert_eq!(clip.colour_entries(), 5 * 5 * 4);
    let (wi, wo) = (dir(20.0, 0.0), dir(20.0, 180.0)); // m = n: x = 0, red = −0.5
    assert_eq!(clip.eval(wi, wo).0[0], 0.0);
    assert!(keep.eval(wi, wo).0[0] < -0.1);
    assert_eq!(clip.eval(wi, wo).0[1], keep.eval(wi, wo).0[1]);
}

#[test]
fn spectral_files_are_read_as_linear_srgb() {
    let wavelengths: Vec<f64> = (0..16).map(|k| 400.0 + 20.0 * k as f64).collect();
    let grey = |_: usize, _: usize, _: usize, x: f64, y: f64| 0.3 + 0.1 * x * y;
    let spectral = Synth { spectral: Some(wavelengths), rgb: Box::new(grey), ..Synth::default() };
    let rgb = Synth { rgb: Box::new(grey), ..Synth::default() };
    let (s, r) = (spectral.build(), rgb.build());
    assert!(s.is_spectral() && !r.is_spectral());
    assert!(s.name().contains("spectral, 16 wavelengths"), "{}", s.name());
    // A flat spectrum c is the sRGB grey (c, c, c).
    for (wi, wo) in pairs() {
        let (a, b) = (s.eval(wi, wo), r.eval(wi, wo));
        assert!((a - b).map(f64::abs).max_channel() < 1e-12 * b.max_channel(), "{a:?} {b:?}");
    }
}

/// A density that varies along every axis, zeros included, and differs between slices.
fn uneven() -> Synth {
    Synth {
        vndf: Box::new(|_, t, x, y| {
            x * (1.0 + 0.5 * (TAU * y).cos()) * (1.0 + t as f64) + x * x * 3.0 * y
        }),
        luminance: Box::new(|_, t, x, y| {
            0.2 + (x - 0.3).abs() * (2.0 - y) + if t == 2 && x > 0.6 { 0.0 } else { 0.4 * y }
        }),
        ..Synth::default()
    }
}

#[test]
fn sample_returns_the_pdf_bit_for_bit_and_its_weight() {
    let m = uneven().build();
    let mut draws = 0;
    for (_, wo) in pairs() {
        for k in 0..400 {
            let u = DVec2::new((k % 20) as f64 / 20.0 + 0.017, (k / 20) as f64 / 20.0 + 0.003);
            let Some(s) = m.sample(wo, u) else { continue };
            draws += 1;
            assert!(s.wi.z > 0.0 && (s.wi.length() - 1.0).abs() < 1e-14);
            assert_eq!(s.pdf, m.pdf(s.wi, wo), "{wo} {u}");
            assert_eq!(s.weight, m.eval_cos(s.wi, wo) / s.pdf);
        }
    }
    assert!(draws > 3000, "{draws}");
}

/// `n`-point Gauss–Legendre nodes and weights on [0, 1].
fn gauss(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                x -= p1 / dp;
                if (p1 / dp).abs() < 1e-16 {
                    let w = 2.0 / ((1.0 - x * x) * dp * dp);
                    return (0.5 * (1.0 - x), 0.5 * w);
                }
            }
            unreachable!()
        })
        .collect()
}

/// ∫ pdf dωi over the upper hemisphere, in polar coordinates (α, β) around the mirror
/// direction R of `wo` (where the density peaks): β = 0 towards the normal, so that the
/// horizon is the arc |β| < β*(α), cos β* = −cot α cot θo, from α = π/2 − θo to π/2 + θo.
/// Panels in α at geometric steps from 10⁻⁴ rad and at those two angles, 32 panels in β
/// over the arc, 16 × 8 Gauss points each.
pub(super) fn pdf_integral(m: &dyn Brdf, wo: DVec3) -> f64 {
    let r = DVec3::new(-wo.x, -wo.y, wo.z);
    let theta_o = wo.z.clamp(-1.0, 1.0).acos();
    let e1 = if theta_o > 1e-9 { (DVec3::Z - r * r.z) / theta_o.sin() } else { DVec3::X };
    let e2 = r.cross(e1);
    let (rule_a, rule_b) = (gauss(16), gauss(8));
    let mut breaks = vec![0.0];
    let mut a = 1e-4;
    while a < FRAC_PI_2 + theta_o {
        breaks.push(a);
        a *= 1.5;
    }
    breaks.extend([FRAC_PI_2 - theta_o, FRAC_PI_2 + theta_o]);
    breaks.retain(|&b| b <= FRAC_PI_2 + theta_o);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let panels = 32;
    let mut total = 0.0;
    for w in breaks.windows(2) {
        for &(ta, wa) in &rule_a {
            let alpha = w[0] + (w[1] - w[0]) * ta;
            let c = -(alpha.cos() * theta_o.cos()) / (alpha.sin() * theta_o.sin());
            let beta_max = if c <= -1.0 || theta_o < 1e-9 { PI } else { c.min(1.0).acos() };
            for p in 0..panels {
                for &(tb, wb) in &rule_b {
                    let beta = beta_max * (2.0 * (p as f64 + tb) / panels as f64 - 1.0);
                    let wi = alpha.sin() * (beta.cos() * e1 + beta.sin() * e2) + alpha.cos() * r;
                    let weight = wa * (w[1] - w[0]) * wb * 2.0 * beta_max / panels as f64;
                    total += m.pdf(wi, wo) * alpha.sin() * weight;
                }
            }
        }
    }
    total
}

#[test]
fn pdf_integrates_to_the_fraction_of_successful_draws() {
    let m = uneven().build();
    for wo in [dir(0.0, 0.0), dir(30.0, 20.0), dir(75.0, 200.0)] {
        let integral = pdf_integral(&m, wo);
        // Jittered strata: one uniform draw in each cell of a 500 × 500 grid, whose
        // variance is below the binomial one.
        let n = 500;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let ok = (0..n * n)
            .filter(|k| {
                let cell = DVec2::new((k % n) as f64, (k / n) as f64);
                let u = (cell + DVec2::new(rng.random(), rng.random())) / n as f64;
                m.sample(wo, u).is_some()
            })
            .count() as f64
            / (n * n) as f64;
        // 4 binomial standard errors, and the quadrature's own error (it moves by ≤ 2e-6
        // when every rule and panel count is doubled).
        let bound = 4.0 * (ok * (1.0 - ok) / (n * n) as f64).sqrt() + 1e-5;
        assert!((integral - ok).abs() < bound, "{wo}: ∫ pdf = {integral}, draws {ok}");
        assert!(ok > 0.2, "{ok}");
    }
}

/// The bytes of a file made of `fields`.
fn file_of(fields: &[(String, DType, Vec<usize>, Vec<u8>)]) -> Vec<u8> {
    fields
        .iter()
        .fold(TensorFileWriter::new(), |w, (n, t, shape, b)| w.raw(n, *t, shape, b.clone()))
        .to_bytes()
}

fn error_of(bytes: &[u8]) -> String {
    Rgl::from_bytes(bytes, Path::new("broken.bsdf")).unwrap_err().to_string()
}

/// `fields` with field `name` changed by `edit`.
fn edited(name: &str, edit: impl FnOnce(&mut (String, DType, Vec<usize>, Vec<u8>))) -> Vec<u8> {
    let mut fields = Synth::default().fields();
    edit(fields.iter_mut().find(|f| f.0 == name).unwrap());
    file_of(&fields)
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

#[test]
fn broken_files_are_errors_that_name_the_file_and_the_field() {
    let check = |bytes: Vec<u8>, expected: &[&str]| {
        let e = error_of(&bytes);
        assert!(e.starts_with("broken.bsdf: "), "{e}");
        for part in expected {
            assert!(e.contains(part), "`{part}` not in: {e}");
        }
    };
    let good = Synth::default().fields();
    for missing in
        ["description", "phi_i", "theta_i", "ndf", "sigma", "vndf", "luminance", "rgb", "jacobian"]
    {
        let fields: Vec<_> = good.iter().filter(|f| f.0 != missing).cloned().collect();
        check(file_of(&fields), &[&format!("missing field `{missing}`")]);
    }
    check(edited("ndf", |f| f.1 = DType::Float64), &["field `ndf`: type f64, expected f32"]);
    check(
        edited("ndf", |f| f.2 = vec![2, 9, 1]),
        &["field `ndf`: shape [2, 9, 1] has 3 dimensions, expected 2"],
    );
    check(
        edited("vndf", |f| {
            f.2 = vec![1, 2, 17, 18];
        }),
        &[
            "field `vndf`: shape [1, 2, 17, 18] disagrees with phi_i (1 nodes) and theta_i (4 nodes)",
        ],
    );
    check(
        edited("luminance", |f| f.2 = vec![1, 4, 1, 25]),
        &["field `luminance`: shape [1, 4, 1, 25]: its last two sizes must be equal"],
    );
    check(
        edited("rgb", |f| f.2 = vec![1, 4, 1, 15, 5]),
        &["field `rgb`: shape [1, 4, 1, 15, 5] disagrees with 3 channels", "[1, 4, 3, 5, 5]"],
    );
    check(
        edited("rgb", |f| {
            f.3[4 * (2 * 75 + 25 + 7)..][..4].copy_from_slice(&f32::NAN.to_le_bytes())
        }),
        &["field `rgb`: entry [0, 2, 1, 1, 2] is NaN"],
    );
    check(
        edited("theta_i", |f| f.3 = f32_bytes(&[0.0, 0.5, 0.5, 1.0])),
        &["field `theta_i`: node 2 = 0.5 does not follow 0.5"],
    );
    check(
        edited("sigma", |f| f.3[4 * 3..][..4].copy_from_slice(&0f32.to_le_bytes())),
        &["field `sigma`: entry [0, 3] is 0: a projected area must be positive"],
    );
    check(
        edited("vndf", |f| {
            f.3[4 * (9 * 17 + 9 + 1)..][..4].copy_from_slice(&(-1f32).to_le_bytes())
        }),
        &["field `vndf`: entry [0, 1, 1, 1] is -1: a density cannot be negative"],
    );
    check(
        edited("luminance", |f| f.3[4 * 25 * 3..4 * 25 * 4].fill(0)),
        &["field `luminance`: the slice of phi_i[0], theta_i[3] is zero everywhere"],
    );
    check(edited("jacobian", |f| f.2 = vec![0]), &["field `jacobian`: shape [0], expected [1]"]);
    check(edited("phi_i", |_| {}).into_iter().take(200).collect(), &["truncated"]);
    // A truncated file names the field whose data is cut.
    let bytes = Synth::default().bytes();
    let rgb_at = TensorFile::parse(&bytes, Path::new("x")).unwrap().field("rgb").unwrap().offset;
    check(bytes[..rgb_at as usize + 10].to_vec(), &["field `rgb`", "truncated"]);
    // Anisotropic files must cover 2π, π or π/2 of azimuth.
    let s = Synth { phi_i: vec![-PI, -2.0 * PI / 3.0, -PI / 3.0], ..Synth::default() };
    check(s.bytes(), &["field `phi_i`", "2π/3"]);
    // Spectral files: wavelengths checked.
    let s = Synth { spectral: Some(vec![400.0, 390.0]), ..Synth::default() };
    check(s.bytes(), &["field `wavelengths`", "strictly increasing"]);
}

/// `|y − ½|`: periodic over the square's azimuth axis and bilinear on every patch of a grid
/// with a node line at ½ (odd node counts), so interpolation reproduces it exactly.
fn tent(y: f64) -> f64 {
    (y - 0.5).abs()
}

/// An anisotropic material: the reflectance differs between the φi slices, the NDF depends
/// on the absolute azimuth of m.
fn anisotropic(phi_i: Vec<f64>) -> Synth {
    Synth {
        phi_i,
        ndf: Box::new(|x, y| 1.0 + 0.5 * x + 0.5 * tent(y)),
        plane: (9, 9),
        vndf: Box::new(|p, _, x, y| x * (1.0 + 0.3 * p as f64 * tent(y))),
        rgb: Box::new(|p, t, c, x, y| 0.1 * (1 + p + t + c) as f64 + 0.2 * x * tent(y)),
        ..Synth::default()
    }
}

#[test]
fn anisotropic_files_use_absolute_azimuths_and_interpolate_in_phi() {
    let phi: Vec<f64> = (0..5).map(|k| -PI + FRAC_PI_2 * k as f64).collect();
    let s = Synth { vndf: Box::new(|_, _, _, _| 1.0), ..anisotropic(phi) };
    let m = s.build();
    assert!(!m.is_isotropic());
    assert_eq!(m.reduction(), 1);
    assert!(m.name().contains("anisotropic, reduction 1"), "{}", m.name());
    for (wi, wo) in pairs() {
        let h = (wi + wo).normalize();
        let x = (h.x.hypot(h.y).atan2(h.z) * 2.0 / PI).sqrt();
        let y = (h.y.atan2(h.x) + PI) / TAU; // absolute azimuth of m
        let (theta_o, phi_o) = (wo.x.hypot(wo.y).atan2(wo.z), wo.y.atan2(wo.x));
        let xo = (theta_o * 2.0 / PI).sqrt();
        // θo interpolated between the nodes 0, 0.5, 1, π/2; φo between nodes π/2 apart.
        let t = if theta_o < 0.5 {
            theta_o / 0.5
        } else if theta_o < 1.0 {
            1.0 + (theta_o - 0.5) / 0.5
        } else {
            2.0 + (theta_o - 1.0) / (FRAC_PI_2 - 1.0)
        };
        let p = ((phi_o + PI) / FRAC_PI_2).min(4.0);
        for c in 0..3 {
            let r = 0.1 * (1.0 + p + t + c as f64) + 0.2 * x * tent(y);
            let expected = r * (1.0 + 0.5 * x + 0.5 * tent(y)) / (4.0 * (1.0 - 0.25 * xo));
            let got = m.eval_cos(wi, wo).0[c];
            assert!((got / expected - 1.0).abs() < 2e-6, "{wi} {wo} {c}: {got} {expected}");
        }
    }
}

#[test]
fn reduced_anisotropic_files_are_folded_by_their_symmetry() {
    let half_turn = |w: DVec3| DVec3::new(-w.x, -w.y, w.z);
    let mirror_x = |w: DVec3| DVec3::new(-w.x, w.y, w.z);
    let mirror_y = |w: DVec3| DVec3::new(w.x, -w.y, w.z);
    let two = anisotropic(vec![-PI, -FRAC_PI_2, 0.0]).build();
    let four = anisotropic(vec![-PI, -0.75 * PI, -FRAC_PI_2]).build();
    assert_eq!((two.reduction(), four.reduction()), (2, 4));
    type Map<'a> = &'a dyn Fn(DVec3) -> DVec3;
    let symmetries: [(&Rgl, &[Map]); 2] =
        [(&two, &[&half_turn]), (&four, &[&half_turn, &mirror_x, &mirror_y])];
    for (m, maps) in symmetries {
        for (wi, wo) in pairs() {
            let wo = wo + DVec3::new(1e-3, 2e-3, 0.0); // off the axes, where the folds flip
            let wo = wo.normalize();
            for map in maps {
                assert_eq!(m.eval(map(wi), map(wo)), m.eval(wi, wo), "{wi} {wo}");
                let u = DVec2::new(0.3, 0.8);
                let (a, b) = (m.sample(wo, u), m.sample(map(wo), u));
                assert_eq!(a.map(|s| map(s.wi)), b.map(|s| s.wi));
            }
        }
        // The unfolded draws follow the density: ∫ pdf = P(success) on the folded side too.
        for wo in [dir(40.0, 60.0), dir(40.0, -120.0), dir(65.0, 135.0)] {
            let integral = pdf_integral(m, wo);
            let n = 300;
            let ok = (0..n * n)
                .filter(|k| {
                    let u = DVec2::new(
                        ((k % n) as f64 + 0.5) / n as f64,
                        ((k / n) as f64 + 0.5) / n as f64,
                    );
                    m.sample(wo, u).is_some()
                })
                .count() as f64
                / (n * n) as f64;
            assert!(
                (integral - ok).abs() < 4.0 * (0.25 / (n * n) as f64).sqrt(),
                "{wo}: {integral} {ok}"
            );
        }
    }
}

/// `.bsdf` files load by extension and through `Rgl(path: …)` specs (relative to the spec
/// file), with the policy and the note about negative entries.
#[test]
fn files_load_by_extension_and_through_specs() {
    let tmp = tempfile::tempdir().unwrap();
    let s = Synth {
        rgb: Box::new(|_, _, c, x, _| if c == 2 { x - 0.5 } else { 0.2 }),
        ..Synth::default()
    };
    std::fs::create_dir_all(tmp.path().join("m")).unwrap();
    let file = tmp.path().join("m/synthetic.bsdf");
    std::fs::write(&file, s.bytes()).unwrap();
    let mut notes = Vec::new();
    let m = crate::spec::load_model_noting(file.to_str().unwrap(), &mut |n| notes.push(n)).unwrap();
    assert_eq!(m.name(), "Rgl(synthetic.bsdf: \"synthetic\", RGB, isotropic)");
    assert_eq!(notes.len(), 1);
    assert!(notes[0].contains("0 red, 0 green and 40 blue entries of 100"), "{}", notes[0]);
    assert!(notes[0].contains("policy Clip"), "{}", notes[0]);
    let (wi, wo) = (dir(20.0, 0.0), dir(20.0, 180.0));
    assert_eq!(m.eval(wi, wo).0[2], 0.0);
    let spec = tmp.path().join("keep.ron");
    std::fs::write(&spec, "Rgl(path: \"m/synthetic.bsdf\", negative_rgb: Keep)").unwrap();
    let mut notes = Vec::new();
    let keep =
        crate::spec::load_model_noting(spec.to_str().unwrap(), &mut |n| notes.push(n)).unwrap();
    assert!(keep.eval(wi, wo).0[2] < 0.0);
    assert!(notes[0].contains("policy Keep"), "{}", notes[0]);
    assert_eq!(
        crate::spec::ModelSpec::parse("Rgl(path: \"x.bsdf\")").unwrap(),
        crate::spec::ModelSpec::Rgl { path: "x.bsdf".into(), negative_rgb: NegativeRgb::Clip }
    );
    let e = crate::spec::load_model("Rgl(path: \"absent.bsdf\")").err().unwrap().to_string();
    assert!(e.contains("absent.bsdf"), "{e}");
    let broken = tmp.path().join("broken.bsdf");
    std::fs::write(&broken, &s.bytes()[..300]).unwrap();
    let e = crate::spec::load_model(broken.to_str().unwrap()).err().unwrap().to_string();
    assert!(e.contains("broken.bsdf") && e.contains("truncated"), "{e}");
}

/// The memo of the located `wo` ([`LAST_FIRST`]) is the model's and the direction's: two
/// materials evaluated in turn at the same `wo`, and directions that differ in their last
/// bit, give what each gives on a fresh thread, where nothing is remembered.
#[test]
fn the_located_wo_is_remembered_per_model_and_per_direction() {
    let a = Synth::default().build();
    // Other θi nodes: `wo`'s slices and weights differ, so a memo shared between the two
    // models would give `b` the slices of `a`.
    let b = Synth {
        theta_i: vec![0.0, 0.3, 0.9, FRAC_PI_2],
        rgb: Box::new(|_, _, c, x, _| 0.4 - 0.1 * c as f64 + 0.1 * x),
        ..Synth::default()
    }
    .build();
    let wo = dir(40.0, 30.0);
    let wo_next = DVec3::new(wo.x, wo.y, f64::from_bits(wo.z.to_bits() + 1));
    let wi = dir(25.0, 200.0);
    let fresh = |m: &Rgl, wo: DVec3| {
        std::thread::scope(|s| s.spawn(|| (m.eval(wi, wo), m.pdf(wi, wo))).join().unwrap())
    };
    let expected = [fresh(&a, wo), fresh(&b, wo), fresh(&a, wo_next)];
    assert_ne!(expected[0].0, expected[1].0);
    for _ in 0..2 {
        assert_eq!((a.eval(wi, wo), a.pdf(wi, wo)), expected[0]);
        assert_eq!((b.eval(wi, wo), b.pdf(wi, wo)), expected[1]);
        assert_eq!((a.eval(wi, wo_next), a.pdf(wi, wo_next)), expected[2]);
    }
}
