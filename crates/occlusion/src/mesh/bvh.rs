//! A wide BVH over f32 boxes, traversed conservatively by f64 rays.
//!
//! # Build
//!
//! obvhs builds a binary BVH over the triangles' boxes: PLOC (Meister & Bittner, "Parallel
//! Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", TVCG 2018), then
//! parallel reinsertion (Meister & Bittner, "Parallel Reinsertion for Bounding Volume Hierarchy
//! Optimization", Eurographics 2018) and an SAH leaf collapse. Each node of the wide tree takes
//! the children of a binary node and repeatedly opens the one with the largest surface area
//! until it has `W` (Wald, Benthin & Boulos, "Getting Rid of Packets", RT 2008, §3). The child
//! boxes of a node are stored plane by plane (`[lo x; hi x; …]`, `W` lanes each), so one node
//! test is a few 4-wide f32 operations per plane, which the compiler vectorises.
//!
//! A single ray's traversal is one chain of dependent steps (load a node, test its boxes, pick
//! the next node), so its speed is the latency of a step times the number of steps: a wide node
//! costs little more latency than a narrow one (its lanes are independent) and the tree is
//! shallower. The step is kept short: no slack arithmetic per box (it is folded into the ray),
//! minima and maxima as trees, and the first inner child visited without a stack round trip.
//!
//! # Why the traversal never skips a box the f64 ray meets
//!
//! The boxes hold f32 bounds rounded outwards from the f64 ones, so they contain their
//! triangles. A ray o + t·d, t ∈ [tmin, tmax] with tmin ≥ 0, given in f64, is converted so that
//! every rounding makes a slab wider, never narrower:
//!
//! 1. For the plane a slab is entered through (`lo` when d > 0, `hi` when d < 0) the origin is
//!    rounded up when d > 0 and down when d < 0, and the other way for the exit plane; so
//!    `(plane − o′)/d` is at most the exact entry distance and at least the exact exit distance.
//! 2. The entry planes are multiplied by `1/d` scaled by (1 − 2⁻²⁰), the exit planes by `1/d`
//!    scaled by (1 + 2⁻²⁰). The roundings left — of `1/d` and its scaling (f64, 2⁻⁵³ each), of
//!    their conversion to f32, of the subtraction and of the product (2⁻²⁴ each) — change a
//!    distance by a factor within (1 ± 2⁻²⁴)³(1 ± 2⁻⁵³)², which 2⁻²⁰ outweighs: a computed
//!    entry distance that is ≥ 0 is at most the exact one, a computed exit distance at least the
//!    exact one (the idea of Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013, with the margin
//!    moved into the ray). Rounding keeps signs, so a negative computed distance means a
//!    negative exact one: an entry behind the origin is irrelevant since the interval starts at
//!    `tmin ≥ 0`, and an exit behind it means the box is missed anyway. `tmin` is rounded down,
//!    `tmax` up. Products that underflow lose the relative bound but err by at most 2⁻¹⁵⁰: the
//!    test is `near ≤ far + 2⁻¹²⁶`.
//! 3. A direction component below 10⁻³⁰ of the largest one is set to zero: over the scene that
//!    moves the ray by less than 10⁻²⁹ of its extent, far below the box padding. Every other
//!    `1/d` is then a finite f32 (≤ 10³⁸ when the largest component is at least 10⁻⁸).
//! 4. A zero component gives `1/d = +∞`; `(plane − o′)·∞` is ±∞ with the sign of `plane − o′`,
//!    which by (1) errs towards "inside the slab", or NaN when the origin lies on the plane.
//!    Slab distances are combined as `if t > near { t } else { near }` (and the mirror for far)
//!    with `t` the possibly-NaN operand, which ignores a NaN, i.e. counts the slab as not
//!    restricting the ray — conservative.
//! 5. Overflow: a product that overflows gives +∞ for an exit distance (conservative); an entry
//!    distance can only overflow when it exceeds the exit distance along the dominant axis, which
//!    is below 10³⁴ given the bounds [`BoxRay::usable`] checks, so the box is missed in exact
//!    arithmetic too.
//!
//! Rays outside those bounds (negative `tmin`, huge or tiny directions, origins far outside the
//! mesh) are the caller's to handle; the mesh tests them against every triangle.

