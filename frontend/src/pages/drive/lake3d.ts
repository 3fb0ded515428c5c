/**
 * The lake in 3D with three.js, drawn like the replay viewer's USV scene
 * (pcail/replay/draw_usv.py: same colours and sizes): water with a 10 m grid,
 * a sand shore, rocks, the target's flag in its success circle, the start
 * mark, the boat; the camera follows behind the boat.
 *
 * Lake frame (x east, y north, heading counter-clockwise from +x) to three's
 * (y up): (x, y) -> (x, 0, -y), heading -> rotation about +y.
 */
import * as THREE from "three";
import type { Layout } from "./protocol";

const rgb = (r: number, g: number, b: number) => new THREE.Color(r / 255, g / 255, b / 255);
export const COLORS = {
  water: rgb(64, 120, 170),
  sand: rgb(205, 190, 140),
  rock: rgb(118, 108, 98),
  target: rgb(40, 180, 80),
  hull: rgb(235, 235, 235),
  start: rgb(250, 210, 60),
  trail: rgb(255, 140, 0),
  sky: rgb(190, 215, 235),
};
const SHORE_WIDTH = 12;
const OBSTACLE_HEIGHT = 2.5;
const CAMERA_BACK = 16;
const CAMERA_UP = 7;
/** Frames further apart than this (ms, smoothed) lower the 3D resolution a notch. */
const SLOW_FRAME_MS = 34;
const MIN_RESOLUTION = 0.4;

const toThree = (x: number, y: number, z = 0) => new THREE.Vector3(x, z, -y);

function hullMesh(): THREE.Group {
  const outline = [
    [-1.5, -0.7],
    [0.6, -0.7],
    [1.5, 0],
    [0.6, 0.7],
    [-1.5, 0.7],
  ];
  const shape = new THREE.Shape(outline.map(([x, y]) => new THREE.Vector2(x, y)));
  const hull = new THREE.Mesh(
    new THREE.ExtrudeGeometry(shape, { depth: 0.6, bevelEnabled: false }),
    new THREE.MeshLambertMaterial({ color: COLORS.hull }),
  );
  // The shape lies in x-y (lake frame): turn it so lake y is three's -z, deck up.
  hull.rotation.x = -Math.PI / 2;
  hull.position.y = -0.2;
  const cabin = new THREE.Mesh(
    new THREE.BoxGeometry(0.8, 0.5, 0.9),
    new THREE.MeshLambertMaterial({ color: rgb(90, 90, 90) }),
  );
  cabin.position.set(-0.4, 0.65, 0);
  const boat = new THREE.Group();
  boat.add(hull, cabin);
  return boat;
}

export class Lake3D {
  readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(60, 16 / 9, 0.5, 800);
  private readonly lake = new THREE.Group();
  private readonly boat = hullMesh();
  private trail: THREE.Line | null = null;
  private trailLength = 0;
  /** Render scale (x CSS pixels), lowered on machines that draw slowly. */
  private resolution = 1;
  private frameMs = 0;
  private lastFrame = 0;

