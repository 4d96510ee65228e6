// The run page of `dexwrench view` (docs/viewer.md). Reads the data the CLI embedded in
// <script id="dw-data">, draws the object, the hand's collision spheres, the contacts with their
// normals and friction cones, the GWS samples and the TWS in force and torque space, and lets the
// user step through the poses. After the first frame it reports on <body>:
//   data-rendered="1", data-render-ms (performance.now() then; data-script-ms when the script
//   started), data-nonbackground and
//   data-pixels (of the main canvas), data-gws-force / data-gws-torque (non-background pixels)
// or data-error with the message when something failed.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

const BACKGROUND = 0xf4f6f9;
const GROUP_COLORS = {
  thumb: "#D55E00", index: "#0072B2", middle: "#009E73", ring: "#CC79A7", little: "#E69F00", palm: "#8a929c",
};
const EXTRA_COLORS = ["#56B4E9", "#F0E442", "#6a3d9a", "#b15928"];
const FORCE_COLOR = "#0072B2", TORQUE_COLOR = "#D55E00", TWS_COLOR = "#7B3294", EPS_COLOR = "#009E73";

// ---- data --------------------------------------------------------------------------------

function bytesOf(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}
const floats = (b64) => new Float32Array(bytesOf(b64).buffer);
const ints = (b64) => new Int32Array(bytesOf(b64).buffer);
const shorts = (b64) => new Int16Array(bytesOf(b64).buffer);

function fmt(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return "—";
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-3) return x.toExponential(2);
  return Number(x.toPrecision(digits)).toString();
}

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function groupColor(name, i) {
  return GROUP_COLORS[name] || EXTRA_COLORS[i % EXTRA_COLORS.length];
}

// ---- views --------------------------------------------------------------------------------

// A WebGL view in a container: renderer, camera, orbit controls, render on demand.
class View {
  constructor(container, fov = 40) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND, 1);
    container.append(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(fov, 1, 1e-4, 100);
    this.camera.up.set(0, 0, 1);  // z up, before the controls read it
    this.scene.add(this.camera);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x7d8894, 1.6));
    const key = new THREE.DirectionalLight(0xffffff, 1.8);
    key.position.set(0.5, 1, 1);
    this.camera.add(key);  // the light follows the view
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.resize();
  }
  resize() {
    const w = Math.max(50, this.container.clientWidth), h = Math.max(50, this.container.clientHeight);
    this.renderer.setSize(w, h, false);  // the style (100%) is the CSS's
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }
  // Looks at `center` from `direction` so that a sphere of `radius` fills the view.
  fit(center, radius, direction = new THREE.Vector3(1, -1.3, 0.9)) {
    const fov = (this.camera.fov * Math.PI) / 180;
    const dist = (radius / Math.sin(fov / 2)) * 1.05;
    this.camera.position.copy(center).addScaledVector(direction.clone().normalize(), dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();
  }
  render() {
    this.renderer.render(this.scene, this.camera);
  }
  // Pixels of the last frame that differ from the background.
  nonBackground() {
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const r = (BACKGROUND >> 16) & 255, g = (BACKGROUND >> 8) & 255, b = BACKGROUND & 255;
    let count = 0;
    for (let i = 0; i < px.length; i += 4)
      if (Math.abs(px[i] - r) + Math.abs(px[i + 1] - g) + Math.abs(px[i + 2] - b) > 24) count++;
    return { count, pixels: w * h };
  }
}

// A cone with its apex at the origin opening along +y: height h, half-angle atan(mu).
function frictionConeGeometry(h, mu) {
  const g = new THREE.ConeGeometry(h * mu, h, 28, 1, true);
  g.translate(0, -h / 2, 0);  // apex at the origin, base at y = -h
  g.rotateX(Math.PI);         // base at y = +h
  return g;
}

const Y = new THREE.Vector3(0, 1, 0);

