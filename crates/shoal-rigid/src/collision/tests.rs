//! Narrow-phase tests on hand-checked configurations.
//!
//! Tolerances: positions here are O(1) m, so f32 round-off in the transforms is ~1e-7 m;
//! 1e-5 m leaves two orders of margin and is still 500x finer than the 0.005 m linear slop.

use super::*;
use crate::settings::POLYGON_RADIUS;
use crate::shape::{CircleShape, EdgeShape, PolygonShape};
use glam::Vec2;

const TOL: f32 = 1e-5;

fn circle(r: f32) -> Shape {
    Shape::Circle(CircleShape::new(Vec2::ZERO, r).unwrap())
}

fn boxed(hx: f32, hy: f32) -> Shape {
    Shape::Polygon(PolygonShape::new_box(hx, hy).unwrap())
}

fn xf(x: f32, y: f32, angle: f32) -> Transform {
    Transform::new(Vec2::new(x, y), angle)
}

fn world(a: &Shape, xa: &Transform, b: &Shape, xb: &Transform) -> (Manifold, WorldManifold) {
    let m = collide(a, xa, b, xb);
    let wm = WorldManifold::new(&m, xa, a.radius(), xb, b.radius());
    (m, wm)
}

#[test]
fn registry_order_and_edge_edge() {
    use ShapeKind::*;
    assert!(!should_swap(Circle, Circle));
    assert!(!should_swap(Polygon, Circle));
    assert!(should_swap(Circle, Polygon));
    assert!(!should_swap(Polygon, Polygon));
    assert!(!should_swap(Edge, Circle));
    assert!(should_swap(Circle, Edge));
    assert!(!should_swap(Edge, Polygon));
    assert!(should_swap(Polygon, Edge));
    assert!(!can_collide(Edge, Edge));
    assert!(can_collide(Edge, Polygon) && can_collide(Circle, Circle));
    // Two crossing edges: no manifold, as in Box2D.
    let e = Shape::Edge(EdgeShape::new(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)).unwrap());
    let m = collide(&e, &xf(0.0, 0.0, 0.0), &e, &xf(0.0, 0.0, 1.0));
    assert_eq!(m.point_count, 0);
}

#[test]
#[should_panic(expected = "should_swap order")]
fn swapped_pair_is_caught_in_debug() {
    // The test profile keeps debug assertions on.
    collide(
        &circle(0.5),
        &xf(0.0, 0.0, 0.0),
        &boxed(0.5, 0.5),
        &xf(0.1, 0.0, 0.0),
    );
}

#[test]
fn circles_overlap_and_separate() {
    let a = circle(0.5);
    let b = circle(0.5);
    let (m, wm) = world(&a, &xf(0.0, 0.0, 0.0), &b, &xf(0.8, 0.0, 0.3));
    assert_eq!(m.point_count, 1);
    assert_eq!(m.kind, ManifoldType::Circles);
    assert!((wm.normal - Vec2::X).length() < TOL);
    // Surfaces at x = 0.5 (A) and x = 0.3 (B): 0.2 m overlap, contact midway at 0.4.
    assert!((wm.separations[0] + 0.2).abs() < TOL);
    assert!((wm.points[0] - Vec2::new(0.4, 0.0)).length() < TOL);

    let (m, _) = world(&a, &xf(0.0, 0.0, 0.0), &b, &xf(0.0, 1.0001, 0.0));
    assert_eq!(m.point_count, 0, "centres 1.0001 m apart, radii sum 1 m");
}

/// A 1 m box (B) resting 0.005 m deep on a 10 m ground box (A).
fn box_on_ground(dx: f32, dy: f32, angle: f32) -> (Manifold, WorldManifold) {
    let ground = boxed(5.0, 0.5);
    let b = boxed(0.5, 0.5);
    world(&ground, &xf(0.0, 0.0, 0.0), &b, &xf(dx, 0.995 + dy, angle))
}

