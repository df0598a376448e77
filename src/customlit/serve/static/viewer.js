// customlit serve: replays the server's frame plans with WebGL2 (src/customlit/serve/plan.py).
// The plan holds every uniform value the moderngl preview would set, per draw; this file only
// knows how to upload them (by the type WebGL reports for each active uniform), the draw order,
// and the three targets (main-light shadow map, additional-light shadow atlas, HDR colour) plus
// the tone-map pass, whose numbers come from the server too (render/tonemap.py's constants).

const params = new URLSearchParams(location.search);
const SIZE = Math.max(16, Math.min(2048, parseInt(params.get("size") || "512", 10)));
const canvas = document.getElementById("canvas");
canvas.width = SIZE; canvas.height = SIZE;
const statusEl = document.getElementById("status");
const errorEl = document.getElementById("error");

// What the browser tests read: errors, frames drawn, the last plan and its timings.
const hook = window.__customlit = { errors: [], frames: 0, plans: 0, lastError: null, frameMs: null,
                                    saveToFrameMs: null, firstFrameMs: null, plan: null, ready: false };
const t0 = performance.now();

const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true, alpha: false,
                                         premultipliedAlpha: false, depth: false, stencil: false });
if (!gl) fail("this browser has no WebGL2");
const extColorFloat = gl.getExtension("EXT_color_buffer_float");
const extFloatLinear = gl.getExtension("OES_texture_float_linear");
const extFloatBlend = gl.getExtension("EXT_float_blend");
if (!extColorFloat) fail("WebGL2 without EXT_color_buffer_float: no HDR target");

function fail(message) {
  hook.errors.push(message);
  errorEl.style.display = "block";
  errorEl.textContent = message;
  throw new Error(message);
}

// ---- programs --------------------------------------------------------------------------------
const programs = new Map();   // id -> {program, uniforms: Map(name -> {loc, type, size}), samplers: [...]}

function compile(type, text, what) {
  const s = gl.createShader(type);
  gl.shaderSource(s, text);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
    const log = gl.getShaderInfoLog(s);
    hook.errors.push(`${what}: ${log}`);
    throw new Error(`${what} does not compile: ${log}`);
  }
  return s;
}

function link(vertex, fragment, what) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, vertex, what + " vertex"));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fragment, what + " fragment"));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
    const log = gl.getProgramInfoLog(p);
    hook.errors.push(`${what}: ${log}`);
    throw new Error(`${what} does not link: ${log}`);
  }
  const uniforms = new Map();
  const samplers = [];
  const n = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < n; i++) {
    const info = gl.getActiveUniform(p, i);
    const name = info.name.replace(/\[0\]$/, "");
    const u = { loc: gl.getUniformLocation(p, info.name), type: info.type, size: info.size };
    uniforms.set(name, u);
    if (SAMPLER_TYPES.has(info.type)) samplers.push(name);
  }
  return { program: p, uniforms, samplers };
}

async function programFor(id) {
  if (!programs.has(id)) {
    const src = await (await fetch(`/program/${id}`)).json();
    programs.set(id, link(src.vertex, src.fragment, `${src.pass} [${src.keywords.join(" ")}]`));
  }
  return programs.get(id);
}

const SAMPLER_TYPES = new Set([gl.SAMPLER_2D, gl.SAMPLER_2D_SHADOW, gl.SAMPLER_CUBE, gl.SAMPLER_3D,
                               gl.UNSIGNED_INT_SAMPLER_2D, gl.INT_SAMPLER_2D, gl.SAMPLER_2D_ARRAY]);
// Active uniform type -> how recorded values upload (components per element, setter).
const SETTERS = {
  [gl.FLOAT]: [1, "uniform1fv"], [gl.FLOAT_VEC2]: [2, "uniform2fv"], [gl.FLOAT_VEC3]: [3, "uniform3fv"],
  [gl.FLOAT_VEC4]: [4, "uniform4fv"], [gl.INT]: [1, "uniform1iv"], [gl.INT_VEC2]: [2, "uniform2iv"],
  [gl.INT_VEC3]: [3, "uniform3iv"], [gl.INT_VEC4]: [4, "uniform4iv"], [gl.BOOL]: [1, "uniform1iv"],
  [gl.BOOL_VEC2]: [2, "uniform2iv"], [gl.BOOL_VEC3]: [3, "uniform3iv"], [gl.BOOL_VEC4]: [4, "uniform4iv"],
  [gl.UNSIGNED_INT]: [1, "uniform1uiv"], [gl.UNSIGNED_INT_VEC2]: [2, "uniform2uiv"],
  [gl.UNSIGNED_INT_VEC3]: [3, "uniform3uiv"], [gl.UNSIGNED_INT_VEC4]: [4, "uniform4uiv"],
  [gl.FLOAT_MAT2]: [4, "uniformMatrix2fv"], [gl.FLOAT_MAT3]: [9, "uniformMatrix3fv"],
  [gl.FLOAT_MAT4]: [16, "uniformMatrix4fv"], [gl.FLOAT_MAT2x3]: [6, "uniformMatrix2x3fv"],
  [gl.FLOAT_MAT2x4]: [8, "uniformMatrix2x4fv"], [gl.FLOAT_MAT3x2]: [6, "uniformMatrix3x2fv"],
  [gl.FLOAT_MAT3x4]: [12, "uniformMatrix3x4fv"], [gl.FLOAT_MAT4x2]: [8, "uniformMatrix4x2fv"],
  [gl.FLOAT_MAT4x3]: [12, "uniformMatrix4x3fv"],
};
const FLOAT_SETTER = new Set(["uniform1fv", "uniform2fv", "uniform3fv", "uniform4fv"]);
const UINT_SETTER = new Set(["uniform1uiv", "uniform2uiv", "uniform3uiv", "uniform4uiv"]);

