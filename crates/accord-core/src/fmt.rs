//! Numbers in messages: three significant digits, as C's `%.3g`.
//!
//! Rust's `{}` prints an `f64` in full (`1e-300` as 300 zeros and a 1), which makes an error
//! message about a tiny or huge value unreadable.

use std::fmt;

/// Displays an `f64` with three significant digits: fixed notation for magnitudes in
/// `[1e-4, 1e6)`, scientific outside, trailing zeros dropped (`0.001`, `1.23e-300`, `2.5e+09`
/// as `2.5e9`). NaN and infinities print as Rust does.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() || x == 0.0 {
            return write!(f, "{x}");
        }
        let e = x.abs().log10().floor() as i32;
        if (-4..6).contains(&e) {
            let s = format!("{:.*}", (2 - e).max(0) as usize, x);
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.')
            } else {
                &s
            };
            f.write_str(s)
        } else {
            let s = format!("{x:.2e}");
            let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            write!(f, "{mantissa}e{exp}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Sig;

    #[test]
    fn three_significant_digits() {
        let cases = [
            (1e-300, "1e-300"),
            (1.2345e-300, "1.23e-300"),
            (0.001, "0.001"),
            (0.5, "0.5"),
            (1.0, "1"),
            (123.456, "123"),
            (9.9999, "10"),
            (2.5e9, "2.5e9"),
            (-0.0001234, "-0.000123"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
        ];
        for (x, want) in cases {
            assert_eq!(Sig(x).to_string(), want, "{x:e}");
        }
    }
}
