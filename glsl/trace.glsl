// Camera rays and the Whitted bounce loop; mirrored in src/reference/trace.rs.

// The point (pixel + (ox, oy)) of an image of `size` pixels through the camera.
Ray camera_ray(Camera cam, uvec2 pixel, uvec2 size, real ox, real oy) {
    real u = (real(pixel.x) + ox) / real(size.x) * real(2.0) - real(1.0);
    real v = real(1.0) - (real(pixel.y) + oy) / real(size.y) * real(2.0);
    return Ray(cam.eye, unit(cam.forward + u * cam.right + v * cam.up));
}

// Where camera sample s of spp falls in its pixel: the centre for one sample, else a random
// point of cell s of a grid `columns` wide (stratified jitter), from the shared random numbers.
void pixel_sample(uint pixel, uint frame, uint s, uint spp, uint columns, out real ox, out real oy) {
    ox = real(0.5);
    oy = real(0.5);
    if (spp <= 1u) return;
    uint rows = (spp + columns - 1u) / columns;
    ox = (real(s % columns) + random01(pixel, frame, PIXEL_SAMPLE_KEY, 2u * s)) / real(columns);
    oy = (real(s / columns) + random01(pixel, frame, PIXEL_SAMPLE_KEY, 2u * s + 1u)) / real(rows);
}

// The ray that continues from a mirror or glass surface s: reflected, or refracted with
// eta = ratio entering and 1/ratio leaving (s.inside), started on the side it leaves to. False
// when the path ends (not mirror or glass, reflectivity below eps, or total internal reflection
// in `black` mode).
bool continue_ray(Ray ray, Surface s, Material m, out Ray next) {
    next = ray;
    bool reflects = false;
    if (HAS_REFLECT) reflects = m.reflect_type != REFLECT_NONE;
    if (!reflects || real(m.reflectivity) < real(globals.eps)) return false;
    vec3r dir;
    vec3r side = s.normal;
    if (m.reflect_type == REFLECT_MIRROR) {
        dir = reflect_dir(ray.dir, s.normal);
    } else {
        real ratio = real(m.refraction_ratio);
        real eta = s.inside ? real(1.0) / ratio : ratio;
        side = -s.normal;
        if (!refract_dir(ray.dir, s.normal, eta, dir)) {
            if (globals.tir_reflect == 0u) return false;
            dir = reflect_dir(ray.dir, s.normal);
            side = s.normal;
        }
    }
    next = Ray(spawn_origin(s.point, side, s.err), dir);
    return true;
}

// The hit as the surface a path segment shades and continues from: its point (the hit point
// recomputed from the surface; o + t·d without SPAWN_OFFSET) and its normal turned towards the
// ray. A normal that had to be turned means the ray was inside.
Surface surface_facing(Ray ray, Hit hit) {
    vec3r p = SPAWN_OFFSET ? hit.point : ray.origin + hit.t * ray.dir;
    bool inside = dot(hit.normal, ray.dir) > real(0.0);
    return Surface(p, inside ? -hit.normal : hit.normal, inside, hit.normal, hit.shape, hit.err);
}

// Up to max_depth segments; each adds weight * local colour, mirrors and glass continue.
// `pixel` keys the random numbers of soft shadows; `primary` is what the first segment met.
vec3r trace_ray(Ray ray, uint pixel, out Primary primary) {
    real eps = real(globals.eps);
    vec3r color = vec3r(0.0);
    real weight = real(1.0);
    primary = Primary(NO_OBJECT, INF, vec3r(0.0));
    for (uint depth = 0u; depth < globals.max_depth; depth++) {
        if (!loop_step(1u)) break;
        // Primary rays reject t <= eps (the assignment's rule); spawned rays as spawn_origin says.
        Hit hit = intersect_scene(ray, depth == 0u ? eps : spawn_t_min(eps), INF);
        if (hit.object == NO_OBJECT) break;
        Surface s = surface_facing(ray, hit);
        if (depth == 0u) primary = Primary(hit.object, hit.t, s.normal);
        Material m = materials[hit.material];
        color += weight * shade_local(m, s, -ray.dir, pixel, depth);
        Ray next;
        if (!continue_ray(ray, s, m, next)) break;
        weight *= real(m.reflectivity);
        ray = next;
    }
    return color;
}
