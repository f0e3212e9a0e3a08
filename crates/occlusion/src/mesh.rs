//! Triangle meshes, loaded from Wavefront OBJ (`tobj`) and traced through a compressed wide
//! BVH (`obvhs`'s CWBVH: Ylitie, Karras & Laine, "Efficient Incoherent Ray Traversal on GPUs
//! Through Compressed Wide BVHs", HPG 2017, built with PLOC, Meister & Bittner 2018).
//!
//! The BVH is f32, since that is what obvhs works in: its boxes are the triangles' f64 bounds
//! rounded outwards and padded by [`BOX_PADDING`] (relative), so that the f32 traversal of a
//! ray converted at that boundary never skips a triangle the f64 ray meets. The ray/triangle
//! test itself is f64 and watertight (Woop, Benthin & Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013): a ray through an edge shared by two triangles hits at least
//! one of them, so no shadow ray leaks through the seams of a closed mesh. Self-intersection is
//! the caller's concern: shadow rays leaving a mesh surface start at an offset of
//! [`MESH_RAY_OFFSET`] (relative) along the normal.

use std::path::Path;
use std::time::Duration;

use glam::{DVec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh;
use obvhs::ray::{Ray as BvhRay, RayHit};

use crate::shapes::{Ray, ShapeHit};

/// The relative offset along the normal for rays that leave a mesh surface: f32 triangles place
/// their hit points within a few ulps (≈ 1e-7 relative) of the true surface, so 1e-4 relative
/// to the scale of the coordinates clears them with a wide margin.
pub const MESH_RAY_OFFSET: f64 = 1e-4;

/// The relative padding of the f32 bounding boxes (≈ 8 f32 ulps), which absorbs the rounding of
/// ray origins and directions to f32 in the traversal.
pub const BOX_PADDING: f64 = 1e-6;

/// A triangle mesh with its BVH.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    bvh: CwBvh,
    /// The unit geometric normals in the same order (f64).
    normals: Vec<DVec3>,
    /// The vertices in the same order (f64).
    vertices: Vec<[DVec3; 3]>,
}

/// What is wrong with a set of triangles.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshDefect(pub String);

impl TriangleMesh {
    /// A mesh from triangles given by their three vertices. Degenerate (zero-area) triangles are
    /// dropped, since they can hide no direction; non-finite vertices are an error.
    pub fn new(triangles: &[[DVec3; 3]]) -> Result<TriangleMesh, MeshDefect> {
        let mut kept = Vec::with_capacity(triangles.len());
        for (i, t) in triangles.iter().enumerate() {
            if let Some(v) = t.iter().find(|v| !v.is_finite()) {
                return Err(MeshDefect(format!("triangle {i} has a non-finite vertex {v}")));
            }
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            if n.length_squared() > 0.0 {
                kept.push(*t);
            }
        }
        if kept.is_empty() {
            return Err(MeshDefect("no triangle with a non-zero area".into()));
        }
        let scale = kept.iter().flatten().map(|v| v.abs().max_element()).fold(0.0, f64::max);
        let pad = BOX_PADDING * (1.0 + scale);
        let boxes: Vec<Aabb> = kept
            .iter()
            .map(|t| {
                let lo = t[0].min(t[1]).min(t[2]) - pad;
                let hi = t[0].max(t[1]).max(t[2]) + pad;
                Aabb::new(round_down(lo), round_up(hi))
            })
            .collect();
        let bvh = build_cwbvh(&boxes, BvhBuildParams::medium_build(), &mut Duration::default());
        let vertices: Vec<[DVec3; 3]> =
            bvh.primitive_indices.iter().map(|&i| kept[i as usize]).collect();
        let normals =
            vertices.iter().map(|t| (t[1] - t[0]).cross(t[2] - t[0]).normalize()).collect();
        Ok(TriangleMesh { bvh, normals, vertices })
    }