use std::ops::Range;

use glam::{DVec3, Vec4};
use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::leaf_collapser::collapse;
use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};

/// The relative margin folded into the inverse direction: 2⁻²⁰.
const MARGIN: f64 = 1.0 / (1u32 << 20) as f64;
/// The absolute slack of the box test, for products that underflow.
const ABS_SLACK: f32 = f32::MIN_POSITIVE;
/// Direction components below this fraction of the largest one are set to zero.
const FLUSH: f64 = 1e-30;

/// `W` child boxes, plane by plane, and what each child is.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Node<const W: usize> {
    /// `planes[2a][lane]` is the lower bound of the lane's box along axis a, `planes[2a + 1]`
    /// the upper one. Empty lanes hold the empty box (+∞, −∞), which no ray meets.
    planes: [[f32; W]; 6],
    /// An inner child's node index, or a leaf's first triangle.
    child: [u32; W],
    /// The number of triangles of a leaf lane; 0 for an inner child or an empty lane.
    count: [u16; W],
    /// Bit i is set when lane i is a leaf.
    leaves: u32,
    /// Bit i is set when lane i is an inner child.
    inner: u32,
}

impl<const W: usize> Node<W> {
    const EMPTY: Self = Node {
        planes: [
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
        ],
        child: [0; W],
        count: [0; W],
        leaves: 0,
        inner: 0,
    };

    fn set_box(&mut self, lane: usize, b: &Aabb) {
        for a in 0..3 {
            self.planes[2 * a][lane] = b.min[a];
            self.planes[2 * a + 1][lane] = b.max[a];
        }
    }

    /// The lanes whose box the ray meets within `[ray.tmin, tmax]` (bit i for lane i).
    #[inline(always)]
    fn intersect(&self, ray: &BoxRay, tmax: f32) -> u32 {
        let p = &self.planes;
        let [ex, ey, ez] = ray.entry_plane;
        let (o, inv) = (&ray.entry_origin, &ray.entry_inv);
        let (q, qinv) = (&ray.exit_origin, &ray.exit_inv);
        let (mut near, mut far) = ([0.0f32; W], [0.0f32; W]);
        for l in 0..W {
            let nx = (p[ex][l] - o[0]) * inv[0];
            let ny = (p[ey][l] - o[1]) * inv[1];
            let nz = (p[ez][l] - o[2]) * inv[2];
            let fx = (p[ex ^ 1][l] - q[0]) * qinv[0];
            let fy = (p[ey ^ 1][l] - q[1]) * qinv[1];
            let fz = (p[ez ^ 1][l] - q[2]) * qinv[2];
            // Each `if` keeps its right-hand side when the left one is NaN (0 · ∞); the
            // bounds `ray.tmin` and `tmax` are never NaN.
            let n1 = if nx > ray.tmin { nx } else { ray.tmin };
            let n2 = if ny > nz { ny } else { nz };
            near[l] = if n2 > n1 { n2 } else { n1 };
            let f1 = if fx < tmax { fx } else { tmax };
            let f2 = if fy < fz { fy } else { fz };
            far[l] = (if f2 < f1 { f2 } else { f1 }) + ABS_SLACK;
        }
        // Four lanes at a time, so that the comparison becomes one vector compare and mask.
        let mut mask = 0;
        for c in 0..W / 4 {
            let near = Vec4::from_slice(&near[4 * c..]);
            let far = Vec4::from_slice(&far[4 * c..]);
            mask |= near.cmple(far).bitmask() << (4 * c);
        }
        mask
    }
}

/// A ray converted for the box tests with outward rounding (see the module documentation).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxRay {
    /// For each axis, the index in `Node::planes` of the plane the ray enters the slab through
    /// (the exit plane is the other one, `^ 1`).
    entry_plane: [usize; 3],
    entry_origin: [f32; 3],
    entry_inv: [f32; 3],
    exit_origin: [f32; 3],
    exit_inv: [f32; 3],
    tmin: f32,
    tmax: f32,
}

