//! Pair counts at large separations from the autocorrelation of an occupancy grid.
//!
//! With n(x) the number of points in cell x of side h, A(v) = Σ_x n(x)·n(x + v) counts the
//! ordered pairs whose cells are v apart; the grid is zero-padded by the largest
//! separation, so the circular autocorrelation |F n|² → F⁻¹ has no wrap-around. A pair at
//! distance d is binned at |v|·h, which differs from d by less than √d_cells·h; over shells
//! many cells wide the pairs crossing an edge either way cancel to O((h/r)²) for a pair
//! density smooth on the scale h (docs/theory.md).
//!
//! The occupancy is real, so its transform is Hermitian and half of it suffices: along the
//! first axis (n cells, n even) a line of reals r is packed as n/2 complex values
//! z_j = r_{2j} + i·r_{2j+1}, transformed by one complex FFT of n/2 points and unpacked into
//! the n/2 + 1 frequencies 0 ..= n/2 (the standard real-data FFT, docs/references.md §6);
//! the inverse packs and transforms back the same way. The other axes are complex
//! transforms of the n/2 + 1 columns. The grid then takes half the memory and half the work
//! of a complex transform of the same cells: measured (callgrind, the 2D 10⁶-particle
//! off-lattice DLA cluster, correlation with its defaults), the autocorrelation 1.07·10⁹ →
//! 0.55·10⁹ instructions, the whole estimate 8.81·10⁹ → 8.28·10⁹, the same pair counts.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Occupancy grid of `padded` real cells per axis (one to three axes, the first fastest and
/// of even length), held as its half spectrum of `padded[0]/2 + 1` complex cells per line.
pub(crate) struct Occupancy {
    pub padded: Vec<usize>,
    /// Complex cells per axis: `padded[0]/2 + 1`, then `padded[1..]`.
    spectral: Vec<usize>,
    data: Vec<Complex<f64>>,
    /// Per axis, one past the highest occupied cell: the padding beyond is zero.
    occupied: Vec<usize>,
    /// The normalisation of the unnormalised transforms, applied on reading.
    scale: f64,
}

impl Occupancy {
    /// An empty grid of `padded` cells per axis (`padded[0]` even).
    pub fn new(padded: Vec<usize>) -> Self {
        debug_assert!(
            padded[0].is_multiple_of(2),
            "the first axis must have an even length"
        );
        let mut spectral = padded.clone();
        spectral[0] = padded[0] / 2 + 1;
        Self {
            occupied: vec![0; padded.len()],
            data: vec![Complex::new(0.0, 0.0); spectral.iter().product()],
            spectral,
            padded,
            scale: 1.0,
        }
    }

    /// The place of real cell `cell` in `data`, and whether it is the imaginary part.
    #[inline]
    fn slot(&self, cell: impl Iterator<Item = usize>) -> (usize, bool) {
        let (mut index, mut stride, mut odd) = (0, 1, false);
        for (a, (c, &n)) in cell.zip(&self.spectral).enumerate() {
            let c = if a == 0 {
                odd = c % 2 == 1;
                c / 2
            } else {
                c
            };
            index += c * stride;
            stride *= n;
        }
        (index, odd)
    }

    /// Adds a point to the cell of integer coordinates `cell`.
    pub fn add(&mut self, cell: &[usize]) {
        for (top, &c) in self.occupied.iter_mut().zip(cell) {
            *top = (*top).max(c + 1);
        }
        let (index, odd) = self.slot(cell.iter().copied());
        if odd {
            self.data[index].im += 1.0;
        } else {
            self.data[index].re += 1.0;
        }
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
        let half = self.padded[0] / 2;
        let twiddles = Twiddles::new(self.padded[0]);
        let (occupied, padded) = (&self.occupied, &self.padded);
        let filled = |b: usize, c: usize| c < occupied[b];
        let reached = |b: usize, c: usize| c <= reach[b] || c + reach[b] >= padded[b];
        let forward = planner.plan_fft_forward(half);
        let inverse = planner.plan_fft_inverse(half);
        let scratch_len = forward
            .get_inplace_scratch_len()
            .max(inverse.get_inplace_scratch_len());
        let mut scratch = vec![Complex::new(0.0, 0.0); scratch_len];
        for_each_line(&mut self.data, &self.spectral, &filled, |line| {
            forward.process_with_scratch(&mut line[..half], &mut scratch);
            twiddles.unpack(line);
        });
        transform(&mut self.data, &self.spectral, &mut planner, false, filled);
        for z in &mut self.data {
            *z = Complex::new(z.norm_sqr(), 0.0);
        }
        transform(&mut self.data, &self.spectral, &mut planner, true, reached);
        for_each_line(&mut self.data, &self.spectral, &reached, |line| {
            twiddles.pack(line);
            inverse.process_with_scratch(&mut line[..half], &mut scratch);
        });
        // Unnormalised: half·Π padded[1..] times A, from the half-length first axis.
        self.scale = 1.0 / (half * self.padded[1..].iter().product::<usize>()) as f64;
    }

