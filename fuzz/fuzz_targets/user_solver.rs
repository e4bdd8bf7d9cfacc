//! A user solver's inputs that casebook does not control: a declaration's
//! bytes (`*.solver.toml`) and a worker's reply lines. Reading either must
//! never panic: a declaration is a file error (located inside the text) or
//! a declaration; a reply is solved, failed or broken.
#![no_main]
use casebook::solver::{OutputSpec, Text};
use casebook::solvers::user::{declaration, protocol};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("fuzz.solver.toml");
    match declaration::parse(path, data, &|n| n == "parachute.linear") {
        Ok(d) => {
            assert!(!d.command.is_empty() && !d.name.is_empty());
            assert!(d.timeout_s > 0.0);
        }
        Err(e) => {
            if let Some(loc) = &e.location {
                assert!(loc.line >= 1);
            }
            let _ = e.to_string();
        }
    }
    let line = String::from_utf8_lossy(data);
    let outputs = [OutputSpec {
        name: Text::Borrowed("F"),
        unit: Text::Borrowed("N"),
        doc: Text::Borrowed(""),
    }];
    let series = [declaration::SeriesDecl {
        name: "h".into(),
        x_label: "t".into(),
        y_label: "F".into(),
    }];
    if let protocol::Reply::Solved(values, s) = protocol::reply(&line, "c1", &outputs, &series) {
        assert_eq!(values.len(), 1);
        assert!(values.iter().flatten().all(|v| v.is_finite()));
        assert!(s.iter().all(|s| s.points.iter().all(|(x, y)| x.is_finite() && y.is_finite())));
    }
    let _ = protocol::handshake(&line);
});
