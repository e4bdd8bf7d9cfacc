//! Distribution cells: one cell standing for a seeded random sample.
//!
//! | cell                          | distribution (parameters in the column's unit)            |
//! |-------------------------------|-----------------------------------------------------------|
//! | `normal:MEAN:SD`              | normal                                                    |
//! | `uniform:LO:HI`               | uniform on [LO, HI]                                       |
//! | `triangular:LO:MODE:HI`       | triangular                                                |
//! | `lognormal:MEDIAN:SIGMA_LN`   | log-normal: ln X is normal with mean ln MEDIAN, SD SIGMA_LN |
//! | `truncnormal:MEAN:SD:LO:HI`   | normal(MEAN, SD) conditioned on LO ≤ X ≤ HI                |
//!
//! Values are drawn in the column's unit and then converted to SI like any
//! typed number, so an SD in °F is an interval in °F and affine units need no
//! special case.
//!
//! # How samples are drawn
//!
//! Every sample is `F⁻¹(u)`, the distribution's quantile function at a
//! uniform `u` in the open interval (0, 1) (inverse-transform sampling: one
//! method for plain random sampling and for Latin hypercubes, exact for
//! truncation). `u` comes from ChaCha8 (D. J. Bernstein, "ChaCha, a variant of
//! Salsa20", 2008; crate `rand_chacha`, whose output stream is specified and
//! portable):
//!
//! * the 32-byte key is SHA-256 of `casebook-samples\0`, the seed (u64,
//!   little-endian), the row's case id, `\0` and the parameter name — so the
//!   samples of a parameter depend only on the seed, the row and the parameter,
//!   never on the column order, `--jobs` or sharding;
//! * stream 0 gives the draws: sample `i` (0-based) uses the `i`-th `u64`,
//!   `u = (⌊x / 2¹¹⌋ + ½) / 2⁵³`;
//! * with `# sampling: lhs`, stream 1 gives a permutation `π` of the `N`
//!   strata (Fisher–Yates, Durstenfeld 1964, with unbiased rejection for the
//!   bounded integers) and sample `i` uses `u = (π(i) + uᵢ) / N`: exactly one
//!   sample per stratum in every dimension (McKay, Beckman & Conover,
//!   Technometrics 21(2), 1979);
//! * with `# sensitivity: sobol`, streams 2 and 3 give Saltelli's second,
//!   independent sample B in the same way ([`Block::B`]).
//!
//! `# correlation:` then reorders a row's samples (see
//! [`super::correlation`]), which leaves every value as drawn.
//!
//! Φ⁻¹ is Wichura's AS 241 (PPND16, Applied Statistics 37(3), 1988; relative
//! accuracy about 1e-16); Φ is `erfc` from `libm`.

use crate::format::number::parse_number;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use sha2::{Digest, Sha256};

/// A distribution, its parameters in the column's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    Normal {
        mean: f64,
        sd: f64,
    },
    Uniform {
        lo: f64,
        hi: f64,
    },
    Triangular {
        lo: f64,
        mode: f64,
        hi: f64,
    },
    LogNormal {
        median: f64,
        sigma_ln: f64,
    },
    TruncNormal {
        mean: f64,
        sd: f64,
        lo: f64,
        hi: f64,
    },
}

/// How the `N` samples of a row are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sampling {
    /// Independent draws.
    #[default]
    Random,
    /// Latin hypercube: one sample per equal-probability stratum per dimension.
    Lhs,
}

/// The seed used when a matrix has no `# seed:` directive.
pub const DEFAULT_SEED: u64 = 20_260_101;

/// A truncated normal must keep part of `MEAN ± TRUNCATION_SDS · SD`.
pub const TRUNCATION_SDS: f64 = 4.0;

/// Why a distribution cell could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct DistributionError {
    pub message: String,
    pub help: String,
}

pub const DISTRIBUTION_HELP: &str = "a distribution is `normal:MEAN:SD`, `uniform:LO:HI`, \
    `triangular:LO:MODE:HI`, `lognormal:MEDIAN:SIGMA_LN` or `truncnormal:MEAN:SD:LO:HI`, in the column's unit";

const NAMES: [(&str, usize); 5] = [
    ("normal", 2),
    ("uniform", 2),
    ("triangular", 3),
    ("lognormal", 2),
    ("truncnormal", 4),
];

