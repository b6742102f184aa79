// The page of `raymarch serve` (harness.web.serve): the shader's build drawn live, play/pause, a
// restart, iMouse as on the site, a number input per numeric knob (a change recompiles with
// `#define KNOB value` in front, which the knob's `#ifndef` lets through), an error panel with
// the original file:line. Polls `version`; when the build moves on, fetches `shader.json` and
// recompiles; a build that fails shows its error and the last good one keeps drawing.
// A single Image tab and a multipass JSON build are both a ShadertoyGraph; a multipass one runs
// its chain one frame per redraw from frame 0.
// A click on the canvas of a shader that marches with common/march.glsl draws that pixel's march
// in the ray panel (ray_panel.js, docs/inspect.md), for the frame on screen and the knobs set.
// For tests: window.serveState = {version, drawnVersion, error, frames} and
// window.servePixel(x, y) (RGBA bytes, y from the bottom, as gl.readPixels).
/* global ShadertoyGL, ShadertoyGraph, stImageGraph, stParseShadertoy, RayInspector, VolumeInspector,
   volumeInspectInputs, rayPanelShow */
'use strict';

(() => {
  const config = JSON.parse(document.getElementById('serve-config').textContent);
  const [W, H] = config.size;
  const $ = (id) => document.getElementById(id);
  const canvas = $('view');
  const runner = new ShadertoyGL(canvas);
  const state = window.serveState = {version: 0, drawnVersion: 0, error: '', frames: 0};
  const knobValues = {};
  let build = null, graph = null, playing = true, base = 0, start = performance.now(), t = 0, frameNo = 0;
  let mouse = [0, 0, 0, 0], dragging = false, inspector = null;
  const date = [2025, 0, 1, 0];

  function showError(text) {
    state.error = text;
    $('error').textContent = text;
    $('status').textContent = text ? 'error: showing the last good version' : `version ${build.version}`;
  }
  function overrides() {
    let text = '', lines = 0;
    for (const k of build.knobs) {
      let v = (knobValues[k.name] ?? k.value).trim();
      if (v === '' || !isFinite(Number(v))) throw new Error(`${k.name}: ${JSON.stringify(v)} is not a number`);
      if (k.isInt) v = String(Math.round(Number(v)));
      else if (!/[.eE]/.test(v)) v = v + '.0';
      if (v !== (k.guard ?? k.value)) { text += `#define ${k.name} ${v}\n`; lines++; }
    }
    return {text, lines};
  }
  // An Image tab's log with each line of the fragment as its file:line (build.origins).
  function mapLog(log, extra) {
    return log.trim().split('\n').map((line) => line.replace(/(ERROR|WARNING): 0:(\d+):/, (m, kind, n) => {
      const origin = build.origins[Number(n) - build.prologueLines - 1 - extra];
      return origin ? `${kind}: ${origin}:` : m;
    })).join('\n');
  }
  function compile() {
    let ov, next;
    try {
      ov = overrides();
      next = new ShadertoyGraph(runner, build.shader ? stParseShadertoy(build.shader) : stImageGraph(build.code));
    } catch (ex) { showError(String(ex.message || ex)); return; }
    // a multipass build: the knobs and -D lines go in front of Common
    const c = next.compile(build.shader ? build.header + ov.text : ov.text);
    if (c.error) {
      next.release();
      showError(build.shader ? `${c.pass}: ${c.error}` : mapLog(c.log, ov.lines));
      return;
    }
    if (graph) graph.release();
    graph = next;
    frameNo = 0;
    state.drawnVersion = build.version;
    showError('');
    compileInspector(build.shader ? build.header + ov.text : ov.text);
  }
  // The ray panel's program: the build's inspect source with the same knob lines in front; for
  // a multipass build, the code of the pass that marches (build.inspectPass), after Common.
  function compileInspector(prefix) {
    if (inspector) runner.gl.deleteProgram(inspector.program);
    inspector = null;
    if (!build.inspect || (build.shader && !build.inspectPass) || !runner.floatTarget) return;
    const Inspector = build.inspectKind === 'volume' ? VolumeInspector : RayInspector;
    const next = new Inspector(runner, build.inspectFooter);
    const common = build.shader && graph.shader.common !== null ? graph.shader.common + '\n' : '';
    if (!next.compile(prefix + common + build.inspect).error) inspector = next;
  }
  function knobControls() {
    const box = $('knobs');
    box.textContent = '';
    for (const k of build.knobs) {
      const label = document.createElement('label');
      label.textContent = k.name + ' ';
      const input = document.createElement('input');
      input.type = 'number'; input.id = `knob--${k.name}`; input.step = k.isInt ? '1' : 'any';
      input.value = knobValues[k.name] ?? k.value;
      input.addEventListener('change', () => { knobValues[k.name] = input.value; compile(); });
      label.appendChild(input);
      box.appendChild(label);
    }
  }
  async function load() {
    const next = await (await fetch('shader.json', {cache: 'no-store'})).json();
    state.version = next.version;
    if (next.error) { build = build || next; showError(next.error); return; }
    const names = (b) => (b ? b.knobs.map((k) => k.name).join() : '');
    const sameKnobs = names(build) === names(next);
    build = next;
    if (!sameKnobs) knobControls();
    compile();
  }
  async function poll() {
    try {
      const v = Number(await (await fetch('version', {cache: 'no-store'})).text());
      if (v !== state.version) await load();
    } catch {
      $('status').textContent = 'the server stopped';
    }
    setTimeout(poll, config.pollMs);
  }
  function frame(now) {
    if (playing) t = base + (now - start) / 1000;
    if (graph && build.shader) {
      if (frameNo !== graph.frame) graph.runTo(frameNo, W, H, 60, {mouse, date}, false);
      $('clock').textContent = `frame ${frameNo}`;
      if (playing) frameNo++;
      state.frames++;
    } else if (graph) {
      graph.draw(W, H, {time: t, frame: state.frames, timeDelta: 1 / 60, frameRate: 60, mouse, date}, false);
      state.frames++;
    }
    if (!(graph && build.shader)) $('clock').textContent = t.toFixed(2) + ' s';
    requestAnimationFrame(frame);
  }
  function pixelAt(ev) {
    const r = canvas.getBoundingClientRect();
    return [(ev.clientX - r.left) * W / r.width, (r.bottom - ev.clientY) * H / r.height];
  }
  // iMouse as on the site: xy the pointer while a button is down, zw the click, negated on release.
  canvas.addEventListener('mousedown', (ev) => {
    const [x, y] = pixelAt(ev);
    mouse = [x, y, x, y]; dragging = true;
  });
  canvas.addEventListener('mousemove', (ev) => {
    if (dragging) [mouse[0], mouse[1]] = pixelAt(ev);
  });
  window.addEventListener('mouseup', () => {
    if (dragging) { mouse[2] = -Math.abs(mouse[2]); mouse[3] = -Math.abs(mouse[3]); }
    dragging = false;
  });
  canvas.addEventListener('click', (ev) => {
    if (!inspector) return;
    const [x, y] = pixelAt(ev);
    const at = [Math.floor(x), Math.floor(y)];
    if (build.inspectPass) {  // a multipass build: that pass's inputs at the frame on screen
      const index = graph.shader.passes.findIndex((q) => q.label === build.inspectPass);
      const [u, channels] = volumeInspectInputs(graph, index, {mouse, date});
      rayPanelShow($('ray-panel'), {...inspector.inspect(W, H, u, at, channels), pass: build.inspectPass});
      return;
    }
    const u = {time: t, frame: state.frames, timeDelta: 1 / 60, frameRate: 60, mouse, date};
    rayPanelShow($('ray-panel'), inspector.inspect(W, H, u, at));
  });
  $('play').addEventListener('click', (ev) => {
    playing = !playing;
    ev.target.textContent = playing ? 'pause' : 'play';
    base = t; start = performance.now();
  });
  $('restart').addEventListener('click', () => {
    t = base = 0; start = performance.now(); state.frames = 0; frameNo = 0;
  });
  window.servePixel = (x, y) => {
    const gl = runner.gl, p = new Uint8Array(4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, p);
    return Array.from(p);
  };
  poll();
  requestAnimationFrame(frame);
})();
