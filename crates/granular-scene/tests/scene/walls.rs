//! Wall geometry against analytic answers: gap, normal and contact point of planes, boxes and
//! parry shapes (cuboids, a polyline, a triangle mesh), moving walls, and times of impact of
//! spheres in free flight (exact quadratic, parry shape casting, conservative advancement).

use glam::{DVec2, DVec3};
use granular_core::assert_vec_close;
use granular_scene::wall::{AxisBox, Flight, Impact, Motion, ParryWall, Plane, Wall, WallContact};

/// Relative tolerance asked of every time of impact (issue: "to 1e-9 relative").
const TOI_REL: f64 = 1e-9;

fn rot2(theta: f64, v: DVec2) -> DVec2 {
    let (s, c) = theta.sin_cos();
    DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn rot3z(theta: f64, v: DVec3) -> DVec3 {
    let r = rot2(theta, v.truncate());
    DVec3::new(r.x, r.y, v.z)
}

fn check_contact<V: granular_core::Vector>(
    label: &str,
    c: WallContact<V>,
    gap: f64,
    normal: V,
    point: V,
) {
    let err = (c.gap - gap).abs();
    eprintln!("{label}: gap error {err:.1e}");
    assert!(
        err <= 1e-12 * (1.0 + gap.abs()),
        "{label}: gap {} vs {gap}",
        c.gap
    );
    assert_vec_close!(c.normal, normal, 1e-12);
    assert_vec_close!(c.point, point, 1e-12);
}

fn toi(label: &str, got: Impact, expected: f64) -> f64 {
    let t = got
        .time()
        .unwrap_or_else(|| panic!("{label}: no impact, got {got:?}"));
    let rel = (t - expected).abs() / expected.abs().max(f64::MIN_POSITIVE);
    eprintln!("{label}: time of impact {t:.15} vs {expected:.15}, relative error {rel:.1e}");
    assert!(rel <= TOI_REL, "{label}: {t} vs {expected}");
    rel
}

fn flight<V: granular_core::Vector>(
    position: V,
    velocity: V,
    gravity: V,
    radius: f64,
) -> Flight<V> {
    Flight {
        t0: 0.0,
        position,
        velocity,
        gravity,
        radius,
    }
}

// ---------------------------------------------------------------------------------------
// Contact queries
// ---------------------------------------------------------------------------------------

#[test]
fn plane_gap_is_signed_distance_minus_radius() {
    // Plane through (1, 0, 0) with normal (1, 2, 2)/3. For c = (2, 3, 4):
    // n·(c − p0) = (1 + 6 + 8)/3 = 5, so gap = 5 − a and the foot of the perpendicular is
    // c − 5 n.
    let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
    let plane = Plane::new(DVec3::X, DVec3::new(1.0, 2.0, 2.0) * 7.0).unwrap();
    assert_vec_close!(plane.normal(), n, 1e-15);
    let c = DVec3::new(2.0, 3.0, 4.0);
    check_contact("plane 3D", plane.contact(c, 0.5, 0.0), 4.5, n, c - n * 5.0);
    // On the wrong side the gap is negative: c' = p0 − 2n is 2 behind the plane.
    let behind = DVec3::X - n * 2.0;
    check_contact(
        "plane 3D behind",
        plane.contact(behind, 0.5, 0.0),
        -2.5,
        n,
        DVec3::X,
    );
    // 2D: the line y = x through the origin, normal (−1, 1)/√2; (0, 2) is √2 above it.
    let line = Plane::new(DVec2::ZERO, DVec2::new(-1.0, 1.0)).unwrap();
    let n2 = DVec2::new(-1.0, 1.0) / 2f64.sqrt();
    check_contact(
        "plane 2D",
        line.contact(DVec2::new(0.0, 2.0), 0.1, 0.0),
        2f64.sqrt() - 0.1,
        n2,
        DVec2::ONE,
    );
}

#[test]
fn axis_box_contact_is_the_nearest_inward_face() {
    // Box [0, 4] × [0, 2]; faces face inwards.
    let b = AxisBox::new(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
    // Nearest face y = 0 at distance 0.5: gap 0.3, normal +y, point (1, 0).
    check_contact(
        "box bottom",
        b.contact(DVec2::new(1.0, 0.5), 0.2, 0.0),
        0.3,
        DVec2::Y,
        DVec2::new(1.0, 0.0),
    );
    // Nearest face x = 4 at distance 0.1.
    check_contact(
        "box right",
        b.contact(DVec2::new(3.9, 1.0), 0.05, 0.0),
        0.05,
        -DVec2::X,
        DVec2::new(4.0, 1.0),
    );
    // Outside beyond x = 4 by 1: gap −1 − a, still with the inward normal.
    check_contact(
        "box outside",
        b.contact(DVec2::new(5.0, 1.0), 0.5, 0.0),
        -1.5,
        -DVec2::X,
        DVec2::new(4.0, 1.0),
    );
    // 3D: box [−1, 1]³, centre (0.2, −0.1, 0.7): nearest face z = 1 at 0.3.
    let b3 = AxisBox::new(DVec3::splat(-1.0), DVec3::ONE).unwrap();
    check_contact(
        "box 3D top",
        b3.contact(DVec3::new(0.2, -0.1, 0.7), 0.1, 0.0),
        0.2,
        -DVec3::Z,
        DVec3::new(0.2, -0.1, 1.0),
    );
    assert_eq!(b3.faces().len(), 6);
}

#[test]
fn parry_cuboid_2d_gap_normal_point() {
    // A 2 × 1 rectangle (half extents 1, 0.5) rotated by 30° and moved to (2, 1). In its own
    // frame: above the top face, beyond a corner, and inside.
    let theta = core::f64::consts::FRAC_PI_6;
    let t = DVec2::new(2.0, 1.0);
    let pose = parry2d_f64::math::Pose::new(t, theta);
    let wall = ParryWall::<DVec2>::new(parry2d_f64::shape::Cuboid::new(DVec2::new(1.0, 0.5)), pose);
    let world = |p: DVec2| rot2(theta, p) + t;
    let a = 0.25;
    // Above the top face by 1.
    check_contact(
        "cuboid 2D face",
        wall.contact(world(DVec2::new(0.3, 1.5)), a, 0.0),
        1.0 - a,
        rot2(theta, DVec2::Y),
        world(DVec2::new(0.3, 0.5)),
    );
    // Beyond the corner (1, 0.5) by (1, 1): distance √2, normal along (1, 1)/√2.
    check_contact(
        "cuboid 2D corner",
        wall.contact(world(DVec2::new(2.0, 1.5)), a, 0.0),
        2f64.sqrt() - a,
        rot2(theta, DVec2::ONE / 2f64.sqrt()),
        world(DVec2::new(1.0, 0.5)),
    );
    // Inside, 0.2 from the face x = 1: gap −0.2 − a, normal out through that face.
    check_contact(
        "cuboid 2D inside",
        wall.contact(world(DVec2::new(0.8, 0.1)), a, 0.0),
        -0.2 - a,
        rot2(theta, DVec2::X),
        world(DVec2::new(1.0, 0.1)),
    );
}

#[test]
fn parry_cuboid_3d_gap_normal_point() {
    // A 2 × 4 × 6 block (half extents 1, 2, 3) rotated by 0.4 about z, moved to (1, −1, 2).
    let theta = 0.4;
    let t = DVec3::new(1.0, -1.0, 2.0);
    let pose = parry3d_f64::math::Pose::new(t, DVec3::Z * theta);
    let wall = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::new(1.0, 2.0, 3.0)),
        pose,
    );
    let world = |p: DVec3| rot3z(theta, p) + t;
    let a = 0.5;
    check_contact(
        "cuboid 3D face",
        wall.contact(world(DVec3::new(0.5, -0.5, 5.0)), a, 0.0),
        2.0 - a,
        DVec3::Z,
        world(DVec3::new(0.5, -0.5, 3.0)),
    );
    // Beyond the edge x = 1, y = 2 by (2, 1) with z inside: distance √5.
    check_contact(
        "cuboid 3D edge",
        wall.contact(world(DVec3::new(3.0, 3.0, 1.0)), a, 0.0),
        5f64.sqrt() - a,
        rot3z(theta, DVec3::new(2.0, 1.0, 0.0) / 5f64.sqrt()),
        world(DVec3::new(1.0, 2.0, 1.0)),
    );
    // Beyond the vertex (1, 2, 3) by (1, 2, 2): distance 3.
    check_contact(
        "cuboid 3D vertex",
        wall.contact(world(DVec3::new(2.0, 4.0, 5.0)), a, 0.0),
        3.0 - a,
        rot3z(theta, DVec3::new(1.0, 2.0, 2.0) / 3.0),
        world(DVec3::new(1.0, 2.0, 3.0)),
    );
    // Inside, 0.25 below the face y = 2.
    check_contact(
        "cuboid 3D inside",
        wall.contact(world(DVec3::new(0.0, 1.75, 0.0)), a, 0.0),
        -0.25 - a,
        rot3z(theta, DVec3::Y),
        world(DVec3::new(0.0, 2.0, 0.0)),
    );
}

