//! Tangent frames and principal curvatures from a second fundamental form.

use super::field::VertexCurvature;
use crate::math::Vec3;

/// An orthonormal frame `(e1, e2, n)` at a vertex: two tangent directions and the normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent direction.
    pub e1: Vec3,
    /// Second tangent direction, `n × e1`.
    pub e2: Vec3,
    /// Unit normal.
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit normal `n`; the tangents are any right-handed pair.
    pub fn from_normal(n: Vec3) -> Frame {
        let helper = if n.x.abs() < 0.6 {
            Vec3::new(1.0, 0.0, 0.0)
        } else {
            Vec3::new(0.0, 1.0, 0.0)
        };
        let e1 = (helper - n * helper.dot(n))
            .normalized()
            .unwrap_or(Vec3::new(0.0, 0.0, 1.0));
        Frame {
            e1,
            e2: n.cross(e1),
            n,
        }
    }

    /// The frame whose normal is tilted to the plane `h = g · (u, v)` fitted in this frame,
    /// with `e1` kept as close as possible to this frame's `e1`.
    pub fn tilted(&self, g: [f64; 2]) -> Frame {
        let Some(n) = (self.n - self.e1 * g[0] - self.e2 * g[1]).normalized() else {
            return *self;
        };
        match (self.e1 - n * self.e1.dot(n)).normalized() {
            Some(e1) => Frame {
                e1,
                e2: n.cross(e1),
                n,
            },
            None => Frame::from_normal(n),
        }
    }

    /// A frame around the unit normal `n` whose `e1` is the tangent part of `reference`
    /// (e.g. the direction to a neighbour): attached to the mesh, so it moves with the mesh
    /// under rigid motions. Falls back to [`Frame::from_normal`] if `reference` is normal.
    pub fn with_reference(n: Vec3, reference: Vec3) -> Frame {
        match (reference - n * reference.dot(n)).normalized() {
            Some(e1) => Frame {
                e1,
                e2: n.cross(e1),
                n,
            },
            None => Frame::from_normal(n),
        }
    }

    /// Coordinates `(u, v, h)` of `d` (a vector from the frame's origin) in the frame.
    pub fn local(&self, d: Vec3) -> [f64; 3] {
        [d.dot(self.e1), d.dot(self.e2), d.dot(self.n)]
    }

    /// The tangent direction at angle `theta` from `e1` towards `e2`.
    pub fn tangent(&self, theta: f64) -> Vec3 {
        self.e1 * theta.cos() + self.e2 * theta.sin()
    }

    /// Principal curvatures and directions of the symmetric second fundamental form
    /// `[[l, m], [m, n]]` written in this frame (our sign convention: positive bends away
    /// from the normal). Returns `None` if an entry is not finite.
    pub fn principal(&self, l: f64, m: f64, n: f64) -> Option<VertexCurvature> {
        if !(l.is_finite() && m.is_finite() && n.is_finite()) {
            return None;
        }
        let (k1, k2, theta) = symmetric_eigen(l, m, n);
        let d1 = self.tangent(theta);
        Some(VertexCurvature {
            k1,
            k2,
            directions: Some([d1, self.n.cross(d1)]),
            normal: self.n,
        })
    }
}

/// Eigenvalues `λ1 ≥ λ2` of `[[a, b], [b, c]]` and the angle of the eigenvector of `λ1`.
pub fn symmetric_eigen(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    let half_trace = 0.5 * (a + c);
    let half_diff = 0.5 * (a - c);
    let radius = half_diff.hypot(b);
    let theta = 0.5 * (2.0 * b).atan2(a - c);
    (half_trace + radius, half_trace - radius, theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_for_any_normal() {
        for n in [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.6, -0.8, 0.0),
            Vec3::new(1.0, 2.0, -3.0).normalized().unwrap(),
        ] {
            let f = Frame::from_normal(n);
            for (a, b) in [(f.e1, f.e2), (f.e1, f.n), (f.e2, f.n)] {
                assert!(a.dot(b).abs() < 1e-14);
            }
            assert!((f.e1.norm() - 1.0).abs() < 1e-14 && (f.e2.norm() - 1.0).abs() < 1e-14);
            assert!((f.e1.cross(f.e2) - n).norm() < 1e-14);
        }
    }

    #[test]
    fn principal_recovers_a_rotated_form() {
        let f = Frame::from_normal(Vec3::new(0.0, 0.0, 1.0));
        let (k1, k2, phi) = (3.0, -1.0, 0.4_f64);
        let (c, s) = (phi.cos(), phi.sin());
        // II = R diag(k1, k2) Rᵀ.
        let l = k1 * c * c + k2 * s * s;
        let m = (k1 - k2) * c * s;
        let n = k1 * s * s + k2 * c * c;
        let p = f.principal(l, m, n).unwrap();
        assert!((p.k1 - k1).abs() < 1e-12 && (p.k2 - k2).abs() < 1e-12);
        let d1 = p.directions.unwrap()[0];
        assert!((d1.dot(f.tangent(phi)).abs() - 1.0).abs() < 1e-12);
        assert!(f.principal(f64::NAN, 0.0, 0.0).is_none());
    }
}
