// Colour maps and the legend: a value range mapped onto a perceptual ramp, NaN grey.

const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142], [31, 158, 137],
  [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
export const NO_VALUE = [0.55, 0.55, 0.55];

export function ramp(t, out, offset) {
  const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  for (let k = 0; k < 3; ++k) out[offset + k] = (VIRIDIS[i][k] * (1 - f) + VIRIDIS[i + 1][k] * f) / 255;
}

/// A robust range: the 2nd and 98th percentiles of the finite values (a few outliers must not
/// wash the colours out), or fixed bounds when the attribute has natural ones.
export function valueRange(name, arrays) {
  if (name === 'slope_deg') return [0, 40];
  const sample = [];
  for (const a of arrays) {
    const stride = Math.max(1, Math.floor(a.length / 20000));
    for (let i = 0; i < a.length; i += stride) if (Number.isFinite(a[i])) sample.push(a[i]);
  }
  if (!sample.length) return [0, 1];
  sample.sort((x, y) => x - y);
  const lo = sample[Math.floor(0.02 * (sample.length - 1))], hi = sample[Math.ceil(0.98 * (sample.length - 1))];
  return hi > lo ? [lo, hi] : [lo, lo + 1];
}

export const LABELS = {
  slope_deg: 'slope (degrees, from the mesh)',
  cost_per_m: 'planning cost per metre (Eq. 1, mean of the moves in)',
  height_m: 'height (m)',
};

export function drawLegend(canvas, name, range, hasNoValue) {
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  const w = canvas.width - (hasNoValue ? 70 : 10), c = [0, 0, 0];
  for (let x = 0; x < w; ++x) {
    ramp(x / (w - 1), c, 0);
    g.fillStyle = `rgb(${c.map((v) => Math.round(v * 255)).join(',')})`;
    g.fillRect(5 + x, 4, 1, 14);
  }
  g.fillStyle = '#222';
  g.font = '11px system-ui, sans-serif';
  g.textAlign = 'left';
  g.fillText(fmt(range[0]), 5, 32);
  g.textAlign = 'right';
  g.fillText(fmt(range[1]), 5 + w, 32);
  g.textAlign = 'center';
  g.fillText(LABELS[name] ? '' : name, 5 + w / 2, 32);
  if (hasNoValue) {
    g.fillStyle = `rgb(${NO_VALUE.map((v) => Math.round(v * 255)).join(',')})`;
    g.fillRect(w + 15, 4, 14, 14);
    g.fillStyle = '#222';
    g.textAlign = 'left';
    g.fillText(name === 'cost_per_m' ? 'no way in' : 'no value', w + 15, 32);
  }
}

function fmt(v) { return Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(2); }
