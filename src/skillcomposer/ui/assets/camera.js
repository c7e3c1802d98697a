// Runs once when the camera component mounts (`element` is its root). Counts frames actually decoded and drawn
// (an <img> fires `load` per new src) and shows frames per second over the image. The count is also on
// window.__scFrames so a browser test can measure what the page draws, not what the server sends.
window.__scFrames = window.__scFrames || 0;
window.__scFrameTimes = window.__scFrameTimes || [];  // performance.now() of recent drawn frames
let recent = [];
element.addEventListener("load", (ev) => {
  if (!ev.target || !ev.target.classList || !ev.target.classList.contains("sc-camimg")) return;
  if (ev.target.src.startsWith("data:image/svg")) return;
  window.__scFrames += 1;
  const now = performance.now();
  window.__scFrameTimes.push(now);
  if (window.__scFrameTimes.length > 5000) window.__scFrameTimes.splice(0, 1000);
  recent.push(now);
  while (recent.length && now - recent[0] > 2000) recent.shift();
}, true);
setInterval(() => {
  const now = performance.now();
  while (recent.length && now - recent[0] > 2000) recent.shift();
  const fps = recent.length > 1 ? (recent.length - 1) * 1000 / (recent[recent.length - 1] - recent[0]) : 0;
  const idle = !recent.length || now - recent[recent.length - 1] > 500;
  element.style.setProperty("--sc-fps", idle ? '"idle"' : `"${fps.toFixed(0)} fps"`);
}, 500);