#[test]
fn box_resting_on_box_has_two_points_with_stable_ids() {
    let (m, wm) = box_on_ground(0.0, 0.0, 0.0);
    assert_eq!(m.point_count, 2);
    assert_eq!(m.kind, ManifoldType::FaceA);
    // Reference face: the ground's top face (index 2 in SetAsBox order), incident: the box's
    // bottom face (vertices 0 and 1).
    assert!((m.local_normal - Vec2::Y).length() < TOL);
    assert!((wm.normal - Vec2::Y).length() < TOL);
    let ids: Vec<_> = m.points[..2].iter().map(|p| p.id).collect();
    for (k, id) in ids.iter().enumerate() {
        assert_eq!(id.index_a, 2);
        assert_eq!(id.type_a, FeatureType::Face);
        assert_eq!(id.index_b, k as u8);
        assert_eq!(id.type_b, FeatureType::Vertex);
        // 0.005 m of overlap plus both 0.01 m skins.
        assert!((wm.separations[k] + 0.005 + 2.0 * POLYGON_RADIUS).abs() < TOL);
    }
    assert!((wm.points[0].x + 0.5).abs() < TOL && (wm.points[1].x - 0.5).abs() < TOL);

    // Small motions (sliding, sinking, a slight tilt) keep the same features, so warm
    // starting can match the points.
    for &(dx, dy, angle) in &[
        (0.01, 0.0, 0.0),
        (-0.2, -0.002, 0.001),
        (0.3, 0.001, -0.002),
    ] {
        let (m2, _) = box_on_ground(dx, dy, angle);
        assert_eq!(m2.point_count, 2, "motion ({dx}, {dy}, {angle})");
        assert_eq!(m2.kind, ManifoldType::FaceA);
        let ids2: Vec<_> = m2.points[..2].iter().map(|p| p.id).collect();
        assert_eq!(ids2, ids, "motion ({dx}, {dy}, {angle})");
    }
}

#[test]
fn diamond_vertex_on_ground_uses_face_b_with_flipped_ids() {
    // A 45-degree box (A) touching the ground (B) with one corner 0.004 m deep.
    let a = boxed(0.5, 0.5);
    let ground = boxed(5.0, 0.5);
    let half_diag = 0.5 * std::f32::consts::SQRT_2;
    let xa = xf(0.0, 0.5 + half_diag - 0.004, std::f32::consts::FRAC_PI_4);
    let (m, wm) = world(&a, &xa, &ground, &xf(0.0, 0.0, 0.0));
    assert_eq!(m.kind, ManifoldType::FaceB);
    assert_eq!(m.point_count, 1);
    assert_eq!(m.points[0].id.type_a, FeatureType::Vertex);
    assert_eq!(m.points[0].id.type_b, FeatureType::Face);
    assert_eq!(m.points[0].id.index_b, 2, "ground's top face");
    // Normal from A (above) to B (below).
    assert!((wm.normal + Vec2::Y).length() < TOL);
    assert!((wm.separations[0] + 0.004 + 2.0 * POLYGON_RADIUS).abs() < 1e-4);
}

#[test]
fn separated_boxes_beyond_skins_have_no_points() {
    // Gap 0.021 m > the two 0.01 m skins.
    let (m, _) = box_on_ground(0.0, 0.026, 0.0);
    assert_eq!(m.point_count, 0);
    // Gap 0.019 m: inside the skins, still a (speculative) contact.
    let (m, wm) = box_on_ground(0.0, 0.024, 0.0);
    assert_eq!(m.point_count, 2);
    assert!((wm.separations[0] + 0.001).abs() < TOL);
}

#[test]
fn circle_on_polygon_face_vertex_and_inside() {
    let poly = boxed(1.0, 1.0);
    let c = circle(0.5);
    let id = xf(0.0, 0.0, 0.0);

    // Face region: 0.45 m above the top face.
    let (m, wm) = world(&poly, &id, &c, &xf(0.3, 1.45, 0.0));
    assert_eq!((m.point_count, m.kind), (1, ManifoldType::FaceA));
    assert!((m.local_normal - Vec2::Y).length() < TOL);
    assert!((m.local_point - Vec2::Y).length() < TOL, "face centre");
    assert!((wm.separations[0] - (0.45 - 0.5 - POLYGON_RADIUS)).abs() < TOL);

    // Vertex region: centre diagonal from corner (1, 1), 0.3 sqrt 2 = 0.424 m away.
    let (m, wm) = world(&poly, &id, &c, &xf(1.3, 1.3, 0.0));
    assert_eq!((m.point_count, m.kind), (1, ManifoldType::FaceA));
    assert!((m.local_point - Vec2::ONE).length() < TOL);
    assert!((wm.normal - Vec2::ONE.normalize()).length() < TOL);
    let d = 0.3 * std::f32::consts::SQRT_2;
    assert!((wm.separations[0] - (d - 0.5 - POLYGON_RADIUS)).abs() < TOL);

    // Vertex region out of reach: 0.566 m > 0.51 m.
    let (m, _) = world(&poly, &id, &c, &xf(1.4, 1.4, 0.0));
    assert_eq!(m.point_count, 0);

    // Centre inside: the least-penetrated face (top, 0.1 m inside) is the contact face.
    let (m, wm) = world(&poly, &id, &c, &xf(0.2, 0.9, 0.0));
    assert_eq!(m.point_count, 1);
    assert!((wm.normal - Vec2::Y).length() < TOL);
    assert!((wm.separations[0] - (-0.1 - 0.5 - POLYGON_RADIUS)).abs() < TOL);
}

