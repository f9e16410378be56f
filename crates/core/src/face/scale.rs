//! The size of a face: how far a statue or model is from life size.
//!
//! The landmark search works in millimetres of a life-size face (windows such as "18–40 mm
//! lateral to the inner eye corner"), so a half-size marble head, or a bust modelled in
//! arbitrary units, defeats it. [`life_size_factor`] finds the factor that makes the scan a
//! life-size face: unless the scan already is one at its stated size, the landmarks are
//! detected at a ladder of candidate factors; at each, the
//! distances between them are compared with adult means (below); the factor whose landmarks
//! are consistent with one face (small spread of the log ratios) at life size (mean log ratio
//! near 0) wins, and is corrected once by the mean ratio it implies.
//!
//! The means (mm, adults, average of the male and female means of Farkas' North American
//! norms, rounded): intercanthal width `en_r–en_l` 32.5, biocular width `ex_r–ex_l` 89.5,
//! nose width `al_r–al_l` 33, mouth width `ch_r–ch_l` 51.5, nasal height `n–sn` 52, lower
//! face height `sn–gn` 68, face height `n–gn` 117, eye fissure length `en–ex` 31 per side.
//! People differ by about 10%, so a right detection shows a spread of about 0.1 in log ratio,
//! a wrong one (landmarks on the wrong features) much more.

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::face::detect::{detect_at_scale, FaceAnalysis, Leveling};
use crate::face::landmark::Units;
use crate::mesh::TriMesh;

/// Adult mean biocular width `ex_r–ex_l`, mm.
pub(super) const BIOCULAR_WIDTH: f64 = 89.5;

/// Landmark pairs and their adult mean distance, mm.
const NORMS: [(&str, &str, f64); 9] = [
    ("en_r", "en_l", 32.5),
    ("ex_r", "ex_l", BIOCULAR_WIDTH),
    ("al_r", "al_l", 33.0),
    ("ch_r", "ch_l", 51.5),
    ("n", "sn", 52.0),
    ("sn", "gn", 68.0),
    ("n", "gn", 117.0),
    ("en_r", "ex_r", 31.0),
    ("en_l", "ex_l", 31.0),
];

/// Fewest pairs a detection must measure to be judged. Seven of the nine: a detection without
/// the exocanthia (three pairs) is not judged. The armadillo measures six at its best scale
/// (no eye fissures), and with the alae taken on the ala's convex side wall those six fitted
/// at 18% spread; every shared face measures at least seven (the range map seven, the others
/// all nine).
const MIN_PAIRS: usize = 7;

/// Largest spread of the best scale's log ratios for the scan to count as a face. Measured
/// with the scale search: the shared faces and statues 0.10–0.17 (facefuns 0.10 and 0.14,
/// stfaces 0.17 and 0.12, the range map 0.10, nefertiti 0.13, laurana 0.12, igea 0.12);
/// demosthenes (low resolution, bearded) 0.39, refused: upside down, as its frame was found
/// until the profile's rise told up from down, it had fitted at 0.18–0.22. Things that are
/// not faces (a bunny, the Stanford bunny, the armadillo, spot the cow) measure fewer than
/// [`MIN_PAIRS`] at every scale; before that rule they spread by 0.26, 0.34 and 0.37 (the
/// armadillo 0.18 with the convex-wall alae). Landmarks that spread wider are on no face's features.
const MAX_SPREAD: f64 = 0.22;

/// Largest |mean log ratio| of a detection at the stated size for the scan to be taken as a
/// life-size face as it is: people's faces differ from the adult means by about 10%.
const LIFE_SIZE_LOG: f64 = 0.2;

/// Range of life-size bounding-box diagonals the ladder covers (a face mask to a bust), mm.
const DIAGONALS: (f64, f64) = (180.0, 1000.0);

/// Ratio between neighbouring candidate factors: the detection finds the landmarks when the
/// factor is within about ±12% of the right one (measured on igea).
const STEP: f64 = 1.12;

/// How well a detection fits a life-size face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// Mean of ln(measured / norm) over the pairs: 0 at life size.
    pub mean_log: f64,
    /// Spread (standard deviation) of ln(measured / norm): about 0.1 when the landmarks sit on
    /// the right features of a real face, more when some do not.
    pub spread: f64,
}

impl Fit {
    /// Landmarks of a face (spread at most [`MAX_SPREAD`]) whose size is within
    /// [`LIFE_SIZE_LOG`] of the adult means.
    fn is_life_size(self) -> bool {
        self.spread <= MAX_SPREAD && self.mean_log.abs() <= LIFE_SIZE_LOG
    }

    fn badness(self) -> f64 {
        self.spread * self.spread + self.mean_log * self.mean_log
    }
}

/// The result of [`life_size_factor`].
#[derive(Clone, Debug)]
pub struct LifeSize {
    /// The factor by which the scan (in millimetres per its units) must be multiplied to be a
    /// life-size face.
    pub factor: f64,
    /// How well the landmarks found at that factor fit the adult norms.
    pub fit: Fit,
    /// The detection at that factor.
    pub analysis: FaceAnalysis,
}

