//! The Markdown casebook writes (summary.md, `diff --format md`) renders as
//! the text it holds: rendered by a CommonMark parser with GitHub's
//! extensions (pulldown-cmark), it shows no literal HTML entity, no HTML
//! and every claim, check and name exactly as written.

use crate::common::*;
use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// What a reader sees: the text of every table cell, list item, heading
/// and paragraph (code spans included), one string per block; and the raw
/// HTML the renderer would pass through.
struct Rendered {
    blocks: Vec<String>,
    html: Vec<String>,
}

impl Rendered {
    fn text(&self) -> String {
        self.blocks.join("\n")
    }

    /// Literal entities a reader would see, e.g. `&#39;` shown as such.
    fn entities(&self) -> Vec<&str> {
        self.entities_besides("")
    }

    /// [`Self::entities`] in the text outside the occurrences of `written`
    /// (text that holds an entity as its own characters).
    fn entities_besides(&self, written: &str) -> Vec<&str> {
        const ENTITIES: &[&str] = &["&#", "&lt;", "&gt;", "&amp;", "&quot;", "&apos;"];
        let blocks: Vec<String> = self
            .blocks
            .iter()
            .map(|b| {
                if written.is_empty() {
                    b.clone()
                } else {
                    b.replace(written, "")
                }
            })
            .collect();
        ENTITIES
            .iter()
            .copied()
            .filter(|e| blocks.iter().any(|b| b.contains(e)))
            .collect()
    }
}

fn render(md: &str) -> Rendered {
    let options = Options::ENABLE_TABLES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_MATH
        | Options::ENABLE_GFM;
    let mut blocks = vec![String::new()];
    let mut html = Vec::new();
    for event in Parser::new_ext(md, options) {
        match event {
            Event::Text(t) | Event::Code(t) => blocks.last_mut().unwrap().push_str(&t),
            Event::InlineMath(t) | Event::DisplayMath(t) => {
                // Math a reader would see typeset, not as written.
                html.push(format!("math: {t}"));
            }
            Event::Html(t) | Event::InlineHtml(t) => html.push(t.to_string()),
            Event::SoftBreak | Event::HardBreak => blocks.last_mut().unwrap().push(' '),
            Event::Start(Tag::TableCell | Tag::Item | Tag::Heading { .. } | Tag::Paragraph) => {
                blocks.push(String::new())
            }
            Event::End(
                TagEnd::TableCell | TagEnd::Item | TagEnd::Heading(_) | TagEnd::Paragraph,
            ) => blocks.push(String::new()),
            _ => {}
        }
    }
    blocks.retain(|b| !b.is_empty());
    Rendered { blocks, html }
}

#[test]
fn the_renderer_sees_an_entity_whose_hash_was_escaped() {
    // The defect this guards against: HTML-escaping and then escaping `#`
    // for Markdown leaves `&\#39;`, which renders as "&#39;".
    let r = render("| claim |\n|---|\n| Spalding and Chi&\\#39;s correlation |\n");
    assert_eq!(r.entities(), ["&#"], "{:?}", r.blocks);
    assert!(r.text().contains("Chi&#39;s"));
    // An entity left as it is renders as its character: no literal entity.
    let r = render("Chi&#39;s");
    assert!(
        r.entities().is_empty() && r.text() == "Chi's",
        "{:?}",
        r.blocks
    );
    // HTML is seen too.
    assert_eq!(render("a <b>x</b>").html.len(), 2);
}

