//! Truth motion described as data: a start state and a list of motion
//! segments (written as a motion script, [`super::script`]), rendered into
//! a smooth [`Profile`].
//!
//! Each segment changes speed, heading and climb rate by given amounts
//! over its duration. The rate of each change follows a trapezoid whose
//! corners are raised-cosine ramps, so acceleration, jerk and angular rate
//! are continuous (the kinematics derived from the profile are physical).
//! Attitude follows from the vehicle: a car points along its velocity
//! (level road: roll = pitch = 0); a multirotor tilts its thrust axis to
//! produce its acceleration against gravity and linear drag (pitch tied to
//! speed, bank in turns), yaw along the course; a fixed wing flies along
//! its velocity and banks into its turns.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::motion::profile::{Profile, ProfileRow};
use crate::sim::earth::{DEG_TO_RAD, radii_of_curvature};

/// One motion segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Duration (s).
    pub duration: f64,
    /// Change of horizontal speed (m/s).
    pub d_speed: f64,
    /// Change of heading (rad, clockwise seen from above).
    pub d_heading: f64,
    /// Change of climb rate (m/s, up positive).
    pub d_climb: f64,
    /// Length of each raised-cosine ramp of the rate profile (s).
    pub ramp: f64,
}

impl Segment {
    /// Constant motion for `duration` seconds.
    pub const fn hold(duration: f64) -> Segment {
        Segment {
            duration,
            d_speed: 0.0,
            d_heading: 0.0,
            d_climb: 0.0,
            ramp: 0.0,
        }
    }
    /// Change speed by `d_speed` over `duration`.
    pub const fn speed(duration: f64, d_speed: f64, ramp: f64) -> Segment {
        Segment {
            duration,
            d_speed,
            d_heading: 0.0,
            d_climb: 0.0,
            ramp,
        }
    }
    /// Turn by `d_heading_deg` degrees over `duration`.
    pub fn turn(duration: f64, d_heading_deg: f64, ramp: f64) -> Segment {
        Segment {
            duration,
            d_speed: 0.0,
            d_heading: d_heading_deg * DEG_TO_RAD,
            d_climb: 0.0,
            ramp,
        }
    }
    /// The same segment with a climb-rate change added.
    pub const fn climbing(mut self, d_climb: f64) -> Segment {
        self.d_climb = d_climb;
        self
    }
}

/// How attitude follows from motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Vehicle {
    /// Body x along the velocity, no roll.
    Car,
    /// Thrust along body -z; `drag` is the linear drag coefficient (1/s).
    Multirotor { drag: f64 },
    /// Body x along the velocity (no wind, no angle of attack: pitch is
    /// the flight-path angle), banked for a coordinated turn:
    /// tan(roll) = speed x turn rate / g.
    FixedWing,
}

/// A scenario: where it starts, how it moves, how it is sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSpec {
    pub name: String,
    pub lat: f64,
    pub lon: f64,
    pub h: f64,
    pub speed: f64,
    pub heading: f64,
    pub climb: f64,
    pub vehicle: Vehicle,
    pub rate_hz: f64,
    pub segments: Vec<Segment>,
}

/// Integral over [0, t] of the unit-height trapezoid with raised-cosine
/// ramps of length `tau` on a segment of length `dur`.
fn shape_integral(t: f64, dur: f64, tau: f64) -> f64 {
    let ramp = |s: f64| {
        if tau > 0.0 {
            0.5 * s - tau / (2.0 * PI) * (PI * s / tau).sin()
        } else {
            0.0
        }
    };
    let t = t.clamp(0.0, dur);
    if t <= tau {
        ramp(t)
    } else if t <= dur - tau {
        ramp(tau) + (t - tau)
    } else {
        (dur - tau) - ramp(dur - t)
    }
}

/// The unit-height trapezoid itself.
fn shape(t: f64, dur: f64, tau: f64) -> f64 {
    let t = t.clamp(0.0, dur);
    let r = |s: f64| 0.5 * (1.0 - (PI * s / tau).cos());
    if tau > 0.0 && t < tau {
        r(t)
    } else if tau > 0.0 && t > dur - tau {
        r(dur - t)
    } else {
        1.0
    }
}

/// The motion state at one instant.
#[derive(Clone, Copy, Debug)]
struct State {
    speed: f64,
    heading: f64,
    climb: f64,
    accel: f64,
    heading_rate: f64,
    climb_accel: f64,
}

