//! `log-kernel.png`: the classic LoG kernel shaded as a surface by the
//! core, and as the grid of weights it is.

use std::path::Path;

use fixel_host_tests::mach::{log_value, LogKernel, Shot};
use plotters::prelude::*;

use crate::canvas::{Area, Canvas, Drawn, Picture};
use crate::chart::legend;
use crate::colormap::{colour, signed_sqrt};
use crate::hat::{hat_scene, ELEVATION};
use crate::style::{tick, AXIS, CAPTION, FONT, LABEL, TITLE};

/// The figure's size.
const SIZE: (u32, u32) = (1320, 1040);
/// The height of the top row (the two panels).
const TOP: u32 = 560;
/// The shaded panel's width.
const LEFT: u32 = 680;
/// The frames' magnification.
const SCALE: usize = 2;

/// The continuous curve the centre row of `kernel` samples: `log_value`
/// with the same offset and scale as the kernel's weights. The kernel
/// subtracts its mean `m` and divides by its moment `M`, so
/// `w(x, 0) = (LoG(x^2) - m) / M`; two samples (the centre and the end of
/// the row) give `M` and `m` back.
pub fn continuous_row(kernel: &LogKernel) -> impl Fn(f64) -> f64 {
    let s = kernel.sigma();
    let h = kernel.radius() as isize;
    let (w0, wh) = (kernel.weight(0, 0), kernel.weight(h, 0));
    let (l0, lh) = (log_value(s, 0.0), log_value(s, (h * h) as f64));
    let moment = (l0 - lh) / (w0 - wh);
    let mean = l0 - w0 * moment;
    move |x| (log_value(s, x * x) - mean) / moment
}

/// Draws `log-kernel.png` into `path`.
pub fn write(path: &Path) -> Drawn {
    let kernel = LogKernel::classic();
    let shot = Shot::core(&hat_scene(&kernel));
    let frame = Picture::frame(&shot.pixels, shot.width, shot.height);
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    let mut frame_at = (0, 0);
    canvas.plot(|root| {
        root.fill(&WHITE)?;
        let body = root.titled(
            &format!(
                "The classic Laplacian-of-Gaussian kernel (sigma {}, window {} x {})",
                kernel.sigma(),
                kernel.window(),
                kernel.window()
            ),
            (FONT, TITLE),
        )?;
        let (top, bottom) = body.split_vertically(TOP);
        let (left, right) = top.split_horizontally(LEFT);
        let left = left.titled(
            &format!(
                "(a) shaded: -weights as a height field, drawn by fixel (Phong, {ELEVATION} deg above)"
            ),
            (FONT, CAPTION - 3),
        )?;
        let (x, y) = (left.get_pixel_range().0.start, left.get_pixel_range().1.start);
        frame_at = ((x + 10) as usize, (y + 10) as usize);
        grid(&right, &kernel)?;
        row(&bottom, &kernel)
    })?;
    canvas.blit(&frame, frame_at.0, frame_at.1, SCALE);
    canvas.save(path)?;
    Ok(())
}

