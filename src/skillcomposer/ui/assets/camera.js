// Runs once when the camera component mounts (`element` is its root). Counts frames actually decoded and drawn
// and shows frames per second over the image. The count is also on window.__scFrames so a browser test can
// measure what the page draws, not what the server sends.
// Each frame's JPEG starts with a comment "sc n=<frame> m=<missed> d=<detail>" (ui/streamer.py): gaps in n are
// frames the server rendered that this page never drew, m counts grid slots the server could not render in time.
// Frames come one of two ways. The server's first value is a placeholder whose fragment names this tab's direct
// stream (ui/camera_route.py): read with fetch(), each frame a 4-byte length and a JPEG, decoded from the bytes
// (ImageDecoder, else createImageBitmap) and drawn on the canvas over the <img>: no base64, no Gradio message, no
// blob URL for the browser process to serve and no image tiles to raster per frame. Until that stream is read
// (or if it ends), frames come as data URIs into the <img> through Gradio's own stream, as before.
window.__scFrames = window.__scFrames || 0;
window.__scFrameTimes = window.__scFrameTimes || [];  // performance.now() of recent drawn frames
window.__scFrameInfo = window.__scFrameInfo || [];  // {t, n, m, d} of recent drawn frames, when tagged
window.__scStream = window.__scStream || "";  // "direct" while frames come by the direct stream
const JPEG_URI = "data:image/jpeg;base64,";
const LINK = "#sc-stream=";
function parseTag(head) {  // head: the first bytes of a JPEG, as a string of char codes
  if (head.charCodeAt(2) !== 0xff || head.charCodeAt(3) !== 0xfe) return null;
  const len = (head.charCodeAt(4) << 8) | head.charCodeAt(5);
  const m = /^sc n=(\d+) m=(\d+) d=(\w+)/.exec(head.substr(6, len - 2));
  return m ? { n: Number(m[1]), m: Number(m[2]), d: m[3] } : null;
}
function frameTag(src) {
  if (!src.startsWith(JPEG_URI)) return null;
  let head;
  try { head = atob(src.substr(JPEG_URI.length, 96)); } catch (e) { return null; }
  return parseTag(head);
}
function camCanvas() { return element.querySelector("canvas.sc-camcanvas"); }
async function decodeJpeg(bytes) {  // an image drawImage takes; close() it after
  if (typeof ImageDecoder !== "undefined") {
    const decoder = new ImageDecoder({ data: bytes, type: "image/jpeg" });
    try { return (await decoder.decode()).image; } finally { decoder.close(); }
  }
  return createImageBitmap(new Blob([bytes], { type: "image/jpeg" }));
}
let newest = null;  // the latest frame not yet decoded: one that a newer one overtakes is never decoded
let drawing = false;
async function drawFrames() {
  drawing = true;
  try {
    while (newest) {
      const bytes = newest;
      newest = null;
      let image;
      try { image = await decodeJpeg(bytes); } catch (e) { continue; }
      const canvas = camCanvas();
      if (canvas) {
        canvas.getContext("2d", { alpha: false }).drawImage(image, 0, 0, canvas.width, canvas.height);
        canvas.hidden = false;
        counted(parseTag(String.fromCharCode.apply(null, bytes.subarray(0, 72))));
      }
      image.close();
    }
  } finally { drawing = false; }
}
function showJpeg(bytes) {
  newest = bytes;
  if (!drawing) drawFrames();
}
let reading = "";
async function readStream(path) {
  reading = path;
  try {
    const res = await fetch(path, { cache: "no-store" });
    if (!res.ok || !res.body) return;
    window.__scStream = "direct";
    const reader = res.body.getReader();
    let buf = new Uint8Array(0);
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      const joined = new Uint8Array(buf.length + value.length);
      joined.set(buf);
      joined.set(value, buf.length);
      buf = joined;
      let latest = null;
      while (buf.length >= 4) {
        const n = ((buf[0] << 24) | (buf[1] << 16) | (buf[2] << 8) | buf[3]) >>> 0;
        if (buf.length < 4 + n) break;
        latest = buf.subarray(4, 4 + n);
        buf = buf.slice(4 + n);
      }
      if (latest) showJpeg(latest);  // frames that came together: only the newest is worth decoding
    }
  } catch (e) {
    // the tab is closing or the server went away: Gradio's own stream takes over again
  } finally {
    if (reading === path) {
      reading = "";
      window.__scStream = "";
      const canvas = camCanvas();
      if (canvas) canvas.hidden = true;  // Gradio's stream fills the <img> again
    }
  }
}
let recent = [];
let detail = "";  // the detail of the last drawn frame, shown beside the fps: a step down is not hidden
function counted(tag) {  // a frame was drawn
  window.__scFrames += 1;
  const now = performance.now();
  window.__scFrameTimes.push(now);
  if (window.__scFrameTimes.length > 5000) window.__scFrameTimes.splice(0, 1000);
  if (tag) {
    detail = tag.d;
    window.__scFrameInfo.push({ t: now, ...tag });
    if (window.__scFrameInfo.length > 5000) window.__scFrameInfo.splice(0, 1000);
  }
  recent.push(now);
  while (recent.length && now - recent[0] > 2000) recent.shift();
}
element.addEventListener("load", (ev) => {
  if (!ev.target || !ev.target.classList || !ev.target.classList.contains("sc-camimg")) return;
  const src = ev.target.src;
  if (src.startsWith("data:image/svg")) {
    const at = src.indexOf(LINK);
    if (at >= 0 && reading !== src.substr(at + LINK.length)) readStream(src.substr(at + LINK.length));
    return;
  }
  counted(frameTag(src));
}, true);
setInterval(() => {
  const now = performance.now();
  while (recent.length && now - recent[0] > 2000) recent.shift();
  const fps = recent.length > 1 ? (recent.length - 1) * 1000 / (recent[recent.length - 1] - recent[0]) : 0;
  const idle = !recent.length || now - recent[recent.length - 1] > 500;
  const shown = detail && detail !== "full" ? ` · ${detail} meshes` : "";
  element.style.setProperty("--sc-fps", idle ? '"idle"' : `"${fps.toFixed(0)} fps${shown}"`);
}, 500);
