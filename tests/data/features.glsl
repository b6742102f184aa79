// A shader written the way Shadertoy authors write them, to check the contract end to end.
// Non-ASCII in comments: café, naïve, π ≈ 3.14159, 日本語, — «quotes».
#if HW_PERFORMANCE==0
#define AA 1
#else
#define AA 2
#endif

#define ZERO (min(iFrame,0))

float shape(vec2 p);                 // a prototype, defined below
float shape(vec3 p) { return length(p); }      // an overload
void split(in float v, out float hi, inout float acc) { hi = floor(v); acc += v - hi; }

uint hashBits(uint x) {              // integer and bit operations
    x ^= x >> 16u; x *= 0x7feb352du; x ^= x >> 15u; x *= 0x846ca68bu; x ^= x >> 16u;
    return x;
}

float shape(vec2 p) { return length(p) - 0.5; }

void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    ivec2 ip = ivec2(fragCoord);
    float acc = 0.0, hi;
    for (int i = ZERO; i < AA; i++) split(1.25, hi, acc);           // acc = 0.25 * AA
    uint h = hashBits(uint(ip.x + 4 * ip.y));
    float bits = float(h & 0xffu) / 255.0;
    int m = (ip.x << 2) | (ip.y & 3);
    fragColor = vec4(acc, bits, float(m % 7) / 7.0, shape(vec2(0.0)) + shape(vec3(0.0)));
}
