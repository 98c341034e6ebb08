//! Output parses back: CSV and legacy VTK through small readers written here, LAMMPS data
//! files through `LammpsData::write` → `read_lammps_data`, a LAMMPS `write_data`-style file
//! with the LAMMPS mass rule, and malformed files with the right line number.

use glam::{DVec2, DVec3};
use granular_core::{Spin, Spinless, Spinning, Vector, rng};
use granular_scene::io::{self, LammpsAtom, LammpsData};
use granular_scene::{Mass, ParticleInit, Particles, SceneError, generate};

/// Relative agreement asked of every number read back (the writers print shortest
/// round-trip decimals, so the expected error is zero).
const REL: f64 = 1e-15;

fn close(a: f64, b: f64) -> bool {
    // Bit equality also covers the immovable particles' infinite mass.
    a.to_bits() == b.to_bits() || (a - b).abs() <= REL * a.abs().max(b.abs())
}

fn random_particles<V: Vector, S: Spin>(n: usize, seed: u64) -> Particles<V, S> {
    let mut r = rng::stream(seed, 0);
    let mut p = Particles::<V, S>::new();
    for k in 0..n {
        let mut init = ParticleInit::new(V::gaussian(&mut r) * 10.0, 0.1 + 0.01 * k as f64)
            .velocity(V::gaussian(&mut r));
        if k == 3 {
            init = init.mass(Mass::Infinite);
        }
        p.push(init, 2.5).unwrap();
    }
    p
}

/// CSV reader: header names and rows of numbers.
fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap_or_else(|e| panic!("{c:?}: {e}")))
                .collect()
        })
        .collect();
    (header, rows)
}

fn csv_round_trip<V: Vector, S: Spin>(p: &Particles<V, S>, header: &[&str]) {
    let mut buf = Vec::new();
    io::write_csv(p, &mut buf).unwrap();
    let (h, rows) = read_csv(core::str::from_utf8(&buf).unwrap());
    assert_eq!(h, header);
    assert_eq!(rows.len(), p.len());
    let d = V::DIM;
    let mut worst: f64 = 0.0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        let mut want: Vec<f64> = Vec::new();
        want.extend((0..d).map(|a| p.positions()[i].get(a)));
        want.extend((0..d).map(|a| p.velocities()[i].get(a)));
        want.push(p.radii()[i]);
        want.push(p.mass(i));
        if S::ROTATES {
            let w = granular_core::Angular::components(p.omega(i));
            want.extend(if d == 2 { &w[2..] } else { &w[..] });
        }
        for (got, want) in row.iter().zip(&want) {
            assert!(close(*got, *want), "particle {i}: {got} vs {want}");
            if want.is_finite() && *want != 0.0 {
                worst = worst.max((got - want).abs() / want.abs());
            }
        }
    }
    eprintln!(
        "CSV {}D {}: largest relative error {worst:.1e}",
        d,
        if S::ROTATES { "spinning" } else { "spinless" }
    );
}

fn spinning_3d(n: usize) -> Particles<DVec3, Spinning> {
    let mut r = rng::stream(21, 0);
    let mut p = Particles::<DVec3, Spinning>::new();
    for k in 0..n {
        let init = ParticleInit::new(DVec3::gaussian(&mut r) * 3.0, 0.2 + 0.001 * k as f64)
            .velocity(DVec3::gaussian(&mut r))
            .omega(DVec3::gaussian(&mut r) * 7.0)
            .mass(Mass::Given(1.0 + k as f64 / 3.0));
        p.push(init, 1.0).unwrap();
    }
    p
}

fn spinning_2d(n: usize) -> Particles<DVec2, Spinning> {
    let mut r = rng::stream(22, 0);
    let mut p = Particles::<DVec2, Spinning>::new();
    for k in 0..n {
        let init = ParticleInit::new(DVec2::gaussian(&mut r) * 3.0, 0.3)
            .velocity(DVec2::gaussian(&mut r))
            .omega(1.0 / (1.0 + k as f64));
        p.push(init, 1.0).unwrap();
    }
    p
}

