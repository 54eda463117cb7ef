// Trend charts drawn on a canvas: the values in order, the nominal as a
// line and the tolerance band shaded; points outside the band in red.
"use strict";

const TrendChart = {
  // An axis label for `v` on an axis from lo to hi: as many decimals as the
  // span needs, no trailing zeros, no "-0" (-0.0008, not -0.0008000).
  axisLabel(v, lo, hi) {
    const span = Math.abs(hi - lo) || Math.abs(v) || 1;
    const decimals = Math.min(6, Math.max(0, Math.ceil(-Math.log10(span)) + 2));
    const rounded = Number(v.toFixed(decimals));
    return String(Object.is(rounded, -0) ? 0 : rounded);
  },

  draw(canvas, values, band) {
    const ctx = canvas.getContext("2d");
    const w = canvas.width, h = canvas.height, pad = 34;
    ctx.clearRect(0, 0, w, h);
    canvas.dataset.points = String(values.length);
    let lo = Math.min(...values), hi = Math.max(...values);
    if (band) {
      lo = Math.min(lo, band.nominal - 1.5 * band.tolerance);
      hi = Math.max(hi, band.nominal + 1.5 * band.tolerance);
    }
    if (!isFinite(lo) || !isFinite(hi)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const y = (v) => h - pad / 2 - ((v - lo) / (hi - lo)) * (h - pad);
    const x = (i) => pad + (values.length < 2 ? (w - pad) / 2 : (i / (values.length - 1)) * (w - pad - 8));
    if (band) {
      ctx.fillStyle = "rgba(26, 127, 55, 0.12)";
      ctx.fillRect(pad, y(band.nominal + band.tolerance), w - pad, y(band.nominal - band.tolerance) - y(band.nominal + band.tolerance));
      ctx.strokeStyle = "#1a7f37";
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      ctx.moveTo(pad, y(band.nominal));
      ctx.lineTo(w, y(band.nominal));
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.fillStyle = "#6e7781";
    ctx.font = "10px sans-serif";
    canvas.dataset.axis = `${this.axisLabel(lo, lo, hi)} ${this.axisLabel(hi, lo, hi)}`;
    ctx.fillText(this.axisLabel(hi, lo, hi), 2, 10);
    ctx.fillText(this.axisLabel(lo, lo, hi), 2, h - 4);
    ctx.strokeStyle = "#0969da";
    ctx.beginPath();
    values.forEach((v, i) => (i ? ctx.lineTo(x(i), y(v)) : ctx.moveTo(x(i), y(v))));
    ctx.stroke();
    values.forEach((v, i) => {
      const outside = band && Math.abs(v - band.nominal) > band.tolerance;
      ctx.fillStyle = outside ? "#cf222e" : "#0969da";
      ctx.beginPath();
      ctx.arc(x(i), y(v), 2.5, 0, 2 * Math.PI);
      ctx.fill();
    });
  },
};
