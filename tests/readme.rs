//! The README's solver reference must match the solvers' declarations.
//! Regenerate it with `CASEBOOK_UPDATE_README=1 cargo test --test readme`.

const BEGIN: &str = "<!-- solvers:begin -->\n";
const END: &str = "<!-- solvers:end -->";

fn readme_path() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")
}

#[test]
fn readme_solver_reference_is_current() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let start = readme
        .find(BEGIN)
        .expect("README has the solvers:begin marker")
        + BEGIN.len();
    let stop = readme.find(END).expect("README has the solvers:end marker");
    let expected = casebook::reference::markdown_all();
    if readme[start..stop] == expected {
        return;
    }
    if std::env::var_os("CASEBOOK_UPDATE_README").is_some() {
        let updated = format!("{}{expected}{}", &readme[..start], &readme[stop..]);
        std::fs::write(readme_path(), updated).unwrap();
        return;
    }
    panic!(
        "README solver reference is stale; regenerate it with\n  \
         CASEBOOK_UPDATE_README=1 cargo test --test readme\n\nExpected:\n{expected}"
    );
}

/// The README's claims table lists every claim the report evaluates.
#[test]
fn readme_claims_table_is_current() {
    const BEGIN: &str = "<!-- claims:begin -->\n";
    const END: &str = "<!-- claims:end -->";
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let start = readme
        .find(BEGIN)
        .expect("README has the claims:begin marker")
        + BEGIN.len();
    let stop = readme.find(END).expect("README has the claims:end marker");
    let expected = casebook::reference::claims_markdown();
    assert!(expected.lines().count() >= 2 + 18, "{expected}");
    if readme[start..stop] == expected {
        return;
    }
    if std::env::var_os("CASEBOOK_UPDATE_README").is_some() {
        let updated = format!("{}{expected}{}", &readme[..start], &readme[stop..]);
        std::fs::write(readme_path(), updated).unwrap();
        return;
    }
    panic!(
        "README claims table is stale; regenerate it with\n  \
         CASEBOOK_UPDATE_README=1 cargo test --test readme\n\nExpected:\n{expected}"
    );
}

#[test]
fn readme_shows_the_two_setup_commands() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let first_screen: String = readme.lines().take(20).collect::<Vec<_>>().join("\n");
    assert!(first_screen.contains("cargo run --release"));
    assert!(first_screen.contains("cargo test"));
}
