//! Resampling scattered measurements onto tables: synthetic measurements of known models at
//! the Cornell sampling pattern, the real acryl_blue files (the two formats must give the
//! same table), and the policies (reciprocity, clamping outside the measured range).

mod common;

use std::f64::consts::PI;

use brdf::geometry::{radians, spherical_direction};
use brdf::measured::resample::{Interpolator, Parameterization, ResampleConfig, resample};
use brdf::measured::{MeasuredPoint, Measurement, astm, pbrt_text};
use brdf::{Brdf, Lambertian, ModifiedPhong, PhongNormalization, Rgb};
use common::measured_file;

/// A measurement of `model` at a pattern like the Cornell one: θi = 10°…80° in 10° steps at
/// φi = 0, θs on rings 0°, 8°, …, 80°, φs every 20° from −160° to 180° (one point on the ring θs = 0).
fn synthetic(model: &dyn Brdf) -> Measurement {
    let mut points = Vec::new();
    let mut line = 1;
    for ti in (1..=8).map(|k| radians(10.0 * k as f64)) {
        for ring in 0..=10 {
            let ts = radians(8.0 * ring as f64);
            let azimuths = if ring == 0 { 1 } else { 18 };
            for j in 0..azimuths {
                let ps = radians(-160.0 + 20.0 * j as f64);
                let rgb = model.eval(spherical_direction(ti, 0.0), spherical_direction(ts, ps));
                points.push(MeasuredPoint {
                    theta_i: ti,
                    phi_i: 0.0,
                    theta_s: ts,
                    phi_s: ps,
                    rgb,
                    line,
                });
                line += 1;
            }
        }
    }
    let spectra = vec![0.0; points.len()];
    Measurement {
        source: "synthetic".into(),
        header: vec![],
        wavelengths: vec![550.0],
        points,
        spectra,
    }
}

fn glossy() -> ModifiedPhong {
    ModifiedPhong::new(Rgb::new(0.3, 0.2, 0.1), Rgb::splat(0.2), 4.0, PhongNormalization::Energy)
        .unwrap()
}

#[test]
fn a_constant_measurement_gives_a_constant_table() {
    let white = Lambertian::new(Rgb::new(0.5, 0.4, 0.3)).unwrap();
    let m = synthetic(&white);
    let (table, report) = resample(&m, &ResampleConfig::default()).unwrap();
    let expected = Rgb::new(0.5, 0.4, 0.3) / PI;
    for (k, v) in table.values().chunks(3).enumerate() {
        for c in 0..3 {
            assert!((v[c] - expected.0[c]).abs() < 1e-15, "node {k}: {v:?}");
        }
    }
    assert!(report.leave_one_out.normalized_rms < 1e-14);
    assert!(report.table_residual.normalized_rms < 1e-14);
}

/// A smooth glossy model measured at the Cornell pattern: inside the measured range the
/// table's nodes are within 15 % of the model's peak (measured: 11.0 %, on the lobe near
/// grazing, where 20° between azimuths and 8° between rings undersample it; inverse-distance
/// weighting never exceeds the data it averages) and within 2 % on average (measured: 1.0 %);
/// the leave-one-out median error is below 3 % (measured: 1.4 %).
#[test]
fn a_smooth_model_is_recovered_inside_the_measured_range() {
    let model = glossy();
    let m = synthetic(&model);
    let (table, report) = resample(&m, &ResampleConfig::default()).unwrap();
    let (mut worst, mut peak, mut sum, mut count) = (0.0f64, 0.0f64, 0.0, 0);
    let n = 32;
    for a in 0..n {
        for b in 0..n {
            let (ti, to) = (table.node_angle(0, a).unwrap(), table.node_angle(1, b).unwrap());
            if ti > radians(80.0) || to > radians(80.0) {
                continue;
            }
            for k in 0..64 {
                let dphi = table.node_angle(2, k).unwrap();
                let exact = model.eval(spherical_direction(ti, dphi), spherical_direction(to, 0.0));
                let got = table.node_value(&[a, b, k]).unwrap();
                let e = (got - exact).map(f64::abs).max_channel();
                worst = worst.max(e);
                (sum, count) = (sum + e, count + 1);
                peak = peak.max(exact.max_channel());
            }
        }
    }
    let mean = sum / count as f64;
    eprintln!(
        "node error: max {:.2}%, mean {:.3}% of the peak; leave-one-out median {:.2}%, normalized RMS {:.3}; \
         table residual normalized RMS {:.3}",
        100.0 * worst / peak,
        100.0 * mean / peak,
        100.0 * report.leave_one_out.median_relative,
        report.leave_one_out.normalized_rms,
        report.table_residual.normalized_rms
    );
    assert!(worst < 0.15 * peak, "{worst} vs peak {peak}");
    assert!(mean < 0.02 * peak, "mean {mean} vs peak {peak}");
    assert!(report.leave_one_out.median_relative < 0.03, "{report:?}");
    assert!(report.table_residual.normalized_rms < 0.05, "{report:?}");
}

