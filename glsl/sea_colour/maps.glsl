// Sample points of §3: where the refracted viewing ray of surface grid vertex (i, j) crosses
// sample plane k at depth z_k = (k + 1/2) dz. Per-vertex data come from the CPU as textures:
//   sample_origin (i, j) = vertex position V (xyz), distance along t to the floor (w; 1e30 none)
//   sample_dir    (i, j) = refracted viewing direction t (xyz, unit, downward), valid (w)
const float PI = 3.14159265358979;
uniform sampler2D sample_origin;
uniform sampler2D sample_dir;
uniform ivec2 grid;
uniform float plane_spacing;
uniform sampler2D vsf_table;     // beta per band at u = sin(theta / 2) = sqrt((1 - cos theta) / 2), u in [0, 1]
uniform vec4 vsf_size;           // (entries, 0, 0, 0)

float plane_depth(int k) { return (float(k) + 0.5) * plane_spacing; }

// Returns false where the vertex has no refracted ray.
bool sample_point(int k, ivec2 texel, out vec3 p, out vec3 t, out float s) {
    vec4 o = texelFetch(sample_origin, texel, 0);
    vec4 d = texelFetch(sample_dir, texel, 0);
    t = d.xyz;
    if (d.w < 0.5 || t.z >= -1e-6) { p = vec3(0.0); s = 0.0; return false; }
    s = (o.z + plane_depth(k)) / -t.z;
    p = o.xyz + t * s;
    return true;
}

// True where the view ray meets the floor before reaching plane k's sample point (at s along
// it): the plane sees no water there, and its maps are 0 (not "anything times a 0
// attenuation": the light table's values below the floor are not defined).
bool below_floor(ivec2 texel, float s) { return s >= texelFetch(sample_origin, texel, 0).w; }

// The volume scattering function at the angle between directions a and b (cos = a.b).
vec4 vsf(float cos_angle) {
    float u = sqrt(clamp(0.5 - 0.5 * cos_angle, 0.0, 1.0));
    return texture(vsf_table, vec2((u * (vsf_size.x - 1.0) + 0.5) / vsf_size.x, 0.5));
}

// The path integral of single scattering arriving at depth z0 along a direction of travel with
// z-component w, from a beam of cos theta' = mu, over a path of length len (1e30: infinite):
//   integral_0^len exp(-c (z0 + l w) / mu) exp(-c l) dl      (model::l1_path_integral)
float path_integral(float c, float z0, float mu, float w, float len) {
    float kappa = c * (1.0 + w / mu);
    float head = exp(-c * z0 / mu);
    if (abs(kappa) < 1e-7) return head * len;
    if (len >= 1e29) return kappa > 0.0 ? head / kappa : 0.0;
    return head * (1.0 - exp(-kappa * len)) / kappa;
}
