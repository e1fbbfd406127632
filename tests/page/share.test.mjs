// Sharing a race: the address holds the scenario link and the page options; a copied link
// opened in a fresh page shows the same race at the same step with the same digest, and the
// native CLI replays the whole address to the same digest; links naming another shipped track
// switch to it; bad links and options are refused by name while the race goes on; back and
// forward reopen the races they lead to. The option parser is checked on its own first.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { BIN, ROOT, SCREENSHOTS, openPage, useServerAndBrowser } from './harness.mjs';
import { MAX_AT_STEPS, parseOptions, splitPageLink } from '../../www/share.js';

const env = useServerAndBrowser();
const state = (page) => page.evaluate(() => window.overtake.state());
const errorText = (page) => page.evaluate(() => (document.getElementById('error').hidden ? null : document.getElementById('error').textContent));

test('page options parse strictly, name what is wrong and clamp the time cursor', () => {
  assert.deepEqual(splitPageLink('http://h/#v1.t=oval;seed=1&follow=0&at=5'), ['v1.t=oval;seed=1', 'follow=0&at=5']);
  assert.deepEqual(splitPageLink('v1.t=oval'), ['v1.t=oval', '']);
  assert.deepEqual(parseOptions('follow=0&infeasible=1&raceline=1&at=120&policy=shipped'), {
    follow: false,
    infeasible: true,
    raceline: true,
    at: 120,
    policy: 'shipped',
  });
  assert.deepEqual(parseOptions(''), {});
  assert.equal(parseOptions('at=999999999').at, MAX_AT_STEPS);
  assert.throws(() => parseOptions('follow=2'), /link option `follow`: `2` must be 0 or 1/);
  assert.throws(() => parseOptions('at=-3'), /link option `at`: `-3` must be a whole number/);
  assert.throws(() => parseOptions('zoom=3'), /link option `zoom` is unknown/);
  assert.equal(parseOptions('compare=ag').compare, 'ag');
  assert.throws(() => parseOptions('compare=custom'), /link option `compare`: `custom` must be one of nr, ag, cd, rl/);
  assert.throws(() => parseOptions('at=1&at=2'), /`at` is given twice/);
  assert.throws(() => parseOptions('policy=<b>'), /`policy`: `<b>` is not a policy id/);
  assert.equal(parseOptions('shield=4').shield, 4);
  assert.equal(parseOptions('shield=2.5').shield, 2.5);
  for (const bad of ['0', '-1', '11', 'soon', '1e1', '']) {
    assert.throws(() => parseOptions(`shield=${bad}`), new RegExp(`link option \`shield\`: \`${bad}\` must be a lookahead in seconds`));
  }
});