#[test]
fn nodes_at_reciprocal_positions_are_equal_and_clamping_is_exact() {
    let m = synthetic(&glossy());
    let (table, report) = resample(&m, &ResampleConfig::default()).unwrap();
    for (a, b, k) in [(3, 17, 5), (0, 31, 0), (12, 12, 9), (30, 2, 63)] {
        let mirror = (64 - k) % 64;
        assert_eq!(table.node_value(&[a, b, k]), table.node_value(&[b, a, mirror]));
    }
    // With reciprocity both θ ranges are the union [0°, 80°]: nodes above 80° are clamped.
    let [(lo_i, hi_i), (lo_o, hi_o)] = report.theta_range;
    assert_eq!((lo_i, hi_i, lo_o, hi_o), (0.0, radians(80.0), 0.0, radians(80.0)));
    // θ nodes k·90°/31: those above 80° are k = 28…31, 4 of 32 on each axis.
    assert_eq!(report.clamped_nodes, (32 * 32 - 28 * 28) * 64);
    let interp = Interpolator::new(&m, &ResampleConfig::default()).unwrap();
    let at_80 = interp.eval(radians(80.0), radians(35.0), 2.0);
    assert_eq!(interp.eval(radians(87.0), radians(35.0), 2.0), at_80);
    assert_eq!(interp.eval(radians(90.0), radians(35.0), 2.0), at_80);
    // Without reciprocity the θi range is the measured 10°–80°.
    let plain = ResampleConfig { reciprocity: false, ..Default::default() };
    let interp = Interpolator::new(&m, &plain).unwrap();
    assert_eq!(interp.theta_range()[0], (radians(10.0), radians(80.0)));
    assert_eq!(
        interp.eval(radians(3.0), radians(35.0), 2.0),
        interp.eval(radians(10.0), radians(35.0), 2.0)
    );
}

#[test]
fn leave_one_out_excludes_the_point_and_its_reciprocal_copy() {
    let point = |theta_i: f64, theta_s: f64, v: f64, line: usize| MeasuredPoint {
        theta_i,
        phi_i: 0.0,
        theta_s,
        phi_s: PI,
        rgb: Rgb::splat(v),
        line,
    };
    let m = Measurement {
        source: "two points".into(),
        header: vec![],
        wavelengths: vec![550.0],
        points: vec![point(0.2, 0.6, 1.0, 1), point(1.0, 1.2, 3.0, 2)],
        spectra: vec![0.0; 2],
    };
    let interp = Interpolator::new(&m, &ResampleConfig::default()).unwrap();
    let loo = interp.leave_one_out(&m);
    // Each point is predicted from the other one alone: errors 2 and 2.
    assert!((loo.max_abs - 2.0).abs() < 1e-15, "{loo:?}");
    assert!((loo.normalized_rms - (8.0f64 / 10.0).sqrt()).abs() < 1e-15, "{loo:?}");
    // A measured configuration is returned exactly.
    assert_eq!(interp.eval(0.2, 0.6, PI), Rgb::splat(1.0));
    assert_eq!(interp.eval(0.6, 0.2, -PI), Rgb::splat(1.0), "its reciprocal");
}

#[test]
fn both_parameterizations_reproduce_the_model_and_bad_configs_are_errors() {
    let m = synthetic(&glossy());
    for parameterization in [Parameterization::HalfDifference, Parameterization::Directions] {
        let config =
            ResampleConfig { parameterization, theta: 10, delta_phi: 8, ..Default::default() };
        let (_, report) = resample(&m, &config).unwrap();
        assert!(report.leave_one_out.median_relative < 0.05, "{parameterization:?}: {report:?}");
    }
    let bad = |c: ResampleConfig| resample(&m, &c).unwrap_err().to_string();
    assert!(bad(ResampleConfig { theta: 1, ..Default::default() }).contains("`theta` = 1"));
    assert!(bad(ResampleConfig { delta_phi: 0, ..Default::default() }).contains("`delta_phi`"));
    assert!(bad(ResampleConfig { neighbours: 0, ..Default::default() }).contains("`neighbours`"));
    assert!(bad(ResampleConfig { power: f64::NAN, ..Default::default() }).contains("`power`"));
    let e = bad(ResampleConfig { theta: 5000, delta_phi: 5000, ..Default::default() });
    assert!(e.contains("table"), "{e}");
}

/// acryl_blue.astm and acryl_blue.brdf are the same measurement: identical tables.
#[test]
fn acryl_blue_in_both_formats_gives_identical_tables() {
    let (Some(a), Some(b)) = (measured_file("acryl_blue.astm"), measured_file("acryl_blue.brdf"))
    else {
        return;
    };
    let config = ResampleConfig { theta: 16, delta_phi: 32, ..Default::default() };
    let (ta, ra) = resample(&astm::load(&a).unwrap(), &config).unwrap();
    let (tb, rb) = resample(&pbrt_text::load(&b).unwrap(), &config).unwrap();
    assert_eq!(ta.layout(), tb.layout());
    assert!(ta.values().iter().zip(tb.values()).all(|(x, y)| x.to_bits() == y.to_bits()));
    // The same errors, at points whose lines differ by 13 (the two files' headers).
    for (x, y) in [(ra.leave_one_out, rb.leave_one_out), (ra.table_residual, rb.table_residual)] {
        assert_eq!(
            (x.normalized_rms, x.max_abs, x.median_relative),
            (y.normalized_rms, y.max_abs, y.median_relative)
        );
        assert_eq!(x.max_abs_line, y.max_abs_line + 13);
    }
    // The clip option removes the (out-of-gamut) negative red channels of the blue sample.
    assert!(ta.negative_entries() > 0);
    let clipped = ResampleConfig { clip_negative_rgb: true, ..config };
    let (tc, _) = resample(&astm::load(&a).unwrap(), &clipped).unwrap();
    assert_eq!(tc.negative_entries(), 0);
}