    /// Calls `each(offset, pairs)` for every cell offset v (signed, |v_a| ≤ `reach[a]`)
    /// with its ordered pair count A(v).
    pub fn for_each_offset(&self, reach: &[usize], mut each: impl FnMut(&[i64], f64)) {
        let d = self.padded.len();
        let mut v: Vec<i64> = reach.iter().map(|&r| -(r as i64)).collect();
        loop {
            // −reach ≤ c ≤ reach < n: a negative offset wraps by one period.
            let wrapped = v.iter().zip(&self.padded).map(|(&c, &n)| {
                if c < 0 {
                    n - c.unsigned_abs() as usize
                } else {
                    c as usize
                }
            });
            let (index, odd) = self.slot(wrapped);
            let z = self.data[index];
            each(&v, self.scale * if odd { z.im } else { z.re });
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

/// The twiddle factors w^k = e^(−2πik/n), k ≤ n/4, that unpack a real line of n points from
/// the complex transform of its n/2 packed pairs.
struct Twiddles {
    w: Vec<Complex<f64>>,
}

impl Twiddles {
    fn new(n: usize) -> Self {
        let step = -2.0 * core::f64::consts::PI / n as f64;
        Self {
            w: (0..=n / 4)
                .map(|k| Complex::from_polar(1.0, step * k as f64))
                .collect(),
        }
    }

    /// The transform Z of the packed pairs (`line[..m]`, m = n/2) into the real line's
    /// frequencies X_0 ..= X_m (`line[..=m]`): with E_k = (Z_k + Z̄_{m−k})/2 and
    /// O_k = −i(Z_k − Z̄_{m−k})/2 the transforms of the even and odd points,
    /// X_k = E_k + w^k O_k and X_{m−k} = Ē_k − conj(w^k O_k) (w^{m−k} = −w̄^k).
    fn unpack(&self, line: &mut [Complex<f64>]) {
        let m = line.len() - 1;
        let z0 = line[0];
        line[0] = Complex::new(z0.re + z0.im, 0.0);
        line[m] = Complex::new(z0.re - z0.im, 0.0);
        for k in 1..=m / 2 {
            let j = m - k;
            let (zk, zj) = (line[k], line[j]);
            let even = (zk + zj.conj()) * 0.5;
            let odd = (zk - zj.conj()) * Complex::new(0.0, -0.5);
            let turned = self.w[k] * odd;
            line[k] = even + turned;
            line[j] = even.conj() - turned.conj();
        }
    }

    /// The inverse of [`Twiddles::unpack`]: frequencies X_0 ..= X_m of a real line into
    /// the transform Z_k = E_k + i·O_k (`line[..m]`) of its packed pairs, with
    /// E_k = (X_k + X̄_{m−k})/2, O_k = (X_k − X̄_{m−k}) w̄^k/2, and Z_{m−k} = Ē_k + i·Ō_k.
    fn pack(&self, line: &mut [Complex<f64>]) {
        let m = line.len() - 1;
        let i = Complex::new(0.0, 1.0);
        let (x0, xm) = (line[0], line[m]);
        line[0] = (x0 + xm.conj()) * 0.5 + i * (x0 - xm.conj()) * 0.5;
        for k in 1..=m / 2 {
            let j = m - k;
            let (xk, xj) = (line[k], line[j]);
            let even = (xk + xj.conj()) * 0.5;
            let odd = (xk - xj.conj()) * 0.5 * self.w[k].conj();
            line[k] = even + i * odd;
            line[j] = even.conj() + i * odd.conj();
        }
    }
}

/// Calls `f(line)` on every line along the first axis (of `dims[0]` cells) whose
/// coordinates c on the later axes b all satisfy `keep(b, c)`.
fn for_each_line(
    data: &mut [Complex<f64>],
    dims: &[usize],
    keep: &impl Fn(usize, usize) -> bool,
    mut f: impl FnMut(&mut [Complex<f64>]),
) {
    for (index, line) in data.chunks_mut(dims[0]).enumerate() {
        if live(index, &dims[1..], 1, keep) {
            f(line);
        }
    }
}

/// Whether chunk `index` of the later axes `dims` (the first of them axis `first`, fastest)
/// has every coordinate c on axis b with `keep(b, c)`.
fn live(
    mut index: usize,
    dims: &[usize],
    first: usize,
    keep: &impl Fn(usize, usize) -> bool,
) -> bool {
    dims.iter().enumerate().all(|(k, &m)| {
        let c = index % m;
        index /= m;
        keep(first + k, c)
    })
}

/// Lines transformed together along a strided axis.
const LINES: usize = 16;

/// The FFT by lines along every axis but the first (inverse unnormalised; forward second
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
        (1..dims.len()).rev().collect()
    } else {
        (1..dims.len()).collect()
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
            if !live(index, &dims[a + 1..], a + 1, &keep) {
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

/// The smallest even 2^a·3^b ≥ `n`: a first axis that packs into pairs.
pub(crate) fn smooth_even_size(n: usize) -> usize {
    2 * smooth_size(n.div_ceil(2))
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
        assert_eq!(smooth_even_size(9), 12);
        assert_eq!(smooth_even_size(5), 6);
    }

    /// The half-spectrum transforms, pruned (padding lines skipped forward, lines beyond
    /// the reach skipped in the inverse), against the direct sum Σ_x n(x)·n(x + v) over
    /// every pair of points, to 10⁻⁹ at every offset within the reach, on grids of 2 and 3
    /// axes whose first axis packs into an odd (9) and an even (6) number of pairs.
    #[test]
    fn pruned_autocorrelation_equals_direct_pair_counts() {
        use rand::RngExt;
        let mut rng = granular_core::rng::stream(7, 0);
        for (occupied, reach) in [(vec![13, 9], vec![5, 8]), (vec![7, 5, 6], vec![3, 4, 2])] {
            let padded: Vec<usize> = occupied
                .iter()
                .zip(&reach)
                .enumerate()
                .map(|(a, (&n, &r))| {
                    if a == 0 {
                        smooth_even_size(n + r)
                    } else {
                        smooth_size(n + r)
                    }
                })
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
            g.for_each_offset(&reach, |v, a| got.push((v.to_vec(), a)));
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
                    .count() as f64;
                assert!(
                    (count - direct).abs() < 1e-9,
                    "offset {v:?}: {count} vs {direct}"
                );
            }
        }
    }
}
