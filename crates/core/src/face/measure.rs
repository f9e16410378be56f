//! Anthropometric measurements between landmarks: geodesic and straight-line distances, the
//! geodesic path, and areas and volumes of left/right regions.
//!
//! # Distances
//! A [`Pair`] names two landmarks. For each pair [`measure`] reports
//! - `geodesic`: the surface distance by any [`Method`] (exact by default in the CLI), from the
//!   landmark's exact surface point (a landmark inside a face is used as that point, not as its
//!   nearest vertex; one over a hole, like the stomion of an open mouth, from the rim facing
//!   the other landmark: [`landmark_point`]);
//! - `path` and `path_length`: the shortest path found and the length of its polyline (equal
//!   to `geodesic` for the exact method up to rounding; a graph method's path is its own
//!   estimate);
//! - `euclidean`: the straight-line distance between the two surface points.
//!
//! A pair whose landmark is not in the set is reported with [`Status::Missing`], one whose
//! landmarks lie on different pieces of the mesh with [`Status::Unreachable`]; neither is
//! dropped. Pairs are grouped by their first landmark so that one geodesic computation serves
//! all pairs starting there.
//!
//! The default list ([`default_pairs`], Farkas 1994 names):
//!
//! | pair | from | to | meaning |
//! |---|---|---|---|
//! | `eye_fissure_r`, `_l` | `ex_r` | `en_r` | eye fissure length |
//! | `intercanthal` | `en_r` | `en_l` | intercanthal width |
//! | `biocular` | `ex_r` | `ex_l` | biocular width |
//! | `nose_width` | `al_r` | `al_l` | nose width |
//! | `mouth_width` | `ch_r` | `ch_l` | mouth width |
//! | `nasal_height` | `n` | `sn` | nasal height |
//! | `upper_lip_height` | `sn` | `sto` | upper lip height |
//! | `lower_vermilion_height` | `sto` | `li` | lower lip (vermilion) height |
//! | `lower_lip_chin_height` | `sto` | `gn` | lower lip and chin height |
//! | `lower_face_height` | `sn` | `gn` | lower face height |
//! | `ex_ch_r`, `_l` | `ex_r` | `ch_r` | exocanthion to cheilion |
//! | `en_ch_r`, `_l` | `en_r` | `ch_r` | endocanthion to cheilion |
//! | `prn_ch_r`, `_l` | `prn` | `ch_r` | nose tip to cheilion |
//! | `sn_ch_r`, `_l` | `sn` | `ch_r` | subnasale to cheilion |
//! | `ex_al_r`, `_l` | `ex_r` | `al_r` | exocanthion to alare |
//!
//! (Farkas's lower lip height ends at sublabiale, which is not among our landmarks; we give the
//! vermilion height `sto–li` and the lower lip with chin `sto–gn`.) The bilateral pairs
//! ([`default_bilateral_pairs`]) are the rows with a right and a left version.
//!
//! # Regions: geodesic discs
//! A [`RegionSpec`] is a pair of mirrored discs: the points of the surface within geodesic
//! radius `radius_mm` of a centre, the centre being the mean of the named landmarks of one side
//! snapped to the surface. The discs are clipped exactly along the linearly interpolated
//! distance level `d = r` inside each face, so their area changes continuously with the shape.
//! For each disc [`measure_regions`] gives
//! - `area`: the area of the clipped patch;
//! - `volume`: the volume between the patch and its base plane, positive where the surface
//!   stands out (along its normals) beyond the plane. The base plane passes through the rim's
//!   length-weighted centroid (the level line `d = r`) with the patch's mean unit normal (the
//!   normalised sum of its area vectors): a protrusion volume, rigid-motion invariant and
//!   mirrored with the disc.
//!
//! The discs are computed on the part of the mesh whose vertices lie within Euclidean distance
//! `r` + the mesh's longest edge of the centre ([`Part`]), which holds every face that meets
//! the ball of radius `r` and so every surface path of length `≤ r`.
//! A disc that reaches the mesh boundary is flagged `truncated`.
//!
//! Default regions ([`default_regions`]), radii in mm (converted with [`LandmarkSet::units`]):
//! `eye` (mean of `ex`, `en`; 12 mm), `ala` (`al`; 8 mm), `mouth_corner` (`ch`; 10 mm),
//! `cheek` (mean of `ex`, `ch`; 15 mm).

