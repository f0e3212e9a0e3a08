//! An f32 filter in front of the f64 watertight test: four triangles of a leaf at a time, it
//! rejects only triangles the f64 test of `mesh/watertight.rs` is proven to miss, so the exact
//! test runs on the few candidates left and the answers are those of the f64 test alone.
//!
//! # The test
//!
//! The same steps as the f64 test (Woop, Benthin & Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013), in f32: the vertices rounded to the nearest f32 (stored,
//! plane by plane, four triangles a pack), the origin and the f64 shear `sx, sy` rounded to the
//! nearest f32, then for each vertex `z = v_kz − o_kz`, `x = (v_kx − o_kx) − sx·z`,
//! `y = (v_ky − o_ky) − sy·z`, the edge functions `u = cx·by − cy·bx` (and cyclically `v`, `w`)
//! and `T = (u·a_z + v·b_z) + w·c_z` (the f64 test's `t · det`, divided by `sz = 1/d_kz`).
//!
//! # The bounds
//!
//! Let ε = 2⁻²⁴ (f32 rounding to nearest), η = 2⁻⁵³ (f64) and `B` the largest absolute coordinate
//! of the mesh and the ray origin. The reference values `X, Z, U, T` are those of real arithmetic
//! on the f64 vertices, origin and shear (kz is the dominant axis, so |sx|, |sy| ≤ 1 and
//! |X| ≤ 4B). Counting each rounding to first order (standard forward error analysis, Higham,
//! "Accuracy and Stability of Numerical Algorithms", 2nd ed., ch. 3), with the f32 values on the
//! right-hand sides:
//! - |z₃₂ − Z| ≤ α = 4εB (the vertex's, the origin's and the difference's roundings), and
//!   |x₃₂ − X|, |y₃₂ − Y| ≤ e = 16εB (2α, the shear's rounding 2εB, the product's and the
//!   difference's 4εB); the filter uses 17εB;
//! - |u₃₂ − U| ≤ e_u = e·(|bx| + |by| + |cx| + |cy|) + 2e² + 2ε(|cx·by| + |cy·bx|) (the inputs'
//!   errors through the two products, then their and the difference's roundings), and
//!   cyclically for `v`, `w`; the f64 test's own error, below 224ηB², is covered by a further
//!   2e² (e² = 289ε²B² > 224ηB²);
//! - |T₃₂ − T₆₄/sz| ≤ E_T = Σ e_u·|a_z| + α·Σ (|u| + e_u) + 3ε·(Σ |u|)(Σ |a_z|) + 2304ηB³
//!   (the inputs' errors through the three products, their and the two sums' roundings, and
//!   the f64 value's error: 1536ηB³ from its inputs, 768ηB³ from its roundings);
//!
//! plus an absolute slack for f32 underflow (at most 2⁻¹⁵⁰ per rounding, times at most
//! (4B)² ≤ 2⁶⁸ through the later products), with `B` restricted to [2⁻³², 2³²] so that nothing
//! overflows; outside that range every triangle goes to the f64 test. The bounds themselves are
//! evaluated in f32, with their constants enlarged by 10⁻⁴ to cover those roundings and the
//! second-order terms left out.
//!
//! A triangle is rejected when
//! - some edge function is below `−e_u` and some above `e_u` (each with its own bound): then the
//!   f64 values have both signs, which is the f64 test's miss; or
//! - all three are above their bounds (so the f64 ones are positive, and `det₆₄ > 0`) and
//!   `sign(sz)·T₃₂ < −E_T` (so `t₆₄ = T₆₄/det₆₄ < 0`), or the mirror with all three below: the
//!   hit is behind the origin, and queries have `tmin ≥ 0` (a zero that underflows is still
//!   `t ≤ tmin`).
//!
//! Everything else — the triangles the ray may hit, those whose hit lies beyond `tmax`, and the
//! near misses within the bounds — is a candidate for the f64 test. The bounds are local: they
//! grow with the triangle's size and distance from the ray (the f32 values), and with `B` only
//! through `e` and α.

use glam::{DVec3, Vec4};

use super::bvh::round_up;
use super::watertight::WatertightRay;

/// The triangles of a leaf (up to four), rounded to f32, plane by plane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pack {
    /// `p[vertex][axis][lane]`.
    p: [[[f32; 4]; 3]; 3],
    /// The index of lane 0's triangle in the mesh's f64 triangles (the others follow).
    pub(crate) first: u32,
    /// Bit l is set when lane l holds a triangle.
    pub(crate) lanes: u32,
}

