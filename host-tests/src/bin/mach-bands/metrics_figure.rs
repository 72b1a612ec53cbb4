//! `metrics.png`: Mach-band strength and highlight lost against the
//! triangle count.

use std::ops::Range;
use std::path::Path;

use fixel_host_tests::mach::Row;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use crate::canvas::{Area, Canvas, Drawn};
use crate::chart::legend;
use crate::style::{
    log_keys, log_range, method_colour, padded_range, tick, title_case, AXIS, CAPTION, FLAT, FONT,
    LABEL, PHONG, TITLE,
};
use crate::sweep::{exponents, MACH_EXPONENT};

/// The figure's size.
const SIZE: (u32, u32) = (1440, 660);

/// Gouraud's lines of the highlight panel, one per exponent: light to
/// dark blue as the highlight narrows.
const GOURAUD_SHADES: [RGBColor; 4] = [
    RGBColor(107, 174, 214),
    RGBColor(33, 113, 181),
    RGBColor(8, 69, 148),
    RGBColor(8, 29, 88),
];

/// One line of a panel.
pub struct Series {
    /// Its legend.
    pub name: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Dashed (the sphere) or solid (the cylinder).
    pub dashed: bool,
    /// `(triangles, value)`, by triangles.
    pub points: Vec<(f64, f64)>,
}

/// The rows of `surface`, `method` and exponent `n` as `(triangles,
/// value)`, where `value` gives one.
pub fn points(
    rows: &[Row],
    surface: &str,
    method: &str,
    n: Option<u32>,
    value: impl Fn(&Row) -> Option<f64>,
) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.surface == surface && r.method == method && n.is_none_or(|n| r.n == n))
        .filter_map(|r| Some((r.triangles as f64, value(r)?)))
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p
}

/// The Mach panel's lines: each method on the cylinder (solid) and on the
/// sphere (dashed; its bands are measured without the specular term, so
/// the rows of every exponent hold the same value: those of
/// [`MACH_EXPONENT`] are taken).
fn mach_series(rows: &[Row]) -> Vec<Series> {
    let mut out = Vec::new();
    for (surface, dashed) in [("cylinder", false), ("sphere", true)] {
        for method in ["flat", "gouraud", "phong"] {
            let n = dashed.then_some(MACH_EXPONENT);
            let points = points(rows, surface, method, n, |r| r.mach_mean);
            let at = if dashed {
                "sphere, diffuse".to_owned()
            } else {
                "cylinder".to_owned()
            };
            out.push(Series {
                name: format!("{}, {at}", title_case(method)),
                colour: method_colour(method),
                dashed,
                points,
            });
        }
    }
    out
}

/// The highlight panel's lines: Gouraud at each exponent, flat and Phong
/// at [`MACH_EXPONENT`].
fn highlight_series(rows: &[Row]) -> Vec<Series> {
    let exponents = exponents(rows);
    let mut out: Vec<Series> = exponents
        .iter()
        .zip(GOURAUD_SHADES.iter().cycle())
        .map(|(&n, &colour)| Series {
            name: format!("Gouraud, n = {n}"),
            colour,
            dashed: false,
            points: points(rows, "sphere", "gouraud", Some(n), |r| r.highlight_lost),
        })
        .collect();
    for (method, colour) in [("flat", FLAT), ("phong", PHONG)] {
        out.push(Series {
            name: format!("{}, n = {MACH_EXPONENT}", title_case(method)),
            colour,
            dashed: true,
            points: points(rows, "sphere", method, Some(MACH_EXPONENT), |r| {
                r.highlight_lost
            }),
        });
    }
    out
}

/// A log axis over `range` with its 1-2-5 keys.
fn logged(
    range: Range<f64>,
) -> impl AsRangedCoord<Value = f64, CoordDescType: ValueFormatter<f64>> {
    let keys = log_keys(&range);
    range.log_scale().with_key_points(keys)
}

/// Draws `metrics.png` into `path`.
pub fn write(path: &Path, rows: &[Row], turns: u32) -> Drawn {
    let mach = mach_series(rows);
    let lost = highlight_series(rows);
    let x = log_range(rows.iter().map(|r| r.triangles as f64), 1.3).ok_or("no rows")?;
    let mach_y = log_range(mach.iter().flat_map(|s| s.points.iter().map(|p| p.1)), 1.0)
        .ok_or("no Mach-band strength")?;
    let lost_y = padded_range(lost.iter().flat_map(|s| s.points.iter().map(|p| p.1)), 0.06)
        .ok_or("no highlight")?;
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    canvas.plot(|root| {
        root.fill(&WHITE)?;
        let body = root.titled(
            "What Gouraud gets wrong, against the triangle count (fixel's frames, 320 x 240)",
            (FONT, TITLE),
        )?;
        let panels = body.split_evenly((1, 2));
        let mach_caption =
            format!("Mach-band strength at the polygon edges (mean over {turns} orientations)");
        let mach_caption = mach_caption.as_str();
        let mach_desc = "8-bit steps / pixel^2";
        if mach_y.end > 10.0 * mach_y.start {
            let y = (mach_y.start / 2.0)..(mach_y.end * 3.0);
            panel(
                &panels[0],
                mach_caption,
                mach_desc,
                &mach,
                logged(x.clone()),
                logged(y),
            )?;
        } else {
            let y = 0.0..mach_y.end * 1.3;
            panel(
                &panels[0],
                mach_caption,
                mach_desc,
                &mach,
                logged(x.clone()),
                y,
            )?;
        }
        let caption = format!("Highlight lost on the sphere (mean over {turns} orientations)");
        let y = lost_y.start.min(0.0)..lost_y.end + 0.25 * (lost_y.end - lost_y.start);
        panel(
            &panels[1],
            &caption,
            "peak red lost (8-bit steps)",
            &lost,
            logged(x),
            y,
        )
    })?;
    canvas.save(path)?;
    Ok(())
}

/// One panel: its lines, with markers, and a legend.
fn panel<X, Y>(area: &Area<'_>, caption: &str, y_desc: &str, series: &[Series], x: X, y: Y) -> Drawn
where
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, CAPTION))
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc("triangles (log)")
        .y_desc(y_desc)
        .axis_desc_style((FONT, AXIS))
        .label_style((FONT, LABEL))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(250, 250, 250))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    for s in series {
        if s.points.is_empty() {
            continue;
        }
        let (colour, dashed) = (s.colour, s.dashed);
        let style = colour.stroke_width(2);
        if dashed {
            chart.draw_series(DashedLineSeries::new(s.points.clone(), 9, 5, style))?;
            chart.draw_series(
                s.points
                    .iter()
                    .map(|&p| TriangleMarker::new(p, 6, colour.filled())),
            )?
        } else {
            chart.draw_series(LineSeries::new(s.points.clone(), style))?;
            chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?
        }
        .label(s.name.as_str())
        .legend(move |(x, y)| {
            // One element type for both: the dashed line's gap and its
            // triangle, or the solid line's circle (the other marker
            // transparent).
            let (gap, shown, hidden) = if dashed { (6, 1.0, 0.0) } else { (0, 0.0, 1.0) };
            let stroke = colour.stroke_width(2);
            EmptyElement::at((x, y))
                + PathElement::new([(-15, 0), (-gap, 0)], stroke)
                + PathElement::new([(gap, 0), (15, 0)], stroke)
                + TriangleMarker::new((0, 0), 5, colour.mix(shown).filled())
                + Circle::new((0, 0), 4, colour.mix(hidden).filled())
        });
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}
