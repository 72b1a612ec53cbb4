//! The checks serde's types cannot express, and the conversion to [`Scene`].

use fixel::fixed::types::I16F16;
use fixel::{Rgba, ScreenVertex, Shading};

use super::file::{SceneFile, ShadingFile, TriangleFile, VertexFile};
use super::{Scene, SceneError, Triangle};
use crate::render::{GUARD_BAND, MAX_SIDE, SUBPIXEL_BITS};

/// Checks a parsed file without 3D keys and converts it to a [`Scene`].
pub(super) fn scene(file: SceneFile) -> Result<Scene, SceneError> {
    let width = side("width", file.width)?;
    let height = side("height", file.height)?;
    let triangles = file
        .triangles
        .ok_or_else(|| SceneError::new("", "missing field `triangles`"))?
        .into_iter()
        .enumerate()
        .map(|(i, t)| triangle(&format!("triangles[{i}]"), t, width, height))
        .collect::<Result<_, _>>()?;
    Ok(Scene {
        width,
        height,
        background: Rgba::from_array(file.background),
        triangles,
    })
}

/// A width or height: at least one pixel, and no larger than the guard band
/// admits (the rasterizer refuses larger targets).
pub(super) fn side(key: &str, value: u16) -> Result<u16, SceneError> {
    if value == 0 {
        Err(SceneError::new(key, "must be at least 1 pixel, found 0"))
    } else if value > MAX_SIDE {
        Err(SceneError::new(
            key,
            format!(
                "{value} pixels is larger than the rasterizer admits: at most {MAX_SIDE} \
                 with {SUBPIXEL_BITS} subpixel bits (the guard band)"
            ),
        ))
    } else {
        Ok(value)
    }
}

fn triangle(path: &str, t: TriangleFile, width: u16, height: u16) -> Result<Triangle, SceneError> {
    let [a, b, c]: [VertexFile; 3] = t.vertices.try_into().map_err(|v: Vec<_>| {
        SceneError::new(
            format!("{path}.vertices"),
            format!("a triangle needs exactly 3 vertices, found {}", v.len()),
        )
    })?;
    let vertex = |j: usize, v: VertexFile| -> Result<ScreenVertex, SceneError> {
        let path = format!("{path}.vertices[{j}]");
        Ok(ScreenVertex::new(
            coordinate(&path, "x", v.x, width)?,
            coordinate(&path, "y", v.y, height)?,
            v.z,
            Rgba::from_array(v.color),
        ))
    };
    let vertices = [vertex(0, a)?, vertex(1, b)?, vertex(2, c)?];
    let shading = match t.shading {
        ShadingFile::Gouraud => Shading::Gouraud,
        ShadingFile::Flat => Shading::Flat,
    };
    Ok(Triangle { vertices, shading })
}

/// One coordinate in pixels, converted to `I16F16` (rounded to nearest) and
/// checked against the guard band around the center of an axis `side`
/// pixels long.
fn coordinate(path: &str, axis: &str, value: f64, side: u16) -> Result<I16F16, SceneError> {
    let path = format!("{path}.{axis}");
    let fx = I16F16::checked_from_num(value).ok_or_else(|| {
        SceneError::new(
            &path,
            format!("{value} is outside the range of positions (I16F16): -32768 <= {axis} < 32768"),
        )
    })?;
    // The rasterizer's snap, floor(v * 2^S + 1/2) in subpixel units, taken
    // on the I16F16 bits (16 fraction bits); i64 keeps the addition of half a
    // unit from overflowing at the top of the range.
    let shift = 16 - SUBPIXEL_BITS;
    let snapped = (i64::from(fx.to_bits()) + (1 << (shift - 1))) >> shift;
    let center = i64::from(side / 2) << SUBPIXEL_BITS;
    let band = i64::from(GUARD_BAND) << SUBPIXEL_BITS;
    if (-band..band).contains(&(snapped - center)) {
        return Ok(fx);
    }
    // The admitted interval in pixels: snapped - center in [-band, band)
    // holds exactly for v in [c - G - h, c + G - h), h half a subpixel unit.
    let half = 0.5 / f64::from(1u32 << SUBPIXEL_BITS);
    let c = f64::from(side / 2);
    let g = f64::from(GUARD_BAND);
    Err(SceneError::new(
        path,
        format!(
            "{value} is outside the guard band: every vertex must snap to within {GUARD_BAND} \
             pixels of the target's center ({axis} = {c}), that is {} <= {axis} < {}",
            c - g - half,
            c + g - half
        ),
    ))
}