// The hand scene: object, spheres, contacts.
class SceneView extends View {
  constructor(container, data) {
    super(container);
    this.data = data;
    const run = data.run;

    // The object: translucent, flat shaded, with its feature edges.
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(floats(data.mesh.vertices), 3));
    geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(ints(data.mesh.triangles).buffer), 1));
    const flat = geometry.toNonIndexed();
    flat.computeVertexNormals();
    this.object = new THREE.Group();
    this.object.add(new THREE.Mesh(flat, new THREE.MeshStandardMaterial({
      color: 0xaab4bf, roughness: 0.85, metalness: 0, transparent: true, opacity: 0.5, depthWrite: false,
      side: THREE.DoubleSide })));
    this.object.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 25),
                                           new THREE.LineBasicMaterial({ color: 0x5d6773 })));
    this.scene.add(this.object);
    geometry.computeBoundingSphere();
    this.objectSphere = geometry.boundingSphere;

    // Object-frame axes.
    this.axes = new THREE.AxesHelper(this.objectSphere.radius * 0.7);
    this.scene.add(this.axes);

    // The hand: one instanced sphere per collision sphere, coloured by finger, alternate links lighter.
    const hand = data.hand;
    this.sphereCount = hand.sphere_radius.length;
    this.spheres = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 20, 14),
                                           new THREE.MeshStandardMaterial({ roughness: 0.55, metalness: 0.05 }),
                                           Math.max(1, this.sphereCount));
    this.spheres.count = this.sphereCount;
    const linkShade = {};
    const seenInGroup = {};
    hand.links.forEach((link, l) => {
      const k = (seenInGroup[link.group] = (seenInGroup[link.group] ?? -1) + 1);
      linkShade[l] = k % 2 ? 0.13 : 0;
    });
    for (let s = 0; s < this.sphereCount; s++) {
      const link = hand.sphere_link[s], group = hand.links[link].group;
      const c = new THREE.Color(groupColor(hand.groups[group], group));
      c.offsetHSL(0, 0, linkShade[link]);
      this.spheres.setColorAt(s, c);
    }
    this.scene.add(this.spheres);
    this.sphereSets = {};
    for (const [name, b64] of Object.entries(data.spheres)) this.sphereSets[name] = floats(b64);
    this.poseSet = "grasp";

    // Contacts: rebuilt per pose (a handful of meshes).
    this.contactPoints = floats(data.contacts.points);
    this.contactNormals = floats(data.contacts.normals);
    this.handPoints = floats(data.contacts.hand_points);
    this.m = run.fingers.length;
    this.contacts = new THREE.Group();
    this.cones = new THREE.Group();
    this.scene.add(this.contacts, this.cones);
    this.coneGeometry = frictionConeGeometry(Math.max(0.006, this.objectSphere.radius * 0.3), run.mu);
    this.markerGeometry = new THREE.SphereGeometry(1, 12, 8);
  }

  setPose(b) {
    // Spheres.
    const centers = this.sphereSets[this.poseSet] || this.sphereSets.grasp;
    const radius = this.data.hand.sphere_radius;
    const S = this.sphereCount, matrix = new THREE.Matrix4(), q = new THREE.Quaternion();
    for (let s = 0; s < S; s++) {
      const o = 3 * (S * b + s);
      matrix.compose(new THREE.Vector3(centers[o], centers[o + 1], centers[o + 2]), q,
                     new THREE.Vector3(radius[s], radius[s], radius[s]));
      this.spheres.setMatrixAt(s, matrix);
    }
    this.spheres.instanceMatrix.needsUpdate = true;
    this.spheres.computeBoundingSphere();

    // Contacts: point, inward normal, friction cone, and the gap from the finger's contact point.
    for (const g of [this.contacts, this.cones])
      for (const child of [...g.children]) {
        g.remove(child);
        if (child.dispose) child.dispose();
      }
    const run = this.data.run, touching = this.data.contacts.touching[b];
    const arrowLength = Math.max(0.01, this.objectSphere.radius * 0.45);
    const markerRadius = Math.max(0.0012, this.objectSphere.radius * 0.035);
    for (let i = 0; i < this.m; i++) {
      const o = 3 * (this.m * b + i);
      const p = new THREE.Vector3(this.contactPoints[o], this.contactPoints[o + 1], this.contactPoints[o + 2]);
      const n = new THREE.Vector3(this.contactNormals[o], this.contactNormals[o + 1], this.contactNormals[o + 2]);
      const x = new THREE.Vector3(this.handPoints[o], this.handPoints[o + 1], this.handPoints[o + 2]);
      const on = touching[i] === 1;
      const fingerColor = new THREE.Color(groupColor(run.fingers[i], i));
      const marker = new THREE.Mesh(this.markerGeometry,
                                    new THREE.MeshBasicMaterial({ color: on ? 0x111111 : 0x9aa1aa }));
      marker.position.copy(p);
      marker.scale.setScalar(markerRadius);
      this.contacts.add(marker);
      this.contacts.add(new THREE.ArrowHelper(n, p, arrowLength, on ? 0x111111 : 0x9aa1aa,
                                              arrowLength * 0.25, arrowLength * 0.12));
      const gap = new THREE.BufferGeometry().setFromPoints([x, p]);
      this.contacts.add(new THREE.Line(gap, new THREE.LineBasicMaterial({ color: 0x6b7380 })));
      const cone = new THREE.Mesh(this.coneGeometry, new THREE.MeshBasicMaterial({
        color: fingerColor, transparent: true, opacity: on ? 0.45 : 0.12, side: THREE.DoubleSide, depthWrite: false }));
      cone.position.copy(p);
      cone.quaternion.setFromUnitVectors(Y, n);
      this.cones.add(cone);
    }
  }

  // The whole scene of pose b in view.
  fitPose(b) {
    const box = new THREE.Box3().setFromCenterAndSize(this.objectSphere.center,
                                                      new THREE.Vector3().setScalar(2 * this.objectSphere.radius));
    const centers = this.sphereSets.grasp, radius = this.data.hand.sphere_radius, S = this.sphereCount;
    for (let s = 0; s < S; s++) {
      const o = 3 * (S * b + s), r = radius[s];
      box.expandByPoint(new THREE.Vector3(centers[o] - r, centers[o + 1] - r, centers[o + 2] - r));
      box.expandByPoint(new THREE.Vector3(centers[o] + r, centers[o + 1] + r, centers[o + 2] + r));
    }
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    this.fit(sphere.center, sphere.radius * 0.85);
  }
}