#[test]
fn parry_polyline_is_a_two_sided_sheet() {
    // An L: from (−5, 0) to (5, 0), then up to (5, 5).
    let line = parry2d_f64::shape::Polyline::new(
        vec![
            DVec2::new(-5.0, 0.0),
            DVec2::new(5.0, 0.0),
            DVec2::new(5.0, 5.0),
        ],
        None,
    );
    let wall = ParryWall::<DVec2>::new(line, parry2d_f64::math::Pose::IDENTITY);
    let a = 0.1;
    check_contact(
        "polyline above",
        wall.contact(DVec2::new(0.0, 2.0), a, 0.0),
        2.0 - a,
        DVec2::Y,
        DVec2::ZERO,
    );
    // An open curve has no inside: below is as good as above.
    check_contact(
        "polyline below",
        wall.contact(DVec2::new(0.0, -2.0), a, 0.0),
        2.0 - a,
        -DVec2::Y,
        DVec2::ZERO,
    );
    // Beyond the free end (−5, 0) by (−1, 1).
    check_contact(
        "polyline end",
        wall.contact(DVec2::new(-6.0, 1.0), a, 0.0),
        2f64.sqrt() - a,
        DVec2::new(-1.0, 1.0) / 2f64.sqrt(),
        DVec2::new(-5.0, 0.0),
    );
    // In the corner of the L, nearer the vertical leg (0.5) than the floor (1).
    check_contact(
        "polyline corner",
        wall.contact(DVec2::new(4.5, 1.0), a, 0.0),
        0.5 - a,
        -DVec2::X,
        DVec2::new(5.0, 1.0),
    );
}