impl MotionSpec {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    fn state(&self, t: f64) -> State {
        let mut st = State {
            speed: self.speed,
            heading: self.heading,
            climb: self.climb,
            accel: 0.0,
            heading_rate: 0.0,
            climb_accel: 0.0,
        };
        let mut t0 = 0.0;
        for seg in &self.segments {
            let tau = seg.ramp.min(0.5 * seg.duration);
            let area = seg.duration - tau;
            let local = t - t0;
            if local <= 0.0 {
                break;
            }
            // A finished segment contributes its whole change: the integral
            // at its end is its area exactly, so skip the ramp's sine.
            let frac = if local >= seg.duration {
                1.0
            } else {
                shape_integral(local, seg.duration, tau) / area
            };
            st.speed += seg.d_speed * frac;
            st.heading += seg.d_heading * frac;
            st.climb += seg.d_climb * frac;
            if local < seg.duration {
                let s = shape(local, seg.duration, tau) / area;
                st.accel = seg.d_speed * s;
                st.heading_rate = seg.d_heading * s;
                st.climb_accel = seg.d_climb * s;
                break;
            }
            t0 += seg.duration;
        }
        st
    }

    /// Render the scenario as a profile sampled at `rate_hz`: every row's
    /// motion state, velocity and attitude on its own (in parallel, the
    /// same at any thread count), then the curvilinear position integrated
    /// along them in order.
    pub fn render(&self) -> Profile {
        use rayon::prelude::*;
        let dt = 1.0 / self.rate_hz;
        let n = (self.duration() * self.rate_hz).round() as usize + 1;
        let motion: Vec<(f64, Vector3<f64>, Vector3<f64>)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let t = i as f64 / self.rate_hz;
                let st = self.state(t);
                let (sin_psi, cos_psi) = st.heading.sin_cos();
                let v_eb_n = Vector3::new(st.speed * cos_psi, st.speed * sin_psi, -st.climb);
                let a_n = Vector3::new(
                    st.accel * cos_psi - st.speed * st.heading_rate * sin_psi,
                    st.accel * sin_psi + st.speed * st.heading_rate * cos_psi,
                    -st.climb_accel,
                );
                (t, v_eb_n, self.attitude(&st, &v_eb_n, &a_n))
            })
            .collect();
        let mut rows = Vec::with_capacity(n);
        let (mut lat, mut lon, mut h) = (self.lat, self.lon, self.h);
        let mut prev_v: Option<Vector3<f64>> = None;
        for &(t, v_eb_n, eul_nb) in &motion {
            if let Some(pv) = prev_v {
                // Trapezoidal integration of the curvilinear position.
                let vm = 0.5 * (pv + v_eb_n);
                let (r_n, r_e) = radii_of_curvature(lat);
                h -= vm.z * dt;
                lat += vm.x / (r_n + h) * dt;
                lon += vm.y / ((r_e + h) * lat.cos()) * dt;
            }
            prev_v = Some(v_eb_n);
            rows.push(ProfileRow {
                t,
                lat,
                lon,
                h,
                v_eb_n,
                eul_nb,
            });
        }
        Profile { rows }
    }

    fn attitude(&self, st: &State, v_eb_n: &Vector3<f64>, a_n: &Vector3<f64>) -> Vector3<f64> {
        let yaw = wrap_pi(st.heading);
        match self.vehicle {
            Vehicle::Car => Vector3::new(0.0, st.climb.atan2(st.speed.max(1e-3)), yaw),
            Vehicle::Multirotor { drag } => {
                // Thrust per unit mass T = a - g + drag v (NED, g down).
                let g = 9.81;
                let thrust = Vector3::new(
                    a_n.x + drag * v_eb_n.x,
                    a_n.y + drag * v_eb_n.y,
                    a_n.z - g + drag * v_eb_n.z,
                );
                let u = -thrust / thrust.norm(); // body z axis in NED
                let (sin_psi, cos_psi) = st.heading.sin_cos();
                let u_f = u.x * cos_psi + u.y * sin_psi;
                let u_r = -u.x * sin_psi + u.y * cos_psi;
                let roll = (-u_r).clamp(-1.0, 1.0).asin();
                let pitch = u_f.atan2(u.z);
                Vector3::new(roll, pitch, yaw)
            }
            Vehicle::FixedWing => {
                // Coordinated turn: lift tilted to supply the centripetal
                // acceleration v psi_dot (no sideslip).
                let g = 9.81;
                let roll = (st.speed * st.heading_rate / g).atan();
                Vector3::new(roll, st.climb.atan2(st.speed.max(1e-3)), yaw)
            }
        }
    }
}

fn wrap_pi(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}
