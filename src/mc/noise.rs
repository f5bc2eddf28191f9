//! The IMU's white-noise draws for `L` runs in lockstep: one Xoshiro256++
//! stream per run, held in structure-of-arrays form so that all lanes
//! advance together in SIMD registers, and standard normal variates by the
//! ziggurat method (Marsaglia & Tsang, "The ziggurat method for generating
//! random variables", J. Stat. Software 5(8), 2000, with 1024 layers), whose
//! common case (99.57 % of draws; 98.5 % with their 256) is a table look-up
//! and a multiply.
//!
//! A lane's variates depend only on its own two streams: every variate's
//! candidate takes exactly one draw of the lane's main stream (so all lanes
//! advance together, with no branches), and the rare candidates the fast
//! path cannot settle are finished, in order, from the lane's second
//! ("repair") stream: the ziggurat's wedge and tail tests and any fresh
//! candidates. Run i's noise is therefore the same whatever the lane width
//! or thread count. Xoshiro256++ is
//! Blackman & Vigna's generator ("Scrambled linear pseudorandom number
//! generators", ACM TOMS 47(4), 2021), written out here for the lanes and
//! tested against `rand_xoshiro` for the same seed.

use std::sync::OnceLock;

/// Normals drawn per IMU epoch: accelerometer x, y, z, gyro x, y, z.
/// method.md §2 "Reproducibility" (the draw order).
pub const PER_EPOCH: usize = 6;
/// IMU epochs drawn per refill of the buffer.
/// method.md §2 "Reproducibility": the block size is part of the pinned stream (an engineering
/// choice: a refill's cost spread over 64 epochs).
pub const BLOCK: usize = 64;

/// SplitMix64 (Steele, Lea & Flood 2014): the output step.
#[inline]
pub fn splitmix64_mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// method.md §2 "Reproducibility" (the 64-bit golden ratio of SplitMix64, Steele et al. 2014).
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The Xoshiro256++ state that `rand_xoshiro`'s `seed_from_u64(key)` makes:
/// four successive SplitMix64 outputs from `key`.
pub fn xoshiro_state(key: u64) -> [u64; 4] {
    let mut z = key;
    std::array::from_fn(|_| {
        z = z.wrapping_add(GOLDEN);
        splitmix64_mix(z)
    })
}

/// The ziggurat's tables: layer edges x_i (decreasing, x_N = 0) and
/// f(x_i) = exp(-x_i^2 / 2).
struct Tables {
    x: [f64; LAYERS + 1],
    f: [f64; LAYERS + 1],
    /// (x_i, x_{i+1}) side by side: the fast path's two look-ups in one.
    pair: [[f64; 2]; LAYERS],
}

/// Layers of the ziggurat: the low 10 bits of a draw pick one.
/// Marsaglia & Tsang, "The ziggurat method", J. Stat. Softw. 5(8), 2000 (method.md §2).
const LAYERS: usize = 1024;
const LAYER_MASK: u64 = LAYERS as u64 - 1;
/// Right edge of the last layer for 1024 layers, and the common area of
/// each layer, V = R f(R) + the tail beyond R (Marsaglia & Tsang 2000,
/// section 2; R solved so the recurrence closes at f(0) = 1, tested).
/// Marsaglia & Tsang (2000), the 1024-layer table's r and v (method.md §2).
const R: f64 = 4.038_849_846_109_505;
const V: f64 = 0.001_226_324_646_353_085_2;

fn pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp()
}

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        let mut x = [0.0; LAYERS + 1];
        x[0] = V / pdf(R);
        x[1] = R;
        for i in 2..LAYERS {
            x[i] = (-2.0 * (V / x[i - 1] + pdf(x[i - 1])).ln()).sqrt();
        }
        x[LAYERS] = 0.0;
        let f = std::array::from_fn(|i| pdf(x[i]));
        let pair = std::array::from_fn(|i| [x[i], x[i + 1]]);
        Tables { x, f, pair }
    })
}

