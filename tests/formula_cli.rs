//! End-to-end tests of formula models on the command line: `brdfkit eval` and `brdfkit sample`
//! with a formula spec, and the error a bad formula gives.

use std::process::{Command, Output};

fn brdfkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brdfkit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the brdfkit binary runs")
}

fn eval_json(model: &str) -> serde_json::Value {
    let out = brdfkit(&["eval", model, "--wi", "30,180", "--wo", "25,10", "--degrees", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("eval --json prints JSON")
}

#[test]
fn eval_of_a_phong_formula_matches_the_phong_model() {
    let formula = eval_json(r#"Formula(f: "(n+2)/(2*pi)*max(cos_alpha,0)^n", params: {"n": 10})"#);
    let phong = eval_json("Phong(exponent: 10, normalization: Energy)");
    let f = formula["f"][0].as_f64().unwrap();
    let p = phong["f"][0].as_f64().unwrap();
    assert!(p > 0.1, "the pair is inside the lobe: {p}");
    assert!((f - p).abs() <= 1e-14 * p, "{f} vs {p}");
    assert_eq!(formula["model"], r#"Formula(f = "(n+2)/(2*pi)*max(cos_alpha,0)^n", n = 10)"#);
    // Cosine-weighted sampling: pdf = cos θi / π.
    let pdf = formula["pdf"].as_f64().unwrap();
    assert!((pdf - 30f64.to_radians().cos() / std::f64::consts::PI).abs() < 1e-15);
}

#[test]
fn example_formula_files_load() {
    for file in [
        "data/models/formula-phong10.ron",
        "data/models/formula-blinn-phong.ron",
        "data/models/formula-broken-nonreciprocal.ron",
        "data/models/formula-broken-blinn-phong-approx.ron",
    ] {
        let out =
            brdfkit(&["sample", file, "--wo", "30,0", "--degrees", "--count", "4", "--seed", "3"]);
        assert!(out.status.success(), "{file}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains("Formula(f = "), "{file}");
    }
}

#[test]
fn a_bad_formula_exits_with_code_2_and_names_the_position() {
    let out = brdfkit(&[
        "eval",
        r#"Formula(f: "(n+2)/(2*pi)*max(cos_alpha,0)^^n", params: {"n": 10})"#,
        "--wi",
        "0.5,0",
        "--wo",
        "0.5,3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("at character 31: expected a number, a name, `(` or a sign, found `^`"),
        "{stderr}"
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(out.stdout.is_empty());

    let out =
        brdfkit(&["eval", r#"Formula(f: "max(cos_alpa, 0)")"#, "--wi", "0.5,0", "--wo", "0.5,3"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unknown name `cos_alpa` (did you mean `cos_alpha`?)"), "{stderr}");
}