impl BoxRay {
    /// True when the conservative conversion holds for this ray, for boxes within `extent` (the
    /// largest absolute coordinate) of the origin of coordinates: `tmin ≥ 0`, the origin within
    /// 10⁵ (1 + extent) of the origin of coordinates, the largest direction component in
    /// [10⁻⁸, 10⁸] and `extent` at most 10²⁰.
    #[inline]
    pub(crate) fn usable(origin: DVec3, dir: DVec3, tmin: f64, extent: f64) -> bool {
        let m = dir.abs().max_element();
        tmin >= 0.0
            && origin.abs().max_element() <= 1e5 * (1.0 + extent)
            && (1e-8..=1e8).contains(&m)
            && extent <= 1e20
    }

    /// The conversion of the ray `origin + t·dir`, `t ∈ [tmin, tmax]` (see [`BoxRay::usable`]
    /// for when it is conservative).
    #[inline(always)]
    pub(crate) fn new(origin: DVec3, dir: DVec3, tmin: f64, tmax: f64) -> BoxRay {
        let m = dir.abs().max_element();
        let mut ray = BoxRay {
            entry_plane: [0; 3],
            entry_origin: [0.0; 3],
            entry_inv: [0.0; 3],
            exit_origin: [0.0; 3],
            exit_inv: [0.0; 3],
            tmin: round_down(tmin),
            tmax: round_up(tmax),
        };
        for a in 0..3 {
            // +0.0, never −0.0, so that 1/d is +∞ and the entry plane is `lo`.
            let d = if dir[a].abs() < FLUSH * m { 0.0 } else { dir[a] };
            let inv = 1.0 / d;
            let negative = inv < 0.0;
            ray.entry_plane[a] = 2 * a + negative as usize;
            ray.entry_inv[a] = (inv * (1.0 - MARGIN)) as f32;
            ray.exit_inv[a] = (inv * (1.0 + MARGIN)) as f32;
            let (up, down) = (round_up(origin[a]), round_down(origin[a]));
            (ray.entry_origin[a], ray.exit_origin[a]) =
                if negative { (down, up) } else { (up, down) };
        }
        ray
    }
}

/// The largest f32 not above `x` (−∞ below the f32 range).
pub(crate) fn round_down(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) > x { y.next_down() } else { y }
}

/// The smallest f32 not below `x` (+∞ above the f32 range).
pub(crate) fn round_up(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) < x { y.next_up() } else { y }
}

/// The traversal stack: a small array, which spills into a vector in the rare traversals that
/// hold more pending nodes (the array is zeroed for every ray, so it is kept short).
struct Stack {
    items: [u32; STACK],
    len: usize,
    spill: Vec<u32>,
}

/// The number of pending nodes the stack holds without allocating.
const STACK: usize = 32;

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        Stack { items: [0; STACK], len: 0, spill: Vec::new() }
    }

    /// Pushes `children[l]` for every bit l set in `mask`.
    #[inline(always)]
    fn push_lanes<const W: usize>(&mut self, children: &[u32; W], mut mask: u32) {
        while mask != 0 {
            let child = children[mask.trailing_zeros() as usize % W];
            if self.len < STACK {
                self.items[self.len] = child;
                self.len += 1;
            } else {
                self.spill.push(child);
            }
            mask &= mask - 1;
        }
    }

    /// The most recently pushed node.
    #[inline(always)]
    fn pop(&mut self) -> Option<u32> {
        if let Some(node) = self.spill.pop() {
            return Some(node);
        }
        self.len = self.len.checked_sub(1)?;
        Some(self.items[self.len])
    }
}

/// A `W`-wide BVH (`W` ≤ 32); leaves refer to ranges of triangles in the order
/// [`WideBvh::build`] returns.
#[derive(Clone, Debug)]
pub(crate) struct WideBvh<const W: usize> {
    nodes: Vec<Node<W>>,
}

/// What a leaf visit tells the traversal.
pub(crate) enum Visit {
    /// Go on, within the (possibly lowered) bound.
    Continue,
    /// Stop: the query is answered.
    Stop,
}