use std::collections::BTreeMap;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::face::landmark::{over_hole, LandmarkSet};
use crate::geodesic::{self, Method};
use crate::math::Vec3;
use crate::mesh::{Part, TriMesh};
use crate::spatial::SurfaceIndex;
use crate::surface_point::SurfacePoint;

/// Barycentric coordinates below this snap a landmark to an edge or vertex.
pub const SNAP_TOLERANCE: f64 = 1e-9;

/// Two landmarks to measure between.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Pair {
    /// The measurement's name (for example `mouth_width`).
    pub name: String,
    /// First landmark (the geodesic source).
    pub from: String,
    /// Second landmark.
    pub to: String,
}

impl Pair {
    /// A pair called `name` from `from` to `to`.
    pub fn new(name: &str, from: &str, to: &str) -> Pair {
        Pair {
            name: name.to_string(),
            from: from.to_string(),
            to: to.to_string(),
        }
    }

    /// Parses `from:to` or `name=from:to` (the name defaults to `from-to`).
    ///
    /// ```
    /// use trimetric::face::measure::Pair;
    /// assert_eq!(Pair::parse("w=ch_r:ch_l").unwrap(), Pair::new("w", "ch_r", "ch_l"));
    /// assert_eq!(Pair::parse("n:sn").unwrap().name, "n-sn");
    /// assert!(Pair::parse("n").is_err());
    /// ```
    pub fn parse(spec: &str) -> Result<Pair> {
        let (name, rest) = match spec.split_once('=') {
            Some((n, r)) => (Some(n.trim()), r),
            None => (None, spec),
        };
        let bad = || {
            Error::InvalidInput(format!(
                "pair '{spec}': expected FROM:TO or NAME=FROM:TO (landmark names)"
            ))
        };
        let (from, to) = rest.split_once(':').ok_or_else(bad)?;
        let (from, to) = (from.trim(), to.trim());
        if from.is_empty() || to.is_empty() || name.is_some_and(str::is_empty) {
            return Err(bad());
        }
        let name = name.map_or_else(|| format!("{from}-{to}"), str::to_string);
        Ok(Pair::new(&name, from, to))
    }

    /// The pair with `_r` and `_l` swapped in both landmark names and in its name.
    pub fn mirrored(&self) -> Pair {
        Pair {
            name: mirror_name(&self.name),
            from: mirror_name(&self.from),
            to: mirror_name(&self.to),
        }
    }
}

/// The mirror counterpart of a landmark or measurement name: a `_r` suffix becomes `_l` and
/// back; other names (midline landmarks) are their own mirror.
pub fn mirror_name(name: &str) -> String {
    if let Some(base) = name.strip_suffix("_r") {
        format!("{base}_l")
    } else if let Some(base) = name.strip_suffix("_l") {
        format!("{base}_r")
    } else {
        name.to_string()
    }
}

/// A measurement taken on both sides: `right` on the subject's right, `left` its mirror.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BilateralPair {
    /// Name without side (for example `ex_ch`).
    pub name: String,
    /// The right-side pair.
    pub right: Pair,
    /// The left-side pair.
    pub left: Pair,
}

impl BilateralPair {
    /// The bilateral pair `name` from its right-side landmarks; the left side is the mirror.
    pub fn from_right(name: &str, from: &str, to: &str) -> BilateralPair {
        let right = Pair::new(&format!("{name}_r"), from, to);
        BilateralPair {
            name: name.to_string(),
            left: right.mirrored(),
            right,
        }
    }
}

/// The bilateral pairs of the default list: `eye_fissure` (ex–en), `ex_ch`, `en_ch`,
/// `prn_ch`, `sn_ch`, `ex_al`.
pub fn default_bilateral_pairs() -> Vec<BilateralPair> {
    [
        ("eye_fissure", "ex_r", "en_r"),
        ("ex_ch", "ex_r", "ch_r"),
        ("en_ch", "en_r", "ch_r"),
        ("prn_ch", "prn", "ch_r"),
        ("sn_ch", "sn", "ch_r"),
        ("ex_al", "ex_r", "al_r"),
    ]
    .into_iter()
    .map(|(n, a, b)| BilateralPair::from_right(n, a, b))
    .collect()
}