/// The factor by which the scan (in millimetres per `units`) must be multiplied to be a
/// life-size face, how well the landmarks found at that factor fit the adult norms, and the
/// detection there.
///
/// A scan that is a life-size face at its stated size (the landmarks found there spread by at
/// most 22% and their mean size is within ±20% of the adult means) keeps it:
/// factor 1, no search. Searched, a face of unusual proportions can fit the norms better at a
/// wrong size: the smiling stfaces scan (a wide face, spread 0.19 at its size) fitted at 0.12
/// as a face 0.68 times life size, with its alae lost.
///
/// # Errors
/// [`Error::InvalidInput`] when the mesh has no faces, or no candidate factor gives landmarks
/// consistent with a face (at the best one they spread by more than 22% around the adult
/// proportions).
pub fn life_size_factor(mesh: &TriMesh, units: Units) -> Result<LifeSize> {
    let diagonal = mesh
        .bounding_box()
        .map(|b| b.diagonal() * units.millimetres())
        .filter(|&d| d > 0.0 && d.is_finite())
        .ok_or_else(|| Error::InvalidInput("face: the mesh has no extent".into()))?;
    if let Some(stated) = judge(mesh, units, 1.0, Leveling::Level).filter(|s| s.fit.is_life_size())
    {
        return Ok(stated);
    }
    let (lo, hi) = (DIAGONALS.0 / diagonal, DIAGONALS.1 / diagonal);
    let steps = ((hi / lo).ln() / STEP.ln()).ceil() as i32;
    let judged: Vec<LifeSize> = (0..=steps)
        .into_par_iter()
        .filter_map(|k| judge(mesh, units, lo * STEP.powi(k), Leveling::AsFound))
        .collect();
    let best = judged
        .into_iter()
        .min_by(|a, b| a.fit.badness().total_cmp(&b.fit.badness()))
        .ok_or_else(|| {
            Error::InvalidInput(format!(
                "face: this does not look like a face: at no scale between a face mask and a \
                 bust are the landmarks found enough to measure {MIN_PAIRS} of the {} face \
                 proportions",
                NORMS.len()
            ))
        })?;
    // One correction by the size the landmarks imply, kept if it fits at least as well.
    let corrected = best.factor * (-best.fit.mean_log).exp();
    let best = match judge(mesh, units, corrected, Leveling::AsFound) {
        Some(better) if better.fit.badness() <= best.fit.badness() => better,
        _ => best,
    };
    if best.fit.spread > MAX_SPREAD {
        return Err(Error::InvalidInput(format!(
            "face: this does not look like a face: at the best scale its landmark distances \
             differ from adult means by {:.0}% (spread; faces, statues included, stay below \
             {:.0}%)",
            100.0 * best.fit.spread,
            100.0 * MAX_SPREAD
        )));
    }
    Ok(judge(mesh, units, best.factor, Leveling::Level).unwrap_or(best))
}

/// Detects the landmarks with the scan taken `factor` times its size and compares them with
/// the adult norms; `None` when detection fails or measures too few pairs.
fn judge(mesh: &TriMesh, units: Units, factor: f64, leveling: Leveling) -> Option<LifeSize> {
    let analysis = detect_at_scale(mesh, units, factor, leveling).ok()?;
    let fit = fit_to_norms(&analysis, units.millimetres() * factor)?;
    Some(LifeSize {
        factor,
        fit,
        analysis,
    })
}

/// A warning about a detection at the stated size where fewer than [`MIN_PAIRS`] of the nine
/// proportions of [`NORMS`] can be measured: the eyes, the mouth or the nasal root were not
/// found, so the scan shows part of a face, or no face (the shared faces measure all nine,
/// the range map seven; a bunny at head size four, the armadillo three).
pub(super) fn proportion_warning(analysis: &FaceAnalysis) -> Option<String> {
    let set = &analysis.landmarks;
    let measurable = NORMS
        .iter()
        .filter(|(a, b, _)| set.get(a).is_some() && set.get(b).is_some())
        .count();
    (measurable < MIN_PAIRS).then(|| {
        format!(
            "only {measurable} of the {} face proportions could be measured between the \
             landmarks found (missing: {}): the scan shows part of a face, or no face",
            NORMS.len(),
            set.missing.join(", ")
        )
    })
}

/// The log ratios of the measured pair distances (`mm` millimetres per scan unit) to the norms.
fn fit_to_norms(analysis: &FaceAnalysis, mm: f64) -> Option<Fit> {
    let set = &analysis.landmarks;
    let logs: Vec<f64> = NORMS
        .iter()
        .filter_map(|&(a, b, norm)| {
            let d = set.position(a)?.distance(set.position(b)?) * mm;
            (d > 0.0).then(|| (d / norm).ln())
        })
        .collect();
    if logs.len() < MIN_PAIRS {
        return None;
    }
    let n = logs.len() as f64;
    let mean_log = logs.iter().sum::<f64>() / n;
    let spread = (logs.iter().map(|l| (l - mean_log).powi(2)).sum::<f64>() / n).sqrt();
    Some(Fit { mean_log, spread })
}
