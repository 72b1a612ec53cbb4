//! Display output conversion: every 8-bit value through each conversion
//! against exact rational references (and f64 for the error figures), the
//! ordered dither's tile means and its frame-coordinate indexing, and one
//! `fill_contiguous` call a flush.

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{Gray4, Gray8, GrayColor, Rgb565, Rgb888, RgbColor};
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use fixel::target::convert::{
    bayer4, flush_as, flush_at, luma, quantize, quantize_dithered, Conversion, DisplayColor,
};
use fixel::{Frame, FrameBuf, Rgba, RgbaZ, Target};

/// `round(v m / 255)` as the exact rational `floor((2 v m + 255) / 510)`.
fn ref_nearest(v: u8, m: u32) -> u8 {
    u8::try_from((2 * u32::from(v) * m + 255) / 510).unwrap()
}

/// `floor(v m / 255 + (2 t + 1) / 32)` exactly, over the common denominator
/// 8160.
fn ref_dithered(v: u8, m: u32, t: u8) -> u8 {
    let num = 32 * u64::from(v) * u64::from(m) + 255 * (2 * u64::from(t) + 1);
    u8::try_from(num / 8160).unwrap()
}

/// BT.601 luma `(299 R + 587 G + 114 B) / 1000`, rounded half up, exactly.
fn ref_luma(r: u8, g: u8, b: u8) -> u8 {
    let s = 299 * u32::from(r) + 587 * u32::from(g) + 114 * u32::from(b);
    u8::try_from((2 * s + 1000) / 2000).unwrap()
}

fn luma_f64(r: u8, g: u8, b: u8) -> f64 {
    0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b)
}

const BITS: [(u8, u32); 4] = [(4, 15), (5, 31), (6, 63), (8, 255)];

#[test]
fn nearest_is_correctly_rounded_for_every_value() {
    for (bits, m) in BITS {
        let mut max_err = 0.0f64;
        for v in 0..=255u8 {
            let q = quantize(v, bits);
            assert_eq!(q, ref_nearest(v, m), "bits {bits}, value {v}");
            let x = f64::from(v) * f64::from(m) / 255.0;
            let err = (f64::from(q) - x).abs();
            assert!(err < 0.5, "bits {bits}, value {v}: {err}");
            max_err = max_err.max(err);
        }
        eprintln!("nearest, {bits} bits: max error {max_err:.4} step");
    }
    for v in 0..=255u8 {
        assert_eq!(quantize(v, 8), v);
    }
}

#[test]
fn dithered_is_the_floor_with_the_bayer_threshold() {
    for (bits, m) in BITS {
        for v in 0..=255u8 {
            for t in 0..16u8 {
                let q = quantize_dithered(v, bits, t);
                assert_eq!(q, ref_dithered(v, m, t), "bits {bits}, value {v}, t {t}");
                assert!(u32::from(q) <= m);
                // The floor of x + th: q - x lies in (th - 1, th].
                let x = f64::from(v) * f64::from(m) / 255.0;
                let d = f64::from(q) - x;
                let th = (f64::from(t) + 0.5) / 16.0;
                assert!(d <= th + 1e-12 && d > th - 1.0, "bits {bits}, v {v}, t {t}");
            }
            // Full and empty channels are never dithered.
            if v == 0 || v == 255 {
                let exact = u8::try_from(u32::from(v) * m / 255).unwrap();
                assert!((0..16).all(|t| quantize_dithered(v, bits, t) == exact));
            }
        }
    }
}

#[test]
fn dither_tile_means_equal_the_exact_value_within_1_32_step() {
    for (bits, m) in BITS {
        let (mut max_dev, mut sum_dev) = (0.0f64, 0.0f64);
        for v in 0..=255u8 {
            let mut sum = 0u32;
            for y in 0..4u16 {
                for x in 0..4u16 {
                    sum += u32::from(quantize_dithered(v, bits, bayer4(x, y)));
                }
            }
            // Exactly: 16 * mean - 16 * x = sum - 16 v m / 255, checked in
            // integers as |255 sum - 16 v m| <= 255 / 2, that is 1/32 step.
            let dev255 = (255 * i64::from(sum) - 16 * i64::from(v) * i64::from(m)).abs();
            assert!(2 * dev255 <= 255, "bits {bits}, value {v}: {dev255}");
            let dev = (f64::from(sum) / 16.0 - f64::from(v) * f64::from(m) / 255.0).abs();
            max_dev = max_dev.max(dev);
            sum_dev += dev;
        }
        eprintln!(
            "ordered, {bits} bits: tile mean off by max {max_dev:.4}, mean {:.4} step",
            sum_dev / 256.0
        );
        assert!(max_dev <= 1.0 / 32.0 + 1e-12);
    }
}

