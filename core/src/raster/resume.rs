//! Triangles set up once and drawn band after band.
//!
//! Strip rendering draws a frame one band of rows at a time. A triangle
//! that spans several bands would be set up again in each (snapped,
//! its planes divided, its edge walkers settled) if it were drawn with the
//! 3D entry points of [`super::lit`]. [`Rasterizer::start_flat`] and
//! [`Rasterizer::start_intensity`] set it up once, for the rows of the
//! band and all the rows below it, draw the band's rows and return the
//! walk paused at the next row ([`Paused`]); [`Paused::resume`] draws the
//! next band's rows from there.
//!
//! The samples and their values are those of the one-shot draw, bit for
//! bit: the setup is the one-shot setup's over more rows (the steppers'
//! word and origin come from the full frame's rectangle either way), and a
//! paused walk holds exactly the state the one-shot walk has between two
//! rows (its columns in 16 bits, the walk stepped where it lies, never
//! copied). The contract's pixel operations get their specialized loop, the
//! others share the general one. Only steppers in 32-bit words are paused
//! (a [`Paused`] is then at most 196 bytes); a triangle whose planes need
//! 64-bit words gets
//! [`Started::Wide`] and is drawn band by band as before.

use super::interp::Interpolation;
use super::lit::{Channels, Cull, IntensityShader, Position};
use super::ops::{dispatch_lean, Pass, PixelOps, Writer};
use super::traverse::Traversal;
use super::{FlatShader, PixelShader, Prepared, RasterError, Rasterizer, Setup};
use crate::color::Rgba;
use crate::target::band::RowWindow;

/// The stepper of every paused plane: a 16-bit value in a 32-bit word.
type Step<M> = <M as Interpolation>::Step<i32, 16>;

/// What a paused triangle's samples are shaded with. Word-aligned (8
/// bytes, not 5): moved with word loads and stores, not a call of
/// `memcpy` on the Cortex-M cores.
#[derive(Clone, Copy, Debug)]
#[repr(align(4))]
enum Paint {
    /// One color ([`Rasterizer::draw_flat`]).
    Flat(Rgba),
    /// R, G, B intensities in 8.8, one alpha
    /// ([`Rasterizer::draw_intensity`]).
    Intensity(u8),
}

/// A triangle set up once, drawn down to some row of its frame, waiting to
/// draw the rows below in the next band.
#[derive(Clone, Copy, Debug)]
pub struct Paused<M: Interpolation> {
    /// Columns in 16 bits: 28 bytes less than the one-shot walk's.
    walk: Traversal<i16>,
    /// The depth plane and the intensity planes (unused by a flat
    /// triangle), as the walk's cursor: stepped where they lie, not copied
    /// out and back at every resume.
    cursor: (Step<M>, [Step<M>; 3]),
    paint: Paint,
    ops: PixelOps,
}

/// What starting a triangle did.
#[derive(Clone, Copy, Debug)]
pub enum Started<M: Interpolation> {
    /// Culled, or of zero area after snapping: nothing drawn
    /// (`Ok(false)` of the one-shot draw).
    Culled,
    /// Kept, and every row of it is drawn (or it has none in the frame).
    Done,
    /// Kept, the band's rows drawn, rows below it left.
    Paused(Paused<M>),
    /// Kept, but its planes need 64-bit steppers, which are not paused:
    /// nothing drawn; draw it with the one-shot entry point in each band.
    Wide,
}

/// What starting a triangle in place did ([`Started`], its paused walk
/// left where the caller asked).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Start {
    Culled,
    Done,
    /// The paused walk is in the caller's place.
    Paused,
    Wide,
}

impl Start {
    /// The [`Started`] of this start, the paused walk taken from `place`.
    fn started<M: Interpolation>(self, place: Option<Paused<M>>) -> Started<M> {
        match (self, place) {
            (Start::Culled, _) => Started::Culled,
            (Start::Wide, _) => Started::Wide,
            (Start::Paused, Some(p)) => Started::Paused(p),
            (Start::Done | Start::Paused, _) => Started::Done,
        }
    }
}

impl<M: Interpolation, const S: u32> Rasterizer<M, S> {
    /// [`Rasterizer::draw_flat_ops`] set up for the rows of `band` and every
    /// row of its frame below them, drawn in `band`'s rows.
    ///
    /// # Errors
    ///
    /// As [`Rasterizer::draw_flat`].
    pub fn start_flat<T: RowWindow + ?Sized>(
        &self,
        band: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        color: Rgba,
        ops: PixelOps,
    ) -> Result<Started<M>, RasterError> {
        let mut place = None;
        let start = self.start_flat_in(band, pos, cull, color, ops, &mut place)?;
        Ok(start.started(place))
    }

