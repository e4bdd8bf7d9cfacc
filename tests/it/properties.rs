//! Property tests over the pipeline: sweep expansion and solver invariants.

use casebook::batch;
use casebook::matrix::{self, Limits};
use proptest::prelude::*;
use std::path::Path;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A row with list sweeps expands to the product of the list lengths,
    /// with unique ids.
    #[test]
    fn sweep_expansion_count_is_the_product(a in 1usize..6, b in 1usize..6, c in 2usize..40) {
        let list = |k: usize, first: f64| (0..k).map(|i| (first + i as f64).to_string()).collect::<Vec<_>>().join(";");
        let body = format!(
            "case,solver,n,tf_T,at_t_tf\nr,parachute.linear,{},lin:0.1:3:{c},{}\n",
            list(a, 1.0),
            list(b, 0.0)
        );
        let m = matrix::parse(Path::new("p.csv"), body.as_bytes(), &Limits::default()).unwrap();
        prop_assert_eq!(m.cases.len(), a * b * c);
        let mut ids: Vec<&str> = (0..m.cases.len()).map(|i| m.cases.id(i)).collect();
        ids.sort_unstable();
        ids.dedup();
        prop_assert_eq!(ids.len(), a * b * c);
    }

    /// parachute.linear over its whole declared range: every case is ok, M lies
    /// in [1, 2] (the Note's claim, proved for any n > 0), and no output is NaN.
    #[test]
    fn parachute_linear_invariants(n in 0.05f64..10.0, log_tf_t in -6.0f64..4.0) {
        let body = format!("case,solver,n,tf_T\nc,parachute.linear,{n},{}\n", 10f64.powf(log_tf_t));
        let m = matrix::parse(Path::new("p.csv"), body.as_bytes(), &Limits::default()).unwrap();
        let r = batch::solve(m, &|_| {});
        prop_assert!(r.is_ok(0), "case solves: {:?}", r.error(0));
        let k = r.matrix.solvers[0].outputs().len();
        prop_assert!((0..k).filter_map(|j| r.output(0, j)).all(|v| v.is_finite()));
        let mm = r.value(0, "M").unwrap();
        prop_assert!((1.0..=2.0).contains(&mm), "M = {}", mm);
    }
}
