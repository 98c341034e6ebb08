//! The LAMMPS dump, extended XYZ and LAMMPS data (from particles, 2D and 3D) writers,
//! checked by parsers written here from the formats' descriptions (and the dump also by the
//! library's own reader): every number comes back exactly, as the writers print shortest
//! round-trip decimals.

use glam::{DVec2, DVec3};
use granular_core::{Angular, Spin, Spinning, Vector, rng};
use granular_scene::io::{self, FrameBox, LammpsData};
use granular_scene::{Mass, ParticleInit, Particles};

/// Spinning particles with random positions, velocities, spins, radii and materials.
fn particles<V: Vector>(n: usize, seed: u64) -> Particles<V, Spinning> {
    let mut r = rng::stream(seed, 0);
    let mut p = Particles::<V, Spinning>::new();
    for k in 0..n {
        let omega = V::gaussian(&mut r).cross(V::gaussian(&mut r));
        let init = ParticleInit::new(V::gaussian(&mut r) * 10.0, 0.1 + 0.013 * k as f64)
            .velocity(V::gaussian(&mut r))
            .omega(omega)
            .material((k % 3) as u16);
        p.push(init, 2.5).unwrap();
    }
    p
}

fn frame<V: Vector>() -> FrameBox<V> {
    FrameBox {
        lo: V::splat(-20.0),
        hi: V::splat(30.0),
        periodic: [true, false, false],
    }
}

/// The bit patterns of `x`: exact comparison, NaN and infinities included.
fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|w| w.parse().unwrap_or_else(|e| panic!("{w:?}: {e}")))
        .collect()
}

/// Position, velocity and angular velocity of particle `i` as 3D arrays.
fn state<V: Vector, S: Spin>(p: &Particles<V, S>, i: usize) -> [[f64; 3]; 3] {
    [
        p.positions()[i].to_array3(),
        p.velocities()[i].to_array3(),
        p.omega(i).components(),
    ]
}

fn extxyz_round_trip<V: Vector>() {
    let p = particles::<V>(17, 3);
    let mut buf = Vec::new();
    io::write_extxyz(&p, 1.25, &frame::<V>(), &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "17");
    let comment = lines.next().unwrap();
    let z = if V::DIM == 2 { "1.0" } else { "50.0" };
    assert!(
        comment.contains(&format!("Lattice=\"50.0 0 0 0 50.0 0 0 0 {z}\"")),
        "{comment}"
    );
    assert!(comment.contains("pbc=\"T F F\""), "{comment}");
    assert!(comment.contains("Time=1.25"), "{comment}");
    assert!(
        comment
            .contains("Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:omega:R:3:material:I:1"),
        "{comment}"
    );
    for (i, line) in lines.enumerate() {
        let (species, rest) = line.split_once(' ').unwrap();
        assert_eq!(species, "X");
        let v = numbers(rest);
        let [x, u, w] = state(&p, i);
        assert_eq!(bits(&v[0..3]), bits(&x));
        assert_eq!(bits(&v[3..6]), bits(&u));
        assert_eq!(v[6].to_bits(), p.radii()[i].to_bits());
        assert_eq!(bits(&v[7..10]), bits(&w));
        assert_eq!(v[10].to_bits(), f64::from(p.materials()[i]).to_bits());
    }
}

#[test]
fn extended_xyz_holds_every_field_exactly_in_2d_and_3d() {
    extxyz_round_trip::<DVec2>();
    extxyz_round_trip::<DVec3>();
}

