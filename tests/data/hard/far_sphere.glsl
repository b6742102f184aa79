// Hard case: a sphere far away, or an epsilon below the float spacing at the sphere's scale.
// The thesis camera looks at a sphere of radius SCALE centred at (0,0,-4*SCALE), so the picture is
// the same at every SCALE while t grows with it (t ~ 3*SCALE + 1). The marcher knobs (MAX_STEPS,
// EPSILON, FOOTPRINT in pixel radii, ...) are the benchmark's (shaders/bench/bench.glsl).
// Output: r = hit, g = t, b = 1 where the step cap ended the ray.
#include "common/sdf3d.glsl"

#ifndef SCALE
#define SCALE 1.0
#endif

float map(vec3 p) { return sdSphere(p - vec3(0.0, 0.0, -4.0 * SCALE), SCALE); }

#include "shaders/bench/bench.glsl"

void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec3 ro = thesisRayOrigin();
    vec3 rd = thesisRayDirection(fragCoord, iResolution.xy);
    MarchResult r = march(ro, rd, benchSettings(thesisPixelFootprint(iResolution.xy), 10.0 * SCALE));
    fragColor = vec4(r.hit ? 1.0 : 0.0, r.t, r.stepCap ? 1.0 : 0.0, 1.0);
}