// Unit directions of the TWS sector in R^6 (uniform on the cap of S^5), row-major [count][6].
function sampleCap(w, gamma, count, seed = 1) {
  let state = seed >>> 0;
  const rand = () => ((state = (Math.imul(state, 1664525) + 1013904223) >>> 0) + 0.5) / 4294967296;
  const gauss = () => Math.sqrt(-2 * Math.log(rand())) * Math.cos(2 * Math.PI * rand());
  const out = new Float32Array(6 * count);
  for (let k = 0; k < count; k++) {
    // Angle from w_t with density sin^4 (the area element of S^5), by rejection.
    let theta;
    const top = gamma >= Math.PI / 2 ? 1 : Math.sin(gamma) ** 4;
    do theta = rand() * gamma; while (rand() * top > Math.sin(theta) ** 4);
    // A random unit direction orthogonal to w_t.
    const v = Array.from({ length: 6 }, gauss);
    const dot = v.reduce((s, x, j) => s + x * w[j], 0);
    for (let j = 0; j < 6; j++) v[j] -= dot * w[j];
    const len = Math.hypot(...v) || 1;
    for (let j = 0; j < 6; j++) out[6 * k + j] = Math.cos(theta) * w[j] + (Math.sin(theta) * v[j]) / len;
  }
  return out;
}

