//! Colours and colour maps.

use serde::{Deserialize, Serialize};

/// A straight (not premultiplied) 8-bit RGBA colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rgba {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub a: u8,
}

impl Rgba {
    pub const BLACK: Rgba = Rgba::rgb(0, 0, 0);
    pub const WHITE: Rgba = Rgba::rgb(255, 255, 255);
    pub const TRANSPARENT: Rgba = Rgba::new(0, 0, 0, 0);

    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Self {
        Rgba { r, g, b, a }
    }

    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Rgba { r, g, b, a: 255 }
    }

    /// An opaque colour from channels in [0, 1] (clamped).
    pub fn from_unit(r: f32, g: f32, b: f32) -> Self {
        let q = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        Rgba::rgb(q(r), q(g), q(b))
    }

    /// Same colour with alpha replaced.
    pub const fn with_alpha(self, a: u8) -> Self {
        Rgba { a, ..self }
    }

    /// Linear interpolation in sRGB space, `t` in [0, 1] (clamped).
    pub fn lerp(self, other: Rgba, t: f32) -> Rgba {
        let t = t.clamp(0.0, 1.0);
        let m = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * t + 0.5) as u8;
        Rgba::new(
            m(self.r, other.r),
            m(self.g, other.g),
            m(self.b, other.b),
            m(self.a, other.a),
        )
    }

    /// Opaque colour from HSV, hue in turns (any real), saturation and value in [0, 1].
    pub fn from_hsv(hue_turns: f32, s: f32, v: f32) -> Rgba {
        let h = hue_turns.rem_euclid(1.0) * 6.0;
        let c = v * s;
        let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
        let (r, g, b) = match h as u32 {
            0 => (c, x, 0.0),
            1 => (x, c, 0.0),
            2 => (0.0, c, x),
            3 => (0.0, x, c),
            4 => (x, 0.0, c),
            _ => (c, 0.0, x),
        };
        let m = v - c;
        Rgba::from_unit(r + m, g + m, b + m)
    }

    pub(crate) fn to_skia(self) -> tiny_skia::Color {
        tiny_skia::Color::from_rgba8(self.r, self.g, self.b, self.a)
    }

    /// Sum of absolute channel differences (ignoring alpha), a cheap "how different" measure.
    pub fn distance(self, other: Rgba) -> u32 {
        let d = |a: u8, b: u8| (a as i32 - b as i32).unsigned_abs();
        d(self.r, other.r) + d(self.g, other.g) + d(self.b, other.b)
    }
}

/// A continuous colour map from [0, 1] to colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ColourMap {
    /// Perceptually uniform, dark blue -> green -> yellow (matplotlib's viridis).
    #[default]
    Viridis,
    /// Black -> red -> yellow -> white, for speeds on a light background.
    Inferno,
    /// Plain grey ramp, black -> white.
    Grey,
}

impl ColourMap {
    /// Colour at `t` in [0, 1] (clamped; NaN maps to 0).
    pub fn sample(self, t: f32) -> Rgba {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            ColourMap::Viridis => poly(&VIRIDIS, t),
            ColourMap::Inferno => poly(&INFERNO, t),
            ColourMap::Grey => Rgba::from_unit(t, t, t),
        }
    }

    /// A 256-entry lookup table, so per-particle colouring costs one index.
    pub fn lut(self) -> ColourLut {
        let mut table = [Rgba::BLACK; 256];
        for (i, c) in table.iter_mut().enumerate() {
            *c = self.sample(i as f32 / 255.0);
        }
        ColourLut { table }
    }
}

/// A colour map sampled at 256 points.
#[derive(Clone, Debug)]
pub struct ColourLut {
    table: [Rgba; 256],
}

impl ColourLut {
    /// Colour at `t` in [0, 1] (clamped; NaN maps to 0).
    #[inline]
    pub fn get(&self, t: f32) -> Rgba {
        // `as usize` saturates and maps NaN to 0, so no branch is needed.
        let i = ((t * 255.0 + 0.5) as usize).min(255);
        self.table[i]
    }
}

