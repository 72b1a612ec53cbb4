//! Colors as the frame stores them: 8 bits per channel.

/// A color with 8-bit red, green, blue and alpha channels.
///
/// Range and resolution: each channel is an integer in `0..=255`, where 255 is
/// full intensity (and, for alpha, fully opaque). This is the storage format
/// of the frame; lighting results are clamped to `[0, 1]` and rounded to the
/// nearest `x * 255` before they become a `Rgba`.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, zerocopy::IntoBytes, zerocopy::FromBytes,
)]
#[repr(C)]
pub struct Rgba {
    /// Red, `0..=255`.
    pub r: u8,
    /// Green, `0..=255`.
    pub g: u8,
    /// Blue, `0..=255`.
    pub b: u8,
    /// Alpha, `0..=255`, 255 = opaque.
    pub a: u8,
}

impl Rgba {
    /// Opaque black, the default background.
    pub const BLACK: Self = Self::new(0, 0, 0, 255);

    /// A color from its four channels.
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Self {
        Self { r, g, b, a }
    }

    /// The channels in the order R, G, B, A.
    pub const fn to_array(self) -> [u8; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// A color from channels in the order R, G, B, A.
    pub const fn from_array(c: [u8; 4]) -> Self {
        Self::new(c[0], c[1], c[2], c[3])
    }
}
