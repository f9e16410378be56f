//! The face's frame (nose tip, up, forward) and its mid-sagittal plane, found in any pose.
//!
//! How (`detect_frame`), with lengths in millimetres:
//! 1. The surface is sampled every 2 mm (`Cloud`). Each sample's *protrusion* is its height
//!    along its normal above the centroid of the surface within 25 mm: the nose tip is the
//!    most protruding point of a face at that scale (chin, brows, cheeks and the back of a
//!    head are flatter).
//! 2. For the most protruding candidates (at least 30 mm apart), a mirror plane through the
//!    candidate and its normal is searched over 36 rotations about the normal, the best refined
//!    by mirror ICP ([`refine_mirror_plane`]) over the surface within 70 mm. The candidate
//!    whose region is most mirror-symmetric after 10 ICP steps, weighted by protrusion, is the
//!    nose tip, and only its registration runs on to convergence.
//! 3. Forward is the mean normal of the face around the tip, within the plane. Up is the
//!    direction in the plane along which the midline profile falls away from the tip without
//!    coming forward again (the nasal dorsum; below the tip it dips at the subnasale and comes
//!    forward at the upper lip), or where that does not tell, along which the surface stays
//!    closest to the tip (the columella drops back to the lip). The landmark detector then
//!    levels this frame by lines between its landmarks ([`super::detect`]): the mean normal
//!    depends on how much of the face the scan holds (the facefuns scans come out pitched
//!    9–10°).
//!
//! Every step uses only distances, normals and reflections, so the result moves with the scan
//! under any rigid motion.

use std::ops::Range;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::face::cloud::Cloud;
use crate::face::landmark::Units;
use crate::face::plane::Plane;
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::spatial::SurfaceIndex;

/// Sample spacing, mm.
pub(crate) const SPACING: f64 = 2.0;
/// Ball radius of the protrusion measure, mm.
pub(crate) const PROTRUSION_RADIUS: f64 = 25.0;
/// Nose-tip candidates are at least this far apart, mm.
const CANDIDATE_SEPARATION: f64 = 30.0;
/// Candidates examined.
const CANDIDATES: usize = 6;
/// Radius of the region whose mirror symmetry is measured, mm.
const MIRROR_RADIUS: f64 = 70.0;
/// Rotations of the initial plane about the tip normal.
const PLANE_ANGLES: usize = 36;
/// Mirror ICP iterations that rank the nose-tip candidates; only the winner's registration
/// runs on to convergence. An ICP step depends only on the current plane, so the winner ends
/// at the same plane as if every candidate had been refined to the end.
const RANKING_ITERATIONS: usize = 10;

/// A right-handed orthonormal frame attached to the face: origin at the nose tip, `left`
/// towards the subject's left (normal of the mid-sagittal plane), `up` towards the forehead,
/// `forward` out of the face (`left = up × forward`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceFrame {
    /// The nose tip.
    pub origin: Vec3,
    /// Towards the subject's left.
    pub left: Vec3,
    /// Towards the top of the head.
    pub up: Vec3,
    /// Out of the face.
    pub forward: Vec3,
}

impl FaceFrame {
    /// Coordinates of `p` in the frame: `(left, up, forward)`.
    pub fn to_local(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(d.dot(self.left), d.dot(self.up), d.dot(self.forward))
    }

    /// The point with frame coordinates `l`.
    pub fn to_world(&self, l: Vec3) -> Vec3 {
        self.origin + self.left * l.x + self.up * l.y + self.forward * l.z
    }

    /// The mid-sagittal plane: through the origin, normal `left`.
    pub fn plane(&self) -> Plane {
        Plane {
            point: self.origin,
            normal: self.left,
        }
    }
}

/// A mirror plane fitted to a surface, with how well the surface matches its mirror image.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MirrorFit {
    /// The plane.
    pub plane: Plane,
    /// RMS distance between mirrored samples and the surface, over the inliers (mesh units).
    pub rms: f64,
    /// Fraction of the samples used as inliers in the last iteration.
    pub inlier_fraction: f64,
    /// ICP iterations run.
    pub iterations: usize,
    /// The last iteration moved the plane by less than the stop rule (1e-6 rad and 1e-6 of
    /// the cut-off distance): false when the iteration limit or a lack of matches ended it.
    pub converged: bool,
}