fn kind(cell: &str) -> Option<(&'static str, usize, &str)> {
    let (name, rest) = cell.trim().split_once(':')?;
    let name = name.trim();
    NAMES
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|&(n, k)| (n, k, rest))
}

/// True when the cell holds a distribution.
pub fn is_distribution(cell: &str) -> bool {
    kind(cell).is_some()
}

/// Read a distribution cell and check its parameters.
pub fn parse(cell: &str) -> Result<Distribution, DistributionError> {
    let bad = |message: String| DistributionError {
        message,
        help: DISTRIBUTION_HELP.to_string(),
    };
    let Some((name, count, rest)) = kind(cell) else {
        return Err(bad(format!("`{}` is not a distribution", cell.trim())));
    };
    let fields: Vec<&str> = rest.split(':').map(str::trim).collect();
    if fields.len() != count {
        return Err(bad(format!(
            "`{name}` takes {count} parameters, got {}",
            fields.len()
        )));
    }
    let mut p = [0.0; 4];
    for (slot, f) in p.iter_mut().zip(&fields) {
        *slot = parse_number(f).filter(|v| v.is_finite()).ok_or_else(|| {
            bad(format!(
                "parameter `{f}` of `{name}` is not a finite number"
            ))
        })?;
    }
    let rule = |ok: bool, what: &str| -> Result<(), DistributionError> {
        if ok {
            Ok(())
        } else {
            Err(DistributionError {
                message: format!("`{name}` needs {what}"),
                help: DISTRIBUTION_HELP.to_string(),
            })
        }
    };
    let d = match name {
        "normal" => {
            rule(p[1] > 0.0, "SD > 0")?;
            Distribution::Normal {
                mean: p[0],
                sd: p[1],
            }
        }
        "uniform" => {
            rule(p[0] < p[1], "LO < HI")?;
            Distribution::Uniform { lo: p[0], hi: p[1] }
        }
        "triangular" => {
            rule(p[0] < p[2], "LO < HI")?;
            rule(p[0] <= p[1] && p[1] <= p[2], "LO ≤ MODE ≤ HI")?;
            Distribution::Triangular {
                lo: p[0],
                mode: p[1],
                hi: p[2],
            }
        }
        "lognormal" => {
            rule(p[0] > 0.0, "MEDIAN > 0")?;
            rule(p[1] > 0.0, "SIGMA_LN > 0")?;
            Distribution::LogNormal {
                median: p[0],
                sigma_ln: p[1],
            }
        }
        _ => {
            let (mean, sd, lo, hi) = (p[0], p[1], p[2], p[3]);
            rule(sd > 0.0, "SD > 0")?;
            rule(lo < hi, "LO < HI")?;
            rule(
                hi > mean - TRUNCATION_SDS * sd && lo < mean + TRUNCATION_SDS * sd,
                "the interval LO..HI to overlap MEAN ± 4 SD (otherwise it excludes the whole neighbourhood of the mean)",
            )?;
            Distribution::TruncNormal { mean, sd, lo, hi }
        }
    };
    Ok(d)
}