// GWS samples and the TWS projected to force (offset 0) or torque (offset 3) space.
class WrenchView extends View {
  constructor(container, data, offset, color, tws) {
    super(container, 35);
    this.data = data;
    this.offset = offset;
    const K = data.gws.samples;
    this.values = data.gwsValues;
    this.positions = new Float32Array(3 * Math.max(1, K));
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute("position", new THREE.BufferAttribute(this.positions, 3));
    this.points = new THREE.Points(this.geometry, new THREE.PointsMaterial({ color, size: 2.5, sizeAttenuation: false }));
    this.scene.add(this.points);
    this.axes = new THREE.AxesHelper(1);
    this.scene.add(this.axes);
    const origin = new THREE.Mesh(new THREE.SphereGeometry(0.025, 10, 8), new THREE.MeshBasicMaterial({ color: 0x111111 }));
    this.scene.add(origin);
    this.origin = origin;
    // The epsilon ball (largest ball about the origin inside the GWS), wire frame.
    this.eps = new THREE.Mesh(new THREE.SphereGeometry(1, 18, 12),
                              new THREE.MeshBasicMaterial({ color: EPS_COLOR, wireframe: true, transparent: true, opacity: 0.6 }));
    this.scene.add(this.eps);
    this.scene.add(tws);
  }

  setPose(b) {
    const K = this.data.gws.samples, count = this.data.gws.count[b], start = this.data.gwsStart[b];
    const scale = this.data.gws.scale[b];
    let top = 1;
    for (let k = 0; k < count; k++)
      for (let j = 0; j < 3; j++) {
        const v = this.values[start + 6 * k + this.offset + j] * scale;
        this.positions[3 * k + j] = v;
        top = Math.max(top, Math.abs(v));
      }
    this.geometry.setDrawRange(0, count);
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.computeBoundingSphere();
    const eps = this.data.per_pose.epsilon[b];
    this.eps.visible = eps > 0;
    this.eps.scale.setScalar(Math.max(eps, 1e-6));
    this.axes.scale.setScalar(top * 1.1);
    this.origin.scale.setScalar(top);
    this.top = top;
    this.fit(new THREE.Vector3(), top * 1.25, this.camera.position.lengthSq() > 0 && this.fitted
      ? this.camera.position.clone().sub(this.controls.target) : new THREE.Vector3(1.2, -1, 0.8));
    this.fitted = true;
    this.K = K;
  }
}

// The TWS in one projected space: the arrow of w_t's projection, a cone of half-angle gamma
// about it (or a ball when the projection is short or gamma >= 90 deg) and projected samples.
function twsObject(run, offset) {
  const group = new THREE.Group();
  const w = run.tws.w, norm = Math.hypot(...w) || 1;
  const wt = w.map((x) => x / norm), gamma = (run.tws.gamma_deg * Math.PI) / 180;
  const proj = new THREE.Vector3(wt[offset], wt[offset + 1], wt[offset + 2]);
  const len = proj.length();
  const color = new THREE.Color(TWS_COLOR);
  const cap = sampleCap(wt, gamma, 600);
  const pts = new Float32Array(3 * 600);
  let reach = 0;
  for (let k = 0; k < 600; k++) {
    for (let j = 0; j < 3; j++) pts[3 * k + j] = cap[6 * k + offset + j];
    reach = Math.max(reach, Math.hypot(pts[3 * k], pts[3 * k + 1], pts[3 * k + 2]));
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(pts, 3));
  group.add(new THREE.Points(g, new THREE.PointsMaterial({ color, size: 2, sizeAttenuation: false, transparent: true, opacity: 0.7 })));
  const surface = new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.16, side: THREE.DoubleSide, depthWrite: false });
  if (len > 0.05 && gamma < Math.PI / 2 - 1e-3) {
    const dir = proj.clone().normalize();
    const h = len * Math.cos(gamma), r = len * Math.sin(gamma);
    const cone = new THREE.Mesh(frictionConeGeometry(h, r / h), surface);
    cone.quaternion.setFromUnitVectors(Y, dir);
    group.add(cone);
  } else if (reach > 0.02) {
    group.add(new THREE.Mesh(new THREE.SphereGeometry(reach, 24, 16), surface));
  }
  if (len > 0.05)
    group.add(new THREE.ArrowHelper(proj.clone().normalize(), new THREE.Vector3(), len, color, 0.15 * len, 0.08 * len));
  return group;
}

