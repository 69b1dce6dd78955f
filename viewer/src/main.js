// holdfast's 3-D plan viewer. Reads the plan data that `holdfast render` embedded in the page
// (<script type="application/json" id="holdfast-data">, format in docs/viewer.md), builds the
// scene with three.js and offers a timeline over the plan: configurations (the operation
// graph's chosen path), operations, and the trajectories between configurations.
//
// Link poses come precomputed from the C++ side (forward kinematics of the project's URDF per
// waypoint), so this file never parses a URDF: it only places boxes, cylinders and spheres.
//
// Test hooks: window.holdfastViewer (configurationCount, next(), ...) and the DOM counter
// #configuration-counter (data-configuration-count, data-current).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { buildTimeline, frameAtTime } from './timeline.js';

const ARM_COLOURS = { left: 0x2f6fdf, right: 0xd9342b };
const KIND_COLOURS = { drill: 0x8e44ad, cut: 0xe67e22, insert: 0x16a085, custom: 0x7f8c8d };

function readData() {
  const node = document.getElementById('holdfast-data');
  if (!node) throw new Error('no #holdfast-data element in the page');
  return JSON.parse(node.textContent);
}

// [x, y, z, qx, qy, qz, qw] -> position + quaternion of an Object3D
function applyPose(object3d, pose) {
  object3d.position.set(pose[0], pose[1], pose[2]);
  object3d.quaternion.set(pose[3], pose[4], pose[5], pose[6]);
}

function shapeMesh(shape, material) {
  let geometry;
  if (shape.type === 'box') {
    geometry = new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
  } else if (shape.type === 'cylinder') {
    geometry = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 20);
    geometry.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
  } else {
    geometry = new THREE.SphereGeometry(shape.radius, 16, 12);
  }
  const mesh = new THREE.Mesh(geometry, material);
  applyPose(mesh, shape.pose);
  return mesh;
}

