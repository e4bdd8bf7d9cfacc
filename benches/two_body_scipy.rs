//! The Rust side of `benches/two_body_scipy.sh`: `parachute.two_body` case for
//! case against SciPy's `solve_ivp` (`benches/two_body/scipy_two_body.py`).
//!
//! The case set: the bundled Fig. 3 system (m₁ 4 lb, k 500 lbf/ft, C_DS_o
//! 10 ft², t_f 0.1 s, n 2, q 40 lbf/ft²) at 20 altitudes (0–150,000 ft,
//! evenly spaced) × 20 payload masses (10–10,000 lb, log-spaced): 400 cases,
//! each integrated as the solver does by default (full inflation plus 8
//! natural periods, a force history of 40 points per period, rtol 1e-9).
//!
//! ```text
//! two_body_scipy cases FILE [RTOL]         write the cases' SI parameters (CSV)
//! two_body_scipy run FILE REPS [RTOL]      time each case REPS times (one
//!                                          thread); per case: the median wall
//!                                          time [ns], the counters and the
//!                                          outputs (CSV)
//! ```
//!
//! RTOL (default 1e-9, the solver's) changes the tolerance of every case.
//!
//! Every number is written in Rust's shortest round-trip form, so the Python
//! side reads exactly the same doubles.

use casebook::physics::atmosphere;
use casebook::solvers::parachute::two_body::default_samples;
use casebook::solvers::parachute::two_body::model::{Params, Solution, solve};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

const ALTITUDES: usize = 20;
const MASSES: usize = 20;

fn cases(rtol: f64) -> Vec<Params> {
    let (ft, lb, lbf) = (0.3048, 0.453_592_37, 4.448_221_615_260_5);
    let q = 40.0 * lbf / (ft * ft);
    let mut out = Vec::with_capacity(ALTITUDES * MASSES);
    for i in 0..ALTITUDES {
        let alt_ft = 150_000.0 * i as f64 / (ALTITUDES - 1) as f64;
        let rho = atmosphere::density(alt_ft * ft).expect("within the atmosphere");
        for j in 0..MASSES {
            let m2_lb = 10f64.powf(1.0 + 3.0 * j as f64 / (MASSES - 1) as f64);
            let mut p = Params {
                rho,
                v_s: (2.0 * q / rho).sqrt(),
                m1: 4.0 * lb,
                m2: m2_lb * lb,
                k: 500.0 * lbf / ft,
                cds: 10.0 * ft * ft,
                t_f: 0.1,
                n: 2.0,
                t_end: 0.0,
                gamma: None,
                slack: false,
                rtol,
                samples: 0,
            };
            let period = p.period();
            p.t_end = p.t_f + 8.0 * period;
            p.samples = default_samples(p.t_end, period);
            out.push(p);
        }
    }
    out
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

fn row(i: usize, ns: f64, s: &Solution) -> String {
    // The history's largest E and its sum (a cheap fingerprint of all of it).
    let h_sum: f64 = s.history.iter().map(|(_, e)| e).sum();
    format!(
        "{i},{ns},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        s.stats.evaluations,
        s.stats.accepted,
        s.stats.rejected,
        s.e_max,
        s.t_max,
        opt(s.log_decrement),
        s.extrema_after_tf,
        s.v2_end,
        s.e_end,
        s.impulse,
        s.history.len(),
        h_sum,
        s.history
            .iter()
            .map(|(x, e)| format!("{x}:{e}"))
            .collect::<Vec<_>>()
            .join(";"),
    )
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let mut args: Vec<&str> = args.iter().map(String::as_str).collect();
    let rtol = match (args.first(), args.len()) {
        (Some(&"cases"), 3) | (Some(&"run"), 4) => {
            args.pop().unwrap().parse().expect("RTOL is a number")
        }
        _ => 1e-9,
    };
    let cases = cases(rtol);
    match args[..] {
        ["cases", file] => {
            let mut s = String::from("i,rho,v_s,m1,m2,k,cds,t_f,n,t_end,rtol,atol,h_max,samples\n");
            for (i, p) in cases.iter().enumerate() {
                let atol = casebook::solvers::parachute::two_body::model::atol(p);
                let h_max = casebook::solvers::parachute::two_body::model::h_max(p);
                writeln!(
                    s,
                    "{i},{},{},{},{},{},{},{},{},{},{},{atol},{h_max},{}",
                    p.rho, p.v_s, p.m1, p.m2, p.k, p.cds, p.t_f, p.n, p.t_end, p.rtol, p.samples
                )
                .unwrap();
            }
            std::fs::write(file, s).expect("writes the cases");
        }
        ["run", file, reps] => {
            let reps: usize = reps.parse().expect("REPS is a number");
            let mut out = String::from(
                "i,ns,nfev,accepted,rejected,e_max,t_max,log_decrement,extrema_after_tf,v2_end,e_end,impulse,samples,history_sum,history\n",
            );
            let mut times = vec![0.0; reps.max(1)];
            for (i, p) in cases.iter().enumerate() {
                let sol = solve(p).expect("solves");
                for t in times.iter_mut() {
                    let t0 = Instant::now();
                    black_box(solve(black_box(p)).unwrap());
                    *t = t0.elapsed().as_nanos() as f64;
                }
                times.sort_by(f64::total_cmp);
                out.push_str(&row(i, times[times.len() / 2], &sol));
            }
            std::fs::write(file, out).expect("writes the results");
        }
        _ => {
            eprintln!("usage: two_body_scipy cases FILE [RTOL] | run FILE REPS [RTOL]");
            std::process::exit(2);
        }
    }
}
