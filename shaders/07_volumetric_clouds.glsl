// Chapter 4: volumetric clouds (thesis Figure 1, Algorithm 4, sections 4.1-4.3).
//
// A sky with a layer of cumulus lit by the sun, drifting with iTime. Clouds are not surfaces, so
// the ray does not stop at one: it goes through the volume and, at each of a fixed number of even
// steps, reads the density (an inverted SDF, thesis 4.1), attenuates what lies behind by
// Beer-Lambert, and adds the sunlight and skylight scattered toward the eye. That is the thesis's
// Algorithm 4 made right: the ray is clipped to the cloud layer's slab first, the step is fixed
// (slab length / CLOUD_STEPS, never the distance to a surface), MarchDistance advances every step,
// and the loop accumulates density, transmittance and light instead of stopping at a hit.
//
// Sources: Schneider & Vos 2015 (density model, height gradient, erosion, powder), Hillaire 2016
// (energy-conserving integration, dual-lobe phase, multiple-scattering octaves), Henyey &
// Greenstein 1941 (phase), Jarzynski & Olano 2020 (hashes), Kasten & Young 1989 (air mass),
// Narkowicz 2015 (ACES tone curve). The library: common/noise.glsl, common/volume.glsl.
//
// Cost: at most CLOUD_STEPS density samples per pixel (and CLOUD_COARSE_STEPS cheap ones before
// them), each followed by LIGHT_STEPS cheaper ones toward the sun where the density is not zero;
// docs/clouds.md has the times and errors measured.

// ---- Knobs -------------------------------------------------------------------------------------
#ifndef CLOUD_STEPS
#define CLOUD_STEPS 64          // view-ray steps through the cloud slab @range(8, 256, 8)
#endif
#ifndef LIGHT_STEPS
#define LIGHT_STEPS 6           // taps toward the sun per step (self-shadowing) @range(0, 24)
#endif
// @range(0.0, 4.0, 0.05)
#ifndef CLOUD_DENSITY
#define CLOUD_DENSITY 1.0       // multiplies the extinction (1.0 = 12 per km in the cores)
#endif
#ifndef CLOUD_COVERAGE
#define CLOUD_COVERAGE 0.45     // 0 = clear sky, 1 = overcast @range(0.0, 1.0, 0.01)
#endif
// @range(-0.95, 0.95, 0.05)
#ifndef PHASE_G
#define PHASE_G 0.6             // Henyey-Greenstein anisotropy of the forward lobe, in (-1, 1)
#endif
#ifndef ENERGY_CONSERVING
#define ENERGY_CONSERVING 1     // 1 = Hillaire's integration over a step, 0 = the naive sum @toggle
#endif
// @toggle
#ifndef JITTER
#define JITTER 1                // 1 = per-pixel random start offset (noise instead of bands)
#endif
// The step distribution and the jitter's noise, chosen by measurement (docs/bench.md, "Clouds that
// converge early"): at 64 view steps and 160x90, RMSE of the displayed picture against the
// converged one (1024 steps, 24 light taps, composited from segments) falls from 0.0172 (uniform
// steps, white jitter) to 0.0120 (STEP_GROWTH 1, interleaved gradient noise); growth 0.5, 1.5, 2
// and 3 measured 0.0121-0.0141. Empty-space skipping (CLOUD_SKIP) and light taps growing with
// distance (LIGHT_GROWTH) did not lower it, so both stay off. The two-level march
// (CLOUD_TWO_LEVEL 1, the default) does: a coarse pass of cheap density-only samples finds where
// along the ray the light can come from, and up to 64 steps go there, fewer where that part is
// short (CLOUD_STEP_SPAN): 0.0095 (`raymarch bench-clouds`) at 1.12 times the plain march's CPU
// time a frame (1.17 times its wall-clock time). With 64 steps on every ray and the full density
// in the coarse pass (the default before) it was 0.0093 at 1.63 times: every step sat in density
// and paid its light march.
// JITTER_NOISE 2 moves the noise by the golden ratio each frame (frame 0 unchanged), for
// shaders/09's accumulation.
// @range(0, 2)
#ifndef JITTER_NOISE
#define JITTER_NOISE 2          // 0 = white noise (PCG hash), 1 = interleaved gradient noise,
                                // 2 = IGN moved by the golden ratio each frame