function setUniforms(prog, values) {
  for (const [name, vals] of Object.entries(values)) {
    const u = prog.uniforms.get(name);
    if (!u || SAMPLER_TYPES.has(u.type)) continue;
    const setter = SETTERS[u.type];
    if (!setter) continue;
    const [n, fn] = setter;
    const count = Math.min(vals.length - (vals.length % n), n * u.size);
    if (count <= 0) continue;
    const data = vals.slice(0, count);
    if (fn.startsWith("uniformMatrix")) gl[fn](u.loc, false, new Float32Array(data));
    else if (FLOAT_SETTER.has(fn)) gl[fn](u.loc, new Float32Array(data));
    else if (UINT_SETTER.has(fn)) gl[fn](u.loc, new Uint32Array(data.map((x) => x >>> 0)));
    else gl[fn](u.loc, new Int32Array(data));
  }
}

// ---- resources -------------------------------------------------------------------------------
const resources = new Map();  // id -> {texture, target}
const samplerObjects = new Map();
const meshes = new Map();

function samplerObject(min, mag, wrapS, wrapT, compare) {
  const key = [min, mag, wrapS, wrapT, compare].join(",");
  if (!samplerObjects.has(key)) {
    const s = gl.createSampler();
    gl.samplerParameteri(s, gl.TEXTURE_MIN_FILTER, min);
    gl.samplerParameteri(s, gl.TEXTURE_MAG_FILTER, mag);
    gl.samplerParameteri(s, gl.TEXTURE_WRAP_S, wrapS);
    gl.samplerParameteri(s, gl.TEXTURE_WRAP_T, wrapT);
    gl.samplerParameteri(s, gl.TEXTURE_WRAP_R, wrapT);
    if (compare) {
      gl.samplerParameteri(s, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
      gl.samplerParameteri(s, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL);
    }
    samplerObjects.set(key, s);
  }
  return samplerObjects.get(key);
}

const FLOAT_FORMATS = { 1: [gl.R32F, gl.RED], 2: [gl.RG32F, gl.RG], 3: [gl.RGB32F, gl.RGB], 4: [gl.RGBA32F, gl.RGBA] };
const HALF_FORMATS = { 1: [gl.R16F, gl.RED], 2: [gl.RG16F, gl.RG], 3: [gl.RGB16F, gl.RGB], 4: [gl.RGBA16F, gl.RGBA] };

function floatFormat(components) {
  return (extFloatLinear ? FLOAT_FORMATS : HALF_FORMATS)[components];
}

async function resource(id, meta) {
  if (resources.has(id)) return resources.get(id);
  const data = new Float32Array(await (await fetch(`/resource/${id}`)).arrayBuffer());
  const tex = gl.createTexture();
  let entry;
  if (meta.kind === "cube") {
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
    const [internal, format] = floatFormat(3);
    let offset = 0;
    for (let level = 0; level < meta.levels; level++) {
      const s = Math.max(1, meta.size >> level);
      for (let face = 0; face < 6; face++) {
        const n = s * s * 3;
        gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, level, internal, s, s, 0, format, gl.FLOAT,
                      data.subarray(offset, offset + n));
        offset += n;
      }
    }
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, meta.levels - 1);
    entry = { texture: tex, target: gl.TEXTURE_CUBE_MAP,
              sampler: samplerObject(gl.LINEAR_MIPMAP_LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false) };
  } else {
    gl.bindTexture(gl.TEXTURE_2D, tex);
    const [internal, format] = floatFormat(meta.components);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    // Every level as the preview built it (the server sends its mip chain).
    let offset = 0;
    const levels = meta.levels || 1;
    for (let level = 0; level < levels; level++) {
      const w = Math.max(1, meta.width >> level), h = Math.max(1, meta.height >> level);
      const n = w * h * meta.components;
      gl.texImage2D(gl.TEXTURE_2D, level, internal, w, h, 0, format, gl.FLOAT, data.subarray(offset, offset + n));
      offset += n;
    }
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, levels - 1);
    entry = { texture: tex, target: gl.TEXTURE_2D,
              sampler: samplerObject(meta.min, meta.mag, meta.wrap_s, meta.wrap_t, false) };
  }
  resources.set(id, entry);
  return entry;
}

async function mesh(id, attributes) {
  if (!meshes.has(id)) {
    const buf = await (await fetch(`/mesh/${id}`)).arrayBuffer();
    const [vlen, ilen] = new Uint32Array(buf, 0, 2);
    const vbo = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, vbo);
    gl.bufferData(gl.ARRAY_BUFFER, new Uint8Array(buf, 8, vlen), gl.STATIC_DRAW);
    const ibo = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint8Array(buf, 8 + vlen, ilen), gl.STATIC_DRAW);
    const stride = attributes.reduce((s, [, n]) => s + n * 4, 0);
    meshes.set(id, { vbo, ibo, count: ilen / 4, stride, vaos: new Map() });
  }
  return meshes.get(id);
}