// A convex polygon (points in one plane) as a triangle fan, lifted along its normal by `lift`.
function polygonMesh(points, material, lift) {
  const a = new THREE.Vector3(...points[0]);
  const b = new THREE.Vector3(...points[1]);
  const c = new THREE.Vector3(...points[2]);
  const normal = new THREE.Vector3().subVectors(b, a).cross(new THREE.Vector3().subVectors(c, a));
  normal.normalize().multiplyScalar(lift);
  const vertices = [];
  for (let i = 1; i + 1 < points.length; ++i) {
    for (const p of [points[0], points[i], points[i + 1]]) {
      vertices.push(p[0] + normal.x, p[1] + normal.y, p[2] + normal.z);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(vertices, 3));
  geometry.computeVertexNormals();
  return new THREE.Mesh(geometry, material);
}

function el(tag, attributes = {}, text = '') {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (text) node.textContent = text;
  return node;
}

function formatMargin(m) {
  return m === null || m === undefined ? 'n/a' : Number(m).toFixed(2);
}

function operationRange(entry) {
  if (entry.first_operation < 0) return 'start (no operation)';
  const first = entry.first_operation + 1;
  const last = entry.last_operation + 1;
  return first === last ? `operation ${first}` : `operations ${first}-${last}`;
}

class Viewer {
  constructor(data) {
    this.data = data;
    this.timeline = buildTimeline(data);
    this.configurationCount = data.configurations.length;
    this.operationCount = data.operations.length;
    this.trajectoryCount = data.trajectories.length;
    this.frameCount = this.timeline.frames.length;
    this.currentConfiguration = 0;
    this.currentOperation = -1;
    this.currentFrame = 0;
    this.playing = false;
    this.webgl = false;
    this.renderCount = 0;
    this.buildPanel();
    this.buildScene();
    this.goToConfiguration(0);
  }

  // ---- DOM ----
  buildPanel() {
    const d = this.data;
    const panel = document.getElementById('panel');
    panel.append(el('h1', {}, `holdfast plan: ${d.scene}`));
    panel.append(el('p', { class: 'summary' },
      `${d.operations.length} operations, ${d.configurations.length - 1} planned configurations` +
      ` (+ start), ${d.trajectories.length} configuration changes` +
      (d.complete ? '' : ' - INCOMPLETE plan')));

    this.counter = el('div', {
      id: 'configuration-counter',
      'data-configuration-count': String(this.configurationCount),
      'data-operation-count': String(this.operationCount),
      'data-current': '0',
    });
    panel.append(this.counter);

    const buttons = el('div', { class: 'buttons' });
    const button = (id, label, title, action) => {
      const b = el('button', { id, title }, label);
      b.addEventListener('click', action);
      buttons.append(b);
      return b;
    };
    button('prev-configuration', '\u25c0 configuration', 'previous configuration (Left)',
      () => this.previous());
    button('next-configuration', 'configuration \u25b6', 'next configuration (Right)',
      () => this.next());
    button('prev-operation', '\u25c0 op', 'previous operation (Up)', () => this.previousOperation());
    button('next-operation', 'op \u25b6', 'next operation (Down)', () => this.nextOperation());
    this.playButton = button('play', '\u25b6 play motion', 'play the motion to the next configuration (Space)',
      () => this.togglePlay());
    panel.append(buttons);

    this.slider = el('input', {
      id: 'timeline', type: 'range', min: '0', max: String(Math.max(0, this.frameCount - 1)),
      value: '0', step: '1',
    });
    this.slider.addEventListener('input', () => {
      this.stop();
      this.showFrame(Number(this.slider.value));
    });
    panel.append(this.slider);
    this.frameLabel = el('div', { id: 'frame-label', class: 'frame-label' });
    panel.append(this.frameLabel);

    panel.append(el('h2', {}, 'Chosen path (operation graph)'));
    this.pathList = el('ol', { id: 'path', start: '0' });
    d.configurations.forEach((c, k) => {
      const item = el('li', { 'data-configuration': String(k) },
        `${k === 0 ? 'q0' : 'q' + k}: ${operationRange(c)}` +
        (c.candidate >= 0 ? ` (candidate ${c.candidate})` : ''));
      item.addEventListener('click', () => { this.stop(); this.goToConfiguration(k); });
      this.pathList.append(item);
    });
    panel.append(this.pathList);

    panel.append(el('h2', {}, 'Operations of this configuration'));
    this.operationList = el('ul', { id: 'operations' });
    panel.append(this.operationList);
    this.status = el('div', { id: 'status', class: 'status' });
    panel.append(this.status);

    window.addEventListener('keydown', (event) => {
      if (event.key === 'ArrowRight' || event.key === 'n') { this.next(); event.preventDefault(); }
      else if (event.key === 'ArrowLeft' || event.key === 'p') { this.previous(); event.preventDefault(); }
      else if (event.key === 'ArrowDown') { this.nextOperation(); event.preventDefault(); }
      else if (event.key === 'ArrowUp') { this.previousOperation(); event.preventDefault(); }
      else if (event.key === ' ') { this.togglePlay(); event.preventDefault(); }
    });
  }

  // ---- 3-D scene ----
  buildScene() {
    const canvasHolder = document.getElementById('scene');
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (error) {
      this.renderer = null;
      canvasHolder.append(el('p', { class: 'no-webgl' },
        `WebGL is not available in this browser (${error.message}); the timeline still works.`));
      return;
    }
    this.webgl = true;
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    canvasHolder.append(this.renderer.domElement);

    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f5f7);
    this.scene = scene;
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);  // world z up (Baxter's base frame)
    this.camera.position.set(2.2, -1.6, 1.3);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.55, 0.0, 0.1);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());

    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(2, -1, 3);
    scene.add(sun);
    const grid = new THREE.GridHelper(3, 30, 0xb0b4ba, 0xd5d8dc);
    grid.rotateX(Math.PI / 2);
    grid.position.z = this.data.floor_z ?? -0.95;
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.2));

    // environment
    for (const structure of this.data.environment) {
      const material = new THREE.MeshStandardMaterial({ color: 0xb08d63, roughness: 0.9 });
      for (const box of structure.boxes) scene.add(shapeMesh({ type: 'box', ...box }, material));
    }

    // robot: one group per link, posed per frame
    const robotMaterial = new THREE.MeshStandardMaterial({
      color: 0x9aa3ad, roughness: 0.6, transparent: true, opacity: 0.85,
    });
    const handMaterials = {
      left: new THREE.MeshStandardMaterial({ color: ARM_COLOURS.left, roughness: 0.5 }),
      right: new THREE.MeshStandardMaterial({ color: ARM_COLOURS.right, roughness: 0.5 }),
    };
    this.linkGroups = this.data.robot.links.map((link) => {
      const group = new THREE.Group();
      group.name = link.name;
      const material = link.arm && link.hand ? handMaterials[link.arm] : robotMaterial;
      for (const shape of link.shapes) group.add(shapeMesh(shape, material));
      scene.add(group);
      return group;
    });

    // object with its operations and contacts (all in the object frame)
    this.objectGroup = new THREE.Group();
    const objectMaterial = new THREE.MeshStandardMaterial({ color: 0xf2e6c9, roughness: 0.8 });
    for (const box of this.data.object.boxes) {
      this.objectGroup.add(shapeMesh({ type: 'box', ...box }, objectMaterial));
    }
    scene.add(this.objectGroup);

    this.operationMarkers = this.data.operations.map((op) => {
      const colour = KIND_COLOURS[op.kind] ?? KIND_COLOURS.custom;
      const direction = new THREE.Vector3(...op.force_dir_object);
      const origin = new THREE.Vector3(...op.point_object);
      const arrow = new THREE.ArrowHelper(direction, origin.clone().addScaledVector(direction, -0.06),
        0.06, colour, 0.02, 0.012);
      arrow.userData = { origin, direction };
      this.objectGroup.add(arrow);
      return arrow;
    });
    this.contactGroup = new THREE.Group();
    this.objectGroup.add(this.contactGroup);

    this.resize();
    window.addEventListener('resize', () => { this.resize(); this.render(); });
  }

  resize() {
    if (!this.renderer) return;
    const holder = document.getElementById('scene');
    const width = Math.max(1, holder.clientWidth);
    const height = Math.max(1, holder.clientHeight);
    this.renderer.setSize(width, height, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }

  render() {
    if (!this.renderer) return;
    this.renderer.render(this.scene, this.camera);
    this.renderCount += 1;
  }

  // Contacts and operation highlight of configuration k.
  showConfigurationDecorations(k) {
    if (!this.renderer) return;
    const c = this.data.configurations[k];
    this.contactGroup.clear();
    // Contacts are drawn through the object (no depth test): most lie on its underside.
    const regionMaterial = new THREE.MeshBasicMaterial({
      color: 0x27ae60, transparent: true, opacity: 0.55, side: THREE.DoubleSide, depthTest: false,
    });
    for (const region of c.environment_contacts) {
      if (region.length >= 3) {
        const mesh = polygonMesh(region, regionMaterial, 0.0);
        mesh.renderOrder = 10;
        this.contactGroup.add(mesh);
      }
    }
    for (const contact of c.robot_contacts) {
      const material = new THREE.MeshBasicMaterial({ color: ARM_COLOURS[contact.arm], depthTest: false });
      for (const p of contact.points) {
        const dot = new THREE.Mesh(new THREE.SphereGeometry(0.008, 12, 8), material);
        dot.position.set(p[0], p[1], p[2]);
        dot.renderOrder = 11;
        this.contactGroup.add(dot);
      }
    }
    this.operationMarkers.forEach((marker, j) => {
      const covered = j >= c.first_operation && j <= c.last_operation && c.first_operation >= 0;
      marker.visible = covered || j === this.currentOperation;
      // the arrow ends at the application point whatever its length
      const length = j === this.currentOperation ? 0.1 : 0.06;
      marker.position.copy(marker.userData.origin).addScaledVector(marker.userData.direction, -length);
      marker.setLength(length, 0.02, 0.012);
    });
  }

  // ---- timeline ----
  showFrame(index) {
    const frames = this.timeline.frames;
    if (frames.length === 0) return;
    const f = Math.max(0, Math.min(frames.length - 1, index));
    const frame = frames[f];
    this.currentFrame = f;
    this.slider.value = String(f);
    if (frame.configuration !== this.currentConfiguration || this.decoratedConfiguration === undefined) {
      this.currentConfiguration = frame.configuration;
      this.updatePanel();
    }
    if (this.renderer) {
      applyPose(this.objectGroup, frame.object);
      frame.links.forEach((pose, i) => applyPose(this.linkGroups[i], pose));
      // decorations (contacts) only at rest in a configuration; during motion they change
      this.contactGroup.visible = frame.trajectory < 0;
      if (this.decoratedConfiguration !== frame.configuration) {
        this.showConfigurationDecorations(frame.configuration);
        this.decoratedConfiguration = frame.configuration;
      }
    }
    this.frameLabel.textContent = frame.label;
    this.render();
  }

  updatePanel() {
    const k = this.currentConfiguration;
    const c = this.data.configurations[k];
    this.counter.textContent = `Configuration ${k} / ${this.configurationCount - 1}` +
      ` (${this.configurationCount} in all, q0 included) - ${operationRange(c)}`;
    this.counter.setAttribute('data-current', String(k));
    for (const item of this.pathList.children) {
      item.classList.toggle('current', Number(item.getAttribute('data-configuration')) === k);
    }
    this.operationList.replaceChildren();
    if (c.first_operation >= 0) {
      for (let j = c.first_operation; j <= c.last_operation; ++j) {
        const op = this.data.operations[j];
        const margin = c.margins[j - c.first_operation];
        const item = el('li', { 'data-operation': String(j) },
          `${j + 1}. ${op.label} (${op.kind}) margin ${formatMargin(margin)}`);
        if (j === this.currentOperation) item.classList.add('current');
        item.addEventListener('click', () => this.goToOperation(j));
        this.operationList.append(item);
      }
    }
    this.status.textContent = this.webgl ? '' : 'WebGL unavailable: 3-D view disabled';
  }

  goToConfiguration(k) {
    if (this.configurationCount === 0) {  // an incomplete plan without configurations
      if (this.linkGroups) this.linkGroups.forEach((group) => { group.visible = false; });
      this.counter.textContent = 'No configurations in this plan';
      this.render();
      return;
    }
    const clamped = Math.max(0, Math.min(this.configurationCount - 1, k));
    this.decoratedConfiguration = undefined;
    this.currentConfiguration = -1;
    this.showFrame(this.timeline.configurationFrame[clamped]);
  }

  next() { this.stop(); this.goToConfiguration(this.currentConfiguration + 1); }
  previous() { this.stop(); this.goToConfiguration(this.currentConfiguration - 1); }

  goToOperation(j) {
    if (this.operationCount === 0) return;
    this.currentOperation = Math.max(0, Math.min(this.operationCount - 1, j));
    const k = this.data.operations[this.currentOperation].configuration;
    this.stop();
    this.goToConfiguration(k);
  }
  nextOperation() { this.goToOperation(this.currentOperation + 1); }
  previousOperation() { this.goToOperation(Math.max(0, this.currentOperation - 1)); }

  // Plays the motion from the current configuration to the next one, in real time.
  togglePlay() {
    if (this.playing) { this.stop(); return; }
    const k = this.currentConfiguration;
    if (k + 1 >= this.configurationCount) return;
    const start = this.timeline.frames[this.timeline.configurationFrame[k]].time_s;
    const end = this.timeline.frames[this.timeline.configurationFrame[k + 1]].time_s;
    this.playing = true;
    this.playButton.textContent = '\u25a0 stop';
    const began = performance.now();
    const speed = this.data.playback_speed ?? 1.0;
    const tick = () => {
      if (!this.playing) return;
      const t = start + speed * (performance.now() - began) / 1000;
      if (t >= end) {
        this.stop();
        this.goToConfiguration(k + 1);
        return;
      }
      this.showFrame(frameAtTime(this.timeline, t));
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  stop() {
    this.playing = false;
    if (this.playButton) this.playButton.textContent = '\u25b6 play motion';
  }
}

function main() {
  let data;
  try {
    data = readData();
  } catch (error) {
    document.getElementById('panel').textContent = `holdfast viewer: cannot read the plan data: ${error.message}`;
    window.holdfastViewer = { ready: false, error: String(error.message) };
    return;
  }
  const viewer = new Viewer(data);
  window.holdfastViewer = {
    ready: true,
    get webgl() { return viewer.webgl; },
    get configurationCount() { return viewer.configurationCount; },
    get operationCount() { return viewer.operationCount; },
    get trajectoryCount() { return viewer.trajectoryCount; },
    get frameCount() { return viewer.frameCount; },
    get currentConfiguration() { return viewer.currentConfiguration; },
    get currentFrame() { return viewer.currentFrame; },
    get renderCount() { return viewer.renderCount; },
    next: () => viewer.next(),
    previous: () => viewer.previous(),
    goToConfiguration: (k) => viewer.goToConfiguration(k),
    goToOperation: (j) => viewer.goToOperation(j),
    showFrame: (f) => viewer.showFrame(f),
    play: () => viewer.togglePlay(),
  };
}

main();