/// `L` independent Xoshiro256++ streams and a buffer of their normals,
/// [`BLOCK`] epochs at a time.
#[derive(Clone, Debug)]
pub struct NormalLanes<const L: usize> {
    /// The main streams, structure of arrays (`s[word][lane]`).
    s: [[u64; L]; 4],
    /// The repair streams, one state per lane.
    repair: [[u64; 4]; L],
    buf: Box<Buffer<L>>,
    next: usize,
}

/// A block of variates (where the fast path left a candidate open, its
/// slot says so in `open` until [`repair`] settles it)
/// and the main-stream draws behind them.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
struct Buffer<const L: usize> {
    z: [[[f64; L]; PER_EPOCH]; BLOCK],
    bits: [[[u64; L]; PER_EPOCH]; BLOCK],
    /// Per slot, bit l set where lane l was left open (so [`repair`]
    /// visits only those).
    open: [[u64; PER_EPOCH]; BLOCK],
}

/// Mixed into a lane's key for its repair stream.
/// method.md §2 "Reproducibility" (the bytes spell "repair").
const REPAIR_STREAM: u64 = 0x7265_7061_6972;

impl<const L: usize> NormalLanes<L> {
    /// Lane l's stream is Xoshiro256++ seeded as `seed_from_u64(keys[l])`.
    pub fn new(keys: [u64; L]) -> Self {
        let states = keys.map(xoshiro_state);
        NormalLanes {
            s: std::array::from_fn(|w| std::array::from_fn(|l| states[l][w])),
            repair: keys.map(|k| xoshiro_state(splitmix64_mix(k ^ REPAIR_STREAM))),
            buf: Box::new(Buffer {
                z: [[[0.0; L]; PER_EPOCH]; BLOCK],
                bits: [[[0; L]; PER_EPOCH]; BLOCK],
                open: [[0; PER_EPOCH]; BLOCK],
            }),
            next: BLOCK,
        }
    }

    /// The next epoch's unit normals, one per lane for each of the
    /// [`PER_EPOCH`] noise channels.
    #[inline]
    pub fn epoch(&mut self, simd: crate::sim::lanes::Simd) -> &[[f64; L]; PER_EPOCH] {
        if self.next == BLOCK {
            let buf = &mut *self.buf;
            fill_dispatch(simd, &mut self.s, &mut buf.z, &mut buf.bits, &mut buf.open);
            repair(&mut self.repair, buf);
            self.next = 0;
        }
        self.next += 1;
        &self.buf.z[self.next - 1]
    }
}

crate::sim::lanes::simd_copies! {
    fn fill_dispatch<const L: usize>(
        s: &mut [[u64; L]; 4],
        z: &mut [[[f64; L]; PER_EPOCH]; BLOCK],
        bits: &mut [[[u64; L]; PER_EPOCH]; BLOCK],
        open: &mut [[u64; PER_EPOCH]; BLOCK],
    ) => fill
}

/// One Xoshiro256++ step on every lane, each operation across all lanes
/// before the next, so that each becomes vector instructions.
#[inline(always)]
fn next_u64<const L: usize>(s: &mut [[u64; L]; 4]) -> [u64; L] {
    let [s0, s1, s2, s3] = *s;
    let mut out = [0u64; L];
    let (mut n0, mut n1, mut n2, mut n3) = ([0u64; L], [0u64; L], [0u64; L], [0u64; L]);
    for l in 0..L {
        let sum = s0[l].wrapping_add(s3[l]);
        out[l] = sum.rotate_left(23).wrapping_add(s0[l]);
    }
    for l in 0..L {
        let t = s1[l] << 17;
        let x2 = s2[l] ^ s0[l];
        let x3 = s3[l] ^ s1[l];
        n1[l] = s1[l] ^ x2;
        n0[l] = s0[l] ^ x3;
        n2[l] = x2 ^ t;
        n3[l] = x3.rotate_left(45);
    }
    *s = [n0, n1, n2, n3];
    out
}

/// One step of a single Xoshiro256++ state.
#[inline]
fn next_u64_one(s: &mut [u64; 4]) -> u64 {
    let [s0, s1, s2, s3] = *s;
    let out = s0.wrapping_add(s3).rotate_left(23).wrapping_add(s0);
    let t = s1 << 17;
    let s2 = s2 ^ s0;
    let s3 = s3 ^ s1;
    *s = [s0 ^ s3, s1 ^ s2, s2 ^ t, s3.rotate_left(45)];
    out
}