function vao(m, prog, attributes) {
  if (!m.vaos.has(prog)) {
    const v = gl.createVertexArray();
    gl.bindVertexArray(v);
    gl.bindBuffer(gl.ARRAY_BUFFER, m.vbo);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, m.ibo);
    let offset = 0;
    for (const [name, n] of attributes) {
      const loc = gl.getAttribLocation(prog.program, name);
      if (loc >= 0) {
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, n, gl.FLOAT, false, m.stride, offset);
      }
      offset += n * 4;
    }
    gl.bindVertexArray(null);
    m.vaos.set(prog, v);
  }
  return m.vaos.get(prog);
}

// Placeholders for samplers a plan does not bind (every sampler needs a unit of its own type).
function placeholders() {
  const white = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, white);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 1, 1, 0, gl.RGBA, gl.FLOAT, new Float32Array([1, 1, 1, 1]));
  const cube = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
  for (let f = 0; f < 6; f++) {
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, gl.RGBA32F, 1, 1, 0, gl.RGBA, gl.FLOAT, new Float32Array(4));
  }
  const depth = depthTexture([1, 1], 24);
  const nearest = samplerObject(gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false);
  return {
    [gl.SAMPLER_2D]: { texture: white, target: gl.TEXTURE_2D, sampler: nearest },
    [gl.SAMPLER_CUBE]: { texture: cube, target: gl.TEXTURE_CUBE_MAP, sampler: nearest },
    [gl.SAMPLER_2D_SHADOW]: { texture: depth.texture, target: gl.TEXTURE_2D,
                              sampler: samplerObject(gl.LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, true) },
  };
}

// ---- targets ---------------------------------------------------------------------------------
function depthTexture(size, bits) {
  const t = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, t);
  const [internal, type] = bits === 16 ? [gl.DEPTH_COMPONENT16, gl.UNSIGNED_SHORT] :
    [gl.DEPTH_COMPONENT24, gl.UNSIGNED_INT];
  gl.texImage2D(gl.TEXTURE_2D, 0, internal, size[0], size[1], 0, gl.DEPTH_COMPONENT, type, null);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, t, 0);
  gl.drawBuffers([gl.NONE]);
  gl.readBuffer(gl.NONE);
  return { texture: t, fbo, size: size.join("x") + "/" + bits };
}

let shadowTargets = {};
let forwardTarget = null;

function shadowTarget(kind, spec) {
  const key = spec.size.join("x") + "/" + (spec.depth_bits || 24);
  if (!shadowTargets[kind] || shadowTargets[kind].size !== key) {
    shadowTargets[kind] = depthTexture(spec.size, spec.depth_bits || 24);
  }
  return shadowTargets[kind];
}

// URP's CopyColor and CopyDepth before the first transparent draw that reads the scene
// (_CameraOpaqueTexture: bilinear colour, _CameraDepthTexture: point depth), as the preview does.
let sceneCopy = null;
function copyScene(target) {
  const { w, h } = target;
  if (!sceneCopy || sceneCopy.w !== w || sceneCopy.h !== h) {
    const color = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, color);
    gl.texStorage2D(gl.TEXTURE_2D, 1, target.internal, w, h);
    const depth = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, depth);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.DEPTH_COMPONENT24, w, h);
    const fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, color, 0);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, depth, 0);
    const linear = extFloatLinear || target.internal !== gl.RGBA32F ? gl.LINEAR : gl.NEAREST;
    sceneCopy = { w, h, fbo,
                  colorEntry: { texture: color, target: gl.TEXTURE_2D,
                                sampler: samplerObject(linear, linear, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false) },
                  depthEntry: { texture: depth, target: gl.TEXTURE_2D,
                                sampler: samplerObject(gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false) } };
  }
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.fbo);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, sceneCopy.fbo);
  gl.blitFramebuffer(0, 0, w, h, 0, 0, w, h, gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.fbo);
}

function hdrTarget(w, h) {
  if (forwardTarget && forwardTarget.w === w && forwardTarget.h === h) return forwardTarget;
  // Blending needs EXT_float_blend on a float32 target; without it, a half-float one.
  const color = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, color);
  const internal = extFloatBlend ? gl.RGBA32F : gl.RGBA16F;
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, w, h);
  const depth = gl.createRenderbuffer();
  gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
  gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, w, h);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, color, 0);
  gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
  forwardTarget = { fbo, color, w, h, internal };
  return forwardTarget;
}

