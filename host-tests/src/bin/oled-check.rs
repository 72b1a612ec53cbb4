//! Checks a capture of the lm3s6965evb's OLED against the expected screen:
//!
//! ```text
//! oled-check CAPTURE.ppm EXPECTED.png [--png OUT.png] [--expected-png OUT2.png] [--scale N]
//! ```
//!
//! `CAPTURE.ppm` is QEMU's `screendump` of the board (see
//! `scripts/oled-capture.sh`): a binary PPM of 512x256 pixels, each screen
//! pixel a 4x4 block. QEMU's SSD0323 model (`hw/display/ssd0323.c`) paints
//! level `l` of the 16 grey levels as `(l << 4) | l = 17 * l` in R, G and B
//! on a 24- or 32-bit surface, so the capture maps back to levels exactly;
//! anything else (a block that is not uniform, a colour that is not grey, a
//! grey that is not a multiple of 17) is a malformed capture.
//!
//! `EXPECTED.png` is the screen as `fixel-render SCENE.json --gray4` writes
//! it: an 8-bit grey PNG of 128 x 64 whose values are `17 * level`. The tool prints how many pixels differ (and the
//! first few) and exits 1 if any do, 2 on a usage or input error. `--png`
//! writes the capture's levels as an 8-bit grey PNG of the screen (grey
//! `17 * level`, `--scale` times magnified, default 1), `--expected-png` the
//! expected screen the same way.

use std::fmt;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::process::ExitCode;

use png::{BitDepth, ColorType};

/// Width of the OLED in pixels.
const WIDTH: usize = 128;
/// Height of the OLED in pixels.
const HEIGHT: usize = 64;
/// Pixels of the screen.
const PIXELS: usize = WIDTH * HEIGHT;
/// QEMU's magnification of the screen (`MAGNIFY` in `ssd0323.c`).
const MAGNIFY: usize = 4;
/// Grey step between levels in QEMU's 24/32-bit palette: `(l << 4) | l`.
const GREY_STEP: u8 = 17;
/// The largest `--scale`: a 1024x512 PNG.
const MAX_SCALE: usize = 8;

/// The 16-level screen, one level `0..=15` per pixel in raster order.
type Levels = [u8; PIXELS];

/// Why a capture or an expected image cannot be read.
#[derive(Debug)]
enum InputError {
    /// The file could not be read.
    Io(String, std::io::Error),
    /// The PPM header or size is not what QEMU writes.
    Format(String),
    /// The pixels are not QEMU's magnified 16-level greys.
    Pixels(String),
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::Io(path, e) => write!(f, "cannot read {path}: {e}"),
            InputError::Format(m) => write!(f, "bad image: {m}"),
            InputError::Pixels(m) => write!(f, "not an OLED capture: {m}"),
        }
    }
}

/// A PPM image: width, height and the RGB bytes, three per pixel.
struct Ppm {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

/// Parses a binary (P6) PPM with a maximum value of 255: the magic, then
/// width, height and maximum as decimal fields separated by whitespace or
/// `#` comments, one whitespace byte, then the pixels.
fn parse_ppm(data: &[u8]) -> Result<Ppm, InputError> {
    let bad = |m: &str| InputError::Format(m.to_string());
    let mut pos = 0;
    let mut fields = [0usize; 3];
    if data.get(..2) != Some(b"P6") {
        return Err(bad("not a binary PPM (no P6 magic)"));
    }
    pos += 2;
    for field in &mut fields {
        // Whitespace and comments before each field.
        loop {
            match data.get(pos) {
                Some(b) if b.is_ascii_whitespace() => pos += 1,
                Some(b'#') => {
                    while data.get(pos).is_some_and(|&b| b != b'\n') {
                        pos += 1;
                    }
                }
                Some(_) => break,
                None => return Err(bad("header ends early")),
            }
        }
        let start = pos;
        while data.get(pos).is_some_and(u8::is_ascii_digit) {
            pos += 1;
        }
        let digits = std::str::from_utf8(&data[start..pos]).map_err(|_| bad("header field"))?;
        *field = digits
            .parse()
            .map_err(|_| bad("header field is not a number"))?;
    }
    // Exactly one whitespace byte ends the header.
    if !data.get(pos).is_some_and(u8::is_ascii_whitespace) {
        return Err(bad("no whitespace after the header"));
    }
    pos += 1;
    let [width, height, maxval] = fields;
    if maxval != 255 {
        return Err(InputError::Format(format!(
            "maximum value {maxval}, not 255"
        )));
    }
    let len = width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(3))
        .ok_or_else(|| bad("size overflows"))?;
    let rgb = &data[pos..];
    if rgb.len() != len {
        return Err(InputError::Format(format!(
            "{width}x{height} needs {len} bytes of pixels, the file has {}",
            rgb.len()
        )));
    }
    Ok(Ppm {
        width,
        height,
        rgb: rgb.to_vec(),
    })
}

