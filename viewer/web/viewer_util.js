// mavex view, part 1 of 3: helpers shared by the run views (run_view.js) and the page (viewer.js).
// Everything is put on the one global `MavexView`; the page's data is #mavex-data's JSON.
window.MavexView = (function () {
  'use strict';
  function decode(base64, Type) {
    const bin = atob(base64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer, 0, bytes.byteLength / Type.BYTES_PER_ELEMENT);
  }
  // Colour map of [0, 1]: dark blue, blue, cyan, green, yellow, red (linear between stops).
  const kStops = [[0.10, 0.15, 0.55], [0.15, 0.45, 0.95], [0.10, 0.85, 0.90], [0.30, 0.85, 0.25], [0.98, 0.85, 0.15], [0.90, 0.20, 0.12]];
  function colormap(x) {
    x = Math.min(1, Math.max(0, isFinite(x) ? x : 0)) * (kStops.length - 1);
    const i = Math.min(kStops.length - 2, Math.floor(x)), f = x - i;
    return kStops[i].map((c, k) => c + f * (kStops[i + 1][k] - c));
  }
  const kGlslColormap = `
    vec3 colormap(float x) {
      vec3 s0 = vec3(0.10, 0.15, 0.55), s1 = vec3(0.15, 0.45, 0.95), s2 = vec3(0.10, 0.85, 0.90);
      vec3 s3 = vec3(0.30, 0.85, 0.25), s4 = vec3(0.98, 0.85, 0.15), s5 = vec3(0.90, 0.20, 0.12);
      x = clamp(x, 0.0, 1.0) * 5.0;
      if (x < 1.0) return mix(s0, s1, x);
      if (x < 2.0) return mix(s1, s2, x - 1.0);
      if (x < 3.0) return mix(s2, s3, x - 2.0);
      if (x < 4.0) return mix(s3, s4, x - 3.0);
      return mix(s4, s5, x - 4.0);
    }`;
  function upperBound(array, value, stride, offset) {  // first index i with array[i*stride+offset] > value
    let lo = 0, hi = array.length / stride;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (array[mid * stride + offset] <= value) lo = mid + 1; else hi = mid;
    }
    return lo;
  }
  function el(tag, attributes, text) {
    const e = document.createElement(tag);
    for (const k in attributes || {}) e.setAttribute(k, attributes[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(v, digits) {
    if (v === null || v === undefined) return '—';
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toFixed(digits === undefined ? 3 : digits);
    return String(v);
  }
  const kRunColours = ['#5aa9ff', '#ffa64d', '#7ddc6f', '#e86fd8'];

  return { decode, colormap, kGlslColormap, upperBound, el, fmt, kRunColours };
})();
