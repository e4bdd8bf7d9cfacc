//! The built-in templates, compiled into the binary, in one list: the pages
//! and the page fragments a matrix may `# include:`. The matrix parser checks
//! includes against [`INCLUDES`]; the report registers every template (a
//! `--templates DIR` file of the same name replaces one).

/// Page fragments a matrix may `# include: NAME` (`templates/includes/NAME.html`).
pub const INCLUDES: &[(&str, &str)] = &[
    (
        "parachute-table1",
        include_str!("../../templates/includes/parachute-table1.html"),
    ),
    (
        "parachute-fig2",
        include_str!("../../templates/includes/parachute-fig2.html"),
    ),
    (
        "parachute-fig3",
        include_str!("../../templates/includes/parachute-fig3.html"),
    ),
    (
        "boom-erratum",
        include_str!("../../templates/includes/boom-erratum.html"),
    ),
    (
        "heating-methods",
        include_str!("../../templates/includes/heating-methods.html"),
    ),
    (
        "heating-data-ranges",
        include_str!("../../templates/includes/heating-data-ranges.html"),
    ),
    (
        "heating-fig2",
        include_str!("../../templates/includes/heating-fig2.html"),
    ),
];

/// Every other built-in template, by its file name under `templates/`.
pub const PAGES: &[(&str, &str)] = &[
    ("style.css", include_str!("../../templates/style.css")),
    ("base.html", include_str!("../../templates/base.html")),
    ("index.html", include_str!("../../templates/index.html")),
    ("matrix.html", include_str!("../../templates/matrix.html")),
    ("diff.html", include_str!("../../templates/diff.html")),
    // Shown on every sampled matrix's page, not named by `# include:`.
    (
        "includes/dispersion.html",
        include_str!("../../templates/includes/dispersion.html"),
    ),
];

/// The names a matrix may `# include:`.
pub fn include_names() -> impl Iterator<Item = &'static str> {
    INCLUDES.iter().map(|(name, _)| *name)
}

#[cfg(test)]
mod tests {
    /// Every file in `templates/` is built in, and nothing else is.
    #[test]
    fn every_template_file_is_built_in() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("templates");
        let mut on_disk = Vec::new();
        for dir in [root.clone(), root.join("includes")] {
            for e in std::fs::read_dir(&dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_file() {
                    on_disk.push(
                        p.strip_prefix(&root)
                            .unwrap()
                            .to_string_lossy()
                            .replace('\\', "/"),
                    );
                }
            }
        }
        let mut built_in: Vec<String> = super::PAGES
            .iter()
            .map(|(n, _)| n.to_string())
            .chain(super::include_names().map(|n| format!("includes/{n}.html")))
            .collect();
        on_disk.sort();
        built_in.sort();
        assert_eq!(on_disk, built_in);
    }
}
