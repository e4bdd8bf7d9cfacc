//! The default report in a real browser: every page rendered by headless
//! Chromium at 1400 px and 420 px, printed to A4 PDF, and measured.
//!
//! Report pages carry no script, so the measuring is done by a harness page
//! this test writes next to them: it loads each page (and each chart SVG) in
//! an iframe of the wanted width, measures the rendered boxes and writes the
//! results into its own DOM, which `chromium --dump-dom` prints. Asserted:
//! no page-level horizontal overflow at 420 px, every image loads, no figure
//! error, every matrix page prints to at most [`MAX_PRINT_PAGES`] A4 pages;
//! and for every chart: ≥ 4 labelled y ticks and ≥ 3 x ticks (a categorical
//! y axis — tornado and Sobol bars — is exempt from the y count), no two
//! text boxes overlapping, no text under 12 px at the chart's own size, no
//! round-off noise as a label, and no data under the legend: the SVG layer
//! tags the plot frame (`plot-area`), the legend box (`legend`) and every
//! bar, curve and reference line (`data`); bars are tested box against box,
//! lines by points every 1.5 px along their drawn length (inside the plot
//! area, where the clip path lets them show). Screenshots (and the PDFs) go
//! to `target/browser-screenshots/` for CI to publish.
//!
//! Without Chromium the test says so loudly and is skipped, except under CI
//! (`CI` set), where it fails: it must never pass silently.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The report contract: a matrix page prints to at most this many A4 pages.
const MAX_PRINT_PAGES: usize = 8;
const WIDTHS: [u32; 2] = [1400, 420];
const PHONE: u32 = 420;
const MIN_Y_TICKS: usize = 4;
const MIN_X_TICKS: usize = 3;
const MIN_TEXT_PX: f64 = 12.0;
const INSTALL: &str = "apt-get install -y chromium";

fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM").map(PathBuf::from) {
        return p.is_file().then_some(p);
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
}

struct Chromium {
    exe: PathBuf,
    scratch: PathBuf,
}