impl Distribution {
    /// The quantile function F⁻¹(u) for `u` in (0, 1).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * u,
            Distribution::Triangular { lo, mode, hi } => {
                let c = (mode - lo) / (hi - lo);
                if u < c {
                    lo + ((hi - lo) * (mode - lo) * u).sqrt()
                } else {
                    hi - ((hi - lo) * (hi - mode) * (1.0 - u)).sqrt()
                }
            }
            Distribution::LogNormal { median, sigma_ln } => {
                median * (sigma_ln * normal_quantile(u)).exp()
            }
            Distribution::TruncNormal { mean, sd, lo, hi } => {
                let z = truncated_standard_quantile((lo - mean) / sd, (hi - mean) / sd, u);
                (mean + sd * z).clamp(lo, hi)
            }
        }
    }

    /// The cumulative distribution function F(x) (for the sampled-vs-declared
    /// check): the inverse of [`Self::quantile`].
    pub fn cdf(&self, x: f64) -> f64 {
        let clamp = |v: f64| v.clamp(0.0, 1.0);
        match *self {
            Distribution::Normal { mean, sd } => normal_cdf((x - mean) / sd),
            Distribution::Uniform { lo, hi } => clamp((x - lo) / (hi - lo)),
            Distribution::Triangular { lo, mode, hi } => {
                if x <= lo {
                    0.0
                } else if x >= hi {
                    1.0
                } else if x <= mode {
                    (x - lo) * (x - lo) / ((hi - lo) * (mode - lo))
                } else {
                    1.0 - (hi - x) * (hi - x) / ((hi - lo) * (hi - mode))
                }
            }
            Distribution::LogNormal { median, sigma_ln } => {
                if x <= 0.0 {
                    0.0
                } else {
                    normal_cdf((x / median).ln() / sigma_ln)
                }
            }
            Distribution::TruncNormal { mean, sd, lo, hi } => {
                if x <= lo {
                    return 0.0;
                }
                if x >= hi {
                    return 1.0;
                }
                let (a, b, z) = ((lo - mean) / sd, (hi - mean) / sd, (x - mean) / sd);
                // Upper tails from the mirror image, where Φ keeps its
                // relative precision (as in the quantile).
                if a >= 0.0 {
                    let (pa, pb) = (normal_cdf(-a), normal_cdf(-b));
                    clamp((pa - normal_cdf(-z)) / (pa - pb))
                } else {
                    let (pa, pb) = (normal_cdf(a), normal_cdf(b));
                    clamp((normal_cdf(z) - pa) / (pb - pa))
                }
            }
        }
    }

    /// The cell as written back: `normal:10:2`.
    pub fn cell(&self) -> String {
        use crate::format::number::fmt_sig;
        match *self {
            Distribution::Normal { mean, sd } => {
                format!("normal:{}:{}", fmt_sig(mean), fmt_sig(sd))
            }
            Distribution::Uniform { lo, hi } => format!("uniform:{}:{}", fmt_sig(lo), fmt_sig(hi)),
            Distribution::Triangular { lo, mode, hi } => format!(
                "triangular:{}:{}:{}",
                fmt_sig(lo),
                fmt_sig(mode),
                fmt_sig(hi)
            ),
            Distribution::LogNormal { median, sigma_ln } => {
                format!("lognormal:{}:{}", fmt_sig(median), fmt_sig(sigma_ln))
            }
            Distribution::TruncNormal { mean, sd, lo, hi } => format!(
                "truncnormal:{}:{}:{}:{}",
                fmt_sig(mean),
                fmt_sig(sd),
                fmt_sig(lo),
                fmt_sig(hi)
            ),
        }
    }

    /// The distribution's mean and standard deviation (for checks).
    pub fn moments(&self) -> (f64, f64) {
        match *self {
            Distribution::Normal { mean, sd } => (mean, sd),
            Distribution::Uniform { lo, hi } => ((lo + hi) / 2.0, (hi - lo) / 12f64.sqrt()),
            Distribution::Triangular { lo, mode, hi } => (
                (lo + mode + hi) / 3.0,
                ((lo * lo + mode * mode + hi * hi - lo * mode - lo * hi - mode * hi) / 18.0).sqrt(),
            ),
            Distribution::LogNormal { median, sigma_ln } => {
                let s2 = sigma_ln * sigma_ln;
                let mean = median * (s2 / 2.0).exp();
                (mean, mean * (s2.exp() - 1.0).sqrt())
            }
            Distribution::TruncNormal { mean, sd, lo, hi } => {
                // Johnson, Kotz & Balakrishnan, Continuous Univariate
                // Distributions vol. 1 (2nd ed.), §10.1.
                let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
                let pdf = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
                let z = normal_cdf(b) - normal_cdf(a);
                let m = (pdf(a) - pdf(b)) / z;
                let v = 1.0 + (a * pdf(a) - b * pdf(b)) / z - m * m;
                (mean + sd * m, sd * v.sqrt())
            }
        }
    }
}

/// Quantile of the standard normal truncated to [a, b]. Both tails are
/// handled on the left side of the mean, where Φ has full relative precision.
fn truncated_standard_quantile(a: f64, b: f64, u: f64) -> f64 {
    if a >= 0.0 {
        return -truncated_standard_quantile(-b, -a, 1.0 - u);
    }
    let (pa, pb) = (normal_cdf(a), normal_cdf(b));
    normal_quantile(pa + u * (pb - pa)).clamp(a, b)
}