/// The default Farkas-style list (see the module documentation): the midline and transverse
/// pairs, then each bilateral pair's right and left side.
pub fn default_pairs() -> Vec<Pair> {
    let mut pairs: Vec<Pair> = [
        ("intercanthal", "en_r", "en_l"),
        ("biocular", "ex_r", "ex_l"),
        ("nose_width", "al_r", "al_l"),
        ("mouth_width", "ch_r", "ch_l"),
        ("nasal_height", "n", "sn"),
        ("upper_lip_height", "sn", "sto"),
        ("lower_vermilion_height", "sto", "li"),
        ("lower_lip_chin_height", "sto", "gn"),
        ("lower_face_height", "sn", "gn"),
    ]
    .into_iter()
    .map(|(n, a, b)| Pair::new(n, a, b))
    .collect();
    for b in default_bilateral_pairs() {
        pairs.push(b.right);
        pairs.push(b.left);
    }
    pairs
}

/// Whether a measurement could be taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Measured.
    Ok,
    /// A landmark of the pair is not in the set.
    Missing,
    /// The landmarks lie on different connected pieces of the mesh.
    Unreachable,
}

impl Status {
    /// `ok`, `missing` or `unreachable`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Missing => "missing",
            Status::Unreachable => "unreachable",
        }
    }
}

/// One measured pair.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Measurement {
    /// The measurement's name.
    pub pair: String,
    /// First landmark.
    pub from: String,
    /// Second landmark.
    pub to: String,
    /// Whether it could be measured.
    pub status: Status,
    /// The pair's landmarks that are not in the set.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<String>,
    /// Geodesic distance (mesh units).
    pub geodesic: Option<f64>,
    /// Straight-line distance between the two surface points.
    pub euclidean: Option<f64>,
    /// Length of the returned path's polyline.
    pub path_length: Option<f64>,
    /// The path from `from` to `to`.
    pub path: Vec<Vec3>,
}

/// Where landmark `name` of `set` is measured from towards the landmark `partner`: its closest
/// surface point, simplified to an edge or vertex point within [`SNAP_TOLERANCE`]. A landmark
/// over a hole of the surface (its closest point is on the rim, away from it: the stomion of
/// an open mouth lies between the lips) is measured from the surface point nearest to it on
/// the side facing `partner` — the upper lip towards `sn`, the lower one towards `li` or `gn`;
/// from the nearer lip alone, the other lip's distances ran round the mouth corner (the
/// upper lip height of the smiling stfaces scan was 82 mm, its straight line 26 mm).
pub fn landmark_point(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    set: &LandmarkSet,
    name: &str,
    partner: &str,
) -> Result<SurfacePoint> {
    let (Some(p), Some(q)) = (set.position(name), set.position(partner)) else {
        return Err(Error::InvalidInput(format!(
            "landmark {name} or {partner} is missing"
        )));
    };
    let unplaced = || {
        Error::InvalidInput(format!(
            "landmark {name}: position {:?} cannot be put on the surface",
            p.to_array()
        ))
    };
    let hit = index.closest_point(mesh, p).ok_or_else(unplaced)?;
    if !over_hole(mesh, &hit) {
        return Ok(hit.surface_point(mesh, SNAP_TOLERANCE));
    }
    let facing = index
        .closest_point_toward(mesh, p, q)
        .ok_or_else(unplaced)?;
    Ok(facing.surface_point(mesh, SNAP_TOLERANCE))
}

