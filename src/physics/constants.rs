//! Physical constants. Each lives here once.
//!
//! σ, the Stefan–Boltzmann constant, is written out exactly once (the SI
//! value below); its US-customary value is *derived* from it with the exact
//! unit definitions of [`crate::units`], and the one historical value casebook
//! offers (the 1960s handbook figure) is a named constant here too. A test in
//! this module scans every source file under `src/` and fails if σ's digits
//! appear in code anywhere else.

use crate::units::{BTU, FOOT, HOUR, RANKINE};

/// Stefan–Boltzmann constant σ [W m⁻² K⁻⁴]. CODATA 2018; exact in the 2019 SI
/// (derived from the exact h, c and k_B: σ = 2π⁵k_B⁴/(15h³c²)).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// SI value of one Btu/(hr ft² °R⁴): IT Btu, hour, international foot and the
/// Rankine degree (5/9 K), all exact by definition (see [`crate::units`]).
pub const BTU_PER_HR_FT2_R4: f64 =
    BTU / (HOUR * FOOT * FOOT * RANKINE * RANKINE * RANKINE * RANKINE);

/// σ in US customary units [Btu hr⁻¹ ft⁻² °R⁻⁴], derived from
/// [`STEFAN_BOLTZMANN`] and exact unit definitions only: 0.171 229 5…e-8
/// (International Table Btu). Nothing measured enters the conversion.
pub const STEFAN_BOLTZMANN_US: f64 = STEFAN_BOLTZMANN / BTU_PER_HR_FT2_R4;

/// The σ printed in 1960s heat-transfer handbooks and textbooks,
/// 0.1714e-8 Btu hr⁻¹ ft⁻² °R⁻⁴ (still quoted, e.g. Çengel, *Heat and Mass
/// Transfer*, 3rd ed., 2007). It is 0.10 % above the CODATA value; offered as
/// the `sigma = handbook_1960s` option of `boom.solar` to reproduce papers of
/// the period. Historical: never the default.
pub const STEFAN_BOLTZMANN_HANDBOOK_1960S_US: f64 = 0.1714e-8;

/// [`STEFAN_BOLTZMANN_HANDBOOK_1960S_US`] in SI [W m⁻² K⁻⁴] (exact conversion).
pub const STEFAN_BOLTZMANN_HANDBOOK_1960S: f64 =
    STEFAN_BOLTZMANN_HANDBOOK_1960S_US * BTU_PER_HR_FT2_R4;

/// Standard gravity g₀ [m/s²] (CGPM 1901, exact).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Boltzmann constant k_B [J/K] (exact in the 2019 SI).
pub const BOLTZMANN: f64 = 1.380_649e-23;

/// Planck constant h [J s] (exact in the 2019 SI).
pub const PLANCK: f64 = 6.626_070_15e-34;

/// Avogadro constant N_A [1/mol] (exact in the 2019 SI).
pub const AVOGADRO: f64 = 6.022_140_76e23;

