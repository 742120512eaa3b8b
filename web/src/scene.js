// The 3D view: a z-up scene with an orbit camera and a top-down orthographic one, a scale bar
// and a north arrow (world +y), rendering only when something changed (or while measuring
// the frame rate).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export class View {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xdfe3e6);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x6b5a48, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(-30, -40, 60);
    this.scene.add(sun);
    this.perspective = new THREE.PerspectiveCamera(45, 1, 0.05, 5000);
    this.perspective.up.set(0, 0, 1);
    this.ortho = new THREE.OrthographicCamera(-10, 10, 10, -10, -1000, 5000);
    this.ortho.up.set(0, 1, 0);
    this.camera = this.perspective;
    this.controls = new OrbitControls(this.perspective, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.invalidate());
    this.topControls = new OrbitControls(this.ortho, this.renderer.domElement);
    this.topControls.enableRotate = false;
    this.topControls.screenSpacePanning = true;
    this.topControls.enabled = false;
    this.topControls.addEventListener('change', () => this.invalidate());
    this.dirty = true;
    this.frames = 0;
    this.continuous = false;
    this.scaleBar = document.getElementById('scalebar');
    this.scaleLabel = document.getElementById('scalelabel');
    this.north = document.getElementById('northrot');
    this._project = new THREE.Vector3();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    const loop = () => {
      if (this.dirty || this.continuous) {
        this.dirty = false;
        this.renderer.render(this.scene, this.camera);
        this.frames++;
        this.updateOverlay();
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  invalidate() { this.dirty = true; }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.perspective.aspect = w / h;
    this.perspective.updateProjectionMatrix();
    const half = (this.ortho.top - this.ortho.bottom) / 2;
    this.ortho.left = -half * w / h;
    this.ortho.right = half * w / h;
    this.ortho.updateProjectionMatrix();
    this.invalidate();
  }

  /// Frames the box (min, max: THREE.Vector3 in scene coordinates) in both cameras.
  fit(box) {
    if (box.isEmpty()) return;
    const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
    const extent = Math.max(size.x, size.y, 1);
    this.controls.target.copy(centre);
    this.perspective.position.set(centre.x - 0.15 * extent, centre.y - 0.9 * extent, centre.z + 0.6 * extent);
    this.perspective.far = 20 * extent;
    this.perspective.updateProjectionMatrix();
    this.controls.update();
    const w = this.container.clientWidth, h = this.container.clientHeight;
    const half = 0.55 * Math.max(size.y, size.x * h / w, 1);
    this.ortho.top = half;
    this.ortho.bottom = -half;
    this.ortho.left = -half * w / h;
    this.ortho.right = half * w / h;
    this.ortho.zoom = 1;
    this.ortho.position.set(centre.x, centre.y, centre.z + 500);
    this.ortho.updateProjectionMatrix();
    this.topControls.target.set(centre.x, centre.y, centre.z);
    this.topControls.update();
    this.invalidate();
  }

  setTopDown(on) {
    this.camera = on ? this.ortho : this.perspective;
    this.controls.enabled = !on;
    this.topControls.enabled = on;
    this.invalidate();
  }

  /// Metres per pixel at the point looked at.
  metresPerPixel() {
    const h = this.container.clientHeight;
    if (this.camera === this.ortho) return (this.ortho.top - this.ortho.bottom) / this.ortho.zoom / h;
    const d = this.perspective.position.distanceTo(this.controls.target);
    return (2 * d * Math.tan((this.perspective.fov * Math.PI) / 360)) / h;
  }

  updateOverlay() {
    const mpp = this.metresPerPixel();
    if (!(mpp > 0) || !Number.isFinite(mpp)) return;
    const target = 120 * mpp;
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const nice = [5, 2, 1].map((k) => k * p).find((v) => v <= target) || p;
    this.scaleBar.style.width = `${nice / mpp}px`;
    this.scaleLabel.textContent = nice >= 1 ? `${nice} m` : `${Math.round(nice * 100)} cm`;
    // North: the screen direction of world +y at the point looked at.
    const t = this.camera === this.ortho ? this.topControls.target : this.controls.target;
    const a = this._project.copy(t).project(this.camera);
    const ax = a.x, ay = a.y;
    const b = this._project.set(t.x, t.y + 10 * mpp * 40, t.z).project(this.camera);
    const w = this.container.clientWidth, h = this.container.clientHeight;
    const angle = Math.atan2((b.x - ax) * w, (b.y - ay) * h);
    if (Number.isFinite(angle)) this.north.setAttribute('transform', `rotate(${(angle * 180) / Math.PI})`);
  }

  /// Page coordinates of a scene point.
  toScreen(point) {
    const v = this._project.copy(point).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
  }

  /// The raycaster through a page position.
  rayAt(clientX, clientY) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    return ray;
  }

  /// Renders every frame for `ms` and returns the frames per second.
  measureFps(ms) {
    return new Promise((resolve) => {
      this.continuous = true;
      const f0 = this.frames, t0 = performance.now();
      setTimeout(() => {
        this.continuous = false;
        resolve(((this.frames - f0) * 1000) / (performance.now() - t0));
      }, ms);
    });
  }
}