#[test]
fn summary_md_of_the_default_job_renders_every_claim_and_check_as_written() {
    let job = default_job();
    assert_eq!(code(&job.output), 0, "{}", stderr(&job.output));
    let md = std::fs::read_to_string(job.reports().join("summary.md")).unwrap();
    let r = render(&md);
    assert!(
        r.entities().is_empty(),
        "literal {:?} in\n{md}",
        r.entities()
    );
    assert!(r.html.is_empty(), "HTML in summary.md: {:?}", r.html);
    let blocks = &r.blocks;
    // Every claim's statement is one table cell, exactly as the table states it.
    for c in casebook::claims::evaluate(&[]) {
        assert!(
            blocks.iter().any(|b| b == c.statement),
            "claim `{}` not rendered as written: {:?}",
            c.id,
            c.statement
        );
    }
    assert!(
        blocks
            .iter()
            .any(|b| b.contains("Spalding and Chi's correlation"))
    );
    // Every `# check:` of the bundled inputs: its expression and statement.
    let mut checks = 0;
    for e in std::fs::read_dir(job.dir.join("inputs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "csv") {
            continue;
        }
        let m = casebook::matrix::load(&p, &Default::default()).unwrap();
        for c in &m.directives.checks {
            checks += 1;
            let check = format!("check.{}: {}", c.id, c.expr);
            assert!(blocks.contains(&check), "{check} in {blocks:?}");
            assert!(blocks.contains(&c.statement), "{}", c.statement);
        }
    }
    assert!(checks > 0, "the bundled inputs have a check");
}

/// A matrix whose names, check and failing case hold every character
/// Markdown or HTML would read as markup.
const HOSTILE_TEXT: &str = "<b>x</b> & Chi's \"q\" *a* _b_ `c` [d](e) | ~~f~~ $g$ &#39; \\ # h";

fn hostile_matrix(limit: f64) -> String {
    format!(
        "# check: c_1 | M <= {limit} | {HOSTILE_TEXT}\n\
         case,solver,n,tf_T\n\
         ok_1,parachute.linear,2,1\n\
         \"- {}\",parachute.linear,-1,1\n",
        HOSTILE_TEXT.replace('"', "\"\"")
    )
}

#[test]
fn hostile_text_renders_as_written_in_summary_and_diff() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m_1.csv", &hostile_matrix(2.0));
    let o = casebook(t.path(), &["run", "m_1.csv", "-o", "a"]);
    assert_eq!(code(&o), 1, "the bad case fails: {}", stderr(&o));
    let md = std::fs::read_to_string(t.path().join("a/summary.md")).unwrap();
    let r = render(&md);
    let entities = r.entities_besides(HOSTILE_TEXT);
    assert!(entities.is_empty(), "literal {entities:?} in\n{md}");
    assert!(
        r.html.is_empty(),
        "HTML or math in summary.md: {:?}\n{md}",
        r.html
    );
    let blocks = &r.blocks;
    assert!(
        blocks.iter().any(|b| b == HOSTILE_TEXT),
        "check statement in {blocks:?}"
    );
    let id = format!("- {HOSTILE_TEXT}");
    assert!(blocks.contains(&id), "case id in {blocks:?}");
    assert!(
        blocks.iter().any(|b| b == "m_1"),
        "matrix name in {blocks:?}"
    );
    // Every row of a table keeps the table's columns: escaped pipes split
    // no cell.
    let mut columns = None;
    for line in md.lines() {
        if !line.starts_with('|') {
            columns = None;
            continue;
        }
        let bare = line.replace("\\|", "").matches('|').count();
        assert_eq!(*columns.get_or_insert(bare), bare, "{line}");
    }

    // The diff between this report and one with another check limit and
    // one more matrix: names in code spans and text render as written.
    write(t.path(), "m_1.csv", &hostile_matrix(1.5));
    write(
        t.path(),
        "more_2.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\n",
    );
    let o = casebook(t.path(), &["run", "m_1.csv", "more_2.csv", "-o", "b"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let o = casebook(t.path(), &["diff", "a", "b", "--format", "md"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let md = stdout(&o);
    let r = render(&md);
    let entities = r.entities_besides(HOSTILE_TEXT);
    assert!(entities.is_empty(), "literal {entities:?} in\n{md}");
    assert!(r.html.is_empty(), "HTML in the diff: {:?}\n{md}", r.html);
    assert!(
        r.blocks.iter().any(|b| b == "matrix more_2 added"),
        "the added matrix's name, not `more\\_2`: {:?}\n{md}",
        r.blocks
    );
}
