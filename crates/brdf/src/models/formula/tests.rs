//! Tests of the formula language and of the `Formula` BRDF against closed forms and against
//! the independent `Phong` implementation.

use std::f64::consts::{FRAC_1_PI, PI};

use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};

use super::*;
use crate::geometry::spherical_direction;
use crate::{Brdf, Phong, PhongNormalization, Rgb};

/// Evaluates a formula without direction variables.
fn value(text: &str, params: &[(&str, f64)]) -> f64 {
    let names: Vec<&str> = params.iter().map(|p| p.0).collect();
    let values: Vec<f64> = params.iter().map(|p| p.1).collect();
    let expr = FormulaExpr::parse(text, &names).unwrap_or_else(|e| panic!("{text}: {e}"));
    let unbound = expr.eval(DVec3::Z, DVec3::Z, &values);
    let bound = expr.bind(&values).unwrap().eval(DVec3::Z, DVec3::Z);
    // Folding the parameters in must not change the value.
    assert!(
        unbound == bound || (unbound.is_nan() && bound.is_nan()),
        "{text}: {unbound} vs {bound}"
    );
    bound
}

/// The error message of a formula that must not parse.
fn error(text: &str, params: &[&str]) -> String {
    match FormulaExpr::parse(text, params) {
        Ok(_) => panic!("`{text}` parsed"),
        Err(e) => e.to_string(),
    }
}

fn random_upper_direction(rng: &mut impl RngExt) -> DVec3 {
    // θ up to 89.9°, so that near-horizon directions are covered too.
    let theta = rng.random::<f64>() * 1.569;
    spherical_direction(theta, rng.random::<f64>() * 2.0 * PI)
}

#[test]
fn division_is_real_division() {
    assert_eq!(value("1/2", &[]), 0.5);
    assert_eq!(value("(n+1)/2", &[("n", 10.0)]), 5.5);
    assert_eq!(value("7/2", &[]), 3.5);
    assert_eq!(value("-1/2", &[]), -0.5);
    assert_eq!(value("n/4", &[("n", 10.0)]), 2.5);
}

#[test]
fn precedence_and_grouping_follow_mathematics() {
    let x = 3.0_f64;
    let (a, b, c, d) = (1.5_f64, 2.0_f64, 4.0_f64, 0.5_f64);
    let p = [("x", x), ("a", a), ("b", b), ("c", c), ("d", d)];
    let used = |text: &str| -> Vec<(&str, f64)> {
        // Only the parameters a formula uses may be declared.
        p.iter()
            .copied()
            .filter(|(n, _)| {
                text.split(|ch: char| !ch.is_alphanumeric() && ch != '_').any(|w| w == *n)
            })
            .collect()
    };
    let cases: &[(&str, f64)] = &[
        ("-x^2", -(x * x)),
        ("exp(-x^2)", (-(x * x)).exp()),
        ("2^3^2", 512.0),
        ("2**3**2", 512.0),
        ("(2^3)^2", 64.0),
        ("2^-1", 0.5),
        ("2^-x^2", 2f64.powf(-(x * x))),
        ("-sin(x)^2", -(x.sin().powi(2))),
        ("a-b-c", a - b - c),
        ("a/b/c", a / b / c),
        ("a/b*c", a / b * c),
        ("a-b+c", a - b + c),
        ("a+b*c", a + b * c),
        ("a*b^c", a * b.powf(c)),
        ("2*-x", -6.0),
        ("--x", x),
        ("+x", x),
        ("max(a, min(b, c))", a.max(b.min(c))),
        ("pow(a+b, max(c, d))", (a + b).powf(c.max(d))),
        ("max(pow(x,2), pow(c,2))", 16.0),
        ("2*max(x, 0)^c", 2.0 * x.powf(c)),
        ("max(-1, -2)", -1.0),
        ("min(a, b)^2 + 1", a * a + 1.0),
        ("atan2(b, -a)", b.atan2(-a)),
        ("abs(-x) + sqrt(c) + ln(exp(d))", x + 2.0 + d),
        (
            "cos(pi) + sin(pi/2) + tan(0) + acos(-1) + asin(1) + atan(1)",
            -1.0 + 1.0 + PI + PI / 2.0 + PI / 4.0,
        ),
        ("1e-3*2 + .5 + 2.", 0.002 + 0.5 + 2.0),
        (" \t(a\n+ b) ", a + b),
    ];
    for &(text, expected) in cases {
        let got = value(text, &used(text));
        assert!(
            (got - expected).abs() <= 1e-15 * expected.abs().max(1.0),
            "{text}: {got} ≠ {expected}"
        );
    }
    // Names that begin with a function's name are names of their own.
    assert_eq!(value("max_n*2", &[("max_n", 3.0)]), 6.0);
    assert_eq!(value("expo + pie", &[("expo", 1.0), ("pie", 2.0)]), 3.0);
}

