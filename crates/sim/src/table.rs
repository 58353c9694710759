//! Monotone piecewise-cubic interpolation (Fritsch–Carlson), constant beyond
//! the ends. C¹ and without overshoot, so a friction or torque curve given
//! as points neither wiggles nor gives the step-size control a kink inside
//! its range.

use crate::error::{Result, SimError};

/// A 1-D table `y(x)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Slopes at the nodes.
    m: Vec<f64>,
}

impl Table {
    /// Builds the interpolant; `x` strictly increasing, both finite, at least
    /// one point (one point gives a constant).
    pub fn new(what: &str, x: &[f64], y: &[f64]) -> Result<Self> {
        let bad = |why: &str| SimError::BadTable {
            what: what.to_string(),
            why: why.to_string(),
        };
        if x.len() != y.len() {
            return Err(bad(&format!(
                "{} abscissae but {} values",
                x.len(),
                y.len()
            )));
        }
        if x.is_empty() {
            return Err(bad("no points"));
        }
        if x.iter().chain(y).any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                what: format!("a point of table {what}"),
            });
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("abscissae are not strictly increasing"));
        }
        let n = x.len();
        let mut m = vec![0.0; n];
        if n > 1 {
            let d: Vec<f64> = (0..n - 1)
                .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
                .collect();
            m[0] = d[0];
            m[n - 1] = d[n - 2];
            for i in 1..n - 1 {
                m[i] = if d[i - 1] * d[i] <= 0.0 {
                    0.0
                } else {
                    (d[i - 1] + d[i]) / 2.0
                };
            }
            // Fritsch–Carlson limiter: keeps each cubic monotone.
            for i in 0..n - 1 {
                if d[i] == 0.0 {
                    m[i] = 0.0;
                    m[i + 1] = 0.0;
                    continue;
                }
                let a = m[i] / d[i];
                let b = m[i + 1] / d[i];
                let s = a * a + b * b;
                if s > 9.0 {
                    let t = 3.0 / s.sqrt();
                    m[i] = t * a * d[i];
                    m[i + 1] = t * b * d[i];
                }
            }
        }
        Ok(Self {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        })
    }

    /// `dy/dx` (central difference on the C¹ interpolant; 0 beyond the
    /// ends).
    #[inline]
    pub fn slope(&self, x: f64) -> f64 {
        let h = 1e-6 * (1.0 + x.abs());
        (self.eval(x + h) - self.eval(x - h)) / (2.0 * h)
    }

    /// `y(x)`, the end values beyond the ends.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.x.len();
        if x <= self.x[0] {
            return self.y[0];
        }
        if x >= self.x[n - 1] {
            return self.y[n - 1];
        }
        // Tables are short: a linear scan beats a binary search.
        let mut i = 0;
        while self.x[i + 1] < x {
            i += 1;
        }
        let h = self.x[i + 1] - self.x[i];
        let t = (x - self.x[i]) / h;
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * self.y[i] + h10 * h * self.m[i] + h01 * self.y[i + 1] + h11 * h * self.m[i + 1]
    }

    /// Smallest value on the table (its range is monotone between nodes).
    pub fn min_value(&self) -> f64 {
        self.y.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_through_nodes_monotone_and_flat_outside() {
        let t = Table::new("t", &[0.0, 1.0, 2.0, 4.0], &[0.1, 0.12, 0.12, 0.11]).unwrap();
        for (x, y) in [(0.0, 0.1), (1.0, 0.12), (2.0, 0.12), (4.0, 0.11)] {
            assert!((t.eval(x) - y).abs() < 1e-15);
        }
        assert_eq!(t.eval(-1.0), 0.1);
        assert_eq!(t.eval(9.0), 0.11);
        // flat segment stays flat, no overshoot above 0.12
        for k in 0..400 {
            let x = k as f64 * 0.01;
            assert!(t.eval(x) <= 0.12 + 1e-15 && t.eval(x) >= 0.1 - 1e-15);
        }
        assert!(Table::new("t", &[0.0, 0.0], &[1.0, 2.0]).is_err());
        assert!(Table::new("t", &[0.0], &[f64::NAN]).is_err());
    }
}
