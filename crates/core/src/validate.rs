//! Finding what is wrong with a mesh.
//!
//! [`validate`] measures the mesh (counts, topology, area, edge length, bounding box) and lists
//! its problems, each with a count and up to [`MAX_EXAMPLES`] example elements so that a user
//! can find them. Algorithms rely on a mesh without `error` or `warning` problems; run
//! [`repair`](crate::repair::repair) for those that can be fixed safely.

use std::collections::HashMap;

use serde::Serialize;

use crate::math::{Aabb, Vec3};
use crate::mesh::TriMesh;
use crate::repair::orientation;

/// At most this many examples are listed per problem.
pub const MAX_EXAMPLES: usize = 10;

/// Faces whose smallest interior angle is below this (in degrees) are reported as needles.
pub const NEEDLE_ANGLE_DEGREES: f64 = 1.0;

/// A face counts as zero-area when twice its area is below this fraction of its longest edge
/// squared (its smallest angle is then below about 1e-10 radians).
pub const ZERO_AREA_RELATIVE: f64 = 1e-10;

/// What kind of problem was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// The mesh has no faces.
    NoFaces,
    /// Vertices with a NaN or infinite coordinate.
    NonFiniteCoordinates,
    /// Faces that name the same vertex twice.
    RepeatedIndexFaces,
    /// Faces of (numerically) zero area with three distinct vertices.
    ZeroAreaFaces,
    /// Faces with an interior angle below [`NEEDLE_ANGLE_DEGREES`].
    NeedleFaces,
    /// Faces with the same three vertices as an earlier face (in any order).
    DuplicateFaces,
    /// Vertices at exactly the position of an earlier vertex and joined to it by a coincident
    /// edge, so that welding them connects faces (triangle soups, unwelded STL).
    DuplicateVertices,
    /// Vertices no face uses.
    UnusedVertices,
    /// Edges shared by more than two faces.
    NonManifoldEdges,
    /// Edges whose two faces traverse them in the same direction.
    InconsistentOrientation,
    /// Components that cannot be oriented consistently (Möbius-like).
    NonOrientableComponents,
    /// Vertices whose faces form more than one fan (bow-ties, where boundary loops touch).
    NonManifoldVertices,
    /// The surface has boundary loops (holes or an open rim: normal for scans).
    BoundaryLoops,
    /// The surface has more than one connected component.
    MultipleComponents,
}

/// How much a problem matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// Worth knowing; algorithms handle it (boundaries, several components).
    Note,
    /// Algorithms may misbehave; [`repair`](crate::repair::repair) fixes most of these.
    Warning,
    /// The mesh cannot be measured as it is.
    Error,
}

/// The kind of element an example refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// Examples are vertex indices.
    Vertex,
    /// Examples are face indices.
    Face,
    /// Examples are edges given by their two vertex indices.
    Edge,
}

/// An example element: a vertex or face index, or an edge as a vertex pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum Example {
    /// A vertex or face index.
    Index(u32),
    /// An edge by its end vertices.
    Edge([u32; 2]),
}

/// One kind of problem, how often it occurs, and where.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Problem {
    /// What is wrong.
    pub kind: ProblemKind,
    /// How many elements are affected.
    pub count: usize,
    /// Up to [`MAX_EXAMPLES`] affected elements.
    pub examples: Vec<Example>,
    /// What the examples are.
    pub element: ElementKind,
    /// How much it matters.
    pub severity: Severity,
    /// A sentence for people.
    pub description: String,
}

/// Measurements and problems of a mesh.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Number of vertices, including unused ones.
    pub vertices: usize,
    /// Number of faces.
    pub faces: usize,
    /// Number of undirected edges.
    pub edges: usize,
    /// Connected components (faces sharing a vertex are connected).
    pub components: usize,
    /// Number of boundary loops.
    pub boundary_loops: usize,
    /// Number of boundary edges.
    pub boundary_edges: usize,
    /// V − E + F over used vertices and faces without repeated indices.
    pub euler_characteristic: i64,
    /// Total genus, when the mesh is an orientable manifold:
    /// `(2 · components − χ − boundary loops) / 2`.
    pub genus: Option<i64>,
    /// True when there are no boundary edges and every edge has exactly two faces.
    pub closed: bool,
    /// Total area in squared file units.
    pub area: f64,
    /// Mean edge length in file units.
    pub mean_edge_length: f64,
    /// Bounding box of the finite vertex positions (`None` for an empty mesh).
    pub bbox: Option<Aabb>,
    /// Everything found, most severe first.
    pub problems: Vec<Problem>,
}

