//! Per-vertex curvature results, derived quantities and the convex/concave/saddle classes.

use crate::math::Vec3;

/// Principal curvatures at one vertex.
///
/// Sign convention: a normal curvature is positive where the surface bends away from the
/// (outward) vertex normal, so a sphere with outward normals has `k1 = k2 = 1/r > 0`. The
/// orientation is taken from the mesh's faces (counter-clockwise seen from outside).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct VertexCurvature {
    /// Maximal principal curvature (`k1 ≥ k2`).
    pub k1: f64,
    /// Minimal principal curvature.
    pub k2: f64,
    /// Unit tangent directions of `k1` and `k2`, when the method gives them.
    pub directions: Option<[Vec3; 2]>,
    /// The unit normal the curvatures refer to.
    pub normal: Vec3,
}

impl VertexCurvature {
    /// Mean curvature `H = (k1 + k2) / 2`.
    pub fn mean(&self) -> f64 {
        0.5 * (self.k1 + self.k2)
    }

    /// Gaussian curvature `K = k1 k2`.
    pub fn gauss(&self) -> f64 {
        self.k1 * self.k2
    }

    /// Koenderink's shape index in [-1, 1] with our sign convention: +1 a convex cap
    /// (sphere), 0.5 a convex ridge (cylinder), 0 a symmetric saddle, -1 a concave cup; 0
    /// where the surface is planar.
    pub fn shape_index(&self) -> f64 {
        std::f64::consts::FRAC_2_PI * (self.k1 + self.k2).atan2(self.k1 - self.k2)
    }

    /// Whether every number in the estimate is finite (the estimators never return others).
    pub(crate) fn is_finite(&self) -> bool {
        self.k1.is_finite()
            && self.k2.is_finite()
            && self.normal.is_finite()
            && self
                .directions
                .is_none_or(|[d1, d2]| d1.is_finite() && d2.is_finite())
    }

    /// Koenderink's curvedness `sqrt((k1² + k2²) / 2)`, the amount of bending.
    pub fn curvedness(&self) -> f64 {
        (0.5 * (self.k1 * self.k1 + self.k2 * self.k2)).sqrt()
    }

    /// The vertex's class for a flatness threshold `flat` (curvatures with `|k| < flat`
    /// count as zero).
    pub fn class(&self, flat: f64) -> Class {
        let bends_out = self.k1 >= flat;
        let bends_in = self.k2 <= -flat;
        match (bends_out, bends_in) {
            (true, true) => Class::Saddle,
            (true, false) => Class::Convex,
            (false, true) => Class::Concave,
            (false, false) => Class::Flat,
        }
    }
}

/// Local shape class from the signs of the principal curvatures.
///
/// With `t` the flatness threshold: saddle when `k1 ≥ t` and `k2 ≤ -t`; convex when only
/// `k1 ≥ t` (this includes ridges such as a cylinder, `k2 ≈ 0`); concave when only
/// `k2 ≤ -t`; flat when `|k1|, |k2| < t`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Class {
    /// `++`: bends away from the normal in every direction (a cap or a ridge).
    Convex,
    /// `--`: bends towards the normal in every direction (a cup or a valley).
    Concave,
    /// `-+`: bends both ways.
    Saddle,
    /// Curvatures below the threshold.
    Flat,
}

impl Class {
    /// All classes; `class as usize` is the position in this list.
    pub const ALL: [Class; 4] = [Class::Convex, Class::Concave, Class::Saddle, Class::Flat];

    /// Lower-case name used in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Class::Convex => "convex",
            Class::Concave => "concave",
            Class::Saddle => "saddle",
            Class::Flat => "flat",
        }
    }
}

/// Default flatness threshold for a mesh: curvature radii longer than twice the bounding-box
/// diagonal count as flat. Scale-aware: the same face in millimetres or metres gets the same
/// classes.
pub fn default_flat_threshold(bbox_diagonal: f64) -> f64 {
    if bbox_diagonal > 0.0 && bbox_diagonal.is_finite() {
        0.5 / bbox_diagonal
    } else {
        0.0
    }
}

/// Facts about how one vertex's estimate was obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Flags(u8);

impl Flags {
    /// The vertex lies on a boundary (hole or scan border).
    pub const BOUNDARY: Flags = Flags(1);
    /// The neighbourhood reached a boundary, so it is one-sided.
    pub const TRUNCATED: Flags = Flags(2);
    /// The fit used fewer samples than the method asks for (less reliable).
    pub const FEW_POINTS: Flags = Flags(4);
    /// No estimate: too few points, a degenerate neighbourhood or no normal.
    pub const MISSING: Flags = Flags(8);

    const NAMES: [(Flags, &'static str); 4] = [
        (Flags::BOUNDARY, "boundary"),
        (Flags::TRUNCATED, "truncated"),
        (Flags::FEW_POINTS, "few_points"),
        (Flags::MISSING, "missing"),
    ];

    /// No flag set.
    pub const fn empty() -> Flags {
        Flags(0)
    }

    /// Whether every flag of `other` is set.
    pub fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Sets the flags of `other`.
    pub fn insert(&mut self, other: Flags) {
        self.0 |= other.0;
    }

    /// The flag bits (boundary 1, truncated 2, few_points 4, missing 8).
    pub fn bits(self) -> u8 {
        self.0
    }

    /// `"ok"`, or the set flags joined by `+` (e.g. `boundary+truncated`).
    pub fn label(self) -> String {
        let names: Vec<&str> = Self::NAMES
            .iter()
            .filter(|(f, _)| self.contains(*f))
            .map(|(_, n)| *n)
            .collect();
        if names.is_empty() {
            "ok".to_owned()
        } else {
            names.join("+")
        }
    }
}

impl std::ops::BitOr for Flags {
    type Output = Flags;
    fn bitor(self, o: Flags) -> Flags {
        Flags(self.0 | o.0)
    }
}

/// Curvature of every vertex of a mesh.
#[derive(Clone, Debug)]
pub struct CurvatureField {
    /// One entry per vertex; `None` where no estimate was possible (see [`Flags::MISSING`]).
    pub values: Vec<Option<VertexCurvature>>,
    /// One entry per vertex.
    pub flags: Vec<Flags>,
}

impl CurvatureField {
    /// A field of `n` vertices with no estimates yet.
    pub fn missing(n: usize) -> Self {
        CurvatureField {
            values: vec![None; n],
            flags: vec![Flags::MISSING; n],
        }
    }

    /// Builds a field from per-vertex estimates, setting [`Flags::MISSING`] where `None`.
    pub fn from_parts(values: Vec<Option<VertexCurvature>>, mut flags: Vec<Flags>) -> Self {
        for (v, f) in values.iter().zip(flags.iter_mut()) {
            if v.is_none() {
                f.insert(Flags::MISSING);
            }
        }
        CurvatureField { values, flags }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the field has no vertices.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Number of vertices without an estimate.
    pub fn missing_count(&self) -> usize {
        self.values.iter().filter(|v| v.is_none()).count()
    }

    /// The class of each vertex (`None` where missing).
    pub fn classes(&self, flat: f64) -> Vec<Option<Class>> {
        self.values
            .iter()
            .map(|v| v.map(|c| c.class(flat)))
            .collect()
    }

    /// Number of vertices per class, in the order of [`Class::ALL`].
    pub fn class_counts(&self, flat: f64) -> [usize; 4] {
        let mut counts = [0; 4];
        for class in self.classes(flat).into_iter().flatten() {
            counts[class as usize] += 1;
        }
        counts
    }
}