#[test]
fn luma_is_bt601_correctly_rounded_for_every_rgb() {
    let (mut max_err, mut sum_err) = (0.0f64, 0.0f64);
    let mut max_err_77 = 0.0f64;
    for r in 0..=255u8 {
        for g in 0..=255u8 {
            for b in 0..=255u8 {
                let y = luma(r, g, b);
                assert_eq!(y, ref_luma(r, g, b), "({r}, {g}, {b})");
                let exact = luma_f64(r, g, b);
                let err = (f64::from(y) - exact).abs();
                max_err = max_err.max(err);
                sum_err += err;
                let y77 = (77 * u32::from(r) + 150 * u32::from(g) + 29 * u32::from(b) + 128) >> 8;
                max_err_77 = max_err_77.max((f64::from(y77) - exact).abs());
            }
        }
    }
    eprintln!(
        "luma: max error {max_err:.4}, mean {:.4} LSB over 2^24 colors; \
         (77, 150, 29) >> 8 would be off by {max_err_77:.4}",
        sum_err / f64::from(1u32 << 24)
    );
    assert!(max_err <= 0.5 + 1e-9);
}

fn color(r: u8, g: u8, b: u8) -> Rgba {
    Rgba::new(r, g, b, 255)
}

#[test]
fn each_display_color_for_every_channel_value() {
    for v in 0..=255u8 {
        let w = 255 - v;
        let h = v / 3;
        let c = color(v, w, h);
        for conv in [Conversion::Nearest, Conversion::Ordered] {
            assert_eq!(
                Rgb888::from_frame(c, 3, 7, conv),
                Rgb888::new(v, w, h),
                "{v}"
            );
            assert_eq!(
                Gray8::from_frame(c, 3, 7, conv),
                Gray8::new(ref_luma(v, w, h))
            );
        }
        // Nearest Rgb565 equals embedded-graphics' own conversion.
        let near = Rgb565::from_frame(c, 0, 0, Conversion::Nearest);
        assert_eq!(
            (near.r(), near.g(), near.b()),
            (ref_nearest(v, 31), ref_nearest(w, 63), ref_nearest(h, 31))
        );
        assert_eq!(near, Rgb565::from(Rgb888::new(v, w, h)), "{v}");
        for (x, y) in [(0u16, 0u16), (1, 2), (6, 3), (13, 9)] {
            let t = bayer4(x, y);
            let d = Rgb565::from_frame(c, x, y, Conversion::Ordered);
            assert_eq!(
                (d.r(), d.g(), d.b()),
                (
                    ref_dithered(v, 31, t),
                    ref_dithered(w, 63, t),
                    ref_dithered(h, 31, t)
                )
            );
            let l = ref_luma(v, w, h);
            assert_eq!(
                Gray4::from_frame(c, x, y, Conversion::Ordered).luma(),
                ref_dithered(l, 15, t)
            );
            assert_eq!(
                Gray4::from_frame(c, x, y, Conversion::Nearest).luma(),
                ref_nearest(l, 15)
            );
        }
        // A grey keeps its channel's level.
        assert_eq!(
            Gray4::from_frame(color(v, v, v), 0, 0, Conversion::Nearest).luma(),
            ref_nearest(v, 15)
        );
    }
}

#[test]
fn gray4_error_against_the_exact_luma() {
    // Quantized from the rounded 8-bit luma: at most 1/2 step plus 15/255 of
    // the luma's 1/2 LSB.
    let bound = 0.5 + 0.5 * 15.0 / 255.0;
    let (mut max_err, mut sum_err, mut n) = (0.0f64, 0.0f64, 0u32);
    for r in (0..=255u8).step_by(3) {
        for g in (0..=255u8).step_by(3) {
            for b in (0..=255u8).step_by(3) {
                let q = Gray4::from_frame(color(r, g, b), 0, 0, Conversion::Nearest).luma();
                let err = (f64::from(q) - luma_f64(r, g, b) * 15.0 / 255.0).abs();
                assert!(err <= bound + 1e-9, "({r}, {g}, {b}): {err}");
                max_err = max_err.max(err);
                sum_err += err;
                n += 1;
            }
        }
    }
    eprintln!(
        "gray4: max error {max_err:.4}, mean {:.4} step over {n} colors (bound {bound:.4})",
        sum_err / f64::from(n)
    );
}

