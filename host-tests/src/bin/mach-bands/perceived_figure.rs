//! `perceived.png`: the cylinder as the perception model sees it, Gouraud
//! beside Phong, and the perceived profile along the analysed row.

use std::path::Path;

use fixel_host_tests::mach::{
    cylinder_scene, edges, shaded, Channel, Image, Mask, Perception, Profile, Shot,
};
use fixel_host_tests::oracle3d::Shading;
use plotters::prelude::*;

use crate::canvas::{Canvas, Picture};
use crate::chart::{draw_edges, legend, points, profile_chart};
use crate::profile_figure::{ROW, SLICES};
use crate::scanline::crossings;
use crate::style::{padded_range, CAPTION, FONT, GOURAUD, MARK, PHONG, TITLE};

/// The frames' magnification.
const SCALE: usize = 2;
/// The figure's size.
const SIZE: (u32, u32) = (1340, 1020);
/// The height of the frames' row.
const TOP: u32 = 540;

/// The contrast stretch: the smallest and largest perceived value where
/// the filter's window lies inside the surface (`inside`), over both
/// images; outside it the silhouette's own bands would swamp the scale.
pub fn stretch(images: &[(&Image, &Mask)]) -> Option<(f64, f64)> {
    let mut range: Option<(f64, f64)> = None;
    for (image, inside) in images {
        for y in 0..image.height() {
            for x in 0..image.width() {
                if inside.get(x, y) {
                    let v = image.get(x, y);
                    range = Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
                }
            }
        }
    }
    range
}

/// Draws `perceived.png` into `path`; returns the stretch's range.
pub fn write(path: &Path) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let model = Perception::classic();
    let gouraud = cylinder_scene(SLICES, Shading::Gouraud, 0);
    let phong = shaded(&gouraud, Shading::Phong);
    let radius = model.kernel.radius();
    let shots = [Shot::core(&gouraud), Shot::core(&phong)];
    let seen: Vec<(Image, Mask, Image)> = shots
        .iter()
        .map(|s| {
            let luma = s.image(Channel::Luma);
            (model.perceive(&luma), s.mask.eroded(radius), luma)
        })
        .collect();
    let (lo, hi) =
        stretch(&[(&seen[0].0, &seen[0].1), (&seen[1].0, &seen[1].1)]).ok_or("nothing inside")?;
    let pictures: Vec<Picture> = seen
        .iter()
        .zip(&shots)
        .map(|((p, _, _), s)| Picture::grey(p, &s.mask, lo, hi))
        .collect();
    let rows: Vec<(Profile, Profile)> = seen
        .iter()
        .map(|(p, inside, luma)| {
            let r = Profile::covered_row(p, inside, ROW).ok_or("row 120 empty")?;
            let l = Profile::covered_row(luma, inside, ROW).ok_or("row 120 empty")?;
            Ok((r, l))
        })
        .collect::<Result<_, &str>>()?;
    let edge_x = crossings(&edges(&gouraud), ROW);
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    let mut frames_at = Vec::new();
    canvas.plot(|root| {
        root.fill(&WHITE)?;
        let body = root.titled(
            &format!(
                "Perceived luma I + |grad I| - sqrt(2 pi) sigma^2 LoG*I of the {SLICES}-slice cylinder \
                 (grey stretched from {lo:.0}..{hi:.0} to 0..255)"
            ),
            (FONT, TITLE - 4),
        )?;
        let (top, bottom) = body.split_vertically(TOP);
        let panels = top.split_evenly((1, 2));
        for (area, name) in panels.iter().zip(["Gouraud: bands at the edges", "Phong: smooth"]) {
            let area = area.titled(&format!("{name} (fixel's frame, 2x, row {ROW} marked)"), (FONT, CAPTION))?;
            let (x, y) = (area.get_pixel_range().0.start, area.get_pixel_range().1.start);
            frames_at.push(((x + 15) as usize, (y + 8) as usize));
        }
        let all = rows.iter().flat_map(|(r, l)| r.values.iter().chain(&l.values)).copied();
        let y = padded_range(all, 0.06).ok_or("empty profile")?;
        let x0 = rows.iter().map(|(r, _)| r.x0).min().unwrap_or(0) as f64 - 3.0;
        let x1 = rows.iter().map(|(r, _)| r.x0 + r.values.len()).max().unwrap_or(0) as f64 + 3.0;
        let mut chart = profile_chart(
            &bottom,
            &format!("row {ROW}, where the filter's window lies inside the surface: perceived (thick) and intensity (thin)"),
            "8-bit steps",
            x0..x1,
            y,
        )?;
        draw_edges(&mut chart, &edge_x, "polygon edges")?;
        for ((r, l), (colour, name)) in rows.iter().zip([(GOURAUD, "Gouraud"), (PHONG, "Phong")]) {
            chart
                .draw_series(LineSeries::new(points(l), colour.mix(0.6).stroke_width(1)))?
                .label(format!("{name}: intensity"))
                .legend(move |(x, y)| PathElement::new([(x - 12, y), (x + 12, y)], colour.mix(0.6).stroke_width(1)));
            chart
                .draw_series(LineSeries::new(points(r), colour.stroke_width(3)))?
                .label(format!("{name}: perceived"))
                .legend(move |(x, y)| PathElement::new([(x - 12, y), (x + 12, y)], colour.stroke_width(3)));
        }
        legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    })?;
    for (picture, &(x, y)) in pictures.iter().zip(&frames_at) {
        canvas.blit(picture, x, y, SCALE);
        canvas.hline(
            x,
            x + picture.width * SCALE,
            y + ROW * SCALE + SCALE / 2,
            MARK,
        );
    }
    canvas.save(path)?;
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stretch_spans_both_images_inside_only() {
        let a = Image::from_fn(3, 1, |x, _| x as f64);
        let b = Image::from_fn(3, 1, |x, _| 10.0 - x as f64);
        let all = Mask::from_fn(3, 1, |_, _| true);
        let left = Mask::from_fn(3, 1, |x, _| x == 0);
        assert_eq!(stretch(&[(&a, &all), (&b, &left)]), Some((0.0, 10.0)));
        assert_eq!(stretch(&[(&b, &all)]), Some((8.0, 10.0)));
        assert_eq!(stretch(&[(&a, &Mask::from_fn(3, 1, |_, _| false))]), None);
    }
}
