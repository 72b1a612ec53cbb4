//! Rejected input: the guard band and targets too large, which write nothing.

use super::*;

#[test]
fn outside_guard_band_draws_nothing() {
    // S = 4, 8 x 8: the center is (4, 4), the band 1024 pixels, so a snapped
    // coordinate must lie in [-1020, 1028). 1027.9375 is the last subpixel
    // inside; 1027.96875 is a tie that rounds up to 1028, outside;
    // -1020.03125 is a tie that rounds up to -1020, inside; -1020.0625 is
    // outside. Each triangle would cover the whole frame.
    let raster = Rasterizer::<Exact, 4>::new();
    let color = Rgba::new(1, 2, 3, 4);
    let cases = [
        ([(-2.0, -2.0), (1027.9375, -2.0), (-2.0, 20.0)], Ok(())),
        (
            [(-2.0, -2.0), (1027.96875, -2.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        (
            [(-2.0, -2.0), (1028.0, -2.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(-2.0, -2.0), (20.0, -2.0), (-2.0, 1027.9375)], Ok(())),
        (
            [(-2.0, -2.0), (20.0, -2.0), (-2.0, 1028.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(-1020.03125, -2.0), (20.0, -2.0), (20.0, 20.0)], Ok(())),
        (
            [(-1020.0625, -2.0), (20.0, -2.0), (20.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(20.0, -1020.03125), (20.0, 20.0), (-2.0, 20.0)], Ok(())),
        (
            [(20.0, -1020.0625), (20.0, 20.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
    ];
    for (p, result) in cases {
        let mut frame = Frame::<8, 8>::new(BG);
        assert_eq!(
            raster.draw(&mut frame, &uniform(p, 5, color), Shading::Gouraud),
            result,
            "{p:?}"
        );
        let written = frame
            .pixels()
            .filter(|px| **px == RgbaZ { color, z: 5 })
            .count();
        let untouched = frame
            .pixels()
            .filter(|px| **px == RgbaZ::cleared(BG))
            .count();
        if result.is_ok() {
            assert_eq!(written, 64, "{p:?}");
        } else {
            assert_eq!(untouched, 64, "{p:?}");
        }
    }
}

/// Draws the triangle (0, 0), (2, 0), (0, 2) with `S` subpixel bits: inside
/// the guard band of every frame below, it covers pixel (0, 0) alone (the
/// center (1.5, 0.5) of its neighbour lies on the hypotenuse, a right edge).
fn draw_corner<const S: u32, T: Target>(frame: &mut T) -> Result<(), RasterError> {
    let p = [(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)];
    Rasterizer::<Exact, S>::new().draw(frame, &uniform(p, 5, Rgba::new(9, 9, 9, 9)), Shading::Flat)
}

/// How many pixels of `frame` are no longer cleared, and the first of them.
fn written<const W: usize, const H: usize>(frame: &Frame<W, H>) -> (usize, Option<(usize, usize)>) {
    let mut count = 0;
    let mut first = None;
    for (y, row) in frame.rows().iter().enumerate() {
        for (x, px) in row.iter().enumerate() {
            if *px != RgbaZ::cleared(BG) {
                count += 1;
                first = first.or(Some((x, y)));
            }
        }
    }
    (count, first)
}

#[test]
fn target_too_large_draws_nothing() {
    // A target with ceil(W / 2) > 2^(14 - S) is refused: at S = 8 (64 pixels)
    // widths or heights up to 128 are accepted and 129 is not; at S = 4
    // (1024 pixels), 2048 is accepted and 2049 is not.
    let refused = Err(RasterError::TargetTooLarge);
    let drawn = (1, Some((0, 0)));
    let mut f = Frame::<129, 2>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<2, 129>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<128, 128>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    let mut f = Frame::<127, 1>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    let mut f = Frame::<2049, 1>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<1, 2049>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<2048, 1>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    // S = 6: 256 pixels, so 512 is accepted and 513 is not.
    let mut f = Frame::<513, 1>::new(BG);
    assert_eq!(draw_corner::<6, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<1, 512>::new(BG);
    assert_eq!(draw_corner::<6, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
}

#[test]
fn empty_target_still_checks_the_guard_band() {
    // A 0 x 5 target has its center at (0, 2): at S = 4 a snapped x must lie
    // in [-1024, 1024). Nothing can be drawn, but the same triangles are
    // refused as on any target.
    let mut none: [RgbaZ; 0] = [];
    let mut target = crate::target::FrameBuf::new(&mut none, 0, 5).unwrap();
    let raster = Rasterizer::<Exact, 4>::new();
    let color = Rgba::new(1, 2, 3, 4);
    let inside = [(0.0, 0.0), (1023.9375, 0.0), (0.0, 3.0)];
    let outside = [(0.0, 0.0), (1024.0, 0.0), (0.0, 3.0)];
    assert_eq!(
        raster.draw(&mut target, &uniform(inside, 5, color), Shading::Flat),
        Ok(())
    );
    assert_eq!(
        raster.draw(&mut target, &uniform(outside, 5, color), Shading::Flat),
        Err(RasterError::OutsideGuardBand)
    );
}
