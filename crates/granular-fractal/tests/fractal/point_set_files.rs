//! Point sets read from CSV and XYZ files: every value comes back as written, headers are
//! detected, growth order is read from the parent column, and bad lines are named.

use granular_core::PointSet;
use granular_core::glam::{DVec2, DVec3};
use granular_fractal::read::{ReadError, read_csv, read_points_file, read_xyz};

/// A few points with awkward decimals, written with Rust's shortest round-trip format.
const POINTS: [[f64; 3]; 4] = [
    [0.1, -2.5e-7, 3.0],
    [1.0 / 3.0, 7.25, -0.0],
    [1e300, -4.0, 2.0 / 7.0],
    [-5.5, 0.0, 1e-310],
];

fn bits(p: &[[f64; 3]]) -> Vec<u64> {
    p.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn csv_with_and_without_header_gives_the_written_points() {
    let rows: String = POINTS
        .iter()
        .map(|[x, y, z]| format!("{x:?},{y:?},{z:?}\n"))
        .collect();
    let plain = read_csv(&rows, 3).unwrap();
    assert_eq!(bits(plain.points()), bits(&POINTS));
    assert!(plain.radii().is_none() && !plain.growth_order());
    // A header may reorder the axes and add columns; `radius` is picked up.
    let mut text = String::from("radius,z,label,y,x\n");
    for (k, [x, y, z]) in POINTS.iter().enumerate() {
        text.push_str(&format!("{}, {z:?},a,{y:?},{x:?}\n\n", 0.5 + k as f64));
    }
    let t = read_csv(&text, 3).unwrap();
    assert_eq!(bits(t.points()), bits(&POINTS));
    assert_eq!(t.radii(), Some(&[0.5, 1.5, 2.5, 3.5][..]));
    // In 2D, z is dropped.
    let t2 = read_csv(&rows, 2).unwrap();
    let flat: Vec<[f64; 3]> = POINTS.iter().map(|&[x, y, _]| [x, y, 0.0]).collect();
    assert_eq!(bits(t2.points()), bits(&flat));
    assert_eq!(t2.cloud::<DVec2>().unwrap().len(), 4);
}

#[test]
fn the_parent_column_tells_growth_order() {
    let grown = read_csv("x,y,parent\n0,0,-1\n1,0,0\n2,0,1\n", 2).unwrap();
    assert!(grown.growth_order());
    let shuffled = read_csv("x,y,parent\n0,0,-1\n1,0,2\n2,0,0\n", 2).unwrap();
    assert!(!shuffled.growth_order());
}

#[test]
fn xyz_plain_and_extended_give_the_written_points() {
    let mut plain = format!("{}\ncomment\n", POINTS.len());
    for [x, y, z] in POINTS {
        plain.push_str(&format!("C {x:?} {y:?} {z:?}\n"));
    }
    assert_eq!(bits(read_xyz(&plain, 3).unwrap().points()), bits(&POINTS));
    let mut ext = format!(
        "{}\nTime=1 Properties=species:S:1:velo:R:3:pos:R:3:radius:R:1\n",
        POINTS.len()
    );
    for [x, y, z] in POINTS {
        ext.push_str(&format!("X 9 9 9 {x:?} {y:?} {z:?} 0.25\n"));
    }
    let t = read_xyz(&ext, 3).unwrap();
    assert_eq!(bits(t.points()), bits(&POINTS));
    assert_eq!(t.radii(), Some(&[0.25; 4][..]));
    assert_eq!(t.cloud::<DVec3>().unwrap().len(), 4);
}

#[test]
fn bad_files_name_the_line_and_the_value() {
    let err = read_csv("x,y\n1,2\n3,oops\n", 2).unwrap_err().to_string();
    assert!(err.contains("line 3") && err.contains("oops"), "{err}");
    let err = read_xyz("3\nc\nH 0 0 0\n", 3).unwrap_err().to_string();
    assert!(err.contains("3 points declared, 1 found"), "{err}");
    assert!(matches!(read_csv("1,2\n", 4), Err(ReadError::Dimension(4))));
    let negative = read_csv("x,y,radius\n0,0,-1\n", 2).unwrap();
    assert!(matches!(
        negative.cloud::<DVec2>(),
        Err(ReadError::Radii(_))
    ));
    let missing = std::path::Path::new("/nonexistent/points.csv");
    assert!(matches!(
        read_points_file(missing, 2),
        Err(ReadError::Io { .. })
    ));
}
