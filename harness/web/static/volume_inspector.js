// The ray inspector for a volume march in a page (docs/inspect.md): the strip of
// harness/inspect/volume.py drawn in WebGL2 for one pixel, read back as floats, and decoded into
// what `raymarch inspect --json` prints for chapter 07's clouds. The same interface as
// RayInspector (ray_inspector.js), which it borrows its runner handling from.
/* global RayInspector */
/* exported volumeInspectInputs */
'use strict';

const ST_VOLUME_ENDS = ['miss', 'empty', 'opaque', 'exit', 'distance_cap', 'coarse_cut', 'step_cap',
  'segment_end'];
const ST_VOLUME_KINDS = {1: 'step', 2: 'coarse', 3: 'empty'};
const ST_VOLUME_HEADER = 5; // slots 0-4: end, slab and part, totals, settings, colour
const ST_VOLUME_SLOTS = 1027; // the footer's RAY_INSPECT_SLOTS
const ST_VOLUME_MAX = 65536; // record halves read at most

class VolumeInspector extends RayInspector {
  // The march of fragCoord's pixel [x, y] on a w x h canvas, the runner's uniforms u; channels:
  // what the marching pass reads, as ShadertoyGL.drawPass takes them (none: all black).
  inspect(w, h, u, pixel, channels = this.channels) {
    const gl = this.runner.gl;
    const slots = Math.min(ST_VOLUME_SLOTS, w * h);
    let header = null;
    const halves = [];
    let needed = 0;
    for (let first = 0; first < ST_VOLUME_MAX; first += slots - ST_VOLUME_HEADER) {
      gl.useProgram(this.program);
      gl.uniform2f(gl.getUniformLocation(this.program, 'rayInspectPixel'), pixel[0], pixel[1]);
      gl.uniform1i(gl.getUniformLocation(this.program, 'rayInspectFirst'), first);
      this.runner.target(w, h, true);
      this.runner.drawPass(this.program, w, h, u, channels);
      const data = this.runner.read(w, h, true); // bottom row first: the slots in order
      if (!header) {
        header = Array.from(data.slice(0, 4 * ST_VOLUME_HEADER));
        needed = Math.min(2 * header[3], ST_VOLUME_MAX);
      }
      for (let s = ST_VOLUME_HEADER; s < slots && halves.length < needed; s++) {
        halves.push(Array.from(data.slice(4 * s, 4 * s + 4)));
      }
      if (halves.length >= needed) break;
    }
    return volumeInspectDecode(header, halves, pixel, [w, h], u);
  }
}

function volumeInspectDecode(header, halves, pixel, size, u) {
  const [endT, ending, stepCount, records] = header.slice(0, 4);
  const span = header.slice(4, 8);
  const [transmittance, opticalDepth, lightTaps, coarse] = header.slice(8, 12);
  const [steps, cutoff, maxDistance, marches] = header.slice(12, 16);
  const colour = header.slice(16, 20);
  if (ending < 0) return {error: `pixel ${pixel[0]} ${pixel[1]} ran no volume march`};
  const out = [];
  let tapsBefore = 0;
  for (let k = 0; 2 * k + 1 < halves.length && k < records; k++) {
    const [t, dt, sigmaT, tAfter] = halves[2 * k];
    const [kind, index, depth, taps] = halves[2 * k + 1];
    const s = {kind: ST_VOLUME_KINDS[kind] || 'step', i: index, t, dt, sigma_t: sigmaT, transmittance: tAfter};
    if (s.kind === 'step') {
      s.optical_depth = depth;
      s.light_taps = taps - tapsBefore;
      tapsBefore = taps;
    }
    out.push(s);
  }
  const densities = out.filter((s) => s.kind !== 'empty').length;
  const r = {
    kind: 'volume', pass: 'Image', pixel: [pixel[0], pixel[1]], png_row: size[1] - 1 - pixel[1], size,
    time: u.time, frame: u.frame, steps: out, end: ST_VOLUME_ENDS[ending] || String(ending), t: endT,
    evaluations: densities + lightTaps, step_count: stepCount, light_taps: lightTaps,
    coarse_samples: coarse, transmittance, optical_depth: opticalDepth, colour,
    slab: span.slice(0, 2), part: span.slice(2, 4), marches,
    settings: {steps, cutoff, max_distance: maxDistance},
  };
  if (2 * records > ST_VOLUME_MAX) r.truncated = true;
  return r;
}

// The uniforms and channels pass `index` of a multipass chain (a ShadertoyGraph) had at its
// latest frame: base's mouse and date, the buffers that run before the pass this frame as they
// are now, its own and those after it as they were before this frame (the other of each
// buffer's two textures). For the figures (figure_inspect.js) and `raymarch serve` (serve.js).
function volumeInspectInputs(graph, index, base) {
  const pass = graph.shader.passes[index], f = graph.frame;
  const u = {...base, time: f / 60, frame: f, timeDelta: 1 / 60, frameRate: 60};
  const channels = graph.channels(pass, graph.samplers[index], u);
  const order = graph.shader.passes.map((q) => q.output);
  pass.channels.forEach((ch, i) => {
    if (ch && ch.kind === 'buffer' && order.indexOf(ch.buffer) >= index) {
      channels.textures[i] = graph.targets[ch.buffer][1 - graph.latest[ch.buffer]][0];
    }
  });
  return [u, channels];
}
