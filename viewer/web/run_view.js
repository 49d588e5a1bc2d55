// mavex view, part 2 of 3: one run's scene and its state at a frame (RunView), from the run's
// entry of #mavex-data (viewer/src/replay_page.cpp). World frame, metres, z up; three.js r111.
(function () {
  'use strict';
  const { decode, colormap, kGlslColormap, upperBound, kRunColours } = MavexView;

  class RunView {
    constructor(run, index, layers) {
      this.run = run;
      this.layers = layers;  // the page's layer switches, shared by every run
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
      const on = this.layers;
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

  MavexView.RunView = RunView;
})();
