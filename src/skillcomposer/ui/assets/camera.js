// Runs once when the camera component mounts (`element` is its root). Counts frames actually decoded and drawn
// (an <img> fires `load` per new src) and shows frames per second over the image. The count is also on
// window.__scFrames so a browser test can measure what the page draws, not what the server sends.
// Each frame's JPEG starts with a comment "sc n=<frame> m=<missed> d=<detail>" (ui/streamer.py): gaps in n are
// frames the server rendered that this page never drew, m counts ticks the server could not render in time.
window.__scFrames = window.__scFrames || 0;
window.__scFrameTimes = window.__scFrameTimes || [];  // performance.now() of recent drawn frames
window.__scFrameInfo = window.__scFrameInfo || [];  // {t, n, m, d} of recent drawn frames, when tagged
const JPEG_URI = "data:image/jpeg;base64,";
function frameTag(src) {
  if (!src.startsWith(JPEG_URI)) return null;
  let head;
  try { head = atob(src.substr(JPEG_URI.length, 96)); } catch (e) { return null; }
  if (head.charCodeAt(2) !== 0xff || head.charCodeAt(3) !== 0xfe) return null;
  const len = (head.charCodeAt(4) << 8) | head.charCodeAt(5);
  const m = /^sc n=(\d+) m=(\d+) d=(\w+)/.exec(head.substr(6, len - 2));
  return m ? { n: Number(m[1]), m: Number(m[2]), d: m[3] } : null;
}
let recent = [];
let detail = "";  // the detail of the last drawn frame, shown beside the fps: a step down is not hidden
element.addEventListener("load", (ev) => {
  if (!ev.target || !ev.target.classList || !ev.target.classList.contains("sc-camimg")) return;
  const src = ev.target.src;
  if (src.startsWith("data:image/svg")) return;
  window.__scFrames += 1;
  const now = performance.now();
  window.__scFrameTimes.push(now);
  if (window.__scFrameTimes.length > 5000) window.__scFrameTimes.splice(0, 1000);
  const tag = frameTag(src);
  if (tag) {
    detail = tag.d;
    window.__scFrameInfo.push({ t: now, ...tag });
    if (window.__scFrameInfo.length > 5000) window.__scFrameInfo.splice(0, 1000);
  }
  recent.push(now);
  while (recent.length && now - recent[0] > 2000) recent.shift();
}, true);
setInterval(() => {
  const now = performance.now();
  while (recent.length && now - recent[0] > 2000) recent.shift();
  const fps = recent.length > 1 ? (recent.length - 1) * 1000 / (recent[recent.length - 1] - recent[0]) : 0;
  const idle = !recent.length || now - recent[recent.length - 1] > 500;
  const shown = detail && detail !== "full" ? ` · ${detail} meshes` : "";
  element.style.setProperty("--sc-fps", idle ? '"idle"' : `"${fps.toFixed(0)} fps${shown}"`);
}, 500);
