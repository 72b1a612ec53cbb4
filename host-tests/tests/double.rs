//! Double buffering: frames drawn into the back of a `DoubleBuffer` and
//! presented equal a plain `FrameBuf` render, bit for bit; the front keeps
//! the presented frame while the next is drawn; a flush of the front is one
//! `fill_contiguous` call with the front's colors; storage of the wrong size
//! is refused with a typed error.

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{Gray4, Gray8, Rgb565, Rgb888};
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use fixel::fixed::types::I16F16;
use fixel::pipeline::draw_mesh;
use fixel::target::convert::{flush_as, Conversion};
use fixel::target::double::{DoubleBuffer, DoubleBufferError, FrontPixel};
use fixel::{Exact, FrameBuf, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, SizeError, Target};
use fixel_host_tests::oracle3d::Shading as Method3d;
use fixel_host_tests::scene3d::{benchmark_sphere, Scene3d};

const BACKGROUND: Rgba = Rgba::new(10, 20, 30, 40);

/// Draws every mesh of `s` into `target` (already cleared).
fn draw_scene<T: Target>(s: &Scene3d, target: &mut T) {
    let raster = Rasterizer::<Exact, 4>::new();
    let camera = s.camera().unwrap();
    let lights = s.lights(&camera).unwrap();
    for (k, spec) in s.meshes.iter().enumerate() {
        let storage = spec.storage();
        let draw = s.draw(k, &storage).unwrap();
        draw_mesh(&raster, target, &camera, &lights, &draw).unwrap();
    }
}

/// The plain full-frame render of `s` into a `FrameBuf`.
fn frame_buf_render(s: &Scene3d) -> Vec<RgbaZ> {
    let (w, h) = (s.scene.width, s.scene.height);
    let mut pixels = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut pixels, w, h).unwrap();
    draw_scene(s, &mut frame);
    pixels
}

fn colors(pixels: &[RgbaZ]) -> Vec<Rgba> {
    pixels.iter().map(|p| p.color).collect()
}

#[path = "common/recorder.rs"]
mod recorder;

use recorder::Recorder;

/// The one fill a recorder received: its area must be the whole `w x h`
/// frame at the origin, and no single pixel may have been drawn.
fn one_fill<C: Clone>(r: &Recorder<C>, w: u16, h: u16) -> Vec<C> {
    assert_eq!(r.single_pixels, 0, "pixels drawn one by one");
    assert_eq!(r.fills.len(), 1, "fill_contiguous calls");
    let (area, colors) = &r.fills[0];
    assert_eq!(
        *area,
        Rectangle::new(Point::zero(), Size::new(u32::from(w), u32::from(h)))
    );
    colors.clone()
}

/// Gouraud, then Phong, then Gouraud again into the back of one
/// `DoubleBuffer` with an `Rgba` front: after each `present` the front holds
/// exactly the colors of the plain render of that frame and the back its R,
/// G, B, A and Z; while the next frame is drawn the front does not change.
#[test]
fn presented_frames_equal_frame_buf_renders() {
    let scenes = [Method3d::Gouraud, Method3d::Phong, Method3d::Gouraud].map(benchmark_sphere);
    let (w, h) = (scenes[0].scene.width, scenes[0].scene.height);
    let n = usize::from(w) * usize::from(h);
    let want: Vec<Vec<RgbaZ>> = scenes.iter().map(frame_buf_render).collect();
    // The two methods give different frames, so the test can tell them apart.
    let differ = colors(&want[0])
        .iter()
        .zip(colors(&want[1]))
        .filter(|(a, b)| **a != *b)
        .count();
    assert!(differ > 1000, "Gouraud and Phong differ in {differ} pixels");
    assert_eq!(want[0], want[2]);

    // Garbage in both planes: the buffer must not depend on their contents.
    let mut back = vec![RgbaZ::cleared(Rgba::new(1, 2, 3, 4)); n];
    let mut front = vec![Rgba::new(5, 6, 7, 8); n];
    let mut buffers = DoubleBuffer::new(&mut back, &mut front, w, h).unwrap();
    assert_eq!((buffers.width(), buffers.height()), (w, h));
    let mut shown = buffers.front().to_vec();
    for (s, want) in scenes.iter().zip(&want) {
        buffers.clear(BACKGROUND);
        assert_eq!(buffers.front(), &shown[..], "clear changed the front");
        {
            // Draw while the front is held, as a flush in progress would.
            let (back, front) = buffers.split();
            draw_scene(s, back);
            assert_eq!(front, &shown[..], "drawing changed the front");
        }
        assert_eq!(buffers.front(), &shown[..], "drawing changed the front");
        assert_eq!(buffers.back().pixels(), &want[..], "back differs");
        buffers.present();
        assert_eq!(buffers.front(), &colors(want)[..], "front after present");
        assert_eq!(
            buffers.back().pixels(),
            &want[..],
            "present changed the back"
        );
        shown = buffers.front().to_vec();
    }
}

