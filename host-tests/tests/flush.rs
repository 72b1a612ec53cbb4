//! `flush` to embedded-graphics displays: every pixel once, in `Rgb888` and
//! `Rgb565`, in one `fill_contiguous` call.

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{Rgb565, Rgb888, RgbColor};
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use fixel::fixed::types::I16F16;
use fixel::{
    flush, Exact, Frame, FrameBuf, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target,
};

/// A 16 x 12 frame with a Gouraud triangle over a grey background, so the
/// flushed colors vary from pixel to pixel.
fn scene() -> Frame<16, 12> {
    let mut frame = Frame::new(Rgba::new(128, 64, 32, 255));
    let v = |x: i32, y: i32, c: [u8; 4]| {
        ScreenVertex::new(
            I16F16::from_num(x),
            I16F16::from_num(y),
            100,
            Rgba::from_array(c),
        )
    };
    let tri = [
        v(1, 1, [255, 0, 0, 255]),
        v(15, 3, [0, 255, 0, 255]),
        v(4, 11, [0, 0, 255, 255]),
    ];
    Rasterizer::<Exact, 4>::new()
        .draw(&mut frame, &tri, Shading::Gouraud)
        .unwrap();
    frame
}

fn rgb888(p: RgbaZ) -> Rgb888 {
    Rgb888::new(p.color.r, p.color.g, p.color.b)
}

#[test]
fn rgb888_gets_every_pixel_once_and_exactly() {
    let frame = scene();
    // MockDisplay panics on a pixel drawn twice or out of bounds.
    let mut display = MockDisplay::<Rgb888>::new();
    flush(&frame, &mut display).unwrap();
    for y in 0..12u16 {
        for x in 0..16u16 {
            let got = display.get_pixel(Point::new(i32::from(x), i32::from(y)));
            assert_eq!(got, Some(rgb888(frame.pixel(x, y).unwrap())), "({x}, {y})");
        }
    }
    assert_eq!(
        display.affected_area(),
        Rectangle::new(Point::zero(), Size::new(16, 12))
    );
    // The triangle is there: a blend of its vertex colors near its first
    // vertex, the background beyond its far corner.
    let near_red = display.get_pixel(Point::new(2, 2)).unwrap();
    assert!(
        near_red.r() > 200 && near_red.g() < 40 && near_red.b() < 40,
        "{near_red:?}"
    );
    assert_eq!(
        display.get_pixel(Point::new(15, 11)),
        Some(Rgb888::new(128, 64, 32))
    );
}

#[test]
fn rgb565_gets_the_embedded_graphics_conversion() {
    let frame = scene();
    let mut display = MockDisplay::<Rgb565>::new();
    flush(&frame, &mut display).unwrap();
    for y in 0..12u16 {
        for x in 0..16u16 {
            let got = display.get_pixel(Point::new(i32::from(x), i32::from(y)));
            assert_eq!(
                got,
                Some(Rgb565::from(rgb888(frame.pixel(x, y).unwrap()))),
                "({x}, {y})"
            );
        }
    }
    // The background's channels scale by 31/255, 63/255 and 31/255, rounded:
    // 128 -> 15.6, 64 -> 15.8, 32 -> 3.9.
    let bg = display.get_pixel(Point::new(15, 11)).unwrap();
    assert_eq!((bg.r(), bg.g(), bg.b()), (16, 16, 4));
}

#[test]
fn rgb565_keeps_full_channels_full() {
    let mut display = MockDisplay::<Rgb565>::new();
    flush(&Frame::<3, 1>::new(Rgba::new(255, 0, 0, 255)), &mut display).unwrap();
    assert_eq!(
        display.get_pixel(Point::new(2, 0)),
        Some(Rgb565::new(31, 0, 0))
    );
    let mut white = MockDisplay::<Rgb565>::new();
    flush(&Frame::<1, 1>::new(Rgba::new(255, 255, 255, 0)), &mut white).unwrap();
    assert_eq!(
        white.get_pixel(Point::zero()),
        Some(Rgb565::new(31, 63, 31))
    );
}

#[path = "common/recorder.rs"]
mod recorder;

use recorder::Recorder;

#[test]
fn one_fill_contiguous_call_in_row_order() {
    let frame = scene();
    let mut display = Recorder::<Rgb888>::new(16, 12);
    flush(&frame, &mut display).unwrap();
    assert_eq!(display.single_pixels, 0);
    assert_eq!(display.fills.len(), 1);
    let (area, colors) = &display.fills[0];
    assert_eq!(*area, Rectangle::new(Point::zero(), Size::new(16, 12)));
    let expected: Vec<Rgb888> = frame.pixels().map(|p| rgb888(*p)).collect();
    assert_eq!(colors, &expected);
}

#[test]
fn frame_buf_flushes_like_a_frame() {
    let frame = scene();
    let mut storage: Vec<RgbaZ> = frame.pixels().copied().collect();
    let buf = FrameBuf::new(&mut storage, 16, 12).unwrap();
    let (mut a, mut b) = (
        Recorder::<Rgb888>::new(16, 12),
        Recorder::<Rgb888>::new(16, 12),
    );
    flush(&frame, &mut a).unwrap();
    flush(&buf, &mut b).unwrap();
    assert_eq!(a.fills, b.fills);
}
