//! The figures as read to the 1-sigma SDs of a Monte Carlo point: '±'
//! figures divided by `sigma` (noise densities are RMS figures and are
//! not), the grade resolved, each figure left out set to its tactical
//! value (method.md §3) and recorded with its grade's typical value, and
//! the assumption texts the reports print.

use std::path::Path;

use super::sections::Figures;
use super::{Datasheet, Grade, LeftOut, Missing};
use crate::mc::point::{ACCEL_QUANT, ErrorSds, GYRO_QUANT, Level};

/// A checked file's figures as a [`Datasheet`].
pub(super) fn to_datasheet(f: Figures, path: &Path) -> Datasheet {
    let sigma = f.sigma;
    let mut notes = f.notes;
    let gyro_bias = f.gyro_bias / sigma;
    let (grade, grade_given) = Grade::resolve(f.grade, f.calibrated, gyro_bias.max());
    // Zero figures: no real sensor has none (judged as given, an ideal
    // sensor).
    for (field, x) in [
        ("accelerometer.bias", f.accel_bias.max()),
        ("accelerometer.noise", f.accel_noise.max()),
        ("gyroscope.bias", gyro_bias.max()),
        ("gyroscope.noise", f.gyro_noise.max()),
    ] {
        if x == 0.0 {
            notes.push(format!(
                "{field} is 0: no real sensor has none; judged as given (an ideal {})",
                if field.starts_with("acc") {
                    "accelerometer"
                } else {
                    "gyro"
                }
            ));
        }
    }
    let (typ_a, typ_g) = grade.typical();
    let mut sds = ErrorSds {
        accel_bias: f.accel_bias / sigma,
        gyro_bias,
        accel_noise: f.accel_noise.max(),
        gyro_noise: f.gyro_noise.max(),
        // Each higher-order figure is set below, given or left out.
        accel_ho: Level::Tactical.accel(),
        gyro_ho: Level::Tactical.gyro(),
        accel_quant: ACCEL_QUANT,
        gyro_quant: GYRO_QUANT,
    };
    let mut missing = Vec::new();
    for (figure, given) in LeftOut::ALL.into_iter().zip(f.higher_order) {
        let v = match given {
            Some(x) => x / sigma,
            None => {
                let m = Missing {
                    figure,
                    favourable: figure.tactical(),
                    typical: figure.of(&typ_a, &typ_g),
                };
                missing.push(m);
                m.favourable
            }
        };
        figure.set(&mut sds, v);
    }
    let assumptions = missing
        .iter()
        .map(|m| {
            if m.typical == m.favourable {
                format!(
                    "{} not given: assumed {} (tactical grade, docs/method.md §3)",
                    m.field(),
                    m.favourable_text()
                )
            } else {
                format!(
                    "{} not given: judged at {} (tactical grade, the most favourable, docs/method.md §3) and at {} (typical {} grade)",
                    m.field(),
                    m.favourable_text(),
                    m.typical_text(),
                    grade.name()
                )
            }
        })
        .collect();
    Datasheet {
        file: path.to_path_buf(),
        name: f.name,
        source: f.source,
        sigma,
        sds,
        array: f.array,
        grade,
        grade_given,
        calibrated: f.calibrated,
        missing,
        assumptions,
        notes,
        written: f.written,
    }
}
