// Hard case: a sphere far away, or an epsilon below the float spacing at the sphere's scale.
// The thesis camera looks at a sphere of radius SCALE centred at (0,0,-4*SCALE), so the picture is
// the same at every SCALE while t grows with it (t ~ 3*SCALE + 1). Output: r = hit, g = t, b = 1
// where the step cap ended the ray.
#include "common/sdf3d.glsl"

#ifndef SCALE
#define SCALE 1.0
#endif
#ifndef EPSILON
#define EPSILON 1e-3
#endif
#ifndef FOOTPRINT
#define FOOTPRINT 0
#endif
#ifndef MAX_STEPS
#define MAX_STEPS 256
#endif

float map(vec3 p) { return sdSphere(p - vec3(0.0, 0.0, -4.0 * SCALE), SCALE); }

#include "common/march.glsl"
#include "common/camera.glsl"

void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec3 ro = thesisRayOrigin();
    vec3 rd = thesisRayDirection(fragCoord, iResolution.xy);
    MarchSettings s = defaultMarchSettings();
    s.maxSteps = MAX_STEPS;
    s.maxDistance = 10.0 * SCALE;
    s.epsilon = EPSILON;
#if FOOTPRINT
    s.epsilon = 0.0;
    s.pixelFootprint = thesisPixelFootprint(iResolution.xy);
#endif
    MarchResult r = march(ro, rd, s);
    fragColor = vec4(r.hit ? 1.0 : 0.0, r.t, r.stepCap ? 1.0 : 0.0, 1.0);
}
