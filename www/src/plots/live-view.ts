/**
 * The live robot's stage: the 3D view (three.js, loaded on first use) where the browser has
 * WebGL 2, the side view otherwise or when chosen. It draws the frames it is given and keeps
 * the last one, so switching the view while stopped redraws it. Drawing only.
 */
import type { LiveFrame, RobotBody } from '../messages';
import { drawRobot, drawRobotPlaceholder, terrainText } from './robot';
import type { Robot3d } from './robot3d';
import { COLORS } from './palette';

/** The stage's elements. */
export interface LiveElements {
  /** Carries `data-view`: the view drawn last ('3d' or 'side'). */
  stage: HTMLElement;
  /** The 3D view's container. */
  host3d: HTMLElement;
  /** The side view. */
  canvas: HTMLCanvasElement;
  /** The 3D view's caption: time, terrain, the arrows' key. */
  legend: HTMLElement;
  /** 3D or side. */
  select: HTMLSelectElement;
}

/** The 3D arrows' length per newton (m): a stance leg's ~12 N draws 12 cm, two links' length. */
const M_PER_N = 0.01;

type Frame = { f: LiveFrame; legIndex: Record<string, number>; dead: ReadonlySet<string> };

let webgl2: boolean | null = null;

/** Whether this browser can draw the 3D view (WebGL 2, which three.js needs). */
export function hasWebGl2(): boolean {
  if (webgl2 === null) {
    try {
      const gl = document.createElement('canvas').getContext('webgl2');
      webgl2 = gl !== null;
      gl?.getExtension('WEBGL_lose_context')?.loseContext();
    } catch {
      webgl2 = false;
    }
  }
  return webgl2;
}

/** The live robot's stage: one of two views over the same frames. */
export class LiveView {
  private body: RobotBody | null = null;
  private robot3d: Promise<Robot3d | null> | null = null;
  private last: Frame | null = null;

  constructor(private readonly el: LiveElements) {
    if (!hasWebGl2()) this.no3d('this browser has no WebGL 2');
    el.select.addEventListener('change', () => {
      if (this.last) void this.show(this.last);
    });
    el.stage.dataset.view = 'side';
  }

  private hinted = '';

  /** What the stage shows before the robot walks. */
  placeholder(text: string): void {
    this.last = null;
    this.hinted = text;
    // The canvas text, for tests and assistive checks.
    this.el.stage.dataset.hint = text;
    this.showSide();
    drawRobotPlaceholder(this.el.canvas, text);
  }

  /** The placeholder's text, redrawn only while no robot has been drawn and when it changes. */
  hint(text: string): void {
    if (this.last === null && text !== this.hinted) this.placeholder(text);
  }

  /** A new walk of a robot of `body`'s sizes. */
  start(body: RobotBody): void {
    this.body = body;
  }

  /** Draws `f` in the chosen view. `legIndex[leg]` is the leg's target (−1: none); `dead` legs read nothing. */
  async draw(f: LiveFrame, legIndex: Record<string, number>, dead: ReadonlySet<string>): Promise<void> {
    await this.show({ f, legIndex, dead });
  }

  private async show(frame: Frame): Promise<void> {
    this.last = frame;
    const robot = this.el.select.value === '3d' ? await this.load() : null;
    if (!robot) {
      this.showSide();
      drawRobot(this.el.canvas, frame.f, frame.legIndex, frame.dead);
      return;
    }
    this.el.canvas.hidden = true;
    this.el.host3d.hidden = false;
    this.el.legend.hidden = false;
    this.el.stage.dataset.view = '3d';
    robot.draw(frame.f, frame.legIndex, frame.dead);
    this.caption(frame.f, frame.dead);
  }

  private showSide(): void {
    this.el.canvas.hidden = false;
    this.el.host3d.hidden = true;
    this.el.legend.hidden = true;
    this.el.stage.dataset.view = 'side';
  }

  /** The 3D view, built on first use; null (and the option disabled) if WebGL fails to start. */
  private load(): Promise<Robot3d | null> {
    const body = this.body;
    if (!body) return Promise.resolve(null);
    this.robot3d ??= import('./robot3d')
      .then(({ Robot3d }) => new Robot3d(this.el.host3d, body, M_PER_N))
      .catch((e: unknown) => {
        this.no3d(`WebGL did not start (${e instanceof Error ? e.message : String(e)})`);
        return null;
      });
    return this.robot3d;
  }

  /** Takes the 3D option away, saying why. */
  private no3d(reason: string): void {
    const option = [...this.el.select.options].find((o) => o.value === '3d');
    if (option) {
      option.disabled = true;
      option.textContent = `3D (unavailable: ${reason})`;
    }
    this.el.select.value = 'side';
    this.el.select.title = `The 3D view needs WebGL 2: ${reason}. The side view shows the same robot and forces.`;
  }

  private caption(f: LiveFrame, dead: ReadonlySet<string>): void {
    const swatch = (color: string, text: string): HTMLSpanElement => {
      const s = document.createElement('span');
      s.className = 'swatch';
      s.style.setProperty('--swatch', color);
      s.textContent = text;
      return s;
    };
    const parts: (string | Node)[] = [`t = ${f.t.toFixed(1)} s · ${terrainText(f.slope)}${f.slope !== 0 ? ' (dashed: level)' : ''} · arrows normal to the ground, 1 N = ${M_PER_N * 100} cm: `, swatch(COLORS.actual, 'simulated'), ' ', swatch(COLORS.predicted, 'ESN estimate')];
    if (dead.size > 0) parts.push(' · ', swatch(COLORS.cursor, `${[...dead].join(', ')}: sensors off`));
    parts.push(' · drag to turn, scroll to zoom');
    this.el.legend.replaceChildren(...parts);
  }
}