#[test]
fn nan_and_infinity_are_returned_as_they_are() {
    assert!(value("sqrt(-1)", &[]).is_nan());
    assert!(value("max(sqrt(-1), 0)", &[]).is_nan(), "max must not hide a NaN");
    assert!(value("min(0, ln(-1))", &[]).is_nan());
    assert_eq!(value("1/0", &[]), f64::INFINITY);
    assert_eq!(value("-ln(0)", &[]), f64::INFINITY);

    let m = Formula::new("1/(cos_theta_i - 0.5) + sqrt(cos_theta_o - 0.9)", &[]).unwrap();
    let wi = DVec3::new(0.75_f64.sqrt(), 0.0, 0.5); // cos θi = 0.5 exactly
    let wo = spherical_direction(0.1, 1.0);
    assert_eq!(m.eval(wi, wo), Rgb::splat(f64::INFINITY));
    let grazing = spherical_direction(1.2, 1.0); // cos θo < 0.9
    assert!(m.eval(spherical_direction(0.3, 0.0), grazing).0.iter().all(|c| c.is_nan()));
    // The sample weight carries the NaN too; below the horizon the BRDF is still 0.
    let s = m.sample(grazing, DVec2::new(0.3, 0.4)).unwrap();
    assert!(s.weight.0[0].is_nan());
    assert_eq!(m.eval(-wi, wo), Rgb::ZERO);
}

#[test]
fn each_variable_matches_its_definition() {
    // Directions chosen off every symmetry plane; φo > π checks the [0, 2π) range.
    let (ti, pi_, to, po) = (0.7_f64, 2.0_f64, 0.3_f64, 5.5_f64);
    let wi = DVec3::new(ti.sin() * pi_.cos(), ti.sin() * pi_.sin(), ti.cos());
    let wo = DVec3::new(to.sin() * po.cos(), to.sin() * po.sin(), to.cos());
    // wi·wo and the half-vector quantities from spherical trigonometry (not from the vectors):
    let dot = ti.sin() * to.sin() * (pi_ - po).cos() + ti.cos() * to.cos();
    let len = (2.0 + 2.0 * dot).sqrt(); // ‖wi + wo‖
    let expected = [
        ("cos_theta_i", ti.cos()),
        ("cos_theta_o", to.cos()),
        ("theta_i", ti),
        ("theta_o", to),
        ("phi_i", pi_),
        ("phi_o", po),
        ("wi_x", ti.sin() * pi_.cos()),
        ("wi_y", ti.sin() * pi_.sin()),
        ("wi_z", ti.cos()),
        ("wo_x", to.sin() * po.cos()),
        ("wo_y", to.sin() * po.sin()),
        ("wo_z", to.cos()),
        // R = (−wo.x, −wo.y, wo.z): R·wi = cos θi cos θo − sin θi sin θo cos(φi − φo).
        ("cos_alpha", ti.cos() * to.cos() - ti.sin() * to.sin() * (pi_ - po).cos()),
        ("cos_theta_h", (ti.cos() + to.cos()) / len),
        ("cos_theta_d", ((1.0 + dot) / 2.0).sqrt()),
        ("pi", PI),
    ];
    assert_eq!(expected.len(), Variable::ALL.len() + 1, "every variable is checked");
    for (name, want) in expected {
        let e = FormulaExpr::parse(name, &[]).unwrap();
        let got = e.eval(wi, wo, &[]);
        assert!((got - want).abs() < 1e-15, "{name}: {got} ≠ {want}");
        if name != "pi" {
            assert_eq!(e.variables(), &[Variable::from_name(name).unwrap()]);
        }
    }
    // Special pairs: at the mirror direction the half vector is the normal; for wi = wo it is wi.
    let mirror = crate::geometry::reflect_about_normal(wo);
    let at =
        |name: &str, wi: DVec3, wo: DVec3| FormulaExpr::parse(name, &[]).unwrap().eval(wi, wo, &[]);
    assert!((at("cos_alpha", mirror, wo) - 1.0).abs() < 1e-15);
    assert!((at("cos_theta_h", mirror, wo) - 1.0).abs() < 1e-15);
    assert!((at("cos_theta_d", mirror, wo) - to.cos()).abs() < 1e-15);
    assert!((at("cos_theta_h", wo, wo) - to.cos()).abs() < 1e-15);
    assert!((at("cos_theta_d", wo, wo) - 1.0).abs() < 1e-15);
    // The half vector of opposite directions is undefined: NaN, not a made-up value.
    assert!(at("cos_theta_h", wo, -wo).is_nan());
    // The pole and the horizon.
    assert_eq!(at("theta_i", DVec3::Z, wo), 0.0);
    assert_eq!(at("theta_i", DVec3::X, wo), PI / 2.0);
}

