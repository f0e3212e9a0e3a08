//! Triangle meshes, loaded from Wavefront OBJ (`tobj`) and traced through an eight-wide BVH
//! (`mesh/bvh.rs`: built by obvhs — PLOC, reinsertion, SAH leaf collapse — and traversed by our own
//! code).
//!
//! The vertices and the ray/triangle test are f64; the test is watertight (Woop, Benthin & Wald,
//! "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013; `mesh/watertight.rs`): a ray through an
//! edge shared by two triangles hits at least one of them, so no shadow ray leaks through the seams
//! of a closed mesh. The BVH boxes are f32: the triangles' f64 bounds padded by [`BOX_PADDING`]
//! (relative) and rounded outwards, and the f64 ray is converted with outward rounding so that the
//! f32 box tests never skip a box the f64 ray meets (the argument is in `mesh/bvh.rs`). In each
//! leaf an f32 filter tests its (up to) four triangles at once and rejects only those the f64
//! test provably misses (`mesh/filter.rs`, with its error bounds), so the f64 test runs on a few
//! candidates and every answer is still the f64 test's. Shadow rays stop at the first triangle
//! hit in `(tmin, tmax)`. Self-intersection is the caller's concern:
//! shadow rays leaving a mesh surface start at an offset of [`MESH_RAY_OFFSET`] (relative) along
//! the normal.

pub mod benchmark;
mod bvh;
mod filter;
mod watertight;

use std::ops::Range;
use std::path::Path;

use glam::DVec3;
use obvhs::aabb::Aabb;

use self::bvh::{BoxRay, Visit, WideBvh, round_down, round_up};
use self::filter::{Bounds, FilterRay, Pack};
use self::watertight::WatertightRay;
use crate::shapes::{Ray, ShapeHit};

/// The relative offset along the normal for rays that leave a mesh surface. The hit points of
/// the f64 watertight test lie within a few f64 ulps of their triangle's plane, so 1e-4 relative
/// to the scale of the coordinates is a wide margin.
pub const MESH_RAY_OFFSET: f64 = 1e-4;

/// The relative padding (of the largest absolute coordinate, plus one) of the BVH boxes. The f32
/// conversion needs none (it rounds outwards). The f64 triangle test can report a hit a few ulps of
/// the coordinates outside the exact triangle; the traversal's relative margin (2⁻²⁰ of the
/// distance, see `mesh/bvh.rs`) covers that except next to the ray origin, and the padding covers
/// it there.
pub const BOX_PADDING: f64 = 1e-6;

/// The number of children of a BVH node.
const WIDTH: usize = 8;
/// The most triangles in a BVH leaf (the SAH collapse decides, up to this).
const MAX_LEAF: u32 = 4;
/// The cost of a node test relative to a triangle test, for the SAH leaf collapse: 4, since the
/// f32 filter tests a leaf's (up to) four triangles at once (1 gave leaves of 1.8 triangles on
/// average on the benchmark meshes, 4 gives 3.3, and 7–40 % more rays per second, measured).
const TRAVERSAL_COST: f32 = 4.0;

/// A triangle mesh with its BVH.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    bvh: WideBvh<WIDTH>,
    /// The leaves' triangles rounded to f32, one pack per leaf (`mesh/filter.rs`).
    packs: Vec<Pack>,
    /// The vertices in BVH order (f64).
    vertices: Vec<[DVec3; 3]>,
    /// The unit geometric normals in the same order (f64).
    normals: Vec<DVec3>,
    /// The largest absolute coordinate of a vertex.
    extent: f64,
    /// The f32 filter's bounds for rays from within the extent (`None` outside their range).
    bounds: Option<Bounds>,
}

