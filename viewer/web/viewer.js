// mavex view: replays run directories (docs/viewer.md). Data: the JSON of #mavex-data, written by
// `mavex view` (viewer/src/replay_page.cpp). World frame, metres, z up. three.js r111 (libjs-three).
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('mavex-data').textContent);
  const started = performance.now();

  // ---- helpers -------------------------------------------------------------------------------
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

  // ---- one run: its scene and its state at a frame ---------------------------------------------
  class RunView {
    constructor(run, index) {
      this.run = run;
      this.index = index;
      this.colour = kRunColours[index % kRunColours.length];
      this.trajectory = decode(run.trajectory, Float32Array);  // t x y z yaw per frame
      this.frames = this.trajectory.length / 5;
      this.curves = decode(run.curves, Float32Array);          // t explored coverage per frame
      this.iterations = run.iterations;
      const meta = run.meta, grid = run.grid;
      this.resolution = grid.resolution_m;
      this.origin = grid.first_voxel.map((v) => v * this.resolution);
      this.bounds = meta.bounds_m;
      this.scene = new THREE.Scene();
      this.frame = -1;
      this.iteration = -1;

      this.occupied = this.makeLayer(run.occupied);
      this.free = this.makeLayer(run.free);
      this.buildOccupied();
      this.buildFree();
      this.buildPath();
      this.buildVehicle(meta.sensor);
      this.buildWorld(run.world_mesh);
      const b = this.bounds;
      const box = new THREE.Box3(new THREE.Vector3(...b.min), new THREE.Vector3(...b.max));
      this.boundsHelper = new THREE.Box3Helper(box, new THREE.Color(0x4a5262));
      this.scene.add(this.boundsHelper);
      this.plan = new THREE.Group();  // candidates, goal, planned path, frontier blocks of the iteration shown
      this.scene.add(this.plan);
      // Kept for the whole run: a disposed material frees its shader program, and compiling one
      // again (SwiftShader: 50-90 ms) at every iteration made playback stutter.
      this.planMaterials = {
        candidates: new THREE.PointsMaterial({ size: 7, sizeAttenuation: false, vertexColors: THREE.VertexColors }),
        yaws: new THREE.LineBasicMaterial({ color: 0xc8ccd6 }),
        goal: new THREE.MeshBasicMaterial({ color: 0xff4fd8 }),
        planned: new THREE.LineBasicMaterial({ color: 0xff4fd8 }),
        frontier: new THREE.LineBasicMaterial({ color: 0xffd23f, transparent: true, opacity: 0.55 }),
      };
      this.goalGeometry = new THREE.TorusBufferGeometry(0.25, 0.04, 6, 24);
    }

    makeLayer(layer) {
      return {
        count: layer.count,
        voxels: decode(layer.voxels, Uint16Array),
        frames: decode(layer.frames, Uint32Array),
        slots: decode(layer.slots, Uint32Array),
        on: decode(layer.on, Uint8Array),
        state: new Uint8Array(layer.count),
        applied: 0,  // events applied to `state`
        shown: 0,
        slotsSeen: 0,     // slots below this have had an event (a slot's first event is its first "on")
        appendOnly: true, // since the last pack: only voxels never on before were turned on
      };
    }

    // Applies the layer's events up to `frame` (replaying from the start when going back).
    advance(layer, frame) {
      const target = upperBound(layer.frames, frame, 1, 0);
      if (target < layer.applied) {
        layer.state.fill(0);
        layer.applied = 0;
        layer.slotsSeen = 0;
        layer.appendOnly = false;
      }
      if (target === layer.applied) return false;
      for (let i = layer.applied; i < target; ++i) {
        const slot = layer.slots[i];
        if (slot >= layer.slotsSeen) layer.slotsSeen = slot + 1; else layer.appendOnly = false;
        layer.state[slot] = layer.on[i];
      }
      layer.applied = target;
      return true;
    }

    // The centres of the layer's voxels that are on, packed at the front of `positions`.
    pack(layer, positions) {
      const r = this.resolution, o = this.origin, v = layer.voxels, s = layer.state;
      let n = 0;
      for (let slot = 0; slot < layer.count; ++slot) {
        if (!s[slot]) continue;
        positions[3 * n] = o[0] + (v[3 * slot] + 0.5) * r;
        positions[3 * n + 1] = o[1] + (v[3 * slot + 1] + 0.5) * r;
        positions[3 * n + 2] = o[2] + (v[3 * slot + 2] + 0.5) * r;
        ++n;
      }
      layer.shown = n;
      return n;
    }

    // Occupied voxels as point sprites a voxel wide on screen, coloured by height: under a
    // software renderer (headless Chromium's SwiftShader) instanced cubes cost 1.7 s a frame at
    // 68,000 voxels, points 25 ms (docs/viewer.md).
    buildOccupied() {
      this.occupiedOffsets = new Float32Array(Math.max(1, this.occupied.count) * 3);
      const geometry = new THREE.BufferGeometry();
      const positions = new THREE.BufferAttribute(this.occupiedOffsets, 3);
      positions.setUsage(THREE.DynamicDrawUsage);
      geometry.setAttribute('position', positions);
      geometry.setDrawRange(0, 0);
      this.occupiedMaterial = new THREE.ShaderMaterial({
        uniforms: { zMin: { value: this.bounds.min[2] }, zMax: { value: this.bounds.max[2] }, pixelsPerMetre: { value: 500.0 },
          voxel: { value: this.resolution }, zCut: { value: 1e9 } },
        vertexShader: `
          uniform float zMin, zMax, pixelsPerMetre, voxel, zCut;
          varying vec3 vColour;
          ${kGlslColormap}
          void main() {
            vColour = colormap((position.z - zMin) / max(zMax - zMin, 1e-6));
            vec4 view = modelViewMatrix * vec4(position, 1.0);
            gl_Position = position.z > zCut ? vec4(2.0, 2.0, 2.0, 1.0) : projectionMatrix * view;  // above the cut: clipped
            gl_PointSize = clamp(1.2 * voxel * pixelsPerMetre / max(-view.z, 1e-3), 1.0, 96.0);
          }`,
        fragmentShader: `
          varying vec3 vColour;
          void main() {
            vec2 d = abs(gl_PointCoord - 0.5) * 2.0;
            float edge = max(d.x, d.y);
            gl_FragColor = vec4(vColour * (0.95 - 0.35 * edge * edge), 1.0);
          }`,
      });
      this.occupiedMesh = new THREE.Points(geometry, this.occupiedMaterial);
      this.occupiedMesh.frustumCulled = false;
      // Drawn into a render target of its own that later frames add to (render() below).
      this.occupiedScene = new THREE.Scene();
      this.occupiedScene.add(this.occupiedMesh);
      this.drawn = 0;           // occupied points in the target
      this.targetValid = false; // the target shows the points 0 .. drawn with the current camera
    }

    buildFree() {
      this.freePositions = new Float32Array(Math.max(1, this.free.count) * 3);
      const geometry = new THREE.BufferGeometry();
      const attribute = new THREE.BufferAttribute(this.freePositions, 3);
      attribute.setUsage(THREE.DynamicDrawUsage);
      geometry.setAttribute('position', attribute);
      geometry.setDrawRange(0, 0);
      const material = new THREE.PointsMaterial({ color: 0x7fa8d8, size: 2, sizeAttenuation: false, transparent: true, opacity: 0.18, depthWrite: false });
      this.freePoints = new THREE.Points(geometry, material);
      this.freePoints.frustumCulled = false;
      this.freePoints.visible = false;
      this.scene.add(this.freePoints);
    }

    buildPath() {
      const n = this.frames, t = this.trajectory;
      const positions = new Float32Array(n * 3), colours = new Float32Array(n * 3);
      const tEnd = Math.max(t[(n - 1) * 5], 1e-9);
      for (let i = 0; i < n; ++i) {
        positions.set([t[5 * i + 1], t[5 * i + 2], t[5 * i + 3]], 3 * i);
        colours.set(colormap(t[5 * i] / tEnd), 3 * i);
      }
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      this.path = new THREE.Line(geometry, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
      this.path.frustumCulled = false;
      this.scene.add(this.path);
    }

    buildVehicle(sensor) {
      this.vehicle = new THREE.Group();
      const body = new THREE.Mesh(new THREE.SphereBufferGeometry(0.12, 12, 8), new THREE.MeshBasicMaterial({ color: 0xffffff }));
      this.vehicle.add(body);
      this.scene.add(this.vehicle);
      // The view pyramid in the body frame (camera: z forward, x right, y down), to max range.
      const m = sensor.X_BS, z = sensor.max_range_m;
      const mount = new THREE.Matrix4().set(...m[0], ...m[1], ...m[2], ...m[3]);
      const corners = [[0, 0], [sensor.width_px, 0], [sensor.width_px, sensor.height_px], [0, sensor.height_px]].map(([u, v]) =>
        new THREE.Vector3((u - sensor.cx_px) / sensor.fx_px * z, (v - sensor.cy_px) / sensor.fy_px * z, z).applyMatrix4(mount));
      const apex = new THREE.Vector3(0, 0, 0).applyMatrix4(mount);
      const points = [];
      for (let i = 0; i < 4; ++i) points.push(apex, corners[i], corners[i], corners[(i + 1) % 4]);
      const geometry = new THREE.BufferGeometry().setFromPoints(points);
      this.frustum = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.7 }));
      this.vehicle.add(this.frustum);
    }

    buildWorld(mesh) {
      if (!mesh) return;
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(decode(mesh.vertices, Float32Array), 3));
      geometry.setIndex(new THREE.BufferAttribute(decode(mesh.edges, Uint32Array), 1));
      this.world = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0x9aa3b5, transparent: true, opacity: 0.22, depthWrite: false }));
      this.world.visible = false;
      this.scene.add(this.world);
    }

    frameAt(t) { return Math.max(0, upperBound(this.trajectory, t, 5, 0) - 1); }
    timeOf(frame) { return this.trajectory[5 * Math.min(Math.max(frame, 0), this.frames - 1)]; }
    iterationAt(frame) {  // the last selection made at or before this frame (-1: none yet)
      let lo = 0, hi = this.iterations.length;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (this.iterations[mid].frame <= frame) lo = mid + 1; else hi = mid;
      }
      return lo - 1;
    }

    setFrame(frame) {
      frame = Math.min(Math.max(frame, 0), this.frames - 1);
      if (frame === this.frame) return false;
      this.frame = frame;
      if (this.advance(this.occupied, frame)) {
        const n = this.pack(this.occupied, this.occupiedOffsets);
        const offsets = this.occupiedMesh.geometry.attributes.position;
        offsets.updateRange = { offset: 0, count: n * 3 };
        offsets.needsUpdate = true;
        // A voxel removed (or back again) leaves the target stale: redrawn whole at once when the
        // clock jumps, at most once a second during playback.
        if (!this.occupied.appendOnly) this.stale = true;
        this.occupied.appendOnly = true;
      }
      if (this.advance(this.free, frame)) {
        const n = this.pack(this.free, this.freePositions);
        const positions = this.freePoints.geometry.attributes.position;
        positions.updateRange = { offset: 0, count: n * 3 };
        positions.needsUpdate = true;
        this.freePoints.geometry.setDrawRange(0, n);
      }
      this.path.geometry.setDrawRange(0, frame + 1);
      const t = this.trajectory;
      this.vehicle.position.set(t[5 * frame + 1], t[5 * frame + 2], t[5 * frame + 3]);
      this.vehicle.rotation.set(0, 0, t[5 * frame + 4]);
      const iteration = this.iterationAt(frame);
      if (iteration !== this.iteration) this.showIteration(iteration);
      return true;
    }

    showIteration(index) {
      this.iteration = index;
      for (const child of this.plan.children.slice()) {
        this.plan.remove(child);
        if (child.geometry !== this.goalGeometry) child.geometry.dispose();
      }
      const m = this.planMaterials;
      this.candidatesShown = 0;
      if (index < 0) return;
      const it = this.iterations[index];
      // Candidates: a point each, coloured by utility within the iteration; a short line for its yaw.
      const cands = it.candidates;
      if (cands.length) {
        const utilities = cands.map((c) => c[5]);
        const lo = Math.min(...utilities), hi = Math.max(...utilities);
        const positions = [], colours = [], yaws = [];
        for (const c of cands) {
          positions.push(c[0], c[1], c[2]);
          colours.push(...colormap(hi > lo ? (c[5] - lo) / (hi - lo) : 1));
          yaws.push(c[0], c[1], c[2], c[0] + 0.35 * Math.cos(c[3]), c[1] + 0.35 * Math.sin(c[3]), c[2]);
        }
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
        geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
        const points = new THREE.Points(geometry, m.candidates);
        points.name = 'candidates';
        this.plan.add(points);
        const yawGeometry = new THREE.BufferGeometry();
        yawGeometry.setAttribute('position', new THREE.Float32BufferAttribute(yaws, 3));
        const yawLines = new THREE.LineSegments(yawGeometry, m.yaws);
        yawLines.name = 'candidates';
        this.plan.add(yawLines);
        this.candidatesShown = cands.length;
      }
      if (it.goal) {
        const g = it.goal;
        const ring = new THREE.Mesh(this.goalGeometry, m.goal);
        ring.position.set(g[0], g[1], g[2]);
        ring.name = 'goal';
        this.plan.add(ring);
      }
      if (it.path && it.path.length > 1) {
        const geometry = new THREE.BufferGeometry().setFromPoints(it.path.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
        const line = new THREE.Line(geometry, m.planned);
        line.name = 'planned';
        this.plan.add(line);
      }
      const blocks = it.frontier_blocks;
      if (blocks.length) {
        const edge = this.resolution * this.run.meta.map.block_size_voxels;
        const positions = new Float32Array((blocks.length / 4) * 24 * 3);
        let k = 0;
        const corner = (x, y, z) => { positions[k++] = x; positions[k++] = y; positions[k++] = z; };
        for (let i = 0; i < blocks.length; i += 4) {
          const x0 = blocks[i] * edge, y0 = blocks[i + 1] * edge, z0 = blocks[i + 2] * edge;
          const x1 = x0 + edge, y1 = y0 + edge, z1 = z0 + edge;
          for (const [a, b] of [[[x0, y0], [x1, y0]], [[x1, y0], [x1, y1]], [[x1, y1], [x0, y1]], [[x0, y1], [x0, y0]]]) {
            corner(a[0], a[1], z0); corner(b[0], b[1], z0);
            corner(a[0], a[1], z1); corner(b[0], b[1], z1);
            corner(a[0], a[1], z0); corner(a[0], a[1], z1);
          }
        }
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
        const lines = new THREE.LineSegments(geometry, m.frontier);
        lines.name = 'frontier';
        this.plan.add(lines);
      }
      this.applyLayers();
    }

    applyLayers() {
      const on = viewer.layers;
      if (this.occupiedMesh.visible !== on.occupied) this.targetValid = false;
      this.occupiedMesh.visible = on.occupied;
      this.freePoints.visible = on.free;
      if (this.world) this.world.visible = on.world;
      this.path.visible = on.flown;
      this.frustum.visible = on.frustum;
      for (const child of this.plan.children) {
        child.visible = child.name === 'frontier' ? on.frontier : child.name === 'planned' || child.name === 'goal' ? on.planned : on.candidates;
      }
    }
  }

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
  viewer.runs = data.runs.map((run, i) => new RunView(run, i));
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
  if (location.hash === '#bench') {
    const gl = renderer.getContext();
    viewer.seekFrame(lead.frames - 1);
    const time = (what, before) => {
      const costs = [];
      for (let i = 0; i < 5; ++i) {
        if (before) before();
        const s = performance.now();
        render();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        costs.push(performance.now() - s);
      }
      console.log('BENCH ' + what + ' ' + costs.map((c) => c.toFixed(1)).join(' '));
    };
    time('all, redrawn', () => { lastCamera = ''; });
    time('all, unchanged');
    lead.occupiedMesh.visible = false; time('no occupied', () => { lastCamera = ''; });
    lead.occupiedMesh.visible = true; lead.plan.visible = false; lead.path.visible = false; time('occupied only, redrawn', () => { lastCamera = ''; });
  }
  const frameHash = /^#t=([0-9.]+)$/.exec(location.hash);  // #t=SECONDS: open at that time
  if (frameHash) seek(parseFloat(frameHash[1]));
})();