    /// Loads the triangles of every object of an OBJ file (faces are triangulated), scaled by
    /// `scale` and then translated by `translate`.
    pub fn load_obj(path: &Path, scale: f64, translate: DVec3) -> Result<TriangleMesh, String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        Self::from_obj_bytes(&bytes, scale, translate)
    }

    /// Like [`TriangleMesh::load_obj`], from the contents of an OBJ file (material libraries are
    /// ignored: only geometry matters for visibility).
    pub fn from_obj_bytes(
        bytes: &[u8],
        scale: f64,
        translate: DVec3,
    ) -> Result<TriangleMesh, String> {
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let (models, _materials) =
            tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, |_| {
                Ok(Default::default())
            })
            .map_err(|e| format!("not a valid OBJ file: {e}"))?;
        let mut triangles = Vec::new();
        for model in &models {
            let p = &model.mesh.positions;
            let vertex = |i: u32| -> Result<DVec3, String> {
                let i = i as usize;
                let v = p.get(3 * i..3 * i + 3).ok_or_else(|| {
                    format!("object `{}`: face refers to missing vertex {}", model.name, i + 1)
                })?;
                Ok(DVec3::new(v[0], v[1], v[2]) * scale + translate)
            };
            for f in model.mesh.indices.chunks_exact(3) {
                triangles.push([vertex(f[0])?, vertex(f[1])?, vertex(f[2])?]);
            }
        }
        if triangles.is_empty() {
            return Err("the file has no faces".into());
        }
        Self::new(&triangles).map_err(|e| e.0)
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a mesh has at least one triangle.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The triangles' vertices (in BVH order).
    pub fn triangles(&self) -> &[[DVec3; 3]] {
        &self.vertices
    }

    fn bvh_ray(ray: &Ray) -> Option<BvhRay> {
        // −0.0 components become +0.0: obvhs takes the octant from `d < 0` but the inverse
        // direction from the sign bit, and a ray with a −0.0 component would miss every box.
        let d = ray.dir.map(|c| if c == 0.0 { 0.0 } else { c }).as_vec3a();
        let o: Vec3A = ray.origin.as_vec3a();
        (o.is_finite() && d.is_finite() && d != Vec3A::ZERO).then(|| {
            // The f32 interval is widened by the padding's worth so that it contains the f64 one.
            let tmax =
                if ray.tmax.is_finite() { (ray.tmax * (1.0 + 1e-6)) as f32 } else { f32::INFINITY };
            BvhRay::new(o, d, 0.0, tmax)
        })
    }

    /// True when the ray meets a triangle at some `t ∈ (tmin, tmax)` (stops at the first hit).
    #[inline]
    pub fn hits(&self, ray: &Ray) -> bool {
        let Some(r) = Self::bvh_ray(ray) else { return false };
        let w = WatertightRay::new(ray);
        let vertices = &self.vertices;
        !self.bvh.ray_traverse_miss(r, |_, id| match w.intersect(&vertices[id]) {
            Some(t) if t > ray.tmin && t < ray.tmax => 0.0,
            _ => f32::INFINITY,
        })
    }

    /// The nearest intersection with `t ∈ (tmin, tmax)` and the triangle's geometric normal.
    pub fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        let r = Self::bvh_ray(ray)?;
        let w = WatertightRay::new(ray);
        let vertices = &self.vertices;
        let mut best: Option<(f64, usize)> = None;
        let mut hit = RayHit::none();
        self.bvh.ray_traverse(r, &mut hit, |_, id| match w.intersect(&vertices[id]) {
            Some(t) if t > ray.tmin && t < ray.tmax && best.is_none_or(|b| t < b.0) => {
                best = Some((t, id));
                // Rounded up, so that the traversal never prunes a nearer f64 hit.
                (t * (1.0 + 1e-6)) as f32
            }
            _ => f32::INFINITY,
        });
        best.map(|(t, id)| ShapeHit { t, normal: self.normals[id] })
    }

    /// The largest `(v − origin)·axis` over the vertices.
    pub fn max_along(&self, origin: DVec3, axis: DVec3) -> f64 {
        self.vertices
            .iter()
            .flatten()
            .map(|v| (*v - origin).dot(axis))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The largest absolute coordinate of a vertex (the scale for ray offsets).
    pub fn extent(&self) -> f64 {
        self.vertices.iter().flatten().map(|v| v.abs().max_element()).fold(0.0, f64::max)
    }
}