fn square_sheet() -> ParryWall<DVec3> {
    // The square [−5, 5]² in the plane z = 0 as two triangles.
    let v = vec![
        DVec3::new(-5.0, -5.0, 0.0),
        DVec3::new(5.0, -5.0, 0.0),
        DVec3::new(5.0, 5.0, 0.0),
        DVec3::new(-5.0, 5.0, 0.0),
    ];
    let mesh = parry3d_f64::shape::TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
    ParryWall::<DVec3>::new(mesh, parry3d_f64::math::Pose::IDENTITY)
}

#[test]
fn parry_trimesh_square_gap_normal_point() {
    let wall = square_sheet();
    let a = 0.5;
    check_contact(
        "trimesh above",
        wall.contact(DVec3::new(1.0, 2.0, 3.0), a, 0.0),
        2.5,
        DVec3::Z,
        DVec3::new(1.0, 2.0, 0.0),
    );
    check_contact(
        "trimesh below",
        wall.contact(DVec3::new(1.0, 2.0, -3.0), a, 0.0),
        2.5,
        -DVec3::Z,
        DVec3::new(1.0, 2.0, 0.0),
    );
    // Over the diagonal edge shared by the two triangles: still the face.
    check_contact(
        "trimesh diagonal",
        wall.contact(DVec3::new(0.3, 0.3, 1.0), a, 0.0),
        0.5,
        DVec3::Z,
        DVec3::new(0.3, 0.3, 0.0),
    );
    // Beyond the border edge x = 5 by (2, 0, 2): distance 2√2.
    check_contact(
        "trimesh border",
        wall.contact(DVec3::new(7.0, 1.0, 2.0), a, 0.0),
        8f64.sqrt() - a,
        DVec3::new(1.0, 0.0, 1.0) / 2f64.sqrt(),
        DVec3::new(5.0, 1.0, 0.0),
    );
    // Centred exactly on the sheet: overlap a, with a normal perpendicular to the sheet.
    let c = wall.contact(DVec3::new(1.0, -1.0, 0.0), a, 0.0);
    assert!((c.gap + a).abs() < 1e-15, "{c:?}");
    assert!((c.normal.z.abs() - 1.0).abs() < 1e-12, "{c:?}");
}

