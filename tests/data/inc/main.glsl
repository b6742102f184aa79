#include "sub/a.glsl"
#include "common_b.glsl"
void mainImage(out vec4 c, in vec2 f) { c = vec4(A_VALUE + bValue(), 0.0, 0.0, 1.0); }
