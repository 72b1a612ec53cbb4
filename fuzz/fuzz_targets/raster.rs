//! Screen-space triangle setup and traversal: arbitrary vertices (raw
//! `I16F16` bits, depths, colours) drawn by both interpolation modes and
//! several subpixel grids into a small frame.
//!
//! Invariants checked:
//! - `draw` returns `Ok` or a typed `RasterError`, and an error writes nothing;
//! - every pixel written lies inside the triangle's bounding box (of the
//!   snapped vertices: within half a subpixel unit of the raw one), and
//!   inside the frame;
//! - the depth test holds: a written pixel's Z strictly decreased, and
//!   drawing the same triangle again changes nothing;
//! - written depths and colours lie within the vertices' range (one unit of
//!   slack for `Fast`), and flat shading writes the first vertex's colour;
//! - coverage does not depend on the interpolation mode.
#![no_main]

use fixel::fixed::types::I16F16;
use fixel::{
    Exact, Fast, FrameBuf, Interpolation, RasterError, Rasterizer, Rgba, RgbaZ, ScreenVertex,
    Shading, Target,
};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

/// One vertex as the fuzzer gives it.
#[derive(Arbitrary, Debug, Clone, Copy)]
struct RawVertex {
    /// Raw `I16F16` bits, or (with `near`) a coordinate near the frame.
    x: i32,
    y: i32,
    z: u16,
    color: [u8; 4],
}

#[derive(Arbitrary, Debug)]
struct Input {
    /// Frame size, reduced to `0..=40` by `0..=24`.
    width: u8,
    height: u8,
    /// Subpixel bits: 4, 5, 6 or 8.
    bits: u8,
    /// Map coordinates into a window a little larger than the frame
    /// (otherwise raw bits, which mostly leave the guard band).
    near: bool,
    flat: bool,
    /// A triangle drawn first, so the depth buffer is not uniform.
    under: [RawVertex; 3],
    tri: [RawVertex; 3],
}

fn vertex(v: RawVertex, near: bool) -> ScreenVertex {
    let c = |b: i32| {
        if near {
            // -8..56 pixels at the full I16F16 resolution.
            b.rem_euclid(64 << 16) - (8 << 16)
        } else {
            b
        }
    };
    let [r, g, b, a] = v.color;
    ScreenVertex::new(
        I16F16::from_bits(c(v.x)),
        I16F16::from_bits(c(v.y)),
        v.z,
        Rgba::new(r, g, b, a),
    )
}

fn snapshot(t: &FrameBuf<'_>) -> Vec<RgbaZ> {
    (0..t.height()).flat_map(|y| t.row(y).to_vec()).collect()
}

fn rgba(c: Rgba) -> [u8; 4] {
    [c.r, c.g, c.b, c.a]
}