impl Pack {
    /// The pack of `triangles` (at most four), the first being triangle `first` of the mesh.
    pub(crate) fn new(triangles: &[[DVec3; 3]], first: usize) -> Pack {
        assert!(triangles.len() <= 4, "a pack holds at most four triangles");
        let mut p = [[[0.0f32; 4]; 3]; 3];
        for (l, t) in triangles.iter().enumerate() {
            for (v, vertex) in t.iter().enumerate() {
                for a in 0..3 {
                    p[v][a][l] = vertex[a] as f32;
                }
            }
        }
        Pack { p, first: first as u32, lanes: (1 << triangles.len()) - 1 }
    }
}

/// ε = 2⁻²⁴.
const EPS: f64 = 1.0 / (1u32 << 24) as f64;
/// η = 2⁻⁵³.
const ETA: f64 = EPS / (1u32 << 29) as f64;
/// The enlargement of every constant of the bounds (their f32 evaluation, second-order terms).
const SAFETY: f64 = 1.0 + 1e-4;
/// The absolute slack of the edge bounds (f32 underflow).
const EDGE_SLACK: f64 = 1.0 / (1u128 << 100) as f64;
/// The absolute slack of the `T` bound (f32 underflow).
const T_SLACK: f64 = 1.0 / (1u128 << 70) as f64;
/// The range of `B` the bounds are stated for: [2⁻³², 2³²].
const B_RANGE: std::ops::RangeInclusive<f64> = 2.328_306_436_538_696_3e-10..=4_294_967_296.0;

/// The constants of the bounds for one value of `B`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    /// `e` = 17εB, the bound on the sheared coordinates' errors.
    e: f32,
    /// 4e² plus the underflow slack.
    e2: f32,
    /// 2ε, the products' rounding factor in `e_u`.
    products: f32,
    /// α = 4εB, the bound on `z`'s error.
    alpha: f32,
    /// 3ε, the rounding factor of `T`.
    sums: f32,
    /// 2304ηB³ plus the underflow slack.
    t0: f32,
}

impl Bounds {
    /// The bounds for `B = b`, scaled by `scale` (1 in queries; the tests try 0 to show that
    /// the bounds are needed), or `None` when `b` is outside the range they are stated for.
    pub(crate) fn new(b: f64, scale: f64) -> Option<Bounds> {
        if !B_RANGE.contains(&b) {
            return None;
        }
        let c = scale * SAFETY;
        let e = 17.0 * EPS * b;
        Some(Bounds {
            e: round_up(c * e),
            e2: round_up(c * (4.0 * e * e + EDGE_SLACK)),
            products: round_up(c * 2.0 * EPS),
            alpha: round_up(c * 4.0 * EPS * b),
            sums: round_up(c * 3.0 * EPS),
            t0: round_up(c * (2304.0 * ETA * b * b * b + T_SLACK)),
        })
    }
}

/// A ray prepared for the f32 filter, with the constants of its bounds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FilterRay {
    /// The origin's coordinates along kx, ky, kz, rounded to nearest.
    o: [f32; 3],
    k: [usize; 3],
    sx: f32,
    sy: f32,
    /// sign(sz) = sign(d_kz), as ±1.
    sign: f32,
    bounds: Bounds,
}

impl FilterRay {
    /// The filter for the watertight ray `w`, against a mesh whose largest absolute coordinate
    /// is `extent`, with the bounds scaled by `scale` (see [`Bounds::new`]), or `None` when `B`
    /// is outside the range the bounds are stated for.
    pub(crate) fn new(w: &WatertightRay, extent: f64, scale: f64) -> Option<FilterRay> {
        let b = w.parts().0.abs().max_element().max(extent);
        Some(Self::with_bounds(w, Bounds::new(b, scale)?))
    }

    /// [`FilterRay::new`] with scale 1, given `at_extent`, the bounds for `B = extent` (what
    /// `B` is for every origin within the mesh's extent: no per-ray constants then).
    #[inline(always)]
    pub(crate) fn for_mesh(
        w: &WatertightRay,
        extent: f64,
        at_extent: Option<&Bounds>,
    ) -> Option<FilterRay> {
        if w.parts().0.abs().max_element() <= extent {
            Some(Self::with_bounds(w, *at_extent?))
        } else {
            Self::new(w, extent, 1.0)
        }
    }

    #[inline(always)]
    fn with_bounds(w: &WatertightRay, bounds: Bounds) -> FilterRay {
        let (origin, k, shear) = w.parts();
        FilterRay {
            o: [origin[k[0]] as f32, origin[k[1]] as f32, origin[k[2]] as f32],
            k,
            sx: shear.x as f32,
            sy: shear.y as f32,
            sign: if shear.z < 0.0 { -1.0 } else { 1.0 },
            bounds,
        }
    }