#endif
// @toggle
#ifndef STEP_GROWTH
#define STEP_GROWTH 1           // 0 = uniform steps, 1 = steps growing linearly with distance
#endif
// @toggle
#ifndef CLOUD_SKIP
#define CLOUD_SKIP 0            // 1 = jump empty space on the cloud SDF, full samples only near density
#endif
// @range(1.0, 8.0, 0.5)
#ifndef CLOUD_SKIP_FINE
#define CLOUD_SKIP_FINE 2.0     // with CLOUD_SKIP: fine steps per slab, times CLOUD_STEPS
#endif
// @toggle
#ifndef CLOUD_TWO_LEVEL
#define CLOUD_TWO_LEVEL 1       // 1 = a coarse pass finds where the light comes from, the steps go there
#endif
// @range(4, 128, 4)
#ifndef CLOUD_COARSE_STEPS
#define CLOUD_COARSE_STEPS 32   // with CLOUD_TWO_LEVEL: density-only samples of the coarse pass
#endif
// @range(0, 3)
#ifndef CLOUD_COARSE_DENSITY
#define CLOUD_COARSE_DENSITY 0  // coarse samples: 0 lowest octaves, 1 all billows, 2 full, 3 no billows
#endif
// @range(0.0, 48.0, 0.5)
#ifndef CLOUD_STEP_SPAN
#define CLOUD_STEP_SPAN 5.5     // with CLOUD_TWO_LEVEL: km below which a part gets fewer steps; 0 = never
#endif
// @range(0.0, 0.01, 1e-5)
#ifndef CLOUD_COARSE_OPAQUE
#define CLOUD_COARSE_OPAQUE 1e-5 // with CLOUD_TWO_LEVEL: coarse transmittance that ends the march; 0 = never
#endif
// @toggle
#ifndef LIGHT_GROWTH
#define LIGHT_GROWTH 0          // 0 = even light taps, 1 = taps spaced growing with distance
#endif
#ifndef JITTER_ANIMATE
#define JITTER_ANIMATE 1        // 1 = the offset changes with iFrame @toggle
#endif
#ifndef SUN_ELEVATION
#define SUN_ELEVATION 14.0      // degrees above the horizon @range(-10.0, 90.0, 1.0)
#endif
// @range(-180.0, 180.0, 1.0)
#ifndef SUN_AZIMUTH
#define SUN_AZIMUTH 22.0        // degrees to the right of the view direction
#endif
#ifndef CAMERA_HEIGHT
#define CAMERA_HEIGHT 0.3       // km; the clouds fill 1.0-3.0 km @range(0.0, 4.0, 0.05)
#endif
#ifndef CAMERA_PITCH
#define CAMERA_PITCH 16.0       // degrees above the horizon @range(-30.0, 90.0, 1.0)
#endif
// @range(0.0, 2.0, 0.05)
#ifndef WIND_SPEED
#define WIND_SPEED 0.25         // km per second of iTime (fast, to see the drift)
#endif
// @range(0.0, 0.2, 0.005)
#ifndef MIN_TRANSMITTANCE
#define MIN_TRANSMITTANCE 0.01  // stop marching (and call the rest opaque) below this
#endif
// Output (-D CLOUD_OUTPUT=N); the test views are linear values, not tone mapped:
// CLOUD_OUTPUT 0: the picture
// CLOUD_OUTPUT 1: transmittance after 1/3, 2/3 and all of the steps (r, g, b)
// CLOUD_OUTPUT 2: optical depth, final transmittance, steps taken / CLOUD_STEPS
// CLOUD_OUTPUT 3: the background alone (sky, sun, ground; no clouds), tone mapped as the picture
// CLOUD_OUTPUT 4: the picture's linear radiance, before tone mapping
// CLOUD_OUTPUT 5: the extinction sigma_t (1/km) at the eye, with and without the erosion detail
//   (r, g)
// CLOUD_OUTPUT 6: the cost, counted: view-ray density samples, light-march samples and (with
//   CLOUD_TWO_LEVEL) coarse samples that evaluate a density, of this pixel (r, g, b)
// CLOUD_OUTPUT 7: the linear in-scattered light alone (rgb), without the background; with
//   CLOUD_STEP_FIRST and CLOUD_STEP_COUNT that of one segment, starting unattenuated (output 2's
//   g is its transmittance)
// CLOUD_OUTPUT 10: the step distribution: sample floor(y) of the view march along the ray of
//   column x (row CLOUD_PROBE_ROW of CLOUD_PROBE_HEIGHT): its t, sigma_t and step length
#ifndef CLOUD_OUTPUT
#define CLOUD_OUTPUT 0
#endif

// A segment of the view march: steps CLOUD_STEP_FIRST .. CLOUD_STEP_FIRST + CLOUD_STEP_COUNT - 1
// of the CLOUD_STEPS (default: all). Mesa's llvmpipe ends every loop of a shader invocation after
// 65535 iterations in all (measured: a 1 x 100000 nested loop counts 65535), so a reference of
// 1024 view steps with 24 light taps each comes out striped; the bench renders it in segments
// (CLOUD_OUTPUT 7 and 2) and composites them: light L = sum of T_before * L_k, T = product of T_k.
#ifndef CLOUD_STEP_FIRST
#define CLOUD_STEP_FIRST 0      // @range(0, 1023)
#endif
#ifndef CLOUD_STEP_COUNT
#define CLOUD_STEP_COUNT CLOUD_STEPS
#endif

// @toggle
#ifndef EFFECT_SCATTERING
#define EFFECT_SCATTERING 1     // 0 = clouds only absorb (Beer-Lambert over the sky): no light
#endif

#ifndef LOOP_ZERO
#define LOOP_ZERO min(iFrame, 0) // loop start the compiler cannot unroll
#endif
#include "common/volume.glsl"
#include "common/camera.glsl"
#include "common/time.glsl"


// ---- Scene constants ---------------------------------------------------------------------------
const float SKY_PI = 3.14159265358979;
const float CLOUD_BOTTOM = 1.0;      // km
const float CLOUD_TOP = 3.0;         // km
const float CLOUD_TILE = 96.0;       // km: every noise repeats after this in x and z
const float MAX_DISTANCE = 45.0;     // km: the march stops here (the slab meets the horizon)
const float HAZE_DISTANCE = 40.0;    // km: aerial perspective blends clouds into the horizon
const float SUN_IRRADIANCE = 25.0;
const float CLOUD_ALBEDO = 0.98;     // sigma_s / sigma_t for water droplets (nearly no absorption)
const float PHASE_G_BACK = -0.25;    // the weak back-scattering lobe
const float LIGHT_DISTANCE = 1.6;    // km reached by the light march
const int SCATTER_OCTAVES = 3;

vec3 sunDirection() {
    float el = radians(float(SUN_ELEVATION)), az = radians(float(SUN_AZIMUTH));
    return vec3(sin(az) * cos(el), sin(el), -cos(az) * cos(el));
}