/// Draws `tri` and checks every invariant against the frame before.
fn draw_checked<M: Interpolation, const S: u32>(
    frame: &mut FrameBuf<'_>,
    tri: &[ScreenVertex; 3],
    shading: Shading,
    slack: i32,
) -> Result<(), RasterError> {
    let (w, h) = (frame.width(), frame.height());
    let before = snapshot(frame);
    let result = Rasterizer::<M, S>::new().draw(frame, tri, shading);
    let after = snapshot(frame);
    if let Err(e) = result {
        assert!(matches!(
            e,
            RasterError::OutsideGuardBand | RasterError::TargetTooLarge
        ));
        assert_eq!(before, after, "{e:?} but the frame changed");
        return Err(e);
    }
    // The snapped bounding box, widened by half a subpixel unit for the
    // rounding, in raw I16F16 units.
    let half = 1i64 << (15 - S);
    let xs = tri.map(|v| i64::from(v.x.to_bits()));
    let ys = tri.map(|v| i64::from(v.y.to_bits()));
    let (x0, x1) = (
        xs.iter().min().unwrap() - half,
        xs.iter().max().unwrap() + half,
    );
    let (y0, y1) = (
        ys.iter().min().unwrap() - half,
        ys.iter().max().unwrap() + half,
    );
    let zs = tri.map(|v| i32::from(v.z));
    let (z0, z1) = (*zs.iter().min().unwrap(), *zs.iter().max().unwrap());
    for (k, (b, a)) in before.iter().zip(&after).enumerate() {
        if b == a {
            continue;
        }
        let (i, j) = ((k % usize::from(w)) as i64, (k / usize::from(w)) as i64);
        assert!(j < i64::from(h));
        let (sx, sy) = ((i << 16) + (1 << 15), (j << 16) + (1 << 15));
        assert!(
            (x0..=x1).contains(&sx) && (y0..=y1).contains(&sy),
            "pixel ({i}, {j}) outside the bounding box of {tri:?}"
        );
        assert!(
            a.z < b.z,
            "pixel ({i}, {j}) written without passing the depth test"
        );
        let z = i32::from(a.z);
        assert!(
            (z0 - slack..=z1 + slack).contains(&z),
            "pixel ({i}, {j}) z {z} outside [{z0}, {z1}]"
        );
        match shading {
            Shading::Flat => assert_eq!(a.color, tri[0].color),
            Shading::Gouraud => {
                for c in 0..4 {
                    let vals = tri.map(|v| i32::from(rgba(v.color)[c]));
                    let (lo, hi) = (*vals.iter().min().unwrap(), *vals.iter().max().unwrap());
                    let got = i32::from(rgba(a.color)[c]);
                    assert!(
                        (lo - slack..=hi + slack).contains(&got),
                        "pixel ({i}, {j}) channel {c} = {got} outside [{lo}, {hi}]"
                    );
                }
            }
        }
    }
    // The depth test: the same triangle again writes nothing.
    let again = Rasterizer::<M, S>::new().draw(frame, tri, shading);
    assert_eq!(again, Ok(()));
    assert_eq!(after, snapshot(frame), "the second draw changed the frame");
    Ok(())
}

/// The samples `tri` covers on a cleared frame, drawn at one constant depth.
fn coverage<M: Interpolation, const S: u32>(
    w: u16,
    h: u16,
    tri: &[ScreenVertex; 3],
) -> Option<Vec<bool>> {
    let flat = tri.map(|v| ScreenVertex { z: 1000, ..v });
    let mut px = vec![RgbaZ::cleared(Rgba::BLACK); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut px, w, h).unwrap();
    Rasterizer::<M, S>::new()
        .draw(&mut frame, &flat, Shading::Flat)
        .ok()?;
    Some(px.iter().map(|p| p.z != fixel::Z_FAR).collect())
}

fn run<const S: u32>(input: &Input) {
    let (w, h) = (u16::from(input.width % 41), u16::from(input.height % 25));
    let shading = if input.flat {
        Shading::Flat
    } else {
        Shading::Gouraud
    };
    let under = input.under.map(|v| vertex(v, input.near));
    let tri = input.tri.map(|v| vertex(v, input.near));
    for exact in [true, false] {
        let mut px = vec![RgbaZ::cleared(Rgba::new(1, 2, 3, 4)); usize::from(w) * usize::from(h)];
        let mut frame = FrameBuf::new(&mut px, w, h).unwrap();
        if exact {
            let _ = draw_checked::<Exact, S>(&mut frame, &under, shading, 0);
            let _ = draw_checked::<Exact, S>(&mut frame, &tri, shading, 0);
        } else {
            let _ = draw_checked::<Fast, S>(&mut frame, &under, shading, 1);
            let _ = draw_checked::<Fast, S>(&mut frame, &tri, shading, 1);
        }
    }
    assert_eq!(
        coverage::<Exact, S>(w, h, &tri),
        coverage::<Fast, S>(w, h, &tri),
        "coverage differs between Exact and Fast"
    );
}

fuzz_target!(|input: Input| {
    match input.bits % 4 {
        0 => run::<4>(&input),
        1 => run::<5>(&input),
        2 => run::<6>(&input),
        _ => run::<8>(&input),
    }
});
