// The ray inspector on the live figures of the book and the gallery (docs/inspect.md): a click
// (not a drag) on a figure that marches with the library's marchers draws the clicked pixel's
// march in a panel under the figure, as `raymarch serve` does (ray_panel.js, ray_inspector.js),
// for the frame on screen: its time, its iMouse and the knobs set.
//
// The inspector's program is the code on screen (the chapter's export, or the code panel's last
// edit that compiled) with the inspector's hooks put back: the export drops them, and the page
// has no preprocessor to make them again, but the export with RAY_INSPECT defined is the export
// with lines added (harness.web.inspect_page.inspect_patch). figure-data names, per figure, a
// script (`inspect`) that the first click loads; it calls stInspectLoaded(name, {patch}), each
// hunk {after: code lines, insert: text} to go after the one place where they occur in a row.
// A script, not a fetch, so that a page opened as a file works too. It compiles once per code
// and knob setting; an edit that changed the lines a hunk goes after says so, and where.
//
// For tests: the panel is NAME--rays; window.stInspectState[NAME] is 'loading', 'compiling',
// 'shown' or the error.
/* global stFigures, RayInspector, VolumeInspector, volumeInspectInputs, rayPanelShow */
/* exported stInspectLoaded */
'use strict';

const stInspectWaiting = {};
function stInspectLoaded(name, data) {
  if (stInspectWaiting[name]) stInspectWaiting[name](data);
}

(() => {
  if (!stFigures || !stFigures.runner.floatTarget) return;  // no WebGL2, or no float targets
  const data = JSON.parse(document.getElementById('figure-data').textContent);
  const footer = data.inspectFooter;
  const state = window.stInspectState = {};
  const sources = {};  // name -> Promise of {patch}
  const programs = {};  // name -> {key: knob lines and code, inspector}
  for (const s of stFigures.figures) {
    if (!s.e.inspect) continue;
    const canvas = document.getElementById(`${s.e.name}--canvas`);
    canvas.classList.add('inspectable');
  }
  function load(s) {
    if (!sources[s.e.name]) {
      sources[s.e.name] = new Promise((resolve, reject) => {
        stInspectWaiting[s.e.name] = resolve;
        const script = document.createElement('script');
        script.src = s.e.inspect;
        script.onerror = () => reject(new Error(`${s.e.inspect} did not load`));
        document.head.appendChild(script);
      });
    }
    return sources[s.e.name];
  }
  function panelOf(s) {
    let panel = document.getElementById(`${s.e.name}--rays`);
    if (!panel) {
      panel = document.createElement('div');
      panel.id = `${s.e.name}--rays`;
      panel.className = 'ray-panel';
      panel.hidden = true;
      s.el.querySelector('.pair').after(panel);
    }
    return panel;
  }
  // The code with each hunk inserted after its context (a hunk without one goes first): code
  // lines compared without their comments and indentation, blank ones skipped, as
  // harness.web.inspect_page.code_line compares them.
  function instrument(code, patch) {
    const lines = code.split('\n'), inserts = new Map();
    const codeLines = [];  // [index in lines, the line as compared]
    lines.forEach((line, i) => {
      const c = line.split('//')[0].trim();
      if (c) codeLines.push([i, c]);
    });
    for (const h of patch) {
      const n = h.after.length, found = n ? [] : [0];
      for (let i = 0; n && i <= codeLines.length - n && found.length < 2; i++) {
        if (h.after.every((c, k) => codeLines[i + k][1] === c)) found.push(codeLines[i + n - 1][0] + 1);
      }
      if (found.length !== 1) {
        const last = JSON.stringify(h.after[n - 1]);
        throw new Error(`it cannot follow this edit of the march code: the line ${last} ` +
          `${found.length ? 'occurs more than once' : 'is gone or changed'} (Reset the code to inspect)`);
      }
      inserts.set(found[0], [...(inserts.get(found[0]) || []), h.insert]);
    }
    const out = [];
    for (let i = 0; i <= lines.length; i++) {
      out.push(...(inserts.get(i) || []));
      if (i < lines.length) out.push(lines[i]);
    }
    return out.join('\n');
  }
  const nextTask = () => new Promise((r) => setTimeout(r, 0));
  async function inspect(s, pixel) {
    const name = s.e.name, panel = panelOf(s);
    try {
      state[name] = 'loading';
      const source = await load(s);
      // a multipass figure: the pass that marches (source.pass), after its Common, with its channels
      const index = source.pass ? s.graph.shader.passes.findIndex((q) => q.label === source.pass) : -1;
      if (source.pass && index < 0) throw new Error(`the figure has no ${source.pass}`);
      const knobs = (s.e.shader ? s.e.header : '') + stFigures.knobLines(s);
      const common = index >= 0 && s.graph.shader.common !== null ? s.graph.shader.common + '\n' : '';
      const code = index >= 0 ? (s.shown ? s.shown[index] : s.graph.shader.passes[index].code)
        : stFigures.codeShown(s);
      const key = knobs + code;
      let p = programs[name];
      if (!p || p.key !== key) {
        state[name] = 'compiling';
        panel.hidden = false;
        panel.textContent = 'compiling the inspector...';
        await nextTask();  // let the page show that before the compile blocks it
        // A volume march (chapter 07's clouds) has its own strip, which its script carries.
        const Inspector = source.kind === 'volume' ? VolumeInspector : RayInspector;
        const inspector = new Inspector(stFigures.runner, source.footer || footer);
        const r = inspector.compile(knobs + common + instrument(code, source.patch));
        if (r.error) throw new Error(r.error);
        if (p) stFigures.runner.gl.deleteProgram(p.inspector.program);
        p = programs[name] = {key, inspector};
      }
      const at = [Math.floor(pixel[0]), Math.floor(pixel[1])];
      if (index < 0) {
        rayPanelShow(panel, p.inspector.inspect(s.e.width, s.e.height, stFigures.uniforms(s), at));
      } else {
        const [u, channels] = volumeInspectInputs(s.graph, index, stFigures.uniforms(s));
        rayPanelShow(panel, {...p.inspector.inspect(s.e.width, s.e.height, u, at, channels), pass: source.pass});
      }
      state[name] = 'shown';
    } catch (ex) {
      state[name] = String(ex.message || ex);
      panel.hidden = false;
      panel.textContent = `the ray inspector: ${state[name]}`;
    }
  }
  stFigures.onCanvasClick((s, pixel) => { if (s.e.inspect && s.ready) inspect(s, pixel); });
})();
