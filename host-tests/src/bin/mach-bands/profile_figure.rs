//! `cylinder-profile.png`: the Gouraud cylinder and the luma profile of
//! one of its rows, with its polygon edges and the slope changes found.

use std::path::Path;

use fixel_host_tests::mach::{cylinder_scene, edges, shaded, Channel, LogKernel, Profile, Shot};
use fixel_host_tests::oracle3d::Shading;
use plotters::prelude::*;

use crate::canvas::{Canvas, Picture};
use crate::chart::{draw_edges, legend, points, profile_chart};
use crate::scanline::crossings;
use crate::style::{padded_range, CAPTION, FONT, GOURAUD, MARK, PHONG, TITLE};

/// The analysed row.
pub const ROW: usize = 120;
/// The cylinder's slices.
pub const SLICES: u32 = 10;
/// The smallest slope change reported (steps a pixel).
pub const MIN_CHANGE: f64 = 0.3;
/// The frames' magnification.
const SCALE: usize = 2;
/// The figure's size.
const SIZE: (u32, u32) = (1400, 600);

/// Draws `cylinder-profile.png` into `path`; returns the slope changes
/// found on the Gouraud row and the edges crossing it.
pub fn write(path: &Path) -> Result<String, Box<dyn std::error::Error>> {
    let kernel = LogKernel::classic();
    let gouraud = cylinder_scene(SLICES, Shading::Gouraud, 0);
    let phong = shaded(&gouraud, Shading::Phong);
    let (g, p) = (Shot::core(&gouraud), Shot::core(&phong));
    let g_row =
        Profile::covered_row(&g.image(Channel::Luma), &g.mask, ROW).ok_or("row 120 empty")?;
    let p_row =
        Profile::covered_row(&p.image(Channel::Luma), &p.mask, ROW).ok_or("row 120 empty")?;
    let g_changes = g_row.slope_changes(&kernel, MIN_CHANGE);
    let p_changes = p_row.slope_changes(&kernel, MIN_CHANGE);
    let edge_x = crossings(&edges(&gouraud), ROW);
    let list = |changes: &[fixel_host_tests::mach::SlopeChange]| {
        changes
            .iter()
            .map(|c| format!("x {:.2}: {:+.2}", c.x, c.change))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let edge_list: Vec<String> = edge_x.iter().map(|x| format!("{x:.2}")).collect();
    let found = format!(
        "edges at x {}; slope changes (steps/pixel): Gouraud {}; Phong {}",
        edge_list.join(", "),
        list(&g_changes),
        list(&p_changes)
    );
    let frame = Picture::frame(&g.pixels, g.width, g.height);
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    let mut frame_at = (0, 0);
    canvas.plot(|root| {
        root.fill(&WHITE)?;
        let body = root.titled(
            &format!(
                "Gouraud's slope changes at the polygon edges: a {SLICES}-slice cylinder, luma along row {ROW}"
            ),
            (FONT, TITLE),
        )?;
        let (left, right) = body.split_horizontally(g.width as u32 * SCALE as u32 + 30);
        let left = left.titled(
            &format!("fixel's Gouraud frame (2x), row {ROW} marked"),
            (FONT, CAPTION),
        )?;
        let (x, y) = (left.get_pixel_range().0.start, left.get_pixel_range().1.start);
        frame_at = ((x + 15) as usize, (y + 8) as usize);
        let x0 = g_row.x0.min(p_row.x0) as f64 - 4.0;
        let x1 = (g_row.x0 + g_row.values.len()).max(p_row.x0 + p_row.values.len()) as f64 + 4.0;
        let y = padded_range(g_row.values.iter().chain(&p_row.values).copied(), 0.08)
            .ok_or("empty profile")?;
        let mut chart = profile_chart(
            &right,
            "luma of fixel's frames (8-bit steps) against x (pixels)",
            "luma (8-bit steps)",
            x0..x1,
            y,
        )?;
        draw_edges(&mut chart, &edge_x, "polygon edges (from edges())")?;
        for (r, colour, name) in [(&p_row, PHONG, "Phong"), (&g_row, GOURAUD, "Gouraud")] {
            chart
                .draw_series(LineSeries::new(points(r), colour.stroke_width(2)))?
                .label(format!("{name} (core frame)"))
                .legend(move |(x, y)| PathElement::new([(x - 12, y), (x + 12, y)], colour.stroke_width(2)));
        }
        // A slope change sits on its profile: the value there, linearly
        // interpolated between the samples.
        let at = |r: &Profile, x: f64| {
            let t = x - 0.5 - r.x0 as f64;
            let i = (t.floor().max(0.0) as usize).min(r.values.len() - 1);
            let j = (i + 1).min(r.values.len() - 1);
            let f = (t - i as f64).clamp(0.0, 1.0);
            r.values[i] * (1.0 - f) + r.values[j] * f
        };
        chart
            .draw_series(g_changes.iter().map(|c| {
                TriangleMarker::new((c.x, at(&g_row, c.x)), 8, RGBColor(200, 30, 30).filled())
            }))?
            .label(format!("slope changes found, Gouraud ({})", g_changes.len()))
            .legend(|(x, y)| TriangleMarker::new((x, y), 7, RGBColor(200, 30, 30).filled()));
        chart
            .draw_series(p_changes.iter().map(|c| {
                Cross::new((c.x, at(&p_row, c.x)), 7, RGBColor(0, 90, 60).stroke_width(2))
            }))?
            .label(format!("slope changes found, Phong ({})", p_changes.len()))
            .legend(|(x, y)| Cross::new((x, y), 6, RGBColor(0, 90, 60).stroke_width(2)));
        legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    })?;
    canvas.blit(&frame, frame_at.0, frame_at.1, SCALE);
    let y = frame_at.1 + ROW * SCALE + SCALE / 2;
    canvas.hline(frame_at.0, frame_at.0 + frame.width * SCALE, y, MARK);
    canvas.save(path)?;
    Ok(found)
}
