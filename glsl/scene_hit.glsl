// Closest hit over the whole scene, one loop per primitive kind; mirrored in
// src/reference/scene_hit.rs. Loops a scene lacks are removed by specialisation.

// Keep the nearer hit; an exact tie goes to the object earlier in the file.
void consider_hit(inout Hit best, real t, vec3r normal, uint object, uint material, uint shape) {
    bool nearer = t < best.t;
    bool tie_earlier = t == best.t && best.object != NO_OBJECT && object < best.object;
    if (nearer || tie_earlier) {
        best.t = t;
        best.normal = normal;
        best.object = object;
        best.material = material;
        best.shape = shape;
    }
}

Hit intersect_scene(Ray ray, real t_min, real t_max) {
    Hit best = no_hit(t_max);
    real t;
    vec3r n;
    if (HAS_PLANES) {
        for (uint i = 0u; i < globals.num_planes; i++) {
            Plane p = planes[i];
            if (intersect_plane(ray, vec3r(p.normal), real(p.dist), t_min, t, n))
                consider_hit(best, t, n, p.object, p.material, SHAPE_PLANE);
        }
    }
    if (HAS_SPHERES) {
        for (uint i = 0u; i < globals.num_spheres; i++) {
            Sphere s = spheres[i];
            vec3r center = animated_center(vec3r(s.center), real(s.bounce_k1), real(s.bounce_k2), push.frame);
            if (intersect_sphere(ray, center, real(s.radius), t_min, t, n))
                consider_hit(best, t, n, s.object, s.material, SHAPE_SPHERE);
        }
    }
    if (HAS_TRIANGLES) {
        for (uint i = 0u; i < globals.num_triangles; i++) {
            Triangle tri = triangles[i];
            bool hit;
            if (TRIANGLE_GEOMETRIC) {
                hit = intersect_triangle_geometric(ray, vec3r(tri.v0), vec3r(tri.v1),
                                                   vec3r(tri.v2), t_min, t, n);
            } else {
                hit = intersect_triangle_algebraic(ray, vec3r(tri.v0), vec3r(tri.v1),
                                                   vec3r(tri.v2), t_min, t, n);
            }
            if (hit) consider_hit(best, t, n, tri.object, tri.material, SHAPE_TRIANGLE);
        }
    }
    if (HAS_BOXES) {
        for (uint i = 0u; i < globals.num_boxes; i++) {
            Box b = boxes[i];
            if (intersect_box(ray, vec3r(b.min_corner), vec3r(b.max_corner), t_min, t, n))
                consider_hit(best, t, n, b.object, b.material, SHAPE_BOX);
        }
    }
    if (HAS_CYLINDERS) {
        for (uint i = 0u; i < globals.num_cylinders; i++) {
            Capped c = cylinders[i];
            if (intersect_cylinder(ray, vec3r(c.bottom), vec3r(c.top), real(c.radius), t_min, t, n))
                consider_hit(best, t, n, c.object, c.material, SHAPE_CYLINDER);
        }
    }
    if (HAS_CONES) {
        for (uint i = 0u; i < globals.num_cones; i++) {
            Capped c = cones[i];
            if (intersect_cone(ray, vec3r(c.bottom), vec3r(c.top), real(c.radius), t_min, t, n))
                consider_hit(best, t, n, c.object, c.material, SHAPE_CONE);
        }
    }
    return best;
}
