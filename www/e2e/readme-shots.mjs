// `make screenshots`: the README's pictures, from the built page (www/dist) on the default
// data, so that they can be retaken after any change of the page: the fault lesson (the
// plain and the fault-trained network under the same fault, the paper's Fig. 4 against
// Fig. 5) and the live robot in 3D, fault-trained, walking uphill with FR's sensors off.
import { serve, launch, open, train } from './harness.mjs';
import { fileURLToPath } from 'node:url';

const docs = fileURLToPath(new URL('../../docs/', import.meta.url));
const server = await serve();
const browser = await launch();
try {
  const { page, errors } = await open(browser, `${server.url}#lesson=faults`);
  await page.setViewportSize({ width: 1200, height: 900 });
  await page.locator('#lesson-faults-panel [data-lesson-train]').click();
  await page.waitForSelector('[data-testid=lesson-faults][data-state=ready]', { timeout: 120000 });
  await page.locator('#lesson-faults-panel').screenshot({ path: `${docs}screenshot.png` });
  // The lab: fault-trained, FR's sensors off, the robot walking uphill in 3D.
  await page.locator('#lesson-nav a[href="#"]').click();
  await page.locator('#train-faults').check();
  await train(page);
  await page.getByTestId('fault-FR').click();
  await page.locator('#live-terrain').selectOption('5');
  await page.getByTestId('live-button').click();
  await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) >= 8, null, { timeout: 60000 });
  await page.getByTestId('live-button').click();
  const stage = page.locator('#live-stage').locator('xpath=..');
  await stage.scrollIntoViewIfNeeded();
  await stage.screenshot({ path: `${docs}screenshot-live.png` });
  if (errors.length) throw new Error(errors.join('\n'));
  console.log(`wrote ${docs}screenshot.png and ${docs}screenshot-live.png`);
} finally {
  await browser.close();
  await server.close();
}
