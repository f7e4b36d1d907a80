//! Finished images side by side in one larger image (the paper's 2 x 2 Figure 14).

use tiny_skia::{Pixmap, PixmapPaint, Transform};

use crate::colour::Rgba;
use crate::error::RenderError;
use crate::raster;

/// Place `images` row by row, `columns` per row, `gap_px` apart and from the edges, on
/// `background`. Each cell takes the size of the largest image; smaller ones sit at its
/// top-left corner.
pub fn tile(
    images: &[Pixmap],
    columns: u32,
    gap_px: u32,
    background: Rgba,
) -> Result<Pixmap, RenderError> {
    if images.is_empty() {
        return Err(RenderError::invalid(
            "images.len()",
            0.0,
            "need at least one image",
        ));
    }
    if columns == 0 {
        return Err(RenderError::invalid("columns", 0.0, "must be >= 1"));
    }
    let cw = images.iter().map(Pixmap::width).max().unwrap_or(1);
    let ch = images.iter().map(Pixmap::height).max().unwrap_or(1);
    let n = images.len() as u32;
    let cols = columns.min(n);
    let rows = n.div_ceil(cols);
    let w = cols * cw + (cols + 1) * gap_px;
    let h = rows * ch + (rows + 1) * gap_px;
    let mut out = raster::canvas(w, h, background)?;
    for (i, img) in images.iter().enumerate() {
        let (c, r) = (i as u32 % cols, i as u32 / cols);
        out.draw_pixmap(
            (gap_px + c * (cw + gap_px)) as i32,
            (gap_px + r * (ch + gap_px)) as i32,
            img.as_ref(),
            &PixmapPaint::default(),
            Transform::identity(),
            None,
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::pixel;

    #[test]
    fn cells_land_where_the_layout_says() {
        let red = raster::canvas(10, 6, Rgba::rgb(255, 0, 0)).unwrap();
        let blue = raster::canvas(10, 6, Rgba::rgb(0, 0, 255)).unwrap();
        let out = tile(&[red.clone(), blue, red], 2, 2, Rgba::WHITE).unwrap();
        // Two columns of 10 px and three 2 px gaps; two rows of 6 px and three gaps.
        assert_eq!((out.width(), out.height()), (26, 18));
        assert_eq!(pixel(&out, 2, 2), Some(Rgba::rgb(255, 0, 0)));
        assert_eq!(pixel(&out, 14, 2), Some(Rgba::rgb(0, 0, 255)));
        assert_eq!(pixel(&out, 2, 10), Some(Rgba::rgb(255, 0, 0)));
        // The empty fourth cell and the gaps keep the background.
        assert_eq!(pixel(&out, 14, 10), Some(Rgba::WHITE));
        assert_eq!(pixel(&out, 12, 2), Some(Rgba::WHITE));
    }
}