/// Options of the mirror ICP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MirrorOptions {
    /// Fraction of the correspondences kept (the closest ones), in (0, 1].
    pub keep: f64,
    /// Correspondences farther than this are never used (mesh units).
    pub max_distance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl MirrorOptions {
    /// 80% trimming, 10 mm cut-off, 50 iterations, for a mesh with the given millimetres per
    /// unit.
    pub fn for_units(mm_per_unit: f64) -> MirrorOptions {
        MirrorOptions {
            keep: 0.8,
            max_distance: 10.0 / mm_per_unit,
            max_iterations: 50,
        }
    }
}

/// Refines `initial` into the mirror plane of the whole surface by trimmed mirror ICP: reflect
/// surface samples, match each to the closest surface point, re-fit the plane to the matches
/// (point-to-plane Gauss–Newton steps on the matches), repeat. The surface is sampled every 2 mm and matches farther than 10 mm are ignored, in the
/// scan's `units`; see [`refine_mirror_plane_with`] for other choices.
///
/// ```
/// use trimetric::{face::{frame::refine_mirror_plane, Plane, Units}, spatial::SurfaceIndex, Vec3};
/// use trimetric::shapes::{AnalyticSurface, Layout};
/// // An ellipsoid is mirror-symmetric about x = 0; start 10° off and 3 mm aside.
/// let ellipsoid = AnalyticSurface::Ellipsoid { a: 60.0, b: 80.0, c: 40.0 };
/// let mesh = ellipsoid.mesh(20_000, Layout::Regular).mesh;
/// let index = SurfaceIndex::new(&mesh);
/// let tilted = Vec3::new(1.0, 10f64.to_radians().tan(), 0.0);
/// let initial = Plane::new(Vec3::new(3.0, 0.0, 0.0), tilted).unwrap();
/// let fit = refine_mirror_plane(&mesh, &index, initial, Units::Mm).unwrap();
/// assert!(fit.plane.normal.x.abs() > 0.9999, "{:?}", fit.plane);
/// assert!(fit.plane.signed_distance(Vec3::ZERO).abs() < 0.1);
/// ```
pub fn refine_mirror_plane(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    initial: Plane,
    units: Units,
) -> Result<MirrorFit> {
    let spacing = SPACING / units.millimetres();
    let cloud = Cloud::new(mesh, spacing, spacing);
    let options = MirrorOptions::for_units(units.millimetres());
    refine_mirror_plane_with(mesh, index, &cloud.points, initial, &options)
}

/// [`refine_mirror_plane`] over the given sample points, with explicit options.
pub fn refine_mirror_plane_with(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    samples: &[Vec3],
    initial: Plane,
    options: &MirrorOptions,
) -> Result<MirrorFit> {
    if samples.is_empty() {
        return Err(Error::InvalidInput(
            "mirror plane: no surface samples".into(),
        ));
    }
    let mut plane = initial;
    let mut fit = MirrorFit {
        plane,
        rms: f64::INFINITY,
        inlier_fraction: 0.0,
        iterations: 0,
        converged: false,
    };
    for iteration in 1..=options.max_iterations {
        let pairs = mirror_pairs(mesh, index, samples, &plane, options);
        let Some((next, rms)) = fit_plane_to_pairs(&pairs, &plane) else {
            break;
        };
        let turn = next.normal.dot(plane.normal).clamp(-1.0, 1.0).acos();
        let shift = next.signed_distance(plane.point).abs();
        fit = MirrorFit {
            plane: next,
            rms,
            inlier_fraction: pairs.len() as f64 / samples.len() as f64,
            iterations: iteration,
            converged: turn < 1e-6 && shift < 1e-6 * options.max_distance,
        };
        plane = next;
        if fit.converged {
            break;
        }
    }
    if fit.iterations == 0 {
        return Err(Error::InvalidInput(
            "mirror plane: no sample has a mirror image near the surface".into(),
        ));
    }
    Ok(fit)
}

/// A sample, the closest surface point to its reflection, the surface normal there, and the
/// distance between the two.
#[derive(Clone, Copy, Debug)]
struct Pair {
    sample: Vec3,
    matched: Vec3,
    normal: Vec3,
    distance: f64,
}

