//! The sweep behind `metrics.png`: which levels, exponents and turns, run
//! with progress.

use fixel_host_tests::mach::{cylinder_rows, sphere_rows, LogKernel, Row, TURNS};

/// The sphere's exponent the Mach-band panel shows.
pub const MACH_EXPONENT: u32 = 32;

/// What a sweep measures.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Levels {
    /// The cylinder's slice counts.
    pub slices: Vec<u32>,
    /// The sphere's stack counts.
    pub stacks: Vec<u32>,
    /// The sphere's specular exponents.
    pub exponents: Vec<u32>,
    /// The orientations of each surface averaged over.
    pub turns: u32,
}

impl Levels {
    /// The full sweep (about 20 s in release).
    pub fn full() -> Self {
        Self {
            slices: vec![6, 8, 10, 12, 16, 24, 32, 48, 64],
            stacks: vec![4, 6, 8, 12, 16, 24, 32, 48, 64],
            exponents: vec![8, MACH_EXPONENT, 128, 512],
            turns: TURNS,
        }
    }

    /// The short sweep of `--quick`: three levels of each surface, two
    /// exponents, two turns.
    pub fn quick() -> Self {
        Self {
            slices: vec![6, 12, 32],
            stacks: vec![4, 8, 16],
            exponents: vec![MACH_EXPONENT, 128],
            turns: 2,
        }
    }

    /// The steps [`run`] reports: one per slice count, one per stack count.
    pub fn steps(&self) -> usize {
        self.slices.len() + self.stacks.len()
    }
}

/// The sphere's exponents among `rows`, ascending, each once.
pub fn exponents(rows: &[Row]) -> Vec<u32> {
    let mut n: Vec<u32> = rows
        .iter()
        .filter(|r| r.surface == "sphere")
        .map(|r| r.n)
        .collect();
    n.sort_unstable();
    n.dedup();
    n
}

/// Every row of `levels`: the cylinder's, then the sphere's by stacks and
/// exponent; `progress` hears of each step before it runs.
pub fn run(levels: &Levels, kernel: &LogKernel, mut progress: impl FnMut(&str)) -> Vec<Row> {
    let total = levels.steps();
    let mut step = 0;
    let mut rows = Vec::new();
    for &k in &levels.slices {
        step += 1;
        progress(&format!("sweep: cylinder {k} slices ({step}/{total})"));
        rows.extend(cylinder_rows(&[k], levels.turns, kernel));
    }
    for &k in &levels.stacks {
        step += 1;
        progress(&format!("sweep: sphere {k} stacks ({step}/{total})"));
        rows.extend(sphere_rows(&[k], &levels.exponents, levels.turns, kernel));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_sweeps_hold_the_mach_panel_exponent() {
        for l in [Levels::full(), Levels::quick()] {
            assert!(l.exponents.contains(&MACH_EXPONENT));
        }
        assert_eq!(Levels::full().steps(), 9 + 9);
        assert_eq!(Levels::quick().steps(), 3 + 3);
    }

    #[test]
    fn reports_each_step() {
        let levels = Levels {
            slices: vec![6],
            stacks: vec![4],
            exponents: vec![8],
            turns: 1,
        };
        let mut said = Vec::new();
        let rows = run(&levels, &LogKernel::classic(), |s| said.push(s.to_owned()));
        assert_eq!(
            said,
            [
                "sweep: cylinder 6 slices (1/2)",
                "sweep: sphere 4 stacks (2/2)"
            ]
        );
        // Three methods of each surface.
        assert_eq!(rows.len(), 6);
        assert_eq!(rows[0].surface, "cylinder");
        assert_eq!(rows[5].surface, "sphere");
    }
}