/// Standard normal CDF Φ(x) = erfc(−x/√2)/2.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Standard normal quantile Φ⁻¹(p), Wichura's AS 241 (PPND16), 0 < p < 1.
#[allow(clippy::excessive_precision)]
pub fn normal_quantile(p: f64) -> f64 {
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        let num = (((((((2.50908_09287_30122_6727e+3 * r + 3.34305_75583_58812_8105e+4) * r
            + 6.72657_70927_00870_0853e+4)
            * r
            + 4.59219_53931_54987_1457e+4)
            * r
            + 1.37316_93765_50946_1125e+4)
            * r
            + 1.97159_09503_06551_4427e+3)
            * r
            + 1.33141_66789_17843_7745e+2)
            * r
            + 3.38713_28727_96366_6080e+0)
            * q;
        let den = ((((((5.22649_52788_52854_5610e+3 * r + 2.87290_85735_72194_2674e+4) * r
            + 3.93078_95800_09271_0610e+4)
            * r
            + 2.12137_94301_58659_5867e+4)
            * r
            + 5.39419_60214_24751_1077e+3)
            * r
            + 6.87187_00749_20579_0830e+2)
            * r
            + 4.23133_30701_60091_1252e+1)
            * r
            + 1.0;
        return num / den;
    }
    let r = if q <= 0.0 { p } else { 1.0 - p };
    let r = (-r.ln()).sqrt();
    let x = if r <= 5.0 {
        let r = r - 1.6;
        let num = ((((((7.74545_01427_83414_07640e-4 * r + 2.27238_44989_26918_45833e-2) * r
            + 2.41780_72517_74506_11770e-1)
            * r
            + 1.27045_82524_52368_38258e+0)
            * r
            + 3.64784_83247_63204_60504e+0)
            * r
            + 5.76949_72214_60691_40550e+0)
            * r
            + 4.63033_78461_56545_29590e+0)
            * r
            + 1.42343_71107_49683_57734e+0;
        let den = ((((((1.05075_00716_44416_84324e-9 * r + 5.47593_80849_95344_94600e-4) * r
            + 1.51986_66563_61645_71966e-2)
            * r
            + 1.48103_97642_74800_74590e-1)
            * r
            + 6.89767_33498_51000_04550e-1)
            * r
            + 1.67638_48301_83803_84940e+0)
            * r
            + 2.05319_16266_37758_82187e+0)
            * r
            + 1.0;
        num / den
    } else {
        let r = r - 5.0;
        let num = ((((((2.01033_43992_92288_13265e-7 * r + 2.71155_55687_43487_57815e-5) * r
            + 1.24266_09473_88078_43860e-3)
            * r
            + 2.65321_89526_57612_30930e-2)
            * r
            + 2.96560_57182_85048_91230e-1)
            * r
            + 1.78482_65399_17291_33580e+0)
            * r
            + 5.46378_49111_64114_36990e+0)
            * r
            + 6.65790_46435_01103_77720e+0;
        let den = ((((((2.04426_31033_89939_78564e-15 * r + 1.42151_17583_16445_88870e-7) * r
            + 1.84631_83175_10054_68180e-5)
            * r
            + 7.86869_13114_56132_59100e-4)
            * r
            + 1.48753_61290_85061_48525e-2)
            * r
            + 1.36929_88092_27358_05310e-1)
            * r
            + 5.99832_20655_58879_37690e-1)
            * r
            + 1.0;
        num / den
    };
    if q < 0.0 { -x } else { x }
}

/// The generator of one parameter of one row (see the module docs); `domain`
/// keeps the streams of different uses apart (`casebook-samples\0` for the
/// draws, `casebook-correlation\0` for the rank scores of a correlation).
pub(crate) fn generator(
    domain: &[u8],
    seed: u64,
    row: &str,
    param: &str,
    stream: u64,
) -> ChaCha8Rng {
    let mut h = Sha256::new();
    h.update(domain);
    h.update(seed.to_le_bytes());
    h.update(row.as_bytes());
    h.update(b"\0");
    h.update(param.as_bytes());
    let mut rng = ChaCha8Rng::from_seed(h.finalize().into());
    rng.set_stream(stream);
    rng
}