/// The kept pairs: those within the cut-off, the closest fraction `keep` of all samples.
fn mirror_pairs(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    samples: &[Vec3],
    plane: &Plane,
    options: &MirrorOptions,
) -> Vec<Pair> {
    let mut pairs: Vec<Pair> = samples
        .par_iter()
        .filter_map(|&q| {
            let hit = index.closest_point_within(mesh, plane.reflect(q), options.max_distance)?;
            let normal = mesh.face_normal(hit.face)?;
            Some(Pair {
                sample: q,
                matched: hit.point,
                normal,
                distance: hit.distance,
            })
        })
        .collect();
    pairs.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    let keep = ((samples.len() as f64 * options.keep).ceil() as usize).min(pairs.len());
    pairs.truncate(keep);
    pairs
}

/// One Gauss–Newton step of point-to-plane mirror registration: the plane (normal `m`,
/// offset `d`) minimising `Σ (n_s · (reflect(q) − s))²`, linearised about `current` (tilts of
/// `m` along two tangent directions and a shift of `d`). Also returns the RMS point distance.
fn fit_plane_to_pairs(pairs: &[Pair], current: &Plane) -> Option<(Plane, f64)> {
    if pairs.len() < 3 {
        return None;
    }
    let m = current.normal;
    let d = current.point.dot(m);
    let tangents = crate::curvature::Frame::from_normal(m);
    let (e1, e2) = (tangents.e1, tangents.e2);
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for p in pairs {
        let u = m.dot(p.sample) - d;
        let reflected = p.sample - m * (2.0 * u);
        let r = p.normal.dot(reflected - p.matched);
        let nm = p.normal.dot(m);
        let row = [
            -2.0 * (e1.dot(p.sample) * nm + u * p.normal.dot(e1)),
            -2.0 * (e2.dot(p.sample) * nm + u * p.normal.dot(e2)),
            2.0 * nm,
        ];
        for i in 0..3 {
            for j in 0..3 {
                ata[i][j] += row[i] * row[j];
            }
            atb[i] -= row[i] * r;
        }
    }
    let [alpha, beta, shift] = solve3(ata, atb)?;
    let normal = (m + e1 * alpha + e2 * beta).normalized()?;
    let offset = d + shift;
    let rms =
        (pairs.iter().map(|p| p.distance * p.distance).sum::<f64>() / pairs.len() as f64).sqrt();
    Some((Plane::new(normal * offset, normal)?, rms))
}

/// Solves the symmetric positive semi-definite system `a x = b` through its eigen
/// decomposition, ignoring directions with eigenvalues below 1e-12 of the largest.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let (values, vectors) = crate::math::symmetric_eigen3(a)?;
    let largest = values[2];
    if largest <= 0.0 {
        return None;
    }
    let mut x = Vec3::ZERO;
    let b = Vec3::new(b[0], b[1], b[2]);
    for k in 0..3 {
        if values[k] > 1e-12 * largest {
            x += vectors[k] * (vectors[k].dot(b) / values[k]);
        }
    }
    Some(x.to_array())
}

/// The detected frame with the fitted mirror plane and a confidence in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FrameFit {
    /// The face frame (origin at the nose tip).
    pub frame: FaceFrame,
    /// The mirror registration the frame's `left` axis comes from.
    pub mirror: MirrorFit,
    /// How clearly the nose tip stood out: its protrusion over the runner-up's, mapped to
    /// [0, 1], times how well the face matches its mirror image.
    pub confidence: f64,
}

