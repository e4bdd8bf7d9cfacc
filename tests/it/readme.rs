//! The README's solver reference must match the solvers' declarations.
//! Regenerate it with `CASEBOOK_UPDATE_README=1 cargo test --test it readme::`.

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
         CASEBOOK_UPDATE_README=1 cargo test --test it readme::\n\nExpected:\n{expected}"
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
         CASEBOOK_UPDATE_README=1 cargo test --test it readme::\n\nExpected:\n{expected}"
    );
}

#[test]
fn readme_shows_the_two_setup_commands() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let first_screen: String = readme.lines().take(20).collect::<Vec<_>>().join("\n");
    assert!(first_screen.contains("cargo run --release"));
    assert!(first_screen.contains("cargo test"));
}

/// The README's file-error example is what the binary prints for it.
#[test]
fn readme_error_example_is_what_the_binary_prints() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let start = readme
        .find("  ```text\n  error: column `k`")
        .expect("README has the error example");
    let block = &readme[start + "  ```text\n".len()..];
    let block = &block[..block.find("  ```").unwrap()];
    let shown: String = block
        .lines()
        .map(|l| l.strip_prefix("  ").unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let header = shown
        .lines()
        .find_map(|l| l.strip_prefix(" 1 | "))
        .expect("the example shows the header line");
    let t = tempfile::tempdir().unwrap();
    std::fs::create_dir(t.path().join("inputs")).unwrap();
    std::fs::write(
        t.path().join("inputs/bad.csv"),
        format!("{header}\nx,parachute.linear,2,0.1,1,1,1\n"),
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(["inputs/bad.csv"])
        .current_dir(t.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let printed = String::from_utf8_lossy(&o.stderr);
    assert_eq!(printed.trim_end(), shown.trim_end());
}

/// The README's example of a column every case needs is what `check`
/// prints for the corpus file it comes from.
#[test]
fn readme_missing_column_example_is_what_check_prints() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    let start = readme
        .find("  ```text\n  error: no parachute.two_body row gives `m2`")
        .expect("README has the missing-column example");
    let block = &readme[start + "  ```text\n".len()..];
    let block = &block[..block.find("  ```").unwrap()];
    let shown: String = block
        .lines()
        .map(|l| l.strip_prefix("  ").unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let t = tempfile::tempdir().unwrap();
    std::fs::create_dir(t.path().join("inputs")).unwrap();
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/corpus/reject_required_m2_absent_two_body.csv"
        ),
        t.path().join("inputs/bad.csv"),
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(["check", "inputs/bad.csv"])
        .current_dir(t.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let printed = String::from_utf8_lossy(&o.stderr);
    assert!(
        printed.starts_with(shown.trim_end()),
        "README:\n{shown}\nprinted:\n{printed}"
    );
}

/// No links to files outside the repository or to package-registry pages.
#[test]
fn readme_links_stay_inside_the_repository() {
    let readme = std::fs::read_to_string(readme_path()).unwrap();
    for bad in [
        "](http",
        "crates.io",
        "pypi.org",
        "npmjs.com",
        "](/",
        "](../",
    ] {
        assert!(
            !readme.contains(bad),
            "README links outside the repository: `{bad}`"
        );
    }
}
