//! `brdfkit envmap`: tabulates a light into a latitude–longitude environment map (`.hdr`,
//! `.exr`, and a PNG preview) — how the small maps of `data/envmaps/` are made, and a converter
//! between map files and resolutions.

use std::path::PathBuf;
use std::process::ExitCode;

use occlusion::Light;
use occlusion::environment::{LatLongMap, files};

use super::CliError;

/// Tabulate a light (`sky`, a spec, or another map) into a latitude–longitude map.
#[derive(Debug, clap::Args)]
pub struct EnvmapArgs {
    /// The light: `sky`, `uniform`, FILE.hdr, FILE.exr, FILE.ron or an inline spec such as
    /// 'Sky(sun_elevation: 20)'.
    light: String,
    /// The map size WIDTHxHEIGHT (width = φ, height = θ; 2:1 is usual).
    #[arg(long, default_value = "64x32")]
    size: String,
    /// Output files: .hdr (Radiance RGBE), .exr (OpenEXR, 32-bit float) and/or .png (an 8-bit
    /// sRGB preview); repeat for several.
    #[arg(short, long = "output", required = true)]
    output: Vec<PathBuf>,
    /// A linear factor applied to the PNG preview only.
    #[arg(long, default_value_t = 1.0)]
    exposure: f64,
}

/// Parses `WIDTHxHEIGHT` for a map (each from 1 to 16384).
fn parse_size(s: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::Input(format!("--size `{s}`: expected WIDTHxHEIGHT, e.g. 64x32"));
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let (w, h): (usize, usize) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if (1..=16384).contains(&w) && (1..=16384).contains(&h) { Ok((w, h)) } else { Err(bad()) }
}

/// The map of `light` at `width × height`: the sky through [`occlusion::environment::Sky::to_map`]
/// (its sun's power kept exactly), anything else by the mean of 8 × 8 points per pixel.
pub fn tabulate(light: &Light, width: usize, height: usize) -> Result<LatLongMap, CliError> {
    Ok(match light {
        Light::Sky(sky) => sky.to_map(width, height)?,
        other => {
            let origin = format!("{} tabulated at {width} × {height}", other.name());
            LatLongMap::tabulate(width, height, 8, &origin, |w| other.radiance(w))?
        }
    })
}

pub fn run(a: EnvmapArgs) -> Result<ExitCode, CliError> {
    if !(a.exposure.is_finite() && a.exposure > 0.0) {
        return Err(CliError::Input(format!("--exposure {}: must be finite and > 0", a.exposure)));
    }
    let (width, height) = parse_size(&a.size)?;
    enum Out {
        Map,
        Png,
    }
    let kinds: Vec<Out> = a
        .output
        .iter()
        .map(|p| {
            if files::MapFormat::of(p).is_some() {
                Ok(Out::Map)
            } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
                Ok(Out::Png)
            } else {
                Err(CliError::Input(format!(
                    "{}: an environment map is written as .hdr, .exr or .png (preview)",
                    p.display()
                )))
            }
        })
        .collect::<Result<_, _>>()?;
    let light = occlusion::environment::load_light(&a.light)?;
    let map = tabulate(&light, width, height)?;
    for (p, kind) in a.output.iter().zip(&kinds) {
        match kind {
            Out::Map => files::write_map(&map, p)?,
            Out::Png => {
                let mut img = occlusion::Image::new(width as u32, height as u32);
                img.background_is_radiance = true;
                for r in 0..height {
                    for c in 0..width {
                        img.pixels[r * width + c] = map.pixel(c, r);
                    }
                }
                super::render::write_image_exposed(&img, std::slice::from_ref(p), a.exposure)?;
            }
        }
    }
    let power = map.power();
    let names: Vec<String> = a.output.iter().map(|p| p.display().to_string()).collect();
    println!(
        "{} → {width} × {height} map, ∫ L dω = {power} (light: {}): {}",
        light.name(),
        match &light {
            Light::Sky(s) => s.power().to_string(),
            Light::Map(m) => m.power().to_string(),
            Light::Cap(c) => (c.inside() * c.solid_angle()).to_string(),
        },
        names.join(", ")
    );
    Ok(ExitCode::SUCCESS)
}
