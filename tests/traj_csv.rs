//! Trajectory files: native CSV round trip (bit-exact), the paper's three
//! formats (when ../shared exists), and one error per bad-file class naming
//! the file, line and column.
#![cfg(feature = "sim")]

use std::path::{Path, PathBuf};

use lolnmpc::traj::{
    read_native_csv, read_trajectory, write_native_csv, Sample, TrajError, TrajFormat, Trajectory,
};
use nalgebra::{Vector3, Vector4};

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc-traj-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A trajectory with every optional field and awkward values (tiny, the
/// largest of the physical ranges, negative zero, many digits).
fn full_trajectory() -> Trajectory {
    let samples = (0..50)
        .map(|k| {
            let t = k as f64 * 0.1 + 1e-17 * k as f64;
            let x = (k as f64 * 0.7).sin() / 3.0;
            let mut s = Sample::kinematic(
                t,
                Vector3::new(x, -0.0, 1e-300 * x),
                Vector3::new(299.999_999_999_999_97 * x, 2.0 / 3.0, -x),
                Vector3::new(x.exp(), x.ln_1p(), 0.1),
            );
            s.jerk = Some(Vector3::new(x * 7.0, -1.0 / 7.0, 5e-324));
            s.snap = Some(Vector3::new(-x, x * x, 1.0 / 9.0));
            s.q = Some(Vector4::new(0.5, -0.5, 0.5, x).normalize());
            s.w = Some(Vector3::new(x.cos(), x.sin(), x.tan()));
            s.f = Some(Vector4::new(1.0 / 3.0, 2.0 / 3.0, x, std::f64::consts::PI));
            s.heading = x * 3.0;
            s.heading_rate = -x / 11.0;
            s
        })
        .collect();
    Trajectory::new(samples, true).unwrap()
}

#[test]
fn native_csv_round_trips_bit_exactly() {
    let traj = full_trajectory();
    let path = temp_file("roundtrip.csv", "");
    write_native_csv(&traj, &path).unwrap();
    let back = read_native_csv(&path).unwrap();
    assert_eq!(back.fields(), traj.fields());
    for (a, b) in traj.samples().iter().zip(back.samples()) {
        let bits = |s: &Sample| {
            let mut v = vec![s.t, s.heading, s.heading_rate];
            for x in [
                s.p,
                s.v,
                s.a,
                s.jerk.unwrap(),
                s.snap.unwrap(),
                s.w.unwrap(),
            ] {
                v.extend(x.iter());
            }
            v.extend(s.q.unwrap().iter().chain(s.f.unwrap().iter()));
            v.into_iter().map(f64::to_bits).collect::<Vec<_>>()
        };
        assert_eq!(bits(a), bits(b));
    }
    let (auto, format) = read_trajectory(&path).unwrap();
    assert_eq!(format, TrajFormat::Native);
    assert_eq!(auto, back);
}

/// Asserts that reading `text` fails at `line`, `column` of the file, and
/// that the message names the file.
fn assert_error_at(name: &str, text: &str, line: usize, column: usize) {
    let path = temp_file(name, text);
    let err = read_trajectory(&path).expect_err(name);
    let at = err
        .location()
        .unwrap_or_else(|| panic!("{name}: no location in {err}"));
    assert_eq!(
        (at.file.as_path(), at.line, at.column),
        (path.as_path(), line, column),
        "{name}: {err}"
    );
    assert!(
        err.to_string().contains(&path.display().to_string())
            && err.to_string().contains(&format!(":{line}:{column}:")),
        "{err}"
    );
}

const HEADER: &str = "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_z";

#[test]
fn bad_files_name_file_line_and_column() {
    // Missing required column (whole header line).
    assert_error_at(
        "missing.csv",
        "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y\n0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0\n",
        1,
        0,
    );
    // Incomplete optional group.
    assert_error_at(
        "group.csv",
        &format!("{HEADER},q_w,q_x\n0,0,0,0,0,0,0,0,0,0,1,0\n"),
        1,
        0,
    );
    // Unknown column.
    assert_error_at(
        "unknown.csv",
        &format!("{HEADER},speed\n0,0,0,0,0,0,0,0,0,0,1\n"),
        1,
        11,
    );
    // Repeated and decreasing time (column of t).
    assert_error_at(
        "repeat.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0,0,0\n"),
        4,
        1,
    );
    assert_error_at(
        "decrease.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0,0,0\n0.25,0,0,0,0,0,0,0,0,0\n"),
        4,
        1,
    );
    // Non-finite and unparsable numbers.
    assert_error_at(
        "nan.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n1,0,0,NaN,0,0,0,0,0,0\n"),
        3,
        4,
    );
    assert_error_at(
        "inf.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,inf,0,0,0\n"),
        3,
        7,
    );
    assert_error_at(
        "text.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,zero,0\n"),
        3,
        9,
    );
    // Wrong column count (native, pmm, poly).
    assert_error_at(
        "count.csv",
        &format!("{HEADER}\n0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0\n"),
        3,
        0,
    );
    assert_error_at(
        "pmm_count.csv",
        "0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0\n",
        2,
        0,
    );
    assert_error_at(
        "poly_count.csv",
        "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, \n0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, \n",
        2,
        0,
    );
    // Time not increasing in a pmm file; unparsable value in a poly file.
    assert_error_at(
        "pmm_time.csv",
        "0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0,0\n",
        3,
        1,
    );
    assert_error_at(
        "poly_text.csv",
        "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, \n0, 0, 0, 0, 0, x, 0, 0, 0, 0, 0, 0, 0, 0, \n",
        2,
        6,
    );
    // A file of no recognised layout.
    assert_error_at("layout.csv", "1,2,3\n4,5,6\n", 1, 0);
}