fn dump_round_trip<V: Vector>() {
    let mut p = particles::<V>(11, 5);
    p.push(
        ParticleInit::new(V::splat(25.0), 0.5).mass(Mass::Infinite),
        1.0,
    )
    .unwrap();
    let mut buf = Vec::new();
    io::write_lammps_dump(&p, 7, 0.5, &frame::<V>(), &mut buf).unwrap();
    io::write_lammps_dump(&p, 9, 0.75, &frame::<V>(), &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    // The format as `read_dump` expects it, read here line by line.
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[..6],
        [
            "ITEM: TIMESTEP",
            "7",
            "ITEM: TIME",
            "0.5",
            "ITEM: NUMBER OF ATOMS",
            "12"
        ]
    );
    assert_eq!(lines[6], "ITEM: BOX BOUNDS pp fm fm");
    assert_eq!(
        lines[10],
        "ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz"
    );
    for i in 0..p.len() {
        let v = numbers(lines[11 + i]);
        assert_eq!(
            bits(&v[..2]),
            bits(&[(i + 1) as f64, f64::from(p.materials()[i]) + 1.0])
        );
        assert_eq!(v[3].to_bits(), p.mass(i).to_bits());
        let [x, u, w] = state(&p, i);
        assert_eq!(bits(&v[4..7]), bits(&x));
        assert_eq!(bits(&v[7..10]), bits(&u));
        assert_eq!(bits(&v[10..13]), bits(&w));
    }
    // The library's reader gives back the particles of both frames.
    let frames = io::read_lammps_dump(&text, "test.dump").unwrap();
    assert_eq!(frames.len(), 2);
    assert_eq!(
        (frames[1].step, frames[1].time.to_bits()),
        (9, 0.75f64.to_bits())
    );
    assert_eq!(frames[0].periodic, [true, false, false]);
    let inits = frames[0].particle_inits::<V>().unwrap();
    let mut back = Particles::<V, Spinning>::new();
    for init in inits {
        back.push(init, 1.0).unwrap();
    }
    for i in 0..p.len() {
        assert_eq!(
            bits(state(&back, i).as_flattened()),
            bits(state(&p, i).as_flattened()),
            "particle {i}"
        );
        // Particles hold 1/m: m → 1/m → 1/(1/m) may move the last bit or two.
        let (m, m0) = (back.mass(i), p.mass(i));
        assert!(
            m.to_bits() == m0.to_bits() || (m / m0 - 1.0).abs() <= 4.0 * f64::EPSILON,
            "{i}: {m} {m0}"
        );
        assert_eq!(back.materials()[i], p.materials()[i]);
        assert_eq!(back.radii()[i].to_bits(), p.radii()[i].to_bits());
    }
}

#[test]
fn lammps_dump_round_trips_in_2d_and_3d() {
    dump_round_trip::<DVec2>();
    dump_round_trip::<DVec3>();
}

#[test]
fn a_malformed_dump_names_its_line() {
    let text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n\
                0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0.5 0.5 oops 0.1\n";
    let err = io::read_lammps_dump(text, "bad.dump")
        .unwrap_err()
        .to_string();
    assert!(err.contains("bad.dump, line 10"), "{err}");
    assert!(err.contains("oops"), "{err}");
}

fn data_from_particles<V: Vector>() {
    let p = particles::<V>(9, 11);
    let data = LammpsData::from_particles(&p, &frame::<V>()).unwrap();
    let mut buf = Vec::new();
    data.write(&mut buf).unwrap();
    let back = io::read_lammps_data(core::str::from_utf8(&buf).unwrap(), "t.data").unwrap();
    assert_eq!(back, data);
    for (i, a) in back.atoms.iter().enumerate() {
        let r = p.radii()[i];
        // LAMMPS's mass rule: density × π d³/6 in 3D, density × π r² (a disk) in 2D.
        let mass = if V::DIM == 2 {
            a.density * std::f64::consts::PI * r * r
        } else {
            a.density * std::f64::consts::PI * a.diameter.powi(3) / 6.0
        };
        assert!(
            (mass / p.mass(i) - 1.0).abs() < 1e-15,
            "{i}: {mass} {}",
            p.mass(i)
        );
        assert_eq!(a.diameter.to_bits(), (2.0 * r).to_bits());
        assert_eq!(a.kind, u32::from(p.materials()[i]) + 1);
        let [x, u, w] = state(&p, i);
        let read = [
            a.position.to_array(),
            a.velocity.to_array(),
            a.omega.to_array(),
        ];
        assert_eq!(bits(read.as_flattened()), bits([x, u, w].as_flattened()));
    }
    let z: [f64; 2] = if V::DIM == 2 {
        [-0.5, 0.5]
    } else {
        [-20.0, 30.0]
    };
    assert_eq!(bits(&[back.lo.z, back.hi.z]), bits(&z));
}

#[test]
fn lammps_data_is_written_from_particles_in_2d_and_3d() {
    data_from_particles::<DVec2>();
    data_from_particles::<DVec3>();
}