    /// The lanes of `pack` the f64 test may hit at some `t > 0` (bit l for lane l).
    #[inline(always)]
    pub(crate) fn candidates(&self, pack: &Pack) -> u32 {
        let [kx, ky, kz] = self.k;
        let p = &pack.p;
        let (ox, oy, oz) = (Vec4::splat(self.o[0]), Vec4::splat(self.o[1]), Vec4::splat(self.o[2]));
        let (sx, sy) = (Vec4::splat(self.sx), Vec4::splat(self.sy));
        let sheared = |v: usize| {
            let z = Vec4::from_array(p[v][kz]) - oz;
            let x = (Vec4::from_array(p[v][kx]) - ox) - sx * z;
            let y = (Vec4::from_array(p[v][ky]) - oy) - sy * z;
            (x, y, z)
        };
        let (ax, ay, az) = sheared(0);
        let (bx, by, bz) = sheared(1);
        let (cx, cy, cz) = sheared(2);
        let (pu, qu) = (cx * by, cy * bx);
        let (pv, qv) = (ax * cy, ay * cx);
        let (pw, qw) = (bx * ay, by * ax);
        let (u, v, w) = (pu - qu, pv - qv, pw - qw);
        // The edge bounds e_u, e_v, e_w.
        let c = &self.bounds;
        let (e, e2, products) = (Vec4::splat(c.e), Vec4::splat(c.e2), Vec4::splat(c.products));
        let (sa, sb, sc) = (ax.abs() + ay.abs(), bx.abs() + by.abs(), cx.abs() + cy.abs());
        let eu = (e * (sb + sc) + e2) + products * (pu.abs() + qu.abs());
        let ev = (e * (sa + sc) + e2) + products * (pv.abs() + qv.abs());
        let ew = (e * (sa + sb) + e2) + products * (pw.abs() + qw.abs());
        let (un, vn, wn) = (u.cmplt(-eu), v.cmplt(-ev), w.cmplt(-ew));
        let (up, vp, wp) = (u.cmpgt(eu), v.cmpgt(ev), w.cmpgt(ew));
        let outside = (un | vn | wn) & (up | vp | wp);
        let q = ((u * az + v * bz) + w * cz) * Vec4::splat(self.sign);
        // The bound E_T.
        let (azabs, bzabs, czabs) = (az.abs(), bz.abs(), cz.abs());
        let su = (u.abs() + v.abs()) + w.abs();
        let et = ((eu * azabs + ev * bzabs) + ew * czabs)
            + Vec4::splat(c.alpha) * ((su + eu) + (ev + ew))
            + Vec4::splat(c.sums) * (su * ((azabs + bzabs) + czabs))
            + Vec4::splat(c.t0);
        let behind = (up & vp & wp & q.cmplt(-et)) | (un & vn & wn & q.cmpgt(et));
        !(outside | behind).bitmask() & pack.lanes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriangleMesh;
    use crate::shapes::Ray;
    use rand::{RngExt, SeedableRng};

    /// A wavy height field of 2 n² triangles over [−1, 1]², scaled and translated.
    fn wavy_grid(n: usize, scale: f64, translate: DVec3) -> Vec<[DVec3; 3]> {
        let p = |i: usize, j: usize| {
            let (x, y) = (-1.0 + 2.0 * i as f64 / n as f64, -1.0 + 2.0 * j as f64 / n as f64);
            DVec3::new(x, y, 0.3 * (3.0 * x).sin() * (2.0 * y).cos()) * scale + translate
        };
        crate::mesh::benchmark::grid_triangles(n, n, p)
    }

    /// What the filter does with the f64 test's hits at t > 0 over rays aimed at the vertices,
    /// at points of the edges and at random points of the meshes, and rays leaving or arriving at
    /// their surface 10⁻³ to 10⁻⁸ of their size from it (the torus of
    /// `data/scenes/meshes`, wavy grids at scales 10⁻⁵, 1 and 10⁵ translated by 20 times their
    /// size), from near and far: (f64 hits, hits rejected, f64 misses, misses rejected), the
    /// misses counted for the near rays only (far origins make `B`, hence the bound, larger).
    fn filter_against_f64(scale: f64) -> (usize, usize, usize, usize) {
        let torus = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/scenes/meshes/torus.obj");
        let meshes = [
            TriangleMesh::load_obj(&torus, 1.0, DVec3::ZERO).unwrap().triangles().to_vec(),
            wavy_grid(12, 1.0, DVec3::ZERO),
            wavy_grid(12, 1e-5, DVec3::new(2e-4, -2e-4, 1e-4)),
            wavy_grid(12, 1e5, DVec3::new(2e6, 1e6, -2e6)),
        ];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(23);
        let (mut hits, mut hits_rejected, mut misses, mut misses_rejected) = (0, 0, 0, 0);
        for tris in &meshes {
            let extent = tris.iter().flatten().map(|v| v.abs().max_element()).fold(0.0, f64::max);
            let packs: Vec<Pack> =
                tris.chunks(4).enumerate().map(|(i, c)| Pack::new(c, 4 * i)).collect();
            let (lo, hi) = tris
                .iter()
                .flatten()
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                });
            let size = (hi - lo).max_element();
            for k in 0..600 {
                let tri = tris[rng.random_range(0..tris.len())];
                let spread = if k % 5 == 0 { 50.0 } else { 1.5 };
                let u = DVec3::new(rng.random(), rng.random(), rng.random());
                let o = (lo + hi) / 2.0 + (u - 0.5) * spread * size;
                let target = match k % 3 {
                    0 => tri[rng.random_range(0..3)],
                    1 => {
                        let (a, b) = (tri[rng.random_range(0..3)], tri[rng.random_range(0..3)]);
                        a + (b - a) * rng.random::<f64>()
                    }
                    _ => {
                        let (r, s) = (rng.random::<f64>(), rng.random::<f64>());
                        let (r, s) = if r + s > 1.0 { (1.0 - r, 1.0 - s) } else { (r, s) };
                        tri[0] + (tri[1] - tri[0]) * r + (tri[2] - tri[0]) * s
                    }
                };
                let mut ray = Ray::new(o, target - o);
                if k % 4 == 3 {
                    // Leaving the surface (or arriving at it) at a small offset along the normal:
                    // the own triangle is hit just behind the origin, or just in front of it.
                    let c = (tri[0] + tri[1] + tri[2]) / 3.0;
                    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                    let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    let offset = size * 10f64.powi(-rng.random_range(3..9));
                    let local = brdf::warp::sample_cosine_hemisphere(glam::DVec2::new(
                        rng.random(),
                        rng.random(),
                    ));
                    let toward = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    let dir = brdf::geometry::Frame::from_axis(toward * side * n).from_frame(local);
                    ray = Ray::new(c + offset * side * n, dir);
                }
                let w = WatertightRay::new(&ray);
                let f = FilterRay::new(&w, extent, scale).expect("B in range");
                for pack in &packs {
                    let candidates = f.candidates(pack);
                    for l in 0..pack.lanes.count_ones() as usize {
                        let t = &tris[pack.first as usize + l];
                        let kept = candidates >> l & 1 == 1;
                        if w.intersect(t).is_some_and(|t| t > 0.0) {
                            hits += 1;
                            hits_rejected += !kept as usize;
                        } else if spread < 2.0 {
                            misses += 1;
                            misses_rejected += !kept as usize;
                        }
                    }
                }
            }
        }
        (hits, hits_rejected, misses, misses_rejected)
    }

    /// With the stated bound the filter keeps every f64 hit — including those through the
    /// edges and vertices, where the f64 edge functions are zero or nearly — and rejects almost
    /// every miss of the rays from near the mesh.
    #[test]
    fn the_filter_never_rejects_an_f64_hit() {
        let (hits, hits_rejected, misses, misses_rejected) = filter_against_f64(1.0);
        assert!(hits > 4000, "{hits}");
        assert_eq!(hits_rejected, 0, "{hits_rejected} of {hits} f64 hits rejected");
        assert!(misses_rejected as f64 > 0.98 * misses as f64, "{misses_rejected} of {misses}");
    }

    /// Without the bound (the plain f32 test) the filter rejects about half of the f64 hits on
    /// rays through edges and vertices: the bound is what the previous test relies on. (It is a
    /// worst case: in this test no hit is rejected with 1 % of it.)
    #[test]
    fn without_the_bound_the_filter_rejects_f64_hits() {
        let (hits, hits_rejected, ..) = filter_against_f64(0.0);
        assert!(hits_rejected > hits / 5, "{hits_rejected} of {hits} rejected");
    }

    /// Hits behind the origin are rejected (rays leaving a surface see their own triangle's
    /// plane behind them), hits in front are kept, and B outside [2⁻³², 2³²] has no filter.
    #[test]
    fn hits_behind_the_origin_are_rejected_and_b_is_bounded() {
        let tri =
            [DVec3::new(1.0, -1.0, -1.0), DVec3::new(1.0, 1.0, -1.0), DVec3::new(1.0, 0.0, 1.0)];
        let pack = Pack::new(&[tri, tri], 0);
        for (dir, expected) in [(DVec3::X, 0b11), (-DVec3::X, 0), (DVec3::new(1.0, 5.0, 0.0), 0)] {
            let w = WatertightRay::new(&Ray::new(DVec3::ZERO, dir));
            assert_eq!(FilterRay::new(&w, 1.0, 1.0).unwrap().candidates(&pack), expected, "{dir}");
        }
        let w = WatertightRay::new(&Ray::new(DVec3::ZERO, DVec3::X));
        assert!(FilterRay::new(&w, 1e10, 1.0).is_none());
        assert!(FilterRay::new(&w, 1e-11, 1.0).is_none());
    }
}
