// The recorded history: the scrub bar replays recorded steps exactly (the ego drawn where it
// was, the live view back bit-identically) without touching the race (its digest), the plots
// draw their four rows and a cursor that follows the scrub position, clicks in the plots and
// the arrow keys move it (paused only, not while typing), Play goes live and Reset clears it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, canvasProbe, colourDistance, hex, openPage, useServerAndBrowser } from './harness.mjs';

// The ego's fill in src/web/render_race.rs.
const EGO = hex('#0f766e');

const env = useServerAndBrowser();

const overtake = (page, name, ...args) => page.evaluate(([n, a]) => window.overtake[n](...a), [name, args]);

/** A paused fresh race. */
async function freshRace(page) {
  await page.evaluate(() => {
    window.overtake.pause();
    window.overtake.reset();
  });
}

/** The ego's CSS-px centre with the camera fixed on the whole track (where it moves on screen;
 * the car is too small there to read its colour), then following it again. */
async function egoWholeTrack(page) {
  return page.evaluate(() => {
    window.overtake.setFollow(false);
    const css = window.overtake.egoProbe();
    window.overtake.setFollow(true);
    return css;
  });
}

/** The ego as drawn now: its CSS-px centre, the canvas pixel there, and the canvas hash. */
async function egoDrawn(page) {
  const css = await overtake(page, 'egoProbe');
  const dpr = await page.evaluate(() => window.devicePixelRatio);
  const probe = await canvasProbe(page, css.map((v) => v * dpr));
  return { css, pixel: probe.samples[0], hash: probe.hash };
}

/** Per plot row, the opaque pixels right of the labels, leaving out the cursor's columns. */
async function plotPixels(page) {
  return page.evaluate(() => {
    const canvas = document.getElementById('history-plot');
    const a = window.overtake.plotsArea();
    const image = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    const x0 = Math.ceil(a.x);
    const x1 = Math.floor(a.x + a.width);
    const rows = a.rows.map((row) => {
      let count = 0;
      for (let y = Math.ceil(row.y); y < Math.floor(row.y + row.height); y += 1) {
        for (let x = x0; x < x1; x += 1) {
          if (x >= a.cursorX - 1 && x <= a.cursorX + 2 * devicePixelRatio) continue;
          if (image[4 * (y * canvas.width + x) + 3] > 200) count += 1;
        }
      }
      return count;
    });
    // The column whose pixels are opaque text colour over the most of the plots' height.
    const fg = getComputedStyle(document.getElementById('plots')).color.match(/\d+/g).map(Number);
    let best = { x: -1, count: -1 };
    for (let x = x0; x < x1; x += 1) {
      let count = 0;
      for (let y = Math.ceil(a.y); y < Math.floor(a.y + a.height); y += 1) {
        const i = 4 * (y * canvas.width + x);
        const d = Math.hypot(image[i] - fg[0], image[i + 1] - fg[1], image[i + 2] - fg[2]);
        if (image[i + 3] > 200 && d < 40) count += 1;
      }
      if (count > best.count) best = { x, count };
    }
    return { rows, cursorColumn: best.x, cursorPixels: best.count, area: a };
  });
}

