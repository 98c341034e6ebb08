//! Scenes shared by the criterion benches and the `speed_vs_error` report, so that both
//! measure the same dense bed and the same pile.

use granular::contact::{ContactDynamics, NewtonCoulomb, Settings};
use granular::core::glam::DVec3;
use granular::core::rand::RngExt;
use granular::core::{Spinning, rng};
use granular::prelude::{DVec2, ParticleInit, Scene, SceneWall};
use granular::scene::Engine as _;
use granular::scene::generate::{self, LatticeKind};
use granular::scene::wall::{AxisBox, ParryVector};
use granular::soft::law::{
    CundallStrack, Frictional as SoftFrictional, LinearSpringDashpot, LinearVariant,
    TangentialStiffness,
};

/// Whether the binary runs as a benchmark: `cargo bench` passes `--bench`, while the smoke
/// test (`cargo test --bench NAME`) runs each bench once without it, which needs every code
/// path but not the benchmark's size nor its printed reports.
pub fn benchmarking() -> bool {
    std::env::args().any(|arg| arg == "--bench")
}

/// Contact time of the dense bed's linear law.
pub const BED_CONTACT_TIME: f64 = 0.02;

/// A dense bed: touching spheres (disks) of diameter 1 on the dense lattice in the box
/// [0, side]^d, gravity 1 along the last axis and a small random agitation (T = 10⁻³), so
/// that contacts are persistent and many.
///
/// # Errors
/// A side too small for one particle.
pub fn dense_bed<V: ParryVector>(
    side: f64,
) -> Result<Scene<V, Spinning>, Box<dyn std::error::Error>> {
    let (lo, hi) = (V::ZERO, V::splat(side));
    let inits = generate::lattice_packing(lo, hi, 0.5, 1.0, LatticeKind::Dense)?;
    let mut g = V::ZERO;
    g.set(V::DIM - 1, -1.0);
    let mut scene = Scene::<V, Spinning>::builder()
        .gravity(g)
        .wall(SceneWall::new(AxisBox::new(lo, hi)?))
        .particles(inits)
        .build()?;
    let mut r = rng::stream(1, 0);
    generate::maxwell_boltzmann(scene.particles_mut(), 1e-3, &mut r)?;
    Ok(scene)
}

/// The bed's law for particles of mass `m`: linear, e = 0.5 at t_c = [`BED_CONTACT_TIME`],
/// tensile tail, Cundall–Strack with k_t = 2/7 k_n and μ = 0.5.
///
/// # Errors
/// A non-positive mass.
pub fn bed_law(m: f64) -> Result<SoftFrictional<LinearSpringDashpot>, Box<dyn std::error::Error>> {
    let normal = LinearSpringDashpot::from_restitution(
        0.5,
        BED_CONTACT_TIME,
        0.5 * m,
        LinearVariant::Tensile,
    )?;
    let tangential = CundallStrack::new(
        TangentialStiffness::Constant(2.0 / 7.0 * normal.stiffness()),
        0.5,
        0.5,
    )?;
    Ok(SoftFrictional::new(normal, tangential))
}

/// The contact-dynamics pile of the benches: `side`² disks of radii in [0.9, 1] on a
/// hexagonal lattice of spacing 2 in a box, gravity 1, μ = 0.5, e = 0, h = 0.01, at solver
/// `tolerance` with at most 2 000 sweeps.
///
/// # Errors
/// A tolerance the solver refuses.
pub fn hexagonal_pile(
    side: usize,
    tolerance: f64,
) -> Result<ContactDynamics<DVec2, Spinning, NewtonCoulomb>, Box<dyn std::error::Error>> {
    let mut r = rng::stream(7, 0);
    let spacing = 2.0;
    let row_height = spacing * 3f64.sqrt() / 2.0;
    let hi = DVec2::new(
        spacing * (side as f64 + 0.5),
        row_height * side as f64 + spacing,
    );
    let inits = (0..side * side).map(|k| {
        let radius = 0.9 + 0.1 * r.random::<f64>();
        let (col, row) = (k % side, k / side);
        let shift = if row % 2 == 1 { 0.5 * spacing } else { 0.0 };
        let x = spacing * (col as f64 + 0.5) + shift;
        ParticleInit::new(DVec2::new(x, row_height * row as f64 + 1.0), radius)
    });
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(DVec2::ZERO, hi)?))
        .particles(inits)
        .build()?;
    let settings = Settings::new(0.01)
        .tolerance(tolerance)
        .max_iterations(2000)
        .accept_unconverged(true);
    Ok(ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5)?, settings).build()?)
}

/// One layer of `side`² spheres on the lattice of [`hexagonal_pile`], centres at z = 1 in a
/// box of depth 2, with the same law, gravity and settings: the 3D problem of the same
/// contact graph (with the front and back faces).
///
/// # Errors
/// A tolerance the solver refuses.
pub fn sphere_layer(
    side: usize,
    tolerance: f64,
) -> Result<ContactDynamics<DVec3, Spinning, NewtonCoulomb>, Box<dyn std::error::Error>> {
    let disks = hexagonal_pile(side, tolerance)?;
    let p = disks.scene().particles();
    let inits = p
        .positions()
        .iter()
        .zip(p.radii())
        .map(|(x, &a)| ParticleInit::new(DVec3::new(x.x, x.y, 1.0), a));
    let hi = disks
        .scene()
        .walls()
        .first()
        .and_then(|w| match &w.kind {
            granular::scene::wall::WallKind::Box(b) => Some(b.hi()),
            _ => None,
        })
        .ok_or("the pile has its box")?;
    let scene = Scene::<DVec3, Spinning>::builder()
        .gravity(DVec3::new(0.0, -1.0, 0.0))
        .wall(SceneWall::new(AxisBox::new(
            DVec3::ZERO,
            DVec3::new(hi.x, hi.y, 2.0),
        )?))
        .particles(inits)
        .build()?;
    Ok(
        ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5)?, *disks.settings())
            .build()?,
    )
}