#[test]
fn circle_against_edge_and_ghost_vertex() {
    let lone = EdgeShape::new(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)).unwrap();
    let c = circle(0.5);
    let id = xf(0.0, 0.0, 0.0);
    let e = Shape::Edge(lone);

    let (m, wm) = world(&e, &id, &c, &xf(0.0, 0.4, 0.0));
    assert_eq!((m.point_count, m.kind), (1, ManifoldType::FaceA));
    assert!((wm.normal - Vec2::Y).length() < TOL);
    assert!((wm.separations[0] - (0.4 - 0.5 - POLYGON_RADIUS)).abs() < TOL);
    // Below the edge the normal flips (edges are two-sided).
    let (_, wm) = world(&e, &id, &c, &xf(0.0, -0.4, 0.0));
    assert!((wm.normal + Vec2::Y).length() < TOL);

    // Beyond v2: a vertex contact on a lone edge...
    let beyond = xf(1.2, 0.3, 0.0);
    let (m, wm) = world(&e, &id, &c, &beyond);
    assert_eq!((m.point_count, m.kind), (1, ManifoldType::Circles));
    assert_eq!(m.points[0].id.index_a, 1);
    let d = (0.2f32 * 0.2 + 0.3 * 0.3).sqrt();
    assert!((wm.separations[0] - (d - 0.5 - POLYGON_RADIUS)).abs() < TOL);
    // ...but none when the chain continues: the next edge's face owns that contact.
    let chain = EdgeShape::chain(
        &[
            Vec2::new(-1.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(3.0, 0.0),
        ],
        false,
    )
    .unwrap();
    let (m, _) = world(&Shape::Edge(chain[0]), &id, &c, &beyond);
    assert_eq!(m.point_count, 0);
    let (m, wm) = world(&Shape::Edge(chain[1]), &id, &c, &beyond);
    assert_eq!((m.point_count, m.kind), (1, ManifoldType::FaceA));
    assert!((wm.normal - Vec2::Y).length() < TOL);

    // Out of reach of the face.
    let (m, _) = world(&e, &id, &c, &xf(0.0, 0.52, 0.0));
    assert_eq!(m.point_count, 0);
}

#[test]
fn box_resting_on_edge() {
    let e = Shape::Edge(EdgeShape::new(Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0)).unwrap());
    let b = boxed(0.5, 0.5);
    // Bottom face 0.015 m above the edge: inside the 0.02 m combined skin.
    let (m, wm) = world(&e, &xf(0.0, 0.0, 0.0), &b, &xf(0.3, 0.515, 0.0));
    assert_eq!((m.point_count, m.kind), (2, ManifoldType::FaceA));
    assert!((wm.normal - Vec2::Y).length() < TOL);
    for k in 0..2 {
        assert!((wm.separations[k] - (0.015 - 2.0 * POLYGON_RADIUS)).abs() < TOL);
        assert_eq!(m.points[k].id.type_b, FeatureType::Vertex);
    }
    let xs = [wm.points[0].x, wm.points[1].x];
    assert!(xs.iter().any(|x| (x + 0.2).abs() < TOL) && xs.iter().any(|x| (x - 0.8).abs() < TOL));
    // 0.021 m gap: nothing.
    let (m, _) = world(&e, &xf(0.0, 0.0, 0.0), &b, &xf(0.3, 0.521, 0.0));
    assert_eq!(m.point_count, 0);
}

#[test]
fn ghost_vertices_prevent_internal_edge_snag() {
    // A box sliding right along a flat chain, 0.005 m deep, its right face 0.003 m past the
    // junction at x = 0 between edge (-2, 0)-(0, 0) and edge (0, 0)-(2, 0).
    let b = boxed(0.5, 0.5);
    let xb = xf(-0.497, 0.495, 0.0);
    let id = xf(0.0, 0.0, 0.0);

    // A lone second edge: its end vertex catches the box's right face (horizontal normal).
    let lone = Shape::Edge(EdgeShape::new(Vec2::ZERO, Vec2::new(2.0, 0.0)).unwrap());
    let (m, wm) = world(&lone, &id, &b, &xb);
    assert!(m.point_count > 0);
    assert!(
        wm.normal.x < -0.9,
        "expected the snag, got normal {:?}",
        wm.normal
    );

    // As a chain link, the ghost vertex (-2, 0) rules that normal out: the contact is the
    // flat face, normal up.
    let pts = [Vec2::new(-2.0, 0.0), Vec2::ZERO, Vec2::new(2.0, 0.0)];
    let chain = EdgeShape::chain(&pts, false).unwrap();
    for link in &chain {
        let (m, wm) = world(&Shape::Edge(*link), &id, &b, &xb);
        assert!(m.point_count > 0);
        assert!(
            (wm.normal - Vec2::Y).length() < TOL,
            "normal {:?}",
            wm.normal
        );
        for k in 0..m.point_count {
            assert!((wm.separations[k] + 0.005 + 2.0 * POLYGON_RADIUS).abs() < TOL);
        }
    }
}

