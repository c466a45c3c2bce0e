// The parts of npm mujoco-js 0.0.7 (MuJoCo 3.3.8's official WebAssembly build, copied to
// www/vendor/mujoco_wasm.js) that www/mujoco-sim.js uses. Written by hand: the page loads the
// module by a specifier known only at run time, so its own declarations do not reach it.

/** An enum value of the Emscripten bindings (`mujoco.mjtObj.mjOBJ_BODY.value`). */
export interface EnumValue { value: number }

export interface MjOption { timestep: number }

export interface MjModel {
  nq: number;
  nv: number;
  nu: number;
  ngeom: number;
  nbody: number;
  opt: MjOption;
  qpos0: ArrayLike<number>;
  body_parentid: ArrayLike<number>;
  geom_bodyid: ArrayLike<number>;
  geom_type: ArrayLike<number>;
  geom_size: ArrayLike<number>;
  geom_rgba: ArrayLike<number>;
}

export interface MjData {
  qpos: Float64Array;
  qvel: Float64Array;
  ctrl: Float64Array;
  xpos: Float64Array;
  xmat: Float64Array;
  geom_xpos: Float64Array;
  geom_xmat: Float64Array;
}

/** A buffer on the MuJoCo heap, for mj_getState. */
export interface DoubleBuffer { GetView(): Float64Array }

export interface MujocoFS {
  writeFile(path: string, data: string): void;
  mkdir(path: string): void;
  mount(type: unknown, options: { root: string }, path: string): void;
}

export interface MujocoModule {
  FS: MujocoFS;
  MEMFS: unknown;
  MjModel: { loadFromXML(path: string): MjModel };
  MjData: new (model: MjModel) => MjData;
  DoubleBuffer: new (size: number) => DoubleBuffer;
  mjtObj: { mjOBJ_BODY: EnumValue };
  mjtState: { mjSTATE_INTEGRATION: EnumValue };
  mj_stateSize(model: MjModel, spec: number): number;
  mj_name2id(model: MjModel, type: number, name: string): number;
  mj_getState(model: MjModel, data: MjData, state: DoubleBuffer, spec: number): void;
  mj_setState(model: MjModel, data: MjData, state: Float64Array, spec: number): void;
  mj_resetData(model: MjModel, data: MjData): void;
  mj_forward(model: MjModel, data: MjData): void;
  mj_step(model: MjModel, data: MjData): void;
  mj_kinematics(model: MjModel, data: MjData): void;
}

/** The module's default export: instantiates MuJoCo. */
export type LoadMujoco = () => Promise<MujocoModule>;
