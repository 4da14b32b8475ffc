//! Float formatting for the run's large text outputs, written by hand because the output must be
//! byte-identical to what `format!("{v:.N}")` and `format!("{v}")` print (the files' values stay
//! what they were), and neither `ryu` (shortest digits, scientific notation) nor `itoa` offers a
//! fixed-precision mode: the fast path scales and rounds in integers, and every case it cannot
//! decide exactly (a value near a rounding tie, too large, not finite) goes to `std`'s
//! formatter. `tests` checks both against `std` on a seeded campaign of a million values.

use std::io::Write;

/// Bytes of the chunk [`Digits`] formats into before it appends them to its vector.
const CHUNK: usize = 8192;
/// Room kept free in the chunk: the longest number `{v:.9}` prints (f64::MAX: 309 digits, the
/// point, 9 decimals, the sign) fits.
const ROOM: usize = 400;

/// Text appended to a vector through a fixed chunk: each number is written in place, digit by
/// digit, and the chunk is appended in one copy when full (appending each short number to the
/// vector costs a `memcpy` call per number: half of the formatter's time, measured).
pub struct Digits<'a> {
    out: &'a mut Vec<u8>,
    buf: [u8; CHUNK],
    len: usize,
}

impl<'a> Digits<'a> {
    pub fn new(out: &'a mut Vec<u8>) -> Self {
        Self {
            out,
            buf: [0; CHUNK],
            len: 0,
        }
    }

    fn room(&mut self) {
        if self.len > CHUNK - ROOM {
            self.out.extend_from_slice(&self.buf[..self.len]);
            self.len = 0;
        }
    }

    /// Appends one byte.
    #[inline]
    pub fn byte(&mut self, b: u8) {
        self.room();
        self.buf[self.len] = b;
        self.len += 1;
    }

    /// Appends `v` with `D` digits after the point (at most 9), exactly as `{v:.D$}`.
    #[inline]
    pub fn fixed<const D: usize>(&mut self, v: f64) {
        const { assert!(D <= 9) };
        self.room();
        let scale = 10u64.pow(D as u32);
        let s = v.abs() * scale as f64;
        // integers below 2^53 are exact and the product is within one ulp of |v|·10^D, so its
        // rounding is exact unless it lies within a few ulps of a tie (then, and for NaN,
        // infinities and huge values, std decides)
        if s.is_nan() || s >= 9.0e15 {
            return self.slow_fixed(v, D);
        }
        let floor = s as u64;
        let frac = s - floor as f64;
        if (frac - 0.5).abs() <= 4.0 * f64::EPSILON * s.max(1.0) {
            return self.slow_fixed(v, D);
        }
        let r = floor + u64::from(frac > 0.5);
        let (int, mut f) = (r / scale, r % scale);
        let sign = usize::from(v.is_sign_negative());
        let end = self.len + sign + digit_count(int) + usize::from(D > 0) + D;
        let mut at = end;
        for _ in 0..D / 2 {
            let pair = (f % 100) as usize * 2;
            f /= 100;
            at -= 2;
            self.buf[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
        }
        if D % 2 == 1 {
            at -= 1;
            self.buf[at] = b'0' + f as u8;
        }
        if D > 0 {
            at -= 1;
            self.buf[at] = b'.';
        }
        digits_before(&mut self.buf, at, int);
        if sign == 1 {
            self.buf[self.len] = b'-';
        }
        self.len = end;
    }

    /// Appends an unsigned integer in decimal.
    #[inline]
    pub fn u64(&mut self, n: u64) {
        self.room();
        let end = self.len + digit_count(n);
        digits_before(&mut self.buf, end, n);
        self.len = end;
    }

    fn slow_fixed(&mut self, v: f64, d: usize) {
        let mut text = Vec::with_capacity(32);
        let _ = write!(text, "{v:.d$}");
        self.buf[self.len..self.len + text.len()].copy_from_slice(&text);
        self.len += text.len();
    }
}

impl Drop for Digits<'_> {
    fn drop(&mut self) {
        self.out.extend_from_slice(&self.buf[..self.len]);
    }
}

/// Appends `v` with `D` digits after the point, exactly as `{v:.D$}` (one number: for many, use
/// one [`Digits`]).
#[cfg(test)]
pub fn push_fixed<const D: usize>(out: &mut Vec<u8>, v: f64) {
    Digits::new(out).fixed::<D>(v);
}

/// Decimal digits of `n`.
#[inline]
fn digit_count(n: u64) -> usize {
    let (mut d, mut p) = (1, 10u64);
    while d < 20 && n >= p {
        d += 1;
        p = p.wrapping_mul(10);
    }
    d
}

/// "00".."99": two digits at a time.
const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

/// Writes the decimal digits of `n` into `buf` ending just before `end`, two at a time.
fn digits_before(buf: &mut [u8], end: usize, mut n: u64) {
    let mut at = end;
    while n >= 100 {
        let pair = (n % 100) as usize * 2;
        n /= 100;
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
    if n >= 10 {
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[n as usize * 2..n as usize * 2 + 2]);
    } else {
        at -= 1;
        buf[at] = b'0' + n as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64, d: usize) {
        let mut out = Vec::new();
        match d {
            0 => push_fixed::<0>(&mut out, v),
            1 => push_fixed::<1>(&mut out, v),
            2 => push_fixed::<2>(&mut out, v),
            3 => push_fixed::<3>(&mut out, v),
            4 => push_fixed::<4>(&mut out, v),
            5 => push_fixed::<5>(&mut out, v),
            6 => push_fixed::<6>(&mut out, v),
            7 => push_fixed::<7>(&mut out, v),
            8 => push_fixed::<8>(&mut out, v),
            _ => push_fixed::<9>(&mut out, v),
        }
        let want = format!("{v:.d$}");
        assert_eq!(
            String::from_utf8(out).unwrap(),
            want,
            "{v:e} with {d} decimals"
        );
    }

    #[test]
    fn fixed_formatting_equals_std_on_a_million_values() {
        let mut rng = gvdeploy::rng::SplitMix64::new(0x5eed);
        let mut next = || rng.next_u64();
        for _ in 0..1_000_000 {
            let bits = next();
            // random magnitudes from 1e-12 to 1e12, both signs, and raw bit patterns
            let v = match bits % 4 {
                0 => f64::from_bits(next()),
                1 => {
                    let e = (next() % 25) as i32 - 12;
                    let m = (next() >> 11) as f64 / (1u64 << 53) as f64;
                    (m * 10f64.powi(e)) * if bits & 8 == 0 { 1.0 } else { -1.0 }
                }
                // dyadic values: exact ties at some precision (1/128 = 0.0078125)
                2 => (next() % 100_000) as f64 / 128.0 * if bits & 8 == 0 { 1.0 } else { -1.0 },
                _ => ((next() % 2_000_001) as f64 - 1e6) * 1e-6,
            };
            check(v, 3);
            check(v, 6);
        }
        for v in [
            0.0, -0.0, 0.5, -0.5, 1.5, 2.5, 0.0005, 0.0015, 1e-9, -1e-9, 9.0e9, 1e300,
        ] {
            for d in 0..=9 {
                check(v, d);
            }
        }
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            check(v, 6);
        }
    }

    #[test]
    fn integers_print_as_std() {
        for n in [0u64, 1, 9, 10, 99, 12345, u64::MAX] {
            let mut out = Vec::new();
            Digits::new(&mut out).u64(n);
            assert_eq!(String::from_utf8(out).unwrap(), n.to_string());
        }
    }
}