impl Chromium {
    /// One headless Chromium run with a fresh profile; returns stdout.
    fn run(&self, args: &[String], url: &str) -> String {
        let profile = tempfile::tempdir_in(&self.scratch).expect("profile folder");
        let out = Command::new(&self.exe)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--no-first-run",
                "--hide-scrollbars",
                "--allow-file-access-from-files",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .args(args)
            .arg(url)
            .output()
            .expect("chromium starts");
        assert!(
            out.status.success(),
            "chromium {args:?} {url} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }
}

fn url(p: &Path) -> String {
    format!("file://{}", p.display())
}

/// Pages of the report: `index.html`, then `<matrix>/index.html` sorted.
fn pages(report: &Path) -> Vec<String> {
    let mut pages: Vec<String> = std::fs::read_dir(report)
        .unwrap()
        .flatten()
        .filter(|e| e.path().join("index.html").is_file())
        .map(|e| format!("{}/index.html", e.file_name().to_string_lossy()))
        .collect();
    pages.sort();
    pages.insert(0, "index.html".into());
    pages
}

/// The measuring harness (JavaScript lives here only, never in the report).
fn harness(pages: &[String], width: u32) -> String {
    let list = pages
        .iter()
        .map(|p| format!("\"{p}\""))
        .collect::<Vec<_>>()
        .join(",");
    format!(
        r#"<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<pre id="out">pending</pre>
<script>
const PAGES = [{list}];
const WIDTH = {width};
function load(src, w, h) {{
  return new Promise(resolve => {{
    const f = document.createElement('iframe');
    f.style.width = w + 'px'; f.style.height = h + 'px'; f.style.border = '0';
    f.onload = () => resolve(f);
    f.src = src; document.body.appendChild(f);
  }});
}}
function settle(doc) {{
  return Promise.all([...doc.images].map(i => i.complete ? null :
    new Promise(r => {{ i.onload = r; i.onerror = r; }})));
}}
async function chart(src) {{
  const f = await load(src, 2000, 2000);
  const svg = f.contentDocument.documentElement;
  const w = parseFloat(svg.getAttribute('width')) || 800;
  const h = parseFloat(svg.getAttribute('height')) || 500;
  f.style.width = w + 'px'; f.style.height = h + 'px';
  const texts = [...f.contentDocument.querySelectorAll('text')].map(t => {{
    const r = t.getBoundingClientRect();
    const ctm = t.getScreenCTM();
    const scale = ctm ? Math.hypot(ctm.a, ctm.b) : 1;
    const base = parseFloat(getComputedStyle(t).fontSize);
    let size = base * scale, text = '';
    const spans = [...t.querySelectorAll('tspan')];
    if (spans.length === 0) text = t.textContent;
    for (const sp of spans) {{
      const fs = parseFloat(getComputedStyle(sp).fontSize);
      if (sp.textContent.trim() !== '') size = Math.min(size, fs * scale);
      const dy = parseFloat(sp.getAttribute('dy') || '0');
      // A smaller span raised or lowered is a super- or subscript.
      const mark = fs < base && dy < 0 ? '^' : fs < base && dy > 0 ? '_' : '';
      text += mark + sp.textContent;
    }}
    return {{ text: text, cls: t.getAttribute('class') || '',
      left: r.left, right: r.right, top: r.top, bottom: r.bottom, size: size }};
  }}).filter(t => t.text.trim() !== '');
  const legend = legendHits(f.contentDocument);
  const areas = [...f.contentDocument.querySelectorAll('.plot-area')].map(a => {{
    const r = a.getBoundingClientRect();
    return {{ left: r.left, right: r.right, top: r.top, bottom: r.bottom }};
  }});
  f.remove();
  return {{ src: src, width: w, height: h, texts: texts, legend: legend, areas: areas }};
}}
// The data drawn under the legend box: null when the chart has no legend.
function legendHits(doc) {{
  const box = doc.querySelector('.legend'), frames = [...doc.querySelectorAll('.plot-area')];
  if (!box || frames.length === 0) return null;
  const L = box.getBoundingClientRect(), Ps = frames.map(f => f.getBoundingClientRect());
  // Strictly inside the legend, by half a pixel (a stroke along its edge is not over it).
  const inL = (x, y) => x > L.left + 0.5 && x < L.right - 0.5 && y > L.top + 0.5 && y < L.bottom - 0.5;
  // Inside a plot area (a stacked figure has two), where the clip path lets data show.
  const inP = (x, y) => Ps.some(P => x >= P.left && x <= P.right && y >= P.top && y <= P.bottom);
  const hits = [];
  let tested = 0;
  for (const el of doc.querySelectorAll('.data')) {{
    tested++;
    if (el.tagName === 'rect') {{
      const r = el.getBoundingClientRect();
      const w = Math.min(r.right, L.right) - Math.max(r.left, L.left);
      const h = Math.min(r.bottom, L.bottom) - Math.max(r.top, L.top);
      if (w > 1 && h > 1) hits.push('bar at x ' + Math.round(r.left) + '–' + Math.round(r.right));
      continue;
    }}
    if (!el.getTotalLength) continue;
    const len = el.getTotalLength(), ctm = el.getScreenCTM();
    for (let s = 0; s <= len; s += 1.5) {{
      const p = new DOMPoint(el.getPointAtLength(s).x, el.getPointAtLength(s).y).matrixTransform(ctm);
      if (inP(p.x, p.y) && inL(p.x, p.y)) {{
        hits.push(el.tagName + ' through (' + Math.round(p.x) + ', ' + Math.round(p.y) + ')');
        break;
      }}
    }}
  }}
  return {{ tested: tested, hits: hits }};
}}
async function page(p) {{
  const f = await load(p, WIDTH, 900);
  const d = f.contentDocument;
  await settle(d);
  const e = d.documentElement;
  const broken = [...d.images].filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'));
  const errors = [...d.querySelectorAll('.figure-errors')].map(x => x.textContent.trim());
  const base = p.replace(/[^/]*$/, '');
  const charts = [...new Set([...d.querySelectorAll('figure img')].map(i => base + i.getAttribute('src')))];
  // Drawn size against the image's own: an <img> height attribute that
  // disagrees with its SVG must not stretch it.
  // (The content box: a thumbnail's border is not part of its picture.)
  const shapes = [...d.images].filter(i => i.naturalWidth > 0).map(i => {{
    const r = i.getBoundingClientRect(), cs = getComputedStyle(i);
    const px = (...k) => k.reduce((a, n) => a + parseFloat(cs[n]), 0);
    return {{ src: i.getAttribute('src'),
      w: r.width - px('borderLeftWidth', 'borderRightWidth', 'paddingLeft', 'paddingRight'),
      h: r.height - px('borderTopWidth', 'borderBottomWidth', 'paddingTop', 'paddingBottom'),
      nw: i.naturalWidth, nh: i.naturalHeight }};
  }});
  const r = {{ page: p, scrollWidth: e.scrollWidth, clientWidth: e.clientWidth, height: e.scrollHeight,
    broken: broken, errors: errors, shapes: shapes, charts: [] }};
  f.remove();
  if (WIDTH === 1400) for (const c of charts) r.charts.push(await chart(c));
  return r;
}}
(async () => {{
  const out = [];
  for (const p of PAGES) out.push(await page(p));
  document.getElementById('out').textContent = '@@' + 'BEGIN' + JSON.stringify(out) + '@@' + 'END';
}})();
</script></body></html>"#
    )
}

/// What the harness measured, parsed from the dumped DOM.
fn measurements(dom: &str) -> serde_json::Value {
    let begin = dom
        .find("@@BEGIN")
        .expect("the harness finished (no result in the DOM)")
        + 7;
    let end = dom[begin..].find("@@END").expect("result end marker") + begin;
    let json = dom[begin..end]
        .replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"");
    serde_json::from_str(&json).expect("harness JSON")
}

/// `1.5×10⁻⁷`, `−0.25`, `10⁵` as a number (None for words).
fn label_value(text: &str) -> Option<f64> {
    let sup = |c: char| match c {
        '⁰' => Some('0'),
        '¹' => Some('1'),
        '²' => Some('2'),
        '³' => Some('3'),
        '⁴' => Some('4'),
        '⁵' => Some('5'),
        '⁶' => Some('6'),
        '⁷' => Some('7'),
        '⁸' => Some('8'),
        '⁹' => Some('9'),
        '⁻' => Some('-'),
        _ => None,
    };
    let t = text.trim().replace('\u{2212}', "-");
    let (mantissa, exp) = match t.split_once("×10").or_else(|| t.split_once("x10")) {
        Some((m, e)) => (m.to_string(), Some(e.to_string())),
        None if t.starts_with("10")
            && t[2..]
                .chars()
                .next()
                .is_some_and(|c| c == '^' || sup(c).is_some()) =>
        {
            ("1".to_string(), Some(t[2..].to_string()))
        }
        None => (t.clone(), None),
    };
    let exp: i32 = match exp {
        Some(e) => e
            .trim_start_matches('^')
            .chars()
            .map(|c| sup(c).unwrap_or(c))
            .collect::<String>()
            .parse()
            .ok()?,
        None => 0,
    };
    let m: f64 = mantissa.trim().parse().ok()?;
    Some(m * 10f64.powi(exp))
}

/// A label that shows floating-point residue instead of a number: a value
/// below 1e-10 in magnitude (none of the report's axes has data that small;
/// `f64` cancellation leaves residues of order 1e-16 of the operands).
fn is_noise(text: &str) -> bool {
    let t = text.replace('\u{2212}', "-");
    let v = label_value(&t).or_else(|| {
        // `5.6e-17` is not the page's own format but is what noise looks like.
        t.trim().parse::<f64>().ok()
    });
    v.is_some_and(|v| v != 0.0 && v.abs() < 1e-10)
}

#[derive(Debug, Clone)]
struct Text {
    text: String,
    class: String,
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    size: f64,
}

fn texts(chart: &serde_json::Value) -> Vec<Text> {
    chart["texts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| Text {
            text: t["text"].as_str().unwrap_or("").to_string(),
            class: t["cls"].as_str().unwrap_or("").to_string(),
            left: t["left"].as_f64().unwrap_or(0.0),
            right: t["right"].as_f64().unwrap_or(0.0),
            top: t["top"].as_f64().unwrap_or(0.0),
            bottom: t["bottom"].as_f64().unwrap_or(0.0),
            size: t["size"].as_f64().unwrap_or(0.0),
        })
        .collect()
}