/// Maps QEMU's 512x256 capture back to the 16 levels: every 4x4 block one
/// grey, that grey `17 * level`.
fn capture_levels(ppm: &Ppm) -> Result<Box<Levels>, InputError> {
    if (ppm.width, ppm.height) != (WIDTH * MAGNIFY, HEIGHT * MAGNIFY) {
        return Err(InputError::Format(format!(
            "{}x{}, not {}x{}",
            ppm.width,
            ppm.height,
            WIDTH * MAGNIFY,
            HEIGHT * MAGNIFY
        )));
    }
    let rgb_at = |x: usize, y: usize| {
        let i = (y * ppm.width + x) * 3;
        [ppm.rgb[i], ppm.rgb[i + 1], ppm.rgb[i + 2]]
    };
    let mut levels = Box::new([0u8; PIXELS]);
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let first = rgb_at(x * MAGNIFY, y * MAGNIFY);
            for dy in 0..MAGNIFY {
                for dx in 0..MAGNIFY {
                    let c = rgb_at(x * MAGNIFY + dx, y * MAGNIFY + dy);
                    if c != first {
                        return Err(InputError::Pixels(format!(
                            "block of pixel ({x}, {y}) is not uniform: {first:?} and {c:?} at +({dx}, {dy})"
                        )));
                    }
                }
            }
            let [r, g, b] = first;
            if r != g || g != b {
                return Err(InputError::Pixels(format!(
                    "pixel ({x}, {y}) is not grey: {first:?}"
                )));
            }
            if r % GREY_STEP != 0 {
                return Err(InputError::Pixels(format!(
                    "pixel ({x}, {y}) has grey {r}, not a multiple of {GREY_STEP}"
                )));
            }
            levels[y * WIDTH + x] = r / GREY_STEP;
        }
    }
    Ok(levels)
}

/// Reads the expected screen from a PNG of `fixel-render --gray4`: 8-bit
/// grey, 128 x 64, each value `17 * level`.
fn expected_levels(data: &[u8]) -> Result<Box<Levels>, InputError> {
    let format = |e: png::DecodingError| InputError::Format(format!("expected PNG: {e}"));
    let mut reader = png::Decoder::new(data).read_info().map_err(format)?;
    let mut greys = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut greys).map_err(format)?;
    if (info.width, info.height) != (WIDTH as u32, HEIGHT as u32)
        || (info.color_type, info.bit_depth) != (ColorType::Grayscale, BitDepth::Eight)
    {
        return Err(InputError::Format(format!(
            "expected PNG is {}x{} {:?} {:?}, not {WIDTH}x{HEIGHT} 8-bit grey",
            info.width, info.height, info.color_type, info.bit_depth
        )));
    }
    greys.truncate(info.buffer_size());
    levels_of_greys(&greys)
}

