//! World queries through the broad phase (Box2D's `QueryAABB` and `RayCast`).

use super::World;
use crate::aabb::Aabb;
use crate::handle::FixtureHandle;
use crate::shape::RayCastInput;
use glam::Vec2;

impl World {
    /// Calls `callback` for every fixture whose fat broad-phase AABB overlaps `aabb` (m),
    /// until it returns false (Box2D's `QueryAABB`: candidates, not exact overlaps).
    pub fn query_aabb(&self, aabb: &Aabb, mut callback: impl FnMut(FixtureHandle) -> bool) {
        let bp = &self.cm.broad_phase;
        bp.query(aabb, |proxy| callback(bp.user_data(proxy)));
    }

    /// Casts a ray from `p1` to `p2` (m) against every fixture (Box2D's `RayCast`).
    /// `callback(fixture, point, normal, fraction)` returns the new maximum fraction:
    /// 0 stops the cast, the hit's fraction clips the ray to the closest hit so far, 1 goes on,
    /// -1 ignores this fixture. Hits arrive in broad-phase order, not sorted by distance.
    pub fn ray_cast(
        &self,
        p1: Vec2,
        p2: Vec2,
        mut callback: impl FnMut(FixtureHandle, Vec2, Vec2, f32) -> f32,
    ) {
        let bp = &self.cm.broad_phase;
        let input = RayCastInput {
            p1,
            p2,
            max_fraction: 1.0,
        };
        bp.ray_cast(&input, |sub_input, proxy| {
            let fh = bp.user_data(proxy);
            let fixture = &self.fixtures[fh.0];
            let xf = &self.bodies[fixture.body.0].xf;
            match fixture.shape.ray_cast(sub_input, xf) {
                Some(out) => {
                    let fraction = out.fraction;
                    let point = (1.0 - fraction) * sub_input.p1 + fraction * sub_input.p2;
                    callback(fh, point, out.normal, fraction)
                }
                None => sub_input.max_fraction,
            }
        });
    }
}