/// Measures `pairs` between the landmarks of `set` on `mesh` with `method` (see the module
/// documentation). One geodesic computation per distinct first point.
pub fn measure(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    set: &LandmarkSet,
    pairs: &[Pair],
    method: &Method,
) -> Result<Vec<Measurement>> {
    let mut ends: Vec<Option<(SurfacePoint, SurfacePoint)>> = Vec::with_capacity(pairs.len());
    let mut out: Vec<Measurement> = Vec::with_capacity(pairs.len());
    for p in pairs {
        let missing: Vec<String> = [&p.from, &p.to]
            .into_iter()
            .filter(|n| set.get(n).is_none())
            .cloned()
            .collect();
        ends.push(if missing.is_empty() {
            Some((
                landmark_point(mesh, index, set, &p.from, &p.to)?,
                landmark_point(mesh, index, set, &p.to, &p.from)?,
            ))
        } else {
            None
        });
        out.push(Measurement {
            pair: p.name.clone(),
            from: p.from.clone(),
            to: p.to.clone(),
            status: if missing.is_empty() {
                Status::Ok
            } else {
                Status::Missing
            },
            missing,
            geodesic: None,
            euclidean: None,
            path_length: None,
            path: Vec::new(),
        });
    }
    // Pairs grouped by their first point, each group with its distinct targets.
    let mut groups: Vec<(SurfacePoint, Vec<SurfacePoint>, Vec<usize>)> = Vec::new();
    for (i, end) in ends.iter().enumerate() {
        let Some((from, to)) = *end else { continue };
        let g = match groups.iter().position(|g| g.0 == from) {
            Some(g) => g,
            None => {
                groups.push((from, Vec::new(), Vec::new()));
                groups.len() - 1
            }
        };
        if !groups[g].1.contains(&to) {
            groups[g].1.push(to);
        }
        groups[g].2.push(i);
    }
    // The sources are independent: solve them in parallel, then fill in the pairs.
    let solved = groups
        .par_iter()
        .map(|(source, targets, _)| geodesic::solve(mesh, method, &[*source], targets))
        .collect::<Result<Vec<_>>>()?;
    for ((source, targets, members), g) in groups.iter().zip(solved) {
        for &i in members {
            let to = ends[i].expect("grouped pairs have ends").1;
            let k = targets
                .iter()
                .position(|t| *t == to)
                .expect("every target is listed");
            let m = &mut out[i];
            let a = source.position(mesh);
            let b = to.position(mesh);
            m.euclidean = Some(a.distance(b));
            match (g.target_distances[k], &g.paths[k]) {
                (Some(d), path) => {
                    m.geodesic = Some(d);
                    if let Some(path) = path {
                        let mut positions = path.positions(mesh);
                        // Paths run from the target to the source.
                        positions.reverse();
                        m.path_length = Some(path.length(mesh));
                        m.path = positions;
                    } else if d == 0.0 {
                        m.path_length = Some(0.0);
                        m.path = vec![a];
                    }
                }
                (None, _) => m.status = Status::Unreachable,
            }
        }
    }
    Ok(out)
}

/// A pair of mirrored geodesic discs (see the module documentation).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RegionSpec {
    /// The region's name (for example `cheek`).
    pub name: String,
    /// Landmarks whose mean, snapped to the surface, is the right disc's centre.
    pub right: Vec<String>,
    /// The same for the left disc (normally the mirror names of `right`).
    pub left: Vec<String>,
    /// Geodesic radius in mm.
    pub radius_mm: f64,
}

impl RegionSpec {
    /// The region `name` around the mean of the right-side `landmarks` and its mirror.
    pub fn from_right(name: &str, landmarks: &[&str], radius_mm: f64) -> RegionSpec {
        RegionSpec {
            name: name.to_string(),
            right: landmarks.iter().map(|s| s.to_string()).collect(),
            left: landmarks.iter().map(|s| mirror_name(s)).collect(),
            radius_mm,
        }
    }
}

/// The default regions: `eye` (ex, en; 12 mm), `ala` (al; 8 mm), `mouth_corner` (ch; 10 mm),
/// `cheek` (ex, ch; 15 mm).
pub fn default_regions() -> Vec<RegionSpec> {
    vec![
        RegionSpec::from_right("eye", &["ex_r", "en_r"], 12.0),
        RegionSpec::from_right("ala", &["al_r"], 8.0),
        RegionSpec::from_right("mouth_corner", &["ch_r"], 10.0),
        RegionSpec::from_right("cheek", &["ex_r", "ch_r"], 15.0),
    ]
}

/// One geodesic disc.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Disc {
    /// The centre on the surface.
    pub centre: Vec3,
    /// Geodesic radius (mesh units).
    pub radius: f64,
    /// Area of the patch.
    pub area: f64,
    /// Protrusion volume above the base plane (see the module documentation).
    pub volume: f64,
    /// Whether the disc reaches the mesh boundary.
    pub truncated: bool,
    /// Per-vertex integration weights: `Σ w_v g_v` is the integral over the patch of the
    /// linear interpolation of a vertex field `g` (the weights sum to `area`).
    #[serde(skip)]
    pub weights: Vec<(u32, f64)>,
}