// ---------------------------------------------------------------------------------------
// Moving walls
// ---------------------------------------------------------------------------------------

#[test]
fn moving_walls_follow_their_offset() {
    let a = 0.1;
    let c = DVec2::new(0.3, 2.0);
    // Floor y = 0 rising at 0.5: gap(t) = 2 − 0.5 t − a, wall velocity (0, 0.5).
    let rising = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::linear(DVec2::new(0.0, 0.5)).unwrap());
    for t in [0.0, 0.7, 3.0] {
        let k = rising.contact(c, a, t);
        assert!(
            (k.gap - (2.0 - 0.5 * t - a)).abs() < 1e-14,
            "t = {t}: {k:?}"
        );
        assert_vec_close!(k.wall_velocity, DVec2::new(0.0, 0.5), 1e-15);
        assert_vec_close!(k.point, DVec2::new(0.3, 0.5 * t), 1e-14);
    }
    // Vibrating floor: y_wall = A sin(ωt + φ), ω = 2πf.
    let (amp, f, phi) = (0.2, 3.0, 0.4);
    let w = core::f64::consts::TAU * f;
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::sinusoidal(DVec2::new(0.0, amp), f, phi).unwrap());
    for t in [0.0, 0.05, 0.31, 1.7] {
        let k = plate.contact(c, a, t);
        let y = amp * (w * t + phi).sin();
        assert!((k.gap - (2.0 - y - a)).abs() < 1e-14, "t = {t}: {k:?}");
        assert!((k.wall_velocity.y - amp * w * (w * t + phi).cos()).abs() < 1e-13);
    }
    // A box translating at (1, 0): the right face x = 4 reaches x = 4 + t.
    let shuttle = AxisBox::new(DVec2::ZERO, DVec2::new(4.0, 2.0))
        .unwrap()
        .moving(Motion::linear(DVec2::X).unwrap());
    let k = shuttle.contact(DVec2::new(3.5, 1.0), 0.1, 0.25);
    assert!((k.gap - (4.25 - 3.5 - 0.1)).abs() < 1e-14, "{k:?}");
    // A vibrating parry cuboid: its top face z = 1 moves to 1 + A sin(ωt).
    let block = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::ONE),
        parry3d_f64::math::Pose::IDENTITY,
    )
    .moving(Motion::sinusoidal(DVec3::Z * amp, f, 0.0).unwrap());
    for t in [0.01, 0.2, 0.9] {
        let k = block.contact(DVec3::new(0.1, 0.2, 3.0), 0.5, t);
        let z = 1.0 + amp * (w * t).sin();
        assert!((k.gap - (3.0 - z - 0.5)).abs() < 1e-12, "t = {t}: {k:?}");
        assert!((k.wall_velocity.z - amp * w * (w * t).cos()).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------
// Times of impact
// ---------------------------------------------------------------------------------------

#[test]
fn sphere_falling_onto_plane_under_gravity() {
    // Dropped from rest with its surface h above the floor: h = ½ g t², t = √(2h/g).
    let (g, h, a) = (9.81, 1.3, 0.05);
    let floor = Plane::new(DVec3::ZERO, DVec3::Z).unwrap();
    let f = flight(DVec3::new(0.2, -0.4, h + a), DVec3::ZERO, DVec3::Z * -g, a);
    toi(
        "plane, dropped",
        floor.time_of_impact(&f, 10.0),
        (2.0 * h / g).sqrt(),
    );
    // Thrown up at v0: h + v0 t − ½ g t² = 0, t = (v0 + √(v0² + 2gh))/g.
    let v0 = 3.0;
    let f = flight(
        DVec3::new(0.0, 0.0, h + a),
        DVec3::new(1.0, 2.0, v0),
        DVec3::Z * -g,
        a,
    );
    toi(
        "plane, thrown up",
        floor.time_of_impact(&f, 10.0),
        (v0 + (v0 * v0 + 2.0 * g * h).sqrt()) / g,
    );
    // Started at t0 = 5: the same flight, shifted.
    let f = Flight { t0: 5.0, ..f };
    toi(
        "plane, t0 = 5",
        floor.time_of_impact(&f, 20.0),
        5.0 + (v0 + (v0 * v0 + 2.0 * g * h).sqrt()) / g,
    );
    // A floor rising at w: the relative gap closes as h − w t − ½ g t² (dropped from rest).
    let w = 0.7;
    let lift = floor.moving(Motion::linear(DVec3::Z * w).unwrap());
    let f = flight(DVec3::new(0.0, 0.0, h + a), DVec3::ZERO, DVec3::Z * -g, a);
    toi(
        "rising plane",
        lift.time_of_impact(&f, 10.0),
        (-w + (w * w + 2.0 * g * h).sqrt()) / g,
    );
    // A tilted 2D incline with normal (−sin α, cos α): only g·n = −g cos α matters.
    let alpha = 0.3f64;
    let n = DVec2::new(-alpha.sin(), alpha.cos());
    let incline = Plane::new(DVec2::ZERO, n).unwrap();
    let f = flight(
        n * (h + a) + DVec2::new(alpha.cos(), alpha.sin()) * 2.0,
        DVec2::ZERO,
        DVec2::new(0.0, -g),
        a,
    );
    toi(
        "incline",
        incline.time_of_impact(&f, 10.0),
        (2.0 * h / (g * alpha.cos())).sqrt(),
    );
}

#[test]
fn sphere_moving_into_parry_cuboid() {
    // Unit-half-extent cube at the origin; a ball of radius 0.5 at x = −5 moving at +2 along
    // x touches the face x = −1 when its centre reaches −1.5: t = 3.5/2.
    let cube = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::ONE),
        parry3d_f64::math::Pose::IDENTITY,
    );
    let f = flight(
        DVec3::new(-5.0, 0.2, 0.3),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::ZERO,
        0.5,
    );
    toi("cuboid 3D, face", cube.time_of_impact(&f, 10.0), 1.75);
    // Along the body diagonal towards the vertex (1, 1, 1): the distance to the vertex is
    // 4√3 − v t, so contact at t = (4√3 − a)/v.
    let dir = -DVec3::ONE / 3f64.sqrt();
    let f = flight(DVec3::splat(5.0), dir * 1.5, DVec3::ZERO, 0.5);
    toi(
        "cuboid 3D, vertex",
        cube.time_of_impact(&f, 10.0),
        (4.0 * 3f64.sqrt() - 0.5) / 1.5,
    );
    // The cube moving at (−1, 0, 0) onto a ball at rest at x = −4: gap 4 − 1 − a closes at 1.
    let moving = cube.clone().moving(Motion::linear(-DVec3::X).unwrap());
    let f = flight(DVec3::new(-4.0, 0.0, 0.0), DVec3::ZERO, DVec3::ZERO, 0.5);
    toi("moving cuboid 3D", moving.time_of_impact(&f, 10.0), 2.5);
    // 2D: a rectangle rotated by 30° at (2, 1); a disk approaching its top face head-on from
    // 3 above it at speed 0.8 touches at t = (3 − a)/0.8.
    let theta = core::f64::consts::FRAC_PI_6;
    let pose = parry2d_f64::math::Pose::new(DVec2::new(2.0, 1.0), theta);
    let rect = ParryWall::<DVec2>::new(parry2d_f64::shape::Cuboid::new(DVec2::new(1.0, 0.5)), pose);
    let up = rot2(theta, DVec2::Y);
    let start = rot2(theta, DVec2::new(0.4, 3.5)) + DVec2::new(2.0, 1.0);
    let f = flight(start, -up * 0.8, DVec2::ZERO, 0.25);
    toi(
        "cuboid 2D, face",
        rect.time_of_impact(&f, 10.0),
        (3.0 - 0.25) / 0.8,
    );
    // Under gravity (conservative advancement): a ball dropped from rest with its surface
    // 2 above the top face z = 1 touches at √(2·2/g).
    let g = 9.81;
    let f = flight(DVec3::new(0.3, 0.1, 3.5), DVec3::ZERO, DVec3::Z * -g, 0.5);
    toi(
        "cuboid 3D, falling",
        cube.time_of_impact(&f, 5.0),
        (4.0 / g).sqrt(),
    );
    // The same drop onto the triangle-mesh sheet z = 0.
    let f = flight(DVec3::new(0.3, 0.1, 2.5), DVec3::ZERO, DVec3::Z * -g, 0.5);
    toi(
        "trimesh, falling",
        square_sheet().time_of_impact(&f, 5.0),
        (4.0 / g).sqrt(),
    );
    // And a disk moving straight at the polyline floor y = 0.
    let line =
        parry2d_f64::shape::Polyline::new(vec![DVec2::new(-5.0, 0.0), DVec2::new(5.0, 0.0)], None);
    let floor = ParryWall::<DVec2>::new(line, parry2d_f64::math::Pose::IDENTITY);
    let f = flight(
        DVec2::new(1.0, 3.0),
        DVec2::new(0.5, -2.0),
        DVec2::ZERO,
        0.5,
    );
    toi(
        "polyline, moving",
        floor.time_of_impact(&f, 10.0),
        2.5 / 2.0,
    );
}