/// The levels of 8,192 greys, each `17 * level`.
fn levels_of_greys(greys: &[u8]) -> Result<Box<Levels>, InputError> {
    let levels: Box<Levels> = greys
        .iter()
        .map(|g| g / 17)
        .collect::<Vec<u8>>()
        .into_boxed_slice()
        .try_into()
        .map_err(|_| {
            InputError::Format(format!(
                "expected screen has {} pixels, not {PIXELS}",
                greys.len()
            ))
        })?;
    if let Some(i) = greys.iter().position(|&g| g % 17 != 0) {
        return Err(InputError::Format(format!(
            "expected grey {} at pixel ({}, {}) is not 17 x a level",
            greys[i],
            i % WIDTH,
            i / WIDTH
        )));
    }
    Ok(levels)
}

/// The number of pixels whose levels differ between `capture` and
/// `expected`.
fn compare(capture: &Levels, expected: &Levels) -> usize {
    capture
        .iter()
        .zip(expected.iter())
        .filter(|(a, b)| a != b)
        .count()
}

/// The first `n` differing pixels as `(x, y, captured, expected)`.
fn first_differences(capture: &Levels, expected: &Levels, n: usize) -> Vec<(usize, usize, u8, u8)> {
    capture
        .iter()
        .zip(expected.iter())
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .take(n)
        .map(|(i, (&a, &b))| (i % WIDTH, i / WIDTH, a, b))
        .collect()
}

/// Writes `levels` as an 8-bit grey PNG, grey `17 * level`, each pixel a
/// `scale` x `scale` block.
fn write_png(path: &Path, levels: &Levels, scale: usize) -> Result<(), String> {
    let (w, h) = (WIDTH * scale, HEIGHT * scale);
    let mut grey = Vec::with_capacity(w * h);
    for row in levels.chunks_exact(WIDTH) {
        let line: Vec<u8> = row
            .iter()
            .flat_map(|&l| std::iter::repeat_n(l * GREY_STEP, scale))
            .collect();
        for _ in 0..scale {
            grey.extend_from_slice(&line);
        }
    }
    let file = File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    // `scale` is at most MAX_SCALE, so both sides fit in u32.
    let mut encoder = png::Encoder::new(BufWriter::new(file), w as u32, h as u32);
    encoder.set_color(ColorType::Grayscale);
    encoder.set_depth(BitDepth::Eight);
    let encode = |e: png::EncodingError| format!("cannot write {}: {e}", path.display());
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(&grey).map_err(encode)?;
    writer.finish().map_err(encode)
}

/// The command line.
struct Args {
    capture: String,
    expected: String,
    png: Option<String>,
    expected_png: Option<String>,
    scale: usize,
}

/// Parses the command line, or says what is wrong with it.
fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut positional = Vec::new();
    let mut png = None;
    let mut expected_png = None;
    let mut scale = 1;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match a.as_str() {
            "--png" => png = Some(value("--png")?),
            "--expected-png" => expected_png = Some(value("--expected-png")?),
            "--scale" => {
                let v = value("--scale")?;
                scale = v
                    .parse()
                    .ok()
                    .filter(|s| (1..=MAX_SCALE).contains(s))
                    .ok_or_else(|| format!("--scale {v}: not in 1..={MAX_SCALE}"))?;
            }
            s if s.starts_with("--") => return Err(format!("unknown option {s}")),
            _ => positional.push(a.clone()),
        }
    }
    let [capture, expected] = <[String; 2]>::try_from(positional)
        .map_err(|_| "need CAPTURE.ppm and EXPECTED.png".to_string())?;
    Ok(Args {
        capture,
        expected,
        png,
        expected_png,
        scale,
    })
}