#[test]
fn csv_parses_back() {
    let p2: Particles<DVec2, Spinless> = random_particles(50, 1);
    // Particle 3 is immovable: its mass is written as inf and parses back as ∞.
    assert!(p2.mass(3).is_infinite());
    csv_round_trip(&p2, &["x", "y", "vx", "vy", "radius", "mass"]);
    csv_round_trip(
        &spinning_3d(50),
        &[
            "x", "y", "z", "vx", "vy", "vz", "radius", "mass", "wx", "wy", "wz",
        ],
    );
    csv_round_trip(
        &spinning_2d(20),
        &["x", "y", "vx", "vy", "radius", "mass", "wz"],
    );
}

/// What a legacy VTK polydata file holds, read back.
#[derive(Debug, Default)]
struct Vtk {
    points: Vec<[f64; 3]>,
    vertices: Vec<usize>,
    radius: Vec<f64>,
    velocity: Vec<[f64; 3]>,
    angular_velocity: Vec<[f64; 3]>,
}

/// A small legacy-VTK reader: the header, then POINTS, VERTICES and POINT_DATA arrays.
fn read_vtk(text: &str) -> Vtk {
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("# vtk DataFile Version"));
    let _title = lines.next().unwrap();
    assert_eq!(lines.next().unwrap(), "ASCII");
    assert_eq!(lines.next().unwrap(), "DATASET POLYDATA");
    let mut out = Vtk::default();
    let mut n_data = 0;
    let triple = |l: &str| -> [f64; 3] {
        let v: Vec<f64> = l.split_whitespace().map(|c| c.parse().unwrap()).collect();
        assert_eq!(v.len(), 3, "{l}");
        [v[0], v[1], v[2]]
    };
    while let Some(line) = lines.next() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["POINTS", n, "double"] => {
                let n: usize = n.parse().unwrap();
                out.points = (0..n).map(|_| triple(lines.next().unwrap())).collect();
            }
            ["VERTICES", n, size] => {
                let (n, size): (usize, usize) = (n.parse().unwrap(), size.parse().unwrap());
                assert_eq!(size, 2 * n, "each vertex cell is `1 index`");
                for _ in 0..n {
                    let c: Vec<usize> = lines
                        .next()
                        .unwrap()
                        .split_whitespace()
                        .map(|c| c.parse().unwrap())
                        .collect();
                    assert_eq!(c[0], 1);
                    out.vertices.push(c[1]);
                }
            }
            ["POINT_DATA", n] => n_data = n.parse().unwrap(),
            ["SCALARS", "radius", "double", "1"] => {
                assert_eq!(lines.next().unwrap(), "LOOKUP_TABLE default");
                out.radius = (0..n_data)
                    .map(|_| lines.next().unwrap().trim().parse().unwrap())
                    .collect();
            }
            ["VECTORS", "velocity", "double"] => {
                out.velocity = (0..n_data).map(|_| triple(lines.next().unwrap())).collect();
            }
            ["VECTORS", "angular_velocity", "double"] => {
                out.angular_velocity = (0..n_data).map(|_| triple(lines.next().unwrap())).collect();
            }
            other => panic!("unexpected VTK line {other:?}"),
        }
    }
    out
}

fn vtk_round_trip<V: Vector, S: Spin>(p: &Particles<V, S>) {
    let mut buf = Vec::new();
    io::write_vtk(p, 1.5, &mut buf).unwrap();
    let vtk = read_vtk(core::str::from_utf8(&buf).unwrap());
    let n = p.len();
    assert_eq!(vtk.points.len(), n);
    assert_eq!(vtk.vertices, (0..n).collect::<Vec<_>>());
    assert_eq!(vtk.radius.len(), n);
    assert_eq!(vtk.velocity.len(), n);
    assert_eq!(vtk.angular_velocity.len(), if S::ROTATES { n } else { 0 });
    let pad = |v: V| -> [f64; 3] { [v.get(0), v.get(1), if V::DIM == 3 { v.get(2) } else { 0.0 }] };
    for i in 0..n {
        let (x, v) = (pad(p.positions()[i]), pad(p.velocities()[i]));
        for a in 0..3 {
            assert!(
                close(vtk.points[i][a], x[a]) && close(vtk.velocity[i][a], v[a]),
                "particle {i}"
            );
        }
        assert!(close(vtk.radius[i], p.radii()[i]));
        if S::ROTATES {
            let w = granular_core::Angular::components(p.omega(i));
            for (got, want) in vtk.angular_velocity[i].iter().zip(w) {
                assert!(close(*got, want), "particle {i}");
            }
        }
    }
    eprintln!(
        "VTK {}D {}: {n} particles read back exactly",
        V::DIM,
        if S::ROTATES { "spinning" } else { "spinless" }
    );
}