/// First root of `gap` on `[t0, t_end]` by a uniform scan of step `dt` followed by bisection to
/// roundoff: an answer independent of conservative advancement.
fn scan_first_root(gap: impl Fn(f64) -> f64, t0: f64, t_end: f64, dt: f64) -> Option<f64> {
    let mut t = t0;
    while t < t_end {
        let next = t + dt;
        if gap(next) <= 0.0 {
            let (mut lo, mut hi) = (t, next);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if gap(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(hi);
        }
        t = next;
    }
    None
}

#[test]
fn vibrating_plate_first_contact_matches_scan_and_bisection() {
    // A ball dropped onto a plate y = A sin(ωt + φ), under gravity g; the gap
    // h(t) = y0 + v0 t − ½ g t² − A sin(ωt + φ) − a has many roots, the first is wanted.
    let g = 9.81;
    let a = 0.05;
    let cases = [
        // (A, f, φ, y0, v0): plate rising to meet the ball on an up-stroke…
        (0.02, 20.0, 0.0, 0.2, 0.0),
        // …a ball thrown up from just above the plate…
        (0.01, 50.0, 1.0, 0.061, 1.0),
        // …and a fast, large vibration (Γ = Aω²/g ≈ 40).
        (0.05, 14.0, 2.5, 0.3, -0.5),
    ];
    for (k, &(amp, freq, phi, y0, v0)) in cases.iter().enumerate() {
        let plate = Plane::new(DVec2::ZERO, DVec2::Y)
            .unwrap()
            .moving(Motion::sinusoidal(DVec2::new(0.0, amp), freq, phi).unwrap());
        let f = flight(
            DVec2::new(0.0, y0),
            DVec2::new(0.1, v0),
            DVec2::new(0.0, -g),
            a,
        );
        let w = core::f64::consts::TAU * freq;
        let gap = |t: f64| y0 + v0 * t - 0.5 * g * t * t - amp * (w * t + phi).sin() - a;
        assert!(gap(0.0) > 0.0);
        let reference = scan_first_root(gap, 0.0, 2.0, 1e-6 / freq).expect("the ball lands");
        toi(
            &format!("vibrating plate case {k}"),
            plate.time_of_impact(&f, 2.0),
            reference,
        );
    }
}

#[test]
fn box_time_of_impact_is_the_earliest_face() {
    // Box [0, 10] × [0, 5], g = (0, −1). A disk of radius a at (2, 3) with velocity (3, 1)
    // hits the right face when 2 + 3t = 10 − a, the top when 3 + t − t²/2 = 5 − a (never:
    // the apex is at 3.5), the floor when 3 + t − t²/2 = a.
    let a = 0.25;
    let b = AxisBox::new(DVec2::ZERO, DVec2::new(10.0, 5.0)).unwrap();
    let g = DVec2::new(0.0, -1.0);
    let t_right = (8.0 - a) / 3.0;
    let t_floor = 1.0 + (1.0f64 + 2.0 * (3.0 - a)).sqrt();
    let f = flight(DVec2::new(2.0, 3.0), DVec2::new(3.0, 1.0), g, a);
    toi(
        "box, right face first",
        b.time_of_impact(&f, 100.0),
        t_right.min(t_floor),
    );
    // Slower along x, the floor comes first.
    let f = flight(DVec2::new(2.0, 3.0), DVec2::new(1.0, 1.0), g, a);
    let t_right = (8.0 - a) / 1.0;
    assert!(t_floor < t_right);
    toi("box, floor first", b.time_of_impact(&f, 100.0), t_floor);
    // Thrown up hard, the ceiling: 3 + 4t − t²/2 = 5 − a → t = 4 − √(16 − 2(2 − a)).
    let f = flight(DVec2::new(5.0, 3.0), DVec2::new(0.0, 4.0), g, a);
    toi(
        "box, ceiling",
        b.time_of_impact(&f, 100.0),
        4.0 - (16.0 - 2.0 * (2.0 - a)).sqrt(),
    );
    // 3D, no gravity: from the centre of [0, 4]×[0, 6]×[0, 8] with velocity (1, −2, 0.5):
    // faces at (4 − a − 2)/1, (3 − a)/2, (4 − a)/0.5; the y face first.
    let b3 = AxisBox::new(DVec3::ZERO, DVec3::new(4.0, 6.0, 8.0)).unwrap();
    let f = flight(
        DVec3::new(2.0, 3.0, 4.0),
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::ZERO,
        a,
    );
    toi(
        "box 3D",
        b3.time_of_impact(&f, 100.0),
        ((2.0 - a) / 1.0f64)
            .min((3.0 - a) / 2.0)
            .min((4.0 - a) / 0.5),
    );
}

#[test]
fn nothing_hit_before_the_horizon() {
    // Moving away from a floor without gravity: never.
    let floor = Plane::new(DVec3::ZERO, DVec3::Z).unwrap();
    let f = flight(
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 0.5),
        DVec3::ZERO,
        0.1,
    );
    assert_eq!(floor.time_of_impact(&f, 7.0), Impact::NoneBefore(7.0));
    // Moving parallel to it: never either.
    let f = flight(DVec3::new(0.0, 0.0, 1.0), DVec3::X, DVec3::ZERO, 0.1);
    assert_eq!(floor.time_of_impact(&f, 7.0), Impact::NoneBefore(7.0));
    // Falling, but the drop takes √(2·0.9/9.81) ≈ 0.43 > 0.3.
    let f = flight(
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::ZERO,
        DVec3::Z * -9.81,
        0.1,
    );
    assert_eq!(floor.time_of_impact(&f, 0.3), Impact::NoneBefore(0.3));
    // A box always catches a moving ball, but not before a short horizon.
    let b = AxisBox::new(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
    let f = flight(DVec2::splat(5.0), DVec2::X, DVec2::ZERO, 0.5);
    assert_eq!(b.time_of_impact(&f, 2.0), Impact::NoneBefore(2.0));
    // A cuboid missed sideways, and one hit only after the horizon.
    let cube = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::ONE),
        parry3d_f64::math::Pose::IDENTITY,
    );
    let f = flight(DVec3::new(-5.0, 3.0, 0.0), DVec3::X, DVec3::ZERO, 0.5);
    assert_eq!(cube.time_of_impact(&f, 100.0), Impact::NoneBefore(100.0));
    let f = flight(DVec3::new(-5.0, 0.0, 0.0), DVec3::X, DVec3::ZERO, 0.5);
    assert_eq!(cube.time_of_impact(&f, 3.0), Impact::NoneBefore(3.0));
    // Under gravity beside the cube (conservative advancement): falls past it.
    let f = flight(
        DVec3::new(3.0, 0.0, 2.0),
        DVec3::ZERO,
        DVec3::Z * -9.81,
        0.5,
    );
    assert!(cube.time_of_impact(&f, 2.0).time().is_none());
    // A ball resting on a vibrating plate's crest... with the plate moving away below it
    // and the ball going up faster, nothing within a short horizon.
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::sinusoidal(DVec2::new(0.0, 0.01), 10.0, 0.0).unwrap());
    let f = flight(DVec2::new(0.0, 0.5), DVec2::new(0.0, 1.0), DVec2::ZERO, 0.1);
    assert_eq!(plate.time_of_impact(&f, 1.0), Impact::NoneBefore(1.0));
}

