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
//! Where further, independent annotations exist (`tests/data/landmarks/second/` and
//! `third/`), each face also gets the mean error against
//! each annotation and against their consensus (per landmark, the centroid of the annotations
//! that have it), and the mean distance between two annotations of a landmark (how
//! reproducible the manual reference is). demosthenes has no unit: it is scored in its file's
//! units and left out of the millimetre totals.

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

/// Models without a unit (their JSON says "mm" because the format asks for one): scored in
/// their file's units and left out of the millimetre totals.
const UNITLESS: [&str; 1] = ["demosthenes-low-res"];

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
    let mut comparisons = Tallies::default();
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
        let unitless = UNITLESS.contains(&stem);
        let unit = if unitless { "file units" } else { "mm" };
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
            "\n  mean {mean:.2} {unit} over {} warnings {:?}",
            errors.len(),
            found.warnings
        );
        let more: Vec<LandmarkSet> = MORE_ANNOTATIONS
            .iter()
            .map(|folder| root.join(format!("tests/data/landmarks/{folder}/{stem}.json")))
            .filter(|path| path.exists())
            .map(|path| LandmarkSet::load(&path).unwrap())
            .collect();
        if !more.is_empty() {
            let mut annotations = vec![reference.clone()];
            annotations.extend(more);
            let tallies = compare_annotations(&found.landmarks, &annotations);
            println!("  {}", tallies.describe(unit));
            if !unitless {
                comparisons.add(&tallies);
            }
        }
        if !unitless {
            all.extend(errors);
        }
    }
    let mean = all.iter().sum::<f64>() / all.len().max(1) as f64;
    println!("overall mean {mean:.2} mm over {}", all.len());
    if comparisons.consensus.count > 0 {
        println!(
            "faces annotated more than once: {}",
            comparisons.describe("mm")
        );
    }
}

/// The annotations beyond the first, by folder of `tests/data/landmarks/`.
const MORE_ANNOTATIONS: [&str; 2] = ["second", "third"];

/// A sum of distances (mm) and how many there are.
#[derive(Clone, Copy, Default)]
struct Tally {
    sum: f64,
    count: usize,
}

impl Tally {
    fn add(&mut self, distance: f64) {
        self.sum += distance;
        self.count += 1;
    }

    fn merge(&mut self, other: Tally) {
        self.sum += other.sum;
        self.count += other.count;
    }

    fn mean(self) -> f64 {
        self.sum / self.count.max(1) as f64
    }
}

/// The detector's distances to each annotation and to their consensus, and the annotations'
/// distances to each other, over the landmarks found and annotated at least twice.
#[derive(Default)]
struct Tallies {
    /// Per annotation (first, second, ...).
    to_each: Vec<Tally>,
    consensus: Tally,
    /// Per landmark, the mean distance between two of its annotations.
    between: Tally,
    /// Each annotation's distance to the centroid of the other annotations of the landmark:
    /// how far an annotator is from the others' consensus, to set beside the detector's.
    to_others: Tally,
}

impl Tallies {
    fn add(&mut self, other: &Tallies) {
        if self.to_each.len() < other.to_each.len() {
            self.to_each.resize(other.to_each.len(), Tally::default());
        }
        for (mine, theirs) in self.to_each.iter_mut().zip(&other.to_each) {
            mine.merge(*theirs);
        }
        self.consensus.merge(other.consensus);
        self.between.merge(other.between);
        self.to_others.merge(other.to_others);
    }

    /// The tallies in words, distances in `unit`.
    fn describe(&self, unit: &str) -> String {
        const ORDINALS: [&str; 3] = ["first", "second", "third"];
        let each: Vec<String> = (ORDINALS.iter().zip(&self.to_each))
            .map(|(name, t)| format!("{name} {:.2} ({})", t.mean(), t.count))
            .collect();
        format!(
            "detector to the {}; to their consensus {:.2} {unit} over {}; two annotations \
             differ by {:.2} {unit}, one lies {:.2} {unit} from the consensus of the others",
            each.join(", "),
            self.consensus.mean(),
            self.consensus.count,
            self.between.mean(),
            self.to_others.mean()
        )
    }
}

/// Compares the detector's landmarks with several annotations of the same scan (the first
/// gives the units).
fn compare_annotations(found: &LandmarkSet, annotations: &[LandmarkSet]) -> Tallies {
    let mm = annotations[0].units.millimetres();
    let mut tallies = Tallies {
        to_each: vec![Tally::default(); annotations.len()],
        ..Tallies::default()
    };
    for name in LANDMARK_NAMES {
        let Some(f) = found.position(name) else {
            continue;
        };
        let placed: Vec<(usize, trimetric::Vec3)> = (annotations.iter().enumerate())
            .filter_map(|(k, a)| Some((k, a.position(name)?)))
            .collect();
        if placed.len() < 2 {
            continue;
        }
        let sum = placed.iter().fold(trimetric::Vec3::ZERO, |s, p| s + p.1);
        let n = placed.len() as f64;
        tallies.consensus.add(f.distance(sum * (1.0 / n)) * mm);
        let mut pairs = Tally::default();
        for (i, &(k, p)) in placed.iter().enumerate() {
            tallies.to_each[k].add(f.distance(p) * mm);
            let others = (sum - p) * (1.0 / (n - 1.0));
            tallies.to_others.add(p.distance(others) * mm);
            for &(_, q) in &placed[i + 1..] {
                pairs.add(p.distance(q) * mm);
            }
        }
        tallies.between.add(pairs.mean());
    }
    tallies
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