impl Report {
    /// The problem of the given kind, if found.
    pub fn problem(&self, kind: ProblemKind) -> Option<&Problem> {
        self.problems.iter().find(|p| p.kind == kind)
    }

    /// True when no problem is a warning or an error.
    pub fn is_clean(&self) -> bool {
        self.problems.iter().all(|p| p.severity == Severity::Note)
    }
}

/// Measures a mesh and lists its problems.
///
/// ```
/// use trimetric::{TriMesh, Vec3, validate::{validate, ProblemKind}};
/// let p = vec![Vec3::new(0., 0., 0.), Vec3::new(1., 0., 0.), Vec3::new(0., 1., 0.)];
/// let mesh = TriMesh::new(p, vec![[0, 1, 2], [0, 2, 1]]).unwrap();
/// let report = validate(&mesh);
/// assert_eq!(report.problem(ProblemKind::DuplicateFaces).unwrap().count, 1);
/// ```
pub fn validate(mesh: &TriMesh) -> Report {
    let conn = mesh.connectivity();
    let loops = conn.boundary_loops();
    let components = conn.components();
    let boundary_edges = (0..conn.edge_count() as u32)
        .filter(|&e| conn.is_boundary_edge(e))
        .count();
    let chi = conn.euler_characteristic();
    let mut problems = Vec::new();
    let mut add = |kind, element, (ids, count): (Vec<u32>, usize)| {
        if count > 0 {
            let examples = ids
                .into_iter()
                .map(|i| match element {
                    ElementKind::Edge => Example::Edge(conn.edge_vertices(i)),
                    _ => Example::Index(i),
                })
                .collect();
            problems.push(problem(kind, element, count, examples));
        }
    };
    let vertices = 0..mesh.vertex_count() as u32;
    let faces = 0..mesh.face_count() as u32;
    let edges = 0..conn.edge_count() as u32;

    if mesh.face_count() == 0 {
        add(ProblemKind::NoFaces, ElementKind::Face, (vec![], 1));
    }
    let non_finite = find(vertices.clone(), |&v| !mesh.position(v).is_finite());
    add(
        ProblemKind::NonFiniteCoordinates,
        ElementKind::Vertex,
        non_finite,
    );
    let repeated = find(faces.clone(), |&f| {
        has_repeated_index(mesh.faces()[f as usize])
    });
    add(ProblemKind::RepeatedIndexFaces, ElementKind::Face, repeated);
    let shape = face_shapes(mesh);
    let zero = find(faces.clone(), |&f| shape[f as usize] == FaceShape::ZeroArea);
    add(ProblemKind::ZeroAreaFaces, ElementKind::Face, zero);
    let needle = find(faces.clone(), |&f| shape[f as usize] == FaceShape::Needle);
    add(ProblemKind::NeedleFaces, ElementKind::Face, needle);
    let first_face = duplicate_faces(mesh.faces());
    let dup_faces = find(faces, |&f| first_face[f as usize] != f);
    add(ProblemKind::DuplicateFaces, ElementKind::Face, dup_faces);
    let weld = weld_targets(mesh.positions(), mesh.faces());
    let dup_vertices = find(vertices.clone(), |&v| weld[v as usize] != v);
    add(
        ProblemKind::DuplicateVertices,
        ElementKind::Vertex,
        dup_vertices,
    );
    let unused = find(vertices.clone(), |&v| conn.is_unused_vertex(v));
    add(ProblemKind::UnusedVertices, ElementKind::Vertex, unused);
    let non_manifold = find(edges.clone(), |&e| conn.edge_face_count(e) > 2);
    let non_manifold_count = non_manifold.1;
    add(
        ProblemKind::NonManifoldEdges,
        ElementKind::Edge,
        non_manifold,
    );
    let flipped = find(edges, |&e| {
        conn.edge_face_count(e) == 2 && !conn.is_consistently_oriented_edge(e)
    });
    add(
        ProblemKind::InconsistentOrientation,
        ElementKind::Edge,
        flipped,
    );
    let orient = orientation::propagate(mesh);
    let conflicts = orient
        .conflict_faces
        .iter()
        .take(MAX_EXAMPLES)
        .copied()
        .collect();
    add(
        ProblemKind::NonOrientableComponents,
        ElementKind::Face,
        (conflicts, orient.non_orientable_components),
    );
    let fans = find(vertices, |&v| conn.fan_count(v) > 1);
    let fan_count_vertices = fans.1;
    add(ProblemKind::NonManifoldVertices, ElementKind::Vertex, fans);
    let loop_starts = loops
        .iter()
        .take(MAX_EXAMPLES)
        .map(|l| conn.origin(l[0]))
        .collect();
    add(
        ProblemKind::BoundaryLoops,
        ElementKind::Vertex,
        (loop_starts, loops.len()),
    );
    if components.count() > 1 {
        let small = (1..components.count() as u32)
            .filter_map(|c| components.face_component.iter().position(|&x| x == c))
            .take(MAX_EXAMPLES)
            .map(|f| f as u32)
            .collect();
        add(
            ProblemKind::MultipleComponents,
            ElementKind::Face,
            (small, components.count()),
        );
    }
    problems.sort_by_key(|p| std::cmp::Reverse(p.severity));

    let manifold = non_manifold_count == 0
        && orient.non_orientable_components == 0
        && fan_count_vertices == 0
        && mesh.face_count() > 0;
    let genus = manifold.then(|| (2 * components.count() as i64 - chi - loops.len() as i64) / 2);
    Report {
        vertices: mesh.vertex_count(),
        faces: mesh.face_count(),
        edges: conn.edge_count(),
        components: components.count(),
        boundary_loops: loops.len(),
        boundary_edges,
        euler_characteristic: chi,
        genus,
        closed: boundary_edges == 0 && non_manifold_count == 0 && mesh.face_count() > 0,
        area: mesh.area(),
        mean_edge_length: mesh.mean_edge_length(),
        bbox: mesh.bounding_box(),
        problems,
    }
}

