// The ray inspector's panel (docs/inspect.md): click a pixel of a live figure's canvas and a
// panel draws that ray's march as the thesis's Figure 2 draws sphere tracing: every sample on the
// ray with its circle of radius |d|, the step to the next one, and the test that ended the march;
// below it, |d| and the hit threshold at every evaluation (a log scale). Needs RayInspector
// (ray_inspector.js). Plain SVG, no library.
/* global RayInspector, volumePanelSvg, volumePanelCaption */
'use strict';

const RAY_PANEL_COLOURS = {
  continue: '#ee8520', hit: '#26993f', rejected: '#d62728', inside: '#1f77b4', outside: '#7f7f7f',
};
const RAY_PANEL_ENDS = {hit: 'hit (d < threshold)', distance_cap: 'distance cap', step_cap: 'step cap'};

function rayPanelEscape(text) {
  return String(text).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
}

// The SVG markup of one march (the object RayInspector.inspect returns).
function rayPanelSvg(r, width = 640) {
  if (r.error) return `<p class="ray-panel-error">${rayPanelEscape(r.error)}</p>`;
  const samples = r.steps.concat(r.bisection || []);
  const reach = Math.max(r.t, ...r.steps.map((s) => s.t + Math.abs(s.d)));
  const pad = 12;
  const rayH = 150;
  const barH = 110;
  const sx = (t) => pad + (width - 2 * pad) * (t / (reach * 1.04));
  const scale = (width - 2 * pad) / (reach * 1.04); // circles: the same units both ways
  const mid = rayH / 2;
  const height = rayH + barH + 40;
  // a viewBox, so that a narrower panel (a phone) scales the plot instead of cutting it off
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" class="ray-panel-plot" width="${width}" ` +
                 `height="${height}" viewBox="0 0 ${width} ${height}" font-size="11" font-family="system-ui, sans-serif">`];
  parts.push('<defs><clipPath id="ray-panel-clip"><rect x="0" y="0" width="' + width + '" height="' +
             rayH + '"/></clipPath><marker id="ray-panel-arrow" viewBox="0 0 6 6" refX="6" refY="3" ' +
             'markerWidth="6" markerHeight="6" orient="auto"><path d="M0 0L6 3L0 6z" fill="#555"/></marker></defs>');
  parts.push('<g clip-path="url(#ray-panel-clip)">');
  parts.push(`<line x1="${pad}" y1="${mid}" x2="${width - pad}" y2="${mid}" stroke="#333"/>`);
  r.steps.forEach((s, k) => {
    const c = RAY_PANEL_COLOURS[s.test];
    const radius = Math.min(Math.abs(s.d) * scale, 4 * rayH);
    parts.push(`<circle cx="${sx(s.t)}" cy="${mid}" r="${radius}" fill="none" stroke="${c}" stroke-opacity="0.7"/>`);
    parts.push(`<circle class="ray-sample" data-k="${k}" data-t="${s.t}" data-d="${s.d}" data-test="${s.test}" ` +
               `cx="${sx(s.t)}" cy="${mid}" r="2.5" fill="${c}"><title>k ${k}: t ${s.t}, d ${s.d} (${s.test})</title></circle>`);
  });
  // The step taken: a hop above the ray from each sample to the next.
  r.steps.slice(1).forEach((s, k) => {
    const x0 = sx(r.steps[k].t);
    const x1 = sx(s.t);
    const lift = Math.min(Math.abs(x1 - x0) * 0.35, mid - 8);
    parts.push(`<path d="M${x0} ${mid}Q${(x0 + x1) / 2} ${mid - 2 * lift} ${x1} ${mid}" fill="none" ` +
               'stroke="#555" stroke-width="0.8" marker-end="url(#ray-panel-arrow)"/>');
  });
  parts.push('</g>');
  const endX = sx(r.t);
  const endColour = r.end === 'hit' ? RAY_PANEL_COLOURS.hit : RAY_PANEL_COLOURS.rejected;
  parts.push(`<line x1="${endX}" y1="4" x2="${endX}" y2="${rayH - 4}" stroke="${endColour}" stroke-dasharray="4 3"/>`);
  parts.push(`<text x="${Math.min(endX + 4, width - 110)}" y="14">${RAY_PANEL_ENDS[r.end]}</text>`);
  // |d| per evaluation, log scale, with the threshold as a line.
  const top = rayH + 10;
  const values = samples.map((s) => Math.max(Math.abs(s.d), 1e-9)).concat(samples.map((s) => s.threshold));
  const lo = Math.log10(Math.min(...values));
  const hi = Math.log10(Math.max(...values));
  const sy = (v) => top + barH - barH * ((Math.log10(Math.max(v, 1e-9)) - lo) / Math.max(hi - lo, 1e-6));
  const bw = (width - 2 * pad) / Math.max(samples.length, 1);
  samples.forEach((s, k) => {
    const y = Math.min(sy(Math.abs(s.d)), top + barH - 2); // at least 2 px: a hit's d may be ~0
    parts.push(`<rect x="${pad + k * bw}" y="${y}" width="${Math.max(bw * 0.8, 0.5)}" height="${top + barH - y}" ` +
               `fill="${RAY_PANEL_COLOURS[s.test]}"/>`);
  });
  const path = samples.map((s, k) => `${k ? 'L' : 'M'}${pad + k * bw} ${sy(s.threshold)}h${bw}`).join('');
  parts.push(`<path d="${path}" fill="none" stroke="#222"/>`);
  parts.push(`<text x="${pad}" y="${top + barH + 24}">|d| per evaluation (log), the line: the hit threshold</text>`);
  parts.push('</svg>');
  return parts.join('');
}

// The caption above the plot.
function rayPanelCaption(r) {
  if (r.error) return '';
  return `pixel (${r.pixel[0]}, ${r.pixel[1]}): ${r.marcher} marcher, ${r.steps.length} steps, ` +
         `${r.evaluations} evaluations, ${RAY_PANEL_ENDS[r.end]} at t = ${r.t.toPrecision(6)}`;
}

// Draw march `r` into `panel` (its JSON stays in panel.dataset.march) and show it.
function rayPanelShow(panel, r) {
  panel.dataset.march = JSON.stringify(r);
  const volume = r.kind === 'volume' && !r.error; // a volume march (volume_panel.js)
  const caption = volume ? volumePanelCaption(r) : rayPanelCaption(r);
  const svg = volume ? volumePanelSvg(r) : rayPanelSvg(r);
  panel.innerHTML = `<div class="ray-panel-caption">${rayPanelEscape(caption)}</div>` + svg;
  panel.hidden = false;
}

// Clicks on `canvas` (a figure drawn at w x h) inspect the pixel under the pointer into `panel`;
// footer: the strip's main() (the page's data).
// getUniforms() gives the runner's uniforms of the frame on screen. Returns the RayInspector, or
// {error} when the inspected code does not compile.
function attachRayPanel(runner, canvas, panel, code, footer, size, getUniforms) {
  const inspector = new RayInspector(runner, footer);
  const compiled = inspector.compile(code);
  if (compiled.error) return compiled;
  canvas.addEventListener('click', (event) => {
    const box = canvas.getBoundingClientRect();
    const x = Math.floor((event.clientX - box.left) * size[0] / box.width);
    const y = size[1] - 1 - Math.floor((event.clientY - box.top) * size[1] / box.height); // fragCoord: row 0 at the bottom
    rayPanelShow(panel, inspector.inspect(size[0], size[1], getUniforms(), [x, y]));
  });
  return inspector;
}