#[test]
fn flat_colors_dither_to_their_mean_through_a_flush() {
    // An 8 x 8 frame is four tiles; each channel's mean over it is within
    // 1/32 step of the exact value.
    let mut max_dev = 0.0f64;
    for v in (0..=255u8).step_by(5) {
        let frame = Frame::<8, 8>::new(color(v, 255 - v, v / 2));
        let mut d565 = Recorder::<Rgb565>::new(64, 64);
        flush_as(&frame, &mut d565, Conversion::Ordered).unwrap();
        let mut d4 = Recorder::<Gray4>::new(64, 64);
        flush_as(&frame, &mut d4, Conversion::Ordered).unwrap();
        let colors = &d565.fills[0].1;
        let mean =
            |f: &dyn Fn(&Rgb565) -> u8| colors.iter().map(|c| f64::from(f(c))).sum::<f64>() / 64.0;
        for (got, value, m) in [
            (mean(&|c| c.r()), v, 31.0),
            (mean(&|c| c.g()), 255 - v, 63.0),
            (mean(&|c| c.b()), v / 2, 31.0),
        ] {
            let dev = (got - f64::from(value) * m / 255.0).abs();
            assert!(dev <= 1.0 / 32.0 + 1e-12, "{v}: {dev}");
            max_dev = max_dev.max(dev);
        }
        let l = ref_luma(v, 255 - v, v / 2);
        let g4 = d4.fills[0]
            .1
            .iter()
            .map(|c| f64::from(c.luma()))
            .sum::<f64>()
            / 64.0;
        let dev = (g4 - f64::from(l) * 15.0 / 255.0).abs();
        assert!(dev <= 1.0 / 32.0 + 1e-12, "{v}: {dev}");
    }
    eprintln!("flushed flat colors: tile means off by max {max_dev:.4} step");
}

/// A 16 x 12 frame whose every pixel differs, covering many levels.
fn gradient() -> Frame<16, 12> {
    let mut frame = Frame::<16, 12>::new(Rgba::BLACK);
    for y in 0..12u16 {
        for (x, p) in frame.row_mut(y).iter_mut().enumerate() {
            let x = u8::try_from(x).unwrap();
            let y = u8::try_from(y).unwrap();
            p.color = Rgba::new(x * 16 + y, y * 21 + x, 255 - x * 7 - y * 5, 255);
        }
    }
    frame
}

#[path = "common/recorder.rs"]
mod recorder;

use recorder::Recorder;

/// The expected colors of `frame`'s rows `y0..`, columns `x0..`, placed at
/// frame position `(x0, y0)`, from the reference functions.
fn expected_565(frame: &Frame<16, 12>, conv: Conversion) -> Vec<Rgb565> {
    let mut out = Vec::new();
    for y in 0..12u16 {
        for x in 0..16u16 {
            let c = frame.pixel(x, y).unwrap().color;
            let t = bayer4(x, y);
            out.push(match conv {
                Conversion::Nearest => Rgb565::new(
                    ref_nearest(c.r, 31),
                    ref_nearest(c.g, 63),
                    ref_nearest(c.b, 31),
                ),
                Conversion::Ordered => Rgb565::new(
                    ref_dithered(c.r, 31, t),
                    ref_dithered(c.g, 63, t),
                    ref_dithered(c.b, 31, t),
                ),
            });
        }
    }
    out
}

#[test]
fn one_fill_contiguous_call_with_the_expected_colors() {
    let frame = gradient();
    let full = Rectangle::new(Point::zero(), Size::new(16, 12));
    for conv in [Conversion::Nearest, Conversion::Ordered] {
        let mut d = Recorder::<Rgb565>::new(64, 64);
        flush_as(&frame, &mut d, conv).unwrap();
        assert_eq!(d.single_pixels, 0);
        assert_eq!(d.fills.len(), 1);
        assert_eq!(d.fills[0].0, full);
        assert_eq!(d.fills[0].1, expected_565(&frame, conv), "{conv:?}");

        let mut g4 = Recorder::<Gray4>::new(64, 64);
        flush_as(&frame, &mut g4, conv).unwrap();
        assert_eq!((g4.fills.len(), g4.single_pixels), (1, 0));
        let want: Vec<Gray4> = frame
            .pixels()
            .enumerate()
            .map(|(i, p)| {
                let (x, y) = (
                    u16::try_from(i % 16).unwrap(),
                    u16::try_from(i / 16).unwrap(),
                );
                let l = ref_luma(p.color.r, p.color.g, p.color.b);
                Gray4::new(match conv {
                    Conversion::Nearest => ref_nearest(l, 15),
                    Conversion::Ordered => ref_dithered(l, 15, bayer4(x, y)),
                })
            })
            .collect();
        assert_eq!(g4.fills[0], (full, want));

        let mut g8 = Recorder::<Gray8>::new(64, 64);
        flush_as(&frame, &mut g8, conv).unwrap();
        let want: Vec<Gray8> = frame
            .pixels()
            .map(|p| Gray8::new(ref_luma(p.color.r, p.color.g, p.color.b)))
            .collect();
        assert_eq!(g8.fills, vec![(full, want)]);

        let mut c8 = Recorder::<Rgb888>::new(64, 64);
        flush_as(&frame, &mut c8, conv).unwrap();
        let want: Vec<Rgb888> = frame
            .pixels()
            .map(|p| Rgb888::new(p.color.r, p.color.g, p.color.b))
            .collect();
        assert_eq!(c8.fills, vec![(full, want)]);
    }
}

