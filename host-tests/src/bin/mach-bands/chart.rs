//! The plot frames the figures share: a profile's axes, the polygon edges
//! over it, the legend box.

use std::ops::Range;

use fixel_host_tests::mach::Profile;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use crate::canvas::Area;
use crate::style::{tick, AXIS, CAPTION, EDGE, FONT, LABEL};

/// A chart of x in pixels against a value.
pub type ProfileChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A profile chart on `area`: `caption` above, x in pixels over `x`,
/// `y_desc` over `y`, its grid drawn.
pub fn profile_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    y_desc: &str,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<ProfileChart<'a, 'b>, Box<dyn std::error::Error>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, CAPTION))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc("x (pixels)")
        .y_desc(y_desc)
        .axis_desc_style((FONT, AXIS))
        .label_style((FONT, LABEL))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(246, 246, 246))
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    Ok(chart)
}

/// The polygon edges at `xs` as thin vertical lines over the chart's y
/// range, in the legend as `label`.
pub fn draw_edges(
    chart: &mut ProfileChart<'_, '_>,
    xs: &[f64],
    label: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let y = chart.y_range();
    chart
        .draw_series(
            xs.iter()
                .map(|&x| PathElement::new([(x, y.start), (x, y.end)], EDGE.stroke_width(1))),
        )?
        .label(label)
        .legend(|(x, y)| PathElement::new([(x, y - 8), (x, y + 8)], EDGE.stroke_width(1)));
    Ok(())
}

/// The samples of `p` at their pixel centres.
pub fn points(p: &Profile) -> Vec<(f64, f64)> {
    p.values
        .iter()
        .enumerate()
        .map(|(i, &v)| ((p.x0 + i) as f64 + 0.5, v))
        .collect()
}

/// The legend box at `at`.
pub fn legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, CT>,
    at: SeriesLabelPosition,
) -> Result<(), Box<dyn std::error::Error>> {
    chart
        .configure_series_labels()
        .position(at)
        .label_font((FONT, LABEL))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .draw()?;
    Ok(())
}