/// The largest f32 not above each component.
fn round_down(v: DVec3) -> Vec3A {
    let f = |x: f64| {
        let y = x as f32;
        if (y as f64) > x { y.next_down() } else { y }
    };
    Vec3A::new(f(v.x), f(v.y), f(v.z))
}

/// The smallest f32 not below each component.
fn round_up(v: DVec3) -> Vec3A {
    let f = |x: f64| {
        let y = x as f32;
        if (y as f64) < x { y.next_up() } else { y }
    };
    Vec3A::new(f(v.x), f(v.y), f(v.z))
}

/// A ray prepared for the watertight test of Woop, Benthin & Wald (2013): the axes permuted so
/// that the dominant direction component is z, and the shear that maps the direction to +z.
struct WatertightRay {
    origin: DVec3,
    k: [usize; 3],
    shear: DVec3,
}

impl WatertightRay {
    fn new(ray: &Ray) -> WatertightRay {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        // Keep the winding: swap when the dominant component is negative.
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let shear = DVec3::new(d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
        WatertightRay { origin: ray.origin, k: [kx, ky, kz], shear }
    }

    /// The ray parameter of the hit with the triangle, if any (`t` may be negative).
    #[inline]
    fn intersect(&self, tri: &[DVec3; 3]) -> Option<f64> {
        let [kx, ky, kz] = self.k;
        let s = self.shear;
        let a = tri[0] - self.origin;
        let b = tri[1] - self.origin;
        let c = tri[2] - self.origin;
        let (ax, ay) = (a[kx] - s.x * a[kz], a[ky] - s.y * a[kz]);
        let (bx, by) = (b[kx] - s.x * b[kz], b[ky] - s.y * b[kz]);
        let (cx, cy) = (c[kx] - s.x * c[kz], c[ky] - s.y * c[kz]);
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t = u * (s.z * a[kz]) + v * (s.z * b[kz]) + w * (s.z * c[kz]);
        Some(t / det)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad_mesh() -> TriangleMesh {
        // The wall x = 1, y ∈ [−1, 1], z ∈ [0, 1], as two triangles.
        let a = DVec3::new(1.0, -1.0, 0.0);
        let b = DVec3::new(1.0, 1.0, 0.0);
        let c = DVec3::new(1.0, 1.0, 1.0);
        let d = DVec3::new(1.0, -1.0, 1.0);
        TriangleMesh::new(&[[a, b, c], [a, c, d]]).unwrap()
    }

    #[test]
    fn mesh_rays_hit_and_miss_like_the_quad() {
        let m = quad_mesh();
        assert_eq!(m.len(), 2);
        let hit = |o: [f64; 3], d: [f64; 3]| m.hits(&Ray::new(DVec3::from(o), DVec3::from(d)));
        assert!(hit([0.0, 0.0, 0.4], [1.0, 0.0, 0.0]));
        // Exactly through the diagonal shared by the two triangles: watertight, no leak.
        assert!(hit([0.0, 0.0, 0.5], [1.0, 0.0, 0.0]));
        // (obvhs' own f32 Möller–Trumbore test misses that ray.)
        for i in 1..100 {
            let (y, z) = (-1.0 + 2.0 * i as f64 / 100.0, i as f64 / 100.0); // on the diagonal
            assert!(hit([0.0, y, z], [1.0, 0.0, 0.0]), "leak at y = {y}, z = {z}");
            assert!(hit([0.0, 0.0, 0.0], [1.0, y, z]), "leak towards y = {y}, z = {z}");
        }
        assert!(hit([0.0, 0.3, 0.2], [1.0, 0.1, 0.1]));
        assert!(!hit([0.0, 0.0, 1.5], [1.0, 0.0, 0.0]));
        assert!(!hit([0.0, 0.0, 0.5], [-1.0, 0.0, 0.0]));
        let h = m.intersect(&Ray::new(DVec3::new(0.0, 0.0, 0.4), DVec3::X)).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((h.normal.x.abs() - 1.0).abs() < 1e-12);
        let mut r = Ray::new(DVec3::new(0.0, 0.0, 0.4), DVec3::X);
        r.tmax = 0.9;
        assert!(!m.hits(&r));
    }

    /// The BVH finds exactly the hits of a brute-force loop over the triangles.
    #[test]
    fn bvh_queries_agree_with_brute_force() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/scenes/meshes/torus.obj");
        let m = TriangleMesh::load_obj(&path, 1.0, DVec3::ZERO).unwrap();
        assert_eq!(m.len(), 1024);
        let mut hits = 0;
        for i in 0..2000 {
            let u = (i as f64 + 0.5) / 2000.0;
            let v = (i as f64 * 0.618_033_988_749_895).fract();
            let w = (i as f64 * 0.754_877_666_246_693).fract();
            let origin = DVec3::new(4.0 * u - 2.0, 4.0 * v - 2.0, 1.0 * w - 0.5);
            let dir = brdf::warp::sample_uniform_sphere(glam::DVec2::new(v, w));
            let ray = Ray::new(origin, dir);
            let wt = WatertightRay::new(&ray);
            let brute = m
                .triangles()
                .iter()
                .filter_map(|t| wt.intersect(t))
                .filter(|&t| t > 0.0)
                .fold(f64::INFINITY, f64::min);
            let bvh = m.intersect(&ray).map_or(f64::INFINITY, |h| h.t);
            assert_eq!(bvh, brute, "ray {i}: {ray:?}");
            assert_eq!(m.hits(&ray), brute.is_finite(), "ray {i}");
            hits += brute.is_finite() as usize;
        }
        assert!(hits > 200, "{hits}");
        // Rays in the equatorial plane towards the axis meet the outer equator at 5 − 1.35
        // (their direction has a −0.0 z component).
        for k in 0..32 {
            let phi = k as f64 * std::f64::consts::TAU / 32.0 + 0.05;
            let dir = DVec3::new(phi.cos(), phi.sin(), 0.0);
            let ray = Ray::new(5.0 * dir, -dir);
            let wt = WatertightRay::new(&ray);
            let brute = m
                .triangles()
                .iter()
                .filter_map(|t| wt.intersect(t))
                .filter(|&t| t > 0.0)
                .fold(f64::INFINITY, f64::min);
            assert!((brute - 3.65).abs() < 0.01, "φ = {phi}: brute force {brute}");
            assert_eq!(m.intersect(&ray).map(|h| h.t), Some(brute), "φ = {phi}");
        }
    }

    #[test]
    fn obj_files_load_and_bad_ones_are_errors() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
        let m = TriangleMesh::from_obj_bytes(obj, 2.0, DVec3::new(0.0, 0.0, 1.0)).unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(m.max_along(DVec3::ZERO, DVec3::X), 2.0);
        assert_eq!(m.max_along(DVec3::ZERO, DVec3::Z), 1.0);
        assert!(TriangleMesh::from_obj_bytes(b"v 0 0 0\n", 1.0, DVec3::ZERO).is_err());
        let e = TriangleMesh::from_obj_bytes(b"v 0 0 0\nf 1 2 3\n", 1.0, DVec3::ZERO).unwrap_err();
        assert!(!e.is_empty());
        let e = TriangleMesh::new(&[[DVec3::ZERO, DVec3::X, DVec3::splat(f64::NAN)]]).unwrap_err();
        assert!(e.0.contains("non-finite"), "{e:?}");
        let e = TriangleMesh::new(&[[DVec3::ZERO, DVec3::X, DVec3::X]]).unwrap_err();
        assert!(e.0.contains("area"), "{e:?}");
    }
}
