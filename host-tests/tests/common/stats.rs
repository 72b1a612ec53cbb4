//! Max, mean and count of absolute errors, with the worst input.

/// Max, mean and count of absolute errors.
#[derive(Default)]
pub struct Stats {
    pub max: f64,
    pub sum: f64,
    pub n: u64,
    pub worst: String,
}

impl Stats {
    pub fn add(&mut self, err: f64, what: impl FnOnce() -> String) {
        self.sum += err;
        self.n += 1;
        if err > self.max {
            self.max = err;
            self.worst = what();
        }
    }

    pub fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }

    pub fn print(&self, label: &str, unit: &str) {
        println!(
            "{label}: {} inputs, max {:.4} {unit}, mean {:.4} {unit} (worst: {})",
            self.n,
            self.max,
            self.mean(),
            self.worst
        );
    }
}