/// Reads the file at `path`.
fn read(path: &str) -> Result<Vec<u8>, InputError> {
    std::fs::read(path).map_err(|e| InputError::Io(path.to_string(), e))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse_args(&args) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("oled-check: {e}");
            eprintln!(
                "usage: oled-check CAPTURE.ppm EXPECTED.png [--png OUT.png] \
                 [--expected-png OUT2.png] [--scale N]"
            );
            return ExitCode::from(2);
        }
    };
    let loaded = read(&args.capture)
        .and_then(|d| parse_ppm(&d))
        .and_then(|p| capture_levels(&p))
        .and_then(|c| Ok((c, expected_levels(&read(&args.expected)?)?)));
    let (capture, expected) = match loaded {
        Ok(v) => v,
        Err(e) => {
            eprintln!("oled-check: {e}");
            return ExitCode::from(2);
        }
    };
    for (path, levels) in [(&args.png, &capture), (&args.expected_png, &expected)] {
        if let Some(path) = path {
            if let Err(e) = write_png(Path::new(path), levels, args.scale) {
                eprintln!("oled-check: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let differing = compare(&capture, &expected);
    println!("differing pixels: {differing} of {PIXELS}");
    for (x, y, got, want) in first_differences(&capture, &expected, 10) {
        println!("  ({x}, {y}): captured {got}, expected {want}");
    }
    if differing == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// QEMU's capture of `levels`: a P6 header (with a comment, which the
    /// format allows) and each level a 4x4 block of grey `17 * level`.
    fn capture_of(levels: &Levels) -> Vec<u8> {
        let (w, h) = (WIDTH * MAGNIFY, HEIGHT * MAGNIFY);
        let mut data = format!("P6\n# qemu\n{w} {h}\n255\n").into_bytes();
        for y in 0..h {
            for x in 0..w {
                let g = levels[(y / MAGNIFY) * WIDTH + x / MAGNIFY] * GREY_STEP;
                data.extend_from_slice(&[g, g, g]);
            }
        }
        data
    }

    fn ramp() -> Box<Levels> {
        let mut levels = Box::new([0u8; PIXELS]);
        for (i, l) in levels.iter_mut().enumerate() {
            // Neighbours differ, so a swapped pair of pixels would show.
            *l = ((i % WIDTH + 3 * (i / WIDTH)) % 16) as u8;
        }
        levels
    }

    #[test]
    fn a_capture_maps_back_to_its_levels() {
        let levels = ramp();
        let ppm = parse_ppm(&capture_of(&levels)).unwrap();
        let back = capture_levels(&ppm).unwrap();
        assert_eq!(compare(&back, &levels), 0);
        assert_eq!(back[..], levels[..]);
    }

    #[test]
    fn compare_counts_each_differing_pixel() {
        let a = ramp();
        let mut b = a.clone();
        b[0] ^= 1;
        b[PIXELS - 1] ^= 8;
        assert_eq!(compare(&a, &b), 2);
        assert_eq!(
            first_differences(&a, &b, 10),
            vec![(0, 0, a[0], b[0]), (127, 63, a[PIXELS - 1], b[PIXELS - 1])]
        );
    }

    #[test]
    fn a_broken_block_or_colour_is_rejected() {
        let levels = ramp();
        let mut data = capture_of(&levels);
        let n = data.len();
        // The last pixel of the last block: a different grey in its block.
        data[n - 3..].copy_from_slice(&[0, 0, 0]);
        let ppm = parse_ppm(&data).unwrap();
        assert!(matches!(capture_levels(&ppm), Err(InputError::Pixels(_))));
        let mut data = capture_of(&[1; PIXELS]);
        let n = data.len();
        data[n - 1] = 0;
        let ppm = parse_ppm(&data).unwrap();
        assert!(matches!(capture_levels(&ppm), Err(InputError::Pixels(_))));
    }

    #[test]
    fn a_short_or_wrong_image_is_rejected() {
        let data = capture_of(&ramp());
        assert!(parse_ppm(&data[..data.len() - 1]).is_err());
        assert!(parse_ppm(b"P5\n512 256\n255\n").is_err());
        let small = parse_ppm(b"P6 1 1 255 \x11\x11\x11").unwrap();
        assert!(matches!(capture_levels(&small), Err(InputError::Format(_))));
    }

    #[test]
    fn expected_greys_must_be_8192_multiples_of_17() {
        let mut greys = vec![0; PIXELS];
        greys[1] = 255;
        greys[2] = 17 * 7;
        let levels = levels_of_greys(&greys).unwrap();
        assert_eq!(&levels[..3], &[0, 15, 7]);
        assert!(levels_of_greys(&[0; PIXELS - 1]).is_err());
        greys[5] = 16;
        assert!(levels_of_greys(&greys).is_err());
    }
}
