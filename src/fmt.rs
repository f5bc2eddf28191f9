//! Number formatting, all of it in one place: for output files the
//! shortest round-trip digits in a `%g`-like layout ([`fmt_g`]: fixed for
//! moderate exponents, `e-06` style otherwise, so every value written reads
//! back to the identical double); for people four or three significant
//! digits ([`g`], [`g3`]); for advice two, rounded towards passing
//! ([`sig2_down`], [`sig2`]); [`clean`] for a datasheet's figure after unit
//! round trips; [`concat()`] for the constant lists of names.

/// Format `x` with the shortest digits that round-trip, `%g` style.
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() { "-0".into() } else { "0".into() };
    }
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "Inf".into()
        } else {
            "-Inf".into()
        };
    }
    let e = format!("{x:e}"); // shortest round-trip mantissa, e.g. "4.6861481352739149e-6"
    let (mant, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-5..17).contains(&exp) {
        format!("{x}")
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    }
}

/// Three significant digits (a score: its spread is a few percent).
pub fn g3(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    g(format!("{v:.2e}").parse().unwrap_or(v))
}

/// Four significant digits, plain where readable.
pub fn g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    let t = format!("{v:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// `x` rounded down to two significant digits (a limit: towards passing).
pub fn sig2_down(x: f64) -> f64 {
    if !x.is_finite() || x <= 0.0 {
        return x;
    }
    let e = x.log10().floor() as i32 - 1;
    let m = (x / 10f64.powi(e) * (1.0 + 1e-12)).floor();
    format!("{m}e{e}").parse().unwrap_or(x)
}

/// `x` to two significant digits (a factor).
pub fn sig2(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.1e}").parse().unwrap_or(x)
}

/// `x` to three significant digits (an edge's end: two digits move a
/// value by up to 5 %, half a rung of the 1.1x ladder the edge lies
/// between, enough to carry a passing end onto a failing value).
pub fn sig3(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.2e}").parse().unwrap_or(x)
}

/// `x` without float noise (15 significant digits): the datasheet's own
/// figures after unit round trips, e.g. 20.000000000000004 -> 20.
pub fn clean(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// `s` cut to at most `n` characters, with "..." where cut (for echoing
/// a bad line in a message).
pub fn clip(s: &str, n: usize) -> String {
    match s.char_indices().nth(n) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

/// Three arrays one after the other, in a constant: the lists of names
/// (table columns, datasheet keys) that share a run of them.
pub const fn concat<T: Copy, const A: usize, const B: usize, const C: usize, const N: usize>(
    a: [T; A],
    b: [T; B],
    c: [T; C],
) -> [T; N] {
    assert!(A + B + C == N && A > 0, "concat: N must be A + B + C, A above 0");
    let mut out = [a[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = if i < A {
            a[i]
        } else if i < A + B {
            b[i - A]
        } else {
            c[i - A - B]
        };
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{clean, fmt_g, g, sig2, sig2_down, sig3};

    #[test]
    fn round_trips_and_layout() {
        for &x in &[
            4.686148135273915e-06,
            0.1,
            1e-7,
            -3.5e20,
            123456.789,
            6378137.0,
            2.0f64.sqrt(),
        ] {
            assert_eq!(fmt_g(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(fmt_g(4.686148135273915e-06), "4.686148135273915e-06");
        assert_eq!(fmt_g(0.5), "0.5");
        assert_eq!(fmt_g(-0.0), "-0");
    }

    #[test]
    fn numbers_for_people() {
        assert_eq!(g(149.8983), "149.9");
        assert_eq!(g(0.6796), "0.6796");
        assert_eq!(g(20.0), "20");
        assert_eq!(g(1.0e-5), "1.000e-5");
        assert_eq!(sig2_down(2.2999), 2.2);
        assert_eq!(sig2_down(0.0019283), 0.0019);
        assert_eq!(sig2_down(134.9), 130.0);
        assert_eq!(sig2_down(2.0), 2.0);
        assert_eq!(sig2(10.46), 10.0);
        assert_eq!(sig2(1.96), 2.0);
        assert_eq!(sig3(1.1649), 1.16);
        assert_eq!(sig3(0.0012345), 0.00123);
        assert_eq!(clean(20.000000000000004), 20.0);
        assert_eq!(clean(0.1 + 0.2), 0.3);
    }

    #[test]
    fn concat_keeps_the_order() {
        const X: [u8; 6] = super::concat([1], [2, 3], [4, 5, 6]);
        assert_eq!(X, [1, 2, 3, 4, 5, 6]);
    }
}