// Sunlight after the air in front of it: Rayleigh-like reddening by the relative air mass of
// Kasten & Young 1989, m = 1 / (sin h + 0.50572 (h + 6.07995)^-1.6364), h in degrees (m = 38 at
// the horizon; finite below it because h is clamped at 0).
vec3 sunColor(vec3 sun) {
    float h = max(degrees(asin(clamp(sun.y, -1.0, 1.0))), 0.0);
    float airMass = 1.0 / (sin(radians(h)) + 0.50572 * pow(h + 6.07995, -1.6364));
    return exp(-vec3(0.011, 0.028, 0.064) * airMass);
}

// The sky without clouds: a zenith-to-horizon gradient, a Mie-like glow around the sun (a
// Henyey-Greenstein lobe), the sun's disc, and a hazy ground below the horizon.
vec3 skyColor(vec3 rd, vec3 sun) {
    vec3 sunLight = sunColor(sun);
    float mu = dot(rd, sun);
    float up = max(rd.y, 0.0);
    vec3 zenith = vec3(0.09, 0.24, 0.62), horizon = vec3(0.55, 0.68, 0.85);
    vec3 sky = mix(horizon, zenith, pow(up, 0.45));
    // Mie glow: a forward lobe g = 0.76 around the sun, weaker toward the zenith.
    float glowG = 0.76, glowDen = 1.0 + glowG * glowG - 2.0 * glowG * mu;
    float glow = (1.0 - glowG * glowG) / (4.0 * SKY_PI * glowDen * sqrt(glowDen));
    sky += sunLight * glow * 0.35 * (1.0 - 0.6 * up);
    sky *= mix(vec3(1.0), sunLight, 0.35); // a low sun warms the whole sky a little
    if (rd.y < 0.0) {
        // Ground: dark fields, fading into the horizon haze with distance.
        float dist = CAMERA_HEIGHT / max(-rd.y, 1e-4);
        vec3 ground = vec3(0.05, 0.075, 0.04) * (0.4 + 3.0 * sunLight * max(sun.y, 0.0));
        return mix(ground, horizon * mix(vec3(1.0), sunLight, 0.35), 1.0 - exp(-dist / 14.0));
    }
    float disc = smoothstep(0.99985, 0.99993, mu);
    return sky + sunLight * disc * 40.0;
}

CloudLayer sceneClouds() {
    // The wind offset is wrapped to the tile, where every noise repeats, per axis: exact drift
    // at any iTime (common/time.glsl keeps the wrap itself precise up to iTime = 2^24 s).
    float speed = float(WIND_SPEED);
    vec3 wind = vec3(timeOffset(iTime, speed, CLOUD_TILE), 0.0,
                     timeOffset(iTime, 0.3 * speed, CLOUD_TILE));
    return CloudLayer(CLOUD_BOTTOM, CLOUD_TOP, float(CLOUD_COVERAGE), 12.0 * float(CLOUD_DENSITY), 0.7,
                      wind, CLOUD_TILE);
}

struct CloudMarch {
    vec3 light;          // in-scattered radiance reaching the eye
    float transmittance; // of the whole march
    float opticalDepth;
    float tThird, tTwoThirds; // transmittance after 1/3 and 2/3 of the steps
    float stepsTaken;
    float lightTaps;     // density samples the light march took (the cost beside stepsTaken)
};

// What every sample of one view ray shares: the sun's phase angle, its light, the haze colour.
struct CloudRay {
    float cosTheta;
    vec3 sunLight;
    vec3 haze;
};

// The light march toward the sun: LIGHT_STEPS taps, uniform or (LIGHT_GROWTH > 0) growing with
// the distance from the sample, as Schneider & Vos 2015 place theirs (dense near the sample,
// where the shadow's edge is decided, sparse toward the far end).
#if EFFECT_SCATTERING
float cloudLightDepth(vec3 p, vec3 sun, CloudLayer layer) {
    if (float(LIGHT_GROWTH) > 0.0) {
        return lightMarchOpticalDepthGrowing(p, sun, layer, LIGHT_STEPS, LIGHT_DISTANCE, float(LIGHT_GROWTH));
    }
    return lightMarchOpticalDepth(p, sun, layer, LIGHT_STEPS, LIGHT_DISTANCE);
}
#endif

// One full sample at p (distance t along the ray, extinction sigmaT > 0) standing for a step of
// length dt: the light it scatters toward the eye, through what is in front, and its attenuation.
void cloudSample(inout CloudMarch m, vec3 p, float t, float dt, float sigmaT, CloudLayer layer, vec3 sun,
                 CloudRay ray) {
#if EFFECT_SCATTERING
    float h = (p.y - CLOUD_BOTTOM) / (CLOUD_TOP - CLOUD_BOTTOM);
    float lightDepth = cloudLightDepth(p, sun, layer);
    m.lightTaps += float(LIGHT_STEPS);
    float sunPhase = multipleScatteringSun(lightDepth, ray.cosTheta, float(PHASE_G), PHASE_G_BACK,
                                           SCATTER_OCTAVES);
    // Powder (1 - exp(-4 x light depth)) darkens sun-facing rims, fully when the sun is
    // behind the viewer and not at all looking into it, where forward scattering rules.
    float powder = mix(powderTerm(lightDepth * 2.0), 1.0, 0.5 + 0.5 * ray.cosTheta);
    // Skylight: brighter near the tops, which see more of the sky; bases get 40% of it.
    vec3 ambient = ambientSkyLight(vec3(0.2, 0.27, 0.4), 0.4, h);
    vec3 incoming = ray.sunLight * sunPhase * powder + ambient;
    incoming = mix(incoming, ray.haze, 1.0 - exp(-t / HAZE_DISTANCE)); // aerial perspective
    vec3 S = CLOUD_ALBEDO * sigmaT * incoming; // in-scattering per km
#if ENERGY_CONSERVING
    m.light += m.transmittance * integrateScatteringStep(S, sigmaT, dt);
#else
    m.light += m.transmittance * integrateScatteringNaive(S, sigmaT, dt);
#endif
#endif
    m.transmittance *= beerLambert(sigmaT * dt);
    m.opticalDepth += sigmaT * dt;
}