/// A `u64` as a uniform number in the open interval (0, 1).
fn unit(x: u64) -> f64 {
    ((x >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A uniformly random permutation of `0..n`: Fisher–Yates (Durstenfeld
/// 1964), position i swapped with one of `0..=i`, from the last down.
pub(crate) fn permutation(rng: &mut ChaCha8Rng, n: usize) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = below(rng, i as u64 + 1) as usize;
        p.swap(i, j);
    }
    p
}

/// An unbiased integer in `0..m` (`m ≥ 1`): draws below 2⁶⁴ mod m are rejected.
pub(crate) fn below(rng: &mut ChaCha8Rng, m: u64) -> u64 {
    let reject = m.wrapping_neg() % m;
    loop {
        let x = rng.next_u64();
        if x >= reject {
            return x % m;
        }
    }
}

/// Which of the two independent samples of a parameter: the sample itself
/// (streams 0 and 1) or, for Sobol' indices, Saltelli's second matrix B
/// (streams 2 and 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    A,
    B,
}

impl Block {
    fn first_stream(self) -> u64 {
        match self {
            Block::A => 0,
            Block::B => 2,
        }
    }
}

/// The `n` uniforms in (0, 1) of one parameter of one row.
pub fn uniforms(seed: u64, row: &str, param: &str, n: usize, sampling: Sampling) -> Vec<f64> {
    uniforms_of(Block::A, seed, row, param, n, sampling)
}

/// [`uniforms`] of block `block`.
pub fn uniforms_of(
    block: Block,
    seed: u64,
    row: &str,
    param: &str,
    n: usize,
    sampling: Sampling,
) -> Vec<f64> {
    const DOMAIN: &[u8] = b"casebook-samples\0";
    let stream = block.first_stream();
    let mut draws = generator(DOMAIN, seed, row, param, stream);
    match sampling {
        Sampling::Random => (0..n).map(|_| unit(draws.next_u64())).collect(),
        Sampling::Lhs => {
            let strata = permutation(&mut generator(DOMAIN, seed, row, param, stream + 1), n);
            strata
                .iter()
                .map(|&s| {
                    ((s as f64 + unit(draws.next_u64())) / n as f64).min(1.0 - f64::EPSILON / 2.0)
                })
                .collect()
        }
    }
}

/// The `n` samples (in the column's unit) of one parameter of one row.
pub fn samples(
    dist: &Distribution,
    seed: u64,
    row: &str,
    param: &str,
    n: usize,
    sampling: Sampling,
) -> Vec<f64> {
    samples_of(Block::A, dist, seed, row, param, n, sampling)
}

/// [`samples`] of block `block`.
pub fn samples_of(
    block: Block,
    dist: &Distribution,
    seed: u64,
    row: &str,
    param: &str,
    n: usize,
    sampling: Sampling,
) -> Vec<f64> {
    uniforms_of(block, seed, row, param, n, sampling)
        .into_iter()
        .map(|u| dist.quantile(u))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample mean and SD each within 4 standard errors of the distribution's.
    fn check_moments(cell: &str, sampling: Sampling) {
        let d = parse(cell).unwrap();
        let n = 20_000;
        let x = samples(&d, 7, "row", "p", n, sampling);
        let (mu, sd) = d.moments();
        let m = x.iter().sum::<f64>() / n as f64;
        let s = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        let se_mean = sd / (n as f64).sqrt();
        // SE of the sample SD: sqrt((μ4/σ⁴ − 1) / (4n)) σ; the kurtosis is
        // estimated from the sample (log-normal's is large).
        let m4 = x.iter().map(|v| (v - m).powi(4)).sum::<f64>() / n as f64;
        let se_sd = ((m4 / s.powi(4) - 1.0) / (4.0 * n as f64)).sqrt() * sd;
        println!(
            "{cell} {sampling:?}: mean {m} vs {mu} (se {se_mean}), sd {s} vs {sd} (se {se_sd})"
        );
        assert!((m - mu).abs() < 4.0 * se_mean, "{cell}: mean {m} vs {mu}");
        assert!((s - sd).abs() < 4.0 * se_sd, "{cell}: sd {s} vs {sd}");
    }

    #[test]
    fn sample_moments_match_each_distribution() {
        for cell in [
            "normal:10:2",
            "uniform:-1:3",
            "triangular:0:1:4",
            "lognormal:2:0.5",
            "truncnormal:0:1:-1:2",
            "truncnormal:0:1:1.5:9",
        ] {
            check_moments(cell, Sampling::Random);
            check_moments(cell, Sampling::Lhs);
        }
    }

    #[test]
    fn the_cdf_inverts_the_quantile_for_every_distribution() {
        for cell in [
            "normal:10:2",
            "uniform:-1:3",
            "triangular:0:1:4",
            "triangular:0:0:4",
            "triangular:0:4:4",
            "lognormal:2:0.5",
            "truncnormal:0:1:-1:2",
            "truncnormal:0:1:1.5:9",
            "truncnormal:0:1:-9:-1.5",
        ] {
            let d = parse(cell).unwrap();
            for u in [1e-6, 0.01, 0.2, 0.5, 0.77, 0.99, 1.0 - 1e-6] {
                let x = d.quantile(u);
                let back = d.cdf(x);
                assert!((back - u).abs() < 1e-9, "{cell}: F(F⁻¹({u})) = {back}");
            }
            // Outside the support (or far in the tails) the CDF is 0 and 1.
            assert!(d.cdf(-1e9) < 1e-12 && d.cdf(1e9) > 1.0 - 1e-12, "{cell}");
        }
        // Published: Φ(1.959963984540054) = 0.975; a triangular CDF at its
        // mode is (mode − lo)/(hi − lo).
        assert!((parse("normal:0:1").unwrap().cdf(1.959963984540054) - 0.975).abs() < 1e-15);
        assert!((parse("triangular:0:1:4").unwrap().cdf(1.0) - 0.25).abs() < 1e-15);
        assert_eq!(parse("uniform:0:4").unwrap().cdf(1.0), 0.25);
        assert_eq!(parse("lognormal:2:0.5").unwrap().cdf(2.0), 0.5);
        assert_eq!(parse("lognormal:2:0.5").unwrap().cdf(0.0), 0.0);
    }

    #[test]
    fn cells_are_written_back_as_they_read() {
        for cell in [
            "normal:10:2",
            "uniform:-1:3",
            "triangular:0:1:4",
            "lognormal:2:0.5",
            "truncnormal:0:1:-1:2",
        ] {
            let d = parse(cell).unwrap();
            assert_eq!(d.cell(), cell);
            assert_eq!(parse(&d.cell()).unwrap(), d);
        }
    }

    #[test]
    fn permutations_are_uniform_fisher_yates() {
        // All 6 orders of 3 items, each about 1/6 of 6000 draws (SD 29);
        // Sattolo's variant (j in 0..i) gives only the 2 cyclic ones, and a
        // swap with any of 0..n the wrong frequencies.
        let mut rng = generator(b"test\0", 1, "r", "p", 0);
        let mut counts = std::collections::BTreeMap::new();
        for _ in 0..6000 {
            *counts.entry(permutation(&mut rng, 3)).or_insert(0) += 1;
        }
        assert_eq!(counts.len(), 6, "{counts:?}");
        assert!(
            counts.values().all(|&c| (850..1150).contains(&c)),
            "{counts:?}"
        );
        assert_eq!(permutation(&mut rng, 0), Vec::<usize>::new());
        assert_eq!(permutation(&mut rng, 1), vec![0]);
    }

    #[test]
    fn the_second_block_is_independent_of_the_first() {
        let a = uniforms_of(Block::A, 1, "r", "p", 1000, Sampling::Lhs);
        let b = uniforms_of(Block::B, 1, "r", "p", 1000, Sampling::Lhs);
        assert_ne!(a, b);
        assert_eq!(a, uniforms(1, "r", "p", 1000, Sampling::Lhs));
        // Both are hypercubes; their correlation is sampling noise only.
        let r = crate::stats::pearson(&a, &b).unwrap();
        assert!(r.abs() < 0.1, "{r}");
    }

    #[test]
    fn moments_fail_for_a_wrong_distribution() {
        // Negative case: samples of normal:10:2 tested against normal:10.2:2.
        let x = samples(
            &parse("normal:10:2").unwrap(),
            7,
            "row",
            "p",
            20_000,
            Sampling::Random,
        );
        let m = x.iter().sum::<f64>() / x.len() as f64;
        assert!((m - 10.2).abs() > 4.0 * 2.0 / (20_000f64).sqrt());
    }

    #[test]
    fn latin_hypercube_has_one_sample_per_stratum() {
        for n in [1usize, 2, 7, 1000] {
            for param in ["a", "b", "c"] {
                let u = uniforms(3, "r", param, n, Sampling::Lhs);
                let mut seen = vec![0u32; n];
                for v in &u {
                    assert!(*v > 0.0 && *v < 1.0);
                    seen[(v * n as f64) as usize] += 1;
                }
                assert!(seen.iter().all(|&c| c == 1), "n={n} {param}: {seen:?}");
            }
        }
        // Negative case: plain random sampling leaves strata empty.
        let u = uniforms(3, "r", "a", 1000, Sampling::Random);
        let mut seen = vec![0u32; 1000];
        for v in &u {
            seen[(v * 1000.0) as usize] += 1;
        }
        assert!(seen.iter().any(|&c| c != 1));
    }

    #[test]
    fn samples_depend_on_seed_row_and_parameter_only() {
        let a = uniforms(1, "r", "p", 10, Sampling::Random);
        assert_eq!(a, uniforms(1, "r", "p", 10, Sampling::Random));
        assert_eq!(a[..5], uniforms(1, "r", "p", 5, Sampling::Random)[..]);
        assert_ne!(a, uniforms(2, "r", "p", 10, Sampling::Random));
        assert_ne!(a, uniforms(1, "s", "p", 10, Sampling::Random));
        assert_ne!(a, uniforms(1, "r", "q", 10, Sampling::Random));
    }

    #[test]
    fn the_stream_is_the_documented_chacha8() {
        // ChaCha8 with key SHA-256("casebook-samples\0" ‖ 1u64 LE ‖ "r\0p"),
        // stream 0: the first u64, mapped as documented. Recomputing the
        // expected value independently from the documented derivation.
        let mut h = Sha256::new();
        h.update(b"casebook-samples\0\x01\0\0\0\0\0\0\0r\0p");
        let mut rng = ChaCha8Rng::from_seed(h.finalize().into());
        let x = rng.next_u64();
        let want = ((x >> 11) as f64 + 0.5) / 9007199254740992.0;
        assert_eq!(uniforms(1, "r", "p", 1, Sampling::Random)[0], want);
    }

    #[test]
    fn normal_quantile_inverts_erfc() {
        // Two independent implementations: AS 241 against libm's erfc.
        for &p in &[
            1e-300,
            1e-20,
            1e-6,
            0.00135,
            0.025,
            0.3,
            0.5,
            0.7,
            0.975,
            0.99865,
            1.0 - 1e-12,
        ] {
            let x = normal_quantile(p);
            let back = if x < 0.0 {
                normal_cdf(x)
            } else {
                1.0 - normal_cdf(x)
            };
            let want = if x < 0.0 { p } else { 1.0 - p };
            assert!(
                ((back - want) / want).abs() < 1e-12,
                "p={p}: {back} vs {want}"
            );
        }
        // Published value: Φ⁻¹(0.975) = 1.959963984540054 (e.g. Abramowitz & Stegun 26.2).
        assert!((normal_quantile(0.975) - 1.959963984540054).abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        for bad in [
            "normal:1:0",
            "normal:1:-1",
            "normal:1",
            "normal:1:2:3",
            "normal:a:1",
            "normal:1:inf",
            "uniform:2:2",
            "uniform:3:1",
            "triangular:0:5:4",
            "triangular:1:1:1",
            "lognormal:0:1",
            "lognormal:1:0",
            "truncnormal:0:1:2:1",
            "truncnormal:0:1:5:9",
            "truncnormal:0:1:-9:-4.5",
        ] {
            assert!(parse(bad).is_err(), "{bad} should be rejected");
        }
        for good in [
            "normal:1:1",
            "NORMAL: 1 : 1",
            "truncnormal:0:1:3.9:9",
            "triangular:0:0:1",
        ] {
            assert!(parse(good).is_ok(), "{good}");
        }
        assert!(
            !is_distribution("lin:0:1:3")
                && !is_distribution("3")
                && is_distribution("uniform:1:2")
        );
    }

    proptest::proptest! {
        #[test]
        fn truncated_samples_stay_inside_bounds(
            mean in -1e3f64..1e3,
            sd in 1e-3f64..1e2,
            a in -3.9f64..3.9,
            w in 1e-6f64..10.0,
            seed in 0u64..1000,
        ) {
            let lo = mean + a * sd;
            let hi = lo + w * sd;
            let d = parse(&format!("truncnormal:{mean}:{sd}:{lo}:{hi}")).unwrap();
            for x in samples(&d, seed, "r", "p", 64, Sampling::Lhs) {
                proptest::prop_assert!(x >= lo && x <= hi, "{x} outside [{lo}, {hi}]");
            }
        }
    }
}
