// The ray panel for a volume march (docs/inspect.md), as harness/inspect/volume_plot.py draws it:
// along t, the extinction sigma_t each sample read (a bar as wide as its step: view steps, and
// the two-level march's coarse samples fainter behind them) and the transmittance after each
// view step with the march's cutoff; under it the samples as ticks, a row per kind, the part the
// view steps covered, and where and why the march ended. Plain SVG, no library.
/* exported volumePanelSvg, volumePanelCaption */
'use strict';

const VOLUME_PANEL_COLOURS = {step: '#1f77b4', coarse: '#ee8520', empty: '#9a9a9a'};
const VOLUME_PANEL_ENDS = {
  miss: 'miss (never enters the layer)', empty: 'empty (the coarse pass found no density)',
  opaque: 'opaque (transmittance below the cutoff)', exit: 'exit (left the layer)',
  distance_cap: 'distance cap', coarse_cut: 'coarse cut (opaque further on)', step_cap: 'step cap',
  segment_end: 'segment end (the march goes on next frame)',
};

function volumePanelSvg(r, width = 640) {
  const pad = 12;
  const plotH = 150;
  const rowH = 16;
  const top = 8;
  const rows = ['step', 'coarse', 'empty'];
  const ticksTop = top + plotH + 14;
  const height = ticksTop + rows.length * rowH + 40;
  const ts = r.steps.flatMap((s) => [s.t - 0.5 * s.dt, s.t + 0.5 * s.dt]);
  const lo = r.end === 'miss' ? 0 : Math.min(r.slab[0], ...ts);
  const hi = Math.max(r.end === 'miss' ? r.settings.max_distance : r.slab[1], r.t, ...ts);
  const left = pad + 40;
  const sx = (t) => left + (width - left - pad) * ((t - lo) / Math.max(hi - lo, 1e-6));
  const sigmaMax = Math.max(1e-6, ...r.steps.map((s) => s.sigma_t));
  const sy = (v) => top + plotH - plotH * (v / sigmaMax);
  const ty = (v) => top + plotH - plotH * v; // transmittance, 0..1
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" class="ray-panel-plot volume-panel-plot" ` +
                 `width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-size="11" ` +
                 'font-family="system-ui, sans-serif">'];
  parts.push(`<rect x="${left}" y="${top}" width="${width - left - pad}" height="${plotH}" fill="none" stroke="#bbb"/>`);
  if (r.end !== 'miss') {
    parts.push(`<rect x="${sx(r.part[0])}" y="${ticksTop - 8}" width="${Math.max(sx(r.part[1]) - sx(r.part[0]), 1)}" ` +
               'height="4" fill="#bcd4ea"><title>the part the view steps cover</title></rect>');
  }
  for (const kind of ['coarse', 'step']) {
    r.steps.filter((s) => s.kind === kind).forEach((s) => {
      const x0 = sx(s.t - 0.5 * s.dt);
      const w = Math.max(sx(s.t + 0.5 * s.dt) - x0, 0.5);
      parts.push(`<rect class="volume-${kind}" x="${x0}" y="${sy(s.sigma_t)}" width="${w}" ` +
                 `height="${top + plotH - sy(s.sigma_t)}" fill="${VOLUME_PANEL_COLOURS[kind]}" ` +
                 `fill-opacity="${kind === 'step' ? 0.85 : 0.35}"><title>${kind} ${s.i}: t ${s.t}, dt ${s.dt}, ` +
                 `sigma_t ${s.sigma_t}, T ${s.transmittance}</title></rect>`);
    });
  }
  const views = r.steps.filter((s) => s.kind === 'step');
  if (views.length) {
    // from 1 where the march starts, or (a later segment) from its first step's value
    const start = views[0].i === 0 ? 1 : views[0].transmittance;
    let path = `M${sx(views[0].t - 0.5 * views[0].dt)} ${ty(start)}`;
    for (const s of views) path += `H${sx(s.t)}V${ty(s.transmittance)}`;
    parts.push(`<path d="${path}H${sx(r.t)}" fill="none" stroke="#26993f" stroke-width="1.5"/>`);
  }
  parts.push(`<line x1="${left}" y1="${ty(r.settings.cutoff)}" x2="${width - pad}" y2="${ty(r.settings.cutoff)}" ` +
             'stroke="#d62728" stroke-dasharray="2 2"/>');
  const dense = r.steps.some((s) => s.sigma_t > 0);
  parts.push(`<text x="${pad}" y="${top + 10}">${dense ? sigmaMax.toPrecision(3) : '0'}</text>`);
  if (!dense) parts.push(`<text x="${left + 8}" y="${top + plotH / 2}">no density sampled</text>`);
  parts.push(`<text x="${pad}" y="${top + plotH}">0</text>`);
  rows.forEach((kind, k) => {
    const y = ticksTop + k * rowH;
    const group = r.steps.filter((s) => s.kind === kind);
    parts.push(`<text x="${pad}" y="${y + 11}" fill="${VOLUME_PANEL_COLOURS[kind]}">${kind}</text>`);
    group.forEach((s) => parts.push(`<line x1="${sx(s.t)}" y1="${y + 2}" x2="${sx(s.t)}" y2="${y + rowH - 2}" ` +
                                    `stroke="${VOLUME_PANEL_COLOURS[kind]}"/>`));
  });
  const endX = sx(r.t);
  parts.push(`<line x1="${endX}" y1="${top}" x2="${endX}" y2="${ticksTop + rows.length * rowH}" stroke="#d62728" ` +
             'stroke-dasharray="4 3"/>');
  parts.push(`<text x="${Math.min(endX + 4, width - 200)}" y="${top + 22}">${VOLUME_PANEL_ENDS[r.end] || r.end}</text>`);
  const axisY = ticksTop + rows.length * rowH + 12;
  parts.push(`<text x="${left}" y="${axisY}" text-anchor="start">${lo.toFixed(2)}</text>`);
  parts.push(`<text x="${width - pad}" y="${axisY}" text-anchor="end">${hi.toFixed(2)}</text>`);
  parts.push(`<text x="${left}" y="${height - 6}">t (km): bars sigma_t (1/km), the green line the transmittance ` +
             '(0 to 1), dotted the cutoff</text>');
  parts.push('</svg>');
  return parts.join('');
}

function volumePanelCaption(r) {
  const views = r.steps.filter((s) => s.kind === 'step').length;
  return `pixel (${r.pixel[0]}, ${r.pixel[1]}): volume march, ${views} view steps, ${r.coarse_samples} coarse, ` +
         `${r.light_taps} light taps; ${VOLUME_PANEL_ENDS[r.end] || r.end} at t = ${r.t.toPrecision(5)} km, ` +
         `transmittance ${r.transmittance.toPrecision(3)}`;
}
