//! A verdict as the result cache stores it: one line of text that reads
//! back bit for bit.

use super::judgement::{BiasKnowledge, Judgement, Method};

/// A float as its bits, exactly.
fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn unbits(s: &str) -> Option<f64> {
    u64::from_str_radix(s, 16).ok().map(f64::from_bits)
}

fn opt_bits(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), bits)
}

fn unopt_bits(s: &str) -> Option<Option<f64>> {
    if s == "-" { Some(None) } else { unbits(s).map(Some) }
}

/// A verdict as the result cache stores it ([`super::cache`]): one line
/// of words, every float as its bits (read back exactly).
pub(super) fn cache_text(j: &Judgement, k: &BiasKnowledge) -> Option<String> {
    // Only a Monte Carlo's own verdict is cached: a table answer or a
    // note comes from elsewhere.
    if j.method != Method::MonteCarlo || j.table_marginal || j.note.is_some() {
        return None;
    }
    let mut w = vec![
        u8::from(j.pass).to_string(),
        bits(j.score),
        opt_bits(j.interval.map(|i| i.0)),
        opt_bits(j.interval.map(|i| i.1)),
        j.runs.to_string(),
        u8::from(j.settled).to_string(),
        u8::from(j.undecided).to_string(),
        j.worst_state.to_string(),
        j.diverged_runs.to_string(),
        opt_bits(j.spread),
    ];
    for v in [k.accel_rmse, k.accel_sigma, k.gyro_rmse, k.gyro_sigma] {
        w.extend(v.iter().map(|&x| bits(x)));
    }
    Some(w.join(" "))
}

/// A worst state's name as the static name the scores use.
fn state_name(s: &str) -> Option<&'static str> {
    crate::mc::score::STATE_NAMES.iter().copied().find(|n| *n == s)
}

pub(super) fn from_cache_text(line: &str) -> Option<(Judgement, BiasKnowledge)> {
    let w: Vec<&str> = line.split(' ').collect();
    if w.len() != 10 + 12 {
        return None;
    }
    let flag = |s: &str| match s {
        "0" => Some(false),
        "1" => Some(true),
        _ => None,
    };
    let interval = match (unopt_bits(w[2])?, unopt_bits(w[3])?) {
        (Some(a), Some(b)) => Some((a, b)),
        (None, None) => None,
        _ => return None,
    };
    let f3 = |at: usize| -> Option<[f64; 3]> { Some([unbits(w[at])?, unbits(w[at + 1])?, unbits(w[at + 2])?]) };
    let j = Judgement {
        pass: flag(w[0])?,
        score: unbits(w[1])?,
        interval,
        runs: w[4].parse().ok()?,
        settled: flag(w[5])?,
        undecided: flag(w[6])?,
        worst_state: state_name(w[7])?,
        diverged_runs: w[8].parse().ok()?,
        spread: unopt_bits(w[9])?,
        method: Method::MonteCarlo,
        table_marginal: false,
        note: None,
    };
    let k = BiasKnowledge {
        accel_rmse: f3(10)?,
        accel_sigma: f3(13)?,
        gyro_rmse: f3(16)?,
        gyro_sigma: f3(19)?,
    };
    Some((j, k))
}

#[cfg(test)]
mod tests {
    use super::{BiasKnowledge, Judgement, Method, cache_text, from_cache_text};

    #[test]
    fn a_verdict_reads_back_from_its_cache_text_bit_for_bit() {
        let j = Judgement {
            pass: true,
            score: 1.234_567_890_123_456_7,
            interval: Some((0.9, 1.6)),
            runs: 32,
            settled: true,
            undecided: false,
            worst_state: "bg_z",
            diverged_runs: 0,
            spread: Some(0.1),
            method: Method::MonteCarlo,
            table_marginal: false,
            note: None,
        };
        let k = BiasKnowledge {
            accel_rmse: [1e-3, 2e-3, f64::NAN],
            accel_sigma: [1.0; 3],
            gyro_rmse: [1e-5; 3],
            gyro_sigma: [f64::INFINITY; 3],
        };
        let bits = |x: &BiasKnowledge| {
            [x.accel_rmse, x.accel_sigma, x.gyro_rmse, x.gyro_sigma]
                .concat()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        let (j2, k2) = from_cache_text(&cache_text(&j, &k).unwrap()).unwrap();
        assert_eq!(j2, j);
        assert_eq!(bits(&k2), bits(&k));
        // A diverged point (no interval, no spread) too.
        let d = Judgement {
            pass: false,
            interval: None,
            spread: None,
            diverged_runs: 3,
            ..j.clone()
        };
        assert_eq!(from_cache_text(&cache_text(&d, &k).unwrap()).unwrap().0, d);
        // A table answer or a noted one is never stored; a word short, an
        // unknown state or a bad flag is not read.
        assert!(
            cache_text(
                &Judgement {
                    method: Method::Table,
                    ..j.clone()
                },
                &k
            )
            .is_none()
        );
        assert!(
            cache_text(
                &Judgement {
                    note: Some("x".into()),
                    ..j.clone()
                },
                &k
            )
            .is_none()
        );
        let text = cache_text(&j, &k).unwrap();
        assert!(from_cache_text(text.rsplit_once(' ').unwrap().0).is_none());
        assert!(from_cache_text(&text.replace("bg_z", "bg_q")).is_none());
        assert!(from_cache_text(&format!("2{}", &text[1..])).is_none());
    }
}
