//! Analytic primitives and their exact (f64) ray intersections: spheres, infinite planes,
//! parallelograms ("quads") and axis-aligned boxes.
//!
//! Every primitive answers two questions: [`Shape::hits`] — is there an intersection with
//! `t ∈ (tmin, tmax)`? (the shadow-ray query, which may stop at the first hit) — and
//! [`Shape::intersect`] — the nearest such `t` and the geometric normal there (the camera-ray
//! query). Surfaces are two-sided and opaque.

use glam::DVec3;

/// A ray `origin + t · dir`, `t ∈ (tmin, tmax)`. `dir` need not be unit length; `t` is in units
/// of `|dir|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// The origin.
    pub origin: DVec3,
    /// The direction.
    pub dir: DVec3,
    /// Hits at `t <= tmin` are ignored.
    pub tmin: f64,
    /// Hits at `t >= tmax` are ignored (`f64::INFINITY` for an unbounded ray).
    pub tmax: f64,
}

impl Ray {
    /// The unbounded ray from `origin` along `dir`.
    pub fn new(origin: DVec3, dir: DVec3) -> Ray {
        Ray { origin, dir, tmin: 0.0, tmax: f64::INFINITY }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }
}

/// The nearest intersection of a ray with a primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    /// The ray parameter.
    pub t: f64,
    /// The unit geometric normal (outward for spheres and boxes, the declared side for planes
    /// and quads; callers flip it to face the ray).
    pub normal: DVec3,
}

/// An analytic primitive.
pub trait Shape {
    /// True when the ray meets the surface at some `t ∈ (tmin, tmax)`.
    fn hits(&self, ray: &Ray) -> bool;
    /// The nearest intersection with `t ∈ (tmin, tmax)`.
    fn intersect(&self, ray: &Ray) -> Option<ShapeHit>;
    /// The signed distance of the primitive's farthest point along `axis` from `origin`:
    /// `max over the primitive of (x − origin)·axis` (`+∞` for unbounded primitives that are not
    /// parallel to the plane). Used to prove that a primitive lies below a tangent plane.
    fn max_along(&self, origin: DVec3, axis: DVec3) -> f64;
}

/// A sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The centre.
    pub center: DVec3,
    /// The radius, > 0.
    pub radius: f64,
}

impl Sphere {
    /// The two roots of |o + t d − c|² = r², if real, in increasing order.
    ///
    /// The discriminant is computed as r² − |f − (f·d̂) d̂|² (f = o − c), which keeps its
    /// accuracy when the ray passes far from the centre (Haines et al., "Precision Improvements
    /// for Ray/Sphere Intersection", Ray Tracing Gems, ch. 7, 2019), and the roots with the
    /// numerically stable pair q/a, c/q.
    #[inline]
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let f = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let b = -f.dot(ray.dir); // half of −b in the textbook form
        let perp = f + (b / a) * ray.dir;
        let disc = a * (self.radius * self.radius - perp.length_squared());
        if disc < 0.0 {
            return None;
        }
        let c = f.length_squared() - self.radius * self.radius;
        let q = b + disc.sqrt().copysign(b);
        if q == 0.0 {
            return Some((0.0, 0.0));
        }
        let (t0, t1) = (c / q, q / a);
        Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
    }
}

impl Shape for Sphere {
    #[inline]
    fn hits(&self, ray: &Ray) -> bool {
        match self.roots(ray) {
            Some((t0, t1)) => (t0 > ray.tmin && t0 < ray.tmax) || (t1 > ray.tmin && t1 < ray.tmax),
            None => false,
        }
    }

    fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        let (t0, t1) = self.roots(ray)?;
        let t = if t0 > ray.tmin { t0 } else { t1 };
        (t > ray.tmin && t < ray.tmax)
            .then(|| ShapeHit { t, normal: (ray.at(t) - self.center).normalize() })
    }

    fn max_along(&self, origin: DVec3, axis: DVec3) -> f64 {
        (self.center - origin).dot(axis) + self.radius
    }
}

/// An infinite plane through `point` with unit `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of the plane.
    pub point: DVec3,
    /// The unit normal.
    pub normal: DVec3,
}

impl Plane {
    #[inline]
    fn t(&self, ray: &Ray) -> Option<f64> {
        let denom = self.normal.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = self.normal.dot(self.point - ray.origin) / denom;
        (t > ray.tmin && t < ray.tmax).then_some(t)
    }
}

impl Shape for Plane {
    #[inline]
    fn hits(&self, ray: &Ray) -> bool {
        self.t(ray).is_some()
    }

    fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        self.t(ray).map(|t| ShapeHit { t, normal: self.normal })
    }

    fn max_along(&self, origin: DVec3, axis: DVec3) -> f64 {
        // Unbounded unless the plane is parallel to the one orthogonal to `axis`.
        let c = self.normal.cross(axis).length_squared();
        if c <= 1e-24 { (self.point - origin).dot(axis) } else { f64::INFINITY }
    }
}

/// A parallelogram `corner + a · edge_u + b · edge_v`, `a, b ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    /// One corner.
    pub corner: DVec3,
    /// The first edge from the corner.
    pub edge_u: DVec3,
    /// The second edge from the corner.
    pub edge_v: DVec3,
    /// `edge_u × edge_v`.
    cross: DVec3,
    /// `cross / |cross|²`, which turns the hit point into (a, b).
    w: DVec3,
    /// The unit normal.
    normal: DVec3,
}

impl Quad {
    /// The parallelogram with the given corner and edges; `None` when the edges are parallel
    /// (zero area) or not finite.
    pub fn new(corner: DVec3, edge_u: DVec3, edge_v: DVec3) -> Option<Quad> {
        let cross = edge_u.cross(edge_v);
        let len2 = cross.length_squared();
        (len2 > 0.0 && len2.is_finite()).then(|| Quad {
            corner,
            edge_u,
            edge_v,
            cross,
            w: cross / len2,
            normal: cross / len2.sqrt(),
        })
    }

    /// The four corners.
    pub fn corners(&self) -> [DVec3; 4] {
        let c = self.corner;
        [c, c + self.edge_u, c + self.edge_u + self.edge_v, c + self.edge_v]
    }

    #[inline]
    fn t(&self, ray: &Ray) -> Option<f64> {
        let denom = self.cross.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = self.cross.dot(self.corner - ray.origin) / denom;
        if !(t > ray.tmin && t < ray.tmax) {
            return None;
        }
        let p = ray.at(t) - self.corner;
        let a = self.w.dot(p.cross(self.edge_v));
        let b = self.w.dot(self.edge_u.cross(p));
        ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then_some(t)
    }
}

impl Shape for Quad {
    #[inline]
    fn hits(&self, ray: &Ray) -> bool {
        self.t(ray).is_some()
    }

    fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        self.t(ray).map(|t| ShapeHit { t, normal: self.normal })
    }

    fn max_along(&self, origin: DVec3, axis: DVec3) -> f64 {
        self.corners().iter().map(|c| (*c - origin).dot(axis)).fold(f64::NEG_INFINITY, f64::max)
    }
}

/// An axis-aligned box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AaBox {
    /// The lower corner.
    pub min: DVec3,
    /// The upper corner (every component > the lower corner's).
    pub max: DVec3,
}

impl AaBox {
    /// The slab test (Kay & Kajiya, "Ray Tracing Complex Scenes", SIGGRAPH 1986): the entry and
    /// exit parameters and the axis of entry and exit.
    #[inline]
    fn slabs(&self, ray: &Ray) -> (f64, f64, usize, usize) {
        let mut t_near = f64::NEG_INFINITY;
        let mut t_far = f64::INFINITY;
        let (mut axis_near, mut axis_far) = (0, 0);
        for axis in 0..3 {
            let o = ray.origin[axis];
            let d = ray.dir[axis];
            if d == 0.0 {
                if o < self.min[axis] || o > self.max[axis] {
                    return (f64::INFINITY, f64::NEG_INFINITY, 0, 0);
                }
                continue;
            }
            let inv = 1.0 / d;
            let (mut t0, mut t1) = ((self.min[axis] - o) * inv, (self.max[axis] - o) * inv);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            if t0 > t_near {
                t_near = t0;
                axis_near = axis;
            }
            if t1 < t_far {
                t_far = t1;
                axis_far = axis;
            }
        }
        (t_near, t_far, axis_near, axis_far)
    }

    fn corners(&self) -> impl Iterator<Item = DVec3> + '_ {
        (0..8).map(move |i| {
            DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }
}

impl Shape for AaBox {
    #[inline]
    fn hits(&self, ray: &Ray) -> bool {
        let (t0, t1, _, _) = self.slabs(ray);
        t0 <= t1 && ((t0 > ray.tmin && t0 < ray.tmax) || (t1 > ray.tmin && t1 < ray.tmax))
    }

    fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        let (t0, t1, a0, a1) = self.slabs(ray);
        if t0 > t1 {
            return None;
        }
        let (t, axis) = if t0 > ray.tmin { (t0, a0) } else { (t1, a1) };
        if !(t > ray.tmin && t < ray.tmax) {
            return None;
        }
        let centre = 0.5 * (self.min + self.max);
        let mut normal = DVec3::ZERO;
        normal[axis] = if ray.at(t)[axis] > centre[axis] { 1.0 } else { -1.0 };
        Some(ShapeHit { t, normal })
    }

    fn max_along(&self, origin: DVec3, axis: DVec3) -> f64 {
        self.corners().map(|c| (c - origin).dot(axis)).fold(f64::NEG_INFINITY, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
        Ray::new(DVec3::from(o), DVec3::from(d))
    }

    #[test]
    fn sphere_hits_and_misses_at_the_exact_distances() {
        let s = Sphere { center: DVec3::new(0.0, 0.0, 2.0), radius: 1.0 };
        let h = s.intersect(&ray([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.normal, -DVec3::Z);
        // From inside, the exit point.
        let h = s.intersect(&ray([0.0, 0.0, 2.0], [1.0, 0.0, 0.0])).unwrap();
        assert_eq!(h.t, 1.0);
        // Just inside and just outside the tangent cone (sin θs = 1/2).
        let theta_s = (0.5f64).asin();
        for (dt, expect) in [(-1e-9, true), (1e-9, false)] {
            let th = theta_s + dt;
            assert_eq!(s.hits(&ray([0.0; 3], [th.sin(), 0.0, th.cos()])), expect, "{dt}");
        }
        // A ray far from the centre keeps an accurate discriminant.
        let far = Sphere { center: DVec3::new(1e6, 0.0, 0.0), radius: 1.0 };
        assert!(far.hits(&ray([0.0, 0.999_999, 0.0], [1.0, 0.0, 0.0])));
        assert!(!far.hits(&ray([0.0, 1.000_001, 0.0], [1.0, 0.0, 0.0])));
        // tmax bounds the query.
        let mut r = ray([0.0; 3], [0.0, 0.0, 1.0]);
        r.tmax = 0.5;
        assert!(!s.hits(&r));
    }

    #[test]
    fn plane_quad_and_box_hit_where_expected() {
        let p = Plane { point: DVec3::ZERO, normal: DVec3::Z };
        assert_eq!(p.intersect(&ray([0.0, 0.0, 2.0], [0.0, 0.0, -1.0])).unwrap().t, 2.0);
        assert!(!p.hits(&ray([0.0, 0.0, 2.0], [1.0, 0.0, 0.0])));
        assert!(!p.hits(&ray([0.0, 0.0, 2.0], [0.0, 0.0, 1.0])));

        let q = Quad::new(DVec3::new(1.0, -1.0, 0.0), DVec3::new(0.0, 2.0, 0.0), DVec3::Z).unwrap();
        assert!(q.hits(&ray([0.0, 0.0, 0.5], [1.0, 0.0, 0.0])));
        assert!(!q.hits(&ray([0.0, 0.0, 1.5], [1.0, 0.0, 0.0])));
        assert!(!q.hits(&ray([0.0, 1.5, 0.5], [1.0, 0.0, 0.0])));
        assert!(!q.hits(&ray([0.0, 0.0, 0.5], [-1.0, 0.0, 0.0])));
        assert!(Quad::new(DVec3::ZERO, DVec3::X, DVec3::X).is_none());

        let b = AaBox { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) };
        let h = b.intersect(&ray([0.0, 0.0, 5.0], [0.0, 0.0, -1.0])).unwrap();
        assert_eq!((h.t, h.normal), (4.0, DVec3::Z));
        let h = b.intersect(&ray([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])).unwrap();
        assert_eq!((h.t, h.normal), (1.0, DVec3::X));
        assert!(!b.hits(&ray([0.0, 2.0, 5.0], [0.0, 0.0, -1.0])));
        assert!(!b.hits(&ray([0.0, 0.0, 5.0], [0.0, 0.0, 1.0])));
    }

    #[test]
    fn max_along_bounds_each_primitive() {
        let s = Sphere { center: DVec3::new(0.0, 0.0, -1.0), radius: 1.0 };
        assert_eq!(s.max_along(DVec3::ZERO, DVec3::Z), 0.0);
        let p = Plane { point: DVec3::ZERO, normal: DVec3::Z };
        assert_eq!(p.max_along(DVec3::new(0.0, 0.0, 1.0), DVec3::Z), -1.0);
        assert_eq!(p.max_along(DVec3::ZERO, DVec3::X), f64::INFINITY);
        let b = AaBox { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) };
        assert_eq!(b.max_along(DVec3::ZERO, DVec3::Z), 1.0);
    }
}