// ---- tone map (a port of render/tonemap.py; its constants arrive from the server) -------------
const TONEMAP_VS = `#version 300 es
in vec2 p;
void main() { gl_Position = vec4(p, 0.0, 1.0); }`;
const TONEMAP_FS = `#version 300 es
precision highp float;
precision highp int;
uniform sampler2D hdr;
uniform float exposure;
uniform int mode;  // 0 aces, 1 neutral, 2 none
uniform mat3 SRGB_TO_AP0, AP0_TO_AP1, AP1_TO_XYZ, XYZ_TO_AP1, D60_TO_D65, XYZ_TO_REC709;
uniform vec3 AP1_RGB2Y;
uniform float GLOW_GAIN, GLOW_MID, RED_SCALE, RED_PIVOT, RED_HUE, RED_WIDTH, RRT_SAT, ODT_SAT, DIM_GAMMA;
out vec4 color;

vec3 aces(vec3 rgb) {
  vec3 a = SRGB_TO_AP0 * rgb;
  float mn = min(a.r, min(a.g, a.b)), mx = max(a.r, max(a.g, a.b));
  float sat = (max(mx, 1e-4) - max(mn, 1e-4)) / max(mx, 1e-2);
  float chroma = sqrt(max(a.b * (a.b - a.g) + a.g * (a.g - a.r) + a.r * (a.r - a.b), 0.0));
  float yc = (a.b + a.g + a.r + 1.75 * chroma) / 3.0;
  float t = max(1.0 - abs((sat - 0.4) / 0.2 / 2.0), 0.0);
  float s = (1.0 + sign((sat - 0.4) / 0.2) * (1.0 - t * t)) / 2.0;
  float gain = GLOW_GAIN * s;
  float glow = yc <= 2.0 / 3.0 * GLOW_MID ? gain : (yc >= 2.0 * GLOW_MID ? 0.0 : gain * (GLOW_MID / max(yc, 1e-10) - 0.5));
  a *= 1.0 + glow;
  float hue = 0.0;
  if (!(a.r == a.g && a.g == a.b)) hue = degrees(atan(sqrt(3.0) * (a.g - a.b), 2.0 * a.r - a.g - a.b));
  if (hue < 0.0) hue += 360.0;
  float centred = hue - RED_HUE;
  centred = centred < -180.0 ? centred + 360.0 : (centred > 180.0 ? centred - 360.0 : centred);
  float hw = clamp(1.0 - abs(2.0 * centred / RED_WIDTH), 0.0, 1.0);
  hw = hw * hw * (3.0 - 2.0 * hw);
  hw = hw * hw;
  a.r = a.r + hw * sat * (RED_PIVOT - a.r) * (1.0 - RED_SCALE);
  vec3 cg = max(AP0_TO_AP1 * a, 0.0);
  float lum = dot(cg, AP1_RGB2Y);
  cg = lum + (cg - lum) * RRT_SAT;
  vec3 post = (cg * (2.785085 * cg + 0.107772)) / (cg * (2.936045 * cg + 0.887122) + 0.806889);
  vec3 xyz = AP1_TO_XYZ * post;
  float div = max(xyz.x + xyz.y + xyz.z, 1e-4);
  float cx = xyz.x / div, cy = xyz.y / div;
  float bigY = pow(clamp(xyz.y, 0.0, 65504.0), DIM_GAMMA);
  float m = bigY / max(cy, 1e-4);
  xyz = vec3(cx * m, bigY, (1.0 - cx - cy) * m);
  vec3 lin = XYZ_TO_AP1 * xyz;
  lum = dot(lin, AP1_RGB2Y);
  lin = lum + (lin - lum) * ODT_SAT;
  return clamp(XYZ_TO_REC709 * (D60_TO_D65 * (AP1_TO_XYZ * lin)), 0.0, 1.0);
}

vec3 neutral(vec3 c) {
  c = max(c, 0.0);
  const float start = 0.8 - 0.04, desat = 0.15;
  float lo = min(c.r, min(c.g, c.b));
  float offset = lo < 0.08 ? lo - 6.25 * lo * lo : 0.04;
  c -= offset;
  float peak = max(c.r, max(c.g, c.b));
  if (peak < start) return clamp(c, 0.0, 1.0);
  float d = 1.0 - start;
  float newPeak = 1.0 - d * d / (peak + d - start);
  vec3 scaled = c * (newPeak / max(peak, 1e-12));
  float g = 1.0 - 1.0 / (desat * (peak - newPeak) + 1.0);
  return clamp(scaled * (1.0 - g) + newPeak * g, 0.0, 1.0);
}

vec3 srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, 12.92 * c, lessThanEqual(c, vec3(0.0031308)));
}

void main() {
  vec3 c = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb;
  if (any(isnan(c)) || any(isinf(c))) { color = vec4(1.0, 0.0, 1.0, 1.0); return; }
  c *= exposure;
  vec3 mapped = mode == 0 ? aces(c) : (mode == 1 ? neutral(c) : clamp(c, 0.0, 1.0));
  color = vec4(srgb(mapped), 1.0);
}`;

let tonemapProgram = null;
let triangle = null;