#[test]
fn an_immovable_particle_has_no_lammps_data() {
    let mut p = particles::<DVec3>(2, 1);
    p.push(
        ParticleInit::new(DVec3::splat(5.0), 0.5).mass(Mass::Infinite),
        1.0,
    )
    .unwrap();
    let err = LammpsData::from_particles(&p, &frame::<DVec3>()).unwrap_err();
    assert!(err.to_string().contains("particle 2"), "{err}");
}

/// The appended block at `offset` (after its UInt64 byte count) of a raw-appended VTU.
fn vtu_block(bytes: &[u8], offset: usize) -> &[u8] {
    let start = bytes.windows(2).position(|w| w == b"\n_").unwrap() + 2 + offset;
    let len = u64::from_le_bytes(bytes[start..start + 8].try_into().unwrap()) as usize;
    &bytes[start + 8..start + 8 + len]
}

/// The `offset` attribute of the DataArray called `name`.
fn vtu_offset(xml: &str, name: &str) -> usize {
    let at = xml
        .find(&format!("Name=\"{name}\""))
        .unwrap_or_else(|| panic!("no {name}"));
    let rest = &xml[at..];
    let o = rest.find("offset=\"").unwrap() + 8;
    rest[o..o + rest[o..].find('"').unwrap()].parse().unwrap()
}

fn f64s(block: &[u8]) -> Vec<f64> {
    block
        .chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn vtu_round_trip<V: Vector>() {
    let p = particles::<V>(13, 17);
    let mut bytes = Vec::new();
    io::write_vtu(&p, 2.5, &mut bytes).unwrap();
    let split = bytes.windows(2).position(|w| w == b"\n_").unwrap();
    let xml = core::str::from_utf8(&bytes[..split]).unwrap();
    assert!(xml.contains("header_type=\"UInt64\""), "{xml}");
    assert!(
        xml.contains("NumberOfPoints=\"13\" NumberOfCells=\"13\""),
        "{xml}"
    );
    let field = |name: &str| f64s(vtu_block(&bytes, vtu_offset(xml, name)));
    let expect = |f: &dyn Fn(usize) -> [f64; 3]| (0..p.len()).flat_map(f).collect::<Vec<_>>();
    assert_eq!(
        bits(&field("position")),
        bits(&expect(&|i| state(&p, i)[0]))
    );
    assert_eq!(
        bits(&field("velocity")),
        bits(&expect(&|i| state(&p, i)[1]))
    );
    assert_eq!(bits(&field("omega")), bits(&expect(&|i| state(&p, i)[2])));
    assert_eq!(bits(&field("radius")), bits(p.radii()));
    let material: Vec<u16> = vtu_block(&bytes, vtu_offset(xml, "material"))
        .chunks(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]))
        .collect();
    assert_eq!(material, p.materials());
    let offsets: Vec<i64> = vtu_block(&bytes, vtu_offset(xml, "offsets"))
        .chunks(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(offsets, (1..=13).collect::<Vec<i64>>());
    assert_eq!(vtu_block(&bytes, vtu_offset(xml, "types")), [1u8; 13]);
}

#[test]
fn vtu_appended_blocks_hold_every_field_exactly_in_2d_and_3d() {
    vtu_round_trip::<DVec2>();
    vtu_round_trip::<DVec3>();
}

#[test]
fn a_vtu_series_lists_its_frames_in_the_pvd() {
    let dir = std::env::temp_dir().join(format!("granular_vtu_series_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = particles::<DVec3>(3, 2);
    let mut series = io::VtuSeries::new(&dir, "bed");
    for k in 0..3 {
        let path = series.write(&p, 0.5 * f64::from(k)).unwrap();
        assert!(
            path.ends_with(format!("bed_{k:04}.vtu")),
            "{}",
            path.display()
        );
    }
    let pvd = std::fs::read_to_string(dir.join("bed.pvd")).unwrap();
    for (k, t) in ["0.0", "0.5", "1.0"].iter().enumerate() {
        let entry = format!("<DataSet timestep=\"{t}\" part=\"0\" file=\"bed_{k:04}.vtu\"/>");
        assert!(pvd.contains(&entry), "{pvd}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