  constructor(canvas: HTMLCanvasElement) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    this.scene.background = COLORS.sky;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x556677, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(60, 120, 40);
    this.scene.add(sun, this.lake, this.boat);
  }

  /** Replace the static scene with one episode's lake. */
  setLayout(layout: Layout, successRadius: number): void {
    this.lake.clear();
    const side = 2 * layout.half_size;
    const water = new THREE.Mesh(
      new THREE.BoxGeometry(side, 0.2, side),
      new THREE.MeshLambertMaterial({ color: COLORS.water }),
    );
    water.position.y = -0.15;
    const grid = new THREE.GridHelper(side, side / 10, 0x96bedc, 0x6ea0c8);
    grid.position.y = 0.01;
    this.lake.add(water, grid);
    const band = SHORE_WIDTH;
    const far = layout.half_size + band / 2;
    const sand = new THREE.MeshLambertMaterial({ color: COLORS.sand });
    for (const [x, y, w, d] of [
      [0, far, side + 2 * band, band],
      [0, -far, side + 2 * band, band],
      [far, 0, band, side],
      [-far, 0, band, side],
    ]) {
      const shore = new THREE.Mesh(new THREE.BoxGeometry(w, 1, d), sand);
      shore.position.copy(toThree(x, y, 0.3));
      this.lake.add(shore);
    }
    const rock = new THREE.MeshLambertMaterial({ color: COLORS.rock });
    for (const [x, y, r] of layout.obstacles) {
      const obstacle = new THREE.Mesh(new THREE.CylinderGeometry(r, r, OBSTACLE_HEIGHT, 32), rock);
      obstacle.position.copy(toThree(x, y, OBSTACLE_HEIGHT / 2 - 0.5));
      this.lake.add(obstacle);
    }
    const [tx, ty] = layout.target;
    const zone = new THREE.Mesh(
      new THREE.CylinderGeometry(successRadius, successRadius, 0.1, 48),
      new THREE.MeshLambertMaterial({ color: COLORS.target, transparent: true, opacity: 0.4 }),
    );
    zone.position.copy(toThree(tx, ty, 0.05));
    const pole = new THREE.Mesh(
      new THREE.CylinderGeometry(0.15, 0.15, 6, 12),
      new THREE.MeshLambertMaterial({ color: rgb(80, 80, 80) }),
    );
    pole.position.copy(toThree(tx, ty, 3));
    const flag = new THREE.Mesh(
      new THREE.BoxGeometry(2, 1.2, 0.1),
      new THREE.MeshLambertMaterial({ color: COLORS.target }),
    );
    flag.position.copy(toThree(tx + 1, ty, 5.4));
    const [sx, sy] = layout.start;
    const start = new THREE.Mesh(
      new THREE.CylinderGeometry(1.5, 1.5, 0.1, 24),
      new THREE.MeshLambertMaterial({ color: COLORS.start }),
    );
    start.position.copy(toThree(sx, sy, 0.05));
    this.lake.add(zone, pole, flag, start);
    this.trail = null;
    this.trailLength = 0;
  }

  /** Draw one frame: the boat at `pose`, the trail, the camera behind the boat. */
  render(pose: [number, number, number], trail: readonly [number, number][]): void {
    const [x, y, heading] = pose;
    this.boat.position.copy(toThree(x, y));
    this.boat.rotation.y = heading;
    this.drawTrail(trail);
    const back = toThree(x - CAMERA_BACK * Math.cos(heading), y - CAMERA_BACK * Math.sin(heading), CAMERA_UP);
    this.camera.position.copy(back);
    this.camera.lookAt(toThree(x + 10 * Math.cos(heading), y + 10 * Math.sin(heading), 0));
    this.fit();
    this.renderer.render(this.scene, this.camera);
    this.adapt(performance.now());
  }

  /** Software rendering (no GPU) can take 100 ms a frame: trade pixels for frames. */
  private adapt(now: number): void {
    const interval = now - this.lastFrame;
    this.lastFrame = now;
    if (interval > 500) return; // the first frame, or a hidden tab
    this.frameMs = 0.9 * this.frameMs + 0.1 * interval;
    if (this.frameMs > SLOW_FRAME_MS && this.resolution > MIN_RESOLUTION) {
      this.resolution = Math.max(MIN_RESOLUTION, this.resolution * 0.8);
      this.renderer.setPixelRatio(this.resolution * window.devicePixelRatio);
      this.frameMs = 1000 / 60;
    }
  }

  private drawTrail(trail: readonly [number, number][]): void {
    if (trail.length === this.trailLength) return;
    this.trailLength = trail.length;
    if (this.trail) {
      this.lake.remove(this.trail);
      this.trail.geometry.dispose();
    }
    if (trail.length < 2) {
      this.trail = null;
      return;
    }
    const geometry = new THREE.BufferGeometry().setFromPoints(
      trail.map(([tx, ty]) => toThree(tx, ty, 0.15)),
    );
    this.trail = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: COLORS.trail }));
    this.lake.add(this.trail);
  }

  private fit(): void {
    const canvas = this.renderer.domElement;
    const width = canvas.clientWidth;
    const height = canvas.clientHeight;
    const scale = this.renderer.getPixelRatio();
    if (
      width &&
      height &&
      (canvas.width !== Math.floor(width * scale) || canvas.height !== Math.floor(height * scale))
    ) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / height;
      this.camera.updateProjectionMatrix();
    }
  }

  dispose(): void {
    this.renderer.dispose();
  }
}
