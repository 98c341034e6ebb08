//! Pair counts at large separations from the autocorrelation of an occupancy grid.
//!
//! With n(x) the number of points in cell x of side h, A(v) = Σ_x n(x)·n(x + v) counts the
//! ordered pairs whose cells are v apart; the grid is zero-padded by the largest
//! separation, so the circular autocorrelation |F n|² → F⁻¹ has no wrap-around. A pair at
//! distance d is binned at |v|·h, which differs from d by less than √d_cells·h; over shells
//! many cells wide the pairs crossing an edge either way cancel to O((h/r)²) for a pair
//! density smooth on the scale h (docs/theory.md).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Occupancy grid of `dims` cells (one to three axes, the first fastest) padded to `padded`.
pub(crate) struct Occupancy {
    pub padded: Vec<usize>,
    pub data: Vec<Complex<f64>>,
}

impl Occupancy {
    /// An empty grid of `padded` cells per axis.
    pub fn new(padded: Vec<usize>) -> Self {
        let total = padded.iter().product();
        Self {
            padded,
            data: vec![Complex::new(0.0, 0.0); total],
        }
    }

    /// Adds a point to the cell of integer coordinates `cell`.
    pub fn add(&mut self, cell: &[usize]) {
        let mut index = 0;
        let mut stride = 1;
        for (c, n) in cell.iter().zip(&self.padded) {
            index += c * stride;
            stride *= n;
        }
        self.data[index].re += 1.0;
    }

    /// Replaces the occupancy by its autocorrelation A(v), v in wrapped coordinates.
    pub fn autocorrelate(&mut self) {
        let mut planner = FftPlanner::<f64>::new();
        transform(&mut self.data, &self.padded, &mut planner, false);
        for z in &mut self.data {
            *z = Complex::new(z.norm_sqr(), 0.0);
        }
        transform(&mut self.data, &self.padded, &mut planner, true);
        let scale = 1.0 / self.data.len() as f64;
        for z in &mut self.data {
            z.re *= scale;
        }
    }

    /// Calls `each(offset, pairs)` for every cell offset v (signed, |v_a| ≤ `reach[a]`)
    /// with its ordered pair count A(v).
    pub fn for_each_offset(&self, reach: &[usize], mut each: impl FnMut(&[i64], f64)) {
        let d = self.padded.len();
        let mut v: Vec<i64> = reach.iter().map(|&r| -(r as i64)).collect();
        loop {
            let mut index = 0;
            let mut stride = 1;
            for (a, &n) in self.padded.iter().enumerate() {
                index += v[a].rem_euclid(n as i64) as usize * stride;
                stride *= n;
            }
            each(&v, self.data[index].re);
            let mut a = 0;
            while v[a] == reach[a] as i64 {
                v[a] = -(reach[a] as i64);
                a += 1;
                if a == d {
                    return;
                }
            }
            v[a] += 1;
        }
    }
}

/// Lines transformed together along a strided axis.
const LINES: usize = 16;

/// The d-dimensional FFT by lines along each axis (inverse unnormalised).
fn transform(
    data: &mut [Complex<f64>],
    dims: &[usize],
    planner: &mut FftPlanner<f64>,
    inverse: bool,
) {
    let mut stride = 1;
    for &n in dims {
        let fft = if inverse {
            planner.plan_fft_inverse(n)
        } else {
            planner.plan_fft_forward(n)
        };
        if stride == 1 {
            fft.process(data);
        } else {
            // Lines along a strided axis are gathered [`LINES`] at a time, so that each
            // read and write of the grid touches a run of neighbouring cells.
            let block = stride * n;
            let mut lines = vec![Complex::new(0.0, 0.0); LINES * n];
            let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
            for chunk in data.chunks_mut(block) {
                for s0 in (0..stride).step_by(LINES) {
                    let width = LINES.min(stride - s0);
                    let lines = &mut lines[..width * n];
                    for k in 0..n {
                        let row = &chunk[s0 + k * stride..s0 + k * stride + width];
                        for (l, &z) in row.iter().enumerate() {
                            lines[l * n + k] = z;
                        }
                    }
                    fft.process_with_scratch(lines, &mut scratch);
                    for k in 0..n {
                        let row = &mut chunk[s0 + k * stride..s0 + k * stride + width];
                        for (l, z) in row.iter_mut().enumerate() {
                            *z = lines[l * n + k];
                        }
                    }
                }
            }
        }
        stride *= n;
    }
}

/// The smallest 2^a·3^b ≥ `n`: a size the FFT handles fast.
pub(crate) fn smooth_size(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p3 = 1;
    while p3 < best {
        let mut m = p3;
        while m < n {
            m *= 2;
        }
        best = best.min(m);
        p3 *= 3;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn autocorrelation_counts_ordered_pairs_by_offset() {
        // Points in cells 0, 1 and 3 of a line padded to 8: offsets ±1 (one pair), ±2
        // (1–3), ±3 (0–3), and 3 at offset 0 (each point with itself).
        let mut g = Occupancy::new(vec![8]);
        for c in [0, 1, 3] {
            g.add(&[c]);
        }
        g.autocorrelate();
        let mut got = Vec::new();
        g.for_each_offset(&[3], |v, a| got.push((v[0], (a * 1e6).round() / 1e6)));
        let want = [
            (-3, 1.0),
            (-2, 1.0),
            (-1, 1.0),
            (0, 3.0),
            (1, 1.0),
            (2, 1.0),
            (3, 1.0),
        ];
        assert_eq!(got, want);
        assert_eq!(smooth_size(100), 108);
        assert_eq!(smooth_size(64), 64);
    }
}