// CLOUD_OUTPUT 10 (the step distribution): the view march of the ray through pixel
// (fragCoord.x, CLOUD_PROBE_ROW) of a CLOUD_PROBE_HEIGHT-row frame, and of its samples the one
// numbered floor(fragCoord.y): r = t, g = sigma_t, b = its step length (r = -1: no such sample).
#ifndef CLOUD_PROBE_ROW
#define CLOUD_PROBE_ROW 30.5    // @range(0.5, 1079.5, 1.0)
#endif
#ifndef CLOUD_PROBE_HEIGHT
#define CLOUD_PROBE_HEIGHT 90.0 // @range(1.0, 1080.0, 1.0)
#endif
int cloudProbeIndex = -1;
vec3 cloudProbeSample = vec3(-1.0, 0.0, 0.0);
void cloudProbe(int k, float t, float dt, float sigmaT) {
    if (k == cloudProbeIndex) cloudProbeSample = vec3(t, sigmaT, dt);
}

// Far clouds thin out before the march ends at MAX_DISTANCE (no hard edge at the horizon).
float cloudFade(float t) { return 1.0 - smoothstep(0.6, 1.0, t / MAX_DISTANCE); }

// Algorithm 4, made right: MarchDistance is t, which advances by the fixed step dt each iteration;
// the ray starts where it enters the slab and the loop ends where it leaves (MAX_MARCH_DISTANCE),
// or early once almost nothing behind can be seen; instead of testing for a hit it accumulates
// optical depth, transmittance and the light scattered toward the eye.
// Steps first .. end - 1 of a march of `total` steps, continuing the march m (a whole march:
// first 0, end = total, m fresh; shaders/09 marches one segment a frame).
CloudMarch marchCloudsFixed(vec3 ro, vec3 rd, vec3 sun, float jitter, vec2 span, CloudLayer layer,
                            CloudRay ray, int first, int end, int total, CloudMarch m) {
    float len = span.y - span.x;
    for (int i = LOOP_ZERO + first; i < end; i++) {
        // The sample sits at `jitter` of its step: 0.5 (the midpoint rule) or a per-pixel offset.
        vec2 step = volumeStep(i, total, jitter, len, float(STEP_GROWTH));
        float t = span.x + step.x;
        vec3 p = ro + t * rd;
        float sigmaT = cloudExtinction(p, layer, true) * cloudFade(t);
        if (sigmaT > 0.0) cloudSample(m, p, t, step.y, sigmaT, layer, sun, ray);
        cloudProbe(i, t, step.y, sigmaT);
        VOLUME_INSPECT_STEP(1, i, t, step.y, sigmaT, m.transmittance, m.opticalDepth, m.lightTaps);
        m.stepsTaken += 1.0;
        if (i + 1 == total / 3) m.tThird = m.transmittance;
        if (i + 1 == (2 * total) / 3) m.tTwoThirds = m.transmittance;
        if (m.transmittance < MIN_TRANSMITTANCE) {
            VOLUME_INSPECT_STOPPED(true, VOLUME_END_OPAQUE, t);
            // Early exit: take the rest as opaque. This changes the result by less than
            // MIN_TRANSMITTANCE times the background, and keeps the sun's disc (40 times brighter
            // than the sky) from glowing through a cloud the march has stopped inside.
            m.transmittance = 0.0;
            break;
        }
    }
    return m;
}

// Cheap samples through empty space, full samples in density (Schneider & Vos 2015): the cloud
// shape's SDF (thesis 4.1) less the most its noise can pull the surface in is a distance to the
// nearest non-zero density, so where it exceeds the fine step the march jumps it with no density
// or light sample (sphere tracing, Hart 1996, on the inverted SDF); elsewhere it takes full
// samples at the growing steps of CLOUD_STEPS * CLOUD_SKIP_FINE steps per slab, each at `jitter`
// of its step. Every iteration, cheap or full, counts against the CLOUD_STEPS budget; a ray that
// spends it before leaving the slab ends there (CLOUD_OUTPUT 2's b is then 1).
CloudMarch marchCloudsSkipping(vec3 ro, vec3 rd, vec3 sun, float jitter, vec2 span, CloudLayer layer,
                               CloudRay ray) {
    CloudMarch m = CloudMarch(vec3(0.0), 1.0, 0.0, -1.0, -1.0, 0.0, 0.0);
    float len = span.y - span.x;
    float fine = float(CLOUD_STEPS) * float(CLOUD_SKIP_FINE);
    float t = span.x;
    for (int i = LOOP_ZERO; i < CLOUD_STEPS; i++) {
        if (t >= span.y) break;
        vec3 p = ro + t * rd;
        float dt = min(volumeStepAt(t - span.x, len, fine, float(STEP_GROWTH)), span.y - t);
        float empty = cloudEmptyDistance(p, layer);
        m.stepsTaken += 1.0;
        VOLUME_INSPECT_EMPTY(empty > dt, i, t, empty, m.transmittance);
        if (empty > dt) {
            t += empty;
            continue;
        }
        float ts = t + jitter * dt;
        vec3 q = ro + ts * rd;
        float sigmaT = cloudExtinction(q, layer, true) * cloudFade(ts);
        if (sigmaT > 0.0) cloudSample(m, q, ts, dt, sigmaT, layer, sun, ray);
        VOLUME_INSPECT_STEP(1, i, ts, dt, sigmaT, m.transmittance, m.opticalDepth, m.lightTaps);
        t += dt;
        if (m.transmittance < MIN_TRANSMITTANCE) {
            VOLUME_INSPECT_STOPPED(true, VOLUME_END_OPAQUE, ts);
            m.transmittance = 0.0;   // the early exit of marchCloudsFixed
            break;
        }
    }
    VOLUME_INSPECT_STOPPED(t < span.y, VOLUME_END_STEP_CAP, t);
    return m;
}