/// A uniform in [-1, 1) from the top 52 bits, by bit assembly (an f64 in
/// [1, 2)), which vectorizes where an integer conversion would not. The
/// layer index uses the low 10 bits, so the two are independent.
#[inline(always)]
fn symmetric_unit(bits: u64) -> f64 {
    let one_two = f64::from_bits((bits >> 12) | 0x3FF0_0000_0000_0000);
    2.0 * one_two - 3.0
}

/// A uniform in (0, 1] from 53 bits.
#[inline(always)]
fn open_unit(bits: u64) -> f64 {
    (((bits >> 11) + 1) as f64) * (1.0 / 9_007_199_254_740_992.0)
}

/// The fast path for every lane at once: each variate's candidate from one
/// main-stream draw; where it falls outside its layer's inner rectangle
/// the lane's bit in the slot's `open` mask is set (for [`repair`]).
#[inline(always)]
fn fill<const L: usize>(
    s: &mut [[u64; L]; 4],
    z: &mut [[[f64; L]; PER_EPOCH]; BLOCK],
    bits: &mut [[[u64; L]; PER_EPOCH]; BLOCK],
    open: &mut [[u64; PER_EPOCH]; BLOCK],
) {
    const { assert!(L <= 64, "one bit per lane in a u64") };
    let t = tables();
    let mut state = *s;
    for ((ze, be), oe) in z.iter_mut().zip(bits.iter_mut()).zip(open.iter_mut()) {
        for ((zc, bc), oc) in ze.iter_mut().zip(be.iter_mut()).zip(oe.iter_mut()) {
            let b = next_u64(&mut state);
            *bc = b;
            let mut mask = 0u64;
            for l in 0..L {
                let [edge, inner] = t.pair[(b[l] & LAYER_MASK) as usize];
                let x = symmetric_unit(b[l]) * edge;
                let inside = x.abs() < inner;
                zc[l] = x;
                mask |= u64::from(!inside) << l;
            }
            *oc = mask;
        }
    }
    *s = state;
}

/// Settle every candidate [`fill`] left open, in slot order, each from its
/// lane's repair stream (so each lane's repairs happen in its own order).
#[inline]
fn repair<const L: usize>(streams: &mut [[u64; 4]; L], buf: &mut Buffer<L>) {
    let t = tables();
    for ((ze, be), oe) in buf.z.iter_mut().zip(&buf.bits).zip(&buf.open) {
        for ((zc, bc), &open) in ze.iter_mut().zip(be).zip(oe) {
            let mut m = open;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                zc[l] = slow(&mut streams[l], bc[l], t);
                m &= m - 1;
            }
        }
    }
}

