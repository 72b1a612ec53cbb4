//! The word of a triangle's first row in the active bands' list
//! ([`super::MeshPass::first_rows`]): `u16` for any frame, `u8` (half the
//! RAM: 960 bytes for the 960 triangles of the reference sphere) for a
//! frame of at most 254 rows.

/// A first row kept in a `u8` or a `u16`, its largest value standing for
/// none (a triangle that is never drawn).
///
/// Every row a frame of `height` rows stores, from `0` to `height` (the
/// row after the last band, "never again"), must lie below [`FirstRow::NONE`]:
/// [`super::MeshPass::first_rows`] and [`super::MeshPass::draw_band_active`]
/// refuse a taller frame ([`super::DrawError::RowsTooMany`]). Rows at or
/// past it, of triangles below the frame, are stored as `NONE`: no band
/// reaches them either way.
pub trait FirstRow: Copy + private::Sealed {
    /// None: `u8::MAX` or `u16::MAX`.
    const NONE: Self;
    /// Row `r`, or [`FirstRow::NONE`] for a row at or past it.
    fn of(r: u16) -> Self;
    /// The row.
    fn get(self) -> u16;
}

impl FirstRow for u16 {
    const NONE: Self = u16::MAX;
    #[inline(always)]
    fn of(r: u16) -> Self {
        r
    }
    #[inline(always)]
    fn get(self) -> u16 {
        self
    }
}

impl FirstRow for u8 {
    const NONE: Self = u8::MAX;
    #[inline(always)]
    fn of(r: u16) -> Self {
        // At most 255 after the `min`: exact.
        r.min(u16::from(u8::MAX)) as u8
    }
    #[inline(always)]
    fn get(self) -> u16 {
        u16::from(self)
    }
}

/// Whether a frame of `height` rows keeps its first rows in `F`: every row
/// from `0` to `height` below [`FirstRow::NONE`].
pub(super) fn holds<F: FirstRow>(height: u16) -> bool {
    height < F::NONE.get()
}

mod private {
    pub trait Sealed {}
    impl Sealed for u8 {}
    impl Sealed for u16 {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_below_none_and_saturate_at_it() {
        for r in [0u16, 1, 200, 254] {
            assert_eq!(u8::of(r).get(), r);
            assert_eq!(u16::of(r).get(), r);
        }
        assert_eq!(u8::of(255), u8::NONE);
        assert_eq!(u8::of(4000), u8::NONE);
        assert_eq!(u16::of(u16::MAX), u16::NONE);
        assert!(holds::<u8>(254) && !holds::<u8>(255));
        assert!(holds::<u16>(2048) && !holds::<u16>(u16::MAX));
    }
}