#[test]
fn phong_formula_agrees_with_the_phong_model() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(20250);
    for (normalization, constant) in
        [(PhongNormalization::Energy, "(n+2)/(2*pi)"), (PhongNormalization::Lobe, "(n+1)/(2*pi)")]
    {
        for n in [1.0, 3.5, 10.0, 100.0] {
            let phong = Phong::new(n, Rgb::ONE, normalization).unwrap();
            let text = format!("{constant} * max(cos_alpha, 0)^n");
            let formula = Formula::new(&text, &[("n", n)]).unwrap();
            let mut max_rel = 0.0_f64;
            for _ in 0..4000 {
                let wo = random_upper_direction(&mut rng);
                // Half of the incident directions near the lobe, where the value is large.
                let wi = if rng.random::<bool>() {
                    let r = crate::geometry::reflect_about_normal(wo);
                    let jitter = DVec3::new(
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                    );
                    let w = (r + 0.2 * jitter).normalize();
                    if w.z > 0.0 { w } else { r }
                } else {
                    random_upper_direction(&mut rng)
                };
                let (a, b) = (formula.eval(wi, wo).0[0], phong.eval(wi, wo).0[0]);
                let rel = (a - b).abs() / b.abs().max(1e-300);
                if b != 0.0 {
                    max_rel = max_rel.max(rel);
                } else {
                    assert_eq!(a, 0.0);
                }
            }
            assert!(max_rel < 1e-14, "{text}, n = {n}: relative difference {max_rel:e}");
        }
    }
}

#[test]
fn sample_and_pdf_are_consistent() {
    let m = Formula::new("(n+2)/(2*pi) * max(cos_alpha, 0)^n + kd/pi", &[("n", 20.0), ("kd", 0.3)])
        .unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    for _ in 0..2000 {
        let wo = random_upper_direction(&mut rng);
        let u = DVec2::new(rng.random(), rng.random());
        let s = m.sample(wo, u).expect("cosine sampling never leaves the hemisphere");
        assert!(s.wi.z > 0.0 && (s.wi.length() - 1.0).abs() < 1e-14);
        assert_eq!(s.pdf, m.pdf(s.wi, wo));
        assert!((s.pdf - s.wi.z * FRAC_1_PI).abs() < 1e-16);
        let expected = m.eval(s.wi, wo) * s.wi.z / s.pdf;
        assert!((s.weight - expected).max_channel().abs() <= 1e-14 * expected.max_channel());
    }
    assert!(m.sample(DVec3::new(0.6, 0.0, -0.8), DVec2::splat(0.5)).is_none());
    assert_eq!(m.pdf(DVec3::Z, DVec3::new(0.6, 0.0, -0.8)), 0.0);
    assert_eq!(m.pdf(DVec3::new(0.6, 0.0, -0.8), DVec3::Z), 0.0);
    assert_eq!(m.eval(DVec3::new(0.6, 0.0, -0.8), DVec3::Z), Rgb::ZERO);
}