function setupTonemap(constants) {
  tonemapProgram = link(TONEMAP_VS, TONEMAP_FS, "tone map");
  gl.useProgram(tonemapProgram.program);
  const colMajor = (rows) => new Float32Array([0, 1, 2].flatMap((c) => rows.map((r) => r[c])));
  const mats = { SRGB_TO_AP0: "srgb_to_ap0", AP0_TO_AP1: "ap0_to_ap1", AP1_TO_XYZ: "ap1_to_xyz",
                 XYZ_TO_AP1: "xyz_to_ap1", D60_TO_D65: "d60_to_d65", XYZ_TO_REC709: "xyz_to_rec709" };
  for (const [u, k] of Object.entries(mats)) {
    gl.uniformMatrix3fv(tonemapProgram.uniforms.get(u).loc, false, colMajor(constants[k]));
  }
  gl.uniform3fv(tonemapProgram.uniforms.get("AP1_RGB2Y").loc, new Float32Array(constants.ap1_rgb2y));
  const scalars = { GLOW_GAIN: "glow_gain", GLOW_MID: "glow_mid", RED_SCALE: "red_scale", RED_PIVOT: "red_pivot",
                    RED_HUE: "red_hue", RED_WIDTH: "red_width", RRT_SAT: "rrt_sat", ODT_SAT: "odt_sat",
                    DIM_GAMMA: "dim_surround_gamma" };
  for (const [u, k] of Object.entries(scalars)) {
    const loc = tonemapProgram.uniforms.get(u);
    if (loc) gl.uniform1f(loc.loc, constants[k]);
  }
  triangle = gl.createVertexArray();
  gl.bindVertexArray(triangle);
  const vbo = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, vbo);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
  const loc = gl.getAttribLocation(tonemapProgram.program, "p");
  gl.enableVertexAttribArray(loc);
  gl.vertexAttribPointer(loc, 2, gl.FLOAT, false, 0, 0);
  gl.bindVertexArray(null);
}

// ---- drawing a plan --------------------------------------------------------------------------
const BLEND = { One: "ONE", Zero: "ZERO", SrcColor: "SRC_COLOR", SrcAlpha: "SRC_ALPHA", DstColor: "DST_COLOR",
                DstAlpha: "DST_ALPHA", OneMinusSrcColor: "ONE_MINUS_SRC_COLOR",
                OneMinusSrcAlpha: "ONE_MINUS_SRC_ALPHA", OneMinusDstColor: "ONE_MINUS_DST_COLOR",
                OneMinusDstAlpha: "ONE_MINUS_DST_ALPHA" };
let defaults = null;
let prepared = null;  // {plan, programs, meshes, textures} ready to draw

async function prepare(plan) {
  const progs = {};
  for (const d of plan.draws) progs[d.program] = await programFor(d.program);
  const ms = {};
  for (const d of plan.draws) if (d.mesh) ms[d.mesh] = await mesh(d.mesh, plan.attributes);
  const res = {};
  for (const d of plan.draws) {
    for (const id of Object.values(d.textures)) {
      if (!id.startsWith("shadow:") && !id.startsWith("scene:") && !(id in res)) {
        res[id] = await resource(id, plan.resources[id]);
      }
    }
  }
  return { plan, progs, meshes: ms, res };
}

function cull(mode) {
  if (mode === "off") { gl.disable(gl.CULL_FACE); return; }
  gl.enable(gl.CULL_FACE);
  gl.cullFace(mode === "back" ? gl.BACK : gl.FRONT);
}

function bindTextures(prog, d, shadows) {
  let unit = 0;
  for (const name of prog.samplers) {
    const u = prog.uniforms.get(name);
    const id = d.textures[name];
    let entry = null;
    if (id && id.startsWith("shadow:")) {
      const [, kind, raw] = id.split(":");
      const t = shadows[kind === "main" ? "main_shadow" : "additional_shadow"];
      if (t) {
        entry = { texture: t.texture, target: gl.TEXTURE_2D,
                  sampler: raw ? samplerObject(gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false) :
                    samplerObject(gl.LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, true) };
      }
    } else if (id && id.startsWith("scene:")) {
      entry = sceneCopy && (id === "scene:color" ? sceneCopy.colorEntry : sceneCopy.depthEntry);
    } else if (id) {
      entry = prepared.res[id];
    }
    entry = entry || defaults[u.type] || defaults[gl.SAMPLER_2D];
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(entry.target, entry.texture);
    gl.bindSampler(unit, entry.sampler);
    gl.uniform1i(u.loc, unit);
    unit++;
  }
  return unit;
}

// A full-screen triangle for a program whose only attribute is "in vec2 p" (the sky), per program.
const fullscreenVaos = new Map();
function fullscreenVao(prog) {
  if (!fullscreenVaos.has(prog)) {
    const v = gl.createVertexArray();
    gl.bindVertexArray(v);
    const vbo = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, vbo);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
    const loc = gl.getAttribLocation(prog.program, "p");
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, 2, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
    fullscreenVaos.set(prog, v);
  }
  return fullscreenVaos.get(prog);
}

function drawOne(d, shadows) {
  const prog = prepared.progs[d.program];
  gl.useProgram(prog.program);
  setUniforms(prog, d.uniforms);
  const units = bindTextures(prog, d, shadows);
  cull(d.cull);
  gl.viewport(...d.viewport);
  if (d.depth_test === false) gl.disable(gl.DEPTH_TEST);
  if (d.fullscreen) {
    gl.bindVertexArray(fullscreenVao(prog));
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  } else {
    const m = prepared.meshes[d.mesh];
    gl.bindVertexArray(vao(m, prog, prepared.plan.attributes));
    gl.drawElements(gl.TRIANGLES, m.count, gl.UNSIGNED_INT, 0);
  }
  gl.bindVertexArray(null);
  if (d.depth_test === false) gl.enable(gl.DEPTH_TEST);
  for (let i = 0; i < units; i++) gl.bindSampler(i, null);
}

