//! Landmark errors of the automatic detector against the manual references in
//! `crates/core/tests/data/landmarks/` on the face scans of `../shared/data/faces/`.
//!
//! `cargo run --release -p trimetric --example landmark_accuracy [stem ...]`
//!
//! `VERBOSE=1` adds each error in the face frame (left, up, forward) and the reference there;
//! `LOCAL_MIRROR=1` adds, for the midline landmarks, where the surface within 15 mm of the
//! detected point is most mirror-symmetric (the offset of the best plane parallel to the
//! mid-sagittal one, searched ±6 mm in 0.25 mm steps) and where the reference lies.
//!
//! Where a second, independent annotation exists (`tests/data/landmarks/second/`), each face
//! also gets the mean error against it and against the midpoint of the two annotations, and
//! the mean distance between the two annotations themselves (how reproducible the manual
//! reference is).

use std::path::Path;
use std::time::Instant;

use trimetric::face::frame::{refine_mirror_plane_with, MirrorOptions};
use trimetric::face::{
    detect_landmarks, DetectOptions, FaceAnalysis, LandmarkSet, Plane, LANDMARK_NAMES,
};
use trimetric::spatial::SurfaceIndex;
use trimetric::TriMesh;

/// The midline landmarks.
const MIDLINE: [&str; 8] = ["prn", "sn", "n", "ls", "li", "sto", "pg", "gn"];

const FACES: [(&str, &str); 9] = [
    ("facefuns_f26", "facefuns_f26.ply"),
    ("facefuns_m46", "facefuns_m46.ply"),
    ("stfaces_neutral", "stfaces_neutral.ply"),
    ("stfaces_smile", "stfaces_smile.ply"),
    (
        "pymeshlab_face000_rangemap",
        "pymeshlab_face000_rangemap.ply",
    ),
    ("igea", "igea.ply"),
    ("nefertiti-lowres", "nefertiti-lowres.obj"),
    ("laurana50k", "laurana50k.ply"),
    ("demosthenes-low-res", "demosthenes-low-res.obj"),
];

/// Statues not at life size: detected with `find_scale`.
const STATUES: [&str; 2] = ["igea", "demosthenes-low-res"];

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let verbose = std::env::var("VERBOSE").is_ok();
    let only: Vec<String> = std::env::args().skip(1).collect();
    // The shared meshes: `$TRIMETRIC_SHARED_DATA/faces`, else `../shared/data/faces` next to
    // the repository.
    let faces = std::env::var_os("TRIMETRIC_SHARED_DATA")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| root.join("../../../shared/data"))
        .join("faces");
    let mut all = Vec::new();
    let mut with_second = Vec::new();
    for (stem, file) in FACES {
        if !only.is_empty() && !only.iter().any(|o| o == stem) {
            continue;
        }
        let reference =
            LandmarkSet::load(&root.join(format!("tests/data/landmarks/{stem}.json"))).unwrap();
        let path = faces.join(file);
        if !path.exists() {
            println!("{stem}: skipped, {} not found", path.display());
            continue;
        }
        let mesh = trimetric::io::read(&path).unwrap();
        let start = Instant::now();
        let options = DetectOptions {
            units: reference.units,
            find_scale: STATUES.contains(&stem),
        };
        let found = match detect_landmarks(&mesh, &options) {
            Ok(f) => f,
            Err(e) => {
                println!("{stem}: {e}");
                continue;
            }
        };
        let mm = reference.units.millimetres();
        print!("{stem} ({:.1} s):", start.elapsed().as_secs_f64());
        let mut errors = Vec::new();
        for name in LANDMARK_NAMES {
            match (found.landmarks.position(name), reference.position(name)) {
                (Some(a), Some(b)) => {
                    let e = a.distance(b) * mm;
                    errors.push(e);
                    if verbose {
                        let d = found.frame.to_local(a) - found.frame.to_local(b);
                        let r = found.frame.to_local(b) * mm;
                        print!("\n    {name:7} {e:5.1}  d(left,up,fwd) = {:6.1} {:6.1} {:6.1}   ref {:6.1} {:6.1} {:6.1}", d.x * mm, d.y * mm, d.z * mm, r.x, r.y, r.z);
                    } else {
                        print!(" {name} {e:.1}");
                    }
                }
                (None, Some(_)) => print!(" {name} MISSING"),
                (Some(_), None) => print!(" {name} (no ref)"),
                (None, None) => {}
            }
        }
        if std::env::var("LOCAL_MIRROR").is_ok() {
            print_local_mirror(&mesh, &found, &reference);
        }
        let mean = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
        println!(
            "\n  mean {mean:.2} mm over {} warnings {:?}",
            errors.len(),
            found.warnings
        );
        let second = root.join(format!("tests/data/landmarks/second/{stem}.json"));
        if second.exists() {
            let second = LandmarkSet::load(&second).unwrap();
            let c = compare_annotations(&found.landmarks, &reference, &second);
            println!(
                "  second annotation: mean {:.2} mm; midpoint of the two {:.2} mm; \
                 the two annotations differ by {:.2} mm (over {})",
                c.to_second, c.to_midpoint, c.between, c.count
            );
            with_second.push(c);
        }
        all.extend(errors);
    }
    let mean = all.iter().sum::<f64>() / all.len().max(1) as f64;
    println!("overall mean {mean:.2} mm over {}", all.len());
    if !with_second.is_empty() {
        let n: usize = with_second.iter().map(|c| c.count).sum();
        let total = |f: fn(&Comparison) -> f64| {
            with_second
                .iter()
                .map(|c| f(c) * c.count as f64)
                .sum::<f64>()
                / n as f64
        };
        println!(
            "faces with two annotations ({n} landmarks): detector to the first {:.2} mm, to \
             the second {:.2}, to their midpoint {:.2}; the two annotations differ by {:.2}",
            total(|c| c.to_first),
            total(|c| c.to_second),
            total(|c| c.to_midpoint),
            total(|c| c.between)
        );
    }
}