// The two-level march (CLOUD_TWO_LEVEL 1), a volumetric cousin of a cone prepass: a coarse pass
// of CLOUD_COARSE_STEPS cheap density-only samples (no light march, cloudCoarseExtinction),
// spread over the slab as the fine steps are, finds the part of the ray that can send light to
// the eye: from the first span the cloud SDF cannot prove empty (cloudEmptyDistance beyond half
// the span) to the end of the span after the one where the coarse transmittance falls below
// CLOUD_COARSE_OPAQUE (a wide margin: the coarse samples are an estimate, and a cut at 1e-3
// measured RMSE 0.005 of light lost behind clouds it thought opaque; 1e-5 loses 0.0005). The fine
// march then lays its growing steps over that part only (CLOUD_STEPS of them, fewer on a short
// part: cloudFineSteps), with the fixed march's integration and early exit; a ray whose coarse
// pass finds no density takes no fine step. The start alone buys nothing: the steps it saves are
// those that cost little (no light march in empty space); the end puts them in front of the
// opaque part.
float cloudSpanEnd(int j, float len) {
    return len * pow(float(j) / float(CLOUD_COARSE_STEPS), 1.0 + float(STEP_GROWTH));
}

// The coarse pass's extinction at p, or -1 where the cloud SDF proves the whole span (halfSpan
// either side of p) empty. The base shape's SDF, which that proof needs, is computed once and the
// density built on it. By default (CLOUD_COARSE_DENSITY 0) from the lowest octaves only: the base
// shape, the lumps and the first octave of the Worley billows, without their two finer octaves and
// the erosion, which cost most of a full sample. Schneider and Vos 2015 march their clouds with
// such cheap samples (the low-frequency shape) until they meet one. An estimate, not a bound, so
// the cut keeps its wide margin (CLOUD_COARSE_OPAQUE); without the billows at all (3) the
// estimate runs denser than the field where they pull the surface in, and light is lost behind
// (RMSE 0.0015 against the plain march at 512 steps, 96x54, CLOUD_STEP_SPAN 4.5; 0 and 2: 0.0004).
float cloudCoarseExtinction(vec3 p, CloudLayer layer, float halfSpan) {
    float h = (p.y - CLOUD_BOTTOM) / (CLOUD_TOP - CLOUD_BOTTOM);
    vec3 q = p + layer.wind;
    float sd = cloudBaseSdf(q, layer);
    float reach = CLOUD_LUMP_AMPLITUDE + 0.5 * CLOUD_BILLOW_AMPLITUDE;
    float slab = max(-h, h - 1.0) * (CLOUD_TOP - CLOUD_BOTTOM);
    if (max(slab, sd - reach) > halfSpan) return -1.0;   // cloudEmptyDistance, on this sd
    if (slab > 0.0) return 0.0;
    int billows = CLOUD_COARSE_DENSITY == 0 ? 1 : CLOUD_COARSE_DENSITY == 3 ? 0 : 3;
    return cloudExtinctionFromBase(q, h, sd, layer, billows, CLOUD_COARSE_DENSITY == 2);
}

float cloudCoarseSamples = 0.0;   // CLOUD_OUTPUT 6's b: coarse samples that evaluated a density

vec2 cloudCoarseSpan(vec3 ro, vec3 rd, vec2 span, CloudLayer layer) {
    float len = span.y - span.x;
    float first = -1.0, last = len, coarseT = 1.0;
    for (int j = LOOP_ZERO; j < CLOUD_COARSE_STEPS; j++) {
        float a = cloudSpanEnd(j, len), b = cloudSpanEnd(j + 1, len);
        if (coarseT < float(CLOUD_COARSE_OPAQUE)) {
            last = b;   // one span past the opaque one
            break;
        }
        float t = span.x + 0.5 * (a + b);
        float sigmaT = cloudCoarseExtinction(ro + t * rd, layer, 0.5 * (b - a));
        VOLUME_INSPECT_EMPTY(sigmaT < 0.0, j, t, b - a, coarseT);
        if (sigmaT < 0.0) continue;
        cloudCoarseSamples += 1.0;
        if (first < 0.0) first = a;
        coarseT *= beerLambert(sigmaT * cloudFade(t) * (b - a));
        VOLUME_INSPECT_STEP(2, j, t, b - a, sigmaT * cloudFade(t), coarseT, 0.0, 0.0);
    }
    return first < 0.0 ? vec2(span.y, span.y) : span.x + vec2(first, last);
}

// The fine steps of a two-level march over a part of length len (km): CLOUD_STEPS where it is at
// least CLOUD_STEP_SPAN long, and in proportion to its length where it is shorter (at least one),
// so that no step is shorter on average than CLOUD_STEP_SPAN / CLOUD_STEPS (86 m at 64 steps): a
// short part, a near cloud or one seen from above, is resolved by fewer steps, and a long one, the
// clouds toward the horizon where the error is, keeps them all. A sample count set by the ray's
// length in the medium, as Hillaire 2020 ("A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", EGSR) sets his sky's between a minimum and a maximum.
int cloudFineSteps(float len) {
    if (float(CLOUD_STEP_SPAN) <= 0.0) return CLOUD_STEPS;
    return clamp(int(ceil(float(CLOUD_STEPS) * len / float(CLOUD_STEP_SPAN))), 1, CLOUD_STEPS);
}

CloudRay cloudRay(vec3 rd, vec3 sun) {
    return CloudRay(dot(rd, sun), sunColor(sun) * SUN_IRRADIANCE, skyColor(vec3(rd.x, max(rd.y, 0.0), rd.z), sun));
}

