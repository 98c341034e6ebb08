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
    /// Per axis, one past the highest occupied cell: the padding beyond is zero.
    occupied: Vec<usize>,
}

impl Occupancy {
    /// An empty grid of `padded` cells per axis.
    pub fn new(padded: Vec<usize>) -> Self {
        let total = padded.iter().product();
        Self {
            occupied: vec![0; padded.len()],
            padded,
            data: vec![Complex::new(0.0, 0.0); total],
        }
    }

    /// Adds a point to the cell of integer coordinates `cell`.
    pub fn add(&mut self, cell: &[usize]) {
        let mut index = 0;
        let mut stride = 1;
        for ((c, n), top) in cell.iter().zip(&self.padded).zip(&mut self.occupied) {
            index += c * stride;
            stride *= n;
            *top = (*top).max(c + 1);
        }
        self.data[index].re += 1.0;
    }

    /// Replaces the occupancy by its autocorrelation A(v), v in wrapped coordinates, at
    /// least at every offset with |v_a| ≤ `reach[a]` (the cells beyond hold partial sums).
    ///
    /// Lines of the forward transform that lie wholly in the zero padding, and lines of
    /// the inverse whose coordinates on the axes already transformed are beyond the reach,
    /// are skipped: their values are zero in or unread out. Measured (callgrind, the whole
    /// 3D correlation estimate on a 10⁵-particle off-lattice DLA cluster): 4.27·10⁹ → 3.93·10⁹
    /// instructions, the same counts; on the 2D 10⁶ cluster, whose count is led by the exact
    /// pairs, no change.
    pub fn autocorrelate(&mut self, reach: &[usize]) {
        let mut planner = FftPlanner::<f64>::new();
        let occupied = &self.occupied;
        transform(&mut self.data, &self.padded, &mut planner, false, |b, c| {
            c < occupied[b]
        });
        for z in &mut self.data {
            *z = Complex::new(z.norm_sqr(), 0.0);
        }
        let padded = &self.padded;
        transform(&mut self.data, padded, &mut planner, true, |b, c| {
            c <= reach[b] || c + reach[b] >= padded[b]
        });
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

/// The d-dimensional FFT by lines along each axis (inverse unnormalised; forward first
/// axis first, inverse last axis first). A line along axis a is transformed only if
/// `keep(b, c)` holds for its coordinate c on every later axis b.
fn transform(
    data: &mut [Complex<f64>],
    dims: &[usize],
    planner: &mut FftPlanner<f64>,
    inverse: bool,
    keep: impl Fn(usize, usize) -> bool,
) {
    let axes: Vec<usize> = if inverse {
        (0..dims.len()).rev().collect()
    } else {
        (0..dims.len()).collect()
    };
    for a in axes {
        let n = dims[a];
        let fft = if inverse {
            planner.plan_fft_inverse(n)
        } else {
            planner.plan_fft_forward(n)
        };
        let stride: usize = dims[..a].iter().product();
        let block = stride * n;
        let mut lines = vec![Complex::new(0.0, 0.0); LINES.min(stride) * n];
        let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        for (index, chunk) in data.chunks_mut(block).enumerate() {
            // The chunk's coordinates on the later axes, first of them fastest.
            let mut rest = index;
            let live = dims[a + 1..].iter().enumerate().all(|(k, &m)| {
                let c = rest % m;
                rest /= m;
                keep(a + 1 + k, c)
            });
            if !live {
                continue;
            }
            if stride == 1 {
                fft.process_with_scratch(chunk, &mut scratch);
                continue;
            }
            // Lines along a strided axis are gathered [`LINES`] at a time, so that each
            // read and write of the grid touches a run of neighbouring cells.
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
        g.autocorrelate(&[3]);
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

    /// The pruned transforms (padding lines skipped forward, lines beyond the reach skipped
    /// in the inverse) against the direct sum Σ_x n(x)·n(x + v) over every pair of points,
    /// at every offset within the reach, on grids of 2 and 3 axes.
    #[test]
    fn pruned_autocorrelation_equals_direct_pair_counts() {
        use rand::RngExt;
        let mut rng = granular_core::rng::stream(7, 0);
        for (occupied, reach) in [(vec![13, 9], vec![5, 8]), (vec![7, 5, 6], vec![3, 4, 2])] {
            let padded: Vec<usize> = occupied
                .iter()
                .zip(&reach)
                .map(|(&n, &r)| smooth_size(n + r))
                .collect();
            let cells: Vec<Vec<usize>> = (0..300)
                .map(|_| occupied.iter().map(|&n| rng.random_range(0..n)).collect())
                .collect();
            let mut g = Occupancy::new(padded);
            for c in &cells {
                g.add(c);
            }
            g.autocorrelate(&reach);
            let mut got = Vec::new();
            g.for_each_offset(&reach, |v, a| got.push((v.to_vec(), a.round() as u64)));
            for (v, count) in got {
                let direct = cells
                    .iter()
                    .flat_map(|p| cells.iter().map(move |q| (p, q)))
                    .filter(|(p, q)| {
                        p.iter()
                            .zip(q.iter())
                            .zip(&v)
                            .all(|((&p, &q), &v)| q as i64 - p as i64 == v)
                    })
                    .count() as u64;
                assert_eq!(count, direct, "offset {v:?}");
            }
        }
    }
}
