// a minimal DOM to run the page's script headless: canvas calls are recorded, not drawn
const calls = [];
const ctx2d = new Proxy({ measureText: t => ({ width: 6 * String(t).length }) }, { get: (t, k) => (k in t ? t[k] : (...a) => { calls.push(k); }), set: (t, k, v) => { t[k] = v; return true; } });
const el = () => ({ getContext: () => ctx2d, addEventListener() {}, getBoundingClientRect: () => ({ top: 0, left: 0 }), style: {}, clientWidth: 800, clientHeight: 600, width: 310, height: 200, textContent: "", innerHTML: "", value: "1", max: 0 });
const els = {};
global.document = { getElementById: id => (els[id] = els[id] || el()), addEventListener() {} };
global.window = { addEventListener() {} };
global.devicePixelRatio = 1;
global.requestAnimationFrame = () => {};
global.Path2D = class { rect() { calls.push("rect"); } };
require(process.argv[2]);
const r = window.gvdeployReplay;
r.go(r.frames - 1);
console.log("frames", r.frames, "agents", r.agents, "draw calls", calls.length, "time", els.time.textContent);
