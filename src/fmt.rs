//! Number formatting for output files: shortest round-trip digits in a
//! `%g`-like layout (fixed for moderate exponents, `e-06` style otherwise),
//! so every value written reads back to the identical double.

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

/// `s` cut to at most `n` characters, with "..." where cut (for echoing
/// a bad line in a message).
pub fn clip(s: &str, n: usize) -> String {
    match s.char_indices().nth(n) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_g;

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
}