impl Disc {
    /// The area-weighted mean of a vertex field over the disc, skipping vertices where
    /// `value` is `None`; `None` when nothing remains.
    pub fn mean(&self, value: impl Fn(u32) -> Option<f64>) -> Option<f64> {
        let (mut sum, mut weight) = (0.0, 0.0);
        for &(v, w) in &self.weights {
            if let Some(x) = value(v).filter(|x| x.is_finite()) {
                sum += w * x;
                weight += w;
            }
        }
        (weight > 0.0).then(|| sum / weight)
    }
}

/// The discs of one region; a side is `None` when one of its landmarks is missing.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RegionMeasurement {
    /// The region's name.
    pub name: String,
    /// The disc on the subject's right.
    pub right: Option<Disc>,
    /// The disc on the subject's left.
    pub left: Option<Disc>,
    /// Landmarks of the region that are not in the set.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<String>,
}

/// Measures the mirrored discs of `regions` (see the module documentation).
pub fn measure_regions(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    set: &LandmarkSet,
    regions: &[RegionSpec],
    method: &Method,
) -> Result<Vec<RegionMeasurement>> {
    let scale = 1.0 / (set.units.millimetres() * set.scale);
    regions
        .par_iter()
        .map(|r| {
            if !(r.radius_mm.is_finite() && r.radius_mm > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "region {}: the radius must be positive, got {}",
                    r.name, r.radius_mm
                )));
            }
            let mut missing = Vec::new();
            let mut side = |names: &[String]| -> Result<Option<Disc>> {
                let found: Vec<Vec3> = names.iter().filter_map(|n| set.position(n)).collect();
                missing.extend(names.iter().filter(|n| set.get(n).is_none()).cloned());
                if found.len() < names.len() || found.is_empty() {
                    return Ok(None);
                }
                let mean = found.iter().fold(Vec3::new(0.0, 0.0, 0.0), |a, &b| a + b)
                    * (1.0 / found.len() as f64);
                geodesic_disc(mesh, index, mean, r.radius_mm * scale, method).map(Some)
            };
            let right = side(&r.right)?;
            let left = side(&r.left)?;
            Ok(RegionMeasurement {
                name: r.name.clone(),
                right,
                left,
                missing,
            })
        })
        .collect()
}

