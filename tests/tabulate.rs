//! End-to-end tests of `brdfkit tabulate` and of tables given as MODEL to the other commands:
//! the built binary is run, its output, exit codes and files checked.

use std::path::Path;
use std::process::{Command, Output};

fn brdfkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brdfkit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the brdfkit binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs a command that must fail with exit code 2 and one line on stderr containing `expect`.
fn fails_with(args: &[&str], expect: &str) {
    let o = brdfkit(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(expect), "{args:?}: {err}\n(expected `{expect}`)");
    assert!(!err.contains("panicked"), "{err}");
}

/// f_r (first channel) printed by `brdfkit eval MODEL --wi … --wo … --degrees --json`.
fn eval_f(model: &str, wi: &str, wo: &str) -> f64 {
    let o = brdfkit(&["eval", model, "--wi", wi, "--wo", wo, "--degrees", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    json["f"][0].as_f64().unwrap()
}

/// The files left in `dir` besides those expected (e.g. temporary files of a failed write).
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into())
        .collect()
}

const PHONG10: &str = "Phong(exponent: 10)";

#[test]
fn tabulated_phong_evaluates_like_the_model() {
    let dir = tempfile::tempdir().unwrap();
    for (name, extra) in
        [("p.ron", vec!["--isotropic"]), ("p.bin", vec!["--isotropic"]), ("f.bin", vec![])]
    {
        let out = dir.path().join(name);
        let resolution = if extra.is_empty() { "9,16,9,16" } else { "9,9,16" };
        let mut args =
            vec!["tabulate", PHONG10, "--resolution", resolution, "-o", out.to_str().unwrap()];
        args.extend(extra);
        let o = brdfkit(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = stdout(&o);
        assert!(text.contains("wrote") && text.contains(name), "{text}");
        assert!(text.contains("max |table − model| over the"), "{text}");
        let model = out.to_str().unwrap();
        // At a node (θ = 45° is node 4 of 9, Δφ = 180° node 8 of 16) the table holds the
        // model's value; only the lookup of the angles rounds.
        let (t, p) = (eval_f(model, "45,180", "45,0"), eval_f(PHONG10, "45,180", "45,0"));
        assert!((t - p).abs() <= 1e-12 * p, "{name}: {t} vs {p}");
        // Between nodes it is within this coarse grid's interpolation error: `tabulate` reports
        // 16.1 % (isotropic 9×9×16) and 33.6 % (full 9×16×9×16) of the peak (n+1)/(2π) = 1.75
        // at the worst cell centre; at this point the full table is 0.22 (12.8 %) off.
        let (t, p) = (eval_f(model, "37,171", "41,3"), eval_f(PHONG10, "37,171", "41,3"));
        assert!((t - p).abs() < 0.34 * 1.75, "{name}: {t} vs {p}");
        assert!((t - p).abs() > 0.0, "between nodes a coarse table is not exact");
    }
}

#[test]
fn the_shipped_example_table_and_its_spec_load() {
    let direct = eval_f("data/tables/phong10.ron", "30,180", "30,0");
    let by_spec = eval_f("data/models/phong10-table.ron", "30,180", "30,0");
    let inline = eval_f(r#"Table(path: "data/tables/phong10.ron")"#, "30,180", "30,0");
    let exact = eval_f("data/models/phong10-lobe.ron", "30,180", "30,0");
    assert_eq!(direct, by_spec);
    assert_eq!(direct, inline);
    assert!((direct - exact).abs() < 1e-12 * exact, "{direct} vs {exact}");
    let o = brdfkit(&[
        "sample",
        "data/tables/phong10.ron",
        "--wo",
        "30,0",
        "--degrees",
        "--count",
        "4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("0 below the horizon"), "{}", stdout(&o));
    let size = std::fs::metadata("data/tables/phong10.ron").unwrap().len();
    assert!(size <= 300_000, "the example table is {size} bytes");
}

#[test]
fn bad_resolutions_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.bin");
    let out = out.to_str().unwrap();
    for (resolution, iso, expect) in [
        ("16,32,16", false, "3 node counts, expected 4"),
        ("16,32,16,32", true, "4 node counts, expected 3"),
        ("16,x,16,32", false, "`x` is not a whole number"),
        ("1,16,32", true, "`theta_i` = 1: a polar (θ) axis needs at least 2 nodes"),
        ("16,0,16,32", false, "`phi_i` = 0"),
        ("100000,2,2,2", false, "more than 65536 nodes"),
        ("2048,2048,2048", true, "more than 134217728 values"),
    ] {
        let mut args = vec!["tabulate", PHONG10, "--resolution", resolution, "-o", out];
        if iso {
            args.push("--isotropic");
        }
        fails_with(&args, expect);
    }
    fails_with(&["tabulate", PHONG10, "-o", out], "--resolution");
    fails_with(
        &["tabulate", "Phong(exponent: -1)", "-r", "4,4,8", "--isotropic", "-o", out],
        "exponent",
    );
    assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
    let help = stdout(&brdfkit(&["tabulate", "--help"]));
    assert!(
        help.contains("16,32,16,32") && help.contains("θi,θo,Δφ") && help.contains("k·90°/(n−1)"),
        "{help}"
    );
}

#[test]
fn failed_writes_leave_no_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let args = |out: &str| -> Vec<String> {
        ["tabulate", PHONG10, "-r", "4,4,8", "--isotropic", "-o", out].map(String::from).to_vec()
    };
    let run = |out: &Path| {
        let a = args(out.to_str().unwrap());
        brdfkit(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    // An unknown extension is refused before any work.
    let o = run(&dir.path().join("t.txt"));
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("expected .ron or .bin"), "{}", stderr(&o));
    // A missing directory, and an existing directory in the way of the file.
    let o = run(&dir.path().join("missing/t.bin"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing/t.bin"), "{}", stderr(&o));
    std::fs::create_dir(dir.path().join("taken.ron")).unwrap();
    let o = run(&dir.path().join("taken.ron"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("taken.ron"), "{}", stderr(&o));
    assert_eq!(leftovers(dir.path()), vec!["taken.ron".to_string()], "a temporary file was left");
    // An existing table is replaced only by a complete one.
    let good = dir.path().join("t.bin");
    assert!(run(&good).status.success());
    let before = std::fs::read(&good).unwrap();
    let a = ["tabulate", PHONG10, "-r", "4,4,x", "--isotropic", "-o", good.to_str().unwrap()];
    assert_eq!(brdfkit(&a).status.code(), Some(2));
    assert_eq!(std::fs::read(&good).unwrap(), before);
}

#[test]
fn negative_entries_are_loaded_with_a_warning() {
    use brdf::models::table::{Channels, Layout, Table};
    let dir = tempfile::tempdir().unwrap();
    let layout = Layout::Isotropic { theta_i: 3, theta_o: 3, delta_phi: 4 };
    let mut data = vec![0.3; 36];
    data[20] = -0.02;
    data[21] = -0.01;
    let path = dir.path().join("noisy.ron");
    Table::new(layout, Channels::Grey, data, "noisy measurement").unwrap().write(&path).unwrap();
    let o =
        brdfkit(&["eval", path.to_str().unwrap(), "--wi", "45,90", "--wo", "45,0", "--degrees"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("warning") && err.contains("2 of 36 table entries are negative"), "{err}");
    assert!(stdout(&o).contains("2 negative entries"), "{}", stdout(&o));
    // Tabulating it again carries the negative values over and says so.
    let out = dir.path().join("again.bin");
    let o = brdfkit(&[
        "tabulate",
        path.to_str().unwrap(),
        "-r",
        "3,3,4",
        "--isotropic",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("entries are negative"), "{}", stderr(&o));
    // A NaN entry is an error naming the file and the entry.
    let text = std::fs::read_to_string(&path).unwrap().replacen("0.3,", "NaN,", 1);
    let bad = dir.path().join("nan.ron");
    std::fs::write(&bad, text).unwrap();
    fails_with(
        &["eval", bad.to_str().unwrap(), "--wi", "1,1", "--wo", "1,0"],
        "nan.ron: field `data`: entry θi[0] = 0°, θo[0] = 0°, Δφ[0] = 0°, channel 0 = NaN",
    );
}

#[test]
fn a_table_of_an_anisotropic_layout_warns_when_the_model_is_not_isotropic() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.bin");
    let o = brdfkit(&["tabulate", PHONG10, "-r", "4,8,4,8", "-o", full.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The full table does not declare itself isotropic: tabulating it isotropically warns.
    let iso = dir.path().join("iso.ron");
    let o = brdfkit(&[
        "tabulate",
        full.to_str().unwrap(),
        "-r",
        "4,4,8",
        "--isotropic",
        "-o",
        iso.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("not declared isotropic"), "{}", stderr(&o));
}
