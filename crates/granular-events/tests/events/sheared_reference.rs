//! Lees–Edwards against a brute-force reference sharing no code with the engine: every pair
//! against a block of images of the unfolded (never wrapped) trajectories, O(N²) per event,
//! no cells. Random small scenes in 2D and 3D, polydisperse radii (1:3), random masses,
//! elastic and inelastic, any shear rate.

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind};
use granular_scene::{Engine, Mass, ParryVector, ParticleInit, Scene};
use proptest::prelude::*;

/// The reference: unfolded positions r_i(t) = r_i + v_i (t − t_i) in the plane of all
/// images; particle j's image (k, m, z) sits at r_j + k L_y ŷ + (k γ̇ L_y t + m L_x) x̂ +
/// z L_z ẑ and moves at v_j + k γ̇ L_y x̂.
struct Reference<V> {
    /// Position of each particle at its own time `stamp` (moved only when it collides, so
    /// free flight adds no roundoff).
    pos: Vec<V>,
    stamp: Vec<f64>,
    vel: Vec<V>,
    radius: Vec<f64>,
    mass: Vec<f64>,
    length: V,
    rate: f64,
    e: f64,
    time: f64,
}

impl<V: ParryVector> Reference<V> {
    /// Unfolded position of particle `i` at time `t`.
    fn at(&self, i: usize, t: f64) -> V {
        self.pos[i] + self.vel[i] * (t - self.stamp[i])
    }

    /// The shift and velocity of image (k, m, z) of any particle at time `t`.
    fn image(&self, k: f64, m: f64, z: f64, t: f64) -> (V, V) {
        let (lx, ly) = (self.length.get(0), self.length.get(1));
        let mut shift = V::ZERO;
        shift.set(0, k * self.rate * ly * t + m * lx);
        shift.set(1, k * ly);
        if V::DIM == 3 {
            shift.set(2, z * self.length.get(2));
        }
        let mut vel = V::ZERO;
        vel.set(0, k * self.rate * ly);
        (shift, vel)
    }

    /// The earliest collision from now within `horizon`: (time, i, j, k, m, z). Over a
    /// short horizon a separation drifts by a few boxes at most, so a small block of images
    /// around the nearest one holds every contact.
    fn next(&self, horizon: f64) -> Option<(f64, usize, usize, f64, f64, f64)> {
        let n = self.pos.len();
        let mut best: Option<(f64, usize, usize, f64, f64, f64)> = None;
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let d0 = self.at(i, self.time) - self.at(j, self.time);
                // Unfolded: the block of images around the nearest one now that the
                // separation can reach within the horizon, per axis ⌈|dv| h / L⌉ + 1 boxes
                // each way (along the flow with the image's own drift).
                let dv0 = self.vel[i] - self.vel[j];
                let reach =
                    |a: usize, v: f64| (v.abs() * horizon / self.length.get(a)).ceil() + 1.0;
                let span = |centre: f64, r: f64| {
                    let r = r as i32;
                    (-r..=r).map(move |q| centre + f64::from(q))
                };
                let k0 = (d0.get(1) / self.length.get(1)).round();
                let zs: Vec<f64> = if V::DIM == 3 {
                    let z0 = (d0.get(2) / self.length.get(2)).round();
                    span(z0, reach(2, dv0.get(2))).collect()
                } else {
                    vec![0.0]
                };
                for k in span(k0, reach(1, dv0.get(1))) {
                    let (s, kick) = self.image(k, 0.0, 0.0, self.time);
                    let m0 = ((d0 - s).get(0) / self.length.get(0)).round();
                    for m in span(m0, reach(0, (dv0 - kick).get(0))) {
                        for &z in &zs {
                            let (shift, kick) = self.image(k, m, z, self.time);
                            let d = d0 - shift;
                            let dv = self.vel[i] - self.vel[j] - kick;
                            let sigma = self.radius[i] + self.radius[j];
                            // |d + dv s|² = σ²: a s² + 2 b s + c = 0.
                            let (a, b, c) = (dv.dot(dv), d.dot(dv), d.dot(d) - sigma * sigma);
                            let disc = b * b - a * c;
                            if b >= 0.0 || disc <= 0.0 || a == 0.0 {
                                continue;
                            }
                            let s = ((-b - disc.sqrt()) / a).max(0.0);
                            let t = self.time + s;
                            if s <= horizon && best.is_none_or(|x| t < x.0) {
                                best = Some((t, i.min(j), i.max(j), k, m, z));
                                if i > j {
                                    // Record the image as seen from the lower index.
                                    best = Some((t, j, i, -k, -m, -z));
                                }
                            }
                        }
                    }
                }
            }
        }
        best
    }

    /// Moves the clock to `t` (free flight).
    fn drift(&mut self, t: f64) {
        self.time = t;
    }

    /// Moves everyone to `t` and applies the collision of i with image (k, m, z) of j.
    fn collide(&mut self, t: f64, i: usize, j: usize, k: f64, m: f64, z: f64) {
        self.drift(t);
        for q in [i, j] {
            self.pos[q] = self.at(q, t);
            self.stamp[q] = t;
        }
        let (shift, kick) = self.image(k, m, z, t);
        let d = self.pos[i] - self.pos[j] - shift;
        let n = d / d.length();
        let g = (self.vel[i] - self.vel[j] - kick).dot(n);
        let reduced = self.mass[i] * self.mass[j] / (self.mass[i] + self.mass[j]);
        let impulse = n * (-(1.0 + self.e) * reduced * g);
        self.vel[i] += impulse / self.mass[i];
        self.vel[j] -= impulse / self.mass[j];
    }
}