#[test]
fn vtk_parses_back() {
    vtk_round_trip(&random_particles::<DVec3, Spinless>(40, 2));
    vtk_round_trip(&random_particles::<DVec2, Spinless>(40, 3));
    vtk_round_trip(&spinning_3d(30));
    // 2D spin is about z: written as (0, 0, ω).
    let p = spinning_2d(10);
    vtk_round_trip(&p);
    vtk_round_trip(&Particles::<DVec3>::new());
}

#[test]
fn files_are_written_and_missing_directories_reported() {
    let dir = std::env::temp_dir().join(format!("granular-scene-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = spinning_3d(5);
    let csv = dir.join("p.csv");
    let vtk = dir.join("p.vtk");
    io::write_csv_file(&p, &csv).unwrap();
    io::write_vtk_file(&p, 0.0, &vtk).unwrap();
    let (h, rows) = read_csv(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!((h.len(), rows.len()), (11, 5));
    assert_eq!(
        read_vtk(&std::fs::read_to_string(&vtk).unwrap())
            .points
            .len(),
        5
    );
    let nowhere = dir.join("no/such/dir/p.csv");
    let e = io::write_csv_file(&p, &nowhere).unwrap_err();
    assert!(
        matches!(e, SceneError::Io { ref path, .. } if path.contains("no/such/dir")),
        "{e:?}"
    );
    let e = io::read_lammps_data_file(&dir.join("missing.data")).unwrap_err();
    assert!(matches!(e, SceneError::Io { .. }), "{e:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn lammps_data_round_trips() {
    let mut r = rng::stream(31, 0);
    let inits = generate::random_packing(DVec3::ZERO, DVec3::new(8.0, 6.0, 5.0), 0.25, 0.2, &mut r)
        .unwrap();
    let atoms: Vec<LammpsAtom> = inits
        .iter()
        .enumerate()
        .map(|(k, p)| LammpsAtom {
            id: 1000 + k as u64,
            kind: 1 + (k % 3) as u32,
            diameter: 2.0 * p.radius,
            density: 2500.0 + k as f64 / 7.0,
            position: p.position,
            image: [(k % 3) as i32 - 1, 0, -((k % 2) as i32)],
            velocity: DVec3::gaussian(&mut r),
            omega: DVec3::gaussian(&mut r) * 10.0,
        })
        .collect();
    let data = LammpsData {
        lo: DVec3::ZERO,
        hi: DVec3::new(8.0, 6.0, 5.0),
        atoms,
    };
    let mut buf = Vec::new();
    data.write(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let back = io::read_lammps_data(&text, "<memory>").unwrap();
    // Shortest round-trip decimals: everything comes back bit for bit.
    assert_eq!(back, data);
    assert!(text.contains(&format!("{} atoms", data.atoms.len())) && text.contains("3 atom types"));
    eprintln!("LAMMPS data: {} atoms round-trip exactly", back.atoms.len());
}

/// A file in the style of LAMMPS `write_data` for `atom_style sphere` (title line, counts,
/// bounds, `Atoms # sphere` with 10 columns, `Velocities`), plus a `Masses`-free layout.
const WRITE_DATA_STYLE: &str = "\
LAMMPS data file via write_data, version 2 Aug 2023, timestep = 20000, units = si

4 atoms
1 atom types

-0.05 0.05 xlo xhi
-0.02 0.02 ylo yhi
0 0.2 zlo zhi

Atoms # sphere

1 1 0.004 2500 0.001 -0.002 0.0102 0 0 0
2 1 0.0035 2500 -0.01 0.005 0.0153 1 0 0
3 1 0.003 1200 0.02 0.01 0.0301 0 -1 0
4 1 0.004 2500 0.03 -0.015 0.045 0 0 0

Velocities

1 0.1 0 -0.2 0 5 0
2 0 0 0 0 0 0
3 -0.05 0.01 0 1 0 0
4 0 0 -1 0 0 -3
";

#[test]
fn lammps_write_data_file_gives_lammps_masses() {
    let data = io::read_lammps_data(WRITE_DATA_STYLE, "chute.data").unwrap();
    assert_eq!(data.atoms.len(), 4);
    assert!((data.lo - DVec3::new(-0.05, -0.02, 0.0)).length() < 1e-18);
    assert!((data.hi - DVec3::new(0.05, 0.02, 0.2)).length() < 1e-18);
    assert_eq!(data.atoms[1].image, [1, 0, 0]);
    assert!((data.atoms[2].velocity - DVec3::new(-0.05, 0.01, 0.0)).length() < 1e-18);
    assert!((data.atoms[3].omega - DVec3::new(0.0, 0.0, -3.0)).length() < 1e-18);
    let inits = data.particle_inits();
    // LAMMPS: m = ρ π d³ / 6 for a finite diameter; radius d/2.
    let mut worst: f64 = 0.0;
    for (init, (d, rho)) in inits.iter().zip([
        (0.004, 2500.0),
        (0.0035, 2500.0),
        (0.003, 1200.0),
        (0.004, 2500.0),
    ]) {
        let m = rho * core::f64::consts::PI * d * d * d / 6.0;
        let Mass::Given(got) = init.mass else {
            panic!("{:?}", init.mass)
        };
        worst = worst.max((got - m).abs() / m);
        assert!((init.radius - 0.5 * d).abs() < 1e-18);
    }
    eprintln!("LAMMPS masses ρπd³/6: largest relative error {worst:.1e}");
    assert!(worst < 1e-15);
    // They make a valid scene.
    let scene = granular_scene::Scene::<DVec3, Spinning>::builder()
        .particles(inits)
        .reject_overlaps(0.0)
        .build()
        .unwrap();
    assert!((scene.particles().omega(0) - DVec3::new(0.0, 5.0, 0.0)).length() < 1e-15);
}

fn parse_error_line(text: &str) -> (usize, String) {
    match io::read_lammps_data(text, "bad.data") {
        Err(SceneError::Parse { path, line, what }) => {
            assert_eq!(path, "bad.data");
            (line, what)
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn malformed_lammps_lines_are_located() {
    let lines: Vec<&str> = WRITE_DATA_STYLE.lines().collect();
    let with = |line: usize, replacement: &str| {
        let mut l = lines.clone();
        l[line - 1] = replacement;
        l.join("\n")
    };
    // Line 13 is atom 2: a missing column, a non-number, a non-integer id.
    assert_eq!(lines[12], "2 1 0.0035 2500 -0.01 0.005 0.0153 1 0 0");
    let (line, what) = parse_error_line(&with(13, "2 1 0.0035 2500 -0.01 0.005 0.0153 1 0"));
    assert_eq!(line, 13, "{what}");
    assert!(what.contains("found 9"), "{what}");
    let (line, what) = parse_error_line(&with(13, "2 1 0.0035 2500 -0.01 abc 0.0153 1 0 0"));
    assert_eq!(line, 13, "{what}");
    assert!(what.contains("column 6"), "{what}");
    let (line, _) = parse_error_line(&with(13, "2.5 1 0.0035 2500 -0.01 0.005 0.0153 1 0 0"));
    assert_eq!(line, 13);
    // Line 20 is the velocity of atom 2; atom 9 does not exist.
    assert_eq!(lines[19], "2 0 0 0 0 0 0");
    let (line, what) = parse_error_line(&with(20, "9 0 0 0 0 0 0"));
    assert_eq!(line, 20, "{what}");
    // A bounds line with an unknown axis (line 6).
    let (line, _) = parse_error_line(&with(6, "-0.05 0.05 wlo whi"));
    assert_eq!(line, 6);
    // Another atom style (line 10).
    let (line, what) = parse_error_line(&with(10, "Atoms # atomic"));
    assert_eq!(line, 10);
    assert!(what.contains("atomic"), "{what}");
    // File-level problems are reported at line 0: declared count, missing bounds.
    let (line, what) = parse_error_line(&with(3, "5 atoms"));
    assert_eq!(line, 0);
    assert!(what.contains('5') && what.contains('4'), "{what}");
    let (line, _) = parse_error_line(&with(8, ""));
    assert_eq!(line, 0);
}
