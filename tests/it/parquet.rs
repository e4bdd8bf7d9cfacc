//! `--parquet`: results.parquet holds the results.csv table cell for cell,
//! is byte-deterministic across processes and `--jobs`, and merges like the
//! rest of the report.

use crate::common::*;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::path::Path;

/// Every input kind (real, integer, boolean, choice), empty cells, a failed
/// case with its message, and text that needs quoting in the CSV.
const MIXED: &str = "\
case,solver,n,tf_T,slack,q,m1,m2,k,CdS,altitude,D [in],t_wall [in],L [m],k_wall,cte,alpha_s,eps_o,eps_i,S,sigma,equations,fv_cells,t_f
\"lin,1\",parachute.linear,1;2;-1,0.1;2.5,,,,,,,,,,,,,,,,,,,,
drop,parachute.two_body,2,,true,2000,16,1000,15791,10,15000,,,,,,,,,,,,,0.2
boom,boom.solar,,,,,,,,,,0.5,0.002,10,107,17.8e-6,0.5,0.3,0.3,1361,codata;handbook_1960s,corrected,16,
";

fn cells_of(path: &Path) -> (Vec<String>, Vec<Vec<Option<Field>>>) {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let names = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let rows = reader
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            row.unwrap()
                .into_columns()
                .into_iter()
                .map(|(_, f)| (!matches!(f, Field::Null)).then_some(f))
                .collect()
        })
        .collect();
    (names, rows)
}

/// Every cell of results.parquet against the text of results.csv: numbers
/// to the bit (the CSV's shortest round-trip text parses to the one f64),
/// nulls where the CSV cell is empty.
fn assert_same_table(dir: &Path) {
    let (names, rows) = cells_of(&dir.join("results.parquet"));
    let mut csv = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        names,
        header,
        "{}: the same columns in the same order",
        dir.display()
    );
    let records: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), records.len());
    for (row, record) in rows.iter().zip(&records) {
        assert_eq!(row.len(), record.len());
        for ((cell, text), name) in row.iter().zip(record).zip(&names) {
            let same = match cell {
                None => text.is_empty(),
                Some(Field::Double(x)) => text.parse::<f64>().unwrap().to_bits() == x.to_bits(),
                Some(Field::Long(x)) => text.parse::<i64>().unwrap() == *x,
                Some(Field::Bool(b)) => text == b.to_string(),
                Some(Field::Str(s)) => text == s,
                Some(other) => panic!("{name}: unexpected {other:?}"),
            };
            assert!(
                same,
                "{}: `{name}` is {cell:?} in parquet, {text:?} in csv",
                &record[0]
            );
        }
    }
}

#[test]
fn parquet_holds_the_csv_table_cell_for_cell() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "mixed.csv", MIXED);
    let o = casebook(t.path(), &["run", "mixed.csv", "-o", "out", "--parquet"]);
    assert_eq!(code(&o), 1, "one case fails (n = -1): {}", stderr(&o));
    let dir = t.path().join("out/mixed");
    assert_same_table(&dir);
    let (names, rows) = cells_of(&dir.join("results.parquet"));
    let col = |n: &str| names.iter().position(|x| x == n).unwrap();
    // Each kind is stored as its own type, not as text.
    let boom = rows
        .iter()
        .find(|r| matches!(&r[0], Some(Field::Str(s)) if s.starts_with("boom")))
        .unwrap();
    assert!(matches!(boom[col("sigma")], Some(Field::Str(ref s)) if s == "codata"));
    assert!(matches!(boom[col("fv_cells [-]")], Some(Field::Long(16))));
    let drop = rows
        .iter()
        .find(|r| matches!(&r[0], Some(Field::Str(s)) if s == "drop"))
        .unwrap();
    assert!(matches!(drop[col("slack")], Some(Field::Bool(true))));
    assert!(matches!(drop[col("m1 [kg]")], Some(Field::Double(x)) if x == 16.0));
    let failed: Vec<_> = rows
        .iter()
        .filter(|r| matches!(&r[col("status")], Some(Field::Str(s)) if s == "error"))
        .collect();
    assert_eq!(failed.len(), 2, "n = -1 at both tf_T");
    assert!(matches!(&failed[0][col("message")], Some(Field::Str(m)) if m.contains("n")));
    assert!(
        rows.iter()
            .any(|r| matches!(&r[0], Some(Field::Str(s)) if s == "lin,1.1.1"))
    );
    // The schema travels with the file.
    let reader =
        SerializedFileReader::new(std::fs::File::open(dir.join("results.parquet")).unwrap())
            .unwrap();
    let kv = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap();
    let schema = kv.iter().find(|k| k.key == "casebook.schema").unwrap();
    let from_file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.schema.json")).unwrap())
            .unwrap();
    let embedded: serde_json::Value =
        serde_json::from_str(schema.value.as_deref().unwrap()).unwrap();
    assert_eq!(embedded, from_file);
}

