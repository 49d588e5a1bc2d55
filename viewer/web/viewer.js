// mavex view, part 3 of 3: the page (panel, timeline, drawing, self-check) over the run views
// (run_view.js). It replays run directories (docs/viewer.md). Data: the JSON of #mavex-data, written by
// `mavex view` (viewer/src/replay_page.cpp). World frame, metres, z up. three.js r111 (libjs-three).
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('mavex-data').textContent);
  const started = performance.now();
  const { el, fmt, RunView } = MavexView;

  // ---- the page ------------------------------------------------------------------------------
  const views = document.getElementById('views');
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x15171c);
  renderer.autoClear = false;
  views.insertBefore(renderer.domElement, views.firstChild);
  const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 5000);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;

  const viewer = {
    layers: { occupied: true, free: false, world: false, frontier: true, candidates: true, planned: true, flown: true, frustum: true },
    runs: [],
    time: 0,
    endTime: 0,
    playing: false,
    speed: 10,
  };
  window.mavexViewer = viewer;
  viewer.runs = data.runs.map((run, i) => new RunView(run, i, viewer.layers));
  viewer.endTime = Math.max(...viewer.runs.map((r) => r.timeOf(r.frames - 1)));
  const lead = viewer.runs[0];

  // The first view: from the south-west, above, the bounds in sight.
  const b = lead.bounds;
  const centre = new THREE.Vector3((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2);
  const extent = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
  function resetView() {
    // Farther back when a view is narrow (runs side by side): the bounds stay in sight.
    const aspect = views.clientWidth / viewer.runs.length / Math.max(views.clientHeight, 1);
    const d = extent * Math.max(1, 1.5 / Math.max(aspect, 0.1));
    camera.position.set(centre.x - 0.55 * d, centre.y - 0.85 * d, centre.z + 0.75 * d);
    controls.target.copy(centre);
    controls.update();
    requestRender();
  }
  function topDown() {
    camera.position.set(centre.x, centre.y - 1e-3 * extent, centre.z + 1.25 * extent);
    controls.target.copy(centre);
    controls.update();
    requestRender();
  }

  // Side panel: layers, summaries, the iteration shown.
  document.getElementById('title').textContent = 'mavex view — ' + viewer.runs.map((r) => r.run.name).join(' | ');
  const kLayerNames = { occupied: 'occupied voxels', free: 'free space', world: 'world mesh', frontier: 'frontier blocks',
    candidates: 'candidates', planned: 'goal and planned path', flown: 'path flown', frustum: 'camera frustum' };
  const layersDiv = document.getElementById('layers');
  for (const key in kLayerNames) {
    const label = el('label');
    const box = el('input', { type: 'checkbox', id: 'layer-' + key });
    box.checked = viewer.layers[key];
    box.addEventListener('change', () => { viewer.layers[key] = box.checked; viewer.runs.forEach((r) => r.applyLayers()); requestRender(); });
    label.append(box, ' ' + kLayerNames[key]);
    layersDiv.append(label);
  }
  // The cut: a ceiling hides the rooms below it; the top tenth of the bounds is cut at first.
  const cut = document.getElementById('cut'), cutValue = document.getElementById('cut-value');
  cut.min = b.min[2].toFixed(2);
  cut.max = (b.max[2] + lead.resolution).toFixed(2);
  cut.value = (b.max[2] - 0.1 * (b.max[2] - b.min[2])).toFixed(2);
  function applyCut() {
    const z = parseFloat(cut.value);
    cutValue.textContent = z >= parseFloat(cut.max) ? 'none' : z.toFixed(2) + ' m';
    for (const r of viewer.runs) {
      r.occupiedMaterial.uniforms.zCut.value = z >= parseFloat(cut.max) ? 1e9 : z;
      r.targetValid = false;
    }
    requestRender();
  }
  cut.addEventListener('input', applyCut);
  const summaries = document.getElementById('summaries');
  const kSummaryKeys = ['world', 'goal_selector', 'path_planner', 'map', 'termination', 'sim_time_s', 'explored_fraction', 'time_to_90_s',
    'time_to_95_s', 'coverage_fraction', 'path_length_m', 'planning_iterations', 'collisions', 'min_clearance_m', 'frames'];
  for (const r of viewer.runs) {
    const h = el('h2');
    h.append(el('span', { class: 'swatch', style: 'background:' + r.colour }), r.run.name);
    summaries.append(h);
    const table = el('table');
    const s = r.run.summary || {};
    for (const key of kSummaryKeys) {
      const row = el('tr');
      row.append(el('td', {}, key), el('td', {}, fmt(s[key])));
      table.append(row);
    }
    if (s.planning_ms) {
      const row = el('tr');
      row.append(el('td', {}, 'planning_ms'), el('td', {}, 'median ' + fmt(s.planning_ms.median, 1) + ', p95 ' + fmt(s.planning_ms.p95, 1)));
      table.append(row);
    }
    if (!r.run.summary) table.append(el('tr', {}, 'no summary.json: the run did not end'));
    if (r.run.stats.mesh_note) table.append(el('tr', {}, 'world mesh ' + r.run.stats.mesh_note));
    summaries.append(table);
    const all = el('details');
    all.append(el('summary', {}, 'summary.json'), el('pre', {}, JSON.stringify(s, null, 1)));
    const config = el('details');
    config.append(el('summary', {}, 'config.yaml'), el('pre', {}, r.run.config_yaml));
    summaries.append(all, config);
  }
  const labels = document.getElementById('labels');
  if (viewer.runs.length > 1) for (const r of viewer.runs) labels.append(el('div', { style: 'color:' + r.colour }, r.run.name));

  const iterationDiv = document.getElementById('iteration');
  function showIterationPanel() {
    iterationDiv.textContent = '';
    for (const r of viewer.runs) {
      if (r.iteration < 0) continue;
      const it = r.iterations[r.iteration];
      iterationDiv.append(el('h2', {}, (viewer.runs.length > 1 ? r.run.name + ': ' : '') + 'iteration ' + it.iteration + ' (' + it.status + ')'));
      const cands = it.candidates.map((c, i) => [c, i]).sort((p, q) => q[0][5] - p[0][5]).slice(0, 12);
      const table = el('table', { class: 'candidates' });
      const head = el('tr');
      for (const h of ['x, y, z', 'gain', 'utility', 'cost s', 'plan']) head.append(el('td', {}, h));
      table.append(head);
      for (const [c] of cands) {
        const row = el('tr');
        const chosen = it.goal && Math.hypot(c[0] - it.goal[0], c[1] - it.goal[1], c[2] - it.goal[2]) < 1e-3;
        if (chosen) row.className = 'chosen';
        row.append(el('td', {}, c.slice(0, 3).map((v) => v.toFixed(1)).join(', ')), el('td', {}, fmt(c[4], 2)), el('td', {}, fmt(c[5], 3)),
          el('td', {}, fmt(c[6], 1)), el('td', {}, c[7]));
        table.append(row);
      }
      iterationDiv.append(el('div', {}, it.candidates.length + ' candidates, ' + it.frontier_blocks.length / 4 + ' frontier blocks; best 12:'), table);
    }
  }

  // Curves: explored (solid) and coverage (dashed) of every run against time, with a cursor.
  const curves = document.getElementById('curves');
  const curvesBackground = document.createElement('canvas');  // the axes and curves, drawn once a size
  function drawCurves() {
    const w = curves.clientWidth, h = curves.clientHeight, dpr = window.devicePixelRatio || 1;
    const left = 40, right = 10, top = 6, bottom = 16;
    const x = (t) => left + (w - left - right) * t / Math.max(viewer.endTime, 1e-9);
    if (curves.width !== Math.round(w * dpr) || curves.height !== Math.round(h * dpr)) {
      curves.width = Math.round(w * dpr);
      curves.height = Math.round(h * dpr);
      drawCurveBackground(w, h, dpr, x);
    }
    const g = curves.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(curvesBackground, 0, 0);
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.strokeStyle = '#ffffff'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(x(viewer.time), top); g.lineTo(x(viewer.time), h - bottom); g.stroke();
  }
  function drawCurveBackground(w, h, dpr, x) {
    curvesBackground.width = curves.width;
    curvesBackground.height = curves.height;
    const g = curvesBackground.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const left = 40, right = 10, top = 6, bottom = 16;
    const y = (f) => top + (h - top - bottom) * (1 - f);
    g.strokeStyle = '#394050'; g.fillStyle = '#8d93a1'; g.font = '10px system-ui'; g.lineWidth = 1;
    for (const f of [0, 0.5, 0.9, 0.95, 1]) {
      g.beginPath(); g.moveTo(left, y(f)); g.lineTo(w - right, y(f)); g.stroke();
      if (f === 0 || f === 0.5 || f === 1) g.fillText((100 * f).toFixed(0) + ' %', 4, y(f) + 3);
    }
    g.fillText('0 s', left, h - 3);
    g.fillText(viewer.endTime.toFixed(0) + ' s', w - right - 30, h - 3);
    for (const r of viewer.runs) {
      for (const [column, dash] of [[1, []], [2, [4, 3]]]) {
        g.strokeStyle = r.colour; g.setLineDash(dash); g.lineWidth = 1.5;
        g.beginPath();
        const c = r.curves, n = c.length / 3, step = Math.max(1, Math.floor(n / (2 * w)));
        for (let i = 0; i < n; i += step) (i ? g.lineTo : g.moveTo).call(g, x(c[3 * i]), y(c[3 * i + column]));
        g.stroke();
      }
    }
    g.setLineDash([]);
  }
  curves.addEventListener('click', (e) => {
    const rect = curves.getBoundingClientRect(), left = 40, right = 10;
    seek((e.clientX - rect.left - left) / (rect.width - left - right) * viewer.endTime);
  });

  // ---- time --------------------------------------------------------------------------------
  const slider = document.getElementById('slider');
  slider.max = viewer.endTime.toFixed(1);
  const clock = document.getElementById('clock');
  function seek(t) {
    viewer.time = Math.min(Math.max(t, 0), viewer.endTime);
    let changed = false;
    for (const r of viewer.runs) changed = r.setFrame(r.frameAt(viewer.time)) || changed;
    slider.value = viewer.time;
    const r = lead, c = r.curves, f = r.frame;
    clock.textContent = 't ' + viewer.time.toFixed(1) + ' / ' + viewer.endTime.toFixed(1) + ' s · frame ' + f + ' · iteration ' +
      (r.iteration >= 0 ? r.iterations[r.iteration].iteration : '—') + ' · explored ' + (100 * c[3 * f + 1]).toFixed(1) + ' %';
    const shown = viewer.runs.map((r) => r.iteration).join(',');
    if (shown !== viewer.panelShows) {
      viewer.panelShows = shown;
      showIterationPanel();
    }
    drawCurves();
    requestRender();
    return changed;
  }
  viewer.seek = seek;
  viewer.seekFrame = (frame) => seek(lead.timeOf(frame));
  // To the time of the selection `step` iterations after (before, if negative) the one shown.
  viewer.stepIteration = (step) => {
    const target = Math.min(Math.max(lead.iteration + step, 0), lead.iterations.length - 1);
    if (target >= 0) seek(lead.timeOf(lead.iterations[target].frame));
    return lead.iteration;
  };
  slider.addEventListener('input', () => { pause(); seek(parseFloat(slider.value)); });
  document.getElementById('prev').addEventListener('click', () => { pause(); viewer.stepIteration(-1); });
  document.getElementById('next').addEventListener('click', () => { pause(); viewer.stepIteration(1); });
  document.getElementById('top').addEventListener('click', topDown);
  document.getElementById('reset').addEventListener('click', resetView);
  const speed = document.getElementById('speed');
  speed.addEventListener('change', () => { viewer.speed = parseFloat(speed.value); });
  const play = document.getElementById('play');
  let lastTick = 0;
  function pause() { viewer.playing = false; play.innerHTML = '&#9654;'; }
  function tick(now) {
    if (!viewer.playing) return;
    const dt = lastTick ? Math.min(0.25, (now - lastTick) / 1000) : 0;
    lastTick = now;
    seek(viewer.time + dt * viewer.speed);
    if (viewer.time >= viewer.endTime) { pause(); return; }
    requestAnimationFrame(tick);
  }
  play.addEventListener('click', () => {
    if (viewer.playing) { pause(); return; }
    if (viewer.time >= viewer.endTime) seek(0);
    viewer.playing = true; play.innerHTML = '&#10074;&#10074;'; lastTick = 0;
    requestAnimationFrame(tick);
  });
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
    if (e.key === ' ') { e.preventDefault(); play.click(); }
    if (e.key === 'ArrowLeft') { e.preventDefault(); pause(); viewer.stepIteration(-1); }
    if (e.key === 'ArrowRight') { e.preventDefault(); pause(); viewer.stepIteration(1); }
  });

  // ---- drawing: one viewport per run, one camera ----------------------------------------------
  // The occupied voxels are most of the cost of a frame (SwiftShader: 50 ms for 68,000 points),
  // and during playback they only grow: each run keeps them in a render target that a frame adds
  // the new ones to, redrawn whole only when the camera, the size or a voxel's removal demands
  // it. The target is copied to the screen and the rest drawn over it (paths, candidates and the
  // vehicle in front of the voxels: an x-ray view of the plan).
  let renderQueued = false;
  const copyCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  const copyScene = new THREE.Scene();
  const copyQuad = new THREE.Mesh(new THREE.PlaneBufferGeometry(2, 2), new THREE.MeshBasicMaterial({ depthTest: false, depthWrite: false }));
  copyScene.add(copyQuad);
  let lastCamera = '';
  function render() {
    renderQueued = false;
    const w = views.clientWidth, h = views.clientHeight;
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) renderer.setSize(w, h, false);
    const n = viewer.runs.length, part = Math.floor(w / n);
    camera.aspect = part / Math.max(h, 1);
    camera.updateProjectionMatrix();
    camera.updateMatrixWorld();
    const ratio = renderer.getPixelRatio();
    const key = camera.matrixWorld.elements.join(',') + '|' + camera.aspect + '|' + part + 'x' + h;
    const moved = key !== lastCamera;
    lastCamera = key;
    // A point sprite's size: pixels per metre at unit depth.
    const pixelsPerMetre = h * ratio / (2 * Math.tan(camera.fov * Math.PI / 360));
    viewer.runs.forEach((r, i) => {
      const tw = Math.max(1, Math.round(part * ratio)), th = Math.max(1, Math.round(h * ratio));
      if (!r.target || r.target.width !== tw || r.target.height !== th) {
        if (r.target) r.target.dispose();
        r.target = new THREE.WebGLRenderTarget(tw, th, { minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: true });
        r.targetValid = false;
      }
      const now = performance.now();
      if (r.stale && (!viewer.playing || !(now - (r.redrawnAt || 0) < 1000))) r.targetValid = false;
      if (moved) r.targetValid = false;
      r.occupiedMaterial.uniforms.pixelsPerMetre.value = pixelsPerMetre;
      const geometry = r.occupiedMesh.geometry, shown = r.occupied.shown;
      renderer.setRenderTarget(r.target);
      if (!r.targetValid) {
        renderer.setClearColor(0x15171c, 1);
        renderer.clear();
        r.drawn = 0;
        r.stale = false;
        r.redrawnAt = now;
      }
      if (shown > r.drawn && r.occupiedMesh.visible) {
        geometry.setDrawRange(r.drawn, shown - r.drawn);
        renderer.render(r.occupiedScene, camera);
      }
      r.drawn = shown;
      r.targetValid = true;
      renderer.setRenderTarget(null);
      renderer.setViewport(i * part, 0, part, h);
      renderer.setScissor(i * part, 0, part, h);
      renderer.setScissorTest(true);
      if (copyQuad.material.map !== r.target.texture) {
        copyQuad.material.map = r.target.texture;
        copyQuad.material.needsUpdate = true;
      }
      renderer.clear();
      renderer.render(copyScene, copyCamera);
      renderer.clearDepth();
      renderer.render(r.scene, camera);
      renderer.setScissorTest(false);
    });
  }
  function requestRender() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(render);
  }
  viewer.render = render;
  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', () => { drawCurves(); requestRender(); });

  applyCut();
  resetView();
  seek(0);
  render();
  viewer.loadMs = performance.now();              // since the navigation began: parsing included
  viewer.setupMs = performance.now() - started;  // this script's part
  viewer.ready = true;

  // ---- self-check (docs/viewer.md): `#selftest` in the URL -------------------------------------
  // Scripted moves of the clock, what the page then shows, and the cost of a played frame,
  // written into #mavex-selftest for a headless browser's --dump-dom.
  function state() {
    return viewer.runs.map((r) => ({ frame: r.frame, time: r.timeOf(r.frame), occupied: r.occupied.shown, free: r.free.shown,
      iteration: r.iteration >= 0 ? r.iterations[r.iteration].iteration : null, candidates: r.candidatesShown || 0 }));
  }
  function selfTest() {
    const out = { ready: true, loadMs: viewer.loadMs, setupMs: viewer.setupMs, frames: viewer.runs.map((r) => r.frames),
      iterations: viewer.runs.map((r) => r.iterations.length), endTime: viewer.endTime };
    viewer.seekFrame(lead.frames - 1);
    render();
    out.last = state();
    if (lead.iterations.length) {
      const k = Math.floor(lead.iterations.length / 2);
      viewer.seekFrame(lead.iterations[k].frame);
      out.stepped = { index: k, state: state() };
      viewer.stepIteration(1);
      out.next = state();
    }
    viewer.seek(viewer.endTime / 2);
    out.middle = state();
    // Playback from the start at the default speed, 30 frames a second: a seek and a drawn frame each.
    const gl = renderer.getContext(), costs = [], pixel = new Uint8Array(4);
    viewer.seek(0);
    render();
    viewer.playing = true;
    for (let i = 0; i < 150; ++i) {
      const start = performance.now();
      viewer.seek(viewer.time + viewer.speed / 30);
      render();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);  // waits for the frame
      costs.push(performance.now() - start);
    }
    viewer.playing = false;
    costs.sort((p, q) => p - q);
    const mean = costs.reduce((a, c) => a + c, 0) / costs.length;
    out.playedFrameMs = { median: costs[costs.length >> 1], p95: costs[Math.floor(costs.length * 0.95)], mean: mean, fps: 1000 / mean };
    viewer.seekFrame(lead.frames - 1);
    render();
    const pixels = new Uint8Array(4 * gl.drawingBufferWidth * gl.drawingBufferHeight);
    gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let lit = 0;
    for (let i = 0; i < pixels.length; i += 4) lit += Math.abs(pixels[i] - 0x15) + Math.abs(pixels[i + 1] - 0x17) + Math.abs(pixels[i + 2] - 0x1c) > 30;
    out.litPixels = lit;
    out.pixels = pixels.length / 4;
    const pre = document.getElementById('mavex-selftest');
    pre.textContent = JSON.stringify(out);
    pre.hidden = false;
  }
  if (location.hash === '#selftest') selfTest();
  const frameHash = /^#t=([0-9.]+)$/.exec(location.hash);  // #t=SECONDS: open at that time
  if (frameHash) seek(parseFloat(frameHash[1]));
})();
