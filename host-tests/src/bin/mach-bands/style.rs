//! What every figure shares: the font sizes, the methods' colours, the
//! axis ticks.

use std::ops::Range;

use plotters::style::RGBColor;

/// The font every text is set in (registered by
/// `fixel_host_tests::report::write::register_font`).
pub const FONT: &str = "sans-serif";
/// A figure's title.
pub const TITLE: u32 = 26;
/// A panel's caption.
pub const CAPTION: u32 = 21;
/// Axis descriptions.
pub const AXIS: u32 = 18;
/// Tick labels and legends.
pub const LABEL: u32 = 16;

/// Flat shading's colour (Okabe-Ito orange).
pub const FLAT: RGBColor = RGBColor(230, 159, 0);
/// Gouraud shading's colour (Okabe-Ito blue).
pub const GOURAUD: RGBColor = RGBColor(0, 114, 178);
/// Phong shading's colour (Okabe-Ito bluish green).
pub const PHONG: RGBColor = RGBColor(0, 158, 115);
/// The f64 oracle's colour.
pub const ORACLE: RGBColor = RGBColor(0, 0, 0);
/// Polygon edges drawn over a profile.
pub const EDGE: RGBColor = RGBColor(150, 150, 150);
/// The line that marks the analysed row on a frame (Okabe-Ito vermillion).
pub const MARK: [u8; 3] = [213, 94, 0];

/// A method's colour by its table name.
pub fn method_colour(method: &str) -> RGBColor {
    match method {
        "flat" => FLAT,
        "gouraud" => GOURAUD,
        _ => PHONG,
    }
}

/// `gouraud` as `Gouraud`.
pub fn title_case(name: &str) -> String {
    let mut chars = name.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// A tick label: the report's, three significant digits, trailing zeros
/// dropped.
pub use fixel_host_tests::report::write::tick;

/// The labelled values of a log axis over `range`: 1, 2 and 5 of each
/// decade (1 alone beyond four decades).
pub fn log_keys(range: &Range<f64>) -> Vec<f64> {
    // A positive finite f64's decimal exponent lies in -324..=308.
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    let steps: &[f64] = if last - first > 4 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut keys = Vec::new();
    for decade in first..=last {
        for step in steps {
            // Dividing by an exact power of ten keeps 0.01 exactly 0.01.
            let v = if decade < 0 {
                step / 10f64.powi(-decade)
            } else {
                step * 10f64.powi(decade)
            };
            if range.contains(&v) {
                keys.push(v);
            }
        }
    }
    keys
}

/// The range of the positive finite values of `values`, widened by
/// `factor` either way for a log axis; `None` without any.
pub fn log_range(values: impl IntoIterator<Item = f64>, factor: f64) -> Option<Range<f64>> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    (hi > 0.0).then(|| lo / factor..hi * factor)
}

/// The range of the finite values of `values` with `pad` of its span added
/// either side; `None` without any.
pub fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> Option<Range<f64>> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return None;
    }
    let span = if hi > lo { hi - lo } else { 1.0 };
    Some(lo - pad * span..hi + pad * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_log_keys() {
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(20.0), "20");
        assert_eq!(tick(0.0125), "0.0125");
        assert_eq!(log_keys(&(8.0..300.0)), [10.0, 20.0, 50.0, 100.0, 200.0]);
        assert_eq!(
            log_keys(&(0.003..4000.0)),
            [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
        );
    }

    #[test]
    fn ranges() {
        assert_eq!(log_range([0.0, 2.0, 8.0, f64::NAN], 2.0), Some(1.0..16.0));
        assert_eq!(log_range([0.0, -1.0], 2.0), None);
        assert_eq!(padded_range([1.0, 3.0], 0.5), Some(0.0..4.0));
        assert_eq!(padded_range([2.0], 0.5), Some(1.5..2.5));
        assert_eq!(padded_range([], 0.5), None);
        assert_eq!(title_case("gouraud"), "Gouraud");
    }
}