/// The work one query did: nodes and triangles tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraversalCost {
    /// BVH nodes tested (each tests the boxes of its children, up to eight).
    pub nodes: usize,
    /// Ray/triangle tests (f32 filter or f64 test).
    pub triangles: usize,
    /// The f64 watertight tests among them (the triangles the f32 filter let through).
    pub exact: usize,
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
        let extent = kept.iter().flatten().map(|v| v.abs().max_element()).fold(0.0, f64::max);
        let pad = BOX_PADDING * (1.0 + extent);
        let boxes: Vec<Aabb> = kept
            .iter()
            .map(|t| {
                let lo = t[0].min(t[1]).min(t[2]) - pad;
                let hi = t[0].max(t[1]).max(t[2]) + pad;
                Aabb::new(lo.to_array().map(round_down).into(), hi.to_array().map(round_up).into())
            })
            .collect();
        let (bvh, order) = WideBvh::build(&boxes, MAX_LEAF, TRAVERSAL_COST);
        let vertices: Vec<[DVec3; 3]> = order.iter().map(|&i| kept[i as usize]).collect();
        let normals =
            vertices.iter().map(|t| (t[1] - t[0]).cross(t[2] - t[0]).normalize()).collect();
        let packs = (0..bvh.leaf_count())
            .map(|leaf| {
                let range = bvh.leaf_range(leaf);
                Pack::new(&vertices[range.clone()], range.start)
            })
            .collect();
        let bounds = Bounds::new(extent, 1.0);
        Ok(TriangleMesh { bvh, packs, vertices, normals, extent, bounds })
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

    /// The number of BVH nodes.
    pub fn node_count(&self) -> usize {
        self.bvh.node_count()
    }

    /// The number of BVH leaves.
    pub fn leaf_count(&self) -> usize {
        self.bvh.leaf_count()
    }

    /// The watertight form of the ray, or `None` when it can hit nothing (non-finite or zero
    /// direction, non-finite origin, empty or NaN interval).
    #[inline(always)]
    fn watertight(ray: &Ray) -> Option<WatertightRay> {
        let valid = ray.origin.is_finite()
            && ray.dir.is_finite()
            && ray.dir != DVec3::ZERO
            && ray.tmin < ray.tmax;
        valid.then(|| WatertightRay::new(ray))
    }

    /// The ray converted for the BVH, when the conversion is conservative for it (see
    /// `mesh/bvh.rs`); else the queries test every triangle.
    #[inline(always)]
    fn box_ray(&self, ray: &Ray) -> Option<BoxRay> {
        BoxRay::usable(ray.origin, ray.dir, ray.tmin, self.extent)
            .then(|| BoxRay::new(ray.origin, ray.dir, ray.tmin, ray.tmax))
    }

    /// True when the ray meets a triangle at some `t ∈ (tmin, tmax)` (stops at the first hit).
    #[inline]
    pub fn hits(&self, ray: &Ray) -> bool {
        self.any_hit(ray, || {}, |_, _| {})
    }

    /// [`TriangleMesh::hits`], adding the work it did to `cost`.
    pub fn hits_counting(&self, ray: &Ray, cost: &mut TraversalCost) -> bool {
        let mut c = TraversalCost::default();
        let hit = self.any_hit(
            ray,
            || c.nodes += 1,
            |n, exact| {
                c.triangles += n;
                c.exact += exact;
            },
        );
        cost.nodes += c.nodes;
        cost.triangles += c.triangles;
        cost.exact += c.exact;
        hit
    }

    /// [`TriangleMesh::hits`] without the BVH: every triangle is tested. The reference the BVH
    /// is checked against.
    pub fn hits_every_triangle(&self, ray: &Ray) -> bool {
        let Some(w) = Self::watertight(ray) else { return false };
        self.vertices.iter().any(|t| w.hit_within(t, ray.tmin, ray.tmax).is_some())
    }

    /// The shadow-ray query; `node` is called for each node tested, `triangles` with the number
    /// of triangles of each leaf tested and how many of them the f64 test saw.
    #[inline(always)]
    fn any_hit(
        &self,
        ray: &Ray,
        node: impl FnMut(),
        mut triangles: impl FnMut(usize, usize),
    ) -> bool {
        let Some(w) = Self::watertight(ray) else { return false };
        let Some(b) = self.box_ray(ray) else {
            triangles(self.vertices.len(), self.vertices.len());
            return self.hits_every_triangle(ray);
        };
        let (tmin, tmax) = (ray.tmin, ray.tmax);
        let vertices = &self.vertices;
        // `box_ray` is `Some` only for tmin ≥ 0, which the filter needs.
        let Some(f) = FilterRay::for_mesh(&w, self.extent, self.bounds.as_ref()) else {
            return self.bvh.traverse(&b, node, |leaf, count, _| {
                triangles(count, count);
                for t in &vertices[self.bvh.leaf_range(leaf)] {
                    if w.hit_within(t, tmin, tmax).is_some() {
                        return Visit::Stop;
                    }
                }
                Visit::Continue
            });
        };
        // A plain loop, inlined into the traversal: a call (`Iterator::any` is not inlined)
        // would spill the ray's vector registers at every leaf.
        self.bvh.traverse(&b, node, |leaf, count, _| {
            let pack = &self.packs[leaf];
            let mut candidates = f.candidates(pack);
            triangles(count, candidates.count_ones() as usize);
            while candidates != 0 {
                let t = &vertices[pack.first as usize + candidates.trailing_zeros() as usize];
                candidates &= candidates - 1;
                if w.hit_within(t, tmin, tmax).is_some() {
                    return Visit::Stop;
                }
            }
            Visit::Continue
        })
    }

    /// The nearest hit among the triangles `range` that is nearer than `best`.
    #[inline(always)]
    fn nearest(
        &self,
        w: &WatertightRay,
        ray: &Ray,
        range: Range<usize>,
        mut best: Option<(f64, usize)>,
    ) -> Option<(f64, usize)> {
        for i in range {
            let tmax = best.map_or(ray.tmax, |b| b.0);
            if let Some(t) = w.hit_within(&self.vertices[i], ray.tmin, tmax) {
                best = Some((t, i));
            }
        }
        best
    }

    /// The nearest intersection with `t ∈ (tmin, tmax)` and the triangle's geometric normal.
    pub fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        let w = Self::watertight(ray)?;
        let Some(b) = self.box_ray(ray) else { return self.intersect_every_triangle(ray) };
        let f = FilterRay::for_mesh(&w, self.extent, self.bounds.as_ref());
        let mut best = None;
        self.bvh.traverse(
            &b,
            || {},
            |leaf, _, bound| {
                best = match &f {
                    Some(f) => {
                        let pack = &self.packs[leaf];
                        let mut candidates = f.candidates(pack);
                        while candidates != 0 {
                            let i = pack.first as usize + candidates.trailing_zeros() as usize;
                            candidates &= candidates - 1;
                            best = self.nearest(&w, ray, i..i + 1, best);
                        }
                        best
                    }
                    None => self.nearest(&w, ray, self.bvh.leaf_range(leaf), best),
                };
                if let Some((t, _)) = best {
                    // Rounded up: the traversal never prunes a box holding a nearer hit.
                    *bound = round_up(t);
                }
                Visit::Continue
            },
        );
        best.map(|(t, id)| ShapeHit { t, normal: self.normals[id] })
    }

    /// [`TriangleMesh::intersect`] without the BVH: every triangle is tested (ties go to the
    /// first triangle in BVH order, as in the BVH query when the two share a leaf).
    pub fn intersect_every_triangle(&self, ray: &Ray) -> Option<ShapeHit> {
        let w = Self::watertight(ray)?;
        let best = self.nearest(&w, ray, 0..self.vertices.len(), None);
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
        self.extent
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

    /// A wavy height field of 2 n² triangles over [−1, 1]², scaled and translated.
    fn wavy_grid(n: usize, scale: f64, translate: DVec3) -> TriangleMesh {
        let p = |i: usize, j: usize| {
            let (x, y) = (-1.0 + 2.0 * i as f64 / n as f64, -1.0 + 2.0 * j as f64 / n as f64);
            DVec3::new(x, y, 0.3 * (3.0 * x).sin() * (2.0 * y).cos()) * scale + translate
        };
        TriangleMesh::new(&benchmark::grid_triangles(n, n, p)).unwrap()
    }

    /// The BVH queries give exactly the brute-force answers (every triangle tested) on rays of
    /// every kind: random, aimed at vertices and at points of edges (where the watertight test
    /// decides between neighbours), leaving the surface, axis-aligned from origins in the
    /// planes of the boxes, from far away, bounded at exactly the brute-force hit distance or
    /// one ulp past it — on meshes at scales 1e-5, 1 and 1e5 (translated by 20 times their
    /// size).
    #[test]
    fn bvh_agrees_with_every_triangle_on_rays_of_every_kind() {
        use rand::{RngExt, SeedableRng};
        let torus = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/scenes/meshes/torus.obj");
        let meshes = [
            TriangleMesh::load_obj(&torus, 1.0, DVec3::ZERO).unwrap(),
            wavy_grid(30, 1.0, DVec3::ZERO),
            wavy_grid(30, 1e-5, DVec3::new(2e-4, -2e-4, 1e-4)),
            wavy_grid(30, 1e5, DVec3::new(2e6, 1e6, -2e6)),
        ];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(17);
        let (mut rays, mut hits) = (0, 0);
        for mesh in &meshes {
            let tris = mesh.triangles();
            let (lo, hi) = tris
                .iter()
                .flatten()
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                });
            let size = (hi - lo).max_element();
            let random_point = |rng: &mut rand_pcg::Pcg64Mcg, spread: f64| {
                let u = DVec3::new(rng.random(), rng.random(), rng.random());
                (lo + hi) / 2.0 + (u - 0.5) * spread * size
            };
            let mut check = |ray: Ray| {
                let brute = mesh.intersect_every_triangle(&ray).map(|h| h.t);
                assert_eq!(mesh.intersect(&ray).map(|h| h.t), brute, "{ray:?}");
                assert_eq!(mesh.hits(&ray), brute.is_some(), "{ray:?}");
                assert_eq!(mesh.hits_every_triangle(&ray), brute.is_some(), "{ray:?}");
                rays += 1;
                hits += brute.is_some() as usize;
                brute
            };
            for k in 0..2400 {
                let tri = tris[rng.random_range(0..tris.len())];
                // Some origins far away: 200 sizes (the BVH), 10⁸ sizes (every triangle).
                let spread = match k % 16 {
                    0 | 8 => 200.0,
                    4 => 1e8,
                    _ => 2.0,
                };
                let o = random_point(&mut rng, spread);
                let target = match k % 4 {
                    0 => tri[rng.random_range(0..3)],
                    1 => {
                        let (a, b) = (tri[0], tri[rng.random_range(1..3)]);
                        a + (b - a) * rng.random::<f64>()
                    }
                    2 => random_point(&mut rng, 1.0),
                    _ => (tri[0] + tri[1] + tri[2]) / 3.0,
                };
                let mut ray = Ray::new(o, target - o);
                if k % 4 == 3 {
                    // Leaving the surface at the centroid, to either side.
                    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                    let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    let u = glam::DVec2::new(rng.random(), rng.random());
                    let local = brdf::warp::sample_cosine_hemisphere(u);
                    let n = side * n;
                    ray = Ray::new(
                        target + MESH_RAY_OFFSET * size * n,
                        brdf::geometry::Frame::from_axis(n).from_frame(local),
                    );
                }
                if let Some(t) = check(ray) {
                    check(Ray { tmax: t, ..ray });
                    check(Ray { tmax: t.next_up(), ..ray });
                    check(Ray { tmin: t, ..ray });
                    check(Ray { tmin: -t, ..ray }); // behind the origin too: every triangle
                }
                // Axis-aligned, from an origin sharing coordinates with a vertex: the ray lies
                // in the planes of boxes (0 · ∞ in the slab test).
                let v = tri[rng.random_range(0..3)];
                let a = rng.random_range(0..3);
                let mut o = v;
                o[a] = if rng.random_bool(0.5) { lo[a] - size } else { hi[a] + size };
                let mut d = DVec3::ZERO;
                d[a] = (v[a] - o[a]).signum();
                check(Ray::new(o, d));
            }
        }
        assert!(rays > 20_000 && hits > rays / 3, "{hits} hits of {rays} rays");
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