function drawFrame() {
  const plan = prepared.plan;
  const shadows = {};
  gl.enable(gl.DEPTH_TEST);
  gl.depthFunc(gl.LESS);
  gl.disable(gl.BLEND);
  for (const kind of ["main_shadow", "additional_shadow"]) {
    if (!plan[kind]) continue;
    const t = shadowTarget(kind, plan[kind]);
    shadows[kind] = t;
    // Unbind the map from every unit before rendering into it (a feedback loop otherwise).
    for (let i = 0; i < 16; i++) { gl.activeTexture(gl.TEXTURE0 + i); gl.bindTexture(gl.TEXTURE_2D, null); }
    gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
    gl.viewport(0, 0, plan[kind].size[0], plan[kind].size[1]);
    gl.depthMask(true);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    for (const d of plan.draws) if (d.target === kind) drawOne(d, {});
  }
  const [w, h] = plan.size;
  const target = hdrTarget(w, h);
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.fbo);
  gl.viewport(0, 0, w, h);
  gl.depthMask(true);
  gl.clearColor(plan.background[0], plan.background[1], plan.background[2], 1.0);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  for (const d of plan.draws) {
    if (d.target !== "forward") continue;
    if (d.copy_scene_before) copyScene(target);
    if (d.blend) {
      gl.enable(gl.BLEND);
      gl.blendFunc(gl[BLEND[d.blend[0]]], gl[BLEND[d.blend[1]]]);
    } else {
      gl.disable(gl.BLEND);
    }
    gl.depthMask(d.zwrite);
    drawOne(d, shadows);
  }
  gl.disable(gl.BLEND);
  gl.disable(gl.CULL_FACE);
  gl.disable(gl.DEPTH_TEST);
  gl.depthMask(true);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.viewport(0, 0, canvas.width, canvas.height);
  gl.useProgram(tonemapProgram.program);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, target.color);
  gl.bindSampler(0, samplerObject(gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE, false));
  gl.uniform1i(tonemapProgram.uniforms.get("hdr").loc, 0);
  gl.uniform1f(tonemapProgram.uniforms.get("exposure").loc, plan.exposure);
  gl.uniform1i(tonemapProgram.uniforms.get("mode").loc, { aces: 0, neutral: 1 }[plan.tonemap] ?? 2);
  gl.bindVertexArray(triangle);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.bindVertexArray(null);
  gl.bindSampler(0, null);
  const err = gl.getError();
  if (err !== gl.NO_ERROR) hook.errors.push(`WebGL error 0x${err.toString(16)} while drawing`);
  hook.frames++;
}

// Redraw the current plan n times, waiting for the GPU each time (readPixels): ms per frame.
hook.benchmark = (n) => {
  const px = new Uint8Array(4);
  drawFrame(); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const start = performance.now();
  for (let i = 0; i < n; i++) { drawFrame(); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); }
  return (performance.now() - start) / n;
};

// ---- the session: controls, socket ----------------------------------------------------------
let session = null;
let socket = null;
const view = { type: "view", graph: 0, scene: 0, camera: null, light_direction: null, light_scale: [], values: {},
               options: {}, size: [SIZE, SIZE], seq: 0 };
let inFlight = false;
let pending = false;
let savedAt = null;

function send(msg) { socket.send(JSON.stringify(msg)); }

function requestPlan() {
  if (inFlight) { pending = true; return; }
  inFlight = true;
  view.seq++;
  send(view);
}
hook.setView = (changes) => { Object.assign(view, changes); requestPlan(); };
hook.view = view;
hook.markSave = () => { savedAt = performance.now(); };

async function onPlan(msg) {
  const planStart = performance.now();
  try {
    prepared = await prepare(msg.plan);
    const drawStart = performance.now();
    hook.prepareMs = drawStart - planStart;
    drawFrame();
    // Wait for the GPU (a one-pixel read): the frame is on the canvas when the timings say so.
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    hook.drawMs = performance.now() - drawStart;
  } catch (e) {
    showError({ message: String(e.message || e) });
    return;
  }
  onScene(msg.scene);
  hook.plan = msg.plan;
  hook.plans++;
  hook.frameMs = performance.now() - planStart;
  if (hook.firstFrameMs === null) hook.firstFrameMs = performance.now() - t0;
  if (msg.reload && savedAt !== null) { hook.saveToFrameMs = performance.now() - savedAt; savedAt = null; }
  hook.lastError = null;
  errorEl.style.display = "none";
  statusEl.textContent = `${session.graphs[msg.graph]} · ${msg.plan.draws.length} draws · plan ${msg.plan_ms} ms` +
    ` · variant [${msg.plan.keywords.join(" ")}]`;
  buildPanel(msg.panel, msg.textures);
  buildOptions(msg.plan.model ? msg.plan.model.model : "", msg.options || []);
  document.getElementById("notes").textContent = msg.plan.not_drawn.length ?
    "not drawn by the page: " + msg.plan.not_drawn.join(", ") : "";
  hook.ready = true;
}

function showError(msg) {
  hook.lastError = msg;
  const where = msg.file ? `${msg.file}:${msg.line}:${msg.col}: ` : "";
  errorEl.textContent = `${where}error: ${msg.message}${msg.hint ? ` (${msg.hint})` : ""}`;
  errorEl.style.display = "block";
  statusEl.textContent = "compile error: the last good material stays drawn";
}