#[test]
fn mock_display_gets_every_pixel_once() {
    // MockDisplay panics on a pixel drawn twice or out of its 64 x 64.
    let frame = gradient();
    let mut display = MockDisplay::<Rgb565>::new();
    flush_as(&frame, &mut display, Conversion::Ordered).unwrap();
    assert_eq!(
        display.affected_area(),
        Rectangle::new(Point::zero(), Size::new(16, 12))
    );
    let want = expected_565(&frame, Conversion::Ordered);
    for y in 0..12 {
        for x in 0..16 {
            assert_eq!(
                display.get_pixel(Point::new(x, y)),
                Some(want[usize::try_from(y * 16 + x).unwrap()])
            );
        }
    }
}

/// Rows `y0..12` of `frame` in caller storage, as a band would hold them.
fn band_storage(frame: &Frame<16, 12>, y0: u16) -> Vec<RgbaZ> {
    (y0..12)
        .flat_map(|y| frame.row(y).iter().copied())
        .collect()
}

#[test]
fn a_band_dithers_like_the_same_rows_of_the_full_frame() {
    let frame = gradient();
    for y0 in [1u16, 2, 5, 7] {
        let mut storage = band_storage(&frame, y0);
        let band = FrameBuf::new(&mut storage, 16, 12 - y0).unwrap();

        let mut full = MockDisplay::<Rgb565>::new();
        flush_as(&frame, &mut full, Conversion::Ordered).unwrap();
        let mut part = MockDisplay::<Rgb565>::new();
        flush_at(&band, &mut part, (0, y0), Conversion::Ordered).unwrap();
        assert_eq!(
            part.affected_area(),
            Rectangle::new(
                Point::new(0, i32::from(y0)),
                Size::new(16, u32::from(12 - y0))
            )
        );
        for y in i32::from(y0)..12 {
            for x in 0..16 {
                let p = Point::new(x, y);
                assert_eq!(part.get_pixel(p), full.get_pixel(p), "y0 {y0}, {p:?}");
            }
        }

        // Gray4 through a recorder: the band's colors are the full frame's
        // from row y0 on, in one call at the offset.
        let mut full4 = Recorder::<Gray4>::new(64, 64);
        flush_as(&frame, &mut full4, Conversion::Ordered).unwrap();
        let mut part4 = Recorder::<Gray4>::new(64, 64);
        flush_at(&band, &mut part4, (0, y0), Conversion::Ordered).unwrap();
        assert_eq!(part4.fills.len(), 1);
        assert_eq!(
            part4.fills[0].1[..],
            full4.fills[0].1[usize::from(y0) * 16..]
        );
    }
    // Without the offset the pattern would differ (the dither is not the
    // same two rows down): the test above can fail.
    let mut storage = band_storage(&frame, 5);
    let band = FrameBuf::new(&mut storage, 16, 7).unwrap();
    let mut at0 = Recorder::<Rgb565>::new(64, 64);
    flush_as(&band, &mut at0, Conversion::Ordered).unwrap();
    let mut full = Recorder::<Rgb565>::new(64, 64);
    flush_as(&frame, &mut full, Conversion::Ordered).unwrap();
    assert_ne!(at0.fills[0].1[..], full.fills[0].1[5 * 16..]);
}

#[test]
fn a_horizontal_offset_shifts_area_and_dither() {
    // A 4-wide strip of columns 6..10 placed at x0 = 6 dithers like those
    // columns of the full frame.
    let frame = gradient();
    let mut storage: Vec<RgbaZ> = (0..12u16)
        .flat_map(|y| frame.row(y)[6..10].iter().copied())
        .collect();
    let strip = FrameBuf::new(&mut storage, 4, 12).unwrap();
    let mut d = Recorder::<Rgb565>::new(64, 64);
    flush_at(&strip, &mut d, (6, 0), Conversion::Ordered).unwrap();
    assert_eq!(
        d.fills[0].0,
        Rectangle::new(Point::new(6, 0), Size::new(4, 12))
    );
    let full = expected_565(&frame, Conversion::Ordered);
    let want: Vec<Rgb565> = (0..12)
        .flat_map(|y| full[y * 16 + 6..y * 16 + 10].iter().copied())
        .collect();
    assert_eq!(d.fills[0].1, want);
}