test('scrubbing replays recorded steps exactly and leaves the race untouched', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await freshRace(page);
  const steps = 30;
  const seen = [];
  for (let k = 0; k <= steps; k += 1) {
    const [, step, s, n, v] = await overtake(page, 'status');
    assert.equal(step, k);
    seen.push({ s, n, v, drawn: await egoDrawn(page), whole: await egoWholeTrack(page) });
    if (k < steps) await overtake(page, 'stepOnce');
  }
  const live = await overtake(page, 'state');
  const recorded = await overtake(page, 'history');
  assert.deepEqual([recorded.length, recorded.cursor, recorded.live], [steps + 1, steps, true]);
  for (const k of [0, 7, 19]) {
    const shown = await overtake(page, 'scrubTo', k);
    assert.equal(shown.step, k);
    assert.equal(shown.time_s, 0.35 * k);
    assert.deepEqual([shown.ego.s, shown.ego.n, shown.ego.v], [seen[k].s, seen[k].n, seen[k].v], `step ${k}`);
    const drawn = await egoDrawn(page);
    assert.deepEqual(drawn.css, seen[k].drawn.css, `ego drawn at step ${k}`);
    assert.ok(colourDistance(drawn.pixel, EGO) < 30, `ego pixel ${drawn.pixel} at step ${k}`);
    assert.deepEqual(await egoWholeTrack(page), seen[k].whole, `ego on the whole track at step ${k}`);
    const h = await overtake(page, 'history');
    assert.deepEqual([h.length, h.cursor, h.live], [steps + 1, k, false]);
    assert.equal(await page.inputValue('#scrub'), String(k));
    assert.match(await page.textContent('#scrub-time'), new RegExp(`^${(0.35 * k).toFixed(2)} s / 10.50 s · replay`));
    assert.deepEqual(await overtake(page, 'state'), live, 'scrubbing does not simulate');
  }
  // On the whole track the replayed ego is drawn at different places at different steps, and
  // following it, the scene around it differs.
  assert.notDeepEqual(seen[0].whole, seen[19].whole);
  assert.notEqual((await egoDrawn(page)).hash, seen[steps].drawn.hash);
  await page.screenshot({ path: join(SCREENSHOTS, 'history-replay.png') });
  // Forward to the live end: the live view again, bit-identically.
  const back = await overtake(page, 'scrubTo', steps);
  assert.deepEqual([back.step, back.ego.s, back.ego.n], [steps, seen[steps].s, seen[steps].n]);
  assert.equal((await overtake(page, 'history')).live, true);
  const again = await egoDrawn(page);
  assert.equal(again.hash, seen[steps].drawn.hash, 'the live view is drawn as before');
  assert.deepEqual(await overtake(page, 'state'), live);
  // A step after scrubbing continues the same race: the digest of an unscrubbed run.
  await overtake(page, 'scrubTo', 3);
  await overtake(page, 'stepOnce');
  const scrubbed = await overtake(page, 'state');
  assert.equal((await overtake(page, 'history')).live, true, 'a step goes live');
  await overtake(page, 'reset');
  for (let k = 0; k <= steps; k += 1) await overtake(page, 'stepOnce');
  assert.deepEqual(await overtake(page, 'state'), scrubbed);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the plots draw four rows and their cursor follows the scrub position and clicks', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await freshRace(page);
  for (let k = 0; k < 60; k += 1) await overtake(page, 'stepOnce');
  let p = await plotPixels(page);
  assert.equal(p.rows.length, 4);
  assert.deepEqual(p.area.rows.map((r) => r.name), ['n m', 'Δs m', 'v km/h', 'set']);
  for (const [i, count] of p.rows.entries()) assert.ok(count > 20, `row ${i}: ${count} drawn pixels`);
  const liveColumn = p.cursorColumn;
  assert.ok(Math.abs(liveColumn - p.area.cursorX) <= 1, `cursor at ${liveColumn}, hook ${p.area.cursorX}`);
  assert.ok(p.cursorPixels > 0.8 * p.area.height, `cursor ${p.cursorPixels} px tall`);
  await overtake(page, 'scrubTo', 15);
  p = await plotPixels(page);
  assert.ok(Math.abs(p.cursorColumn - p.area.cursorX) <= 1, `cursor at ${p.cursorColumn}, hook ${p.area.cursorX}`);
  assert.ok(p.cursorColumn < liveColumn - 20, `the cursor moved left: ${liveColumn} -> ${p.cursorColumn}`);
  await page.screenshot({ path: join(SCREENSHOTS, 'history-plots.png') });
  // A click in the plots scrubs there.
  const box = await page.locator('#history-plot').boundingBox();
  const dpr = await page.evaluate(() => window.devicePixelRatio);
  const a = p.area;
  const x = box.x + (a.x + 0.5 * a.width) / dpr;
  await page.mouse.click(x, box.y + box.height / 2);
  const h = await overtake(page, 'history');
  assert.equal(h.live, false);
  // The 60 steps take 21 s and the time axis is at least 30 s wide: halfway is 15 s.
  assert.ok(Math.abs(h.cursor - Math.round(15 / 0.35)) <= 1, `clicked to step ${h.cursor}`);
  assert.ok((await plotPixels(page)).cursorColumn > p.cursorColumn);
  // The dark theme redraws the plots in its text colour; the cursor is found in it.
  await page.emulateMedia({ colorScheme: 'dark' });
  // The media change event comes at the next rendering step: wait for the cursor's new colour.
  await page.waitForFunction(() => {
    const canvas = document.getElementById('history-plot');
    const a = window.overtake.plotsArea();
    const [r, g, b] = canvas.getContext('2d').getImageData(a.cursorX, a.y + a.height / 2, 1, 1).data;
    const fg = getComputedStyle(document.getElementById('plots')).color.match(/\d+/g).map(Number);
    return matchMedia('(prefers-color-scheme: dark)').matches && Math.hypot(r - fg[0], g - fg[1], b - fg[2]) < 40;
  });
  const dark = await plotPixels(page);
  assert.ok(Math.abs(dark.cursorColumn - dark.area.cursorX) <= 1, `dark cursor at ${dark.cursorColumn}`);
  assert.ok(dark.cursorPixels > 0.8 * dark.area.height, `dark cursor ${dark.cursorPixels} px tall`);
  for (const [i, count] of dark.rows.entries()) assert.ok(count > 20, `dark row ${i}: ${count} drawn pixels`);
  await page.screenshot({ path: join(SCREENSHOTS, 'history-plots-dark.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('arrow keys step the cursor when paused, the bar scrubs, Play goes live, Reset clears', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await freshRace(page);
  for (let k = 0; k < 20; k += 1) await overtake(page, 'stepOnce');
  const cursor = async () => (await overtake(page, 'history')).cursor;
  await page.keyboard.press('ArrowLeft');
  assert.equal(await cursor(), 19);
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await cursor(), 17);
  await page.keyboard.press('ArrowRight');
  assert.equal(await cursor(), 18);
  // Not while typing in a field.
  await page.focus('#seed');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await cursor(), 18);
  await page.$eval('#seed', (el) => el.blur());
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.deepEqual(await overtake(page, 'history').then((h) => [h.cursor, h.live]), [20, true]);
  // The bar itself: moving it scrubs and pauses.
  await page.$eval('#scrub', (el) => {
    el.value = '5';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  assert.deepEqual(await overtake(page, 'history').then((h) => [h.cursor, h.live]), [5, false]);
  assert.equal(await page.textContent('#play'), 'Play');
  const paused = await overtake(page, 'state');
  // Play resumes from the live end; the arrows do nothing while it plays.
  await overtake(page, 'play');
  assert.equal((await overtake(page, 'history')).live, true);
  await page.waitForTimeout(800);
  await page.keyboard.press('ArrowLeft');
  const playing = await overtake(page, 'history');
  assert.equal(playing.live, true);
  assert.ok(playing.last > paused.step, `the race ran on: ${paused.step} -> ${playing.last}`);
  await overtake(page, 'pause');
  await overtake(page, 'reset');
  assert.deepEqual(await overtake(page, 'history').then((h) => [h.length, h.cursor, h.live]), [1, 0, true]);
  await page.screenshot({ path: join(SCREENSHOTS, 'history-reset.png') });
  assert.deepEqual(errors, []);
  await page.close();
});