#[test]
fn the_comparison_notices_a_changed_cell() {
    // The negative case of the check above: a table whose one number
    // differs in the last bit is not the same table.
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,0.5\n",
    );
    assert_eq!(
        code(&casebook(
            t.path(),
            &["run", "m.csv", "-o", "out", "--parquet"]
        )),
        0
    );
    let dir = t.path().join("out/m");
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let (names, rows) = cells_of(&dir.join("results.parquet"));
    let k = names.iter().position(|n| n == "M [-]").unwrap();
    let Some(Field::Double(m)) = rows[0][k] else {
        panic!("M is a double")
    };
    let nudged = f64::from_bits(m.to_bits() + 1);
    let changed = text.replace(
        ryu::Buffer::new().format(m),
        ryu::Buffer::new().format(nudged),
    );
    assert_ne!(changed, text);
    std::fs::write(dir.join("results.csv"), changed).unwrap();
    let caught = std::panic::catch_unwind(|| assert_same_table(&dir));
    assert!(caught.is_err(), "a one-ulp change must be caught");
}

#[test]
fn parquet_is_deterministic_across_processes_jobs_and_row_groups() {
    let t = tempfile::tempdir().unwrap();
    // 70,000 cases: two row groups of 65,536 and 4,464.
    write(
        t.path(),
        "big.csv",
        "case,solver,n,tf_T\nsweep,parachute.linear,1;2,lin:0.02:5:35000\n",
    );
    for (out, jobs) in [("a", "1"), ("b", "2")] {
        let o = casebook(
            t.path(),
            &["run", "big.csv", "-o", out, "--parquet", "--jobs", jobs],
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let a = std::fs::read(t.path().join("a/big/results.parquet")).unwrap();
    let b = std::fs::read(t.path().join("b/big/results.parquet")).unwrap();
    assert!(a == b, "results.parquet differs between --jobs 1 and 2");
    let reader = SerializedFileReader::new(
        std::fs::File::open(t.path().join("a/big/results.parquet")).unwrap(),
    )
    .unwrap();
    let groups: Vec<i64> = reader
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows())
        .collect();
    assert_eq!(groups, [65_536, 4_464]);
    assert_same_table(&t.path().join("a/big"));
    // Without the option there is no parquet file.
    assert_eq!(code(&casebook(t.path(), &["run", "big.csv", "-o", "c"])), 0);
    assert!(!t.path().join("c/big/results.parquet").exists());
}

#[test]
fn merged_shards_write_the_same_parquet() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "mixed.csv", MIXED);
    assert_eq!(
        code(&casebook(
            t.path(),
            &["run", "mixed.csv", "-o", "whole", "--parquet"]
        )),
        1
    );
    for k in 1..=2 {
        let o = casebook(
            t.path(),
            &[
                "run",
                "mixed.csv",
                "--shard",
                &format!("{k}/2"),
                "-o",
                &format!("s{k}"),
            ],
        );
        assert!(code(&o) <= 1, "{}", stderr(&o));
    }
    let o = casebook(
        t.path(),
        &["merge", "s1", "s2", "-o", "merged", "--parquet"],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let whole = std::fs::read(t.path().join("whole/mixed/results.parquet")).unwrap();
    let merged = std::fs::read(t.path().join("merged/mixed/results.parquet")).unwrap();
    assert!(
        whole == merged,
        "merge --parquet differs from run --parquet"
    );
}

/// Solvers whose names collide: `atmosphere.us1976` outputs `p` and `T`,
/// which `gas.equilibrium_air` takes as inputs (and both output `rho`, `a`
/// and `mu` in the same units).
const COLLIDING: &str = "\
# units: atmosphere.us1976:p:kPa
# chart: Standard atmosphere | x=altitude | y=atmosphere.us1976:T
case,solver,altitude [m],p [Pa],T [K]
air,gas.equilibrium_air,,101325,300
atm,atmosphere.us1976,0;5000;11000,,
";

