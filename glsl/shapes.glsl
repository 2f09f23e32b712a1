// The ray-primitive intersectors' shared helpers; each kind's intersector is in its own file,
// glsl/shapes/NAME.glsl. Pure functions of the ray and the primitive's parameters, shared by the
// render and probe kernels; mirrored one-to-one in src/reference/shapes.rs.
// Each intersector returns whether there is a hit with t > t_min (scene-format.md §2) and, through `hit`, the
// nearest one (a SurfaceHit, as the twin's Option<SurfaceHit>): its t, the outward geometric normal
// (never turned towards the ray here), and the hit point recomputed from the surface (projected
// onto it) rather than o + t·d, whose rounding grows with t: secondary rays start from it
// (numerics.md, "Self-intersection").

// +1 for x >= 0 (zero included), else -1: GLSL's sign() gives 0 at 0, which the q forms of the
// quadratics below cannot use.
real sign_of(real x) {
    return x >= real(0.0) ? real(1.0) : real(-1.0);
}

// normalize(v), or `fallback` where v is zero (or too small to square): never NaN. A sphere
// smaller than the coordinates' ulp, or a needle triangle, can produce such a v.
vec3r safe_normalize(vec3r v, vec3r fallback) {
    real len2 = dot(v, v);
    return len2 > real(0.0) ? v / sqrt(len2) : fallback;
}

// p moved onto the plane through `anchor` with unit normal n.
vec3r project_to_plane(vec3r p, vec3r anchor, vec3r n) {
    precise real off = dot(p - anchor, n);
    return p - off * n;
}

// The one t formula of every planar face (planes, triangles in all three tests, caps; box faces
// evaluate the same expression on their axis normal): coplanar faces of different primitives
// then get the same t to the bit, and the tie rule of consider_hit decides between them. Zero
// or NaN where the ray runs in the plane; callers test the denominator or t > t_min.
real plane_t(vec3r n, vec3r anchor, Ray ray) {
    return dot(n, anchor - ray.origin) / dot(n, ray.dir);
}

// A disc (a cap) of the given centre, normal and radius.
bool intersect_disc(Ray ray, vec3r center, vec3r disc_normal, real radius, real t_min,
                    out SurfaceHit hit) {
    hit = SurfaceHit(INF, disc_normal, vec3r(0.0));
    real denom = dot(disc_normal, ray.dir);
    if (denom == real(0.0)) return false;
    hit.t = plane_t(disc_normal, center, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, center, disc_normal);
    vec3r r = hit.point - center;
    real d2 = dot(r, r);
    if (d2 <= radius * radius) return true;
    // The cap reaches past its rim by CAP_OVERLAP_ULPS units of roundoff of the coordinates along
    // the radial direction, so it overlaps the side by more than either test rounds: a ray
    // through the rim edge meets one of them (the nearer wins), as zero edge values are inside
    // both neighbours of a watertight mesh; in f32 the two tests left a gap there. The lip is a
    // quarter of the spawn offset a side hit there gets, so rays leaving the side miss it.
    real len = sqrt(d2);
    real lip = CAP_OVERLAP_ULPS * UNIT_ROUNDOFF * dot(abs(r / len), abs(hit.point) + abs(center));
    return len <= radius + lip;
}

// Roots of a t² + 2 b t + c = 0 given disc = b² − ac ≥ 0, in the q form: no cancellation in the
// smaller root, nor when a is tiny (a ray nearly parallel to the axis or a generator).
real[2] q_roots(real a, real b, real disc, real c) {
    real q = -b - sign_of(b) * sqrt(disc);
    return real[2](q / a, q != real(0.0) ? c / q : real(0.0));
}

// A ray in a cylinder's or cone's own frame: the unit axis from `start` to `end` and its
// length, and the ray's origin (taken from `start`) and direction split into their parts along
// the axis (o_a, d_a) and across it (o_p, d_p).
struct AxialRay { vec3r axis; real height; real o_a; real d_a; vec3r o_p; vec3r d_p; };

AxialRay axial_ray(Ray ray, vec3r start, vec3r end) {
    AxialRay f;
    vec3r axis_v = end - start;
    f.height = length(axis_v);
    f.axis = axis_v / f.height;
    vec3r o = ray.origin - start;
    f.d_a = dot(ray.dir, f.axis);
    f.o_a = dot(o, f.axis);
    f.d_p = ray.dir - f.d_a * f.axis;
    f.o_p = o - f.o_a * f.axis;
    return f;
}

// Far origins are restarted at the point of their line nearest the shape's centre, so the quadric
// is solved with small coordinates (numerics.md, "Cylinders and cones"); t_shift is added back.
// An origin within the shape's bounding diameter of its centre (reach2 = that diameter squared)
// is left where it is: every spawned ray starts there, and a shifted solve would round its
// self-intersection root (t ≈ 0) to ±ulp(t_shift), which t > 0 accepts. Beyond it every hit has
// t ≥ half the distance to the centre, far above that rounding.
Ray near_ray(Ray ray, vec3r center, real reach2, out real t_shift) {
    vec3r f = center - ray.origin;
    t_shift = real(0.0);
    if (dot(f, f) <= reach2) return ray;
    t_shift = dot(f, ray.dir) / dot(ray.dir, ray.dir);
    return Ray(ray.origin + t_shift * ray.dir, ray.dir);
}

// The squared diameter of the bounding sphere about the midpoint of a cylinder or cone of axis
// `axis_v` (end to end) and cap radius `radius`: |axis_v|² + 4·radius².
real capped_reach2(vec3r axis_v, real radius) {
    return dot(axis_v, axis_v) + real(4.0) * radius * radius;
}