/// Normal from A to B, unit length, for each manifold kind, at rotated poses; and the
/// separation agrees with the GJK core distance for shapes inside the skin.
#[test]
fn world_manifold_normal_points_from_a_to_b() {
    let shapes = [
        (boxed(0.4, 0.2), boxed(0.3, 0.6)),
        (boxed(0.75, 0.025), circle(0.1)),
        (circle(0.2), circle(0.3)),
        (
            Shape::Edge(EdgeShape::new(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)).unwrap()),
            boxed(0.3, 0.2),
        ),
        (
            Shape::Edge(EdgeShape::new(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)).unwrap()),
            circle(0.25),
        ),
    ];
    for (a, b) in &shapes {
        for k in 0..12 {
            let angle_a = 0.5 * k as f32;
            let dir = Vec2::from_angle(0.7 * k as f32 + 0.2);
            let xa = xf(1.0, -2.0, angle_a);
            // Slide B along `dir` until the cores are 0.005 m apart (inside the skins).
            let mut t = 0.0;
            let core_gap = |t: f32| {
                let xb = Transform::new(xa.p + t * dir, -0.3 * k as f32);
                let input = DistanceInput {
                    proxy_a: DistanceProxy::new(a),
                    proxy_b: DistanceProxy::new(b),
                    transform_a: xa,
                    transform_b: xb,
                    use_radii: false,
                };
                (distance(&input, &mut SimplexCache::default()), xb)
            };
            while core_gap(t).0.distance < 0.005 {
                t += 0.001;
            }
            let (out, xb) = core_gap(t);
            let (m, wm) = world(a, &xa, b, &xb);
            assert!(
                m.point_count > 0,
                "pair {:?}/{:?} k={k}",
                a.kind(),
                b.kind()
            );
            assert!((wm.normal.length() - 1.0).abs() < TOL);
            // The normal points from A's closest point to B's.
            let ab = out.point_b - out.point_a;
            assert!(
                wm.normal.dot(ab) > 0.0,
                "pair {:?}/{:?} k={k}: normal {:?}, a->b {ab:?}",
                a.kind(),
                b.kind(),
                wm.normal
            );
            // The deepest manifold point matches the GJK gap minus the skins, to within the
            // 1 mm step of the search.
            let min_sep = wm.separations[..m.point_count]
                .iter()
                .copied()
                .fold(f32::MAX, f32::min);
            let expect = out.distance - a.radius() - b.radius();
            assert!(
                (min_sep - expect).abs() < 2e-3,
                "pair {:?}/{:?} k={k}: {min_sep} vs {expect}",
                a.kind(),
                b.kind()
            );
        }
    }
}

#[test]
fn gjk_distance_and_overlap() {
    let a = boxed(0.5, 0.5);
    let b = boxed(0.5, 0.5);
    let xa = xf(0.0, 0.0, 0.0);
    let xb = xf(2.0, 0.25, 0.0);
    let mut input = DistanceInput {
        proxy_a: DistanceProxy::new(&a),
        proxy_b: DistanceProxy::new(&b),
        transform_a: xa,
        transform_b: xb,
        use_radii: false,
    };
    let mut cache = SimplexCache::default();
    let out = distance(&input, &mut cache);
    assert!((out.distance - 1.0).abs() < TOL);
    assert!((out.point_a.x - 0.5).abs() < TOL && (out.point_b.x - 1.5).abs() < TOL);
    // The warm-started second query converges at once to the same answer.
    let again = distance(&input, &mut cache);
    assert!((again.distance - out.distance).abs() < TOL);
    assert!(again.iterations <= out.iterations);

    input.use_radii = true;
    let out = distance(&input, &mut SimplexCache::default());
    assert!((out.distance - (1.0 - 2.0 * POLYGON_RADIUS)).abs() < TOL);

    // Overlap tests include the skins: a 0.015 m gap overlaps, a 0.025 m gap does not.
    assert!(test_overlap(&a, &xa, &b, &xf(1.015, 0.0, 0.0)));
    assert!(!test_overlap(&a, &xa, &b, &xf(1.025, 0.0, 0.0)));
    assert!(
        test_overlap(&a, &xa, &b, &xf(0.3, 0.2, 0.7)),
        "deep overlap"
    );
    let c = circle(0.5);
    assert!(test_overlap(&c, &xa, &c, &xf(0.99, 0.0, 0.0)));
    assert!(!test_overlap(&c, &xa, &c, &xf(1.01, 0.0, 0.0)));
}
