//! Tick labels: short numbers on linear axes, decades and their subdivisions on
//! logarithmic ones, and numbers to given significant digits.

/// Tick label: plain decimals for moderate magnitudes, scientific notation otherwise, with
/// as many digits as ticks about `step` apart need to differ.
pub(super) fn tick_label(v: f64, step: f64) -> String {
    let mag = v.abs().max(step.abs());
    // A tick that should be zero may carry rounding noise (1e-17): print it as 0.
    if v.abs() <= 1e-9 * step.abs() {
        "0".into()
    } else if !(1e-3..1e5).contains(&mag) {
        // Enough mantissa digits to tell ticks `step` apart (at least 3), then trailing
        // zeros dropped: 5.000e6 -> 5e6, 2.500e-4 -> 2.5e-4.
        let digits = (v.abs().log10().floor() - step.abs().log10().floor() + 1.0).clamp(3.0, 8.0);
        let digits = digits as usize;
        let s = format!("{v:.digits$e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    } else {
        let decimals = (-step.abs().log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.decimals$}")
    }
}

/// Tick label on a logarithmic axis at log10 value `v`: decades as 0.01, 1, 100 or 1e-5,
/// 1e6, values between them with two significant digits.
pub(super) fn log_tick_label(v: f64) -> String {
    let x = 10f64.powf(v);
    if (v - v.round()).abs() < 1e-9 {
        let d = v.round() as i32;
        if (-3..5).contains(&d) {
            let decimals = (-d).max(0) as usize;
            format!("{:.decimals$}", 10f64.powi(d))
        } else {
            format!("1e{d}")
        }
    } else {
        significant(x, 2)
    }
}

/// `x` with `digits` (1 to 17) significant digits: plain decimals for
/// 0.001 <= |x| < 10^digits, scientific notation otherwise (the mantissa keeps its
/// digits: 4.50e6 to 3); 0 is "0".
pub(crate) fn significant(x: f64, digits: usize) -> String {
    let digits = digits.clamp(1, 17);
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    // the exponent after rounding to `digits` (9.996 to 3 digits is 10.0)
    let sci = format!("{x:.*e}", digits - 1);
    let exp: i32 = sci
        .rsplit_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    if (-3..digits as i32).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        sci
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.0, 0.1), "0");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(tick_label(120.0, 20.0), "120");
        assert_eq!(tick_label(5.0e6, 1.0e6), "5e6");
        assert_eq!(tick_label(2.5e-4, 1e-4), "2.5e-4");
        assert_eq!(tick_label(-4.8e6, 2e5), "-4.8e6");
        // A large offset with a fine spacing keeps the digits that differ.
        assert_eq!(tick_label(123_456.5, 0.02), "1.234565e5");
        assert_eq!(tick_label(123_456.6, 0.02), "1.234566e5");
    }

    #[test]
    fn log_ticks_read_as_numbers() {
        assert_eq!(log_tick_label(0.0), "1");
        assert_eq!(log_tick_label(2.0), "100");
        assert_eq!(log_tick_label(-2.0), "0.01");
        assert_eq!(log_tick_label(-5.0), "1e-5");
        assert_eq!(log_tick_label(6.0), "1e6");
        assert_eq!(log_tick_label(0.5), "3.2");
        assert_eq!(significant(4_520_300.0, 3), "4.52e6");
        assert_eq!(significant(9.996, 3), "10.0");
    }
}
