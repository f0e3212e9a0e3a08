//! The procedural meshes and shadow rays of the shadow-ray benchmark (`benches/shadow_rays.rs`)
//! and of the Embree comparison (`examples/mesh_vs_embree.rs`), so that both trace exactly the
//! same rays: a 51 200-triangle torus with rays leaving its own surface (the ambient-occlusion
//! case) and a 51 200-triangle height field with rays leaving the ground (grazing rays that skim
//! the surface, a hard case). Directions are cosine-distributed about the normal (the local +z
//! of [`brdf::geometry::Frame::from_axis`]), unit length, `tmin = 0`, `tmax = ∞`.

use brdf::warp::sample_cosine_hemisphere;
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};

use super::TriangleMesh;
use crate::shapes::Ray;

/// The number of rays of each benchmark set.
pub const RAYS: usize = 1 << 18;

/// `RAYS` rays leaving random points of the ground z = h(x, y), x, y ∈ [−3, 3], 10⁻³ above it, in
/// cosine-distributed directions about +z (seed 7).
pub fn ground_rays(height: impl Fn(f64, f64) -> f64) -> Vec<Ray> {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    (0..RAYS)
        .map(|_| {
            let (x, y) = (rng.random::<f64>() * 6.0 - 3.0, rng.random::<f64>() * 6.0 - 3.0);
            let dir = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
            Ray::new(DVec3::new(x, y, height(x, y) + 1e-3), dir)
        })
        .collect()
}

/// The height of the benchmark terrain: rolling hills.
pub fn terrain_height(x: f64, y: f64) -> f64 {
    0.35 * (1.3 * x).sin() * (0.9 * y).cos() + 0.15 * (2.7 * x + 1.1 * y).sin()
}

/// The triangles of a 160 × 160 height field z = [`terrain_height`] over [−4, 4]² (51 200).
pub fn terrain_triangles() -> Vec<[DVec3; 3]> {
    let n = 160;
    let p = |i: usize, j: usize| {
        let (x, y) = (-4.0 + 8.0 * i as f64 / n as f64, -4.0 + 8.0 * j as f64 / n as f64);
        DVec3::new(x, y, terrain_height(x, y))
    };
    grid_triangles(n, n, p)
}

/// The two triangles of every cell of an `nu` × `nv` grid of vertices `p(i, j)`
/// (i ≤ nu, j ≤ nv), cell by cell in the order (i, j): (i, j) (i+1, j) (i+1, j+1) and
/// (i, j) (i+1, j+1) (i, j+1).
pub fn grid_triangles(nu: usize, nv: usize, p: impl Fn(usize, usize) -> DVec3) -> Vec<[DVec3; 3]> {
    let mut tris = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    tris
}

/// The terrain mesh and its rays ([`ground_rays`] of [`terrain_height`]).
pub fn terrain_and_rays() -> (TriangleMesh, Vec<Ray>) {
    let mesh = TriangleMesh::new(&terrain_triangles()).expect("the terrain is a valid mesh");
    (mesh, ground_rays(terrain_height))
}

/// The triangles of a 320 × 80 torus about the z axis (R = 1, r = 0.35; 51 200 triangles).
pub fn torus_triangles() -> Vec<[DVec3; 3]> {
    let (nu, nv) = (320, 80);
    let p = |i: usize, j: usize| {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        let v = std::f64::consts::TAU * j as f64 / nv as f64;
        DVec3::new(
            (1.0 + 0.35 * v.cos()) * u.cos(),
            (1.0 + 0.35 * v.cos()) * u.sin(),
            0.35 * v.sin(),
        )
    };
    grid_triangles(nu, nv, p)
}

/// The torus and `RAYS` rays leaving the centroids of its triangles, in surface order (as a
/// renderer's neighbouring pixels would shoot them; about five consecutive rays share a
/// triangle, hence an origin), 10⁻⁴ along the outward normal, in cosine-distributed directions
/// about it (seed 11).
pub fn torus_and_rays() -> (TriangleMesh, Vec<Ray>) {
    let tris = torus_triangles();
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
    let rays = (0..RAYS)
        .map(|k| {
            let t = &tris[k * tris.len() / RAYS];
            let c = (t[0] + t[1] + t[2]) / 3.0;
            let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
            let outward = c - DVec3::new(c.x, c.y, 0.0).normalize();
            let n = if n.dot(outward) < 0.0 { -n } else { n };
            let local = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
            Ray::new(c + 1e-4 * n, brdf::geometry::Frame::from_axis(n).from_frame(local))
        })
        .collect();
    (TriangleMesh::new(&tris).expect("the torus is a valid mesh"), rays)
}