/// The first [`MAX_EXAMPLES`] elements matching `pred`, and how many match.
fn find(range: std::ops::Range<u32>, pred: impl Fn(&u32) -> bool) -> (Vec<u32>, usize) {
    let mut examples = Vec::new();
    let mut count = 0;
    for i in range.filter(|i| pred(i)) {
        if examples.len() < MAX_EXAMPLES {
            examples.push(i);
        }
        count += 1;
    }
    (examples, count)
}

fn problem(
    kind: ProblemKind,
    element: ElementKind,
    count: usize,
    examples: Vec<Example>,
) -> Problem {
    use ProblemKind::*;
    let (severity, description) = match kind {
        NoFaces => (Severity::Error, "the mesh has no faces".to_string()),
        NonFiniteCoordinates => (
            Severity::Error,
            "vertices with NaN or infinite coordinates".into(),
        ),
        RepeatedIndexFaces => (
            Severity::Warning,
            "faces that name the same vertex twice".into(),
        ),
        ZeroAreaFaces => (Severity::Warning, "faces of zero area".into()),
        NeedleFaces => (
            Severity::Note,
            format!("faces with an angle below {NEEDLE_ANGLE_DEGREES} degree (slivers)"),
        ),
        DuplicateFaces => (Severity::Warning, "faces repeating an earlier face".into()),
        DuplicateVertices => (
            Severity::Warning,
            "vertices that should be welded to an earlier vertex at the same position".into(),
        ),
        UnusedVertices => (Severity::Warning, "vertices that no face uses".into()),
        NonManifoldEdges => (
            Severity::Error,
            "edges shared by more than two faces".into(),
        ),
        InconsistentOrientation => (
            Severity::Warning,
            "edges whose two faces disagree about orientation".into(),
        ),
        NonOrientableComponents => (Severity::Error, "components that cannot be oriented".into()),
        NonManifoldVertices => (
            Severity::Warning,
            "vertices where separate fans of faces meet (bow-ties)".into(),
        ),
        BoundaryLoops => (Severity::Note, "boundary loops (holes or open rims)".into()),
        MultipleComponents => (Severity::Note, "connected components".into()),
    };
    Problem {
        kind,
        count,
        examples,
        element,
        severity,
        description,
    }
}

/// True when a face names one vertex twice.
pub fn has_repeated_index([a, b, c]: [u32; 3]) -> bool {
    a == b || b == c || a == c
}