/// The ziggurat's rare cases for a candidate `bits` outside its layer's
/// inner rectangle: the wedge test, the tail beyond R, or a fresh
/// candidate, drawing from `stream`.
fn slow(stream: &mut [u64; 4], mut bits: u64, t: &Tables) -> f64 {
    loop {
        let i = (bits & LAYER_MASK) as usize;
        let u = symmetric_unit(bits);
        let x = u * t.x[i];
        if x.abs() < t.x[i + 1] {
            return x;
        }
        if i == 0 {
            // The tail beyond R (Marsaglia 1964).
            loop {
                let a = -open_unit(next_u64_one(stream)).ln() / R;
                let b = -open_unit(next_u64_one(stream)).ln();
                if 2.0 * b >= a * a {
                    return if u < 0.0 { -(R + a) } else { R + a };
                }
            }
        }
        // The wedge between layers i and i + 1.
        let y = t.f[i] + open_unit(next_u64_one(stream)) * (t.f[i + 1] - t.f[i]);
        if y < pdf(x) {
            return x;
        }
        bits = next_u64_one(stream);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::lanes::Simd;
    use rand_xoshiro::Xoshiro256PlusPlus;
    use rand_xoshiro::rand_core::Rng as _;
    use rand_xoshiro::rand_core::SeedableRng;

    #[test]
    fn lane_streams_are_rand_xoshiros() {
        let keys = [1u64, 42, u64::MAX, 7];
        let mut lanes = NormalLanes::<4>::new(keys);
        let mut reference = keys.map(Xoshiro256PlusPlus::seed_from_u64);
        for _ in 0..1000 {
            let got = next_u64(&mut lanes.s);
            for l in 0..4 {
                assert_eq!(got[l], reference[l].next_u64());
            }
        }
    }

    #[test]
    fn tables_close_the_ziggurat() {
        let t = tables();
        // Every layer has area V: x_i (f(x_{i+1}) - f(x_i)) = V, up to the
        // top one, which closes at f(0) = 1 (R and V are the pair for
        // which the recurrence closes); the base strip, x_0 f(R), is V too.
        for i in 1..LAYERS {
            let area = t.x[i] * (t.f[i + 1] - t.f[i]);
            assert!((area - V).abs() < 1e-6 * V, "layer {i}: {area}");
        }
        assert!((t.x[0] * t.f[1] - V).abs() < 1e-12 * V);
        assert!(t.x.windows(2).all(|w| w[0] > w[1]), "edges decrease");
    }

    #[test]
    fn a_lanes_variates_do_not_depend_on_the_lane_width_or_simd_copy() {
        let keys: [u64; 8] = std::array::from_fn(|l| 1000 + 17 * l as u64);
        let mut eight = NormalLanes::<8>::new(keys);
        let mut fours = [
            NormalLanes::<4>::new(std::array::from_fn(|l| keys[l])),
            NormalLanes::<4>::new(std::array::from_fn(|l| keys[4 + l])),
        ];
        let mut ones: Vec<NormalLanes<1>> = keys.iter().map(|&k| NormalLanes::new([k])).collect();
        let simds = Simd::available();
        for e in 0..3 * BLOCK + 5 {
            let simd = simds[e % simds.len()];
            let a = *eight.epoch(simd);
            let b = [*fours[0].epoch(Simd::Portable), *fours[1].epoch(simd)];
            for l in 0..8 {
                let c = *ones[l].epoch(Simd::Portable);
                for ch in 0..PER_EPOCH {
                    assert_eq!(a[ch][l].to_bits(), b[l / 4][ch][l % 4].to_bits());
                    assert_eq!(a[ch][l].to_bits(), c[ch][0].to_bits());
                }
            }
        }
    }

    #[test]
    fn variates_are_standard_normal() {
        // 2^21 draws. Mean, variance and the share beyond 1, 2, 3 and 4 SD,
        // each checked at 5 standard errors (family false-alarm rate below
        // 1e-5); the share beyond 4 SD exercises the tail and wedges.
        let mut g = NormalLanes::<4>::new([3, 5, 7, 11]);
        let n = (1 << 21) / 4 / PER_EPOCH;
        let (mut sum, mut sum2) = (0.0, 0.0);
        let mut beyond = [0usize; 4];
        let mut count = 0usize;
        for _ in 0..n {
            for ch in g.epoch(Simd::detect()) {
                for &z in ch {
                    sum += z;
                    sum2 += z * z;
                    for (k, b) in beyond.iter_mut().enumerate() {
                        if z.abs() > (k + 1) as f64 {
                            *b += 1;
                        }
                    }
                    count += 1;
                }
            }
        }
        let m = count as f64;
        let mean = sum / m;
        let var = sum2 / m - mean * mean;
        assert!(mean.abs() < 5.0 / m.sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / m).sqrt(), "variance {var}");
        // Two-sided normal tail probabilities P(|Z| > k).
        for (k, p) in [
            0.317_310_507_862_914_1,
            0.045_500_263_896_358_4,
            0.002_699_796_063_260_2,
            6.334_248_366_623_996e-5,
        ]
        .iter()
        .enumerate()
        {
            let got = beyond[k] as f64 / m;
            let se = (p * (1.0 - p) / m).sqrt();
            assert!((got - p).abs() < 5.0 * se, "P(|z| > {}) = {got}, expected {p}", k + 1);
        }
    }
}
