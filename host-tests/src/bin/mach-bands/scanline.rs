//! Where polygon edges cross a scanline.

use fixel_host_tests::mach::ScreenEdge;

/// The x (pixels, as on the screen) where each of `edges` crosses the
/// centre line of row `row` (`y = row + 0.5`), left to right; edges that
/// do not reach the row, or run along it, are left out.
pub fn crossings(edges: &[ScreenEdge], row: usize) -> Vec<f64> {
    let y = row as f64 + 0.5;
    let mut xs: Vec<f64> = edges
        .iter()
        .filter_map(|e| {
            let (a, b) = (e.a, e.b);
            let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
            if !(lo..=hi).contains(&y) || hi == lo {
                return None;
            }
            Some(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y))
        })
        .collect();
    xs.sort_by(f64::total_cmp);
    xs
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    fn edge(a: (f64, f64), b: (f64, f64)) -> ScreenEdge {
        ScreenEdge {
            a: DVec2::new(a.0, a.1),
            b: DVec2::new(b.0, b.1),
            vertices: [0, 1],
            dihedral: 0.3,
            intensity: [0.0; 2],
        }
    }

    #[test]
    fn crossings_at_the_row_centre() {
        let edges = [
            edge((30.0, 100.5), (10.0, 140.5)), // x 20 at y 120.5
            edge((5.0, 10.0), (5.0, 300.0)),    // vertical
            edge((0.0, 0.0), (50.0, 100.0)),    // ends above the row
            edge((0.0, 120.5), (50.0, 120.5)),  // along the row
        ];
        assert_eq!(crossings(&edges, 120), vec![5.0, 20.0]);
    }
}
