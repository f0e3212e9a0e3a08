//! End-to-end tests of environment lighting on the command line: `render --light`, `converge
//! --light`, `envmap`; bad or truncated `.hdr`/`.exr` files exit 2 with one line naming the
//! file and leave no output behind; the white furnace gives back the occlusion image bit for
//! bit; the map files of `data/envmaps` are what `brdfkit envmap` makes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn brdfkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brdfkit")).args(args).output().expect("run brdfkit")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data").join(name)
}

fn render(args: &[&str], out: &[&Path]) -> Output {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    for p in out {
        all.extend_from_slice(&["-o", path(p)]);
    }
    brdfkit(&all)
}

#[test]
fn renders_under_the_sky_and_a_map_are_deterministic_and_show_the_sky() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, light: &str| {
        let (png, pfm) =
            (dir.path().join(format!("{name}.png")), dir.path().join(format!("{name}.pfm")));
        let o = render(
            &[
                "builtin:outdoor",
                "--integrand",
                "brdf",
                "--model",
                "Phong(exponent: 100, normalization: Energy)",
                "--light",
                light,
                "--size",
                "32x24",
                "--spp",
                "4",
            ],
            &[&png, &pfm],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stdout(&o).contains("mis-power"),
            "MIS is the default under a light: {}",
            stdout(&o)
        );
        occlusion::Image::read_pfm(&pfm).unwrap()
    };
    let a = run("a", "sky");
    let b = run("b", "sky");
    assert_eq!(a.pixels, b.pixels);
    // The top row looks above the horizon: the sky itself, whose radiance is positive.
    assert!(a.pixels[..32].iter().all(|p| p.min_channel() > 0.0), "{:?}", &a.pixels[..4]);
    // The generated map, as .hdr and .exr: the same pixels up to RGBE's precision.
    let hdr = run("hdr", path(&data("envmaps/sky-64x32.hdr")));
    let exr = run("exr", path(&data("envmaps/sky-64x32.exr")));
    let top = |img: &occlusion::Image| img.pixels[..32].iter().map(|p| p.mean()).sum::<f64>();
    assert!((top(&hdr) - top(&exr)).abs() < 0.02 * top(&exr), "{} vs {}", top(&hdr), top(&exr));
}

#[test]
fn the_white_furnace_gives_back_the_occlusion_image_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, lit) = (dir.path().join("plain.pfm"), dir.path().join("lit.pfm"));
    let args = [
        "builtin:sphere-over-plane",
        "--size",
        "40x30",
        "--spp",
        "8",
        "--estimator",
        "uniform-hemisphere",
    ];
    assert!(render(&args, &[&plain]).status.success());
    let mut with_light = args.to_vec();
    with_light.extend_from_slice(&["--light", "uniform"]);
    let o = render(&with_light, &[&lit]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (p, l) =
        (occlusion::Image::read_pfm(&plain).unwrap(), occlusion::Image::read_pfm(&lit).unwrap());
    // Surfaces identical; the background shows the light (radiance 1) instead of 0.
    let mut surfaces = 0;
    for (a, b) in p.pixels.iter().zip(&l.pixels) {
        if a.is_black() {
            assert!(b.is_black() || b.0 == [1.0; 3], "{b}");
        } else {
            assert_eq!(a, b);
            surfaces += 1;
        }
    }
    assert!(surfaces > 600, "{surfaces}");
}