#[test]
fn unreadable_file_is_an_io_error_naming_it() {
    let path = Path::new("/nonexistent/lolnmpc/traj.csv");
    match read_trajectory(path) {
        Err(e @ TrajError::Io { .. }) => {
            assert!(e.to_string().contains("/nonexistent/lolnmpc/traj.csv"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_papers_formats_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/trajectories");
    if !dir.is_dir() {
        println!("skipping the paper's files: {} is absent", dir.display());
        return;
    }
    // (file, format, rows, duration from TRAJECTORIES.md).
    for (name, format, rows, duration) in [
        ("cpc_fig8_drag_2.5g.csv", TrajFormat::Cpc, 1361, 29.20),
        ("pmm_fig8_drag_2.5g.csv", TrajFormat::Pmm, 33854, 33.86),
        (
            "poly_hypotrochoid_nodrag_3.5g.csv",
            TrajFormat::Poly,
            2976,
            29.75,
        ),
    ] {
        let (traj, found) = read_trajectory(&dir.join(name)).unwrap();
        assert_eq!(found, format, "{name}");
        assert_eq!(traj.samples().len(), rows, "{name}");
        assert!(
            (traj.duration() - duration).abs() < 0.01,
            "{name}: {}",
            traj.duration()
        );
        let first = &traj.samples()[0];
        assert!(
            first.p.norm() < 1e-9 && first.v.norm() < 1e-9,
            "{name} starts at rest at the origin"
        );
        match format {
            TrajFormat::Cpc => {
                assert!(
                    traj.fields().q && traj.fields().w && traj.fields().f && !traj.fields().jerk
                );
                // Unit quaternions and rotor thrusts near hover at the start.
                assert!((first.q.unwrap().norm() - 1.0).abs() < 1e-6);
                assert!(
                    (first.f.unwrap().sum() - 1.21 * 9.8066).abs() < 1.0,
                    "{:?}",
                    first.f
                );
            }
            TrajFormat::Poly => assert!(
                traj.fields().jerk
                    && traj.fields().heading
                    && (traj.samples()[1].t - 0.01).abs() < 1e-15
            ),
            _ => assert!(!traj.fields().jerk && !traj.fields().q),
        }
    }
}