/// The names polars would refuse: any two equal strings.
fn duplicates(names: &[String]) -> Vec<&String> {
    let mut seen = std::collections::HashSet::new();
    names.iter().filter(|n| !seen.insert(n.as_str())).collect()
}

#[test]
fn colliding_solver_names_give_unique_columns_in_csv_schema_and_parquet() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "mix.csv", COLLIDING);
    let o = casebook(
        t.path(),
        &["run", "mix.csv", "-o", "out", "--parquet", "--json"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let dir = t.path().join("out/mix");
    let mut csv = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(duplicates(&header), Vec::<&String>::new(), "{header:?}");
    // Inputs keep their names; the atmosphere's colliding outputs are
    // qualified by its solver; outputs of the same name and unit share one column.
    for name in [
        "p [Pa]",
        "T [K]",
        "atmosphere.us1976:p [Pa]",
        "atmosphere.us1976:T [K]",
        "T_out [K]",
        "H [m]",
    ] {
        assert!(
            header.iter().any(|h| h == name),
            "no `{name}` in {header:?}"
        );
    }
    assert_eq!(header.iter().filter(|h| h.starts_with("rho ")).count(), 1);
    // Parquet: the same names (polars reads the schema's names as they are).
    let (names, _) = cells_of(&dir.join("results.parquet"));
    assert_eq!(duplicates(&names), Vec::<&String>::new(), "{names:?}");
    assert_same_table(&dir);
    // The schema and results.json: the same columns, unique.
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.schema.json")).unwrap())
            .unwrap();
    let headers: Vec<String> = schema["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| match c["unit"].as_str() {
            Some(u) => format!("{} [{u}]", c["name"].as_str().unwrap()),
            None => c["name"].as_str().unwrap().to_string(),
        })
        .collect();
    assert_eq!(headers, header);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["columns"], schema["columns"]);
    // Each value sits in its own column: the atmosphere's sea-level T in the
    // qualified column, the gas's input T in the plain one.
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    let row = |id: &str| rows.iter().find(|r| &r[0] == id).unwrap();
    assert_eq!(&row("atm.1")[col("atmosphere.us1976:T [K]")], "288.15");
    assert_eq!(&row("atm.1")[col("T [K]")], "");
    assert_eq!(&row("air")[col("T [K]")], "300.0");
    assert_eq!(&row("air")[col("atmosphere.us1976:T [K]")], "");
    // The page shows the qualified column in the unit the directive names.
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(page.contains("atmosphere.us1976:p") && page.contains("kPa"));
    // The names do not depend on row order.
    let lines: Vec<&str> = COLLIDING.lines().collect();
    let swapped = [&lines[..3], &[lines[4], lines[3]]].concat().join("\n") + "\n";
    write(t.path(), "mix.csv", &swapped);
    let o = casebook(t.path(), &["run", "mix.csv", "-o", "swapped"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let mut other = csv::Reader::from_path(t.path().join("swapped/mix/results.csv")).unwrap();
    let mut a: Vec<String> = other.headers().unwrap().iter().map(String::from).collect();
    let mut b = header.clone();
    a.sort();
    b.sort();
    assert_eq!(a, b);
    // diff reads the qualified columns back (equal to itself; a changed
    // qualified cell is noticed), and shards merge into the same report.
    write(t.path(), "mix.csv", COLLIDING);
    let o = casebook(t.path(), &["diff", "out", "out"]);
    assert_eq!(code(&o), 0, "{}", stdout(&o));
    for k in ["1/2", "2/2"] {
        let d = format!("s{}", &k[..1]);
        let o = casebook(t.path(), &["run", "mix.csv", "--shard", k, "-o", &d]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let o = casebook(
        t.path(),
        &["merge", "s1", "s2", "-o", "merged", "--parquet", "--json"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        snapshot(&t.path().join("out")),
        snapshot(&t.path().join("merged"))
    );
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    std::fs::write(
        dir.join("results.csv"),
        text.replace(",288.15,", ",288.25,"),
    )
    .unwrap();
    let o = casebook(t.path(), &["diff", "merged", "out", "--format", "json"]);
    assert_eq!(code(&o), 1, "{}", stdout(&o));
    assert!(
        stdout(&o).contains("atmosphere.us1976:T [K]"),
        "{}",
        stdout(&o)
    );
}
