//! How a frame is drawn: colours, sizes, overlays.

use serde::{Deserialize, Serialize};

use crate::colour::{categorical, ColourMap, Rgba};
use crate::error::{check_non_negative, check_positive, RenderError};

/// How each particle's colour is chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ParticleColouring {
    /// Speed |v| through `RenderStyle::colour_map`, from 0 (low end) to `max_speed` m/s
    /// (top end; faster particles saturate).
    BySpeed { max_speed: f32 },
    /// `RenderStyle::group_palette[group % len]`.
    ByGroup,
    /// Alternating injection bands, as the paper's Fig. 3 and Fig. 16: even tags take
    /// `RenderStyle::tag_colours[0]`, odd tags `tag_colours[1]`.
    ByTag,
    /// Every particle the same colour.
    Uniform(Rgba),
}

/// Text overlays drawn on top of a frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Overlay {
    /// A scale bar of a round length (1, 2 or 5 x 10^k m) near the bottom-left corner.
    /// Default: true.
    pub scale_bar: bool,
    /// "t = 1.23 s" at the top-left corner. Default: true.
    pub time_label: bool,
    /// Colour of overlay text and bars. Default: light grey (220, 220, 220).
    pub colour: Rgba,
    /// Integer magnification of the 5x7 built-in font. Default: 2.
    pub text_scale: u32,
}

impl Default for Overlay {
    fn default() -> Self {
        Overlay {
            scale_bar: true,
            time_label: true,
            colour: Rgba::rgb(220, 220, 220),
            text_scale: 2,
        }
    }
}

impl Overlay {
    /// No overlays at all.
    pub fn none() -> Self {
        Overlay {
            scale_bar: false,
            time_label: false,
            ..Overlay::default()
        }
    }
}

/// Everything about drawing a [`crate::Frame`] that is not in the frame itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderStyle {
    /// Default: `BySpeed { max_speed: 0.5 }` m/s (the swimmer's wake is a few dm/s).
    pub colouring: ParticleColouring,
    /// Map used by `BySpeed`. Default: viridis.
    pub colour_map: ColourMap,
    /// Background far from the source. Default: near-black blue (14, 17, 26).
    pub background: Rgba,
    /// Background tone at the source; it fades to `background` as exp(-d / falloff).
    /// Default: dark teal (38, 70, 84), bright enough to read, dark enough for particles.
    pub source_tone: Rgba,
    /// Distance over which the source tone falls by 1/e, m. Default: 4 m (a fifth of the
    /// paper's 20 m tank).
    pub gradient_falloff_m: f32,
    /// Source marker colour. Default: warm yellow (255, 200, 40).
    pub source_marker: Rgba,
    /// Source marker radius, px. Default: 6.
    pub source_marker_px: f32,
    /// Colours for `ByTag`: [even, odd]. Default: [black, white] as the paper's Fig. 3.
    pub tag_colours: [Rgba; 2],
    /// Colours for `ByGroup`, cycled. Default: 10 categorical colours.
    pub group_palette: Vec<Rgba>,
    /// Smallest drawn particle radius, px, so a zoomed-out fluid stays visible. Default: 0.8.
    pub min_particle_radius_px: f32,
    /// Outline width of polygons and circles that have a stroke colour, px. Default: 1.
    pub polygon_stroke_px: f32,
    /// Antialiased shapes (particles are always antialiased). Default: true.
    pub anti_alias: bool,
    pub overlay: Overlay,
}

impl Default for RenderStyle {
    fn default() -> Self {
        RenderStyle {
            colouring: ParticleColouring::BySpeed { max_speed: 0.5 },
            colour_map: ColourMap::Viridis,
            background: Rgba::rgb(14, 17, 26),
            source_tone: Rgba::rgb(38, 70, 84),
            gradient_falloff_m: 4.0,
            source_marker: Rgba::rgb(255, 200, 40),
            source_marker_px: 6.0,
            tag_colours: [Rgba::BLACK, Rgba::WHITE],
            group_palette: categorical(10),
            min_particle_radius_px: 0.8,
            polygon_stroke_px: 1.0,
            anti_alias: true,
            overlay: Overlay::default(),
        }
    }
}

impl RenderStyle {
    /// The paper's look for Fig. 3/16: mid-grey water, black and white injection bands,
    /// dark scales.
    pub fn paper_bands() -> Self {
        RenderStyle {
            colouring: ParticleColouring::ByTag,
            background: Rgba::rgb(128, 128, 128),
            source_tone: Rgba::rgb(170, 170, 170),
            overlay: Overlay {
                colour: Rgba::BLACK,
                ..Overlay::default()
            },
            ..RenderStyle::default()
        }
    }

    /// White background, for figures printed on paper.
    pub fn white() -> Self {
        RenderStyle {
            background: Rgba::WHITE,
            source_tone: Rgba::rgb(255, 236, 200),
            source_marker: Rgba::rgb(200, 30, 30),
            overlay: Overlay {
                colour: Rgba::BLACK,
                ..Overlay::default()
            },
            ..RenderStyle::default()
        }
    }

    pub fn validate(&self) -> Result<(), RenderError> {
        if let ParticleColouring::BySpeed { max_speed } = self.colouring {
            check_positive("style.colouring.max_speed", max_speed)?;
        }
        if matches!(self.colouring, ParticleColouring::ByGroup) && self.group_palette.is_empty() {
            return Err(RenderError::InvalidParameter {
                field: "style.group_palette",
                value: "[]".into(),
                reason: "ByGroup colouring needs at least one colour",
            });
        }
        check_positive("style.gradient_falloff_m", self.gradient_falloff_m)?;
        check_non_negative("style.source_marker_px", self.source_marker_px)?;
        check_non_negative("style.min_particle_radius_px", self.min_particle_radius_px)?;
        check_non_negative("style.polygon_stroke_px", self.polygon_stroke_px)?;
        if self.overlay.text_scale == 0 {
            return Err(RenderError::invalid(
                "style.overlay.text_scale",
                0.0,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}
