//! [`ImageGrid`]: rendered images laid out in a labelled grid — a title, one header per column,
//! one (possibly multi-line) label per row and a caption under each image.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT_FAMILY, Figure};

/// One image of a grid: 8-bit RGB pixels, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct GridImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 · width · height` bytes.
    pub rgb: Vec<u8>,
    /// A caption drawn under the image.
    pub caption: String,
}

/// Images in rows and columns, with labels drawn in the bundled font.
///
/// ```
/// use brdfkit::plot::{self, GridImage, ImageGrid};
/// let img = GridImage { width: 4, height: 3, rgb: vec![200; 36], caption: "N = 1".into() };
/// let grid = ImageGrid::new("AO", vec!["cosine".into()], vec!["V = 1".into()], vec![img]);
/// let dir = tempfile::tempdir().unwrap();
/// plot::render(&dir.path().join("grid.png"), grid.size(), &grid).unwrap();
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ImageGrid {
    /// The title at the top.
    pub title: String,
    /// One header per column.
    pub columns: Vec<String>,
    /// One label per row; `\n` separates lines.
    pub rows: Vec<String>,
    /// The images, row by row (`rows.len() · columns.len()` of them).
    pub cells: Vec<GridImage>,
}

const TITLE_H: u32 = 40;
const HEADER_H: u32 = 28;
const CAPTION_H: u32 = 24;
const PAD: u32 = 10;

impl ImageGrid {
    /// A grid; `cells` are given row by row.
    pub fn new(
        title: impl Into<String>,
        columns: Vec<String>,
        rows: Vec<String>,
        cells: Vec<GridImage>,
    ) -> ImageGrid {
        ImageGrid { title: title.into(), columns, rows, cells }
    }

    fn cell_size(&self) -> (u32, u32) {
        let w = self.cells.iter().map(|c| c.width).max().unwrap_or(1);
        let h = self.cells.iter().map(|c| c.height).max().unwrap_or(1);
        (w, h)
    }

    fn label_width(&self) -> u32 {
        let longest =
            self.rows.iter().flat_map(|r| r.lines()).map(|l| l.chars().count()).max().unwrap_or(0);
        if longest == 0 { PAD } else { 8 * longest as u32 + 2 * PAD }
    }

    /// The canvas size that fits the grid.
    pub fn size(&self) -> (u32, u32) {
        let (cw, ch) = self.cell_size();
        let cols = self.columns.len().max(1) as u32;
        let rows = self.rows.len().max(1) as u32;
        (
            self.label_width() + cols * (cw + PAD) + PAD,
            TITLE_H + HEADER_H + rows * (ch + CAPTION_H + PAD) + PAD,
        )
    }
}

impl Figure for ImageGrid {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let cols = self.columns.len().max(1);
        if self.cells.len() != cols * self.rows.len().max(1) {
            return Err(format!(
                "{} images for {} rows × {} columns",
                self.cells.len(),
                self.rows.len(),
                cols
            ));
        }
        let (cw, ch) = self.cell_size();
        let left = self.label_width() as i32;
        let text = |s: &str, x: i32, y: i32, size: u32| {
            area.draw(&Text::new(
                s.to_string(),
                (x, y),
                (FONT_FAMILY, size).into_font().color(&BLACK),
            ))
            .map_err(|e| err(&e))
        };
        text(&self.title, PAD as i32, 10, 22)?;
        for (j, c) in self.columns.iter().enumerate() {
            text(c, left + (j as u32 * (cw + PAD)) as i32, (TITLE_H + 4) as i32, 16)?;
        }
        for (i, cell) in self.cells.iter().enumerate() {
            let (r, c) = (i / cols, i % cols);
            let x = left + (c as u32 * (cw + PAD)) as i32;
            let y = (TITLE_H + HEADER_H + r as u32 * (ch + CAPTION_H + PAD)) as i32;
            if c == 0
                && let Some(label) = self.rows.get(r)
            {
                for (k, line) in label.lines().enumerate() {
                    text(line, PAD as i32, y + 8 + 18 * k as i32, 15)?;
                }
            }
            let elem = BitMapElement::with_owned_buffer(
                (x, y),
                (cell.width, cell.height),
                cell.rgb.clone(),
            )
            .ok_or_else(|| format!("image {i}: pixel buffer of the wrong size"))?;
            area.draw(&elem).map_err(|e| err(&e))?;
            text(&cell.caption, x, y + cell.height as i32 + 4, 14)?;
        }
        Ok(())
    }
}
