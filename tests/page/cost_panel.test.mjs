// The chosen trajectory's cost panel: the five weighted terms of the chosen candidate, each
// with its share of the total as a bar, follow the plan when the mode or a weight changes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/** The panel as shown: values and bar widths (% of the bar) per term, and the total line. */
const shown = (page) =>
  page.evaluate(() => {
    const rows = [...document.querySelectorAll('#costs .cost-row')];
    return {
      values: rows.map((r) => r.querySelector('.cost-value').textContent),
      widths: rows.map((r) => parseFloat(r.querySelector('.cost-bar > span').style.width)),
      total: document.querySelector('#costs .cost-total').textContent,
    };
  });
const chosenInfo = (page) => page.evaluate(() => window.overtake.candidateInfo(window.overtake.chosenCandidate()));

test('the cost panel shows the chosen trajectory’s weighted terms and follows the mode', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  await page.evaluate(() => window.overtake.setMode('nr'));
  for (let k = 0; k < 10; k += 1) await page.evaluate(() => window.overtake.stepOnce());
  const fmt = (x) => (Math.abs(x) >= 1e4 || (Math.abs(x) < 0.01 && x !== 0) ? x.toExponential(1) : x.toPrecision(3));
  const check = async () => {
    const info = await chosenInfo(page);
    const panel = await shown(page);
    assert.deepEqual(panel.values, info.slice(0, 5).map(fmt));
    const sum = info.slice(0, 5).reduce((a, b) => a + b, 0);
    panel.widths.forEach((w, i) => assert.ok(Math.abs(w - (100 * info[i]) / sum) < 0.06, `bar ${i}: ${w}`));
    assert.ok(Math.abs(panel.widths.reduce((a, b) => a + b, 0) - 100) < 0.3);
    assert.equal(panel.total, `total ${fmt(info[5])}`);
    return panel;
  };
  assert.equal(await page.isVisible('#costs'), true);
  const nr = await check();
  await page.evaluate(() => window.overtake.setMode('cd'));
  const cd = await check();
  assert.notDeepEqual(cd.values, nr.values, 'CD weighs the same step differently');
  assert.deepEqual(errors, []);
  await page.close();
});