// ---- the page -----------------------------------------------------------------------------

function main() {
  const scriptStart = performance.now();  // the page's HTML (with its data) is parsed by now
  const marks = [];
  const mark = (name) => marks.push(`${name} ${performance.now().toFixed(0)}`);
  const data = JSON.parse(document.getElementById("dw-data").textContent);
  const run = data.run, B = run.batch, m = run.fingers.length;
  data.gwsValues = shorts(data.gws.values);
  data.gwsStart = [];
  for (let b = 0, start = 0; b < B; b++) {
    data.gwsStart.push(start);
    start += 6 * data.gws.count[b];
  }
  const pp = data.per_pose;
  const energyTypes = run.energies.map((e) => e.type.replace(/^energy\./, ""));
  const total = (b) => pp.total_energy.length ? pp.total_energy[b]
    : pp.energies[b].reduce((s, v, e) => s + v * run.energies[e].weight, 0);
  const touchCount = (b) => data.contacts.touching[b].reduce((s, x) => s + x, 0);
  const sim = pp.sim_success;
  const simText = (b) => (!sim || sim[b] === null || sim[b] === undefined) ? "—" : (Number(sim[b]) > 0.5 ? "✓ yes" : "✗ no");

  // Layout.
  const app = document.getElementById("app");
  const scenePanel = el("section", { id: "scene-panel" });
  const sceneBox = el("div", { id: "scene", class: "view" });
  const legend = el("div", { id: "legend", class: "legend" });
  const toggles = el("div", { id: "toggles", class: "toggles" });
  scenePanel.append(sceneBox, legend, toggles);
  const side = el("aside", { id: "side" });
  const selector = el("div", { id: "pose-select" });
  const metrics = el("div", { id: "pose-metrics" });
  const forceBox = el("div", { id: "gws-force", class: "view small" });
  const torqueBox = el("div", { id: "gws-torque", class: "view small" });
  const wrenches = el("div", { class: "wrenches" },
    el("figure", {}, forceBox, el("figcaption", {}, "force space (f", el("sub", {}, "x"), ", f", el("sub", {}, "y"), ", f", el("sub", {}, "z"), ")")),
    el("figure", {}, torqueBox, el("figcaption", {}, "torque space (τ", el("sub", {}, "x"), ", τ", el("sub", {}, "y"), ", τ", el("sub", {}, "z"), ")")));
  const wrenchLegend = el("div", { class: "legend" });
  side.append(selector, metrics, el("h2", {}, "Grasp and task wrench spaces"), wrenches, wrenchLegend);
  app.append(scenePanel, side);

  // Summary line of the run.
  const mean = (xs) => xs.length ? xs.reduce((s, x) => s + x, 0) / xs.length : NaN;
  const info = document.getElementById("run-info");
  const simValues = sim ? sim.filter((x) => x !== null && x !== undefined).map(Number) : [];
  info.textContent += ` · task w_t = [${run.tws.w.join(", ")}], γ = ${run.tws.gamma_deg}°, μ = ${run.mu}` +
    ` · mean ε ${fmt(mean(pp.epsilon))}, ε_t ${fmt(mean(pp.epsilon_t))}, penetration ${fmt(1e3 * mean(pp.penetration_m))} mm` +
    (simValues.length ? ` · simulation success ${fmt(100 * mean(simValues.map((x) => (x > 0.5 ? 1 : 0))), 3)}% of ${simValues.length}` : "");

  mark("decoded");
  // Views.
  const scene = new SceneView(sceneBox, data);
  const force = new WrenchView(forceBox, data, 0, FORCE_COLOR, twsObject(run, 0));
  const torque = new WrenchView(torqueBox, data, 3, TORQUE_COLOR, twsObject(run, 3));
  const views = [scene, force, torque];
  mark("views");

  // Legends.
  const swatch = (color, label, kind = "box") => el("span", { class: "item" }, el("i", { class: kind, style: `background:${color}` }), label);
  legend.append(...data.hand.groups.map((g, i) => swatch(groupColor(g, i), g)),
    swatch("#111", "contact p_i and inward normal n_i", "dot"),
    swatch("#9aa1aa", "finger not touching", "dot"),
    swatch("rgba(0,114,178,0.4)", `friction cone (μ = ${run.mu})`, "cone"),
    swatch("#aab4bf", `object (${run.object})`),
    swatch("linear-gradient(90deg,#f00 33%,#0c0 33% 66%,#00f 66%)", "axes x, y, z"));
  wrenchLegend.append(swatch(FORCE_COLOR, "GWS boundary samples (force part)", "dot"),
    swatch(TORQUE_COLOR, "GWS boundary samples (torque part)", "dot"),
    swatch(TWS_COLOR, `TWS: w_t arrow and γ = ${run.tws.gamma_deg}° sector (projected samples)`, "dot"),
    swatch(EPS_COLOR, "ε ball (run's ε)", "ring"),
    el("div", { class: "note" }, `${data.gws.samples} directions, exact ${run.contact_model}, touching contacts only` +
      (run.normalize ? "; normalized frame (torques about the contact centroid, divided by the mean distance to it)" : "")));

  // Toggles.
  const toggle = (label, objects, checked = true) => {
    const box = el("input", { type: "checkbox" });
    box.checked = checked;
    box.addEventListener("change", () => { objects.forEach((o) => (o.visible = box.checked)); scene.render(); });
    toggles.append(el("label", {}, box, label));
  };
  toggle("object", [scene.object]);
  toggle("hand", [scene.spheres]);
  toggle("contacts", [scene.contacts]);
  toggle("friction cones", [scene.cones]);
  toggle("axes", [scene.axes]);
  const sets = Object.keys(data.spheres);
  if (sets.length > 1) {
    const select = el("select", {}, ...sets.map((s) => el("option", { value: s }, s)));
    select.addEventListener("change", () => { scene.poseSet = select.value; show(current); });
    toggles.append(el("label", {}, "hand at ", select));
  }
  toggles.append(el("button", { type: "button", onclick: () => { scene.fitPose(current); scene.render(); } }, "reset view"));

  // Pose selector.
  let current = Math.min(Math.max(0, data.first_pose | 0), B - 1);
  const slider = el("input", { type: "range", min: 0, max: B - 1, value: current, "aria-label": "pose" });
  const number = el("input", { type: "number", min: 0, max: B - 1, value: current, "aria-label": "pose number" });
  slider.addEventListener("input", () => show(+slider.value));
  number.addEventListener("change", () => show(Math.min(B - 1, Math.max(0, +number.value | 0))));
  selector.append(el("button", { type: "button", onclick: () => show((current + B - 1) % B), title: "previous (←)" }, "◀"),
    el("span", {}, "pose "), number, el("span", {}, ` of ${B} `),
    el("button", { type: "button", onclick: () => show((current + 1) % B), title: "next (→)" }, "▶"), slider);
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type !== "range") return;
    if (e.key === "ArrowRight") show((current + 1) % B);
    else if (e.key === "ArrowLeft") show((current + B - 1) % B);
  });

  // Table of every pose, sortable, click to select.
  const plots = document.getElementById("plots");
  const columns = [
    ["#", (b) => b], ["total energy", total], ["ε", (b) => pp.epsilon[b]], ["ε_t", (b) => pp.epsilon_t[b]],
    ["penetration (mm)", (b) => 1e3 * pp.penetration_m[b]], ["touching", touchCount],
    ...(sim ? [["sim success", (b) => (sim[b] === null ? -1 : Number(sim[b]))]] : []),
  ];
  let order = [...Array(B).keys()], sortColumn = 0, sortDir = 1;
  const tbody = el("tbody");
  const head = el("tr", {}, ...columns.map(([name], c) => el("th", { onclick: () => {
    sortDir = sortColumn === c ? -sortDir : 1;
    sortColumn = c;
    order.sort((a, b) => sortDir * (columns[c][1](a) - columns[c][1](b)) || a - b);
    fillTable();
  } }, name)));
  const fillTable = () => {
    tbody.replaceChildren(...order.map((b) => el("tr", { "data-pose": b, class: b === current ? "current" : "", onclick: () => show(b) },
      ...columns.map(([name, f]) => el("td", { class: "num" },
        name === "#" ? b : name === "touching" ? `${f(b)}/${m}` : name === "sim success" ? simText(b) : fmt(f(b)))))));
  };
  plots.append(el("div", { id: "pose-table" }, el("h2", {}, "All poses (click a row; click a header to sort)"),
                  el("div", { class: "scroll" }, el("table", {}, el("thead", {}, head), tbody))));
  fillTable();

  // One pose everywhere.
  function show(b) {
    current = b;
    slider.value = b;
    number.value = b;
    scene.setPose(b);
    force.setPose(b);
    torque.setPose(b);
    const rows = run.energies.map((e, i) => el("tr", {}, el("td", {}, energyTypes[i]), el("td", { class: "num" }, fmt(e.weight)),
      el("td", { class: "num" }, fmt(pp.energies[b][i])), el("td", { class: "num" }, fmt(e.weight * pp.energies[b][i]))));
    const names = run.fingers.map((f, i) => (data.contacts.touching[b][i] ? f : `(${f})`)).join(", ");
    const kv = (k, v, wrap = false) => el("tr", {}, el("th", { colspan: 3 }, k), el("td", { class: wrap ? "num wrap" : "num" }, v));
    metrics.replaceChildren(el("table", { class: "metrics" },
      el("thead", {}, el("tr", {}, el("th", {}, "energy"), el("th", {}, "weight"), el("th", {}, "value"), el("th", {}, "weighted"))),
      el("tbody", {}, ...rows, kv("total (weighted sum)", fmt(total(b))), kv("ε (force closure)", fmt(pp.epsilon[b])),
        kv("ε_t (task)", fmt(pp.epsilon_t[b])), kv("penetration depth", `${fmt(1e3 * pp.penetration_m[b], 3)} mm`),
        kv("fingers touching", `${touchCount(b)}/${m}: ${names}`, true), kv("simulation success", !sim ? "not evaluated"
          : simText(b) + (pp.sim_failure && pp.sim_failure[b] && Number(sim[b]) <= 0.5 ? ` (${pp.sim_failure[b]})` : "")))));
    for (const tr of tbody.children) tr.className = +tr.dataset.pose === b ? "current" : "";
    for (const v of views) v.render();
  }

  // First frame, then the report on <body>.
  scene.setPose(current);
  scene.fitPose(current);
  show(current);
  mark("drawn");
  const main = scene.nonBackground(), f = force.nonBackground(), t = torque.nonBackground();
  Object.assign(document.body.dataset, {
    rendered: "1", renderMs: performance.now().toFixed(1), scriptMs: scriptStart.toFixed(1), nonbackground: main.count, pixels: main.pixels,
    gwsForce: f.count, gwsTorque: t.count, poses: B, timing: marks.join(", "),
  });
  new ResizeObserver(() => { for (const v of views) { v.resize(); v.render(); } }).observe(app);
}

try {
  main();
} catch (e) {
  document.body.dataset.error = String(e && e.message || e);
  document.getElementById("app").prepend(el("p", { class: "error" }, `The viewer failed: ${document.body.dataset.error}` +
    " (WebGL may be unavailable in this browser)."));
  throw e;
}
