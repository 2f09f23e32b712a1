// Closest hit over the whole scene, one loop per primitive kind; mirrored in
// src/reference/scene_hit.rs. Loops a scene lacks are removed by specialisation.

// Keep the nearer hit; an exact tie goes to the object earlier in the file.
void consider_hit(inout Hit best, real t, vec3r normal, vec3r point, uint object, uint material,
                  uint shape) {
    bool nearer = t < best.t;
    bool tie_earlier = t == best.t && best.object != NO_OBJECT && object < best.object;
    if (nearer || tie_earlier) {
        best.t = t;
        best.normal = normal;
        best.point = point;
        best.object = object;
        best.material = material;
        best.shape = shape;
    }
}

Hit intersect_scene(Ray ray, real t_min, real t_max) {
    Hit best = no_hit(t_max);
    real t;
    vec3r n;
    vec3r p;
    if (HAS_PLANES) {
        for (uint i = 0u; i < globals.num_planes; i++) {
            Plane pl = planes[i];
            if (intersect_plane(ray, vec3r(pl.normal), real(pl.dist), t_min, t, n, p))
                consider_hit(best, t, n, p, pl.object, pl.material, SHAPE_PLANE);
        }
    }
    if (HAS_SPHERES) {
        for (uint i = 0u; i < globals.num_spheres; i++) {
            Sphere s = spheres[i];
            vec3r center = animated_center(vec3r(s.center), real(s.bounce_k1), real(s.bounce_k2), push.frame);
            bool hit = SPHERE_STABLE
                ? intersect_sphere_stable(ray, center, real(s.radius), t_min, t, n, p)
                : intersect_sphere_naive(ray, center, real(s.radius), t_min, t, n, p);
            if (hit) consider_hit(best, t, n, p, s.object, s.material, SHAPE_SPHERE);
        }
    }
    if (HAS_TRIANGLES) {
        for (uint i = 0u; i < globals.num_triangles; i++) {
            Triangle tri = triangles[i];
            bool hit;
            vec3r v0 = vec3r(tri.v0);
            vec3r v1 = vec3r(tri.v1);
            vec3r v2 = vec3r(tri.v2);
            if (TRIANGLE_WATERTIGHT) {
                hit = intersect_triangle_watertight(ray, v0, v1, v2, t_min, t, n, p);
            } else if (TRIANGLE_GEOMETRIC) {
                hit = intersect_triangle_geometric(ray, v0, v1, v2, t_min, t, n, p);
            } else {
                hit = intersect_triangle_algebraic(ray, v0, v1, v2, t_min, t, n, p);
            }
            if (hit) consider_hit(best, t, n, p, tri.object, tri.material, SHAPE_TRIANGLE);
        }
    }
    if (HAS_BOXES) {
        for (uint i = 0u; i < globals.num_boxes; i++) {
            Box b = boxes[i];
            if (intersect_box(ray, vec3r(b.min_corner), vec3r(b.max_corner), t_min, t, n, p))
                consider_hit(best, t, n, p, b.object, b.material, SHAPE_BOX);
        }
    }
    if (HAS_CYLINDERS) {
        for (uint i = 0u; i < globals.num_cylinders; i++) {
            Capped c = cylinders[i];
            vec3r b0 = vec3r(c.bottom);
            vec3r b1 = vec3r(c.top);
            bool hit = QUADRIC_SHIFT
                ? intersect_cylinder_shifted(ray, b0, b1, real(c.radius), t_min, t, n, p)
                : intersect_cylinder(ray, b0, b1, real(c.radius), t_min, t, n, p);
            if (hit) consider_hit(best, t, n, p, c.object, c.material, SHAPE_CYLINDER);
        }
    }
    if (HAS_CONES) {
        for (uint i = 0u; i < globals.num_cones; i++) {
            Capped c = cones[i];
            vec3r b0 = vec3r(c.bottom);
            vec3r b1 = vec3r(c.top);
            bool hit = QUADRIC_SHIFT
                ? intersect_cone_shifted(ray, b0, b1, real(c.radius), t_min, t, n, p)
                : intersect_cone(ray, b0, b1, real(c.radius), t_min, t, n, p);
            if (hit) consider_hit(best, t, n, p, c.object, c.material, SHAPE_CONE);
        }
    }
    return best;
}
