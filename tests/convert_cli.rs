//! End-to-end tests of `brdfkit convert` and of measured files given as MODEL: the built
//! binary is run on the real files of ../shared/measured/ (skipped with a message naming the
//! path when absent) and on files written here.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn brdfkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brdfkit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the brdfkit binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs a command that must fail with exit code 2 and a line on stderr containing `expect`.
fn fails_with(args: &[&str], expect: &str) {
    let o = brdfkit(args);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(expect), "{args:?}: {err}\n(expected `{expect}`)");
    assert!(!err.contains("panicked"), "{err}");
}

fn measured(name: &str) -> Option<PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/measured").join(name);
    if path.is_file() {
        Some(path)
    } else {
        eprintln!("SKIPPED: {} is absent; this real-data test did not run", path.display());
        None
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn cornell_astm_and_pbrt_brdf_convert_to_the_same_table() {
    let (Some(astm), Some(brdf)) = (measured("acryl_blue.astm"), measured("acryl_blue.brdf"))
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.bin"), dir.path().join("b.bin"));
    for (input, out) in [(&astm, &a), (&brdf, &b)] {
        let o = brdfkit(&["convert", s(input), s(out), "--resolution", "16,32"]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let stdout = text(&o.stdout);
        assert!(stdout.contains("1439 points") && stdout.contains("leave-one-out"), "{stdout}");
        assert!(stdout.contains("16×16×32"), "{stdout}");
    }
    // The plane-of-incidence plot.
    let png = dir.path().join("plane.png");
    let o = brdfkit(&["convert", s(&astm), s(&a), "--resolution", "16,32", "--plot", s(&png)]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    fails_with(&["convert", s(&astm), s(&a), "--plot", "plane.jpg"], "must be a .png or .svg");
    // The two files differ only in the source named inside: compare the values.
    let (ta, tb) = (brdf::Table::load(&a).unwrap(), brdf::Table::load(&b).unwrap());
    assert_eq!(ta.values(), tb.values());
    // The converted table is a MODEL for the other commands, and so is the measured file.
    for model in [s(&a), s(&astm)] {
        let o = brdfkit(&["eval", model, "--wi", "40,0", "--wo", "40,180", "--degrees", "--json"]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(json["f"][2].as_f64().unwrap() > 1.0, "the specular peak: {json}");
    }
}

#[test]
fn tables_and_merl_files_convert_both_ways() {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("lambert.ron");
    let o = brdfkit(&[
        "tabulate",
        "Lambertian(albedo: (0.5, 0.4, 0.3))",
        "--resolution",
        "3,3,4",
        "--isotropic",
        "-o",
        s(&table),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let merl = dir.path().join("lambert.binary");
    let o = brdfkit(&["convert", s(&table), s(&merl)]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(std::fs::metadata(&merl).unwrap().len(), 34_992_012);
    assert!(text(&o.stdout).contains("marked unmeasured (−1)"), "{}", text(&o.stdout));
    let back = dir.path().join("back.bin");
    let o = brdfkit(&["convert", s(&merl), s(&back), "--resolution", "10,8"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("10×10×8"), "{stdout}");
    // A constant survives both conversions exactly, except where the MERL bins are unmeasured
    // (centres below the horizon, read as 0): compare well inside the hemisphere.
    let t = brdf::Table::load(&back).unwrap();
    let f = brdf::Brdf::eval(
        &t,
        brdf::geometry::spherical_direction(0.5, 1.0),
        brdf::geometry::spherical_direction(0.3, 2.0),
    );
    let expected = [0.5, 0.4, 0.3].map(|a| a / std::f64::consts::PI);
    for (got, want) in f.0.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{f}");
    }
    // The MERL file is a MODEL too.
    let o = brdfkit(&["eval", s(&merl), "--wi", "20,0", "--wo", "30,90", "--degrees"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("bins of 1458000 hold negative (unmeasured) values"));
}

#[test]
fn bad_inputs_are_errors_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.bin");
    let broken = dir.path().join("broken.astm");
    std::fs::write(
        &broken,
        "NUM_POINTS 2\nVARS theta_i,phi_i,theta_s,phi_s,550nm\n0.1,0,0.2,3,0.1\n0.1,0,0.2\n",
    )
    .unwrap();
    fails_with(&["convert", s(&broken), s(&out)], "broken.astm: line 4: 3 fields, expected 5");
    let short = dir.path().join("short.binary");
    std::fs::write(&short, [90u8, 0, 0, 0, 90, 0, 0, 0, 180, 0, 0, 0, 1, 2, 3]).unwrap();
    fails_with(&["convert", s(&short), s(&out)], "short.binary: truncated: the file is 15 bytes");
    fails_with(&["eval", s(&short), "--wi", "0,0", "--wo", "0,0"], "short.binary: truncated");
    fails_with(
        &["convert", s(&broken), s(&dir.path().join("out.txt"))],
        "unknown output extension",
    );
    fails_with(&["convert", s(&broken), s(&out), "--resolution", "8,9,10"], "θi = 8 and θo = 9");
    fails_with(&["convert", "no/such.astm", s(&out)], "no/such.astm");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}