/// Finds the face frame of a scan in millimetres (see the module docs for the method).
/// `cloud` samples the surface every [`SPACING`] with ball queries of [`PROTRUSION_RADIUS`].
pub(crate) fn detect_frame(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    cloud: &Cloud,
) -> Result<FrameFit> {
    let protrusion = protrusions(cloud);
    let candidates = nose_candidates(cloud, &protrusion);
    if candidates.is_empty() {
        return Err(Error::InvalidInput(
            "face: no protruding point like a nose tip found (is this a face, in the stated units?)"
                .into(),
        ));
    }
    let options = MirrorOptions::for_units(1.0);
    let ranking = MirrorOptions {
        max_iterations: RANKING_ITERATIONS,
        ..options
    };
    let facing = facing_direction(mesh);
    let mut best: Option<(f64, usize, MirrorFit, Vec<Vec3>)> = None;
    for &c in &candidates {
        let region = front_region(cloud, c, MIRROR_RADIUS);
        let Some(fit) = best_mirror_about(mesh, index, cloud, c, &region, &ranking) else {
            continue;
        };
        let score = protrusion[c] * (1.0 + facing.dot(cloud.normals[c])) / (1.0 + fit.rms);
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, c, fit, region));
        }
    }
    let (_, tip, ranked, region) = best.ok_or_else(|| {
        Error::InvalidInput("face: no mirror-symmetric region around a nose-tip candidate".into())
    })?;
    let mirror = finish_refinement(mesh, index, &region, ranked, &options);
    let runner_up = candidates
        .iter()
        .filter(|&&c| c != tip)
        .map(|&c| protrusion[c])
        .fold(0.0, f64::max);
    let frame = orient(cloud, cloud.points[tip], &mirror.plane)?;
    let stands_out = 1.0 - runner_up / protrusion[tip].max(runner_up).max(1e-12);
    let confidence = (stands_out.clamp(0.0, 1.0) * 0.5 + 0.5) / (1.0 + mirror.rms);
    Ok(FrameFit {
        frame,
        mirror,
        confidence: confidence.clamp(0.0, 1.0),
    })
}

/// The mean of the face normals weighted by area: nearly zero on a closed head, along the
/// viewing direction on an open face scan (length up to 1), so that candidates facing the
/// scanner are preferred only when the scan has a facing direction.
fn facing_direction(mesh: &TriMesh) -> Vec3 {
    let area = mesh.area();
    if area <= 0.0 {
        return Vec3::ZERO;
    }
    (0..mesh.face_count() as u32)
        .map(|f| mesh.face_area_vector(f))
        .filter(|a| a.is_finite())
        .fold(Vec3::ZERO, |s, a| s + a)
        * (1.0 / area)
}

/// Height of each sample along its normal above the centroid of the surface within
/// [`PROTRUSION_RADIUS`]; 0 where the ball is one-sided (the scan's rim), since the centroid
/// is then pulled inwards and the height means nothing.
fn protrusions(cloud: &Cloud) -> Vec<f64> {
    (0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let p = cloud.points[i];
            let n = cloud.normals[i];
            let Some(c) = cloud.centroid_within(p, PROTRUSION_RADIUS) else {
                return 0.0;
            };
            let d = p - c;
            let height = d.dot(n);
            let tangential = (d - n * height).norm();
            if tangential > 0.3 * PROTRUSION_RADIUS {
                0.0
            } else {
                height
            }
        })
        .collect()
}

/// The most protruding samples, at least [`CANDIDATE_SEPARATION`] apart, best first.
fn nose_candidates(cloud: &Cloud, protrusion: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..cloud.len()).filter(|&i| protrusion[i] > 0.0).collect();
    order.sort_by(|&a, &b| protrusion[b].total_cmp(&protrusion[a]));
    let mut chosen: Vec<usize> = Vec::new();
    for i in order {
        if chosen.len() == CANDIDATES {
            break;
        }
        let p = cloud.points[i];
        if chosen
            .iter()
            .all(|&c| cloud.points[c].distance(p) >= CANDIDATE_SEPARATION)
        {
            chosen.push(i);
        }
    }
    chosen
}

/// Samples within `radius` of sample `c` whose normals face the same half-space as its normal
/// (the face around a nose tip, not the back of the head).
fn front_region(cloud: &Cloud, c: usize, radius: f64) -> Vec<Vec3> {
    let (p, n) = (cloud.points[c], cloud.normals[c]);
    cloud
        .points
        .iter()
        .zip(&cloud.normals)
        .filter(|(q, m)| q.distance(p) <= radius && m.dot(n) > 0.0)
        .map(|(q, _)| *q)
        .collect()
}

