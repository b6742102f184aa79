// Hard case: the ground plane y = -1 seen from the thesis camera out to the horizon. Rays near the
// horizon approach the plane at a grazing angle, so sphere tracing's steps shrink geometrically
// and the step cap ends them before they reach the ground. The marcher knobs are the benchmark's
// (shaders/bench/bench.glsl). Output: r = hit, g = t, b = step cap.
#ifndef MAX_DISTANCE
#define MAX_DISTANCE 100.0
#endif

float map(vec3 p) { return p.y + 1.0; }

#include "shaders/bench/bench.glsl"

void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec3 ro = thesisRayOrigin();
    vec3 rd = thesisRayDirection(fragCoord, iResolution.xy);
    MarchResult r = march(ro, rd, benchSettings(thesisPixelFootprint(iResolution.xy), MAX_DISTANCE));
    fragColor = vec4(r.hit ? 1.0 : 0.0, r.t, r.stepCap ? 1.0 : 0.0, 1.0);
}
