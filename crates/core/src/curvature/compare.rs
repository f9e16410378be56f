//! The error of an estimated curvature field against the analytic truth: the metric of the
//! accuracy tests and of `scripts/curvature_peers.py` (which computes the same numbers in
//! Python for the peers).

use super::field::{CurvatureField, VertexCurvature};
use crate::math::Vec3;
use crate::shapes::Truth;

/// Directions are compared only where `|k1 − k2|` is at least this fraction of
/// `max(|k1|, |k2|)` (and at least the flatness threshold) in the truth: elsewhere the
/// principal directions are ill-defined (umbilics) or meaningless (flat).
pub const DIRECTION_MIN_ANISOTROPY: f64 = 0.25;

/// How far an estimated field is from the truth over the interior vertices.
///
/// `k1_rel_rms` is `RMS(k1 − k1_true) / RMS(k1_true)` over the interior vertices that have an
/// estimate, likewise `k2_rel_rms`; `rel_rms` is their mean. Where a principal curvature
/// vanishes on every such vertex (the cylinder's `k2`), its error is divided by the RMS of the
/// other one instead; if both vanish (a plane) the errors are absolute. Without any interior
/// estimate the relative errors are infinite.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CurvatureError {
    /// Relative RMS error of `k1`.
    pub k1_rel_rms: f64,
    /// Relative RMS error of `k2`.
    pub k2_rel_rms: f64,
    /// Mean of `k1_rel_rms` and `k2_rel_rms`: the headline number.
    pub rel_rms: f64,
    /// Fraction of interior vertices whose estimated [`Class`](super::Class) equals the true
    /// one (a missing estimate counts as wrong); 0 without interior vertices.
    pub sign_accuracy: f64,
    /// Median angle in degrees (modulo sign, so in [0, 90]) between the estimated and the true
    /// `k1` direction over the interior vertices with estimated directions where the truth is
    /// anisotropic (see [`DIRECTION_MIN_ANISOTROPY`]); `None` if there is no such vertex.
    pub direction_median_deg: Option<f64>,
    /// Interior vertices without an estimate.
    pub missing: usize,
    /// Number of interior vertices.
    pub interior: usize,
    /// Number of vertices that entered `direction_median_deg`.
    pub direction_vertices: usize,
}

/// Compares `field` with `truth` over the vertices where `interior` is true, classifying with
/// the flatness threshold `flat` (e.g. [`default_flat_threshold`](super::default_flat_threshold)
/// of the mesh's bounding-box diagonal).
///
/// # Panics
/// If `field`, `truth` and `interior` do not have the same length.
///
/// # Example
/// ```
/// use trimetric::curvature::{compare, CurvatureField};
/// use trimetric::shapes::{AnalyticSurface, Layout};
/// let test = AnalyticSurface::standard("torus").unwrap().mesh(2000, Layout::Regular);
/// let perfect = CurvatureField::from_parts(
///     test.truth.iter().map(|t| Some(t.curvature())).collect(),
///     vec![Default::default(); test.truth.len()],
/// );
/// let error = compare(&perfect, &test.truth, &test.interior, 0.1);
/// assert_eq!((error.rel_rms, error.sign_accuracy, error.missing), (0.0, 1.0, 0));
/// assert_eq!(error.direction_median_deg, Some(0.0));
/// ```
pub fn compare(
    field: &CurvatureField,
    truth: &[Truth],
    interior: &[bool],
    flat: f64,
) -> CurvatureError {
    assert!(
        field.len() == truth.len() && truth.len() == interior.len(),
        "compare: field ({}), truth ({}) and interior ({}) differ in length",
        field.len(),
        truth.len(),
        interior.len()
    );
    let vertices: Vec<usize> = (0..truth.len()).filter(|&v| interior[v]).collect();
    let estimated: Vec<_> = vertices
        .iter()
        .filter_map(|&v| field.values[v].map(|c| (c, truth[v])))
        .collect();
    // NaN when nothing was estimated; `relative` turns that into infinity.
    let rms = |f: fn(&(VertexCurvature, Truth)) -> f64| {
        (estimated.iter().map(|e| f(e).powi(2)).sum::<f64>() / estimated.len() as f64).sqrt()
    };
    let true_rms = [rms(|(_, t)| t.k1), rms(|(_, t)| t.k2)];
    let error_rms = [rms(|(c, t)| c.k1 - t.k1), rms(|(c, t)| c.k2 - t.k2)];
    let [k1_rel_rms, k2_rel_rms] = relative(error_rms, true_rms);
    let matches = vertices
        .iter()
        .filter(|&&v| field.values[v].is_some_and(|c| c.class(flat) == truth[v].class(flat)))
        .count();
    let mut angles: Vec<f64> = estimated
        .iter()
        .filter(|(_, t)| anisotropic(t, flat))
        .filter_map(|(c, t)| c.directions.map(|[d1, _]| axis_angle_deg(d1, t.d1)))
        .collect();
    angles.sort_by(f64::total_cmp);
    CurvatureError {
        k1_rel_rms,
        k2_rel_rms,
        rel_rms: 0.5 * (k1_rel_rms + k2_rel_rms),
        sign_accuracy: if vertices.is_empty() {
            0.0
        } else {
            matches as f64 / vertices.len() as f64
        },
        direction_median_deg: median(&angles),
        missing: vertices.len() - estimated.len(),
        interior: vertices.len(),
        direction_vertices: angles.len(),
    }
}