impl<const W: usize> WideBvh<W> {
    /// Builds the tree over the boxes (at least one); leaves hold at most `max_leaf` boxes and
    /// `traversal_cost` is the cost of a node relative to a box's content in the SAH collapse.
    /// Also returns the order of the boxes the leaves' ranges refer to: leaf triangle `i` is
    /// input box `order[i]`.
    pub(crate) fn build(boxes: &[Aabb], max_leaf: u32, traversal_cost: f32) -> (Self, Vec<u32>) {
        assert!(!boxes.is_empty(), "a BVH needs at least one box");
        let indices = (0..boxes.len() as u32).collect();
        let mut bvh2 = PlocBuilder::with_capacity(boxes.len()).build(
            PlocSearchDistance::Medium,
            boxes,
            indices,
            SortPrecision::U64,
            3,
        );
        let mut reinsertion = ReinsertionOptimizer::default();
        reinsertion.run(&mut bvh2, 0.05, None);
        collapse(&mut bvh2, max_leaf, traversal_cost);
        reinsertion.run(&mut bvh2, 0.1, None);
        let tree = Self::from_binary(&bvh2);
        (tree, bvh2.primitive_indices)
    }

    /// Collapses a binary tree into a `W`-wide one.
    fn from_binary(bvh2: &Bvh2) -> Self {
        let src = &bvh2.nodes;
        let mut nodes = vec![Node::EMPTY];
        if src[0].is_leaf() {
            nodes[0].set_box(0, src[0].aabb());
            nodes[0].child[0] = src[0].first_index;
            nodes[0].count[0] = src[0].prim_count as u16;
            nodes[0].leaves = 1;
        } else {
            let mut work = vec![(0usize, 0usize)];
            while let Some((from, to)) = work.pop() {
                let mut node = Node::EMPTY;
                for (lane, k) in Self::widest_children(bvh2, from).into_iter().enumerate() {
                    let child = &src[k];
                    node.set_box(lane, child.aabb());
                    if child.is_leaf() {
                        node.child[lane] = child.first_index;
                        node.count[lane] = child.prim_count as u16;
                        node.leaves |= 1 << lane;
                    } else {
                        node.child[lane] = nodes.len() as u32;
                        node.inner |= 1 << lane;
                        work.push((k, nodes.len()));
                        nodes.push(Node::EMPTY);
                    }
                }
                nodes[to] = node;
            }
        }
        WideBvh { nodes }
    }

    /// Up to `W` descendants of an inner binary node that partition its primitives: its two
    /// children, then repeatedly the inner one with the largest surface area replaced by its
    /// own two children.
    fn widest_children(bvh2: &Bvh2, node: usize) -> Vec<usize> {
        let src = &bvh2.nodes;
        let area = |k: usize| src[k].aabb().half_area();
        let first = src[node].first_index as usize;
        let mut kids = vec![first, first + 1];
        while kids.len() < W {
            let widest = kids
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, k)| !src[k].is_leaf())
                .max_by(|a, b| area(a.1).total_cmp(&area(b.1)));
            let Some((i, k)) = widest else { break };
            let first = src[k].first_index as usize;
            kids[i] = first;
            kids.push(first + 1);
        }
        kids
    }

    /// The number of nodes.
    pub(crate) fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Walks the tree along the ray, calling `leaf` with each leaf's range of triangles whose
    /// box the ray meets and the current upper bound of the f32 interval; `leaf` may lower that
    /// bound (closest-hit queries), rounded up from the f64 distance it wants to keep. `node` is
    /// called for every node tested (for statistics). Returns true when `leaf` stopped the walk.
    #[inline(always)]
    pub(crate) fn traverse(
        &self,
        ray: &BoxRay,
        mut node: impl FnMut(),
        mut leaf: impl FnMut(Range<usize>, &mut f32) -> Visit,
    ) -> bool {
        let mut stack = Stack::new();
        let mut tmax = ray.tmax;
        let mut current = 0u32;
        loop {
            node();
            let n = &self.nodes[current as usize];
            let mask = n.intersect(ray, tmax);
            let mut leaves = mask & n.leaves;
            while leaves != 0 {
                let l = leaves.trailing_zeros() as usize;
                leaves &= leaves - 1;
                let first = n.child[l] as usize;
                if let Visit::Stop = leaf(first..first + n.count[l] as usize, &mut tmax) {
                    return true;
                }
            }
            let inner = mask & n.inner;
            if inner == 0 {
                match stack.pop() {
                    Some(next) => current = next,
                    None => return false,
                }
            } else {
                current = n.child[inner.trailing_zeros() as usize];
                stack.push_lanes(&n.child, inner & (inner - 1));
            }
        }
    }
}
