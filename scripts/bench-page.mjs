// Draw time of one frame of the page in headless Chromium (see scripts/bench-page): the race
// paused 40 steps into the default Yas Marina race, timed as the median and 95th percentile of N
// redraws in three views: the whole track with the feasible fan (the default drawing), the whole
// track with the full fan (infeasible candidates in grey too), and the full fan with the camera
// following the car. Ratios are to the default view's median of the same run; 60 frames/s
// leaves 16.7 ms per frame.
import { startServer, launch, openPage } from '../tests/page/harness.mjs';

const runs = Number(process.argv[2] ?? 300);
const server = await startServer();
const browser = await launch();
try {
  const { page } = await openPage(browser.context, server.url);
  const o = (fn, arg) => page.evaluate(fn, arg);
  await o(() => window.overtake.pause());
  await o(() => window.overtake.setFollow(false));
  for (let k = 0; k < 40; k += 1) await o(() => window.overtake.stepOnce());
  const measure = async () => {
    await o((n) => window.overtake.renderTimes(n), 30); // warm-up
    const times = (await o((n) => window.overtake.renderTimes(n), runs)).sort((a, b) => a - b);
    return { median_ms: times[Math.floor(runs / 2)], p95_ms: times[Math.floor(runs * 0.95)] };
  };
  const rows = {};
  const status = await o(() => window.overtake.status());
  await page.uncheck('#show-infeasible');
  rows.race_feasible_fan = await measure();
  await page.check('#show-infeasible');
  rows.race_full_fan = await measure();
  await o(() => window.overtake.setFollow(true));
  rows.full_fan_following = await measure();
  const baseline = rows.race_feasible_fan.median_ms;
  const out = Object.fromEntries(
    Object.entries(rows).map(([k, v]) => [k, { ...v, ratio_to_feasible_fan: +(v.median_ms / baseline).toFixed(2) }]),
  );
  const viewport = await o(() => ({ css: [innerWidth, innerHeight], dpr: devicePixelRatio }));
  console.log(JSON.stringify({ runs, candidates: status[5], feasible: status[6], viewport, frames: out }, null, 1));
} finally {
  await browser.close();
  server.stop();
}
