//! The HTML pages of a report, end to end: groups on the index, value names
//! from chart labels, the summary table of a big matrix, figures that cannot
//! be drawn shown as failures.

use crate::common::{casebook, code, stderr, write};

fn page(dir: &std::path::Path, rel: &str) -> String {
    // minijinja escapes `/` in attributes as `&#x2f;` (the same URL).
    std::fs::read_to_string(dir.join("reports").join(rel))
        .unwrap()
        .replace("&#x2f;", "/")
}

#[test]
fn index_groups_and_labels_and_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(
        d,
        "boom.csv",
        "# title: Booms\n# group: Boom erratum\n\
         # chart: Tip deflection | x=L | y=tip_deflection | by=k_wall | label=107:BeCu\n\
         case,solver,D [in],t_wall [in],L [m],k_wall [W/(m K)],cte [1/K],alpha_s [-],eps_o [-],eps_i [-]\n\
         becu,boom.solar,0.5,0.002,lin:1:40:3,107,17.8e-6,0.5,0.3,0.3\n\
         ss304,boom.solar,0.5,0.002,lin:1:40:3,16.2,17.3e-6,0.5,0.3,0.3\n",
    );
    write(
        d,
        "fig2.csv",
        "# title: Fig. 2\n# group: Parachute Note\n# claims: parachute.linear\n\
         case,solver,n [-],tf_T [-]\n\
         fig2,parachute.linear,1;2;3,log:0.02:5:60\n",
    );
    write(
        d,
        "loose.csv",
        "case,solver,n [-],tf_T [-]\none,parachute.linear,2,3\n",
    );
    let o = casebook(d, &["run", "boom.csv", "fig2.csv", "loose.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let index = page(d, "index.html");
    let (boom, para, other) = (
        index.find("<h2>Boom erratum</h2>").expect("group heading"),
        index
            .find("<h2>Parachute Note</h2>")
            .expect("group heading"),
        index
            .find("<h2>Other matrices</h2>")
            .expect("ungrouped matrices last"),
    );
    assert!(
        boom < para && para < other,
        "groups in order of first appearance"
    );
    assert!(
        index.contains("src=\"boom/chart-1.svg\""),
        "thumbnail of the first figure"
    );
    // The chart's label names the value in the table, with the number.
    let boom_page = page(d, "boom/index.html");
    assert!(boom_page.contains("BeCu (107)"), "value label in the table");
    assert!(
        boom_page.contains(">16.2<"),
        "a value without a label as it is"
    );
    assert!(boom_page.contains("id=\"fig-1\"") && boom_page.contains("Figure 1."));
    // 180 cases: a summary per n (the slower sweep), not every row.
    let fig2 = page(d, "fig2/index.html");
    assert!(fig2.contains("Results (summary)"));
    for n in 1..=3 {
        assert!(
            fig2.contains(&format!("n = {n} — 60 cases")),
            "group n = {n}"
        );
    }
    assert_eq!(fig2.matches("<th class=\"rowlabel\">first</th>").count(), 3);
    assert!(!fig2.contains("fig2.1.030"), "middle rows are not listed");
    // Claims about M sit beside the figure of M: none here (no chart), so
    // they are in the claims section of the solver's pages.
    assert!(fig2.contains("id=\"claim-parachute.M_between_1_and_2\""));
    // Small matrix: every row, no summary.
    let loose = page(d, "loose/index.html");
    assert!(!loose.contains("Results (summary)"));
    // The same solver without `# claims:`: no claim on its page.
    assert!(
        !loose.contains("id=\"claim-"),
        "a matrix that does not opt in shows no claim"
    );
}

#[test]
fn numbers_on_pages_have_eight_digits_and_a_real_minus() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(
        d,
        "m.csv",
        "case,solver,n [-],tf_T [-]\na,parachute.linear,2,0.02\n",
    );
    let o = casebook(d, &["run", "m.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let html = page(d, "m/index.html");
    let html = &html[html.find("id=\"tab-2\"").expect("Table 2")..];
    let csv = page(d, "m/results.csv");
    // A 17-digit value in results.csv is at most 8 significant digits on the page.
    let long = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .find(|c| c.len() > 12 && c.parse::<f64>().is_ok())
        .expect("a full-precision number in results.csv");
    assert!(!html.contains(long), "{long} shown at full precision");
    let short = &long[..long.find('.').unwrap() + 8];
    assert!(html.contains(short), "{short}: 8 significant digits");
    assert!(!html.contains(">-"), "ASCII minus in a cell");
}

#[test]
fn a_bad_group_directive_is_a_file_error() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(
        d,
        "m.csv",
        "# group: A\n# group: B\ncase,solver,n [-],tf_T [-]\na,parachute.linear,2,3\n",
    );
    let o = casebook(d, &["check", "m.csv"]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(e.contains("m.csv:2") && e.contains("group"), "{e}");
}

#[test]
fn a_figure_that_cannot_be_drawn_fails_its_matrix_everywhere() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // M_approx is left empty where the Note does not state it (n = 1): the
    // chart has nothing to draw although every case is ok.
    write(
        d,
        "m.csv",
        "# chart: Approximation | x=tf_T | y=M_approx\ncase,solver,n [-],tf_T [-]\na,parachute.linear,1,0.5;3\n",
    );
    let o = casebook(d, &["run", "m.csv"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let index = page(d, "index.html");
    assert!(
        index.contains("card failed"),
        "the index marks the matrix failed"
    );
    assert!(index.contains("1 figure not drawn"));
    assert!(page(d, "m/index.html").contains("Figures not drawn"));
    assert!(page(d, "summary.md").contains("## Figures that could not be drawn"));
    assert!(page(d, "junit.xml").contains("type=\"figure\""));
    // And a matrix whose figures are fine is not failed.
    write(
        d,
        "ok.csv",
        "# chart: M | x=tf_T | y=M\ncase,solver,n [-],tf_T [-]\na,parachute.linear,2,0.5;3\n",
    );
    let o = casebook(d, &["run", "ok.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!page(d, "index.html").contains("card failed"));
    assert!(!page(d, "summary.md").contains("could not be drawn"));
}

#[test]
fn a_sampled_matrix_without_a_chart_shows_its_first_histogram_on_the_index() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let rows = "case,solver,n [-],tf_T [-]\na,parachute.linear,2,normal:3:0.2\n";
    write(
        d,
        "mc.csv",
        &format!("# samples: 40\n# design: M:p99\n{rows}"),
    );
    // With a line chart, the line chart stays the thumbnail.
    write(
        d,
        "mcchart.csv",
        &format!("# samples: 40\n# design: M:p99\n# chart: M | x=tf_T | y=M\n{rows}"),
    );
    write(
        d,
        "plain.csv",
        "case,solver,n [-],tf_T [-]\na,parachute.linear,2,3\n",
    );
    let o = casebook(d, &["run", "mc.csv", "mcchart.csv", "plain.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let index = page(d, "index.html");
    assert!(
        index.contains("src=\"mc/dispersion-1-M-hist.svg\""),
        "the histogram as the thumbnail: {index}"
    );
    assert!(index.contains("src=\"mcchart/chart-1.svg\""));
    assert!(!index.contains("src=\"mcchart/dispersion-"));
    // A matrix with neither keeps its "no figure" card.
    let plain = &index[index.find("plain/index.html").unwrap()..];
    assert!(plain[..plain.find("</a>").unwrap()].contains("no figure"));
}
