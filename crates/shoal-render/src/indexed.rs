//! PNGs of 256 colours: figures with millions of antialiased line pixels compress poorly as
//! RGBA, and a palette makes them several times smaller at no visible cost.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use tiny_skia::Pixmap;

use crate::error::RenderError;

/// Write `pixmap` as an 8-bit palette PNG: 256 colours chosen by NeuQuant (sampling every
/// 3rd pixel, fine enough to keep small colour-bar steps and text), creating parent folders.
pub fn save_png_indexed(pixmap: &Pixmap, path: impl AsRef<Path>) -> Result<(), RenderError> {
    let path = path.as_ref();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))?;
    }
    let rgba: Vec<u8> = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    let quant = color_quant::NeuQuant::new(3, 256, &rgba);
    let indices: Vec<u8> = rgba
        .chunks_exact(4)
        .map(|p| quant.index_of(p) as u8)
        .collect();
    let palette = quant.color_map_rgba();
    let png_err = |e: png::EncodingError| RenderError::Png {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), pixmap.width(), pixmap.height());
    enc.set_color(png::ColorType::Indexed);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    enc.set_palette(
        palette
            .chunks_exact(4)
            .flat_map(|c| [c[0], c[1], c[2]])
            .collect::<Vec<u8>>(),
    );
    if palette.chunks_exact(4).any(|c| c[3] != 255) {
        enc.set_trns(palette.chunks_exact(4).map(|c| c[3]).collect::<Vec<u8>>());
    }
    let mut writer = enc.write_header().map_err(png_err)?;
    writer.write_image_data(&indices).map_err(png_err)?;
    writer.finish().map_err(png_err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::Rgba;
    use crate::raster;

    #[test]
    fn few_colours_survive_exactly() {
        let mut img = raster::canvas(40, 20, Rgba::rgb(10, 20, 30)).unwrap();
        raster::rect(&mut img, 20.0, 0.0, 20.0, 20.0, Rgba::rgb(250, 200, 40));
        let path = std::env::temp_dir().join(format!("shoal_indexed_{}.png", std::process::id()));
        save_png_indexed(&img, &path).unwrap();
        let back = Pixmap::load_png(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!((back.width(), back.height()), (40, 20));
        // Two colours in a 256-entry palette: NeuQuant keeps each within a step or two.
        for (x, want) in [(5, Rgba::rgb(10, 20, 30)), (30, Rgba::rgb(250, 200, 40))] {
            let got = raster::pixel(&back, x, 10).unwrap();
            assert!(got.distance(want) <= 6, "pixel {x}: {got:?} vs {want:?}");
        }
    }
}
