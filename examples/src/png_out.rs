//! PNG encoding of a target's color and depth, exactly as stored.

use fixel::Target;
use png::{BitDepth, ColorType, EncodingError};

/// The color of every pixel as an RGBA PNG, 8 bits per channel: exactly the
/// target's R, G, B and A, row after row.
pub fn color_png<T: Target + ?Sized>(target: &T) -> Result<Vec<u8>, EncodingError> {
    let mut data = Vec::with_capacity(4 * samples(target));
    for y in 0..target.height() {
        data.extend(target.row(y).iter().flat_map(|p| p.color.to_array()));
    }
    encode(
        target.width(),
        target.height(),
        ColorType::Rgba,
        BitDepth::Eight,
        &data,
    )
}

/// The depth of every pixel as a greyscale PNG, 16 bits per sample: exactly
/// the target's Z (0 near, 65535 far), big-endian as PNG stores it.
pub fn depth_png<T: Target + ?Sized>(target: &T) -> Result<Vec<u8>, EncodingError> {
    let mut data = Vec::with_capacity(2 * samples(target));
    for y in 0..target.height() {
        data.extend(target.row(y).iter().flat_map(|p| p.z.to_be_bytes()));
    }
    encode(
        target.width(),
        target.height(),
        ColorType::Grayscale,
        BitDepth::Sixteen,
        &data,
    )
}

fn samples<T: Target + ?Sized>(target: &T) -> usize {
    usize::from(target.width()) * usize::from(target.height())
}

/// A `width x height` PNG of `data`, samples row after row in `color` and
/// `depth` (big-endian above 8 bits, as PNG stores them).
pub(crate) fn encode(
    width: u16,
    height: u16,
    color: ColorType,
    depth: BitDepth,
    data: &[u8],
) -> Result<Vec<u8>, EncodingError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, u32::from(width), u32::from(height));
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(data)?;
    writer.finish()?;
    Ok(out)
}
