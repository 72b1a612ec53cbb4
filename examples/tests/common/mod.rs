//! Helpers shared by the tests that run `fixel-render`: a temporary
//! directory, the run itself, and PNG decoding that checks the format.
#![allow(dead_code)] // each test binary uses its own subset

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use png::{BitDepth, ColorType};

/// A fresh directory under the system's temporary directory, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(name: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let unique = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("fixel-cli-{}-{name}-{unique}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create the temporary directory");
        Self(dir)
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// Writes `text` to `name` and returns its path.
    pub fn file(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path(name);
        fs::write(&path, text).expect("write a test input");
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Runs `fixel-render` in `dir` with `args`.
pub fn fixel_render(dir: &TempDir, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fixel-render"))
        .args(args)
        .current_dir(&dir.0)
        .output()
        .expect("run fixel-render")
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The samples of the PNG at `path`, after checking that it is `width x
/// height` in `format` (color type and bit depth).
pub fn decode(path: &Path, width: u32, height: u32, format: (ColorType, BitDepth)) -> Vec<u8> {
    let file = fs::File::open(path).unwrap_or_else(|e| panic!("open {}: {e}", path.display()));
    let mut reader = png::Decoder::new(file).read_info().expect("a PNG header");
    let mut data = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut data).expect("a PNG frame");
    data.truncate(info.buffer_size());
    assert_eq!(
        (info.width, info.height),
        (width, height),
        "{}",
        path.display()
    );
    assert_eq!(
        (info.color_type, info.bit_depth),
        format,
        "{}",
        path.display()
    );
    data
}

/// The PNG's RGBA pixels, checking the format on the way.
pub fn rgba_pixels(path: &Path, width: u32, height: u32) -> Vec<[u8; 4]> {
    decode(path, width, height, (ColorType::Rgba, BitDepth::Eight))
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

/// The PNG's 16-bit grey samples (big-endian in the file), checking the format.
pub fn depth_samples(path: &Path, width: u32, height: u32) -> Vec<u16> {
    decode(
        path,
        width,
        height,
        (ColorType::Grayscale, BitDepth::Sixteen),
    )
    .chunks_exact(2)
    .map(|c| u16::from_be_bytes([c[0], c[1]]))
    .collect()
}

/// The PNG's 8-bit grey samples, checking the format.
pub fn grey8_samples(path: &Path, width: u32, height: u32) -> Vec<u8> {
    decode(path, width, height, (ColorType::Grayscale, BitDepth::Eight))
}