/// Geometric quality class of a face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FaceShape {
    Good,
    Needle,
    ZeroArea,
    /// Repeated indices or non-finite corners: not a triangle at all.
    Invalid,
}

/// Classifies a triangle by area and smallest angle.
pub(crate) fn face_shape(p: [Vec3; 3]) -> FaceShape {
    if !p.iter().all(|q| q.is_finite()) {
        return FaceShape::Invalid;
    }
    let e = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    let longest = e.iter().map(|x| x.norm_squared()).fold(0.0, f64::max);
    let twice_area = e[0].cross(-e[2]).norm();
    if longest == 0.0 || twice_area <= ZERO_AREA_RELATIVE * longest {
        return FaceShape::ZeroArea;
    }
    let min_angle = (0..3)
        .map(|i| crate::geometry::angle_between(e[i], -e[(i + 2) % 3]))
        .fold(f64::INFINITY, f64::min);
    if min_angle.to_degrees() < NEEDLE_ANGLE_DEGREES {
        FaceShape::Needle
    } else {
        FaceShape::Good
    }
}

fn face_shapes(mesh: &TriMesh) -> Vec<FaceShape> {
    use rayon::prelude::*;
    (0..mesh.face_count() as u32)
        .into_par_iter()
        .map(|f| {
            if has_repeated_index(mesh.faces()[f as usize]) {
                FaceShape::Invalid
            } else {
                face_shape(mesh.triangle(f))
            }
        })
        .collect()
}

/// For each face, the first face with the same vertex set (itself if none came earlier).
pub(crate) fn duplicate_faces(faces: &[[u32; 3]]) -> Vec<u32> {
    let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(faces.len());
    faces
        .iter()
        .enumerate()
        .map(|(f, t)| {
            let mut key = *t;
            key.sort_unstable();
            *first.entry(key).or_insert(f as u32)
        })
        .collect()
}

/// For each vertex, the vertex it should be welded into (itself if none): the lowest-numbered
/// vertex at exactly the same position that it is joined to by a coincident edge (two faces
/// with edges between the same two positions). Coincident vertices whose faces share no such
/// edge stay apart: welding them would only pinch separate fans into a bow-tie, which is
/// exactly what [`repair`](crate::repair::repair) splits. `-0.0` equals `0.0`; non-finite
/// positions are never duplicates.
pub(crate) fn weld_targets(positions: &[Vec3], faces: &[[u32; 3]]) -> Vec<u32> {
    let group = same_position_groups(positions);
    let mut members = vec![0u32; positions.len()];
    for &g in &group {
        members[g as usize] += 1;
    }
    let shared = |v: u32| members[group[v as usize] as usize] > 1;
    let mut parent: Vec<u32> = (0..positions.len() as u32).collect();
    let mut first_edge: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    for f in faces.iter().filter(|f| !has_repeated_index(**f)) {
        for i in 0..3 {
            let (a, b) = (f[i], f[(i + 1) % 3]);
            let (ga, gb) = (group[a as usize], group[b as usize]);
            if !shared(a) && !shared(b) {
                continue;
            }
            let (key, ends) = if ga < gb {
                ((ga, gb), (a, b))
            } else {
                ((gb, ga), (b, a))
            };
            let seen = *first_edge.entry(key).or_insert(ends);
            union_min(&mut parent, seen.0, ends.0);
            union_min(&mut parent, seen.1, ends.1);
        }
    }
    (0..positions.len() as u32)
        .map(|v| find_root(&mut parent, v))
        .collect()
}

fn find_root(parent: &mut [u32], mut v: u32) -> u32 {
    while parent[v as usize] != v {
        parent[v as usize] = parent[parent[v as usize] as usize];
        v = parent[v as usize];
    }
    v
}

/// Joins two sets, keeping the lower vertex as the root.
fn union_min(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find_root(parent, a), find_root(parent, b));
    parent[ra.max(rb) as usize] = ra.min(rb);
}

/// For each vertex, the first vertex at exactly the same position (itself if none came
/// earlier).
fn same_position_groups(positions: &[Vec3]) -> Vec<u32> {
    let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(positions.len());
    positions
        .iter()
        .enumerate()
        .map(|(v, p)| {
            if !p.is_finite() {
                return v as u32;
            }
            let key = p.to_array().map(|x| (x + 0.0).to_bits());
            *first.entry(key).or_insert(v as u32)
        })
        .collect()
}