/// The weights as coloured cells, and a colour bar.
fn grid(area: &Area<'_>, kernel: &LogKernel) -> Drawn {
    let area = area.titled(
        "(b) as a sampled grid: w(dx, dy), colour by sign * sqrt(|w| / max|w|)",
        (FONT, CAPTION),
    )?;
    let (cells, bar) = area.split_horizontally(area.dim_in_pixel().0 - 130);
    let h = kernel.radius() as isize;
    let range = kernel.weights().iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let edge = h as f64 + 0.5;
    let mut chart = ChartBuilder::on(&cells)
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(44)
        .build_cartesian_2d(-edge..edge, -edge..edge)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("dx")
        .y_desc("dy")
        .axis_desc_style((FONT, AXIS))
        .label_style((FONT, LABEL))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    let cell = |dx: isize, dy: isize| {
        let (x, y) = (dx as f64, dy as f64);
        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)]
    };
    let offsets = || (-h..=h).flat_map(|dy| (-h..=h).map(move |dx| (dx, dy)));
    chart.draw_series(offsets().map(|(dx, dy)| {
        let t = signed_sqrt(kernel.weight(dx, dy), range);
        Rectangle::new(cell(dx, dy), colour(t).filled())
    }))?;
    chart
        .draw_series(offsets().map(|(dx, dy)| {
            Rectangle::new(cell(dx, dy), RGBColor(120, 120, 120).stroke_width(1))
        }))?;
    // The colour bar: the weight on its own axis, coloured as the cells.
    let mut key = ChartBuilder::on(&bar)
        .margin_top(8)
        .margin_bottom(48)
        .margin_right(8)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, -range..range)?;
    key.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT, LABEL - 2))
        .y_label_formatter(&|v| format!("{v:.4}"))
        .draw()?;
    let steps = 200;
    key.draw_series((0..steps).map(|i| {
        let lo = -range + 2.0 * range * f64::from(i) / f64::from(steps);
        let hi = lo + 2.0 * range / f64::from(steps);
        let t = signed_sqrt((lo + hi) / 2.0, range);
        Rectangle::new([(0.0, lo), (1.0, hi)], colour(t).filled())
    }))?;
    Ok(())
}

/// The centre row's samples as stems with the continuous curve over them.
fn row(area: &Area<'_>, kernel: &LogKernel) -> Drawn {
    let h = kernel.radius() as isize;
    let curve = continuous_row(kernel);
    let samples: Vec<(f64, f64)> = (-h..=h)
        .map(|dx| (dx as f64, kernel.weight(dx, 0)))
        .collect();
    let lo = samples.iter().map(|s| s.1).fold(0.0f64, f64::min);
    let hi = samples.iter().map(|s| s.1).fold(0.0f64, f64::max);
    let pad = 0.08 * (hi - lo);
    let edge = h as f64 + 0.7;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "(c) the centre row w(dx, 0): the 27 samples, and the continuous LoG (same offset and scale)",
            (FONT, CAPTION),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(-edge..edge, lo - pad..hi + pad)?;
    chart
        .configure_mesh()
        .x_desc("dx (pixels)")
        .y_desc("weight")
        .axis_desc_style((FONT, AXIS))
        .label_style((FONT, LABEL))
        .x_labels(28)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| format!("{v:.4}"))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    chart.draw_series(std::iter::once(PathElement::new(
        [(-edge, 0.0), (edge, 0.0)],
        RGBColor(90, 90, 90),
    )))?;
    let n = 600;
    chart
        .draw_series(LineSeries::new(
            (0..=n).map(|i| {
                let x = -edge + 2.0 * edge * f64::from(i) / f64::from(n);
                (x, curve(x))
            }),
            RGBColor(120, 120, 120).stroke_width(2),
        ))?
        .label("continuous LoG")
        .legend(|(x, y)| {
            PathElement::new(
                [(x - 12, y), (x + 12, y)],
                RGBColor(120, 120, 120).stroke_width(2),
            )
        });
    chart.draw_series(samples.iter().map(|&(x, w)| {
        PathElement::new(
            [(x, 0.0), (x, w)],
            colour(signed_sqrt(w, hi.max(-lo))).stroke_width(3),
        )
    }))?;
    chart
        .draw_series(samples.iter().map(|&(x, w)| {
            Circle::new((x, w), 5, colour(if w < 0.0 { -1.0 } else { 1.0 }).filled())
        }))?
        .label("samples (stems)")
        .legend(|(x, y)| Circle::new((x, y), 5, colour(-1.0).filled()));
    legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_passes_through_the_samples() {
        let k = LogKernel::classic();
        let curve = continuous_row(&k);
        let h = k.radius() as isize;
        for dx in -h..=h {
            let w = k.weight(dx, 0);
            assert!(
                (curve(dx as f64) - w).abs() < 1e-12 * k.weight(0, 0).abs(),
                "{dx}"
            );
        }
    }
}
