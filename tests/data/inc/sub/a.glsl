// a.glsl includes b relative to the repo? no: relative to itself first, then -I dirs
#include "../common_b.glsl"
#define A_VALUE 0.25