let panelKey = "";
let textureChoices = [];
function buildPanel(items, textures) {
  textureChoices = textures || [];
  const key = JSON.stringify([items.map((i) => [i.name, i.type, i.range, i.entries]), textureChoices]);
  if (key === panelKey) return;
  panelKey = key;
  const root = document.getElementById("panel");
  root.textContent = "";
  for (const item of items) {
    const label = document.createElement("label");
    const name = document.createElement("span");
    name.className = "name"; name.textContent = item.name; name.title = item.name;
    label.appendChild(name);
    const set = (v) => { view.values[item.name] = v; requestPlan(); };
    if (item.type === "range" || item.type === "float" || item.type === "int") {
      const lo = item.range ? item.range[0] : 0, hi = item.range ? item.range[1] : Math.max(1, 4 * Math.abs(item.default));
      const slider = document.createElement("input");
      slider.type = "range"; slider.min = lo; slider.max = hi; slider.step = item.type === "int" ? 1 : (hi - lo) / 1000;
      slider.value = item.default; slider.dataset.property = item.name;
      const num = document.createElement("input");
      num.type = "number"; num.value = item.default; num.step = "any";
      slider.oninput = () => { num.value = slider.value; set(slider.value); };
      num.onchange = () => { slider.value = num.value; set(num.value); };
      label.append(slider, num);
    } else if (item.type === "color") {
      const c = document.createElement("input");
      c.type = "color"; c.dataset.property = item.name;
      const d = item.default;
      c.value = "#" + d.slice(0, 3).map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255).toString(16).padStart(2, "0")).join("");
      c.oninput = () => {
        const v = [1, 3, 5].map((i) => parseInt(c.value.slice(i, i + 2), 16) / 255);
        set([...v, d[3] ?? 1].join(","));
      };
      label.append(c);
    } else if (item.type === "vector") {
      const inputs = item.default.map((x) => { const n = document.createElement("input"); n.type = "number"; n.step = "any"; n.value = x; return n; });
      for (const n of inputs) { n.onchange = () => set(inputs.map((i) => i.value).join(",")); label.append(n); }
    } else if (item.type === "toggle") {
      const cb = document.createElement("input");
      cb.type = "checkbox"; cb.checked = !!item.default; cb.dataset.property = item.name;
      cb.onchange = () => set(cb.checked ? "on" : "off");
      label.append(cb);
    } else if (item.type === "enum") {
      const sel = document.createElement("select");
      sel.dataset.property = item.name;
      for (const e of item.entries) { const o = document.createElement("option"); o.textContent = e; sel.append(o); }
      sel.value = item.default;
      sel.onchange = () => set(sel.value);
      label.append(sel);
    } else if (item.type === "texture2d") {
      // A texture slot: the graph's default, or an image beside the graph's own textures.
      const sel = document.createElement("select");
      sel.dataset.property = item.name;
      const first = document.createElement("option");
      first.value = ""; first.textContent = `(graph: ${item.default})`;
      sel.append(first);
      for (const t of textureChoices) { const o = document.createElement("option"); o.value = t; o.textContent = t; sel.append(o); }
      sel.onchange = () => { if (sel.value) set(sel.value); else { delete view.values[item.name]; requestPlan(); } };
      label.append(sel);
    } else {
      const t = document.createElement("span");
      t.className = "note"; t.textContent = `${item.type}: ${item.default}`;
      label.append(t);
    }
    root.append(label);
  }
}

// The lighting model's options: a choice per option (checkboxes for a set such as hair lobes).
// A change asks for the graph compiled with it; the file changes only with "Copy values to YAML".
let optionsKey = "";
function buildOptions(model, items) {
  const key = JSON.stringify([model, items]);
  if (key === optionsKey) return;
  optionsKey = key;
  const root = document.getElementById("model");
  root.textContent = "";
  const title = document.createElement("label");
  title.innerHTML = '<span class="name">model</span>';
  title.append(model);
  root.append(title);
  for (const item of items) {
    const label = document.createElement("label");
    label.title = item.doc;
    const name = document.createElement("span");
    name.className = "name"; name.textContent = item.name;
    label.appendChild(name);
    const set = (v) => { view.options[item.name] = v; requestPlan(); };
    if (item.multi) {
      const boxes = item.choices.map((c) => {
        const cb = document.createElement("input");
        cb.type = "checkbox"; cb.checked = item.value.includes(c); cb.dataset.option = item.name; cb.dataset.value = c;
        const l = document.createElement("span"); l.textContent = c;
        label.append(cb, l);
        return cb;
      });
      for (const cb of boxes) cb.onchange = () => set(boxes.filter((b) => b.checked).map((b) => b.dataset.value));
    } else {
      const sel = document.createElement("select");
      sel.dataset.option = item.name;
      for (const c of item.choices) { const o = document.createElement("option"); o.textContent = c; sel.append(o); }
      sel.value = item.value;
      sel.onchange = () => set(sel.value);
      label.append(sel);
    }
    root.append(label);
  }
}