test('a copied link replays the same race in a fresh page and natively', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  await page.evaluate(() => window.overtake.setMode('ag'));
  await page.evaluate(() => window.overtake.setScenario({ kind: 'raceline', gap: 45, offset: 1.5, seed: 7 }));
  assert.equal(await page.evaluate(() => window.overtake.setCompare('cd')), true);
  for (let k = 0; k < 25; k += 1) await page.evaluate(() => window.overtake.stepOnce());
  const here = await state(page);
  const ghostHere = await page.evaluate(() => window.overtake.compareMetrics());
  assert.equal(here.step, 25);
  await page.evaluate(() => window.overtake.setFollow(false));
  await page.click('#copy-link');
  await page.waitForFunction(() => document.getElementById('copy-feedback').textContent !== '');
  const address = await page.evaluate(() => location.href);
  assert.equal(address, await page.evaluate(() => window.overtake.pageLink()));
  assert.match(address, /#v1\.t=yas_marina;.*mode=ag;opp=raceline,45,1\.5,-;.*&follow=0&infeasible=0&raceline=1&compare=cd&at=25$/);
  assert.match(await page.textContent('[data-metric="digest"]'), new RegExp(`^${here.digest}$`));

  const fresh = await openPage(env.context, address);
  const there = await state(fresh.page);
  assert.equal(there.step, 25, 'the fresh page stops at the time cursor');
  assert.equal(there.digest, here.digest, 'the fresh page shows the same race');
  assert.equal(await fresh.page.inputValue('#mode'), 'ag');
  assert.equal(await fresh.page.isChecked('#follow'), false);
  const ghostThere = await fresh.page.evaluate(() => window.overtake.compareMetrics());
  assert.equal(ghostThere.mode, 'cd');
  assert.equal(ghostThere.digest, ghostHere.digest, 'the ghost replays too');
  assert.equal(await errorText(fresh.page), null);
  await fresh.page.screenshot({ path: join(SCREENSHOTS, 'share-opened-link.png') });
  const run = await fresh.page.evaluate(() => window.overtake.runToEnd());
  // The CLI takes the whole address: the page options after `&` do not change the run.
  const cli = JSON.parse(execFileSync(BIN, ['run', '--link', address, '--json'], { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(run.digest, cli.digest, 'page and CLI digests differ');
  assert.equal(run.step, cli.steps);
  assert.equal(run.collision, cli.collision);
  assert.deepEqual([errors, fresh.errors], [[], []]);
  await fresh.page.close();
  await page.close();
});

test('a link names its track, bad links are refused by name, and the race goes on', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  const opened = await page.evaluate(() =>
    window.overtake.openLink('#v1.t=oval;seed=3;ego=0,0,-;mode=cd;opp=reactive,50,0,-;respawn=1;dist=-&at=4'),
  );
  assert.equal(opened.step, 4);
  assert.equal((await page.evaluate(() => window.overtake.track())).file, 'oval.json');
  assert.equal(await page.inputValue('#mode'), 'cd');
  assert.match(await page.evaluate(() => window.overtake.link()), /^v1\.t=oval;seed=3;.*mode=cd;/);
  const before = await state(page);
  const refused = async (text) =>
    page.evaluate((t) => window.overtake.openLink(t).then(() => 'opened', (e) => e.message), text);
  assert.match(await refused('#v1.t=oval;seed=3;ego=0,0,-;mode=cd;opp=reactive,abc,0,-;respawn=1;dist=-'), /gap/);
  assert.match(await refused('#v1.t=nowhere;seed=3;ego=0,0,-;mode=cd;opp=-;respawn=1;dist=-'), /track `nowhere` is not a shipped track/);
  assert.match(await refused('#v1.t=oval;seed=3;ego=0,0,-;mode=cd;opp=-;respawn=1;dist=-&zoom=2'), /link option `zoom` is unknown/);
  assert.deepEqual(await state(page), before, 'a refused link leaves the race as it was');
  // Typing a bad hash into the address bar shows the banner; the race stays.
  await page.evaluate(() => {
    location.hash = '#v1.t=oval;seed=3;ego=0,0,-;mode=xx;opp=-;respawn=1;dist=-';
  });
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.match(await errorText(page), /^Link not opened: .*mode/);
  assert.deepEqual(await state(page), before);
  assert.deepEqual(errors, []);
  await page.close();
});

test('back and forward reopen the races they lead to', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  await page.evaluate(() => window.overtake.setScenario({ kind: 'reactive', gap: 40, offset: 0, seed: 1 }));
  const first = await page.evaluate(() => window.overtake.link());
  await page.evaluate(() => window.overtake.setScenario({ kind: 'reactive', gap: 80, offset: 0, seed: 1 }));
  const second = await page.evaluate(() => window.overtake.link());
  assert.notEqual(first, second);
  assert.ok((await page.evaluate(() => location.hash)).startsWith(`#${second}&`));
  await page.goBack();
  await page.waitForFunction((l) => window.overtake.link() === l, first);
  assert.equal((await page.evaluate(() => window.overtake.scenario())).gap, 40);
  await page.goForward();
  await page.waitForFunction((l) => window.overtake.link() === l, second);
  assert.equal((await page.evaluate(() => window.overtake.scenario())).gap, 80);
  assert.deepEqual(errors, []);
  await page.close();
});