/// `error / truth` per principal curvature, with the fallbacks of [`CurvatureError`].
fn relative(error: [f64; 2], truth: [f64; 2]) -> [f64; 2] {
    if error.iter().any(|e| e.is_nan()) {
        return [f64::INFINITY; 2]; // no estimate at all
    }
    let larger = truth[0].max(truth[1]);
    let scale = |t: f64| {
        if larger == 0.0 {
            1.0
        } else if t <= 1e-9 * larger {
            larger
        } else {
            t
        }
    };
    [error[0] / scale(truth[0]), error[1] / scale(truth[1])]
}

/// Whether the truth's principal directions are well defined enough to be compared.
fn anisotropic(t: &Truth, flat: f64) -> bool {
    let gap = t.k1 - t.k2;
    gap >= flat && gap >= DIRECTION_MIN_ANISOTROPY * t.k1.abs().max(t.k2.abs())
}

/// Angle between the lines along `a` and `b`, in degrees in [0, 90].
fn axis_angle_deg(a: Vec3, b: Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b).abs()).to_degrees()
}

/// The median of sorted values (mean of the middle two for an even count).
fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| 0.5 * (sorted[(n - 1) / 2] + sorted[n / 2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curvature::Flags;

    const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    const Y: Vec3 = Vec3::new(0.0, 1.0, 0.0);
    const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);

    fn truth(k1: f64, k2: f64) -> Truth {
        Truth {
            k1,
            k2,
            d1: X,
            d2: Y,
            normal: Z,
        }
    }

    fn field(values: Vec<Option<VertexCurvature>>) -> CurvatureField {
        let n = values.len();
        CurvatureField::from_parts(values, vec![Flags::empty(); n])
    }

    fn perfect(truths: &[Truth]) -> CurvatureField {
        field(truths.iter().map(|t| Some(t.curvature())).collect())
    }

    #[test]
    fn perfect_field_has_no_error() {
        let truths: Vec<Truth> = (0..20).map(|i| truth(2.0 + i as f64, -1.0)).collect();
        let e = compare(&perfect(&truths), &truths, &[true; 20], 0.1);
        assert_eq!((e.k1_rel_rms, e.k2_rel_rms, e.rel_rms), (0.0, 0.0, 0.0));
        assert_eq!((e.sign_accuracy, e.missing, e.interior), (1.0, 0, 20));
        assert_eq!(
            (e.direction_median_deg, e.direction_vertices),
            (Some(0.0), 20)
        );
    }

    #[test]
    fn known_perturbations_give_known_errors() {
        let truths = vec![truth(2.0, 1.0); 10];
        // k1 10% too large everywhere, k2 off by ±0.3 alternately: RMS 0.3 / RMS 1.
        let mut values: Vec<_> = (0..10)
            .map(|i| {
                let mut c = truths[i].curvature();
                c.k1 *= 1.1;
                c.k2 += if i % 2 == 0 { 0.3 } else { -0.3 };
                let angle = (10.0 * i as f64).to_radians();
                let d1 = X * angle.cos() + Y * angle.sin();
                c.directions = Some([-d1, Z.cross(d1)]); // the sign must not matter
                Some(c)
            })
            .collect();
        values[9] = None;
        let interior: Vec<bool> = (0..10).map(|i| i != 0).collect();
        let e = compare(&field(values), &truths, &interior, 0.1);
        assert!((e.k1_rel_rms - 0.1).abs() < 1e-12);
        assert!((e.k2_rel_rms - 0.3).abs() < 1e-12);
        assert!((e.rel_rms - 0.2).abs() < 1e-12);
        assert_eq!((e.missing, e.interior, e.direction_vertices), (1, 9, 8));
        // Vertices 1..=8 rotated by 10°..80°: median 45°.
        assert!((e.direction_median_deg.unwrap() - 45.0).abs() < 1e-9);
        // k2 = 0.7 or 1.3 stays convex, the missing vertex counts as wrong.
        assert!((e.sign_accuracy - 8.0 / 9.0).abs() < 1e-12);
    }

    #[test]
    fn vanishing_curvature_is_measured_against_the_other() {
        let truths = vec![truth(1.0, 0.0); 4];
        let values = truths
            .iter()
            .map(|t| {
                let mut c = t.curvature();
                c.k2 = -0.05;
                Some(c)
            })
            .collect();
        let e = compare(&field(values), &truths, &[true; 4], 0.1);
        assert!((e.k2_rel_rms - 0.05).abs() < 1e-12);
        assert!(e.rel_rms.is_finite());
    }

    #[test]
    fn classes_and_umbilics() {
        // A saddle estimated as convex is a sign error; umbilics do not enter directions.
        let truths = vec![truth(1.0, -1.0), truth(1.0, 1.0)];
        let values = vec![
            Some(VertexCurvature {
                k1: 1.0,
                k2: 0.5,
                directions: None,
                normal: Z,
            }),
            Some(truths[1].curvature()),
        ];
        let e = compare(&field(values), &truths, &[true, true], 0.1);
        assert_eq!(e.sign_accuracy, 0.5);
        assert_eq!((e.direction_median_deg, e.direction_vertices), (None, 0));
    }

    #[test]
    fn nothing_estimated_is_infinitely_wrong() {
        let truths = vec![truth(1.0, 1.0); 3];
        let e = compare(&CurvatureField::missing(3), &truths, &[true; 3], 0.1);
        assert!(e.rel_rms.is_infinite());
        assert_eq!((e.sign_accuracy, e.missing), (0.0, 3));
    }
}