let litScene = -1;  // the scene whose lights and camera the controls show
function buildLights(info) {
  litScene = info.index;
  const root = document.getElementById("lights");
  root.textContent = "";
  info.lights.forEach((lt, i) => {
    const label = document.createElement("label");
    const name = document.createElement("span");
    name.className = "name"; name.textContent = `${lt.main ? "main " : ""}${lt.type} ×`;
    const s = document.createElement("input");
    s.type = "range"; s.min = 0; s.max = 4; s.step = 0.01; s.value = 1; s.dataset.light = i;
    s.oninput = () => { view.light_scale[i] = parseFloat(s.value); requestPlan(); };
    label.append(name, s);
    root.append(label);
    if (lt.main) {
      const d = lt.direction;
      const az = Math.atan2(d[0], d[2]) * 180 / Math.PI, el = Math.asin(-d[1]) * 180 / Math.PI;
      for (const [what, value, lo, hi] of [["azimuth", az, -180, 180], ["elevation", el, -89, 89]]) {
        const l = document.createElement("label");
        const n = document.createElement("span"); n.className = "name"; n.textContent = `light ${what}`;
        const r = document.createElement("input");
        r.type = "range"; r.min = lo; r.max = hi; r.step = 0.5; r.value = value; r.dataset.lightAngle = what;
        r.oninput = () => {
          const a = parseFloat(root.querySelector("[data-light-angle=azimuth]").value) * Math.PI / 180;
          const e = parseFloat(root.querySelector("[data-light-angle=elevation]").value) * Math.PI / 180;
          view.light_direction = [Math.cos(e) * Math.sin(a), -Math.sin(e), Math.cos(e) * Math.cos(a)];
          requestPlan();
        };
        l.append(n, r);
        root.append(l);
      }
    }
  });
  view.light_scale = info.lights.map(() => 1);
}

// Orbit (drag), pan (shift- or right-drag), zoom (wheel) around the scene camera's target.
let resetOrbit = null;
function setupOrbit() {
  let cam0 = session.camera;
  let orbit = null;
  const reset = (camera) => {
    if (camera) cam0 = camera;
    const off = [0, 1, 2].map((i) => cam0.position[i] - cam0.target[i]);
    const r = Math.hypot(...off);
    orbit = { target: [...cam0.target], r, yaw: Math.atan2(off[0], off[2]), pitch: Math.asin(off[1] / r) };
  };
  reset();
  resetOrbit = reset;
  const apply = () => {
    const { target, r, yaw, pitch } = orbit;
    const pos = [target[0] + r * Math.cos(pitch) * Math.sin(yaw), target[1] + r * Math.sin(pitch),
                 target[2] + r * Math.cos(pitch) * Math.cos(yaw)];
    view.camera = { position: pos, target: [...target], fov: cam0.fov };
    requestPlan();
  };
  let drag = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
                                                   canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const k = orbit.r * 0.002;
      const right = [Math.cos(orbit.yaw), 0, -Math.sin(orbit.yaw)];
      const up = [-Math.sin(orbit.pitch) * Math.sin(orbit.yaw), Math.cos(orbit.pitch), -Math.sin(orbit.pitch) * Math.cos(orbit.yaw)];
      for (let i = 0; i < 3; i++) orbit.target[i] += (-dx * right[i] + dy * up[i]) * k;
    } else {
      orbit.yaw -= dx * 0.01;
      orbit.pitch = Math.max(-1.5, Math.min(1.5, orbit.pitch + dy * 0.01));
    }
    apply();
  });
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); orbit.r *= Math.exp(e.deltaY * 0.001); apply(); },
                          { passive: false });
  document.getElementById("reset").onclick = () => { reset(); view.camera = null; requestPlan(); };
}

function onScene(info) {
  if (info.index === litScene) return;
  buildLights(info);
  resetOrbit(info.camera);
}

async function start() {
  session = await (await fetch("/api/session")).json();
  setupTonemap(session.tonemap_constants);
  defaults = placeholders();
  const sel = document.getElementById("graph");
  session.graphs.forEach((g, i) => { const o = document.createElement("option"); o.value = i; o.textContent = g; sel.append(o); });
  sel.onchange = () => {
    Object.assign(view, { graph: parseInt(sel.value, 10), values: {}, options: {} });
    panelKey = ""; requestPlan();
  };
  const scenes = document.getElementById("scene");
  session.scenes.forEach((name, i) => { const o = document.createElement("option"); o.value = i; o.textContent = name; scenes.append(o); });
  scenes.onchange = () => {
    Object.assign(view, { scene: parseInt(scenes.value, 10), camera: null, light_direction: null, light_scale: [] });
    requestPlan();
  };
  buildLights(session);
  setupOrbit();
  document.getElementById("write").onclick = () => send({ type: "write_defaults", graph: view.graph, values: view.values,
                                                                      options: view.options });
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.onopen = () => requestPlan();
  socket.onmessage = async (ev) => {
    const msg = JSON.parse(ev.data);
    // Answers to the view in flight (not reloads, not write_defaults answers) free the next one.
    const answered = !msg.reload && msg.type !== "written" && msg.for !== "write_defaults";
    if (msg.type === "plan") await onPlan(msg);
    else if (msg.type === "error") showError(msg);
    else if (msg.type === "written") {
      statusEl.textContent = `wrote ${[...msg.properties, ...msg.options.map((o) => `option ${o}`)].join(", ")} to ${msg.file}`;
    }
    if (answered) {
      inFlight = false;
      if (pending) { pending = false; requestPlan(); }
    }
  };
}

start().catch((e) => { hook.errors.push(String(e.message || e)); showError({ message: String(e.message || e) }); });
