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

// A path between two queries of its one traversal (twin: src/reference/trace.rs `PathState`):
// the segment being traced (ray, depth, weight), the colour gathered so far, and how far the
// shading of the surface the segment met has got: its surface and material, the surface colour,
// the lights summed so far (`local`), the light being sampled, its next shadow sample, how many
// of its samples were unblocked. Where a light's shadow rays start and the axis its samples are
// drawn around are recomputed for each sample (the same bits each time), not kept: on a GPU every
// word kept here is a register through the whole traversal.
struct PathState {
    Ray ray;
    uint depth;
    real weight;
    vec3r color;
    Surface s;
    uint material;
    vec3r base_color;
    vec3r local;
    uint light;
    uint shadow_sample;
    uint unblocked;
};

// A path that starts along `ray` (the camera's) with nothing gathered.
PathState path_start(Ray ray) {
    Surface none = Surface(vec3r(0.0), vec3r(0.0), false, vec3r(0.0), SHAPE_PLANE, real(0.0));
    return PathState(ray, 0u, real(1.0), vec3r(0.0), none, 0u, vec3r(0.0), vec3r(0.0), 0u, 0u, 0u);
}

// The path's segment met `hit` (its closest): the surface to shade, whose lights start at 0.
void path_meets(inout PathState p, Hit hit) {
    p.s = surface_facing(p.ray, with_spawn_error(hit));
    p.material = hit.material;
    p.base_color = material_color(materials[hit.material], p.s.point, p.s.geometric_normal, p.s.shape);
    p.local = vec3r(0.0);
    p.light = 0u;
    p.shadow_sample = 0u;
    p.unblocked = 0u;
}

// The path's next query: the next shadow ray of the light being sampled, skipping lights exactly
// at the point (no direction to shade with: they add nothing, never NaN) and shadow rays whose
// target is their origin (unblocked); once every light is summed, N·L and the attenuation taken
// from each light's centre and soft shadows changing only its visibility, weight × local joins
// the colour and the ray that continues from a mirror or glass surface comes next. False when
// the path ends. `pixel` keys the random numbers of soft shadows.
bool next_query(inout PathState p, uint pixel, out Query q) {
    q = Query(p.ray, real(0.0), INF, false);
    LightSampling soft = scene_light_sampling();
    uint samples = shadow_samples(soft);
    real eps = real(globals.eps);
    while (p.light < globals.num_lights) {
        // One shadow sample or one light's sum; the loop's own exit is the main loop's.
        if (!loop_step(1u)) return false;
        Light light = lights[p.light];
        vec3r to_light = vec3r(light.pos) - p.s.point;
        real dist = length(to_light);
        if (dist != real(0.0)) {
            if (p.shadow_sample < samples) {
                vec3r origin = shadow_origin(p.s, vec3r(light.pos));
                // A light at p itself has no direction: any axis serves, n is at hand.
                vec3r axis = soft.k != 0u ? safe_normalize(to_light, p.s.normal) : vec3r(0.0);
                RandomKey key = RandomKey(pixel, push.frame, p.light | (p.depth << 16u));
                vec3r target = shadow_target(vec3r(light.pos), axis, soft, p.shadow_sample, key);
                p.shadow_sample++;
                if (shadow_query(origin, target, spawn_t_min(eps), q)) return true;
                p.unblocked++;
                continue;
            }
            real visibility = light_visibility(p.unblocked, samples);
            if (visibility != real(0.0)) {
                Material m = materials[p.material];
                vec3r l = to_light / dist;
                p.local += visibility * light_contribution(m, light, p.base_color, p.s.normal, l, dist, -p.ray.dir);
            }
        }
        p.light++;
        p.shadow_sample = 0u;
        p.unblocked = 0u;
    }
    p.color += p.weight * p.local;
    Material m = materials[p.material];
    Ray next;
    if (!continue_ray(p.ray, p.s, m, next)) return false;
    p.weight *= real(m.reflectivity);
    p.ray = next;
    p.depth++;
    if (p.depth >= globals.max_depth) return false;
    // Spawned rays accept t as spawn_origin says.
    q = Query(next, spawn_t_min(eps), INF, false);
    return true;
}

// One turn of a path: the closest hit of its query q (any hit, for a shadow ray) from the one
// find_hit below, what the path makes of it, and its next query into q; false when the path ends.
// Every query a path makes goes through here, so the kernel holds one inlined traversal and lanes
// tracing different kinds of ray run the same instructions. `pixel` keys the random numbers of
// soft shadows; `primary` becomes what the path's first segment met.
bool path_step(inout PathState p, inout Query q, uint pixel, inout Primary primary) {
#ifdef VKRAY_RAY_QUERY
    Hit hit = find_hit_rq(q.ray, q.t_min, q.t_max, q.any);
#else
    Hit hit = find_hit(q.ray, q.t_min, q.t_max, q.any);
#endif
    if (q.any) {
        if (hit.object == NO_OBJECT) p.unblocked++;
    } else {
        if (hit.object == NO_OBJECT) return false;
        path_meets(p, hit);
        if (p.depth == 0u) primary = Primary(hit.object, hit.t, p.s.normal);
    }
    return next_query(p, pixel, q);
}
