//! World-to-pixel mapping. World: metres, +y up. Image: pixels, +y down, origin top-left,
//! pixel (i, j) covering [i, i+1) x [j, j+1).

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::error::{check_positive, RenderError};

/// An axis-aligned box in world units, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb {
    /// The empty box: adding any point makes it that point.
    pub const EMPTY: Aabb = Aabb {
        min: Vec2::splat(f32::INFINITY),
        max: Vec2::splat(f32::NEG_INFINITY),
    };

    pub fn new(min: Vec2, max: Vec2) -> Self {
        Aabb {
            min: min.min(max),
            max: min.max(max),
        }
    }

    /// Grow to hold `p`; non-finite points are ignored.
    pub fn add_point(&mut self, p: Vec2) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    /// Grow to hold a disc of radius `r`, m.
    pub fn add_disc(&mut self, c: Vec2, r: f32) {
        if c.is_finite() && r.is_finite() {
            self.min = self.min.min(c - Vec2::splat(r));
            self.max = self.max.max(c + Vec2::splat(r));
        }
    }

    pub fn union(self, other: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    pub(crate) fn non_empty(self) -> Option<Aabb> {
        (!self.is_empty()).then_some(self)
    }

    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }

    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }
}

/// An affine world-to-pixel map with equal scale on both axes and y flipped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Projection {
    /// World point that lands on `pixel_center`, m.
    pub world_center: Vec2,
    /// Pixel position of `world_center` (continuous coordinates), px.
    pub pixel_center: Vec2,
    /// Scale, px/m.
    pub pixels_per_metre: f32,
}

impl Projection {
    /// Continuous pixel coordinates of a world point (pixel (i, j) has centre (i+0.5, j+0.5)).
    #[inline]
    pub fn to_pixel(&self, p: Vec2) -> Vec2 {
        let d = (p - self.world_center) * self.pixels_per_metre;
        Vec2::new(self.pixel_center.x + d.x, self.pixel_center.y - d.y)
    }

    /// The world point at continuous pixel coordinates `q`.
    #[inline]
    pub fn to_world(&self, q: Vec2) -> Vec2 {
        let d = q - self.pixel_center;
        self.world_center + Vec2::new(d.x, -d.y) / self.pixels_per_metre
    }

    /// The integer pixel that contains world point `p`, if inside a `w` x `h` image.
    pub fn pixel_index(&self, p: Vec2, w: u32, h: u32) -> Option<(u32, u32)> {
        let q = self.to_pixel(p).floor();
        (q.x >= 0.0 && q.y >= 0.0 && q.x < w as f32 && q.y < h as f32)
            .then_some((q.x as u32, q.y as u32))
    }
}

/// What part of the world an image shows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// World point at the image centre, m.
    pub center: Vec2,
    /// Visible world width, m (the visible height follows from the image's aspect ratio).
    pub width_m: f32,
    /// Image size (width, height), px.
    pub pixels: (u32, u32),
}

impl Camera {
    /// A validated camera.
    pub fn new(center: Vec2, width_m: f32, pixels: (u32, u32)) -> Result<Self, RenderError> {
        let c = Camera {
            center,
            width_m,
            pixels,
        };
        c.validate()?;
        Ok(c)
    }

    /// The camera that shows all of `bounds` plus `margin_m` on every side, at the largest
    /// zoom that fits both width and height into `pixels`, centred on the box.
    pub fn fit(bounds: Aabb, margin_m: f32, pixels: (u32, u32)) -> Result<Self, RenderError> {
        if bounds.is_empty() || !bounds.min.is_finite() || !bounds.max.is_finite() {
            return Err(RenderError::InvalidParameter {
                field: "bounds",
                value: format!("{bounds:?}"),
                reason: "must be a finite, non-empty box",
            });
        }
        if !(margin_m >= 0.0 && margin_m.is_finite()) {
            return Err(RenderError::invalid(
                "margin_m",
                margin_m,
                "must be finite and >= 0",
            ));
        }
        check_positive("pixels.0", pixels.0 as f32)?;
        check_positive("pixels.1", pixels.1 as f32)?;
        let size = bounds.size() + Vec2::splat(2.0 * margin_m);
        let aspect = pixels.0 as f32 / pixels.1 as f32;
        // A point-sized box with no margin still needs a non-zero view.
        let width = size.x.max(size.y * aspect).max(1e-6);
        Camera::new(bounds.center(), width, pixels)
    }

    pub fn validate(&self) -> Result<(), RenderError> {
        check_positive("camera.width_m", self.width_m)?;
        if !self.center.is_finite() {
            return Err(RenderError::InvalidParameter {
                field: "camera.center",
                value: format!("{:?}", self.center),
                reason: "must be finite",
            });
        }
        check_positive("camera.pixels.0", self.pixels.0 as f32)?;
        check_positive("camera.pixels.1", self.pixels.1 as f32)?;
        Ok(())
    }

    /// Scale, px/m.
    pub fn pixels_per_metre(&self) -> f32 {
        self.pixels.0 as f32 / self.width_m
    }

    /// Visible world height, m.
    pub fn height_m(&self) -> f32 {
        self.pixels.1 as f32 / self.pixels_per_metre()
    }

    /// The world box this camera shows.
    pub fn visible(&self) -> Aabb {
        let half = Vec2::new(self.width_m, self.height_m()) * 0.5;
        Aabb::new(self.center - half, self.center + half)
    }

    pub fn projection(&self) -> Projection {
        Projection {
            world_center: self.center,
            pixel_center: Vec2::new(self.pixels.0 as f32, self.pixels.1 as f32) * 0.5,
            pixels_per_metre: self.pixels_per_metre(),
        }
    }

    /// Continuous pixel coordinates of a world point.
    pub fn world_to_pixel(&self, p: Vec2) -> Vec2 {
        self.projection().to_pixel(p)
    }
}