/// The best mirror plane through sample `c` containing the mean normal around it: each of
/// [`PLANE_ANGLES`] rotations about that normal gets a few ICP steps on a quarter of the
/// region (a sample a few millimetres off the midline, or a tilted normal, would otherwise
/// favour a wrong plane), and the best is refined on the whole region.
fn best_mirror_about(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    cloud: &Cloud,
    c: usize,
    region: &[Vec3],
    options: &MirrorOptions,
) -> Option<MirrorFit> {
    if region.len() < 40 {
        return None;
    }
    let p = cloud.points[c];
    let n = mean_normal_near(cloud, p, 12.0)?;
    let tangents = crate::curvature::Frame::from_normal(n);
    let coarse: Vec<Vec3> = region.iter().step_by(4).copied().collect();
    let short = MirrorOptions {
        max_iterations: 4,
        ..*options
    };
    let initial = (0..PLANE_ANGLES)
        .filter_map(|k| {
            let angle = std::f64::consts::PI * k as f64 / PLANE_ANGLES as f64;
            let normal = tangents.e1 * angle.cos() + tangents.e2 * angle.sin();
            let fit =
                refine_mirror_plane_with(mesh, index, &coarse, Plane::new(p, normal)?, &short)
                    .ok()?;
            (fit.inlier_fraction >= 0.5 * options.keep).then_some(fit)
        })
        .min_by(|a, b| a.rms.total_cmp(&b.rms))?;
    refine_mirror_plane_with(mesh, index, region, initial.plane, options).ok()
}

/// Continues the mirror ICP of `fit` (stopped by a lower iteration limit) over `samples` up to
/// the limit of `options`, counting the iterations of both runs: the same fit as one run with
/// that limit (a run stopped for want of matches stops again at once).
fn finish_refinement(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    samples: &[Vec3],
    fit: MirrorFit,
    options: &MirrorOptions,
) -> MirrorFit {
    if fit.converged {
        return fit;
    }
    let rest = MirrorOptions {
        max_iterations: options.max_iterations.saturating_sub(fit.iterations),
        ..*options
    };
    match refine_mirror_plane_with(mesh, index, samples, fit.plane, &rest) {
        Ok(more) => MirrorFit {
            iterations: fit.iterations + more.iterations,
            ..more
        },
        Err(_) => fit,
    }
}

/// The normalised sum of the sample normals within `radius` of `p`.
fn mean_normal_near(cloud: &Cloud, p: Vec3, radius: f64) -> Option<Vec3> {
    let mut sum = Vec3::ZERO;
    cloud.for_each_within(p, radius, |i| sum += cloud.normals[i] * cloud.weights[i]);
    sum.normalized()
}

/// The frame at the nose tip `tip` from the mirror plane: forward is the mean normal of the
/// face within 60 mm, in the plane; up is the in-plane direction along which the midline
/// profile falls away from the tip without coming forward again ([`profile_rise`]: the nasal
/// dorsum, not the subnasale and the upper lip), or where that does not tell, along which it
/// stays closest to the tip's height.
fn orient(cloud: &Cloud, tip: Vec3, plane: &Plane) -> Result<FaceFrame> {
    let m = plane.normal;
    let tip = tip - m * plane.signed_distance(tip);
    let tip_normal = cloud
        .points
        .iter()
        .zip(&cloud.normals)
        .filter(|(q, _)| q.distance(tip) <= 10.0)
        .fold(Vec3::ZERO, |a, (_, n)| a + *n);
    let mean_normal = cloud
        .points
        .iter()
        .zip(cloud.normals.iter().zip(&cloud.weights))
        .filter(|(q, (n, _))| q.distance(tip) <= 60.0 && n.dot(tip_normal) > 0.0)
        .fold(Vec3::ZERO, |a, (_, (n, w))| a + *n * *w);
    let forward = (mean_normal - m * mean_normal.dot(m))
        .normalized()
        .ok_or_else(|| Error::InvalidInput("face: no forward direction".into()))?;
    let up = forward.cross(m);
    let slab = MidlineSlab {
        cloud,
        tip,
        m,
        forward,
    };
    let height = |sign: f64| {
        let front = slab.front(up * sign, 10.0..26.0, 4.0, f64::INFINITY);
        (!front.is_empty()).then(|| front.iter().sum::<f64>() / front.len() as f64)
    };
    let rise = |sign: f64| profile_rise(&slab, up * sign);
    let sign = match (rise(1.0), rise(-1.0), height(1.0), height(-1.0)) {
        (Some(a), Some(b), ..) if (a - b).abs() >= MIN_RISE_GAP => (b - a).signum(),
        (.., Some(a), Some(b)) if b > a => -1.0,
        (.., None, Some(_)) => -1.0,
        _ => 1.0,
    };
    Ok(FaceFrame {
        origin: tip,
        left: m * sign,
        up: up * sign,
        forward,
    })
}