/// Largest set of numeric labels sharing one coordinate (within 1.5 px).
fn aligned(labels: &[&Text], key: impl Fn(&Text) -> f64) -> usize {
    labels
        .iter()
        .map(|a| {
            labels
                .iter()
                .filter(|b| (key(a) - key(b)).abs() <= 1.5)
                .count()
        })
        .max()
        .unwrap_or(0)
}

/// (x ticks, y ticks) of a chart: by class (`tick-x`, `tick-y`) when the
/// SVG marks them, else by geometry — x tick labels share a baseline, y tick
/// labels a right edge.
fn tick_counts(ts: &[Text]) -> (usize, usize) {
    let by_class = |c: &str| {
        ts.iter()
            .filter(|t| t.class.split(' ').any(|x| x == c))
            .count()
    };
    if ts.iter().any(|t| t.class.contains("tick-")) {
        return (by_class("tick-x"), by_class("tick-y"));
    }
    let numeric: Vec<&Text> = ts
        .iter()
        .filter(|t| label_value(&t.text).is_some())
        .collect();
    (
        aligned(&numeric, |t| t.bottom),
        aligned(&numeric, |t| t.right),
    )
}

/// A plot area's box (`plot-area`) as drawn.
#[derive(Debug, Clone, Copy)]
struct Area {
    left: f64,
    top: f64,
    bottom: f64,
}