/// A display-color front takes the conversion when presented: for Rgb565
/// (nearest and dithered), Gray8 and Gray4 it holds exactly what `flush_as`
/// of the plain render sends, and its flush sends the front as it is, in
/// one `fill_contiguous` call.
#[test]
fn display_color_fronts_equal_flush_as_of_the_render() {
    fn check<C>(s: &Scene3d, want: &mut [RgbaZ], conversion: Conversion)
    where
        C: FrontPixel + fixel::target::convert::DisplayColor + core::fmt::Debug,
    {
        let (w, h) = (s.scene.width, s.scene.height);
        let n = usize::from(w) * usize::from(h);
        let mut expected = Recorder::<C>::new(w, h);
        let frame = FrameBuf::new(want, w, h).unwrap();
        flush_as(&frame, &mut expected, conversion).unwrap();
        let expected = one_fill(&expected, w, h);

        let mut back = vec![RgbaZ::default(); n];
        let mut front = vec![expected[0]; n];
        let mut buffers = DoubleBuffer::new(&mut back, &mut front, w, h).unwrap();
        buffers.clear(BACKGROUND);
        draw_scene(s, buffers.back());
        buffers.present_as(conversion);
        assert_eq!(buffers.front(), &expected[..], "{conversion:?}");
        let mut display = Recorder::<C>::new(w, h);
        buffers.flush(&mut display).unwrap();
        assert_eq!(one_fill(&display, w, h), expected, "{conversion:?}");
    }
    for method in [Method3d::Gouraud, Method3d::Phong] {
        let s = benchmark_sphere(method);
        let mut want = frame_buf_render(&s);
        for conversion in [Conversion::Nearest, Conversion::Ordered] {
            check::<Rgb565>(&s, &mut want, conversion);
            check::<Gray4>(&s, &mut want, conversion);
        }
        check::<Gray8>(&s, &mut want, Conversion::Nearest);
        check::<Rgb888>(&s, &mut want, Conversion::Nearest);
    }
}

/// An `Rgba` front flushed through a conversion sends exactly what
/// `flush_as` of the plain render sends, in one `fill_contiguous` call.
#[test]
fn rgba_front_flushes_like_the_render() {
    let s = benchmark_sphere(Method3d::Phong);
    let (w, h) = (s.scene.width, s.scene.height);
    let mut want = frame_buf_render(&s);
    let n = want.len();
    let mut back = vec![RgbaZ::default(); n];
    let mut front = vec![Rgba::BLACK; n];
    let mut buffers = DoubleBuffer::new(&mut back, &mut front, w, h).unwrap();
    buffers.clear(BACKGROUND);
    draw_scene(&s, buffers.back());
    buffers.present();
    let frame = FrameBuf::new(&mut want, w, h).unwrap();
    for conversion in [Conversion::Nearest, Conversion::Ordered] {
        let (mut a, mut b) = (Recorder::<Rgb565>::new(w, h), Recorder::<Rgb565>::new(w, h));
        flush_as(&frame, &mut a, conversion).unwrap();
        buffers.flush_as(&mut b, conversion).unwrap();
        assert_eq!(one_fill(&b, w, h), one_fill(&a, w, h), "{conversion:?}");
    }
    let mut rgb = Recorder::<Rgb888>::new(w, h);
    buffers.flush_as(&mut rgb, Conversion::Nearest).unwrap();
    let expected: Vec<Rgb888> = buffers
        .front()
        .iter()
        .map(|c| Rgb888::new(c.r, c.g, c.b))
        .collect();
    assert_eq!(one_fill(&rgb, w, h), expected);
}