#[test]
fn bad_and_truncated_map_files_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    let mut cases: Vec<(PathBuf, Vec<&str>)> = Vec::new();
    for name in ["sky-64x32.hdr", "sky-64x32.exr"] {
        let bytes = std::fs::read(data(&format!("envmaps/{name}"))).unwrap();
        for (k, cut) in [bytes.len() / 2, 40, 3].into_iter().enumerate() {
            let p = dir.path().join(format!("cut{k}-{name}"));
            std::fs::write(&p, &bytes[..cut]).unwrap();
            cases.push((p, vec![]));
        }
        let p = dir.path().join(format!("text-{name}"));
        std::fs::write(&p, "this is not an image\n").unwrap();
        cases.push((p, vec!["not a readable"]));
    }
    // An OpenEXR file that decodes, with a negative pixel.
    let mut pixels = vec![1.0f32; 8 * 4 * 3];
    pixels[3 * 9 + 1] = -2.0;
    let img = image::Rgb32FImage::from_raw(8, 4, pixels).unwrap();
    let p = dir.path().join("negative.exr");
    image::DynamicImage::ImageRgb32F(img).save(&p).unwrap();
    cases.push((p, vec!["pixel (x = 1, y = 1)", "green", "-2"]));
    cases.push((dir.path().join("absent.hdr"), vec!["absent.hdr"]));
    for (file, needles) in &cases {
        for cmd in ["render", "converge", "envmap"] {
            let o = match cmd {
                "render" => render(
                    &["builtin:lone-sphere", "--light", path(file), "--size", "8x6"],
                    &[&out],
                ),
                "converge" => brdfkit(&[
                    "converge",
                    "builtin:lone-sphere",
                    "--light",
                    path(file),
                    "--max-log2",
                    "2",
                    "--runs",
                    "2",
                ]),
                _ => brdfkit(&["envmap", path(file), "-o", path(&dir.path().join("x.exr"))]),
            };
            assert_eq!(o.status.code(), Some(2), "{cmd} {}: {}", file.display(), stderr(&o));
            let e = stderr(&o);
            assert_eq!(e.lines().count(), 1, "one line: {e}");
            assert!(e.starts_with("brdfkit: error: ") && e.contains(path(file)), "{e}");
            for n in needles {
                assert!(e.contains(n), "`{n}` missing from: {e}");
            }
        }
    }
    assert!(!out.exists() && !dir.path().join("x.exr").exists(), "no output after a failure");
}

#[test]
fn bad_light_arguments_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    for (args, needle) in [
        (vec!["builtin:lone-sphere", "--estimator", "light"], "light"),
        (vec!["builtin:lone-sphere", "--light", "skyy"], "skyy"),
        (vec!["builtin:lone-sphere", "--light", "Sky(sun_radius: 90)"], "sun_radius"),
        (vec!["builtin:lone-sphere", "--light", "sky", "--exposure", "0"], "exposure"),
    ] {
        let o = render(&args, &[&out]);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    for args in [
        vec!["envmap", "sky", "--size", "64", "-o", path(&out)],
        vec!["envmap", "sky", "-o", "x.jpg"],
    ] {
        let o = brdfkit(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "files were left behind");
}

#[test]
fn converge_under_a_cap_finds_the_closed_form() {
    let o = brdfkit(&[
        "converge",
        "builtin:lone-sphere",
        "--point",
        "top",
        "--light",
        "Cap(radiance: 1, half_angle: 40)",
        "--estimators",
        "light,cosine,mis-power+sobol",
        "--max-log2",
        "8",
        "--runs",
        "8",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["reference"]["kind"], "closed form");
    let expected = 40f64.to_radians().sin().powi(2);
    assert!((v["reference"]["value"].as_f64().unwrap() - expected).abs() < 1e-15);
    assert!(v["integrand"].as_str().unwrap().contains("uniform cap"), "{}", v["integrand"]);
    assert_eq!(v["estimators"].as_array().unwrap().len(), 3);
}

#[test]
fn the_data_maps_are_what_envmap_makes() {
    let dir = tempfile::tempdir().unwrap();
    let (hdr, exr, png) =
        (dir.path().join("sky.hdr"), dir.path().join("sky.exr"), dir.path().join("sky.png"));
    let o = brdfkit(&[
        "envmap",
        "sky",
        "--size",
        "64x32",
        "-o",
        path(&hdr),
        "-o",
        path(&exr),
        "-o",
        path(&png),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (made, shipped) in [(&hdr, "envmaps/sky-64x32.hdr"), (&exr, "envmaps/sky-64x32.exr")] {
        let a = occlusion::environment::files::read_map(made).unwrap();
        let b = occlusion::environment::files::read_map(&data(shipped)).unwrap();
        assert_eq!(a.pixels(), b.pixels(), "{shipped} is not what `brdfkit envmap sky` makes");
    }
    assert!(png.is_file());
}
