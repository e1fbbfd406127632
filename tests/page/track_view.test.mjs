// The page draws the selected track, switches tracks, and keeps the old track on bad input.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, canvasProbe, colourDistance, hex, openPage, useServerAndBrowser } from './harness.mjs';

// The light palette of src/web/render.rs (headless chromium prefers the light scheme).
const EDGE = hex('#1d2430');
const BACKGROUND = hex('#f4f5f7');
const PROBES = 64;

const env = useServerAndBrowser();

/** Stops the race and shows the whole track, so the drawing holds still for pixel reads. */
async function still(page) {
  await page.evaluate(() => {
    window.overtake.pause();
    window.overtake.setFollow(false);
  });
}

/** Fraction of edge probe points whose pixel has the edge colour (raceline hidden, as it
 * runs within a pixel of the edges at the apexes). */
async function edgeHits(page) {
  await still(page);
  await page.evaluate(() => window.overtake.setShowRaceline(false));
  const points = await page.evaluate((n) => window.overtake.edgeProbePoints(n), PROBES);
  assert.equal(points.length, 4 * PROBES);
  const probe = await canvasProbe(page, points);
  const hits = probe.samples.filter((rgb) => colourDistance(rgb, EDGE) < 80).length;
  return { fraction: hits / probe.samples.length, probe, points };
}

test('loads without console errors and draws the track edges', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const track = await page.evaluate(() => window.overtake.track());
  assert.equal(track.name, 'Yas Marina');
  assert.ok(Math.abs(track.length_m - 5554) < 0.02 * 5554, `length ${track.length_m}`);
  const { fraction, probe } = await edgeHits(page);
  assert.ok(fraction >= 0.9, `only ${(fraction * 100).toFixed(0)} % of edge probes are edge-coloured`);
  // HiDPI: the backing store is at device pixels (deviceScaleFactor 2).
  const css = await page.evaluate(() => document.getElementById('view').clientWidth);
  assert.equal(probe.width, 2 * css);
  assert.ok(colourDistance(probe.corner, BACKGROUND) < 4, `corner pixel ${probe.corner}`);
  await page.screenshot({ path: join(SCREENSHOTS, 'track-default.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('switching the track redraws a different circuit', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const before = await edgeHits(page);
  const options = await page.$$eval('#track-select option', (o) => o.map((x) => x.value));
  assert.ok(options.length >= 2, `track list: ${options}`);
  await page.selectOption('#track-select', options[1]);
  await page.waitForFunction((f) => window.overtake.track().file === f, options[1]);
  const after = await edgeHits(page);
  assert.notEqual(after.probe.hash, before.probe.hash, 'canvas unchanged after switching');
  assert.notDeepEqual(after.points, before.points);
  assert.ok(after.fraction >= 0.9, `new track: ${(after.fraction * 100).toFixed(0)} % edge hits`);
  const info = await page.textContent('#track-info');
  assert.match(info, / km · raceline lap \d+\.\d\d s$/);
  await page.screenshot({ path: join(SCREENSHOTS, `track-${options[1].replace('.json', '')}.png`) });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the window resizing re-fits the drawing', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const wide = await edgeHits(page);
  await page.setViewportSize({ width: 520, height: 700 });
  await page.waitForFunction((w) => document.getElementById('view').width !== w, wide.probe.width);
  const narrow = await edgeHits(page);
  assert.equal(narrow.probe.width, 2 * 520);
  assert.ok(narrow.fraction >= 0.9, `after resize ${(narrow.fraction * 100).toFixed(0)} %`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a malformed CSV shows an error naming line and column and keeps the track', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const before = await edgeHits(page);
  const csv = '# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n100,0,5,-2\n100,100,5,5\n0,100,5,5\n';
  await page.setInputFiles('#track-file', { name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  await page.waitForSelector('#error:not([hidden])');
  const message = await page.textContent('#error');
  assert.match(message, /broken\.csv, line 3, column w_tr_left_m: width -2 must be greater than zero/);
  assert.equal((await page.evaluate(() => window.overtake.track())).name, 'Yas Marina');
  const after = await canvasProbe(page, []);
  assert.equal(after.hash, before.probe.hash, 'the old drawing stays');
  await page.screenshot({ path: join(SCREENSHOTS, 'track-error.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a missing track file shows an error and keeps the track', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const ok = await page.evaluate(() => window.overtake.selectTrack('missing.json'));
  assert.equal(ok, false);
  assert.match(await page.textContent('#error'), /tracks\/missing\.json: could not be loaded \(HTTP 404\)/);
  assert.equal(await page.inputValue('#track-select'), 'yas_marina.json');
  assert.equal((await page.evaluate(() => window.overtake.track())).name, 'Yas Marina');
  // The browser itself logs the failed request; nothing else may appear.
  assert.deepEqual(errors.filter((e) => !/404 \(Not Found\)/.test(e)), []);
  await page.close();
});

test('a dropped CSV becomes the track, named after its file', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const csv = ['# x_m,y_m,w_tr_right_m,w_tr_left_m'];
  for (let k = 0; k < 120; k += 1) {
    const a = (2 * Math.PI * k) / 120;
    csv.push(`${(300 * Math.cos(a)).toFixed(3)},${(150 * Math.sin(a)).toFixed(3)},6,6`);
  }
  await page.evaluate((text) => {
    const data = new DataTransfer();
    data.items.add(new File([text], 'Ellipse.csv', { type: 'text/csv' }));
    document.getElementById('stage').dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true }));
  }, csv.join('\n'));
  await page.waitForFunction(() => window.overtake.track().name === 'Ellipse');
  const { fraction } = await edgeHits(page);
  assert.ok(fraction >= 0.9, `${(fraction * 100).toFixed(0)} % edge hits`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the raceline is drawn coloured by its speed, with a legend', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const withoutRaceline = await edgeHits(page);
  await page.click('#show-raceline');
  await page.evaluate(() => window.overtake.setShowInfeasible?.(false));
  assert.equal(await page.isChecked('#show-raceline'), true);
  const probe = await page.evaluate(() => window.overtake.racelineProbe(80));
  assert.equal(probe.length, 5 * 80);
  const points = [];
  const expected = [];
  for (let k = 0; k < probe.length; k += 5) {
    points.push(probe[k], probe[k + 1]);
    expected.push([probe[k + 2], probe[k + 3], probe[k + 4]]);
  }
  const { samples, hash } = await canvasProbe(page, points);
  assert.notEqual(hash, withoutRaceline.probe.hash, 'the raceline checkbox changes the drawing');
  await page.screenshot({ path: join(SCREENSHOTS, 'raceline.png') });
  const hits = samples.filter((rgb, i) => colourDistance(rgb, expected[i]) < 40).length;
  assert.ok(hits >= 0.8 * samples.length, `${hits}/${samples.length} raceline samples in their speed colour`);
  const distinct = new Set(expected.map((c) => c.join(','))).size;
  assert.ok(distinct >= 8, `only ${distinct} speed colours along the lap`);
  const track = await page.evaluate(() => window.overtake.track());
  assert.equal(track.raceline_problem, '');
  assert.ok(track.raceline_lap_time_s > 80 && track.raceline_lap_time_s < 200, `lap ${track.raceline_lap_time_s}`);
  assert.deepEqual(errors, []);
  await page.close();
});
