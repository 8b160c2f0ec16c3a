// Small time plots on a 2-D canvas: series against time, limit lines, and a cursor.

// Draws `series` ([{label, color, points: [[t, v], ...]}]) and `lines`
// ([{value, color, label}], horizontal dashed limits) over t in [0, tEnd], with a cursor at tNow.
export function drawPlot(canvas, { title, unit, series, lines = [], tEnd, tNow }) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  const left = 44, right = 8, top = 16, bottom = 18;
  ctx.clearRect(0, 0, w, h);
  ctx.font = '11px system-ui, sans-serif';
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const [, v] of s.points) { if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
  for (const l of lines) { lo = Math.min(lo, l.value); hi = Math.max(hi, l.value); }
  if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
  if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
  const pad = (hi - lo) * 0.06; lo -= pad; hi += pad;
  const tMax = tEnd > 0 ? tEnd : 1;
  const x = (t) => left + (w - left - right) * (t / tMax);
  const y = (v) => top + (h - top - bottom) * (1 - (v - lo) / (hi - lo));
  ctx.strokeStyle = '#d1d5db'; ctx.lineWidth = 1;
  ctx.strokeRect(left, top, w - left - right, h - top - bottom);
  ctx.fillStyle = '#374151';
  ctx.fillText(`${title} (${unit})`, left, 11);
  ctx.fillText(hi.toFixed(1), 2, top + 8);
  ctx.fillText(lo.toFixed(1), 2, h - bottom);
  ctx.fillText(`${tMax.toFixed(2)} s`, w - right - 40, h - 4);
  ctx.fillText('0', left, h - 4);
  for (const l of lines) {
    ctx.save();
    ctx.setLineDash([4, 3]); ctx.strokeStyle = l.color; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(left, y(l.value)); ctx.lineTo(w - right, y(l.value)); ctx.stroke();
    ctx.restore();
  }
  let lx = left + ctx.measureText(`${title} (${unit})`).width + 14;
  for (const s of series) {
    ctx.strokeStyle = s.color; ctx.lineWidth = 1.6;
    ctx.beginPath();
    s.points.forEach(([t, v], k) => (k ? ctx.lineTo(x(t), y(v)) : ctx.moveTo(x(t), y(v))));
    ctx.stroke();
    ctx.fillStyle = s.color; ctx.fillText(s.label, lx, 11); lx += ctx.measureText(s.label).width + 10;
  }
  if (Number.isFinite(tNow)) {
    ctx.strokeStyle = '#111827'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x(tNow), top); ctx.lineTo(x(tNow), h - bottom); ctx.stroke();
  }
}

// Clears a plot and writes a line of text in it.
export function blankPlot(canvas, text) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#6b7280'; ctx.font = '12px system-ui, sans-serif';
  ctx.fillText(text, 10, canvas.height / 2);
}
