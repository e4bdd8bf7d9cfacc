//! A user's own first matrix, end to end (issue 27): the page speaks the
//! units the header wrote, and a sweep without `# chart:` gets a figure.

use crate::common::{casebook, code, stderr, write};
use std::path::Path;

fn read(dir: &Path, rel: &str) -> String {
    std::fs::read_to_string(dir.join(rel))
        .unwrap()
        .replace("&#x2f;", "/")
}

/// The issue's drogue: a header in ft, lbf/ft², lb, lbf/ft and ft², a sweep
/// of t_f at one altitude.
const DROGUE: &str = "case,solver,altitude [ft],q [lbf/ft^2],m1 [lb],m2 [lb],k [lbf/ft],CdS [ft^2],t_f [s],n [-]\n\
    d,parachute.two_body,20000,60,5,800,4000,10,lin:0.4:1.2:5,2\n";

#[test]
fn a_us_header_gets_us_pages_and_results_stay_si() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "drogue.csv", DROGUE);
    let o = casebook(t.path(), &["drogue.csv", "-o", "auto"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = read(t.path(), "auto/drogue/index.html");
    // Inputs in the header's unit: 800 lb, not 362.87 kg; 20 000 ft, not 6096 m.
    assert!(!page.contains("362.87"), "no mass in kg on the page");
    assert!(!page.contains("6096"), "no altitude in m on the page");
    assert!(page.contains(">lb<"), "m2's unit as the header wrote it");
    assert!(page.contains("lbf/ft²"), "q's unit as the header wrote it");
    // Outputs in US customary units, and the page says why.
    assert!(page.contains(">lbf<"), "F_max in lbf");
    assert!(page.contains("since every unit the header writes is US customary"));
    // The manifest records the option and the matrix's choice.
    let manifest: serde_json::Value =
        serde_json::from_str(&read(t.path(), "auto/manifest.json")).unwrap();
    assert_eq!(manifest["options"]["units"], "auto");
    assert_eq!(manifest["matrices"][0]["units"], "us");
    // An explicit --units si wins over the header, for inputs too.
    let o = casebook(t.path(), &["drogue.csv", "-o", "si", "--units", "si"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let si = read(t.path(), "si/drogue/index.html");
    assert!(si.contains("6096"), "altitude in m under --units si");
    assert!(si.contains("(<span class=\"mono\">--units si</span>)"));
    let manifest: serde_json::Value =
        serde_json::from_str(&read(t.path(), "si/manifest.json")).unwrap();
    assert_eq!(manifest["matrices"][0]["units"], "si");
    // results.csv and its schema are the same bytes whatever the units.
    for f in ["drogue/results.csv", "drogue/results.schema.json"] {
        assert_eq!(
            read(t.path(), &format!("auto/{f}")),
            read(t.path(), &format!("si/{f}")),
            "{f}"
        );
    }
    // A header that mixes in one metric unit keeps SI outputs.
    write(
        t.path(),
        "mixed.csv",
        &DROGUE
            .replace("k [lbf/ft]", "k [N/m]")
            .replace(",4000,", ",58000,"),
    );
    let o = casebook(t.path(), &["mixed.csv", "-o", "mixed"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let manifest: serde_json::Value =
        serde_json::from_str(&read(t.path(), "mixed/manifest.json")).unwrap();
    assert_eq!(manifest["matrices"][0]["units"], "si");
    assert!(read(t.path(), "mixed/mixed/index.html").contains("outputs in SI"));
}

#[test]
fn a_sweep_without_a_chart_gets_an_automatic_figure() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "drogue.csv", DROGUE);
    let o = casebook(t.path(), &["drogue.csv", "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = read(t.path(), "r/drogue/index.html");
    assert!(page.contains("Automatic figure"), "labelled automatic");
    assert!(
        page.contains("x=t_f"),
        "drawn against the swept input: {page}"
    );
    let svg = read(t.path(), "r/drogue/chart-1.svg");
    assert!(
        svg.contains("t_f") || svg.contains("t<tspan"),
        "x axis titled"
    );
    // The index card shows it as the thumbnail instead of "no figure".
    let index = read(t.path(), "r/index.html");
    assert!(index.contains("src=\"drogue/chart-1.svg\""), "{index}");
    // The figure's data is the outputs against t_f, in the page's units.
    let data: serde_json::Value =
        serde_json::from_str(&read(t.path(), "r/drogue/chart-1.json")).unwrap();
    let points = data["curves"][0]["points"].as_array().unwrap();
    assert_eq!(points.len(), 5, "one point per case");
    let x: Vec<f64> = points.iter().map(|p| p[0].as_f64().unwrap()).collect();
    assert_eq!(x, [0.4, 0.6, 0.8, 1.0, 1.2]);

    // One curve per value of another swept input that is not numeric.
    write(
        t.path(),
        "methods.csv",
        "case,solver,method,alpha [deg]\n\
         a,heating.glide,eckert;spalding_chi,lin:10:50:3\n",
    );
    let o = casebook(t.path(), &["methods.csv", "-o", "m"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let data: serde_json::Value =
        serde_json::from_str(&read(t.path(), "m/methods/chart-1.json")).unwrap();
    let curves = data["curves"].as_array().unwrap();
    assert!(curves.len() >= 2, "{data}");
    assert!(
        curves[0]["label"].as_str().unwrap().contains("eckert"),
        "{data}"
    );
}

#[test]
fn two_swept_numeric_inputs_get_the_line_that_would_draw_them() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "two.csv", &DROGUE.replace(",2\n", ",1;2\n"));
    let o = casebook(t.path(), &["two.csv", "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = read(t.path(), "r/two/index.html");
    assert!(!page.contains("Automatic figure"));
    assert!(!t.path().join("r/two/chart-1.svg").exists());
    assert!(
        page.contains("sweep 2 numeric inputs (<span class=\"mono\">t_f</span>, <span class=\"mono\">n</span>)"),
        "{page}"
    );
    assert!(
        page.contains("x=t_f | y=") && page.contains("by=n"),
        "{page}"
    );
    // The suggested line, pasted into the matrix, draws the figure.
    let line = page
        .split("<code>")
        .nth(1)
        .and_then(|s| s.split("</code>").next())
        .unwrap()
        .replace("&#x2f;", "/");
    write(
        t.path(),
        "two.csv",
        &format!("{line}\n{}", DROGUE.replace(",2\n", ",1;2\n")),
    );
    let o = casebook(t.path(), &["two.csv", "-o", "s", "--strict"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(t.path().join("s/two/chart-1.svg").exists());
    // A single case sweeps nothing: no figure, no note.
    write(t.path(), "one.csv", &DROGUE.replace("lin:0.4:1.2:5", "0.6"));
    let o = casebook(t.path(), &["one.csv", "-o", "o"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = read(t.path(), "o/one/index.html");
    assert!(!page.contains("Automatic figure") && !page.contains("automatic-figure"));
}