// Steps first .. first + count - 1 of a march of `total` steps, continuing from the light and
// transmittance the steps before left (shaders/09_temporal_clouds marches a segment a frame).
// use: CloudMarch marchCloudsSegment(vec3 ro, vec3 rd, vec3 sun, float jitter, int first, int count, int total, vec3 light, float transmittance)
CloudMarch marchCloudsSegment(vec3 ro, vec3 rd, vec3 sun, float jitter, int first, int count, int total,
                              vec3 light, float transmittance) {
    CloudMarch m = CloudMarch(light, transmittance, 0.0, -1.0, -1.0, 0.0, 0.0);
    vec2 span = raySlabInterval(ro, rd, CLOUD_BOTTOM, CLOUD_TOP, MAX_DISTANCE);
    VOLUME_INSPECT_BEGIN(span, MAX_DISTANCE, MIN_TRANSMITTANCE, transmittance);
    if (span.x >= span.y || transmittance <= 0.0) return m;
    VOLUME_INSPECT_STEPS(total);
    m = marchCloudsFixed(ro, rd, sun, jitter, span, sceneClouds(), cloudRay(rd, sun), first,
                         min(first + count, total), total, m);
    VOLUME_INSPECT_FINISH(first + count < total, span.x + volumeStep(min(first + count, total), total, 0.0, span.y - span.x, float(STEP_GROWTH)).x, m.transmittance, m.opticalDepth, m.stepsTaken, m.lightTaps, cloudCoarseSamples);
    return m;
}

CloudMarch marchClouds(vec3 ro, vec3 rd, vec3 sun, float jitter) {
    CloudLayer layer = sceneClouds();
    vec2 span = raySlabInterval(ro, rd, CLOUD_BOTTOM, CLOUD_TOP, MAX_DISTANCE);
    VOLUME_INSPECT_BEGIN(span, MAX_DISTANCE, MIN_TRANSMITTANCE, 1.0);
    if (span.x >= span.y) return CloudMarch(vec3(0.0), 1.0, 0.0, 1.0, 1.0, 0.0, 0.0);
    CloudMarch m = CloudMarch(vec3(0.0), 1.0, 0.0, -1.0, -1.0, 0.0, 0.0);
#if CLOUD_SKIP
    VOLUME_INSPECT_STEPS(CLOUD_STEPS);
    m = marchCloudsSkipping(ro, rd, sun, jitter, span, layer, cloudRay(rd, sun));
    VOLUME_INSPECT_FINISH(false, span.y, m.transmittance, m.opticalDepth, m.stepsTaken, m.lightTaps, cloudCoarseSamples);
#else
#if CLOUD_TWO_LEVEL
    span = cloudCoarseSpan(ro, rd, span, layer);
    VOLUME_INSPECT_PART(span);
    if (span.x >= span.y) return CloudMarch(vec3(0.0), 1.0, 0.0, 1.0, 1.0, 0.0, 0.0);
    int total = cloudFineSteps(span.y - span.x);
#else
    int total = CLOUD_STEPS;
#endif
    VOLUME_INSPECT_STEPS(total);
    m = marchCloudsFixed(ro, rd, sun, jitter, span, layer, cloudRay(rd, sun), CLOUD_STEP_FIRST,
                         min(CLOUD_STEP_FIRST + CLOUD_STEP_COUNT, total), total, m);
    VOLUME_INSPECT_FINISH(CLOUD_STEP_FIRST + CLOUD_STEP_COUNT < total, span.x + volumeStep(min(CLOUD_STEP_FIRST + CLOUD_STEP_COUNT, total), total, 0.0, span.y - span.x, float(STEP_GROWTH)).x, m.transmittance, m.opticalDepth, m.stepsTaken, m.lightTaps, cloudCoarseSamples);
#endif
    if (m.tThird < 0.0) m.tThird = m.transmittance;
    if (m.tTwoThirds < 0.0) m.tTwoThirds = m.transmittance;
    return m;
}

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve", then the sRGB-ish display gamma.
vec3 toDisplay(vec3 c) {
    c *= 0.8;
    c = clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
    return pow(c, vec3(1.0 / 2.2));
}

// ---- The figures of 4.2 and 4.3: the noise octaves summed, the phase functions plotted -----------
// Two more outputs, plots rather than the sky, each with its own mainImage:
// CLOUD_OUTPUT 8: the noise of 4.2, octave by octave: the top row the gradient-noise octaves 1-4
//   alone (each at its own frequency and full contrast, drawn as 0.5 + n; labelled with its weight
//   in the sum), the middle row fbmGradient summed over 1-4 octaves (0.5 + the sum), the bottom
//   row fbmWorley (the billows, in [0, 1]) summed over 1-4 octaves
// CLOUD_OUTPUT 9: the phase functions of 4.3 against the scattering angle (0 to 180 degrees, a log
//   scale from 0.001 to 100 per steradian): isotropic, Henyey-Greenstein for g = 0.3, PHASE_G and
//   0.9, the backward lobe, and the dual lobe the clouds use
#if CLOUD_OUTPUT == 8 || CLOUD_OUTPUT == 9
#include "common/text.glsl"

const vec3 PLOT_INK = vec3(0.08);

// Octave k of fbmGradient (k = 0 the base), as the FBM body evaluates it before weighting.
float plotGradientOctave(vec2 p, int k) {
    return gradientNoise(p * exp2(float(k)) + FBM_SHIFT.xy * float(k));
}

