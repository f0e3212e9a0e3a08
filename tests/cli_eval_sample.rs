//! End-to-end tests of `brdfkit eval` and `brdfkit sample`: output, JSON, exit codes.

use std::process::{Command, Output};

fn brdfkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brdfkit")).args(args).output().expect("run brdfkit")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn eval_prints_the_phong_peak_in_json() {
    let o = brdfkit(&[
        "eval",
        "Phong(exponent: 100, normalization: Energy)",
        "--wi",
        "30,180",
        "--wo",
        "30,0",
        "--degrees",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    // wi is the mirror direction of wo: the lobe's peak (n+2)/(2π).
    let peak = 102.0 / (2.0 * std::f64::consts::PI);
    let f = v["f"][0].as_f64().unwrap();
    assert!((f - peak).abs() < 1e-9 * peak, "{f} vs {peak}");
    let f_cos = v["f_cos"][1].as_f64().unwrap();
    assert!((f_cos - peak * 30f64.to_radians().cos()).abs() < 1e-9 * peak);
    assert_eq!(v["model"], "Phong(n = 100, C = (n+2)/(2π))");
    assert!((v["wi"]["theta_deg"].as_f64().unwrap() - 30.0).abs() < 1e-9);
}

#[test]
fn eval_reads_a_spec_file_and_prints_text() {
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/data/models/lambertian.ron");
    let o = brdfkit(&["eval", spec, "--wi", "0.3,1", "--wo", "0.2,2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("Lambertian(albedo = (0.8, 0.8, 0.8))"), "{out}");
    assert!(out.contains(&format!("{:.10}", 0.8 / std::f64::consts::PI)), "{out}");
}

#[test]
fn sample_is_deterministic_for_a_seed_and_weights_are_the_albedo() {
    let args = [
        "sample",
        "Lambertian(albedo: 0.5)",
        "--wo",
        "30,0",
        "--degrees",
        "--count",
        "5",
        "--seed",
        "7",
        "--json",
    ];
    let a = brdfkit(&args);
    let b = brdfkit(&args);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let v: serde_json::Value = serde_json::from_str(&stdout(&a)).unwrap();
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 5);
    for s in samples {
        assert_eq!(s["weight"][0].as_f64().unwrap(), 0.5);
        let cos = s["wi"]["vector"][2].as_f64().unwrap();
        assert!((s["pdf"].as_f64().unwrap() - cos / std::f64::consts::PI).abs() < 1e-15);
    }
    let other = brdfkit(&[
        "sample",
        "Lambertian(albedo: 0.5)",
        "--wo",
        "30,0",
        "--degrees",
        "--count",
        "5",
        "--seed",
        "8",
        "--json",
    ]);
    assert_ne!(a.stdout, other.stdout);
}

#[test]
fn grazing_phong_draws_report_failures() {
    let o =
        brdfkit(&["sample", "Phong(exponent: 1)", "--wo", "89,0", "--degrees", "--count", "200"]);
    assert!(o.status.success());
    let out = stdout(&o);
    assert!(out.contains("below the horizon"), "{out}");
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_problem() {
    let cases: &[(&[&str], &str)] = &[
        (&["eval", "Phong(exponent: -1)", "--wi", "0,0", "--wo", "0,0"], "`exponent` = -1"),
        (&["eval", "Phong(exponent: NaN)", "--wi", "0,0", "--wo", "0,0"], "exponent"),
        (
            &["eval", "Lambertian(albedo: (0.5, -0.1, 0.5))", "--wi", "0,0", "--wo", "0,0"],
            "albedo[1]",
        ),
        (&["eval", "Blinn(exponent: 3)", "--wi", "0,0", "--wo", "0,0"], "Blinn"),
        (
            &["eval", "Phong(exponent: 3, normalisation: Lobe)", "--wi", "0,0", "--wo", "0,0"],
            "normalisation",
        ),
        (&["eval", "no/such/model.ron", "--wi", "0,0", "--wo", "0,0"], "no/such/model.ron"),
        (&["eval", "Lambertian()", "--wi", "0", "--wo", "0,0"], "θ,φ"),
        (&["eval", "Lambertian()", "--wi", "a,0", "--wo", "0,0"], "`a`"),
        (&["sample", "Lambertian()", "--wo", "0,0", "--count", "0"], "--count"),
    ];
    for (args, needle) in cases {
        let o = brdfkit(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(needle), "{args:?}: stderr `{err}` lacks `{needle}`");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}