    /// [`Rasterizer::start_flat`] with the paused walk made in `place`
    /// (`Some` exactly when it pauses), not returned: the band loop sets a
    /// triangle up straight into its slot of the active list.
    pub(crate) fn start_flat_in<T: RowWindow + ?Sized>(
        &self,
        band: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        color: Rgba,
        ops: PixelOps,
        place: &mut Option<Paused<M>>,
    ) -> Result<Start, RasterError> {
        Self::start_with(band, pos, cull, Paint::Flat(color), ops, place, |setup| {
            let (z, []) = M::narrow::<16, 0>(setup, pos.map(|p| p.z), &[])?;
            Some((z, [z; 3]))
        })
    }

    /// [`Rasterizer::draw_intensity_ops`] set up for the rows of `band` and
    /// every row of its frame below them, drawn in `band`'s rows.
    ///
    /// # Errors
    ///
    /// As [`Rasterizer::draw_intensity`].
    pub fn start_intensity<T: RowWindow + ?Sized>(
        &self,
        band: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        intensity: &[[u16; 3]; 3],
        alpha: u8,
        ops: PixelOps,
    ) -> Result<Started<M>, RasterError> {
        let mut place = None;
        let channels = Channels::of(intensity);
        let start = self.start_intensity_in(band, pos, cull, &channels, alpha, ops, &mut place)?;
        Ok(start.started(place))
    }

    /// [`Rasterizer::start_intensity`] of intensities already clipped and
    /// biased, with the paused walk made in `place`, as
    /// [`Rasterizer::start_flat_in`].
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn start_intensity_in<T: RowWindow + ?Sized>(
        &self,
        band: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        channels: &Channels,
        alpha: u8,
        ops: PixelOps,
        place: &mut Option<Paused<M>>,
    ) -> Result<Start, RasterError> {
        Self::start_with(
            band,
            pos,
            cull,
            Paint::Intensity(alpha),
            ops,
            place,
            |setup| M::narrow::<16, 3>(setup, pos.map(|p| p.z), channels.get()),
        )
    }

    /// Sets the triangle `pos` up for `band`'s rows and those below, its
    /// steppers from `steppers` (`None` when they need 64-bit words), in
    /// `place`, and draws it in `band`'s rows; `place` is left `Some` only
    /// when the walk pauses.
    #[allow(clippy::too_many_arguments)]
    fn start_with<T: RowWindow + ?Sized>(
        band: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        paint: Paint,
        ops: PixelOps,
        place: &mut Option<Paused<M>>,
        steppers: impl FnOnce(&Setup) -> Option<(Step<M>, [Step<M>; 3])>,
    ) -> Result<Start, RasterError> {
        *place = None;
        let frame = band.frame_size();
        let rows = (band.row_range().0, frame.1);
        let setup = match Self::setup(frame, rows, pos.map(|p| (p.x, p.y)), cull)? {
            Prepared::Culled => return Ok(Start::Culled),
            Prepared::Empty => return Ok(Start::Done),
            Prepared::Ready(setup) => setup,
        };
        let Some(cursor) = steppers(&setup) else {
            return Ok(Start::Wide);
        };
        // Made where it stays, and resumed there.
        let paused = place.insert(Paused {
            walk: Traversal::new(setup.rect, setup.edges, setup.split),
            cursor,
            paint,
            ops,
        });
        if paused.resume(band) {
            *place = None;
            return Ok(Start::Done);
        }
        Ok(Start::Paused)
    }
}

impl<M: Interpolation> Paused<M> {
    /// Draws the triangle's rows in `band`'s rows, from the next row it has
    /// not drawn (which must lie in `band` or below it: bands are drawn
    /// top to bottom); returns whether every row of it is drawn.
    ///
    /// Never inlined: the row loops' state stays in this call's stack frame,
    /// off the setup's (the micro:bit's stack holds one at a time).
    #[inline(never)]
    pub fn resume<T: RowWindow + ?Sized>(&mut self, band: &mut T) -> bool {
        let (first, end) = band.row_range();
        if first < end {
            dispatch_lean(
                self.ops,
                Rows {
                    paused: self,
                    band,
                    last: end - 1,
                },
            );
        }
        self.walk.is_done()
    }
}

/// A paused triangle's rows down to `last`, waiting for its writer.
struct Rows<'a, M: Interpolation, T: ?Sized> {
    paused: &'a mut Paused<M>,
    band: &'a mut T,
    last: u16,
}

impl<M: Interpolation, T: RowWindow + ?Sized> Pass for Rows<'_, M, T> {
    type Output = ();

    #[inline(always)]
    fn run<W: Writer>(self, w: W) {
        let Self { paused, band, last } = self;
        let walk = &mut paused.walk;
        match paused.paint {
            Paint::Flat(color) => {
                let shader = FlatShader::new(color);
                let mut cursor: (Step<M>, [Step<M>; 0]) = (paused.cursor.0, []);
                walk.rows(band, &mut cursor, last, |px, a| shader.shade(px, a, w));
                paused.cursor.0 = cursor.0;
            }
            Paint::Intensity(alpha) => {
                let shader = IntensityShader(alpha);
                walk.rows(band, &mut paused.cursor, last, |px, a| {
                    shader.shade(px, a, w)
                });
            }
        }
    }
}
