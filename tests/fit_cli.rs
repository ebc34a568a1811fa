//! `settle fit`: a fit writes its JSON, report and plots; a formula spec fits like the built-in
//! law it spells out; degenerate input (too few rows, a missing column, every row arrested, a
//! NaN, an unknown model, a bad spec) exits 2 with a message that names the problem.

mod common;

use common::settle;
use common::synthetic::{csv, design};
use settle::fit::builtin;
use std::path::Path;

fn newtonian_csv(rows: usize) -> String {
    let model = builtin("newtonian").unwrap();
    let ga: Vec<f64> = (0..rows).map(|k| 10f64.powf(k as f64 / 5.0)).collect();
    csv(
        &model,
        &[0.2, 0.6],
        &design(&ga, &[0.0], &[1.0], &[0.0]),
        0.01,
        7,
        true,
    )
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_fit_writes_its_parameters_metrics_comparison_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let model = builtin("inertial-hb").unwrap();
    let cases = design(
        &[1.0, 10.0, 100.0],
        &[0.0, 0.01, 0.03, 0.06],
        &[0.5, 1.0],
        &[0.0],
    );
    let data = csv(
        &model,
        &[0.4, 1.3, 1.5, 0.6, 0.2, 0.65],
        &cases,
        0.01,
        11,
        true,
    );
    std::fs::write(dir.path().join("hb.csv"), &data).unwrap();
    let out = settle(
        &[
            "fit",
            "--data",
            "hb.csv",
            "--model",
            "inertial-hb",
            "--compare",
            "--out",
            "fitting/hb",
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fitting = dir.path().join("fitting");
    let report = json(&fitting.join("hb.json"));
    assert_eq!(report["model"]["name"], "inertial-hb");
    assert_eq!(report["dataset"]["rows_in_file"], 24);
    assert_eq!(report["dataset"]["data_points"], 18);
    assert_eq!(report["dataset"]["arrest_constraints"], 6);
    let digest: String = {
        use sha2::{Digest, Sha256};
        Sha256::digest(data.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    };
    assert_eq!(report["dataset"]["sha256"], digest.as_str());
    let parameters = report["parameters"].as_array().unwrap();
    assert_eq!(parameters.len(), 6);
    for p in parameters {
        let [lo, hi] = [
            p["ci95"][0].as_f64().unwrap(),
            p["ci95"][1].as_f64().unwrap(),
        ];
        let value = p["value"].as_f64().unwrap();
        assert!(lo < value && value < hi && p["standard_error"].as_f64().unwrap() > 0.0);
    }
    let correlation = report["correlation_matrix"].as_array().unwrap();
    assert_eq!(correlation.len(), 6);
    assert!((correlation[2][2].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // Rows report σ = 1 % of U, so s ≈ 1.
    let s = report["residual_deviation"].as_f64().unwrap();
    assert!((0.5..1.6).contains(&s), "s = {s}");
    let names: Vec<&str> = report["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "schiller-naumann",
            "clift-grace-weber",
            "darby-ansley-smith",
            "atapattu",
            "beris"
        ]
    );
    // The Newtonian curves are scored on the 3 Newtonian rows (Y = 0, n = 1) only.
    assert_eq!(report["comparison"][0]["rows"], 3);
    assert!(report["cross_validation"]["metrics"]["rmse_log10"]
        .as_f64()
        .is_some());
    let text = std::fs::read_to_string(fitting.join("hb.md")).unwrap();
    assert!(text.contains("| **inertial-hb** (fitted) |") && text.contains("| beris |"));
    for name in ["hb_parity", "hb_drag"] {
        let svg = std::fs::read_to_string(fitting.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("C_d"), "{name}.svg");
        let png = std::fs::read(fitting.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&fitting)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn a_formula_spec_fits_like_the_built_in_law_it_spells_out() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("n.csv"), newtonian_csv(16)).unwrap();
    std::fs::write(
        dir.path().join("sn.toml"),
        "name = \"sn-free\"\nformula = \"24/re*(1 + a*re^b)\"\nrows = \"newtonian-spheres\"\n\n[[parameters]]\nname = \"a\"\ninitial = 0.15\nlower = 0.0\nupper = 10.0\n\n[[parameters]]\nname = \"b\"\ninitial = 0.687\nlower = 0.1\nupper = 1.5\n",
    )
    .unwrap();
    for (model, out) in [("newtonian", "builtin"), ("sn.toml", "spec")] {
        let run = settle(
            &[
                "fit",
                "--data",
                "n.csv",
                "--model",
                model,
                "--out",
                out,
                "--no-plots",
            ],
            dir.path(),
        );
        assert_eq!(
            run.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let (builtin, spec) = (
        json(&dir.path().join("builtin.json")),
        json(&dir.path().join("spec.json")),
    );
    for j in 0..2 {
        let a = builtin["parameters"][j]["value"].as_f64().unwrap();
        let b = spec["parameters"][j]["value"].as_f64().unwrap();
        assert!(
            (a - b).abs() < 1e-7 * a.abs(),
            "parameter {j}: {a} against {b}"
        );
    }
    assert_eq!(spec["model"]["formula"], "Cd = 24/re*(1 + a*re^b)");
}

/// Runs `settle fit` on `data` with `model` and asserts exit 2 and `expected` in stderr.
fn rejected(data: &str, model: &str, extra: &[&str], expected: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("d.csv"), data).unwrap();
    std::fs::write(
        dir.path().join("bad.toml"),
        "name = \"bad\"\nformula = \"24/re*(1 + a*rey)\"\n[[parameters]]\nname = \"a\"\ninitial = 0.1\n",
    )
    .unwrap();
    let mut args = vec!["fit", "--data", "d.csv", "--model", model, "--no-plots"];
    args.extend(extra);
    let out = settle(&args, dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{expected}: {stderr}");
    assert!(
        stderr.contains(expected),
        "expected `{expected}` in: {stderr}"
    );
    assert!(
        !dir.path().join("fitting").exists(),
        "{expected}: wrote output"
    );
}

#[test]
fn degenerate_input_exits_2_and_says_why() {
    rejected(
        &newtonian_csv(2),
        "newtonian",
        &[],
        "2 rows that moved for 2 parameters: need more rows than parameters",
    );
    let data = newtonian_csv(5);
    let drag = data
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "drag")
        .unwrap();
    let without_drag: String = data
        .lines()
        .map(|l| {
            let mut fields: Vec<&str> = l.split(',').collect();
            fields.remove(drag);
            fields.join(",") + "\n"
        })
        .collect();
    assert!(!without_drag.lines().next().unwrap().contains(",drag,"));
    rejected(&without_drag, "newtonian", &[], "no column `drag`");
    let arrested = newtonian_csv(5).replace(",steady,", ",arrested,");
    rejected(&arrested, "newtonian", &[], "all 5 rows are arrested");
    let mut lines: Vec<String> = newtonian_csv(5).lines().map(String::from).collect();
    lines[3] = lines[3].replacen(",1000,", ",NaN,", 1);
    rejected(
        &lines.join("\n"),
        "newtonian",
        &[],
        "line 4, column `fluid_density`: \"NaN\" must be a finite number",
    );
    rejected(
        &newtonian_csv(5),
        "newtonian-ish",
        &[],
        "--model must be one of newtonian",
    );
    rejected(
        &newtonian_csv(5),
        "bad.toml",
        &[],
        "`formula` must use only the groups (re, re_pl, re_star, bi, n, y, phi) and the parameters (a); \"rey\" is neither",
    );
    rejected(
        &newtonian_csv(5),
        "newtonian",
        &["--filter", "re~3"],
        "--filter \"re~3\"",
    );
    rejected(
        &newtonian_csv(5),
        "newtonian",
        &["--group-by", "fluid"],
        "no column `fluid`",
    );
}