/// Mean distances (mm) over the landmarks found and in both annotations.
struct Comparison {
    count: usize,
    to_first: f64,
    to_second: f64,
    to_midpoint: f64,
    between: f64,
}

fn compare_annotations(
    found: &LandmarkSet,
    first: &LandmarkSet,
    second: &LandmarkSet,
) -> Comparison {
    let mm = first.units.millimetres();
    let mut sums = [0.0; 4];
    let mut count = 0;
    for name in LANDMARK_NAMES {
        let (Some(f), Some(a), Some(b)) = (
            found.position(name),
            first.position(name),
            second.position(name),
        ) else {
            continue;
        };
        let midpoint = a.lerp(b, 0.5);
        for (sum, d) in sums.iter_mut().zip([
            f.distance(a),
            f.distance(b),
            f.distance(midpoint),
            a.distance(b),
        ]) {
            *sum += d * mm;
        }
        count += 1;
    }
    let mean = |s: f64| s / count.max(1) as f64;
    Comparison {
        count,
        to_first: mean(sums[0]),
        to_second: mean(sums[1]),
        to_midpoint: mean(sums[2]),
        between: mean(sums[3]),
    }
}

/// For each midline landmark: the lateral offset (mm, towards the subject's left) of the plane
/// parallel to the mid-sagittal one about which the surface within 15 mm of the detected point
/// is most mirror-symmetric, and the reference's lateral coordinate.
fn print_local_mirror(mesh: &TriMesh, found: &FaceAnalysis, reference: &LandmarkSet) {
    let mm = reference.units.millimetres();
    let index = SurfaceIndex::new(mesh);
    let frame = found.frame;
    let options = MirrorOptions {
        keep: 0.8,
        max_distance: 5.0 / mm,
        // One step: the RMS reported is the one of the plane given.
        max_iterations: 1,
    };
    for name in MIDLINE {
        let (Some(p), Some(r)) = (found.landmarks.position(name), reference.position(name)) else {
            continue;
        };
        let samples: Vec<_> = mesh
            .positions()
            .iter()
            .copied()
            .filter(|q| q.distance(p) * mm <= 15.0)
            .collect();
        let rms_at = |t: f64| {
            let plane = Plane::new(frame.origin + frame.left * (t / mm), frame.left)?;
            let fit = refine_mirror_plane_with(mesh, &index, &samples, plane, &options).ok()?;
            Some(fit.rms * mm)
        };
        let best = (-24..=24)
            .map(|k| k as f64 * 0.25)
            .filter_map(|t| rms_at(t).map(|rms| (t, rms)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((t, rms)) = best {
            let lateral = |q| frame.to_local(q).x * mm;
            print!(
                "\n    {name:4} local mirror plane at {t:5.2} mm (RMS {rms:.2} mm); detected at {:5.2}, reference at {:5.2}",
                lateral(p),
                lateral(r)
            );
        }
    }
}