/// The albedo at normal incidence by stratified cosine-weighted sampling: the mean weight over
/// a k×k grid of jittered-free cell centres.
fn albedo_at_normal_incidence(m: &Formula, k: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..k {
        for j in 0..k {
            let u = DVec2::new((i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64);
            sum += m.sample(DVec3::Z, u).map_or(0.0, |s| s.weight.0[0]);
        }
    }
    sum / (k * k) as f64
}

#[test]
fn sample_weights_integrate_to_the_closed_form_albedos() {
    // Phong with (n+2)/(2π) has albedo exactly 1 at normal incidence (Lafortune & Willems
    // 1994); Blinn–Phong with (n+2)(n+4)/(8π(2^(−n/2)+n)) too (F. Giesen, "Derivation of Phong
    // and Blinn-Phong BRDF normalization factors", 2009), whereas the popular approximation
    // (n+8)/(8π) gives 1.0748 for n = 10 (a 1-D quadrature gives 1.07478).
    let phong = Formula::new("(n+2)/(2*pi) * max(cos_alpha, 0)^n", &[("n", 10.0)]).unwrap();
    let blinn =
        Formula::new("(n+2)*(n+4)/(8*pi*(2^(-n/2)+n)) * cos_theta_h^n", &[("n", 10.0)]).unwrap();
    let rtr = Formula::new("(n+8)/(8*pi) * cos_theta_h^n", &[("n", 10.0)]).unwrap();
    // 400² strata: the midpoint error of these smooth integrands is far below 1e-3.
    for m in [&phong, &blinn] {
        let a = albedo_at_normal_incidence(m, 400);
        assert!((a - 1.0).abs() < 1e-3, "{}: albedo {a}", m.name());
    }
    let a = albedo_at_normal_incidence(&rtr, 400);
    assert!((a - 1.074_78).abs() < 1e-3, "{}: albedo {a}", rtr.name());
}

#[test]
fn isotropy_is_claimed_only_for_rotation_invariant_formulas() {
    let invariant = [
        "max(cos_alpha, 0)^n",
        "cos_theta_h^n * cos_theta_d + theta_i*theta_o + wi_z*wo_z + cos_theta_i*cos_theta_o",
    ];
    let azimuthal =
        ["1 + wi_x", "1 + wi_y", "1 + wo_x", "1 + wo_y", "1 + phi_i", "cos(phi_i - phi_o)"];
    let rotate = |w: DVec3, a: f64| {
        DVec3::new(w.x * a.cos() - w.y * a.sin(), w.x * a.sin() + w.y * a.cos(), w.z)
    };
    let (wi, wo) = (spherical_direction(0.8, 0.4), spherical_direction(0.5, 2.9));
    for text in invariant {
        let params: &[(&str, f64)] =
            if text.contains('n') && text.contains("^n") { &[("n", 7.0)] } else { &[] };
        let m = Formula::new(text, params).unwrap();
        assert!(m.is_isotropic(), "{text}");
        // The claim holds numerically: rotating both directions changes nothing.
        for a in [0.3, 1.7, 4.0] {
            let (f0, f1) = (m.eval(wi, wo).0[0], m.eval(rotate(wi, a), rotate(wo, a)).0[0]);
            assert!((f0 - f1).abs() < 1e-13 * f0.abs().max(1.0), "{text}: {f0} vs {f1}");
        }
    }
    for text in azimuthal {
        let m = Formula::new(text, &[]).unwrap();
        assert!(!m.is_isotropic(), "{text}");
    }
    // And the azimuthal variables do change under rotation, so `false` is not an accident.
    let m = Formula::new("1 + wi_x", &[]).unwrap();
    assert_ne!(m.eval(wi, wo), m.eval(rotate(wi, 1.0), rotate(wo, 1.0)));
}

#[test]
fn parse_errors_name_the_position_and_what_was_expected() {
    let e = error("(n+2)/(2*pi)*max(cos_alpha,0)^^n", &["n"]);
    assert!(
        e.contains("at character 31: expected a number, a name, `(` or a sign, found `^`"),
        "{e}"
    );
    let e = error("(1+2", &[]);
    assert!(e.contains("at character 5: expected an operator or `)` to close the `(` at character 1, found the end of the formula"), "{e}");
    let e = error("max(1, 2", &[]);
    assert!(e.contains("at character 9: expected an operator, `,` or `)` to close the `(` of `max` at character 4, found the end of the formula"), "{e}");
    let e = error("1+2)", &[]);
    assert!(e.contains("at character 4: `)` has no matching `(`"), "{e}");
    let e = error("2 x", &["x"]);
    assert!(e.contains("at character 3: expected an operator (+ - * / ^) or the end of the formula, found the name `x`"), "{e}");
    let e = error("x $ 2", &["x"]);
    assert!(e.contains("at character 3: unexpected character `$`"), "{e}");
    let e = error("2x", &["x"]);
    assert!(e.contains("at character 1: malformed number `2x`"), "{e}");
    let e = error("max(1)", &[]);
    assert!(e.contains("at character 1: `max` takes 2 arguments, found 1"), "{e}");
    let e = error("1 + sin(1, 2)", &[]);
    assert!(e.contains("at character 5: `sin` takes 1 argument, found 2"), "{e}");
    let e = error("sin x", &["x"]);
    assert!(
        e.contains(
            "at character 5: `sin` is a function: expected `(` after it, found the name `x`"
        ),
        "{e}"
    );
    let e = error("1, 2", &[]);
    assert!(e.contains("at character 2: `,` outside the arguments of a function"), "{e}");
    for blank in ["", "   "] {
        assert!(error(blank, &[]).contains("the formula is empty"));
    }
    // The formula itself is quoted in the message.
    assert!(error("1+", &[]).starts_with("formula `1+`: at character 3:"));
}

#[test]
fn unknown_names_come_with_the_known_ones_and_a_close_match() {
    let e = error("2 * cos_thta_i", &[]);
    assert!(
        e.contains("at character 5: unknown name `cos_thta_i` (did you mean `cos_theta_i`?)"),
        "{e}"
    );
    for listed in [
        "variables: cos_theta_i, cos_theta_o",
        "cos_alpha",
        "constant: pi",
        "functions: max, min, pow",
        "parameters: none",
    ] {
        assert!(e.contains(listed), "{listed} not in {e}");
    }
    let e = error("Cos_Alpha", &[]);
    assert!(e.contains("did you mean `cos_alpha`?"), "{e}");
    let e = error("expp(1)", &[]);
    assert!(e.contains("did you mean `exp`?"), "{e}");
    let e = error("roughnes^2", &["roughness"]);
    assert!(e.contains("did you mean `roughness`?") && e.contains("parameters: roughness"), "{e}");
    // No suggestion when nothing is close.
    assert!(!error("zzzzzz", &[]).contains("did you mean"));
}

#[test]
fn parameters_are_checked_by_name() {
    // Missing: a name of the formula that is not declared.
    let e = error("(n+1)/2", &[]);
    assert!(e.contains("unknown name `n`") && e.contains("declare it in `params`"), "{e}");
    // Extra: declared but unused.
    let e = error("2*x", &["x", "m", "k"]);
    assert!(e.contains("parameters `m`, `k` declared but not used by the formula"), "{e}");
    // Clashes, repeats and invalid names.
    assert!(
        error("2*cos_alpha", &["cos_alpha"])
            .contains("parameter `cos_alpha` clashes with a variable")
    );
    assert!(error("2", &["max"]).contains("parameter `max` clashes with a function"));
    assert!(error("2", &["pi"]).contains("parameter `pi` clashes with the constant π"));
    assert!(error("n", &["n", "n"]).contains("parameter `n` is declared twice"));
    assert!(error("n", &["2n"]).contains("parameter name `2n` is not a valid name"));
    assert!(error("n", &[""]).contains("parameter name `` is not a valid name"));
    // Values.
    let expr = FormulaExpr::parse("max(cos_alpha, 0)^n * ks", &["n", "ks"]).unwrap();
    let e = expr.bind(&[10.0, f64::NAN]).unwrap_err().to_string();
    assert!(e.contains("parameter `ks` = NaN: must be finite"), "{e}");
    let e = expr.bind(&[f64::INFINITY, 1.0]).unwrap_err().to_string();
    assert!(e.contains("parameter `n` = inf: must be finite"), "{e}");
    let e = expr.bind(&[1.0]).unwrap_err().to_string();
    assert!(e.contains("1 parameter values given for 2 parameters (n, ks)"), "{e}");
    let e = Formula::new("n*ks", &[("n", 1.0), ("ks", f64::NEG_INFINITY)]).unwrap_err().to_string();
    assert!(e.contains("`ks` = -inf"), "{e}");
}

#[test]
fn adversarial_input_is_an_error_not_a_crash() {
    let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
    assert!(error(&deep, &[]).contains("nests deeper than"));
    let signs = format!("{}1", "-".repeat(5000));
    assert!(error(&signs, &[]).contains("nests deeper than"));
    // 100 operands pending at once: a + (a + (a + …)).
    let mut wide = String::from("wi_x");
    for _ in 0..100 {
        wide = format!("wi_x + ({wide})");
    }
    assert!(error(&wide, &[]).contains("pending operands"), "{}", error(&wide, &[]));
    // The same length grouped to the left evaluates.
    let long = vec!["wi_x"; 300].join(" + ");
    let e = FormulaExpr::parse(&long, &[]).unwrap();
    assert!((e.eval(DVec3::X, DVec3::Z, &[]) - 300.0).abs() < 1e-12);
    for junk in ["\u{0}", "((((", "))))", ",,,", "max(,)", "1e+", "1..2", "^", "*2", "(-)"] {
        let _ = error(junk, &[]);
    }
}

#[test]
fn names_show_the_formula_and_its_parameters() {
    let m = Formula::new("kd/pi", &[("kd", 0.5)]).unwrap();
    assert_eq!(m.name(), "Formula(f = \"kd/pi\", kd = 0.5)");
    assert_eq!(Formula::new("1/pi", &[]).unwrap().name(), "Formula(f = \"1/pi\")");
    let e = FormulaExpr::parse("a*wi_z + b", &["b", "a"]).unwrap();
    assert_eq!(e.param_names(), ["b", "a"]);
    assert_eq!(e.text(), "a*wi_z + b");
    assert_eq!(e.eval(DVec3::Z, DVec3::Z, &[1.0, 2.0]), 3.0);
    assert!(e.uses(Variable::WiZ) && !e.uses(Variable::WoZ));
    for v in Variable::ALL {
        assert_eq!(Variable::from_name(v.name()), Some(v));
        assert!(!v.definition().is_empty());
    }
    assert_eq!(function_names().count(), 14);
    assert!(function_names().all(|f| error(f, &[]).contains("is a function")));
}

/// The albedo ρ(wo) of any BRDF by stratified cosine-weighted integration (k×k cell centres).
fn albedo(m: &dyn Brdf, wo: DVec3, k: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..k {
        for j in 0..k {
            let u = DVec2::new((i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64);
            let wi = crate::warp::sample_cosine_hemisphere(u);
            sum += m.eval(wi, wo).0[0] * PI; // f cos θi / (cos θi / π)
        }
    }
    sum / (k * k) as f64
}

#[test]
fn shipped_example_specs_do_what_their_comments_say() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/models");
    let load = |name: &str| crate::spec::load_model(dir.join(name).to_str().unwrap()).unwrap();

    let phong = load("formula-phong10.ron");
    let reference = Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    let (wi, wo) = (spherical_direction(0.5, 3.0), spherical_direction(0.45, 0.1));
    assert!((phong.eval(wi, wo).0[0] - reference.eval(wi, wo).0[0]).abs() < 1e-14);

    let blinn = load("formula-blinn-phong.ron");
    assert!((albedo(&*blinn, DVec3::Z, 400) - 1.0).abs() < 1e-3);

    let approx = load("formula-broken-blinn-phong-approx.ron");
    assert!((albedo(&*approx, DVec3::Z, 400) - 1.074_78).abs() < 1e-3);

    let broken = load("formula-broken-nonreciprocal.ron");
    let (a, b) = (spherical_direction(0.2, 1.0), spherical_direction(1.1, 2.0));
    assert!((broken.eval(a, b).0[0] - broken.eval(b, a).0[0]).abs() > 0.1, "not reciprocal");
    let wo = spherical_direction(PI / 6.0, 0.0);
    assert!((albedo(&*broken, wo, 100) - 2.0 * wo.z).abs() < 1e-12, "albedo 2 cos θo");
    assert!(2.0 * wo.z > 1.0);
}