/// The geodesic disc of radius `radius` around the surface point closest to `centre`.
pub fn geodesic_disc(
    mesh: &TriMesh,
    index: &SurfaceIndex,
    centre: Vec3,
    radius: f64,
    method: &Method,
) -> Result<Disc> {
    let hit = index.closest_point(mesh, centre).ok_or_else(|| {
        Error::InvalidInput("a region centre cannot be put on the surface".to_string())
    })?;
    let c = hit.point;
    // The part of the mesh that holds every path of length <= radius from c: the faces that
    // meet the ball of that radius have their corners within one edge length of it.
    let conn = mesh.connectivity();
    let longest = mesh.longest_edge_length();
    let near: Vec<u32> = (0..mesh.vertex_count() as u32)
        .filter(|&v| !conn.is_unused_vertex(v) && mesh.position(v).distance(c) <= radius + longest)
        .collect();
    let part = Part::new(mesh, &near)?;
    let (sub, old_id) = (part.mesh(), part.whole_vertices());
    let sub_index = SurfaceIndex::new(sub);
    let start = sub_index
        .closest_point(sub, c)
        .ok_or_else(|| Error::InvalidInput("empty region".to_string()))?
        .surface_point(sub, SNAP_TOLERANCE);
    let g = geodesic::solve(sub, method, &[start], &[])?;
    let d = g.field.as_slice();
    let mut weights: BTreeMap<u32, f64> = BTreeMap::new();
    let (mut area, mut normal_sum) = (0.0, Vec3::new(0.0, 0.0, 0.0));
    let (mut rim_sum, mut rim_len) = (Vec3::new(0.0, 0.0, 0.0), 0.0);
    // Fan triangles of the clipped patches, kept for the volume.
    let mut fans: Vec<[Vec3; 3]> = Vec::new();
    for (f, tri) in sub.faces().iter().enumerate() {
        let level = tri.map(|v| d[v as usize] - radius);
        if level.iter().any(|l| !l.is_finite()) || level.iter().all(|&l| l > 0.0) {
            continue;
        }
        let corners = sub.triangle(f as u32);
        let polygon = clip(level);
        let pos = |b: &[f64; 3]| corners[0] * b[0] + corners[1] * b[1] + corners[2] * b[2];
        let rim: Vec<Vec3> = polygon
            .iter()
            .filter(|(_, on_rim)| *on_rim)
            .map(|(b, _)| pos(b))
            .collect();
        if rim.len() == 2 {
            let len = rim[0].distance(rim[1]);
            rim_sum += (rim[0] + rim[1]) * (0.5 * len);
            rim_len += len;
        }
        for k in 1..polygon.len().saturating_sub(1) {
            let (b0, b1, b2) = (&polygon[0].0, &polygon[k].0, &polygon[k + 1].0);
            let p = [pos(b0), pos(b1), pos(b2)];
            let av = (p[1] - p[0]).cross(p[2] - p[0]) * 0.5;
            let a = av.norm();
            area += a;
            normal_sum += av;
            for (j, &v) in tri.iter().enumerate() {
                *weights.entry(old_id[v as usize]).or_default() +=
                    a * (b0[j] + b1[j] + b2[j]) / 3.0;
            }
            fans.push(p);
        }
    }
    let truncated = (0..sub.vertex_count() as u32)
        .any(|v| d[v as usize] < radius && conn.is_boundary_vertex(old_id[v as usize]));
    let base = if rim_len > 0.0 {
        rim_sum * (1.0 / rim_len)
    } else {
        c
    };
    let volume = match normal_sum.normalized() {
        Some(n) => fans
            .iter()
            .map(|p| {
                let av = (p[1] - p[0]).cross(p[2] - p[0]) * 0.5;
                let h = p.iter().map(|q| (*q - base).dot(n)).sum::<f64>() / 3.0;
                av.dot(n) * h
            })
            .sum(),
        None => 0.0,
    };
    Ok(Disc {
        centre: c,
        radius,
        area,
        volume,
        truncated,
        weights: weights.into_iter().collect(),
    })
}

/// The part of a triangle where the linear function with corner values `level` is `≤ 0`, as
/// barycentric points in order, each flagged when it lies on the level line (`= 0`).
fn clip(level: [f64; 3]) -> Vec<([f64; 3], bool)> {
    let corner = |i: usize| {
        let mut b = [0.0; 3];
        b[i] = 1.0;
        b
    };
    let mut out = Vec::with_capacity(4);
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (li, lj) = (level[i], level[j]);
        if li <= 0.0 {
            out.push((corner(i), li == 0.0));
        }
        if (li < 0.0 && lj > 0.0) || (li > 0.0 && lj < 0.0) {
            let t = li / (li - lj);
            let mut b = [0.0; 3];
            b[i] = 1.0 - t;
            b[j] = t;
            out.push((b, true));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_negative_part() {
        assert_eq!(clip([-1.0, -1.0, -1.0]).len(), 3);
        let p = clip([-1.0, 1.0, 1.0]);
        assert_eq!(p.len(), 3);
        assert_eq!(p[1].0, [0.5, 0.5, 0.0]);
        assert_eq!(clip([-1.0, -1.0, 1.0]).len(), 4);
    }

    #[test]
    fn a_flat_disc_has_the_area_of_a_circle_and_no_volume() {
        let mesh = crate::shapes::plane_grid(80, 80, 40.0, 40.0);
        let index = SurfaceIndex::new(&mesh);
        let disc = geodesic_disc(
            &mesh,
            &index,
            Vec3::new(0.1, 0.0, 0.0),
            10.0,
            &Method::Exact,
        )
        .unwrap();
        let circle = std::f64::consts::PI * 100.0;
        assert!((disc.area - circle).abs() < 0.01 * circle, "{}", disc.area);
        assert!(disc.volume.abs() < 1e-9);
        assert!(!disc.truncated);
        let w: f64 = disc.weights.iter().map(|x| x.1).sum();
        assert!((w - disc.area).abs() < 1e-9);
    }
}