/// A small Gouraud triangle, flushed to embedded-graphics' `MockDisplay`
/// (which panics on a pixel drawn twice or off the display): every pixel of
/// the display is the front's color, and the front is the frame's.
#[test]
fn mock_display_shows_the_front() {
    let (w, h) = (16u16, 12u16);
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
    let raster = Rasterizer::<Exact, 4>::new();
    let mut plain = vec![RgbaZ::cleared(BACKGROUND); 16 * 12];
    raster
        .draw(
            &mut FrameBuf::new(&mut plain, w, h).unwrap(),
            &tri,
            Shading::Gouraud,
        )
        .unwrap();

    let mut back = [RgbaZ::default(); 16 * 12];
    let mut front = [Rgb565::new(0, 0, 0); 16 * 12];
    let mut buffers = DoubleBuffer::new(&mut back, &mut front, w, h).unwrap();
    buffers.clear(BACKGROUND);
    raster.draw(buffers.back(), &tri, Shading::Gouraud).unwrap();
    buffers.present();
    let mut display = MockDisplay::<Rgb565>::new();
    buffers.flush(&mut display).unwrap();
    for y in 0..h {
        for x in 0..w {
            let i = usize::from(y) * usize::from(w) + usize::from(x);
            let c = plain[i].color;
            let want = Rgb565::from(Rgb888::new(c.r, c.g, c.b));
            assert_eq!(buffers.front()[i], want, "({x}, {y})");
            let p = Point::new(i32::from(x), i32::from(y));
            assert_eq!(display.get_pixel(p), Some(want), "({x}, {y})");
        }
    }
    // Nothing outside the frame.
    assert_eq!(display.get_pixel(Point::new(16, 0)), None);
    assert_eq!(display.get_pixel(Point::new(0, 12)), None);
}

/// Storage of the wrong size is refused, naming the plane, the back first.
#[test]
fn storage_size_errors() {
    let mut back = vec![RgbaZ::default(); 12];
    let mut front = vec![Rgba::BLACK; 12];
    let mut short_back = vec![RgbaZ::default(); 11];
    let mut long_front = vec![Rgba::BLACK; 13];
    let e = DoubleBuffer::new(&mut short_back, &mut front, 4, 3).unwrap_err();
    assert_eq!(
        e,
        DoubleBufferError::Back(SizeError {
            needed: 12,
            given: 11
        })
    );
    assert_eq!(
        e.to_string(),
        "back plane: frame storage holds 11 pixels, the dimensions need 12"
    );
    let e = DoubleBuffer::new(&mut back, &mut long_front, 4, 3).unwrap_err();
    assert_eq!(
        e,
        DoubleBufferError::Front(SizeError {
            needed: 12,
            given: 13
        })
    );
    assert!(e.to_string().starts_with("front plane: "));
    // Both wrong: the back is reported.
    let e = DoubleBuffer::new(&mut short_back, &mut long_front, 4, 3).unwrap_err();
    assert!(matches!(e, DoubleBufferError::Back(_)));
    // A longer back is refused too (exactly width x height).
    let e = DoubleBuffer::new(&mut back, &mut front[..6], 2, 3).unwrap_err();
    assert_eq!(
        e,
        DoubleBufferError::Back(SizeError {
            needed: 6,
            given: 12
        })
    );
    let mut rgb565 = vec![Rgb565::new(0, 0, 0); 12];
    assert!(matches!(
        DoubleBuffer::new(&mut back[..6], &mut rgb565, 2, 3),
        Err(DoubleBufferError::Front(SizeError {
            needed: 6,
            given: 12
        }))
    ));
    // An empty frame is allowed, and presents and flushes nothing.
    let mut buffers = DoubleBuffer::new(&mut back[..0], &mut front[..0], 0, 3).unwrap();
    buffers.present();
    let mut display = Recorder::<Rgb888>::new(0, 3);
    buffers.flush_as(&mut display, Conversion::Ordered).unwrap();
    assert!(one_fill(&display, 0, 3).is_empty());
}

/// The memory table of the module docs: 6 bytes a pixel for the back plus
/// the front color's size.
#[test]
fn memory_cost() {
    assert_eq!(core::mem::size_of::<RgbaZ>(), 6);
    assert_eq!(core::mem::size_of::<Rgba>(), 4);
    assert_eq!(core::mem::size_of::<Rgb888>(), 4);
    assert_eq!(core::mem::size_of::<Rgb565>(), 2);
    assert_eq!(core::mem::size_of::<Gray8>(), 1);
    assert_eq!(core::mem::size_of::<Gray4>(), 1);
    let cost = |w: usize, h: usize, front: usize| w * h * (6 + front);
    let table = [(128, 64), (240, 240), (320, 240)].map(|(w, h)| {
        [
            cost(w, h, 0),
            cost(w, h, core::mem::size_of::<Rgba>()),
            cost(w, h, core::mem::size_of::<Rgb565>()),
            cost(w, h, core::mem::size_of::<Gray8>()),
        ]
    });
    assert_eq!(
        table,
        [
            [49_152, 81_920, 65_536, 57_344],
            [345_600, 576_000, 460_800, 403_200],
            [460_800, 768_000, 614_400, 537_600],
        ]
    );
}