// Output 8: a 4 x 3 grid of panels, each 3 base cells high.
vec3 plotNoiseOctaves(vec2 fragCoord) {
    vec2 cell = iResolution.xy / vec2(4.0, 3.0);
    vec2 ij = min(floor(fragCoord / cell), vec2(3.0, 2.0));
    vec2 local = fragCoord - ij * cell;
    int column = int(ij.x), row = 2 - int(ij.y);           // row 0 at the top
    vec2 p = local / cell.y * 3.0;   // the same patch in every panel, so the sums add detail to it
    float v;
    if (row == 0) v = 0.5 + plotGradientOctave(p, column);   // gradient noise as 0.5 + n: its
    else if (row == 1) v = 0.5 + fbmGradient(p, column + 1); // values lie within about +-0.5
    else v = fbmWorley(p, column + 1);
    vec3 col = vec3(clamp(v, 0.0, 1.0));
    // The label: the octave's weight (top row) or the number of octaves summed.
    float capPx = max(0.075 * cell.y, 7.0), gpx = 2.0 / capPx;
    vec2 q = (local - vec2(0.35 * capPx, cell.y - 1.4 * capPx)) * gpx;
    float label = row == 0 ? exp2(-float(column)) : float(column + 1);
    float d = numberDistance(q, label, row == 0 ? column : 0);
    col = drawTextHalo(col, d, gpx, vec3(1.0));
    col = drawText(col, d, gpx, PLOT_INK);
    // Panel borders.
    vec2 edge = min(local, cell - local);
    return mix(col, vec3(1.0), 1.0 - smoothstep(0.5, 1.5, min(edge.x, edge.y)));
}

const int PLOT_CURVES = 6;
const vec3 PHASE_COLORS[6] = vec3[6](vec3(0.45), vec3(0.15, 0.35, 0.9), vec3(0.85, 0.15, 0.1),
    vec3(0.55, 0.15, 0.7), vec3(0.1, 0.6, 0.2), vec3(0.0));
const float PHASE_WIDTHS[6] = float[6](1.3, 1.5, 1.5, 1.5, 1.5, 2.3);
const int LABEL_ISO[9] = int[9](105, 115, 111, 116, 114, 111, 112, 105, 99);   // "isotropic"
const int LABEL_G[3] = int[3](103, 32, 61);                                      // "g ="
const int LABEL_DUAL[9] = int[9](100, 117, 97, 108, 32, 108, 111, 98, 101);    // "dual lobe"

float phaseCurveG(int i) {
    return i == 1 ? 0.3 : i == 2 ? float(PHASE_G) : i == 3 ? 0.9 : PHASE_G_BACK;
}

// log10 of curve i at the scattering angle theta (degrees).
float phaseCurve(int i, float theta) {
    float c = cos(radians(theta));
    float p = i == 0 ? 1.0 / (4.0 * VOLUME_PI)
            : i == 5 ? phaseDualLobe(c, float(PHASE_G), PHASE_G_BACK, 0.8)
                     : phaseHenyeyGreenstein(c, phaseCurveG(i));
    return log(p) / log(10.0);
}

// Output 9: the plot on the left (theta in degrees across, log10 p up), the legend on the right.
vec3 plotPhaseFunctions(vec2 fragCoord) {
    vec2 r = iResolution.xy;
    float capPx = max(0.04 * r.y, 7.0), gpx = 2.0 / capPx;
    vec2 lo = vec2(0.11 * r.x, 0.13 * r.y), hi = vec2(0.70 * r.x, 0.95 * r.y);   // the plot area
    vec2 dataLo = vec2(0.0, -3.0), dataHi = vec2(180.0, 2.0);
    vec2 upp = (dataHi - dataLo) / (hi - lo);                 // data units per pixel, per axis
    vec2 q = dataLo + (fragCoord - lo) * upp;
    vec3 col = vec3(1.0);
    float d = 1e9;
    bool inside = all(greaterThanEqual(fragCoord, lo)) && all(lessThanEqual(fragCoord, hi));
    if (inside) {
        // Grid: every 45 degrees, every decade.
        vec2 grid = vec2(45.0, 1.0);
        vec2 g = abs(fract(q / grid + 0.5) - 0.5) * grid / upp;
        col = mix(col, vec3(0.86), 1.0 - smoothstep(0.0, 1.0, min(g.x, g.y)));
        for (int i = 0; i < PLOT_CURVES; i++) {
            float e = upp.x;
            float f = phaseCurve(i, q.x);
            float slope = (phaseCurve(i, q.x + e) - phaseCurve(i, q.x - e)) / (2.0 * e) * upp.x / upp.y;
            float dist = abs(q.y - f) / upp.y / sqrt(1.0 + slope * slope);
            float dash = i == 0 ? step(0.5, fract(q.x / 6.0)) : 1.0;
            col = mix(col, PHASE_COLORS[i], dash * (1.0 - smoothstep(PHASE_WIDTHS[i] - 0.5, PHASE_WIDTHS[i] + 0.5, dist)));
        }
    }
    // The frame, the tick values: degrees under it, powers of ten left of it.
    vec2 out2 = max(lo - fragCoord, fragCoord - hi);
    float frame = abs(max(out2.x, out2.y));
    col = mix(col, PLOT_INK, 1.0 - smoothstep(0.5, 1.5, frame));
    for (int i = 0; i <= 4 && fragCoord.y < lo.y; i++) {   // (text only where it can be)
        float x = lo.x + float(i) * 45.0 / upp.x;
        float v = float(i) * 45.0;
        vec2 at = vec2(x - 0.5 * numberWidth(v, 0) / gpx, lo.y - 1.6 * capPx);
        d = min(d, numberDistance((fragCoord - at) * gpx, v, 0));
    }
    for (int i = 0; i <= 5 && fragCoord.x < lo.x; i++) {
        float v = exp2(float(i - 3) * log2(10.0));   // 0.001 .. 100
        int decimals = max(3 - i, 0);
        vec2 at = vec2(lo.x - 0.6 * capPx - numberWidth(v, decimals) / gpx, lo.y + float(i) / upp.y - 0.5 * capPx);
        d = min(d, numberDistance((fragCoord - at) * gpx, v, decimals));
    }
    // The legend: a sample of each line and its name.
    float x0 = hi.x + 0.05 * r.x, rowPx = 2.2 * capPx, top = hi.y - 1.5 * capPx;
    for (int i = 0; i < PLOT_CURVES && fragCoord.x > hi.x; i++) {
        vec2 base = vec2(x0, top - float(i) * rowPx);
        float line = sdSegment(fragCoord, base + vec2(0.0, 0.5 * capPx), base + vec2(2.0 * capPx, 0.5 * capPx));
        float dash = i == 0 ? step(0.5, fract((fragCoord.x - x0) / (0.5 * capPx))) : 1.0;
        col = mix(col, PHASE_COLORS[i], dash * (1.0 - smoothstep(PHASE_WIDTHS[i] - 0.5, PHASE_WIDTHS[i] + 0.5, line)));
        vec2 t = (fragCoord - base - vec2(2.6 * capPx, 0.0)) * gpx;
        if (i == 0) TEXT_DISTANCE(d, t, LABEL_ISO);
        else if (i == 5) TEXT_DISTANCE(d, t, LABEL_DUAL);
        else {
            TEXT_DISTANCE(d, t, LABEL_G);
            d = min(d, numberDistance(t - vec2(4.0 * TEXT_ADVANCE, 0.0), phaseCurveG(i), 2));
        }
    }
    return drawText(col, d, gpx, PLOT_INK);
}