fn areas(chart: &serde_json::Value) -> Vec<Area> {
    chart["areas"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|r| Area {
                    left: r["left"].as_f64().unwrap_or(0.0),
                    top: r["top"].as_f64().unwrap_or(0.0),
                    bottom: r["bottom"].as_f64().unwrap_or(0.0),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Labelled y ticks of each plot area: numeric labels left of it whose
/// middle lies within its height (give or take 4 px, for a tick on its
/// edge), sharing a right edge. A stacked figure has two plot areas whose
/// labels share one right edge: counted together, a panel of 2 ticks under
/// a chart of 5 would pass.
fn y_ticks_per_area(ts: &[Text], areas: &[Area]) -> Vec<usize> {
    areas
        .iter()
        .map(|a| {
            let labels: Vec<&Text> = ts
                .iter()
                .filter(|t| {
                    let middle = (t.top + t.bottom) / 2.0;
                    label_value(&t.text).is_some()
                        && t.right <= a.left + 1.0
                        && middle >= a.top - 4.0
                        && middle <= a.bottom + 4.0
                })
                .collect();
            aligned(&labels, |t| t.right)
        })
        .collect()
}

fn overlap(a: &Text, b: &Text) -> f64 {
    let w = a.right.min(b.right) - a.left.max(b.left);
    let h = a.bottom.min(b.bottom) - a.top.max(b.top);
    if w > 0.0 && h > 0.0 { w * h } else { 0.0 }
}

/// Every problem of one chart.
fn chart_problems(chart: &serde_json::Value) -> Vec<String> {
    let src = chart["src"].as_str().unwrap_or("?");
    let ts = texts(chart);
    let mut out = Vec::new();
    let (x, y) = tick_counts(&ts);
    // A tornado or Sobol chart's y axis is categorical: one label per
    // dispersed input (as many as there are inputs), so only its numeric x
    // axis is counted.
    let categorical_y = is_categorical(src);
    let plots = areas(chart);
    let by_class = ts.iter().any(|t| t.class.contains("tick-"));
    let per_area = if plots.is_empty() || by_class {
        vec![y]
    } else {
        y_ticks_per_area(&ts, &plots)
    };
    for (k, y) in per_area.into_iter().enumerate() {
        if y < MIN_Y_TICKS && !categorical_y {
            let which = if plots.len() > 1 {
                format!(" in plot area {}", k + 1)
            } else {
                String::new()
            };
            out.push(format!(
                "{src}: {y} labelled y ticks{which} (want ≥ {MIN_Y_TICKS})"
            ));
        }
    }
    if x < MIN_X_TICKS {
        out.push(format!(
            "{src}: {x} labelled x ticks (want ≥ {MIN_X_TICKS})"
        ));
    }
    let small: Vec<&Text> = ts.iter().filter(|t| t.size + 1e-6 < MIN_TEXT_PX).collect();
    if let Some(t) = small.iter().min_by(|a, b| a.size.total_cmp(&b.size)) {
        out.push(format!(
            "{src}: {} texts under {MIN_TEXT_PX} px, e.g. `{}` at {:.1} px",
            small.len(),
            t.text.trim(),
            t.size
        ));
    }
    for t in ts.iter().filter(|t| is_noise(&t.text)) {
        out.push(format!(
            "{src}: round-off noise as a label: `{}`",
            t.text.trim()
        ));
    }
    let mut overlaps = Vec::new();
    for (i, a) in ts.iter().enumerate() {
        for b in &ts[i + 1..] {
            // Boxes that merely touch (shared edges, anti-aliasing) are not
            // overlaps: require a square pixel of common area.
            if overlap(a, b) > 1.0 {
                overlaps.push(format!("`{}` and `{}`", a.text.trim(), b.text.trim()));
            }
        }
    }
    if !overlaps.is_empty() {
        out.push(format!(
            "{src}: {} overlapping text pairs: {}",
            overlaps.len(),
            overlaps
                .iter()
                .take(4)
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    out
}

/// Charts whose y axis lists the dispersed inputs rather than numbers.
fn is_categorical(src: &str) -> bool {
    src.ends_with("-tornado.svg") || src.ends_with("-sobol.svg")
}

/// Data under the legend (none when the chart has no legend).
fn legend_problems(chart: &serde_json::Value) -> Vec<String> {
    let src = chart["src"].as_str().unwrap_or("?");
    let hits = chart["legend"]["hits"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    if hits.is_empty() {
        return Vec::new();
    }
    let list: Vec<&str> = hits.iter().take(3).filter_map(|h| h.as_str()).collect();
    vec![format!(
        "{src}: the legend covers data ({} elements: {})",
        hits.len(),
        list.join(", ")
    )]
}

fn pdf_pages(pdf: &[u8]) -> usize {
    let needle = b"/Type /Page";
    pdf.windows(needle.len() + 1)
        .filter(|w| &w[..needle.len()] == needle && w[needle.len()] != b's')
        .count()
}

/// Chromium, or None (said loudly) when it is absent; under CI its absence
/// fails the test: it must never pass silently.
fn chromium_or_skip(scratch: &Path) -> Option<Chromium> {
    let Some(exe) = find_chromium() else {
        let msg = format!(
            "\n\n*** tests/it/browser.rs SKIPPED: Chromium not found (install it: `{INSTALL}`, or set CHROMIUM=/path/to/chromium) ***\n"
        );
        if std::env::var_os("CI").is_some() {
            panic!("{msg}(CI is set: the browser test must run)");
        }
        eprintln!("{msg}");
        return None;
    };
    Some(Chromium {
        exe,
        scratch: scratch.to_path_buf(),
    })
}

/// What the harness found on the pages of one folder, at every width.
#[derive(Default)]
struct Checked {
    problems: Vec<String>,
    /// Page heights by (page, width), for the screenshots.
    heights: BTreeMap<(String, u32), u64>,
    charts: usize,
    legends: usize,
    /// Plot areas of the charts measured.
    plot_areas: usize,
    /// Each chart measured: its path from the folder and its own size, px.
    chart_sizes: Vec<(String, f64, f64)>,
}

/// Load `pages` of `folder` in the harness at each of [`WIDTHS`] and collect
/// every problem: sideways scrolling on a phone, images that do not load or
/// are drawn out of their shape, figure errors, and each chart's
/// [`chart_problems`] and [`legend_problems`].
fn check_pages(chromium: &Chromium, folder: &Path, pages: &[String]) -> Checked {
    let mut c = Checked::default();
    for width in WIDTHS {
        let h = folder.join(format!("harness-{width}.html"));
        std::fs::write(&h, harness(pages, width)).unwrap();
        let dom = chromium.run(
            &[
                "--virtual-time-budget=120000".into(),
                "--window-size=1600,1000".into(),
                "--dump-dom".into(),
            ],
            &url(&h),
        );
        std::fs::remove_file(&h).unwrap();
        let m = measurements(&dom);
        for p in m.as_array().unwrap() {
            let page = p["page"].as_str().unwrap().to_string();
            let (sw, cw) = (
                p["scrollWidth"].as_f64().unwrap(),
                p["clientWidth"].as_f64().unwrap(),
            );
            if width == PHONE && sw > cw {
                c.problems.push(format!(
                    "{page} at {width} px: the page scrolls sideways ({sw} px wide in {cw} px)"
                ));
            }
            for b in p["broken"].as_array().unwrap() {
                c.problems.push(format!("{page}: image {b} does not load"));
            }
            for i in p["shapes"].as_array().unwrap() {
                let f = |k: &str| i[k].as_f64().unwrap_or(0.0);
                let (drawn, own) = (f("h") / f("w"), f("nh") / f("nw"));
                if (drawn - own).abs() > 0.01 * own {
                    c.problems.push(format!(
                        "{page} at {width} px: image {} drawn {:.0}×{:.0} px, its own shape is {}×{}",
                        i["src"], f("w"), f("h"), f("nw"), f("nh")
                    ));
                }
            }
            for e in p["errors"].as_array().unwrap() {
                c.problems.push(format!(
                    "{page}: figure error: {}",
                    e.as_str().unwrap_or("")
                ));
            }
            for chart in p["charts"].as_array().unwrap() {
                c.charts += 1;
                c.plot_areas += areas(chart).len();
                let size = |k: &str| chart[k].as_f64().unwrap_or(0.0);
                c.chart_sizes.push((
                    chart["src"].as_str().unwrap_or("").to_string(),
                    size("width"),
                    size("height"),
                ));
                c.problems.extend(chart_problems(chart));
                c.problems.extend(legend_problems(chart));
                if chart["legend"]["tested"].as_u64().unwrap_or(0) > 0 {
                    c.legends += 1;
                }
            }
            c.heights
                .insert((page, width), p["height"].as_f64().unwrap_or(2000.0) as u64);
        }
    }
    c
}

/// A screenshot of `page` at `width`, as tall as the page.
fn screenshot(chromium: &Chromium, page: &Path, width: u32, height: u64, png: &Path) {
    chromium.run(
        &[
            format!("--window-size={width},{}", height.clamp(600, 16000)),
            format!("--screenshot={}", png.display()),
        ],
        &url(page),
    );
    assert!(png.is_file(), "no screenshot {}", png.display());
}

#[test]
fn default_report_in_chromium() {
    let tmp = tempfile::tempdir().unwrap();
    let Some(chromium) = chromium_or_skip(tmp.path()) else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let job = common::default_job();
    assert_eq!(
        common::code(&job.output),
        0,
        "{}",
        common::stderr(&job.output)
    );
    let report = job.reports();
    let shots = root.join("target/browser-screenshots");
    // This test's own files only: the diff test writes into diff/ meanwhile.
    std::fs::create_dir_all(&shots).unwrap();
    for e in std::fs::read_dir(&shots).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::remove_file(e.path()).unwrap();
        }
    }
    let pages = pages(&report);
    let Checked {
        mut problems,
        heights,
        charts: charts_checked,
        legends: legends_checked,
        ..
    } = check_pages(&chromium, &report, &pages);
    assert!(charts_checked > 0, "no chart was measured");
    // The legend check must have had legends and data to test.
    assert!(legends_checked > 0, "no chart legend was measured");
    // Screenshots and prints: two Chromium processes at a time.
    let shoot = |page: &String| -> Option<String> {
        let stem = page
            .trim_end_matches("/index.html")
            .trim_end_matches(".html");
        for width in WIDTHS {
            let h = heights.get(&(page.clone(), width)).copied().unwrap_or(2000);
            let png = shots.join(format!("{stem}-{width}.png"));
            screenshot(&chromium, &report.join(page), width, h, &png);
        }
        let pdf = shots.join(format!("{stem}.pdf"));
        chromium.run(
            &[
                "--no-pdf-header-footer".into(),
                format!("--print-to-pdf={}", pdf.display()),
            ],
            &url(&report.join(page)),
        );
        let n = pdf_pages(&std::fs::read(&pdf).unwrap());
        assert!(n > 0, "{page}: the PDF has no pages");
        eprintln!("{page}: {n} A4 pages");
        (page != "index.html" && n > MAX_PRINT_PAGES)
            .then(|| format!("{page}: prints to {n} A4 pages (at most {MAX_PRINT_PAGES})"))
    };
    let printed: Vec<Option<String>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|w| {
                let (pages, shoot) = (&pages, &shoot);
                s.spawn(move || {
                    pages
                        .iter()
                        .skip(w)
                        .step_by(2)
                        .map(shoot)
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|h| h.join().expect("a screenshot worker panicked"))
            .collect()
    });
    problems.extend(printed.into_iter().flatten());
    eprintln!(
        "browser: {} pages, {charts_checked} charts measured ({legends_checked} with a legend); screenshots and PDFs in {}",
        pages.len(),
        shots.display()
    );
    assert!(
        problems.is_empty(),
        "{} problems in the rendered report:\n  {}",
        problems.len(),
        problems.join("\n  ")
    );
}

/// The `casebook diff --html` page: two runs of the bundled boom_length
/// matrix, the second with α_s 0.5 → 0.52 for beryllium copper, so both of
/// its charts change and are drawn as an overlay over a difference panel.
/// The report's checks apply, per plot area: the panel too has ≥ 4 labelled
/// y ticks.
#[test]
fn diff_page_in_chromium() {
    let tmp = tempfile::tempdir().unwrap();
    let Some(chromium) = chromium_or_skip(tmp.path()) else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let matrix = std::fs::read_to_string(root.join("inputs/boom_length.csv")).unwrap();
    let changed = matrix.replacen(
        "becu,boom.solar,0.5,0.002,lin:1:40:40,107,17.8e-6,0.5,",
        "becu,boom.solar,0.5,0.002,lin:1:40:40,107,17.8e-6,0.52,",
        1,
    );
    assert_ne!(changed, matrix, "the α_s of becu is no longer where it was");
    for (side, body) in [("old", &matrix), ("new", &changed)] {
        std::fs::create_dir_all(tmp.path().join(side)).unwrap();
        std::fs::write(tmp.path().join(side).join("boom_length.csv"), body).unwrap();
        let report = format!("{side}_report");
        let o = common::casebook(
            tmp.path(),
            &["run", "-o", &report, &format!("{side}/boom_length.csv")],
        );
        assert_eq!(common::code(&o), 0, "{}", common::stderr(&o));
    }
    let o = common::casebook(
        tmp.path(),
        &["diff", "old_report", "new_report", "--html", "diffpage"],
    );
    assert_eq!(common::code(&o), 1, "{}", common::stderr(&o));
    let page = tmp.path().join("diffpage");
    let pages = vec!["index.html".to_string()];
    let c = check_pages(&chromium, &page, &pages);
    // Both charts changed, each drawn with its panel: two plot areas each.
    assert_eq!(c.charts, 2, "charts measured on the diff page");
    assert_eq!(
        c.plot_areas, 4,
        "plot areas: an overlay and a panel per chart"
    );
    assert!(c.legends > 0, "no chart legend was measured");
    let shots = root.join("target/browser-screenshots/diff");
    let _ = std::fs::remove_dir_all(&shots);
    std::fs::create_dir_all(&shots).unwrap();
    for width in WIDTHS {
        let h = c
            .heights
            .get(&(pages[0].clone(), width))
            .copied()
            .unwrap_or(2000);
        let png = shots.join(format!("index-{width}.png"));
        screenshot(&chromium, &page.join(&pages[0]), width, h, &png);
    }
    // The page is long (a row per changed value): each figure on its own too.
    for (src, w, h) in &c.chart_sizes {
        let png = shots.join(src.replace(".svg", ".png"));
        screenshot(&chromium, &page.join(src), *w as u32, h.ceil() as u64, &png);
    }
    eprintln!(
        "browser: diff page, {} charts ({} plot areas) measured; screenshots in {}",
        c.charts,
        c.plot_areas,
        shots.display()
    );
    assert!(
        c.problems.is_empty(),
        "{} problems in the rendered diff page:\n  {}",
        c.problems.len(),
        c.problems.join("\n  ")
    );
}

#[test]
fn label_parsing_and_noise() {
    assert_eq!(label_value("0.25"), Some(0.25));
    assert_eq!(label_value("\u{2212}2"), Some(-2.0));
    assert_eq!(label_value("10⁵"), Some(1e5));
    assert_eq!(label_value("2×10⁻³"), Some(2e-3));
    assert_eq!(label_value("10^\u{2212}5"), Some(1e-5));
    assert_eq!(label_value("3×10^4"), Some(3e4));
    assert_eq!(label_value("t_f/T"), None);
    assert!(is_noise("-5.6e-17"));
    assert!(is_noise("5.55×10⁻¹⁷"));
    assert!(!is_noise("1e-5"));
    assert!(!is_noise("0"));
    assert!(!is_noise("2×10⁻³"));
}

#[test]
fn categorical_charts_and_legend_hits() {
    assert!(is_categorical("m/dispersion-1-F_max-tornado.svg"));
    assert!(is_categorical("m/dispersion-2-T_peak-sobol.svg"));
    assert!(!is_categorical("m/dispersion-1-F_max-convergence-p99.svg"));
    assert!(!is_categorical("m/dispersion-1-F_max-hist.svg"));
    let chart = |hits: serde_json::Value| serde_json::json!({ "src": "c.svg", "legend": { "tested": 3, "hits": hits } });
    assert!(legend_problems(&chart(serde_json::json!([]))).is_empty());
    assert!(legend_problems(&serde_json::json!({ "src": "c.svg", "legend": null })).is_empty());
    let p = legend_problems(&chart(serde_json::json!(["path through (10, 20)"])));
    assert!(
        p[0].contains("legend covers data") && p[0].contains("(10, 20)"),
        "{p:?}"
    );
}

#[test]
fn geometry_finds_ticks_and_overlaps() {
    let t = |text: &str, left: f64, top: f64| Text {
        text: text.into(),
        class: String::new(),
        left,
        right: left + 20.0,
        top,
        bottom: top + 12.0,
        size: 12.0,
    };
    // Three x labels on one baseline, four y labels right-aligned.
    let ts = vec![
        t("0", 100.0, 500.0),
        t("1", 200.0, 500.0),
        t("2", 300.0, 500.0),
        t("0", 50.0, 400.0),
        t("1", 50.0, 300.0),
        t("2", 50.0, 200.0),
        t("3", 50.0, 100.0),
        t("title", 150.0, 10.0),
    ];
    assert_eq!(tick_counts(&ts), (3, 4));
    assert_eq!(overlap(&ts[0], &ts[1]), 0.0);
    assert!(overlap(&t("a", 0.0, 0.0), &t("b", 10.0, 5.0)) > 1.0);
    assert_eq!(
        pdf_pages(b"<< /Type /Pages >> << /Type /Page >> << /Type /Page/"),
        2
    );
}

#[test]
fn ticks_are_counted_per_plot_area() {
    let t = |text: &str, top: f64| Text {
        text: text.into(),
        class: String::new(),
        left: 40.0,
        right: 60.0,
        top,
        bottom: top + 16.0,
        size: 15.0,
    };
    let area = |top: f64, bottom: f64| Area {
        left: 70.0,
        top,
        bottom,
    };
    // A chart of 5 labelled ticks over a panel of 2, one right edge for all.
    let mut ts: Vec<Text> = (0..5).map(|k| t("1", 8.0 + 100.0 * k as f64)).collect();
    ts.push(t("0", 492.0));
    ts.push(t("1", 592.0));
    // The rotated axis title beside them is no tick.
    ts.push(t("new − old [m]", 520.0));
    let areas = [area(16.0, 452.0), area(470.0, 622.0)];
    assert_eq!(y_ticks_per_area(&ts, &areas), [5, 2]);
    // Counted over the whole figure, the panel would pass.
    assert_eq!(tick_counts(&ts).1, 7);
}