/// A random sheared scene: `n` particles of radii 0.25–0.75 and masses 0.5–4 at random
/// without overlap in a box of `side` (4.5–6) largest diameters per side: dense enough
/// that flights are short, so roundoff is not amplified past the tolerances in ten
/// collisions (sparse scenes with flights of tens of diameters amplify it a hundredfold
/// per collision).
fn scene<V: ParryVector>(
    n: usize,
    side: f64,
    rate: f64,
    seed: u64,
) -> Option<(Scene<V>, Vec<f64>)> {
    use rand::RngExt;
    let mut rng = granular_core::rng::stream(seed, 0);
    let length = V::splat(side * 1.5);
    let mut inits: Vec<ParticleInit<V>> = Vec::new();
    let mut masses = Vec::new();
    let mut tries = 0;
    while inits.len() < n {
        tries += 1;
        if tries > 10_000 {
            return None;
        }
        let a = rng.random_range(0.25..0.75);
        let p = V::from_fn(|d| rng.random_range(0.0..length.get(d)));
        let clear = inits.iter().all(|q| {
            let mut d = p - q.position;
            for ax in 0..V::DIM {
                let l = length.get(ax);
                d.set(ax, d.get(ax) - l * (d.get(ax) / l).round());
            }
            d.length() > a + q.radius + 1e-6
        });
        if clear {
            let v = V::from_fn(|_| rng.random_range(-1.0..1.0));
            let m = rng.random_range(0.5..4.0);
            masses.push(m);
            inits.push(ParticleInit::new(p, a).velocity(v).mass(Mass::Given(m)));
        }
    }
    let scene = Scene::<V>::builder()
        .domain(V::ZERO, length)
        .periodic([true; 3])
        .lees_edwards(rate, 0, 1)
        .particles(inits)
        .build()
        .ok()?;
    Some((scene, masses))
}

/// The first 10 collisions of the engine and the reference: the same pairs at the same
/// times (1e-7 relative), then the same folded positions (1e-6 of the distance travelled)
/// and velocities (1e-5 of the speed: a contact point off by δ turns the normal by δ/σ).
/// The engine computes in folded coordinates of the box's size, the reference in unfolded
/// ones that grow with γ̇ L t, whose roundoff is tens of times larger, and sheared
/// collisions amplify it by up to ten per collision: measured, the two part by up to
/// ≈ 1.4e-8 in ten collisions. A missed image or a wrong kick shows as an O(1) difference
/// (as the reference's own first, too narrow, image blocks did).
fn agree<V: ParryVector>(n: usize, side: f64, rate: f64, e: f64, seed: u64) {
    let Some((scene, masses)) = scene::<V>(n, side, rate, seed) else {
        return;
    };
    let p = scene.particles();
    let mut reference = Reference {
        pos: p.positions().to_vec(),
        stamp: vec![0.0; n],
        vel: p.velocities().to_vec(),
        radius: p.radii().to_vec(),
        mass: masses,
        length: scene.boundaries().lengths(),
        rate,
        e,
        time: 0.0,
    };
    let bounds = *scene.boundaries();
    let law = PerfectSlip::new(Restitution::new(e).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let mut collisions = 0;
    while collisions < 10 {
        // Slices of one time unit (the speeds stay of order γ̇ L + 1, a few boxes per unit).
        let (t, i, j, k, m, z) = loop {
            if let Some(c) = reference.next(1.0) {
                break c;
            }
            let later = reference.time + 1.0;
            reference.drift(later);
        };
        let event = loop {
            let ev = engine
                .step(f64::INFINITY)
                .unwrap()
                .expect("the engine has events");
            if let EventKind::Collision { i, j } = ev.kind {
                break (ev.time, i.min(j), i.max(j));
            }
        };
        assert!(
            (event.0 - t).abs() <= 1e-7 * t.max(1.0) && (event.1, event.2) == (i, j),
            "collision {collisions}: engine {event:?}, reference ({t}, {i}, {j})"
        );
        reference.collide(t, i, j, k, m, z);
        collisions += 1;
    }
    let t = reference.time;
    // The engine's clock may stand a few ulp past the reference's.
    engine.advance_to(t.max(engine.time())).unwrap();
    let got = engine.scene().particles();
    for q in 0..n {
        let (mut x, mut v) = (reference.at(q, t), reference.vel[q]);
        bounds.wrap(&mut x, &mut v, t);
        let mut dx = got.positions()[q] - x;
        // Folding is exact up to whole box lengths at the faces.
        for ax in 0..V::DIM {
            let l = bounds.lengths().get(ax);
            dx.set(ax, dx.get(ax) - l * (dx.get(ax) / l).round());
        }
        // Times agree to 1e-7 relative, positions to 1e-6 of the distance travelled.
        let travel = 1.0 + t * reference.vel.iter().map(|v| v.length()).fold(0.0, f64::max);
        assert!(
            dx.length() < 1e-7 * travel,
            "particle {q}: position off by {dx:?}"
        );
        assert!(
            (got.velocities()[q] - v).length() < 1e-5 * (1.0 + v.length()),
            "particle {q}: velocity {:?} vs {v:?}",
            got.velocities()[q]
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn sheared_disks_agree_with_the_reference(
        n in 6usize..16, side in 4.5f64..6.0, rate in 0.02f64..1.0,
        elastic in any::<bool>(), seed in 0u64..1_000_000,
    ) {
        agree::<DVec2>(n, side, rate, if elastic { 1.0 } else { 0.8 }, seed);
    }

    #[test]
    fn sheared_spheres_agree_with_the_reference(
        n in 6usize..16, side in 4.5f64..6.0, rate in 0.02f64..1.0,
        elastic in any::<bool>(), seed in 0u64..1_000_000,
    ) {
        agree::<DVec3>(n, side, rate, if elastic { 1.0 } else { 0.8 }, seed);
    }
}
