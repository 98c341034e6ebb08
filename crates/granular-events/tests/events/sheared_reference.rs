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
#[derive(Clone)]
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
    /// The normal approach speed of the last collision.
    approach: f64,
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

    /// Finds and applies the next collision, in slices of one time unit (the speeds stay
    /// of order γ̇ L + 1, a few boxes per unit): (time, i, j).
    fn advance(&mut self) -> (f64, usize, usize) {
        let (t, i, j, k, m, z) = loop {
            if let Some(c) = self.next(1.0) {
                break c;
            }
            let later = self.time + 1.0;
            self.drift(later);
        };
        self.collide(t, i, j, k, m, z);
        (t, i, j)
    }

    /// The largest unfolded coordinate now, which sets the reference's roundoff.
    fn extent(&self) -> f64 {
        (0..self.pos.len())
            .map(|q| self.at(q, self.time).abs().max_element())
            .fold(0.0, f64::max)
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
        self.approach = g.abs();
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

/// The proptest seed.
const SEED: u64 = 0x7368_6561_7265_6421;

/// Unit roundoff u = 2⁻⁵³.
const UNIT: f64 = f64::EPSILON / 2.0;

/// Relative size of the shadow run's perturbation of the start positions.
const NUDGE: f64 = 1e-15;

/// Safety factor on the roundoff the shadow run predicts (derivation at [`agree`]).
const SAFETY: f64 = 256.0;

/// The first 10 collisions of the engine and the reference: the same pairs at the same
/// times, then the same folded positions and velocities, each to a tolerance derived from
/// the roundoff growth of the scene itself.
///
/// Derivation. A gas of convex bodies amplifies a perturbation of its state by a factor
/// Λ per collision (more at a near-graze), so an error δ at the start is δ Λ^K after K
/// collisions. The shadow run measures that growth: a second reference whose start
/// positions are moved by δ = 10⁻¹⁵ L (random directions), whose differences D_K from the
/// reference (collision time, positions, velocities) are δ·A_K with A_K = Λ^K the scene's
/// own amplification through the same collisions. Engine and reference differ by the
/// roundoff of their arithmetic, injected at every collision rather than once: at most
/// ε = u X per coordinate (X the largest unfolded coordinate of the reference, which
/// grows with γ̇ L t, u = 2⁻⁵³) per operation, through the dozen or so operations of a
/// root and an impulse. Each injection at collision j grows by A_K/A_j afterwards; with
/// Λ ≥ 1 the sum over j ≤ K is at most K·A_K, so the difference is at most
/// c K (ε/δ) D_K with c ≈ 25 roundings per collision (the quadratic's b, c and
/// discriminant, the root, the advance to contact, the normal and the impulse, in 3D):
/// the tolerance is SAFETY·(ε/δ)·D_K with SAFETY = 256 ≈ 25·10. D_K is the largest
/// difference over all particles (one particle's can be small by the chance of its
/// direction); a position difference ε along the line of centres moves a contact time by
/// ε/g_n (g_n the normal approach speed), which converts it for the times. Roundoff the
/// perturbation does not see (the engine's folded coordinates) is smaller, ulp of L
/// rather than of X; a floor of 8 ulp covers the first collision. Measured over the 64
/// fixed scenes and the stored regressions: the largest difference is 0.52 of its
/// tolerance; the median tolerances are 1.5e-11 of t in time and 3.6e-10 of 1 + |v| in
/// velocity, 10⁴ below the former fixed bounds (1e-7, 1e-5), looser only in the few
/// scenes whose shadow shows a near-graze amplifying 1e-15 to 1e-4. A missed image or a
/// wrong kick shows as an O(1) difference.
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
        approach: 0.0,
    };
    let delta = NUDGE * reference.length.max_element();
    let mut shadow = reference.clone();
    let mut h = seed ^ 0x5DEE_CE66_D1CE_4E5B;
    for x in &mut shadow.pos {
        let dir = V::from_fn(|_| {
            h = h.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (h >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        });
        *x += dir * (delta / dir.length());
    }
    let bounds = *scene.boundaries();
    let law = PerfectSlip::new(Restitution::new(e).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let (mut extent, mut dx_shadow, mut worst): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let (mut loosest_t, mut loosest_v): (f64, f64) = (0.0, 0.0);
    for collision in 0..10 {
        let (t, i, j) = reference.advance();
        let (_, is, js) = shadow.advance();
        assert_eq!(
            (is, js),
            (i, j),
            "collision {collision}: the shadow run took another pair; roundoff alone changes \
             this scene's collisions"
        );
        extent = extent.max(reference.extent());
        // The shadow's largest position difference so far (at least δ): a position error
        // ε along the line of centres moves the contact time by ε/g_n.
        dx_shadow = (0..n)
            .map(|q| (shadow.at(q, t) - reference.at(q, t)).length())
            .fold(dx_shadow, f64::max);
        let event = loop {
            let ev = engine
                .step(f64::INFINITY)
                .unwrap()
                .expect("the engine has events");
            if let EventKind::Collision { i, j } = ev.kind {
                break (ev.time, i.min(j), i.max(j));
            }
        };
        let scale = SAFETY * UNIT * extent / delta;
        let tol = scale * dx_shadow / reference.approach + 8.0 * UNIT * t;
        assert!(
            (event.0 - t).abs() <= tol && (event.1, event.2) == (i, j),
            "collision {collisions}: engine {event:?}, reference ({t}, {i}, {j}), tolerance {tol:e}",
            collisions = collision
        );
        worst = worst.max((event.0 - t).abs() / tol);
        loosest_t = loosest_t.max(tol / t);
    }
    let t = reference.time;
    let scale = SAFETY * UNIT * extent / delta;
    // The engine's clock may stand a few ulp past the reference's.
    engine.advance_to(t.max(engine.time())).unwrap();
    let got = engine.scene().particles();
    // The scene's amplification: the largest shadow difference over all particles (one
    // particle's own can be small by the chance of its direction).
    let dx_shadow = (0..n)
        .map(|q| (shadow.at(q, t) - reference.at(q, t)).length())
        .fold(dx_shadow, f64::max);
    let dv_shadow = (0..n)
        .map(|q| (shadow.vel[q] - reference.vel[q]).length())
        .fold(0.0, f64::max);
    for q in 0..n {
        let (mut x, mut v) = (reference.at(q, t), reference.vel[q]);
        bounds.wrap(&mut x, &mut v, t);
        let mut dx = got.positions()[q] - x;
        // Folding is exact up to whole box lengths at the faces.
        for ax in 0..V::DIM {
            let l = bounds.lengths().get(ax);
            dx.set(ax, dx.get(ax) - l * (dx.get(ax) / l).round());
        }
        let dv = (got.velocities()[q] - v).length();
        // The engine stands up to a few ulp of t past the reference: that much flight too.
        let tol_x = scale * dx_shadow + 8.0 * UNIT * (extent + t * (1.0 + v.length()));
        let tol_v = scale * dv_shadow + 8.0 * UNIT * (1.0 + v.length());
        assert!(
            dx.length() <= tol_x,
            "particle {q}: position off by {dx:?}, tolerance {tol_x:e}"
        );
        assert!(
            dv <= tol_v,
            "particle {q}: velocity {:?} vs {v:?}, tolerance {tol_v:e}",
            got.velocities()[q]
        );
        worst = worst.max(dx.length() / tol_x).max(dv / tol_v);
        loosest_v = loosest_v.max(tol_v / (1.0 + v.length()));
    }
    eprintln!(
        "sheared {}D n = {n}: worst difference / tolerance {worst:.2e}; loosest tolerances \
         {loosest_t:.1e} of t, {loosest_v:.1e} of 1 + |v|",
        V::DIM
    );
}
proptest! {
    // Fixed draws: the same scenes on every run, so the tolerance's margin is the one
    // recorded in docs/validation.md (the stored regressions run first).
    #![proptest_config(ProptestConfig {
        cases: 32,
        rng_seed: proptest::test_runner::RngSeed::Fixed(SEED),
        ..ProptestConfig::default()
    })]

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

/// A case shrunk from the property test: six spheres whose pair, parted by a collision
/// through the sliding boundary, meets again through another image before either collides.
#[test]
fn parted_pair_meets_again_through_another_image() {
    agree::<DVec3>(6, 5.8868, 0.1111, 0.8, 545_906);
}
