/**
 * The live robot in 3D (three.js): the trunk, the legs' links, the feet and, at each foot,
 * two arrows normal to the ground: the simulated GRF (grey) and the ESN's estimate (blue).
 * The simulator tilts gravity, not the ground; this view turns the world so that gravity
 * points down the screen, so a slope shows as tilted ground. Drag to orbit, wheel to zoom;
 * the camera follows the trunk. Drawing only: the frame comes from the worker.
 */
import {
  BoxGeometry,
  BufferGeometry,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  GridHelper,
  Fog,
  Group,
  HemisphereLight,
  Line,
  LineDashedMaterial,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PCFShadowMap,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  SphereGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { LiveFrame, RobotBody } from '../messages';
import { COLORS, ink } from './palette';

/** Legs in the order of the pose (FL, FR, HL, HR). */
const POSE_LEGS = ['FL', 'FR', 'HL', 'HR'] as const;
/** Ground grid cell (m); the grid moves by whole cells so its lines stay put under the robot. */
const CELL = 0.1;
/** Where the camera starts, from the trunk (m): square on the right side, a little above, so the slope shows against the level line. */
const CAMERA_OFFSET = new Vector3(0, 0.3, 0.8);
/** The widest the view gets (CSS px) and its height per width. */
const MAX_WIDTH = 720;
const ASPECT = 0.5;
const UP = new Vector3(0, 1, 0);

/** A link from `a` to `b`: a unit cylinder along y, placed, turned and stretched. */
function place(mesh: Mesh, a: Vector3, b: Vector3): void {
  const d = b.clone().sub(a);
  const len = d.length();
  mesh.visible = len > 1e-6;
  if (!mesh.visible) return;
  mesh.position.copy(a).add(b).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(UP, d.divideScalar(len));
  mesh.scale.set(1, len, 1);
}

/** An arrow up the y axis from its origin, `setLength` metres long (hidden when not > 0). */
class Arrow {
  readonly group = new Group();
  private readonly shaft: Mesh;
  private readonly head: Mesh;
  private static readonly HEAD = 0.026;

  constructor(color: string) {
    // Drawn over the body: a force under the trunk must still be read.
    const material = new MeshBasicMaterial({ color, depthTest: false, transparent: true, opacity: 0.95 });
    const shaftGeometry = new CylinderGeometry(0.0045, 0.0045, 1, 10).translate(0, 0.5, 0);
    this.shaft = new Mesh(shaftGeometry, material);
    this.head = new Mesh(new ConeGeometry(0.011, Arrow.HEAD, 14), material);
    for (const m of [this.shaft, this.head]) m.renderOrder = 10;
    this.group.add(this.shaft, this.head);
  }

  setLength(len: number): void {
    this.group.visible = Number.isFinite(len) && len > 0;
    if (!this.group.visible) return;
    const shaft = Math.max(len - Arrow.HEAD, 1e-4);
    this.shaft.scale.set(1, shaft, 1);
    this.head.position.y = shaft + Arrow.HEAD / 2;
  }
}

/** The page's background, which the fog fades the ground into, and the ground's colour (light or dark scheme). */
function scheme(): { background: string; ground: string } {
  const css = getComputedStyle(document.documentElement);
  return { background: css.getPropertyValue('--bg').trim() || '#fafafa', ground: css.getPropertyValue('--ground').trim() || '#c9ccc4' };
}

/** The ground's side (m): past the fog, so it has no visible edge. */
const GROUND = 12;

/** The ground's grid lines in cells of `CELL`. */
function ground(color: string): GridHelper {
  const grid = new GridHelper(GROUND, GROUND / CELL, color, color);
  grid.position.y = 0.0005;
  return grid;
}

/** A dashed level line (gravity's horizontal), 1.2 m long along x. */
function levelLine(color: string): Line {
  const line = new Line(new BufferGeometry().setFromPoints([new Vector3(-0.6, 0, 0), new Vector3(0.6, 0, 0)]), new LineDashedMaterial({ color, dashSize: 0.02, gapSize: 0.014, depthTest: false }));
  line.computeLineDistances();
  // Over the ground: uphill, the ground rises above it ahead of the robot.
  line.renderOrder = 5;
  return line;
}

interface Leg {
  thigh: Mesh;
  shank: Mesh;
  knee: Mesh;
  foot: Mesh;
  physics: Arrow;
  esn: Arrow;
}

/** The 3D view of the live robot in `host` (which it fills, up to 720 px wide). */
export class Robot3d {
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(35, 1 / ASPECT, 0.02, 20);
  private readonly controls: OrbitControls;
  /** Gravity's frame: the simulator's world turned by the slope. */
  private readonly world = new Group();
  private readonly ground = new Group();
  private grid: GridHelper;
  /** Level (gravity's horizontal) beside the robot: the ground's tilt against it is the slope. */
  private level: Line;
  private readonly trunk: Mesh;
  private readonly legs: Leg[];
  private readonly sun = new DirectionalLight('#ffffff', 2.2);
  private readonly legMaterial = new MeshStandardMaterial({ color: ink().text, roughness: 0.6 });
  private readonly groundMaterial = new MeshStandardMaterial({ color: scheme().ground, roughness: 1 });
  private readonly deadMaterial = new MeshStandardMaterial({ color: COLORS.cursor, roughness: 0.6 });
  private followed = false;
  private gridInk = ink().axis;
  /** Frames drawn (read by the end-to-end tests). */
  frames = 0;

  /**
   * Builds the scene for a robot of `body`'s sizes, arrows `metresPerNewton` long a newton.
   * Throws if WebGL cannot start.
   */
  constructor(
    private readonly host: HTMLElement,
    body: RobotBody,
    private readonly metresPerNewton: number,
  ) {
    // preserveDrawingBuffer: the tests and a user's "copy image" read the drawn pixels.
    this.renderer = new WebGLRenderer({ antialias: true, alpha: true, preserveDrawingBuffer: true });
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = PCFShadowMap;
    const canvas = this.renderer.domElement;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', 'The simulated robot in 3D with its ground reaction forces: drag to turn the view, scroll to zoom');
    canvas.dataset.testid = 'live-3d-canvas';
    host.append(canvas);

    this.scene.add(new HemisphereLight('#ffffff', '#8899aa', 1.4));
    this.sun.castShadow = true;
    this.sun.shadow.mapSize.set(1024, 1024);
    const s = this.sun.shadow.camera;
    [s.left, s.right, s.top, s.bottom, s.near, s.far] = [-0.6, 0.6, 0.6, -0.6, 0.1, 4];
    this.scene.add(this.sun, this.sun.target, this.world);

    const plane = new Mesh(new PlaneGeometry(GROUND, GROUND), this.groundMaterial);
    plane.rotation.x = -Math.PI / 2;
    plane.receiveShadow = true;
    this.grid = ground(ink().axis);
    this.ground.add(plane, this.grid);
    this.world.add(this.ground);
    this.level = levelLine(ink().text);
    this.scene.add(this.level);
    this.scene.fog = new Fog(scheme().background, 1.4, 4);

    const [length, height, width] = body.trunk;
    this.trunk = new Mesh(new BoxGeometry(length, height, width), new MeshStandardMaterial({ color: '#dde5ee', roughness: 0.5 }));
    this.trunk.castShadow = true;
    this.world.add(this.trunk);
    const link = new CylinderGeometry(0.008, 0.008, 1, 12);
    const joint = new SphereGeometry(0.011, 16, 12);
    const foot = new SphereGeometry(body.footRadius, 16, 12);
    this.legs = POSE_LEGS.map(() => {
      const leg: Leg = {
        thigh: new Mesh(link, this.legMaterial),
        shank: new Mesh(link, this.legMaterial),
        knee: new Mesh(joint, this.legMaterial),
        foot: new Mesh(foot, this.legMaterial),
        physics: new Arrow(COLORS.actual),
        esn: new Arrow(COLORS.predicted),
      };
      for (const m of [leg.thigh, leg.shank, leg.knee, leg.foot]) {
        m.castShadow = true;
        this.world.add(m);
      }
      this.world.add(leg.physics.group, leg.esn.group);
      return leg;
    });

    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.minDistance = 0.25;
    this.controls.maxDistance = 3;
    this.controls.addEventListener('change', () => this.render());
    new ResizeObserver(() => this.resize()).observe(host.parentElement ?? host);
    this.resize();
  }

  /** Draws `f`: `legIndex[leg]` is the leg's target among `f.targetNames` (−1: none); legs in `dead` read nothing. */
  draw(f: LiveFrame, legIndex: Record<string, number>, dead: ReadonlySet<string>): void {
    const p = f.pose3d;
    const at = (k: number): Vector3 => new Vector3(p[k] ?? 0, p[k + 1] ?? 0, p[k + 2] ?? 0);
    this.world.rotation.z = (f.slope * Math.PI) / 180;
    this.world.updateMatrixWorld();
    const centre = at(0);
    this.trunk.position.copy(centre);
    this.trunk.quaternion.set(p[3] ?? 0, p[4] ?? 0, p[5] ?? 0, p[6] ?? 1);
    this.ground.position.set(Math.round(centre.x / CELL) * CELL, 0, Math.round(centre.z / CELL) * CELL);
    POSE_LEGS.forEach((name, l) => {
      const leg = this.legs[l];
      if (!leg) return;
      const [hip, knee, foot] = [0, 1, 2].map((j) => at(7 + 9 * l + 3 * j)) as [Vector3, Vector3, Vector3];
      place(leg.thigh, hip, knee);
      place(leg.shank, knee, foot);
      leg.knee.position.copy(knee);
      leg.foot.position.copy(foot);
      const material = dead.has(name) ? this.deadMaterial : this.legMaterial;
      for (const m of [leg.thigh, leg.shank, leg.knee, leg.foot]) m.material = material;
      const k = legIndex[name] ?? -1;
      // Side by side at the contact point, one foot radius below the foot's centre.
      leg.physics.group.position.set(foot.x - 0.011, 0, foot.z);
      leg.esn.group.position.set(foot.x + 0.011, 0, foot.z);
      leg.physics.setLength(k >= 0 ? (f.actual[k] ?? NaN) * this.metresPerNewton : NaN);
      leg.esn.setLength(k >= 0 ? (f.estimate[k] ?? NaN) * this.metresPerNewton : NaN);
    });
    this.follow(this.world.localToWorld(centre.clone()));
    // On the camera's side of the robot, where the trunk does not hide it.
    this.level.position.copy(this.world.localToWorld(new Vector3(centre.x, 0, centre.z + 0.16)));
    this.level.visible = f.slope !== 0;
    this.applyInk();
    this.render();
    this.frames++;
    this.host.dataset.frames = String(this.frames);
  }

  /** Keeps the camera's offset from the trunk (as orbited by the user) while the robot walks. */
  private follow(target: Vector3): void {
    if (!this.followed) {
      this.camera.position.copy(target).add(CAMERA_OFFSET);
      this.followed = true;
    } else {
      this.camera.position.add(target.clone().sub(this.controls.target));
    }
    this.controls.target.copy(target);
    this.controls.update();
    this.sun.position.copy(target).add(new Vector3(0.4, 1.5, 0.5));
    this.sun.target.position.copy(target);
  }

  /** The grid in the page's colour scheme (light or dark), redrawn when the scheme changes. */
  private applyInk(): void {
    const k = ink();
    if (k.axis === this.gridInk) return;
    this.gridInk = k.axis;
    this.ground.remove(this.grid);
    this.grid.dispose();
    this.grid = ground(k.axis);
    this.ground.add(this.grid);
    this.scene.remove(this.level);
    this.level.geometry.dispose();
    this.level = levelLine(k.text);
    this.scene.add(this.level);
    const { background, ground: floor } = scheme();
    if (this.scene.fog instanceof Fog) this.scene.fog.color = new Color(background);
    this.groundMaterial.color.set(floor);
    this.legMaterial.color.set(k.text);
  }

  private resize(): void {
    const room = this.host.parentElement?.clientWidth ?? MAX_WIDTH;
    const w = Math.max(1, Math.min(MAX_WIDTH, room > 0 ? room : MAX_WIDTH));
    const h = Math.round(w * ASPECT);
    this.renderer.setPixelRatio(Math.max(1, window.devicePixelRatio || 1));
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  private render(): void {
    this.renderer.render(this.scene, this.camera);
  }
}