// Degree-6 polynomial fits to matplotlib's colour maps (Matt Zucker's public-domain fits,
// max error well below one 8-bit step over most of the range): cheap and table-free.
// Coefficients kept at the published precision so the fits can be checked against the source.
#[allow(clippy::excessive_precision)]
type Poly = [[f32; 3]; 7];

#[allow(clippy::excessive_precision)]
const VIRIDIS: Poly = [
    [0.277_727_33, 0.005_407_344_5, 0.334_099_8],
    [0.105_093_04, 1.404_613_5, 1.384_590_2],
    [-0.330_861_83, 0.214_847_56, 0.095_095_16],
    [-4.634_230_5, -5.799_101, -19.332_441],
    [6.228_27, 14.179_933, 56.690_55],
    [4.776_385, -13.745_145, -65.353_03],
    [-5.435_456, 4.645_852_6, 26.312_435],
];

#[allow(clippy::excessive_precision)]
const INFERNO: Poly = [
    [0.000_218_940_4, 0.001_651_004_6, -0.019_480_899],
    [0.106_513_42, 0.563_956_44, 3.932_712_4],
    [11.602_493, -3.972_853_9, -15.942_394],
    [-41.703_996, 17.436_4, 44.354_145],
    [77.162_935, -33.402_36, -81.807_31],
    [-71.319_43, 32.626_064, 73.209_52],
    [25.131_126, -12.242_669, -23.070_326],
];

fn poly(c: &Poly, t: f32) -> Rgba {
    let mut v = c[6];
    for k in (0..6).rev() {
        for ch in 0..3 {
            v[ch] = c[k][ch] + t * v[ch];
        }
    }
    Rgba::from_unit(v[0], v[1], v[2])
}

/// `n` well-separated colours for categorical data (runs, groups): hues spaced by the
/// golden angle so neighbours in index order never look alike, at a brightness that reads on
/// white and on dark backgrounds.
pub fn categorical(n: usize) -> Vec<Rgba> {
    (0..n)
        .map(|i| {
            let v = if i % 2 == 0 { 0.85 } else { 0.65 };
            Rgba::from_hsv(i as f32 * 0.618_034, 0.8, v)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_matches_reference_samples() {
        // Reference values from matplotlib's viridis table; 6/255 per channel is what a
        // degree-6 fit is expected to reach, and far below the step between distinct entries.
        let refs = [
            (0.0, [68, 1, 84]),
            (0.25, [59, 82, 139]),
            (0.5, [33, 145, 140]),
            (0.75, [94, 201, 98]),
            (1.0, [253, 231, 37]),
        ];
        for (t, [r, g, b]) in refs {
            let c = ColourMap::Viridis.sample(t);
            for (got, want) in [(c.r, r), (c.g, g), (c.b, b)] {
                assert!(
                    (got as i32 - want).abs() <= 6,
                    "viridis({t}) = {c:?}, want {:?}",
                    (r, g, b)
                );
            }
        }
    }

    #[test]
    fn inferno_matches_reference_samples() {
        // matplotlib's inferno at 0, 0.5, 1; same 6/255 tolerance as above, plus 2 for the
        // fit's known overshoot at the dark end (clamped to 0 here).
        let refs = [
            (0.0, [0, 0, 4]),
            (0.5, [188, 55, 84]),
            (1.0, [252, 255, 164]),
        ];
        for (t, [r, g, b]) in refs {
            let c = ColourMap::Inferno.sample(t);
            for (got, want) in [(c.r, r), (c.g, g), (c.b, b)] {
                assert!(
                    (got as i32 - want).abs() <= 8,
                    "inferno({t}) = {c:?}, want {:?}",
                    (r, g, b)
                );
            }
        }
    }

    #[test]
    fn lut_ends_match_map() {
        let lut = ColourMap::Viridis.lut();
        assert_eq!(lut.get(0.0), ColourMap::Viridis.sample(0.0));
        assert_eq!(lut.get(1.0), ColourMap::Viridis.sample(1.0));
        assert_eq!(lut.get(7.0), ColourMap::Viridis.sample(1.0));
        assert_eq!(lut.get(f32::NAN), ColourMap::Viridis.sample(0.0));
    }
}
