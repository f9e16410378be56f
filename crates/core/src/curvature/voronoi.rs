//! Mixed Voronoi areas of triangle corners (Meyer, Desbrun, Schröder & Barr 2003, Fig. 4),
//! shared by the [cotangent](super::cotan) and [Rusinkiewicz](super::rusinkiewicz)
//! estimators.
//!
//! Each corner of a face owns the part of the face closer to it than to the other corners
//! (its Voronoi region) when the face is not obtuse; for an obtuse face, whose circumcentre
//! lies outside, the obtuse corner gets half the area and the other two a quarter each. The
//! three areas always sum to the face's area, so the areas of all corners at a vertex tile
//! the surface around it without overlap.

use crate::math::Vec3;

/// Mixed Voronoi areas of the three corners of the triangle `p`, given the cotangents `cot`
/// of its corner angles (in the same order; e.g. [`crate::laplacian::corner_cotangents`],
/// negative exactly where a corner is obtuse). Zero for a face of zero area.
pub(crate) fn mixed_areas(p: &[Vec3; 3], cot: &[f64; 3]) -> [f64; 3] {
    let area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if !(area > 0.0 && area.is_finite()) {
        return [0.0; 3];
    }
    if let Some(obtuse) = (0..3).find(|&i| cot[i] < 0.0) {
        return std::array::from_fn(|i| if i == obtuse { 0.5 * area } else { 0.25 * area });
    }
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // The sides at corner i: i–j (opposite k) and i–k (opposite j).
        0.125 * ((p[j] - p[i]).norm_squared() * cot[k] + (p[k] - p[i]).norm_squared() * cot[j])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cotangents(p: &[Vec3; 3]) -> [f64; 3] {
        std::array::from_fn(|i| {
            let (u, v) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
            u.dot(v) / u.cross(v).norm()
        })
    }

    #[test]
    fn areas_tile_the_face() {
        let acute = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.4, 0.9, 0.0),
        ];
        let obtuse = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.3, 0.1, 0.0),
        ];
        for p in [acute, obtuse] {
            let a = mixed_areas(&p, &cotangents(&p));
            let area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
            assert!((a.iter().sum::<f64>() - area).abs() < 1e-15, "{a:?}");
            assert!(a.iter().all(|&x| x > 0.0));
        }
        let a = mixed_areas(&obtuse, &cotangents(&obtuse));
        assert!((a[2] - 0.025).abs() < 1e-15 && (a[0] - 0.0125).abs() < 1e-15);
        // Equilateral: a third each.
        let h = 3.0_f64.sqrt() / 2.0;
        let eq = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.5, h, 0.0),
        ];
        let a = mixed_areas(&eq, &cotangents(&eq));
        assert!(a.iter().all(|&x| (x - h / 6.0).abs() < 1e-15));
        assert_eq!(mixed_areas(&[Vec3::ZERO; 3], &[0.0; 3]), [0.0; 3]);
    }
}
