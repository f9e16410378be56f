//! Curvature of a Monge patch `h(u, v)` at its origin, shared by the fitting estimators
//! ([quadric](super::quadric), [jet](super::jet)).
//!
//! A fitted height function over a tangent frame is rarely level at the origin: its slope
//! `(h_u, h_v)` tilts the surface, so the curvature is not just `−Hess h`. We use the exact
//! first and second fundamental forms of the graph `(u, v, h(u, v))` at `(0, 0)` (do Carmo
//! 1976, §3-3), write the second one in an orthonormal basis of the fitted tangent plane and
//! diagonalise it there. The normal the result refers to is the fitted surface's, so the
//! fit re-estimates the vertex normal (Cazals & Pouget 2005, §4).

use super::field::VertexCurvature;
use super::frame::Frame;
use crate::math::Vec3;

/// First and second derivatives of a height function `h(u, v)` at the origin of a frame
/// (`h` measured along the frame's normal, `u`, `v` along its tangents).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MongeDerivatives {
    pub hu: f64,
    pub hv: f64,
    pub huu: f64,
    pub huv: f64,
    pub hvv: f64,
}

impl MongeDerivatives {
    /// Principal curvatures, directions and normal of the graph of `h` at the origin, in
    /// world coordinates (`frame` maps local `(u, v, h)` to the world).
    ///
    /// Sign convention of the crate: positive where the surface bends away from the normal,
    /// so `II = −Hess h / W` with `W = √(1 + h_u² + h_v²)`. `None` if a derivative is not
    /// finite.
    pub fn curvature(&self, frame: &Frame) -> Option<VertexCurvature> {
        let MongeDerivatives {
            hu,
            hv,
            huu,
            huv,
            hvv,
        } = *self;
        let w = (1.0 + hu * hu + hv * hv).sqrt();
        let normal = Vec3::new(-hu, -hv, 1.0) / w;
        // Orthonormal tangents of the graph; a tangent t = α X_u + β X_v with
        // X_u = (1, 0, h_u), X_v = (0, 1, h_v) has (α, β) = (t.x, t.y).
        let t1 = Vec3::new(1.0, 0.0, hu).normalized()?;
        let t2 = normal.cross(t1);
        let form = |a: Vec3, b: Vec3| {
            -(huu * a.x * b.x + huv * (a.x * b.y + a.y * b.x) + hvv * a.y * b.y) / w
        };
        let to_world = |x: Vec3| frame.e1 * x.x + frame.e2 * x.y + frame.n * x.z;
        let fitted = Frame {
            e1: to_world(t1),
            e2: to_world(t2),
            n: to_world(normal),
        };
        fitted.principal(form(t1, t1), form(t1, t2), form(t2, t2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_cap_seen_from_a_tilted_frame() {
        // The unit sphere near the north pole, written as a graph over a frame at the pole
        // whose normal is the true normal: h = −(u² + v²)/2 + O(4).
        let frame = Frame::from_normal(Vec3::new(0.0, 0.0, 1.0));
        let level = MongeDerivatives {
            hu: 0.0,
            hv: 0.0,
            huu: -1.0,
            huv: 0.0,
            hvv: -1.0,
        };
        let c = level.curvature(&frame).unwrap();
        assert!((c.k1 - 1.0).abs() < 1e-14 && (c.k2 - 1.0).abs() < 1e-14);
        // The cylinder u² + (h + 1)² = 1 over a frame tilted by the slope h_u = tan(a) at
        // the point at angle a: curvature 1 around the axis, 0 along it, whatever the slope.
        let a = 0.5_f64;
        let tilted = MongeDerivatives {
            hu: -a.tan(),
            hv: 0.0,
            huu: -1.0 / a.cos().powi(3),
            huv: 0.0,
            hvv: 0.0,
        };
        let c = tilted.curvature(&frame).unwrap();
        assert!((c.k1 - 1.0).abs() < 1e-12 && c.k2.abs() < 1e-12, "{c:?}");
        let d1 = c.directions.unwrap()[0];
        assert!(d1.dot(c.normal).abs() < 1e-14 && d1.y.abs() < 1e-14);
        assert!((c.normal - Vec3::new(a.sin(), 0.0, a.cos())).norm() < 1e-14);
    }
}
