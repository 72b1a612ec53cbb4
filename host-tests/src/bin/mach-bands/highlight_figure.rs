//! `highlight.png`: one highlight by Gouraud and by Phong, and the red
//! (specular) channel through the oracle's peak.

use std::path::Path;

use fixel_host_tests::mach::{highlight, oracle, shaded, sphere_scene, Channel, Profile, Shot};
use fixel_host_tests::oracle3d::Shading;
use plotters::prelude::*;

use crate::canvas::{Canvas, Picture};
use crate::chart::{legend, points, profile_chart};
use crate::style::{padded_range, CAPTION, FONT, GOURAUD, MARK, ORACLE, PHONG, TITLE};

/// The sphere's stacks.
pub const STACKS: u32 = 8;
/// The specular exponent.
pub const EXPONENT: u32 = 64;
/// The frames' magnification.
const SCALE: usize = 2;
/// The figure's size.
const SIZE: (u32, u32) = (1340, 1020);
/// The height of the frames' row.
const TOP: u32 = 540;

/// What the figure measured: the row, and the peaks of the oracle,
/// Gouraud and Phong.
pub struct Peaks {
    /// The row through the oracle's peak.
    pub row: usize,
    /// The oracle's peak red (8-bit steps, unrounded).
    pub reference: f64,
    /// Gouraud's peak red.
    pub gouraud: f64,
    /// Phong's peak red.
    pub phong: f64,
}

/// Draws `highlight.png` into `path`.
pub fn write(path: &Path) -> Result<Peaks, Box<dyn std::error::Error>> {
    let gouraud = sphere_scene(STACKS, EXPONENT, Shading::Gouraud, 0);
    let phong = shaded(&gouraud, Shading::Phong);
    let (g, p) = (Shot::core(&gouraud), Shot::core(&phong));
    let hg = highlight(&gouraud, &g).ok_or("no highlight")?;
    let hp = highlight(&phong, &p).ok_or("no highlight")?;
    let row = hg.at.1;
    let (reference, reference_mask) = oracle(&phong, Channel::Red);
    let lines = [
        (
            Profile::covered_row(&g.image(Channel::Red), &g.mask, row),
            GOURAUD,
            "Gouraud (core frame)",
            3,
        ),
        (
            Profile::covered_row(&p.image(Channel::Red), &p.mask, row),
            PHONG,
            "Phong (core frame)",
            3,
        ),
        (
            Profile::covered_row(&reference, &reference_mask, row),
            ORACLE,
            "f64 oracle, Phong per pixel (unrounded)",
            1,
        ),
    ];
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    let mut frames_at = Vec::new();
    canvas.plot(|root| {
        root.fill(&WHITE)?;
        let body = root.titled(
            &format!(
                "The highlight between vertices: a sphere of {STACKS} stacks, n = {EXPONENT}; \
                 peak red {:.1} (oracle), {:.0} (Phong), {:.0} (Gouraud)",
                hg.reference, hp.peak, hg.peak
            ),
            (FONT, TITLE - 2),
        )?;
        let (top, bottom) = body.split_vertically(TOP);
        for (area, name) in top.split_evenly((1, 2)).iter().zip(["Gouraud", "Phong"]) {
            let area = area.titled(&format!("{name} (fixel's frame, 2x, row {row} marked)"), (FONT, CAPTION))?;
            let (x, y) = (area.get_pixel_range().0.start, area.get_pixel_range().1.start);
            frames_at.push(((x + 15) as usize, (y + 8) as usize));
        }
        let rows: Vec<&Profile> = lines.iter().filter_map(|l| l.0.as_ref()).collect();
        let y = padded_range(rows.iter().flat_map(|r| r.values.iter().copied()), 0.05)
            .ok_or("empty row")?;
        let x0 = rows.iter().map(|r| r.x0).min().unwrap_or(0) as f64 - 3.0;
        let x1 = rows.iter().map(|r| r.x0 + r.values.len()).max().unwrap_or(0) as f64 + 3.0;
        let mut chart = profile_chart(
            &bottom,
            &format!(
                    "red channel = the specular term alone, along row {row} (through the oracle's peak at x = {})",
                    hg.at.0
                ),
            "red (8-bit steps)",
            x0..x1,
            y,
        )?;
        for (profile, colour, name, width) in &lines {
            let Some(r) = profile else { continue };
            let (colour, width) = (*colour, *width);
            chart
                .draw_series(LineSeries::new(points(r), colour.stroke_width(width)))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new([(x - 12, y), (x + 12, y)], colour.stroke_width(width)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    })?;
    for (shot, &(x, y)) in [&g, &p].iter().zip(&frames_at) {
        let picture = Picture::frame(&shot.pixels, shot.width, shot.height);
        canvas.blit(&picture, x, y, SCALE);
        // The mark stops short of the surface, so the highlight shows.
        let covered = (0..shot.width).filter(|&i| shot.mask.get(i, row));
        let (first, last) = (
            covered.clone().min().unwrap_or(0),
            covered.max().unwrap_or(0),
        );
        let line_y = y + row * SCALE + SCALE / 2;
        canvas.hline(x, x + first * SCALE, line_y, MARK);
        canvas.hline(x + (last + 1) * SCALE, x + shot.width * SCALE, line_y, MARK);
    }
    canvas.save(path)?;
    Ok(Peaks {
        row,
        reference: hg.reference,
        gouraud: hg.peak,
        phong: hp.peak,
    })
}
