//! The scene file format (RON), as serde types. [`super::Scene`] validates and builds them.
//!
//! ```ron
//! Scene(
//!     camera: Camera(eye: (0, -6, 2.5), look_at: (0, 0, 0.8), up: (0, 0, 1), fov: 40,
//!                    width: 320, height: 240),
//!     objects: [
//!         Plane(point: (0, 0, 0), normal: (0, 0, 1)),
//!         Sphere(center: (0, 0, 2), radius: 1),
//!         Quad(corner: (1, -1, 0), edge_u: (0, 2, 0), edge_v: (0, 0, 1)),
//!         Box(min: (-2, -2, 0), max: (-1, -1, 1)),
//!         Mesh(file: "meshes/torus.obj", scale: 0.5, translate: (2, 0, 0.3)),
//!     ],
//!     points: [
//!         Point(name: "under_sphere", position: (0, 0, 0), normal: (0, 0, 1)),
//!     ],
//! )
//! ```
//!
//! Vectors are `(x, y, z)`; every field not marked optional is required; unknown fields are
//! errors.

use serde::Deserialize;

/// A 3-vector as written in a scene file.
pub type Vec3 = (f64, f64, f64);

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Scene", deny_unknown_fields)]
pub struct SceneSpec {
    /// The camera for images (optional: a scene for studies needs none).
    #[serde(default)]
    pub camera: Option<CameraSpec>,
    /// The surfaces.
    pub objects: Vec<ObjectSpec>,
    /// Named shading points for studies (optional).
    #[serde(default)]
    pub points: Vec<PointSpec>,
}

/// A pinhole camera.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Camera", deny_unknown_fields)]
pub struct CameraSpec {
    /// The eye position.
    pub eye: Vec3,
    /// The point the camera looks at.
    pub look_at: Vec3,
    /// The up direction (default +z).
    #[serde(default = "up_z")]
    pub up: Vec3,
    /// The vertical field of view in degrees, in (0, 180).
    pub fov: f64,
    /// The image width in pixels.
    pub width: u32,
    /// The image height in pixels.
    pub height: u32,
}

fn up_z() -> Vec3 {
    (0.0, 0.0, 1.0)
}

fn one() -> f64 {
    1.0
}

fn origin() -> Vec3 {
    (0.0, 0.0, 0.0)
}

/// A surface.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ObjectSpec {
    /// A sphere.
    Sphere {
        /// The centre.
        center: Vec3,
        /// The radius, finite and > 0.
        radius: f64,
    },
    /// An infinite plane.
    Plane {
        /// A point of the plane.
        point: Vec3,
        /// The normal (any non-zero length).
        normal: Vec3,
    },
    /// A parallelogram `corner + a edge_u + b edge_v`, a, b ∈ [0, 1].
    Quad {
        /// A corner.
        corner: Vec3,
        /// The first edge.
        edge_u: Vec3,
        /// The second edge (not parallel to the first).
        edge_v: Vec3,
    },
    /// An axis-aligned box.
    Box {
        /// The lower corner.
        min: Vec3,
        /// The upper corner (greater than `min` in every coordinate).
        max: Vec3,
    },
    /// A triangle mesh from a Wavefront OBJ file, scaled then translated.
    Mesh {
        /// The OBJ file, relative to the scene file's directory.
        file: String,
        /// Uniform scale (default 1).
        #[serde(default = "one")]
        scale: f64,
        /// Translation (default none).
        #[serde(default = "origin")]
        translate: Vec3,
    },
}

impl ObjectSpec {
    /// The variant's name, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            ObjectSpec::Sphere { .. } => "Sphere",
            ObjectSpec::Plane { .. } => "Plane",
            ObjectSpec::Quad { .. } => "Quad",
            ObjectSpec::Box { .. } => "Box",
            ObjectSpec::Mesh { .. } => "Mesh",
        }
    }
}

/// A named shading point.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Point", deny_unknown_fields)]
pub struct PointSpec {
    /// The name (`--point NAME`), unique in the scene.
    pub name: String,
    /// The position, on a surface.
    pub position: Vec3,
    /// The surface normal there (any non-zero length).
    pub normal: Vec3,
    /// The direction towards the viewer, ωo (default: the normal, i.e. normal incidence).
    #[serde(default)]
    pub view: Option<Vec3>,
    /// The distance along the normal by which shadow rays start above the point (default
    /// 1e-7 · (1 + max |coordinate|)).
    #[serde(default)]
    pub offset: Option<f64>,
}