#[test]
fn touching_and_separating_is_not_an_impact_now() {
    let a = 0.1;
    // Touching the floor and leaving it at v0, no gravity: never again.
    let floor = Plane::new(DVec2::ZERO, DVec2::Y).unwrap();
    let f = flight(DVec2::new(0.0, a), DVec2::new(0.3, 1.0), DVec2::ZERO, a);
    assert_eq!(floor.time_of_impact(&f, 5.0), Impact::NoneBefore(5.0));
    // With gravity it comes back after the flight time 2 v0 / g.
    let g = 9.81;
    let f = flight(
        DVec2::new(0.0, a),
        DVec2::new(0.3, 1.0),
        DVec2::new(0.0, -g),
        a,
    );
    toi("bounce returns", floor.time_of_impact(&f, 5.0), 2.0 / g);
    // Touching and approaching: now.
    let f = flight(DVec2::new(0.0, a), DVec2::new(0.3, -1.0), DVec2::ZERO, a);
    assert_eq!(floor.time_of_impact(&f, 5.0), Impact::At(0.0));
    // At rest on the floor under gravity: the gap would turn negative at once, so now.
    let f = flight(DVec2::new(0.0, a), DVec2::ZERO, DVec2::new(0.0, -g), a);
    assert_eq!(floor.time_of_impact(&f, 5.0), Impact::At(0.0));
    // Touching a parry cuboid's face and leaving it: no impact.
    let cube = ParryWall::<DVec3>::new(
        parry3d_f64::shape::Cuboid::new(DVec3::ONE),
        parry3d_f64::math::Pose::IDENTITY,
    );
    let f = flight(
        DVec3::new(1.5, 0.0, 0.0),
        DVec3::new(1.0, 0.2, 0.0),
        DVec3::ZERO,
        0.5,
    );
    assert!(
        cube.time_of_impact(&f, 5.0).time().is_none(),
        "{:?}",
        cube.time_of_impact(&f, 5.0)
    );
    // Touching it and pressing in: now.
    let f = flight(
        DVec3::new(1.5, 0.0, 0.0),
        DVec3::new(-1.0, 0.2, 0.0),
        DVec3::ZERO,
        0.5,
    );
    let t = cube.time_of_impact(&f, 5.0).time().expect("an impact now");
    assert!(t.abs() < 1e-9, "{t}");
    // Leaving the cuboid's top under gravity (conservative advancement): back after 2 v0/g.
    let f = flight(
        DVec3::new(0.0, 0.0, 1.5),
        DVec3::Z * 2.0,
        DVec3::Z * -g,
        0.5,
    );
    toi(
        "cuboid bounce returns",
        cube.time_of_impact(&f, 5.0),
        4.0 / g,
    );
    // Leaving a vibrating plate faster than it moves: not now; it falls back later.
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::sinusoidal(DVec2::new(0.0, 0.001), 5.0, 0.0).unwrap());
    let f = flight(
        DVec2::new(0.0, a),
        DVec2::new(0.0, 1.0),
        DVec2::new(0.0, -g),
        a,
    );
    let w = core::f64::consts::TAU * 5.0;
    let gap = |t: f64| t - 0.5 * g * t * t - 0.001 * (w * t).sin();
    let reference = scan_first_root(gap, 0.0, 5.0, 1e-7).expect("lands again");
    assert!(reference > 0.1);
    toi(
        "vibrating plate, leaving",
        plate.time_of_impact(&f, 5.0),
        reference,
    );
}