/// Difference (mm) between the rises of the profile above and below the tip
/// ([`profile_rise`]) that tells which way is up. Measured with 2 mm steps: above the tip
/// 0.0–0.2 mm on every shared face and statue but demosthenes (0.5); below it 2.1–4.7 on the
/// four ~1 mm scans, 2.1 on laurana, 2.9 on nefertiti, 3.2 on igea, 4.2 on demosthenes (the
/// side where the height rule had put up, its moustache standing forward), 1.2 on the range
/// map (a hole under its nose).
const MIN_RISE_GAP: f64 = 1.0;

/// The samples within 3 mm of the mirror plane (normal `m`) through the nose tip `tip`.
struct MidlineSlab<'a> {
    cloud: &'a Cloud,
    tip: Vec3,
    m: Vec3,
    forward: Vec3,
}

impl MidlineSlab<'_> {
    /// The front of the midline profile along `up`: per `step` mm of height over `heights`
    /// (from the tip), how far forward of the tip the front-most sample lies, among those at
    /// most `max_depth` behind it; heights without samples are left out.
    fn front(&self, up: Vec3, heights: Range<f64>, step: f64, max_depth: f64) -> Vec<f64> {
        let bins = ((heights.end - heights.start) / step).ceil() as usize;
        let mut front = vec![f64::NEG_INFINITY; bins];
        for q in &self.cloud.points {
            let d = *q - self.tip;
            let (y, z) = (d.dot(up), d.dot(self.forward));
            if d.dot(self.m).abs() <= 3.0 && heights.contains(&y) && z > -max_depth {
                let bin = &mut front[((y - heights.start) / step) as usize];
                *bin = bin.max(z);
            }
        }
        front.into_iter().filter(|z| z.is_finite()).collect()
    }
}

/// How far the midline profile comes forward again, summed, within 40 mm of the tip along
/// `up`: the front-most sample (at most 40 mm behind the tip, so not the back of a head)
/// per 2 mm of height ([`MidlineSlab::front`]), and the sum of its forward steps. `None` when
/// fewer than five steps have samples.
fn profile_rise(slab: &MidlineSlab, up: Vec3) -> Option<f64> {
    let profile = slab.front(up, 0.0..40.0, 2.0, 40.0);
    (profile.len() >= 6).then(|| profile.windows(2).map(|w| (w[1] - w[0]).max(0.0)).sum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{AnalyticSurface, Layout};

    #[test]
    fn a_registration_finished_later_ends_where_one_run_ends() {
        let ellipsoid = AnalyticSurface::Ellipsoid {
            a: 60.0,
            b: 80.0,
            c: 40.0,
        };
        let mesh = ellipsoid.mesh(5_000, Layout::Regular).mesh;
        let index = SurfaceIndex::new(&mesh);
        let samples: Vec<Vec3> = mesh.positions().iter().step_by(3).copied().collect();
        let tilted = Vec3::new(1.0, 25f64.to_radians().tan(), 0.2);
        let initial = Plane::new(Vec3::new(8.0, 0.0, 0.0), tilted).unwrap();
        let options = MirrorOptions::for_units(1.0);
        let whole = refine_mirror_plane_with(&mesh, &index, &samples, initial, &options).unwrap();
        assert!(whole.converged && whole.iterations > 3, "{whole:?}");
        let short = MirrorOptions {
            max_iterations: 3,
            ..options
        };
        let first = refine_mirror_plane_with(&mesh, &index, &samples, initial, &short).unwrap();
        assert!(!first.converged && first.iterations == 3);
        let finished = finish_refinement(&mesh, &index, &samples, first, &options);
        assert_eq!(finished, whole);
    }
}