/// Molar gas constant R = k_B N_A [J/(mol K)] (exact in the 2019 SI,
/// 8.314 462 618… J/(mol K)). The US Standard Atmosphere 1976 uses its own
/// R* = 8314.32 J/(kmol K) (see `physics::atmosphere`); the equilibrium-air
/// model uses this one.
pub const MOLAR_GAS_CONSTANT: f64 = BOLTZMANN * AVOGADRO;

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::{Path, PathBuf};

    #[test]
    fn us_value_is_the_si_value_in_exact_units() {
        // Independent route: the unit parser's factor for Btu/(hr ft² °R⁴).
        let (exps, c) = crate::units::parse("Btu/(hr ft^2 degR^4)").unwrap();
        assert_eq!(exps, [0, 1, -3, -4, 0]);
        assert!((c.scale / BTU_PER_HR_FT2_R4 - 1.0).abs() < 1e-15);
        assert!((c.from_si(STEFAN_BOLTZMANN) / STEFAN_BOLTZMANN_US - 1.0).abs() < 1e-15);
        // Published figure: 0.171 23e-8 Btu/(hr ft² °R⁴) (IT Btu), e.g. the
        // NIST SP 811 factors applied by hand; agreement to the 6 digits given.
        assert!((STEFAN_BOLTZMANN_US / 0.171_23e-8 - 1.0).abs() < 5e-6);
        // The handbook value is 0.0996 % above CODATA (1.714/1.71229...).
        let rel = STEFAN_BOLTZMANN_HANDBOOK_1960S / STEFAN_BOLTZMANN - 1.0;
        assert!((rel - 9.955e-4).abs() < 1e-6, "{rel}");
    }

    /// Code characters of a Rust source: comments, string and char literals
    /// removed (replaced by spaces), digit separators `_` dropped, so that
    /// `5.670_374_419e-8` reads `5.670374419e-8`. Doc text may quote σ's
    /// value; code may not.
    fn code_only(src: &str) -> String {
        let c: Vec<char> = src.chars().collect();
        let mut out = String::with_capacity(src.len());
        let mut i = 0;
        while i < c.len() {
            match c[i] {
                '/' if c.get(i + 1) == Some(&'/') => {
                    while i < c.len() && c[i] != '\n' {
                        i += 1;
                    }
                }
                '/' if c.get(i + 1) == Some(&'*') => {
                    i += 2;
                    while i < c.len() && !(c[i] == '*' && c.get(i + 1) == Some(&'/')) {
                        i += 1;
                    }
                    i += 2;
                    out.push(' ');
                }
                'r' if (c.get(i + 1) == Some(&'"') || c.get(i + 1) == Some(&'#'))
                    && !c[..i]
                        .last()
                        .is_some_and(|p| p.is_alphanumeric() || *p == '_') =>
                {
                    // Raw string r"…" / r#"…"#.
                    let mut j = i + 1;
                    let mut hashes = 0;
                    while c.get(j) == Some(&'#') {
                        hashes += 1;
                        j += 1;
                    }
                    if c.get(j) != Some(&'"') {
                        out.push('r');
                        i += 1;
                        continue;
                    }
                    j += 1;
                    loop {
                        if j >= c.len() {
                            break;
                        }
                        if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                            j += 1 + hashes;
                            break;
                        }
                        j += 1;
                    }
                    i = j;
                    out.push(' ');
                }
                '"' => {
                    i += 1;
                    while i < c.len() && c[i] != '"' {
                        if c[i] == '\\' {
                            i += 1;
                        }
                        i += 1;
                    }
                    i += 1;
                    out.push(' ');
                }
                '\'' => {
                    // 'x', '\n', '\'' — or a lifetime ('a), which is code.
                    if c.get(i + 1) == Some(&'\\') {
                        let mut j = i + 3;
                        while j < c.len() && c[j] != '\'' {
                            j += 1;
                        }
                        i = j + 1;
                        out.push(' ');
                    } else if c.get(i + 2) == Some(&'\'') {
                        i += 3;
                        out.push(' ');
                    } else {
                        out.push('\'');
                        i += 1;
                    }
                }
                '_' if i > 0 && c[i - 1].is_ascii_digit() => i += 1,
                ch => {
                    out.push(ch);
                    i += 1;
                }
            }
        }
        out
    }

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                rust_files(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }

    /// Digit patterns of σ in any unit system casebook has met: SI CODATA
    /// (5.670…, also rounded 5.67e-8 / 5.6704), the US value 0.1712… and the
    /// handbook 0.1714 (also as 1.712e-9 / 1.714e-9).
    fn sigma_copies(code: &str) -> Vec<String> {
        const PATTERNS: &[&str] = &[
            "5.67e", "5.670", "5.6704", "0.1712", "0.1714", "1.712e", "1.714e", "0.173e",
        ];
        PATTERNS
            .iter()
            .filter(|p| {
                code.match_indices(*p).any(|(k, _)| {
                    // Not the tail of a longer number (e.g. 15.670).
                    !code[..k]
                        .chars()
                        .last()
                        .is_some_and(|ch| ch.is_ascii_digit() || ch == '.')
                })
            })
            .map(|p| p.to_string())
            .collect()
    }

    #[test]
    fn the_scanner_sees_through_separators_and_skips_comments() {
        assert_eq!(
            code_only("let s = 5.670_374_419e-8; // 0.1714"),
            "let s = 5.670374419e-8; "
        );
        assert!(sigma_copies(&code_only("x = 0.171_4e-8;")).contains(&"0.1714".to_string()));
        assert!(sigma_copies(&code_only("/// sigma = 0.1714e-8\nfn f() {}")).is_empty());
        assert!(sigma_copies(&code_only("let d = \"0.1714e-8 Btu\";")).is_empty());
        assert!(sigma_copies(&code_only("let c = '\"'; let x = 5.67e-8;")).len() == 1);
        assert!(sigma_copies(&code_only("let y = 15.670;")).is_empty());
        assert!(sigma_copies(&code_only("fn f<'a>(s: &'a str) { let t = 0.1712e-8; }")).len() == 1);
    }

    /// σ in one place. Every `.rs` file under `src/` other
    /// than this one must be free of σ's digits in code (doc comments and
    /// strings may quote the value); radiation terms use the constants above.
    #[test]
    fn no_second_copy_of_sigma_in_src() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        files.sort();
        assert!(files.len() > 10, "scan found only {} files", files.len());
        let this = src.join("physics").join("constants.rs");
        let mut offenders = Vec::new();
        for f in &files {
            let code = code_only(&std::fs::read_to_string(f).unwrap());
            let hits = sigma_copies(&code);
            if f == &this {
                // The scanner must see the one true copy (it is not blind).
                assert!(hits.contains(&"5.670".to_string()), "{hits:?}");
                assert!(hits.contains(&"0.1714".to_string()), "{hits:?}");
            } else if !hits.is_empty() {
                offenders.push(format!("{}: {hits:?}", f.display()));
            }
        }
        assert!(
            offenders.is_empty(),
            "σ copied outside physics::constants: {offenders:#?}"
        );
    }
}
