//! Re-triangulation of a mesh on a smooth surface by Delaunay edge flips (Lawson).

use std::collections::HashMap;

use crate::geometry::angle_between;
use crate::math::Vec3;

/// Flipping stops after this many passes over all faces even if some edge could still flip.
const MAX_PASSES: usize = 64;

/// A flip must leave both new faces within this angle of the surface normal (cosine, 60°).
const MIN_NORMAL_COSINE: f64 = 0.5;

/// `faces` with every interior edge flipped whose two opposite angles sum to more than π,
/// until none is left (or [`MAX_PASSES`]): the extrinsic Delaunay triangulation of the same
/// vertices, reached from the given one.
///
/// Boundary edges stay; a flip is skipped if the new edge already exists (that would make the
/// mesh non-manifold) or if a new face would turn more than 60° away from `normal` (the
/// surface's unit normal) at its centroid. Orientation is preserved.
pub(super) fn delaunay_flips(
    positions: &[Vec3],
    mut faces: Vec<[u32; 3]>,
    normal: impl Fn(Vec3) -> Vec3,
) -> Vec<[u32; 3]> {
    // Directed edge (a, b) → the face that has it.
    let mut owner: HashMap<(u32, u32), usize> = faces
        .iter()
        .enumerate()
        .flat_map(|(f, t)| (0..3).map(move |i| ((t[i], t[(i + 1) % 3]), f)))
        .collect();
    for _ in 0..MAX_PASSES {
        let mut flipped = false;
        for f in 0..faces.len() {
            flipped |= flip_one_edge(positions, &mut faces, &mut owner, f, &normal);
        }
        if !flipped {
            break;
        }
    }
    faces
}

/// Flips the first flippable edge of face `f` (see [`delaunay_flips`]); whether it did.
fn flip_one_edge(
    positions: &[Vec3],
    faces: &mut [[u32; 3]],
    owner: &mut HashMap<(u32, u32), usize>,
    f: usize,
    normal: &impl Fn(Vec3) -> Vec3,
) -> bool {
    for i in 0..3 {
        let t = faces[f];
        let (a, b, c) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
        // Each undirected edge once, from the face where it runs upwards.
        if a > b {
            continue;
        }
        let Some(&g) = owner.get(&(b, a)) else {
            continue;
        };
        let d = faces[g]
            .into_iter()
            .find(|&v| v != a && v != b)
            .expect("faces have three distinct corners");
        if owner.contains_key(&(c, d)) || owner.contains_key(&(d, c)) {
            continue;
        }
        let p = |v: u32| positions[v as usize];
        let opposite =
            angle_between(p(a) - p(c), p(b) - p(c)) + angle_between(p(a) - p(d), p(b) - p(d));
        let (new_f, new_g) = ([a, d, c], [d, b, c]);
        if opposite <= std::f64::consts::PI + 1e-12
            || !faces_up(positions, new_f, normal)
            || !faces_up(positions, new_g, normal)
        {
            continue;
        }
        // [a, b, c] + [b, a, d] → [a, d, c] + [d, b, c]: (a, d) moves to f, (b, c) to g.
        faces[f] = new_f;
        faces[g] = new_g;
        owner.remove(&(a, b));
        owner.remove(&(b, a));
        owner.insert((a, d), f);
        owner.insert((d, c), f);
        owner.insert((b, c), g);
        owner.insert((c, d), g);
        return true;
    }
    false
}

/// Whether face `t` is non-degenerate and within 60° of the surface normal at its centroid.
fn faces_up(positions: &[Vec3], t: [u32; 3], normal: &impl Fn(Vec3) -> Vec3) -> bool {
    let [a, b, c] = t.map(|v| positions[v as usize]);
    let Some(n) = (b - a).cross(c - a).normalized() else {
        return false;
    };
    n.dot(normal((a + b + c) / 3.0)) > MIN_NORMAL_COSINE
}
