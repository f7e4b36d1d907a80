//! Clipping of an incident segment against a reference face's side planes
//! (Box2D's `b2ClipVertex` / `b2ClipSegmentToLine`).

use super::manifold::{ContactFeature, FeatureType};
use glam::Vec2;

/// A clip point and the features that made it.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ClipVertex {
    pub v: Vec2,
    pub id: ContactFeature,
}

/// Keeps the part of the segment `v_in` behind the plane `dot(normal, x) = offset`. A point
/// created by the cut is tagged as vertex `vertex_index_a` of A meeting the incident face of B.
/// Returns the clipped segment and how many of its points are valid.
pub(crate) fn clip_segment_to_line(
    v_in: &[ClipVertex; 2],
    normal: Vec2,
    offset: f32,
    vertex_index_a: usize,
) -> ([ClipVertex; 2], usize) {
    let mut v_out = [ClipVertex::default(); 2];
    let mut count = 0;
    let distance0 = normal.dot(v_in[0].v) - offset;
    let distance1 = normal.dot(v_in[1].v) - offset;
    if distance0 <= 0.0 {
        v_out[count] = v_in[0];
        count += 1;
    }
    if distance1 <= 0.0 {
        v_out[count] = v_in[1];
        count += 1;
    }
    // The points straddle the plane: add the intersection (count is 1 here, never 2).
    if distance0 * distance1 < 0.0 {
        let interp = distance0 / (distance0 - distance1);
        v_out[count] = ClipVertex {
            v: v_in[0].v + interp * (v_in[1].v - v_in[0].v),
            id: ContactFeature {
                index_a: vertex_index_a as u8,
                index_b: v_in[0].id.index_b,
                type_a: FeatureType::Vertex,
                type_b: FeatureType::Face,
            },
        };
        count += 1;
    }
    (v_out, count)
}