// The plots' own mainImage, in place of the sky's (which CLOUDS_NO_MAIN_IMAGE leaves out below), so
// their export holds the plot alone.
#ifndef CLOUDS_NO_MAIN_IMAGE
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
#if CLOUD_OUTPUT == 8
    fragColor = vec4(plotNoiseOctaves(fragCoord), 1.0);
#else
    fragColor = vec4(plotPhaseFunctions(fragCoord), 1.0);
#endif
}
#define CLOUDS_NO_MAIN_IMAGE
#endif
#endif // CLOUD_OUTPUT == 8 || CLOUD_OUTPUT == 9

#ifndef CLOUDS_NO_MAIN_IMAGE  // defined by passes that include this file for its functions
// A drag on the canvas turns the view as if the sky were grabbed; tests that feed knobs through
// iMouse (tests/test_clouds.py) switch it off.
#ifndef MOUSE_VIEW
#define MOUSE_VIEW 1            // 1 = a drag on the canvas turns the view @toggle
#endif
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    // Camera: a pinhole at CAMERA_HEIGHT looking toward -z, pitched up, 60 degrees vertical FOV.
    float pitch = radians(float(CAMERA_PITCH));
    vec3 ro = vec3(0.0, CAMERA_HEIGHT, 0.0);
    vec3 target = ro + vec3(0.0, sin(pitch), -cos(pitch));
#if MOUSE_VIEW
    target = lookAround(ro, target, mouseDrag(iMouse, iResolution.xy));   // none at iMouse 0
#endif
    vec3 rd = lookAtRayDirection(fragCoord, iResolution.xy, ro, target, 60.0); // common/camera.glsl
#if CLOUD_OUTPUT == 10
    cloudProbeIndex = int(fragCoord.y);
    vec2 probe = vec2(fragCoord.x, CLOUD_PROBE_ROW);
    rd = lookAtRayDirection(probe, vec2(iResolution.x, CLOUD_PROBE_HEIGHT), ro, target, 60.0);
#endif
    vec3 sun = sunDirection();

    vec3 background = skyColor(rd, sun);
#if CLOUD_OUTPUT == 3
    fragColor = vec4(toDisplay(background), 1.0);
    return;
#endif

#if JITTER
#if JITTER_NOISE == 2
    float jitter = volumeJitterIgnR1(fragCoord, JITTER_ANIMATE != 0 ? iFrame : 0);
#elif JITTER_NOISE == 1
    float jitter = volumeJitterIgn(fragCoord, JITTER_ANIMATE != 0 ? iFrame : 0);
#else
    float jitter = volumeJitter(fragCoord, JITTER_ANIMATE != 0 ? iFrame : 0);
#endif
#else
    float jitter = 0.5;
#endif
    CloudMarch m = marchClouds(ro, rd, sun, jitter);

#if CLOUD_OUTPUT == 1
    fragColor = vec4(m.tThird, m.tTwoThirds, m.transmittance, 1.0);
#elif CLOUD_OUTPUT == 2
    fragColor = vec4(m.opticalDepth, m.transmittance, m.stepsTaken / float(CLOUD_STEPS), 1.0);
#elif CLOUD_OUTPUT == 4
    fragColor = vec4(background * m.transmittance + m.light, 1.0);
#elif CLOUD_OUTPUT == 5
    CloudLayer layer = sceneClouds();
    fragColor = vec4(cloudExtinction(ro, layer, true), cloudExtinction(ro, layer, false), 0.0, 1.0);
#elif CLOUD_OUTPUT == 6
    fragColor = vec4(m.stepsTaken, m.lightTaps, cloudCoarseSamples, 1.0);
#elif CLOUD_OUTPUT == 7
    fragColor = vec4(m.light, 1.0);
#elif CLOUD_OUTPUT == 10
    fragColor = vec4(cloudProbeSample, 1.0);
#else
    // What lies behind the clouds, dimmed by their transmittance, plus the light they scatter.
    vec3 color = background * m.transmittance + m.light;
    fragColor = vec4(toDisplay(color), 1.0);
#endif
}
#endif // CLOUDS_NO_MAIN_IMAGE
